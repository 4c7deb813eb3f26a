#include "mesh/predicates.h"

#include "mesh/geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <cmath>

namespace ptet {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;

Point to_point(const Vec3& p) { return Point(p[0], p[1], p[2]); }
}  // namespace

int orient3d(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
    // CGAL's orientation(p, q, r, s) is the sign of det[q-p, r-p, s-p].
    return static_cast<int>(CGAL::orientation(to_point(a), to_point(b), to_point(c), to_point(d)));
}

namespace {
using Point2 = Kernel::Point_2;

// Both points strictly on one side of the plane of (a, b, c): the common case, decided by one
// statically filtered orientation each. A degenerate triangle has no side (orientation 0).
bool strictly_one_side(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p, const Vec3& q) {
    const int op = orient3d(a, b, c, p);
    return op != 0 && op == orient3d(a, b, c, q);
}

// Points of one plane, dropped to the coordinate plane that drops `axis`: taking two of the
// three coordinates is exact, and 2D orientations of the projections are those in the plane
// (up to one sign for all of them) whenever the triangle projects to a proper triangle.
struct Projection {
    int u, v;
    Point2 operator()(const Vec3& p) const { return Point2(p[u], p[v]); }
};

Projection projection_for(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 n = cross(b - a, c - a);
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (std::abs(n[k]) > std::abs(n[axis])) axis = k;
    return {(axis + 1) % 3, (axis + 2) % 3};
}

// Closed 2D point in closed triangle of orientation `o` (+1 or -1).
bool inside_2d(const Point2& p, const Point2& a, const Point2& b, const Point2& c, int o) {
    return CGAL::orientation(a, b, p) * o >= 0 && CGAL::orientation(b, c, p) * o >= 0 &&
           CGAL::orientation(c, a, p) * o >= 0;
}

// Closed 2D segments pq and ab meet.
bool segments_meet_2d(const Point2& p, const Point2& q, const Point2& a, const Point2& b) {
    const int d1 = CGAL::orientation(p, q, a), d2 = CGAL::orientation(p, q, b);
    const int d3 = CGAL::orientation(a, b, p), d4 = CGAL::orientation(a, b, q);
    if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    // Collinear touching: an endpoint of one on the other (exact, the points are collinear).
    const auto on = [](const Point2& x, const Point2& y, const Point2& z) {  // z on segment xy
        return CGAL::collinear_are_ordered_along_line(x, z, y);
    };
    return (d1 == 0 && on(p, q, a)) || (d2 == 0 && on(p, q, b)) || (d3 == 0 && on(a, b, p)) || (d4 == 0 && on(a, b, q));
}

// Segment pq and triangle abc, all in one plane, with the triangle proper in `proj`: a point of
// the segment in the triangle means an endpoint inside or a crossing of an edge; both endpoints
// strictly outside one edge's line (the common case) means none.
bool coplanar_segment_meets_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c,
                                     const Projection& proj, int o) {
    const Point2 P = proj(p), Q = proj(q), A = proj(a), B = proj(b), C = proj(c);
    const Point2* corner[3] = {&A, &B, &C};
    int side_p[3], side_q[3];
    for (int e = 0; e < 3; ++e) {
        const Point2 &x = *corner[e], &y = *corner[(e + 1) % 3];
        side_p[e] = CGAL::orientation(x, y, P) * o;
        side_q[e] = CGAL::orientation(x, y, Q) * o;
        if (side_p[e] < 0 && side_q[e] < 0) return false;
    }
    const auto inside = [](const int* side) { return side[0] >= 0 && side[1] >= 0 && side[2] >= 0; };
    if (inside(side_p) || inside(side_q)) return true;
    return segments_meet_2d(P, Q, A, B) || segments_meet_2d(P, Q, B, C) || segments_meet_2d(P, Q, C, A);
}

// Two proper triangles of one plane: disjoint when one lies strictly outside an edge of the
// other (the common case); else they meet iff a corner lies in the other or two edges meet.
bool coplanar_triangles_meet(const Vec3 (&a)[3], const Vec3 (&b)[3], const Projection& proj, int oa, int ob) {
    const Point2 A[3] = {proj(a[0]), proj(a[1]), proj(a[2])}, B[3] = {proj(b[0]), proj(b[1]), proj(b[2])};
    const auto outside_an_edge = [](const Point2 (&t)[3], int o, const Point2 (&u)[3]) {
        for (int e = 0; e < 3; ++e) {
            const Point2 &x = t[e], &y = t[(e + 1) % 3];
            if (CGAL::orientation(x, y, u[0]) * o < 0 && CGAL::orientation(x, y, u[1]) * o < 0 &&
                CGAL::orientation(x, y, u[2]) * o < 0) {
                return true;
            }
        }
        return false;
    };
    if (outside_an_edge(A, oa, B) || outside_an_edge(B, ob, A)) return false;
    for (int i = 0; i < 3; ++i) {
        if (inside_2d(A[i], B[0], B[1], B[2], ob) || inside_2d(B[i], A[0], A[1], A[2], oa)) return true;
    }
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            if (segments_meet_2d(A[i], A[(i + 1) % 3], B[j], B[(j + 1) % 3])) return true;
    return false;
}
}  // namespace

bool segment_intersects_triangle(const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c) {
    const int op = orient3d(a, b, c, p), oq = orient3d(a, b, c, q);
    if (op != 0 && op == oq) return false;
    if (op == 0 || oq == 0) {
        // An endpoint in the plane: the test is in that plane (the whole segment when both are),
        // fast when the triangle projects to a proper one; degenerate triangles go on below.
        const Projection proj = projection_for(a, b, c);
        const int o = CGAL::orientation(proj(a), proj(b), proj(c));
        if (o != 0) {
            if (op == 0 && oq == 0) return coplanar_segment_meets_triangle(p, q, a, b, c, proj, o);
            return inside_2d(proj(op == 0 ? p : q), proj(a), proj(b), proj(c), o);
        }
    } else {
        // The ends strictly on either side: the segment meets the plane in one point, inside
        // the closed triangle iff the line pq passes no edge on opposite sides.
        const int x = orient3d(p, q, a, b), y = orient3d(p, q, b, c), z = orient3d(p, q, c, a);
        return !((x > 0 || y > 0 || z > 0) && (x < 0 || y < 0 || z < 0));
    }
    const Point pa = to_point(a), pb = to_point(b), pc = to_point(c);
    if (CGAL::collinear(pa, pb, pc)) {
        // A degenerate triangle is the union of its edges.
        const Kernel::Segment_3 s(to_point(p), to_point(q));
        return CGAL::do_intersect(s, Kernel::Segment_3(pa, pb)) ||
               CGAL::do_intersect(s, Kernel::Segment_3(pb, pc)) ||
               CGAL::do_intersect(s, Kernel::Segment_3(pa, pc));
    }
    if (p == q) {
        return CGAL::coplanar(pa, pb, pc, to_point(p)) &&
               Kernel::Triangle_3(pa, pb, pc).has_on(to_point(p));
    }
    return CGAL::do_intersect(Kernel::Segment_3(to_point(p), to_point(q)), Kernel::Triangle_3(pa, pb, pc));
}

bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                         const Vec3& b2) {
    const int s0 = orient3d(a0, a1, a2, b0), s1 = orient3d(a0, a1, a2, b1), s2 = orient3d(a0, a1, a2, b2);
    if (s0 != 0 && s0 == s1 && s1 == s2) return false;  // b strictly on one side of a's plane
    if (strictly_one_side(b0, b1, b2, a0, a1) && orient3d(b0, b1, b2, a2) == orient3d(b0, b1, b2, a0)) return false;
    if (s0 == 0 && s1 == 0 && s2 == 0) {
        // One plane (or a degenerate): in 2D when both project to proper triangles.
        const Projection proj = projection_for(a0, a1, a2);
        const int oa = CGAL::orientation(proj(a0), proj(a1), proj(a2));
        const int ob = CGAL::orientation(proj(b0), proj(b1), proj(b2));
        if (oa != 0 && ob != 0) return coplanar_triangles_meet({a0, a1, a2}, {b0, b1, b2}, proj, oa, ob);
    }
    const Point p0 = to_point(a0), p1 = to_point(a1), p2 = to_point(a2);
    const Point q0 = to_point(b0), q1 = to_point(b1), q2 = to_point(b2);
    if (CGAL::collinear(p0, p1, p2)) {
        return segment_intersects_triangle(a0, a1, b0, b1, b2) || segment_intersects_triangle(a1, a2, b0, b1, b2) ||
               segment_intersects_triangle(a0, a2, b0, b1, b2);
    }
    if (CGAL::collinear(q0, q1, q2)) {
        return segment_intersects_triangle(b0, b1, a0, a1, a2) || segment_intersects_triangle(b1, b2, a0, a1, a2) ||
               segment_intersects_triangle(b0, b2, a0, a1, a2);
    }
    return CGAL::do_intersect(Kernel::Triangle_3(p0, p1, p2), Kernel::Triangle_3(q0, q1, q2));
}

bool surface_triangles_cross(const std::vector<Vec3>& points, const Triangle& a, const Triangle& b) {
    // Shared corners by id.
    int shared = 0;
    int a_shared[3] = {0, 0, 0}, b_shared[3] = {0, 0, 0};
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) {
            if (a[i] == b[j]) {
                ++shared;
                a_shared[i] = 1;
                b_shared[j] = 1;
            }
        }
    }
    const auto P = [&](VertexId v) -> const Vec3& { return points[v]; };
    if (shared == 0) {
        return triangles_intersect(P(a[0]), P(a[1]), P(a[2]), P(b[0]), P(b[1]), P(b[2]));
    }
    if (shared >= 3) return true;  // the same triangle twice
    if (shared == 2) {
        // Sharing edge (p, q): they overlap only if coplanar with the free corners on the
        // same side of the edge (folded onto each other).
        int ia = 0, ib = 0;
        while (a_shared[ia]) ++ia;
        while (b_shared[ib]) ++ib;
        VertexId p = -1, q = -1;
        for (int i = 0; i < 3; ++i) {
            if (a_shared[i]) (p < 0 ? p : q) = a[i];
        }
        // Not coplanar (the common case, one filtered orientation): they meet only on the edge.
        if (orient3d(P(p), P(q), P(a[ia]), P(b[ib])) != 0) return false;
        const Point pp = to_point(P(p)), pq = to_point(P(q)), ra = to_point(P(a[ia])), rb = to_point(P(b[ib]));
        if (CGAL::collinear(pp, pq, ra) || CGAL::collinear(pp, pq, rb)) {
            // A degenerate triangle on the shared edge line: it overlaps the other iff its
            // free corner lies on the other triangle.
            return segment_intersects_triangle(P(a[ia]), P(a[ia]), P(b[0]), P(b[1]), P(b[2])) ||
                   segment_intersects_triangle(P(b[ib]), P(b[ib]), P(a[0]), P(a[1]), P(a[2]));
        }
        return CGAL::coplanar_orientation(pp, pq, ra, rb) == CGAL::POSITIVE;
    }
    // One shared corner: the triangles meet beyond it exactly when the edge opposite the shared
    // corner in one triangle touches the other triangle (the intersection is convex and
    // contains the shared corner, so it leaves through an opposite edge).
    int ia = 0, ib = 0;
    while (!a_shared[ia]) ++ia;
    while (!b_shared[ib]) ++ib;
    const VertexId a1 = a[(ia + 1) % 3], a2 = a[(ia + 2) % 3];
    const VertexId b1 = b[(ib + 1) % 3], b2 = b[(ib + 2) % 3];
    // Either triangle's free corners strictly on one side of the other's plane: it meets that
    // plane only at the shared corner, so nothing beyond it.
    const int oa1 = orient3d(P(b[0]), P(b[1]), P(b[2]), P(a1)), oa2 = orient3d(P(b[0]), P(b[1]), P(b[2]), P(a2));
    if (oa1 != 0 && oa1 == oa2) return false;
    const int ob1 = orient3d(P(a[0]), P(a[1]), P(a[2]), P(b1)), ob2 = orient3d(P(a[0]), P(a[1]), P(a[2]), P(b2));
    if (ob1 != 0 && ob1 == ob2) return false;
    if (oa1 == 0 && oa2 == 0 && ob1 == 0 && ob2 == 0) {
        // One plane (a flat stretch of boundary): both edge tests in 2D, one projection.
        const Projection proj = projection_for(P(a[0]), P(a[1]), P(a[2]));
        const int oa = CGAL::orientation(proj(P(a[0])), proj(P(a[1])), proj(P(a[2])));
        const int ob = CGAL::orientation(proj(P(b[0])), proj(P(b[1])), proj(P(b[2])));
        if (oa != 0 && ob != 0) {
            return coplanar_segment_meets_triangle(P(a1), P(a2), P(b[0]), P(b[1]), P(b[2]), proj, ob) ||
                   coplanar_segment_meets_triangle(P(b1), P(b2), P(a[0]), P(a[1]), P(a[2]), proj, oa);
        }
    }
    return segment_intersects_triangle(P(a1), P(a2), P(b[0]), P(b[1]), P(b[2])) ||
           segment_intersects_triangle(P(b1), P(b2), P(a[0]), P(a[1]), P(a[2]));
}

}  // namespace ptet
