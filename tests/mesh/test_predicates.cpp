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
