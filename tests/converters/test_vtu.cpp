// VTU specifics: every encoding VTK writes is read back with the same values, non-float arrays
// become float64, cell types other than linear tets are refused (or linearized), and VTK's own
// complaints come back as one ptet::Error naming the file, with nothing printed.
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <cstring>
#include <limits>

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

// A grid of the given cells (each a type and its point ids) over the mesh's points.
vtkNew<vtkUnstructuredGrid> grid_of(const std::vector<Vec3>& points,
                                    const std::vector<std::pair<int, std::vector<vtkIdType>>>& cells) {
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

void write_grid(vtkUnstructuredGrid* grid, const std::string& path, int mode, bool base64, int compressor,
                int header) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(grid);
    writer->SetDataMode(mode);
    writer->SetEncodeAppendedData(base64);
    writer->SetCompressorType(compressor);
    writer->SetHeaderType(header);
    REQUIRE(writer->Write() == 1);
}

void write_grid(vtkUnstructuredGrid* grid, const std::string& path) {
    write_grid(grid, path, vtkXMLWriter::Appended, false, vtkXMLWriter::ZLIB, vtkXMLWriter::UInt64);
}

}  // namespace

TEST_CASE("every VTU encoding reads to the same values", "[converters][vtu]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(1);
    auto grid = grid_of(mesh);
    for (const auto& f : mesh.point_fields) {
        vtkNew<vtkDoubleArray> a;
        a->SetName(f.name.c_str());
        a->SetNumberOfComponents(f.components);
        for (double v : f.values) a->InsertNextValue(v);
        grid->GetPointData()->AddArray(a);
    }
    for (const auto& f : mesh.cell_fields) {
        vtkNew<vtkDoubleArray> a;
        a->SetName(f.name.c_str());
        a->SetNumberOfComponents(f.components);
        for (double v : f.values) a->InsertNextValue(v);
        grid->GetCellData()->AddArray(a);
    }
    ScratchDir dir("encodings");
    struct Encoding {
        const char* name;
        int mode;
        bool base64;
        int compressor;
        int header;
    };
    const Encoding encodings[] = {
        {"ascii", vtkXMLWriter::Ascii, false, vtkXMLWriter::NONE, vtkXMLWriter::UInt32},
        {"inline binary (base64)", vtkXMLWriter::Binary, true, vtkXMLWriter::NONE, vtkXMLWriter::UInt32},
        {"inline binary + zlib", vtkXMLWriter::Binary, true, vtkXMLWriter::ZLIB, vtkXMLWriter::UInt64},
        {"appended raw", vtkXMLWriter::Appended, false, vtkXMLWriter::NONE, vtkXMLWriter::UInt64},
        {"appended base64 + zlib", vtkXMLWriter::Appended, true, vtkXMLWriter::ZLIB, vtkXMLWriter::UInt32},
        {"appended raw + lz4", vtkXMLWriter::Appended, false, vtkXMLWriter::LZ4, vtkXMLWriter::UInt32},
        {"appended raw + lzma", vtkXMLWriter::Appended, false, vtkXMLWriter::LZMA, vtkXMLWriter::UInt64},
    };
    for (const auto& e : encodings) {
        INFO(e.name);
        const std::string path = dir.file(std::string("m") + std::to_string(&e - encodings) + ".vtu");
        write_grid(grid, path, e.mode, e.base64, e.compressor, e.header);
        const TetMesh back = read_mesh(path);
        // ASCII prints doubles with limited precision in VTK: compare geometry exactly (grid
        // coordinates are exact in any encoding), fields only for the binary encodings.
        CHECK(back.points == mesh.points);
        CHECK(back.tets == mesh.tets);
        if (e.mode != vtkXMLWriter::Ascii) CHECK(first_difference(mesh, back) == "");
    }
}

TEST_CASE("VTU arrays of any numeric type become float64 fields", "[converters][vtu]") {
    const TetMesh mesh = test::single_tet();
    auto grid = grid_of(mesh);
    vtkNew<vtkIntArray> ids;
    ids->SetName("ids");
    for (int i = 0; i < 4; ++i) ids->InsertNextValue(-i * 1000);
    grid->GetPointData()->AddArray(ids);
    vtkNew<vtkFloatArray> single;
    single->SetName("single");
    single->SetNumberOfComponents(2);
    for (int i = 0; i < 8; ++i) single->InsertNextValue(0.1f * i);
    grid->GetPointData()->AddArray(single);
    vtkNew<vtkUnsignedCharArray> flag;
    flag->SetName("flag");
    flag->InsertNextValue(255);
    grid->GetCellData()->AddArray(flag);
    ScratchDir dir("types");
    write_grid(grid, dir.file("t.vtu"));
    const TetMesh back = read_mesh(dir.file("t.vtu"));
    REQUIRE(back.point_fields.size() == 2);
    CHECK(back.point_fields[0].values == std::vector<double>{0, -1000, -2000, -3000});
    CHECK(back.point_fields[1].components == 2);
    CHECK(back.point_fields[1].values[3] == static_cast<double>(0.3f));
    REQUIRE(back.cell_fields.size() == 1);
    CHECK(back.cell_fields[0].values == std::vector<double>{255});
}

TEST_CASE("quadratic tets are refused, or linearized on request", "[converters][vtu]") {
    TetMesh mesh = test::single_tet();
    const std::vector<Vec3> corners = mesh.points;
    for (const auto& e : std::vector<std::pair<int, int>>{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}) {
        const Vec3& a = corners[e.first];
        const Vec3& b = corners[e.second];
        mesh.points.push_back({(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2});
    }
    auto grid = grid_of(mesh.points, {{VTK_QUADRATIC_TETRA, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9}}});
    ScratchDir dir("quadratic");
    write_grid(grid, dir.file("q.vtu"));
    CHECK_THROWS_WITH(read_mesh(dir.file("q.vtu")),
                      Catch::Contains("q.vtu") && Catch::Contains("type 24") && Catch::Contains("vtkQuadraticTetra") &&
                          Catch::Contains("--linearize"));
    ReadOptions linearize;
    linearize.linearize = true;
    const TetMesh back = read_mesh(dir.file("q.vtu"), linearize);
    CHECK(back.tets == std::vector<Tet>{{0, 1, 2, 3}});
    CHECK(back.points.size() == 10);  // the mid-edge nodes stay, as unused vertices
}

TEST_CASE("lower-dimensional cells are skipped with their cell data, and noted", "[converters][vtu]") {
    const TetMesh mesh = test::single_tet();
    auto grid = grid_of(mesh.points, {{VTK_TRIANGLE, {0, 1, 2}}, {VTK_TETRA, {0, 1, 2, 3}}, {VTK_LINE, {0, 1}}});
    vtkNew<vtkDoubleArray> label;
    label->SetName("label");
    for (double v : {7.0, 8.0, 9.0}) label->InsertNextValue(v);
    grid->GetCellData()->AddArray(label);
    ScratchDir dir("mixed");
    write_grid(grid, dir.file("m.vtu"));
    std::vector<std::string> notes;
    ReadOptions options;
    options.notes = &notes;
    const TetMesh back = read_mesh(dir.file("m.vtu"), options);
    CHECK(back.tets == mesh.tets);
    REQUIRE(back.cell_fields.size() == 1);
    CHECK(back.cell_fields[0].values == std::vector<double>{8.0});
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("1 vtkTriangle") != std::string::npos);
}

TEST_CASE("VTU files with hexahedra are refused by name and count", "[converters][vtu][bad]") {
    const TetMesh cube = test::cube_of_tets(1);
    ScratchDir dir("hex");
    auto grid = grid_of(cube.points, {{VTK_HEXAHEDRON, {0, 1, 3, 2, 4, 5, 7, 6}}, {VTK_TETRA, {0, 1, 2, 4}},
                                      {VTK_HEXAHEDRON, {0, 1, 3, 2, 4, 5, 7, 6}}});
    write_grid(grid, dir.file("h.vtu"));
    const auto r = test::run_ptet({"convert", dir.file("h.vtu"), dir.file("out.ele")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("h.vtu: array types: expected only linear tetrahedra (VTK type 10), found 2 cells of VTK type 12 "
                     "(vtkHexahedron)") != std::string::npos);
    CHECK(dir.files() == std::vector<std::string>{"h.vtu"});
}

TEST_CASE("VTU with an id out of range is refused", "[converters][vtu][bad]") {
    ScratchDir dir("vtu-ids");
    auto grid = grid_of(test::single_tet().points, {{VTK_TETRA, {0, 1, 2, 4}}});
    write_grid(grid, dir.file("ids.vtu"));
    const auto r = test::run_ptet({"convert", dir.file("ids.vtu"), dir.file("out.off")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("ids.vtu: array connectivity: expected point ids in [0, 4), found 4 in cell 0") != std::string::npos);
    CHECK(dir.files() == std::vector<std::string>{"ids.vtu"});
}

TEST_CASE("VTU with a NaN coordinate is refused with the point index", "[converters][vtu][bad]") {
    ScratchDir dir("vtu-nan");
    auto points = test::single_tet().points;
    points[2][1] = std::numeric_limits<double>::quiet_NaN();
    write_grid(grid_of(points, {{VTK_TETRA, {0, 1, 2, 3}}}), dir.file("nan.vtu"));
    const auto r = test::run_ptet({"convert", dir.file("nan.vtu"), dir.file("out.vtu")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("nan.vtu: array Points: expected finite coordinates, found NaN at point 2") != std::string::npos);
    CHECK(dir.files() == std::vector<std::string>{"nan.vtu"});
}

TEST_CASE("VTU with an Inf coordinate is refused", "[converters][vtu][bad]") {
    ScratchDir dir("vtu-inf");
    auto points = test::single_tet().points;
    points[3][0] = -std::numeric_limits<double>::infinity();
    write_grid(grid_of(points, {{VTK_TETRA, {0, 1, 2, 3}}}), dir.file("inf.vtu"));
    CHECK_THROWS_WITH(read_mesh(dir.file("inf.vtu")), Catch::Contains("found Inf at point 3"));
}

namespace {

// The n-th UInt64 of an appended array's header: block count, block size, last block size, then
// the deflated size of each block.
std::uint64_t header_word(const std::string& file, const std::string& array, std::size_t n) {
    const std::size_t element = file.find("Name=\"" + array + "\"");
    const std::size_t at = file.find("offset=\"", element) + 8;
    const std::uint64_t offset = std::stoull(file.substr(at, file.find('"', at) - at));
    const std::size_t data = file.find("<AppendedData encoding=\"raw\">");
    const std::size_t underscore = file.find('_', data) + 1;
    std::uint64_t word = 0;
    std::memcpy(&word, file.data() + underscore + offset + 8 * n, 8);
    return word;
}

// The first `tets` tets of a cube of tets, a field of `values` doubles on the vertices.
TetMesh mesh_of(std::size_t tets, std::size_t field_values) {
    TetMesh mesh = test::cube_of_tets(6);  // 1296 tets, 343 vertices
    while (mesh.tets.size() < tets) mesh.tets.insert(mesh.tets.end(), mesh.tets.begin(), mesh.tets.begin() + std::min(mesh.tets.size(), tets - mesh.tets.size()));
    mesh.tets.resize(tets);
    Field wide{"wide", static_cast<int>(field_values / mesh.points.size()), {}};
    for (std::size_t i = 0; i < mesh.points.size() * static_cast<std::size_t>(wide.components); ++i) wide.values.push_back(std::sin(0.37 * i));
    mesh.point_fields.push_back(wide);
    return mesh;
}

}  // namespace

TEST_CASE("ptet's VTU arrays over several blocks, and blocks exactly full, read back the same", "[converters][vtu]") {
    ScratchDir dir("vtu-blocks");
    // 1024 tets: connectivity is exactly one 32 KiB block; 4096: four, and offsets exactly one;
    // 5000: partial last blocks everywhere. The field: 343 x 9 doubles, a partial block.
    for (const std::size_t tets : {std::size_t(1024), std::size_t(4096), std::size_t(5000)}) {
        INFO(tets << " tets");
        const TetMesh mesh = mesh_of(tets, 343 * 9);
        const std::string path = dir.file("m" + std::to_string(tets) + ".vtu");
        write_mesh(path, mesh);
        CHECK(first_difference(mesh, read_mesh(path)) == "");
        const std::string file = test::read_text(path);
        const std::uint64_t bytes = 32 * tets;
        CHECK(header_word(file, "connectivity", 0) == (bytes + 32767) / 32768);
        CHECK(header_word(file, "connectivity", 1) == 32768);
        CHECK(header_word(file, "connectivity", 2) == bytes % 32768);  // 0: the last block is full
        CHECK(header_word(file, "offsets", 0) == (8 * tets + 32767) / 32768);
    }
}

TEST_CASE("ptet's VTU keeps field names that XML must escape", "[converters][vtu]") {
    ScratchDir dir("vtu-names");
    TetMesh mesh = test::single_tet();
    mesh.point_fields = {Field{"p<1> & \"q\"", 1, {1, 2, 3, 4}}};
    mesh.cell_fields = {Field{"a&b\tc\nd", 1, {5}}};
    write_mesh(dir.file("n.vtu"), mesh);
    CHECK(first_difference(mesh, read_mesh(dir.file("n.vtu"))) == "");
}

TEST_CASE("VTK reads ptet's VTU of vertices and no tets", "[converters][vtu]") {
    ScratchDir dir("vtu-empty");
    TetMesh mesh = test::single_tet();
    mesh.tets.clear();
    mesh.point_fields = {Field{"f", 1, {1, 2, 3, std::numeric_limits<double>::quiet_NaN()}}};
    write_mesh(dir.file("e.vtu"), mesh);
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(dir.file("e.vtu").c_str());
    reader->Update();
    CHECK(reader->GetErrorCode() == 0);
    CHECK(reader->GetOutput()->GetNumberOfPoints() == 4);
    CHECK(reader->GetOutput()->GetNumberOfCells() == 0);
    vtkDataArray* f = reader->GetOutput()->GetPointData()->GetArray("f");
    REQUIRE(f != nullptr);
    CHECK(f->GetTuple1(2) == 3);
    CHECK(std::isnan(f->GetTuple1(3)));
}
