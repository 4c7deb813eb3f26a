#include "codec/decoder.h"

#include "codec/bytes.h"
#include "codec/models.h"
#include "codec/prefix_code.h"
#include "common/error.h"

#include <algorithm>
#include <limits>
#include <optional>
#include <string>

namespace ptet::codec {

namespace {

std::int64_t add_residual(std::int64_t predicted, std::uint64_t residual) {
    return static_cast<std::int64_t>(static_cast<std::uint64_t>(predicted) + static_cast<std::uint64_t>(unzigzag(residual)));
}

// base + unzigzag(z) if that is in [0, count), else -1: a damaged symbol may be any 64-bit
// value, and the sum must not overflow. Precondition: 0 <= base <= count <= 2^62.
std::int64_t offset_within(std::int64_t base, std::uint64_t z, std::uint64_t count) {
    const std::int64_t d = unzigzag(z);
    if (d < -base || d >= static_cast<std::int64_t>(count) - base) return -1;
    return base + d;
}

// A range-coded section and, in stream 5 (sections 1, 3, 4 and 5), the raw bits after it: a
// varint length, that many range-coded bytes, then the raw bits to the section's end.
class TwoPartSection {
public:
    TwoPartSection(const std::uint8_t* data, std::size_t size, bool two_part, const std::string& what)
        : two_part_(two_part), rc_(data, size), raw_(nullptr, 0) {
        if (!two_part) return;
        ByteReader in(data, size, what);
        const std::uint64_t coded = in.varint();
        const std::uint8_t* at = in.take(coded);
        rc_ = RangeDecoder(at, static_cast<std::size_t>(coded));
        raw_ = BitReader(at + coded, in.remaining());
    }
    RangeDecoder& rc() { return rc_; }
    BitReader* raw() { return two_part_ ? &raw_ : nullptr; }
    bool overran() const { return rc_.overran() || (two_part_ && raw_.overran()); }
    // Both parts hold what was decoded, exactly if the whole section was.
    bool consistent(bool whole) const {
        if (!rc_.consistent(whole)) return false;
        return !two_part_ || (!raw_.overran() && (!whole || raw_.consumed_exactly()));
    }

private:
    bool two_part_;
    RangeDecoder rc_;
    BitReader raw_;
};

// The value residuals of one section in coding order: stream 1 inflates its byte planes at
// once, streams 2 to 5 decode each residual when it is asked for, through the model of its
// column (streams 3 to 5 after the shift of each model; stream 5 with its low bits raw).
class Residuals {
public:
    Residuals(int major, const std::uint8_t* data, std::size_t size, std::size_t rows, std::size_t width,
              std::size_t models, const std::string& what)
        : v2_(major >= 2), empty_(rows * width == 0),
          section_(data, v2_ && !empty_ ? size : 0, major >= kTwoPartStreamMajor && v2_ && !empty_, what),
          models_(v2_ ? models : 0), what_(what) {
        const bool shifted = major >= 3;
        if (!v2_) {
            planes_ = unpack_planes(data, size, rows, width, what);
        } else if (empty_ && size != 0) {
            throw Error(what + ": expected an empty section, found " + std::to_string(size) + " bytes");
        } else if (!empty_) {
            for (std::size_t m = 0; m < models; ++m) shift_.push_back(shifted ? static_cast<int>(section_.rc().direct(kValueShiftBits)) : 0);
        }
    }
    // The zigzagged difference of the next key from its prediction.
    std::uint64_t next(std::size_t model) {
        if (!v2_) return planes_[at_++];
        std::uint64_t z = 0;
        if (!models_.column[model].decode(section_.rc(), z, section_.raw())) throw Error(what_ + ": residual longer than 64 bits");
        return zigzag(static_cast<std::int64_t>(static_cast<std::uint64_t>(unzigzag(z)) << shift_[model]));
    }
    // Read past the end of its bytes: what follows is no residual (streams 2 to 5).
    bool overran() const { return v2_ && !empty_ && section_.overran(); }
    // Streams 2 to 5: the section holds exactly what was decoded (stream 1 is checked on inflating).
    bool consistent(bool whole) const {
        if (!v2_ || empty_) return true;
        return section_.consistent(whole);
    }

private:
    bool v2_;
    bool empty_;
    TwoPartSection section_;
    ValueModels models_;
    std::vector<int> shift_;  // per model (0 in stream 2)
    std::vector<std::uint64_t> planes_;
    std::size_t at_ = 0;
    std::string what_;
};

// Section 4 for one split: the input ids of its m re-created tets, the first predicted from the
// input id of tet `reference` (-1: predicted 0), each later one from the one before (streams 2
// to 4: as ranks among the free ids). `bad` throws, naming the split.
template <class Bad>
void decode_split_order(RangeDecoder& rc, BitReader* raw, OrderModels& models, bool ranks, std::int64_t reference, std::uint32_t m,
                        std::uint64_t input_tets, std::vector<TetId>& input_tet, FreeIds& free, const Bad& bad) {
    for (std::uint32_t i = 0; i < m; ++i) {
        std::uint64_t z;
        std::int64_t predicted;
        if (i == 0) {
            predicted = reference >= 0 ? input_tet[static_cast<std::size_t>(reference)] : 0;
            if (!models.first_tet.decode(rc, z, raw)) bad("bad input tet id");
        } else {
            predicted = input_tet.back();
            if (!models.next_tet.decode(rc, z, raw)) bad("bad input tet id");
        }
        std::int64_t it;
        if (ranks) {
            const std::int64_t rank = offset_within(static_cast<std::int64_t>(free.rank(static_cast<std::size_t>(predicted))), z, free.free_count());
            if (rank < 0) bad("input tet rank out of range");
            it = static_cast<std::int64_t>(free.select(static_cast<std::size_t>(rank)));
            free.take(static_cast<std::size_t>(it));
        } else {
            it = offset_within(predicted, z, input_tets);
            if (it < 0) bad("input tet id out of range");
        }
        input_tet.push_back(static_cast<TetId>(it));
    }
}

// A chunk's header and sections (spec/FORMAT.md, "Vsplit chunk"), checked against the chunk table
// and against where the replay stands: `level` splits, `tets_before` tets, `vertices_before` vertices.
struct ChunkView {
    std::uint8_t major = 0, minor = 0;
    std::uint64_t first_split = 0, splits = 0, first_tet = 0, tets = 0;
    const std::uint8_t* section[kSectionCount] = {};
    std::size_t section_size[kSectionCount] = {};
};

ChunkView parse_chunk(const std::uint8_t* data, std::size_t size, const ChunkExpect& expect, std::uint64_t level,
                      std::uint64_t tets_before, std::uint64_t vertices_before, const std::string& what) {
    const auto bad = [&](const std::string& message) -> void { throw Error(what + ": " + message); };
    ChunkView c;
    ByteReader in(data, size, what);
    for (std::uint8_t m : kChunkMagic) {
        if (in.byte() != m) bad("expected a vsplit chunk (magic PTVS), found other bytes");
    }
    const std::uint8_t major = in.byte(), minor = in.byte();
    c.major = major;
    c.minor = minor;
    if (major < kFirstStreamMajor || major > kStreamMajor) {
        bad("vsplit stream version " + std::to_string(major) + "." + std::to_string(minor) + ", this reader knows " +
            std::to_string(kFirstStreamMajor) + ".x to " + std::to_string(kStreamMajor) + ".x only");
    }
    if (expect.stream_major != 0 && major != expect.stream_major) {
        bad("vsplit stream version " + std::to_string(major) + "." + std::to_string(minor) + " in an archive of stream " +
            std::to_string(expect.stream_major) + ".x chunks");
    }
    const std::uint64_t first_split = in.varint(), splits = in.varint(), first_tet = in.varint(), tets = in.varint();
    if (first_split != expect.first_split || splits != expect.splits || first_tet != expect.first_tet ||
        tets != expect.tets) {
        bad("chunk header (splits " + std::to_string(first_split) + " + " + std::to_string(splits) + ", tets " +
            std::to_string(first_tet) + " + " + std::to_string(tets) + ") disagrees with the chunk table (splits " +
            std::to_string(expect.first_split) + " + " + std::to_string(expect.splits) + ", tets " +
            std::to_string(expect.first_tet) + " + " + std::to_string(expect.tets) + ")");
    }
    if (first_split != level || first_tet != tets_before) {
        bad("chunk starts at split " + std::to_string(first_split) + ", tet " + std::to_string(first_tet) +
            "; expected split " + std::to_string(level) + ", tet " + std::to_string(tets_before));
    }
    if (splits > static_cast<std::uint64_t>(kMaxElements) || tets > static_cast<std::uint64_t>(kMaxElements) ||
        vertices_before + splits > static_cast<std::uint64_t>(kMaxElements) ||
        first_tet + tets > static_cast<std::uint64_t>(kMaxElements)) {
        bad("chunk counts exceed the 2e9 element limit");
    }
    c.first_split = first_split;
    c.splits = splits;
    c.first_tet = first_tet;
    c.tets = tets;
    for (int s = 0; s < section_count(major); ++s) {
        const std::uint64_t n = in.varint();
        c.section[s] = in.take(n);
        c.section_size[s] = static_cast<std::size_t>(n);
    }
    if (expect.order_in_tables) {
        for (const Section s : {Section::input_order, Section::vertex_order}) {
            const std::size_t n = c.section_size[static_cast<int>(s)];
            if (n != 0) {
                bad("section " + std::to_string(static_cast<int>(s)) + " holds " + std::to_string(n) +
                    " bytes in an archive that keeps the input order in its tables");
            }
        }
    }
    // Every split's head takes a dozen adaptive bits at least, each at least 1/45 bit (the
    // probabilities stop at 31/2048): more splits than 64 per byte of heads are a lie, refused
    // before anything is sized for them.
    if (splits > 64 * (static_cast<std::uint64_t>(c.section_size[0]) + 16)) {
        bad("chunk claims " + std::to_string(splits) + " splits, more than its " + std::to_string(c.section_size[0]) +
            " bytes of heads can hold");
    }
    if (minor <= kStreamMinor) {
        if (in.remaining() != 0) bad(std::to_string(in.remaining()) + " trailing bytes after the last section");
    } else {
        // A newer minor version may append sections; they must still be well formed.
        while (in.remaining() != 0) in.take(in.varint());
    }
    return c;
}

// Section 0 of a chunk, for its first `count` splits: each split's parent u and the tets it
// re-creates, into parent[j] and created[j]. after_head(j, at) runs after each split's head:
// streams 1 to 3 code v's input id next, in the same section. Decoded whole (count = the
// chunk's splits), the section must add up and be consumed exactly.
template <class AfterHead>
void decode_head_section(RangeDecoder& rc, HeadModels& models, const ChunkView& chunk, std::uint64_t vertices_before,
                         std::uint64_t count, VertexId* parent, std::uint32_t* created, const std::string& what,
                         const AfterHead& after_head) {
    const auto bad = [&](const std::string& message) -> void { throw Error(what + ": " + message); };
    const bool batched = chunk.major >= kBatchedStreamMajor;
    const std::uint64_t splits = chunk.splits;
    std::uint64_t total = 0;
    std::uint64_t batch_left = 0, batch_vertices = 0;  // stream 4: splits still to come in the batch, vertices at its start
    std::int64_t previous_u = -1;
    for (std::uint64_t j = 0; j < count; ++j) {
        const std::uint64_t nv = vertices_before + j;
        const auto at = [&] { return "split " + std::to_string(chunk.first_split + j); };  // for messages only
        std::uint64_t m = 0;
        if (batched) {
            if (batch_left == 0) {
                std::uint64_t more = 0;
                if (!models.batch.decode(rc, more) || more >= splits - j) bad("heads: " + at() + ": batch longer than the chunk");
                batch_left = more + 1;
                batch_vertices = nv;
                previous_u = -1;
            }
            std::uint64_t gap = 0;
            if (!models.gap.decode(rc, gap) || gap >= batch_vertices ||
                static_cast<std::uint64_t>(previous_u + 1) + gap >= batch_vertices) {
                bad("heads: " + at() + ": split vertex outside the mesh at the batch's start");
            }
            previous_u += static_cast<std::int64_t>(gap) + 1;
            parent[j] = static_cast<VertexId>(previous_u);
            --batch_left;
        } else {
            std::uint64_t back = 0;
            if (!models.parent.decode(rc, back) || back >= nv) bad("heads: " + at() + ": parent outside the mesh");
            parent[j] = static_cast<VertexId>(nv - 1 - back);
        }
        if (!models.created.decode(rc, m) || m > kMaxTetsPerSplit || total + m > chunk.tets) {
            bad("heads: " + at() + ": impossible count of re-created tets");
        }
        created[j] = static_cast<std::uint32_t>(m);
        total += m;
        after_head(j, at);
    }
    if (count < splits) {
        if (rc.overran()) bad("heads: section ends early");
        return;
    }
    if (total != chunk.tets) bad("heads: the splits re-create " + std::to_string(total) + " tets, the header says " + std::to_string(chunk.tets));
    if (!rc.consumed_exactly()) bad("heads: section length does not match its content");
}

// v's input id from its symbol z (sections 0 and 5): streams 2 to 5 a rank among the free ids
// relative to the rank of u's id, taken from `free`; stream 1 a difference from u's id.
template <class Bad>
VertexId input_vertex_from(std::uint64_t z, VertexId u_id, bool ranks, FreeIds& free, std::uint64_t input_vertices,
                           const Bad& bad) {
    if (ranks) {
        const std::int64_t rank = offset_within(static_cast<std::int64_t>(free.rank(static_cast<std::size_t>(u_id))), z, free.free_count());
        if (rank < 0) bad("input vertex rank out of range");
        const std::size_t id = free.select(static_cast<std::size_t>(rank));
        free.take(id);
        return static_cast<VertexId>(id);
    }
    const std::int64_t id = offset_within(u_id, z, input_vertices);
    if (id < 0) bad("input vertex id out of range");
    return static_cast<VertexId>(id);
}

}  // namespace

void decode_heads(const std::uint8_t* data, std::size_t size, const ChunkExpect& expect, std::vector<VertexId>& parent,
                  std::vector<std::uint32_t>& created, std::uint64_t tets_before, VertexId base_vertices, const std::string& what) {
    const std::uint64_t level = parent.size();
    const ChunkView chunk = parse_chunk(data, size, expect, level, tets_before, static_cast<std::uint64_t>(base_vertices) + level, what);
    parent.resize(static_cast<std::size_t>(level + chunk.splits));
    created.resize(parent.size());
    RangeDecoder rc(chunk.section[0], chunk.section_size[0]);
    HeadModels models;
    const bool ids_here = chunk.major < kBatchedStreamMajor;
    decode_head_section(rc, models, chunk, static_cast<std::uint64_t>(base_vertices) + level, chunk.splits, parent.data() + level,
                        created.data() + level, what, [&](std::uint64_t, const auto& at) {
                            // Streams 1 to 3: v's input id comes next; decoded to stay in step, not kept.
                            std::uint64_t z = 0;
                            if (ids_here && !models.input_vertex.decode(rc, z)) throw Error(what + ": heads: " + at() + ": bad input vertex id");
                        });
}

void decode_vertex_order(const std::uint8_t* data, std::size_t size, const ChunkExpect& expect, const VertexId* parent,
                         std::vector<VertexId>& input_vertex, FreeIds& free, VertexId base_vertices, const std::string& what) {
    const auto bad = [&](const std::string& message) -> void { throw Error(what + ": vertex order: " + message); };
    const std::uint64_t vertices_before = static_cast<std::uint64_t>(base_vertices) + expect.first_split;
    const ChunkView chunk = parse_chunk(data, size, expect, expect.first_split, expect.first_tet, vertices_before, what);
    if (chunk.major < kBatchedStreamMajor || expect.order_in_tables) bad("section 5 holds no input vertex ids in this stream");
    if (input_vertex.size() != vertices_before) bad("the input vertex ids before the chunk are not all known");
    if (!prepare_free_ids(free, static_cast<std::size_t>(expect.input_vertices), input_vertex)) {
        bad("the input vertex ids before the chunk are no part of a permutation");
    }
    TwoPartSection section(chunk.section[5], chunk.section_size[5], chunk.major >= kTwoPartStreamMajor, what + ": vertex order");
    HeadModels models;
    for (std::uint64_t j = 0; j < chunk.splits; ++j) {
        const auto bad_id = [&](const std::string& m) { bad("split " + std::to_string(chunk.first_split + j) + ": " + m); };
        std::uint64_t z = 0;
        if (!models.input_vertex.decode(section.rc(), z, section.raw())) bad_id("bad input vertex id");
        const auto u = static_cast<std::size_t>(parent[j]);
        if (u >= input_vertex.size()) bad_id("parent outside the mesh");
        input_vertex.push_back(input_vertex_from(z, input_vertex[u], true, free, expect.input_vertices, bad_id));
    }
    if (!section.consistent(true)) bad("section length does not match its content");
}

std::vector<std::uint64_t> decode_vertex_residuals(const std::uint8_t* data, std::size_t size, const StreamLayout& layout,
                                                   const ChunkExpect& expect, std::size_t stop_split, const std::string& what) {
    const ChunkView chunk = parse_chunk(data, size, expect, expect.first_split, expect.first_tet,
                                        static_cast<std::uint64_t>(layout.base_vertices) + expect.first_split, what);
    const std::size_t W = layout.vertex_columns.size();
    const std::size_t rows_per_split = kept_vertex_changes(layout.placement) ? 2 : 1;
    const std::uint64_t stop = std::min<std::uint64_t>(stop_split, chunk.first_split + chunk.splits);
    const std::size_t used = stop > chunk.first_split ? static_cast<std::size_t>(stop - chunk.first_split) : 0;
    Residuals res(chunk.major, chunk.section[1], chunk.section_size[1], chunk.splits * rows_per_split, W, W * rows_per_split,
                  what + ": vertex values");
    // Row r of a split (v's, then midpoint u's) takes models r W .. r W + W - 1. The count is
    // what the header claims: room grows with the residuals read, and reading stops where the
    // bytes end.
    std::vector<std::uint64_t> out;
    out.reserve(std::min<std::size_t>(used, std::size_t(1) << 16) * rows_per_split * W);
    for (std::size_t j = 0; j < used; ++j) {
        for (std::size_t m = 0; m < rows_per_split * W; ++m) out.push_back(res.next(m));
        if (j % 4096 == 4095 && res.overran()) throw Error(what + ": vertex values: section ends early");
    }
    if (!res.consistent(used == chunk.splits)) throw Error(what + ": vertex values: section length does not match its content");
    return out;
}

void decode_chunk(const std::uint8_t* data, std::size_t size, const StreamLayout& layout, const ChunkExpect& expect,
                  ReplayState& state, std::size_t stop_split, const std::string& what, ChunkValues* record,
                  const ChunkValues* given, ChunkOrder* defer_order, const DecodedSections* decoded) {
    const auto bad = [&](const std::string& message) -> void { throw Error(what + ": " + message); };
    const ChunkView chunk = parse_chunk(data, size, expect, state.level, static_cast<std::uint64_t>(state.tet_count()),
                                        static_cast<std::uint64_t>(state.vertex_count()), what);
    const std::uint8_t major = chunk.major;
    const bool v2 = major >= 2;  // ranks and range-coded values (stream 3 too)
    const std::uint64_t first_split = chunk.first_split, splits = chunk.splits, tets = chunk.tets;
    const bool batched = major >= kBatchedStreamMajor;
    const auto& section = chunk.section;
    const auto& section_size = chunk.section_size;

    const std::size_t W = state.vertex_width, Wc = state.cell_width;
    if (W != layout.vertex_columns.size() || Wc != layout.cell_columns.size() || W < 3) {
        bad("state and layout disagree on the value columns");
    }
    const bool midpoint = kept_vertex_changes(layout.placement);
    const std::size_t stop = std::min<std::uint64_t>(stop_split, first_split + splits);
    const bool whole = stop == first_split + splits;
    const std::size_t used = stop > first_split ? stop - static_cast<std::size_t>(first_split) : 0;  // splits to apply

    const auto room = [](auto& v, std::size_t extra) {
        if (v.capacity() < v.size() + extra) v.reserve(std::max(v.size() + extra, 2 * v.capacity()));
    };
    // Heads: parents, re-created tet counts and input vertex ids of the splits up to the stop
    // (the ids appended to the state at once).
    const std::size_t rows_per_split = midpoint ? 2 : 1;
    if (given && (given->parent.size() != used || given->created.size() != used || given->input_vertex.size() != used ||
                  given->vertex_rows.size() < used * rows_per_split * W)) {
        bad("the values decoded ahead do not fit the chunk");
    }
    const bool ids = state.vertex_ids;
    // Format 6: the ids from the archive's vertex table, section 5 being empty.
    const std::vector<std::int32_t>* id_table = ids ? expect.input_vertex_table : nullptr;
    if (ids && expect.order_in_tables && !id_table) bad("the input vertex ids are in a table the replay was not given");
    const std::vector<std::uint64_t>* vertex_residuals = decoded ? decoded->vertex_residuals : nullptr;
    const bool heads_ahead = !given && decoded && (decoded->parent || decoded->created);
    if (heads_ahead && (decoded->heads < used || !decoded->parent || !decoded->created || (ids && !id_table))) {
        bad("the heads decoded ahead do not fit the chunk");
    }
    // The parents and counts: decoded here into own_*, or taken as they were decoded ahead.
    std::vector<VertexId> own_parent;
    std::vector<std::uint32_t> own_created;
    if (!given && !heads_ahead) {
        own_parent.resize(used);
        own_created.resize(used);
    }
    const VertexId* parent = given ? given->parent.data() : heads_ahead ? decoded->parent : own_parent.data();
    const std::uint32_t* created_count = given ? given->created.data() : heads_ahead ? decoded->created : own_created.data();
    if (!ids && (state.topology || record)) bad("a replay without input vertex ids keeps no topology and records nothing");
    if (ids && state.input_vertex.size() != static_cast<std::size_t>(state.vertex_count())) bad("state lacks the input vertex ids");
    if (ids) room(state.input_vertex, used);
    if (given) {
        state.input_vertex.insert(state.input_vertex.end(), given->input_vertex.begin(), given->input_vertex.end());
        state.free_vertex_ids = FreeIds{};  // no longer follows the ids; set up again if ever needed
    } else if (ids && v2 && !id_table &&
               !prepare_free_ids(state.free_vertex_ids, static_cast<std::size_t>(expect.input_vertices), state.input_vertex)) {
        bad("the input vertex ids before the chunk are no part of a permutation");
    }
    const VertexId vertices_before = state.vertex_count();
    const auto take_table_id = [&](std::uint64_t j, const auto& at) {
        const std::uint64_t x = static_cast<std::uint64_t>(vertices_before) + j;
        if (x >= id_table->size()) bad("vertex order: " + at() + ": no entry in the input vertex table");
        state.input_vertex.push_back(static_cast<VertexId>((*id_table)[static_cast<std::size_t>(x)]));
    };
    if (heads_ahead) {
        // Section 0 another thread decoded (and checked there): only the ids are left to take.
        for (std::uint64_t j = 0; ids && j < used; ++j) {
            take_table_id(j, [&] { return "split " + std::to_string(first_split + j); });
        }
    } else if (!given) {
        RangeDecoder rc(section[0], section_size[0]);
        // Stream 4 codes v's input id in a section of its own, streams 1 to 3 in the heads.
        // Stream 5 in two parts, read only where the ids are wanted.
        TwoPartSection vertex_order(section[5], section_size[5], ids && !id_table && major >= kTwoPartStreamMajor, what + ": vertex order");
        RangeDecoder& ids_rc = batched ? vertex_order.rc() : rc;
        BitReader* ids_raw = batched ? vertex_order.raw() : nullptr;
        HeadModels models;
        decode_head_section(rc, models, chunk, static_cast<std::uint64_t>(vertices_before), used, own_parent.data(), own_created.data(), what,
                            [&](std::uint64_t j, const auto& at) {
            std::uint64_t z = 0;
            if (!ids && batched) return;  // section 5 is not read at all
            if (id_table) {
                take_table_id(j, at);
                return;
            }
            if (!models.input_vertex.decode(ids_rc, z, ids_raw)) bad((batched ? "vertex order: " : "heads: ") + at() + ": bad input vertex id");
            if (!ids) return;  // decoded to stay in step with the heads, not kept
            const VertexId iv = input_vertex_from(z, state.input_vertex[own_parent[j]], v2, state.free_vertex_ids, expect.input_vertices,
                                                  [&](const std::string& m) { bad((batched ? "vertex order: " : "heads: ") + at() + ": " + m); });
            state.input_vertex.push_back(iv);
        });
        if (ids && batched && !id_table && !vertex_order.consistent(whole)) bad("vertex order: section length does not match its content");
    }
    if (!given && record) {
        record->parent.assign(parent, parent + used);
        record->created.assign(created_count, created_count + used);
        record->input_vertex.assign(state.input_vertex.end() - static_cast<std::ptrdiff_t>(used), state.input_vertex.end());
        record->vertex_rows.clear();
        record->cell_rows.clear();
    }
    // Values come from their sections, or as they were decoded ahead.
    std::optional<Residuals> vertex_res, cell_res;
    if (!given) {
        if (!vertex_residuals) {
            vertex_res.emplace(major, section[1], section_size[1], splits * rows_per_split, W, W * rows_per_split,
                               what + ": vertex values");
        } else if (vertex_residuals->size() != used * rows_per_split * W) {
            bad("the vertex residuals decoded ahead do not fit the chunk");
        }
        cell_res.emplace(major, section[3], section_size[3], Wc ? tets : 0, Wc, Wc, what + ": cell values");
    }
    const std::uint64_t* ahead_residual = vertex_residuals ? vertex_residuals->data() : nullptr;
    const double* given_vertex_rows = given ? given->vertex_rows.data() : nullptr;
    const double* given_cell_rows = given ? given->cell_rows.data() : nullptr;
    std::size_t given_cell_values = given ? given->cell_rows.size() : 0;

    // Room for everything the splits up to the stop add, growing geometrically across chunks
    // (a caller that reserved up to its stop sees no reallocation).
    std::size_t used_tets = 0;
    for (std::size_t j = 0; j < used; ++j) used_tets += created_count[j];
    room(state.vertex_values, used * W);
    room(state.cell_values, used_tets * Wc);
    room(state.split_parent, used);
    room(state.level_tets, used);
    if (state.topology) {
        ensure_incidence(state);
        room(state.tets, used_tets);
        state.incident.reserve_vertices(static_cast<std::size_t>(state.vertex_count()) + used);
    }
    // Section 4 decoded here, or (defer_order) its references kept for decode_input_order.
    const bool defer = state.input_order && state.topology && defer_order;
    const bool want_order = state.input_order && state.topology && !defer;
    if (want_order) room(state.input_tet, used_tets);
    if (defer) {
        defer_order->section.assign(section[4], section[4] + section_size[4]);
        defer_order->ranks = v2;
        defer_order->two_part = major >= kTwoPartStreamMajor;
        defer_order->whole = whole;
        defer_order->input_tets = expect.input_tets;
        defer_order->first_split = first_split;
        defer_order->first_tet = static_cast<std::uint64_t>(state.tet_count());
        defer_order->created.assign(created_count, created_count + used);
        defer_order->reference.clear();
        defer_order->reference.reserve(used);
    }
    if (v2 && want_order && !prepare_free_ids(state.free_tet_ids, static_cast<std::size_t>(expect.input_tets), state.input_tet)) {
        bad("the input tet ids before the chunk are no part of a permutation");
    }

    RangeDecoder topo_rc(section[2], section_size[2]);
    TwoPartSection order_section(section[4], section_size[4], want_order && major >= kTwoPartStreamMajor, what + ": input order");
    RangeDecoder tet_order_rc(section[6], section_size[6]);
    RangeDecoder& arrange_rc = batched ? tet_order_rc : topo_rc;  // the tets' order and corner order
    TopologyModels topo;
    OrderModels order;
    Star star;
    std::vector<char> moved, coded;
    std::vector<Tet> new_tets;
    std::vector<std::array<VertexId, 2>> pairs, remaining, ordered;

    for (std::uint64_t j = 0; first_split + j < stop; ++j) {
        const std::size_t k = static_cast<std::size_t>(first_split + j);
        const VertexId nv = state.vertex_count();
        const VertexId v = nv;
        const VertexId u = parent[j];
        const int m = static_cast<int>(created_count[j]);
        const auto tet_begin = static_cast<TetId>(state.tet_count());
        const auto bad_split = [&](const char* message) -> void { bad("split " + std::to_string(k) + ": " + message); };

        // The next split starts from its split vertex's values and star: start loading them,
        // and the incidence list of the one after.
        if (first_split + j + 1 < stop) {
            prefetch_vertex(state, parent[j + 1]);
            if (state.topology) prefetch_star(state, parent[j + 1]);
            if (first_split + j + 2 < stop) prefetch_vertex(state, parent[j + 2]);
        }

        // Values: v's row, predicted from u's; midpoint, then u's new row, predicted from its
        // own (the split's coarse value of u).
        const std::size_t u_at = static_cast<std::size_t>(u) * W;
        const auto next_row = [&](std::size_t to, std::size_t first_model) {
            if (given) {
                std::copy(given_vertex_rows, given_vertex_rows + W, state.vertex_values.begin() + static_cast<std::ptrdiff_t>(to));
                given_vertex_rows += W;
            } else {
                for (std::size_t c = 0; c < W; ++c) {
                    const auto& col = layout.vertex_columns[c];
                    const std::uint64_t r = ahead_residual ? *ahead_residual++ : vertex_res->next(first_model + c);
                    state.vertex_values[to + c] = key_value(col, add_residual(value_key(col, state.vertex_values[u_at + c]), r));
                }
            }
            if (record) {
                record->vertex_rows.insert(record->vertex_rows.end(), state.vertex_values.begin() + static_cast<std::ptrdiff_t>(to),
                                           state.vertex_values.begin() + static_cast<std::ptrdiff_t>(to + W));
            }
        };
        const std::size_t grow = state.vertex_values.size();
        state.vertex_values.resize(grow + W);
        next_row(grow, 0);
        if (midpoint) {
            state.split_coarse_values.insert(state.split_coarse_values.end(), state.vertex_values.begin() + static_cast<std::ptrdiff_t>(u_at),
                                             state.vertex_values.begin() + static_cast<std::ptrdiff_t>(u_at + W));
            next_row(u_at, W);
        }

        if (state.topology) {
            analyse_star(state, u, star);
            const int d = static_cast<int>(star.tets.size());
            moved.assign(d, 0);
            coded.assign(d, 0);
            for (int n = 0; n < d; ++n) {
                const int i = star.order[n];
                int mm = 0, s = 0;
                coded_neighbours(star, i, coded, moved, mm, s);
                const int ctx = n == 0 ? kFirstMovedContext : moved_context(mm, s);
                moved[i] = static_cast<char>(topo_rc.bit(topo.moved[ctx]));
                coded[i] = 1;
            }
            pairs.clear();
            for (int e = 0; e < static_cast<int>(star.edges.size()); ++e) {
                const int cls = candidate_class(star, e, moved);
                if (cls < 0) continue;
                if (topo_rc.bit(topo.candidate[cls])) {
                    if (static_cast<int>(pairs.size()) == m) bad_split("more re-created tets than the heads announce");
                    pairs.push_back(star.edges[e]);
                    prefetch_vertex(state, star.edges[e][0]);
                    prefetch_vertex(state, star.edges[e][1]);
                    // The input order predicts the first re-created tet from its edge's first tet.
                    if (want_order) __builtin_prefetch(state.input_tet.data() + star.tets[star.edge_tets[star.edge_begin[e]]]);
                }
            }
            const int link_bits = bits_for(star.link_vertices.size());
            const int global_bits = bits_for(static_cast<std::uint64_t>(nv));
            const auto get_ref = [&]() -> VertexId {
                if (topo_rc.bit(topo.extra_in_link)) {
                    const std::uint32_t i = topo_rc.direct(link_bits);
                    if (i >= star.link_vertices.size()) bad_split("link vertex index out of range");
                    return star.link_vertices[i];
                }
                const std::uint32_t x = topo_rc.direct(global_bits);
                if (x >= static_cast<std::uint32_t>(nv)) bad_split("vertex id out of range");
                return static_cast<VertexId>(x);
            };
            while (static_cast<int>(pairs.size()) < m) {
                const VertexId a = get_ref(), b = get_ref();
                if (a >= b || a == u || b == u) bad_split("malformed re-created tet");
                pairs.push_back({a, b});
                prefetch_vertex(state, a);
                prefetch_vertex(state, b);
            }
            remaining = pairs;
            ordered.clear();
            for (int i = 0; i < m; ++i) {
                const int left = static_cast<int>(remaining.size());
                std::uint64_t digit;
                if (left <= 16) {
                    digit = topo.digit[std::min(left - 1, kPermutationContexts - 1)].decode(arrange_rc);
                } else if (!topo.long_digit.decode(arrange_rc, digit)) {
                    digit = static_cast<std::uint64_t>(left);
                }
                if (digit >= static_cast<std::uint64_t>(left)) bad_split("tet order digit out of range");
                ordered.push_back(remaining[static_cast<std::size_t>(digit)]);
                remaining.erase(remaining.begin() + static_cast<std::ptrdiff_t>(digit));
            }
            new_tets.clear();
            for (int i = 0; i < m; ++i) {
                const Tet canonical = canonical_corners(state, u, v, ordered[i][0], ordered[i][1]);
                const std::uint32_t symbol = topo.corner_order[orientation_context(state, canonical)].decode(arrange_rc);
                if (symbol >= 24) bad_split("corner order out of range");
                Tet t;
                for (int c = 0; c < 4; ++c) t[c] = canonical[kCornerOrders[symbol][c]];
                new_tets.push_back(t);
            }

            if (want_order || defer) {
                // The first re-created tet's input id is predicted from that of the first tet on
                // its edge, else from the tet before it.
                std::int64_t reference = tet_begin > 0 ? static_cast<std::int64_t>(tet_begin) - 1 : -1;
                if (m > 0) {
                    const int e = find_edge(star, ordered[0][0], ordered[0][1]);
                    if (e >= 0) reference = star.tets[star.edge_tets[star.edge_begin[e]]];
                }
                if (defer) {
                    defer_order->reference.push_back(reference);
                } else {
                    decode_split_order(order_section.rc(), order_section.raw(), order, v2, reference, static_cast<std::uint32_t>(m), expect.input_tets,
                                       state.input_tet, state.free_tet_ids, bad_split);
                }
            }
            apply_topology(state, star, v, moved, new_tets);
        }

        // Cell values, each predicted from the tet before.
        if (given) {
            const std::size_t n = static_cast<std::size_t>(m) * Wc;
            if (n > given_cell_values) bad_split("the values decoded ahead do not fit the chunk");
            state.cell_values.insert(state.cell_values.end(), given_cell_rows, given_cell_rows + n);
            given_cell_rows += n;
            given_cell_values -= n;
        } else {
            for (int i = 0; i < m; ++i) {
                const std::size_t t = static_cast<std::size_t>(tet_begin) + static_cast<std::size_t>(i);
                for (std::size_t c = 0; c < Wc; ++c) {
                    const auto& col = layout.cell_columns[c];
                    const std::int64_t predicted = t > 0 ? value_key(col, state.cell_values[(t - 1) * Wc + c]) : 0;
                    state.cell_values.push_back(key_value(col, add_residual(predicted, cell_res->next(c))));
                }
            }
            if (record) record->cell_rows.insert(record->cell_rows.end(), state.cell_values.end() - static_cast<std::ptrdiff_t>(m * Wc), state.cell_values.end());
        }
        state.split_parent.push_back(u);
        state.level_tets.push_back(tet_begin + m);
        state.level = k + 1;
    }
    if (vertex_res && !vertex_res->consistent(whole)) bad("vertex values: section length does not match its content");
    if (cell_res && !cell_res->consistent(whole)) bad("cell values: section length does not match its content");
    if (state.topology && !topo_rc.consistent(whole)) {
        bad("topology: section length does not match its content");
    }
    if (batched && state.topology && !tet_order_rc.consistent(whole)) {
        bad("tet order: section length does not match its content");
    }
    if (want_order && !order_section.consistent(whole)) {
        bad("input order: section length does not match its content");
    }
}

void decode_input_order(const ChunkOrder& order, std::vector<TetId>& input_tet, FreeIds& free, const std::string& what) {
    if (input_tet.size() != order.first_tet || order.reference.size() != order.created.size()) {
        throw Error(what + ": input order: the replay before the chunk is incomplete");
    }
    if (order.ranks && !prepare_free_ids(free, static_cast<std::size_t>(order.input_tets), input_tet)) {
        throw Error(what + ": the input tet ids before the chunk are no part of a permutation");
    }
    TwoPartSection section(order.section.data(), order.section.size(), order.two_part, what + ": input order");
    OrderModels models;
    std::uint64_t total = 0;
    for (std::uint32_t m : order.created) total += m;
    input_tet.reserve(input_tet.size() + static_cast<std::size_t>(total));
    for (std::size_t j = 0; j < order.created.size(); ++j) {
        const auto bad = [&](const char* message) -> void {
            throw Error(what + ": input order: split " + std::to_string(order.first_split + j) + ": " + message);
        };
        if (order.reference[j] >= static_cast<std::int64_t>(input_tet.size())) bad("reference tet not yet known");
        decode_split_order(section.rc(), section.raw(), models, order.ranks, order.reference[j], order.created[j], order.input_tets,
                           input_tet, free, bad);
    }
    if (!section.consistent(order.whole)) throw Error(what + ": input order: section length does not match its content");
}

struct CheckpointReader::Impl {
    const std::uint8_t* data = nullptr;
    std::string what;
    std::uint8_t major = 0, minor = 0;
    std::uint64_t tets = 0;        // the checkpoint's
    std::size_t out_tets = 0;      // decoded: the cut's, or all
    VertexId vertices = 0;
    VertexId level_vertices = 0;   // corners are taken below this (the cut's level)
    int id_bits = 0;
    CheckpointOrigins origins;
    const CheckpointCut* cut = nullptr;
    std::optional<SplitForest> forest;  // checkpoints 2 and 3 with their origins
    // Checkpoint 3.
    std::size_t base_tets = 0, block_tets = 0;
    std::vector<std::pair<std::size_t, std::size_t>> block_bytes;  // offset, size; checkpoints 1, 2: the body
    PrefixDecoder corner_codes[kCheckpoint3CornerCodes], depth_code, child_code;

    [[noreturn]] void fail(const std::string& message) const { throw Error(what + ": " + message); }
    VertexId at_level(VertexId x) const {
        while (x >= level_vertices) x = (*cut->split_parent)[static_cast<std::size_t>(x - cut->base_vertices)];
        return x;
    }
    // The split that re-created tet t, to start checkpoint_origins' walk there.
    std::size_t split_of(std::size_t t) const {
        if (!origins.level_tets || origins.level_tets->empty()) return 0;
        const auto& lt = *origins.level_tets;
        const auto it = std::upper_bound(lt.begin(), lt.end(), static_cast<TetId>(std::min<std::size_t>(t, static_cast<std::size_t>(std::numeric_limits<TetId>::max()))));
        return it == lt.begin() ? 0 : static_cast<std::size_t>(it - lt.begin()) - 1;
    }
    void decode_block3(std::size_t block, std::vector<Tet>& out) const;
    void decode_range_coded(std::vector<Tet>& out) const;
};

CheckpointReader::CheckpointReader(const std::uint8_t* data, std::size_t size, std::uint64_t tets, VertexId vertices,
                                   const CheckpointOrigins& origins, std::string what, const CheckpointCut* cut)
    : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.data = data;
    m.what = std::move(what);
    ByteReader in(data, size, m.what);
    for (std::uint8_t magic : kCheckpointMagic) {
        if (in.byte() != magic) in.fail("expected a checkpoint (magic PTCP), found other bytes");
    }
    m.major = in.byte();
    m.minor = in.byte();
    if (m.major < kFirstCheckpointMajor || m.major > kCheckpointMajor) {
        in.fail("checkpoint version " + std::to_string(m.major) + "." + std::to_string(m.minor) + ", this reader knows " +
                std::to_string(kFirstCheckpointMajor) + ".x to " + std::to_string(kCheckpointMajor) + ".x only");
    }
    const std::uint64_t count = in.varint(), nv = in.varint();
    if (count != tets || nv != static_cast<std::uint64_t>(vertices)) {
        in.fail("checkpoint of " + std::to_string(count) + " tets over " + std::to_string(nv) + " vertices; expected " +
                std::to_string(tets) + " tets over " + std::to_string(vertices));
    }
    if (tets > static_cast<std::uint64_t>(kMaxElements)) in.fail("too many tets");
    if (cut && (cut->tets > tets || cut->vertices > vertices || cut->vertices < cut->base_vertices || !cut->split_parent ||
                cut->split_parent->size() < static_cast<std::size_t>(vertices - cut->base_vertices))) {
        in.fail("a cut beyond the checkpoint, or without the splits before it");
    }
    m.tets = tets;
    m.out_tets = static_cast<std::size_t>(cut ? cut->tets : tets);
    m.vertices = vertices;
    m.level_vertices = cut ? cut->vertices : vertices;
    m.id_bits = bits_for(static_cast<std::uint64_t>(vertices));
    m.origins = origins;
    m.cut = cut;
    if (m.major >= 2 && origins.split_parent && vertices >= origins.base_vertices &&
        origins.split_parent->size() >= static_cast<std::size_t>(vertices - origins.base_vertices)) {
        m.forest.emplace(*origins.split_parent, static_cast<std::size_t>(vertices - origins.base_vertices), origins.base_vertices);
    }
    if (m.major < 3) {
        const std::size_t body = in.remaining();
        m.block_bytes.push_back({in.position(), body});
        return;
    }
    const std::uint64_t base_tets = in.varint(), block_tets = in.varint();
    if (base_tets > tets) in.fail("more base tets (" + std::to_string(base_tets) + ") than tets");
    if (block_tets == 0) in.fail("blocks of no tets");
    m.base_tets = static_cast<std::size_t>(base_tets);
    m.block_tets = static_cast<std::size_t>(std::min<std::uint64_t>(block_tets, kMaxElements));
    const std::uint64_t table_size = in.varint();
    const std::uint8_t* tables = in.take(table_size);
    BitReader bits(tables, static_cast<std::size_t>(table_size));
    for (auto& code : m.corner_codes) {
        if (!code.read(bits, kCheckpoint3Symbols)) in.fail("bad corner code table");
    }
    if (!m.depth_code.read(bits, kCheckpoint3Counts) || !m.child_code.read(bits, kCheckpoint3Counts)) in.fail("bad depth or child code table");
    if (m.minor <= kCheckpointMinor && !bits.consumed_exactly()) in.fail("code tables followed by other bytes");
    // Every block's length is a byte at least: more blocks than bytes left are a lie.
    const std::uint64_t blocks = (tets + m.block_tets - 1) / m.block_tets;
    if (blocks > in.remaining()) in.fail(std::to_string(blocks) + " blocks in " + std::to_string(in.remaining()) + " bytes");
    std::vector<std::uint64_t> lengths(static_cast<std::size_t>(blocks));
    for (auto& n : lengths) n = in.varint();
    for (std::size_t b = 0; b < lengths.size(); ++b) {
        // Each corner takes a code of one bit at least, a tet four: a block claiming more tets
        // than that is damage, found before any room is made for them.
        const std::uint64_t first = b * m.block_tets, block_count = std::min<std::uint64_t>(tets - first, m.block_tets);
        if (block_count > 2 * lengths[b]) {
            in.fail("block " + std::to_string(b) + " of " + std::to_string(block_count) + " tets in " + std::to_string(lengths[b]) +
                    " bytes; a tet takes 4 bits at least");
        }
        m.block_bytes.push_back({in.position(), static_cast<std::size_t>(lengths[b])});
        in.take(lengths[b]);
    }
    if (m.minor <= kCheckpointMinor && in.remaining() != 0) in.fail(std::to_string(in.remaining()) + " bytes after the last block");
}

CheckpointReader::~CheckpointReader() = default;

std::size_t CheckpointReader::tets() const { return impl_->out_tets; }

std::size_t CheckpointReader::blocks() const {
    const Impl& m = *impl_;
    if (m.major < 3) return 1;
    return (m.out_tets + m.block_tets - 1) / m.block_tets;
}

void CheckpointReader::decode(std::size_t block, std::vector<Tet>& out) const {
    const Impl& m = *impl_;
    if (out.size() != m.out_tets || block >= blocks()) m.fail("a checkpoint block out of range");
    if (m.major < 3) {
        m.decode_range_coded(out);
    } else {
        m.decode_block3(block, out);
    }
}

// Checkpoint 3, one block (spec/FORMAT.md 4.10): its tets' corners in the prefix codes and raw bits.
void CheckpointReader::Impl::decode_block3(std::size_t block, std::vector<Tet>& out) const {
    const std::size_t first = block * block_tets, last = std::min(out_tets, first + block_tets);
    BitReader bits(data + block_bytes[block].first, block_bytes[block].second);
    const auto bad = [&](std::size_t t, const char* message) { fail("tet " + std::to_string(t) + ": " + message); };
    const auto get_value = [&](const PrefixDecoder& code, std::size_t t) -> std::uint32_t {
        const int v = code.get(bits);
        if (v < 0) bad(t, "bits that are no code");
        return v == kCheckpoint3Escape ? bits.bits(32) : static_cast<std::uint32_t>(v);
    };
    std::size_t split = split_of(first);
    for (std::size_t t = first; t < last; ++t) {
        const PrefixDecoder* codes = corner_codes + (t < base_tets ? 0 : 4);
        for (int c = 0; c < 4; ++c) {
            const int symbol = codes[c].get(bits);
            VertexId x = 0;
            if (symbol < 0) {
                bad(t, "bits that are no corner code");
            } else if (symbol < kCheckpointRepeats) {
                const std::size_t back = static_cast<std::size_t>(symbol / 4 + 1);
                if (t < first + back) bad(t, "repeats a corner of a tet before its block");
                out[t][c] = out[t - back][symbol % 4];  // already at the cut's level
                continue;
            } else if (symbol == kCheckpointRepeats) {
                x = static_cast<VertexId>(bits.bits(id_bits));
                if (x >= vertices) bad(t, "vertex id out of range");
            } else {
                const int o = (symbol - kCheckpointOrigin) / 4;
                std::uint64_t depth = static_cast<std::uint64_t>((symbol - kCheckpointOrigin) % 4);
                if (depth == kCheckpoint3Depths) depth += get_value(depth_code, t);
                VertexId origin[2];
                checkpoint_origins(origins, t, c, split, origin);
                x = origin[o];
                if (!forest || x < 0 || x >= vertices) bad(t, "names an origin it does not have");
                // Down the split forest: every step needs a child (ids grow, so the walk ends).
                // The last vertex below the level is the corner's ancestor there.
                VertexId below = x;
                for (std::uint64_t d = 0; d < depth; ++d) {
                    const std::size_t count = forest->child_count(x);
                    if (count == 0) bad(t, "a path below a vertex with no children");
                    std::uint32_t i = 0;
                    if (count > 1 && (i = get_value(child_code, t)) >= count) bad(t, "child index out of range");
                    x = forest->child(x, i);
                    if (x < level_vertices) below = x;
                }
                x = below;
            }
            out[t][c] = cut ? at_level(x) : x;
        }
        if (bits.overran()) fail("checkpoint block " + std::to_string(block) + " ends early");
    }
    const bool whole_block = last == std::min<std::size_t>(static_cast<std::size_t>(tets), first + block_tets);
    if (minor <= kCheckpointMinor && whole_block && !bits.consumed_exactly()) {
        fail("checkpoint block " + std::to_string(block) + ": length does not match its content");
    }
}

// Checkpoints 1 and 2: one range-coded stream.
void CheckpointReader::Impl::decode_range_coded(std::vector<Tet>& out) const {
    RangeDecoder rc(data + block_bytes[0].first, block_bytes[0].second);
    CheckpointModels models;
    const int last_symbol = major >= 2 ? kCheckpointOrigin + 1 : kCheckpointRepeats;
    const auto bad = [&](std::size_t t, const std::string& message) { fail("tet " + std::to_string(t) + ": " + message); };
    std::size_t split = 0;
    for (std::size_t t = 0; t < out.size(); ++t) {
        for (int c = 0; c < 4; ++c) {
            const std::uint32_t symbol = models.corner[c].decode(rc);
            if (static_cast<int>(symbol) > last_symbol) {
                bad(t, "unknown corner code " + std::to_string(symbol));
            } else if (symbol >= static_cast<std::uint32_t>(kCheckpointOrigin)) {
                VertexId origin[2];
                checkpoint_origins(origins, t, c, split, origin);
                VertexId x = origin[symbol - kCheckpointOrigin];
                if (!forest || x < 0 || x >= vertices) bad(t, "names an origin it does not have");
                // Down the split forest from the origin; each step consumes stream bits, and
                // the ids grow, so the walk ends. The last vertex below the level is the
                // corner's ancestor there.
                VertexId below = x;
                for (std::size_t d = 0;; ++d) {
                    const std::size_t count = forest->child_count(x);
                    if (count == 0 || !rc.bit(models.deeper[std::min<std::size_t>(d, 3)])) break;
                    std::uint64_t i = 0;
                    if (count > 1 && (!models.child.decode(rc, i) || i >= count)) bad(t, "child index out of range");
                    x = forest->child(x, static_cast<std::size_t>(i));
                    if (x < level_vertices) below = x;
                    if (rc.overran()) fail("checkpoint stream ends early");
                }
                out[t][c] = cut ? at_level(below) : x;
            } else if (symbol < kCheckpointRepeats) {
                const std::size_t back = symbol / 4 + 1;
                if (t < back) bad(t, "repeats a corner of a tet before the first");
                out[t][c] = out[t - back][symbol % 4];
            } else {
                const std::uint32_t x = rc.direct(id_bits);
                if (x >= static_cast<std::uint32_t>(vertices)) bad(t, "vertex id out of range");
                out[t][c] = cut ? at_level(static_cast<VertexId>(x)) : static_cast<VertexId>(x);
            }
        }
        if (rc.overran()) fail("checkpoint stream ends early");
    }
    if (minor <= kCheckpointMinor && !rc.consistent(out.size() == tets)) fail("checkpoint stream length does not match its content");
}

std::vector<Tet> decode_checkpoint(const std::uint8_t* data, std::size_t size, std::uint64_t tets, VertexId vertices,
                                   const CheckpointOrigins& origins, const std::string& what, const CheckpointCut* cut) {
    const CheckpointReader reader(data, size, tets, vertices, origins, what, cut);
    std::vector<Tet> out(reader.tets());
    for (std::size_t b = 0; b < reader.blocks(); ++b) reader.decode(b, out);
    return out;
}

std::vector<std::int32_t> decode_input_id_table(InputIdTable kind, const std::uint8_t* data, std::size_t size,
                                                std::uint64_t count, const std::string& what, std::uint64_t prefix) {
    ByteReader in(data, size, what);
    const bool tets = kind == InputIdTable::tets;
    const std::uint8_t* magic = tets ? kInputTetTableMagic : kInputVertexTableMagic;
    for (int i = 0; i < 4; ++i) {
        if (in.byte() != magic[i]) in.fail(tets ? "expected an input tet table (\"PTIT\")" : "expected an input vertex table (\"PTIV\")");
    }
    const std::uint8_t major = in.byte(), minor = in.byte();
    if (major != kInputIdTableMajor) {
        in.fail("input id table version " + std::to_string(major) + "." + std::to_string(minor) + "; this reader reads 1.x");
    }
    const std::uint64_t n = in.varint();
    if (n != count) {
        in.fail("the table holds " + std::to_string(n) + (tets ? " tets" : " vertices") + ", the finest level " + std::to_string(count));
    }
    const int width = bits_for(n);
    // Checked before anything is allocated for the ids: the bytes must hold them, exactly.
    const std::uint64_t bytes = (n * static_cast<std::uint64_t>(width) + 7) / 8;
    if (in.remaining() != bytes) {
        in.fail("expected " + std::to_string(bytes) + " bytes of packed ids, found " + std::to_string(in.remaining()));
    }
    BitReader bits(in.take(bytes), static_cast<std::size_t>(bytes));
    const bool whole = prefix >= n;
    std::vector<std::int32_t> ids(static_cast<std::size_t>(whole ? n : prefix));
    std::vector<char> seen(whole ? static_cast<std::size_t>(n) : 0, 0);
    for (std::size_t t = 0; t < ids.size(); ++t) {
        const std::uint32_t id = bits.bits(width);
        if (id >= n || (whole && seen[id])) {
            in.fail((tets ? "tet " : "vertex ") + std::to_string(t) + ": input id " + std::to_string(id) + " repeats or is out of range");
        }
        if (whole) seen[id] = 1;
        ids[t] = static_cast<std::int32_t>(id);
    }
    if (whole && !bits.consumed_exactly()) in.fail("nonzero bits after the last id");
    return ids;
}

}  // namespace ptet::codec
