#pragma once
// The link condition of Dey, Edelsbrunner, Guha and Nekhayev, "Topology preserving edge
// contraction" (Publ. Inst. Math. Beograd, 1999): contracting edge ab of a 3-manifold with
// boundary keeps the topology if Lk(a) ∩ Lk(b) = Lk(ab), evaluated in the complex where the
// boundary is coned to one extra "virtual" vertex ω (every boundary triangle xyz adds the tet
// ωxyz). Staadt & Gross 1998 did not check it; without it collapses can pinch the mesh.
//
// Since Lk(ab) ⊆ Lk(a) ∩ Lk(b) always holds, the test compares sizes, dimension by dimension:
// vertices, edges, and triangles (Lk(ab) of a 3-complex has none).
#include "simplify/edge_neighbourhood.h"

#include <array>
#include <cstdint>
#include <vector>

namespace ptet {

class LinkCondition {
public:
    bool holds(const WorkingMesh& mesh, const EdgeNeighbourhood& edge);

private:
    std::vector<VertexId> va_, vb_, vab_;
    std::vector<std::uint64_t> ea_, eb_, eab_;
    std::vector<std::array<VertexId, 3>> ta_, tb_;
    std::vector<TriangleId> tris_a_, tris_b_;
};

}  // namespace ptet
