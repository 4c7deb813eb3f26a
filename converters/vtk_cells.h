#pragma once
// What the two VTK formats (.vtu, legacy .vtk) do with each VTK cell type: linear tets are read,
// quadratic tets keep their corners with --linearize, cells of dimension 0..2 (the boundary and
// edge annotations Medit and Gmsh meshes carry) are skipped with a note, other volume cells are
// refused naming their type.
#include "converters/converters.h"

#include <cstddef>
#include <map>
#include <string>

namespace ptet::vtk_cells {

std::string type_name(int type);  // VTK's class name, or "unknown"
bool lower_dimensional(int type);
bool kept(int type, const ReadOptions& options);  // VTK_TETRA, or VTK_QUADRATIC_TETRA with linearize
int point_ids(int type);                          // of a kept type: 4 or 10

// Counts of the cells of each type that were skipped or refused, then what follows of them:
// refused ones fail naming `place`, skipped ones become a note.
struct TypeCounts {
    std::map<int, std::size_t> refused, skipped;
    void add(int type, const ReadOptions& options);
    void report(const std::string& path, const std::string& place, const ReadOptions& options) const;
};

}  // namespace ptet::vtk_cells
