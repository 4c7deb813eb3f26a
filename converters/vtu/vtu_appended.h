#pragma once
// The VTU files VTK's XML writer and ptet write by default (one Piece, every DataArray appended
// raw, zlib-compressed or not, little-endian, UInt32 or UInt64 headers), read without VTK: the
// blocks inflated by libdeflate on two threads straight into the mesh's arrays. Anything else
// in the file, and anything wrong with it, is left to VTK's reader (vtu_reader.cpp), which
// reads every encoding and words every refusal; both give the same mesh (converters/FORMATS.md
// names the one leniency: a block zlib refuses whose Adler-32 and data hold).
#include "converters/converters.h"

#include <cstdint>
#include <optional>

namespace ptet::vtu {

// The most bytes a deflate stream can give per byte of it (RFC 1951: a 258-byte match takes two
// bits at the least): a block claiming more is damaged. Both VTU readers bound claims by it.
constexpr std::uint64_t kDeflateMaxRatio = 1032;

// A whole number with spaces around it (VTK pads its numbers), or false; one too large for 64
// bits gives UINT64_MAX, which every caller's bound refuses.
bool parse_whole_number(const std::string& text, std::uint64_t& out);

// The mesh, or nothing when the file is not of that layout or not exactly well-formed. Only
// linear tets are read here (no ReadOptions apply): any other cell is VTK's path's to skip,
// linearize or refuse.
std::optional<TetMesh> read_appended(const std::string& path);

}  // namespace ptet::vtu
