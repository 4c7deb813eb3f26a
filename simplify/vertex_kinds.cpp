#include "simplify/vertex_kinds.h"

namespace ptet {

namespace {
// What a cell of the table in vertex_kinds.h asks for.
enum class Rule : std::uint8_t { allow, dent, along_boundary, along_crease, feature, corner };

constexpr Rule kPermission[4][4] = {
    // kept:  interior        surface               crease                corner
    {Rule::allow, Rule::allow, Rule::allow, Rule::allow},                                 // removed interior
    {Rule::dent, Rule::along_boundary, Rule::along_boundary, Rule::along_boundary},       // removed surface
    {Rule::feature, Rule::feature, Rule::along_crease, Rule::along_crease},               // removed crease
    {Rule::corner, Rule::corner, Rule::corner, Rule::corner},                             // removed corner
};
}  // namespace

std::optional<Refusal> static_refusal(VertexKind removed, VertexKind kept, EdgeKind edge, bool allow_dents) {
    switch (kPermission[static_cast<int>(removed)][static_cast<int>(kept)]) {
        case Rule::allow:
            return std::nullopt;
        case Rule::dent:
            // An interior edge from a boundary vertex: the paper's dent, if asked for.
            if (allow_dents) return std::nullopt;
            return Refusal::dent;
        case Rule::along_boundary:
            if (!edge.on_boundary) return Refusal::interior_edge_between_boundary_vertices;
            return std::nullopt;
        case Rule::along_crease:
            if (!edge.on_boundary) return Refusal::interior_edge_between_boundary_vertices;
            if (!edge.crease) return Refusal::feature_edge;
            return std::nullopt;
        case Rule::feature:
            return Refusal::feature_edge;
        case Rule::corner:
            return Refusal::corner;
    }
    return Refusal::corner;
}

}  // namespace ptet
