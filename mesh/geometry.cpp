#include "mesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ptet {

double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return dot(cross(b - a, c - a), d - a) / 6.0;
}

double signed_volume(const TetMesh& mesh, TetId t) {
    const auto& v = mesh.tets[t];
    return signed_volume(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]);
}

double sum_squared_edges(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    return squared_distance(a, b) + squared_distance(a, c) + squared_distance(a, d) +
           squared_distance(b, c) + squared_distance(b, d) + squared_distance(c, d);
}

double relative_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const double mean_sq = sum_squared_edges(a, b, c, d) / 6.0;
    if (!(mean_sq > 0)) return 0.0;
    const double l_rms = std::sqrt(mean_sq);
    return 6.0 * std::sqrt(2.0) * signed_volume(a, b, c, d) / (l_rms * l_rms * l_rms);
}

std::array<double, 6> dihedral_angles_deg(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    const Vec3 p[4] = {a, b, c, d};
    // Outward face normals: face i is opposite corner i.
    Vec3 n[4];
    const int faces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
    for (int i = 0; i < 4; ++i) n[i] = triangle_normal(p[faces[i][0]], p[faces[i][1]], p[faces[i][2]]);
    const int edges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    std::array<double, 6> angles{};
    for (int e = 0; e < 6; ++e) {
        // The edge (i, j) lies on the two faces opposite the other two corners.
        int other[2], k = 0;
        for (int q = 0; q < 4; ++q) {
            if (q != edges[e][0] && q != edges[e][1]) other[k++] = q;
        }
        const Vec3& n1 = n[other[0]];
        const Vec3& n2 = n[other[1]];
        const double len = norm(n1) * norm(n2);
        if (!(len > 0)) {
            angles[e] = 0.0;
            continue;
        }
        const double cosine = std::clamp(-dot(n1, n2) / len, -1.0, 1.0);
        angles[e] = std::acos(cosine) * 180.0 / M_PI;
    }
    return angles;
}

double Box::diagonal() const { return norm(hi - lo); }

Box bounding_box(const std::vector<Vec3>& points) {
    Box box;
    if (points.empty()) return box;
    box.lo = box.hi = points[0];
    for (const auto& p : points) box.include(p);
    return box;
}

double point_triangle_squared_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    // Region classification on the triangle's plane (Voronoi regions of vertices and edges).
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot(ab, ap), d2 = dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return dot(ap, ap);
    const Vec3 bp = p - b;
    const double d3 = dot(ab, bp), d4 = dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return dot(bp, bp);
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        const double v = d1 / (d1 - d3);
        return squared_distance(p, a + v * ab);
    }
    const Vec3 cp = p - c;
    const double d5 = dot(ab, cp), d6 = dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return dot(cp, cp);
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        const double w = d2 / (d2 - d6);
        return squared_distance(p, a + w * ac);
    }
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
        return squared_distance(p, b + w * (c - b));
    }
    const double denom = va + vb + vc;
    if (!(std::abs(denom) > 0)) {
        // Degenerate triangle: the nearest of its three edges' endpoints is close enough.
        return std::min({dot(ap, ap), dot(bp, bp), dot(cp, cp)});
    }
    const double v = vb / denom, w = vc / denom;
    return squared_distance(p, a + v * ab + w * ac);
}

}  // namespace ptet
