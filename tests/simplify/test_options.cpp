// Options, their checks, and the `ptet simplify` command line.
#include "converters/converters.h"
#include "mesh/validity.h"
#include "simplify/simplify.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include "common/error.h"

using namespace ptet;

TEST_CASE("targets: a tet count or a fraction of tets to keep", "[simplify][options]") {
    const TetMesh input = test::cube_of_tets(4);  // 384 tets
    SimplifyOptions o;
    o.target_tets = 200;
    CHECK(simplify(input, o).stats.tets_end <= 200);
    o.target_tets = -1;
    o.keep_ratio = 0.25;
    const auto r = simplify(input, o);
    CHECK(r.stats.tets_target == 96);
    CHECK(r.stats.tets_end <= 96);
    o.keep_ratio = 1.0;
    CHECK(simplify(input, o).stats.collapses == 0);
}

TEST_CASE("bad options are errors, not crashes", "[simplify][options]") {
    const TetMesh input = test::cube_of_tets(2);
    SimplifyOptions o;
    o.fields = {"no_such_field"};
    CHECK_THROWS_AS(simplify(input, o), Error);
    o = {};
    o.keep_ratio = 1.5;
    CHECK_THROWS_AS(simplify(input, o), Error);
    o = {};
    o.w_vol = -1;
    CHECK_THROWS_AS(simplify(input, o), Error);
}

TEST_CASE("the field gradient term steers collapses away from steep fields", "[simplify][options]") {
    // A field with a jump across x = 0.5: with a strong gradient weight, the jump survives
    // (vertices on both sides of it stay), so the coarse mesh keeps vertices next to it.
    TetMesh input = test::cube_of_tets(6);
    input.point_fields[0].values.clear();
    for (const auto& p : input.points) input.point_fields[0].values.push_back(p[0] < 0.5 ? 0.0 : 1.0);
    SimplifyOptions o;
    o.keep_ratio = 0.3;
    o.w_grad = 100;
    const auto r = simplify(input, o);
    for (const auto& c : r.sequence.collapses) {
        // No vertex is collapsed across the jump while cheaper collapses remain.
        const bool across = (input.points[c.removed][0] < 0.5) != (input.points[c.kept][0] < 0.5);
        CHECK_FALSE(across);
    }
}

TEST_CASE("ptet simplify writes a valid coarse mesh with its fields", "[simplify][cli]") {
    test::ScratchDir dir("simplify_cli");
    const std::string out = dir.file("cylinder_coarse.vtu");
    const auto run = test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", out, "--ratio", "0.5", "--stats"});
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    CHECK(run.out.find("link_condition") != std::string::npos);
    CHECK(run.out.find("stopped: target reached") != std::string::npos);
    const TetMesh coarse = read_mesh(out);
    const TetMesh input = read_mesh(test::data_path("cylinder.vtu"));
    CHECK(coarse.tets.size() <= input.tets.size() / 2 + 1);
    CHECK(coarse.point_fields.size() == input.point_fields.size());
    CHECK(check_validity(coarse).valid());

    SECTION("usage errors exit with 2") {
        CHECK(test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", out}).exit_code == 2);
        CHECK(test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", out, "--ratio", "2"}).exit_code == 2);
        CHECK(test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", out, "--tets", "5", "--ratio", "0.1"})
                  .exit_code == 2);
    }
    SECTION("bad input exits with 1 and names the problem") {
        const auto bad = test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", out, "--ratio", "0.5",
                                         "--field", "nope"});
        CHECK(bad.exit_code == 1);
        CHECK(bad.err.find("nope") != std::string::npos);
        CHECK(test::run_ptet({"simplify", dir.file("missing.vtu"), "-o", out, "--ratio", "0.5"}).exit_code == 1);
        CHECK(test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", dir.file("x.unknown"), "--ratio", "0.5"})
                  .exit_code == 1);
    }
    SECTION("midpoint placement and quiet") {
        const auto mid = test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", out, "--ratio", "0.3",
                                         "--placement", "midpoint", "--quiet"});
        CHECK(mid.exit_code == 0);
        CHECK(mid.err.empty());
        CHECK(check_validity(read_mesh(out)).valid());
        const auto fitted = test::run_ptet({"simplify", test::data_path("post.vtu"), "-o", out, "--ratio", "0.3",
                                            "--placement", "fitted", "--w-field", "10", "--quiet"});
        CHECK(fitted.exit_code == 0);
        CHECK(check_validity(read_mesh(out)).valid());
    }
}

#include "simplify/spatial_order.h"

#include <algorithm>
#include <numeric>

TEST_CASE("the spatial order is a permutation and the results stay in input ids", "[simplify][options]") {
    TetMesh input = test::cube_of_tets(3);
    // Scramble the vertex numbering, as mesh generators do.
    std::vector<VertexId> scramble(input.points.size());
    std::iota(scramble.begin(), scramble.end(), 0);
    std::reverse(scramble.begin(), scramble.end());
    TetMesh scrambled = input;
    for (std::size_t i = 0; i < scramble.size(); ++i) {
        scrambled.points[scramble[i]] = input.points[i];
        scrambled.point_fields[0].values[scramble[i]] = input.point_fields[0].values[i];
    }
    for (auto& t : scrambled.tets)
        for (auto& v : t) v = scramble[v];
    const SpatialOrder order = spatial_order(scrambled);
    std::vector<VertexId> sorted_vertices = order.input_vertex;
    std::sort(sorted_vertices.begin(), sorted_vertices.end());
    std::vector<VertexId> identity(scrambled.points.size());
    std::iota(identity.begin(), identity.end(), 0);
    CHECK(sorted_vertices == identity);
    CHECK(order.input_tet.size() == scrambled.tets.size());
    // Same geometry, different numbering: the same collapses up to the renumbering.
    SimplifyOptions o;
    o.keep_ratio = 0.3;
    const auto a = simplify(input, o), b = simplify(scrambled, o);
    REQUIRE(a.sequence.collapses.size() == b.sequence.collapses.size());
    for (std::size_t i = 0; i < a.sequence.collapses.size(); ++i) {
        CHECK(scramble[a.sequence.collapses[i].removed] == b.sequence.collapses[i].removed);
        CHECK(scramble[a.sequence.collapses[i].kept] == b.sequence.collapses[i].kept);
    }
    CHECK(std::is_sorted(b.final_tet_ids.begin(), b.final_tet_ids.end()));
    CHECK(identical(restore_input(build_progressive(scrambled, b.sequence)), scrambled));
}
