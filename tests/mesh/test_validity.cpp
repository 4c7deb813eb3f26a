#include "mesh/surface_intersections.h"
#include "mesh/validity.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace ptet;

TEST_CASE("a clean mesh is valid", "[mesh][validity]") {
    const auto report = check_validity(test::cube_of_tets(3));
    CHECK(report.valid());
    CHECK(report.boundary_faces == 6 * 9 * 2);
}

TEST_CASE("each validity problem is counted", "[mesh][validity]") {
    SECTION("inverted tet") {
        TetMesh m = test::single_tet();
        std::swap(m.tets[0][0], m.tets[0][1]);
        CHECK(check_validity(m).nonpositive_tets == 1);
    }
    SECTION("flat tet") {
        TetMesh m = test::single_tet();
        m.points[3] = {0.2, 0.2, 0};
        CHECK(check_validity(m).nonpositive_tets == 1);
    }
    SECTION("non-finite point") {
        TetMesh m = test::single_tet();
        m.points[1][2] = std::numeric_limits<double>::quiet_NaN();
        const auto r = check_validity(m);
        CHECK(r.non_finite_points == 1);
        CHECK_FALSE(r.valid());
    }
    SECTION("duplicate tet") {
        TetMesh m = test::single_tet();
        m.tets.push_back({1, 2, 0, 3});
        CHECK(check_validity(m).duplicate_tets == 1);
    }
    SECTION("unused vertex") {
        TetMesh m = test::single_tet();
        m.points.push_back({5, 5, 5});
        const auto r = check_validity(m);
        CHECK(r.unused_vertices == 1);
        REQUIRE(r.problems.size() == 1);
        CHECK(r.problems[0].examples == std::vector<std::int64_t>{4});
    }
    SECTION("id out of range") {
        TetMesh m = test::single_tet();
        m.tets[0][2] = 9;
        CHECK(check_validity(m).ids_out_of_range == 1);
    }
    SECTION("face in three tets") {
        TetMesh m;
        m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {0.2, 0.2, 2}};
        m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}};
        CHECK(check_validity(m).nonmanifold_faces == 1);
    }
    SECTION("tagged triangle that is no face of a tet") {
        TetMesh m = test::single_tet();
        m.points.push_back({1, 1, 1});
        m.tets.push_back({1, 2, 3, 4});  // positive: (1,1,1) lies beyond the face 1 2 3
        m.triangles.corners = {{0, 2, 1}, {1, 2, 3}, {0, 1, 4}};  // a boundary face, the shared face, neither
        m.triangles.tags = {1, 2, 3};
        const auto r = check_validity(m);
        CHECK(r.stray_triangles == 1);
        REQUIRE(r.problems.size() == 1);
        CHECK(r.problems[0].what == std::string("tagged triangles that are no face of a tet"));
        CHECK(r.problems[0].examples == std::vector<std::int64_t>{2});
    }
    SECTION("boundary self-intersection") {
        // Two separate tets, one poking through the other's face.
        TetMesh m = test::single_tet();
        m.points.insert(m.points.end(), {{0.2, 0.2, -0.5}, {0.3, 0.2, 0.5}, {0.2, 0.3, 0.5}, {0.2, 0.2, 0.6}});
        m.tets.push_back({4, 5, 6, 7});
        CHECK(check_validity(m).boundary_self_intersections > 0);
    }
}

TEST_CASE("a seam of coincident vertices is a contact, not a self-intersection", "[mesh][validity]") {
    // Two unit cubes side by side, numbered separately: the common side is a seam whose two
    // copies, one per cube, lie exactly on each other.
    TetMesh left = test::cube_of_tets(1);
    TetMesh right = test::cube_of_tets(1);
    TetMesh m = left;
    const auto offset = static_cast<VertexId>(m.points.size());
    for (auto p : right.points) {
        // Mirror in x (x -> 2 - x): the copy's side x = 1 lands on the first cube's.
        m.points.push_back({2.0 - p[0], p[1], p[2]});
    }
    for (Tet t : right.tets) {
        std::swap(t[2], t[3]);  // mirroring flips the orientation back to positive
        m.tets.push_back({t[0] + offset, t[1] + offset, t[2] + offset, t[3] + offset});
    }
    m.point_fields.clear();
    const auto report = check_validity(m);
    CHECK(report.nonpositive_tets == 0);
    CHECK(report.boundary_self_intersections == 0);
    CHECK(report.boundary_seam_contacts > 0);
    CHECK(report.valid());

    // The same overlap made by one surface numbering its own vertices is a real fold.
    std::vector<Vec3> points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.6, 0.6, 0}};
    CHECK(surface_self_intersections(points, {{0, 1, 2}, {1, 3, 0}}).size() == 1);
}
