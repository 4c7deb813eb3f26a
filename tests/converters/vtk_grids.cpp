#include "tests/converters/vtk_grids.h"

#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

namespace ptet::test {

vtkNew<vtkUnstructuredGrid> grid_of(const std::vector<Vec3>& points, const std::vector<std::pair<int, std::vector<vtkIdType>>>& cells) {
    vtkNew<vtkUnstructuredGrid> grid;
    vtkNew<vtkPoints> vtk_points;
    vtk_points->SetDataTypeToDouble();
    for (const auto& p : points) vtk_points->InsertNextPoint(p.data());
    grid->SetPoints(vtk_points);
    grid->Allocate(static_cast<vtkIdType>(cells.size()));
    for (const auto& [type, ids] : cells) grid->InsertNextCell(type, static_cast<vtkIdType>(ids.size()), ids.data());
    return grid;
}

vtkNew<vtkUnstructuredGrid> grid_of(const TetMesh& mesh) {
    std::vector<std::pair<int, std::vector<vtkIdType>>> cells;
    for (const auto& t : mesh.tets) cells.push_back({VTK_TETRA, {t[0], t[1], t[2], t[3]}});
    return grid_of(mesh.points, cells);
}

void add_fields(vtkUnstructuredGrid* grid, const TetMesh& mesh) {
    const auto add = [](vtkDataSetAttributes* data, const Field& f) {
        vtkNew<vtkDoubleArray> a;
        a->SetName(f.name.c_str());
        a->SetNumberOfComponents(f.components);
        for (double v : f.values) a->InsertNextValue(v);
        data->AddArray(a);
    };
    for (const auto& f : mesh.point_fields) add(grid->GetPointData(), f);
    for (const auto& f : mesh.cell_fields) add(grid->GetCellData(), f);
}

}  // namespace ptet::test
