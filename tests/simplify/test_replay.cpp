// The records: replaying every vsplit gives back the input exactly, and replaying a prefix
// gives the mesh the simplifier held when it had done that many collapses.
#include "converters/converters.h"
#include "mesh/topology.h"
#include "mesh/validity.h"
#include "tests/simplify/level_checks.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace ptet;

namespace {

std::vector<Tet> sorted(std::vector<Tet> tets) {
    std::sort(tets.begin(), tets.end());
    return tets;
}

void check_prefix(const TetMesh& input, SimplifyOptions o) {
    const auto full = test::simplify_and_build(input, o, test::SplitOrder::performed);
    const std::size_t k = full.result.sequence.collapses.size();
    REQUIRE(k > 4);
    for (std::size_t done : {k / 4, k / 2, k - 1}) {
        const std::size_t level = k - done;
        o.target_tets = full.progressive.tets_at(level);
        const SimplifyResult partial = simplify(input, o);
        INFO("stopped after " << done << " of " << k << " collapses");
        REQUIRE(partial.sequence.collapses.size() == done);
        CHECK(std::equal(partial.sequence.collapses.begin(), partial.sequence.collapses.end(),
                         full.result.sequence.collapses.begin(),
                         [](const Collapse& x, const Collapse& y) { return x.removed == y.removed && x.kept == y.kept; }));
        CHECK(sorted(partial.final_tets) == test::level_tets_in_input_ids(full.progressive, level));
    }
}

// Every value of the first point field of `level` lies within the input's range of it.
void check_values_within_input_range(const TetMesh& input, const TetMesh& level) {
    const auto& f = input.point_fields[0].values;
    const double lo = *std::min_element(f.begin(), f.end()), hi = *std::max_element(f.begin(), f.end());
    for (const double value : level.point_fields[0].values) {
        CHECK(value >= lo);
        CHECK(value <= hi);
    }
}

}  // namespace

TEST_CASE("replaying all vsplits restores the input bit for bit", "[simplify][replay]") {
    const TetMesh post = read_mesh(test::data_path("post.vtu"));
    const TetMesh grid = test::cube_of_tets(4);
    for (const Placement placement :
         {Placement::endpoint, Placement::midpoint, Placement::fitted, Placement::quadric}) {
        for (const TetMesh* input : {&post, &grid}) {
            SimplifyOptions o;
            o.keep_ratio = 0.1;
            o.placement = placement;
            const auto s = test::simplify_and_build(*input, o);
            INFO("placement " << int(placement));
            CHECK(test::level_tets_in_input_ids(s.progressive, s.progressive.finest_level()) == sorted(input->tets));
            CHECK(first_difference(restore_input(s.progressive), *input) == "");
        }
    }
}

TEST_CASE("a replayed prefix equals the simplifier's own mesh at that point", "[simplify][replay]") {
    SimplifyOptions o;
    o.keep_ratio = 0.1;
    SECTION("endpoint, field-driven") { check_prefix(read_mesh(test::data_path("post.vtu")), o); }
    SECTION("midpoint") {
        o.placement = Placement::midpoint;
        check_prefix(test::cube_of_tets(4), o);
    }
    SECTION("fitted") {
        o.placement = Placement::fitted;
        check_prefix(read_mesh(test::data_path("post.vtu")), o);
    }
    SECTION("quadric") {
        o.placement = Placement::quadric;
        check_prefix(read_mesh(test::data_path("post.vtu")), o);
    }
}

TEST_CASE("the coarse level's geometry is the simplifier's", "[simplify][replay]") {
    // Midpoint placement moves vertices: the level's coordinates must be the ones the
    // simplifier tested, which the valid levels of test_levels.cpp rely on.
    SimplifyOptions o;
    o.keep_ratio = 0.2;
    o.placement = Placement::midpoint;
    const TetMesh input = test::cube_of_tets(3);
    const auto s = test::simplify_and_build(input, o);
    const TetMesh base = extract_level(s.progressive, 0);
    CHECK(static_cast<std::int64_t>(base.tets.size()) == s.result.stats.tets_end);
    CHECK(s.result.sequence.kept_values.size() == s.result.sequence.collapses.size() * vertex_value_size(input));
    // Endpoint placement keeps every level's vertices at their input coordinates and values.
    o.placement = Placement::endpoint;
    const auto e = test::simplify_and_build(input, o);
    const TetMesh coarse = extract_level(e.progressive, 0);
    for (std::size_t i = 0; i < coarse.points.size(); ++i) {
        CHECK(coarse.points[i] == input.points[e.progressive.input_vertex[i]]);
        CHECK(coarse.point_fields[0].values[i] == input.point_fields[0].values[e.progressive.input_vertex[i]]);
    }
}

TEST_CASE("fitted placement keeps coordinates and fits values within the input's range", "[simplify][replay]") {
    SimplifyOptions o;
    o.keep_ratio = 0.2;
    o.placement = Placement::fitted;
    const TetMesh input = test::cube_of_tets(4);
    const auto s = test::simplify_and_build(input, o);
    const TetMesh coarse = extract_level(s.progressive, 0);
    check_values_within_input_range(input, coarse);
    std::size_t changed = 0;
    for (std::size_t i = 0; i < coarse.points.size(); ++i) {
        const VertexId v = s.progressive.input_vertex[i];
        CHECK(coarse.points[i] == input.points[v]);
        if (coarse.point_fields[0].values[i] != input.point_fields[0].values[v]) ++changed;
    }
    CHECK(changed > 0);  // the field (x + 2y^2 + 3z) is curved in y: some values are refitted
}

TEST_CASE("quadric placement moves interior kept vertices along their edges, values within the input's range",
          "[simplify][replay]") {
    SimplifyOptions o;
    o.keep_ratio = 0.2;
    o.placement = Placement::quadric;
    TetMesh input = test::cube_of_tets(4);
    // A field curved across the grid's diagonal, so that the best place of a kept vertex is
    // often between an edge's ends.
    for (std::size_t v = 0; v < input.points.size(); ++v) {
        const Vec3& p = input.points[v];
        input.point_fields[0].values[v] = std::tanh(6 * (p[0] + p[1] + p[2] - 1.5));
    }
    const auto s = test::simplify_and_build(input, o);
    const TetMesh coarse = extract_level(s.progressive, 0);
    check_values_within_input_range(input, coarse);
    std::size_t moved = 0;
    for (std::size_t i = 0; i < coarse.points.size(); ++i) {
        if (coarse.points[i] != input.points[s.progressive.input_vertex[i]]) ++moved;
    }
    CHECK(moved > 0);
    CHECK(check_validity(coarse).valid());
    CHECK(first_difference(restore_input(s.progressive), input) == "");
    // Only interior vertices move: every level's boundary sits on input vertices where they were.
    for (const std::size_t level : {std::size_t{0}, s.progressive.splits() / 2}) {
        const TetMesh m = extract_level(s.progressive, level);
        const auto on_boundary = boundary_vertex_flags(boundary_faces(m.tets), m.points.size());
        std::size_t boundary_moved = 0;
        for (std::size_t i = 0; i < m.points.size(); ++i) {
            if (on_boundary[i] && m.points[i] != input.points[s.progressive.input_vertex[i]]) ++boundary_moved;
        }
        INFO("level " << level);
        CHECK(boundary_moved == 0);
    }
}

TEST_CASE("fitted placement leaves constant fields and fields not driving the cost alone", "[simplify][replay]") {
    TetMesh input = test::cube_of_tets(4);
    Field constant{"constant", 1, std::vector<double>(input.points.size(), 2.5)};
    Field other{"other", 1, {}};
    for (const auto& p : input.points) other.values.push_back(p[1] * p[1]);
    input.point_fields.push_back(constant);
    input.point_fields.push_back(other);
    SimplifyOptions o;
    o.keep_ratio = 0.2;
    o.placement = Placement::fitted;
    o.fields = {"f", "constant"};
    const auto s = test::simplify_and_build(input, o);
    const TetMesh coarse = extract_level(s.progressive, 0);
    for (std::size_t i = 0; i < coarse.points.size(); ++i) {
        const VertexId v = s.progressive.input_vertex[i];
        CHECK(coarse.point_fields[1].values[i] == 2.5);
        CHECK(coarse.point_fields[2].values[i] == input.point_fields[2].values[v]);
    }
    CHECK(first_difference(restore_input(s.progressive), input) == "");
}

TEST_CASE("costing the input's edges on one or two threads gives the same collapses", "[simplify][replay]") {
    const TetMesh input = test::cube_of_tets(16);
    for (const Placement placement : {Placement::endpoint, Placement::fitted, Placement::quadric}) {
        SimplifyOptions o;
        o.keep_ratio = 0.2;
        o.placement = placement;
        o.threads = 1;
        const SimplifyResult one = simplify(input, o);
        o.threads = 2;
        const SimplifyResult two = simplify(input, o);
        INFO("placement " << static_cast<int>(placement));
        REQUIRE(one.sequence.collapses.size() == two.sequence.collapses.size());
        CHECK(std::equal(one.sequence.collapses.begin(), one.sequence.collapses.end(), two.sequence.collapses.begin(),
                         [](const Collapse& x, const Collapse& y) { return x.removed == y.removed && x.kept == y.kept; }));
        CHECK(one.sequence.kept_values == two.sequence.kept_values);
        CHECK(one.stats.edges_evaluated == two.stats.edges_evaluated);
        CHECK(one.stats.refusals == two.stats.refusals);
    }
}
