#pragma once
// Why a candidate collapse was refused. Every test of the simplifier answers with one of these
// instead of a bare "no", so that the refusals can be counted and reported (the "Hits" column of
// Staadt & Gross 1998, Table 2). Values are stable: reports and tests refer to them by name.
#include <array>
#include <cstdint>

namespace ptet {

enum class Refusal : std::uint8_t {
    // Static tests (Table 1 of the paper, see vertex_kinds.h).
    interior_edge_between_boundary_vertices = 0,  // case 4: an interior edge with both ends on the boundary
    dent = 1,                     // the boundary vertex would move inside (cases 2, 3 the paper's way)
    feature_edge = 2,             // a vertex of a boundary crease would leave its crease line
    corner = 3,                   // a corner of the boundary would disappear
    // Topology (Dey, Edelsbrunner, Guha, Nekhayev 1999).
    link_condition = 4,
    // Geometry, decided after the collapse is simulated.
    inverted_tet = 5,             // a surviving tet would be flat or inverted (exact orient3d)
    flat_tet = 6,                 // ... or positive but with relative volume below the threshold
    boundary_flip = 7,            // a boundary triangle would turn over (normal reversed)
    boundary_intersection = 8,    // the boundary would cross itself
};
constexpr std::size_t kRefusalCount = 9;

// Short name used by `ptet simplify --stats` ("link_condition", ...).
const char* refusal_name(Refusal reason);

using RefusalCounts = std::array<std::uint64_t, kRefusalCount>;

}  // namespace ptet
