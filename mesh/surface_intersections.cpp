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
}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, std::size_t max_pairs) {
    std::vector<std::pair<std::size_t, std::size_t>> hits;
    if (triangles.size() < 2) return hits;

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
                        if (surface_triangles_cross(points, triangles[i], triangles[j])) {
                            hits.emplace_back(i, j);
                            if (max_pairs && hits.size() >= max_pairs) return hits;
                        }
                    }
                }
    }
    std::sort(hits.begin(), hits.end());
    return hits;
}

std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections_brute_force(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles) {
    std::vector<std::pair<std::size_t, std::size_t>> hits;
    for (std::size_t i = 0; i < triangles.size(); ++i)
        for (std::size_t j = i + 1; j < triangles.size(); ++j)
            if (surface_triangles_cross(points, triangles[i], triangles[j])) hits.emplace_back(i, j);
    return hits;
}

}  // namespace ptet
