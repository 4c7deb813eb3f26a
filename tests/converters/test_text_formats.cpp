// Reading hand-written TetGen and OFF files: every variant the manuals allow.
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

using namespace ptet;
using ptet::test::ScratchDir;
using ptet::test::write_text;

TEST_CASE("tetgen: 1-based ids, markers, attributes, comments, commas, tabs, blank lines", "[converters][tetgen]") {
    ScratchDir dir("tetgen-syntax");
    write_text(dir.file("m.node"),
               "# a comment before the header\n"
               "\n"
               "4  3\t2  1   # points, dim, attributes, markers\n"
               "1, 0.0, 0.0, 0.0, 10, -1, 1\n"
               "  # a comment between points\n"
               "2\t1\t0\t0\t11\t-2\t0\n"
               "\n"
               "3 0 1 0 12 -3 5 # trailing comment\n"
               "4 0 0 1e0 13 -4 0\n");
    write_text(dir.file("m.ele"),
               "1 4 1\n"
               "# region attribute below\n"
               "1 1 2 3 4 7\n");
    const TetMesh m = read_mesh(dir.file("m.ele"));
    CHECK(m.points == std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    CHECK(m.tets == std::vector<Tet>{{0, 1, 2, 3}});
    REQUIRE(m.point_fields.size() == 2);
    CHECK(m.point_fields[0].name == "attribute0");
    CHECK(m.point_fields[0].values == std::vector<double>{10, 11, 12, 13});
    CHECK(m.point_fields[1].values == std::vector<double>{-1, -2, -3, -4});
    REQUIRE(m.cell_fields.size() == 1);
    CHECK(m.cell_fields[0].values == std::vector<double>{7});
    CHECK(first_difference(m, read_mesh(dir.file("m.node"))) == "");
}

TEST_CASE("tetgen: the field comment names and groups the attributes", "[converters][tetgen]") {
    ScratchDir dir("tetgen-names");
    write_text(dir.file("m.node"),
               "4 3 4 0\n# ptet point fields: my%20vector:3 s:1\n"
               "0 0 0 0 1 2 3 4\n1 1 0 0 1 2 3 4\n2 0 1 0 1 2 3 4\n3 0 0 1 1 2 3 4\n");
    write_text(dir.file("m.ele"), "1 4 0\n0 0 1 2 3\n");
    const TetMesh m = read_mesh(dir.file("m.node"));
    REQUIRE(m.point_fields.size() == 2);
    CHECK(m.point_fields[0].name == "my vector");
    CHECK(m.point_fields[0].components == 3);
    CHECK(m.point_fields[1].name == "s");
    SECTION("a comment that does not match the attribute count is ignored") {
        write_text(dir.file("m.node"),
                   "# ptet point fields: v:3\n4 3 1 0\n0 0 0 0 4\n1 1 0 0 4\n2 0 1 0 4\n3 0 0 1 4\n");
        const TetMesh g = read_mesh(dir.file("m.node"));
        REQUIRE(g.point_fields.size() == 1);
        CHECK(g.point_fields[0].name == "attribute0");
    }
}

TEST_CASE("tetgen: 10-node tets need --linearize", "[converters][tetgen]") {
    ScratchDir dir("tetgen-10");
    std::string node = "10 3 0 0\n";
    for (int i = 0; i < 10; ++i) node += std::to_string(i) + " " + std::to_string(i % 2) + " " + std::to_string(i / 4) + " " + std::to_string(i % 3) + "\n";
    write_text(dir.file("m.node"), node);
    write_text(dir.file("m.ele"), "1 10 0\n0 0 1 2 3 4 5 6 7 8 9\n");
    CHECK_THROWS_WITH(read_mesh(dir.file("m.ele")), Catch::Contains("m.ele: line 1: expected 4 nodes per tetrahedron") &&
                                                       Catch::Contains("--linearize"));
    ReadOptions linearize;
    linearize.linearize = true;
    CHECK(read_mesh(dir.file("m.ele"), linearize).tets == std::vector<Tet>{{0, 1, 2, 3}});
}

TEST_CASE("off: plain, keyword and counted-cell variants read alike", "[converters][off]") {
    ScratchDir dir("off-variants");
    const std::string vertices = "0 0 0 5\n1 0 0 6\n0 1 0 7\n0 0 1 8\n";
    write_text(dir.file("plain.off"), "4 1\n" + vertices + "0 1 2 3\n");
    write_text(dir.file("keyword.off"), "OFF\n4 1 0\n" + vertices + "4 0 1 2 3\n");
    write_text(dir.file("inline.off"), "# volume\nOFF 4 1\n" + vertices + "\n4  0 1 2 3\n");
    write_text(dir.file("counted.off"), "4 1\n" + vertices + "4 0 1 2 3\n");
    const TetMesh plain = read_mesh(dir.file("plain.off"));
    CHECK(plain.tets == std::vector<Tet>{{0, 1, 2, 3}});
    REQUIRE(plain.point_fields.size() == 1);
    CHECK(plain.point_fields[0].name == "scalar0");
    CHECK(plain.point_fields[0].values == std::vector<double>{5, 6, 7, 8});
    for (const char* name : {"keyword.off", "inline.off", "counted.off"}) {
        INFO(name);
        CHECK(first_difference(plain, read_mesh(dir.file(name))) == "");
    }
}

TEST_CASE("off: any number of scalar columns, named by ptet's comment", "[converters][off]") {
    ScratchDir dir("off-columns");
    write_text(dir.file("m.off"),
               "4 1\n0 0 0 1 2 3\n1 0 0 1 2 3\n0 1 0 1 2 3\n0 0 1 1 2 3\n0 1 2 3\n# ptet point fields: a:1 b:2\n");
    const TetMesh m = read_mesh(dir.file("m.off"));
    REQUIRE(m.point_fields.size() == 2);
    CHECK(m.point_fields[0].name == "a");
    CHECK(m.point_fields[1].name == "b");
    CHECK(m.point_fields[1].values == std::vector<double>{2, 3, 2, 3, 2, 3, 2, 3});
}
