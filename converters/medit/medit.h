#pragma once
// Medit files, the Gamma Mesh Format of libMeshb (INRIA): `.mesh` (ASCII) and `.meshb` (binary),
// as MMG, TetGen (-g), Gmsh and FreeFEM write them, with the solution fields in a `.sol` (`.solb`)
// file of the same name beside the mesh.
//
// What is kept: the vertices, the tetrahedra, the vertex and tet references (as the point field
// and cell field "medit:ref", meshio's name; left out when all are 0), and the solutions of the
// file beside it at vertices (point fields) and at tetrahedra (cell fields). Written .sol files
// name their fields in a "# ptet point fields:" comment, so that names survive; without it the
// fields are sol0, sol1, ... (tet_sol0, ...) in the order the solution types come.
#include "converters/converters.h"

namespace ptet::medit {

TetMesh read(const std::string& path, const ReadOptions& options);
WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options);

// Whether a path names a binary file: .meshb or .solb (its extension ends in 'b').
bool is_binary_path(const std::string& path);
// The solution file that goes with a mesh path: X.mesh -> X.sol, X.meshb -> X.solb.
std::string solution_path(const std::string& mesh_path);

}  // namespace ptet::medit
