#pragma once
// The dynamic tests of a candidate collapse (Staadt & Gross 1998, section 4.2), decided on the
// mesh as it would be after the collapse, with exact predicates wherever a sign matters.
#include "simplify/boundary_grid.h"
#include "simplify/edge_neighbourhood.h"
#include "simplify/refusal.h"

#include <optional>
#include <vector>

namespace ptet {

struct MovedVertices {
    VertexId removed, kept;
    Vec3 position;    // where `kept` ends up
    bool kept_moves;  // position differs from kept's current one (midpoint placement)
};

// Every tet that survives deformed must stay positively oriented (exact orient3d) and keep a
// relative volume of at least min(min_relative_volume, the smallest of the deformed tets
// before): a collapse may not make the worst tet around it worse than the threshold allows.
// `relative_volumes` gets the deformed tets' relative volumes after the collapse, those of
// edge.only(removed) then (kept moving) of edge.only(kept): complete when no refusal.
std::optional<Refusal> check_tets(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, const MovedVertices& move,
                                  double min_relative_volume, std::vector<float>& relative_volumes);

// The boundary after the collapse: no changed triangle turns over (its normal reverses), and
// none crosses any other boundary triangle, changed or not. Every indexed triangle near a
// changed one is tested, so none is missed. `mesh.points` is changed and restored inside.
class BoundaryCheck {
public:
    std::optional<Refusal> check(WorkingMesh& mesh, BoundaryGrid& grid, const EdgeNeighbourhood& edge,
                                 const MovedVertices& move);

private:
    std::vector<Triangle> changed_;
    std::vector<TriangleId> changed_ids_;
    std::vector<Vec3> old_normals_;
};

}  // namespace ptet
