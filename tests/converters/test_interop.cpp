// Real clients: TetGen reads what ptet writes (and meshes its surface OFF), meshio reads ptet's
// VTU and TetGen files with the same values, and ptet reads files written by meshio and TetGen.
// Skipped, with a warning, where tetgen or meshio is not installed (scripts/setup.sh installs both).
#include "converters/converters.h"
#include "mesh/validity.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

// Debian's meshio is installed for the system interpreter, not for any other python on PATH.
const char* const kPython = "/usr/bin/python3";

// Runs a Python script; false (after a warning) when meshio is not installed there. Starting
// the interpreter is the slow part, so there is no separate check beforehand.
bool run_with_meshio(const std::vector<std::string>& args, test::RunResult& result) {
    if (!std::ifstream(kPython)) {
        WARN("no Python: skipped");
        return false;
    }
    result = test::run_program(kPython, args);
    if (result.exit_code != 0 && (result.exit_code == 127 ||
                                  result.err.find("No module named 'meshio'") != std::string::npos)) {
        WARN("meshio is not installed for " << kPython << ": skipped");
        return false;
    }
    return true;
}

// The number after "LABEL:" in tetgen's statistics, or -1.
std::int64_t count_in(const std::string& text, const std::string& label) {
    const auto at = text.find(label + ":");
    if (at == std::string::npos) return -1;
    const auto digits = text.find_first_of("0123456789", at + label.size());
    return digits == std::string::npos ? -1 : std::stoll(text.substr(digits));
}

std::vector<double> read_doubles(const std::string& path) {
    const std::string bytes = test::read_text(path);
    std::vector<double> v(bytes.size() / sizeof(double));
    std::memcpy(v.data(), bytes.data(), v.size() * sizeof(double));
    return v;
}

std::vector<double> flat_points(const TetMesh& m) {
    std::vector<double> v;
    for (const auto& p : m.points) v.insert(v.end(), p.begin(), p.end());
    return v;
}

std::vector<double> flat_tets(const TetMesh& m) {
    std::vector<double> v;
    for (const auto& t : m.tets) v.insert(v.end(), t.begin(), t.end());
    return v;
}

// For each pair FILE OUT of its arguments, meshio reads FILE and dumps its points, tets and
// point arrays (in the order meshio keeps them) as raw float64 to OUT.*; prints the array counts.
// One interpreter for all files: starting Python and importing meshio is the slow part.
const char* const kDumpScript = R"(
import sys, meshio, numpy as np
counts = []
for source, out in zip(sys.argv[1::2], sys.argv[2::2]):
    mesh = meshio.read(source)
    np.asarray(mesh.points, dtype='<f8').tofile(out + '.points')
    np.concatenate([c.data for c in mesh.cells if c.type == 'tetra']).astype('<f8').tofile(out + '.tets')
    for i, name in enumerate(mesh.point_data):
        np.asarray(mesh.point_data[name], dtype='<f8').tofile(out + '.field%d' % i)
    counts.append(str(len(mesh.point_data)))
print(' '.join(counts))
)";

// What kDumpScript wrote as OUT for a file of `mesh`: its points and tets, exactly.
void check_dumped_geometry(const ScratchDir& dir, const std::string& dump, const TetMesh& mesh) {
    INFO(dump);
    CHECK(read_doubles(dir.file(dump + ".points")) == flat_points(mesh));
    // meshio's tets are 0-based, as ptet's.
    CHECK(read_doubles(dir.file(dump + ".tets")) == flat_tets(mesh));
}

// meshio may warn on stdout first: kDumpScript's counts end the output.
bool output_ends_with(const std::string& out, const std::string& counts) {
    return out.size() >= counts.size() && out.compare(out.size() - counts.size(), counts.size(), counts) == 0;
}

// ptet writes cylinder.vtu's boundary as dir/s.off and tetgen meshes it with `switches`
// (s.1.node, s.1.ele, ...). False, after a warning, where tetgen is not installed.
bool tetgen_meshes_cylinder_surface(const ScratchDir& dir, const std::string& switches) {
    if (!test::program_available("tetgen")) {
        WARN("tetgen is not installed: skipped");
        return false;
    }
    const auto c = test::run_ptet({"convert", test::data_path("cylinder.vtu"), dir.file("s.off"), "--surface"});
    REQUIRE(c.exit_code == 0);
    const auto r = test::run_program("tetgen", {switches, dir.file("s.off")});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    return true;
}

}  // namespace

TEST_CASE("tetgen -rNEFV reads ptet's .node/.ele with the same counts", "[interop][tetgen]") {
    if (!test::program_available("tetgen")) {
        WARN("tetgen is not installed: skipped");
        return;
    }
    ScratchDir dir("tetgen-r");
    const TetMesh mesh = read_mesh(test::data_path("torus.vtu"));
    write_mesh(dir.file("t.ele"), mesh);
    const auto r = test::run_program("tetgen", {"-rNEFV", dir.file("t.ele")});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(count_in(r.out, "Mesh points") == static_cast<std::int64_t>(mesh.points.size()));
    CHECK(count_in(r.out, "Mesh tetrahedra") == static_cast<std::int64_t>(mesh.tets.size()));
}

TEST_CASE("tetgen -pQ meshes ptet's surface OFF, and ptet reads tetgen's output", "[interop][tetgen]") {
    ScratchDir dir("tetgen-p");
    if (!tetgen_meshes_cylinder_surface(dir, "-pqQ")) return;
    const TetMesh back = read_mesh(dir.file("s.1.ele"));
    CHECK(back.tets.size() > 0);
    const auto report = check_validity(back);
    CHECK(report.valid());
    // The boundary vertices come first, in their order; tetgen keeps them.
    const auto surface_vertices = std::stoll(test::read_text(dir.file("s.off")).substr(4));
    REQUIRE(back.points.size() >= static_cast<std::size_t>(surface_vertices));

    // tetgen -pQ (no quality) also succeeds.
    const auto plain = test::run_program("tetgen", {"-pQ", dir.file("s.off")});
    CHECK(plain.exit_code == 0);
    CHECK(read_mesh(dir.file("s.1.node")).points.size() == static_cast<std::size_t>(surface_vertices));
}

TEST_CASE("meshio reads ptet's VTU and TetGen files with the same values", "[interop][meshio]") {
    const TetMesh mesh = read_mesh(test::data_path("cylinder.vtu"));
    ScratchDir dir("meshio-read");
    write_mesh(dir.file("m.vtu"), mesh);
    write_mesh(dir.file("m.node"), mesh);
    test::RunResult r;
    if (!run_with_meshio({"-c", kDumpScript, dir.file("m.vtu"), dir.file("vtu"), dir.file("m.node"), dir.file("tetgen")},
                         r)) {
        return;
    }
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* dump : {"vtu", "tetgen"}) check_dumped_geometry(dir, dump, mesh);
    // meshio keeps the VTU arrays by name, in the file's order: velocity (3), vel_norm.
    CHECK(r.out == "2 4\n");
    CHECK(read_doubles(dir.file("vtu.field0")) == mesh.point_fields[0].values);
    CHECK(read_doubles(dir.file("vtu.field1")) == mesh.point_fields[1].values);
    // TetGen attributes are single columns in meshio: tetgen:attr1..4 = velocity x, y, z, vel_norm.
    const auto& velocity = mesh.point_fields[0].values;
    for (int c = 0; c < 3; ++c) {
        const auto column = read_doubles(dir.file("tetgen.field" + std::to_string(c)));
        REQUIRE(column.size() == mesh.points.size());
        for (std::size_t i = 0; i < column.size(); ++i) REQUIRE(column[i] == velocity[3 * i + c]);
    }
    CHECK(read_doubles(dir.file("tetgen.field3")) == mesh.point_fields[1].values);
}

TEST_CASE("ptet reads VTU and TetGen files written by meshio", "[interop][meshio]") {
    const TetMesh mesh = read_mesh(test::data_path("post.vtu"));
    ScratchDir dir("meshio-write");
    const char* const script = R"(
import sys, meshio
mesh = meshio.read(sys.argv[1])
out = sys.argv[2]
meshio.write(out + '/binary.vtu', mesh)
meshio.write(out + '/ascii.vtu', mesh, binary=False)
meshio.write(out + '/plain.vtu', mesh, compression=None)
meshio.write(out + '/m.node', mesh)
)";
    test::RunResult r;
    if (!run_with_meshio({"-c", script, test::data_path("post.vtu"), dir.path()}, r)) return;
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* name : {"binary.vtu", "plain.vtu"}) {
        INFO(name);
        CHECK(first_difference(mesh, read_mesh(dir.file(name))) == "");
    }
    const TetMesh ascii = read_mesh(dir.file("ascii.vtu"));
    CHECK(ascii.tets == mesh.tets);
    CHECK(ascii.points.size() == mesh.points.size());
    // meshio's TetGen writer puts the first point array in the boundary marker column, which
    // TetGen (and ptet) treat as a marker, not data: geometry and tets must match exactly.
    const TetMesh tetgen = read_mesh(dir.file("m.ele"));
    CHECK(tetgen.points == mesh.points);
    CHECK(tetgen.tets == mesh.tets);
}

TEST_CASE("ptet reads Gmsh files written by meshio: versions 2.2 and 4.1, ASCII and binary", "[interop][meshio][gmsh]") {
    const TetMesh mesh = read_mesh(test::data_path("cylinder.vtu"));
    ScratchDir dir("meshio-gmsh");
    const char* const script = R"(
import sys, meshio
mesh = meshio.read(sys.argv[1])
for version in ['2.2', '4.1']:
    for binary in [False, True]:
        meshio.gmsh.write('%s/m-%s-%d.msh' % (sys.argv[2], version, binary), mesh, fmt_version=version, binary=binary)
)";
    test::RunResult r;
    if (!run_with_meshio({"-c", script, test::data_path("cylinder.vtu"), dir.path()}, r)) return;
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* name : {"m-2.2-0.msh", "m-2.2-1.msh", "m-4.1-0.msh", "m-4.1-1.msh"}) {
        INFO(name);
        // meshio prints 16 significant digits in ASCII, which give these values back exactly.
        CHECK(first_difference(mesh, read_mesh(dir.file(name))) == "");
    }
}

TEST_CASE("meshio and ptet read each other's Gmsh physical groups, their names and entities", "[interop][meshio][gmsh]") {
    const TetMesh mesh = read_mesh(test::data_path("gmsh/two_regions.msh"));
    REQUIRE(mesh.cell_fields.size() == 2);
    ScratchDir dir("meshio-gmsh-regions");
    write_mesh(dir.file("ptet.msh"), mesh);
    write_mesh(dir.file("ptet.vtu"), mesh);
    // meshio rewrites Gmsh's file in both versions, and dumps the tags it reads from ptet's, and
    // the names from ptet's .msh and .vtu.
    const char* const script = R"(
import sys, meshio, numpy as np
mesh = meshio.read(sys.argv[1])
for version in ['2.2', '4.1']:
    for binary in [False, True]:
        meshio.gmsh.write('%s/m-%s-%d.msh' % (sys.argv[3], version, binary), mesh, fmt_version=version, binary=binary)
back = meshio.read(sys.argv[2])
for name in ['gmsh:physical', 'gmsh:geometrical']:
    np.concatenate(back.cell_data[name]).astype('<f8').tofile('%s/%s' % (sys.argv[3], name[5:]))
for path, file in [(sys.argv[2], 'names'), (sys.argv[4], 'vtu_names')]:
    with open('%s/%s' % (sys.argv[3], file), 'w') as out:
        for name, (tag, dim) in sorted(meshio.read(path).field_data.items(), key=lambda kv: kv[1][0]):
            out.write('%d %d %s\n' % (dim, tag, name))
)";
    test::RunResult r;
    if (!run_with_meshio({"-c", script, test::data_path("gmsh/two_regions.msh"), dir.file("ptet.msh"), dir.path(), dir.file("ptet.vtu")}, r)) {
        return;
    }
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    for (const char* name : {"m-2.2-0.msh", "m-2.2-1.msh", "m-4.1-0.msh", "m-4.1-1.msh"}) {
        INFO(name);
        CHECK(first_difference(mesh, read_mesh(dir.file(name))) == "");
    }
    CHECK(read_doubles(dir.file("physical")) == mesh.cell_fields[0].values);
    CHECK(read_doubles(dir.file("geometrical")) == mesh.cell_fields[1].values);
    // meshio's field_data from ptet's $PhysicalNames; its files' names came back above (the
    // labels are part of first_difference).
    CHECK(test::read_text(dir.file("names")) == "3 7 solid\n3 9 fluid\n");
    CHECK(test::read_text(dir.file("vtu_names")) == "3 7 solid\n3 9 fluid\n");
    CHECK(mesh.cell_fields[0].labels.size() == 2);
}

TEST_CASE("meshio reads ptet's Gmsh and legacy VTK files with the same values", "[interop][meshio][gmsh]") {
    const TetMesh mesh = read_mesh(test::data_path("cylinder.vtu"));
    ScratchDir dir("meshio-read-msh");
    write_mesh(dir.file("m.msh"), mesh);
    write_mesh(dir.file("m.vtk"), mesh);
    test::RunResult r;
    if (!run_with_meshio({"-c", kDumpScript, dir.file("m.msh"), dir.file("msh"), dir.file("m.vtk"), dir.file("vtk")}, r)) return;
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(output_ends_with(r.out, "2 2\n"));
    for (const char* dump : {"msh", "vtk"}) {
        check_dumped_geometry(dir, dump, mesh);
        INFO(dump);
        CHECK(read_doubles(dir.file(std::string(dump) + ".field0")) == mesh.point_fields[0].values);
        CHECK(read_doubles(dir.file(std::string(dump) + ".field1")) == mesh.point_fields[1].values);
    }
}

TEST_CASE("tetgen -g writes a Medit file that ptet reads as tetgen's own .node/.ele", "[interop][tetgen][medit]") {
    ScratchDir dir("tetgen-g");
    if (!tetgen_meshes_cylinder_surface(dir, "-pqgQ")) return;
    TetMesh medit = read_mesh(dir.file("s.1.mesh"));
    TetMesh tetgen = read_mesh(dir.file("s.1.ele"));
    CHECK(medit.tets.size() > 0);
    // Its .face holds the boundary with the facets' markers; its Medit file every face
    // (Triangles), so the tagged triangles differ.
    CHECK(test::triangles_are_the_boundary(tetgen));
    CHECK(medit.triangles.size() > tetgen.triangles.size());
    medit.triangles = {};
    tetgen.triangles = {};
    CHECK(first_difference(medit, tetgen) == "");
}

TEST_CASE("meshio and ptet read each other's Medit files, ASCII and binary", "[interop][meshio][medit]") {
    TetMesh mesh = read_mesh(test::data_path("cylinder.vtu"));
    Field refs{"medit:ref", 1, {}};
    for (std::size_t i = 0; i < mesh.points.size(); ++i) refs.values.push_back(static_cast<double>(i % 5));
    TetMesh with_refs = mesh;
    with_refs.point_fields = {refs};
    ScratchDir dir("meshio-medit");
    write_mesh(dir.file("m.mesh"), with_refs);
    write_mesh(dir.file("m.meshb"), with_refs);
    // meshio writes from ptet's files: ASCII, and binary (meshio writes version 4, 8-byte ints).
    const char* const script = R"(
import sys, meshio
mesh = meshio.read(sys.argv[1])
meshio.write(sys.argv[2] + '/back.mesh', mesh)
meshio.write(sys.argv[2] + '/back.meshb', mesh)
)";
    test::RunResult r;
    if (!run_with_meshio({"-c", kDumpScript, dir.file("m.mesh"), dir.file("ascii"), dir.file("m.meshb"), dir.file("binary")}, r)) return;
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(output_ends_with(r.out, "1 1\n"));  // medit:ref, meshio's name too
    for (const char* dump : {"ascii", "binary"}) {
        check_dumped_geometry(dir, dump, mesh);
        INFO(dump);
        CHECK(read_doubles(dir.file(std::string(dump) + ".field0")) == refs.values);
    }
    REQUIRE(run_with_meshio({"-c", script, dir.file("m.mesh"), dir.path()}, r));
    REQUIRE(r.exit_code == 0);
    for (const char* name : {"back.mesh", "back.meshb"}) {
        INFO(name);
        // meshio prints 16 significant digits in ASCII, which give these values back exactly.
        CHECK(first_difference(read_mesh(dir.file(name)), with_refs) == "");
    }
}

namespace {
// meshio reads FILE (ptet's), dumps its triangles and their gmsh:physical to OUT.triangles and
// OUT.tags, and writes the mesh again as ASCII Gmsh 2.2 (GMSH; meshio's 4.1 writer wants entity
// tags for each node) and Medit (MEDIT, the groups as references); prints the triangle count.
const char* const kTriangleScript = R"(
import sys, meshio, numpy as np
source, out, gmsh22, medit = sys.argv[1:5]
mesh = meshio.read(source)
blocks = [i for i, c in enumerate(mesh.cells) if c.type == 'triangle']
triangles = np.concatenate([mesh.cells[i].data for i in blocks])
tags = np.concatenate([mesh.cell_data['gmsh:physical'][i] for i in blocks])
triangles.astype('<f8').tofile(out + '.triangles')
tags.astype('<f8').tofile(out + '.tags')
meshio.write(gmsh22, mesh, file_format='gmsh22', binary=False)
mesh.cell_data['medit:ref'] = mesh.cell_data['gmsh:physical']
meshio.write(medit, mesh)
print(len(triangles))
)";
}  // namespace

TEST_CASE("meshio reads ptet's Gmsh triangles and their groups, and ptet reads them back from meshio's ASCII Gmsh and Medit files",
          "[interop][meshio][gmsh][medit][triangles]") {
    TetMesh mesh = read_mesh(test::data_path("cylinder.vtu"));
    mesh.triangles = test::boundary_tagged_in_turn(mesh, 3);
    mesh.triangles.names = {{1, "inlet"}, {2, "outlet"}, {3, "wall"}};
    ScratchDir dir("meshio-triangles");
    write_mesh(dir.file("m.msh"), mesh);
    test::RunResult r;
    if (!run_with_meshio({"-c", kTriangleScript, dir.file("m.msh"), dir.file("dump"), dir.file("ascii.msh"), dir.file("m.mesh")}, r)) return;
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(output_ends_with(r.out, std::to_string(mesh.triangles.size()) + "\n"));
    std::vector<double> corners, tags;
    for (const Triangle& t : mesh.triangles.corners) corners.insert(corners.end(), t.begin(), t.end());
    tags.assign(mesh.triangles.tags.begin(), mesh.triangles.tags.end());
    CHECK(read_doubles(dir.file("dump.triangles")) == corners);
    CHECK(read_doubles(dir.file("dump.tags")) == tags);
    for (const char* name : {"ascii.msh", "m.mesh"}) {
        INFO(name);
        const TetMesh back = read_mesh(dir.file(name));
        CHECK(back.tets == mesh.tets);
        CHECK(back.triangles.corners == mesh.triangles.corners);
        CHECK(back.triangles.tags == mesh.triangles.tags);
    }
    // meshio keeps the groups' names as field_data and writes them as $PhysicalNames.
    CHECK(read_mesh(dir.file("ascii.msh")).triangles.names == mesh.triangles.names);
}
