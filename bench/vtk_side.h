#pragma once
// The baseline of the benchmarks: VTK 9.1's vtkUnstructuredGridQuadricDecimation, and VTK's
// XML writer and reader for zlib-compressed VTU files (appended raw binary, UInt64 headers).
#include "mesh/tet_mesh.h"

#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <string>

namespace ptet::bench {

// The mesh as a VTK grid: float64 points, VTK_TETRA cells, every point field (the one named
// `active_scalars`, if not empty, set as the active scalars).
vtkSmartPointer<vtkUnstructuredGrid> to_vtk(const TetMesh& mesh, const std::string& active_scalars = "");

// Back from VTK: points, tetra cells (other cell types are an error), point fields of 1 to 9
// components as float64.
TetMesh from_vtk(vtkUnstructuredGrid* grid);

struct VtkDecimation {
    vtkSmartPointer<vtkUnstructuredGrid> output;
    double ms = 0;
};
// vtkUnstructuredGridQuadricDecimation towards `target_tets` tets, driven by the point field
// `field` (its 4D quadric: x, y, z and that scalar). VTK moves vertices and writes the
// decimated scalar under the name "scalars"; see simplified_from_vtk. Seeds rand() with 1
// first: VTK draws its candidate edges with rand().
VtkDecimation vtk_decimate(vtkUnstructuredGrid* input, const std::string& field, long long target_tets);

// VTK's output as a TetMesh carrying the decimated scalar under the original name `field`.
TetMesh simplified_from_vtk(vtkUnstructuredGrid* output, const std::string& field);

// vtkXMLUnstructuredGridWriter: appended raw binary, zlib, UInt64 headers. Returns the file size.
std::uint64_t write_zlib_vtu(vtkUnstructuredGrid* grid, const std::string& path);
// vtkXMLUnstructuredGridReader, the whole file into memory.
vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path);

}  // namespace ptet::bench
