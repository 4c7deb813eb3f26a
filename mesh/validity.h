#pragma once
// The validity report of `ptet check`, also used by tests and `ptet stats`.
#include "mesh/tet_mesh.h"

#include <string>
#include <vector>

namespace ptet {

struct ValidityOptions {
    bool check_self_intersections = true;  // boundary surface self-intersections
    std::size_t examples = 5;              // offending ids kept per problem
};

struct ValidityProblem {
    std::string what;                 // e.g. "tets with volume <= 0"
    std::size_t count = 0;
    std::vector<std::int64_t> examples;  // first offending ids (vertex, tet or face)
};

struct ValidityReport {
    std::size_t ids_out_of_range = 0;      // tets with a corner id outside [0, vertex count)
    std::size_t non_finite_points = 0;     // NaN or Inf coordinates
    std::size_t nonpositive_tets = 0;      // exact orientation <= 0
    std::size_t duplicate_tets = 0;        // same four vertices as an earlier tet
    std::size_t nonmanifold_faces = 0;     // faces shared by more than two tets
    std::size_t unused_vertices = 0;       // vertices no tet uses
    std::size_t boundary_self_intersections = 0;  // crossing pairs of boundary triangles
    std::size_t stray_triangles = 0;       // tagged triangles (TetMesh::triangles) that are no face of a tet
    std::size_t boundary_faces = 0;
    // Not a problem: pairs of boundary triangles lying on each other across a seam of
    // coincident vertices (see surface_intersections.h). Reported so that a user sees the seam.
    std::size_t boundary_seam_contacts = 0;
    std::vector<ValidityProblem> problems; // the non-zero counts above, with examples

    bool valid() const { return problems.empty(); }
};

ValidityReport check_validity(const TetMesh& mesh, const ValidityOptions& options = {});

}  // namespace ptet
