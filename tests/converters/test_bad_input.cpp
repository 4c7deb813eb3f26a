// Hostile and malformed input: every case is refused by `ptet convert` with exit code 1, a
// message "FILE: line N (or array NAME): expected X, found Y", and no output file left.
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>

using ptet::test::check_refused;

namespace {
const std::string kNode = "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
const std::string kEle = "1 4 0\n0 0 1 2 3\n";
const std::string kOff = "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 2 3\n";
// A truncated file is often too small for its own counts, which is refused first; this
// trailing comment makes it big enough that the reader gets to the missing lines.
const std::string kPadding = "# " + std::string(200, '-') + "\n";
}  // namespace

// --- TetGen -------------------------------------------------------------------------------

TEST_CASE("tetgen: a .node header claiming a billion points", "[bad][tetgen]") {
    check_refused("m.node", "1000000000 3 0 0\n0 0 0 0\n",
                  {"m.node: line 1: expected a number of points the file can hold", "found 1000000000"},
                  {{"m.ele", kEle}});
}

TEST_CASE("tetgen: an .ele header claiming a billion tets", "[bad][tetgen]") {
    check_refused("m.ele", "1000000000 4 0\n0 0 1 2 3\n",
                  {"m.ele: line 1: expected a number of tetrahedra the file can hold", "found 1000000000"},
                  {{"m.node", kNode}});
}

TEST_CASE("tetgen: a .face that is not the mesh's", "[bad][tetgen]") {
    const auto refused = [](const std::string& face, const std::vector<std::string>& expected) {
        check_refused("m.node", kNode, expected, {{"m.ele", kEle}, {"m.face", face}}, "out.vtu", "m.face");
    };
    refused("1000000000 1\n0 0 1 2 1\n", {"m.face: line 1: expected a number of faces the file can hold", "found 1000000000"});
    refused("1 1\n0 0 1 9 1\n", {"m.face: line 2: expected a node index in [0, 3], found 9"});
    refused("1 1\n0 0 1 2\n", {"m.face: line 2: expected 5 values", "found 4"});
    refused("1 2\n0 0 1 2 1 1\n", {"m.face: line 1: expected 0 or 1 boundary markers, found 2"});
    refused("1 0\n0 0 1 2\n1 0 1 3\n", {"m.face: line 3: expected the end of the file after 1 faces"});
    refused("1 1\n0 0 1 2 99999999999\n", {"m.face: line 2: expected a boundary marker that fits 32 bits, found 99999999999"});
}

TEST_CASE("tetgen: a huge attribute count", "[bad][tetgen]") {
    check_refused("m.node", "4 3 99999999999 0\n0 0 0 0\n",
                  {"m.node: line 1: expected a number of attributes in [0, 10000], found 99999999999"},
                  {{"m.ele", kEle}});
}

TEST_CASE("tetgen: a truncated .node", "[bad][tetgen]") {
    check_refused("m.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n" + kPadding,
                  {"m.node: line 5: expected point 3 of 4, found the end of the file"}, {{"m.ele", kEle}});
}

TEST_CASE("tetgen: a truncated .ele", "[bad][tetgen]") {
    check_refused("m.ele", "2 4 0\n0 0 1 2 3\n" + kPadding, {"m.ele: line 4: expected tetrahedron 2 of 2, found the end of the file"},
                  {{"m.node", kNode}});
}

TEST_CASE("tetgen: more lines than the count", "[bad][tetgen]") {
    check_refused("m.node", kNode + "4 1 1 1\n",
                  {"m.node: line 6: expected the end of the file after 4 points (the count in the header), found more data"},
                  {{"m.ele", kEle}});
}

TEST_CASE("tetgen: a node id out of range", "[bad][tetgen]") {
    check_refused("m.ele", "1 4 0\n0 0 1 2 4\n", {"m.ele: line 2: expected a node index in [0, 3], found 4"},
                  {{"m.node", kNode}});
}

TEST_CASE("tetgen: a negative node id", "[bad][tetgen]") {
    check_refused("m.ele", "1 4 0\n0 0 -1 2 3\n", {"m.ele: line 2: expected a node index in [0, 3], found -1"},
                  {{"m.node", kNode}});
}

TEST_CASE("tetgen: ids 1-based in .node but 0 used in .ele", "[bad][tetgen]") {
    check_refused("m.ele", "1 4 0\n1 0 1 2 3\n", {"m.ele: line 2: expected a node index in [1, 4], found 0"},
                  {{"m.node", "4 3 0 0\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"}});
}

TEST_CASE("tetgen: a NaN coordinate", "[bad][tetgen]") {
    check_refused("m.node", "4 3 0 0\n0 0 0 0\n1 1 nan 0\n2 0 1 0\n3 0 0 1\n",
                  {"m.node: line 3: expected a finite coordinate, found 'nan' (point 1)"}, {{"m.ele", kEle}});
}

TEST_CASE("tetgen: an Inf coordinate", "[bad][tetgen]") {
    check_refused("m.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 -inf\n",
                  {"m.node: line 5: expected a finite coordinate, found '-inf' (point 3)"}, {{"m.ele", kEle}});
}

TEST_CASE("tetgen: wrong nodes per tetrahedron in the header", "[bad][tetgen]") {
    check_refused("m.ele", "1 5 0\n0 0 1 2 3 3\n", {"m.ele: line 1: expected 4 nodes per tetrahedron, found 5"},
                  {{"m.node", kNode}});
}

TEST_CASE("tetgen: a tet line with three nodes", "[bad][tetgen]") {
    check_refused("m.ele", "1 4 0\n0 0 1 2\n",
                  {"m.ele: line 2: expected 5 values (index, 4 nodes, 0 attributes), found 4"}, {{"m.node", kNode}});
}

TEST_CASE("tetgen: a point line with a missing coordinate", "[bad][tetgen]") {
    check_refused("m.node", "4 3 0 0\n0 0 0 0\n1 1 0\n2 0 1 0\n3 0 0 1\n",
                  {"m.node: line 3: expected 4 values (index, x, y, z, 0 attributes, 0 boundary markers), found 3"},
                  {{"m.ele", kEle}});
}

TEST_CASE("tetgen: indices not consecutive", "[bad][tetgen]") {
    check_refused("m.node", "4 3 0 0\n0 0 0 0\n2 1 0 0\n2 0 1 0\n3 0 0 1\n",
                  {"m.node: line 3: expected point index 1 (indices are consecutive), found 2"}, {{"m.ele", kEle}});
}

TEST_CASE("tetgen: first index neither 0 nor 1", "[bad][tetgen]") {
    check_refused("m.node", "4 3 0 0\n5 0 0 0\n6 1 0 0\n7 0 1 0\n8 0 0 1\n",
                  {"m.node: line 2: expected the first point index to be 0 or 1, found 5"}, {{"m.ele", kEle}});
}

TEST_CASE("tetgen: dimension 2", "[bad][tetgen]") {
    check_refused("m.node", "4 2 0 0\n0 0 0\n", {"m.node: line 1: expected dimension 3, found 2"}, {{"m.ele", kEle}});
}

TEST_CASE("tetgen: an .ele without its .node", "[bad][tetgen]") {
    check_refused("m.ele", kEle, {"m.node: expected the TetGen file that goes with", "m.ele", "found no such file"});
}

TEST_CASE("tetgen: a .node without its .ele", "[bad][tetgen]") {
    check_refused("m.node", kNode, {"m.ele: expected the TetGen file that goes with", "found no such file"});
}

TEST_CASE("tetgen: binary junk", "[bad][tetgen]") {
    check_refused("m.node", std::string("4 3 0 0\n\x01\x02\xff\0junk\n", 18) + kPadding,
                  {"m.node: line 2: expected text, found binary data"}, {{"m.ele", kEle}});
}

TEST_CASE("tetgen: a word where a number belongs", "[bad][tetgen]") {
    check_refused("m.ele", "one 4 0\n", {"m.ele: line 1: expected the number of tetrahedra (an integer), found 'one'"},
                  {{"m.node", kNode}});
}

TEST_CASE("tetgen: an empty .node", "[bad][tetgen]") {
    check_refused("m.node", "# nothing but a comment\n\n",
                  {"m.node: line 3: expected the header '<# of points> <dimension> <# of attributes> <boundary markers>', "
                   "found the end of the file"},
                  {{"m.ele", kEle}});
}

// --- OFF ----------------------------------------------------------------------------------

TEST_CASE("off: a header claiming a billion vertices", "[bad][off]") {
    check_refused("m.off", "1000000000 1\n0 0 0\n", {"m.off: line 1: expected a number of vertices the file can hold",
                                                      "found 1000000000"});
}

TEST_CASE("off: a header claiming a billion cells", "[bad][off]") {
    check_refused("m.off", "4 1000000000\n0 0 0\n" + kPadding, {"m.off: line 1: expected a number of cells the file can hold",
                                                      "found 1000000000"});
}

TEST_CASE("off: scalar columns that cannot fit", "[bad][off]") {
    // 40 vertices of 3 values fit in the file, but not with the 20 scalars the first line shows.
    std::string text = "40 0\n0 0 0";
    for (int i = 0; i < 20; ++i) text += " 1";
    text += "\n" + std::string(200, '\n');
    check_refused("m.off", text, {"m.off: line 2: expected a number of vertices the file can hold", "found 40"});
}

TEST_CASE("off: a truncated file", "[bad][off]") {
    check_refused("m.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n" + kPadding,
                  {"m.off: line 7: expected cell 0 of 1 ('a b c d'), found the end of the file"});
}

TEST_CASE("off: more cells than the count", "[bad][off]") {
    check_refused("m.off", kOff + "0 1 3 2\n",
                  {"m.off: line 7: expected the end of the file after 1 cells (the count in the header), found more data"});
}

TEST_CASE("off: a vertex id out of range", "[bad][off]") {
    check_refused("m.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 2 4\n",
                  {"m.off: line 6: expected a vertex id in [0, 4), found 4"});
}

TEST_CASE("off: a negative vertex id", "[bad][off]") {
    check_refused("m.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 -1 2 3\n",
                  {"m.off: line 6: expected a vertex id in [0, 4), found -1"});
}

TEST_CASE("off: a NaN coordinate", "[bad][off]") {
    check_refused("m.off", "4 1\n0 0 0\n1 NaN 0\n0 1 0\n0 0 1\n0 1 2 3\n",
                  {"m.off: line 3: expected a finite coordinate, found 'NaN' (vertex 1)"});
}

TEST_CASE("off: an Inf coordinate", "[bad][off]") {
    check_refused("m.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 inf\n0 1 2 3\n",
                  {"m.off: line 5: expected a finite coordinate, found 'inf' (vertex 3)"});
}

TEST_CASE("off: a vertex line with fewer scalars than the first", "[bad][off]") {
    check_refused("m.off", "4 1\n0 0 0 5\n1 0 0 6\n0 1 0\n0 0 1 8\n0 1 2 3\n",
                  {"m.off: line 4: expected 4 values (x y z and 1 scalars, as on the first vertex line), found 3"});
}

TEST_CASE("off: a cell with three vertex ids", "[bad][off]") {
    check_refused("m.off", "4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 2\n", {"m.off: line 6: expected 4 vertex ids, found 3"});
}

TEST_CASE("off: a Geomview surface is recognised", "[bad][off]") {
    check_refused("m.off", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n",
                  {"m.off: line 7: expected a tetrahedron '4 a b c d', found a triangle", "Geomview surface",
                   "tetrahedralize it first", "tetgen -pq"});
}

TEST_CASE("off: a COFF surface is recognised", "[bad][off]") {
    check_refused("m.off", "COFF\n3 1 0\n", {"m.off: line 1: expected 'OFF' or the counts 'nV nT', found 'COFF'",
                                             "tetrahedralize"});
}

TEST_CASE("off: a keyword cell of five vertices", "[bad][off]") {
    check_refused("m.off", "OFF\n4 1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 0 1 2 3 0\n",
                  {"m.off: line 7: expected a tetrahedron '4 a b c d', found a cell with 5 vertices"});
}

TEST_CASE("off: binary junk", "[bad][off]") {
    check_refused("m.off", std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), {"m.off: line 1: expected text, found binary data"});
}

TEST_CASE("off: an empty file", "[bad][off]") {
    check_refused("m.off", "", {"m.off: line 1: expected the OFF header ('nV nT' or 'OFF'), found the end of the file"});
}

// --- VTU (those that need VTK to write them are in test_vtu.cpp) ---------------------------

TEST_CASE("vtu: NumberOfPoints claiming a billion points", "[bad][vtu]") {
    check_refused("m.vtu",
                  "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n<UnstructuredGrid>\n"
                  "<Piece NumberOfPoints=\"1000000000\" NumberOfCells=\"1\">\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n",
                  {"m.vtu: Piece: expected a NumberOfPoints the file can hold", "found 1000000000"});
}

TEST_CASE("vtu: NumberOfCells claiming a billion cells", "[bad][vtu]") {
    check_refused("m.vtu",
                  "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n<UnstructuredGrid>\n"
                  "<Piece NumberOfPoints=\"4\" NumberOfCells=\"1000000000\">\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n",
                  {"m.vtu: Piece: expected a NumberOfCells the file can hold", "found 1000000000"});
}

TEST_CASE("vtu: a count that is not a number", "[bad][vtu]") {
    check_refused("m.vtu",
                  "<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid>\n"
                  "<Piece NumberOfPoints=\"-4\" NumberOfCells=\"1\">\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n",
                  {"m.vtu: Piece: expected a whole number in NumberOfPoints, found '-4'"});
}

// VTK's reader allocates tuples times components before it reads a value: a negative count made
// it throw std::length_error out of Update() (found by the fuzz target, tools/fuzz/), a huge one
// would exhaust memory.
TEST_CASE("vtu: NumberOfComponents negative, zero or huge", "[bad][vtu]") {
    const auto file = [](const std::string& components) {
        return "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n<UnstructuredGrid>\n"
               "<Piece NumberOfPoints=\"1\" NumberOfCells=\"0\">\n<Points>\n"
               "<DataArray type=\"Float64\" NumberOfComponents=\"" + components + "\" format=\"ascii\">0 0 0</DataArray>\n"
               "</Points>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    };
    check_refused("m.vtu", file("-1"), {"m.vtu: DataArray: expected a whole number in NumberOfComponents, found '-1'"});
    check_refused("m.vtu", file("0"), {"m.vtu: DataArray: expected NumberOfComponents 1 to 9, found 0"});
    check_refused("m.vtu", file("4000000000"), {"m.vtu: DataArray: expected NumberOfComponents 1 to 9, found 4000000000"});
}

// VTK allocates a block as large as the block header of compressed appended data says, before
// it decompresses anything (found by the libFuzzer target, tools/fuzz/): the header is checked
// against the compressed sizes first.
TEST_CASE("vtu: a compressed block header claiming a huge block", "[bad][vtu]") {
    const ptet::test::ScratchDir dir("huge-block");
    const std::string written = dir.file("seed.vtu");
    ptet::write_mesh(written, ptet::test::cube_of_tets(1));
    std::ifstream in(written, std::ios::binary);
    std::string vtu((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(vtu.find("header_type=\"UInt64\"") != std::string::npos);
    REQUIRE(vtu.find("vtkZLibDataCompressor") != std::string::npos);
    const std::size_t data = vtu.find('_', vtu.find("<AppendedData"));
    REQUIRE(data != std::string::npos);
    // The first array's header: block count, block size, last block size (UInt64 each); both
    // sizes become 2^60 - 1.
    for (int word = 1; word <= 2; ++word)
        for (int byte = 0; byte < 8; ++byte) vtu[data + 1 + 8 * word + byte] = byte < 7 ? '\xff' : '\x0f';
    check_refused("m.vtu", vtu, {"m.vtu: array", "expected a compressed block of at most", "found a claim of 1152921504606846975"});
    // No blocks at all, but a huge block size: VTK allocates that too.
    for (int byte = 0; byte < 8; ++byte) vtu[data + 1 + byte] = 0;
    check_refused("m.vtu", vtu, {"m.vtu: array", "expected the block sizes of an array of no blocks to be at most 1048576"});
    // A byte before the '_' that starts the data: VTK would read the headers from elsewhere.
    std::ifstream again(written, std::ios::binary);
    std::string shifted((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
    shifted.insert(shifted.find('_', shifted.find("<AppendedData")), 1, '\0');
    check_refused("m.vtu", shifted, {"m.vtu: AppendedData: expected only white space before its '_', found byte 0"});
}

TEST_CASE("vtu: binary junk", "[bad][vtu]") {
    check_refused("m.vtu", std::string("\x89PNG\r\n\x1a\n\0\0", 10), {"m.vtu: line 1: expected an XML VTK file"});
}

TEST_CASE("vtu: XML of another VTK type", "[bad][vtu]") {
    check_refused("m.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\">\n</VTKFile>\n",
                  {"m.vtu: VTKFile: expected type=\"UnstructuredGrid\", found type \"PolyData\""});
}

TEST_CASE("vtu: a truncated file", "[bad][vtu]") {
    const std::string whole = ptet::test::read_text(ptet::test::data_path("post.vtu"));
    // Cut inside the inline binary connectivity: its text ends before its compressed header does.
    check_refused("m.vtu", whole.substr(0, whole.size() / 2),
                  {"m.vtu: array connectivity: expected a compressed-data header in its base64 text, found too little text for it"});
}

TEST_CASE("vtu: garbled XML", "[bad][vtu]") {
    check_refused("m.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\"><Unstr<<>>\n",
                  {"m.vtu: VTK cannot read it: "});
}

TEST_CASE("vtu: a missing file", "[bad][vtu]") {
    ptet::test::ScratchDir dir("missing");
    const auto r = ptet::test::run_ptet({"convert", dir.file("none.vtu"), dir.file("out.vtu")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("none.vtu: cannot open the file: no such file") != std::string::npos);
    CHECK(dir.files().empty());
}

// --- The table --------------------------------------------------------------------------

TEST_CASE("an unknown input extension lists the known ones", "[bad]") {
    check_refused("m.stl", "solid x\n", {"m.stl: expected a mesh file extension (.vtu, .vtk, .msh, .mesh, .meshb, .node, .ele, .off), found '.stl'"});
}

TEST_CASE("an unknown output extension is refused before reading", "[bad]") {
    ptet::test::ScratchDir dir("out-ext");
    ptet::test::write_text(dir.file("m.off"), kOff);
    const auto r = ptet::test::run_ptet({"convert", dir.file("m.off"), dir.file("out.obj")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("out.obj: expected a mesh file extension (.vtu, .vtk, .msh, .mesh, .meshb, .node, .ele, .off), found '.obj'") != std::string::npos);
    CHECK(dir.files() == std::vector<std::string>{"m.off"});
}

// --- Not a regular file ------------------------------------------------------------------

TEST_CASE("a directory, a device or a missing file is refused by name before any reader opens it", "[bad]") {
    const ptet::test::ScratchDir dir("bad-not-a-file");
    std::filesystem::create_directory(dir.file("folder.vtu"));
    std::filesystem::create_symlink("/dev/zero", dir.file("zeros.msh"));  // endless, of size 0
    std::filesystem::create_symlink("/dev/zero", dir.file("zeros.ptet.h5"));
    const auto refused = [&](const std::string& name, const std::string& why) {
        INFO(name);
        const auto r = ptet::test::run_ptet({"info", dir.file(name)});
        CHECK(r.exit_code == 1);
        CHECK(r.err.find(dir.file(name) + ": " + why) != std::string::npos);
    };
    refused("folder.vtu", "expected a file, found a directory");
    refused("zeros.msh", "expected a regular file, found a device, pipe or socket");
    refused("zeros.ptet.h5", "expected a regular file, found a device, pipe or socket");
    refused("missing.node", "cannot open the file: no such file");
    refused("missing.ptet.h5", "cannot open the file: no such file");
    CHECK_THROWS_WITH(ptet::read_mesh(dir.file("folder.vtu")), Catch::Contains("found a directory"));
}
