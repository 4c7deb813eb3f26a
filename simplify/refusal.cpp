#include "simplify/refusal.h"

namespace ptet {

const char* refusal_name(Refusal reason) {
    switch (reason) {
        case Refusal::interior_edge_between_boundary_vertices: return "interior_edge_between_boundary_vertices";
        case Refusal::dent: return "dent";
        case Refusal::feature_edge: return "feature_edge";
        case Refusal::corner: return "corner";
        case Refusal::link_condition: return "link_condition";
        case Refusal::inverted_tet: return "inverted_tet";
        case Refusal::flat_tet: return "flat_tet";
        case Refusal::boundary_flip: return "boundary_flip";
        case Refusal::boundary_intersection: return "boundary_intersection";
    }
    return "unknown";
}

}  // namespace ptet
