#include "progressive/progressive.h"

#include "common/reused_thread.h"
#include "common/second_thread.h"
#include "mesh/level_triangles.h"
#include "mesh/topology.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <thread>
#include <type_traits>

namespace ptet {

const char* placement_name(Placement p) {
    switch (p) {
        case Placement::endpoint: return "endpoint";
        case Placement::midpoint: return "midpoint";
        case Placement::fitted: return "fitted";
        case Placement::quadric: return "quadric";
    }
    return "endpoint";
}

std::optional<Placement> placement_named(const std::string& name) {
    for (const Placement p : kPlacements)
        if (name == placement_name(p)) return p;
    return std::nullopt;
}

std::size_t vertex_value_size(const TetMesh& mesh) {
    std::size_t size = 3;
    for (const auto& f : mesh.point_fields) size += static_cast<std::size_t>(f.components);
    return size;
}

namespace {

template <class T>
std::vector<T> permute_tuples(const std::vector<T>& values, std::size_t width, const std::vector<std::int32_t>& order) {
    std::vector<T> out(order.size() * width);
    for (std::size_t i = 0; i < order.size(); ++i) {
        std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(order[i] * width), width,
                    out.begin() + static_cast<std::ptrdiff_t>(i * width));
    }
    return out;
}

// The inverse of permute_tuples: tuple i of `values` goes to place[i].
template <class T>
std::vector<T> scatter_tuples(const std::vector<T>& values, std::size_t width, const std::vector<std::int32_t>& place) {
    std::vector<T> out(place.size() * width);
    for (std::size_t i = 0; i < place.size(); ++i) {
        std::copy_n(values.begin() + static_cast<std::ptrdiff_t>(i * width), width,
                    out.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(place[i]) * width));
    }
    return out;
}

// Every field with its values reordered by `reorder` (permute_tuples or scatter_tuples, bound to
// an order), tuple by tuple of the field's components.
template <class Reorder>
std::vector<Field> reorder_fields(const std::vector<Field>& fields, const Reorder& reorder) {
    std::vector<Field> out;
    out.reserve(fields.size());
    for (const auto& f : fields) out.push_back(with_values(f, reorder(f.values, static_cast<std::size_t>(f.components))));
    return out;
}

std::vector<Field> scatter_fields(const std::vector<Field>& fields, const std::vector<std::int32_t>& place) {
    return reorder_fields(fields, [&](const std::vector<double>& v, std::size_t width) { return scatter_tuples(v, width, place); });
}

std::vector<Field> permute_fields(const std::vector<Field>& fields, const std::vector<std::int32_t>& order) {
    return reorder_fields(fields, [&](const std::vector<double>& v, std::size_t width) { return permute_tuples(v, width, order); });
}

// The vertex sets the collapses merge (the removed vertex's into the kept one's), as a
// union-by-rank forest whose links carry the collapse that made them. Link times grow towards
// the roots and the depth is at most log2 n, so when two vertices merged is found by walking
// up from both, always from the earlier link: the latest link on the way is the answer. This
// replaces replaying the collapses on vertex -> tet lists.
class MergeForest {
public:
    static constexpr std::int32_t kNever = std::numeric_limits<std::int32_t>::max();

    explicit MergeForest(VertexId n)
        : parent_(static_cast<std::size_t>(n)), rank_(static_cast<std::size_t>(n), 0),
          time_(static_cast<std::size_t>(n), kNever) {
        std::iota(parent_.begin(), parent_.end(), 0);
    }

    void merge(VertexId a, VertexId b, std::int32_t time) {
        a = root(a);
        b = root(b);
        if (rank_[a] < rank_[b]) std::swap(a, b);
        parent_[b] = a;
        time_[b] = time;
        if (rank_[a] == rank_[b]) ++rank_[a];
    }

    // The collapse that put x and y in one set, or kNever.
    std::int32_t merged_at(VertexId x, VertexId y) const {
        std::int32_t at = -1;
        while (x != y) {
            VertexId& lower = time_[x] <= time_[y] ? x : y;
            if (time_[lower] == kNever) return kNever;  // two roots: never merged
            at = std::max(at, time_[lower]);
            lower = parent_[lower];
        }
        return at;
    }

private:
    VertexId root(VertexId v) const {
        while (parent_[v] != v) v = parent_[v];
        return v;
    }
    std::vector<VertexId> parent_;
    std::vector<std::uint8_t> rank_;
    std::vector<std::int32_t> time_;
};

}  // namespace

Progressive build_progressive(const TetMesh& input, const CollapseSequence& sequence) {
    const auto n = static_cast<VertexId>(input.points.size());
    const std::size_t k_total = sequence.collapses.size();
    const std::size_t value_size = vertex_value_size(input);
    if (kept_vertex_changes(sequence.placement) && sequence.kept_values.size() != k_total * value_size) {
        throw std::logic_error("build_progressive: midpoint, fitted and quadric placement need one kept value per collapse");
    }

    // When each tet vanishes: at the first collapse that merges two of its corners.
    std::vector<char> alive(static_cast<std::size_t>(n), 1);
    MergeForest forest(n);
    for (std::size_t c = 0; c < k_total; ++c) {
        const auto [v, u] = sequence.collapses[c];
        if (v < 0 || u < 0 || v >= n || u >= n || v == u || !alive[v] || !alive[u]) {
            throw std::logic_error("build_progressive: collapse " + std::to_string(c) + " names a vertex that does not exist");
        }
        forest.merge(v, u, static_cast<std::int32_t>(c));
        alive[v] = 0;
    }
    // Per tet, the level where it first appears: 0 for a base tet, else the split that undoes
    // the collapse it vanished in (split k_total - 1 - c re-creates the tets of collapse c).
    std::vector<std::uint32_t> first_level(input.tets.size(), 0);  // levels < 2^31: collapses are vertex ids
    const auto find_first_levels = [&](std::size_t begin, std::size_t end) {
        for (std::size_t t = begin; t < end; ++t) {
            const Tet& corners = input.tets[t];
            std::int32_t vanished_at = MergeForest::kNever;
            for (const auto& e : kTetEdgeCorners)
                vanished_at = std::min(vanished_at, forest.merged_at(corners[e[0]], corners[e[1]]));
            if (vanished_at != MergeForest::kNever)
                first_level[t] = static_cast<std::uint32_t>(k_total - static_cast<std::size_t>(vanished_at));
        }
    };
    // The forest is only read and each tet written once: on a big mesh, the two halves of the
    // tets on two threads (each walk is a few cache misses).
    const std::size_t half = input.tets.size() / 2;
    if (second_thread_pays(input.tets.size())) {
        run_alongside([&] { find_first_levels(half, input.tets.size()); }, [&] { find_first_levels(0, half); });
    } else {
        find_first_levels(0, input.tets.size());
    }
    // A collapse along an edge removes the tets around it: at least one.
    std::vector<char> removes_a_tet(k_total + 1, 0);
    for (const std::uint32_t level : first_level) removes_a_tet[k_total - level] = 1;  // level 0: index k_total
    for (std::size_t c = 0; c < k_total; ++c) {
        if (!removes_a_tet[c]) {
            throw std::logic_error("build_progressive: collapse " + std::to_string(c) + " is not along an edge");
        }
    }

    Progressive p;
    p.placement = sequence.placement;
    p.base_vertices = n - static_cast<VertexId>(k_total);
    p.input_triangles = input.triangles;

    // Vertex order: base vertices in input order, then removed vertices in reverse collapse order.
    std::vector<VertexId> new_id(static_cast<std::size_t>(n), -1);
    p.input_vertex.reserve(static_cast<std::size_t>(n));
    for (VertexId v = 0; v < n; ++v) {
        if (alive[v]) {
            new_id[v] = static_cast<VertexId>(p.input_vertex.size());
            p.input_vertex.push_back(v);
        }
    }
    for (std::size_t j = 0; j < k_total; ++j) {
        const VertexId v = sequence.collapses[k_total - 1 - j].removed;
        new_id[v] = static_cast<VertexId>(p.input_vertex.size());
        p.input_vertex.push_back(v);
    }
    p.split_parent.resize(k_total);
    for (std::size_t j = 0; j < k_total; ++j) {
        p.split_parent[j] = new_id[sequence.collapses[k_total - 1 - j].kept];
    }

    // Tet order: base tets in input order, then per split the tets it re-creates, in input order
    // (a counting sort by split).
    p.level_tets.assign(k_total + 1, 0);
    for (const std::uint32_t level : first_level) ++p.level_tets[level];  // tets first present there, for now
    std::vector<TetId> next(k_total + 1);
    TetId total = 0;
    for (std::size_t level = 0; level <= k_total; ++level) {
        next[level] = total;
        total += p.level_tets[level];
        p.level_tets[level] = total;
    }
    p.input_tet.resize(input.tets.size());
    for (std::size_t t = 0; t < input.tets.size(); ++t) {
        p.input_tet[static_cast<std::size_t>(next[first_level[t]]++)] = static_cast<TetId>(t);
    }

    p.mesh.points.resize(static_cast<std::size_t>(n));
    for (VertexId i = 0; i < n; ++i) p.mesh.points[i] = input.points[p.input_vertex[i]];
    p.mesh.tets.resize(input.tets.size());
    for (std::size_t i = 0; i < p.input_tet.size(); ++i) {
        const Tet& t = input.tets[p.input_tet[i]];
        p.mesh.tets[i] = {new_id[t[0]], new_id[t[1]], new_id[t[2]], new_id[t[3]]};
    }
    p.mesh.point_fields = permute_fields(input.point_fields, p.input_vertex);
    p.mesh.cell_fields = permute_fields(input.cell_fields, p.input_tet);

    if (kept_vertex_changes(p.placement)) {
        p.split_coarse_values.resize(k_total * value_size);
        for (std::size_t j = 0; j < k_total; ++j) {
            const std::size_t c = k_total - 1 - j;
            std::copy_n(sequence.kept_values.begin() + static_cast<std::ptrdiff_t>(c * value_size), value_size,
                        p.split_coarse_values.begin() + static_cast<std::ptrdiff_t>(j * value_size));
        }
    }
    return p;
}

CollapseSequence batch_collapses(CollapseSequence sequence, VertexId vertices) {
    const std::size_t k_total = sequence.collapses.size();
    if (sequence.layer.empty()) return sequence;
    const auto bad = [](const std::string& what) { throw std::logic_error("batch_collapses: " + what); };
    if (sequence.layer.size() != k_total) bad("expected one layer per collapse");
    if (k_total >= std::numeric_limits<std::uint32_t>::max()) bad("too many collapses");

    // The collapses of each layer, in collapse order (a counting sort by layer).
    const std::uint32_t top = *std::max_element(sequence.layer.begin(), sequence.layer.end());
    std::vector<std::uint32_t> begin(static_cast<std::size_t>(top) + 2, 0);
    for (std::uint32_t l : sequence.layer) ++begin[l + 1];
    for (std::size_t l = 0; l + 1 < begin.size(); ++l) begin[l + 1] += begin[l];
    std::vector<std::uint32_t> order(k_total);  // collapse indices by layer, then the batched order
    {
        std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
        for (std::size_t c = 0; c < k_total; ++c) order[fill[sequence.layer[c]]++] = static_cast<std::uint32_t>(c);
    }

    // Progressive ids as build_progressive() gives them: base vertices in input order, then the
    // removed vertices in split order, which is built here layer by layer from the top.
    std::vector<VertexId> id(static_cast<std::size_t>(vertices), 0);
    for (const Collapse& c : sequence.collapses) {
        if (c.removed < 0 || c.removed >= vertices || id[c.removed] != 0) bad("a removed vertex is no vertex or repeats");
        id[c.removed] = -1;
    }
    VertexId next = 0;
    for (auto& x : id) x = x == 0 ? next++ : -1;
    const auto kept_id = [&](std::uint32_t c) { return id[sequence.collapses[c].kept]; };
    for (std::size_t l = begin.size() - 1; l-- > 0;) {
        const auto first = order.begin() + begin[l], last = order.begin() + begin[l + 1];
        for (auto it = first; it != last; ++it) {
            const VertexId kept = sequence.collapses[*it].kept;
            if (kept < 0 || kept >= vertices || id[kept] < 0) bad("a collapse's kept vertex is removed in its layer or below");
        }
        std::sort(first, last, [&](std::uint32_t x, std::uint32_t y) { return kept_id(x) < kept_id(y); });
        for (auto it = first; it != last; ++it) {
            if (it != first && kept_id(*it) == kept_id(*(it - 1))) bad("two collapses of one layer keep the same vertex");
            id[sequence.collapses[*it].removed] = next++;
        }
    }
    // `order` now holds the layers in increasing order, each in split order: reversing each layer
    // gives the collapse order.
    for (std::size_t l = 0; l + 1 < begin.size(); ++l) std::reverse(order.begin() + begin[l], order.begin() + begin[l + 1]);

    // Each array permuted in turn, the old one freed before the next is made.
    const auto permuted = [&](auto& values, std::size_t width) {
        std::remove_reference_t<decltype(values)> out;
        out.reserve(values.size());
        for (std::uint32_t c : order) {
            const auto from = values.begin() + static_cast<std::ptrdiff_t>(c * width);
            out.insert(out.end(), from, from + static_cast<std::ptrdiff_t>(width));
        }
        values.swap(out);
    };
    permuted(sequence.collapses, 1);
    permuted(sequence.layer, 1);
    if (kept_vertex_changes(sequence.placement) && k_total > 0) permuted(sequence.kept_values, sequence.kept_values.size() / k_total);
    return sequence;
}

TetMesh extract_level(const Progressive& p, std::size_t level) {
    if (level > p.finest_level()) throw std::logic_error("extract_level: no such level");
    const VertexId nv = p.vertices_at(level);
    const TetId nt = p.tets_at(level);
    TetMesh out;
    out.points.assign(p.mesh.points.begin(), p.mesh.points.begin() + nv);
    for (const auto& f : p.mesh.point_fields) {
        out.point_fields.push_back(
            with_values(f, std::vector<double>(f.values.begin(), f.values.begin() + static_cast<std::ptrdiff_t>(nv) * f.components)));
    }
    for (const auto& f : p.mesh.cell_fields) {
        out.cell_fields.push_back(
            with_values(f, std::vector<double>(f.values.begin(), f.values.begin() + static_cast<std::ptrdiff_t>(nt) * f.components)));
    }
    if (kept_vertex_changes(p.placement)) {
        // A vertex shows the value it had before its earliest split at or after this level:
        // assign from the finest split down so that the earliest one is written last.
        const std::size_t width = vertex_value_size(p.mesh);
        for (std::size_t j = p.splits(); j-- > level;) {
            const VertexId u = p.split_parent[j];
            if (u >= nv) continue;  // that vertex does not exist yet at this level
            const double* value = p.split_coarse_values.data() + j * width;
            out.points[u] = {value[0], value[1], value[2]};
            std::size_t offset = 3;
            for (auto& f : out.point_fields) {
                std::copy_n(value + offset, f.components, f.values.begin() + static_cast<std::ptrdiff_t>(u) * f.components);
                offset += static_cast<std::size_t>(f.components);
            }
        }
    }
    // Representatives: follow split parents down to a vertex of this level, memoised.
    std::vector<VertexId> representative(p.mesh.points.size(), -1);
    const auto resolve = [&](VertexId w) {
        VertexId r = w;
        while (r >= nv) {
            if (representative[r] >= 0) {
                r = representative[r];
                break;
            }
            r = p.split_parent[r - p.base_vertices];
        }
        for (VertexId x = w; x >= nv && representative[x] < 0; x = p.split_parent[x - p.base_vertices]) {
            representative[x] = r;
        }
        return r;
    };
    out.tets.resize(static_cast<std::size_t>(nt));
    for (TetId t = 0; t < nt; ++t) {
        const Tet& fine = p.mesh.tets[t];
        out.tets[t] = {resolve(fine[0]), resolve(fine[1]), resolve(fine[2]), resolve(fine[3])};
    }
    if (!p.input_triangles.empty()) {
        // The input's triangles, each corner taken from its input id to its vertex at this level.
        std::vector<VertexId> level_vertex(p.input_vertex.size());
        for (std::size_t i = 0; i < p.input_vertex.size(); ++i) {
            level_vertex[static_cast<std::size_t>(p.input_vertex[i])] = resolve(static_cast<VertexId>(i));
        }
        out.triangles = triangles_at_level(p.input_triangles, level_vertex, out.tets, static_cast<std::size_t>(nv));
    }
    return out;
}

TetMesh restore_input(const Progressive& p) {
    // Scattered from the archive's order: its arrays are read in sequence, and writes to the
    // input's places do not stall as the same number of random reads would.
    TetMesh out;
    out.points.resize(p.mesh.points.size());
    for (std::size_t i = 0; i < p.mesh.points.size(); ++i) {
        out.points[static_cast<std::size_t>(p.input_vertex[i])] = p.mesh.points[i];
    }
    out.tets.resize(p.mesh.tets.size());
    const auto& iv = p.input_vertex;
    for (std::size_t t = 0; t < p.mesh.tets.size(); ++t) {
        const Tet& x = p.mesh.tets[t];
        out.tets[static_cast<std::size_t>(p.input_tet[t])] = {iv[x[0]], iv[x[1]], iv[x[2]], iv[x[3]]};
    }
    out.point_fields = scatter_fields(p.mesh.point_fields, p.input_vertex);
    out.cell_fields = scatter_fields(p.mesh.cell_fields, p.input_tet);
    out.triangles = p.input_triangles;
    return out;
}

std::size_t level_with_tets(const Progressive& p, std::int64_t tets) {
    const auto it = std::lower_bound(p.level_tets.begin(), p.level_tets.end(), tets);
    if (it == p.level_tets.end()) return p.finest_level();
    return static_cast<std::size_t>(it - p.level_tets.begin());
}

}  // namespace ptet
