#pragma once
// Everything a candidate collapse of edge (a, b) touches, gathered once and shared by the cost
// and by every test: the tets around a and b split into those holding both (they vanish) and
// those holding one end only (they deform), and the boundary triangles split the same way.
#include "simplify/working_mesh.h"

#include <cassert>
#include <vector>

namespace ptet {

struct EdgeNeighbourhood {
    VertexId a = -1, b = -1;
    std::vector<TetId> shared, only_a, only_b;
    std::vector<TriangleId> triangles_shared, triangles_only_a, triangles_only_b;

    // Buffers are reused from call to call: no allocation once they have grown.
    void gather(const WorkingMesh& mesh, VertexId a, VertexId b);
    // Only the tets around the edge, from the shorter of the two incidence lists: all that the
    // cost of an edge with no boundary end reads (without the spread term). The lists of one
    // end are left empty, and `only` may not be asked for.
    void gather_shared(const WorkingMesh& mesh, VertexId a, VertexId b);
    bool edge_exists() const { return !shared.empty(); }
    bool complete() const { return complete_; }
    bool boundary_edge() const { return !triangles_shared.empty(); }

    const std::vector<TetId>& only(VertexId v) const {
        assert(complete_);
        return v == a ? only_a : only_b;
    }
    const std::vector<TriangleId>& triangles_only(VertexId v) const {
        assert(complete_);
        return v == a ? triangles_only_a : triangles_only_b;
    }

private:
    void start(VertexId a, VertexId b, bool complete);  // empty lists for edge (a, b)
    bool complete_ = false;
};

}  // namespace ptet
