#pragma once
// Pieces of the archive layout (spec/FORMAT.md) that the writer and the reader share.
#include "codec/replay.h"
#include "mesh/tet_mesh.h"

#include <string>
#include <vector>

namespace ptet::archive_layout {

// Columns of /ptet/vsplits/chunks (int64, one row per chunk).
enum ChunkColumn { kByteOffset, kByteSize, kCrc32, kFirstSplit, kSplits, kFirstTet, kTets, kChunkColumns };

struct FieldShape {
    std::string name;
    int components = 1;
    std::vector<FieldLabel> labels = {};  // names of values (/ptet/*_fields/<i>/labels)
};

// The mesh a replay state holds at its level, fields named and shaped as given.
TetMesh mesh_from_state(const codec::ReplayState& state, const std::vector<FieldShape>& point_fields,
                        const std::vector<FieldShape>& cell_fields);
// The same, moving the tets out of the state instead of copying them (the rest of it stays).
TetMesh take_mesh_from_state(codec::ReplayState& state, const std::vector<FieldShape>& point_fields,
                             const std::vector<FieldShape>& cell_fields);

// Level `level` (at most the state's) from a replay state at a finer level (spec/FORMAT.md 5, the
// cut): the first tets with each corner's ancestor at that level, the first vertices with the
// values they show there (with `coarse_values`, midpoint-like placements: the coarse value of
// their earliest split at or after the level).
TetMesh coarser_mesh_from_state(const codec::ReplayState& state, std::size_t level, bool coarse_values,
                                const std::vector<FieldShape>& point_fields, const std::vector<FieldShape>& cell_fields);

std::uint32_t crc32_of(const std::uint8_t* data, std::size_t size);

}  // namespace ptet::archive_layout
