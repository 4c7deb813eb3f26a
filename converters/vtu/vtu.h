#pragma once
// VTK XML UnstructuredGrid (.vtu): read through VTK's own XML reader (or, for the layout VTK
// and ptet write, without it), written by ptet in the layout VTK's XML writer gives.
#include "converters/converters.h"

namespace ptet::vtu {

// Files of appended raw data in the layout VTK and ptet write are read without VTK
// (vtu_appended.h); everything else, and every refusal, through VTK's reader.
TetMesh read(const std::string& path, const ReadOptions& options);
// VTK's reader alone, whatever the layout (the tests compare the two).
TetMesh read_with_vtk(const std::string& path, const ReadOptions& options);
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

}  // namespace ptet::vtu
