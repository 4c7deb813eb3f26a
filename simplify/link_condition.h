#pragma once
// The link condition of Dey, Edelsbrunner, Guha and Nekhayev, "Topology preserving edge
// contraction" (Publ. Inst. Math. Beograd, 1999): contracting edge ab of a 3-manifold with
// boundary keeps the topology if Lk(a) ∩ Lk(b) = Lk(ab), evaluated in the complex where the
// boundary is coned to one extra "virtual" vertex ω (every boundary triangle xyz adds the tet
// ωxyz). Staadt & Gross 1998 did not check it; without it collapses can pinch the mesh.
//
// Since Lk(ab) ⊆ Lk(a) ∩ Lk(b) always holds, the test looks for a simplex of Lk(a) ∩ Lk(b)
// outside Lk(ab), dimension by dimension: a vertex, an edge, a triangle (Lk(ab) of a 3-complex
// has none). Vertices of Lk(a) are stamped per vertex, so each simplex of Lk(b) is tested in
// constant time; only a simplex whose corners are all stamped is looked up in Lk(a)'s lists.
//
// With regions (working_mesh.h), the domain and each region are 3-manifolds with boundary of
// their own: the condition must hold in the domain (its tets, the cone over its outer boundary)
// and in every region around the edge (that region's tets, the cone over the outer triangles
// and interfaces it is bounded by). Otherwise a region could pinch while the domain does not.
//
// Baffles (working_mesh.h: tagged surfaces inside a region, one piece on both sides) bound no
// region; they are a 2-complex of their own, its free border coned to a virtual vertex as the
// boundary is, and the condition must hold in it too: with both ends on baffles, ab must be an
// edge of a baffle, and Lk(a) ∩ Lk(b) = Lk(ab) in the baffles' complex. Otherwise a baffle could
// pinch, or two of its edges or triangles merge, while every region stays whole.
#include "simplify/edge_neighbourhood.h"

#include <cstdint>
#include <vector>

namespace ptet {

class LinkCondition {
public:
    bool holds(const WorkingMesh& mesh, const EdgeNeighbourhood& edge);

private:
    // The condition in the complex of `edge`'s tets and the cone over its triangles.
    bool holds_in(const WorkingMesh& mesh, const EdgeNeighbourhood& edge);
    // `edge` restricted to the tets of `region` and the triangles bounding it, or (region
    // null) to its tets and the outer triangles.
    void restrict_to(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, const std::int32_t* region);
    // The condition in the complex of the baffles around `edge`.
    bool holds_in_baffles(const WorkingMesh& mesh, const EdgeNeighbourhood& edge);

    EdgeNeighbourhood part_;
    std::vector<std::int32_t> regions_;
    std::vector<TriangleId> baffles_a_, baffles_b_, baffles_ab_;
    // stamp_[x] == base_: x in Lk(a); base_ + 1: x in Lk(ab) as well. Two values per call.
    std::vector<std::uint32_t> stamp_;
    std::uint32_t base_ = 0;
};

}  // namespace ptet
