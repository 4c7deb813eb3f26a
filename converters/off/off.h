#pragma once
// OFF files: the tetrahedral OFF of unstructured volume renderers, and Geomview's surface
// OFF (written for --surface; refused on reading with a hint to tetrahedralize it).
#include "converters/converters.h"

namespace ptet::off {

TetMesh read(const std::string& path, const ReadOptions& options);
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

}  // namespace ptet::off
