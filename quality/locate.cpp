#include "quality/locate.h"

#include "mesh/geometry.h"
#include "mesh/predicates.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ptet::quality {

TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Voronoi regions of the triangle's vertices, edges and face, in that order.
    TrianglePoint r;
    const auto finish = [&](double wa, double wb, double wc) {
        r.weights = {wa, wb, wc};
        const Vec3 q = wa * a + wb * b + wc * c;
        r.squared_distance = squared_distance(p, q);
        return r;
    };
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return finish(1, 0, 0);
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return finish(0, 1, 0);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        return finish(1 - v, v, 0);
    }
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return finish(0, 0, 1);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        return finish(1 - w, 0, w);
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return finish(0, 1 - w, w);
    }
    const double denom = va + vb + vc;
    if (!(std::abs(denom) > 0) || !std::isfinite(denom)) {
        // Degenerate triangle: the nearest corner.
        const double da = dot(ap, ap), db = dot(bp, bp), dc = dot(cp, cp);
        if (da <= db && da <= dc) return finish(1, 0, 0);
        return db <= dc ? finish(0, 1, 0) : finish(0, 0, 1);
    }
    const double v = vb / denom, w = vc / denom;
    return finish(1 - v - w, v, w);
}

namespace {

ItemBox box_of(const Vec3* const* corners, int n) {
    ItemBox b{*corners[0], *corners[0]};
    for (int i = 1; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
            b.lo[k] = std::min(b.lo[k], (*corners[i])[k]);
            b.hi[k] = std::max(b.hi[k], (*corners[i])[k]);
        }
    return b;
}

std::vector<ItemBox> tet_boxes(const std::vector<Vec3>& points, const std::vector<Tet>& tets) {
    std::vector<ItemBox> boxes(tets.size());
    for (std::size_t t = 0; t < tets.size(); ++t) {
        const Vec3* c[4] = {&points[tets[t][0]], &points[tets[t][1]], &points[tets[t][2]], &points[tets[t][3]]};
        boxes[t] = box_of(c, 4);
    }
    return boxes;
}

std::vector<ItemBox> triangle_boxes(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles) {
    std::vector<ItemBox> boxes(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const Vec3* c[3] = {&points[triangles[t][0]], &points[triangles[t][1]], &points[triangles[t][2]]};
        boxes[t] = box_of(c, 3);
    }
    return boxes;
}

bool in_box(const ItemBox& b, const Vec3& p) {
    return p[0] >= b.lo[0] && p[0] <= b.hi[0] && p[1] >= b.lo[1] && p[1] <= b.hi[1] && p[2] >= b.lo[2] &&
           p[2] <= b.hi[2];
}

double box_squared_distance(const ItemBox& b, const Vec3& p) {
    double s = 0;
    for (int k = 0; k < 3; ++k) {
        const double d = p[k] < b.lo[k] ? b.lo[k] - p[k] : p[k] > b.hi[k] ? p[k] - b.hi[k] : 0.0;
        s += d * d;
    }
    return s;
}

// Barycentric coordinates beyond this margin decide inside/outside in floating point; inside
// the margin the exact orientation predicate decides.
constexpr double kMargin = 1e-9;

}  // namespace

TetLocator::TetLocator(const std::vector<Vec3>& points, const std::vector<Tet>& tets)
    : points_(points), tets_(tets), boxes_(tet_boxes(points, tets)), grid_(boxes_) {}

Location TetLocator::locate(const Vec3& p) const {
    Location out;
    if (grid_.empty()) return out;
    const auto c = grid_.cell_of(p);
    for (const std::uint32_t* it = grid_.cell_begin(c[0], c[1], c[2]); it != grid_.cell_end(c[0], c[1], c[2]);
         ++it) {
        const TetId t = static_cast<TetId>(*it);
        if (!in_box(boxes_[t], p)) continue;
        const Tet& v = tets_[t];
        const Vec3 &a = points_[v[0]], &b = points_[v[1]], &cc = points_[v[2]], &d = points_[v[3]];
        const double vol = signed_volume(a, b, cc, d);
        if (!(vol != 0) || !std::isfinite(vol)) continue;
        std::array<double, 4> w = {signed_volume(p, b, cc, d) / vol, signed_volume(a, p, cc, d) / vol,
                                   signed_volume(a, b, p, d) / vol, signed_volume(a, b, cc, p) / vol};
        const double lowest = *std::min_element(w.begin(), w.end());
        if (lowest < -kMargin) continue;
        if (lowest < kMargin) {
            // Near a face: decide exactly. Inside the closed tet iff no sub-tet has the
            // opposite orientation of the tet itself.
            const int s = orient3d(a, b, cc, d);
            if (s == 0) continue;
            if (orient3d(p, b, cc, d) * s < 0 || orient3d(a, p, cc, d) * s < 0 || orient3d(a, b, p, d) * s < 0 ||
                orient3d(a, b, cc, p) * s < 0) {
                continue;
            }
        }
        double sum = 0;
        for (double& x : w) {
            x = std::max(x, 0.0);
            sum += x;
        }
        if (!(sum > 0)) continue;
        for (double& x : w) x /= sum;
        out.tet = t;
        out.weights = w;
        return out;
    }
    return out;
}

SurfaceLocator::SurfaceLocator(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles)
    : points_(points), triangles_(triangles), boxes_(triangle_boxes(points, triangles)), grid_(boxes_) {}

SurfacePoint SurfaceLocator::nearest(const Vec3& p) const {
    SurfacePoint best;
    if (grid_.empty()) return best;
    double best_sq = std::numeric_limits<double>::infinity();
    const auto c = grid_.cell_of(p);
    const auto n = grid_.dims();
    const double h = grid_.cell_size();
    const std::int64_t max_ring = std::max({n[0], n[1], n[2]});
    const auto visit = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
        for (const std::uint32_t* it = grid_.cell_begin(i, j, k); it != grid_.cell_end(i, j, k); ++it) {
            if (box_squared_distance(boxes_[*it], p) >= best_sq) continue;
            const Triangle& t = triangles_[*it];
            const TrianglePoint q = closest_point_on_triangle(p, points_[t[0]], points_[t[1]], points_[t[2]]);
            if (q.squared_distance < best_sq) {
                best_sq = q.squared_distance;
                best.triangle = *it;
                best.point = q;
                best.found = true;
            }
        }
    };
    for (std::int64_t r = 0; r <= max_ring; ++r) {
        // The shell of cells at Chebyshev distance r from c, clipped to the grid.
        const std::int64_t k0 = std::max<std::int64_t>(0, c[2] - r), k1 = std::min(n[2] - 1, c[2] + r);
        const std::int64_t j0 = std::max<std::int64_t>(0, c[1] - r), j1 = std::min(n[1] - 1, c[1] + r);
        const std::int64_t i0 = std::max<std::int64_t>(0, c[0] - r), i1 = std::min(n[0] - 1, c[0] + r);
        for (std::int64_t k = k0; k <= k1; ++k)
            for (std::int64_t j = j0; j <= j1; ++j) {
                const bool face = std::abs(k - c[2]) == r || std::abs(j - c[1]) == r;
                if (face) {
                    for (std::int64_t i = i0; i <= i1; ++i) visit(i, j, k);
                } else {
                    if (c[0] - r >= 0) visit(c[0] - r, j, k);
                    if (r > 0 && c[0] + r < n[0]) visit(c[0] + r, j, k);
                }
            }
        // Every triangle not seen yet lies only in cells of ring r + 1 or beyond, at least
        // r * h away from p (also when p is outside the grid and c is clamped).
        const double reach = static_cast<double>(r) * h;
        if (best.found && best_sq <= reach * reach) break;
    }
    return best;
}

}  // namespace ptet::quality
