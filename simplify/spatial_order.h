#pragma once
// A renumbering of the input for memory locality. Mesh generators often number vertices in no
// spatial order (Gmsh's mean id spread within a tet is about half the vertex count), so every
// look-up around an edge misses the cache. The simplifier works on a copy with vertices sorted
// along a Morton (Z-order) curve and tets by their smallest vertex, and maps its results back:
// about a third less time on a million tets, and results expressed in input ids as before.
#include "mesh/tet_mesh.h"

#include <cstdint>
#include <vector>

namespace ptet {

struct SpatialOrder {
    std::vector<VertexId> input_vertex;  // new id -> input id
    std::vector<TetId> input_tet;        // new id -> input id
};

// Each point's place along the Morton curve over the points' bounding cube, 21 bits an axis:
// the key spatial_order sorts the vertices by.
std::vector<std::uint64_t> morton_codes(const std::vector<Vec3>& points);

// Deterministic: ties are broken by input id.
SpatialOrder spatial_order(const TetMesh& mesh);

// Points, tets, point fields and tagged triangles in the new order (cell fields are not needed
// and not copied).
TetMesh reorder(const TetMesh& mesh, const SpatialOrder& order);

}  // namespace ptet
