#include "tests/support/random_collapses.h"

#include "mesh/topology.h"

#include <algorithm>
#include <random>

namespace ptet::test {

std::vector<Tet> collapse_naively(const std::vector<Tet>& tets, VertexId removed, VertexId kept) {
    std::vector<Tet> next;
    for (Tet t : tets) {
        const bool has_removed = std::count(t.begin(), t.end(), removed) > 0;
        const bool has_kept = std::count(t.begin(), t.end(), kept) > 0;
        if (has_removed && has_kept) continue;
        std::replace(t.begin(), t.end(), removed, kept);
        next.push_back(t);
    }
    return next;
}

CollapseSequence random_collapses(const TetMesh& mesh, std::size_t count, unsigned seed, Placement placement) {
    std::mt19937 rng(seed);
    std::vector<Tet> tets = mesh.tets;
    const std::size_t width = vertex_value_size(mesh);
    std::vector<std::vector<double>> value(mesh.points.size(), std::vector<double>(width));
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        for (int c = 0; c < 3; ++c) value[v][c] = mesh.points[v][c];
        std::size_t o = 3;
        for (const auto& f : mesh.point_fields) {
            for (int c = 0; c < f.components; ++c) value[v][o++] = f.values[v * f.components + c];
        }
    }
    CollapseSequence seq;
    seq.placement = placement;
    for (std::size_t c = 0; c < count && !tets.empty(); ++c) {
        const auto edges = unique_edges(tets);
        const Edge e = edges[rng() % edges.size()];
        const bool flip = rng() % 2;
        const VertexId removed = flip ? e[0] : e[1], kept = flip ? e[1] : e[0];
        seq.collapses.push_back({removed, kept});
        tets = collapse_naively(tets, removed, kept);
        if (kept_vertex_changes(placement)) {
            for (std::size_t i = 0; i < width; ++i) value[kept][i] = 0.5 * (value[kept][i] + value[removed][i]);
            seq.kept_values.insert(seq.kept_values.end(), value[kept].begin(), value[kept].end());
        }
    }
    return seq;
}

}  // namespace ptet::test
