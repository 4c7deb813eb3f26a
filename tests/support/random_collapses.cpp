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

std::vector<double> midpoint_kept_values(const TetMesh& mesh, const std::vector<Collapse>& collapses) {
    const std::size_t width = vertex_value_size(mesh);
    std::vector<std::vector<double>> value(mesh.points.size(), std::vector<double>(width));
    for (std::size_t v = 0; v < mesh.points.size(); ++v) {
        for (int c = 0; c < 3; ++c) value[v][c] = mesh.points[v][c];
        std::size_t o = 3;
        for (const auto& f : mesh.point_fields) {
            for (int c = 0; c < f.components; ++c) value[v][o++] = f.values[v * f.components + c];
        }
    }
    std::vector<double> kept_values;
    for (const Collapse& c : collapses) {
        for (std::size_t i = 0; i < width; ++i) value[c.kept][i] = 0.5 * (value[c.kept][i] + value[c.removed][i]);
        kept_values.insert(kept_values.end(), value[c.kept].begin(), value[c.kept].end());
    }
    return kept_values;
}

CollapseSequence random_collapses(const TetMesh& mesh, std::size_t count, unsigned seed, Placement placement) {
    std::mt19937 rng(seed);
    std::vector<Tet> tets = mesh.tets;
    CollapseSequence seq;
    seq.placement = placement;
    for (std::size_t c = 0; c < count && !tets.empty(); ++c) {
        const auto edges = unique_edges(tets);
        const Edge e = edges[rng() % edges.size()];
        const bool flip = rng() % 2;
        const VertexId removed = flip ? e[0] : e[1], kept = flip ? e[1] : e[0];
        seq.collapses.push_back({removed, kept});
        tets = collapse_naively(tets, removed, kept);
    }
    if (kept_vertex_changes(placement)) seq.kept_values = midpoint_kept_values(mesh, seq.collapses);
    return seq;
}

}  // namespace ptet::test
