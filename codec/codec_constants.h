#pragma once
// Numbers the vsplit encoder and decoder share. They are on the wire: never change one;
// add new ones instead (spec/FORMAT.md, "Vsplit chunk").
#include <cstddef>
#include <cstdint>

namespace ptet::codec {

// A chunk starts with these four bytes, then the stream version.
constexpr std::uint8_t kChunkMagic[4] = {'P', 'T', 'V', 'S'};
// The writer writes stream 5; the reader reads 1 (values as deflated byte planes, input ids as
// differences), 2 (values range coded, input ids as ranks among the free ones), 3 (as 2, the
// value differences shifted right by the trailing zero bits they share), 4 (as 3, split
// vertices coded in batches, and what only keeps the input's order in sections of its own) and
// 5 (as 4, the low bits of the values and ranks raw, after the range-coded part of their
// sections), and refuses any other major version. A reader of minor m reads every minor <= m of its majors the
// same way.
constexpr std::uint8_t kStreamMajor = 5;
constexpr std::uint8_t kStreamMinor = 0;
constexpr std::uint8_t kFirstStreamMajor = 1;

// A checkpoint (the tets of one level) starts with these four bytes, then its version.
constexpr std::uint8_t kCheckpointMagic[4] = {'P', 'T', 'C', 'P'};
// The writer writes checkpoint 3 (as 2, in static prefix codes and raw bits, to decode fast);
// the reader reads 1 (repeats and vertex ids), 2 (corners may name the tet's origin) and 3.
constexpr std::uint8_t kCheckpointMajor = 3;
constexpr std::uint8_t kCheckpointMinor = 0;
constexpr std::uint8_t kFirstCheckpointMajor = 1;
// A checkpoint corner names one of the corners of the two tets before it (0..7), a new vertex
// (8), or, checkpoint 2 only, one of the tet's two origin vertices (9, 10).
constexpr int kCheckpointRepeats = 8;
constexpr int kCheckpointOrigin = 9;
// Checkpoint 3: symbols 0..8 as above; 9 + 4 o + d names origin o (0, 1) and a path d steps
// down the split forest (d = 3: 3 or more, the rest through the depth code). The depth and child
// codes take 0..30 as they are; 31 is followed by the value in 32 raw bits.
constexpr int kCheckpoint3Symbols = 17;
constexpr int kCheckpoint3Depths = 3;       // depths coded in the corner symbol itself
constexpr int kCheckpoint3Counts = 32;      // alphabet of the depth and child codes
constexpr int kCheckpoint3Escape = 31;
constexpr int kCheckpoint3CornerCodes = 8;  // base tets' four corner positions, then the others'
// The writer's default checkpoint 3 blocks (of tets that decode on their own, so on several threads).
constexpr std::size_t kCheckpoint3BlockTets = 4096;

// The input id tables (spec/FORMAT.md 4.12): every tet's or vertex's input id, packed at a
// fixed width.
enum class InputIdTable { tets, vertices };
constexpr std::uint8_t kInputTetTableMagic[4] = {'P', 'T', 'I', 'T'};
constexpr std::uint8_t kInputVertexTableMagic[4] = {'P', 'T', 'I', 'V'};
constexpr std::uint8_t kInputIdTableMajor = 1;
constexpr std::uint8_t kInputIdTableMinor = 0;

// Sections of a chunk, in stream order. Each is a varint byte length and that many bytes.
enum class Section : int {
    heads = 0,          // range coded: per split the parent u, the tets it re-creates (streams 1-3: v's input id)
    vertex_values = 1,  // the new vertex's value (and u's, midpoint): stream 1 deflated byte planes, 2 range coded
    topology = 2,       // range coded: moved tets, re-created tets (streams 1-3: their order and corner order)
    cell_values = 3,    // cell-field values of the re-created tets, coded as section 1
    input_order = 4,    // range coded: input ids of the re-created tets
    vertex_order = 5,   // stream 4, range coded: v's input id
    tet_order = 6,      // stream 4, range coded: the order and corner order of the re-created tets
};
constexpr int kSectionCount = 7;  // streams 4 and 5; streams 1 to 3 have the first five
constexpr int section_count(int stream_major) { return stream_major >= 4 ? 7 : 5; }
// Sections 0 and 2 of stream 4 are the connectivity alone; in streams 1 to 3 they also hold
// what sections 5 and 6 hold in stream 4.
constexpr int kBatchedStreamMajor = 4;
// Stream 5: sections 1, 3, 4 and 5 are a varint length, that many range-coded bytes, then the raw
// bits of their UInt values (spec/FORMAT.md 4.1).
constexpr int kTwoPartStreamMajor = 5;

// Value columns are coded either as float64 bit patterns or as integers on a uniform grid.
enum class ValueCoding : std::uint8_t {
    lossless = 0,   // key = the IEEE-754 bit pattern read as int64
    quantized = 1,  // key = round((x - origin) / step); the value read back is origin + key * step
};

// Stream 3 value sections start with one shift per model, as this many direct bits.
constexpr int kValueShiftBits = 6;

// Contexts of the topology models.
constexpr int kMovedContexts = 10;      // 9 neighbour-count classes + one for a star's first tet
constexpr int kCandidateClasses = 3;    // cut edge, moved-only boundary edge, kept-only boundary edge
constexpr int kOrientContexts = 3;      // orientation sign of the canonical corner order: -, 0, +
constexpr int kPermutationContexts = 8; // Lehmer digits, by min(remaining - 1, 7)

// Limits checked before allocating, so a hostile stream cannot ask for unbounded memory.
constexpr std::uint64_t kMaxTetsPerSplit = 1u << 20;
constexpr std::size_t kMaxStarTets = std::size_t(1) << 21;  // tets around one vertex
constexpr std::uint64_t kMaxSectionBytes = std::uint64_t(1) << 31;

}  // namespace ptet::codec
