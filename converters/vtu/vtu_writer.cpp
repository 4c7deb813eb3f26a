// VTU writer through VTK's vtkXMLUnstructuredGridWriter ("VTK File Formats", XML section):
// appended raw binary data compressed with zlib, UInt64 headers and Int64 ids; points, every
// point and cell field as Float64 arrays; cells as VTK_TETRA in the mesh's order and corner
// order. Written under a temporary name and renamed, so a failure leaves nothing.
#include "converters/vtu/vtu.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "converters/vtu/vtk_messages.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>

namespace ptet::vtu {

namespace {

vtkNew<vtkDoubleArray> to_vtk(const Field& field) {
    vtkNew<vtkDoubleArray> array;
    array->SetName(field.name.c_str());
    array->SetNumberOfComponents(field.components);
    array->SetNumberOfTuples(static_cast<vtkIdType>(field.tuples()));
    std::copy(field.values.begin(), field.values.end(), array->GetPointer(0));
    return array;
}

}  // namespace

WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options) {
    if (options.surface) fail(path, "", "expected a volume format for --surface, found VTU (use .off)");
    vtkNew<vtkUnstructuredGrid> grid;

    vtkNew<vtkDoubleArray> coordinates;
    coordinates->SetNumberOfComponents(3);
    coordinates->SetNumberOfTuples(static_cast<vtkIdType>(mesh.points.size()));
    for (std::size_t i = 0; i < mesh.points.size(); ++i) coordinates->SetTypedTuple(i, mesh.points[i].data());
    vtkNew<vtkPoints> points;
    points->SetData(coordinates);
    grid->SetPoints(points);

    vtkNew<vtkIdTypeArray> offsets, connectivity;
    offsets->SetNumberOfValues(static_cast<vtkIdType>(mesh.tets.size() + 1));
    connectivity->SetNumberOfValues(static_cast<vtkIdType>(4 * mesh.tets.size()));
    for (std::size_t t = 0; t <= mesh.tets.size(); ++t) offsets->SetValue(t, static_cast<vtkIdType>(4 * t));
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
        for (int k = 0; k < 4; ++k) connectivity->SetValue(4 * t + k, mesh.tets[t][k]);
    vtkNew<vtkCellArray> cells;
    cells->SetData(offsets, connectivity);
    grid->SetCells(VTK_TETRA, cells);

    for (const auto& f : mesh.point_fields) grid->GetPointData()->AddArray(to_vtk(f));
    for (const auto& f : mesh.cell_fields) grid->GetCellData()->AddArray(to_vtk(f));

    AtomicFile file(path);
    {
        VtkMessageCapture messages;
        vtkNew<vtkXMLUnstructuredGridWriter> writer;
        messages.observe(writer);
        writer->SetFileName(file.temp_path().c_str());
        writer->SetInputData(grid);
        writer->SetDataModeToAppended();
        writer->EncodeAppendedDataOff();  // raw binary, not base64
        writer->SetCompressorTypeToZLib();
        writer->SetHeaderTypeToUInt64();
        writer->SetIdTypeToInt64();
        const int ok = writer->Write();
        if (!ok || messages.has_errors()) {
            fail(path, "", "VTK cannot write it: " + (messages.has_errors() ? messages.first_error() : "unknown error"));
        }
    }
    file.commit();
    return WriteResult{{path}, {}};
}

}  // namespace ptet::vtu
