#pragma once
// VTK grids built from a mesh, for the tests that hand VTK's own writers what they then read.
#include "mesh/tet_mesh.h"

#include <vtkNew.h>
#include <vtkType.h>
#include <vtkUnstructuredGrid.h>

#include <utility>
#include <vector>

namespace ptet::test {

// A grid of the given cells (each a VTK type and its point ids) over the points, as float64.
vtkNew<vtkUnstructuredGrid> grid_of(const std::vector<Vec3>& points, const std::vector<std::pair<int, std::vector<vtkIdType>>>& cells);
// The mesh's points and tets, without its fields.
vtkNew<vtkUnstructuredGrid> grid_of(const TetMesh& mesh);
// The mesh's point and cell fields as float64 arrays of the grid, by name.
void add_fields(vtkUnstructuredGrid* grid, const TetMesh& mesh);

}  // namespace ptet::test
