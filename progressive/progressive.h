#pragma once
// The progressive tetrahedralization of Staadt & Gross, "Progressive Tetrahedralizations",
// IEEE Visualization 1998: a coarse base mesh M0 and an ordered list of vertex splits, each
// undoing one edge collapse, that rebuild every finer level up to the input Mn.
//
// Representation. Collapses only delete or deform tets, never create them, so every tet of a
// level is the image of exactly one input tet. Progressive therefore keeps the input itself,
// renumbered so that every level is a prefix of both arrays:
//   - vertices in the order they appear while refining (base vertices first, then the vertex
//     each split creates),
//   - tets in the order they appear (base tets first, then the tets each split re-creates).
// Level k (k splits applied) has vertices [0, base_vertices + k) and tets [0, level_tets[k]);
// a tet's corner w is shown at level k as its representative: w itself if w exists at that
// level, else the representative of split_parent of w (the vertex it was collapsed onto).
// With endpoint placement every level's vertices carry their original coordinates and field
// values, so the whole hierarchy is lossless with nothing beyond the input to store.
#include "mesh/tet_mesh.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ptet {

// Numbers on the wire: never change them.
enum class Placement : std::uint8_t {
    endpoint = 0,  // half-edge collapse: the kept vertex stays where it is
    midpoint = 1,  // the paper's choice: the kept vertex moves to the edge midpoint, fields averaged
    fitted = 2,    // the kept vertex stays; its cost fields take the values that fit the field
                   // best over the tets merged into it (simplify/field_quadrics.h)
    quadric = 3,   // the kept vertex stays, or (both ends interior) moves along the edge to where
                   // its field quadric is least if that costs less; cost fields fitted as for `fitted`
};

constexpr Placement kPlacements[] = {Placement::endpoint, Placement::midpoint, Placement::fitted, Placement::quadric};
// The names archives and the command line give them, and back (nullopt for no placement).
const char* placement_name(Placement p);
std::optional<Placement> placement_named(const std::string& name);

// Every placement but endpoint changes the kept vertex's value: a split records it.
inline bool kept_vertex_changes(Placement p) { return p != Placement::endpoint; }

// One edge collapse, in input vertex ids: `removed` disappears and its tets go to `kept`.
struct Collapse {
    VertexId removed;
    VertexId kept;
};

// What the simplifier produces, in the order it collapsed.
struct CollapseSequence {
    Placement placement = Placement::endpoint;
    std::vector<Collapse> collapses;
    // kept_vertex_changes(placement) only: after each collapse, the kept vertex's xyz followed by its
    // point-field components (all fields, in mesh order): vertex_value_size() doubles each.
    std::vector<double> kept_values;
    // Optional, one per collapse: its layer (simplify/split_layers.h). Collapses of one layer do not
    // depend on each other; a collapse's layer is above the layer of every earlier one it depends on.
    std::vector<std::uint32_t> layer;
};

// The same collapses, reordered so that each layer's come together: layers in increasing order,
// and within a layer in decreasing id of the kept vertex in the progressive order, so that the
// splits of one layer come with their split vertices in increasing id (a batch, which the archive
// codes as gaps). The input and the coarsest mesh are the same as those of `sequence`, and every
// level is valid when every level of `sequence` is (split_layers.h says why). Without layers,
// `sequence` as it is. Throws std::logic_error if the layers contradict the collapses. Pass the
// sequence with std::move when it is not needed after: it is reordered in place, one array at a
// time.
CollapseSequence batch_collapses(CollapseSequence sequence, VertexId vertices);

// Doubles per vertex value: 3 coordinates and every point-field component.
std::size_t vertex_value_size(const TetMesh& mesh);

struct Progressive {
    TetMesh mesh;                       // the input, renumbered (see above)
    std::vector<VertexId> input_vertex; // renumbered vertex -> its id in the input
    std::vector<TetId> input_tet;       // renumbered tet -> its id in the input
    VertexId base_vertices = 0;
    // Split k creates vertex base_vertices + k out of split_parent[k] (< base_vertices + k).
    std::vector<VertexId> split_parent;
    // level_tets[k]: tets at level k, for k = 0 .. splits(); the last is mesh.tet_count().
    std::vector<TetId> level_tets;
    Placement placement = Placement::endpoint;
    // kept_vertex_changes(placement) only: for split k, the splitting vertex's value at level k (before the
    // split), vertex_value_size(mesh) doubles each.
    std::vector<double> split_coarse_values;
    // The input's tagged triangles (boundary patches), in the input's vertex ids: the finest
    // level in the input's order carries them as they are (restore_input), every level in the
    // renumbered order their images at that level (extract_level, mesh/level_triangles.h).
    TaggedTriangles input_triangles;

    std::size_t splits() const { return split_parent.size(); }
    std::size_t finest_level() const { return split_parent.size(); }
    VertexId vertices_at(std::size_t level) const { return base_vertices + static_cast<VertexId>(level); }
    TetId tets_at(std::size_t level) const { return level_tets[level]; }
};

// Builds the hierarchy from the input and the collapses performed on it. Precondition (the
// simplifier's contract): each collapse names two vertices that exist at that point and share
// an edge; throws std::logic_error otherwise.
Progressive build_progressive(const TetMesh& input, const CollapseSequence& sequence);

// Level `level` in renumbered order (vertex i of the result is Progressive vertex i), with the
// input's tagged triangles as they are at that level.
TetMesh extract_level(const Progressive& progressive, std::size_t level);

// The finest level in the input's own order: equal to the input bit for bit, its tagged
// triangles included.
TetMesh restore_input(const Progressive& progressive);

// The smallest level with at least `tets` tets (the finest if none has that many).
std::size_t level_with_tets(const Progressive& progressive, std::int64_t tets);

}  // namespace ptet
