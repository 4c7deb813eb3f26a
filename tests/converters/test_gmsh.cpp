// Gmsh MSH files: a file another program wrote, bit-exact round trips, and bad input (meshio as
// an independent writer and reader is in test_interop.cpp).
#include "common/error.h"
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

// One tet over four nodes tagged 10, 20, 30, 40, MSH 2.2 ASCII; `elements` and `extra` replace
// the element section and follow it.
std::string one_tet(const std::string& elements = "1\n7 4 2 0 1 10 20 30 40\n", const std::string& extra = "") {
    return "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n10 0 0 0\n20 1 0 0\n30 0 1 0\n40 0 0 1\n$EndNodes\n$Elements\n" +
           elements + "$EndElements\n" + extra;
}

}  // namespace

TEST_CASE("a Gmsh file another program wrote reads as its VTU version", "[converters][gmsh]") {
    std::vector<std::string> notes;
    const TetMesh msh = test::read_noting(test::data_path("gmsh/cube.msh"), notes);
    const TetMesh vtu = read_mesh(test::data_path("cube.vtu"));
    test::check_same_geometry(msh, vtu, 1e-15);
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("60 2-node lines, 300 3-node triangles, 152 points") != std::string::npos);
}

TEST_CASE("ptet's Gmsh files read back bit for bit, fields of 1, 3 and 9 components kept", "[converters][gmsh]") {
    TetMesh mesh = test::mesh_with_all_kinds_of_fields(2);
    ScratchDir dir("gmsh-ptet");
    // Gmsh's data sections hold 1, 3 or 9 components: others are split, with a warning.
    std::vector<Field> kept_points, kept_cells;
    for (const auto& f : mesh.point_fields) {
        if (f.components == 1 || f.components == 3 || f.components == 9) kept_points.push_back(f);
    }
    for (const auto& f : mesh.cell_fields) {
        if (f.components == 1 || f.components == 3 || f.components == 9) kept_cells.push_back(f);
    }
    TetMesh plain = mesh;
    plain.point_fields = kept_points;
    plain.cell_fields = kept_cells;
    REQUIRE(write_mesh(dir.file("p.msh"), plain).warnings.empty());
    CHECK(test::read_text(dir.file("p.msh")).rfind("$MeshFormat\n2.2 1 8\n", 0) == 0);
    CHECK(first_difference(read_mesh(dir.file("p.msh")), plain) == "");
    write_mesh(dir.file("q.msh"), plain);
    CHECK(test::read_text(dir.file("p.msh")) == test::read_text(dir.file("q.msh")));  // deterministic

    // A 2-component cell field: NAME:0 and NAME:1.
    bool split = false;
    for (const auto& f : mesh.cell_fields) split = split || f.components == 2;
    REQUIRE(split);
    const WriteResult written = write_mesh(dir.file("s.msh"), mesh);
    REQUIRE(written.warnings.size() == 1);
    CHECK(written.warnings[0].find("written as") != std::string::npos);
    const TetMesh back = read_mesh(dir.file("s.msh"));
    CHECK(back.points == mesh.points);
    CHECK(back.tets == mesh.tets);
    std::size_t columns = 0;
    for (const auto& f : back.cell_fields) columns += static_cast<std::size_t>(f.components);
    std::size_t expected = 0;
    for (const auto& f : mesh.cell_fields) expected += static_cast<std::size_t>(f.components);
    CHECK(columns == expected);
    CHECK(dir.files() == std::vector<std::string>{"p.msh", "q.msh", "s.msh"});
}

TEST_CASE("Gmsh files: sparse node tags in any order, other sections skipped, the last time step kept", "[converters][gmsh]") {
    const std::string text =
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"volume\"\n$EndPhysicalNames\n"
        "$Nodes\n5\n900 0 0 1\n7 0 0 0\n1000000 1 0 0\n5 0 1 0\n6 9 9 9\n$EndNodes\n"
        "$Elements\n3\n1 15 2 0 1 7\n2 2 2 0 1 7 1000000 5\n3 4 2 1 1 7 1000000 5 900\n$EndElements\n"
        "$NodeData\n1\n\"p\"\n1\n0\n3\n0\n1\n5\n7 1\n1000000 2\n5 3\n900 4\n6 5\n$EndNodeData\n"
        "$NodeData\n1\n\"p\"\n1\n1\n3\n1\n1\n5\n7 10\n1000000 20\n5 30\n900 40\n6 50\n$EndNodeData\n"
        "$ElementData\n1\n\"m\"\n1\n0\n3\n0\n3\n2\n3 1 2 3\n2 7 7 7\n$EndElementData\n"
        "$Comments\nanything $Nodes\n$EndComments\n";
    ScratchDir dir("gmsh-sparse");
    test::write_text(dir.file("m.msh"), text);
    std::vector<std::string> notes;
    const TetMesh m = test::read_noting(dir.file("m.msh"), notes);
    REQUIRE(m.points.size() == 5);
    CHECK(m.points[0] == Vec3{0, 0, 1});  // in the order the nodes come
    REQUIRE(m.tets.size() == 1);
    CHECK(m.tets[0] == Tet{1, 2, 3, 0});
    REQUIRE(m.point_fields.size() == 1);
    CHECK(m.point_fields[0].values == std::vector<double>{40, 10, 20, 30, 50});
    REQUIRE(m.cell_fields.size() == 1);
    CHECK(m.cell_fields[0].values == std::vector<double>{1, 2, 3});  // the triangle's entry dropped
    REQUIRE(notes.size() == 2);
    CHECK(notes[1].find("kept the last of 2 time steps of p") != std::string::npos);
}

TEST_CASE("every truncation of a Gmsh file is refused or reads what it holds", "[converters][gmsh][bad]") {
    TetMesh mesh = test::mesh_with_all_kinds_of_fields(1);
    mesh.cell_fields.erase(std::remove_if(mesh.cell_fields.begin(), mesh.cell_fields.end(), [](const Field& f) { return f.components == 2; }),
                           mesh.cell_fields.end());
    mesh.point_fields.erase(std::remove_if(mesh.point_fields.begin(), mesh.point_fields.end(),
                                           [](const Field& f) { return f.components != 1 && f.components != 3 && f.components != 9; }),
                            mesh.point_fields.end());
    ScratchDir dir("gmsh-truncated");
    write_mesh(dir.file("whole.msh"), mesh);
    const std::string whole = test::read_text(dir.file("whole.msh"));
    const std::size_t read = test::check_truncations(whole, ".msh", mesh, [&](std::size_t n) {
        // Only just after a section's end mark, or its line's end.
        const std::string before = whole.substr(0, n);
        const std::size_t mark = before.rfind("$End");
        if (mark == std::string::npos) return false;
        const std::string end = before.substr(mark);
        return end == "$EndElements" || end == "$EndNodeData" || end == "$EndElementData" || end == "$EndElements\n" ||
               end == "$EndNodeData\n" || end == "$EndElementData\n";
    });
    // After $EndElements and after each data section's end mark, with or without its newline
    // (the whole file itself is not among the cuts).
    CHECK(read == 2 * (1 + mesh.point_fields.size() + mesh.cell_fields.size()) - 1);
}

TEST_CASE("bad Gmsh files are refused with the place and what was expected", "[converters][gmsh][bad]") {
    test::check_refused("m.msh", "hello\n", {"line 1: expected a section ($MeshFormat, $Nodes, $Elements, ...), found 'hello'"});
    test::check_refused("m.msh", "$Nodes\n", {"expected $MeshFormat first, found $Nodes"});
    test::check_refused("m.msh", "$MeshFormat\n4 0 8\n$EndMeshFormat\n", {"expected MSH format version 4.1 or 2.2, found 4", "Gmsh: it writes 4.1"});
    test::check_refused("m.msh", "$MeshFormat\n2.2 1 8\n", {"$MeshFormat, line 3: expected the binary int 1, found the end of the file"});
    test::check_refused("m.msh", std::string("$MeshFormat\n2.2 1 8\n") + std::string("\0\0\0\1", 4) + "\n$EndMeshFormat\n",
                        {"expected the binary int 1 of a little-endian file", "a big-endian file?"});
    test::check_refused("m.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n2000000000\n1 0 0 0\n$EndNodes\n",
                        {"expected 2000000000 nodes", "too few to hold them"});
    test::check_refused("m.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 nan\n$EndNodes\n",
                        {"expected finite coordinates, found NaN at node 1"});
    test::check_refused("m.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$Elements\n",
                        {"$Nodes, line 7: expected $EndNodes, found '$Elements'"});
    test::check_refused("m.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n2\n1 0 0 0\n1 1 1 1\n$EndNodes\n$Elements\n0\n$EndElements\n",
                        {"expected each node tag once, found 1 twice"});
    test::check_refused("m.msh", one_tet("1\n7 99 2 0 1 10 20 30 40\n"), {"expected a known element type", "found type 99"});
    test::check_refused("m.msh", one_tet("1\n7 4 2 0 1 10 20 30 41\n"), {"expected node tags of existing nodes, found 41 in element 7"});
    test::check_refused("m.msh", one_tet("1\n7 5 2 0 1 10 20 30 40 10 20 30 40\n"),
                        {"$Elements: expected only 4-node tetrahedra (type 4), found 1 elements of type 5 (8-node hexahedron)"});
    test::check_refused("m.msh", one_tet("1\n7 11 2 0 1 10 20 30 40 10 20 30 40 10 20\n"),
                        {"10-node tetrahedron", "--linearize keeps the corners of 10-node tetrahedra"});
    test::check_refused("m.msh", one_tet("1\n7 4 2 0 1 10 20 30 40\n", "$NodeData\n1\n\"p\"\n1\n0\n3\n0\n1\n2\n10 1\n20 2\n$EndNodeData\n"),
                        {"$NodeData p: expected a value for each of the 4 nodes, found 2"});
    test::check_refused("m.msh", one_tet("1\n7 4 2 0 1 10 20 30 40\n", "$NodeData\n1\n\"p\"\n1\n0\n3\n0\n12\n1\n10 1\n$EndNodeData\n"),
                        {"expected the number of components of p (a whole number from 1 to 9), found '12'"});
    test::check_refused("m.msh", one_tet("1\n7 4 2 0 1 10 20 30 40\n", "$Periodic\n1\n"), {"expected $EndPeriodic, found the end of the file"});
    test::check_refused("m.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n0\n$EndNodes\n", {"expected an $Elements section, found none"});
}

TEST_CASE("a 10-node tet in a Gmsh file keeps its corners with linearize", "[converters][gmsh]") {
    ScratchDir dir("gmsh-quadratic");
    test::write_text(dir.file("q.msh"), one_tet("1\n7 11 2 0 1 10 20 30 40 10 20 30 40 10 20\n"));
    ReadOptions o;
    o.linearize = true;
    const TetMesh m = read_mesh(dir.file("q.msh"), o);
    REQUIRE(m.tets.size() == 1);
    CHECK(m.tets[0] == Tet{0, 1, 2, 3});
}
