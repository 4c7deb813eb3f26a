#pragma once
// VTK XML UnstructuredGrid (.vtu): read through VTK's own XML reader, written by ptet in the
// layout VTK's XML writer gives (vtu_writer.cpp).
#include "converters/converters.h"

namespace ptet::vtu {

TetMesh read(const std::string& path, const ReadOptions& options);
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

}  // namespace ptet::vtu
