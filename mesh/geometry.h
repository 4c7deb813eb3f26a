#pragma once
// Floating-point geometry of tets and triangles. Signs that decide validity come from the
// exact predicates in predicates.h; these are the measured quantities.
#include "mesh/tet_mesh.h"

#include <algorithm>
#include <array>

namespace ptet {

inline Vec3 operator-(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline Vec3 operator+(const Vec3& a, const Vec3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline Vec3 operator*(double s, const Vec3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3& a);
inline double squared_distance(const Vec3& a, const Vec3& b) { const Vec3 d = a - b; return dot(d, d); }

// det[b-a, c-a, d-a] / 6: positive for a positively oriented tet (see tet_mesh.h).
double signed_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);
double signed_volume(const TetMesh& mesh, TetId t);

// Sum of the six squared edge lengths.
double sum_squared_edges(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Volume relative to the tet's own size: 6*sqrt(2)*V / l_rms^3, with l_rms the root mean
// square edge length. 1 for the regular tet, 0 for a flat one, negative when inverted.
double relative_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// The six interior dihedral angles in degrees, at edges in kTetEdgeCorners order.
std::array<double, 6> dihedral_angles_deg(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Twice the area vector of triangle (a, b, c): its right-hand normal, length 2*area.
inline Vec3 triangle_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return cross(b - a, c - a); }

struct Box {
    Vec3 lo{0, 0, 0}, hi{0, 0, 0};
    double diagonal() const;
    // 0, 1 or 2: the axis of the longest side (the first of equal ones).
    int longest_axis() const {
        int axis = 0;
        for (int a = 1; a < 3; ++a)
            if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
        return axis;
    }
    // Grows to hold p.
    void include(const Vec3& p) {
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], p[k]);
            hi[k] = std::max(hi[k], p[k]);
        }
    }
};
Box bounding_box(const std::vector<Vec3>& points);

// Squared distance from p to the closed triangle (a, b, c).
double point_triangle_squared_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace ptet
