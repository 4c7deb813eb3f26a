// VTU specifics: every encoding VTK writes is read back with the same values, non-float arrays
// become float64, cell types other than linear tets are refused (or linearized), and VTK's own
// complaints come back as one ptet::Error naming the file, with nothing printed.
#include "common/error.h"
#include "converters/converters.h"
#include "converters/vtu/vtu.h"
#include "converters/vtu/vtu_appended.h"
#include "tests/converters/converter_test_helpers.h"
#include "tests/converters/vtk_grids.h"

#include <catch2/catch.hpp>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkStringArray.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <tuple>

using namespace ptet;
using ptet::test::ScratchDir;
using ptet::test::add_fields;
using ptet::test::grid_of;

namespace {

// `id_type`: VTK's default with 64-bit ids (vtkOptions.h), unless given.
void write_grid(vtkUnstructuredGrid* grid, const std::string& path, int mode, bool base64, int compressor,
                int header, int id_type = vtkXMLWriter::Int64) {
    vtkNew<vtkXMLUnstructuredGridWriter> writer;
    writer->SetFileName(path.c_str());
    writer->SetInputData(grid);
    writer->SetDataMode(mode);
    writer->SetEncodeAppendedData(base64);
    writer->SetCompressorType(compressor);
    writer->SetHeaderType(header);
    writer->SetIdType(id_type);
    REQUIRE(writer->Write() == 1);
}

void write_grid(vtkUnstructuredGrid* grid, const std::string& path) {
    write_grid(grid, path, vtkXMLWriter::Appended, false, vtkXMLWriter::ZLIB, vtkXMLWriter::UInt64);
}

}  // namespace

TEST_CASE("every VTU encoding reads to the same values", "[converters][vtu]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(1);
    auto grid = grid_of(mesh);
    add_fields(grid, mesh);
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

namespace {

// A grid of the mesh's tets with a Float32 or Float64 copy of its points and fields of several
// numeric types, as VTK would write it from another program.
vtkNew<vtkUnstructuredGrid> typed_grid(const TetMesh& mesh, bool float_points) {
    vtkNew<vtkUnstructuredGrid> grid = grid_of(mesh);
    if (float_points) {
        vtkNew<vtkPoints> points;
        points->SetDataTypeToFloat();
        for (const auto& p : mesh.points) points->InsertNextPoint(p.data());
        grid->SetPoints(points);
    }
    vtkNew<vtkIntArray> label;
    label->SetName("label");
    vtkNew<vtkFloatArray> velocity;
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        label->InsertNextValue(static_cast<int>(i * 7) - 40);
        velocity->InsertNextTuple3(0.5 * i, -1.0 / (i + 1.0), 3.25);
    }
    grid->GetPointData()->AddArray(label);
    grid->GetPointData()->AddArray(velocity);
    vtkNew<vtkUnsignedCharArray> material;
    material->SetName("material kind");  // VTK 9.1 writes names unescaped: none of & < > " here
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) material->InsertNextValue(static_cast<unsigned char>(t % 5));
    grid->GetCellData()->AddArray(material);
    return grid;
}

}  // namespace

TEST_CASE("VTU files of appended raw data are read without VTK as VTK reads them", "[converters][vtu]") {
    ScratchDir dir("vtu-appended");
    std::vector<std::string> files;
    write_mesh(dir.file("ptet.vtu"), test::mesh_with_all_kinds_of_fields(3));
    files.push_back(dir.file("ptet.vtu"));
    const TetMesh mesh = test::cube_of_tets(3);
    int k = 0;
    for (const int compressor : {vtkXMLWriter::ZLIB, vtkXMLWriter::NONE}) {
        for (const int header : {vtkXMLWriter::UInt32, vtkXMLWriter::UInt64}) {
            for (const int id_type : {vtkXMLWriter::Int32, vtkXMLWriter::Int64}) {
                const std::string path = dir.file("vtk" + std::to_string(k) + ".vtu");
                write_grid(typed_grid(mesh, k % 2 == 0), path, vtkXMLWriter::Appended, false, compressor, header, id_type);
                files.push_back(path);
                ++k;
            }
        }
    }
    for (const std::string& path : files) {
        INFO(path);
        const std::optional<TetMesh> fast = vtu::read_appended(path);
        REQUIRE(fast.has_value());
        CHECK(first_difference(vtu::read_with_vtk(path, {}), *fast) == "");
        CHECK(first_difference(*fast, read_mesh(path)) == "");
    }
    // Other encodings are VTK's to read.
    write_grid(typed_grid(mesh, false), dir.file("base64.vtu"), vtkXMLWriter::Appended, true, vtkXMLWriter::ZLIB, vtkXMLWriter::UInt64);
    CHECK_FALSE(vtu::read_appended(dir.file("base64.vtu")).has_value());
    CHECK_FALSE(vtu::read_appended(test::data_path("dinosaur.vtu")).has_value());  // inline binary
    CHECK_FALSE(vtu::read_appended(test::data_path("cylinder.vtu")).has_value());  // appended base64
    CHECK_FALSE(vtu::read_appended(test::data_path("cube.vtu")).has_value());      // InformationKey, triangles
    // A cached norm range: VTK writes it as InformationKey elements, and checks them.
    auto ranged = typed_grid(mesh, false);
    double range[2];
    ranged->GetPoints()->GetData()->GetRange(range, -1);
    write_grid(ranged, dir.file("ranged.vtu"));
    CHECK(test::read_text(dir.file("ranged.vtu")).find("<InformationKey") != std::string::npos);
    CHECK_FALSE(vtu::read_appended(dir.file("ranged.vtu")).has_value());
    CHECK(first_difference(vtu::read_with_vtk(dir.file("ranged.vtu"), {}), read_mesh(dir.file("ranged.vtu"))) == "");
    // Two arrays of one name: VTK keeps one of them, and so does the file read either way.
    TetMesh twice = test::cube_of_tets(2);
    twice.point_fields.push_back(Field{"g", 1, std::vector<double>(twice.points.size(), 2.0)});
    write_mesh(dir.file("twice.vtu"), twice);
    std::string text = test::read_text(dir.file("twice.vtu"));
    text.replace(text.find("Name=\"g\""), 8, "Name=\"f\"");
    test::write_text(dir.file("twice.vtu"), text);
    CHECK(first_difference(vtu::read_with_vtk(dir.file("twice.vtu"), {}), read_mesh(dir.file("twice.vtu"))) == "");
    CHECK(first_difference(vtu::read_with_vtk(dir.file("base64.vtu"), {}), read_mesh(dir.file("base64.vtu"))) == "");
}

TEST_CASE("a damaged VTU is read without VTK only where VTK reads it the same", "[converters][vtu]") {
    // Seeded damage to a ptet file and a VTK file: bits flipped in the XML head or the data, a
    // digit changed, the file cut. Whatever the reader without VTK takes, VTK must read alike;
    // whatever it leaves, VTK reads or refuses as before. One leniency: libdeflate checks every
    // block's Adler-32 but not every code zlib refuses, so a block whose damage leaves its data
    // whole may be read here where VTK refuses it; then the mesh is the undamaged file's.
    ScratchDir dir("vtu-damaged");
    write_mesh(dir.file("ptet.vtu"), test::mesh_with_all_kinds_of_fields(2));
    write_grid(typed_grid(test::cube_of_tets(2), true), dir.file("vtk.vtu"), vtkXMLWriter::Appended, false, vtkXMLWriter::ZLIB, vtkXMLWriter::UInt32);
    std::mt19937 rng(20261218);
    int taken = 0;
    int lenient = 0;
    for (const char* name : {"ptet.vtu", "vtk.vtu"}) {
        const std::string original = test::read_text(dir.file(name));
        const TetMesh undamaged = vtu::read_with_vtk(dir.file(name), {});
        const std::size_t head = original.find("<AppendedData");
        for (int i = 0; i < 300; ++i) {
            std::string damaged = original;
            switch (i % 4) {
                case 0: damaged[rng() % head] ^= static_cast<char>(1 << (rng() % 8)); break;
                case 1: damaged[head + rng() % (damaged.size() - head)] ^= static_cast<char>(1 << (rng() % 8)); break;
                case 2: {
                    std::size_t at = rng() % head;
                    while (at < head && !(damaged[at] >= '0' && damaged[at] <= '9')) ++at;
                    if (at < head) damaged[at] = static_cast<char>('0' + rng() % 10);
                    break;
                }
                default: damaged.resize(rng() % damaged.size()); break;
            }
            const std::string path = dir.file("d.vtu");
            test::write_text(path, damaged);
            INFO(name << ", damage " << i);
            const std::optional<TetMesh> fast = vtu::read_appended(path);
            if (!fast) continue;
            ++taken;
            std::optional<TetMesh> by_vtk;
            std::string refusal;
            try {
                by_vtk = vtu::read_with_vtk(path, {});
            } catch (const ptet::Error& e) {
                refusal = e.what();
            }
            if (by_vtk) {
                CHECK(first_difference(*by_vtk, *fast) == "");
            } else {
                INFO(refusal);
                CHECK(refusal.find("Zlib error") != std::string::npos);
                CHECK(first_difference(undamaged, *fast) == "");
                ++lenient;
            }
        }
    }
    CHECK(taken > 50);  // the damage that leaves the layout whole (names, ranges, values)
    CHECK(lenient < taken / 10);
}

TEST_CASE("a VTU of appended data claiming a billion points is refused before anything is allocated", "[converters][vtu][bad]") {
    ScratchDir dir("vtu-billion");
    write_mesh(dir.file("m.vtu"), test::cube_of_tets(2));
    std::string text = test::read_text(dir.file("m.vtu"));
    const std::size_t at = text.find("NumberOfPoints=\"") + 16;
    text.replace(at, text.find('"', at) - at, "1000000000");
    test::write_text(dir.file("m.vtu"), text);
    CHECK_FALSE(vtu::read_appended(dir.file("m.vtu")).has_value());
    CHECK_THROWS_WITH(read_mesh(dir.file("m.vtu")), Catch::Contains("expected a NumberOfPoints the file can hold"));
}

TEST_CASE("a VTU whose appended offset is no whole number is refused, not read at a header no check saw", "[converters][vtu][bad]") {
    // VTK reads the leading digits ("1.5" as 1): its compressed-data header would be read there.
    ScratchDir dir("vtu-offset");
    write_mesh(dir.file("m.vtu"), test::cube_of_tets(2));
    std::string text = test::read_text(dir.file("m.vtu"));
    text.replace(text.find("offset=\"0\""), 10, "offset=\"0.5\"");
    test::write_text(dir.file("m.vtu"), text);
    CHECK_THROWS_WITH(read_mesh(dir.file("m.vtu")), Catch::Contains("expected a whole number as the offset, found '0.5'"));
}

TEST_CASE("Gmsh's group names go in FieldData as meshio keeps them, and come back by either VTU reader", "[converters][vtu][regions]") {
    const TetMesh m = read_mesh(test::data_path("gmsh/two_regions.msh"));
    REQUIRE(m.find_cell_field("gmsh:physical")->labels == std::vector<FieldLabel>{{7, "solid"}, {9, "fluid"}});
    ScratchDir dir("vtu-group-names");
    REQUIRE(write_mesh(dir.file("ptet.vtu"), m).warnings.empty());
    const std::string text = test::read_text(dir.file("ptet.vtu"));
    CHECK(text.find("  <UnstructuredGrid>\n    <FieldData>\n      <DataArray type=\"Int64\" Name=\"solid\" NumberOfTuples=\"2\" format=\"appended\"") !=
          std::string::npos);
    const std::optional<TetMesh> fast = vtu::read_appended(dir.file("ptet.vtu"));
    REQUIRE(fast.has_value());
    CHECK(first_difference(*fast, m) == "");
    CHECK(first_difference(vtu::read_with_vtk(dir.file("ptet.vtu"), {}), m) == "");

    // VTK's own writer, field data in every encoding: the same names either way.
    auto grid = grid_of(m);
    add_fields(grid, m);
    for (const auto& [name, tag] : {std::pair<const char*, vtkIdType>{"solid", 7}, {"fluid", 9}}) {
        vtkNew<vtkIdTypeArray> names;
        names->SetName(name);
        names->InsertNextValue(tag);
        names->InsertNextValue(3);
        grid->GetFieldData()->AddArray(names);
    }
    // Not names: a surface group (dimension 2), a float pair, one value, and a string array.
    const auto add = [&](auto array, const char* name, std::vector<double> values) {
        array->SetName(name);
        for (double v : values) array->InsertNextTuple1(v);
        grid->GetFieldData()->AddArray(array);
    };
    add(vtkSmartPointer<vtkIntArray>::New(), "wall", {7, 2});
    add(vtkSmartPointer<vtkDoubleArray>::New(), "pair", {9, 3});
    add(vtkSmartPointer<vtkIntArray>::New(), "TimeValue", {3});
    write_grid(grid, dir.file("vtk.vtu"));
    write_grid(grid, dir.file("vtk-ascii.vtu"), vtkXMLWriter::Ascii, false, vtkXMLWriter::NONE, vtkXMLWriter::UInt64);
    const std::optional<TetMesh> vtk_fast = vtu::read_appended(dir.file("vtk.vtu"));
    REQUIRE(vtk_fast.has_value());
    CHECK(first_difference(*vtk_fast, m) == "");
    CHECK(first_difference(vtu::read_with_vtk(dir.file("vtk.vtu"), {}), m) == "");
    CHECK(first_difference(read_mesh(dir.file("vtk-ascii.vtu")), m) == "");

    // VTK reads ptet's names as field data (what ParaView shows).
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    reader->SetFileName(dir.file("ptet.vtu").c_str());
    reader->Update();
    vtkDataArray* solid = reader->GetOutput()->GetFieldData()->GetArray("solid");
    REQUIRE(solid);
    CHECK(solid->GetNumberOfValues() == 2);
    CHECK(solid->GetComponent(0, 0) == 7);
    CHECK(solid->GetComponent(1, 0) == 3);

    // Without a gmsh:physical field there is nothing to name; names of another field are not
    // written, with a warning.
    TetMesh renamed = m;
    renamed.cell_fields[0].name = "medit:ref";
    const WriteResult written = write_mesh(dir.file("renamed.vtu"), renamed);
    REQUIRE(written.warnings.size() == 1);
    CHECK(written.warnings[0] == "the names of values of cell field 'medit:ref' are not written: VTU keeps only those of gmsh:physical (as meshio does)");
    CHECK(test::read_text(dir.file("renamed.vtu")).find("FieldData") == std::string::npos);
    write_grid(grid, dir.file("no-groups.vtu"));
    TetMesh unnamed = m;
    unnamed.cell_fields[0].labels.clear();
    test::write_text(dir.file("no-groups.vtu"), [&] {
        std::string t = test::read_text(dir.file("no-groups.vtu"));
        t.replace(t.find("Name=\"gmsh:physical\""), 20, "Name=\"gmsh:physicaX\"");
        return t;
    }());
    unnamed.cell_fields[0].name = "gmsh:physicaX";
    CHECK(first_difference(read_mesh(dir.file("no-groups.vtu")), unnamed) == "");
}

TEST_CASE("a VTU naming one group twice, or claiming a huge FieldData array, is refused", "[converters][vtu][bad]") {
    const TetMesh m = read_mesh(test::data_path("gmsh/two_regions.msh"));
    ScratchDir dir("vtu-group-names-bad");
    write_mesh(dir.file("m.vtu"), m);
    const std::string text = test::read_text(dir.file("m.vtu"));
    // The first name's offset pointed at the second one's bytes: both name group 9.
    const auto offset_of = [&](const std::string& name) {
        const std::size_t at = text.find("offset=\"", text.find("Name=\"" + name + "\""));
        return text.substr(at, text.find('"', at + 8) + 1 - at);
    };
    std::string same = text;
    same.replace(same.find(offset_of("solid")), offset_of("solid").size(), offset_of("fluid"));
    test::write_text(dir.file("same.vtu"), same);
    CHECK_FALSE(vtu::read_appended(dir.file("same.vtu")).has_value());
    CHECK_THROWS_WITH(read_mesh(dir.file("same.vtu")),
                      Catch::Contains("FieldData: expected one name for each volume group of gmsh:physical, found group 9 named 'fluid' and 'solid'"));

    std::string huge = text;
    huge.replace(huge.find("NumberOfTuples=\"2\""), 18, "NumberOfTuples=\"2000000000\"");
    test::write_text(dir.file("huge.vtu"), huge);
    CHECK_THROWS_WITH(read_mesh(dir.file("huge.vtu")), Catch::Contains("FieldData: expected a NumberOfTuples the file can hold"));
}

TEST_CASE("arrays that would crash VTK's reader are refused, or cut from FieldData, before VTK reads the file", "[converters][vtu][bad]") {
    // VTK 9.1 dereferences a null array for a type it does not know, and writes past a string
    // array of more strings than its NumberOfTuples (both found by fuzzing).
    const TetMesh m = read_mesh(test::data_path("gmsh/two_regions.msh"));
    ScratchDir dir("vtu-vtk-guard");
    auto grid = grid_of(m);
    add_fields(grid, m);
    vtkNew<vtkStringArray> records;  // as Exodus's QA records come to a VTU through ParaView
    records->SetName("QA Records");
    records->InsertNextValue("ptet");
    records->InsertNextValue("test");
    grid->GetFieldData()->AddArray(records);
    TetMesh unnamed = m;
    unnamed.cell_fields[0].labels.clear();  // no group names in this file
    const std::vector<std::pair<std::string, int>> encodings = {{"appended", vtkXMLWriter::Appended}, {"ascii", vtkXMLWriter::Ascii},
                                                                {"binary", vtkXMLWriter::Binary}};
    for (const auto& [encoding, mode] : encodings) {
        INFO(encoding);
        const std::string path = dir.file(encoding + ".vtu");
        write_grid(grid, path, mode, mode == vtkXMLWriter::Binary, vtkXMLWriter::ZLIB, vtkXMLWriter::UInt64);
        CHECK(first_difference(read_mesh(path), unnamed) == "");
        // Fewer tuples than strings: VTK would write past the array.
        std::string text = test::read_text(path);
        const std::size_t at = text.find("NumberOfTuples=\"2\"");
        REQUIRE(at != std::string::npos);
        text.replace(at, 18, "NumberOfTuples=\"1\"");
        test::write_text(dir.file("short.vtu"), text);
        CHECK(first_difference(read_mesh(dir.file("short.vtu")), unnamed) == "");
    }
    const std::string text = test::read_text(dir.file("appended.vtu"));
    const auto refused_with = [&](const std::string& from, const std::string& to, const std::string& message) {
        INFO(to);
        std::string t = text;
        const std::size_t at = t.find(from);
        REQUIRE(at != std::string::npos);
        t.replace(at, from.size(), to);
        test::write_text(dir.file("bad.vtu"), t);
        CHECK_THROWS_WITH(read_mesh(dir.file("bad.vtu")), Catch::Contains(message));
    };
    const std::string unknown = "expected an array type VTK reads (Int8 to UInt64, Float32, Float64, Bit or String), found ";
    refused_with("<Array type=\"String\"", "<Array type=\"Int66\"", "array QA Records: " + unknown + "'Int66'");
    refused_with("<Array type=\"String\"", "<Array", "array QA Records: " + unknown + "none");
    refused_with("type=\"Float64\" Name=\"gmsh:physical\"", "type=\"Int66\" Name=\"gmsh:physical\"", unknown + "'Int66'");
    refused_with("type=\"Float64\" Name=\"gmsh:physical\"", "Name='x type=\"Float64\"' type=\"Int66\"", unknown + "'Int66'");
    refused_with("<DataArray type=\"Float64\" Name=\"gmsh:physical\"", "<Array type=\"String\" Name=\"gmsh:physical\"",
                 "array gmsh:physical: expected a numeric array, found a String array (ptet keeps numeric fields only)");
}

TEST_CASE("base64 compressed headers claiming more than their text holds are refused before VTK allocates", "[converters][vtu][bad]") {
    // An inline binary array whose header claimed 2^31 blocks took VTK 96 s and 16.8 GB before
    // these checks (found by fuzzing FieldData).
    const TetMesh mesh = test::cube_of_tets(2);
    ScratchDir dir("vtu-base64-headers");
    const auto encoded_header = [](std::uint64_t blocks, std::uint64_t block, std::uint64_t last) {
        static const char kDigits[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        unsigned char bytes[24];
        for (int i = 0; i < 8; ++i) {
            bytes[i] = static_cast<unsigned char>(blocks >> (8 * i));
            bytes[8 + i] = static_cast<unsigned char>(block >> (8 * i));
            bytes[16 + i] = static_cast<unsigned char>(last >> (8 * i));
        }
        std::string out;
        for (int g = 0; g < 8; ++g) {
            const std::uint32_t v = std::uint32_t{bytes[3 * g]} << 16 | std::uint32_t{bytes[3 * g + 1]} << 8 | bytes[3 * g + 2];
            for (int k = 3; k >= 0; --k) out += kDigits[(v >> (6 * k)) & 63];
        }
        return out;  // 32 characters: the first three words, as VTK writes them
    };
    for (const bool appended : {false, true}) {
        INFO((appended ? "appended base64" : "inline binary"));
        const std::string path = dir.file("m.vtu");
        write_grid(grid_of(mesh), path, appended ? vtkXMLWriter::Appended : vtkXMLWriter::Binary, true, vtkXMLWriter::ZLIB,
                   vtkXMLWriter::UInt64);
        const TetMesh back = read_mesh(path);
        CHECK(back.points == mesh.points);
        CHECK(back.tets == mesh.tets);
        const std::string text = test::read_text(path);
        // The points' header: in the element (inline), or at offset 0 after the '_' (appended).
        std::size_t at = appended ? text.find('_', text.find("<AppendedData")) + 1 : text.find('>', text.find("Name=\"Points\"")) + 1;
        while (text[at] == ' ' || text[at] == '\n') ++at;
        for (const auto& [blocks, block, message] :
             {std::tuple<std::uint64_t, std::uint64_t, std::string>{std::uint64_t{1} << 31, 32768, "found too little text for it"},
              {1, std::uint64_t{1} << 40, "expected a compressed block of at most"}}) {
            INFO(blocks << " blocks of " << block);
            std::string bad = text;
            bad.replace(at, 32, encoded_header(blocks, block, 0));
            test::write_text(dir.file("bad.vtu"), bad);
            CHECK_THROWS_WITH(read_mesh(dir.file("bad.vtu")), Catch::Contains("array Points") && Catch::Contains(message));
        }
    }
    // An array of no format VTK would read its header from wherever: refused.
    write_grid(grid_of(mesh), dir.file("m.vtu"));
    std::string text = test::read_text(dir.file("m.vtu"));
    text.replace(text.find("format=\"appended\""), 17, "formau=\"appended\"");
    test::write_text(dir.file("no-format.vtu"), text);
    CHECK_THROWS_WITH(read_mesh(dir.file("no-format.vtu")), Catch::Contains("expected format ascii, binary or appended, found none"));
}
