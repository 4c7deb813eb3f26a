#pragma once
// Checks shared by the simplifier's tests: what every level of a progressive mesh must satisfy.
#include "mesh/tet_mesh.h"
#include "progressive/progressive.h"
#include "simplify/simplify.h"

#include <string>
#include <vector>

namespace ptet::test {

struct Invariants {
    std::int64_t euler = 0;
    std::size_t boundary_components = 0;
};
Invariants invariants(const TetMesh& mesh);

enum class Intersections { grid, brute_force, skip };
// "" when the level is valid and has the input's invariants, else what is wrong. Boundary
// self-intersections are looked for with the grid of mesh/surface_intersections.h, among all
// pairs of triangles, or not at all (for an input whose boundary already touches itself).
std::string level_problem(const TetMesh& level, const Invariants& expected, Intersections intersections);

// Simplifies, builds the progressive mesh and checks the levels `levels` (all when empty).
struct SimplifiedMesh {
    SimplifyResult result;
    Progressive progressive;
};
// `batched`: the splits in batches, as archives hold them (batch_collapses()); else in the order
// the simplifier collapsed.
enum class SplitOrder { batched, performed };
SimplifiedMesh simplify_and_build(const TetMesh& input, const SimplifyOptions& options,
                                  SplitOrder order = SplitOrder::batched);

// The tets of a level as a sorted list of input-id tets (corner order kept).
std::vector<Tet> level_tets_in_input_ids(const Progressive& p, std::size_t level);

// Levels 0, every `step`-th one and the finest.
std::vector<std::size_t> sampled_levels(const Progressive& p, std::size_t samples);

}  // namespace ptet::test
