// The layers the simplifier records (split_layers.h) and the batches batch_collapses() makes of
// them: the same collapses, the same coarsest and finest mesh, and within a layer splits whose
// stars do not meet, in increasing order of their split vertex.
#include "converters/converters.h"
#include "simplify/split_layers.h"
#include "tests/simplify/level_checks.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <set>

using namespace ptet;

namespace {

std::multiset<std::pair<VertexId, VertexId>> collapse_set(const CollapseSequence& s) {
    std::multiset<std::pair<VertexId, VertexId>> out;
    for (const Collapse& c : s.collapses) out.insert({c.removed, c.kept});
    return out;
}

// Checks every layer of the batched hierarchy against the mesh at the layer's first split.
void check_batches(const TetMesh& input, const SimplifyOptions& options) {
    const SimplifyResult r = simplify(input, options);
    const auto n = static_cast<VertexId>(input.points.size());
    REQUIRE(r.sequence.layer.size() == r.sequence.collapses.size());
    const CollapseSequence batched = batch_collapses(r.sequence, n);
    CHECK(collapse_set(batched) == collapse_set(r.sequence));
    REQUIRE(batched.layer.size() == batched.collapses.size());
    CHECK(std::is_sorted(batched.layer.begin(), batched.layer.end()));

    const Progressive performed = build_progressive(input, r.sequence);
    const Progressive p = build_progressive(input, batched);
    CHECK(first_difference(restore_input(p), input) == "");
    CHECK(test::level_tets_in_input_ids(p, 0) == test::level_tets_in_input_ids(performed, 0));

    // Split k undoes collapse K - 1 - k of the batched sequence.
    const std::size_t K = p.splits();
    const auto layer_of = [&](std::size_t k) { return batched.layer[K - 1 - k]; };
    std::size_t batches = 0, largest = 0;
    for (std::size_t first = 0; first < K;) {
        std::size_t end = first + 1;
        while (end < K && layer_of(end) == layer_of(first)) ++end;
        ++batches;
        largest = std::max(largest, end - first);
        // The mesh at the layer's start: the stars of its split vertices share no tet.
        const TetMesh level = extract_level(p, first);
        std::vector<std::vector<TetId>> star(static_cast<std::size_t>(level.vertex_count()));
        for (std::size_t t = 0; t < level.tets.size(); ++t)
            for (VertexId x : level.tets[t]) star[x].push_back(static_cast<TetId>(t));
        std::set<TetId> seen;
        for (std::size_t k = first; k < end; ++k) {
            const VertexId u = p.split_parent[k];
            INFO("split " << k << " of the layer from " << first << " to " << end);
            REQUIRE(u < p.vertices_at(first));
            if (k > first) CHECK(u > p.split_parent[k - 1]);
            for (TetId t : star[u]) CHECK(seen.insert(t).second);
        }
        first = end;
    }
    INFO(batches << " batches for " << K << " splits, the largest " << largest);
    CHECK(largest > 1);
    CHECK(batches < K);
}

}  // namespace

TEST_CASE("batched splits are the same collapses, in layers whose stars do not meet", "[simplify][layers]") {
    SimplifyOptions o;
    o.keep_ratio = 0.05;
    SECTION("endpoint, a tet grid") { check_batches(test::cube_of_tets(5), o); }
    SECTION("quadric, a tet grid") {
        o.placement = Placement::quadric;
        check_batches(test::cube_of_tets(5), o);
    }
    SECTION("midpoint, the post fixture") {
        o.placement = Placement::midpoint;
        check_batches(read_mesh(test::data_path("post.vtu")), o);
    }
}

TEST_CASE("the batched order ends where the simplifier's does, level by level at epochs", "[simplify][layers]") {
    // Layers never cross an epoch (the alive vertices falling by 1 + kEpochGrowth), so the
    // batched and the performed order agree on the coarsest and the finest level, and between
    // the epochs on the set of tets.
    const TetMesh input = test::cube_of_tets(5);
    SimplifyOptions o;
    o.keep_ratio = 0.05;
    const SimplifyResult r = simplify(input, o);
    const auto n = static_cast<VertexId>(input.points.size());
    const Progressive performed = build_progressive(input, r.sequence);
    const CollapseSequence batched_sequence = batch_collapses(r.sequence, n);
    const Progressive batched = build_progressive(input, batched_sequence);
    const std::size_t K = r.sequence.collapses.size();
    // Where every collapse before c (performed order) has a lower layer than every one from c
    // on, the batched order has done the same c collapses: the same level K - c.
    std::vector<std::uint32_t> highest_before(K + 1, 0), lowest_from(K + 1, UINT32_MAX);
    for (std::size_t c = 0; c < K; ++c) highest_before[c + 1] = std::max(highest_before[c], r.sequence.layer[c]);
    for (std::size_t c = K; c-- > 0;) lowest_from[c] = std::min(lowest_from[c + 1], r.sequence.layer[c]);
    std::size_t checked = 0;
    for (std::size_t c = 1; c < K; ++c) {
        if (highest_before[c] >= lowest_from[c]) continue;
        INFO("after " << c << " of " << K << " collapses");
        CHECK(test::level_tets_in_input_ids(batched, K - c) == test::level_tets_in_input_ids(performed, K - c));
        ++checked;
    }
    CHECK(checked > 2);
}

TEST_CASE("batch_collapses refuses layers that contradict the collapses", "[simplify][layers]") {
    const TetMesh input = test::cube_of_tets(2);
    CollapseSequence s;
    s.collapses = {{0, 1}, {1, 2}};  // 1 is kept, then removed
    s.layer = {2, 1};                // but its removal is put first
    CHECK_THROWS_AS(batch_collapses(s, static_cast<VertexId>(input.points.size())), std::logic_error);
    s.collapses = {{0, 2}, {1, 2}};
    s.layer = {1, 1};  // one layer keeps 2 twice
    CHECK_THROWS_AS(batch_collapses(s, static_cast<VertexId>(input.points.size())), std::logic_error);
    s.layer = {1};
    CHECK_THROWS_AS(batch_collapses(s, static_cast<VertexId>(input.points.size())), std::logic_error);
    s.layer.clear();
    const CollapseSequence same = batch_collapses(s, static_cast<VertexId>(input.points.size()));
    CHECK(collapse_set(same) == collapse_set(s));
    CHECK(same.collapses[0].removed == 0);
}

TEST_CASE("a layer follows shared tets, overlapping boundary changes and epochs", "[simplify][layers]") {
    Box all;
    all.lo = {0, 0, 0};
    all.hi = {10, 10, 10};
    SplitLayers layers(8, 1000, all, 1000);
    const std::vector<TetId> a{0, 1}, b{2, 3}, c{1, 4}, d{5}, e{6}, f{7};
    const auto box = [](double x) {
        Box b;
        b.lo = {x, x, x};
        b.hi = {x + 0.1, x + 0.1, x + 0.1};
        return b;
    };
    const Box near = box(1), also_near = box(1.05), far = box(8);
    CHECK(layers.record({&a}, nullptr, 1000) == 1);
    CHECK(layers.record({&b}, nullptr, 999) == 1);         // no tet in common: the same layer
    CHECK(layers.record({&c}, nullptr, 998) == 2);         // tet 1 again: above
    CHECK(layers.record({&d}, &near, 997) == 1);           // the first boundary change
    CHECK(layers.record({&e}, &far, 996) == 1);            // far from it
    CHECK(layers.record({&f}, &also_near, 995) == 2);      // overlapping boxes: above
    // The alive vertices fall below 1000 / (1 + kEpochGrowth): a new epoch, above every layer.
    const auto next_epoch = static_cast<std::int64_t>(1000 / (1 + SplitLayers::kEpochGrowth)) - 1;
    const std::vector<TetId> fresh{};
    CHECK(layers.record({&fresh}, nullptr, next_epoch) == 3);
    CHECK(layers.record({&a}, nullptr, next_epoch - 1) == 3);  // tet 0's layer 1 is of an older epoch
}
