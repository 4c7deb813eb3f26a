// Every level the simplifier produces is a valid mesh homeomorphic to the input: no inverted
// tet, no face in more than two tets, no boundary self-intersection, Euler characteristic and
// number of boundary components unchanged. The levels are those an archive stores: the splits in
// batches (batch_collapses()), which checks that reordering them keeps every level valid.
#include "converters/converters.h"
#include "mesh/topology.h"
#include "tests/simplify/level_checks.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

using namespace ptet;

namespace {

// Checks the given levels; brute-force intersection search where the boundary is small.

void check_levels(const TetMesh& input, const SimplifyOptions& options, std::size_t samples,
                  std::size_t brute_force_faces) {
    const auto s = test::simplify_and_build(input, options);
    const test::Invariants expected = test::invariants(input);
    REQUIRE(s.result.stats.collapses > 0);
    const auto levels = samples == 0 ? [&] {
        std::vector<std::size_t> all;
        for (std::size_t l = 0; l <= s.progressive.finest_level(); ++l) all.push_back(l);
        return all;
    }()
                                     : test::sampled_levels(s.progressive, samples);
    for (std::size_t level : levels) {
        const TetMesh m = extract_level(s.progressive, level);
        const auto search = boundary_faces(m.tets).size() <= brute_force_faces ? test::Intersections::brute_force
                                                                               : test::Intersections::grid;
        INFO("level " << level << " of " << s.progressive.finest_level() << ", " << m.tets.size() << " tets");
        CHECK(test::level_problem(m, expected, search) == "");
    }
}

TetMesh fixture(const std::string& name) { return read_mesh(test::data_path(name)); }

}  // namespace

TEST_CASE("every level of the cube fixture is valid (brute-force intersections)", "[simplify][levels]") {
    SimplifyOptions o;
    o.keep_ratio = 0.0;  // as far as it goes
    check_levels(fixture("cube.vtu"), o, 0, 100000);
}

TEST_CASE("every level of a simplified tet grid is valid, every placement", "[simplify][levels]") {
    const TetMesh input = test::cube_of_tets(4);
    SimplifyOptions o;
    o.keep_ratio = 0.05;
    SECTION("endpoint") { check_levels(input, o, 0, 100000); }
    SECTION("midpoint") {
        o.placement = Placement::midpoint;
        check_levels(input, o, 0, 100000);
    }
    SECTION("fitted") {
        o.placement = Placement::fitted;
        check_levels(input, o, 0, 100000);
    }
    SECTION("quadric") {
        o.placement = Placement::quadric;
        check_levels(input, o, 0, 100000);
    }
    SECTION("midpoint with dents") {
        o.placement = Placement::midpoint;
        o.allow_dents = true;
        check_levels(input, o, 0, 100000);
    }
}

TEST_CASE("every level of the cylinder fixture is valid", "[simplify][levels]") {
    SimplifyOptions o;
    o.keep_ratio = 0.1;
    check_levels(fixture("cylinder.vtu"), o, 0, 0);      // every level, grid intersection search
    check_levels(fixture("cylinder.vtu"), o, 6, 100000);  // a few, brute force
}

TEST_CASE("sampled levels of the post and torus fixtures are valid", "[simplify][levels]") {
    SimplifyOptions o;
    o.keep_ratio = 0.1;
    // post.vtu has 88 duplicated vertices along a seam, where its boundary lies on itself (280
    // seam contacts, no crossing): its levels must not cross either.
    check_levels(fixture("post.vtu"), o, 10, 0);
    o.placement = Placement::fitted;
    check_levels(fixture("post.vtu"), o, 4, 0);
    o.placement = Placement::midpoint;
    check_levels(fixture("torus.vtu"), o, 6, 1200);
    o.placement = Placement::quadric;
    check_levels(fixture("torus.vtu"), o, 6, 1200);
    check_levels(fixture("post.vtu"), o, 4, 0);
}

TEST_CASE("sampled levels of the dinosaur fixture are valid", "[simplify][levels]") {
    SimplifyOptions o;
    o.keep_ratio = 0.5;
    check_levels(fixture("dinosaur.vtu"), o, 4, 0);
}
