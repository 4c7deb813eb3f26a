#pragma once
// Pieces of the archive layout (spec/FORMAT.md) that the writer and the reader share.
#include "codec/encoder.h"
#include "codec/replay.h"
#include "mesh/tet_mesh.h"

#include <optional>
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
// /ptet/triangles@crc32 (spec/FORMAT.md 3.4): the CRC-32 of the corners, then the tags, as
// little-endian int32 (and with no tags, that of a checkpoint's vertices of the corners).
std::uint32_t triangles_crc32(const std::vector<std::int32_t>& corners, const std::vector<std::int32_t>& tags);
// The distinct corners of tagged triangles in the order they first appear (triangle by triangle,
// each in its corner order), and each corner's index among them, three a triangle: the order of
// /ptet/triangles/checkpoint_<i>/vertices and /ptet/triangles/finest/vertices (spec/FORMAT.md 3.4).
struct TriangleCorners {
    std::vector<VertexId> vertices;
    std::vector<std::uint32_t> index;
};
TriangleCorners distinct_corners(const TaggedTriangles& triangles);
// The archive id of every input vertex id: the inverse of `input_vertex` (archive id -> input
// id), or nothing if it is no permutation of [0, its size).
std::optional<std::vector<VertexId>> archive_vertex_ids(const std::vector<VertexId>& input_vertex);
// The vertex at each of `levels` of every distinct corner of the hierarchy's input triangles, in
// that order: what the writer stores for each checkpoint (and the finest level, its archive ids)
// and `ptet verify` recomputes.
std::vector<std::vector<VertexId>> triangle_vertices_at(const Progressive& p, const std::vector<std::size_t>& levels);

// The level index's columns that follow from the hierarchy and the chunk table (spec/FORMAT.md
// 6), as the writer stores them and `ptet verify` recomputes them: per level its vertex count,
// chunk, split in that chunk and the chunk's byte offset, and per point field the collapse error
// bound (field-major, F x (K + 1)). `chunk_offsets`: each chunk's byte offset.
struct DerivedLevelIndex {
    std::vector<std::int64_t> vertices, chunk, split_in_chunk, byte_offset;
    std::vector<float> field_error;
};
DerivedLevelIndex derived_level_index(const Progressive& p, const codec::ChunkEncoder& encoder, std::size_t splits_per_chunk,
                                      const std::vector<std::int64_t>& chunk_offsets);

// Every level's total signed volume from level 0's and each split's change of it, accumulated
// split by split (spec/FORMAT.md 6).
std::vector<double> accumulated_volumes(double level0_volume, const std::vector<codec::VolumeSum>& split_changes);
// The level index's volume_change column from every level's total signed volume.
std::vector<float> volume_change_column(const std::vector<double>& volumes);
// The total signed volume of every level of an endpoint-placement hierarchy (vertex rows never
// change), from each tet's life: from its birth to the finest level its corners are the
// ancestors of its finest ones, which change only where a corner's ancestor was created, and it
// keeps one volume between two such levels. Volumes are summed into a difference array over
// the levels, so the whole costs about one tet volume per (tet, ancestor) instead of a replay.
// `magnitude`: the sum of the absolute volumes added.
std::vector<double> endpoint_level_volumes(const Progressive& p, double& magnitude);
// Each split's change of the total signed volume as the writer sums it while it encodes `p`
// (ChunkEncoder::encode), the chunks encoded again and their bytes dropped; two runs at once
// when there are two chunks or more. What `ptet verify` checks volume_change with.
std::vector<codec::VolumeSum> split_volume_changes(const Progressive& p, const codec::ChunkEncoder& encoder, std::size_t splits_per_chunk);

}  // namespace ptet::archive_layout
