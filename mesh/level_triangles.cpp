#include "mesh/level_triangles.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>

namespace ptet {

namespace {

// The tets around each vertex, as offsets into one array.
struct VertexTets {
    std::vector<std::uint32_t> begin;
    std::vector<TetId> tets;
};

VertexTets vertex_tets_of(const std::vector<Tet>& tets, std::size_t vertices) {
    VertexTets out;
    out.begin.assign(vertices + 1, 0);
    for (const Tet& t : tets)
        for (VertexId v : t) ++out.begin[static_cast<std::size_t>(v) + 1];
    for (std::size_t v = 0; v < vertices; ++v) out.begin[v + 1] += out.begin[v];
    out.tets.resize(out.begin.back());
    std::vector<std::uint32_t> next(out.begin.begin(), out.begin.end() - 1);
    for (std::size_t t = 0; t < tets.size(); ++t)
        for (VertexId v : tets[t]) out.tets[next[static_cast<std::size_t>(v)]++] = static_cast<TetId>(t);
    return out;
}

bool holds(const Tet& t, VertexId v) { return t[0] == v || t[1] == v || t[2] == v || t[3] == v; }

}  // namespace

TaggedTriangles triangles_at_level(const TaggedTriangles& finer, const std::vector<VertexId>& level_vertex,
                                   const std::vector<Tet>& tets, std::size_t vertices) {
    TaggedTriangles out;
    out.names = finer.names;
    if (finer.empty()) return out;
    const VertexTets around = vertex_tets_of(tets, vertices);
    const auto is_face = [&](const Triangle& c) {
        const auto v = static_cast<std::size_t>(c[0]);
        for (std::uint32_t i = around.begin[v]; i < around.begin[v + 1]; ++i) {
            const Tet& t = tets[static_cast<std::size_t>(around.tets[i])];
            if (holds(t, c[1]) && holds(t, c[2])) return true;
        }
        return false;
    };
    // The images that are faces, then the first of each set of corners.
    struct Image {
        std::array<VertexId, 3> sorted;
        std::size_t triangle;
        bool operator<(const Image& o) const { return sorted != o.sorted ? sorted < o.sorted : triangle < o.triangle; }
    };
    std::vector<Triangle> image(finer.size());
    std::vector<Image> faces;
    faces.reserve(finer.size());
    for (std::size_t i = 0; i < finer.size(); ++i) {
        Triangle& c = image[i];
        for (int k = 0; k < 3; ++k) {
            const auto x = static_cast<std::size_t>(finer.corners[i][k]);
            if (x >= level_vertex.size() || level_vertex[x] < 0 || static_cast<std::size_t>(level_vertex[x]) >= vertices) {
                throw std::logic_error("triangles_at_level: a corner has no vertex at the level");
            }
            c[k] = level_vertex[x];
        }
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] || !is_face(c)) continue;
        std::array<VertexId, 3> s = c;
        std::sort(s.begin(), s.end());
        faces.push_back({s, i});
    }
    std::sort(faces.begin(), faces.end());
    std::vector<char> kept(finer.size(), 0);
    for (std::size_t j = 0; j < faces.size(); ++j) {
        if (j == 0 || faces[j].sorted != faces[j - 1].sorted) kept[faces[j].triangle] = 1;
    }
    for (std::size_t i = 0; i < finer.size(); ++i) {
        if (!kept[i]) continue;
        out.corners.push_back(image[i]);
        out.tags.push_back(finer.tags[i]);
    }
    return out;
}

}  // namespace ptet
