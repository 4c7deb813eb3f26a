#include "mesh/surface_intersections.h"

#include "mesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace ptet {

namespace {
struct CellRange {
    std::array<std::int64_t, 3> lo, hi;
};

// For each vertex, the smallest id with exactly the same coordinates.
std::vector<VertexId> coordinate_ids(const std::vector<Vec3>& points) {
    std::vector<VertexId> order(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<VertexId>(i);
    std::sort(order.begin(), order.end(), [&](VertexId a, VertexId b) {
        return points[a] < points[b] || (points[a] == points[b] && a < b);
    });
    std::vector<VertexId> canonical(points.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
        canonical[order[i]] = (i > 0 && points[order[i]] == points[order[i - 1]]) ? canonical[order[i - 1]] : order[i];
    }
    return canonical;
}

int shared_corners(const Triangle& a, const Triangle& b) {
    int shared = 0;
    for (VertexId x : a)
        for (VertexId y : b) shared += x == y;
    return shared;
}

enum class Contact { none, crossing, seam };

Contact classify(const std::vector<Vec3>& points, const std::vector<VertexId>& canonical, const Triangle& a,
                 const Triangle& b) {
    const Triangle ca{canonical[a[0]], canonical[a[1]], canonical[a[2]]};
    const Triangle cb{canonical[b[0]], canonical[b[1]], canonical[b[2]]};
    const bool degenerate = ca[0] == ca[1] || ca[1] == ca[2] || ca[0] == ca[2] || cb[0] == cb[1] ||
                            cb[1] == cb[2] || cb[0] == cb[2];
    if (degenerate) return surface_triangles_cross(points, a, b) ? Contact::crossing : Contact::none;
    if (!surface_triangles_cross(points, ca, cb)) return Contact::none;
    if (shared_corners(ca, cb) > shared_corners(a, b)) {
        const auto& p = points;
        bool coplanar = true;
        for (VertexId v : b) coplanar = coplanar && orient3d(p[a[0]], p[a[1]], p[a[2]], p[v]) == 0;
        if (coplanar) return Contact::seam;
    }
    return Contact::crossing;
}
}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, std::size_t max_pairs) {
    return find_surface_intersections(points, triangles, max_pairs).crossings;
}

SurfaceIntersections find_surface_intersections(const std::vector<Vec3>& points,
                                                const std::vector<Triangle>& triangles, std::size_t max_pairs) {
    SurfaceIntersections result;
    auto& hits = result.crossings;
    if (triangles.size() < 2) return result;
    const std::vector<VertexId> canonical = coordinate_ids(points);

    // Cell size: twice the mean triangle extent, so a triangle covers a handful of cells.
    Box all{points[triangles[0][0]], points[triangles[0][0]]};
    double extent_sum = 0;
    for (const auto& t : triangles) {
        for (int k = 0; k < 3; ++k) {
            double lo = points[t[0]][k], hi = lo;
            for (VertexId v : t) {
                lo = std::min(lo, points[v][k]);
                hi = std::max(hi, points[v][k]);
                all.lo[k] = std::min(all.lo[k], points[v][k]);
                all.hi[k] = std::max(all.hi[k], points[v][k]);
            }
            extent_sum += hi - lo;
        }
    }
    double cell = 2.0 * extent_sum / (3.0 * triangles.size());
    // Never more than about 64 cells per triangle along the box diagonal.
    cell = std::max(cell, all.diagonal() / 4096.0);
    if (!(cell > 0)) cell = 1.0;

    const auto cell_of = [&](double x, int k) {
        return static_cast<std::int64_t>(std::floor((x - all.lo[k]) / cell));
    };
    std::vector<CellRange> ranges(triangles.size());
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid;
    grid.reserve(triangles.size() * 4);
    const auto key = [](std::int64_t x, std::int64_t y, std::int64_t z) {
        return (static_cast<std::uint64_t>(x) * 73856093u) ^ (static_cast<std::uint64_t>(y) * 19349663u) ^
               (static_cast<std::uint64_t>(z) * 83492791u) ^ (static_cast<std::uint64_t>(x) << 42) ^
               (static_cast<std::uint64_t>(y) << 21);
    };
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        auto& r = ranges[i];
        for (int k = 0; k < 3; ++k) {
            double lo = points[triangles[i][0]][k], hi = lo;
            for (VertexId v : triangles[i]) {
                lo = std::min(lo, points[v][k]);
                hi = std::max(hi, points[v][k]);
            }
            r.lo[k] = cell_of(lo, k);
            r.hi[k] = cell_of(hi, k);
        }
        for (auto x = r.lo[0]; x <= r.hi[0]; ++x)
            for (auto y = r.lo[1]; y <= r.hi[1]; ++y)
                for (auto z = r.lo[2]; z <= r.hi[2]; ++z) grid[key(x, y, z)].push_back(i);
    }
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        const auto& r = ranges[i];
        for (auto x = r.lo[0]; x <= r.hi[0]; ++x)
            for (auto y = r.lo[1]; y <= r.hi[1]; ++y)
                for (auto z = r.lo[2]; z <= r.hi[2]; ++z) {
                    const auto it = grid.find(key(x, y, z));
                    for (std::size_t j : it->second) {
                        if (j <= i) continue;
                        const auto& s = ranges[j];
                        // Test each pair once: in the lowest cell both ranges cover.
                        const std::int64_t cx = std::max(r.lo[0], s.lo[0]), cy = std::max(r.lo[1], s.lo[1]),
                                           cz = std::max(r.lo[2], s.lo[2]);
                        if (cx != x || cy != y || cz != z) continue;
                        if (cx > std::min(r.hi[0], s.hi[0]) || cy > std::min(r.hi[1], s.hi[1]) ||
                            cz > std::min(r.hi[2], s.hi[2])) {
                            continue;
                        }
                        const Contact contact = classify(points, canonical, triangles[i], triangles[j]);
                        if (contact == Contact::seam) ++result.seam_contacts;
                        if (contact == Contact::crossing) {
                            hits.emplace_back(i, j);
                            if (max_pairs && hits.size() >= max_pairs) {
                                std::sort(hits.begin(), hits.end());
                                return result;
                            }
                        }
                    }
                }
    }
    std::sort(hits.begin(), hits.end());
    return result;
}

SurfaceIntersections find_surface_intersections_brute_force(const std::vector<Vec3>& points,
                                                            const std::vector<Triangle>& triangles) {
    SurfaceIntersections result;
    const std::vector<VertexId> canonical = coordinate_ids(points);
    for (std::size_t i = 0; i < triangles.size(); ++i)
        for (std::size_t j = i + 1; j < triangles.size(); ++j) {
            const Contact contact = classify(points, canonical, triangles[i], triangles[j]);
            if (contact == Contact::seam) ++result.seam_contacts;
            if (contact == Contact::crossing) result.crossings.emplace_back(i, j);
        }
    return result;
}

std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections_brute_force(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles) {
    return find_surface_intersections_brute_force(points, triangles).crossings;
}

}  // namespace ptet
