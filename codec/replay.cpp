#include "codec/replay.h"

#include "common/error.h"
#include "common/sort4.h"
#include "mesh/predicates.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <tuple>

namespace ptet::codec {

std::int64_t value_key(const ColumnCoding& column, double value) {
    if (column.coding == ValueCoding::quantized) {
        return static_cast<std::int64_t>(std::llround((value - column.origin) / column.step));
    }
    std::int64_t key;
    std::memcpy(&key, &value, sizeof key);
    return key;
}

double key_value(const ColumnCoding& column, std::int64_t key) {
    if (column.coding == ValueCoding::quantized) return column.origin + static_cast<double>(key) * column.step;
    double value;
    std::memcpy(&value, &key, sizeof value);
    return value;
}

void set_level_tets(ReplayState& state, std::vector<Tet> tets) {
    state.tets = std::move(tets);
    state.incident.clear();
    state.incidence_built = false;
}

void ensure_incidence(ReplayState& state) {
    if (state.incidence_built) return;
    // Room for the lists of every tet the replay is to reach (tets is reserved for them), with
    // the slack of blocks twice as large as their lists: the pool then never moves.
    const auto n = static_cast<std::size_t>(state.vertex_count());
    state.incident.assign(state.tets, n, 10 * state.tets.capacity() + 8 * n);
    state.incidence_built = true;
}

ReplayState values_only(const ReplayState& state) {
    ReplayState v;
    v.level = state.level;
    v.topology = false;
    v.input_order = false;
    v.vertex_width = state.vertex_width;
    v.cell_width = state.cell_width;
    v.vertex_values = state.vertex_values;
    v.cell_values = state.cell_values;
    v.level_tets = {state.tet_count()};
    v.input_vertex = state.input_vertex;  // its free ids are set up from these
    return v;
}

namespace {

// A star's link edges (a < b) sorted by (a, b), with the star tets holding each in increasing
// order, and each tet's edges in increasing order: star.edges, edge_begin, edge_tets, tet_edges.
// Both ways below give the same; they need the star's tets, link and link vertices.

// Any star, repeated corners included: packed keys (local index of a, local index of b, tet),
// sorted. The local indices keep the order of the vertex ids, so edges come out sorted by (a, b).
void link_edges_by_sort(Star& star) {
    const std::size_t d = star.tets.size();
    const auto local = [&](std::size_t q) { return static_cast<std::uint64_t>(star.table[star.link_slot[q]].local); };
    auto& keys = star.scratch_keys;
    keys.resize(3 * d);
    for (std::size_t i = 0; i < d; ++i) {
        const std::uint64_t l0 = local(3 * i), l1 = local(3 * i + 1), l2 = local(3 * i + 2);
        keys[3 * i] = (l0 << 42) | (l1 << 21) | i;
        keys[3 * i + 1] = (l0 << 42) | (l2 << 21) | i;
        keys[3 * i + 2] = (l1 << 42) | (l2 << 21) | i;
    }
    // Sorted as the packed keys would sort, in linear time: by b, then stably by a (keys are made
    // in increasing tet order, so equal edges keep it). Counting sorts over the local indices.
    {
        constexpr std::uint64_t kLocalMask = (std::uint64_t(1) << 21) - 1;
        auto& counts = star.scratch_radix;
        auto& sorted = star.scratch_sorted;
        sorted.resize(keys.size());
        for (const int shift : {21, 42}) {
            counts.assign(star.link_vertices.size() + 1, 0);
            for (std::uint64_t k : keys) ++counts[((k >> shift) & kLocalMask) + 1];
            for (std::size_t i = 1; i < counts.size(); ++i) counts[i] += counts[i - 1];
            for (std::uint64_t k : keys) sorted[static_cast<std::size_t>(counts[(k >> shift) & kLocalMask]++)] = k;
            keys.swap(sorted);
        }
    }
    // At most one edge per key: sized once, filled by index, trimmed.
    star.edges.resize(keys.size());
    star.edge_begin.resize(keys.size() + 1);
    star.edge_tets.resize(keys.size());
    star.tet_edges.assign(d, {-1, -1, -1});
    auto& filled = star.scratch_count;
    filled.assign(d, 0);
    constexpr std::uint64_t kTetMask = (std::uint64_t(1) << 21) - 1;
    int edge_count = 0;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        const std::uint64_t pair = keys[i] >> 21;
        if (i == 0 || pair != (keys[i - 1] >> 21)) {
            star.edges[edge_count] = {star.link_vertices[pair >> 21], star.link_vertices[pair & kTetMask]};
            star.edge_begin[edge_count] = static_cast<int>(i);
            ++edge_count;
        }
        const int t = static_cast<int>(keys[i] & kTetMask);
        star.edge_tets[i] = t;
        if (filled[t] < 3) star.tet_edges[t][filled[t]++] = edge_count - 1;
    }
    star.edges.resize(edge_count);
    star.edge_begin.resize(edge_count + 1);
    star.edge_begin[edge_count] = static_cast<int>(keys.size());
}

// A star whose tets have three distinct link corners and whose link has at most 64 vertices
// (every star of a valid mesh but the largest): the edges from each link vertex to higher ones
// are one 64-bit row, so they come out sorted by (a, b) without a sort. Several times faster
// than sorting keys.
constexpr std::size_t kRowEdgesMaxLink = 64;

void link_edges_by_rows(Star& star) {
    const std::size_t d = star.tets.size();
    const std::size_t L = star.link_vertices.size();
    const auto local = [&](std::size_t q) { return static_cast<unsigned>(star.table[star.link_slot[q]].local); };
    std::uint64_t row[kRowEdgesMaxLink];
    std::fill(row, row + L, 0);
    auto& corners = star.scratch_radix;  // the local link corners, 3 per tet
    corners.resize(3 * d);
    for (std::size_t i = 0; i < d; ++i) {
        const unsigned l0 = local(3 * i), l1 = local(3 * i + 1), l2 = local(3 * i + 2);
        corners[3 * i] = static_cast<int>(l0);
        corners[3 * i + 1] = static_cast<int>(l1);
        corners[3 * i + 2] = static_cast<int>(l2);
        row[l0] |= std::uint64_t(1) << l1 | std::uint64_t(1) << l2;
        row[l1] |= std::uint64_t(1) << l2;
    }
    // Edge (a, b) has index edge_at[a * 64 + b]; only the entries of this star's edges are read.
    auto& edge_at = star.scratch_edge_at;
    edge_at.resize(kRowEdgesMaxLink * kRowEdgesMaxLink);
    star.edges.clear();
    for (std::size_t a = 0; a < L; ++a) {
        for (std::uint64_t r = row[a]; r != 0; r &= r - 1) {
            const auto b = static_cast<std::size_t>(__builtin_ctzll(r));
            edge_at[a * kRowEdgesMaxLink + b] = static_cast<std::uint16_t>(star.edges.size());
            star.edges.push_back({star.link_vertices[a], star.link_vertices[b]});
        }
    }
    const std::size_t edge_count = star.edges.size();
    const auto index = [&](int a, int b) { return static_cast<int>(edge_at[static_cast<std::size_t>(a) * kRowEdgesMaxLink + static_cast<std::size_t>(b)]); };
    // A tet's edges (l0, l1) < (l0, l2) < (l1, l2); each edge's tets in increasing order.
    star.tet_edges.resize(d);
    star.edge_begin.assign(edge_count + 1, 0);
    for (std::size_t i = 0; i < d; ++i) {
        const int l0 = corners[3 * i], l1 = corners[3 * i + 1], l2 = corners[3 * i + 2];
        star.tet_edges[i] = {index(l0, l1), index(l0, l2), index(l1, l2)};
        for (int e : star.tet_edges[i]) ++star.edge_begin[static_cast<std::size_t>(e) + 1];
    }
    for (std::size_t e = 0; e < edge_count; ++e) star.edge_begin[e + 1] += star.edge_begin[e];
    auto& cursor = star.scratch_count;
    cursor.assign(star.edge_begin.begin(), star.edge_begin.end() - 1);
    star.edge_tets.resize(3 * d);
    for (std::size_t i = 0; i < d; ++i) {
        for (int e : star.tet_edges[i]) star.edge_tets[static_cast<std::size_t>(cursor[static_cast<std::size_t>(e)]++)] = static_cast<int>(i);
    }
}

}  // namespace

void analyse_star(const ReplayState& state, VertexId u, Star& star) {
    star.u = u;
    star.tets.assign(state.incident.begin(u), state.incident.end(u));
    const std::size_t d = star.tets.size();
    if (d >= kMaxStarTets) throw Error("vertex " + std::to_string(u) + " has " + std::to_string(d) + " tets, more than a star may hold");
    star.corner.resize(d);
    star.link.resize(3 * d);
    // The star's tets lie anywhere in the tet array: ask for all of them before the first is
    // needed, so that the cache misses overlap instead of following one another.
    for (std::size_t i = 0; i < d; ++i) __builtin_prefetch(&state.tets[star.tets[i]]);
    // The corners other than u of each corner position of u.
    static constexpr int kOthers[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    unsigned repeated = 0;  // a tet repeats a link corner (only in a damaged mesh)
    for (std::size_t i = 0; i < d; ++i) {
        const Tet& t = state.tets[star.tets[i]];
        VertexId other[3] = {0, 0, 0};
        const unsigned at_u = static_cast<unsigned>(t[0] == u) | static_cast<unsigned>(t[1] == u) << 1 |
                              static_cast<unsigned>(t[2] == u) << 2 | static_cast<unsigned>(t[3] == u) << 3;
        if ((at_u & (at_u - 1)) == 0 && at_u != 0) {
            // u once, as in every tet of a valid mesh: no branch on where.
            const int c = __builtin_ctz(at_u);
            star.corner[i] = c;
            for (int j = 0; j < 3; ++j) other[j] = t[kOthers[c][j]];
        } else {
            int n = 0;
            for (int c = 0; c < 4; ++c) {
                if (t[c] == u) {
                    star.corner[i] = c;
                } else if (n < 3) {
                    other[n++] = t[c];
                }
            }
        }
        const VertexId lo = std::min(other[0], other[1]), hi = std::max(other[0], other[1]);
        const VertexId l0 = std::min(lo, other[2]), l1 = std::max(lo, std::min(hi, other[2])), l2 = std::max(hi, other[2]);
        star.link[3 * i] = l0;
        star.link[3 * i + 1] = l1;
        star.link[3 * i + 2] = l2;
        repeated |= static_cast<unsigned>(l0 == l1) | static_cast<unsigned>(l1 == l2);
    }
    // Distinct link vertices through a small hash table of the star's own (it stays in the
    // cache, unlike a mark per vertex of the mesh), then sorted.
    std::size_t table_size = 256;
    while (table_size < 6 * d) table_size *= 2;  // at most half full: 3 d link corners
    if (star.table.size() < table_size) {
        star.table.assign(table_size, {});
        star.generation = 0;
    }
    if (++star.generation == 0) {
        std::fill(star.table.begin(), star.table.end(), Star::Slot{});
        star.generation = 1;
    }
    const std::size_t mask = star.table.size() - 1;
    star.link_slot.resize(3 * d);
    auto& found = star.scratch_keys;
    found.clear();
    for (std::size_t q = 0; q < 3 * d; ++q) {
        const VertexId x = star.link[q];
        std::size_t h = (static_cast<std::uint32_t>(x) * 0x9E3779B1u) & mask;
        while (star.table[h].generation == star.generation && star.table[h].vertex != x) h = (h + 1) & mask;
        if (star.table[h].generation != star.generation) {
            star.table[h] = {star.generation, x, 0};
            found.push_back((static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) << 32) | h);
        }
        star.link_slot[q] = static_cast<std::uint32_t>(h);
    }
    // A few dozen at most in a valid mesh: insertion sort, unless many.
    if (found.size() <= 64) {
        for (std::size_t i = 1; i < found.size(); ++i) {
            const std::uint64_t key = found[i];
            std::size_t j = i;
            for (; j > 0 && found[j - 1] > key; --j) found[j] = found[j - 1];
            found[j] = key;
        }
    } else {
        std::sort(found.begin(), found.end());
    }
    star.link_vertices.resize(found.size());
    for (std::size_t i = 0; i < found.size(); ++i) {
        star.link_vertices[i] = static_cast<VertexId>(found[i] >> 32);
        star.table[found[i] & 0xFFFFFFFFu].local = static_cast<int>(i);
    }

    if (!repeated && star.link_vertices.size() <= kRowEdgesMaxLink) {
        link_edges_by_rows(star);
    } else {
        link_edges_by_sort(star);
    }

    // Each tet's neighbours, flattened once: the search below and the moved-bit contexts walk them.
    // Every tet of each of its edges is written, and kept unless it is the tet itself (no branch
    // on it): room for the sum of the squared edge sizes, and one past it.
    std::size_t room = 1;
    for (std::size_t e = 0; e + 1 < star.edge_begin.size(); ++e) {
        const auto n = static_cast<std::size_t>(star.edge_begin[e + 1] - star.edge_begin[e]);
        room += n * n;
    }
    star.neighbour_begin.resize(d + 1);
    star.neighbours.resize(room);
    {
        int* out = star.neighbours.data();
        std::size_t n = 0;
        for (std::size_t i = 0; i < d; ++i) {
            star.neighbour_begin[i] = static_cast<int>(n);
            for (int e : star.tet_edges[i]) {
                if (e < 0) continue;
                for (int k = star.edge_begin[e]; k < star.edge_begin[e + 1]; ++k) {
                    const int j = star.edge_tets[k];
                    out[n] = j;
                    n += j != static_cast<int>(i);
                }
            }
        }
        star.neighbour_begin[d] = static_cast<int>(n);
        star.neighbours.resize(n);
    }

    // Breadth-first order over faces through u; unreached tets start new searches in order.
    // Each tet is queued once, so the queue is the order; a tet is written at the tail always
    // and kept there only if unseen (no branch on it).
    star.order.resize(d + 1);
    int* queue = star.order.data();
    auto& seen = star.scratch_seen;
    seen.assign(d, 0);
    std::size_t tail = 0;
    for (std::size_t root = 0; root < d; ++root) {
        if (seen[root]) continue;
        seen[root] = 1;
        std::size_t head = tail;
        queue[tail++] = static_cast<int>(root);
        while (head < tail) {
            const int i = queue[head++];
            for (int k = star.neighbour_begin[i]; k < star.neighbour_begin[i + 1]; ++k) {
                const int j = star.neighbours[k];
                queue[tail] = j;
                tail += seen[j] == 0;
                seen[j] = 1;
            }
        }
    }
    star.order.resize(d);
}

void apply_topology(ReplayState& state, const Star& star, VertexId v, const std::vector<char>& moved,
                    const std::vector<Tet>& created) {
    const VertexId u = star.u;
    auto& incident = state.incident;
    incident.grow_to(static_cast<std::size_t>(v) + 1);
    // v's list: the moved tets, then the re-created ones (all of which hold v).
    std::size_t moved_count = 0;
    for (std::size_t i = 0; i < star.tets.size(); ++i) moved_count += moved[i] != 0;
    incident.reserve(v, moved_count + created.size());
    // u's list is rewritten in place from the star's copy of it: the tets that stay, in order.
    std::size_t kept = 0;
    TetId* keep = incident.data(u);
    for (std::size_t i = 0; i < star.tets.size(); ++i) {
        const TetId t = star.tets[i];
        if (moved[i]) {
            state.tets[t][star.corner[i]] = v;
            incident.push(v, t);
        } else {
            keep[kept++] = t;
        }
    }
    incident.truncate(u, kept);
    for (const Tet& t : created) {
        const auto id = static_cast<TetId>(state.tets.size());
        state.tets.push_back(t);
        for (VertexId w : t) incident.push(w, id);
    }
}

VolumeSum level_volume(const ReplayState& state) {
    VolumeSum volume;
    for (const Tet& t : state.tets) volume.add(tet_volume(state, t));
    return volume;
}

int find_edge(const Star& star, VertexId a, VertexId b) {
    const std::array<VertexId, 2> key{a, b};
    const auto it = std::lower_bound(star.edges.begin(), star.edges.end(), key);
    if (it == star.edges.end() || *it != key) return -1;
    return static_cast<int>(it - star.edges.begin());
}

void checkpoint_origins(const CheckpointOrigins& o, std::size_t t, int c, std::size_t& split, VertexId out[2]) {
    out[0] = out[1] = -1;
    if (!o.level0 || !o.split_parent || !o.level_tets) return;
    if (t < o.level0->size()) {
        out[0] = (*o.level0)[t][c];
        return;
    }
    const auto& lt = *o.level_tets;
    while (split < o.split_parent->size() && split + 1 < lt.size() && static_cast<std::size_t>(lt[split + 1]) <= t) ++split;
    if (split < o.split_parent->size() && split + 1 < lt.size() && static_cast<std::size_t>(lt[split]) <= t) {
        out[0] = (*o.split_parent)[split];
        out[1] = o.base_vertices + static_cast<VertexId>(split);
    }
}

SplitForest::SplitForest(const std::vector<VertexId>& split_parent, std::size_t splits, VertexId base)
    : base_vertices(base), parent(&split_parent) {
    const std::size_t n = static_cast<std::size_t>(base) + splits;
    begin.assign(n + 1, 0);
    for (std::size_t j = 0; j < splits; ++j) ++begin[static_cast<std::size_t>(split_parent[j]) + 1];
    for (std::size_t i = 0; i < n; ++i) begin[i + 1] += begin[i];
    std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
    children.resize(splits);
    for (std::size_t j = 0; j < splits; ++j) {
        children[static_cast<std::size_t>(fill[split_parent[j]]++)] = base + static_cast<VertexId>(j);
    }
}

Tet canonical_corners(const ReplayState& state, VertexId u, VertexId v, VertexId a, VertexId b) {
    // (input id, id) packed in one word (both are non-negative), sorted.
    const auto key = [&](VertexId x) {
        return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(state.input_vertex[x])) << 32) | static_cast<std::uint32_t>(x);
    };
    std::uint64_t k[4] = {key(u), key(v), key(a), key(b)};
    sort4(k);
    return {static_cast<VertexId>(k[0] & 0xFFFFFFFFu), static_cast<VertexId>(k[1] & 0xFFFFFFFFu),
            static_cast<VertexId>(k[2] & 0xFFFFFFFFu), static_cast<VertexId>(k[3] & 0xFFFFFFFFu)};
}

const int kCornerOrders[24][4] = {
    {0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 1, 3}, {0, 2, 3, 1}, {0, 3, 1, 2}, {0, 3, 2, 1},
    {1, 0, 2, 3}, {1, 0, 3, 2}, {1, 2, 0, 3}, {1, 2, 3, 0}, {1, 3, 0, 2}, {1, 3, 2, 0},
    {2, 0, 1, 3}, {2, 0, 3, 1}, {2, 1, 0, 3}, {2, 1, 3, 0}, {2, 3, 0, 1}, {2, 3, 1, 0},
    {3, 0, 1, 2}, {3, 0, 2, 1}, {3, 1, 0, 2}, {3, 1, 2, 0}, {3, 2, 0, 1}, {3, 2, 1, 0}};

int corner_order_symbol(const Tet& canonical, const Tet& t) {
    for (int s = 0; s < 24; ++s) {
        bool same = true;
        for (int i = 0; i < 4 && same; ++i) same = t[i] == canonical[kCornerOrders[s][i]];
        if (same) return s;
    }
    return -1;
}

int orientation_context(const ReplayState& state, const Tet& t) {
    const std::size_t w = state.vertex_width;
    const auto point = [&](VertexId x) {
        const double* p = state.vertex_values.data() + static_cast<std::size_t>(x) * w;
        return Vec3{p[0], p[1], p[2]};
    };
    const Vec3 p[4] = {point(t[0]), point(t[1]), point(t[2]), point(t[3])};
    for (const Vec3& q : p) {
        // Non-finite coordinates have no orientation; the exact predicate must not see them.
        if (!std::isfinite(q[0]) || !std::isfinite(q[1]) || !std::isfinite(q[2])) return 1;
    }
    return orient3d(p[0], p[1], p[2], p[3]) + 1;
}

}  // namespace ptet::codec
