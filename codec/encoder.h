#pragma once
// Vsplit encoder: turns the splits of a Progressive into independently decodable chunks
// (spec/FORMAT.md, "Vsplit chunk"). Each chunk starts from the mesh the previous chunks
// built; the encoder keeps that mesh in a ReplayState exactly as the decoder does.
#include "codec/decoder.h"
#include "codec/replay.h"

#include <cstdint>
#include <vector>

namespace ptet::codec {

// Bytes of each section of the chunks written so far.
struct SectionBytes {
    std::uint64_t header = 0;
    std::uint64_t section[kSectionCount] = {};
};

// What the encoder asks of the split forest: whether a vertex lies in another's subtree, and
// the child indices down to it. Preorder intervals answer the first at once, and each vertex's
// place among its parent's children makes a path one step per level.
class ForestPaths {
public:
    explicit ForestPaths(const SplitForest& forest);
    bool in_subtree(VertexId root, VertexId x) const { return enter_[root] <= enter_[x] && enter_[x] < leave_[root]; }
    // The child indices leading from `root` down to x, or false if x is not in root's subtree.
    bool path(VertexId root, VertexId x, std::vector<std::uint32_t>& steps) const;

private:
    const SplitForest& forest_;
    std::vector<std::uint32_t> enter_, leave_;  // preorder interval of each vertex
    std::vector<std::uint32_t> child_index_;    // among its parent's children (0 for a base vertex)
};

class ChunkEncoder {
public:
    // `progressive` must outlive the encoder; its values must already lie on the grid of any
    // quantized column of `layout`.
    ChunkEncoder(const Progressive& progressive, StreamLayout layout);
    // paths_ refers to forest_: not to be copied or moved.
    ChunkEncoder(const ChunkEncoder&) = delete;
    ChunkEncoder& operator=(const ChunkEncoder&) = delete;

    // Format 6: sections 4 and 5 left empty, the input's tet and vertex order being the
    // archive's tables instead (spec/FORMAT.md 4.12).
    void leave_input_order_to_tables() { input_order_in_tables_ = true; }

    // Level 0 as the decoder starts from it (input order tracked).
    ReplayState initial_state() const;
    // Level `level` as a replay from level 0 leaves it, made directly from the hierarchy (so
    // that chunks from there on can be encoded apart from the ones before), with room for the
    // replay to go on to level `room_to`.
    ReplayState state_at(std::size_t level, std::size_t room_to) const;
    // Whether `state` shows level `level` as state_at makes it: its tets, values and input ids.
    bool is_state_at(const ReplayState& state, std::size_t level) const;

    // Encodes splits [state.level, end_split) and advances `state` past them.
    // With `volume_delta`, appends per split the change of the total signed volume it makes.
    std::vector<std::uint8_t> encode(ReplayState& state, std::size_t end_split, SectionBytes* bytes = nullptr,
                                     std::vector<VolumeSum>* volume_delta = nullptr) const;

    // The value vertex x shows at `level` (vertex_width doubles).
    void value_at(VertexId x, std::size_t level, double* out) const;
    const StreamLayout& layout() const { return layout_; }

private:
    VertexId resolve(VertexId w, VertexId vertices) const;

    const Progressive& p_;
    StreamLayout layout_;
    std::size_t vertex_width_ = 0, cell_width_ = 0;
    bool input_order_in_tables_ = false;
    SplitForest forest_;  // of every split
    ForestPaths paths_;
};

// The layout of `progressive` with every column lossless, and what one chunk holding all of its
// splits must declare: the fixtures of the decoder's tests and fuzz targets.
StreamLayout lossless_layout(const Progressive& progressive);
ChunkExpect whole_stream_expect(const Progressive& progressive);

// The end of the batch that starts at split `first` (spec/FORMAT.md 4.3): the longest run of
// splits from it, before `end`, whose parents increase and all exist at its first split
// (batch_collapses() orders each layer so).
std::size_t batch_end(const std::vector<VertexId>& split_parent, VertexId base_vertices, std::size_t first,
                      std::size_t end);

// A checkpoint: the tets of one level (corners < vertices) as a compact byte stream.
// Checkpoint 3: corners may name their origins, in static prefix codes; the decoder must be
// given the same `origins`.
// Checkpoint 3 comes in blocks of `block_tets` tets (> 0) that decode on their own. `threads`:
// 1 or 2 to do it on that many, 0 for two when the checkpoint is big (the bytes are the same).
std::vector<std::uint8_t> encode_checkpoint(const std::vector<Tet>& tets, VertexId vertices,
                                            const CheckpointOrigins& origins = {}, std::size_t block_tets = kCheckpoint3BlockTets,
                                            unsigned threads = 0);

// An input id table: input_tet[t] for every tet t of the finest level (or input_vertex[x] for
// every vertex x), packed at bits_for(count) bits each, so that the finest level's input order
// needs no replay.
std::vector<std::uint8_t> encode_input_id_table(InputIdTable kind, const std::vector<std::int32_t>& ids);

}  // namespace ptet::codec
