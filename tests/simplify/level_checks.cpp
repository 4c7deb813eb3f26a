#include "tests/simplify/level_checks.h"

#include "mesh/surface_intersections.h"
#include "mesh/topology.h"
#include "mesh/validity.h"

#include <algorithm>

namespace ptet::test {

Invariants invariants(const TetMesh& mesh) {
    return {euler_characteristic(mesh.tets), boundary_components(boundary_faces(mesh.tets))};
}

std::string level_problem(const TetMesh& level, const Invariants& expected, Intersections intersections) {
    const bool brute_force = intersections == Intersections::brute_force;
    ValidityOptions options;
    options.check_self_intersections = intersections == Intersections::grid;
    const ValidityReport report = check_validity(level, options);
    if (!report.valid()) return report.problems[0].what;
    if (brute_force) {
        std::vector<Triangle> triangles;
        for (const auto& f : boundary_faces(level.tets)) triangles.push_back(f.corners);
        const auto hits = surface_self_intersections_brute_force(level.points, triangles);
        if (!hits.empty()) return std::to_string(hits.size()) + " boundary self-intersections";
    }
    const Invariants got = invariants(level);
    if (got.euler != expected.euler) {
        return "Euler characteristic " + std::to_string(got.euler) + ", expected " + std::to_string(expected.euler);
    }
    if (got.boundary_components != expected.boundary_components) {
        return std::to_string(got.boundary_components) + " boundary components, expected " +
               std::to_string(expected.boundary_components);
    }
    return "";
}

SimplifiedMesh simplify_and_build(const TetMesh& input, const SimplifyOptions& options, SplitOrder order) {
    SimplifiedMesh s;
    s.result = simplify(input, options);
    s.progressive = build_progressive(input, order == SplitOrder::batched
                                                 ? batch_collapses(s.result.sequence, static_cast<VertexId>(input.points.size()))
                                                 : s.result.sequence);  // the sequence stays for the tests
    return s;
}

std::vector<Tet> level_tets_in_input_ids(const Progressive& p, std::size_t level) {
    const TetMesh m = extract_level(p, level);
    std::vector<Tet> tets;
    for (const Tet& t : m.tets) {
        tets.push_back({p.input_vertex[t[0]], p.input_vertex[t[1]], p.input_vertex[t[2]], p.input_vertex[t[3]]});
    }
    std::sort(tets.begin(), tets.end());
    return tets;
}

std::vector<std::size_t> sampled_levels(const Progressive& p, std::size_t samples) {
    std::vector<std::size_t> levels;
    const std::size_t finest = p.finest_level();
    for (std::size_t i = 0; i <= samples; ++i) levels.push_back(finest * i / std::max<std::size_t>(1, samples));
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    return levels;
}

}  // namespace ptet::test
