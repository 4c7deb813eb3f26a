// Round trips VTU <-> legacy VTK <-> Gmsh <-> TetGen <-> OFF: every chain must give back the very same mesh (vertex
// order, tet order, corner order, bit-identical values), and writers leave their input alone.
#include "converters/converters.h"
#include "mesh/topology.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

// Everything a format cannot carry removed, so that comparisons are exact.
TetMesh as_off_holds(TetMesh m) {
    m.cell_fields.clear();
    return m;
}

WriteOptions lossless_off() {
    WriteOptions o;
    o.all_fields = true;
    return o;
}

TetMesh write_and_read(const ScratchDir& dir, const TetMesh& mesh, const std::string& name,
                       const WriteOptions& options = {}) {
    const TetMesh before = mesh;
    write_mesh(dir.file(name), mesh, options);
    CHECK(first_difference(before, mesh).empty());  // the writer left its input untouched
    return read_mesh(dir.file(name));
}

}  // namespace

TEST_CASE("each format gives back what it wrote, bit for bit", "[converters][roundtrip]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(3);
    ScratchDir dir("roundtrip");
    CHECK(first_difference(mesh, write_and_read(dir, mesh, "m.vtu")) == "");
    CHECK(first_difference(mesh, write_and_read(dir, mesh, "m.vtk")) == "");
    CHECK(first_difference(mesh, write_and_read(dir, mesh, "m.ele")) == "");
    CHECK(first_difference(mesh, write_and_read(dir, mesh, "n.node")) == "");
    CHECK(first_difference(as_off_holds(mesh), write_and_read(dir, mesh, "m.off", lossless_off())) == "");
    CHECK(dir.files() == std::vector<std::string>{"m.ele", "m.face", "m.node", "m.off", "m.vtk", "m.vtu", "n.ele",
                                                  "n.face", "n.node"});
}

namespace {
// VTU -> TetGen -> OFF -> VTU -> OFF -> TetGen -> legacy VTK -> Gmsh -> VTU, compared with the
// original at each step.
void check_chain(const char* name) {
    const TetMesh original = read_mesh(test::data_path(name));
    ScratchDir dir("chain");
    TetMesh m = write_and_read(dir, original, "a.ele");
    CHECK(first_difference(original, m) == "");
    m = write_and_read(dir, m, "b.off", lossless_off());
    CHECK(first_difference(as_off_holds(original), m) == "");
    m = write_and_read(dir, m, "c.vtu");
    CHECK(first_difference(as_off_holds(original), m) == "");
    m = write_and_read(dir, m, "d.off", lossless_off());
    m = write_and_read(dir, m, "e.node");
    CHECK(first_difference(as_off_holds(original), m) == "");
    m = write_and_read(dir, m, "f.vtk");
    CHECK(first_difference(as_off_holds(original), m) == "");
    m = write_and_read(dir, m, "g.msh");  // these meshes' fields have 1 or 3 components: all kept
    CHECK(first_difference(as_off_holds(original), m) == "");
    m = write_and_read(dir, m, "h.vtu");
    CHECK(first_difference(as_off_holds(original), m) == "");
}
}  // namespace

TEST_CASE("a chain of all five formats reproduces cube.vtu", "[converters][roundtrip]") { check_chain("cube.vtu"); }
TEST_CASE("a chain of all five formats reproduces cylinder.vtu", "[converters][roundtrip]") { check_chain("cylinder.vtu"); }
TEST_CASE("a chain of all five formats reproduces post.vtu", "[converters][roundtrip]") { check_chain("post.vtu"); }
TEST_CASE("a chain of all five formats reproduces torus.vtu", "[converters][roundtrip]") { check_chain("torus.vtu"); }

TEST_CASE("a larger mesh survives VTU -> TetGen -> VTU", "[converters][roundtrip]") {
    const TetMesh original = read_mesh(test::data_path("dinosaur.vtu"));
    CHECK(original.tets.size() == 49973);
    ScratchDir dir("dinosaur");
    CHECK(first_difference(original, write_and_read(dir, original, "d.ele")) == "");
}

TEST_CASE("cell fields survive VTU and TetGen, and OFF drops them with a warning", "[converters][roundtrip]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(2);
    ScratchDir dir("cells");
    const WriteResult result = write_mesh(dir.file("m.off"), mesh, lossless_off());
    REQUIRE(result.warnings.size() == 1);
    CHECK(result.warnings[0].find("cell field") != std::string::npos);
    CHECK(read_mesh(dir.file("m.off")).cell_fields.empty());
}

TEST_CASE("OFF writes one field by default and names it", "[converters][off]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(2);
    ScratchDir dir("off-one");
    SECTION("the first point field by default") {
        const WriteResult result = write_mesh(dir.file("m.off"), mesh);
        CHECK(!result.warnings.empty());
        const TetMesh back = read_mesh(dir.file("m.off"));
        REQUIRE(back.point_fields.size() == 1);
        CHECK(back.point_fields[0].name == "f");
        CHECK(first_difference(TetMesh{mesh.points, mesh.tets, {mesh.point_fields[0]}, {}, {}}, back) == "");
    }
    SECTION("--field NAME, all its components") {
        WriteOptions o;
        o.field = "velocity";
        write_mesh(dir.file("m.off"), mesh, o);
        const TetMesh back = read_mesh(dir.file("m.off"));
        REQUIRE(back.point_fields.size() == 1);
        CHECK(back.point_fields[0].name == "velocity");
        CHECK(back.point_fields[0].components == 3);
    }
    SECTION("an unknown field is an error naming the known ones") {
        WriteOptions o;
        o.field = "nope";
        CHECK_THROWS_WITH(write_mesh(dir.file("m.off"), mesh, o), Catch::Contains("velocity") && Catch::Contains("nope"));
        CHECK(dir.files().empty());
    }
    SECTION("no point field: no column") {
        const TetMesh bare{mesh.points, mesh.tets, {}, {}, {}};
        write_mesh(dir.file("m.off"), bare);
        const std::string text = test::read_text(dir.file("m.off"));
        CHECK(text.substr(0, text.find('\n')) == std::to_string(mesh.points.size()) + " " + std::to_string(mesh.tets.size()));
        CHECK(text.find('#') == std::string::npos);
        CHECK(first_difference(bare, read_mesh(dir.file("m.off"))) == "");
    }
}

TEST_CASE("writing is deterministic", "[converters]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(2);
    ScratchDir dir("determinism");
    for (const char* ext : {".vtu", ".vtk", ".msh", ".node", ".off"}) {
        write_mesh(dir.file(std::string("a") + ext), mesh);
        write_mesh(dir.file(std::string("b") + ext), mesh);
        CHECK(test::read_text(dir.file(std::string("a") + ext)) == test::read_text(dir.file(std::string("b") + ext)));
    }
}

TEST_CASE("the surface OFF holds the outward boundary over the boundary vertices", "[converters][off]") {
    const TetMesh mesh = test::cube_of_tets(2);
    ScratchDir dir("surface");
    WriteOptions o;
    o.surface = true;
    write_mesh(dir.file("s.off"), mesh, o);
    const std::string text = test::read_text(dir.file("s.off"));
    // 26 of the 27 grid vertices lie on the boundary; 6 sides of 4 squares of 2 triangles.
    CHECK(text.rfind("OFF\n26 48 0\n", 0) == 0);
    CHECK_THROWS_WITH(read_mesh(dir.file("s.off")), Catch::Contains("surface") && Catch::Contains("tetgen"));
    CHECK_THROWS_WITH(write_mesh(dir.file("s.vtu"), mesh, o), Catch::Contains(".off"));
}

TEST_CASE("the extension table", "[converters]") {
    CHECK(format_for_path("a/b.VTU").name == "vtu");
    CHECK(format_for_path("b.ele").name == "tetgen");
    CHECK(format_for_path("b.node").name == "tetgen");
    CHECK(format_for_path("b.off").name == "off");
    CHECK(format_for_path("b.VTK").name == "vtk");
    CHECK(format_for_path("b.msh").name == "gmsh");
    CHECK_FALSE(is_mesh_path("b.stl"));
    CHECK_THROWS_WITH(format_for_path("b.stl"), Catch::Contains(".vtu") && Catch::Contains(".vtk") && Catch::Contains(".msh") && Catch::Contains(".node") &&
                                                   Catch::Contains(".ele") && Catch::Contains(".off") &&
                                                   Catch::Contains("'.stl'"));
}

namespace {
// mesh_with_all_kinds_of_fields(n) with its boundary as tagged triangles: tag 1 to 6 by the
// side of the cube a face lies on, some tags named.
TetMesh with_tagged_boundary(int n) {
    TetMesh m = test::mesh_with_all_kinds_of_fields(n);
    for (const BoundaryFace& f : boundary_faces(m.tets)) {
        const Vec3 &a = m.points[f.corners[0]], &b = m.points[f.corners[1]], &c = m.points[f.corners[2]];
        std::int32_t side = 0;
        for (int k = 0; k < 3; ++k) {
            if (a[k] == b[k] && b[k] == c[k]) side = static_cast<std::int32_t>(1 + 2 * k + (a[k] > 0.5 ? 1 : 0));
        }
        m.triangles.corners.push_back(f.corners);
        m.triangles.tags.push_back(side);
    }
    m.triangles.names = {{1, "inlet"}, {2, "outlet"}, {5, "wall \"bottom\""}};
    return m;
}
}  // namespace

TEST_CASE("tagged triangles survive Gmsh, Medit and TetGen, and the other formats warn that they drop them", "[converters][roundtrip][triangles]") {
    const TetMesh mesh = with_tagged_boundary(3);
    REQUIRE(mesh.triangles.size() == 6 * 2 * 9);
    ScratchDir dir("triangles");
    // Gmsh keeps the names too (a '"' in a name is written as '_', with a warning).
    TetMesh renamed = mesh;
    renamed.triangles.names[2].name = "wall _bottom_";
    const WriteResult w = write_mesh(dir.file("m.msh"), mesh);
    CHECK(w.warnings.size() >= 1);
    TetMesh msh = read_mesh(dir.file("m.msh"));
    // Gmsh's data sections hold 1, 3 or 9 components: compare the geometry and the triangles.
    CHECK(msh.points == mesh.points);
    CHECK(msh.tets == mesh.tets);
    CHECK(msh.triangles.corners == mesh.triangles.corners);
    CHECK(msh.triangles.tags == mesh.triangles.tags);
    CHECK(msh.triangles.names == renamed.triangles.names);
    // Medit and TetGen keep corners and tags; they have no place for the names.
    TetMesh unnamed = mesh;
    unnamed.triangles.names.clear();
    for (const char* name : {"m.mesh", "m.meshb", "m.ele"}) {
        INFO(name);
        const WriteResult r = write_mesh(dir.file(name), mesh);
        CHECK(std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& s) {
            return s.find("names of the tagged triangles' tags are not written") != std::string::npos;
        }));
        CHECK(first_difference(read_mesh(dir.file(name)), unnamed) == "");
    }
    // A chain through all three and back.
    TetMesh m = write_and_read(dir, unnamed, "a.msh");
    m = write_and_read(dir, m, "b.mesh");
    m = write_and_read(dir, m, "c.node");
    m = write_and_read(dir, m, "d.meshb");
    CHECK(m.triangles.corners == unnamed.triangles.corners);
    CHECK(m.triangles.tags == unnamed.triangles.tags);
    for (const char* name : {"m.vtu", "m.vtk", "m.off"}) {
        INFO(name);
        const WriteResult r = write_mesh(dir.file(name), mesh, lossless_off());
        CHECK(std::any_of(r.warnings.begin(), r.warnings.end(), [](const std::string& s) {
            return s.find("the 108 tagged triangles (boundary patches) are not written") != std::string::npos;
        }));
        CHECK(read_mesh(dir.file(name)).triangles.empty());
    }
}

TEST_CASE("TetGen's .face of a mesh without tagged triangles holds its boundary and reads back as none", "[converters][tetgen][triangles]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(2);
    ScratchDir dir("face");
    write_mesh(dir.file("m.ele"), mesh);
    const std::string face = test::read_text(dir.file("m.face"));
    CHECK(face.rfind("# ptet: the boundary, outward", 0) == 0);
    CHECK(face.find("\n48 1\n") != std::string::npos);  // 6 sides x 4 squares x 2 triangles
    CHECK(first_difference(read_mesh(dir.file("m.ele")), mesh) == "");
    // The same faces without ptet's comment (as tetgen writes them) are the tagged triangles.
    test::write_text(dir.file("m.face"), face.substr(face.find('\n') + 1));
    const TetMesh tagged = read_mesh(dir.file("m.node"));
    CHECK(tagged.triangles.size() == 48);
    CHECK(test::triangles_are_the_boundary(tagged));
    CHECK(std::all_of(tagged.triangles.tags.begin(), tagged.triangles.tags.end(), [](std::int32_t t) { return t == 1; }));
}
