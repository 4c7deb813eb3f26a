#pragma once
// The static tests of Staadt & Gross 1998 (Table 1) as a permission table.
//
// Every vertex has a kind: interior; surface (on the boundary, on no crease); crease (on exactly
// two boundary feature edges, i.e. inside a crease line); corner (on one or more than two
// feature edges, where the crease line turns by more than the feature angle, or on a boundary
// that is not a disk around it). The paper calls boundary edges
// and vertices "sharp". A half-edge collapse moves `removed` onto `kept`; the table says, by the
// two kinds, what the edge between them must be for that to keep the shape of the domain:
//
//   removed \ kept   interior        surface         crease          corner
//   interior         yes (case 1)    yes (case 2/3)  yes (case 2/3)  yes (case 2/3)
//   surface          dent            along boundary  along boundary  along boundary
//   crease           no: feature     no: feature     along crease    along crease
//   corner           no: corner      no: corner      no: corner      no: corner
//
// "dent": the paper's cases 2 and 3 collapsed towards the interior, denting the boundary;
//         allowed only with SimplifyOptions::allow_dents.
// "along boundary": the edge must be a boundary edge; an interior edge between two boundary
//         vertices (case 4) is never collapsed: it would glue two parts of the boundary.
// "along crease": the edge must itself be a feature edge, so the crease line only shortens.
#include "simplify/refusal.h"

#include <cstdint>
#include <optional>

namespace ptet {

enum class VertexKind : std::uint8_t { interior = 0, surface = 1, crease = 2, corner = 3 };

struct EdgeKind {
    bool on_boundary = false;  // a boundary triangle contains the edge
    bool crease = false;       // the edge is a boundary feature edge
};

// Empty when the collapse of `removed` onto `kept` passes the static tests.
std::optional<Refusal> static_refusal(VertexKind removed, VertexKind kept, EdgeKind edge, bool allow_dents);

}  // namespace ptet
