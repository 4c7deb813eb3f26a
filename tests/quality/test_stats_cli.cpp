// `ptet stats` from the command line: the JSON keys and values on meshes with known answers,
// and the exit codes for bad input and wrong usage.
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

using namespace ptet;

namespace {

// A minimal ASCII VTU (VTK XML UnstructuredGrid) of a tet mesh with its point fields.
void write_ascii_vtu(const std::string& path, const TetMesh& m) {
    std::ostringstream o;
    o << std::setprecision(17);
    o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
      << "<UnstructuredGrid><Piece NumberOfPoints=\"" << m.points.size() << "\" NumberOfCells=\"" << m.tets.size()
      << "\">\n<PointData>\n";
    for (const auto& f : m.point_fields) {
        o << "<DataArray type=\"Float64\" Name=\"" << f.name << "\" NumberOfComponents=\"" << f.components
          << "\" format=\"ascii\">\n";
        for (double v : f.values) o << v << " ";
        o << "\n</DataArray>\n";
    }
    o << "</PointData>\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n";
    for (const auto& p : m.points) o << p[0] << " " << p[1] << " " << p[2] << "\n";
    o << "</DataArray></Points>\n<Cells>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& t : m.tets) o << t[0] << " " << t[1] << " " << t[2] << " " << t[3] << "\n";
    o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    for (std::size_t i = 1; i <= m.tets.size(); ++i) o << 4 * i << " ";
    o << "\n</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n";
    for (std::size_t i = 0; i < m.tets.size(); ++i) o << "10 ";
    o << "\n</DataArray>\n</Cells>\n</Piece></UnstructuredGrid>\n</VTKFile>\n";
    test::write_text(path, o.str());
}

// The number after "KEY": in a flat JSON object (null gives NaN).
double json_number(const std::string& json, const std::string& key) {
    const std::string needle = "\"" + key + "\": ";
    const auto at = json.find(needle);
    REQUIRE(at != std::string::npos);
    const char* start = json.c_str() + at + needle.size();
    if (std::string(start, 4) == "null") return NAN;
    char* end = nullptr;
    const double v = std::strtod(start, &end);
    REQUIRE(end != start);
    return v;
}

}  // namespace

TEST_CASE("ptet stats --json on a cube against a shrunk cube", "[quality][cli]") {
    test::ScratchDir dir("stats");
    TetMesh small = test::cube_of_tets(1);
    for (auto& p : small.points)
        for (double& x : p) x = 0.25 + 0.5 * x;
    for (std::size_t i = 0; i < small.points.size(); ++i) {
        const auto& p = small.points[i];
        small.point_fields[0].values[i] = p[0] + 2 * p[1] * p[1] + 3 * p[2];
    }
    write_ascii_vtu(dir.file("big.vtu"), test::cube_of_tets(4));
    write_ascii_vtu(dir.file("small.vtu"), small);
    const auto r = test::run_ptet({"stats", dir.file("big.vtu"), dir.file("small.vtu"), "--json"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(json_number(r.out, "outside") == Approx(98.0 / 125.0));
    CHECK(json_number(r.out, "vol_ratio") == Approx(0.125));
    CHECK(json_number(r.out, "hausdorff") == Approx(0.25));
    CHECK(json_number(r.out, "nonpos") == 0);
    CHECK(json_number(r.out, "nonmanifold") == 0);
    CHECK(json_number(r.out, "self_intersections") == 0);
    CHECK(json_number(r.out, "tets") == 6);
    CHECK(json_number(r.out, "verts") == 8);
    CHECK(json_number(r.out, "min_dihedral_deg") == Approx(45.0));
    CHECK(json_number(r.out, "p01_dihedral_deg") == Approx(45.0));
    CHECK(std::isfinite(json_number(r.out, "field_rms")));
    CHECK(std::isfinite(json_number(r.out, "field_max")));
    // One line, one object.
    CHECK(r.out.front() == '{');
    CHECK(r.out.find('\n') == r.out.size() - 1);
}

TEST_CASE("ptet stats: the quadratic field's known error through the command line", "[quality][cli]") {
    test::ScratchDir dir("stats");
    write_ascii_vtu(dir.file("fine.vtu"), test::cube_of_tets(2));
    write_ascii_vtu(dir.file("coarse.vtu"), test::cube_of_tets(1));
    const auto r = test::run_ptet({"stats", "--field", "f", dir.file("fine.vtu"), dir.file("coarse.vtu"), "--json"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(json_number(r.out, "field_max") == Approx(1.0 / 12.0));
    CHECK(json_number(r.out, "field_rms") == Approx(std::sqrt(1.0 / 3.0) / 12.0));

    const auto text = test::run_ptet({"stats", dir.file("fine.vtu"), dir.file("coarse.vtu")});
    REQUIRE(text.exit_code == 0);
    CHECK(text.out.find("field f") != std::string::npos);
    CHECK(text.out.find("hausdorff") != std::string::npos);
}

TEST_CASE("ptet stats: bad input exits 1 naming the problem, wrong usage exits 2", "[quality][cli]") {
    test::ScratchDir dir("stats");
    write_ascii_vtu(dir.file("a.vtu"), test::cube_of_tets(1));
    const auto missing_field = test::run_ptet({"stats", "--field", "pressure", dir.file("a.vtu"), dir.file("a.vtu")});
    CHECK(missing_field.exit_code == 1);
    CHECK(missing_field.err.find("pressure") != std::string::npos);

    const auto missing_file = test::run_ptet({"stats", dir.file("a.vtu"), dir.file("nothing.vtu")});
    CHECK(missing_file.exit_code == 1);
    CHECK(missing_file.err.find("nothing.vtu") != std::string::npos);

    CHECK(test::run_ptet({"stats", dir.file("a.vtu")}).exit_code == 2);
}

TEST_CASE("ptet info ARCHIVE --plot draws the level curves", "[quality][cli][svg]") {
    test::ScratchDir dir("plot");
    write_ascii_vtu(dir.file("cube.vtu"), test::cube_of_tets(4));
    const auto simplified = test::run_ptet({"simplify", dir.file("cube.vtu"), "-o", dir.file("cube.ptet.h5"),
                                            "--ratio", "0.2", "--quiet"});
    INFO(simplified.err);
    REQUIRE(simplified.exit_code == 0);
    const auto r = test::run_ptet({"info", dir.file("cube.ptet.h5"), "--plot", dir.file("levels.svg")});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    const std::string svg = test::read_text(dir.file("levels.svg"));
    CHECK(svg.rfind("<?xml", 0) == 0);
    CHECK(svg.find("<polyline") != std::string::npos);  // the volume change at least
    CHECK(svg.find("volume change") != std::string::npos);
    CHECK(svg.find(">f<") != std::string::npos);         // the legend names the point field

    const auto mesh = test::run_ptet({"info", dir.file("cube.vtu"), "--plot", dir.file("no.svg")});
    CHECK(mesh.exit_code == 2);
    CHECK(!std::ifstream(dir.file("no.svg")).good());
}
