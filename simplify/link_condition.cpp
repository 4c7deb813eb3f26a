#include "simplify/link_condition.h"

#include <algorithm>
#include <limits>

namespace ptet {

namespace {
constexpr VertexId kVirtual = std::numeric_limits<VertexId>::max();  // ω

std::uint64_t edge_key(VertexId x, VertexId y) {
    if (x > y) std::swap(x, y);
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | static_cast<std::uint32_t>(y);
}

template <class T>
void sort_unique(std::vector<T>& v) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

// Size of the intersection of two sorted unique vectors.
template <class T>
std::size_t common_count(const std::vector<T>& x, const std::vector<T>& y) {
    std::size_t i = 0, j = 0, n = 0;
    while (i < x.size() && j < y.size()) {
        if (x[i] < y[j]) {
            ++i;
        } else if (y[j] < x[i]) {
            ++j;
        } else {
            ++n;
            ++i;
            ++j;
        }
    }
    return n;
}

// Lk(v) restricted to simplices without `other` (the other end of the edge): vertices, edges
// and triangles, with the virtual cone over the boundary.
void link_without(const WorkingMesh& mesh, VertexId v, VertexId other, const std::vector<TetId>& tets_only_v,
                  const std::vector<TetId>& shared, const std::vector<TriangleId>& triangles_of_v,
                  std::vector<VertexId>& vertices, std::vector<std::uint64_t>& edges,
                  std::vector<std::array<VertexId, 3>>& triangles) {
    vertices.clear();
    edges.clear();
    triangles.clear();
    for (TetId t : tets_only_v) {
        std::array<VertexId, 3> face;
        int k = 0;
        for (VertexId x : mesh.tets[t]) {
            if (x != v) face[k++] = x;
        }
        std::sort(face.begin(), face.end());
        triangles.push_back(face);
        for (int i = 0; i < 3; ++i) vertices.push_back(face[i]);
        edges.push_back(edge_key(face[0], face[1]));
        edges.push_back(edge_key(face[0], face[2]));
        edges.push_back(edge_key(face[1], face[2]));
    }
    for (TetId t : shared) {
        // Tet (v, other, x, y): its simplices without `other` in Lk(v) are x, y and xy.
        VertexId xy[2];
        int k = 0;
        for (VertexId x : mesh.tets[t]) {
            if (x != v && x != other) xy[k++] = x;
        }
        vertices.push_back(xy[0]);
        vertices.push_back(xy[1]);
        edges.push_back(edge_key(xy[0], xy[1]));
    }
    if (!triangles_of_v.empty()) vertices.push_back(kVirtual);
    for (TriangleId t : triangles_of_v) {
        // Virtual tet (ω, v, x, y): ω, ωx, ωy and, if `other` is not among x, y, ωxy.
        VertexId xy[2];
        int k = 0;
        bool touches_other = false;
        for (VertexId x : mesh.triangles[t]) {
            if (x == v) continue;
            if (x == other) {
                touches_other = true;
                continue;
            }
            xy[k++] = x;
        }
        for (int i = 0; i < k; ++i) edges.push_back(edge_key(kVirtual, xy[i]));
        if (!touches_other) {
            std::array<VertexId, 3> face{xy[0], xy[1], kVirtual};
            std::sort(face.begin(), face.end());
            triangles.push_back(face);
        }
    }
    sort_unique(vertices);
    sort_unique(edges);
    sort_unique(triangles);
}

}  // namespace

bool LinkCondition::holds(const WorkingMesh& mesh, const EdgeNeighbourhood& e) {
    auto& tris_a = tris_a_;
    auto& tris_b = tris_b_;
    tris_a.clear();
    tris_b.clear();
    tris_a.insert(tris_a.end(), e.triangles_shared.begin(), e.triangles_shared.end());
    tris_a.insert(tris_a.end(), e.triangles_only_a.begin(), e.triangles_only_a.end());
    tris_b.insert(tris_b.end(), e.triangles_shared.begin(), e.triangles_shared.end());
    tris_b.insert(tris_b.end(), e.triangles_only_b.begin(), e.triangles_only_b.end());
    link_without(mesh, e.a, e.b, e.only_a, e.shared, tris_a, va_, ea_, ta_);
    link_without(mesh, e.b, e.a, e.only_b, e.shared, tris_b, vb_, eb_, tb_);

    // Lk(ab): the opposite edges of the tets around ab, and ω x for every boundary triangle abx.
    vab_.clear();
    eab_.clear();
    for (TetId t : e.shared) {
        VertexId xy[2];
        int k = 0;
        for (VertexId x : mesh.tets[t]) {
            if (x != e.a && x != e.b) xy[k++] = x;
        }
        vab_.push_back(xy[0]);
        vab_.push_back(xy[1]);
        eab_.push_back(edge_key(xy[0], xy[1]));
    }
    if (!e.triangles_shared.empty()) vab_.push_back(kVirtual);
    for (TriangleId t : e.triangles_shared) {
        for (VertexId x : mesh.triangles[t]) {
            if (x != e.a && x != e.b) eab_.push_back(edge_key(kVirtual, x));
        }
    }
    sort_unique(vab_);
    sort_unique(eab_);

    if (common_count(va_, vb_) != vab_.size()) return false;
    if (common_count(ea_, eb_) != eab_.size()) return false;
    return common_count(ta_, tb_) == 0;
}

}  // namespace ptet
