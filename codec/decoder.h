#pragma once
// Vsplit decoder: applies one chunk to a ReplayState (spec/FORMAT.md, "Vsplit chunk").
// Safe on hostile input: every count is checked before it is used or allocated, every read
// is bounds-checked, unknown major versions and trailing bytes are refused; anything wrong
// throws ptet::Error naming `what` (the archive and the chunk).
#include "codec/replay.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <string>

namespace ptet::codec {

// What the archive's chunk table says this chunk holds; the chunk header must agree.
struct ChunkExpect {
    std::uint64_t first_split = 0;
    std::uint64_t splits = 0;
    std::uint64_t first_tet = 0;
    std::uint64_t tets = 0;
    std::uint64_t input_vertices = 0;  // bounds for input ids
    std::uint64_t input_tets = 0;
    std::uint8_t stream_major = 0;  // the stream version the archive's chunks must have; 0: any this reader knows
    // Format 6: sections 4 and 5 must be empty, the input's tet and vertex order being tables;
    // a decoder that wants input vertex ids takes them from `input_vertex_table` (every vertex's).
    bool order_in_tables = false;
    const std::vector<std::int32_t>* input_vertex_table = nullptr;
};

// What a chunk's heads and value sections give (sections 0, 1, 3 and 5): they need no
// topology, so a values-only replay can decode them ahead, on another thread, for the replay
// that keeps the topology.
struct ChunkValues {
    std::vector<VertexId> parent;         // every split up to the stop
    std::vector<std::uint32_t> created;   // every split up to the stop
    std::vector<VertexId> input_vertex;   // every such split's new vertex
    std::vector<double> vertex_rows;      // splits up to the stop: v's row, then (midpoint) u's row after the split
    std::vector<double> cell_rows;        // the tets they re-create
};

// Section 4 of a chunk (the input tet ids) needs the topology only for the reference tet of each
// split's first re-created tet: a replay that keeps the topology can note those and leave the
// decoding to decode_input_order, on another thread.
struct ChunkOrder {
    std::vector<std::uint8_t> section;      // section 4's bytes
    bool ranks = true;                      // streams 2 to 5: ids coded as ranks among the free ones
    bool two_part = false;                  // stream 5: the section's raw bits follow its range-coded part
    bool whole = true;                      // the whole chunk was replayed: the section must be consumed exactly
    std::uint64_t input_tets = 0;           // the input's tet count
    std::uint64_t first_split = 0;          // the chunk's first split
    std::uint64_t first_tet = 0;            // the chunk's first re-created tet
    std::vector<std::uint32_t> created;     // per split replayed, the tets it re-creates
    std::vector<std::int64_t> reference;    // per split replayed, the tet predicting its first one (-1: none)
};

// What other threads have decoded of a chunk already, for decode_chunk to take instead of
// decoding it again: section 1 as decode_vertex_residuals gave it for the same chunk and stop,
// and section 0 as decode_heads gave it (the parents and counts of the chunk's splits from its
// first, at least up to the stop; not with input vertex ids coded in the stream).
struct DecodedSections {
    const std::vector<std::uint64_t>* vertex_residuals = nullptr;
    const VertexId* parent = nullptr;  // both null: section 0 is decoded here
    const std::uint32_t* created = nullptr;
    std::size_t heads = 0;  // splits parent and created hold
};

// Decodes splits up to `stop_split` (at most the chunk's end) into `state`. With
// state.topology false only heads and values are decoded; with state.input_order the input
// ids too. When the whole chunk is decoded every section must be consumed exactly.
// `record`: also keeps what sections 0, 1, 3 and 5 gave. `given`: takes that from a record of
// the same chunk and stop instead of decoding those sections again. `defer_order` (with
// state.input_order): section 4 is not decoded but noted there; state.input_tet and
// state.free_tet_ids are then left alone, for decode_input_order to fill. `decoded`: sections
// decoded ahead (above).
void decode_chunk(const std::uint8_t* data, std::size_t size, const StreamLayout& layout, const ChunkExpect& expect,
                  ReplayState& state, std::size_t stop_split, const std::string& what, ChunkValues* record = nullptr,
                  const ChunkValues* given = nullptr, ChunkOrder* defer_order = nullptr,
                  const DecodedSections* decoded = nullptr);

// Section 1 of a chunk alone, up to `stop_split`: the residuals of its vertex rows in order, as
// the rows take them. They depend on no value decoded before, so the chunks of a level may be
// decoded so on several threads at once, and their rows then rebuilt in order by decode_chunk.
std::vector<std::uint64_t> decode_vertex_residuals(const std::uint8_t* data, std::size_t size, const StreamLayout& layout,
                                                   const ChunkExpect& expect, std::size_t stop_split, const std::string& what);

// Section 0 alone of a chunk, whole: every split's parent u and re-created tet count, appended to
// `parent` (which holds those of every split before the chunk) and `created`; `tets_before` is
// the tet count before the chunk. Streams 1 to 3, which code v's input id in the same section,
// have those decoded and dropped. What a checkpoint's split forest needs, without the values.
void decode_heads(const std::uint8_t* data, std::size_t size, const ChunkExpect& expect, std::vector<VertexId>& parent,
                  std::vector<std::uint32_t>& created, std::uint64_t tets_before, VertexId base_vertices, const std::string& what);

// Section 5 alone of a chunk of streams 4 and 5 (not format 6, whose ids are a table), whole:
// the input ids of its splits' vertices v, appended to `input_vertex` (which holds those of every
// vertex before the chunk), taken from `free` (set up from input_vertex if not ready). `parent`:
// the chunk's parents, as decode_heads gave them. With decode_heads, what a level's tagged
// triangles need (spec/FORMAT.md 3.4), without the values; it may run a chunk behind it on
// another thread.
void decode_vertex_order(const std::uint8_t* data, std::size_t size, const ChunkExpect& expect, const VertexId* parent,
                         std::vector<VertexId>& input_vertex, FreeIds& free, VertexId base_vertices, const std::string& what);

// Section 4 of a chunk that decode_chunk deferred: appends the input ids of its re-created tets
// to `input_tet` (which must hold those of every tet before the chunk), taking them from `free`.
void decode_input_order(const ChunkOrder& order, std::vector<TetId>& input_tet, FreeIds& free, const std::string& what);

// A checkpoint read for a coarser level k (spec/FORMAT.md 5): the level's tets are the first
// `tets` of the checkpoint, each corner taken to its ancestor at k (up the split forest to the
// first vertex below `vertices`), in the same order and corner order as the replay gives them.
struct CheckpointCut {
    std::uint64_t tets = 0;   // of level k
    VertexId vertices = 0;    // of level k
    const std::vector<VertexId>* split_parent = nullptr;  // u of every split before the checkpoint
    VertexId base_vertices = 0;
};

// A checkpoint opened for decoding: its header checked against `tets` and `vertices` (and the
// cut), checkpoint 3's code tables read. Checkpoint 3 comes in blocks of tets that decode on
// their own, so distinct blocks may be decoded on different threads at once; checkpoints 1 and
// 2 are one block. `data`, `origins` and `cut` must outlive the reader.
class CheckpointReader {
public:
    CheckpointReader(const std::uint8_t* data, std::size_t size, std::uint64_t tets, VertexId vertices,
                     const CheckpointOrigins& origins, std::string what, const CheckpointCut* cut = nullptr);
    ~CheckpointReader();
    std::size_t tets() const;    // the tets decoded: the cut's, or all
    std::size_t blocks() const;  // the blocks that hold them
    // Decodes block `block`'s tets into `out` (sized tets()); throws ptet::Error on damage.
    void decode(std::size_t block, std::vector<Tet>& out) const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

// The inverse of encode_checkpoint; the stream must hold exactly `tets` tets with corners below
// `vertices`, and nothing after them.
// `origins` as the encoder had them (checkpoint 1 ignores them). With `cut`, only the cut's tets
// are decoded, and mapped to its level.
std::vector<Tet> decode_checkpoint(const std::uint8_t* data, std::size_t size, std::uint64_t tets, VertexId vertices,
                                   const CheckpointOrigins& origins, const std::string& what, const CheckpointCut* cut = nullptr);

// The inverse of encode_input_id_table: exactly `count` ids, a permutation of [0, count), and
// nothing after them; throws ptet::Error naming `what` otherwise. With `prefix` below `count`,
// only the first `prefix` ids, each below `count` (what a replay to a coarse level needs; the
// caller's check of the whole table's CRC-32 stands for the rest).
std::vector<std::int32_t> decode_input_id_table(InputIdTable kind, const std::uint8_t* data, std::size_t size,
                                                std::uint64_t count, const std::string& what,
                                                std::uint64_t prefix = std::numeric_limits<std::uint64_t>::max());

}  // namespace ptet::codec
