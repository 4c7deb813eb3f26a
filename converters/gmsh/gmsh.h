#pragma once
// Gmsh MSH files (.msh), versions 2.2 and 4.1, ASCII or binary (Gmsh reference manual, section
// "MSH file format"): the mesher's own output, read without a conversion first.
#include "converters/converters.h"

namespace ptet::gmsh {

TetMesh read(const std::string& path, const ReadOptions& options);
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

}  // namespace ptet::gmsh
