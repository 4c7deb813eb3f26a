#pragma once
// What the vsplit encoder and decoder both keep while they walk the levels: the mesh at the
// current level (tets with their current corners, vertex -> tets incidence), the values
// every vertex shows at that level, and the local analysis of a split vertex's star. Both
// sides update it through the same functions, so they cannot drift apart.
#include "codec/codec_constants.h"
#include "codec/free_ids.h"
#include "codec/incidence.h"
#include "mesh/tet_mesh.h"
#include "progressive/progressive.h"

#include <cmath>
#include <cstdint>
#include <vector>

namespace ptet::codec {

struct ColumnCoding {
    ValueCoding coding = ValueCoding::lossless;
    double origin = 0;  // quantized only
    double step = 1;    // quantized only
};

// How every chunk of one archive is to be read; the archive stores it once.
struct StreamLayout {
    Placement placement = Placement::endpoint;
    VertexId base_vertices = 0;
    std::vector<ColumnCoding> vertex_columns;  // x, y, z, then every point-field component
    std::vector<ColumnCoding> cell_columns;    // every cell-field component
};

std::int64_t value_key(const ColumnCoding& column, double value);
double key_value(const ColumnCoding& column, std::int64_t key);

struct ReplayState {
    std::size_t level = 0;     // splits applied
    bool topology = true;      // tets and incidence are kept (false: values only)
    bool input_order = false;  // input ids are kept (needs a replay from the base)
    bool vertex_ids = true;    // input vertex ids are kept (false: values only, for a cut, which needs none)
    std::size_t vertex_width = 0, cell_width = 0;
    std::vector<double> vertex_values;  // per vertex, the value it shows at this level
    std::vector<double> cell_values;    // per tet
    std::vector<Tet> tets;              // corners at this level
    Incidence incident;                        // per vertex, its tets in increasing order
    bool incidence_built = false;              // incident matches tets (ensure_incidence)
    std::vector<VertexId> split_parent;        // of every split applied
    std::vector<TetId> level_tets;             // level_tets[k] for k = 0 .. level
    std::vector<double> split_coarse_values;   // midpoint: u's value before each split
    std::vector<VertexId> input_vertex;        // with vertex_ids (the corner order is coded against them)
    std::vector<TetId> input_tet;              // input_order only
    // Stream 2: the input ids no vertex (tet) has yet, set up from input_vertex (input_tet) on
    // first use; tets only with input_order.
    FreeIds free_vertex_ids, free_tet_ids;

    VertexId vertex_count() const { return static_cast<VertexId>(vertex_values.size() / (vertex_width ? vertex_width : 1)); }
    TetId tet_count() const { return level_tets.back(); }
};

// Sets `tets` (the mesh of state.level). The incidence is built only when a split needs it
// (ensure_incidence): a level taken as it is, the base or a checkpoint, never needs it.
void set_level_tets(ReplayState& state, std::vector<Tet> tets);
void ensure_incidence(ReplayState& state);

// A replay of the values alone (heads, vertex and cell values, input vertex ids) from where
// `state` is: it decodes those sections ahead of `state`, which keeps the topology.
ReplayState values_only(const ReplayState& state);

// Sets up `free` as [0, n) less `used` unless it is already. Returns false if an id of `used` is
// outside [0, n) or repeats.
template <class Id>
bool prepare_free_ids(FreeIds& free, std::size_t n, const std::vector<Id>& used) {
    if (free.ready()) return true;
    free.reset(n);
    for (Id x : used) {
        if (x < 0 || static_cast<std::size_t>(x) >= n || !free.is_free(static_cast<std::size_t>(x))) return false;
        free.take(static_cast<std::size_t>(x));
    }
    return true;
}

// The tets around a vertex u at the current level, and how they touch each other.
struct Star {
    VertexId u = -1;
    std::vector<TetId> tets;        // increasing
    std::vector<int> corner;        // position of u in each tet
    std::vector<VertexId> link;     // every other corner, 3 per tet
    // Link edges (a < b) with the star tets holding them: edges sorted by (a, b); the tets of
    // edge e are edge_tets[edge_begin[e] .. edge_begin[e + 1]).
    std::vector<std::array<VertexId, 2>> edges;
    std::vector<int> edge_begin;
    std::vector<int> edge_tets;
    std::vector<std::array<int, 3>> tet_edges;  // the three edges of each tet
    // The tets sharing each of tet i's edges, edge by edge, each edge's in increasing index, i
    // itself left out: neighbours[neighbour_begin[i] .. neighbour_begin[i + 1]].
    std::vector<int> neighbour_begin;
    std::vector<int> neighbours;
    std::vector<int> order;                      // breadth-first over shared faces
    std::vector<VertexId> link_vertices;         // sorted, unique
    // Buffers reused from split to split.
    std::vector<std::uint64_t> scratch_keys, scratch_sorted;
    std::vector<int> scratch_radix;
    std::vector<int> scratch_count;
    std::vector<char> scratch_seen;
    std::vector<std::uint16_t> scratch_edge_at;
    // Link vertex -> its index in link_vertices: open addressing, a slot valid when it carries
    // the current generation; link_slot: the slot of each link corner.
    struct Slot {
        unsigned generation = 0;
        VertexId vertex = 0;
        int local = 0;
    };
    std::vector<Slot> table;
    std::vector<std::uint32_t> link_slot;
    unsigned generation = 0;
};
void analyse_star(const ReplayState& state, VertexId u, Star& star);

// The signed volume of a tet from the values its corners show at this level (a figure of the
// level index, not decoded data).
inline double tet_volume(const ReplayState& state, const Tet& t) {
    const std::size_t w = state.vertex_width;
    const double* p[4];
    for (int i = 0; i < 4; ++i) p[i] = state.vertex_values.data() + static_cast<std::size_t>(t[i]) * w;
    const double a[3] = {p[1][0] - p[0][0], p[1][1] - p[0][1], p[1][2] - p[0][2]};
    const double b[3] = {p[2][0] - p[0][0], p[2][1] - p[0][1], p[2][2] - p[0][2]};
    const double c[3] = {p[3][0] - p[0][0], p[3][1] - p[0][1], p[3][2] - p[0][2]};
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0])) / 6;
}

// A sum of signed tet volumes, term by term in order, and of their absolute values (the scale of
// its rounding). A split changes the total by its star's volume after the split (the star's tets,
// then the re-created ones) less its volume before (ChunkEncoder::encode sums it so).
struct VolumeSum {
    double signed_sum = 0, magnitude = 0;
    void add(double volume) {
        signed_sum += volume;
        magnitude += std::fabs(volume);
    }
    void subtract(double volume) {
        signed_sum -= volume;
        magnitude += std::fabs(volume);
    }
};
// The total signed volume of the state's level, tet by tet.
VolumeSum level_volume(const ReplayState& state);

// Kinds of link edge a re-created tet (u, v, a, b) is likely to sit on, given the moved set.
// Returns -1 if the edge is no candidate.
inline int candidate_class(const Star& star, int edge, const std::vector<char>& moved) {
    int m = 0;
    const int n = star.edge_begin[edge + 1] - star.edge_begin[edge];
    for (int k = star.edge_begin[edge]; k < star.edge_begin[edge + 1]; ++k) m += moved[star.edge_tets[k]] != 0;
    const int s = n - m;
    if (m > 0 && s > 0) return 0;
    if (m + s == 1) return m == 1 ? 1 : 2;
    return -1;
}

// Moves corner u -> v in the star tets flagged `moved` (indexed like star.tets) and appends
// the re-created tets. The caller has already appended v's value.
void apply_topology(ReplayState& state, const Star& star, VertexId v, const std::vector<char>& moved,
                    const std::vector<Tet>& created);

// Already coded face neighbours of star tet i that moved / stayed.
inline void coded_neighbours(const Star& star, int i, const std::vector<char>& coded, const std::vector<char>& moved,
                             int& moved_count, int& kept_count) {
    // Without branches: the moved bits are what is being coded, a branch on them mispredicts.
    int seen = 0, moved_seen = 0;
    for (int k = star.neighbour_begin[i]; k < star.neighbour_begin[i + 1]; ++k) {
        const int j = star.neighbours[k];
        const int counted = coded[j] != 0;
        seen += counted;
        moved_seen += counted & (moved[j] != 0);
    }
    moved_count = moved_seen;
    kept_count = seen - moved_seen;
}

// The edge (a, b) of the star's link, or -1.
int find_edge(const Star& star, VertexId a, VertexId b);

// A vertex of a re-created tet is known some time before its input id and coordinates are read
// (canonical order, orientation) and its incident list grows: start loading them.
// Only addresses inside the arrays are formed: a cut keeps no input ids, and x may be new.
inline void prefetch_vertex(const ReplayState& state, VertexId x) {
    const auto i = static_cast<std::size_t>(x);
    if (i < state.input_vertex.size()) __builtin_prefetch(state.input_vertex.data() + i);
    if (i * state.vertex_width < state.vertex_values.size()) __builtin_prefetch(state.vertex_values.data() + i * state.vertex_width);
    if (i < state.incident.vertices()) __builtin_prefetch(state.incident.header(x));
}

// The tets around x, for a split a little ahead: its list is loaded (prefetch_vertex asked for
// its header a split before) and its tets asked for, with the same tets of `also` if given (the
// encoder's finest ones). Only a hint: the split in between may still change the star, or
// create x (then there is nothing to ask for yet).
inline void prefetch_star(const ReplayState& state, VertexId x, const std::vector<Tet>* also = nullptr) {
    if (static_cast<std::size_t>(x) >= state.incident.vertices()) return;
    for (const TetId* t = state.incident.begin(x); t != state.incident.end(x); ++t) {
        __builtin_prefetch(state.tets.data() + *t);
        if (also) __builtin_prefetch(also->data() + *t);
    }
}

// The four corners of a re-created tet in canonical order: by input vertex id (ties, possible
// only in a damaged stream, by vertex id).
Tet canonical_corners(const ReplayState& state, VertexId u, VertexId v, VertexId a, VertexId b);

// The 24 corner orders, lexicographic: a tet is t[i] = canonical[kCornerOrders[symbol][i]].
extern const int kCornerOrders[24][4];
int corner_order_symbol(const Tet& canonical, const Tet& t);  // -1 if t is no reordering

// What a stream-2 checkpoint codes corners against, all known without the topology: the base
// tets at level 0 and, for each later tet, the split that re-created it. Null members: none.
struct CheckpointOrigins {
    const std::vector<Tet>* level0 = nullptr;             // the base tets, corners at level 0
    const std::vector<VertexId>* split_parent = nullptr;  // u of every split before the level
    const std::vector<TetId>* level_tets = nullptr;       // tets at levels 0, 1, ... (at least to the level)
    VertexId base_vertices = 0;
};

// The origins of a checkpoint of `state`'s level: the base tets `level0` and the splits `state`
// replayed. Both must outlive the result.
inline CheckpointOrigins origins_at(const std::vector<Tet>& level0, const ReplayState& state, VertexId base_vertices) {
    CheckpointOrigins origins;
    origins.level0 = &level0;
    origins.split_parent = &state.split_parent;
    origins.level_tets = &state.level_tets;
    origins.base_vertices = base_vertices;
    return origins;
}

// The two origin vertices of corner c of tet t (-1: none): for a base tet, its corner c at level
// 0 (and none); for a tet split j re-created, u_j and v_j. Call with t increasing: `split` (start
// at 0) follows the tets through the splits.
void checkpoint_origins(const CheckpointOrigins& origins, std::size_t t, int c, std::size_t& split, VertexId out[2]);

// The split forest of the first `splits` splits: the vertices each vertex's splits created, in
// increasing id. A checkpoint-2 corner is coded as the path from its origin down to it.
struct SplitForest {
    VertexId base_vertices = 0;
    const std::vector<VertexId>* parent = nullptr;  // split_parent
    // Per vertex below base_vertices + splits: where its children start (splits fit 32 bits, and
    // half the bytes keep more of a walk's steps in cache).
    std::vector<std::uint32_t> begin;
    std::vector<VertexId> children;
    SplitForest(const std::vector<VertexId>& split_parent, std::size_t splits, VertexId base_vertices);
    std::size_t child_count(VertexId x) const { return static_cast<std::size_t>(begin[x + 1] - begin[x]); }
    VertexId child(VertexId x, std::size_t i) const { return children[static_cast<std::size_t>(begin[x]) + i]; }
    VertexId vertices() const { return static_cast<VertexId>(begin.size() - 1); }
    VertexId parent_of(VertexId x) const { return (*parent)[static_cast<std::size_t>(x - base_vertices)]; }  // x >= base_vertices
};

// Context of the corner order: the exact orientation sign of the canonical tet at this level
// (0 negative, 1 flat or not finite, 2 positive).
int orientation_context(const ReplayState& state, const Tet& canonical);

}  // namespace ptet::codec
