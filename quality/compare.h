#pragma once
// How good is a simplified mesh? The quality figures of `ptet stats` and of the benchmarks
// (DESIGN.md, "Quality figures"), computed from the original mesh and a simplified one.
//
// Definitions (what every number means):
//   field error   Every vertex of the original is located in the simplified mesh; the
//                 simplified field is interpolated there linearly (barycentric coordinates of
//                 the tet that contains it) and compared with the original value. The error at
//                 a vertex is |difference| / (max - min of the original field); for a field of
//                 several components, the largest such ratio over its components (each
//                 component divided by its own range; a constant component by 1). RMS and max
//                 over all original vertices.
//   outside       A vertex of the original that no simplified tet contains (closed tets,
//                 decided with the exact orientation predicate near the faces). Its simplified
//                 value is taken at the nearest point of the simplified mesh: the closest
//                 point on its boundary surface, interpolated linearly in that boundary
//                 triangle. Such vertices are counted in `outside` and enter the field error
//                 with that value.
//   vol_ratio     Sum of signed tet volumes of the simplified mesh over that of the original
//                 (inverted tets subtract).
//   hausdorff     Symmetric Hausdorff distance between the two boundary surfaces, sampled at
//                 vertices: max over the boundary vertices of each surface of the exact
//                 point-to-triangle distance to the other surface, divided by the original's
//                 bounding-box diagonal. It is vertex-to-surface: a point inside a triangle far
//                 from every vertex of that triangle's surface is not a sample.
//   nonpos        Simplified tets with exact orientation <= 0, counted as mesh/validity.h does
//                 (a corner with NaN or infinite coordinates counts too).
//   nonmanifold   Faces of the simplified mesh shared by more than two tets.
//   self_intersections  Crossing pairs of simplified boundary triangles (exact predicates, the
//                 grid search of mesh/surface_intersections.h); 0 when a coordinate is not finite.
//   dihedral      Minimum and 1st percentile (nearest rank) of all 6 * tets interior dihedral
//                 angles of the simplified mesh, in degrees.
//   region_mismatch  With region tags in both meshes (the first of "gmsh:physical", "medit:ref",
//                 "tetgen:ref", "gmsh:geometrical" both hold as whole numbers, region_tags.h): the
//                 fraction of the original's volume that the simplified mesh puts in another
//                 region, each original tet counted whole by where its centroid is located
//                 (outside every simplified tet: counted too). NaN without such tags.
//   patch_hausdorff  With tagged triangles in both meshes (TetMesh::triangles, the boundary
//                 patches): for each tag, the symmetric Hausdorff distance between the two
//                 meshes' triangles of that tag, sampled at their vertices as `hausdorff` is
//                 (infinite for a tag only one mesh has); the largest over the tags, divided by
//                 the original's bounding-box diagonal. A patch whose border moved within the
//                 surface shows here, not in `hausdorff`. NaN without tagged triangles in both.
#include "mesh/tet_mesh.h"

#include <limits>
#include <string>
#include <vector>

namespace ptet {

struct CompareOptions {
    // Point fields to compare. Empty: every point field present in both meshes under the same
    // name with the same number of components, in the original's order.
    std::vector<std::string> fields;
    bool check_self_intersections = true;
    unsigned threads = 0;  // 0: one per hardware thread
    // The cell field of region tags for region_mismatch: "auto" (the first of kRegionTagNames
    // both meshes hold), "none", or a name, which both meshes must hold as whole numbers.
    std::string regions = "auto";
};

struct FieldErrorFigures {
    std::string name;
    int components = 1;
    double range = 0;  // max - min of the original (largest over components)
    double rms = 0;
    double max = 0;
    std::int64_t max_vertex = -1;  // the original vertex where the max is reached
};

struct QualityReport {
    std::size_t original_verts = 0, original_tets = 0;
    std::size_t verts = 0, tets = 0;  // the simplified mesh's

    std::vector<FieldErrorFigures> fields;
    // The worst field: the largest RMS and the largest max over `fields` (possibly from two
    // different fields); NaN when no field was compared.
    double field_rms = std::numeric_limits<double>::quiet_NaN();
    double field_max = std::numeric_limits<double>::quiet_NaN();

    std::size_t outside = 0;          // original vertices outside the simplified mesh
    double outside_fraction = 0;      // outside / original_verts
    double original_volume = 0, volume = 0;
    double vol_ratio = 0;

    double bbox_diagonal = 0;         // of the original's points
    double hausdorff_to_simplified = 0;  // absolute: original boundary vertices -> simplified boundary
    double hausdorff_to_original = 0;    // absolute: simplified boundary vertices -> original boundary
    double hausdorff = 0;             // max of the two / bbox_diagonal

    std::size_t nonpositive_tets = 0;
    std::size_t nonmanifold_faces = 0;
    std::size_t self_intersections = 0;
    double min_dihedral_deg = std::numeric_limits<double>::quiet_NaN();
    double p01_dihedral_deg = std::numeric_limits<double>::quiet_NaN();

    double patch_hausdorff = std::numeric_limits<double>::quiet_NaN();
    std::int32_t patch_hausdorff_tag = 0;  // the tag where it is reached

    std::string region_field;  // "" without region tags in both
    double region_mismatch = std::numeric_limits<double>::quiet_NaN();
    std::size_t region_mismatched_tets = 0;
};

// Throws ptet::Error when a field named in `options.fields` is not a point field of both
// meshes with the same number of components, or `options.regions` names a field that is not
// a cell field of whole numbers in both. Precondition: both meshes have valid vertex ids
// (e.g. from read_mesh or check_validity).
QualityReport compare_meshes(const TetMesh& original, const TetMesh& simplified, const CompareOptions& options = {});

// The report as one JSON object (keys of `ptet stats --json`, plus "fields": per-field detail
// and the absolute Hausdorff distances). NaN and infinities are written as null.
std::string quality_report_json(const QualityReport& report);

// A readable multi-line summary.
std::string quality_report_text(const QualityReport& report);

}  // namespace ptet
