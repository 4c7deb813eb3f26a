#include "mesh/level_triangles.h"

#include "mesh/topology.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <stdexcept>

namespace ptet {

TaggedTriangles triangles_at_level(const TaggedTriangles& finer, const std::vector<VertexId>& level_vertex,
                                   const std::vector<Tet>& tets, std::size_t vertices) {
    TaggedTriangles out;
    out.names = finer.names;
    if (finer.empty()) return out;
    const VertexTets around = vertex_tets(tets, vertices);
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
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] || !is_tet_face(tets, around, c)) continue;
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
