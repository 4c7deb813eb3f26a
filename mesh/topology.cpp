#include "mesh/topology.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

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

bool is_tet_face(const std::vector<Tet>& tets, const VertexTets& around, const Triangle& corners) {
    return std::any_of(around.begin(corners[0]), around.end(corners[0]),
                       [&](TetId t) { return tet_holds(tets[t], corners[1]) && tet_holds(tets[t], corners[2]); });
}

std::size_t tets_on_face(const std::vector<Tet>& tets, const VertexTets& around, const Triangle& corners) {
    return tets_on_face(tets, around.begin(corners[0]), around.end(corners[0]), corners);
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

// A face as its corners in increasing order, and where it sits (tet * 4 + face).
struct FaceKey {
    VertexId a, b, c;
    std::uint32_t slot;
};

bool same_face(const FaceKey& x, const FaceKey& y) { return x.a == y.a && x.b == y.b && x.c == y.c; }
bool face_before(const FaceKey& x, const FaceKey& y) {
    return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.c != y.c ? x.c < y.c : x.slot < y.slot;
}

FaceKey face_key(const Tet& t, std::size_t tet, int f) {
    VertexId a = t[kTetFaceCorners[f][0]], b = t[kTetFaceCorners[f][1]], c = t[kTetFaceCorners[f][2]];
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return {a, b, c, static_cast<std::uint32_t>(tet * 4 + static_cast<std::size_t>(f))};
}

}  // namespace

FaceAdjacency face_adjacency(const std::vector<Tet>& tets) {
    if (tets.size() >= (std::size_t(1) << 30)) throw std::length_error("face_adjacency: 2^30 tets or more");
    // The faces bucketed by their smallest corner (a counting sort: one bucket per vertex of a
    // mesh with fewer vertices than tets, as every real one has), then each small bucket sorted.
    // Matching faces meet in one bucket; sorting all of them as one list took several times as
    // long on a mesh of a million tets.
    std::size_t buckets = 1;
    while (buckets < tets.size()) buckets *= 2;
    const std::uint32_t mask = static_cast<std::uint32_t>(buckets - 1);
    const auto bucket_of = [mask](VertexId a) { return static_cast<std::size_t>(static_cast<std::uint32_t>(a) & mask); };
    // Each face's key is made twice, to count and to place it: a list of them in tet order to
    // place from would take as much memory again.
    std::vector<std::uint32_t> begin(buckets + 1, 0);
    for (std::size_t t = 0; t < tets.size(); ++t) {
        for (int f = 0; f < 4; ++f) ++begin[bucket_of(face_key(tets[t], t, f).a) + 1];
    }
    for (std::size_t k = 0; k < buckets; ++k) begin[k + 1] += begin[k];
    std::vector<FaceKey> keys(4 * tets.size());
    {
        std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
        for (std::size_t t = 0; t < tets.size(); ++t) {
            for (int f = 0; f < 4; ++f) {
                const FaceKey key = face_key(tets[t], t, f);
                keys[fill[bucket_of(key.a)]++] = key;
            }
        }
    }
    FaceAdjacency adj;
    adj.neighbor.assign(tets.size(), {kNoNeighbor, kNoNeighbor, kNoNeighbor, kNoNeighbor});
    for (std::size_t k = 0; k < buckets; ++k) {
        FaceKey* first = keys.data() + begin[k];
        FaceKey* last = keys.data() + begin[k + 1];
        if (last - first <= 32) {
            for (FaceKey* x = first + 1; x < last; ++x) {
                const FaceKey key = *x;
                FaceKey* y = x;
                for (; y > first && face_before(key, *(y - 1)); --y) *y = *(y - 1);
                *y = key;
            }
        } else {
            std::sort(first, last, face_before);
        }
        for (FaceKey* i = first; i < last;) {
            FaceKey* j = i + 1;
            while (j < last && same_face(*j, *i)) ++j;
            if (j - i == 2) {
                const auto x = i[0].slot, y = i[1].slot;
                adj.neighbor[x / 4][x % 4] = static_cast<TetId>(y / 4);
                adj.neighbor[y / 4][y % 4] = static_cast<TetId>(x / 4);
            } else if (j - i > 2) {
                ++adj.nonmanifold_faces;
                for (FaceKey* q = i; q < j; ++q) adj.neighbor[q->slot / 4][q->slot % 4] = kNonManifoldFace;
            }
            i = j;
        }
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
