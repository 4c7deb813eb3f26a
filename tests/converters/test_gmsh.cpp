// Gmsh MSH files: a file another program wrote, bit-exact round trips, and bad input (meshio as
// an independent writer and reader is in test_interop.cpp).
#include "common/error.h"
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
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
    CHECK(notes[0].find("other than triangles (60 2-node lines, 152 points)") != std::string::npos);
    // Its 300 triangles, in no physical group (tag 0), are the cube's boundary.
    CHECK(msh.triangles.size() == 300);
    CHECK(test::triangles_are_the_boundary(msh));
    CHECK(std::all_of(msh.triangles.tags.begin(), msh.triangles.tags.end(), [](std::int32_t t) { return t == 0; }));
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

TEST_CASE("Gmsh files: sparse node tags in any order, other sections skipped, the last time step kept, a named group kept", "[converters][gmsh]") {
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
    // Group 1 on every tet is what a writer without groups puts there, but this one has a name.
    REQUIRE(m.cell_fields.size() == 2);
    CHECK(m.cell_fields[0].name == "gmsh:physical");
    CHECK(m.cell_fields[0].values == std::vector<double>{1});
    CHECK(m.cell_fields[0].labels == std::vector<FieldLabel>{{1, "volume"}});
    CHECK(m.cell_fields[1].values == std::vector<double>{1, 2, 3});  // the triangle's entry dropped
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

namespace {

// The region fields of a mesh read from two_regions.msh: each tet's group and entity must be
// those of the box it lies in (x < 1: group 7, entity 1; x > 1: group 9, entity 2).
void check_regions_by_side(const TetMesh& m, const std::string& group_field, const std::string& entity_field) {
    const Field* group = m.find_cell_field(group_field);
    REQUIRE(group);
    const Field* entity = entity_field.empty() ? nullptr : m.find_cell_field(entity_field);
    REQUIRE((entity_field.empty() || entity));
    std::size_t left = 0, right = 0;
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        double x = 0;
        for (VertexId v : m.tets[t]) x += m.points[static_cast<std::size_t>(v)][0] / 4;
        const bool is_left = x < 1;
        (is_left ? left : right) += 1;
        INFO("tet " << t << " at x = " << x);
        CHECK(group->values[t] == (is_left ? 7 : 9));
        if (entity) CHECK(entity->values[t] == (is_left ? 1 : 2));
    }
    CHECK(left > 0);
    CHECK(right > 0);
}

}  // namespace

TEST_CASE("Gmsh's physical groups and entities become cell fields and are written back as tags", "[converters][gmsh]") {
    const TetMesh m = read_mesh(test::data_path("gmsh/two_regions.msh"));
    REQUIRE(m.tets.size() == 200);
    REQUIRE(m.cell_fields.size() == 2);
    CHECK(m.cell_fields[0].name == "gmsh:physical");
    CHECK(m.cell_fields[1].name == "gmsh:geometrical");
    check_regions_by_side(m, "gmsh:physical", "gmsh:geometrical");

    // Written back (MSH 2.2) as the elements' tags, not as data sections, and read back exactly.
    ScratchDir dir("gmsh-regions");
    REQUIRE(write_mesh(dir.file("back.msh"), m).warnings.empty());
    CHECK(test::read_text(dir.file("back.msh")).find("$ElementData") == std::string::npos);
    CHECK(first_difference(read_mesh(dir.file("back.msh")), m) == "");

    // Beside other cell fields, the tags come first, as meshio reads them.
    TetMesh with_data = m;
    with_data.cell_fields.insert(with_data.cell_fields.begin(), Field{"quality", 1, std::vector<double>(m.tets.size(), 0.5)});
    write_mesh(dir.file("data.msh"), with_data);
    const TetMesh data_back = read_mesh(dir.file("data.msh"));
    REQUIRE(data_back.cell_fields.size() == 3);
    CHECK(data_back.cell_fields[0].name == "gmsh:physical");
    CHECK(data_back.cell_fields[2].name == "quality");
    CHECK(test::same_field(data_back.cell_fields[2], with_data.cell_fields[0]));

    // A field that cannot be tags (not whole numbers) stays data; the tets go in group 1.
    TetMesh fractional = m;
    fractional.cell_fields[0].values[0] = 7.5;
    write_mesh(dir.file("fractional.msh"), fractional);
    const TetMesh fractional_back = read_mesh(dir.file("fractional.msh"));
    CHECK(fractional_back.cell_fields[0].name == "gmsh:geometrical");  // the tags, first
    CHECK(test::same_field(fractional_back.cell_fields[1], fractional.cell_fields[0]));
}

TEST_CASE("Gmsh's volume group names ($PhysicalNames) are the group field's labels, written back and read back", "[converters][gmsh]") {
    const TetMesh m = read_mesh(test::data_path("gmsh/two_regions.msh"));
    const Field* group = m.find_cell_field("gmsh:physical");
    REQUIRE(group);
    // As Gmsh 4.8 wrote them (meshio's field_data: {"solid": [7, 3], "fluid": [9, 3]}).
    CHECK(group->labels == std::vector<FieldLabel>{{7, "solid"}, {9, "fluid"}});
    CHECK(m.find_cell_field("gmsh:geometrical")->labels.empty());

    ScratchDir dir("gmsh-names");
    REQUIRE(write_mesh(dir.file("back.msh"), m).warnings.empty());
    const std::string text = test::read_text(dir.file("back.msh"));
    CHECK(text.find("$EndMeshFormat\n$PhysicalNames\n2\n3 7 \"solid\"\n3 9 \"fluid\"\n$EndPhysicalNames\n$Nodes\n") != std::string::npos);
    CHECK(read_mesh(dir.file("back.msh")).find_cell_field("gmsh:physical")->labels == group->labels);

    // Names of other dimensions are not the tets'; spaces, a CR LF and trailing blanks are read;
    // a quote in a name is written as '_' with a warning.
    const std::string names_text =
        "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n4\n2 5 \"wall\"\n3 5 \"left  part\"\r\n3 6 \"right\" \t\n3 8 \"\"\n"
        "$EndPhysicalNames\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n"
        "$Elements\n2\n1 4 2 5 1 1 2 3 4\n2 4 2 6 1 2 3 4 5\n$EndElements\n";
    test::write_text(dir.file("n.msh"), names_text);
    TetMesh named = read_mesh(dir.file("n.msh"));
    REQUIRE(named.cell_fields.size() == 1);
    CHECK(named.cell_fields[0].labels == std::vector<FieldLabel>{{5, "left  part"}, {6, "right"}, {8, ""}});
    named.cell_fields[0].labels[1].name = "say \"right\"";
    const WriteResult written = write_mesh(dir.file("q.msh"), named);
    REQUIRE(written.warnings.size() == 1);
    CHECK(written.warnings[0] == "physical group 'say _right_': '\"' and control bytes in its name are written as '_'");
    CHECK(read_mesh(dir.file("q.msh")).cell_fields[0].labels == std::vector<FieldLabel>{{5, "left  part"}, {6, "say _right_"}, {8, ""}});

    // Medit and TetGen have no place for names: written without them, with a warning.
    for (const char* file : {"m.mesh", "m.ele", "m.vtk"}) {
        INFO(file);
        const WriteResult w = write_mesh(dir.file(file), m);
        REQUIRE(w.warnings.size() == 1);
        CHECK(w.warnings[0].find("the names of values of cell field 'gmsh:physical' are not written: ") == 0);
        CHECK(w.warnings[0].find(" has no place for them (.msh, .vtu and .ptet.h5 keep them)") != std::string::npos);
    }
    CHECK(read_mesh(dir.file("m.mesh")).find_cell_field("medit:ref")->labels.empty());
    // Names of a field Gmsh does not write as tags are not written either.
    TetMesh other = m;
    other.cell_fields[1].labels = {{1, "left box"}};
    const WriteResult w = write_mesh(dir.file("other.msh"), other);
    REQUIRE(w.warnings.size() == 1);
    CHECK(w.warnings[0] == "the names of values of field 'gmsh:geometrical' are not written: Gmsh keeps those of the group tags only");
}

TEST_CASE("bad or cut $PhysicalNames sections are refused with the place", "[converters][gmsh][bad]") {
    const std::string head = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n";
    test::check_refused("m.msh", head + "$PhysicalNames\n2000000000\n3 1 \"a\"\n$EndPhysicalNames\n",
                        {"$PhysicalNames", "expected 2000000000 physical names", "too few to hold them"});
    test::check_refused("m.msh", head + "$PhysicalNames\n1\n3 1 a\n$EndPhysicalNames\n",
                        {"$PhysicalNames, line 6: expected the name of physical group 1 in double quotes, found 'a'"});
    test::check_refused("m.msh", head + "$PhysicalNames\n1\n4 1 \"a\"\n$EndPhysicalNames\n",
                        {"expected the dimension of a physical group (a whole number from 0 to 3), found '4'"});
    test::check_refused("m.msh", head + "$PhysicalNames\n2\n3 1 \"a\"\n3 1 \"b\"\n$EndPhysicalNames\n",
                        {"expected each volume group's name once, found group 1 twice"});
    test::check_refused("m.msh", head + "$PhysicalNames\n1\n3 1 \"a\"\n$PhysicalNames\n",
                        {"expected $EndPhysicalNames, found '$PhysicalNames'"});
    test::check_refused("m.msh", head + "$PhysicalNames\n0\n$EndPhysicalNames\n$PhysicalNames\n0\n$EndPhysicalNames\n",
                        {"expected one $PhysicalNames section, found another"});
    test::check_refused("m.msh", head + "$PhysicalNames\n1\n3 1\n",
                        {"line 6: expected the name of physical group 1 in double quotes, found ''"});
    test::check_refused("m.msh", head + "$PhysicalNames\n1\n3 1 \"" + std::string(100, 'x') + "\n",
                        {"in double quotes, found '\"" + std::string(39, 'x') + "...'"});
}

TEST_CASE("region tags cross between Gmsh, Medit and TetGen: physical groups become references and back", "[converters][gmsh][medit]") {
    const TetMesh m = read_mesh(test::data_path("gmsh/two_regions.msh"));
    ScratchDir dir("gmsh-medit-regions");
    write_mesh(dir.file("m.mesh"), m);
    const TetMesh medit = read_mesh(dir.file("m.mesh"));
    check_regions_by_side(medit, "medit:ref", "gmsh:geometrical");  // the entities in the .sol
    CHECK(medit.cell_fields.size() == 2);

    write_mesh(dir.file("again.msh"), medit);
    const TetMesh again = read_mesh(dir.file("again.msh"));
    check_regions_by_side(again, "gmsh:physical", "gmsh:geometrical");
    CHECK(again.cell_fields.size() == 2);

    // TetGen's region attributes (tetgen:ref) become either format's tags too.
    TetMesh tetgen = m;
    tetgen.cell_fields = {m.cell_fields[0]};
    tetgen.cell_fields[0].name = "tetgen:ref";
    write_mesh(dir.file("t.mesh"), tetgen);
    write_mesh(dir.file("t.msh"), tetgen);
    check_regions_by_side(read_mesh(dir.file("t.mesh")), "medit:ref", "");
    check_regions_by_side(read_mesh(dir.file("t.msh")), "gmsh:physical", "");
    CHECK(read_mesh(dir.file("t.msh")).cell_fields.size() == 1);
}

TEST_CASE("Gmsh tags: one group 0 or 1 is no region, an $ElementData of the name wins, a volume in two groups keeps the first",
          "[converters][gmsh]") {
    ScratchDir dir("gmsh-tags");
    // MSH 2.2 ASCII: tags "physical entity" per element.
    const std::string two_tets = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n5\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n5 1 1 1\n$EndNodes\n"
                                 "$Elements\n2\n1 4 TAGS1 1 2 3 4\n2 4 TAGS2 2 3 4 5\n$EndElements\n";
    const auto with_tags = [&](const std::string& a, const std::string& b) {  // each tet's tags, counted
        const auto counted = [](const std::string& tags) {
            std::size_t n = 0;
            for (std::size_t i = 0; i < tags.size(); ++i) n += tags[i] != ' ' && (i == 0 || tags[i - 1] == ' ');
            return std::to_string(n) + (tags.empty() ? "" : " " + tags);
        };
        std::string s = two_tets;
        s.replace(s.find("TAGS1"), 5, counted(a));
        s.replace(s.find("TAGS2"), 5, counted(b));
        return s;
    };
    const auto fields_of = [&](const std::string& text, std::vector<std::string>* notes = nullptr) {
        test::write_text(dir.file("t.msh"), text);
        std::vector<std::string> n;
        const TetMesh m = test::read_noting(dir.file("t.msh"), n);
        if (notes) *notes = n;
        std::vector<std::string> names;
        for (const auto& f : m.cell_fields) names.push_back(f.name + "=" + std::to_string(static_cast<int>(f.values[0])) + "," +
                                                           std::to_string(static_cast<int>(f.values[1])));
        return names;
    };
    CHECK(fields_of(with_tags("0 0", "0 0")).empty());  // meshio's tags without regions
    CHECK(fields_of(with_tags("1 1", "1 1")).empty());  // ptet's
    CHECK(fields_of(with_tags("3 1", "3 1")) == std::vector<std::string>{"gmsh:physical=3,3"});
    CHECK(fields_of(with_tags("1 1", "2 1")) == std::vector<std::string>{"gmsh:physical=1,2"});
    CHECK(fields_of(with_tags("1 4", "1 5")) == std::vector<std::string>{"gmsh:geometrical=4,5"});
    // A tet with one tag has a group and no entity; with none, neither.
    CHECK(fields_of(with_tags("4", "")) == std::vector<std::string>{"gmsh:physical=4,0"});

    std::vector<std::string> notes;
    const std::string data = "$ElementData\n1\n\"gmsh:physical\"\n1\n0\n3\n0\n1\n2\n1 10\n2 20\n$EndElementData\n";
    CHECK(fields_of(with_tags("3 1", "4 1") + data, &notes) == std::vector<std::string>{"gmsh:physical=10,20"});
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("kept the $ElementData gmsh:physical, not the element tags of that name") != std::string::npos);

    // MSH 4.1: the groups come from $Entities; volume 2 is in groups 5 and 6.
    const std::string v41 =
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 2\n1 0 0 0 1 1 1 1 4 0\n2 0 0 0 1 1 1 2 5 6 1 -3\n$EndEntities\n"
        "$Nodes\n1 5 1 5\n3 1 0 5\n1\n2\n3\n4\n5\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 1 1\n$EndNodes\n"
        "$Elements\n2 2 1 2\n3 1 4 1\n1 1 2 3 4\n3 2 4 1\n2 2 3 4 5\n$EndElements\n";
    CHECK(fields_of(v41, &notes) == std::vector<std::string>{"gmsh:physical=4,5", "gmsh:geometrical=1,2"});
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("volumes in several physical groups, their tets keep the first: 2 (2)") != std::string::npos);
}

TEST_CASE("bad or cut $Entities sections are refused with the place", "[converters][gmsh][bad]") {
    const std::string head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";
    test::check_refused("m.msh", head + "$Entities\n0 0 0 2000000000\n1 0 0 0 1 1 1 0 0\n$EndEntities\n",
                        {"$Entities", "expected 2000000000 entities of dimension 3", "too few to hold them"});
    test::check_refused("m.msh", head + "$Entities\n0 0 0 2\n1 0 0 0 1 1 1 0 0\n1 0 0 0 1 1 1 0 0\n$EndEntities\n",
                        {"expected each volume entity once, found 1 twice"});
    test::check_refused("m.msh", head + "$Entities\n0 0 0 1\n1 0 0 0 1 1 1 3000000000 0\n$EndEntities\n",
                        {"expected 3000000000 physical groups of entity 1 of dimension 3"});
    test::check_refused("m.msh", head + "$Entities\n0 0 0 1\n1 0 0 0 1 1 1 0 0\n$Entities\n0 0 0 0\n$EndEntities\n",
                        {"expected $EndEntities, found '$Entities'"});

    const std::string whole = test::read_text(test::data_path("gmsh/two_regions.msh"));
    const TetMesh mesh = read_mesh(test::data_path("gmsh/two_regions.msh"));
    // Only the cut of the last line's end reads.
    CHECK(test::check_truncations(whole, ".msh", mesh, [&](std::size_t n) { return n + 1 == whole.size(); }) == 1);
}

TEST_CASE("triangles keep their physical group: 2.2 from their first tag, 4.1 from their surface in $Entities", "[converters][gmsh][triangles]") {
    ScratchDir dir("gmsh-triangles");
    const std::string nodes22 = "$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n$EndNodes\n";
    // 2.2: a triangle in group 12 ("inlet"), one in no group, a line (skipped), the tet.
    test::write_text(dir.file("a.msh"), "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n2 12 \"inlet\"\n3 7 \"fluid\"\n$EndPhysicalNames\n" +
                                            nodes22 + "$Elements\n4\n1 2 2 12 5 1 3 2\n2 2 0 1 2 4\n3 1 2 3 3 1 2\n4 4 2 7 1 1 2 3 4\n$EndElements\n");
    std::vector<std::string> notes;
    const TetMesh a = test::read_noting(dir.file("a.msh"), notes);
    CHECK(a.triangles.corners == std::vector<Triangle>{{0, 2, 1}, {0, 1, 3}});
    CHECK(a.triangles.tags == std::vector<std::int32_t>{12, 0});
    CHECK(a.triangles.names == std::vector<FieldLabel>{{12, "inlet"}});
    REQUIRE(a.cell_fields.size() == 1);
    CHECK(a.cell_fields[0].labels == std::vector<FieldLabel>{{7, "fluid"}});
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("(1 2-node lines)") != std::string::npos);
    // 4.1: surface 5 in groups 12 and 13 (the first counts), surface 6 in none.
    test::write_text(dir.file("b.msh"),
                     "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 12 \"inlet\"\n$EndPhysicalNames\n"
                     "$Entities\n0 0 2 1\n5 0 0 0 1 1 0 2 12 13 0\n6 0 0 0 1 0 1 0 0\n1 0 0 0 1 1 1 0 2 5 6\n$EndEntities\n"
                     "$Nodes\n1 4 1 4\n3 1 0 4\n1\n2\n3\n4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n$EndNodes\n"
                     "$Elements\n3 3 1 3\n2 5 2 1\n1 1 3 2\n2 6 2 1\n2 1 2 4\n3 1 4 1\n3 1 2 3 4\n$EndElements\n");
    const TetMesh b = read_mesh(dir.file("b.msh"));
    CHECK(b.triangles.corners == a.triangles.corners);
    CHECK(b.triangles.tags == a.triangles.tags);
    CHECK(b.triangles.names == a.triangles.names);
    // Written back (2.2 binary) and read: the same.
    write_mesh(dir.file("c.msh"), b);
    const TetMesh c = read_mesh(dir.file("c.msh"));
    CHECK(first_difference(c, b) == "");
    // A triangle naming a node that is not there.
    test::check_refused("m.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n" + nodes22 + "$Elements\n2\n1 2 2 1 1 1 2 9\n2 4 2 1 1 1 2 3 4\n$EndElements\n",
                        {"m.msh: $Elements: expected node tags of existing nodes, found 9 in element 1"});
}

TEST_CASE("Gmsh's binary 4.1 file of a box with named surface groups: each boundary triangle in its face's group", "[converters][gmsh][triangles]") {
    const TetMesh box = read_mesh(test::data_path("gmsh/box_patches.msh"));
    CHECK(box.tets.size() == 1125);
    REQUIRE(box.triangles.size() == 540);
    CHECK(test::triangles_are_the_boundary(box));
    CHECK(box.triangles.names == std::vector<FieldLabel>{{11, "inlet"}, {12, "outlet"}, {13, "walls"}});
    // The group a triangle is in is the face of the box it lies on.
    std::map<std::int32_t, std::size_t> counts;
    for (std::size_t i = 0; i < box.triangles.size(); ++i) {
        const Triangle& t = box.triangles.corners[i];
        const auto on = [&](int axis, double value) {
            return std::all_of(t.begin(), t.end(), [&](VertexId v) { return box.points[v][axis] == value; });
        };
        const std::int32_t expected = on(0, 0.0) ? 11 : on(0, 1.0) ? 12 : 13;
        CHECK(box.triangles.tags[i] == expected);
        ++counts[box.triangles.tags[i]];
    }
    CHECK(counts == std::map<std::int32_t, std::size_t>{{11, 90}, {12, 90}, {13, 360}});
    // Through Medit and TetGen files and back to Gmsh: the same triangles and tags (the names
    // only Gmsh's files keep).
    ScratchDir dir("gmsh-box");
    write_mesh(dir.file("a.mesh"), box);
    write_mesh(dir.file("b.node"), read_mesh(dir.file("a.mesh")));
    write_mesh(dir.file("c.msh"), read_mesh(dir.file("b.ele")));
    const TetMesh back = read_mesh(dir.file("c.msh"));
    CHECK(back.triangles.corners == box.triangles.corners);
    CHECK(back.triangles.tags == box.triangles.tags);
    CHECK(back.triangles.names.empty());
    write_mesh(dir.file("d.msh"), box);
    CHECK(first_difference(read_mesh(dir.file("d.msh")), box) == "");
}
