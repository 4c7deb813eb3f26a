#pragma once
// The tagged triangles (boundary patches) of a coarser level of an edge-collapse hierarchy.
// A collapse renames one vertex in the faces around it, so every face of a coarser level is the
// image of a face of the finer one; a triangle's tag goes with its image (spec/FORMAT.md 3.4).
#include "mesh/tet_mesh.h"

#include <vector>

namespace ptet {

// The triangles of `finer`, each corner x taken to level_vertex[x] (a vertex below `vertices`),
// in their order and corner order with their tags: a triangle is kept if its corners stay
// three, its image is a face of one of `tets`, and no earlier triangle has the same image.
// The tags' names are carried.
TaggedTriangles triangles_at_level(const TaggedTriangles& finer, const std::vector<VertexId>& level_vertex,
                                   const std::vector<Tet>& tets, std::size_t vertices);

}  // namespace ptet
