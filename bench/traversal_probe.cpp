// ptet_traversal_probe: what a face-traversal code of a level's tets would cost in an archive,
// in bytes and in decoding time, and whether the archive's tet order survives it.
//
// bench/RESULTS.md ("The budget both goals would share") gives its figures. The archive
// keeps its tets in the order the splits re-create them, so that every level is a prefix; a
// compact code of a mesh (a traversal over shared faces, as the cut-border machine of Gumhold,
// Guthe and Straßer, Vis 1999) visits them in an order of its own. The probe shows that the
// archive's order is not lost on the way: a tet's creation split follows from its finest
// corners and the split forest alone (the split at which two of its corners first share an
// ancestor), so a reader can sort the traversal's tets back into levels. What the traversal does
// not give for free is the archive's vertex ids: a vertex the traversal meets first is coded by
// its id.
//
// The code: a FIFO of open faces (faces of decoded tets whose other side is not decoded yet). For
// each open face popped, one symbol: no tet beyond (boundary), a tet whose fourth vertex is new
// (then its id), one of the face's border neighbours' third vertices (a candidate index), or any
// other vertex (its id). Both sides keep the same border through the same functions: by default
// TwinBorder, which pairs every open face's edges with the faces across them; with --lists
// ListBorder, which finds them in per-vertex lists of open faces. TwinBorder's decoder keeps no
// table of faces: the encoder codes the open faces its pairs would not tell a new tet meets.
// It also codes the input's tet order as it would be without the star to predict it: each
// level's new tets take a set of input ids (encode_input_order), which still needs the archive's
// order within a split; or, for a reader that never replays, a permutation of no structure
// (encode_permutation). And it gives the entropy of the input's corner order given each tet's
// orientation (probe_corner_order). This is a probe, not an archive format: no values, no damage
// checks.
//
// usage: ptet_traversal_probe ARCHIVE [TETS ...] [--repeat R] [--parts P] [--lifo] [--lists] [--prefix]
//                             [--whole FAST_ARCHIVE]
//   codes the finest level and the levels with at least TETS tets; prints bytes, bits a tet and
//   the median decoding time of R runs (default 7). --parts P codes P slabs of the mesh apart and
//   decodes them on P threads; --lifo pops the newest open face first; --prefix codes each popped
//   face in one static prefix code (PrefixSink) instead of the adaptive range coder; --whole also times
//   today's reader on a whole finest level (best a --fast-levels archive), wall and CPU.
#include "bench/measure.h"
#include "codec/prefix_code.h"
#include "codec/range_coder.h"
#include "common/huge_pages.h"
#include "format/archive.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>
#include <unordered_map>
#include <sys/resource.h>
#include <vector>

namespace {

using namespace ptet;
using bench::median;
using bench::Stopwatch;

using codec::bits_for;


constexpr int kMaxCandidates = 8;
enum Kind : unsigned { boundary = 0, new_vertex = 1, candidate = 2, far_vertex = 3 };

struct Models {
    codec::BitTreeModel<2> kind[kMaxCandidates + 1];
    codec::BitTreeModel<3> rank[kMaxCandidates + 1];
    std::uint16_t missed = codec::kProbInit;  // the border's guess of the faces met misses one
    std::uint16_t glued = codec::kProbInit;   // then, per face it guessed open: it meets one
};

// The border of the decoded part: its open faces in FIFO (or LIFO) order, and for every vertex
// on it the open faces through it with their two other corners, in a list of its own. Lists are
// taken from a pool when a vertex comes onto the border and given back when it leaves, so the
// few thousand in use stay in cache however the vertices are numbered; a face knows where it is
// in its corners' lists, so closing it takes no search.
struct ListBorder {
    struct Face {
        VertexId v[3];
        std::uint32_t at[3];  // its place in the list of v[i]
        bool open;
    };
    struct Slot {
        std::int32_t face;
        VertexId p, q;       // the face's corners after this vertex, in its order
        std::int32_t corner;  // this vertex is corner `corner` of the face
    };
    std::vector<Face> faces;
    std::vector<std::int32_t> list_of;  // per vertex, its list in `lists`, -1: not on the border
    std::vector<std::vector<Slot>> lists;
    std::vector<std::int32_t> free_lists;
    std::vector<std::int32_t> stack;    // LIFO: faces still to pop
    std::size_t queue = 0;              // FIFO: the next face to pop
    bool lifo = false;
    std::size_t open_faces = 0, peak_open_faces = 0;

    ListBorder(std::size_t vertices, bool lifo, bool) : list_of(vertices, -1), lifo(lifo) {}
    bool empty() const { return lifo ? stack.empty() : queue == faces.size(); }
    // The next face to code, or -1 if it closed since it was opened.
    std::int32_t pop() {
        std::int32_t f;
        if (lifo) {
            f = stack.back();
            stack.pop_back();
        } else {
            f = static_cast<std::int32_t>(queue++);
        }
        return faces[f].open ? f : -1;
    }

    // The open faces through x: a pointer and a count.
    std::pair<const Slot*, int> around(VertexId x) const {
        if (list_of[x] < 0) return {nullptr, 0};
        const auto& list = lists[list_of[x]];
        return {list.data(), static_cast<int>(list.size())};
    }
    void add(VertexId x, Slot slot) {
        if (list_of[x] < 0) {  // onto the border
            if (free_lists.empty()) {
                free_lists.push_back(static_cast<std::int32_t>(lists.size()));
                lists.emplace_back();
            }
            list_of[x] = free_lists.back();
            free_lists.pop_back();
        }
        auto& list = lists[list_of[x]];
        faces[slot.face].at[slot.corner] = static_cast<std::uint32_t>(list.size());
        list.push_back(slot);
    }
    void remove(VertexId x, std::int32_t face, int corner) {
        auto& list = lists[list_of[x]];
        const std::uint32_t i = faces[face].at[corner];
        list[i] = list.back();
        faces[list[i].face].at[list[i].corner] = i;
        list.pop_back();
        if (list.empty()) {  // off the border
            free_lists.push_back(list_of[x]);
            list_of[x] = -1;
        }
    }
    void open_face(VertexId a, VertexId b, VertexId c) {
        const auto f = static_cast<std::int32_t>(faces.size());
        faces.push_back({{a, b, c}, {0, 0, 0}, true});
        peak_open_faces = std::max(peak_open_faces, ++open_faces);
        add(a, {f, b, c, 0});
        add(b, {f, c, a, 1});
        add(c, {f, a, b, 2});
        if (lifo) stack.push_back(f);
    }
    void close_face(std::int32_t f) {
        faces[f].open = false;
        --open_faces;
        for (int c = 0; c < 3; ++c) remove(faces[f].v[c], f, c);
    }

    // Third vertices of the open faces beyond each edge of face f, edge by edge ((v0, v1),
    // (v1, v2), (v2, v0)), distinct: v0's faces give its two edges, v1's the third.
    int candidates(std::int32_t f, VertexId out[kMaxCandidates]) const {
        const VertexId v0 = faces[f].v[0], v1 = faces[f].v[1], v2 = faces[f].v[2];
        VertexId edge[3][kMaxCandidates];
        int count[3] = {0, 0, 0};
        auto note = [&](int e, VertexId w) {
            if (count[e] < kMaxCandidates) edge[e][count[e]++] = w;
        };
        // The open faces through x other than f: for each (y, e) wanted, the third vertex of
        // those that also hold y goes to edge e.
        auto scan = [&](VertexId x, std::initializer_list<std::pair<VertexId, int>> wanted) {
            const auto [list, n] = around(x);
            for (int i = 0; i < n; ++i) {
                const Slot& s = list[i];
                if (s.face == f) continue;
                for (const auto& [y, e] : wanted) {
                    if (s.p == y) note(e, s.q);
                    else if (s.q == y) note(e, s.p);
                }
            }
        };
        scan(v0, {{v1, 0}, {v2, 2}});
        scan(v1, {{v2, 1}});
        int n = 0;
        const VertexId opposite[3] = {v2, v0, v1};
        for (int e = 0; e < 3; ++e)
            for (int i = 0; i < count[e] && n < kMaxCandidates; ++i) {
                const VertexId w = edge[e][i];
                if (w == opposite[e] || std::find(out, out + n, w) != out + n) continue;
                out[n++] = w;
            }
        return n;
    }
    // The open faces (d, v[e], v[e + 1]) a tet on face f meets, from d's list: exact.
    void guess_met(std::int32_t f, VertexId d, std::int32_t met[3]) const {
        const VertexId v[3] = {faces[f].v[0], faces[f].v[1], faces[f].v[2]};
        met[0] = met[1] = met[2] = -1;
        const auto [list, n] = around(d);
        for (int i = 0; i < n; ++i) {
            const Slot& s = list[i];
            for (int e = 0; e < 3; ++e) {
                const VertexId x = v[e], y = v[(e + 1) % 3];
                if (met[e] < 0 && ((s.p == x && s.q == y) || (s.p == y && s.q == x))) met[e] = s.face;
            }
        }
    }
    std::int32_t find_open(VertexId a, VertexId b, VertexId c) const {
        const auto [list, n] = around(a);
        for (int i = 0; i < n; ++i)
            if ((list[i].p == b && list[i].q == c) || (list[i].p == c && list[i].q == b)) return list[i].face;
        return -1;
    }
    std::size_t face_slots() const { return faces.size(); }
    // Tet (face f, d) is decoded: f closes, and each of its other faces closes the open face it
    // meets (met[e], -1: none) or opens.
    void attach(std::int32_t f, VertexId d, const std::int32_t met[3]) {
        const VertexId v[3] = {faces[f].v[0], faces[f].v[1], faces[f].v[2]};
        close_face(f);
        for (int e = 0; e < 3; ++e) {
            if (met[e] >= 0)
                close_face(met[e]);
            else
                open_face(v[(e + 1) % 3], v[e], d);  // seen from the new tet's other side
        }
    }
    void start(const Tet& t) {
        for (const auto& c : kTetFaceCorners) open_face(t[c[0]], t[c[1]], t[c[2]]);
    }
};

std::uint64_t face_key(VertexId a, VertexId b, VertexId c) {
    if (a > b) std::swap(a, b);
    if (b > c) std::swap(b, c);
    if (a > b) std::swap(a, b);
    return (std::uint64_t(a) << 42) ^ (std::uint64_t(b) << 21) ^ std::uint64_t(c);
}

// The same border with the faces beyond each edge known: every open face's three edges are
// half-edges paired with the open face across that edge on the border (none where the border
// itself has a rim, after a boundary face). Candidates are then the three faces across, with no
// search. A new tet's face meets an open face, as a rule, across the edge it shares with the
// popped face; the encoder, which keeps all open faces in a hash table (`indexed`), codes the
// rare exceptions, so the decoder keeps no table.
struct TwinBorder {
    // Edge e of a face's corners reversed, (v0, v2, v1), is the face's own edge kReversedEdge[e].
    static constexpr int kReversedEdge[3] = {2, 1, 0};
    struct Face {
        VertexId v[3];
        bool open;
    };
    // Faces are recycled once closed, so the few thousand open ones stay in cache; an entry of the
    // order to pop them in carries the face's generation, to tell a recycled face from the one pushed.
    std::vector<Face> faces;
    std::vector<std::uint32_t> generation;
    std::vector<std::int32_t> free_faces;
    std::vector<std::int32_t> twin;  // per half-edge 3 f + e (v[e] -> v[e + 1]): its pair, -1: none
    struct Entry {
        std::int32_t face;
        std::uint32_t generation;
    };
    std::vector<Entry> order;  // FIFO from `queue`, or LIFO from the back
    std::size_t queue = 0;
    bool lifo = false;
    std::size_t open_faces = 0, peak_open_faces = 0;
    // Open faces by face_key: linear probing, deleted by shifting back.
    std::vector<std::uint64_t> keys;
    std::vector<std::int32_t> values;
    std::size_t mask = 0, stored = 0;
    static constexpr std::uint64_t kEmpty = ~std::uint64_t{0};

    bool indexed = false;

    TwinBorder(std::size_t, bool lifo, bool indexed) : lifo(lifo), indexed(indexed) {
        if (indexed) rehash(1u << 14);
    }
    bool empty() const { return lifo ? order.empty() : queue == order.size(); }
    std::int32_t pop() {
        Entry entry;
        if (lifo) {
            entry = order.back();
            order.pop_back();
        } else {
            entry = order[queue++];
            if (queue >= 4096 && 2 * queue >= order.size()) {  // drop the popped entries: the FIFO stays small
                order.erase(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(queue));
                queue = 0;
            }
        }
        return generation[entry.face] == entry.generation && faces[entry.face].open ? entry.face : -1;
    }

    static std::size_t slot_hash(std::uint64_t key) { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20); }
    void rehash(std::size_t capacity) {
        std::vector<std::uint64_t> old_keys = std::move(keys);
        std::vector<std::int32_t> old_values = std::move(values);
        keys.assign(capacity, kEmpty);
        values.assign(capacity, -1);
        mask = capacity - 1;
        stored = 0;
        for (std::size_t i = 0; i < old_keys.size(); ++i)
            if (old_keys[i] != kEmpty) insert(old_keys[i], old_values[i]);
    }
    void insert(std::uint64_t key, std::int32_t face) {
        if (2 * (stored + 1) > keys.size()) rehash(keys.size() * 2);
        std::size_t i = slot_hash(key) & mask;
        while (keys[i] != kEmpty) i = (i + 1) & mask;
        keys[i] = key;
        values[i] = face;
        ++stored;
    }
    std::int32_t lookup(std::uint64_t key) const {
        for (std::size_t i = slot_hash(key) & mask; keys[i] != kEmpty; i = (i + 1) & mask)
            if (keys[i] == key) return values[i];
        return -1;
    }
    void erase(std::uint64_t key) {
        std::size_t i = slot_hash(key) & mask;
        while (keys[i] != key) i = (i + 1) & mask;
        for (std::size_t j = (i + 1) & mask; keys[j] != kEmpty; j = (j + 1) & mask) {
            const std::size_t home = slot_hash(keys[j]) & mask;
            // Move j back into the hole at i unless its home lies cyclically in (i, j].
            if (((j - home) & mask) >= ((j - i) & mask)) {
                keys[i] = keys[j];
                values[i] = values[j];
                i = j;
            }
        }
        keys[i] = kEmpty;
        --stored;
    }

    std::int32_t new_face(VertexId a, VertexId b, VertexId c) {
        std::int32_t f;
        if (free_faces.empty()) {
            f = static_cast<std::int32_t>(faces.size());
            faces.emplace_back();
            generation.push_back(0);
            twin.insert(twin.end(), {-1, -1, -1});
        } else {
            f = free_faces.back();
            free_faces.pop_back();
            ++generation[f];
        }
        faces[f] = {{a, b, c}, true};
        twin[3 * f] = twin[3 * f + 1] = twin[3 * f + 2] = -1;
        if (indexed) insert(face_key(a, b, c), f);
        peak_open_faces = std::max(peak_open_faces, ++open_faces);
        order.push_back({f, generation[f]});
        return f;
    }
    void remove_face(std::int32_t f) {
        faces[f].open = false;
        --open_faces;
        if (indexed) erase(face_key(faces[f].v[0], faces[f].v[1], faces[f].v[2]));
    }
    // Gives closed faces back once nothing refers to them any more (after a repair).
    void recycle(const std::int32_t* gone, int count) { free_faces.insert(free_faces.end(), gone, gone + count); }
    std::uint64_t edge_of(std::int32_t half) const {
        const Face& face = faces[half / 3];
        VertexId a = face.v[half % 3], b = face.v[(half % 3 + 1) % 3];
        if (a > b) std::swap(a, b);
        return (std::uint64_t(a) << 32) | std::uint32_t(b);
    }
    // After faces `gone` closed and `made` opened: the half-edges left without a pair (the pairs
    // of closed ones, and the new ones) are paired edge by edge, in the order met.
    void repair(const std::int32_t* gone, int gone_count, const std::int32_t* made, int made_count) {
        std::int32_t loose[24];
        std::uint64_t edge[24];
        int n = 0;
        for (int i = 0; i < gone_count; ++i)
            for (int e = 0; e < 3; ++e) {
                const std::int32_t t = twin[3 * gone[i] + e];
                if (t >= 0 && faces[t / 3].open) loose[n++] = t;
            }
        for (int i = 0; i < made_count; ++i)
            for (int e = 0; e < 3; ++e) loose[n++] = 3 * made[i] + e;
        for (int i = 0; i < n; ++i) edge[i] = edge_of(loose[i]);
        for (int i = 0; i < n; ++i) {
            if (loose[i] < 0) continue;
            const std::int32_t a = loose[i];
            twin[a] = -1;
            for (int j = i + 1; j < n; ++j)
                if (loose[j] >= 0 && edge[j] == edge[i]) {
                    twin[a] = loose[j];
                    twin[loose[j]] = a;
                    loose[j] = -1;
                    break;
                }
        }
    }
    void close_face(std::int32_t f) {  // boundary: nothing beyond; its edges become the border's rim
        remove_face(f);
        for (int e = 0; e < 3; ++e)
            if (twin[3 * f + e] >= 0) twin[twin[3 * f + e]] = -1;
        recycle(&f, 1);
    }

    // The third vertices of the faces across f's edges, distinct, none of f's.
    int candidates(std::int32_t f, VertexId out[kMaxCandidates]) const {
        int n = 0;
        const Face& face = faces[f];
        for (int e = 0; e < 3; ++e) {
            const std::int32_t t = twin[3 * f + e];
            if (t < 0) continue;
            const Face& other = faces[t / 3];
            const VertexId w = other.v[(t % 3 + 2) % 3];
            if (w == face.v[(e + 2) % 3] || std::find(out, out + n, w) != out + n) continue;
            out[n++] = w;
        }
        return n;
    }
    // The open faces (d, v[e], v[e + 1]) a tet on face f meets, as far as the faces across f's
    // edges tell: no face it names is wrong, but one not across may be missed.
    void guess_met(std::int32_t f, VertexId d, std::int32_t met[3]) const {
        for (int e = 0; e < 3; ++e) {
            const std::int32_t t = twin[3 * f + e];
            met[e] = t >= 0 && faces[t / 3].v[(t % 3 + 2) % 3] == d ? t / 3 : -1;
        }
    }
    std::int32_t find_open(VertexId a, VertexId b, VertexId c) const { return lookup(face_key(a, b, c)); }
    std::size_t face_slots() const { return faces.size(); }
    // The half-edge of face g from x to y, or -1 if g has none.
    std::int32_t half_edge(std::int32_t g, VertexId x, VertexId y) const {
        for (int k = 0; k < 3; ++k)
            if (faces[g].v[k] == x && faces[g].v[(k + 1) % 3] == y) return 3 * g + k;
        return -1;
    }
    void pair(std::int32_t a, std::int32_t b) {
        if (a >= 0) twin[a] = b;
        if (b >= 0) twin[b] = a;
    }
    // Tet (face f, d) is decoded: f closes, and each of its other faces closes the open face it
    // meets (met[e]) or opens as (v[e + 1], v[e], d). The pairs change only on the new tet's six
    // edges, each held by two of its faces: f's three edges, and the three through d.
    void attach(std::int32_t f, VertexId d, const std::int32_t met_by_f[3]) {
        // The new tet's corners taken as f's reversed, v = (f0, f2, f1), so that its new faces,
        // (v[e + 1], v[e], d), point the way f does: from the decoded side to the undecoded one
        // (or all the other way, as the component's first tet set them). Every met face is then
        // oriented against the new tet's, and the pairs follow without a search.
        const VertexId v[3] = {faces[f].v[0], faces[f].v[2], faces[f].v[1]};
        const std::int32_t met[3] = {met_by_f[kReversedEdge[0]], met_by_f[kReversedEdge[1]], met_by_f[kReversedEdge[2]]};
        // A met face is the same triangle seen from the other side: v[e] -> v[e + 1] -> d.
        std::int32_t on_f[3], on_d[3], at_d[3];  // met[e]'s half-edges v[e]->v[e+1], d->v[e], v[e+1]->d
        for (int e = 0; e < 3; ++e) {
            if (met[e] < 0) continue;
            on_f[e] = half_edge(met[e], v[e], v[(e + 1) % 3]);
            on_d[e] = half_edge(met[e], d, v[e]);
            at_d[e] = half_edge(met[e], v[(e + 1) % 3], d);
            if (on_f[e] < 0 || on_d[e] < 0 || at_d[e] < 0) return attach_in_general(f, d, v, met);
        }
        std::int32_t across[3];  // what was across f's edges
        for (int e = 0; e < 3; ++e) across[e] = twin[3 * f + kReversedEdge[e]];
        remove_face(f);
        std::int32_t made[3] = {-1, -1, -1};
        for (int e = 2; e >= 0; --e) {  // in the order of f's own edges, which the FIFO keeps
            if (met[e] >= 0)
                remove_face(met[e]);
            else
                made[e] = new_face(v[(e + 1) % 3], v[e], d);
        }
        for (int e = 0; e < 3; ++e) {
            // f's edge e: the new face takes f's place, or the met face leaves two others to pair.
            if (made[e] >= 0)
                pair(3 * made[e], across[e]);
            else if (across[e] != on_f[e])
                pair(across[e], twin[on_f[e]]);
            // The edge (v[e], d), between the faces of edges e - 1 and e.
            const int before = (e + 2) % 3;
            const std::int32_t mine = made[e] >= 0 ? 3 * made[e] + 1 : twin[on_d[e]];
            const std::int32_t theirs = made[before] >= 0 ? 3 * made[before] + 2 : twin[at_d[before]];
            if (made[e] < 0 && made[before] < 0 && twin[on_d[e]] == at_d[before]) continue;  // both met each other
            pair(mine, theirs);
        }
        std::int32_t gone[4] = {f};
        int gone_count = 1;
        for (int e = 0; e < 3; ++e)
            if (met[e] >= 0) gone[gone_count++] = met[e];
        recycle(gone, gone_count);
    }
    // The same for a met face not oriented against the new tet's (not in a consistently oriented
    // border): the pairs are found again among all half-edges left loose.
    void attach_in_general(std::int32_t f, VertexId d, const VertexId v[3], const std::int32_t met[3]) {
        std::int32_t gone[4] = {f}, made[3];
        int gone_count = 1, made_count = 0;
        remove_face(f);
        for (int e = 0; e < 3; ++e) {
            if (met[e] >= 0) {
                remove_face(met[e]);
                gone[gone_count++] = met[e];
            } else {
                made[made_count++] = new_face(v[(e + 1) % 3], v[e], d);
            }
        }
        repair(gone, gone_count, made, made_count);
        recycle(gone, gone_count);
    }
    void start(const Tet& t) {
        std::int32_t made[4];
        for (int i = 0; i < 4; ++i) made[i] = new_face(t[kTetFaceCorners[i][0]], t[kTetFaceCorners[i][1]], t[kTetFaceCorners[i][2]]);
        repair(nullptr, 0, made, 4);
    }
};

struct Options {
    bool lifo = false;   // pop the newest open face first
    bool lists = false;  // ListBorder instead of TwinBorder
    int parts = 1;       // slabs coded apart, decoded on as many threads
    bool prefix = false; // static prefix codes instead of the range coder
};

// Where the traversal's symbols go, and where the decoder reads them from, in the same order: a
// vertex id (a component's first tet, a new or far vertex), each popped face's kind (with its
// candidate index, and whether the border's guess of the faces met misses one), then per missed
// face whether it meets one and that face's slot.
//
// RangeSink / RangeSource: adaptive binary range coding, the ids and slots as direct bits.
class RangeSink {
public:
    explicit RangeSink(int id_bits) : id_bits_(id_bits) {}
    void vertex(VertexId x) { rc_.direct(static_cast<std::uint32_t>(x), id_bits_); }
    void face(int n, Kind kind, int at, bool /*missed: coded after the vertex*/) {
        models_.kind[n].encode(rc_, kind);
        if (kind == candidate) models_.rank[n].encode(rc_, static_cast<std::uint32_t>(at));
    }
    void missed(bool missed) { rc_.bit(models_.missed, missed); }
    void glued(bool glued) { rc_.bit(models_.glued, glued); }
    void slot(std::uint32_t g, int bits) { rc_.direct(g, bits); }
    std::vector<std::uint8_t> finish() { return rc_.finish(); }

private:
    codec::RangeEncoder rc_;
    Models models_;
    int id_bits_;
};

class RangeSource {
public:
    RangeSource(const std::vector<std::uint8_t>& bytes, int id_bits) : rc_(bytes.data(), bytes.size()), id_bits_(id_bits) {}
    std::uint32_t vertex() { return rc_.direct(id_bits_); }
    Kind face(int n, unsigned& at) {
        const auto kind = static_cast<Kind>(models_.kind[n].decode(rc_));
        if (kind == candidate) at = models_.rank[n].decode(rc_);
        return kind;
    }
    bool missed() { return rc_.bit(models_.missed); }
    bool glued() { return rc_.bit(models_.glued); }
    std::uint32_t slot(int bits) { return rc_.direct(bits); }

private:
    codec::RangeDecoder rc_;
    Models models_;
    int id_bits_;
};

// A static prefix code for symbols seen `counts` times; one with fewer than two symbols seen
// gets two (a code needs two).
codec::PrefixEncoder prefix_code(std::vector<std::uint64_t> counts) {
    if (std::count_if(counts.begin(), counts.end(), [](std::uint64_t x) { return x > 0; }) < 2)
        counts[0] = std::max<std::uint64_t>(counts[0], 1), counts[1] = std::max<std::uint64_t>(counts[1], 1);
    return codec::PrefixEncoder(codec::code_lengths(counts));
}

// PrefixSink / PrefixSource (--prefix): one symbol a popped face, through a static prefix code per
// candidate count n: boundary, or (new vertex, far vertex, candidate 0 .. n - 1) twice, without
// and with a missed face; ids, glue bits and slots raw in the same bit stream. A face is one
// table look-up, where the range coder takes two to six adaptive steps.
int face_symbol(Kind kind, int at, bool missed, int n) {
    if (kind == boundary) return 0;
    const int base = kind == new_vertex ? 0 : kind == far_vertex ? 1 : 2 + at;
    return 1 + base + (missed ? n + 2 : 0);
}
constexpr std::size_t kFaceSymbols = 1 + 2 * (kMaxCandidates + 2);

class PrefixSink {
public:
    explicit PrefixSink(int id_bits) : id_bits_(id_bits) {}
    void vertex(VertexId x) { items_.push_back({-1, static_cast<std::uint32_t>(x), static_cast<std::int8_t>(id_bits_)}); }
    void face(int n, Kind kind, int at, bool missed) {
        items_.push_back({static_cast<std::int16_t>(n), static_cast<std::uint32_t>(face_symbol(kind, at, missed, n)), 0});
    }
    void missed(bool) {}  // in the face's symbol
    void glued(bool glued) { items_.push_back({-1, glued ? 1u : 0u, 1}); }
    void slot(std::uint32_t g, int bits) { items_.push_back({-1, g, static_cast<std::int8_t>(bits)}); }
    std::vector<std::uint8_t> finish() {
        std::vector<std::vector<std::uint64_t>> counts(kMaxCandidates + 1, std::vector<std::uint64_t>(kFaceSymbols, 0));
        for (const Item& item : items_)
            if (item.context >= 0) ++counts[item.context][item.value];
        std::vector<codec::PrefixEncoder> codes;
        codec::BitWriter out;
        for (const auto& c : counts) {
            codes.push_back(prefix_code(c));
            codes.back().write_lengths(out);
        }
        for (const Item& item : items_) {
            if (item.context >= 0)
                codes[item.context].put(out, item.value);
            else
                out.put(item.value, item.bits);
        }
        return out.finish();
    }

private:
    struct Item {
        std::int16_t context;  // the candidate count, -1: raw bits
        std::uint32_t value;
        std::int8_t bits;
    };
    std::vector<Item> items_;
    int id_bits_;
};

class PrefixSource {
public:
    PrefixSource(const std::vector<std::uint8_t>& bytes, int id_bits) : in_(bytes.data(), bytes.size()), id_bits_(id_bits) {
        for (auto& code : codes_)
            if (!code.read(in_, kFaceSymbols)) throw std::runtime_error("bad face code table");
    }
    std::uint32_t vertex() { return in_.bits(id_bits_); }
    Kind face(int n, unsigned& at) {
        int symbol = codes_[n].get(in_);
        if (symbol < 0) throw std::runtime_error("bits that start no face code");
        if (symbol == 0) return boundary;
        --symbol;
        missed_ = symbol >= n + 2;
        if (missed_) symbol -= n + 2;
        if (symbol == 0) return new_vertex;
        if (symbol == 1) return far_vertex;
        at = static_cast<unsigned>(symbol - 2);
        return candidate;
    }
    bool missed() const { return missed_; }
    bool glued() { return in_.bits(1) != 0; }
    std::uint32_t slot(int bits) { return in_.bits(bits); }

private:
    codec::BitReader in_;
    codec::PrefixDecoder codes_[kMaxCandidates + 1];
    int id_bits_;
    bool missed_ = false;
};

// Codes the tets t with part_of[t] == part; a face towards another part counts as boundary.
template <class BorderType, class Sink>
std::vector<std::uint8_t> encode(const TetMesh& mesh, const Options& options, const std::vector<int>& part_of, int part) {
    const std::vector<Tet>& tets = mesh.tets;
    const std::size_t vertices = mesh.vertex_count();
    if (vertices >= (std::size_t{1} << 21)) throw std::runtime_error("the probe's face keys take at most 2^21 vertices");
    const bool lifo = options.lifo;
    std::unordered_map<std::uint64_t, std::array<std::int32_t, 2>> face_tets;
    face_tets.reserve(tets.size() * 2 + 16);
    for (std::size_t t = 0; t < tets.size(); ++t)
        for (const auto& f : kTetFaceCorners) {
            auto& e = face_tets.try_emplace(face_key(tets[t][f[0]], tets[t][f[1]], tets[t][f[2]]), std::array<std::int32_t, 2>{-1, -1}).first->second;
            (e[0] < 0 ? e[0] : e[1]) = static_cast<std::int32_t>(t);
        }
    BorderType border(vertices, lifo, true);
    std::vector<char> done(tets.size(), 0), seen(vertices, 0);
    Sink sink(bits_for(vertices));
    std::size_t decoded = 0, next_start = 0;
    for (std::size_t t = 0; t < tets.size(); ++t)
        if (part_of[t] != part) done[t] = 1, ++decoded;  // not this part's: never coded
    auto take = [&](std::int32_t t) {
        done[t] = 1;
        ++decoded;
    };
    while (decoded < tets.size()) {
        if (border.empty()) {  // a new component (the first included)
            while (done[next_start]) ++next_start;
            const std::size_t start = next_start;
            const Tet& t = tets[start];
            for (VertexId x : t) sink.vertex(x), seen[x] = 1;
            border.start(t);
            take(static_cast<std::int32_t>(start));
            continue;
        }
        const std::int32_t f = border.pop();
        if (f < 0) continue;  // closed since it was opened
        VertexId cand[kMaxCandidates];
        const int n = border.candidates(f, cand);
        const auto& face = border.faces[f];
        // An open face has its decoded tet on one side: the other side is the tet to code.
        const auto& holders = face_tets.at(face_key(face.v[0], face.v[1], face.v[2]));
        const std::int32_t other = holders[0] >= 0 && !done[holders[0]] ? holders[0] : holders[1] >= 0 && !done[holders[1]] ? holders[1] : -1;
        if (other < 0) {
            sink.face(n, boundary, 0, false);
            border.close_face(f);
            continue;
        }
        VertexId d = -1;
        for (VertexId x : tets[other])
            if (x != face.v[0] && x != face.v[1] && x != face.v[2]) d = x;
        const int at = static_cast<int>(std::find(cand, cand + n, d) - cand);
        const Kind kind = !seen[d] ? new_vertex : at < n ? candidate : far_vertex;
        seen[d] = 1;
        // The faces the new tet meets: the border's guess, and where it misses one, the face's slot.
        std::int32_t met[3], truth[3];
        border.guess_met(f, d, met);
        const VertexId v[3] = {face.v[0], face.v[1], face.v[2]};
        bool missed = false;
        for (int e = 0; e < 3; ++e) {
            truth[e] = border.find_open(d, v[e], v[(e + 1) % 3]);
            missed |= truth[e] != met[e];
        }
        sink.face(n, kind, at, missed);
        if (kind != candidate) sink.vertex(d);
        sink.missed(missed);
        if (missed) {
            const int slot_bits = bits_for(border.face_slots());
            for (int e = 0; e < 3; ++e) {
                if (met[e] >= 0) continue;
                sink.glued(truth[e] >= 0);
                if (truth[e] >= 0) sink.slot(static_cast<std::uint32_t>(truth[e]), slot_bits);
            }
        }
        border.attach(f, d, truth);
        take(other);
    }
    return sink.finish();
}

// Decodes `count` tets: corners as the traversal gives them (a tet is its face, then d).
template <class BorderType, class Source>
std::vector<Tet> decode(const std::vector<std::uint8_t>& bytes, std::size_t count, std::size_t vertices, bool lifo,
                        std::size_t& peak_open_faces) {
    Source source(bytes, bits_for(vertices));
    BorderType border(vertices, lifo, false);
    std::vector<Tet> tets;
    tets.reserve(count);
    advise_huge_pages(tets);  // as the archive's reader does for the arrays it fills
    auto vertex = [&](std::uint32_t id) {
        if (id >= vertices) throw std::runtime_error("vertex id " + std::to_string(id) + " out of range");
        return static_cast<VertexId>(id);
    };
    while (tets.size() < count) {
        if (border.empty()) {
            Tet t;
            for (VertexId& x : t) x = vertex(source.vertex());
            border.start(t);
            tets.push_back(t);
            continue;
        }
        const std::int32_t f = border.pop();
        if (f < 0) continue;
        VertexId cand[kMaxCandidates];
        const int n = border.candidates(f, cand);
        unsigned at = 0;
        const Kind kind = source.face(n, at);
        if (kind == boundary) {
            border.close_face(f);
            continue;
        }
        VertexId d;
        if (kind == candidate) {
            if (at >= static_cast<unsigned>(n)) throw std::runtime_error("candidate " + std::to_string(at) + " of " + std::to_string(n));
            d = cand[at];
        } else
            d = vertex(source.vertex());
        const auto& face = border.faces[f];
        tets.push_back({face.v[0], face.v[1], face.v[2], d});
        std::int32_t met[3];
        border.guess_met(f, d, met);
        if (source.missed()) {
            const std::size_t slots = border.face_slots();
            const int slot_bits = bits_for(slots);
            for (int e = 0; e < 3; ++e) {
                if (met[e] >= 0 || !source.glued()) continue;
                const std::uint32_t g = source.slot(slot_bits);
                if (g >= slots || !border.faces[g].open) throw std::runtime_error("met face " + std::to_string(g) + " is not open");
                met[e] = static_cast<std::int32_t>(g);
            }
        }
        border.attach(f, d, met);
    }
    peak_open_faces = border.peak_open_faces;
    return tets;
}

// The input's tet order with no star to predict it: each level's new tets (the base's, then each
// split's) hold input ids in increasing order, so only the set of ids each group takes is coded,
// as gaps among the ids no earlier group took: about log2(T! / (m_0! m_1! ...)) bits. Two sets of
// free ids give the encoder an id's rank and the decoder a rank's id: FreeIdSet exactly, EpochIds
// for a few more bits and one load a rank.

// The free ids exactly, as bits with a Fenwick tree of counts over blocks of 512.
class FreeIdSet {
public:
    static constexpr const char* kName = "exact free ids (bits + Fenwick tree)";
    explicit FreeIdSet(std::size_t n) : words_((n + 63) / 64, ~std::uint64_t{0}), tree_((words_.size() + 7) / 8 + 1, 0), n_(n) {
        if (n % 64) words_.back() = (std::uint64_t{1} << (n % 64)) - 1;
        for (std::size_t b = 0; b + 1 < tree_.size(); ++b) {
            std::int32_t count = 0;
            for (std::size_t w = 8 * b; w < std::min(words_.size(), 8 * b + 8); ++w) count += __builtin_popcountll(words_[w]);
            add(b, count);
        }
        while (2 * top_ < tree_.size()) top_ *= 2;
    }
    std::size_t size() const { return n_; }
    // Free ids below x.
    std::size_t rank(std::size_t x) const {
        const std::size_t block = x / 512;
        std::size_t r = 0;
        for (std::size_t i = block; i > 0; i -= i & (~i + 1)) r += static_cast<std::size_t>(tree_[i]);
        for (std::size_t w = 8 * block; w < x / 64; ++w) r += static_cast<std::size_t>(__builtin_popcountll(words_[w]));
        if (x % 64) r += static_cast<std::size_t>(__builtin_popcountll(words_[x / 64] & ((std::uint64_t{1} << (x % 64)) - 1)));
        return r;
    }
    // The free id of rank k, or size() if there is none.
    std::size_t select(std::size_t k) const {
        std::size_t block = 0;
        for (std::size_t step = top_; step > 0; step >>= 1)
            if (block + step < tree_.size() && static_cast<std::size_t>(tree_[block + step]) <= k) {
                block += step;
                k -= static_cast<std::size_t>(tree_[block]);
            }
        for (std::size_t w = 8 * block; w < std::min(words_.size(), 8 * block + 8); ++w) {
            const auto count = static_cast<std::size_t>(__builtin_popcountll(words_[w]));
            if (k >= count) {
                k -= count;
                continue;
            }
            std::uint64_t bits = words_[w];
            std::size_t base = 64 * w;
            for (;;) {  // a byte at a time, then a bit at a time
                const auto in_byte = static_cast<std::size_t>(__builtin_popcountll(bits & 0xFF));
                if (k < in_byte) break;
                k -= in_byte;
                bits >>= 8;
                base += 8;
            }
            for (; k > 0; --k) bits &= bits - 1;
            return base + static_cast<std::size_t>(__builtin_ctzll(bits));
        }
        return n_;
    }
    void take(std::size_t x, std::size_t /*rank*/) {
        words_[x / 64] &= ~(std::uint64_t{1} << (x % 64));
        add(x / 512, -1);
    }
    void end_group() {}

private:
    void add(std::size_t block, std::int32_t delta) {
        for (std::size_t i = block + 1; i < tree_.size(); i += i & (~i + 1)) tree_[i] += delta;
    }
    std::vector<std::uint64_t> words_;
    std::vector<std::int32_t> tree_;  // Fenwick tree over blocks, 1-based
    std::size_t n_;
    std::size_t top_ = 1;  // the greatest power of two below the tree's size
};

// The ids that were free when the epoch began, in increasing order: a rank's id is one load. The
// ranks still count the ids taken since, which costs about log2(1 / kKept) / 2 bits a tet; an
// epoch ends (between groups) when a tenth of its ids are taken, and the array is compacted
// without branches, about n / (1 - kKept) moves in all. The taken ranks are bits, so that they
// stay in cache.
class EpochIds {
public:
    static constexpr const char* kName = "ids free at the epoch's start (an array)";
    static constexpr double kKept = 0.9;
    explicit EpochIds(std::size_t n) : ids_(n), taken_((n + 63) / 64, 0) {
        for (std::size_t i = 0; i < n; ++i) ids_[i] = static_cast<TetId>(i);
    }
    std::size_t size() const { return ids_.size(); }
    std::size_t rank(std::size_t x) const {
        return static_cast<std::size_t>(std::lower_bound(ids_.begin(), ids_.end(), static_cast<TetId>(x)) - ids_.begin());
    }
    // The id of rank k if it is still free, or the greatest size_t if not.
    std::size_t select(std::size_t k) const {
        return k < ids_.size() && !is_taken(k) ? static_cast<std::size_t>(ids_[k]) : std::numeric_limits<std::size_t>::max();
    }
    void take(std::size_t /*x*/, std::size_t rank) {
        taken_[rank / 64] |= std::uint64_t{1} << (rank % 64);
        ++taken_count_;
    }
    void end_group() {
        if (static_cast<double>(taken_count_) <= (1 - kKept) * static_cast<double>(ids_.size())) return;
        std::size_t kept = 0;
        for (std::size_t i = 0; i < ids_.size(); ++i) {
            ids_[kept] = ids_[i];
            kept += !is_taken(i);
        }
        ids_.resize(kept);
        taken_.assign((kept + 63) / 64, 0);
        taken_count_ = 0;
    }

private:
    bool is_taken(std::size_t rank) const { return (taken_[rank / 64] >> (rank % 64)) & 1; }
    std::vector<TetId> ids_;
    std::vector<std::uint64_t> taken_;  // by rank
    std::size_t taken_count_ = 0;
};

// A gap's bit length (0 .. 32) through one of two static prefix codes (a group's first rank,
// the gaps after it), then the bits below its leading one, raw: a table look-up and a shift each.
constexpr std::size_t kLengthSymbols = 33;

int bit_length(std::uint64_t v) { return v == 0 ? 0 : 64 - __builtin_clzll(v); }

template <class IdSet>
std::vector<std::uint8_t> encode_input_order(const std::vector<TetId>& input_tet, const std::vector<TetId>& level_tets) {
    std::vector<std::uint64_t> values;  // per tet: its rank, or its gap after the one before in its group
    std::vector<char> first;
    values.reserve(input_tet.size());
    IdSet free(input_tet.size());
    std::vector<std::size_t> ranks;
    std::size_t begin = 0;
    for (TetId end_id : level_tets) {
        const auto end = static_cast<std::size_t>(end_id);
        ranks.clear();
        for (std::size_t t = begin; t < end; ++t) {
            const std::size_t r = free.rank(static_cast<std::size_t>(input_tet[t]));
            values.push_back(t == begin ? r : r - ranks.back() - 1);
            first.push_back(t == begin);
            ranks.push_back(r);
        }
        for (std::size_t t = begin; t < end; ++t) free.take(static_cast<std::size_t>(input_tet[t]), ranks[t - begin]);
        free.end_group();
        begin = end;
    }
    std::vector<std::uint64_t> counts[2] = {std::vector<std::uint64_t>(kLengthSymbols), std::vector<std::uint64_t>(kLengthSymbols)};
    for (std::size_t i = 0; i < values.size(); ++i) ++counts[first[i] ? 0 : 1][bit_length(values[i])];
    const codec::PrefixEncoder codes[2] = {codec::PrefixEncoder(codec::code_lengths(counts[0])),
                                           codec::PrefixEncoder(codec::code_lengths(counts[1]))};
    codec::BitWriter out;
    codes[0].write_lengths(out);
    codes[1].write_lengths(out);
    for (std::size_t i = 0; i < values.size(); ++i) {
        const int n = bit_length(values[i]);
        codes[first[i] ? 0 : 1].put(out, static_cast<std::uint32_t>(n));
        if (n > 1) out.put_long(values[i], n - 1);
    }
    return out.finish();
}

template <class IdSet>
std::vector<TetId> decode_input_order(const std::vector<std::uint8_t>& bytes, const std::vector<TetId>& level_tets) {
    codec::BitReader in(bytes.data(), bytes.size());
    codec::PrefixDecoder codes[2];
    if (!codes[0].read(in, kLengthSymbols) || !codes[1].read(in, kLengthSymbols)) throw std::runtime_error("input order: bad code tables");
    const auto count = static_cast<std::size_t>(level_tets.back());
    IdSet free(count);
    std::vector<TetId> input_tet(count);
    std::vector<std::size_t> ranks;
    std::size_t begin = 0;
    for (TetId end_id : level_tets) {
        const auto end = static_cast<std::size_t>(end_id);
        ranks.clear();
        std::uint64_t rank = 0;
        for (std::size_t t = begin; t < end; ++t) {
            const int n = codes[t == begin ? 0 : 1].get(in);
            if (n < 0) throw std::runtime_error("input order: bits that start no code");
            const std::uint64_t r = n <= 1 ? static_cast<std::uint64_t>(n) : (std::uint64_t{1} << (n - 1)) | in.bits_long(n - 1);
            rank = t == begin ? r : rank + 1 + r;
            const std::size_t id = free.select(static_cast<std::size_t>(rank));
            if (id >= count) throw std::runtime_error("input order: rank beyond the free ids");
            input_tet[t] = static_cast<TetId>(id);
            ranks.push_back(static_cast<std::size_t>(rank));
        }
        for (std::size_t t = begin; t < end; ++t) free.take(static_cast<std::size_t>(input_tet[t]), ranks[t - begin]);
        free.end_group();
        begin = end;
    }
    return input_tet;
}

template <class IdSet>
void probe_input_order(const Progressive& progressive, int repeat) {
    const auto& input_tet = progressive.input_tet;
    const auto& level_tets = progressive.level_tets;
    bool increasing = true;
    double floor_bits = std::lgamma(double(input_tet.size()) + 1);
    std::size_t begin = 0;
    for (TetId end : level_tets) {
        for (std::size_t t = begin + 1; t < static_cast<std::size_t>(end); ++t) increasing &= input_tet[t - 1] < input_tet[t];
        floor_bits -= std::lgamma(double(static_cast<std::size_t>(end) - begin) + 1);
        begin = static_cast<std::size_t>(end);
    }
    floor_bits /= std::log(2.0);
    const std::vector<std::uint8_t> bytes = encode_input_order<IdSet>(input_tet, level_tets);
    std::vector<double> times;
    std::vector<TetId> back;
    for (int r = 0; r < repeat; ++r) {
        const Stopwatch watch;
        back = decode_input_order<IdSet>(bytes, level_tets);
        times.push_back(watch.ms());
    }
    std::printf("input tet order as each level's set of ids, ranks among %s: %zu bytes (floor %.0f), decoded in %.1f ms (median of %d), %s%s\n",
                IdSet::kName, bytes.size(), floor_bits / 8, median(times), repeat, back == input_tet ? "the same order" : "A DIFFERENT ORDER",
                increasing ? "" : " (NOT increasing within each group: the code does not apply)");
}

// What a reader that never replays pays for the finest level in the input's order. The split
// that re-creates a tet follows from its corners, but which of a split's re-created tets is which
// (section 6's Lehmer digits, predicted from the star) does not: with the tets in an order of the
// code's own, the input ids are a permutation of no known structure, log2(T!) bits. Coded here as
// each tet's rank among the ids free at the epoch's start, in a truncated binary code of the
// epoch's size (an epoch per tet, compacted as EpochIds says), in the archive's tet order, which
// the input's order is as unrelated to as a traversal's.
std::vector<std::uint8_t> encode_permutation(const std::vector<TetId>& input_tet) {
    EpochIds free(input_tet.size());
    codec::BitWriter out;
    for (TetId id : input_tet) {
        const std::size_t size = free.size(), rank = free.rank(static_cast<std::size_t>(id));
        const int k = bit_length(size) - 1;  // size >= 1
        const std::uint64_t short_codes = (std::uint64_t{2} << k) - size;
        if (rank < short_codes) {
            out.put_long(rank, k);
        } else {
            const std::uint64_t y = rank + short_codes;
            out.put_long(y >> 1, k);
            out.put(y & 1, 1);
        }
        free.take(static_cast<std::size_t>(id), rank);
        free.end_group();
    }
    return out.finish();
}

std::vector<TetId> decode_permutation(const std::vector<std::uint8_t>& bytes, std::size_t count) {
    codec::BitReader in(bytes.data(), bytes.size());
    EpochIds free(count);
    std::vector<TetId> input_tet(count);
    for (std::size_t t = 0; t < count; ++t) {
        const std::size_t size = free.size();
        const int k = bit_length(size) - 1;
        const std::uint64_t short_codes = (std::uint64_t{2} << k) - size;
        std::uint64_t rank = in.bits_long(k);
        if (rank >= short_codes) rank = ((rank << 1) | in.bits(1)) - short_codes;
        const std::size_t id = free.select(static_cast<std::size_t>(rank));
        if (id >= count) throw std::runtime_error("input permutation: rank " + std::to_string(rank) + " is taken or beyond the ids");
        input_tet[t] = static_cast<TetId>(id);
        free.take(id, static_cast<std::size_t>(rank));
        free.end_group();
    }
    return input_tet;
}

// The input's corner order of each tet: which of the 24 permutations of its corners sorted by
// input vertex id (section 4.5's canonical corners) it is, given that sorted tet's orientation
// (section 6's context, -1, 0, +1; here in floating point). Coded in one static prefix code per
// orientation, in the order of the finest level's traversal; the decoder is given each tet's
// corners as the traversal gives them, sorts them by input id, takes the orientation and reads
// the symbol.
struct CornerContext {
    std::array<VertexId, 4> canonical;
    int orientation;  // 0, 1, 2: negative, flat, positive
};
// 0, 1, 2: the tet's corners, in their order, are negatively oriented, flat, positive.
int orientation_class(const TetMesh& mesh, const std::array<VertexId, 4>& t) {
    const double volume = signed_volume(mesh.points[t[0]], mesh.points[t[1]], mesh.points[t[2]], mesh.points[t[3]]);
    return volume < 0 ? 0 : volume == 0 ? 1 : 2;
}
CornerContext corner_context(std::array<VertexId, 4> corners, const std::vector<VertexId>& input_vertex, const TetMesh& mesh) {
    std::sort(corners.begin(), corners.end(), [&](VertexId a, VertexId b) { return input_vertex[a] < input_vertex[b]; });
    return {corners, orientation_class(mesh, corners)};
}

// P_0 .. P_23, the permutations of (0, 1, 2, 3) in lexicographic order.
std::array<std::array<int, 4>, 24> permutations() {
    std::array<std::array<int, 4>, 24> all{};
    std::array<int, 4> p = {0, 1, 2, 3};
    for (auto& out : all) {
        out = p;
        std::next_permutation(p.begin(), p.end());
    }
    return all;
}

double entropy_bits(const std::vector<std::uint64_t>& counts) {
    double total = 0, bits = 0;
    for (auto x : counts) total += double(x);
    for (auto x : counts)
        if (x > 0) bits -= double(x) * std::log2(double(x) / total);
    return bits;
}

// Symbols of 24 in one static prefix code per context (3 contexts): the code tables, then the
// symbols in order.
std::vector<std::uint8_t> code_by_context(const std::vector<std::uint64_t> (&counts)[3], const std::vector<std::uint8_t>& context,
                                          const std::vector<std::uint8_t>& symbol) {
    codec::BitWriter out;
    std::vector<codec::PrefixEncoder> codes;
    for (const auto& c : counts) {
        codes.push_back(prefix_code(c));
        codes.back().write_lengths(out);
    }
    for (std::size_t t = 0; t < symbol.size(); ++t) codes[context[t]].put(out, symbol[t]);
    return out.finish();
}

// The input's corner order of the traversed tets, coded two ways. (1) Against the canonical
// corners (above), given their orientation: the decoder sorts and takes a determinant per tet.
// (2) Against the corners as the traversal gives them, given the traversal tet's orientation:
// the border keeps one orientation per component (TwinBorder::attach), so the decoder knows it
// from the component's first tet; the probe counts the changes along the traversal to show it,
// and the decoder is handed the orientations.
void probe_corner_order(const Progressive& progressive, const std::vector<Tet>& traversed, int repeat) {
    const TetMesh& mesh = progressive.mesh;
    const auto perms = permutations();
    auto sorted = [](Tet t) {
        std::sort(t.begin(), t.end());
        return t;
    };
    auto symbol_of = [&](const Tet& tet, const std::array<VertexId, 4>& from) {  // tet = from[P_s]
        int s = 0;
        while (!std::equal(tet.begin(), tet.end(), perms[s].begin(), [&](VertexId x, int i) { return x == from[i]; })) ++s;
        return static_cast<std::uint8_t>(s);
    };
    std::vector<std::pair<Tet, TetId>> by_corners(mesh.tet_count());  // the mesh's tets by their sorted corners
    for (std::size_t t = 0; t < mesh.tet_count(); ++t) by_corners[t] = {sorted(mesh.tets[t]), static_cast<TetId>(t)};
    std::sort(by_corners.begin(), by_corners.end());
    const std::size_t n = traversed.size();
    std::vector<std::uint64_t> counts[3] = {std::vector<std::uint64_t>(24), std::vector<std::uint64_t>(24), std::vector<std::uint64_t>(24)};
    std::vector<std::uint64_t> counts_traversal[3] = {std::vector<std::uint64_t>(24), std::vector<std::uint64_t>(24), std::vector<std::uint64_t>(24)};
    std::vector<std::uint8_t> symbol(n), context(n), symbol_traversal(n), context_traversal(n);
    std::vector<Tet> wanted(n);
    std::size_t changes = 0;  // of the traversal tet's orientation, from one traversed tet to the next
    for (std::size_t t = 0; t < n; ++t) {
        const auto at = std::lower_bound(by_corners.begin(), by_corners.end(), std::make_pair(sorted(traversed[t]), TetId{-1}));
        if (at == by_corners.end() || at->first != sorted(traversed[t])) throw std::runtime_error("corner order: a traversed tet is not the mesh's");
        const Tet& tet = mesh.tets[at->second];
        wanted[t] = tet;
        const CornerContext c = corner_context(tet, progressive.input_vertex, mesh);
        symbol[t] = symbol_of(tet, c.canonical);
        context[t] = static_cast<std::uint8_t>(c.orientation);
        ++counts[context[t]][symbol[t]];
        symbol_traversal[t] = symbol_of(tet, traversed[t]);
        context_traversal[t] = static_cast<std::uint8_t>(orientation_class(mesh, traversed[t]));
        ++counts_traversal[context_traversal[t]][symbol_traversal[t]];
        changes += t > 0 && context_traversal[t] != context_traversal[t - 1];
    }
    std::size_t tally[3] = {0, 0, 0};
    std::vector<std::uint64_t> all(24);
    for (int o = 0; o < 3; ++o)
        for (int s = 0; s < 24; ++s) all[s] += counts[o][s], tally[o] += counts[o][s];
    const double given_orientation = entropy_bits(counts[0]) + entropy_bits(counts[1]) + entropy_bits(counts[2]);
    const double given_traversal =
        entropy_bits(counts_traversal[0]) + entropy_bits(counts_traversal[1]) + entropy_bits(counts_traversal[2]);
    const std::vector<std::uint8_t> bytes = code_by_context(counts, context, symbol);
    const std::vector<std::uint8_t> bytes_traversal = code_by_context(counts_traversal, context_traversal, symbol_traversal);

    // Decodes `coded`: each tet's symbol through the code of its context, applied to its corners
    // as `start` gives them.
    auto timed_decode = [&](const std::vector<std::uint8_t>& coded, auto start) {
        std::vector<double> times;
        std::vector<Tet> back;
        for (int r = 0; r < repeat; ++r) {
            const Stopwatch watch;
            codec::BitReader in(coded.data(), coded.size());
            codec::PrefixDecoder decoders[3];
            for (auto& d : decoders)
                if (!d.read(in, 24)) throw std::runtime_error("corner order: bad code table");
            back.assign(n, Tet{});
            for (std::size_t t = 0; t < n; ++t) {
                const auto [corners, o] = start(t);
                const int s = decoders[o].get(in);
                if (s < 0) throw std::runtime_error("corner order: bits that start no code");
                for (int i = 0; i < 4; ++i) back[t][i] = corners[perms[s][i]];
            }
            times.push_back(watch.ms());
        }
        return std::make_pair(median(times), back == wanted);
    };
    const auto [canonical_ms, canonical_same] = timed_decode(bytes, [&](std::size_t t) {
        const CornerContext c = corner_context(traversed[t], progressive.input_vertex, mesh);
        return std::make_pair(c.canonical, c.orientation);
    });
    const auto [traversal_ms, traversal_same] =
        timed_decode(bytes_traversal, [&](std::size_t t) { return std::make_pair(traversed[t], int(context_traversal[t])); });
    std::printf("corner order against the canonical corners: entropy %.0f bytes alone, %.0f given the orientation (%.2f bits a tet; %zu, %zu, %zu tets negative, flat, positive); "
                "in prefix codes %zu bytes, decoded with the orientations in %.1f ms (median of %d), %s\n",
                entropy_bits(all) / 8, given_orientation / 8, given_orientation / double(n), tally[0], tally[1], tally[2], bytes.size(), canonical_ms,
                repeat, canonical_same ? "the same corners" : "DIFFERENT CORNERS");
    std::printf("corner order against the traversal's corners: entropy %.0f bytes given the traversal tet's orientation (%.2f bits a tet; "
                "%zu changes of orientation along the traversal); in prefix codes %zu bytes, decoded in %.1f ms (median of %d), %s\n",
                given_traversal / 8, given_traversal / double(n), changes, bytes_traversal.size(), traversal_ms, repeat,
                traversal_same ? "the same corners" : "DIFFERENT CORNERS");
}

void probe_permutation(const Progressive& progressive, int repeat) {
    const auto& input_tet = progressive.input_tet;
    double within_groups = 0;  // log2 of the product of the groups' m! (the order within each split's tets)
    std::size_t begin = 0;
    for (TetId end : progressive.level_tets) {
        within_groups += std::lgamma(double(static_cast<std::size_t>(end) - begin) + 1);
        begin = static_cast<std::size_t>(end);
    }
    const double floor_bits = std::lgamma(double(input_tet.size()) + 1) / std::log(2.0);
    const std::vector<std::uint8_t> bytes = encode_permutation(input_tet);
    std::vector<double> times;
    std::vector<TetId> back;
    for (int r = 0; r < repeat; ++r) {
        const Stopwatch watch;
        back = decode_permutation(bytes, input_tet.size());
        times.push_back(watch.ms());
    }
    std::printf("input tet order as a permutation of no structure: %zu bytes (floor log2(T!) %.0f, of which the order within each split's tets %.0f), decoded in %.1f ms (median of %d), %s\n",
                bytes.size(), floor_bits / 8, within_groups / std::log(2.0) / 8, median(times), repeat,
                back == input_tet ? "the same order" : "A DIFFERENT ORDER");
}

// The split at which two of tet t's corners first share an ancestor (-1: a base tet): coarsen
// the newest corner until it meets another.
std::int32_t creation_split(Tet x, VertexId base_vertices, const std::vector<VertexId>& parent) {
    for (;;) {
        int m = 0;
        for (int i = 1; i < 4; ++i)
            if (x[i] > x[m]) m = i;
        if (x[m] < base_vertices) return -1;
        const VertexId up = parent[x[m] - base_vertices];
        if (up == x[(m + 1) & 3] || up == x[(m + 2) & 3] || up == x[(m + 3) & 3]) return x[m] - base_vertices;
        x[m] = up;
    }
}

bool same_tets(std::vector<Tet> a, std::vector<Tet> b) {
    auto canonical = [](std::vector<Tet>& tets) {
        for (Tet& t : tets) std::sort(t.begin(), t.end());
        std::sort(tets.begin(), tets.end());
    };
    canonical(a);
    canonical(b);
    return a == b;
}


// Which of `parts` slabs along the bounding box's longest side each tet's first corner falls in,
// with as many tets in each.
std::vector<int> slabs(const TetMesh& mesh, int parts) {
    std::vector<int> part_of(mesh.tet_count(), 0);
    if (parts <= 1 || mesh.tets.empty()) return part_of;
    const int axis = bounding_box(mesh.points).longest_axis();
    std::vector<std::int32_t> by_position(mesh.tet_count());
    for (std::size_t t = 0; t < by_position.size(); ++t) by_position[t] = static_cast<std::int32_t>(t);
    auto position = [&](std::int32_t t) { return std::make_pair(mesh.points[mesh.tets[t][0]][axis], t); };
    std::sort(by_position.begin(), by_position.end(), [&](std::int32_t a, std::int32_t b) { return position(a) < position(b); });
    for (std::size_t i = 0; i < by_position.size(); ++i) part_of[by_position[i]] = static_cast<int>(i * parts / by_position.size());
    return part_of;
}

// Returns the decoded tets, part after part, each in its traversal's order.
std::vector<Tet> probe_level(const TetMesh& mesh, const char* label, int repeat, const Options& options) {
    const std::vector<int> part_of = slabs(mesh, options.parts);
    std::vector<std::vector<std::uint8_t>> bytes(options.parts);
    std::vector<std::size_t> counts(options.parts, 0);
    for (int part : part_of) ++counts[part];
    std::size_t total_bytes = 0;
    for (int p = 0; p < options.parts; ++p) {
        if (options.prefix)
            bytes[p] = options.lists ? encode<ListBorder, PrefixSink>(mesh, options, part_of, p) : encode<TwinBorder, PrefixSink>(mesh, options, part_of, p);
        else
            bytes[p] = options.lists ? encode<ListBorder, RangeSink>(mesh, options, part_of, p) : encode<TwinBorder, RangeSink>(mesh, options, part_of, p);
        total_bytes += bytes[p].size();
    }
    const bool lifo = options.lifo;
    std::vector<double> times;
    std::vector<std::vector<Tet>> back(options.parts);
    std::vector<std::size_t> peak(options.parts, 0);
    auto decode_part = [&](int p) {
        const std::size_t n = mesh.vertex_count();
        if (options.prefix)
            back[p] = options.lists ? decode<ListBorder, PrefixSource>(bytes[p], counts[p], n, lifo, peak[p])
                                    : decode<TwinBorder, PrefixSource>(bytes[p], counts[p], n, lifo, peak[p]);
        else
            back[p] = options.lists ? decode<ListBorder, RangeSource>(bytes[p], counts[p], n, lifo, peak[p])
                                    : decode<TwinBorder, RangeSource>(bytes[p], counts[p], n, lifo, peak[p]);
    };
    for (int r = 0; r < repeat; ++r) {
        const Stopwatch watch;
        std::vector<std::thread> threads;
        for (int p = 1; p < options.parts; ++p) threads.emplace_back(decode_part, p);
        decode_part(0);
        for (auto& thread : threads) thread.join();
        times.push_back(watch.ms());
    }
    std::vector<Tet> all;
    for (const auto& part : back) all.insert(all.end(), part.begin(), part.end());
    std::printf("%s: %zu vertices, %zu tets: %zu bytes, %.2f bits a tet; decoded in %.1f ms (median of %d, %d part%s), at most %zu open faces, %s\n",
                label, mesh.vertex_count(), mesh.tet_count(), total_bytes, 8.0 * double(total_bytes) / double(mesh.tet_count()),
                median(times), repeat, options.parts, options.parts == 1 ? "" : "s on as many threads",
                *std::max_element(peak.begin(), peak.end()), same_tets(mesh.tets, all) ? "the same tets" : "DIFFERENT TETS");
    return all;
}

}  // namespace

// What today's reader spends on a whole finest level, for the share of it a traversal code would
// leave alone: the wall time and the CPU time (both threads) of open_archive + extract.
void time_whole_extraction(const std::string& path, int repeat) {
    auto cpu_seconds = [] {
        rusage usage{};
        getrusage(RUSAGE_SELF, &usage);
        return double(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) + 1e-6 * double(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    };
    std::vector<double> wall, cpu;
    for (int r = 0; r < repeat; ++r) {
        const double cpu0 = cpu_seconds();
        const Stopwatch watch;
        const Archive archive = open_archive(path);
        const TetMesh mesh = archive.extract(archive.finest_level());
        wall.push_back(watch.ms());
        cpu.push_back(1e3 * (cpu_seconds() - cpu0));
    }
    std::printf("%s: the finest level by open_archive + extract in %.1f ms, %.1f ms of CPU (medians of %d)\n", path.c_str(), median(wall),
                median(cpu), repeat);
}

int main(int argc, char** argv) {
    std::vector<long> levels;
    std::string path, whole;
    int repeat = 7;
    Options options;
    for (int i = 1; i < argc; ++i) {
        if (!std::strcmp(argv[i], "--lifo"))
            options.lifo = true;
        else if (!std::strcmp(argv[i], "--lists"))
            options.lists = true;
        else if (!std::strcmp(argv[i], "--prefix"))
            options.prefix = true;
        else if (!std::strcmp(argv[i], "--parts") && i + 1 < argc)
            options.parts = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--repeat") && i + 1 < argc)
            repeat = std::max(1, std::atoi(argv[++i]));
        else if (!std::strcmp(argv[i], "--whole") && i + 1 < argc)
            whole = argv[++i];
        else if (path.empty())
            path = argv[i];
        else
            levels.push_back(std::atol(argv[i]));
    }
    if (path.empty()) {
        std::fprintf(stderr, "usage: ptet_traversal_probe ARCHIVE [TETS ...] [--repeat R] [--parts P] [--lifo] [--lists] [--prefix] [--whole ARCHIVE]\n");
        return 2;
    }
    try {
        const Archive archive = open_archive(path);
        const Progressive progressive = archive.read_progressive();
        const auto& tets = progressive.mesh.tets;

        std::vector<double> times;
        std::size_t wrong = 0;
        for (int r = 0; r < repeat; ++r) {
            wrong = 0;
            const Stopwatch watch;
            std::vector<std::int32_t> split(tets.size());
            for (std::size_t t = 0; t < tets.size(); ++t) split[t] = creation_split(tets[t], progressive.base_vertices, progressive.split_parent);
            times.push_back(watch.ms());
            for (std::size_t t = 0; t < tets.size(); ++t) {
                const std::int32_t s = split[t];
                const auto first = static_cast<std::size_t>(s < 0 ? 0 : progressive.level_tets[s]);
                const auto end = static_cast<std::size_t>(progressive.level_tets[s + 1]);
                wrong += !(first <= t && t < end);
            }
        }
        std::printf("creation split from the finest corners and the forest: %zu of %zu tets off their level, %.1f ms (median of %d)\n",
                    wrong, tets.size(), median(times), repeat);

        probe_input_order<FreeIdSet>(progressive, repeat);
        probe_input_order<EpochIds>(progressive, repeat);
        probe_permutation(progressive, repeat);
        const std::vector<Tet> traversed = probe_level(progressive.mesh, "finest", repeat, options);
        probe_corner_order(progressive, traversed, repeat);
        for (long n : levels) {
            const std::size_t level = archive.level_with_tets(n);
            const std::string label = "level " + std::to_string(level);
            probe_level(archive.extract_renumbered(level), label.c_str(), repeat, options);
        }
        if (!whole.empty()) time_whole_extraction(whole, repeat);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "ptet_traversal_probe: %s\n", e.what());
        return 1;
    }
}
