#include "simplify/edge_neighbourhood.h"

namespace ptet {

namespace {
bool has(const Tet& t, VertexId v) { return t[0] == v || t[1] == v || t[2] == v || t[3] == v; }
bool has(const Triangle& t, VertexId v) { return t[0] == v || t[1] == v || t[2] == v; }
}  // namespace

void EdgeNeighbourhood::start(VertexId a_, VertexId b_, bool complete) {
    a = a_;
    b = b_;
    shared.clear();
    only_a.clear();
    only_b.clear();
    triangles_shared.clear();
    triangles_only_a.clear();
    triangles_only_b.clear();
    complete_ = complete;
}

void EdgeNeighbourhood::gather(const WorkingMesh& mesh, VertexId a_, VertexId b_) {
    start(a_, b_, true);
    for (TetId t : mesh.vertex_tets[a]) (has(mesh.tets[t], b) ? shared : only_a).push_back(t);
    for (TetId t : mesh.vertex_tets[b]) {
        if (!has(mesh.tets[t], a)) only_b.push_back(t);
    }
    for (TriangleId t : mesh.vertex_triangles[a]) {
        (has(mesh.triangles[t], b) ? triangles_shared : triangles_only_a).push_back(t);
    }
    for (TriangleId t : mesh.vertex_triangles[b]) {
        if (!has(mesh.triangles[t], a)) triangles_only_b.push_back(t);
    }
}

void EdgeNeighbourhood::gather_shared(const WorkingMesh& mesh, VertexId a_, VertexId b_) {
    start(a_, b_, false);
    const bool from_a = mesh.vertex_tets[a].size() <= mesh.vertex_tets[b].size();
    const VertexId scanned = from_a ? a : b, other = from_a ? b : a;
    for (TetId t : mesh.vertex_tets[scanned]) {
        if (has(mesh.tets[t], other)) shared.push_back(t);
    }
}

}  // namespace ptet
