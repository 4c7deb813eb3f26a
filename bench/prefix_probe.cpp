// ptet_prefix_probe: what a code of the finest level's tets in the archive's order would cost if
// its decoder kept, instead of the mesh's incidence, a short list of neighbours per vertex; in
// bytes, and in decoding time.
//
// bench/RESULTS.md ("A prefix code without the incidence") gives its figures. Every level is a
// prefix of the archive's tets (progressive/progressive.h), so such a code gives any level by
// decoding its first T_k tets, with no replay and no traversal. ptet's checkpoint code (spec/
// FORMAT.md 4.10) is one, at 25 to 38 bits a tet: a re-created tet's corners that were the split's
// u_j and v_j are walks down the split forest, but its other two (the ring around the split's
// edge) are, as a rule, vertex ids. Here:
//   - a split's re-created tets come in fan order around the new edge (u, v), corners as
//     (u, v, a, b) with the tet positively oriented, so each tet's a is the one before's b (the
//     input's tet and corner order are then coded apart, as permutations: bench/traversal_probe);
//   - the ring's first vertex is an index in u's neighbour list (else u's parent's, else an id);
//     each next one an index among the previous ring vertex's neighbours that are off the ring
//     and on the positive side of (u, v, previous), else coded as the first;
//   - each corner's finest form is that of the fan's previous tet (a flag), or a walk down the
//     split forest from its form at the split: at each vertex of the way a stop flag, else an
//     index among the children made after the split (so that a reader of a coarser level needs
//     no later splits); with --bands F each decision goes in the stream of its vertex's band
//     (Bands), and a reader of a level stops a walk where it enters a later band;
//   - neighbour lists hold, most recent first, the vertices each vertex shared a tet with in the
//     forms the tets had when they were made (no moved tet is ever seen: there is no incidence).
// With --parts P the splits are coded in P slabs apart (Parts), so that a decoder's working set
// stays small, and decoded on --threads K threads. With --spatial the splits of each batch come
// in the order of their split vertices along a Morton curve (splits_in_space_order), so that splits
// next to each other in the archive are close in space. This is a probe, not an archive format:
// no values, no damage checks, and the heads' cost in another order is not measured. With
// --prefetch D the decoder asks for a split's memory D splits ahead (the split vertex's list and
// point), then D / 2 ahead for its first W neighbours' (--fetch-width W, default 12), D / 4
// ahead for their children in the forest: the split vertices are known from the heads before
// any tet is decoded.
//
// usage: ptet_prefix_probe ARCHIVE [TETS ...] [--cache C] [--repeat R] [--any-side] [--parts P] [--threads K]
//                          [--spatial] [--prefetch D] [--fetch-width W] [--bands F]
//   codes the finest level; prints its bytes and the median time of R runs (default 5) to decode
//   it, and to decode the first tets of the levels with at least TETS tets, with the walk steps
//   a reader of each level reads and follows.
//   --cache C keeps C neighbours a vertex (default and at most 32); --any-side leaves the side
//   test out of the ring's candidates (no point is read).
#include "bench/measure.h"
#include "codec/encoder.h"
#include "codec/range_coder.h"
#include "codec/replay.h"
#include "format/archive.h"
#include "mesh/geometry.h"
#include "simplify/spatial_order.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace {

using namespace ptet;
using bench::median;
using bench::Stopwatch;

constexpr int kMaxList = 32;
constexpr int kBuckets = 6;
enum Role { role_u = 0, role_v = 1, role_ring = 2 };
// A walk's stop flag's context: the corner's role, the level's bucket and the steps so far (3 or more as one).
int stop_context(int role, int bucket, std::size_t steps) {
    return (role * kBuckets + bucket) * 4 + int(std::min<std::size_t>(steps, 3));
}

// Per vertex, up to `capacity` vertices it shared a tet with, most recent first.
class NeighbourLists {
public:
    NeighbourLists(std::size_t vertices, int capacity)
        : capacity_(capacity), size_(vertices, 0), items_(new VertexId[vertices * kMaxList]) {}  // only sizes zeroed
    const VertexId* begin(VertexId a) const { return &items_[std::size_t(a) * kMaxList]; }
    int size(VertexId a) const { return size_[a]; }
    void clear() { std::fill(size_.begin(), size_.end(), std::uint8_t(0)); }
    void fetch_size(VertexId a) const { __builtin_prefetch(&size_[std::size_t(a)]); }
    // b to the front of a's list: one pass that finds b and shifts what was before it.
    void meet(VertexId a, VertexId b) {
        VertexId* list = &items_[std::size_t(a) * kMaxList];
        const int n = size_[a];
        VertexId carry = b;
        for (int i = 0; i < n; ++i) {
            const VertexId was = list[i];
            list[i] = carry;
            if (was == b) return;
            carry = was;
        }
        if (n < capacity_) list[n] = carry, ++size_[a];  // else the last one falls off
    }
    // meet(a, b) for a b that is not in a's list.
    void meet_new(VertexId a, VertexId b) {
        VertexId* list = &items_[std::size_t(a) * kMaxList];
        int n = size_[a];
        if (n < capacity_) ++size_[a];
        else --n;  // the last one falls off
        for (int i = n; i > 0; --i) list[i] = list[i - 1];
        list[0] = b;
    }
    void meet_all(const Tet& c) {
        for (int i = 0; i < 4; ++i)
            for (int k = 0; k < 4; ++k)
                if (i != k) meet(c[i], c[k]);
    }
    // A split's fan, once decoded: the edges it made or showed, each once (u v, u and v with every
    // ring vertex, the ring's own edges), in both directions.
    // v is new: it is in no list yet, and its own list is empty, so whatever meets it needs no
    // search.
    void meet_fan(VertexId u, VertexId v, const std::vector<VertexId>& ring, bool closed) {
        meet_new(u, v);
        meet_new(v, u);
        for (std::size_t i = 0; i < ring.size(); ++i) {
            const VertexId a = ring[i];
            meet(u, a), meet(a, u), meet_new(v, a), meet_new(a, v);
            if (i + 1 < ring.size() || (closed && ring.size() > 2)) {
                const VertexId b = ring[(i + 1) % ring.size()];
                meet(a, b), meet(b, a);
            }
        }
    }
    // The position of b in a's list, or -1.
    int find(VertexId a, VertexId b) const {
        const VertexId* list = begin(a);
        for (int i = 0; i < size_[a]; ++i)
            if (list[i] == b) return i;
        return -1;
    }

private:
    int capacity_;
    std::vector<std::uint8_t> size_;
    std::unique_ptr<VertexId[]> items_;
};

// What both sides share: the split forest (the codec's, children in increasing id) and the points.
struct Forest {
    VertexId base = 0, vertices = 0;
    const std::vector<VertexId>* split_parent = nullptr;
    codec::SplitForest tree;
    const std::vector<Vec3>* points = nullptr;
    bool use_side = true;  // candidates on the positive side of (u, v, previous) only

    Forest(const Progressive& p, bool side)
        : base(p.base_vertices), vertices(p.base_vertices + VertexId(p.splits())), split_parent(&p.split_parent),
          tree(p.split_parent, p.splits(), p.base_vertices), points(&p.mesh.points), use_side(side) {}
    VertexId parent(VertexId x) const { return x < base ? -1 : (*split_parent)[std::size_t(x - base)]; }
    // x's children made at or after vertex `above`.
    const VertexId* first_child(VertexId x, VertexId above) const {
        return std::lower_bound(tree.children.data() + tree.begin[x], end_child(x), above);
    }
    // The same at a walk's later steps, where `above` is x + 1: all of x's children.
    const VertexId* first_child(VertexId x) const { return tree.children.data() + tree.begin[x]; }
    const VertexId* end_child(VertexId x) const { return tree.children.data() + tree.begin[x + 1]; }
    // The sign of det[b - a, c - a, d - a] in floating point (both sides compute it alike), as
    // the normal of (a, b, c), which a ring step computes once for many d, and the side of d.
    Vec3 normal(VertexId a, VertexId b, VertexId c) const {
        const auto& p = *points;
        return cross(p[b] - p[a], p[c] - p[a]);
    }
    bool positive_side(const Vec3& normal, VertexId a, VertexId d) const {
        const auto& p = *points;
        return dot(normal, p[d] - p[a]) > 0;
    }
    bool positive(VertexId a, VertexId b, VertexId c, VertexId d) const { return positive_side(normal(a, b, c), a, d); }
    // The vertices from d up to x (a descendant of x), d first: a walk's targets, deepest first.
    void path_up(VertexId x, VertexId d, std::vector<VertexId>& path) const {
        path.clear();
        for (VertexId y = d; y != x; y = parent(y)) path.push_back(y);
    }
    int bucket(VertexId level_vertices) const {
        return std::min(kBuckets - 1, int(2 * std::log2(double(vertices) / double(level_vertices))));
    }
};

// Slabs of about as many vertices along the bounding box's longest side. A split belongs to the
// slab holding its u at its level, a base tet to the slab holding its first corner; each slab's
// tets are coded in a stream of their own (a reader would take the P - 1 bounds from the
// archive), so a decoder's lists and points of one slab stay in cache, and slabs decode on
// threads of their own.
struct Parts {
    int count = 1, axis = 0;
    std::vector<double> bounds;  // count - 1 upper bounds along `axis`
    Parts(const std::vector<Vec3>& points, int parts) : count(parts), axis(bounding_box(points).longest_axis()) {
        std::vector<double> along(points.size());
        for (std::size_t i = 0; i < points.size(); ++i) along[i] = points[i][axis];
        std::sort(along.begin(), along.end());
        for (int k = 1; k < count; ++k) bounds.push_back(along[along.size() * std::size_t(k) / std::size_t(count)]);
    }
    int of(const Vec3& x) const { return int(std::upper_bound(bounds.begin(), bounds.end(), x[axis]) - bounds.begin()); }
};

// Bands of splits (--bands F): band k holds the splits made while the level has T_0 F^k to
// T_0 F^(k+1) tets, and the base vertices are in band 0. Each band has a stream of its own: its
// splits' symbols, and the walks' decisions made at its vertices. A reader of a level then reads
// the streams of its band and the bands below, and no decision made past its band.
// One band (F = 0, the default) is the plain code.
struct Bands {
    VertexId base = 0;
    std::vector<std::size_t> first_split;  // of bands 1, 2, ...
    Bands(const Progressive& p, double factor) : base(p.base_vertices) {
        if (factor <= 1) return;
        for (double t = double(p.level_tets[0]) * factor;; t *= factor) {
            const auto j = std::size_t(std::lower_bound(p.level_tets.begin(), p.level_tets.end(), TetId(std::ceil(t))) -
                                       p.level_tets.begin());
            if (j >= p.splits()) break;
            if (first_split.empty() || j > first_split.back()) first_split.push_back(j);
        }
    }
    int count() const { return int(first_split.size()) + 1; }
    int of_split(std::size_t j) const {
        return int(std::upper_bound(first_split.begin(), first_split.end(), j) - first_split.begin());
    }
    int of_vertex(VertexId y) const { return y < base ? 0 : of_split(std::size_t(y - base)); }
    // The band of the last split a level of `level` splits holds (band 0 for the base).
    int of_level(std::size_t level) const { return level == 0 ? 0 : of_split(level - 1); }
};

// An index that is most often 0 or 1: a flag for each, then the rest less 2 through a bit tree,
// so that the common cases take one or two of the range coder's steps instead of Bits.
template <int Bits>
struct SkewedIndexModel {
    std::uint16_t zero = codec::kProbInit, one = codec::kProbInit;
    codec::BitTreeModel<Bits> rest;
    void encode(codec::RangeEncoder& rc, std::uint32_t value) {
        rc.bit(zero, value == 0);
        if (value == 0) return;
        rc.bit(one, value == 1);
        if (value > 1) rest.encode(rc, value - 2);
    }
    std::uint32_t decode(codec::RangeDecoder& rc) {
        if (rc.bit(zero)) return 0;
        if (rc.bit(one)) return 1;
        return rest.decode(rc) + 2;
    }
};

// A value through a skewed 3-bit index, 9 meaning 9 or more, the rest through `long_value`.
constexpr std::uint32_t kCapped = 2 + 7;
void encode_capped(codec::RangeEncoder& rc, SkewedIndexModel<3>& model, codec::UIntModel& long_value,
                   std::uint32_t value) {
    model.encode(rc, std::min(value, kCapped));
    if (value >= kCapped) long_value.encode(rc, value - kCapped);
}
std::uint32_t decode_capped(codec::RangeDecoder& rc, SkewedIndexModel<3>& model, codec::UIntModel& long_value) {
    std::uint32_t value = model.decode(rc);
    if (value == kCapped) {
        std::uint64_t more = 0;
        long_value.decode(rc, more);
        value += std::uint32_t(more);
    }
    return value;
}

struct Models {
    std::uint16_t closed = codec::kProbInit;
    codec::BitTreeModel<2> fresh_kind[2];  // first ring vertex; an escaped next one
    SkewedIndexModel<5> list_index, parent_index;
    std::uint16_t escape = codec::kProbInit;
    SkewedIndexModel<5> next_index;
    std::uint16_t same[3 * kBuckets];
    SkewedIndexModel<3> step[3];
    std::uint16_t stop[3 * kBuckets * 4];  // a walk ends here: by role, bucket and steps so far
    codec::UIntModel long_value;
    Models() {
        std::fill(std::begin(same), std::end(same), codec::kProbInit);
        std::fill(std::begin(stop), std::end(stop), codec::kProbInit);
    }
};

// The ring's next vertex candidates: prev's neighbours, in its list's order, but u, v, the ring
// so far, and those on the non-positive side of (u, v, prev). visit(y, index) returns true to stop.
template <class Visit>
void scan_candidates(const Forest& forest, const NeighbourLists& lists, VertexId u, VertexId v, VertexId prev,
                     const std::vector<VertexId>& ring, Visit&& visit) {
    const VertexId* list = lists.begin(prev);
    const Vec3 normal = forest.use_side ? forest.normal(u, v, prev) : Vec3{};
    int index = 0;
    for (int i = 0; i < lists.size(prev); ++i) {
        const VertexId y = list[i];
        if (y == u || y == v || std::find(ring.begin(), ring.end(), y) != ring.end()) continue;
        if (forest.use_side && !forest.positive_side(normal, u, y)) continue;
        if (visit(y, index++)) return;
    }
}

// The finest form of corner i of fan tet s (of `count`, from `fan`) as the fan's previous tet had it
// (u, v, and a as that tet's b; a closed ring's last b as its first a), or null.
const VertexId* shared_before(const Tet* fan, std::size_t count, std::size_t s, int i, bool closed) {
    if (s > 0 && i < 3) return &fan[s - 1][i == 2 ? 3 : i];
    if (closed && i == 3 && s + 1 == count && s > 0) return &fan[0][2];
    return nullptr;
}

// A coded walk: the tet it is for (its place in the archive's order), from x down to d.
struct Walk {
    std::uint32_t tet;
    VertexId x, d;
};

struct Bytes {
    std::size_t size = 0;  // of every stream
    std::vector<Walk> walks_coded;
    std::uint64_t splits_in_fans = 0, closed = 0, fresh_ids = 0, escapes = 0, same = 0;
};

class Encoder {
public:
    Encoder(const Forest& forest, const Bands& bands, int capacity, int id_bits)
        : forest_(forest), bands_(bands), lists_(std::size_t(forest.vertices), capacity), id_bits_(id_bits),
          band_rc_(std::size_t(bands.count())), band_models_(std::size_t(bands.count())) {}

    // From x down to d, one decision at each vertex of the way: stop there, or the index of the
    // child to go to among those made after the split. The decision at x goes in the stream of
    // the tet's band (that of the split that made it, `limit` - 1), each later one in the stream
    // of the band of the vertex it is made at: a reader whose level lies below a vertex's band
    // never gets there.
    void walk(VertexId x, VertexId d, VertexId limit, int role, int bucket) {
        forest_.path_up(x, d, path_);
        VertexId at = x;
        int k = bands_.of_vertex(limit - 1);
        for (std::size_t left = path_.size(), step = 0;; ++step) {
            codec::RangeEncoder& rc = band_rc_[std::size_t(k)];
            Models& m = band_models_[std::size_t(k)];
            rc.bit(m.stop[stop_context(role, bucket, step)], left == 0);
            if (left == 0) break;
            const VertexId target = path_[--left];
            const VertexId* first = step == 0 ? forest_.first_child(at, limit) : forest_.first_child(at);
            const auto index = static_cast<std::uint32_t>(std::find(first, forest_.end_child(at), target) - first);
            encode_capped(rc, m.step[std::min<std::size_t>(step, 2)], m.long_value, index);
            at = target;
            k = bands_.of_vertex(at);
        }
        out_.walks_coded.push_back({tet_, x, d});
    }
    // `tet`: the place of the (first) tet coded next in the archive's order.
    void base_tet(std::uint32_t tet, const Tet& corners, const Tet& finest, int bucket) {
        tet_ = tet;
        band_ = 0;
        for (int i = 0; i < 4; ++i) walk(corners[i], finest[i], forest_.base, role_u, bucket);
        lists_.meet_all(corners);
    }
    void fresh(VertexId a, VertexId u, int context) {
        int at = lists_.find(u, a);
        if (at >= 0) {
            models().fresh_kind[context].encode(stream(), 0);
            models().list_index.encode(stream(), std::uint32_t(at));
            return;
        }
        const VertexId pu = forest_.parent(u);
        if (pu >= 0 && (at = lists_.find(pu, a)) >= 0) {
            models().fresh_kind[context].encode(stream(), 1);
            models().parent_index.encode(stream(), std::uint32_t(at));
            return;
        }
        models().fresh_kind[context].encode(stream(), 2);
        stream().direct(std::uint32_t(a), id_bits_);
        ++out_.fresh_ids;
    }
    // One split's fan: tets (u, v, a, b), each a the one before's b; finest forms alongside.
    void fan(std::uint32_t tet, VertexId u, VertexId v, bool closed, const std::vector<Tet>& creation,
             const std::vector<Tet>& finest, int bucket) {
        const VertexId limit = v + 1;
        band_ = bands_.of_vertex(v);
        stream().bit(models().closed, closed);
        ++out_.splits_in_fans;
        out_.closed += closed;
        ring_.assign(1, creation[0][2]);
        fresh(ring_[0], u, 0);
        for (std::size_t s = 0; s < creation.size(); ++s) {
            const VertexId prev = creation[s][2], next = creation[s][3];
            if (!(closed && s + 1 == creation.size())) {
                int found = -1;
                scan_candidates(forest_, lists_, u, v, prev, ring_, [&](VertexId y, int index) {
                    if (y != next) return false;
                    found = index;
                    return true;
                });
                stream().bit(models().escape, found < 0);
                if (found >= 0) {
                    models().next_index.encode(stream(), std::uint32_t(found));
                } else {
                    fresh(next, u, 1);
                    ++out_.escapes;
                }
                ring_.push_back(next);
            }
            for (int i = 0; i < 4; ++i) {
                const VertexId* before = shared_before(finest.data(), finest.size(), s, i, closed);
                const int role = std::min(i, 2);
                if (before) {
                    const bool equal = *before == finest[s][i];
                    stream().bit(models().same[role * kBuckets + bucket], equal);
                    out_.same += equal;
                    if (equal) continue;
                }
                tet_ = tet + std::uint32_t(s);
                walk(creation[s][i], finest[s][i], limit, role, bucket);
            }
        }
        lists_.meet_fan(u, v, ring_, closed);
    }
    int list_position(VertexId a, VertexId b) const { return lists_.find(a, b); }
    // The bytes of each band's stream.
    Bytes finish(std::vector<std::vector<std::uint8_t>>& streams) {
        for (codec::RangeEncoder& rc : band_rc_) {
            streams.push_back(rc.finish());
            out_.size += streams.back().size();
        }
        return out_;
    }

private:
    // The stream and models of the band of the split (or base tet) being coded.
    codec::RangeEncoder& stream() { return band_rc_[std::size_t(band_)]; }
    Models& models() { return band_models_[std::size_t(band_)]; }

    const Forest& forest_;
    const Bands& bands_;
    NeighbourLists lists_;
    int id_bits_;
    std::vector<codec::RangeEncoder> band_rc_;
    std::vector<Models> band_models_;
    int band_ = 0;
    Bytes out_;
    std::vector<VertexId> path_, ring_;
    std::uint32_t tet_ = 0;
};

// One part's stream: its base tets and its splits up to `level`, the tets in their forms at that
// level (each walk stopped at its last vertex below B + level), each written at its place in the
// archive's order in `out`.
void decode_part(const Forest& forest, const Progressive& p, const std::vector<Tet>& base_tets,
                 const std::vector<std::uint32_t>& base_of_part, const std::vector<std::uint32_t>& splits_of_part,
                 const Bands& bands, const std::vector<std::vector<std::uint8_t>>& band_bytes, int id_bits,
                 std::size_t level, NeighbourLists& lists, Tet* out, int prefetch, int fetch_width) {
    lists.clear();
    // The streams of the level's band and those below; `rc` and `models` are those of the band
    // of the split being decoded.
    const int last_band = bands.of_level(level);
    std::vector<codec::RangeDecoder> band_rc;
    band_rc.reserve(std::size_t(last_band) + 1);
    for (int k = 0; k <= last_band; ++k) band_rc.emplace_back(band_bytes[std::size_t(k)].data(), band_bytes[std::size_t(k)].size());
    std::vector<Models> band_models(std::size_t(last_band) + 1);
    codec::RangeDecoder* rc = &band_rc[0];
    Models* models = &band_models[0];
    const VertexId top = forest.base + VertexId(level);
    auto walk = [&](VertexId x, VertexId limit, int role, int bucket, int band) {
        // Children come after their parents, so the walk leaves the level at its first step to a
        // vertex of B + level or above. The decisions after that are read while they lie in the
        // level's band or below (streams that are read whole), and not followed.
        VertexId at = x;
        int k = band;
        for (std::size_t step = 0;; ++step) {
            codec::RangeDecoder& r = band_rc[std::size_t(k)];
            Models& m = band_models[std::size_t(k)];
            if (r.bit(m.stop[stop_context(role, bucket, step)])) break;
            const std::uint32_t index = decode_capped(r, m.step[std::min<std::size_t>(step, 2)], m.long_value);
            const VertexId* first = step == 0 ? forest.first_child(at, limit) : forest.first_child(at);
            if (index >= std::uint32_t(forest.end_child(at) - first)) throw std::runtime_error("walk past the forest");
            at = first[index];
            if (at < top) x = at;
            k = bands.of_vertex(at);
            if (k > last_band) break;
        }
        return x;
    };
    auto fresh = [&](VertexId u, int context) -> VertexId {
        const std::uint32_t kind = models->fresh_kind[context].decode(*rc);
        if (kind <= 1) {
            const VertexId owner = kind == 0 ? u : forest.parent(u);
            const std::uint32_t at = (kind == 0 ? models->list_index : models->parent_index).decode(*rc);
            if (owner < 0 || at >= std::uint32_t(lists.size(owner))) throw std::runtime_error("a list index past the list");
            return lists.begin(owner)[at];
        }
        const auto id = VertexId(rc->direct(id_bits));
        if (id >= top) throw std::runtime_error("a vertex id past the level");
        return id;
    };
    const int base_bucket = forest.bucket(forest.base);
    for (std::uint32_t t : base_of_part) {
        const Tet& corners = base_tets[t];
        for (int i = 0; i < 4; ++i) out[t][i] = walk(corners[i], forest.base, role_u, base_bucket, 0);
        lists.meet_all(corners);
    }
    std::vector<VertexId> ring;
    // What a split reads lies all over memory: ask for it ahead. The far stage fetches the
    // split vertex's list and point; the near one, whose list has arrived by then, its neighbours'
    // lists, points and forest entries (the ring is among them, as a rule).
    auto fetch_vertex = [&](VertexId x) {
        __builtin_prefetch(lists.begin(x));
        __builtin_prefetch(lists.begin(x) + 16);
        __builtin_prefetch(&(*forest.points)[std::size_t(x)]);
        __builtin_prefetch(&forest.tree.begin[std::size_t(x)]);
    };
    const std::size_t far = std::size_t(prefetch), near = far / 2, nearest = far / 4;
    for (std::size_t k = 0; k < splits_of_part.size(); ++k) {
        const std::uint32_t j = splits_of_part[k];
        if (j >= level) break;
        if (prefetch > 0) {
            if (k + far < splits_of_part.size()) {
                const VertexId w = p.split_parent[splits_of_part[k + far]];
                fetch_vertex(w);
                lists.fetch_size(w);
            }
            if (k + near < splits_of_part.size()) {
                const VertexId w = p.split_parent[splits_of_part[k + near]];
                const VertexId* list = lists.begin(w);
                for (int i = 0, n = std::min(lists.size(w), fetch_width); i < n; ++i) fetch_vertex(list[i]);
            }
            if (k + nearest < splits_of_part.size()) {  // the forest's children, now that `begin` is in
                const VertexId w = p.split_parent[splits_of_part[k + nearest]];
                const VertexId* list = lists.begin(w);
                __builtin_prefetch(forest.tree.children.data() + forest.tree.begin[std::size_t(w)]);
                for (int i = 0, n = std::min(lists.size(w), fetch_width); i < n; ++i)
                    __builtin_prefetch(forest.tree.children.data() + forest.tree.begin[std::size_t(list[i])]);
            }
        }
        const std::size_t count = std::size_t(p.level_tets[j + 1] - p.level_tets[j]);
        const VertexId u = p.split_parent[j], v = forest.base + VertexId(j), limit = v + 1;
        const int bucket = forest.bucket(limit), band = bands.of_split(j);
        rc = &band_rc[std::size_t(band)];
        models = &band_models[std::size_t(band)];
        const bool closed = rc->bit(models->closed);
        ring.assign(1, fresh(u, 0));
        Tet* fan = out + p.level_tets[j];
        for (std::size_t s = 0; s < count; ++s) {
            const VertexId prev = ring.back();
            VertexId next;
            if (closed && s + 1 == count) {
                next = ring[0];
            } else {
                if (!rc->bit(models->escape)) {
                    const std::uint32_t want = models->next_index.decode(*rc);
                    next = -1;
                    scan_candidates(forest, lists, u, v, prev, ring, [&](VertexId y, int index) {
                        if (std::uint32_t(index) != want) return false;
                        next = y;
                        return true;
                    });
                    if (next < 0) throw std::runtime_error("a candidate index past the candidates");
                } else {
                    next = fresh(u, 1);
                }
                ring.push_back(next);
            }
            const Tet c = {u, v, prev, next};
            Tet form;  // at the level
            for (int i = 0; i < 4; ++i) {
                const VertexId* before = shared_before(fan, count, s, i, closed);
                const int role = std::min(i, 2);
                if (before && rc->bit(models->same[role * kBuckets + bucket])) {
                    form[i] = *before;
                    continue;
                }
                form[i] = walk(c[i], limit, role, bucket, band);
            }
            fan[s] = form;
        }
        lists.meet_fan(u, v, ring, closed);
    }
    for (int k = 0; k <= last_band; ++k)  // the bands below the level's are read whole
        if (!band_rc[std::size_t(k)].consistent(k < last_band || level == p.splits()))
            throw std::runtime_error("a stream overran or was left over");
}

// Level `level`'s tets in the archive's order (the probe's fan and corner order), its parts on
// `threads` threads, each with lists of its own.
std::vector<Tet> decode(const Forest& forest, const Progressive& p, const Parts& parts, const std::vector<Tet>& base_tets,
                        const Bands& bands, const std::vector<std::vector<std::vector<std::uint8_t>>>& streams,
                        int capacity, int id_bits, std::size_t level, int threads, int prefetch, int fetch_width) {
    // Which part each base tet and split is in, from the points alone.
    std::vector<std::vector<std::uint32_t>> base_of_part(std::size_t(parts.count)), splits_of_part(std::size_t(parts.count));
    const auto& points = *forest.points;
    for (std::size_t t = 0; t < base_tets.size(); ++t)
        base_of_part[std::size_t(parts.of(points[base_tets[t][0]]))].push_back(std::uint32_t(t));
    for (std::size_t j = 0; j < level; ++j)
        if (p.level_tets[j + 1] > p.level_tets[j])
            splits_of_part[std::size_t(parts.of(points[p.split_parent[j]]))].push_back(std::uint32_t(j));
    std::vector<Tet> out(std::size_t(p.level_tets[level]));
    auto work = [&](int first) {
        NeighbourLists lists(std::size_t(forest.base) + level, capacity);  // the level's vertices
        for (int part = first; part < parts.count; part += threads)
            decode_part(forest, p, base_tets, base_of_part[std::size_t(part)], splits_of_part[std::size_t(part)],
                        bands, streams[std::size_t(part)], id_bits, level, lists, out.data(), prefetch, fetch_width);
    };
    std::vector<std::thread> others;
    for (int k = 1; k < threads; ++k) others.emplace_back(work, k);
    work(0);
    for (auto& t : others) t.join();
    return out;
}


// The same hierarchy with its splits in another order (--spatial): within each batch (the
// longest run of splits whose parents increase and all exist at its start, as the archive's
// heads code them, spec/FORMAT.md 4.3), by the Morton code of the split vertex (morton_codes);
// the base vertices and base tets by theirs too. Vertices and tets are renumbered to match. Only what this probe
// reads is kept: points, tets, parents and tet counts.
Progressive splits_in_space_order(const Progressive& p) {
    const VertexId B = p.base_vertices;
    const auto N = static_cast<VertexId>(p.mesh.vertex_count());
    const std::vector<std::uint64_t> key = morton_codes(p.mesh.points);
    std::vector<VertexId> new_id(static_cast<std::size_t>(N));
    std::vector<VertexId> base(static_cast<std::size_t>(B));
    for (VertexId x = 0; x < B; ++x) base[std::size_t(x)] = x;
    std::sort(base.begin(), base.end(), [&](VertexId a, VertexId b) { return key[std::size_t(a)] < key[std::size_t(b)]; });
    for (VertexId i = 0; i < B; ++i) new_id[std::size_t(base[std::size_t(i)])] = i;
    std::vector<std::uint32_t> order;  // new split -> old split
    order.reserve(p.splits());
    for (std::size_t g = 0; g < p.splits();) {
        const std::size_t end = codec::batch_end(p.split_parent, B, g, p.splits());
        const std::size_t first = order.size();
        for (std::size_t j = g; j < end; ++j) order.push_back(std::uint32_t(j));
        std::sort(order.begin() + std::ptrdiff_t(first), order.end(), [&](std::uint32_t a, std::uint32_t b) {
            return key[std::size_t(p.split_parent[a])] < key[std::size_t(p.split_parent[b])];
        });
        g = end;
    }
    for (std::size_t k = 0; k < order.size(); ++k) new_id[std::size_t(B) + order[k]] = B + VertexId(k);
    Progressive q;
    q.base_vertices = B;
    q.mesh.points.resize(std::size_t(N));
    for (VertexId x = 0; x < N; ++x) q.mesh.points[std::size_t(new_id[std::size_t(x)])] = p.mesh.points[std::size_t(x)];
    auto renamed = [&](const Tet& t) {
        return Tet{new_id[std::size_t(t[0])], new_id[std::size_t(t[1])], new_id[std::size_t(t[2])], new_id[std::size_t(t[3])]};
    };
    std::vector<Tet> base_tets(p.mesh.tets.begin(), p.mesh.tets.begin() + p.level_tets[0]);
    for (Tet& t : base_tets) t = renamed(t);
    std::vector<std::uint64_t> base_key(base_tets.size());
    std::vector<std::uint32_t> base_order(base_tets.size());
    for (std::size_t t = 0; t < base_tets.size(); ++t) {
        base_order[t] = std::uint32_t(t);
        base_key[t] = key[std::size_t(p.mesh.tets[t][0])];
    }
    std::stable_sort(base_order.begin(), base_order.end(), [&](std::uint32_t a, std::uint32_t b) { return base_key[a] < base_key[b]; });
    for (std::uint32_t t : base_order) q.mesh.tets.push_back(base_tets[t]);
    q.level_tets.push_back(p.level_tets[0]);
    for (std::uint32_t j : order) {
        q.split_parent.push_back(new_id[std::size_t(p.split_parent[j])]);
        for (TetId t = p.level_tets[j]; t < p.level_tets[j + 1]; ++t) q.mesh.tets.push_back(renamed(p.mesh.tets[std::size_t(t)]));
        q.level_tets.push_back(TetId(q.mesh.tets.size()));
    }
    return q;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: ptet_prefix_probe ARCHIVE [TETS ...] [--cache C] [--repeat R] [--any-side] [--parts P] "
                             "[--threads K] [--spatial] [--prefetch D] [--fetch-width W] [--bands F]\n");
        return 2;
    }
    int capacity = 32, repeat = 5, part_count = 1, threads = 1, prefetch = 0, fetch_width = 12;
    double band_factor = 0;
    bool any_side = false, spatial = false;
    std::vector<long> level_tets;
    for (int i = 2; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--cache" && i + 1 < argc) capacity = std::clamp(std::atoi(argv[++i]), 1, kMaxList);
        else if (arg == "--repeat" && i + 1 < argc) repeat = std::max(1, std::atoi(argv[++i]));
        else if (arg == "--any-side") any_side = true;
        else if (arg == "--prefetch" && i + 1 < argc) prefetch = std::clamp(std::atoi(argv[++i]), 0, 1024);
        else if (arg == "--fetch-width" && i + 1 < argc) fetch_width = std::clamp(std::atoi(argv[++i]), 0, kMaxList);
        else if (arg == "--spatial") spatial = true;
        else if (arg == "--bands" && i + 1 < argc) band_factor = std::atof(argv[++i]);
        else if (arg == "--parts" && i + 1 < argc) part_count = std::clamp(std::atoi(argv[++i]), 1, 4096);
        else if (arg == "--threads" && i + 1 < argc) threads = std::clamp(std::atoi(argv[++i]), 1, 64);
        else if (arg[0] != '-') level_tets.push_back(std::atol(arg.c_str()));
    }
    try {
        const Archive archive = open_archive(argv[1]);
        const Progressive p = spatial ? splits_in_space_order(archive.read_progressive()) : archive.read_progressive();
        const VertexId B = p.base_vertices;
        const auto N = static_cast<VertexId>(p.mesh.vertex_count());
        const auto& tets = p.mesh.tets;
        const std::size_t T = tets.size(), T0 = std::size_t(p.level_tets[0]);

        const Forest forest(p, !any_side);
        auto rep = [&](VertexId x, VertexId limit) {
            while (x >= limit) x = forest.parent(x);
            return x;
        };
        const int id_bits = codec::bits_for(std::uint64_t(N));

        // Encode: the base tets as they are (their level-0 corners are the base's), then every
        // split's fan. `expected` is the finest level in the probe's order.
        const Parts parts(p.mesh.points, part_count);
        std::vector<Encoder> encoders;
        encoders.reserve(std::size_t(part_count));
        const Bands bands(p, band_factor);
        for (int k = 0; k < part_count; ++k) encoders.emplace_back(forest, bands, capacity, id_bits);
        auto encoder_of = [&](VertexId x) -> Encoder& { return encoders[std::size_t(parts.of(p.mesh.points[x]))]; };
        std::vector<Tet> expected, base_tets;
        expected.reserve(T);
        for (std::size_t t = 0; t < T0; ++t) {
            Tet c;
            for (int i = 0; i < 4; ++i) c[i] = rep(tets[t][i], B);
            base_tets.push_back(c);
            encoder_of(c[0]).base_tet(std::uint32_t(expected.size()), c, tets[t], forest.bucket(B));
            expected.push_back(tets[t]);
        }
        std::vector<Tet> creation, finest, fan_creation, fan_finest;
        std::uint64_t irregular = 0;
        for (std::size_t j = 0; j < p.splits(); ++j) {
            const VertexId u = p.split_parent[j], v = B + VertexId(j), limit = v + 1;
            creation.clear();
            finest.clear();
            for (std::size_t t = std::size_t(p.level_tets[j]); t < std::size_t(p.level_tets[j + 1]); ++t) {
                Tet c, f;
                int slot_of[4];
                VertexId others[2];
                int n = 0;
                for (int i = 0; i < 4; ++i) {
                    const VertexId r = rep(tets[t][i], limit);
                    c[i] = r;
                    if (r != u && r != v) others[n++ & 1] = r;
                }
                if (n != 2) throw std::runtime_error("a re-created tet without its split's edge");
                if (!forest.positive(u, v, others[0], others[1])) std::swap(others[0], others[1]);
                const Tet canonical = {u, v, others[0], others[1]};
                for (int i = 0; i < 4; ++i) slot_of[i] = int(std::find(canonical.begin(), canonical.end(), c[i]) - canonical.begin());
                for (int i = 0; i < 4; ++i) f[slot_of[i]] = tets[t][i];
                creation.push_back(canonical);
                finest.push_back(f);
            }
            if (creation.empty()) continue;
            // Chain the fan: start where no tet's b is its a (an open fan's end), else anywhere.
            std::size_t start = 0;
            for (std::size_t s = 0; s < creation.size(); ++s) {
                bool has_before = false;
                for (const Tet& g : creation) has_before |= g[3] == creation[s][2];
                if (!has_before) {
                    start = s;
                    break;
                }
            }
            fan_creation.clear();
            fan_finest.clear();
            std::vector<bool> used(creation.size(), false);
            for (std::size_t at = start; at < creation.size();) {
                used[at] = true;
                fan_creation.push_back(creation[at]);
                fan_finest.push_back(finest[at]);
                std::size_t next = creation.size();
                for (std::size_t s = 0; s < creation.size(); ++s)
                    if (!used[s] && creation[s][2] == creation[at][3]) next = s;
                at = next;
            }
            if (fan_creation.size() != creation.size()) {
                ++irregular;
                continue;
            }
            const bool closed = fan_creation.back()[3] == fan_creation.front()[2];
            Encoder& encoder = encoder_of(u);
            if (closed) {  // a closed ring starts where u's list holds it first
                std::size_t best = 0;
                int best_at = kMaxList;
                for (std::size_t s = 0; s < fan_creation.size(); ++s) {
                    const int at = encoder.list_position(u, fan_creation[s][2]);
                    if (at >= 0 && at < best_at) best_at = at, best = s;
                }
                std::rotate(fan_creation.begin(), fan_creation.begin() + std::ptrdiff_t(best), fan_creation.end());
                std::rotate(fan_finest.begin(), fan_finest.begin() + std::ptrdiff_t(best), fan_finest.end());
            }
            encoder.fan(std::uint32_t(expected.size()), u, v, closed, fan_creation, fan_finest, forest.bucket(limit));
            expected.insert(expected.end(), fan_finest.begin(), fan_finest.end());
        }
        if (irregular) {
            std::printf("%llu splits whose re-created tets are no fan: not coded, nothing timed\n",
                        (unsigned long long)irregular);
            return 1;
        }
        Bytes bytes;
        std::vector<std::vector<std::vector<std::uint8_t>>> streams;  // part, band
        for (Encoder& e : encoders) {
            streams.emplace_back();
            Bytes part = e.finish(streams.back());
            bytes.splits_in_fans += part.splits_in_fans, bytes.closed += part.closed, bytes.fresh_ids += part.fresh_ids;
            bytes.escapes += part.escapes, bytes.same += part.same;
            bytes.size += part.size;
            bytes.walks_coded.insert(bytes.walks_coded.end(), part.walks_coded.begin(), part.walks_coded.end());
        }

        std::printf("%s: %zu tets, %d vertices (%d in the base), %llu splits, neighbour lists of %d%s%s; %d parts, "
                    "%d threads\n",
                    argv[1], T, N, B, (unsigned long long)p.splits(), capacity,
                    any_side ? ", candidates on any side" : "", spatial ? ", splits in space order" : "", part_count,
                    threads);
        std::printf("  fans: %llu closed, %llu open; ring vertices as ids %llu, escaped %llu; walks %llu, corners "
                    "as the previous tet's %llu\n",
                    (unsigned long long)bytes.closed, (unsigned long long)(bytes.splits_in_fans - bytes.closed),
                    (unsigned long long)bytes.fresh_ids, (unsigned long long)bytes.escapes,
                    (unsigned long long)bytes.walks_coded.size(), (unsigned long long)bytes.same);
        std::printf("  finest level: %zu B, %.2f bits a tet; %d bands\n", bytes.size,
                    8.0 * double(bytes.size) / double(T), bands.count());
        // The finest level, then each asked-for level as a prefix of the same bytes.
        std::vector<std::size_t> levels = {p.splits()};
        for (long n : level_tets) levels.push_back(ptet::level_with_tets(p, n));
        std::size_t wrong_total = 0;
        for (std::size_t level : levels) {
            // The level's tets as the decoder must give them: the finest forms taken up to the level.
            const VertexId top = B + VertexId(level);
            std::vector<Tet> at_level(expected.begin(), expected.begin() + p.level_tets[level]);
            for (Tet& f : at_level)
                for (VertexId& x : f) x = rep(x, top);
            std::vector<double> times;
            std::size_t wrong = 0, decoded_tets = 0;
            for (int r = 0; r < repeat; ++r) {
                const Stopwatch watch;
                const std::vector<Tet> decoded =
                    decode(forest, p, parts, base_tets, bands, streams, capacity, id_bits, level, threads, prefetch, fetch_width);
                times.push_back(watch.ms());
                decoded_tets = decoded.size();
                wrong = decoded.size() == at_level.size() ? 0 : T;
                for (std::size_t t = 0; t < std::min(decoded.size(), at_level.size()); ++t) wrong += decoded[t] != at_level[t];
            }
            // The walks' steps a reader of this level reads (those taken from a vertex of its band
            // or below), and those it follows (inside the level).
            std::uint64_t read = 0, followed = 0;
            const int last_band = bands.of_level(level);
            std::vector<VertexId> path;
            for (const Walk& w : bytes.walks_coded) {
                if (w.tet >= decoded_tets) continue;
                forest.path_up(w.x, w.d, path);
                for (std::size_t s = path.size(); s-- > 0;) {
                    ++read, followed += path[s] < top;
                    if (bands.of_vertex(path[s]) > last_band) break;
                }
            }
            std::printf("  level %zu (%zu tets): decoded in %.1f ms (median of %d), %.0f ns a tet, %zu tets wrong; "
                        "walk steps a tet %.2f read, %.2f followed\n",
                        level, decoded_tets, median(times), repeat, 1e6 * median(times) / double(decoded_tets), wrong,
                        double(read) / double(decoded_tets), double(followed) / double(decoded_tets));
            wrong_total += wrong;
        }
        return wrong_total ? 1 : 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ptet_prefix_probe: %s\n", e.what());
        return 1;
    }
}
