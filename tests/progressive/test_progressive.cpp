#include "mesh/topology.h"
#include "progressive/progressive.h"
#include "tests/support/random_collapses.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <set>

using namespace ptet;
using test::collapse_naively;
using test::random_collapses;

namespace {

// The level after `c` collapses, replayed naively, as a sorted list of tets in input ids.
std::vector<Tet> naive_level(const TetMesh& mesh, const CollapseSequence& seq, std::size_t c) {
    std::vector<Tet> tets = mesh.tets;
    for (std::size_t i = 0; i < c; ++i) {
        tets = collapse_naively(tets, seq.collapses[i].removed, seq.collapses[i].kept);
    }
    std::sort(tets.begin(), tets.end());
    return tets;
}

}  // namespace

TEST_CASE("every level of a progressive mesh is the naive replay of a collapse prefix", "[progressive]") {
    const TetMesh input = test::cube_of_tets(3);
    const auto seq = random_collapses(input, 40, 7);
    const Progressive p = build_progressive(input, seq);
    REQUIRE(p.splits() == seq.collapses.size());
    REQUIRE(p.level_tets.back() == static_cast<TetId>(input.tets.size()));

    for (std::size_t level = 0; level <= p.finest_level(); ++level) {
        const TetMesh m = extract_level(p, level);
        REQUIRE(m.points.size() == static_cast<std::size_t>(p.vertices_at(level)));
        std::vector<Tet> in_input_ids;
        for (const Tet& t : m.tets) {
            in_input_ids.push_back({p.input_vertex[t[0]], p.input_vertex[t[1]], p.input_vertex[t[2]],
                                    p.input_vertex[t[3]]});
            // Coordinates come along with their vertex.
            for (VertexId v : t) CHECK(m.points[v] == input.points[p.input_vertex[v]]);
        }
        std::sort(in_input_ids.begin(), in_input_ids.end());
        // Level k undoes the last k collapses: it is the mesh after (K - k) collapses.
        CHECK(in_input_ids == naive_level(input, seq, p.splits() - level));
    }
}

TEST_CASE("the finest level restores the input exactly", "[progressive]") {
    TetMesh input = test::cube_of_tets(2);
    input.cell_fields.push_back({"cell_id", 2, {}});
    for (std::size_t t = 0; t < input.tets.size(); ++t) {
        input.cell_fields[0].values.push_back(double(t));
        input.cell_fields[0].values.push_back(-double(t) / 3);
    }
    const auto seq = random_collapses(input, 12, 3);
    const Progressive p = build_progressive(input, seq);
    const TetMesh restored = restore_input(p);
    CHECK(first_difference(restored, input) == "");
    CHECK(identical(extract_level(p, p.finest_level()), p.mesh));
}

TEST_CASE("midpoint placement shows each vertex's value at its level", "[progressive]") {
    TetMesh input = test::cube_of_tets(2);
    CollapseSequence seq = random_collapses(input, 6, 11);
    seq.placement = Placement::midpoint;
    // Track the value of every vertex as collapses go (coordinates and the one field).
    std::vector<std::array<double, 4>> value(input.points.size());
    for (std::size_t v = 0; v < value.size(); ++v) {
        value[v] = {input.points[v][0], input.points[v][1], input.points[v][2], input.point_fields[0].values[v]};
    }
    std::vector<std::vector<std::array<double, 4>>> history{value};
    for (const auto& c : seq.collapses) {
        auto& u = value[c.kept];
        const auto& w = value[c.removed];
        for (int i = 0; i < 4; ++i) u[i] = 0.5 * (u[i] + w[i]);
        seq.kept_values.insert(seq.kept_values.end(), u.begin(), u.end());
        history.push_back(value);
    }
    const Progressive p = build_progressive(input, seq);
    for (std::size_t level = 0; level <= p.finest_level(); ++level) {
        const TetMesh m = extract_level(p, level);
        const auto& expected = history[p.splits() - level];
        for (std::size_t v = 0; v < m.points.size(); ++v) {
            const auto& e = expected[p.input_vertex[v]];
            CHECK(m.points[v] == Vec3{e[0], e[1], e[2]});
            CHECK(m.point_fields[0].values[v] == e[3]);
        }
    }
    CHECK(identical(restore_input(p), input));
}

TEST_CASE("a collapse that is not along an edge is a contract violation", "[progressive]") {
    const TetMesh input = test::cube_of_tets(1);
    CollapseSequence seq;
    seq.collapses.push_back({0, 0});
    CHECK_THROWS_AS(build_progressive(input, seq), std::logic_error);
    // Two vertices that share no tet: the first and the last corner of a 2x2x2 grid of cubes.
    const TetMesh grid = test::cube_of_tets(2);
    CollapseSequence apart;
    apart.collapses.push_back({0, static_cast<VertexId>(grid.points.size() - 1)});
    CHECK_THROWS_AS(build_progressive(grid, apart), std::logic_error);
    // A vertex that a collapse already removed.
    CollapseSequence twice;
    twice.collapses.push_back({0, 1});
    twice.collapses.push_back({0, 2});
    CHECK_THROWS_AS(build_progressive(grid, twice), std::logic_error);
}
