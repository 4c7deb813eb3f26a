#pragma once
// What each fuzz target feeds to ptet, as plain functions, so that the libFuzzer binaries
// (-DPTET_FUZZ=ON with clang, tools/fuzz/README.md) and the corpus test (tests/fuzz/, every
// build, also under the sanitizers) run the same code on hostile bytes.
//
// A target returns normally when its input is accepted or refused with a ptet::Error, which is
// what hostile input must give. Anything else (a crash, a sanitizer report, another exception,
// a huge allocation) is a bug.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ptet::fuzz {

using Bytes = std::vector<std::uint8_t>;

struct Target {
    std::string name;                                  // fuzz_<name> is its libFuzzer binary
    void (*run)(const std::uint8_t* data, std::size_t size);
    std::vector<Bytes> (*seeds)();                     // valid inputs to start from
};

// Every target: tetgen, off, vtu, vtk, gmsh, medit, meshb, vsplit_chunk, checkpoint, input_id_table,
// archive.
const std::vector<Target>& targets();
const Target& target(const std::string& name);

// TetGen .node, .ele and .face: the input is the .node text, the separator line, the .ele text,
// and, after the separator again, the .face text (without it, no .face).
constexpr const char* kTetgenSeparator = "\n#ptet-fuzz: ele\n";
void read_tetgen(const std::uint8_t* data, std::size_t size);
void read_off(const std::uint8_t* data, std::size_t size);
void read_vtu(const std::uint8_t* data, std::size_t size);
void read_vtk_legacy(const std::uint8_t* data, std::size_t size);
void read_gmsh(const std::uint8_t* data, std::size_t size);
// Medit: the .mesh (.meshb) bytes, the separator, then those of the .sol (.solb) beside it; without
// the separator, the mesh alone.
constexpr const char* kMeditSeparator = "\n#ptet-fuzz: sol\n";
void read_medit(const std::uint8_t* data, std::size_t size);
void read_meshb(const std::uint8_t* data, std::size_t size);
// A vsplit chunk decoded onto the base of a small hierarchy, and its vertex residuals alone. The
// first byte picks the hierarchy (even: endpoint placement, odd: midpoint with a cell field);
// the rest is the chunk.
void decode_vsplit_chunk(const std::uint8_t* data, std::size_t size);
// A checkpoint stream decoded against the same hierarchies (first byte as above).
void decode_checkpoint(const std::uint8_t* data, std::size_t size);
// An input id table (formats 5.1 and 6.0) for the same hierarchies' finest level (first byte as above;
// its bit 1 clear: the tet table, set: the vertex table).
void decode_input_id_table(const std::uint8_t* data, std::size_t size);
// A whole archive file (*.ptet.h5), HDF5's parsing included: opened, summarized, levels chosen
// by tets, ratio and field error, several extracted (cut and replayed, the finest in the input's
// order and in the archive's) and verified.
void read_archive(const std::uint8_t* data, std::size_t size);

}  // namespace ptet::fuzz
