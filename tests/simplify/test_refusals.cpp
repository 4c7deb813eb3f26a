// Each dynamic refusal on a configuration built so that the collapse must be refused; the test
// also shows, independently of the simplifier, what would go wrong if it were not.
#include "mesh/geometry.h"
#include "mesh/predicates.h"
#include "mesh/surface_intersections.h"
#include "mesh/topology.h"
#include "mesh/validity.h"
#include "simplify/simplify.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace ptet;

namespace {

// A "tent": base triangle p q r (vertices 0, 1, 2) with apex a (3) above it, and a second tet
// a q r b glued on the face a q r with b (4) beyond it. Collapsing a onto b keeps the one tet
// p q r b. Optionally a separate small tet (vertices 5..8) with its corner at `island`.
TetMesh tent(const Vec3& b, const Vec3* island = nullptr) {
    TetMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, b};
    const auto positive = [&](Tet t) {
        if (signed_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0) std::swap(t[2], t[3]);
        return t;
    };
    m.tets = {positive({0, 1, 2, 3}), positive({3, 1, 2, 4})};
    if (island) {
        const Vec3 e = *island;
        m.points.insert(m.points.end(), {e, e + Vec3{0.1, 0, 0}, e + Vec3{0, 0.1, 0}, e + Vec3{0, 0, 0.1}});
        m.tets.push_back({5, 6, 7, 8});
    }
    return m;
}

// The tets after collapsing `removed` onto `kept` without any test.
std::vector<Tet> collapsed(const TetMesh& m, VertexId removed, VertexId kept) {
    std::vector<Tet> out;
    for (Tet t : m.tets) {
        const bool r = std::count(t.begin(), t.end(), removed) > 0, k = std::count(t.begin(), t.end(), kept) > 0;
        if (r && k) continue;
        std::replace(t.begin(), t.end(), removed, kept);
        out.push_back(t);
    }
    return out;
}

SimplifyOptions smooth() {
    SimplifyOptions o;
    o.feature_angle_deg = 180;  // no corners: only the dynamic tests decide
    return o;
}

void require_valid_input(const TetMesh& m) {
    const ValidityReport report = check_validity(m);
    INFO((report.problems.empty() ? std::string() : report.problems[0].what));
    REQUIRE(report.valid());
}

}  // namespace

TEST_CASE("a collapse that passes every test", "[simplify][refusal]") {
    const TetMesh m = tent({-0.45, 0.68, 1.74});
    require_valid_input(m);
    CHECK_FALSE(check_collapse(m, 3, 4, smooth()));
}

TEST_CASE("link condition: a collapse that would pinch is refused", "[simplify][refusal]") {
    SECTION("one tet: any edge collapse destroys the volume") {
        const TetMesh tet = test::single_tet();
        CHECK(check_collapse(tet, 0, 1, smooth()) == Refusal::link_condition);
    }
    SECTION("two tets on a face: the shared face's edge would flatten both") {
        TetMesh m;
        m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.3, 0.3, 1}, {0.3, 0.3, -1}};
        m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}};
        require_valid_input(m);
        CHECK(check_collapse(m, 0, 1, smooth()) == Refusal::link_condition);
    }
    SECTION("a ring of tets around a hole: collapsing across the hole would close it") {
        // Two grid cubes side by side with the middle removed from a 3x1x1 bar? Simpler: a
        // solid torus of three triangular prisms; the short edge across the ring pinches it.
        TetMesh m;
        // Three triangles (0,1,2), (3,4,5), (6,7,8) around the z axis, each lifted to a prism
        // joined to the next one: a triangulated solid torus.
        const double angles[3] = {0.0, 2.0943951, 4.1887902};
        for (double a : angles) {
            const Vec3 c{3 * std::cos(a), 3 * std::sin(a), 0};
            const Vec3 radial{std::cos(a), std::sin(a), 0};
            m.points.push_back(c + Vec3{0, 0, 1});
            m.points.push_back(c + radial);
            m.points.push_back(c - radial);
        }
        for (int s = 0; s < 3; ++s) {
            const VertexId a0 = 3 * s, a1 = 3 * s + 1, a2 = 3 * s + 2;
            const VertexId b0 = 3 * ((s + 1) % 3), b1 = b0 + 1, b2 = b0 + 2;
            for (Tet t : {Tet{a0, a1, a2, b0}, Tet{a1, a2, b0, b1}, Tet{a2, b0, b1, b2}}) {
                if (signed_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) < 0) std::swap(t[2], t[3]);
                m.tets.push_back(t);
            }
        }
        REQUIRE(euler_characteristic(m.tets) == 0);  // a solid torus
        // Some collapse must be refused by the link condition: the ring has only three
        // segments, so each edge along it closes a short cycle around the hole.
        const SimplifyOptions o = smooth();
        int link_refusals = 0;
        for (const Edge& e : unique_edges(m.tets)) {
            if (check_collapse(m, e[0], e[1], o) == Refusal::link_condition) ++link_refusals;
        }
        CHECK(link_refusals > 0);
        // And a full simplification keeps it a torus.
        SimplifyOptions all = o;
        all.keep_ratio = 0;
        const auto r = simplify(m, all);
        CHECK(euler_characteristic(r.final_tets) == 0);
    }
}

TEST_CASE("inversion: a collapse that would fold a tet is refused", "[simplify][refusal]") {
    // b below the base plane: p q r b comes out inside out.
    const TetMesh m = tent({2.0, 1.7, -1.5});
    require_valid_input(m);
    CHECK(check_collapse(m, 3, 4, smooth()) == Refusal::inverted_tet);
    const auto after = collapsed(m, 3, 4);
    CHECK(std::any_of(after.begin(), after.end(), [&](const Tet& t) {
        return orient3d(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]) <= 0;
    }));
}

TEST_CASE("flatness: a collapse that would leave a sliver is refused", "[simplify][refusal]") {
    // b just above the base plane: p q r b is positive but nearly flat.
    const TetMesh m = tent({1.25, 1.75, 0.001});
    require_valid_input(m);
    CHECK(check_collapse(m, 3, 4, smooth()) == Refusal::flat_tet);
    const auto after = collapsed(m, 3, 4);
    for (const Tet& t : after) {
        const auto& P = m.points;
        CHECK(orient3d(P[t[0]], P[t[1]], P[t[2]], P[t[3]]) > 0);
        CHECK(relative_volume(P[t[0]], P[t[1]], P[t[2]], P[t[3]]) < smooth().min_relative_volume);
    }
    // With no threshold it goes through.
    SimplifyOptions o = smooth();
    o.min_relative_volume = 0;
    CHECK_FALSE(check_collapse(m, 3, 4, o));
}

TEST_CASE("boundary flip: a collapse that would turn a boundary triangle over is refused", "[simplify][refusal]") {
    const TetMesh m = tent({1.8, -0.7, 0.065});
    require_valid_input(m);
    SimplifyOptions o = smooth();
    o.min_relative_volume = 0;  // let the tets pass, so that the boundary test decides
    CHECK(check_collapse(m, 3, 4, o) == Refusal::boundary_flip);
    // Triangle p a r (outward) becomes p b r with its normal reversed.
    const auto& P = m.points;
    const auto before = boundary_faces(m.tets), after = boundary_faces(collapsed(m, 3, 4));
    bool reversed = false;
    for (const auto& f : before) {
        if (std::count(f.corners.begin(), f.corners.end(), 3) != 1 || std::count(f.corners.begin(), f.corners.end(), 4)) continue;
        Triangle g = f.corners;
        std::replace(g.begin(), g.end(), 3, 4);
        const Vec3 n0 = triangle_normal(P[f.corners[0]], P[f.corners[1]], P[f.corners[2]]);
        const Vec3 n1 = triangle_normal(P[g[0]], P[g[1]], P[g[2]]);
        if (dot(n0, n1) <= 0) reversed = true;
    }
    CHECK(reversed);
    CHECK(after.size() == 4);
}

TEST_CASE("intersection: a collapse that would push the boundary through itself is refused", "[simplify][refusal]") {
    // A separate small tet sits where the new boundary of p q r b would pass.
    const Vec3 island{0.218, 0.327, 0.274};
    const TetMesh m = tent({1.0, 1.45, 1.6}, &island);
    require_valid_input(m);
    CHECK(check_collapse(m, 3, 4, smooth()) == Refusal::boundary_intersection);
    std::vector<Triangle> triangles;
    for (const auto& f : boundary_faces(collapsed(m, 3, 4))) triangles.push_back(f.corners);
    CHECK_FALSE(surface_self_intersections_brute_force(m.points, triangles).empty());
    // Without the island the same collapse is fine.
    CHECK_FALSE(check_collapse(tent({1.0, 1.45, 1.6}), 3, 4, smooth()));
}

TEST_CASE("refusals are counted and the stop reason reported", "[simplify][refusal]") {
    SimplifyOptions o;
    o.keep_ratio = 0;
    const auto r = simplify(test::cube_of_tets(4), o);
    CHECK(r.stats.stop == StopReason::no_legal_collapse);
    // Static refusals count the input edges no direction of which is allowed.
    CHECK(r.stats.refusals[static_cast<int>(Refusal::interior_edge_between_boundary_vertices)] > 0);
    std::uint64_t dynamic = 0;
    for (Refusal x : {Refusal::link_condition, Refusal::inverted_tet, Refusal::flat_tet, Refusal::boundary_flip,
                      Refusal::boundary_intersection}) {
        dynamic += r.stats.refusals[static_cast<int>(x)];
    }
    CHECK(dynamic > 0);
    CHECK(std::string(refusal_name(Refusal::link_condition)) == "link_condition");

    o.keep_ratio = 0.5;
    const auto half = simplify(test::cube_of_tets(3), o);
    CHECK(half.stats.stop == StopReason::target_reached);
    CHECK(half.stats.tets_end <= 81);  // half of 162
    CHECK(half.stats.tets_end == static_cast<std::int64_t>(half.final_tets.size()));
}
