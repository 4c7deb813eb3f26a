#pragma once
// The cost of a collapse, after Staadt & Gross 1998, eq. 4-7, each term normalised so that one
// set of default weights works on any mesh (README.md has the mapping to the paper's weights):
//
//   cost = w_field * field quadric error / its mean over input edges   (field_quadrics.h)
//        + w_grad * Σ_fields gradient / range      (eq. 5: |s_a - s_b| along the edge)
//        + w_vol  * |ΔV| / mean input tet volume    (eq. 6: volume change of the tets around the edge)
//        + w_equi * Δσ / mean squared input edge    (eq. 7: change of edge-length spread, equilateral shape;
//                                                    σ on squared lengths, see costs.cpp)
//        + w_len  * |a - b| / mean input edge length
//
// The sum is divided by the square of the number of tets the collapse removes (the tets around
// the edge): see costs.cpp.
//
// Vector fields: each component is scaled by its own range, and the field contributes the root
// mean square of its scaled component differences, so a 3-vector weighs as much as a scalar.
#include "mesh/tet_mesh.h"
#include "simplify/edge_neighbourhood.h"
#include "simplify/field_quadrics.h"
#include "simplify/simplify.h"

#include <vector>

namespace ptet {

class CollapseCost {
public:
    // Reads the input's points, tets and point fields (and nothing else: the simplifier builds it
    // while another thread builds the working mesh on the same points and tets). Throws
    // ptet::Error if a field named in options.fields is not one of `point_fields`.
    CollapseCost(const std::vector<Vec3>& points, const std::vector<Tet>& tets, const std::vector<Field>& point_fields,
                 const SimplifyOptions& options);

    // Cost of moving `removed` onto `kept` (both ends of `edge`), the surviving vertex placed at
    // `position`; `kept_moves` when that is not where `kept` already is (midpoint placement).
    double cost(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, VertexId removed, VertexId kept,
                const Vec3& position, bool kept_moves) const;

    // Quadric placement: the kept vertex stays, or moves along the edge to where its merged
    // field quadric with the values fitted there is least (FieldQuadrics::Segment) when that is
    // more than `min_move` of the edge away; whichever costs less. The terms that do not depend
    // on the place are computed once. `reverse_cost`, if given, gets the cost of the reverse
    // collapse (`kept` onto `removed`, which stays): the far end of the same segment.
    struct Place {
        Vec3 position;
        bool moves = false;
        double cost = 0;
    };
    Place quadric_place(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, VertexId removed, VertexId kept,
                        double min_move, double* reverse_cost = nullptr) const;
    // Where quadric_place() moves the kept vertex to when it moves.
    Vec3 quadric_target(const WorkingMesh& mesh, VertexId removed, VertexId kept) const;

    // A collapse happened: the kept vertex inherits the removed one's field quadric; with
    // midpoint placement (`kept_moves`) it gets the mean of both ends' cost values, with fitted
    // and quadric placement the values that fit the merged quadric best at `position`.
    void collapsed(VertexId removed, VertexId kept, const Vec3& position, bool kept_moves);

    // The cost fields' current values at `v`, and where each column sits among all the input's
    // point-field components (in field order).
    const double* values_of(VertexId v) const { return values_.data() + static_cast<std::size_t>(v) * width_; }
    const std::vector<int>& columns_in_all_fields() const { return column_in_all_; }

    // The edge-length spread of every tet is cached; call after tets deformed.
    void update_spread(const WorkingMesh& mesh, const std::vector<TetId>& tets);

private:
    // The terms that depend on where the kept vertex goes, and those that do not.
    // `field_error`: the field term's error when the caller has it already.
    double placed_terms(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, VertexId removed, VertexId kept,
                        const Vec3& position, bool kept_moves, const double* field_error = nullptr) const;
    double unplaced_terms(const WorkingMesh& mesh, VertexId removed, VertexId kept) const;
    static double per_removed_tet(const EdgeNeighbourhood& edge, double cost);
    double gradient_term(VertexId a, VertexId b) const;
    double inverse_mean_edge_error(const std::vector<Vec3>& points, const std::vector<Tet>& tets) const;
    double field_error_term(VertexId removed, VertexId kept, const Vec3& position, bool kept_moves) const;
    static double boundary_volume_change(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, VertexId removed,
                                         VertexId kept, const Vec3& position, bool kept_moves);

    struct FieldColumns {
        int first = 0;       // first column in values_
        int components = 1;
    };
    std::vector<FieldColumns> fields_;
    std::vector<double> inverse_range_;  // per column; 0 for a constant component
    std::vector<double> min_, max_;      // per column, the input's range (fitted values stay in it)
    std::vector<int> column_in_all_;
    int width_ = 0;
    std::vector<double> values_;         // the cost fields' values, width_ per vertex
    std::vector<double> spread_;         // per tet, its current edge-length spread
    FieldQuadrics quadrics_;
    bool fit_ = false;                            // fitted placement
    void fitted_values(VertexId removed, VertexId kept, const Vec3& position, double* out) const;
    std::vector<double> scratch_values_;  // collapsed(), fitted: the fit of both quadrics
    double inverse_field_error_scale_ = 1;

    double w_field_, w_grad_, w_vol_, w_equi_, w_len_;
    double inverse_mean_volume_ = 1, inverse_mean_squared_edge_ = 1, inverse_mean_edge_ = 1;
};

}  // namespace ptet
