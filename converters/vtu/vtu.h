#pragma once
// VTK XML UnstructuredGrid (.vtu) through VTK's own XML reader and writer.
#include "converters/converters.h"

namespace ptet::vtu {

TetMesh read(const std::string& path, const ReadOptions& options);
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

}  // namespace ptet::vtu
