// Medit files (.mesh/.meshb with .sol/.solb beside): a file another program wrote, bit-exact round
// trips of every field, the binary versions and byte orders, and bad input (meshio and TetGen as
// independent writers and readers are in test_interop.cpp).
#include "common/error.h"
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

// One tet over four vertices, ASCII; `extra` goes before End.
std::string one_tet(const std::string& extra = "", const std::string& tets = "Tetrahedra\n1\n1 2 3 4 7\n") {
    return "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 1\n1 0 0 2\n0 1 0 3\n0 0 1 4\n" + tets + extra + "End\n";
}

// A binary Medit file built word by word: the int 1, the version, then keywords, each with the
// position of the next one filled in when that one starts.
class BinaryFile {
public:
    BinaryFile(int version, bool big_endian) : version_(version), big_(big_endian) {
        word(1);
        word(version);
    }
    void keyword(int code) {
        close_keyword();
        word(code);
        next_at_ = bytes_.size();
        if (version_ >= 3) {
            long_word(0);
        } else {
            word(0);
        }
    }
    void word(std::int32_t v) { put(&v, 4); }
    void long_word(std::int64_t v) { put(&v, 8); }
    void integer(std::int64_t v) { version_ >= 4 ? long_word(v) : word(static_cast<std::int32_t>(v)); }
    void real(double v) {
        if (version_ == 1) {
            const auto f = static_cast<float>(v);
            put(&f, 4);
        } else {
            put(&v, 8);
        }
    }
    void count(std::int64_t n) { integer(n); }
    std::string finish() {
        keyword(54);  // End: its next position stays 0
        next_at_ = 0;
        return bytes_;
    }

private:
    void put(const void* p, std::size_t n) {
        char b[8];
        std::memcpy(b, p, n);
        if (big_) std::reverse(b, b + n);
        bytes_.append(b, n);
    }
    void close_keyword() {
        if (next_at_ == 0) return;
        const std::uint64_t here = bytes_.size();
        char b[8];
        const std::size_t n = version_ >= 3 ? 8 : 4;
        if (n == 8) {
            std::memcpy(b, &here, 8);
        } else {
            const auto h = static_cast<std::uint32_t>(here);
            std::memcpy(b, &h, 4);
        }
        if (big_) std::reverse(b, b + n);
        bytes_.replace(next_at_, n, b, n);
    }
    int version_;
    bool big_;
    std::string bytes_;
    std::size_t next_at_ = 0;
};

// The one-tet mesh as a binary file of `version` and byte order, with a keyword of unknown code
// (900) to be skipped through its position with a note, and a triangle with reference 9.
std::string binary_one_tet(int version, bool big_endian) {
    BinaryFile f(version, big_endian);
    f.keyword(3);
    f.word(3);
    f.keyword(4);
    f.count(4);
    const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.5}};
    for (int i = 0; i < 4; ++i) {
        for (double x : xyz[i]) f.real(x);
        f.integer(i + 1);
    }
    f.keyword(900);
    f.word(12345);
    f.keyword(6);
    f.count(1);
    for (int v : {1, 2, 3, 9}) f.integer(v);
    f.keyword(8);
    f.count(1);
    for (int v : {1, 2, 3, 4, 7}) f.integer(v);
    return f.finish();
}

TetMesh with_refs(TetMesh m) {
    Field vertex_refs{"medit:ref", 1, {}}, tet_refs{"medit:ref", 1, {}};
    for (std::size_t i = 0; i < m.points.size(); ++i) vertex_refs.values.push_back(static_cast<double>(i % 4) - 1);
    for (std::size_t t = 0; t < m.tets.size(); ++t) tet_refs.values.push_back(static_cast<double>(t % 3 + 1));
    m.point_fields.insert(m.point_fields.begin(), vertex_refs);
    m.cell_fields.insert(m.cell_fields.begin(), tet_refs);
    return m;
}

}  // namespace

TEST_CASE("a Medit file another program wrote reads as its VTU version", "[converters][medit]") {
    std::vector<std::string> notes;
    const TetMesh mesh = test::read_noting(test::data_path("medit/cube.mesh"), notes);
    const TetMesh vtu = read_mesh(test::data_path("cube.vtu"));
    // The .mesh prints 15 digits of the float32 values the VTU holds exactly.
    test::check_same_geometry(mesh, vtu, 1e-15);
    CHECK(mesh.point_fields.empty());  // its references are all 0
    CHECK(mesh.cell_fields.empty());
    REQUIRE(notes.size() == 1);
    CHECK(notes[0].find("Corners (8), Edges (60), NormalAtVertices (96), Normals (96), Ridges (60), TangentAtVertices (48), "
                        "Tangents (48)") != std::string::npos);
    // Its 300 Triangles (references 0) are the cube's boundary.
    CHECK(mesh.triangles.size() == 300);
    CHECK(test::triangles_are_the_boundary(mesh));
}

TEST_CASE("ptet's Medit files read back bit for bit, every field in the solution file", "[converters][medit]") {
    TetMesh mesh = with_refs(test::mesh_with_all_kinds_of_fields(2));
    // Every solution type, and counts that are none (written as scalars, named by the comment).
    Field sym{"strain", 6, {}}, full{"gradient", 9, {}}, five{"five", 5, {}};
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        for (int c = 0; c < 6; ++c) sym.values.push_back(i * 0.5 - c / 7.0);
        for (int c = 0; c < 9; ++c) full.values.push_back(-1.0 * i / (c + 1.0));
        for (int c = 0; c < 5; ++c) five.values.push_back(i + c * 1e-300);
    }
    mesh.point_fields.push_back(sym);
    mesh.point_fields.push_back(full);
    mesh.point_fields.push_back(five);
    ScratchDir dir("medit-ptet");
    for (const char* name : {"m.mesh", "m.meshb"}) {
        INFO(name);
        const bool binary = std::string(name).back() == 'b';
        const WriteResult w = write_mesh(dir.file(name), mesh);
        CHECK(w.warnings.empty());
        REQUIRE(w.files == std::vector<std::string>{dir.file(name), dir.file(binary ? "m.solb" : "m.sol")});
        std::vector<std::string> notes;
        CHECK(first_difference(test::read_noting(dir.file(name), notes), mesh) == "");
        REQUIRE(notes.size() == 1);
        CHECK(notes[0].find("read its fields from " + dir.file(binary ? "m.solb" : "m.sol")) != std::string::npos);
        // Deterministic.
        const std::string first = test::read_text(dir.file(name));
        write_mesh(dir.file(name), mesh);
        CHECK(test::read_text(dir.file(name)) == first);
    }
    const std::string sol = test::read_text(dir.file("m.sol"));
    CHECK(sol.find("# ptet point fields: f:1 velocity:3 awkward%20values:1 strain:6 gradient:9 five:5\nSolAtVertices\n27\n"
                   "10 1 2 1 3 4 1 1 1 1 1\n") != std::string::npos);
    CHECK(sol.find("# ptet cell fields: material:1 stress%3Axy:2\nSolAtTetrahedra\n" + std::to_string(mesh.tets.size()) + "\n3 1 1 1\n") !=
          std::string::npos);
    const std::string text = test::read_text(dir.file("m.mesh"));
    CHECK(text.rfind("MeshVersionFormatted 2\n", 0) == 0);
    CHECK(text.find("\nVertices\n27\n0 0 0 -1\n") != std::string::npos);
    CHECK(text.find("\nEnd\n") == text.size() - 5);

    // Without the names (another program's .sol), the fields are named by their types.
    std::string anonymous = sol;
    for (std::size_t at; (at = anonymous.find("# ptet")) != std::string::npos;) anonymous.erase(at, anonymous.find('\n', at) + 1 - at);
    test::write_text(dir.file("m.sol"), anonymous);
    const TetMesh back = read_mesh(dir.file("m.mesh"));
    std::vector<std::string> names;
    for (const auto& f : back.point_fields) names.push_back(f.name + ":" + std::to_string(f.components));
    CHECK(names == std::vector<std::string>{"medit:ref:1", "sol0:1", "sol1:3", "sol2:1", "sol3:6", "sol4:9", "sol5:1", "sol6:1", "sol7:1",
                                            "sol8:1", "sol9:1"});
    CHECK(back.cell_fields.size() == 4);
}

TEST_CASE("a .solb whose field names pass a comment's 255 bytes keeps the values, with a warning", "[converters][medit]") {
    ScratchDir dir("medit-long-names");
    TetMesh mesh = test::cube_of_tets(1);
    mesh.point_fields[0].name = std::string(300, 'n');
    const WriteResult w = write_mesh(dir.file("l.meshb"), mesh);
    REQUIRE(w.warnings.size() == 1);
    CHECK(w.warnings[0].find("they read back as sol0") != std::string::npos);
    const TetMesh back = read_mesh(dir.file("l.meshb"));
    REQUIRE(back.point_fields.size() == 1);
    CHECK(back.point_fields[0].name == "sol0");
    CHECK(back.point_fields[0].values == mesh.point_fields[0].values);
    // The ASCII .sol has no such limit.
    CHECK(write_mesh(dir.file("l.mesh"), mesh).warnings.empty());
    CHECK(first_difference(read_mesh(dir.file("l.mesh")), mesh) == "");
}

TEST_CASE("Medit references that are no whole numbers go to the solution file, and a stale one is removed", "[converters][medit]") {
    ScratchDir dir("medit-refs");
    TetMesh mesh = test::cube_of_tets(1);
    mesh.point_fields.push_back({"medit:ref", 1, std::vector<double>(mesh.points.size(), 0.5)});
    write_mesh(dir.file("r.mesh"), mesh);
    CHECK(test::read_text(dir.file("r.mesh")).find("\n0 0 0 0\n") != std::string::npos);
    CHECK(first_difference(read_mesh(dir.file("r.mesh")), mesh) == "");

    // The same mesh without fields: no solution file, and the old one would be read as its fields.
    mesh.point_fields.clear();
    const WriteResult w = write_mesh(dir.file("r.mesh"), mesh);
    CHECK(w.files == std::vector<std::string>{dir.file("r.mesh")});
    REQUIRE(w.warnings.size() == 1);
    CHECK(w.warnings[0].find("removed " + dir.file("r.sol") + ", left from before") != std::string::npos);
    CHECK(w.obsolete == std::vector<std::string>{dir.file("r.sol")});
    CHECK_FALSE(std::filesystem::exists(dir.file("r.sol")));
    CHECK(first_difference(read_mesh(dir.file("r.mesh")), mesh) == "");
}

TEST_CASE("binary Medit files of every version and either byte order", "[converters][medit]") {
    ScratchDir dir("medit-binary");
    for (int version = 1; version <= 4; ++version) {
        for (bool big : {false, true}) {
            INFO("version " << version << (big ? ", big-endian" : ", little-endian"));
            test::write_text(dir.file("b.meshb"), binary_one_tet(version, big));
            std::vector<std::string> notes;
            const TetMesh m = test::read_noting(dir.file("b.meshb"), notes);
            CHECK(m.points == std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1.5}});
            CHECK(m.tets == std::vector<Tet>{{0, 1, 2, 3}});
            REQUIRE(m.point_fields.size() == 1);
            CHECK(m.point_fields[0].values == std::vector<double>{1, 2, 3, 4});
            REQUIRE(m.cell_fields.size() == 1);
            CHECK(m.cell_fields[0].values == std::vector<double>{7});
            REQUIRE(notes.size() == 1);
            CHECK(notes[0].find("keyword 900") != std::string::npos);
            CHECK(m.triangles.corners == std::vector<Triangle>{{0, 1, 2}});
            CHECK(m.triangles.tags == std::vector<std::int32_t>{9});
        }
    }
    // A solution file of version 1 (float32) beside a mesh of version 4.
    test::write_text(dir.file("b.meshb"), binary_one_tet(4, false));
    BinaryFile sol(1, false);
    sol.keyword(3);
    sol.word(3);
    sol.keyword(62);
    sol.count(4);
    sol.word(2);
    sol.word(1);  // a scalar
    sol.word(2);  // a vector
    for (int i = 0; i < 4; ++i) {
        for (int c = 0; c < 4; ++c) sol.real(i + c * 0.25);
    }
    test::write_text(dir.file("b.solb"), sol.finish());
    const TetMesh m = read_mesh(dir.file("b.meshb"));
    REQUIRE(m.point_fields.size() == 3);
    CHECK(m.point_fields[1].name == "sol0");
    CHECK(m.point_fields[1].values == std::vector<double>{0, 1, 2, 3});
    CHECK(m.point_fields[2].name == "sol1");
    CHECK(m.point_fields[2].components == 3);
    CHECK(m.point_fields[2].values[11] == 3.75);
}

TEST_CASE("Medit volume elements: quadratic tets with linearize, others refused, and comments kept apart", "[converters][medit]") {
    ScratchDir dir("medit-cells");
    const std::string p2 = "TetrahedraP2\n1\n1 2 3 4 1 1 1 1 1 1 5\n";
    test::write_text(dir.file("q.mesh"), "# written by hand\n" + one_tet("", p2));
    CHECK_THROWS_WITH(read_mesh(dir.file("q.mesh")), Catch::Contains("found 1 TetrahedraP2; --linearize keeps the corners"));
    ReadOptions linear;
    linear.linearize = true;
    const TetMesh m = read_mesh(dir.file("q.mesh"), linear);
    CHECK(m.tets == std::vector<Tet>{{0, 1, 2, 3}});
    CHECK(m.cell_fields.at(0).values == std::vector<double>{5});

    test::write_text(dir.file("h.mesh"), one_tet("Hexahedra\n2\n1 2 3 4 1 2 3 4 0\n1 2 3 4 1 2 3 4 0\n"));
    CHECK_THROWS_WITH(read_mesh(dir.file("h.mesh")), Catch::Contains("expected only Tetrahedra among the volume elements, found 2 Hexahedra"));
}

TEST_CASE("every truncation of a Medit file is refused or reads what it holds", "[converters][medit][bad]") {
    const TetMesh mesh = with_refs(test::cube_of_tets(1));
    ScratchDir dir("medit-cuts");
    for (const char* name : {"c.mesh", "c.meshb"}) {
        INFO(name);
        write_mesh(dir.file(name), mesh);
        const std::string whole = test::read_text(dir.file(name));
        const bool binary = std::string(name).back() == 'b';
        // ASCII: only the line end after End may go.
        const std::size_t read = test::check_truncations(whole, binary ? ".meshb" : ".mesh", mesh,
                                                         [&](std::size_t n) { return !binary && n + 1 == whole.size(); });
        CHECK(read == (binary ? 0u : 1u));
    }
    // The solution file's cuts, beside a whole mesh.
    TetMesh fields = test::mesh_with_all_kinds_of_fields(1);
    for (const char* name : {"f.mesh", "f.meshb"}) {
        INFO(name);
        const bool binary = std::string(name).back() == 'b';
        write_mesh(dir.file(name), fields);
        const std::string sol_name = binary ? "f.solb" : "f.sol";
        const std::string whole = test::read_text(dir.file(sol_name));
        std::size_t read = 0;
        for (std::size_t n = 0; n < whole.size(); ++n) {
            test::write_text(dir.file(sol_name), whole.substr(0, n));
            try {
                const TetMesh back = read_mesh(dir.file(name));
                CHECK(first_difference(back, fields) == "");
                ++read;
            } catch (const Error& e) {
                CHECK(std::string(e.what()).find(dir.file(sol_name)) != std::string::npos);
            }
        }
        CHECK(read == (binary ? 0u : 1u));
    }
}

TEST_CASE("bad Medit files are refused with the place and what was expected", "[converters][medit][bad]") {
    using test::check_refused;
    check_refused("a.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1000000000\n0 0 0 0\n",
                  {"Vertices, line 4", "expected 1000000000 vertices", "too few to hold them"});
    check_refused("a.mesh", one_tet("", "Tetrahedra\n1\n1 2 3 5 0\n"), {"Tetrahedra", "expected vertex ids from 1 to 4, found 5"});
    check_refused("a.mesh", one_tet("", "Tetrahedra\n1\n0 2 3 4 0\n"), {"expected a vertex id from 1, found 0"});
    check_refused("a.mesh", one_tet("Triangles\n1\n1 2 9 3\n"), {"Triangles", "expected vertex ids from 1 to 4, found 9 in triangle 1"});
    check_refused("a.mesh", one_tet("Triangles\n1000000000\n1 2 3 3\n"), {"expected 1000000000 triangles", "too few to hold them"});
    check_refused("a.mesh", one_tet("Triangles\n1\n1 2 3 3\nTriangles\n0\n"), {"expected one Triangles keyword, found another"});
    check_refused("a.mesh", one_tet("Triangles\n1\n1 2 3 9999999999\n"), {"expected a triangle reference that fits 32 bits, found 9999999999"});
    check_refused("a.mesh", "MeshVersionFormatted 2\nDimension 2\nEnd\n", {"line 2", "expected Dimension 3 (a volume mesh), found 2"});
    check_refused("a.mesh", "MeshVersionFormatted 2\nVertices\n0\nEnd\n", {"expected Dimension before Vertices"});
    check_refused("a.mesh", one_tet().substr(0, one_tet().size() - 4), {"expected a keyword or End, found the end of the file"});
    check_refused("a.mesh", one_tet("Verticez\n0\n"), {"expected a Medit keyword", "'Verticez'"});
    check_refused("a.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\nEnd\n",
                  {"expected a Tetrahedra keyword, found none"});
    check_refused("a.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 nan 0 0\n", {"Vertices, line 5", "expected finite coordinates, found NaN at vertex 1"});
    check_refused("a.mesh", "MeshVersion 2\n", {"line 1", "expected MeshVersionFormatted, found 'MeshVersion'"});
    check_refused("a.mesh", "MeshVersionFormatted 7\n", {"expected the format version (a whole number from 1 to 4), found '7'"});
    check_refused("a.mesh", one_tet(), {"a.sol: SolAtVertices, line 5", "expected 4 entries, one for each vertex of the mesh, found 3", "(the fields of"}, {{"a.sol", "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n3\n1 1\n1\n2\n3\nEnd\n"}});
    check_refused("a.mesh", one_tet(), {"a.sol", "expected solution type 1 (scalar)", "found 5"},
                  {{"a.sol", "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n4\n1 5\n1\n2\n3\n4\nEnd\n"}});
    check_refused("a.meshb", std::string("\x01\0\0\0\x02\0\0\0\x03\0\0\0\xff\xff\0\0\x03\0\0\0", 20),
                  {"byte 16", "expected the position of the keyword after Dimension between byte 16 and the file's end (20), found 65535"});
    check_refused("a.meshb", "MeshVersionFormatted 2\n", {"byte 0", "(an ASCII file: name it .mesh or .sol)"});
    check_refused("a.mesh", std::string("\x01\0\0\0\x02\0\0\0", 8), {"(a binary file: name it .meshb or .solb)"});
    BinaryFile huge(2, false);
    huge.keyword(3);
    huge.word(3);
    huge.keyword(8);
    huge.count(2000000000);
    check_refused("a.meshb", huge.finish(), {"Tetrahedra", "expected 2000000000 tetrahedra", "too few to hold them"});
    BinaryFile wrong_next(2, false);
    wrong_next.keyword(3);
    wrong_next.word(3);
    wrong_next.word(0);  // one word more than Dimension holds: the next keyword is not where Dimension's ends
    check_refused("a.meshb", wrong_next.finish(), {"expected the keyword after Dimension at byte 24, as its header says, found Dimension's entries ending at byte 20"});
}
