// Real clients: TetGen reads what ptet writes (and meshes its surface OFF), meshio reads ptet's
// VTU and TetGen files with the same values, and ptet reads files written by meshio and TetGen.
// Skipped, with a warning, where tetgen or meshio is not installed (scripts/setup.sh installs both).
#include "converters/converters.h"
#include "mesh/validity.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <cstring>
#include <fstream>
#include <regex>

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

// Debian's meshio is installed for the system interpreter, not for any other python on PATH.
const char* const kPython = "/usr/bin/python3";

bool have_meshio() {
    static const bool ok = test::run_program(kPython, {"-c", "import meshio"}).exit_code == 0;
    return ok;
}

std::int64_t count_in(const std::string& text, const std::string& label) {
    std::smatch m;
    if (!std::regex_search(text, m, std::regex(label + ":\\s+([0-9]+)"))) return -1;
    return std::stoll(m[1]);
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

// meshio reads FILE and dumps its points, tets and point arrays (sorted by name) as raw float64.
const char* const kDumpScript = R"(
import sys, meshio, numpy as np
mesh = meshio.read(sys.argv[1])
out = sys.argv[2]
np.asarray(mesh.points, dtype='<f8').tofile(out + '.points')
np.concatenate([c.data for c in mesh.cells if c.type == 'tetra']).astype('<f8').tofile(out + '.tets')
for i, name in enumerate(mesh.point_data):
    np.asarray(mesh.point_data[name], dtype='<f8').tofile(out + '.field%d' % i)
print(len(mesh.point_data))
)";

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
    if (!test::program_available("tetgen")) {
        WARN("tetgen is not installed: skipped");
        return;
    }
    ScratchDir dir("tetgen-p");
    const TetMesh mesh = read_mesh(test::data_path("cylinder.vtu"));
    const auto c = test::run_ptet({"convert", test::data_path("cylinder.vtu"), dir.file("s.off"), "--surface"});
    REQUIRE(c.exit_code == 0);
    const auto r = test::run_program("tetgen", {"-pqQ", dir.file("s.off")});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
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
    if (!have_meshio()) {
        WARN("meshio is not installed for " << kPython << ": skipped");
        return;
    }
    const TetMesh mesh = read_mesh(test::data_path("cylinder.vtu"));
    ScratchDir dir("meshio-read");
    for (const char* name : {"m.vtu", "m.node"}) {
        INFO(name);
        write_mesh(dir.file(name), mesh);
        const auto r = test::run_program(kPython, {"-c", kDumpScript, dir.file(name), dir.file("dump")});
        INFO(r.err);
        REQUIRE(r.exit_code == 0);
        CHECK(read_doubles(dir.file("dump.points")) == flat_points(mesh));
        CHECK(read_doubles(dir.file("dump.tets")) == flat_tets(mesh));
        if (std::string(name) == "m.vtu") {
            // meshio keeps the arrays by name, in the file's order: velocity (3), vel_norm.
            REQUIRE(std::stoi(r.out) == 2);
            CHECK(read_doubles(dir.file("dump.field0")) == mesh.point_fields[0].values);
            CHECK(read_doubles(dir.file("dump.field1")) == mesh.point_fields[1].values);
        } else {
            // TetGen attributes are single columns in meshio: tetgen:attr1..4.
            REQUIRE(std::stoi(r.out) == 4);
            const auto& velocity = mesh.point_fields[0].values;
            const auto column = read_doubles(dir.file("dump.field1"));
            REQUIRE(column.size() == mesh.points.size());
            for (std::size_t i = 0; i < column.size(); ++i) REQUIRE(column[i] == velocity[3 * i + 1]);
            CHECK(read_doubles(dir.file("dump.field3")) == mesh.point_fields[1].values);
        }
    }
}

TEST_CASE("ptet reads VTU and TetGen files written by meshio", "[interop][meshio]") {
    if (!have_meshio()) {
        WARN("meshio is not installed for " << kPython << ": skipped");
        return;
    }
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
    const auto r = test::run_program(kPython, {"-c", script, test::data_path("post.vtu"), dir.path()});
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
