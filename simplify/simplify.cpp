// Progressive tetrahedralization by edge collapse, after
//   O. G. Staadt and M. H. Gross, "Progressive Tetrahedralizations", IEEE Visualization 1998,
// with the link condition of
//   T. K. Dey, H. Edelsbrunner, S. Guha and D. V. Nekhayev, "Topology preserving edge
//   contraction", Publ. Inst. Math. (Beograd) 66 (80), 1999.
//
// Edges wait in a min-heap ordered by the cost of their cheapest legal direction (costs.h,
// the paper's eq. 4-7). The cheapest is popped, its neighbourhood gathered once, and the tests
// run cheap first: static (Table 1, vertex_kinds.h), tet orientation and volume, the link
// condition, boundary flips and self-intersections (collapse_checks.h). The first that fails
// refuses the collapse and is counted. A passing collapse is applied and recorded as a
// half-edge collapse {removed, kept}; build_progressive() turns the sequence into the vsplits.
//
// Heap bookkeeping: lazy, with time stamps and no per-edge storage. Each live edge has one
// entry, stamped with the collapse count when it was pushed. An entry is stale when a collapse
// since then may have changed its cost (Simplifier::may_have_changed says which, from what the
// cost reads); when a stale entry comes up its cost is recomputed and, if it rose past the next
// candidate, it goes back in with the new cost (costs mostly rise as the mesh coarsens, so this
// keeps the order while updating only what is popped). Edges a collapse creates are costed at
// once. Edges refused by a dynamic test leave the heap and come back (with their old cost as an
// estimate, recomputed when they come up) when a collapse changes their neighbourhood.
#include "simplify/simplify.h"

#include "common/error.h"
#include "common/reused_thread.h"
#include "common/second_thread.h"
#include "mesh/geometry.h"
#include "mesh/predicates.h"
#include "mesh/region_tags.h"
#include "simplify/boundary_grid.h"
#include "simplify/collapse_checks.h"
#include "simplify/costs.h"
#include "simplify/edge_neighbourhood.h"
#include "simplify/link_condition.h"
#include "simplify/quaternary_heap.h"
#include "simplify/spatial_order.h"
#include "simplify/split_layers.h"
#include "simplify/working_mesh.h"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <optional>
#include <stdexcept>
#include <thread>

namespace ptet {

const char* stop_reason_name(StopReason reason) {
    switch (reason) {
        case StopReason::target_reached: return "target reached";
        case StopReason::no_legal_collapse: return "no legal collapse left";
    }
    return "unknown";
}

namespace {

// 16 bytes: the heap holds about one entry per edge of the input and is the simplifier's
// largest structure.
struct Candidate {
    float cost;
    VertexId u, v;               // u < v
    std::uint32_t pushed : 26;   // collapses applied when it was pushed (kClockLimit: too many to tell)
    // Which end the cost is for: 0 removes u, 1 removes v, 2 unknown: the cost is then an
    // estimate (a re-admitted edge's old cost), recomputed before use.
    std::uint32_t removes : 2;
    std::uint32_t refusals : 3;  // how often the edge was refused so far (saturating; 7 waits as long as more)
    std::uint32_t moves : 1;     // quadric placement: the cost is for the kept vertex moved
};
static_assert(sizeof(Candidate) == 16, "heap entries stay small");
constexpr std::uint8_t kUnknownDirection = 2;
constexpr std::uint32_t kClockLimit = (1u << 26) - 1;
constexpr std::uint8_t kRefusalLimit = 7;
constexpr std::size_t kCompactAbove = 4096;  // heap entries below which dead ones are left to pop
// Quadric placement: a kept vertex moves only if its best place is at least this fraction of
// the edge away; nearer, the gain is small and staying keeps the dynamic tests to one star.
constexpr double kMinimumMove = 0.1;

// A total order, so the collapses do not depend on how the heap breaks ties between entries
// of the same edge and cost.
struct CheaperOnTop {
    bool operator()(const Candidate& x, const Candidate& y) const {
        if (x.cost != y.cost) return x.cost > y.cost;
        if (x.u != y.u) return x.u > y.u;
        if (x.v != y.v) return x.v > y.v;
        if (x.removes != y.removes) return x.removes > y.removes;
        if (x.moves != y.moves) return x.moves > y.moves;
        if (x.refusals != y.refusals) return x.refusals > y.refusals;
        return x.pushed > y.pushed;
    }
};

// Whether to use a second thread: as asked, or by default when it pays (common/second_thread.h).
bool two_threads(const SimplifyOptions& options, std::size_t tets) {
    return options.threads == 0 ? second_thread_pays(tets) : options.threads > 1;
}

// The cost and the rest of the working mesh read the same points and tets and nothing of each
// other: with two threads, the working mesh is derived while the cost is built.
// `patches`: the boundary patches to keep (SimplifyOptions::keep_patches).
CollapseCost cost_while_deriving(WorkingMesh& mesh, const std::vector<Field>& point_fields, const TaggedTriangles& patches,
                                 const SimplifyOptions& options) {
    static const TaggedTriangles kNoPatches;
    const TaggedTriangles& kept = options.keep_patches ? patches : kNoPatches;
    std::optional<CollapseCost> cost;
    const auto derive = [&] { derive_working_mesh(mesh, options.feature_angle_deg, kept); };
    const auto make_cost = [&] { cost.emplace(mesh.points, mesh.tets, point_fields, options); };
    if (two_threads(options, mesh.tets.size())) {
        run_alongside(derive, make_cost);
    } else {
        make_cost();
        derive();
    }
    return std::move(*cost);
}

// One direction of an edge that passed the static tests.
struct Choice {
    MovedVertices move;
    double cost;
};

class Simplifier {
public:
    // Takes over the input's points and tets (the working mesh renames its tets in place); the
    // cost reads them there, before any collapse.
    // `regions`: each tet's region, or empty for one region.
    Simplifier(TetMesh&& input, std::vector<std::int32_t> regions, const SimplifyOptions& options)
        : options_(options),
          mesh_(adopt_points_and_tets(std::move(input.points), std::move(input.tets), std::move(regions))),
          cost_(cost_while_deriving(mesh_, input.point_fields, input.triangles, options)),
          layers_(mesh_.tets.size(), static_cast<VertexId>(mesh_.points.size()), bounding_box(mesh_.points),
                  mesh_.triangles.size()) {
        const std::size_t n = mesh_.points.size();
        merged_at_.assign(n, 0);
        touched_at_.assign(n, 0);
        mark_.assign(n, 0);
        refused_partners_.resize(n);
        grid_.build(mesh_.points, mesh_.triangles, mesh_.triangle_alive);
        if (kept_vertex_changes(options.placement)) {
            value_width_ = vertex_value_size(input) - 3;
            cost_column_.assign(value_width_, -1);
            const auto& columns = cost_.columns_in_all_fields();
            for (std::size_t c = 0; c < columns.size(); ++c) cost_column_[columns[c]] = static_cast<int>(c);
            other_width_ = value_width_ - columns.size();
            other_values_.resize(n * other_width_);
            std::size_t column = 0, other = 0;
            for (const auto& f : input.point_fields) {
                for (int c = 0; c < f.components; ++c, ++column) {
                    if (cost_column_[column] >= 0) continue;
                    for (std::size_t v = 0; v < n; ++v) other_values_[v * other_width_ + other] = f.at(v, c);
                    ++other;
                }
            }
            // Reserved for the expected collapses (about the share of the vertices that the share of
            // tets to remove names), so the record does not double past what it needs.
            const double kept_share = options.target_tets >= 0
                                          ? static_cast<double>(options.target_tets) /
                                                static_cast<double>(std::max<std::size_t>(1, mesh_.tets.size()))
                                          : options.keep_ratio;
            const double removed_share = std::max(0.0, std::min(1.0, 1.0 - kept_share));
            const auto collapses = static_cast<std::size_t>(removed_share * static_cast<double>(n));
            result_.sequence.kept_values.reserve(collapses * (3 + value_width_));
        }
    }

    SimplifyResult run();
    void check_faces() const;
    std::optional<Refusal> verdict(VertexId removed, VertexId kept);

private:
    // Both take the edge's neighbourhood; they only read the simplifier (cost_every_edge runs
    // them on two threads), counting into `stats`.
    int evaluate(const EdgeNeighbourhood& edge, VertexId u, VertexId v, Choice choices[2], SimplifyStats& stats,
                 bool count_refusals) const;
    // `known_cost`: the cost is already known (a fresh heap entry, or the reverse of a direction
    // costed on the same segment), skip computing it; `known_moves`: with quadric placement,
    // whether that cost is for the kept vertex moved. `reverse_cost`: quadric placement, where
    // the segment also gives the reverse direction's cost (the other end staying) if it is legal.
    std::optional<Refusal> direction(const EdgeNeighbourhood& edge, VertexId removed, VertexId kept, Choice& choice,
                                     const double* known_cost = nullptr, bool known_moves = false,
                                     double* reverse_cost = nullptr) const;
    void cost_every_edge();
    // A moved kept vertex makes the same mesh whichever end of the edge survives (its id aside).
    // Quadric placement costs moves from one fixed direction; the collapse itself then removes
    // the end with fewer tets, which renames fewer tets and creates fewer edges: on the
    // combustor at 90 %, 2.9 new edges per collapse instead of 5.8. Other choices as they are.
    Choice oriented(const Choice& choice) const {
        if (options_.placement != Placement::quadric || !choice.move.kept_moves) return choice;
        Choice c = choice;
        if (mesh_.vertex_tets[c.move.removed].size() > mesh_.vertex_tets[c.move.kept].size()) {
            std::swap(c.move.removed, c.move.kept);
        }
        return c;
    }
    // The neighbourhood of (u, v) as far as its cost reads it.
    void gather_for_cost(EdgeNeighbourhood& edge, VertexId u, VertexId v) const;
    // `removed`: the end the cost is for, or -1 when the cost is only an estimate.
    void push_edge(VertexId u, VertexId v, double cost, VertexId removed, std::uint8_t refusals, bool moves = false);
    std::uint32_t clock() const {
        return static_cast<std::uint32_t>(std::min<std::uint64_t>(result_.stats.collapses, kClockLimit));
    }
    void drop_dead_entries();
    // If `choice` for the edge of `c` costs more than the cheapest entry left, it goes back into
    // the heap (true).
    bool waits_for_its_turn(const Candidate& c, const Choice& choice) {
        if (heap_.empty() || !(static_cast<float>(choice.cost) > heap_.front().cost)) return false;
        push_edge(c.u, c.v, choice.cost, choice.move.removed, c.refusals, choice.move.kept_moves);
        return true;
    }
    void refuse(const Candidate& c);
    void readmit_refused(VertexId x, bool all_that_changed);
    bool readmit_all_changed();
    std::optional<Refusal> test(const Choice& choice);
    void apply(const Choice& choice);
    void neighbors_of(VertexId x, std::vector<VertexId>& out) const;
    void record_layer(const Choice& choice);
    void report_progress();
    void forget_refusals(VertexId x);
    void forget_one(VertexId x, VertexId other);

    const SimplifyOptions& options_;
    WorkingMesh mesh_;
    CollapseCost cost_;
    SplitLayers layers_;  // built from the derived mesh, after the cost
    BoundaryGrid grid_;
    LinkCondition link_;
    BoundaryCheck boundary_check_;
    std::vector<float> deformed_relative_volumes_;  // of the last tet test
    EdgeNeighbourhood edge_;
    std::vector<Candidate> heap_;
    std::size_t dead_pops_ = 0;  // entries of removed vertices popped since the heap was last cleaned
    // Per vertex, the collapse count after the last collapse that merged into it (its quadric,
    // values and edges changed) and after the last that renamed, removed or moved a tet of it.
    std::vector<std::uint32_t> merged_at_, touched_at_;
    bool may_have_changed(const Candidate& c) const;
    std::vector<std::uint32_t> mark_;  // scratch: vertex marks for set differences
    std::uint32_t mark_value_ = 0;
    // Per vertex, the other ends of its edges a dynamic test refused (both ends list them),
    // with the cost they had.
    struct Refused {
        VertexId other;
        float cost;
        std::uint8_t refusals;  // of this edge so far
        std::uint8_t waiting;   // neighbourhood changes at this end still to wait for
    };
    // Exponential back-off: an edge refused r times waits for 2^(r-1) changes (at most 64)
    // before it is tried again, so hopeless edges do not come up after every collapse nearby.
    static std::uint8_t wait_after(std::uint8_t refusals) {
        return static_cast<std::uint8_t>(1u << std::min<unsigned>(refusals > 0 ? refusals - 1u : 0u, 6u));
    }
    std::vector<PackedList<Refused>> refused_partners_;
    std::vector<VertexId> scratch_neighbors_, ring_;
    // Midpoint, fitted and quadric placement record every point-field column of the kept vertex
    // after each collapse. The cost keeps the columns it reads (CollapseCost::values_of); the
    // others are kept here, per vertex.
    std::size_t value_width_ = 0;     // every point-field component
    std::vector<int> cost_column_;    // per column: its place among the cost's values, or -1
    std::size_t other_width_ = 0;
    std::vector<double> other_values_;
    SimplifyResult result_;
};

void Simplifier::neighbors_of(VertexId x, std::vector<VertexId>& out) const {
    out.clear();
    for (TetId t : mesh_.vertex_tets[x])
        for (VertexId y : mesh_.tets[t])
            if (y != x) out.push_back(y);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
}

// One direction of `edge`: the static tests, then the placement and the cost.
std::optional<Refusal> Simplifier::direction(const EdgeNeighbourhood& edge, VertexId removed, VertexId kept, Choice& c,
                                             const double* known_cost, bool known_moves, double* reverse_cost) const {
    const EdgeKind edge_kind{edge.boundary_edge(), mesh_.is_crease_edge(removed, kept)};
    const VertexKind rk = mesh_.kind[removed], kk = mesh_.kind[kept];
    if (const auto refusal = static_refusal(rk, kk, edge_kind, options_.allow_dents)) return refusal;
    c.move.removed = removed;
    c.move.kept = kept;
    const bool dent = options_.allow_dents && ((rk == VertexKind::interior && kk == VertexKind::surface) ||
                                               (rk == VertexKind::surface && kk == VertexKind::interior));
    // Where midpoint placement may move the kept vertex off its place.
    const bool may_move = rk == kk || dent;
    // Quadric placement moves interior vertices only, so the boundary keeps input vertices. A
    // moved kept vertex makes the same mesh from either direction (the surviving vertex's id
    // aside), so only the direction that removes the lower id considers moving.
    if (options_.placement == Placement::quadric && rk == VertexKind::interior && kk == VertexKind::interior &&
        removed < kept) {
        if (known_cost) {
            // A fresh entry: nothing merged into either end since, so the place is as then.
            c.move.kept_moves = known_moves;
            c.move.position = known_moves ? cost_.quadric_target(mesh_, removed, kept) : mesh_.points[kept];
            c.cost = *known_cost;
            return std::nullopt;
        }
        const CollapseCost::Place place = cost_.quadric_place(mesh_, edge, removed, kept, kMinimumMove, reverse_cost);
        c.move.position = place.position;
        c.move.kept_moves = place.moves;
        c.cost = place.cost;
        return std::nullopt;
    }
    if (options_.placement == Placement::midpoint && may_move) {
        c.move.position = 0.5 * (mesh_.points[removed] + mesh_.points[kept]);
        c.move.kept_moves = true;
    } else {
        // Onto the vertex of higher kind (Table 1: no dent), or an endpoint by choice.
        c.move.position = mesh_.points[kept];
        c.move.kept_moves = false;
    }
    c.cost = known_cost ? *known_cost : cost_.cost(mesh_, edge, removed, kept, c.move.position, c.move.kept_moves);
    return std::nullopt;
}

// The legal directions of edge (u, v) by the static tests, cheapest first; `edge` holds its
// neighbourhood.
int Simplifier::evaluate(const EdgeNeighbourhood& edge, VertexId u, VertexId v, Choice choices[2], SimplifyStats& stats,
                         bool count_refusals) const {
    ++stats.edges_evaluated;
    const bool midpoint = options_.placement == Placement::midpoint;
    int count = 0;
    std::optional<Refusal> counted;
    // Quadric placement: the direction that removes the lower id first; its segment gives the
    // other direction's cost too.
    if (options_.placement == Placement::quadric && v < u) std::swap(u, v);
    double reverse_cost = std::numeric_limits<double>::quiet_NaN();
    for (int d = 0; d < 2; ++d) {
        const VertexId removed = d == 0 ? u : v, kept = d == 0 ? v : u;
        const VertexKind rk = mesh_.kind[removed], kk = mesh_.kind[kept];
        // Midpoint: the geometry is the same either way, so only the more permissive direction
        // (the higher kind survives) is considered.
        if (midpoint && (rk > kk || (rk == kk && d == 1))) continue;
        const bool known = d == 1 && !std::isnan(reverse_cost);
        if (const auto refusal = direction(edge, removed, kept, choices[count], known ? &reverse_cost : nullptr, false,
                                           d == 0 ? &reverse_cost : nullptr)) {
            // Counted for the direction that keeps the higher kind, the one that had a chance.
            if (!counted || kk >= rk) counted = refusal;
        } else {
            ++count;
        }
    }
    if (count == 0 && count_refusals && counted) ++stats.refusals[static_cast<int>(*counted)];
    if (count == 2 && choices[1].cost < choices[0].cost) std::swap(choices[0], choices[1]);
    return count;
}

void Simplifier::gather_for_cost(EdgeNeighbourhood& edge, VertexId u, VertexId v) const {
    if (options_.w_equi == 0 && !mesh_.on_boundary(u) && !mesh_.on_boundary(v)) {
        edge.gather_shared(mesh_, u, v);
    } else {
        edge.gather(mesh_, u, v);
    }
}

std::optional<Refusal> Simplifier::verdict(VertexId removed, VertexId kept) {
    edge_.gather(mesh_, removed, kept);
    if (!edge_.edge_exists()) throw std::logic_error("check_collapse: the vertices share no edge");
    Choice c;
    if (const auto refusal = direction(edge_, removed, kept, c)) return refusal;
    return test(c);
}

void Simplifier::push_edge(VertexId u, VertexId v, double cost, VertexId removed, std::uint8_t refusals, bool moves) {
    if (u > v) std::swap(u, v);
    // The heap is full: rather than let it reallocate (which doubles it and holds both copies
    // for a moment), it drops its dead entries. It grows only when that frees too few to pay for
    // the pass: fewer than 1/256 of the entries (and at least 1024), so the passes cost a few
    // operations per push.
    if (heap_.size() == heap_.capacity()) {
        drop_dead_entries();
        const std::size_t freed = heap_.capacity() - heap_.size();
        if (freed < std::max<std::size_t>(1024, heap_.capacity() / 256)) heap_.reserve(2 * heap_.capacity());
    }
    const std::uint8_t removes = removed == u ? 0 : removed == v ? 1 : kUnknownDirection;
    heap_.push_back({static_cast<float>(cost), u, v, clock(), removes, std::min(refusals, kRefusalLimit), moves});
    quaternary_push_heap(heap_.begin(), heap_.end(), CheaperOnTop{});
}

// Drops the entries of edges that a collapse took away (an end is gone; they would be skipped
// when popped).
void Simplifier::drop_dead_entries() {
    const auto dead = [this](const Candidate& c) { return !mesh_.vertex_alive[c.u] || !mesh_.vertex_alive[c.v]; };
    heap_.erase(std::remove_if(heap_.begin(), heap_.end(), dead), heap_.end());
    quaternary_make_heap(heap_.begin(), heap_.end(), CheaperOnTop{});
    dead_pops_ = 0;
}

// Cheapest and most often failing first: the tets (a few filtered orientation tests), then the
// link condition (vertex stamps), then the boundary (only for boundary moves).
std::optional<Refusal> Simplifier::test(const Choice& choice) {
    if (auto r = check_tets(mesh_, edge_, choice.move, options_.min_relative_volume, deformed_relative_volumes_)) {
        return r;
    }
    if (!link_.holds(mesh_, edge_)) return Refusal::link_condition;
    const bool boundary_changes = !edge_.triangles_only(choice.move.removed).empty() ||
                                  (choice.move.kept_moves && mesh_.on_boundary(choice.move.kept));
    if (boundary_changes) {
        if (auto r = boundary_check_.check(mesh_, grid_, edge_, choice.move)) return r;
    }
    return std::nullopt;
}

// Before the collapse changes the mesh: its layer (split_layers.h), from the tets around the edge
// and, if the boundary changes, the box around its changed triangles before and after.
void Simplifier::record_layer(const Choice& choice) {
    const VertexId a = choice.move.removed, b = choice.move.kept;
    const auto& m = mesh_;
    const bool moves = choice.move.kept_moves;
    const bool changes_boundary = !edge_.triangles_shared.empty() || !edge_.triangles_only(a).empty() ||
                                  (moves && !edge_.triangles_only(b).empty());
    Box box;
    if (changes_boundary) {
        box.lo = box.hi = m.points[b];
        if (moves) box.include(choice.move.position);
        const auto grow_by = [&](const std::vector<TriangleId>& triangles) {
            for (TriangleId t : triangles)
                for (VertexId x : m.triangles[t]) box.include(m.points[x]);
        };
        grow_by(edge_.triangles_shared);
        grow_by(edge_.triangles_only(a));
        if (moves) grow_by(edge_.triangles_only(b));
    }
    result_.sequence.layer.push_back(layers_.record({&edge_.shared, &edge_.only(a), &edge_.only(b)},
                                                     changes_boundary ? &box : nullptr, m.alive_vertices));
}

void Simplifier::apply(const Choice& choice) {
    const VertexId a = choice.move.removed, b = choice.move.kept;
    auto& m = mesh_;
    // The neighbours of `a` that are not yet neighbours of `b`: their edges to `b` are new.
    std::vector<VertexId>& new_neighbors = scratch_neighbors_;
    new_neighbors.clear();
    if (++mark_value_ == 0) {
        std::fill(mark_.begin(), mark_.end(), 0);
        mark_value_ = 1;
    }
    // `ring_`: b's neighbours after the collapse, the old ones then the new ones.
    ring_.clear();
    mark_[a] = mark_[b] = mark_value_;
    for (TetId t : m.vertex_tets[b])
        for (VertexId x : m.tets[t])
            if (mark_[x] != mark_value_) {
                mark_[x] = mark_value_;
                ring_.push_back(x);
            }
    for (TetId t : edge_.only(a))
        for (VertexId x : m.tets[t])
            if (mark_[x] != mark_value_) {
                mark_[x] = mark_value_;
                new_neighbors.push_back(x);
            }
    ring_.insert(ring_.end(), new_neighbors.begin(), new_neighbors.end());
    record_layer(choice);
    const auto erase_from = [](auto& list, auto value) {
        const auto it = std::find(list.begin(), list.end(), value);
        *it = list.back();
        list.pop_back();
    };

    // Tets around the edge vanish; the other tets around `a` are renamed onto `b`.
    for (TetId t : edge_.shared) {
        m.tet_alive[t] = 0;
        --m.alive_tets;
        for (VertexId x : m.tets[t])
            if (x != a) erase_from(m.vertex_tets[x], t);
    }
    for (TetId t : edge_.only(a)) {
        for (auto& x : m.tets[t])
            if (x == a) x = b;
        m.vertex_tets[b].push_back(t);
    }


    // The boundary: the same for triangles, and the grid follows.
    for (TriangleId t : edge_.triangles_shared) {
        grid_.remove(t);
        m.triangle_alive[t] = 0;
        for (VertexId x : m.triangles[t])
            if (x != a) erase_from(m.vertex_triangles[x], t);
    }
    for (TriangleId t : edge_.triangles_only(a)) {
        grid_.remove(t);
        for (auto& x : m.triangles[t])
            if (x == a) x = b;
        m.vertex_triangles[b].push_back(t);
    }
    cost_.collapsed(a, b, choice.move.position, choice.move.kept_moves);
    if (choice.move.kept_moves) {
        for (TriangleId t : edge_.triangles_only(b)) grid_.remove(t);
        m.points[b] = choice.move.position;
        // The fields the cost does not read average (it set its own: averaged or fitted).
        for (std::size_t c = 0; c < other_width_; ++c) {
            double& kept = other_values_[b * other_width_ + c];
            kept = 0.5 * (other_values_[a * other_width_ + c] + kept);
        }
        for (TriangleId t : edge_.triangles_only(b)) grid_.insert(t, m.triangles[t], m.points);
    }
    for (TriangleId t : edge_.triangles_only(a)) grid_.insert(t, m.triangles[t], m.points);
    cost_.update_spread(m, edge_.only(a));
    // The deformed tets' relative volumes, as the tet test computed them on these very corners.
    assert(deformed_relative_volumes_.size() ==
           edge_.only(a).size() + (choice.move.kept_moves ? edge_.only(b).size() : 0));
    const float* relative = deformed_relative_volumes_.data();
    for (TetId t : edge_.only(a)) m.tet_relative_volume[t] = *relative++;
    if (choice.move.kept_moves) {
        cost_.update_spread(m, edge_.only(b));
        for (TetId t : edge_.only(b)) m.tet_relative_volume[t] = *relative++;
    }
    if (grid_.wants_rebuild()) grid_.build(m.points, m.triangles, m.triangle_alive);

    // Creases shorten: a crease vertex only ever collapses along its crease.
    for (VertexId c : m.crease_neighbors[a]) {
        if (c == b) continue;
        auto& list = m.crease_neighbors[c];
        std::replace(list.begin(), list.end(), a, b);
        if (!m.is_crease_edge(b, c)) m.crease_neighbors[b].push_back(c);
    }
    if (m.is_crease_edge(b, a)) erase_from(m.crease_neighbors[b], a);
    // A dent makes an interior vertex a boundary one.
    if (m.kind[b] == VertexKind::interior && !m.vertex_triangles[b].empty()) m.kind[b] = VertexKind::surface;

    m.vertex_tets[a].release();
    m.vertex_triangles[a].release();
    m.crease_neighbors[a].release();
    m.vertex_alive[a] = 0;
    --m.alive_vertices;

    result_.sequence.collapses.push_back({a, b});
    if (kept_vertex_changes(options_.placement)) {
        auto& kv = result_.sequence.kept_values;
        kv.insert(kv.end(), m.points[b].begin(), m.points[b].end());
        const double* cost_values = cost_.values_of(b);
        const double* other = other_values_.data() + b * other_width_;
        for (std::size_t c = 0; c < value_width_; ++c)
            kv.push_back(cost_column_[c] >= 0 ? cost_values[cost_column_[c]] : *other++);
    }
    ++result_.stats.collapses;

    // Local updates: `b` and every corner of the tets that vanished, were renamed or moved are
    // stamped (entries they make stale get their cost recomputed when they come up), the edges
    // the collapse created are costed and pushed, and refused edges around come back as
    // candidates.
    const std::uint32_t now = clock();
    merged_at_[b] = now;
    const auto touch = [&](const std::vector<TetId>& tets) {
        for (TetId t : tets)
            for (VertexId x : m.tets[t]) touched_at_[x] = now;
    };
    touch(edge_.shared);
    touch(edge_.only(a));
    if (choice.move.kept_moves) touch(edge_.only(b));
    forget_refusals(a);
    Choice created[2];
    for (VertexId x : new_neighbors) {
        gather_for_cost(edge_, b, x);
        if (evaluate(edge_, b, x, created, result_.stats, false) > 0) {
            push_edge(b, x, created[0].cost, created[0].move.removed, 0, created[0].move.kept_moves);
        }
    }
    readmit_refused(b, false);
    for (VertexId x : ring_) readmit_refused(x, false);
}

// Whether a collapse since `c` was pushed may have changed its cost (costs.h). Collapsing x onto
// y reads the quadrics and values of x and y, which change only when a collapse merges into one
// of them; the number of tets around the edge, which changes only when a collapse renames or
// removes a tet holding both ends, so both were touched; and the tets around x, through the
// volume term (boundary x only) and the spread term (when weighted). Anything else leaves the
// cost exactly as it was: an interior vertex two tets away from a collapse keeps its entries.
bool Simplifier::may_have_changed(const Candidate& c) const {
    if (c.pushed == kClockLimit) return true;
    const auto since = [&c](std::uint32_t at) { return at > c.pushed; };
    if (since(merged_at_[c.u]) || since(merged_at_[c.v])) return true;
    const bool touched_u = since(touched_at_[c.u]), touched_v = since(touched_at_[c.v]);
    if (touched_u && touched_v) return true;
    const bool star_terms = options_.w_equi != 0;
    return (touched_u && (star_terms || mesh_.on_boundary(c.u))) || (touched_v && (star_terms || mesh_.on_boundary(c.v)));
}

void Simplifier::refuse(const Candidate& c) {
    const std::uint8_t refusals = static_cast<std::uint8_t>(std::min<unsigned>(255, c.refusals + 1u));
    refused_partners_[c.u].push_back({c.v, c.cost, refusals, wait_after(refusals)});
    refused_partners_[c.v].push_back({c.u, c.cost, refusals, wait_after(refusals)});
}

// x's neighbourhood changed: refused edges at x that waited long enough go back into the heap
// with their old cost as an estimate. With `all_that_changed`, every one that saw any change.
void Simplifier::readmit_refused(VertexId x, bool all_that_changed) {
    auto& partners = refused_partners_[x];
    std::size_t kept = 0;
    for (std::size_t i = 0; i < partners.size(); ++i) {
        Refused r = partners[i];
        if (!mesh_.vertex_alive[r.other]) continue;
        const bool due = all_that_changed ? r.waiting < wait_after(r.refusals) : --r.waiting == 0;
        if (!due) {
            partners[kept++] = r;
            continue;
        }
        forget_one(r.other, x);
        push_edge(x, r.other, r.cost, -1, r.refusals);
    }
    partners.truncate(kept);
    if (partners.empty()) partners.release();
}

// Before giving up: every refused edge whose neighbourhood changed at all since its refusal.
bool Simplifier::readmit_all_changed() {
    const std::size_t before = heap_.size();
    for (VertexId x = 0; x < static_cast<VertexId>(refused_partners_.size()); ++x) {
        if (mesh_.vertex_alive[x] && !refused_partners_[x].empty()) readmit_refused(x, true);
    }
    return heap_.size() > before;
}

// x's edges are all re-evaluated (or x is gone): its refusals need no remembering.
void Simplifier::forget_refusals(VertexId x) {
    for (const Refused& r : refused_partners_[x]) forget_one(r.other, x);
    refused_partners_[x].release();
}

void Simplifier::forget_one(VertexId x, VertexId other) {
    auto& list = refused_partners_[x];
    const auto kept = std::remove_if(list.begin(), list.end(), [other](const Refused& r) { return r.other == other; });
    list.truncate(static_cast<std::size_t>(kept - list.begin()));
}

void Simplifier::report_progress() {
    if (!options_.progress) return;
    SimplifyProgress p;
    p.tets_now = mesh_.alive_tets;
    p.tets_start = result_.stats.tets_start;
    p.tets_target = result_.stats.tets_target;
    options_.progress(p);
}

void check_faces(const WorkingMesh& mesh);

void Simplifier::check_faces() const { ptet::check_faces(mesh_); }

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Every edge once, from its smaller end. The heap is the largest structure here: sized for
// every edge at once (Euler: E = V + T + boundary triangles / 2 - χ, with a margin for χ < 0)
// rather than grown by doubling, which would peak at three times its size. The two halves of the
// vertex range are costed on two threads on a big mesh: the first half's candidates fill the heap
// from the front, the second's from the back, and they are joined in vertex order, so the heap is
// the same whichever ran where (and with one thread).
void Simplifier::cost_every_edge() {
    const std::size_t capacity = static_cast<std::size_t>(mesh_.alive_vertices) +
                                 static_cast<std::size_t>(mesh_.alive_tets) + mesh_.triangles.size() / 2 + 1024;
    heap_.reserve(capacity);
    heap_.resize(capacity);
    struct Part {
        VertexId begin = 0, end = 0;
        std::size_t written = 0;           // into the heap: from the front (part 0) or the back (part 1)
        std::vector<Candidate> overflow;   // what did not fit (more edges than the margin allows)
        SimplifyStats stats;
    };
    const auto n = static_cast<VertexId>(mesh_.points.size());
    Part parts[2];
    parts[0].end = parts[1].begin = n / 2;
    parts[1].end = n;
    std::atomic<std::int64_t> free_slots{static_cast<std::int64_t>(capacity)};
    const auto cost_part = [&](int k) {
        Part& part = parts[k];
        EdgeNeighbourhood edge;
        std::vector<VertexId> neighbors;
        Choice choices[2];
        for (VertexId u = part.begin; u < part.end; ++u) {
            if (!mesh_.vertex_alive[u]) continue;
            neighbors_of(u, neighbors);
            for (VertexId v : neighbors) {
                if (v < u) continue;
                gather_for_cost(edge, u, v);
                if (evaluate(edge, u, v, choices, part.stats, true) == 0) continue;
                const std::uint8_t removes = choices[0].move.removed == u ? 0 : 1;
                const Candidate c{static_cast<float>(choices[0].cost), u, v, 0, removes, 0, choices[0].move.kept_moves};
                if (free_slots.fetch_sub(1) > 0) {
                    heap_[k == 0 ? part.written : capacity - 1 - part.written] = c;
                    ++part.written;
                } else {
                    part.overflow.push_back(c);
                }
            }
        }
    };
    // What either part throws (out of memory, say) comes out of this call, not std::terminate.
    if (two_threads(options_, static_cast<std::size_t>(mesh_.alive_tets))) {
        run_alongside([&] { cost_part(1); }, [&] { cost_part(0); });
    } else {
        cost_part(0);
        cost_part(1);
    }
    // Part 0, its overflow, part 1 (written backwards from the end), its overflow.
    const auto back = heap_.end() - static_cast<std::ptrdiff_t>(parts[1].written);
    std::reverse(back, heap_.end());
    std::move(back, heap_.end(), heap_.begin() + static_cast<std::ptrdiff_t>(parts[0].written));
    heap_.resize(parts[0].written + parts[1].written);
    heap_.insert(heap_.begin() + static_cast<std::ptrdiff_t>(parts[0].written), parts[0].overflow.begin(),
                 parts[0].overflow.end());
    heap_.insert(heap_.end(), parts[1].overflow.begin(), parts[1].overflow.end());
    quaternary_make_heap(heap_.begin(), heap_.end(), CheaperOnTop{});
    for (const Part& part : parts) {
        result_.stats.edges_evaluated += part.stats.edges_evaluated;
        for (std::size_t r = 0; r < part.stats.refusals.size(); ++r) result_.stats.refusals[r] += part.stats.refusals[r];
    }
}

SimplifyResult Simplifier::run() {
    auto& stats = result_.stats;
    auto phase_start = std::chrono::steady_clock::now();
    result_.sequence.placement = options_.placement;
    stats.tets_start = mesh_.alive_tets;
    stats.vertices_start = mesh_.alive_vertices;
    stats.inner_interfaces = static_cast<std::int64_t>(mesh_.inner_interfaces);
    stats.baffle_triangles = static_cast<std::int64_t>(mesh_.baffle_triangles);
    stats.tets_target = options_.target_tets >= 0
                            ? options_.target_tets
                            : static_cast<std::int64_t>(std::llround(options_.keep_ratio * static_cast<double>(stats.tets_start)));

    cost_every_edge();
    stats.seconds_initial_costs = seconds_since(phase_start);
    phase_start = std::chrono::steady_clock::now();
    report_progress();

    stats.stop = StopReason::target_reached;
    Choice choices[2];
    while (mesh_.alive_tets > stats.tets_target) {
        if (heap_.empty() && !readmit_all_changed()) {
            stats.stop = StopReason::no_legal_collapse;
            break;
        }
        quaternary_pop_heap(heap_.begin(), heap_.end(), CheaperOnTop{});
        const Candidate c = heap_.back();
        heap_.pop_back();
        if (!mesh_.vertex_alive[c.u] || !mesh_.vertex_alive[c.v]) {
            // Entries of removed vertices sink through the heap only to be dropped when they
            // come up: once a quarter of the heap has come up dead, the rest go in one pass
            // (the same live entries in the same order, for fewer and shallower pops).
            if (++dead_pops_ > heap_.size() / 4 && heap_.size() > kCompactAbove) drop_dead_entries();
            continue;
        }
        // What the cost reads first; the rest only for an edge that goes on to be tested.
        gather_for_cost(edge_, c.u, c.v);
        if (!edge_.edge_exists()) continue;
        // The direction the entry was costed for first; the other one only if that is refused.
        // A fresh entry (nothing changed around the edge since it was costed) keeps its cost.
        const bool fresh = c.removes != kUnknownDirection && !may_have_changed(c);
        int n = 0;
        bool other_direction_pending = false;
        if (c.removes != kUnknownDirection) {
            const VertexId removed = c.removes == 0 ? c.u : c.v, kept = c.removes == 0 ? c.v : c.u;
            const double known_cost = c.cost;
            if (!direction(edge_, removed, kept, choices[0], fresh ? &known_cost : nullptr, c.moves)) {
                n = 1;
                other_direction_pending = options_.placement != Placement::midpoint;
            }
        }
        if (n == 0) n = evaluate(edge_, c.u, c.v, choices, result_.stats, false);
        if (n == 0) continue;
        if (!fresh && waits_for_its_turn(c, choices[0])) continue;  // dearer than it was
        if (!edge_.complete()) edge_.gather(mesh_, c.u, c.v);
        ++stats.candidates_popped;
        bool collapsed = false, waits = false;
        for (int i = 0; i < n && !collapsed; ++i) {
            if (i == 1 && waits_for_its_turn(c, choices[1])) {
                // The cheaper direction (or place) was refused: the dearer one waits for its turn
                // instead of jumping the queue. Taking it at once, as before, doubled the RMS
                // field error on the combustor at 90 % (simplify/README.md, "Order").
                waits = true;
                break;
            }
            const Choice tried = oriented(choices[i]);
            if (const auto refusal = test(tried)) {
                ++stats.refusals[static_cast<int>(*refusal)];
                if (i == 0 && other_direction_pending &&
                    !direction(edge_, choices[0].move.kept, choices[0].move.removed, choices[1])) {
                    n = 2;
                }
            } else {
                apply(tried);
                collapsed = true;
            }
        }
        if (waits) continue;
        if (!collapsed) {
            refuse(c);
        } else if ((stats.collapses & 1023) == 0) {
            report_progress();
        }
    }
    report_progress();
    stats.seconds_collapsing = seconds_since(phase_start);

    stats.tets_end = mesh_.alive_tets;
    stats.vertices_end = mesh_.alive_vertices;
    // The heap and the refusals are done with: given back before the final mesh is copied out,
    // which at a low reduction is as large as they are.
    std::vector<Candidate>().swap(heap_);
    std::vector<PackedList<Refused>>().swap(refused_partners_);
    result_.final_tet_ids.reserve(static_cast<std::size_t>(mesh_.alive_tets));
    result_.final_tets.reserve(static_cast<std::size_t>(mesh_.alive_tets));
    for (std::size_t t = 0; t < mesh_.tets.size(); ++t) {
        if (!mesh_.tet_alive[t]) continue;
        result_.final_tet_ids.push_back(static_cast<TetId>(t));
        result_.final_tets.push_back(mesh_.tets[t]);
    }
    return std::move(result_);
}

}  // namespace

namespace {

// The simplifier's precondition, checked: ids in range, finite coordinates, positive tets (the
// faces are checked while the working mesh is built).
void check_input(const TetMesh& mesh) {
    const auto n = static_cast<VertexId>(mesh.points.size());
    for (const Vec3& p : mesh.points) {
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
            throw Error("expected finite coordinates, found NaN or infinity (see `ptet check`)");
        }
    }
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
        const Tet& c = mesh.tets[t];
        for (VertexId v : c) {
            if (v < 0 || v >= n) throw Error("tet " + std::to_string(t) + ": expected vertex ids below " + std::to_string(n));
        }
        if (orient3d(mesh.points[c[0]], mesh.points[c[1]], mesh.points[c[2]], mesh.points[c[3]]) <= 0) {
            throw Error("tet " + std::to_string(t) + ": expected a positive tet, found a flat or inverted one (see `ptet check`)");
        }
    }
    for (std::size_t i = 0; i < mesh.triangles.corners.size(); ++i) {
        for (VertexId v : mesh.triangles.corners[i]) {
            if (v < 0 || v >= n) throw Error("tagged triangle " + std::to_string(i) + ": expected vertex ids below " + std::to_string(n));
        }
    }
}

void check_faces(const WorkingMesh& mesh) {
    if (mesh.nonmanifold_faces) {
        throw Error("expected every face in at most two tets, found " + std::to_string(mesh.nonmanifold_faces) +
                    " in more (see `ptet check`)");
    }
    if (mesh.duplicate_tets) {
        throw Error("expected distinct tets, found " + std::to_string(mesh.duplicate_tets) + " duplicated (see `ptet check`)");
    }
}

void check_options(const SimplifyOptions& options) {
    if (options.target_tets < 0 && !(options.keep_ratio >= 0 && options.keep_ratio <= 1)) {
        throw Error("ratio: expected a fraction of tets to keep in [0, 1], found " + std::to_string(options.keep_ratio));
    }
    if (!(options.feature_angle_deg >= 0 && options.feature_angle_deg <= 180)) {
        throw Error("feature angle: expected 0 to 180 degrees, found " + std::to_string(options.feature_angle_deg));
    }
    for (double w : {options.w_field, options.w_grad, options.w_vol, options.w_equi, options.w_len}) {
        if (!(w >= 0) || !std::isfinite(w)) throw Error("weights: expected finite values >= 0, found " + std::to_string(w));
    }
}
}  // namespace

std::string region_field(const TetMesh& mesh, const SimplifyOptions& options) {
    if (options.regions.empty() || options.regions == "none") return "";
    if (options.regions == "auto") {
        const Field* f = region_tags(mesh.cell_fields);
        return f ? f->name : "";
    }
    if (!mesh.find_cell_field(options.regions)) {
        std::string names;
        for (const auto& f : mesh.cell_fields) names += (names.empty() ? "" : ", ") + f.name;
        throw Error("regions: expected a cell field '" + options.regions + "', found " + (names.empty() ? "no cell fields" : names));
    }
    if (!integer_tags(mesh.cell_fields, options.regions)) {
        throw Error("regions: expected cell field '" + options.regions + "' to hold one whole number that fits an int a tet");
    }
    return options.regions;
}

namespace {

// Each tet's region (of the cell field `name`, region_field()) in the simplifier's order, or
// empty for one region.
std::vector<std::int32_t> regions_in_order(const TetMesh& input, const std::string& name, const SpatialOrder* order) {
    if (name.empty()) return {};
    const Field& f = *input.find_cell_field(name);
    std::vector<std::int32_t> regions(input.tets.size());
    for (std::size_t t = 0; t < regions.size(); ++t) {
        const std::size_t from = order ? static_cast<std::size_t>(order->input_tet[t]) : t;
        regions[t] = static_cast<std::int32_t>(f.values[from]);
    }
    return regions;
}

}  // namespace

SimplifyResult simplify(const TetMesh& input, const SimplifyOptions& options) {
    check_options(options);
    check_input(input);
    const std::string regions = region_field(input, options);
    const auto start = std::chrono::steady_clock::now();
    // Work on a spatially ordered copy (spatial_order.h), freed once the working state is built.
    const SpatialOrder order = spatial_order(input);
    SimplifyResult result;
    {
        TetMesh work = reorder(input, order);
        Simplifier simplifier(std::move(work), regions_in_order(input, regions, &order), options);
        simplifier.check_faces();
        work = TetMesh{};  // its fields
        const double setup = seconds_since(start);
        result = simplifier.run();
        result.stats.seconds_setup = setup;
    }
    result.region_field = regions;
    // Back to input ids.
    for (Collapse& c : result.sequence.collapses) {
        c.removed = order.input_vertex[c.removed];
        c.kept = order.input_vertex[c.kept];
    }
    std::vector<std::pair<TetId, Tet>> survivors(result.final_tets.size());
    for (std::size_t i = 0; i < survivors.size(); ++i) {
        Tet t = result.final_tets[i];
        for (auto& v : t) v = order.input_vertex[v];
        survivors[i] = {order.input_tet[result.final_tet_ids[i]], t};
    }
    std::sort(survivors.begin(), survivors.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (std::size_t i = 0; i < survivors.size(); ++i) {
        result.final_tet_ids[i] = survivors[i].first;
        result.final_tets[i] = survivors[i].second;
    }
    return result;
}

std::optional<Refusal> check_collapse(const TetMesh& mesh, VertexId removed, VertexId kept,
                                      const SimplifyOptions& options) {
    check_options(options);
    check_input(mesh);
    Simplifier simplifier(TetMesh(mesh), regions_in_order(mesh, region_field(mesh, options), nullptr), options);
    simplifier.check_faces();
    return simplifier.verdict(removed, kept);
}

}  // namespace ptet
