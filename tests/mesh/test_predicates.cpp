#include "mesh/geometry.h"
#include "mesh/predicates.h"
#include "mesh/surface_intersections.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

using namespace ptet;

TEST_CASE("orient3d follows the VTK convention and is exact", "[mesh][predicates]") {
    CHECK(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}) == 1);
    CHECK(orient3d({0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}) == -1);
    CHECK(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 7, 0}) == 0);
    // Nearly flat: the naive determinant rounds to the wrong sign or zero here.
    const double e = 1e-18;
    CHECK(orient3d({0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, 0.5, e}) == 1);
    CHECK(orient3d({1e8, 1e8, 0}, {1e8 + 1, 1e8, 0}, {1e8, 1e8 + 1, 0}, {1e8 + 0.3, 1e8 + 0.3, -e}) == -1);
}

TEST_CASE("surface_triangles_cross ignores shared vertices and edges", "[mesh][predicates]") {
    std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.2, 0.2, -1}, {0.2, 0.2, 1},
                           {0.3, 0.3, 0}, {0, 0, 1}, {-0.5, 0.3, 0.5}};
    // Two triangles of a flat square share edge (1, 2): no crossing.
    CHECK_FALSE(surface_triangles_cross(p, {0, 1, 2}, {1, 3, 2}));
    // Folded onto each other across the shared edge: crossing.
    CHECK(surface_triangles_cross(p, {0, 1, 2}, {1, 6, 2}));
    // A triangle piercing another with no shared vertex.
    CHECK(surface_triangles_cross(p, {0, 1, 2}, {4, 5, 3}));
    // Sharing one vertex, meeting only there.
    CHECK_FALSE(surface_triangles_cross(p, {0, 1, 2}, {0, 7, 8}));
    CHECK(surface_triangles_cross(p, {0, 1, 2}, {0, 7, 4}));
    // Sharing one vertex and passing through the other triangle.
    CHECK(surface_triangles_cross(p, {0, 1, 2}, {1, 4, 5}));
    // The same triangle twice.
    CHECK(surface_triangles_cross(p, {0, 1, 2}, {2, 0, 1}));
}

TEST_CASE("grid search finds the same pairs as brute force", "[mesh][predicates]") {
    // A closed cube surface plus a triangle stabbing through one side.
    const TetMesh m = test::cube_of_tets(3);
    auto faces = boundary_faces(m.tets);
    std::vector<Triangle> triangles;
    for (const auto& f : faces) triangles.push_back(f.corners);
    std::vector<Vec3> points = m.points;
    const auto a = static_cast<VertexId>(points.size());
    points.push_back({0.4, 0.45, -0.5});
    points.push_back({0.5, 0.4, 0.5});
    points.push_back({0.45, 0.55, 0.4});
    triangles.push_back({a, a + 1, a + 2});
    const auto grid = surface_self_intersections(points, triangles);
    const auto brute = surface_self_intersections_brute_force(points, triangles);
    CHECK(grid == brute);
    CHECK(!grid.empty());
    triangles.pop_back();
    CHECK(surface_self_intersections(points, triangles).empty());
}

TEST_CASE("dihedral angles and relative volume of the regular tet", "[mesh][geometry]") {
    const Vec3 a{1, 1, 1}, b{1, -1, -1}, c{-1, 1, -1}, d{-1, -1, 1};
    const double s = orient3d(a, b, c, d) > 0 ? 1 : -1;
    const Vec3 dd = s > 0 ? d : c, cc = s > 0 ? c : d;
    CHECK(relative_volume(a, b, cc, dd) == Approx(1.0));
    for (double angle : dihedral_angles_deg(a, b, cc, dd)) CHECK(angle == Approx(70.528779).epsilon(1e-6));
    CHECK(point_triangle_squared_distance({0, 0, 1}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}) == Approx(1.0));
    CHECK(point_triangle_squared_distance({2, 0, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}) == Approx(1.0));
}

// The side-of-plane shortcuts in the intersection predicates must agree with CGAL's own tests,
// above all where they do not apply: points on a coarse grid make coplanar, collinear and
// touching configurations common.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <random>

TEST_CASE("intersection predicates agree with CGAL on degenerate-rich grid configurations", "[mesh][predicates]") {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    const auto pt = [](const Vec3& p) { return K::Point_3(p[0], p[1], p[2]); };
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> coord(0, 3);
    const auto random_point = [&] { return Vec3{double(coord(rng)), double(coord(rng)), double(coord(rng))}; };
    int segment_hits = 0, coplanar_segment_hits = 0, triangle_hits = 0, edge_pairs = 0, coplanar_edge_pairs = 0;
    int coplanar_triangle_pairs = 0, corner_crossings = 0;
    for (int i = 0; i < 20000; ++i) {
        Vec3 a = random_point(), b = random_point(), c = random_point();
        Vec3 p = random_point(), q = random_point(), r = random_point();
        if (i % 4 == 0) {
            // All six in the tilted plane z = x.
            for (Vec3* x : {&a, &b, &c, &p, &q, &r}) (*x)[2] = (*x)[0];
        }
        if (CGAL::collinear(pt(a), pt(b), pt(c))) continue;  // CGAL's triangles must be proper
        {
            const bool on = CGAL::coplanar(pt(a), pt(b), pt(c), pt(p)) && K::Triangle_3(pt(a), pt(b), pt(c)).has_on(pt(p));
            CHECK(segment_intersects_triangle(p, p, a, b, c) == on);
        }
        if (!(p == q)) {
            const bool expected = CGAL::do_intersect(K::Segment_3(pt(p), pt(q)), K::Triangle_3(pt(a), pt(b), pt(c)));
            CHECK(segment_intersects_triangle(p, q, a, b, c) == expected);
            segment_hits += expected;
            coplanar_segment_hits += expected && CGAL::coplanar(pt(a), pt(b), pt(c), pt(p)) && CGAL::coplanar(pt(a), pt(b), pt(c), pt(q));
        }
        if (!CGAL::collinear(pt(p), pt(q), pt(r))) {
            const bool expected = CGAL::do_intersect(K::Triangle_3(pt(a), pt(b), pt(c)), K::Triangle_3(pt(p), pt(q), pt(r)));
            CHECK(triangles_intersect(a, b, c, p, q, r) == expected);
            triangle_hits += expected;
            coplanar_triangle_pairs += CGAL::coplanar(pt(a), pt(b), pt(c), pt(p)) &&
                                       CGAL::coplanar(pt(a), pt(b), pt(c), pt(q)) && CGAL::coplanar(pt(a), pt(b), pt(c), pt(r));
            // Sharing edge (a, b) with corner r: they cross iff they overlap beyond that edge,
            // which for proper triangles means coplanar with r and c on one side of ab.
            if (!CGAL::collinear(pt(a), pt(b), pt(r))) {
                const std::vector<Vec3> points{a, b, c, r};
                const bool coplanar = CGAL::coplanar(pt(a), pt(b), pt(c), pt(r));
                const bool folded = coplanar && CGAL::coplanar_orientation(pt(a), pt(b), pt(c), pt(r)) == CGAL::POSITIVE;
                CHECK(surface_triangles_cross(points, {0, 1, 2}, {1, 0, 3}) == folded);
                ++edge_pairs;
                coplanar_edge_pairs += coplanar;
            }
            // Sharing corner a with free corners q, r: they cross iff one's opposite edge
            // touches the other triangle.
            if (!CGAL::collinear(pt(a), pt(q), pt(r))) {
                const std::vector<Vec3> points{a, b, c, q, r};
                const bool crossing =
                    CGAL::do_intersect(K::Segment_3(pt(b), pt(c)), K::Triangle_3(pt(a), pt(q), pt(r))) ||
                    CGAL::do_intersect(K::Segment_3(pt(q), pt(r)), K::Triangle_3(pt(a), pt(b), pt(c)));
                CHECK(surface_triangles_cross(points, {0, 1, 2}, {3, 0, 4}) == crossing);
                corner_crossings += crossing;
            }
        }
    }
    // The grid does produce both answers and the coplanar cases.
    CHECK(segment_hits > 1000);
    CHECK(coplanar_segment_hits > 300);
    CHECK(triangle_hits > 1000);
    CHECK(coplanar_triangle_pairs > 1000);
    CHECK(corner_crossings > 1000);
    CHECK(coplanar_edge_pairs > 500);
    CHECK(edge_pairs > coplanar_edge_pairs);
}
