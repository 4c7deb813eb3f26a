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
    // The first image of each set of corners: the sets kept so far in an open-addressing table
    // of their sorted corners (one pass, no sort).
    std::size_t capacity = 16;
    while (capacity < 2 * finer.size()) capacity *= 2;
    constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;
    std::vector<std::uint32_t> table(capacity, kEmpty);  // an index into `sets`
    std::vector<std::array<VertexId, 3>> sets;
    sets.reserve(finer.size());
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
        std::uint64_t h = static_cast<std::uint64_t>(static_cast<std::uint32_t>(s[0])) * 0x9E3779B97F4A7C15ull;
        h = (h ^ static_cast<std::uint32_t>(s[1])) * 0xC2B2AE3D27D4EB4Full;
        h = (h ^ static_cast<std::uint32_t>(s[2])) * 0x165667B19E3779F9ull;
        std::size_t at = static_cast<std::size_t>(h >> 32) & (capacity - 1);
        bool seen = false;
        for (; table[at] != kEmpty; at = (at + 1) & (capacity - 1)) {
            if (sets[table[at]] == s) {
                seen = true;
                break;
            }
        }
        if (seen) continue;
        table[at] = static_cast<std::uint32_t>(sets.size());
        sets.push_back(s);
        out.corners.push_back(c);
        out.tags.push_back(finer.tags[i]);
    }
    return out;
}

}  // namespace ptet
