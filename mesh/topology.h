#pragma once
// Combinatorial structure derived from a TetMesh's tets: incidence, edges, faces, boundary.
#include "mesh/tet_mesh.h"

#include <array>
#include <vector>

namespace ptet {

// Corners of the face opposite corner i, ordered so that the face's right-hand normal points
// out of a positively oriented tet.
constexpr int kTetFaceCorners[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
// The six edges of a tet as corner pairs.
constexpr int kTetEdgeCorners[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

using Edge = std::array<VertexId, 2>;  // always stored with [0] < [1]

// Vertex -> tets, compressed rows: the tets around vertex v are
// tets[offsets[v]] .. tets[offsets[v+1]-1], in increasing tet order.
struct VertexTets {
    std::vector<std::int64_t> offsets;
    std::vector<TetId> tets;

    std::size_t count(VertexId v) const { return offsets[v + 1] - offsets[v]; }
    const TetId* begin(VertexId v) const { return tets.data() + offsets[v]; }
    const TetId* end(VertexId v) const { return tets.data() + offsets[v + 1]; }
};
// Precondition: every id is in [0, vertex_count).
VertexTets vertex_tets(const std::vector<Tet>& tets, std::size_t vertex_count);

// Whether tet t has corner v.
inline bool tet_holds(const Tet& t, VertexId v) { return t[0] == v || t[1] == v || t[2] == v || t[3] == v; }
// Whether the three corners are a face of one of `tets` (`around`: their vertex_tets): a tet
// around the first holds the other two. Precondition: three distinct ids in range.
bool is_tet_face(const std::vector<Tet>& tets, const VertexTets& around, const Triangle& corners);
// How many of `tets` have the three corners as a face: 0 (no face), 1 (a boundary face) or 2
// (inside the domain; more only in a mesh that is not manifold). Same precondition.
std::size_t tets_on_face(const std::vector<Tet>& tets, const VertexTets& around, const Triangle& corners);
// The same over any list of the tets around the first corner, [first, last).
template <class TetIds>
std::size_t tets_on_face(const std::vector<Tet>& tets, TetIds first, TetIds last, const Triangle& corners) {
    std::size_t n = 0;
    for (; first != last; ++first) n += tet_holds(tets[*first], corners[1]) && tet_holds(tets[*first], corners[2]);
    return n;
}

// Every edge once, sorted lexicographically.
std::vector<Edge> unique_edges(const std::vector<Tet>& tets);

constexpr TetId kNoNeighbor = -1;        // the face is on the boundary
constexpr TetId kNonManifoldFace = -2;   // the face is shared by more than two tets

// For each tet and each face i (opposite corner i): the tet across that face.
struct FaceAdjacency {
    std::vector<std::array<TetId, 4>> neighbor;
    std::size_t nonmanifold_faces = 0;  // distinct faces used by more than two tets
};
FaceAdjacency face_adjacency(const std::vector<Tet>& tets);

// A boundary face with outward orientation (for positively oriented tets) and its tet.
struct BoundaryFace {
    Triangle corners;
    TetId tet;
    int face;  // the corner of `tet` this face is opposite to
};
std::vector<BoundaryFace> boundary_faces(const std::vector<Tet>& tets, const FaceAdjacency& adjacency);
std::vector<BoundaryFace> boundary_faces(const std::vector<Tet>& tets);

// Flags for vertices that lie on a boundary face, and the sorted unique boundary edges.
std::vector<char> boundary_vertex_flags(const std::vector<BoundaryFace>& faces, std::size_t vertex_count);
std::vector<Edge> boundary_edges(const std::vector<BoundaryFace>& faces);

// Number of connected components of the boundary surface (faces joined across edges).
std::size_t boundary_components(const std::vector<BoundaryFace>& faces);

// Euler characteristic V - E + F - T of the complex the tets span (used vertices only).
std::int64_t euler_characteristic(const std::vector<Tet>& tets);

}  // namespace ptet
