#pragma once
// Exact geometric predicates (CGAL's filtered kernel: exact signs at floating-point speed in
// all but near-degenerate cases). Every validity decision in ptet goes through these. The
// intersection tests settle the common cases by plane sides, and points of one plane in 2D on
// a coordinate plane (taking two of three coordinates is exact), before CGAL's general tests.
#include "mesh/tet_mesh.h"
#include "mesh/topology.h"

namespace ptet {

// Sign of det[b-a, c-a, d-a]: +1 positive tet, 0 flat, -1 inverted.
int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d);

// Closed segment against closed triangle.
bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c);
// Closed triangle against closed triangle.
bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                         const Vec3& b2);

// Whether two triangles of one surface meet anywhere other than the vertices and edge they
// share by id: the definition of a surface self-intersection. Identical triangles count.
bool surface_triangles_cross(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b);

}  // namespace ptet
