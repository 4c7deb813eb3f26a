#pragma once
// Legacy VTK files (.vtk), the format most CFD codes and converters still write ("VTK User's
// Guide", 11th edition, section 19.3, and the 5.1 cell layout of VTK 9's vtkDataWriter): an
// unstructured grid of tets with its point and cell data, ASCII or big-endian binary.
#include "converters/converters.h"

namespace ptet::vtk_legacy {

TetMesh read(const std::string& path, const ReadOptions& options);
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

}  // namespace ptet::vtk_legacy
