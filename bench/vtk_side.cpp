#include "bench/vtk_side.h"

#include "bench/measure.h"
#include "common/error.h"

#include <vtkCellArray.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGridQuadricDecimation.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cstdlib>
#include <filesystem>

namespace ptet::bench {

vtkSmartPointer<vtkUnstructuredGrid> to_vtk(const TetMesh& mesh, const std::string& active_scalars) {
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkDoubleArray> coords;
    coords->SetNumberOfComponents(3);
    coords->SetNumberOfTuples(static_cast<vtkIdType>(mesh.points.size()));
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        coords->SetTypedTuple(static_cast<vtkIdType>(i), mesh.points[i].data());
    vtkNew<vtkPoints> points;
    points->SetData(coords);
    grid->SetPoints(points);

    vtkNew<vtkIdTypeArray> offsets, connectivity;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(mesh.tets.size() + 1));
    connectivity->SetNumberOfValues(static_cast<vtkIdType>(4 * mesh.tets.size()));
    for (std::size_t t = 0; t <= mesh.tets.size(); ++t) offsets->SetValue(static_cast<vtkIdType>(t), 4 * t);
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
        for (int k = 0; k < 4; ++k) connectivity->SetValue(static_cast<vtkIdType>(4 * t + k), mesh.tets[t][k]);
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    grid->SetCells(VTK_TETRA, cells);

    for (const auto& f : mesh.point_fields) {
        vtkNew<vtkDoubleArray> a;
        a->SetName(f.name.c_str());
        a->SetNumberOfComponents(f.components);
        a->SetNumberOfTuples(static_cast<vtkIdType>(f.tuples()));
        for (std::size_t i = 0; i < f.values.size(); ++i) a->SetValue(static_cast<vtkIdType>(i), f.values[i]);
        grid->GetPointData()->AddArray(a);
        if (f.name == active_scalars) grid->GetPointData()->SetScalars(a);
    }
    return grid;
}

TetMesh from_vtk(vtkUnstructuredGrid* grid) {
    TetMesh mesh;
    const vtkIdType np = grid->GetNumberOfPoints();
    mesh.points.resize(static_cast<std::size_t>(np));
    for (vtkIdType i = 0; i < np; ++i) grid->GetPoint(i, mesh.points[static_cast<std::size_t>(i)].data());
    const vtkIdType nc = grid->GetNumberOfCells();
    mesh.tets.resize(static_cast<std::size_t>(nc));
    vtkNew<vtkIdList> ids;
    for (vtkIdType c = 0; c < nc; ++c) {
        if (grid->GetCellType(c) != VTK_TETRA) throw Error("VTK output: expected only tetra cells, found cell type " +
                                                           std::to_string(grid->GetCellType(c)));
        grid->GetCellPoints(c, ids);
        for (int k = 0; k < 4; ++k) mesh.tets[static_cast<std::size_t>(c)][k] = static_cast<VertexId>(ids->GetId(k));
    }
    vtkPointData* pd = grid->GetPointData();
    for (int a = 0; a < pd->GetNumberOfArrays(); ++a) {
        vtkDataArray* array = pd->GetArray(a);
        if (!array || !array->GetName()) continue;
        const int nc_ = array->GetNumberOfComponents();
        if (nc_ < 1 || nc_ > kMaxFieldComponents || array->GetNumberOfTuples() != np) continue;
        Field f{array->GetName(), nc_, {}};
        f.values.resize(static_cast<std::size_t>(np) * nc_);
        for (vtkIdType i = 0; i < np; ++i)
            for (int k = 0; k < nc_; ++k) f.values[static_cast<std::size_t>(i) * nc_ + k] = array->GetComponent(i, k);
        mesh.point_fields.push_back(std::move(f));
    }
    return mesh;
}

VtkDecimation vtk_decimate(vtkUnstructuredGrid* input, const std::string& field, long long target_tets) {
    std::srand(1);
    vtkNew<vtkUnstructuredGridQuadricDecimation> decimate;
    decimate->SetInputData(input);
    decimate->SetScalarsName(field.c_str());
    decimate->SetNumberOfTetsOutput(static_cast<int>(target_tets));
    VtkDecimation out;
    const Stopwatch clock;
    decimate->Update();
    out.ms = clock.ms();
    out.output = decimate->GetOutput();
    return out;
}

TetMesh simplified_from_vtk(vtkUnstructuredGrid* output, const std::string& field) {
    TetMesh mesh = from_vtk(output);
    for (auto& f : mesh.point_fields)
        if (f.name == "scalars") f.name = field;
    return mesh;
}

std::uint64_t write_zlib_vtu(vtkUnstructuredGrid* grid, const std::string& path) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(grid);
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff();
    writer->SetCompressorTypeToZLib();
    writer->SetHeaderTypeToUInt64();
    writer->SetIdTypeToInt64();
    if (writer->Write() != 1) throw Error(path + ": VTK's writer failed");
    return std::filesystem::file_size(path);
}

vtkSmartPointer<vtkUnstructuredGrid> read_vtu(const std::string& path) {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
    if (!grid || grid->GetNumberOfCells() == 0) throw Error(path + ": VTK's reader returned no cells");
    return grid;
}

}  // namespace ptet::bench
