#pragma once
// TetGen's .node / .ele / .face files (TetGen manual, version 1.6, section 5.2 "File formats":
// 5.2.1 .node, 5.2.4 .ele, 5.2.3 .face).
#include "converters/converters.h"

namespace ptet::tetgen {

// Reads the pair BASE.node + BASE.ele, given either name, and BASE.face (the tagged triangles)
// if there is one.
TetMesh read(const std::string& path, const ReadOptions& options);
// Writes BASE.node, BASE.ele and BASE.face (the tagged triangles, else the boundary, outward),
// given BASE.node or BASE.ele.
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

// The comment line (after '#') the writer puts first in the .face of a mesh without tagged
// triangles: its faces are the boundary the writer derived, which the reader leaves out.
inline constexpr const char* kDerivedBoundaryComment = "ptet: the boundary, outward (the mesh has no tagged triangles)";

}  // namespace ptet::tetgen
