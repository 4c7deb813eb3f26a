#include "mesh/topology.h"

#include <algorithm>
#include <numeric>

namespace ptet {

VertexTets vertex_tets(const std::vector<Tet>& tets, std::size_t vertex_count) {
    VertexTets result;
    result.offsets.assign(vertex_count + 1, 0);
    for (const auto& t : tets) {
        for (VertexId v : t) ++result.offsets[v + 1];
    }
    std::partial_sum(result.offsets.begin(), result.offsets.end(), result.offsets.begin());
    result.tets.resize(result.offsets.back());
    std::vector<std::int64_t> fill(result.offsets.begin(), result.offsets.end() - 1);
    for (std::size_t t = 0; t < tets.size(); ++t) {
        for (VertexId v : tets[t]) result.tets[fill[v]++] = static_cast<TetId>(t);
    }
    return result;
}

std::vector<Edge> unique_edges(const std::vector<Tet>& tets) {
    std::vector<Edge> edges;
    edges.reserve(tets.size() * 6);
    for (const auto& t : tets) {
        for (const auto& e : kTetEdgeCorners) {
            VertexId a = t[e[0]], b = t[e[1]];
            if (a > b) std::swap(a, b);
            edges.push_back({a, b});
        }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    return edges;
}

namespace {
struct FaceKey {
    std::array<VertexId, 3> sorted;
    std::int64_t slot;  // tet * 4 + face
    bool operator<(const FaceKey& o) const {
        return sorted < o.sorted || (sorted == o.sorted && slot < o.slot);
    }
};
}  // namespace

FaceAdjacency face_adjacency(const std::vector<Tet>& tets) {
    std::vector<FaceKey> keys;
    keys.reserve(tets.size() * 4);
    for (std::size_t t = 0; t < tets.size(); ++t) {
        for (int f = 0; f < 4; ++f) {
            std::array<VertexId, 3> s{tets[t][kTetFaceCorners[f][0]], tets[t][kTetFaceCorners[f][1]],
                                      tets[t][kTetFaceCorners[f][2]]};
            std::sort(s.begin(), s.end());
            keys.push_back({s, static_cast<std::int64_t>(t) * 4 + f});
        }
    }
    std::sort(keys.begin(), keys.end());
    FaceAdjacency adj;
    adj.neighbor.assign(tets.size(), {kNoNeighbor, kNoNeighbor, kNoNeighbor, kNoNeighbor});
    std::size_t i = 0;
    while (i < keys.size()) {
        std::size_t j = i + 1;
        while (j < keys.size() && keys[j].sorted == keys[i].sorted) ++j;
        if (j - i == 2) {
            const auto a = keys[i].slot, b = keys[i + 1].slot;
            adj.neighbor[a / 4][a % 4] = static_cast<TetId>(b / 4);
            adj.neighbor[b / 4][b % 4] = static_cast<TetId>(a / 4);
        } else if (j - i > 2) {
            ++adj.nonmanifold_faces;
            for (std::size_t k = i; k < j; ++k) {
                adj.neighbor[keys[k].slot / 4][keys[k].slot % 4] = kNonManifoldFace;
            }
        }
        i = j;
    }
    return adj;
}

std::vector<BoundaryFace> boundary_faces(const std::vector<Tet>& tets, const FaceAdjacency& adjacency) {
    std::vector<BoundaryFace> faces;
    for (std::size_t t = 0; t < tets.size(); ++t) {
        for (int f = 0; f < 4; ++f) {
            if (adjacency.neighbor[t][f] != kNoNeighbor) continue;
            faces.push_back({{tets[t][kTetFaceCorners[f][0]], tets[t][kTetFaceCorners[f][1]],
                              tets[t][kTetFaceCorners[f][2]]},
                             static_cast<TetId>(t), f});
        }
    }
    return faces;
}

std::vector<BoundaryFace> boundary_faces(const std::vector<Tet>& tets) {
    return boundary_faces(tets, face_adjacency(tets));
}

std::vector<char> boundary_vertex_flags(const std::vector<BoundaryFace>& faces, std::size_t vertex_count) {
    std::vector<char> flags(vertex_count, 0);
    for (const auto& f : faces) {
        for (VertexId v : f.corners) flags[v] = 1;
    }
    return flags;
}

std::vector<Edge> boundary_edges(const std::vector<BoundaryFace>& faces) {
    std::vector<Edge> edges;
    edges.reserve(faces.size() * 3);
    for (const auto& f : faces) {
        for (int i = 0; i < 3; ++i) {
            VertexId a = f.corners[i], b = f.corners[(i + 1) % 3];
            if (a > b) std::swap(a, b);
            edges.push_back({a, b});
        }
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    return edges;
}

namespace {
std::size_t find_root(std::vector<std::size_t>& parent, std::size_t x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}
}  // namespace

std::size_t boundary_components(const std::vector<BoundaryFace>& faces) {
    // Join faces that share an edge: sort (edge, face) pairs and union neighbours.
    std::vector<std::pair<Edge, std::size_t>> edge_faces;
    edge_faces.reserve(faces.size() * 3);
    for (std::size_t i = 0; i < faces.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            VertexId a = faces[i].corners[k], b = faces[i].corners[(k + 1) % 3];
            if (a > b) std::swap(a, b);
            edge_faces.push_back({{a, b}, i});
        }
    }
    std::sort(edge_faces.begin(), edge_faces.end());
    std::vector<std::size_t> parent(faces.size());
    std::iota(parent.begin(), parent.end(), 0);
    for (std::size_t i = 1; i < edge_faces.size(); ++i) {
        if (edge_faces[i].first == edge_faces[i - 1].first) {
            parent[find_root(parent, edge_faces[i].second)] = find_root(parent, edge_faces[i - 1].second);
        }
    }
    std::size_t components = 0;
    for (std::size_t i = 0; i < faces.size(); ++i) components += find_root(parent, i) == i;
    return components;
}

std::int64_t euler_characteristic(const std::vector<Tet>& tets) {
    std::vector<VertexId> vertices;
    vertices.reserve(tets.size() * 4);
    std::vector<std::array<VertexId, 3>> triangles;
    triangles.reserve(tets.size() * 4);
    for (const auto& t : tets) {
        for (VertexId v : t) vertices.push_back(v);
        for (const auto& f : kTetFaceCorners) {
            std::array<VertexId, 3> s{t[f[0]], t[f[1]], t[f[2]]};
            std::sort(s.begin(), s.end());
            triangles.push_back(s);
        }
    }
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    std::sort(triangles.begin(), triangles.end());
    triangles.erase(std::unique(triangles.begin(), triangles.end()), triangles.end());
    const auto edges = unique_edges(tets);
    return static_cast<std::int64_t>(vertices.size()) - static_cast<std::int64_t>(edges.size()) +
           static_cast<std::int64_t>(triangles.size()) - static_cast<std::int64_t>(tets.size());
}

}  // namespace ptet
