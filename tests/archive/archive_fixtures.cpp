#include "tests/archive/archive_fixtures.h"

#include "mesh/topology.h"
#include "tests/support/test_support.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace ptet::test {

TetMesh fielded_cube(int n) {
    TetMesh m = cube_of_tets(n);
    Field velocity{"velocity", 3, {}};
    for (const auto& p : m.points) {
        velocity.values.push_back(std::sin(3 * p[0]) + p[1]);
        velocity.values.push_back(p[0] * p[2] - 0.25);
        velocity.values.push_back(-1e-3 * p[1] + 1.0 / 3);
    }
    m.point_fields.push_back(velocity);
    Field stress{"stress", 2, {}};
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        stress.values.push_back(std::cos(0.1 * static_cast<double>(t)));
        stress.values.push_back(static_cast<double>(t % 7) * 1e5);
    }
    m.cell_fields.push_back(stress);
    return m;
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
        std::vector<Tet> next;
        for (Tet t : tets) {
            const bool has_removed = std::count(t.begin(), t.end(), removed) > 0;
            const bool has_kept = std::count(t.begin(), t.end(), kept) > 0;
            if (has_removed && has_kept) continue;
            std::replace(t.begin(), t.end(), removed, kept);
            next.push_back(t);
        }
        tets = std::move(next);
        if (placement == Placement::midpoint) {
            for (std::size_t i = 0; i < width; ++i) value[kept][i] = 0.5 * (value[kept][i] + value[removed][i]);
            seq.kept_values.insert(seq.kept_values.end(), value[kept].begin(), value[kept].end());
        }
    }
    return seq;
}

Progressive random_progressive(int n, std::size_t count, unsigned seed, Placement placement) {
    const TetMesh input = fielded_cube(n);
    return build_progressive(input, random_collapses(input, count, seed, placement));
}

}  // namespace ptet::test
