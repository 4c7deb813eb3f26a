#include "codec/encoder.h"

#include "codec/bytes.h"
#include "codec/models.h"
#include "codec/prefix_code.h"
#include "common/reused_thread.h"
#include "common/second_thread.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

namespace ptet::codec {

namespace {

std::size_t cell_width_of(const TetMesh& mesh) {
    std::size_t w = 0;
    for (const auto& f : mesh.cell_fields) w += static_cast<std::size_t>(f.components);
    return w;
}

[[noreturn]] void contract(const std::string& what) { throw std::logic_error("vsplit encoder: " + what); }

// A stream 5 section in two parts (spec/FORMAT.md 4.1): the range-coded bits, then the raw bits
// of the UInt values (the ones below each value's adaptive bits).
std::vector<std::uint8_t> two_part_section(RangeEncoder& rc, BitWriter& raw) {
    const std::vector<std::uint8_t> coded = rc.finish(), bits = raw.finish();
    std::vector<std::uint8_t> out;
    put_varint(out, coded.size());
    out.insert(out.end(), coded.begin(), coded.end());
    out.insert(out.end(), bits.begin(), bits.end());
    return out;
}

// A value section: the differences are gathered, then coded after one shift per model, the
// trailing zero bits all of the chunk's differences of that model share (29 for values that
// were float32, whose low mantissa bits are zero).
class ValueSectionWriter {
public:
    explicit ValueSectionWriter(std::size_t models) : models_(models) {}
    void add(std::size_t model, std::int64_t key, std::int64_t predicted) {
        items_.push_back({model, static_cast<std::uint64_t>(key) - static_cast<std::uint64_t>(predicted)});
    }
    std::vector<std::uint8_t> finish() {
        if (items_.empty()) return {};
        std::vector<int> shift(models_.column.size(), 64);
        for (const auto& [m, d] : items_) {
            if (d != 0) shift[m] = std::min(shift[m], __builtin_ctzll(d));
        }
        RangeEncoder rc;
        BitWriter raw;
        for (int& s : shift) {
            if (s == 64) s = 0;  // every difference 0
            rc.direct(static_cast<std::uint32_t>(s), kValueShiftBits);
        }
        // An arithmetic shift: exact, the bits shifted out are zero.
        for (const auto& [m, d] : items_) models_.column[m].encode(rc, zigzag(static_cast<std::int64_t>(d) >> shift[m]), &raw);
        return two_part_section(rc, raw);
    }

private:
    ValueModels models_;
    std::vector<std::pair<std::size_t, std::uint64_t>> items_;
};

void put_section(std::vector<std::uint8_t>& out, const std::vector<std::uint8_t>& section) {
    put_varint(out, section.size());
    out.insert(out.end(), section.begin(), section.end());
}

}  // namespace

ForestPaths::ForestPaths(const SplitForest& forest) : forest_(forest) {
    const auto n = static_cast<std::size_t>(forest.vertices());
    enter_.assign(n, 0);
    leave_.assign(n, 0);
    child_index_.assign(n, 0);
    for (VertexId x = 0; x < static_cast<VertexId>(n); ++x) {
        for (std::size_t i = 0; i < forest.child_count(x); ++i) child_index_[static_cast<std::size_t>(forest.child(x, i))] = static_cast<std::uint32_t>(i);
    }
    // Preorder by an explicit stack: (vertex, its next child to enter).
    std::uint32_t clock = 0;
    std::vector<std::pair<VertexId, std::size_t>> stack;
    for (VertexId root = 0; root < std::min(forest.base_vertices, static_cast<VertexId>(n)); ++root) {
        enter_[static_cast<std::size_t>(root)] = clock++;
        stack.push_back({root, 0});
        while (!stack.empty()) {
            auto& [x, next] = stack.back();
            if (next < forest.child_count(x)) {
                const VertexId c = forest.child(x, next++);
                enter_[static_cast<std::size_t>(c)] = clock++;
                stack.push_back({c, 0});
            } else {
                leave_[static_cast<std::size_t>(x)] = clock;
                stack.pop_back();
            }
        }
    }
}

bool ForestPaths::path(VertexId root, VertexId x, std::vector<std::uint32_t>& steps) const {
    steps.clear();
    if (!in_subtree(root, x)) return false;
    for (VertexId y = x; y != root; y = forest_.parent_of(y)) steps.push_back(child_index_[static_cast<std::size_t>(y)]);
    std::reverse(steps.begin(), steps.end());
    return true;
}

ChunkEncoder::ChunkEncoder(const Progressive& progressive, StreamLayout layout)
    : p_(progressive),
      layout_(std::move(layout)),
      forest_(progressive.split_parent, progressive.splits(), progressive.base_vertices),
      paths_(forest_) {
    vertex_width_ = vertex_value_size(p_.mesh);
    cell_width_ = cell_width_of(p_.mesh);
    if (layout_.vertex_columns.size() != vertex_width_ || layout_.cell_columns.size() != cell_width_) {
        contract("layout columns do not match the mesh's fields");
    }
}

bool ChunkEncoder::is_state_at(const ReplayState& state, std::size_t level) const {
    if (level > p_.splits() || state.level != level || state.vertex_width != vertex_width_) return false;
    const VertexId nv = p_.base_vertices + static_cast<VertexId>(level);
    const auto nt = static_cast<std::size_t>(p_.level_tets[level]);
    if (state.tets.size() != nt || state.vertex_values.size() != static_cast<std::size_t>(nv) * vertex_width_) return false;
    for (std::size_t t = 0; t < nt; ++t) {
        for (int c = 0; c < 4; ++c) {
            if (state.tets[t][c] != resolve(p_.mesh.tets[t][c], nv)) return false;
        }
    }
    std::vector<double> row(vertex_width_);
    for (VertexId x = 0; x < nv; ++x) {
        value_at(x, level, row.data());
        if (std::memcmp(row.data(), state.vertex_values.data() + static_cast<std::size_t>(x) * vertex_width_, vertex_width_ * sizeof(double)) != 0) {
            return false;
        }
    }
    return std::equal(state.input_vertex.begin(), state.input_vertex.end(), p_.input_vertex.begin(), p_.input_vertex.begin() + nv) &&
           std::equal(state.input_tet.begin(), state.input_tet.end(), p_.input_tet.begin(),
                      p_.input_tet.begin() + static_cast<std::ptrdiff_t>(nt));
}

VertexId ChunkEncoder::resolve(VertexId w, VertexId vertices) const {
    while (w >= vertices) w = p_.split_parent[static_cast<std::size_t>(w - p_.base_vertices)];
    return w;
}

void ChunkEncoder::value_at(VertexId x, std::size_t level, double* out) const {
    if (kept_vertex_changes(p_.placement)) {
        // The first split at or after `level` whose parent is x: the first child made by it.
        const VertexId* first = forest_.children.data() + forest_.begin[x];
        const VertexId* last = forest_.children.data() + forest_.begin[x + 1];
        const VertexId* it = std::lower_bound(first, last, p_.base_vertices + static_cast<VertexId>(level));
        if (it != last) {
            const auto k = static_cast<std::size_t>(*it - p_.base_vertices);
            std::copy_n(p_.split_coarse_values.begin() + static_cast<std::ptrdiff_t>(k * vertex_width_), vertex_width_, out);
            return;
        }
    }
    const Vec3& q = p_.mesh.points[x];
    out[0] = q[0];
    out[1] = q[1];
    out[2] = q[2];
    std::size_t o = 3;
    for (const auto& f : p_.mesh.point_fields) {
        for (int c = 0; c < f.components; ++c) out[o++] = f.values[static_cast<std::size_t>(x) * f.components + c];
    }
}

ReplayState ChunkEncoder::initial_state() const { return state_at(0, p_.splits()); }

ReplayState ChunkEncoder::state_at(std::size_t level, std::size_t room_to) const {
    if (level > p_.splits() || room_to < level || room_to > p_.splits()) contract("state_at: level outside the splits");
    ReplayState s;
    s.vertex_width = vertex_width_;
    s.cell_width = cell_width_;
    s.input_order = true;
    const VertexId nv = p_.base_vertices + static_cast<VertexId>(level);
    const auto nt = static_cast<std::size_t>(p_.level_tets.at(level));
    // Room for level `room_to` in every array the encoding grows, as a reader reserves it up to
    // its level: nothing is copied on the way, and the incidence pool is sized for it.
    const std::size_t n = static_cast<std::size_t>(p_.base_vertices) + room_to;
    const auto tets_to = static_cast<std::size_t>(p_.level_tets.at(room_to));
    // The level as the replay leaves it (spec/FORMAT.md 1): the values each vertex shows at the
    // level, and its first tets, each corner shown as its representative (the incidence is
    // built for the vertices there are).
    s.vertex_values.reserve(n * vertex_width_);
    s.vertex_values.resize(static_cast<std::size_t>(nv) * vertex_width_);
    for (VertexId x = 0; x < nv; ++x) value_at(x, level, s.vertex_values.data() + static_cast<std::size_t>(x) * vertex_width_);
    std::vector<Tet> tets;
    tets.reserve(tets_to);
    tets.resize(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        for (int c = 0; c < 4; ++c) tets[t][c] = resolve(p_.mesh.tets[t][c], nv);
    }
    set_level_tets(s, std::move(tets));
    ensure_incidence(s);
    s.incident.reserve_vertices(n);
    s.cell_values.reserve(tets_to * cell_width_);
    s.cell_values.resize(nt * cell_width_);
    for (std::size_t t = 0; t < nt; ++t) {
        std::size_t o = 0;
        for (const auto& f : p_.mesh.cell_fields) {
            for (int c = 0; c < f.components; ++c) {
                s.cell_values[t * cell_width_ + o++] = f.values[t * static_cast<std::size_t>(f.components) + static_cast<std::size_t>(c)];
            }
        }
    }
    s.split_parent.reserve(room_to);
    s.split_parent.assign(p_.split_parent.begin(), p_.split_parent.begin() + static_cast<std::ptrdiff_t>(level));
    s.level_tets.reserve(room_to + 1);
    s.level_tets.assign(p_.level_tets.begin(), p_.level_tets.begin() + static_cast<std::ptrdiff_t>(level + 1));
    if (kept_vertex_changes(p_.placement)) {
        s.split_coarse_values.reserve(room_to * vertex_width_);
        s.split_coarse_values.assign(p_.split_coarse_values.begin(),
                                     p_.split_coarse_values.begin() + static_cast<std::ptrdiff_t>(level * vertex_width_));
    }
    s.input_vertex.reserve(n);
    s.input_vertex.assign(p_.input_vertex.begin(), p_.input_vertex.begin() + nv);
    s.input_tet.reserve(tets_to);
    s.input_tet.assign(p_.input_tet.begin(), p_.input_tet.begin() + static_cast<std::ptrdiff_t>(nt));
    s.level = level;
    return s;
}

std::vector<std::uint8_t> ChunkEncoder::encode(ReplayState& state, std::size_t end_split, SectionBytes* bytes,
                                               std::vector<VolumeSum>* volume_delta) const {
    const std::size_t k0 = state.level;
    if (end_split < k0 || end_split > p_.splits()) contract("chunk range outside the splits");
    if (!state.topology || !state.input_order) contract("the encoder needs the full state");
    const std::size_t W = vertex_width_, Wc = cell_width_;
    const bool midpoint = kept_vertex_changes(p_.placement);

    // Sections 0, 2, 4, 5 and 6 (section 6: the tets' order and corner order).
    RangeEncoder heads_rc, topo_rc, order_rc, vertex_order_rc, arrange_rc;
    BitWriter order_raw, vertex_order_raw;  // sections 4 and 5 are in two parts
    HeadModels heads;
    ValueSectionWriter values(W * (midpoint ? 2 : 1)), cells(Wc);
    TopologyModels topo;
    OrderModels order;
    if (!prepare_free_ids(state.free_vertex_ids, p_.mesh.points.size(), state.input_vertex) ||
        !prepare_free_ids(state.free_tet_ids, p_.mesh.tets.size(), state.input_tet)) {
        contract("the input ids are no permutation");
    }
    // Rank of a free input id among the free ones, relative to the rank of a reference id.
    const auto rank_residual = [](const FreeIds& free, std::int64_t id, std::int64_t reference) {
        if (!free.is_free(static_cast<std::size_t>(id))) contract("an input id repeats");
        return zigzag(static_cast<std::int64_t>(free.rank(static_cast<std::size_t>(id))) -
                      static_cast<std::int64_t>(free.rank(static_cast<std::size_t>(reference))));
    };
    Star star;
    std::vector<char> moved, coded;
    std::vector<double> row(W), u_row(W);
    // The re-created tets at level k + 1, as (a, b) pairs beside u and v; buffers reused from
    // split to split.
    struct Created {
        Tet corners;
        VertexId a, b;
    };
    std::vector<Created> created;
    std::vector<int> canonical, remaining;  // indices into `created`
    std::vector<char> matched;
    std::vector<Tet> new_tets;

    std::size_t current_batch_end = k0;  // the batch of the split being coded ends before this split
    VertexId previous_u = -1;
    for (std::size_t k = k0; k < end_split; ++k) {
        const VertexId nv = p_.base_vertices + static_cast<VertexId>(k);
        const VertexId v = nv;
        const VertexId u = p_.split_parent[k];
        const TetId t_begin = p_.level_tets[k], t_end = p_.level_tets[k + 1];
        if (u < 0 || u >= nv || t_end < t_begin) contract("split " + std::to_string(k) + " is malformed");
        if (k == current_batch_end) {
            current_batch_end = batch_end(p_.split_parent, p_.base_vertices, k, end_split);
            heads.batch.encode(heads_rc, static_cast<std::uint64_t>(current_batch_end - k - 1));
            previous_u = -1;
        }
        // As the decoder does: the next split's star and values lie anywhere in memory, so
        // start loading them, with the finest tets its moved test reads and the split after's
        // incidence list.
        if (k + 1 < end_split) {
            const VertexId next_u = p_.split_parent[k + 1];
            prefetch_vertex(state, next_u);
            prefetch_star(state, next_u, &p_.mesh.tets);
            __builtin_prefetch(p_.mesh.tets.data() + p_.level_tets[k + 1]);
            if (k + 2 < end_split) prefetch_vertex(state, p_.split_parent[k + 2]);
        }
        heads.gap.encode(heads_rc, static_cast<std::uint64_t>(u - previous_u - 1));
        previous_u = u;
        heads.created.encode(heads_rc, static_cast<std::uint64_t>(t_end - t_begin));
        if (!input_order_in_tables_) {
            heads.input_vertex.encode(vertex_order_rc, rank_residual(state.free_vertex_ids, p_.input_vertex[v], state.input_vertex[u]),
                                      &vertex_order_raw);
            state.free_vertex_ids.take(static_cast<std::size_t>(p_.input_vertex[v]));
        }
        state.input_vertex.push_back(p_.input_vertex[v]);

        analyse_star(state, u, star);
        // Every corner the split reads from here on is u, v or a link vertex: their values
        // (volumes, orientations), input ids (corner order) and incidence lists (the re-created
        // tets join them).
        for (VertexId x : star.link_vertices) prefetch_vertex(state, x);
        // Before the values change (midpoint moves u).
        VolumeSum volume;
        if (volume_delta) {
            for (TetId t : star.tets) volume.subtract(tet_volume(state, state.tets[t]));
        }

        // Values: v's row, predicted from u's value at level k; midpoint: u's new row too.
        value_at(v, k + 1, row.data());
        const double* u_old = state.vertex_values.data() + static_cast<std::size_t>(u) * W;
        if (midpoint) {
            for (std::size_t c = 0; c < W; ++c) {
                if (value_key(layout_.vertex_columns[c], u_old[c]) !=
                    value_key(layout_.vertex_columns[c], p_.split_coarse_values[k * W + c])) {
                    contract("split " + std::to_string(k) + ": coarse value differs from the replayed one");
                }
            }
        }
        for (std::size_t c = 0; c < W; ++c) {
            const auto& col = layout_.vertex_columns[c];
            values.add(c, value_key(col, row[c]), value_key(col, u_old[c]));
        }
        if (midpoint) {
            value_at(u, k + 1, u_row.data());
            for (std::size_t c = 0; c < W; ++c) {
                const auto& col = layout_.vertex_columns[c];
                values.add(W + c, value_key(col, u_row[c]), value_key(col, u_old[c]));
            }
            state.split_coarse_values.insert(state.split_coarse_values.end(), u_old, u_old + W);
        }
        state.vertex_values.insert(state.vertex_values.end(), row.begin(), row.end());
        if (midpoint) std::copy(u_row.begin(), u_row.end(), state.vertex_values.begin() + static_cast<std::ptrdiff_t>(u) * W);

        // Topology: which star tets move to v, in breadth-first order.
        const int d = static_cast<int>(star.tets.size());
        moved.assign(d, 0);
        coded.assign(d, 0);
        for (int i = 0; i < d; ++i) {
            const VertexId fine = p_.mesh.tets[star.tets[i]][star.corner[i]];
            moved[i] = paths_.in_subtree(v, fine) ? 1 : 0;
        }
        for (int n = 0; n < d; ++n) {
            const int i = star.order[n];
            int m = 0, s = 0;
            coded_neighbours(star, i, coded, moved, m, s);
            const int ctx = n == 0 ? kFirstMovedContext : moved_context(m, s);
            topo_rc.bit(topo.moved[ctx], static_cast<unsigned>(moved[i]));
            coded[i] = 1;
        }

        created.clear();
        for (TetId t = t_begin; t < t_end; ++t) {
            Created c;
            int nu = 0, nvv = 0;
            VertexId other[4];
            int no = 0;
            for (int i = 0; i < 4; ++i) {
                c.corners[i] = resolve(p_.mesh.tets[t][i], nv + 1);
                if (c.corners[i] == u) {
                    ++nu;
                } else if (c.corners[i] == v) {
                    ++nvv;
                } else {
                    other[no++] = c.corners[i];
                }
            }
            if (nu != 1 || nvv != 1 || other[0] == other[1]) {
                contract("tet " + std::to_string(t) + " re-created by split " + std::to_string(k) +
                         " does not hold the split edge once");
            }
            c.a = std::min(other[0], other[1]);
            c.b = std::max(other[0], other[1]);
            created.push_back(c);
        }
        const int m = static_cast<int>(created.size());
        canonical.clear();
        matched.assign(static_cast<std::size_t>(m), 0);
        for (int e = 0; e < static_cast<int>(star.edges.size()); ++e) {
            const int cls = candidate_class(star, e, moved);
            if (cls < 0) continue;
            int hit = -1;
            for (int j = 0; j < m; ++j) {
                if (!matched[j] && created[j].a == star.edges[e][0] && created[j].b == star.edges[e][1]) {
                    hit = j;
                    break;
                }
            }
            topo_rc.bit(topo.candidate[cls], hit >= 0 ? 1u : 0u);
            if (hit >= 0) {
                matched[hit] = 1;
                canonical.push_back(hit);
            }
        }
        const int link_bits = bits_for(star.link_vertices.size());
        const int global_bits = bits_for(static_cast<std::uint64_t>(nv));
        const auto put_ref = [&](VertexId x) {
            const auto it = std::lower_bound(star.link_vertices.begin(), star.link_vertices.end(), x);
            if (it != star.link_vertices.end() && *it == x) {
                topo_rc.bit(topo.extra_in_link, 1);
                topo_rc.direct(static_cast<std::uint32_t>(it - star.link_vertices.begin()), link_bits);
            } else {
                topo_rc.bit(topo.extra_in_link, 0);
                topo_rc.direct(static_cast<std::uint32_t>(x), global_bits);
            }
        };
        for (int j = 0; j < m; ++j) {
            if (matched[j]) continue;
            put_ref(created[j].a);
            put_ref(created[j].b);
            canonical.push_back(j);
        }
        // Their order: Lehmer digits of the true order over the canonical one.
        remaining = canonical;
        for (int j = 0; j < m; ++j) {
            const int digit = static_cast<int>(std::find(remaining.begin(), remaining.end(), j) - remaining.begin());
            const int left = static_cast<int>(remaining.size());
            if (left <= 16) {
                topo.digit[std::min(left - 1, kPermutationContexts - 1)].encode(arrange_rc, static_cast<std::uint32_t>(digit));
            } else {
                topo.long_digit.encode(arrange_rc, static_cast<std::uint64_t>(digit));
            }
            remaining.erase(remaining.begin() + digit);
        }
        // Their corner order, relative to the order of the corners' input ids.
        new_tets.clear();
        for (int j = 0; j < m; ++j) {
            const Tet& t = created[j].corners;
            const Tet by_input_id = canonical_corners(state, u, v, created[j].a, created[j].b);
            const int symbol = corner_order_symbol(by_input_id, t);
            if (symbol < 0) contract("re-created tet of split " + std::to_string(k) + " has repeated corners");
            topo.corner_order[orientation_context(state, by_input_id)].encode(arrange_rc, static_cast<std::uint32_t>(symbol));
            new_tets.push_back(t);
        }

        // Input order, before the mesh changes (reference tets are star tets of level k).
        for (int j = 0; j < m && !input_order_in_tables_; ++j) {
            const TetId id = p_.input_tet[t_begin + j];
            if (j == 0) {
                const int e = find_edge(star, created[0].a, created[0].b);
                std::int64_t predicted = 0;
                if (e >= 0) {
                    predicted = state.input_tet[star.tets[star.edge_tets[star.edge_begin[e]]]];
                } else if (t_begin > 0) {
                    predicted = state.input_tet[t_begin - 1];
                }
                order.first_tet.encode(order_rc, rank_residual(state.free_tet_ids, id, predicted), &order_raw);
            } else {
                order.next_tet.encode(order_rc, rank_residual(state.free_tet_ids, id, p_.input_tet[t_begin + j - 1]), &order_raw);
            }
            state.free_tet_ids.take(static_cast<std::size_t>(id));
        }
        state.input_tet.insert(state.input_tet.end(), p_.input_tet.begin() + t_begin, p_.input_tet.begin() + t_end);

        apply_topology(state, star, v, moved, new_tets);
        if (volume_delta) {
            for (TetId t : star.tets) volume.add(tet_volume(state, state.tets[t]));
            for (const Tet& t : new_tets) volume.add(tet_volume(state, t));
            volume_delta->push_back(volume);
        }

        // Cell values of the re-created tets, each predicted from the tet before it.
        for (TetId t = t_begin; t < t_end; ++t) {
            std::size_t o = 0;
            for (const auto& f : p_.mesh.cell_fields) {
                for (int c = 0; c < f.components; ++c, ++o) {
                    const auto& col = layout_.cell_columns[o];
                    const double x = f.values[static_cast<std::size_t>(t) * f.components + c];
                    const std::int64_t predicted =
                        t > 0 ? value_key(col, state.cell_values[static_cast<std::size_t>(t - 1) * Wc + o]) : 0;
                    cells.add(o, value_key(col, x), predicted);
                    state.cell_values.push_back(x);
                }
            }
        }
        state.split_parent.push_back(u);
        state.level_tets.push_back(t_end);
        state.level = k + 1;
    }

    const std::size_t splits = end_split - k0;
    std::vector<std::uint8_t> sections[kSectionCount];
    sections[static_cast<int>(Section::heads)] = heads_rc.finish();
    sections[static_cast<int>(Section::vertex_values)] = values.finish();
    sections[static_cast<int>(Section::topology)] = topo_rc.finish();
    sections[static_cast<int>(Section::cell_values)] = cells.finish();
    if (!input_order_in_tables_) {
        sections[static_cast<int>(Section::input_order)] = two_part_section(order_rc, order_raw);
        sections[static_cast<int>(Section::vertex_order)] = two_part_section(vertex_order_rc, vertex_order_raw);
    }
    sections[static_cast<int>(Section::tet_order)] = arrange_rc.finish();

    std::vector<std::uint8_t> out(std::begin(kChunkMagic), std::end(kChunkMagic));
    out.push_back(kStreamMajor);
    out.push_back(kStreamMinor);
    put_varint(out, k0);
    put_varint(out, splits);
    put_varint(out, static_cast<std::uint64_t>(p_.level_tets[k0]));
    put_varint(out, static_cast<std::uint64_t>(p_.level_tets[end_split] - p_.level_tets[k0]));
    const std::size_t header = out.size();
    for (const auto& s : sections) put_section(out, s);
    if (bytes) {
        bytes->header += header;
        for (int i = 0; i < kSectionCount; ++i) bytes->section[i] += sections[i].size();
    }
    return out;
}

StreamLayout lossless_layout(const Progressive& progressive) {
    StreamLayout layout;
    layout.placement = progressive.placement;
    layout.base_vertices = progressive.base_vertices;
    layout.vertex_columns.resize(vertex_value_size(progressive.mesh));
    layout.cell_columns.resize(cell_width_of(progressive.mesh));
    return layout;
}

ChunkExpect whole_stream_expect(const Progressive& progressive) {
    ChunkExpect e;
    e.splits = progressive.splits();
    e.first_tet = static_cast<std::uint64_t>(progressive.level_tets[0]);
    e.tets = static_cast<std::uint64_t>(progressive.level_tets.back() - progressive.level_tets[0]);
    e.input_vertices = progressive.mesh.points.size();
    e.input_tets = progressive.mesh.tets.size();
    return e;
}

std::size_t batch_end(const std::vector<VertexId>& split_parent, VertexId base_vertices, std::size_t first,
                      std::size_t end) {
    const VertexId existing = base_vertices + static_cast<VertexId>(first);
    std::size_t k = first + 1;
    while (k < end && split_parent[k] > split_parent[k - 1] && split_parent[k] < existing) ++k;
    return k;
}

std::vector<std::uint8_t> encode_checkpoint(const std::vector<Tet>& tets, VertexId vertices, const CheckpointOrigins& origins,
                                            std::size_t block_tets, unsigned threads) {
    if (block_tets == 0) contract("checkpoint blocks of no tets");
    std::vector<std::uint8_t> out(std::begin(kCheckpointMagic), std::end(kCheckpointMagic));
    out.push_back(kCheckpointMajor);
    out.push_back(kCheckpointMinor);
    put_varint(out, tets.size());
    put_varint(out, static_cast<std::uint64_t>(vertices));
    // The base tets' corners are mostly repeats and ids, the re-created tets' mostly origins:
    // each kind has codes of its own.
    const std::size_t base_tets = std::min(tets.size(), origins.level0 ? origins.level0->size() : std::size_t(0));
    put_varint(out, base_tets);
    put_varint(out, block_tets);
    const int id_bits = bits_for(static_cast<std::uint64_t>(vertices));
    const std::size_t splits = static_cast<std::size_t>(vertices - origins.base_vertices);
    if (origins.split_parent && (vertices < origins.base_vertices || origins.split_parent->size() < splits)) {
        contract("checkpoint origins do not reach the level");
    }
    const std::vector<VertexId> none;
    const SplitForest forest(origins.split_parent ? *origins.split_parent : none, origins.split_parent ? splits : 0,
                             origins.base_vertices);
    const ForestPaths paths(forest);

    // Each corner's form: an origin and the path down from it, a repeat of a corner before it
    // in its block, or its id. Worked out twice, to count the symbols for the codes and then to
    // write them: no corner is kept in between (a list of all of them took most of the time,
    // the kernel clearing its pages).
    struct Corner {
        int symbol = kCheckpointRepeats;
        VertexId origin = -1;  // of the path
    };
    const auto form_of = [&](std::size_t t, int c, std::size_t& split, std::vector<std::uint32_t>& steps) {
        const VertexId x = tets[t][c];
        if (x < 0 || x >= vertices) contract("checkpoint corner outside the level");
        VertexId origin[2];
        checkpoint_origins(origins, t, c, split, origin);
        Corner corner;
        // The origins first: a corner is always in its origin's subtree when it has one,
        // mostly near its top. v (origin 1) is a child of u (origin 0): try it first.
        for (int o = 1; o >= 0; --o) {
            if (origin[o] >= 0 && paths.path(origin[o], x, steps)) {
                corner.symbol = kCheckpointOrigin + 4 * o + static_cast<int>(std::min<std::size_t>(steps.size(), kCheckpoint3Depths));
                corner.origin = origin[o];
                return corner;
            }
        }
        // Repeats only within the tet's block, which decodes on its own.
        const std::size_t block_first = t - t % block_tets;
        for (int r = 0; r < kCheckpointRepeats; ++r) {
            const std::size_t back = static_cast<std::size_t>(r / 4 + 1);
            if (t >= block_first + back && tets[t - back][r % 4] == x) {
                corner.symbol = r;
                return corner;
            }
        }
        return corner;
    };
    // The children a path names: those of vertices with more than one child (the others are
    // implied), in order.
    const auto for_each_named_child = [&](VertexId at, const std::vector<std::uint32_t>& steps, auto&& f) {
        for (std::uint32_t i : steps) {
            if (forest.child_count(at) > 1) f(i);
            at = forest.child(at, i);
        }
    };
    // Where checkpoint_origins' split cursor stands at tet t: the splits whose tets all come
    // before it (any start at or below that gives the same origins).
    const auto split_at = [&](std::size_t t) -> std::size_t {
        if (!origins.level_tets || origins.level_tets->size() < 2) return 0;
        const auto& lt = *origins.level_tets;
        const auto before = static_cast<std::size_t>(std::upper_bound(lt.begin() + 1, lt.end(), static_cast<TetId>(t)) - (lt.begin() + 1));
        return before > 0 ? before - 1 : 0;
    };
    // Big checkpoints take both cores: tets (and then blocks) split in two halves.
    const std::size_t block_count = (tets.size() + block_tets - 1) / block_tets;
    const bool two_threads = (threads == 0 ? second_thread_pays(tets.size()) : threads > 1) && block_count >= 2;
    const std::size_t half_blocks = two_threads ? block_count / 2 : block_count;

    struct Counts {
        std::vector<std::vector<std::uint64_t>> corner =
            std::vector<std::vector<std::uint64_t>>(kCheckpoint3CornerCodes, std::vector<std::uint64_t>(kCheckpoint3Symbols, 0));
        std::vector<std::uint64_t> depth = std::vector<std::uint64_t>(kCheckpoint3Counts, 0);
        std::vector<std::uint64_t> child = std::vector<std::uint64_t>(kCheckpoint3Counts, 0);
        void add(const Counts& other) {
            const auto add_to = [](std::vector<std::uint64_t>& to, const std::vector<std::uint64_t>& from) {
                for (std::size_t i = 0; i < to.size(); ++i) to[i] += from[i];
            };
            for (std::size_t k = 0; k < corner.size(); ++k) add_to(corner[k], other.corner[k]);
            add_to(depth, other.depth);
            add_to(child, other.child);
        }
    };
    const auto count_value = [](std::vector<std::uint64_t>& counts, std::uint32_t v) {
        ++counts[std::min<std::uint32_t>(v, kCheckpoint3Escape)];
    };
    const auto count_tets = [&](std::size_t first, std::size_t last, Counts& counts) {
        std::vector<std::uint32_t> steps;
        std::size_t split = split_at(first);
        for (std::size_t t = first; t < last; ++t) {
            for (int c = 0; c < 4; ++c) {
                const Corner corner = form_of(t, c, split, steps);
                ++counts.corner[(t < base_tets ? 0 : 4) + c][static_cast<std::size_t>(corner.symbol)];
                if (corner.symbol < kCheckpointOrigin) continue;
                if (steps.size() >= static_cast<std::size_t>(kCheckpoint3Depths)) {
                    count_value(counts.depth, static_cast<std::uint32_t>(steps.size() - kCheckpoint3Depths));
                }
                for_each_named_child(corner.origin, steps, [&](std::uint32_t i) { count_value(counts.child, i); });
            }
        }
    };
    Counts counts, other_counts;
    const std::size_t split_tet = std::min(tets.size(), half_blocks * block_tets);
    if (two_threads) {
        run_alongside([&] { count_tets(split_tet, tets.size(), other_counts); }, [&] { count_tets(0, split_tet, counts); });
    } else {
        count_tets(0, split_tet, counts);
    }
    counts.add(other_counts);

    BitWriter table_bits;
    std::vector<PrefixEncoder> corner_codes;
    for (const auto& c : counts.corner) {
        corner_codes.emplace_back(code_lengths(c));
        corner_codes.back().write_lengths(table_bits);
    }
    const PrefixEncoder depth_code(code_lengths(counts.depth)), child_code(code_lengths(counts.child));
    depth_code.write_lengths(table_bits);
    child_code.write_lengths(table_bits);
    const std::vector<std::uint8_t> tables = table_bits.finish();
    put_varint(out, tables.size());
    out.insert(out.end(), tables.begin(), tables.end());

    std::vector<std::vector<std::uint8_t>> blocks(block_count);
    const auto write_blocks = [&](std::size_t first_block, std::size_t last_block) {
        std::vector<std::uint32_t> steps;
        BitWriter bits;
        const auto put_value = [&](const PrefixEncoder& code, std::uint32_t v) {
            code.put(bits, std::min<std::uint32_t>(v, kCheckpoint3Escape));
            if (v >= static_cast<std::uint32_t>(kCheckpoint3Escape)) bits.put(v, 32);
        };
        for (std::size_t b = first_block; b < last_block; ++b) {
            const std::size_t first = b * block_tets, last = std::min(tets.size(), first + block_tets);
            std::size_t split = split_at(first);
            for (std::size_t t = first; t < last; ++t) {
                for (int c = 0; c < 4; ++c) {
                    const Corner corner = form_of(t, c, split, steps);
                    corner_codes[(t < base_tets ? 0 : 4) + static_cast<std::size_t>(c)].put(bits, static_cast<std::uint32_t>(corner.symbol));
                    if (corner.symbol == kCheckpointRepeats) {
                        bits.put(static_cast<std::uint32_t>(tets[t][c]), id_bits);
                    } else if (corner.symbol >= kCheckpointOrigin) {
                        if (steps.size() >= static_cast<std::size_t>(kCheckpoint3Depths)) {
                            put_value(depth_code, static_cast<std::uint32_t>(steps.size() - kCheckpoint3Depths));
                        }
                        for_each_named_child(corner.origin, steps, [&](std::uint32_t i) { put_value(child_code, i); });
                    }
                }
            }
            blocks[b] = bits.finish();
        }
    };
    if (two_threads) {
        run_alongside([&] { write_blocks(half_blocks, block_count); }, [&] { write_blocks(0, half_blocks); });
    } else {
        write_blocks(0, half_blocks);
    }
    for (const auto& b : blocks) put_varint(out, b.size());
    for (const auto& b : blocks) out.insert(out.end(), b.begin(), b.end());
    return out;
}

std::vector<std::uint8_t> encode_input_id_table(InputIdTable kind, const std::vector<std::int32_t>& ids) {
    const std::uint8_t* magic = kind == InputIdTable::tets ? kInputTetTableMagic : kInputVertexTableMagic;
    std::vector<std::uint8_t> out(magic, magic + 4);
    out.push_back(kInputIdTableMajor);
    out.push_back(kInputIdTableMinor);
    put_varint(out, ids.size());
    const int width = bits_for(ids.size());
    BitWriter bits;
    for (const std::int32_t id : ids) {
        if (id < 0 || static_cast<std::size_t>(id) >= ids.size()) contract("an input id outside the table");
        bits.put(static_cast<std::uint64_t>(id), width);
    }
    const std::vector<std::uint8_t> packed = bits.finish();
    out.insert(out.end(), packed.begin(), packed.end());
    return out;
}

}  // namespace ptet::codec
