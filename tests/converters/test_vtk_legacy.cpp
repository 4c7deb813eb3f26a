// Legacy VTK files: files other programs wrote, VTK's own legacy writer and reader as
// independent clients in every encoding and version, bit-exact round trips, and bad input.
#include "common/error.h"
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"
#include "tests/converters/vtk_grids.h"

#include <catch2/catch.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkUnstructuredGridWriter.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace ptet;
using ptet::test::ScratchDir;
using ptet::test::add_fields;
using ptet::test::grid_of;

namespace {

void write_with_vtk(vtkUnstructuredGrid* grid, const std::string& path, bool binary, int version) {
    vtkNew<vtkUnstructuredGridWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(grid);
    if (binary) writer->SetFileTypeToBinary(); else writer->SetFileTypeToASCII();
    writer->SetFileVersion(version);
    REQUIRE(writer->Write() == 1);
}

// A small mesh with a field of every shape VTK's keywords give: the active scalars (SCALARS),
// vectors (VECTORS), normals (NORMALS), tensors (TENSORS), and plain arrays (FIELD).
TetMesh mesh_for_vtk_keywords() {
    TetMesh m = test::cube_of_tets(1);
    const std::size_t n = m.points.size(), t = m.tets.size();
    const auto field = [](const std::string& name, int components, std::size_t rows, double scale) {
        Field f{name, components, {}};
        for (std::size_t i = 0; i < rows * static_cast<std::size_t>(components); ++i) f.values.push_back(scale * static_cast<double>(i) + 0.1);
        return f;
    };
    m.point_fields = {field("pressure", 1, n, 1.5), field("velocity", 3, n, -0.25), field("normal", 3, n, 0.5),
                      field("stress", 9, n, 1.0 / 3), field("two parts", 2, n, 1e-300)};
    m.cell_fields = {field("density", 1, t, 7.0), field("flux", 3, t, 1e10)};
    return m;
}

vtkNew<vtkUnstructuredGrid> grid_with_attributes(const TetMesh& m) {
    vtkNew<vtkUnstructuredGrid> grid = grid_of(m);
    add_fields(grid, m);
    grid->GetPointData()->SetActiveScalars("pressure");
    grid->GetPointData()->SetActiveVectors("velocity");
    grid->GetPointData()->SetActiveNormals("normal");
    grid->GetPointData()->SetActiveTensors("stress");
    grid->GetCellData()->SetActiveScalars("density");
    grid->GetCellData()->SetActiveVectors("flux");
    return grid;
}

// Whether the mesh VTK reads from `path` is `mesh` exactly.
void check_vtk_reads(const std::string& path, const TetMesh& mesh) {
    vtkNew<vtkUnstructuredGridReader> reader;
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkUnstructuredGrid* grid = reader->GetOutput();
    REQUIRE(grid != nullptr);
    REQUIRE(grid->GetNumberOfPoints() == static_cast<vtkIdType>(mesh.points.size()));
    REQUIRE(grid->GetNumberOfCells() == static_cast<vtkIdType>(mesh.tets.size()));
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        double p[3];
        grid->GetPoint(static_cast<vtkIdType>(i), p);
        CHECK((p[0] == mesh.points[i][0] && p[1] == mesh.points[i][1] && p[2] == mesh.points[i][2]));
    }
    for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
        CHECK(grid->GetCellType(static_cast<vtkIdType>(c)) == VTK_TETRA);
        vtkNew<vtkIdList> ids;
        grid->GetCellPoints(static_cast<vtkIdType>(c), ids);
        REQUIRE(ids->GetNumberOfIds() == 4);
        for (int k = 0; k < 4; ++k) CHECK(ids->GetId(k) == mesh.tets[c][k]);
    }
    const auto check_fields = [](vtkDataSetAttributes* data, const std::vector<Field>& fields) {
        REQUIRE(data->GetNumberOfArrays() == static_cast<int>(fields.size()));
        for (const Field& f : fields) {
            INFO("array " << f.name);
            vtkDataArray* a = data->GetArray(f.name.c_str());
            REQUIRE(a != nullptr);
            REQUIRE(a->GetNumberOfComponents() == f.components);
            for (std::size_t i = 0; i < f.values.size(); ++i) {
                const double x = a->GetComponent(static_cast<vtkIdType>(i) / f.components, static_cast<int>(i) % f.components);
                const double y = f.values[i];
                CHECK((std::memcmp(&x, &y, sizeof x) == 0 || (std::isnan(x) && std::isnan(y))));
            }
        }
    };
    check_fields(grid->GetPointData(), mesh.point_fields);
    check_fields(grid->GetCellData(), mesh.cell_fields);
}

std::string legacy_head(const std::string& encoding = "ASCII", const std::string& version = "4.2") {
    return "# vtk DataFile Version " + version + "\ntitle\n" + encoding + "\nDATASET UNSTRUCTURED_GRID\n";
}

// One tet over four points, ASCII; `extra` appended.
std::string one_tet(const std::string& extra = "") {
    return legacy_head() + "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\nCELLS 1 5\n4 0 1 2 3\nCELL_TYPES 1\n10\n" + extra;
}

}  // namespace

TEST_CASE("legacy VTK files other programs wrote read as their VTU versions", "[converters][vtk]") {
    for (const auto& [vtk, vtu] : {std::pair<const char*, const char*>{"legacy/post.vtk", "post.vtu"},
                                   {"legacy/CylinderLinear.vtk", "cylinder.vtu"},
                                   {"legacy/cube.vtk", "cube.vtu"}}) {
        INFO(vtk);
        std::vector<std::string> notes;
        const TetMesh legacy = test::read_noting(test::data_path(vtk), notes);
        CHECK(first_difference(legacy, read_mesh(test::data_path(vtu))) == "");
        // cube.vtk carries its boundary triangles and edges as cells too.
        CHECK(notes.size() == (std::string(vtk) == "legacy/cube.vtk" ? 1u : 0u));
    }
}

TEST_CASE("VTK's legacy writer's files read back: binary and ASCII, versions 4.2 and 5.1", "[converters][vtk]") {
    const TetMesh mesh = mesh_for_vtk_keywords();
    const auto grid = grid_with_attributes(mesh);
    ScratchDir dir("vtk-legacy");
    for (const bool binary : {true, false}) {
        for (const int version : {vtkUnstructuredGridWriter::VTK_LEGACY_READER_VERSION_4_2,
                                  vtkUnstructuredGridWriter::VTK_LEGACY_READER_VERSION_5_1}) {
            INFO((binary ? "binary" : "ASCII") << ", version " << version);
            const std::string path = dir.file("m" + std::to_string(binary) + std::to_string(version) + ".vtk");
            write_with_vtk(grid, path, binary, version);
            const std::string text = test::read_text(path);
            CHECK(text.find("SCALARS") != std::string::npos);  // the keywords are all there
            CHECK(text.find("VECTORS") != std::string::npos);
            CHECK(text.find("NORMALS") != std::string::npos);
            CHECK(text.find("TENSORS") != std::string::npos);
            CHECK(text.find("FIELD") != std::string::npos);
            CHECK((version == vtkUnstructuredGridWriter::VTK_LEGACY_READER_VERSION_5_1) == (text.find("OFFSETS") != std::string::npos));
            const TetMesh back = read_mesh(path);
            CHECK(back.points == mesh.points);
            CHECK(back.tets == mesh.tets);
            REQUIRE(back.point_fields.size() == mesh.point_fields.size());
            REQUIRE(back.cell_fields.size() == mesh.cell_fields.size());
            // Array order follows VTK's keywords (SCALARS, VECTORS, ... then FIELD): by name.
            const auto check = [&](const std::vector<Field>& got, const std::vector<Field>& want) {
                for (const Field& w : want) {
                    INFO("field " << w.name);
                    const auto g = std::find_if(got.begin(), got.end(), [&](const Field& f) { return f.name == w.name; });
                    REQUIRE(g != got.end());
                    CHECK(g->components == w.components);
                    REQUIRE(g->values.size() == w.values.size());
                    for (std::size_t i = 0; i < w.values.size(); ++i) {
                        // VTK's ASCII prints doubles with 11 significant digits.
                        if (binary) {
                            CHECK(g->values[i] == w.values[i]);
                        } else {
                            CHECK(g->values[i] == Approx(w.values[i]).epsilon(1e-10));
                        }
                    }
                }
            };
            check(back.point_fields, mesh.point_fields);
            check(back.cell_fields, mesh.cell_fields);
        }
    }
}

TEST_CASE("legacy VTK arrays of any numeric type become float64 fields, and other cells are skipped or refused", "[converters][vtk]") {
    TetMesh mesh = test::cube_of_tets(1);
    vtkNew<vtkUnstructuredGrid> grid = grid_of(mesh);  // its tets only, the fields below
    // Two boundary triangles after the tets, with cell data rows that must be dropped.
    const vtkIdType tri[3] = {0, 1, 2};
    grid->InsertNextCell(VTK_TRIANGLE, 3, tri);
    grid->InsertNextCell(VTK_TRIANGLE, 3, tri);
    vtkNew<vtkIntArray> ints;
    ints->SetName("material");
    vtkNew<vtkFloatArray> floats;
    floats->SetName("f32");
    floats->SetNumberOfComponents(2);
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
        ints->InsertNextValue(static_cast<int>(c) - 3);
        floats->InsertNextTuple2(0.5 * static_cast<double>(c), -1.0f / 3);
    }
    grid->GetCellData()->AddArray(ints);
    grid->GetCellData()->AddArray(floats);
    vtkNew<vtkUnsignedCharArray> bytes;
    bytes->SetName("flags");
    for (std::size_t i = 0; i < mesh.points.size(); ++i) bytes->InsertNextValue(static_cast<unsigned char>(250 + i % 6));
    grid->GetPointData()->AddArray(bytes);
    ScratchDir dir("vtk-types");
    for (const bool binary : {true, false}) {
        INFO((binary ? "binary" : "ASCII"));
        const std::string path = dir.file(binary ? "b.vtk" : "a.vtk");
        write_with_vtk(grid, path, binary, vtkUnstructuredGridWriter::VTK_LEGACY_READER_VERSION_5_1);
        std::vector<std::string> notes;
        const TetMesh back = test::read_noting(path, notes);
        CHECK(back.tets == mesh.tets);
        REQUIRE(notes.size() == 1);
        CHECK(notes[0].find("2 vtkTriangle") != std::string::npos);
        REQUIRE(back.cell_fields.size() == 2);
        REQUIRE(back.cell_fields[0].values.size() == mesh.tets.size());
        for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
            CHECK(back.cell_fields[0].values[c] == static_cast<double>(c) - 3);
            CHECK(back.cell_fields[1].values[2 * c] == 0.5 * static_cast<double>(c));
            // VTK's ASCII prints a float with 6 significant digits.
            CHECK(back.cell_fields[1].values[2 * c + 1] == Approx(-1.0 / 3).epsilon(binary ? 1e-7 : 1e-5));
            if (binary) CHECK(back.cell_fields[1].values[2 * c + 1] == static_cast<double>(-1.0f / 3));
        }
        REQUIRE(back.point_fields.size() == 1);
        for (std::size_t i = 0; i < mesh.points.size(); ++i) CHECK(back.point_fields[0].values[i] == 250 + static_cast<double>(i % 6));
    }
    // A hexahedron is refused by type and count.
    const vtkIdType hex[8] = {0, 1, 2, 3, 4, 5, 6, 7};
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, hex);
    grid->GetCellData()->Initialize();
    write_with_vtk(grid, dir.file("hex.vtk"), true, vtkUnstructuredGridWriter::VTK_LEGACY_READER_VERSION_4_2);
    CHECK_THROWS_WITH(read_mesh(dir.file("hex.vtk")), Catch::Contains("hex.vtk: CELL_TYPES: expected only linear tetrahedra") &&
                                                          Catch::Contains("1 cells of VTK type 12 (vtkHexahedron)"));
}

TEST_CASE("ptet's legacy VTK files read back bit for bit, and VTK reads them", "[converters][vtk]") {
    TetMesh mesh = test::mesh_with_all_kinds_of_fields(2);
    mesh.point_fields[0].name = "with space and %20 and \xc3\xa9";
    ScratchDir dir("vtk-ptet");
    write_mesh(dir.file("m.vtk"), mesh);
    CHECK(test::read_text(dir.file("m.vtk")).rfind("# vtk DataFile Version 4.2\n", 0) == 0);
    CHECK(first_difference(read_mesh(dir.file("m.vtk")), mesh) == "");
    check_vtk_reads(dir.file("m.vtk"), mesh);
    // Deterministic, and only the file is left.
    write_mesh(dir.file("n.vtk"), mesh);
    CHECK(test::read_text(dir.file("m.vtk")) == test::read_text(dir.file("n.vtk")));
    CHECK(dir.files() == std::vector<std::string>{"m.vtk", "n.vtk"});
}

TEST_CASE("every truncation of a legacy VTK file is refused or reads what it holds", "[converters][vtk][bad]") {
    // The format has no end mark: a file cut where an array ends is a whole file with fewer
    // arrays. Cut anywhere else, it is refused.
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(1);
    ScratchDir dir("vtk-truncated");
    write_mesh(dir.file("whole.vtk"), mesh);
    const std::string whole = test::read_text(dir.file("whole.vtk"));
    const std::size_t read = test::check_truncations(whole, ".vtk", mesh, [&](std::size_t n) {
        return whole[n - 1] == '\n' || whole[n] == '\n';  // at the end of a line
    });
    // Cut after the cells' types, the point data and each array, with and without the newline.
    CHECK(read <= 2 * (2 + mesh.point_fields.size() + mesh.cell_fields.size()));
    CHECK(read >= 2);
}

TEST_CASE("bad legacy VTK files are refused with the place and what was expected", "[converters][vtk][bad]") {
    test::check_refused("m.vtk", "hello\n", {"line 1: expected a legacy VTK file"});
    test::check_refused("m.vtk", "# vtk DataFile Version x\nt\nASCII\n", {"line 1: expected a version X.Y"});
    test::check_refused("m.vtk", "# vtk DataFile Version 3.0\nt\nTEXT\n", {"line 3: expected ASCII or BINARY, found 'TEXT'"});
    test::check_refused("m.vtk", "# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n",
                        {"line 4: expected DATASET UNSTRUCTURED_GRID (a mesh of tetrahedra), found DATASET POLYDATA"});
    // Counts that would allocate far more than the file holds are refused before any allocation.
    test::check_refused("m.vtk", legacy_head("BINARY") + "POINTS 2000000000 double\n\1\2\3",
                        {"line 6: expected 6000000000 binary double values of POINTS", "3 bytes left in the file"});
    test::check_refused("m.vtk", legacy_head() + "POINTS 1000000000 float\n1 2 3\n",
                        {"expected 3000000000 values of POINTS", "too few to hold them"});
    test::check_refused("m.vtk", legacy_head() + "POINTS 3000000000 float\n", {"the number of points (a whole number from 0 to 2147483647)"});
    test::check_refused("m.vtk", legacy_head() + "POINTS 4 quaternion\n", {"expected the data type of POINTS", "found 'quaternion'"});
    test::check_refused("m.vtk", one_tet().replace(one_tet().find("0 0 1\nCELLS"), 5, "0 0 nan"),
                        {"POINTS: expected finite coordinates, found NaN at point 3"});
    test::check_refused("m.vtk", legacy_head() + "POINTS 1 double\n0 0 x\n", {"line 6: expected a number (value 2 of POINTS), found 'x'"});
    test::check_refused("m.vtk", one_tet().replace(one_tet().find("4 0 1 2 3"), 9, "4 0 1 2 7"),
                        {"CELLS: expected point ids in [0, 4), found 7 in cell 0"});
    test::check_refused("m.vtk", one_tet().replace(one_tet().find("4 0 1 2 3"), 9, "3 0 1 2 3"),
                        {"line 8: expected a cell list of 4 ints, found 5"});
    test::check_refused("m.vtk", one_tet().replace(one_tet().find("CELL_TYPES 1\n10"), 15, "CELL_TYPES 1\n12"),
                        {"CELL_TYPES: expected only linear tetrahedra (VTK type 10), found 1 cells of VTK type 12 (vtkHexahedron)"});
    test::check_refused("m.vtk", one_tet().replace(one_tet().find("CELL_TYPES 1\n10"), 15, "CELL_TYPES 1\n24"),
                        {"VTK type 24", "--linearize keeps the corners of quadratic tetrahedra"});
    test::check_refused("m.vtk", one_tet("POINT_DATA 5\n"), {"line 11: expected POINT_DATA 4 (after POINTS, one tuple per point), found 5"});
    test::check_refused("m.vtk", one_tet("POINT_DATA 4\nSCALARS p double 12\nLOOKUP_TABLE default\n1 2 3 4\n"),
                        {"expected 1 to 9 components for SCALARS p, found '12'"});
    test::check_refused("m.vtk", one_tet("POINT_DATA 4\nSCALARS p double\n1 2 3 4\n"),
                        {"line 13: expected LOOKUP_TABLE after SCALARS p, found '1'"});
    test::check_refused("m.vtk", one_tet("POINT_DATA 4\nFIELD f 1\nq 1 3 double\n1 2 3\n"),
                        {"expected 4 tuples in array q, found 3"});
    test::check_refused("m.vtk", one_tet(std::string(5000, 'K') + "\n"), {"line 11: expected a keyword, found 5000 bytes without a space"});
    test::check_refused("m.vtk", one_tet(std::string("\x01\x02") + "BAD\n"), {"found '??BAD'"});
    test::check_refused("m.vtk", one_tet("BOGUS 3\n"), {"line 11: expected a keyword of an unstructured grid", "found 'BOGUS'"});
    test::check_refused("m.vtk", legacy_head() + "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n", {"expected CELLS, found the end of the file"});
    test::check_refused("m.vtk", legacy_head("ASCII", "5.1") + "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
                                                                "CELLS 2 4\nOFFSETS vtktypeint64\n1 4\nCONNECTIVITY vtktypeint64\n0 1 2 3\n",
                        {"expected OFFSETS from 0 to 4, found 1 to 4"});
    test::check_refused("m.vtk", legacy_head("ASCII", "5.1") + "POINTS 4 double\n0 0 0 1 0 0 0 1 0 0 0 1\n"
                                                                "CELLS 2 4\nCONNECTIVITY vtktypeint64\n0 1 2 3\n",
                        {"expected OFFSETS (a version 5 cell list), found 'CONNECTIVITY'"});
}

TEST_CASE("a legacy VTK file with its lines ended by CR LF, keywords in any case, reads", "[converters][vtk]") {
    std::string text = "# vtk DataFile Version 2.0\r\ntitle\r\nascii\r\ndataset unstructured_grid\r\npoints 4 float\r\n"
                       "0 0 0 1 0 0 0 1 0 0 0 1\r\ncells 1 5\r\n4 0 1 2 3\r\ncell_types 1\r\n10\r\n"
                       "point_data 4\r\nscalars p float 1\r\nlookup_table default\r\n1 2 3 4\r\n"
                       "cell_data 1\r\nvectors v double\r\n1 2 3\r\n";
    ScratchDir dir("vtk-crlf");
    test::write_text(dir.file("m.vtk"), text);
    const TetMesh m = read_mesh(dir.file("m.vtk"));
    CHECK(m.points.size() == 4);
    CHECK(m.tets.size() == 1);
    REQUIRE(m.point_fields.size() == 1);
    CHECK(m.point_fields[0].values == std::vector<double>{1, 2, 3, 4});
    REQUIRE(m.cell_fields.size() == 1);
    CHECK(m.cell_fields[0].components == 3);
}

TEST_CASE("a quadratic tet in a legacy VTK file keeps its corners with linearize", "[converters][vtk]") {
    const std::string text = legacy_head() + "POINTS 10 double\n0 0 0 1 0 0 0 1 0 0 0 1 .5 0 0 .5 .5 0 0 .5 0 0 0 .5 .5 0 .5 0 .5 .5\n"
                                             "CELLS 1 11\n10 0 1 2 3 4 5 6 7 8 9\nCELL_TYPES 1\n24\n";
    ScratchDir dir("vtk-quadratic");
    test::write_text(dir.file("q.vtk"), text);
    CHECK_THROWS_WITH(read_mesh(dir.file("q.vtk")), Catch::Contains("--linearize"));
    ReadOptions o;
    o.linearize = true;
    const TetMesh m = read_mesh(dir.file("q.vtk"), o);
    REQUIRE(m.tets.size() == 1);
    CHECK(m.tets[0] == Tet{0, 1, 2, 3});
    CHECK(m.points.size() == 10);  // the mid-edge nodes stay, unused, as in VTU
}
