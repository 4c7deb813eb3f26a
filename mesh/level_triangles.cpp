#include "mesh/level_triangles.h"

#include "common/first_seen.h"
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
    // The first image of each set of corners: the sets kept so far, by their sorted corners (one
    // pass, no sort).
    struct Hash {
        std::uint64_t operator()(const std::array<VertexId, 3>& s) const {
            std::uint64_t h = static_cast<std::uint64_t>(static_cast<std::uint32_t>(s[0])) * 0x9E3779B97F4A7C15ull;
            h = (h ^ static_cast<std::uint32_t>(s[1])) * 0xC2B2AE3D27D4EB4Full;
            return (h ^ static_cast<std::uint32_t>(s[2])) * 0x165667B19E3779F9ull;
        }
    };
    FirstSeen<std::array<VertexId, 3>, Hash> sets(finer.size());
    out.corners.reserve(finer.size());
    out.tags.reserve(finer.size());
    for (std::size_t i = 0; i < finer.size(); ++i) {
        Triangle c;
        for (int k = 0; k < 3; ++k) {
            const auto x = static_cast<std::size_t>(finer.corners[i][k]);
            if (x >= level_vertex.size() || level_vertex[x] < 0 || static_cast<std::size_t>(level_vertex[x]) >= vertices) {
                throw std::logic_error("triangles_at_level: a corner has no vertex at the level");
            }
            c[k] = level_vertex[x];
        }
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2] || !is_tet_face(tets, around, c)) continue;
        std::array<VertexId, 3> s = c;
        if (s[0] > s[1]) std::swap(s[0], s[1]);
        if (s[1] > s[2]) std::swap(s[1], s[2]);
        if (s[0] > s[1]) std::swap(s[0], s[1]);
        if (!sets.insert(s).second) continue;
        out.corners.push_back(c);
        out.tags.push_back(finer.tags[i]);
    }
    return out;
}

}  // namespace ptet
