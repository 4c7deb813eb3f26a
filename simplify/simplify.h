#pragma once
// The simplifier: progressive tetrahedralization by edge collapse (Staadt & Gross, IEEE Vis
// 1998), with the robustness the paper left open: the link condition, exact orientation tests
// and a complete boundary self-intersection test. See simplify/README.md for the cost terms,
// their normalisation and the static permission table.
#include "progressive/progressive.h"
#include "simplify/refusal.h"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ptet {

struct SimplifyProgress {
    std::int64_t tets_now = 0;     // tets alive
    std::int64_t tets_start = 0;
    std::int64_t tets_target = 0;
};

struct SimplifyOptions {
    // Stop once at most this many tets remain. When negative, `keep_ratio` decides.
    std::int64_t target_tets = -1;
    // Fraction of the input's tets to keep: 0.1 keeps 10 % (a 90 % reduction).
    double keep_ratio = 0.1;

    // Point fields that drive the gradient term; empty: every point field of the input.
    std::vector<std::string> fields;

    // Weights of the normalised cost terms (README.md: how they relate to the paper's 1, 500, 200).
    double w_field = 100;  // field quadric error (field_quadrics.h) / its mean over input edges
    double w_grad = 1.0;   // eq. 5: field difference along the edge / field range
    double w_vol = 1.0;    // eq. 6: volume change / mean input tet volume
    double w_equi = 0;     // eq. 7: change of edge-length spread / mean squared input edge length (off: README.md)
    double w_len = 0.25;   // edge length / mean input edge length

    Placement placement = Placement::endpoint;
    bool allow_dents = false;       // let a boundary vertex collapse onto an interior one (the paper's dent)
    double feature_angle_deg = 30;  // boundary edges whose faces' normals differ by more are creases
    // A surviving tet must keep a relative volume (geometry.h) at least this large, or at least
    // as large as the smallest one around the edge before the collapse, whichever is lower.
    double min_relative_volume = 0.02;

    // The cell field that says which region (material, zone) each tet belongs to: faces between
    // tets of different regions are kept as the boundary is (Table 1's tests, the link condition
    // in each region, no crossing), so that every level keeps each region's shape and no tet
    // moves to another. "auto": the first of the input's "gmsh:physical", "medit:ref",
    // "tetgen:ref" and "gmsh:geometrical" fields (Gmsh's volumes, when it has no physical
    // groups) that holds whole numbers (mesh/region_tags.h); "" or "none": no regions.
    std::string regions = "auto";

    // The input's tagged triangles on its boundary (TetMesh::triangles: Gmsh's physical
    // surfaces, Medit's Triangles, TetGen's .face markers) are its patches: with this set, a
    // border between two patches (or a patch and the untagged boundary) is kept as a crease
    // is, so that every level's patches keep their shape. Every level carries the triangles
    // either way (mesh/level_triangles.h). Tagged triangles inside the domain (an internal
    // surface that is no region interface): where they cut a region into pieces, the pieces are
    // kept apart as regions are, the surface kept and simplified as an interface; the others
    // (with one piece on both sides) are baffles, kept and simplified as interfaces too, their
    // free border as a crease (working_mesh.h).
    bool keep_patches = true;

    // Threads for the setup and for costing every input edge at the start: 0 uses two on meshes
    // of over 200,000 tets if the machine has two cores, 1 one, 2 or more two. The result is the
    // same either way.
    int threads = 0;

    // Called now and then while collapsing (cheap to ignore).
    std::function<void(const SimplifyProgress&)> progress;
};

enum class StopReason : std::uint8_t {
    target_reached = 0,
    no_legal_collapse = 1,  // every remaining edge is refused by some test
};
const char* stop_reason_name(StopReason reason);

struct SimplifyStats {
    std::uint64_t collapses = 0;
    std::int64_t tets_start = 0, tets_end = 0;
    std::int64_t vertices_start = 0, vertices_end = 0;
    std::int64_t tets_target = 0;
    // Tagged triangles inside the domain (keep_patches): those kept as interfaces, between the
    // pieces they cut the domain's regions into, and the others, kept as baffles.
    std::int64_t inner_interfaces = 0;
    std::int64_t baffle_triangles = 0;
    StopReason stop = StopReason::target_reached;
    // How often each test said no. Static refusals (Table 1) count the input edges they keep
    // out of the heap; the others count every time a candidate popped from the heap failed them.
    RefusalCounts refusals{};
    std::uint64_t candidates_popped = 0;  // candidates that went through the dynamic tests
    std::uint64_t edges_evaluated = 0;    // cost evaluations (initial, local updates, re-admissions)
    // Wall time of the phases: building the working state, costing every edge once, collapsing.
    double seconds_setup = 0, seconds_initial_costs = 0, seconds_collapsing = 0;
};

struct SimplifyResult {
    CollapseSequence sequence;  // feed to build_progressive()
    SimplifyStats stats;
    // The simplifier's own final mesh: surviving input tet ids (increasing) and their corners
    // in input vertex ids, as the collapses left them. extract_level() of the matching level
    // must give the same tets.
    std::vector<TetId> final_tet_ids;
    std::vector<Tet> final_tets;
    // The cell field whose regions were kept apart (region_field()), or "" for none.
    std::string region_field;
};

// The name of the cell field `options.regions` selects in `mesh`, or "" for none. Throws
// ptet::Error if a named field does not exist or is not one component of whole numbers.
std::string region_field(const TetMesh& mesh, const SimplifyOptions& options);

// Throws ptet::Error if a requested field does not exist or the options are out of range.
// Precondition: `input` is valid (check_validity): positive tets, manifold faces.
SimplifyResult simplify(const TetMesh& input, const SimplifyOptions& options = {});

// What the simplifier would say about collapsing `removed` onto `kept` in `mesh` as it is, with
// the placement of `options`: empty if every test passes, else the first refusal (tests run in
// the simplifier's order: static, link condition, tets, boundary). Throws std::logic_error if
// the two vertices share no edge.
std::optional<Refusal> check_collapse(const TetMesh& mesh, VertexId removed, VertexId kept,
                                      const SimplifyOptions& options = {});

}  // namespace ptet
