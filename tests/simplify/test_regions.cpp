// Regions (SimplifyOptions::regions): a mesh of several materials or zones, each tet tagged with
// its region. Every level must keep each region apart: its tets stay where the region was, its
// volume stays, and each region on its own stays a valid mesh with its own Euler characteristic
// and boundary components, as the whole domain does.
#include "converters/converters.h"
#include "mesh/geometry.h"
#include "mesh/region_tags.h"
#include "mesh/topology.h"
#include "mesh/unit_cube.h"
#include "tests/simplify/level_checks.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

using namespace ptet;

namespace {

// The tets of `mesh` in region `r` of field `name`, as a mesh of the vertices they use.
TetMesh region_of(const TetMesh& mesh, const std::string& name, double r) {
    const Field& f = *mesh.find_cell_field(name);
    TetMesh out;
    std::vector<VertexId> id(mesh.points.size(), -1);
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
        if (f.values[t] != r) continue;
        Tet c = mesh.tets[t];
        for (auto& v : c) {
            if (id[static_cast<std::size_t>(v)] < 0) {
                id[static_cast<std::size_t>(v)] = static_cast<VertexId>(out.points.size());
                out.points.push_back(mesh.points[static_cast<std::size_t>(v)]);
            }
            v = id[static_cast<std::size_t>(v)];
        }
        out.tets.push_back(c);
    }
    return out;
}

double volume(const TetMesh& m) {
    double v = 0;
    for (std::size_t t = 0; t < m.tets.size(); ++t) v += signed_volume(m, static_cast<TetId>(t));
    return v;
}

std::vector<double> region_values(const TetMesh& mesh, const std::string& name) {
    std::vector<double> values = mesh.find_cell_field(name)->values;
    std::sort(values.begin(), values.end());
    values.erase(std::unique(values.begin(), values.end()), values.end());
    return values;
}

// Simplifies `input` with `options` and checks every sampled level (0: all): the domain and
// every region valid with their input's invariants (and volumes, where its interfaces are
// planar), and `inside(region, point)` true for every corner of every tet of that region.
void check_regions(const TetMesh& input, const SimplifyOptions& options, const std::string& field, std::size_t samples,
                   const std::function<bool(double, const Vec3&)>& inside, bool volumes_kept = true) {
    const auto s = test::simplify_and_build(input, options);
    REQUIRE(s.result.stats.collapses > 0);
    const std::vector<double> regions = region_values(input, field);
    REQUIRE(regions.size() >= 2);
    std::map<double, test::Invariants> expected;
    std::map<double, double> volumes;
    for (double r : regions) {
        const TetMesh part = region_of(input, field, r);
        expected[r] = test::invariants(part);
        volumes[r] = volume(part);
    }
    const test::Invariants domain = test::invariants(input);
    std::vector<std::size_t> levels;
    if (samples == 0) {
        for (std::size_t l = 0; l <= s.progressive.finest_level(); ++l) levels.push_back(l);
    } else {
        levels = test::sampled_levels(s.progressive, samples);
    }
    for (std::size_t level : levels) {
        const TetMesh m = extract_level(s.progressive, level);
        INFO("level " << level << " of " << s.progressive.finest_level() << ", " << m.tets.size() << " tets");
        CHECK(test::level_problem(m, domain, test::Intersections::brute_force) == "");
        const Field& tags = *m.find_cell_field(field);
        std::size_t outside = 0;
        for (std::size_t t = 0; t < m.tets.size(); ++t)
            for (VertexId v : m.tets[t]) outside += !inside(tags.values[t], m.points[static_cast<std::size_t>(v)]);
        CHECK(outside == 0);
        for (double r : regions) {
            INFO("region " << r);
            const TetMesh part = region_of(m, field, r);
            CHECK(test::level_problem(part, expected[r], test::Intersections::brute_force) == "");
            if (volumes_kept) CHECK(std::abs(volume(part) - volumes[r]) <= 1e-12 * volumes[r]);
        }
    }
}

// A cube of n^3 Kuhn-split cells with a cell field "zone" of region(centroid).
TetMesh zoned_cube(int n, const std::function<double(const Vec3&)>& region) {
    TetMesh m = unit_cube_of_tets(n);
    Field zone{"zone", 1, {}};
    for (const Tet& t : m.tets) {
        Vec3 c{0, 0, 0};
        for (VertexId v : t) c = c + 0.25 * m.points[static_cast<std::size_t>(v)];
        zone.values.push_back(region(c));
    }
    m.cell_fields.push_back(zone);
    return m;
}

}  // namespace

TEST_CASE("regions: every level of Gmsh's two boxes keeps each tet in its box", "[simplify][regions]") {
    const TetMesh input = read_mesh(test::data_path("gmsh/two_regions.msh"));
    SimplifyOptions o;
    o.keep_ratio = 0.0;
    REQUIRE(region_field(input, o) == "gmsh:physical");  // found by itself
    // Box 7 is x in [0, 1], box 9 x in [1, 2]: exactly, its vertices lie on those planes.
    const auto in_box = [](double r, const Vec3& p) { return r == 7 ? p[0] <= 1 : p[0] >= 1; };
    check_regions(input, o, "gmsh:physical", 0, in_box);

    // Without regions the same mesh goes further and mixes them: the check above can fail.
    o.regions = "none";
    const auto s = test::simplify_and_build(input, o);
    const TetMesh coarse = extract_level(s.progressive, 0);
    std::size_t mixed = 0;
    const Field& tags = *coarse.find_cell_field("gmsh:physical");
    for (std::size_t t = 0; t < coarse.tets.size(); ++t)
        for (VertexId v : coarse.tets[t]) mixed += !in_box(tags.values[t], coarse.points[static_cast<std::size_t>(v)]);
    CHECK(mixed > 0);
}

TEST_CASE("regions: the blade's slab keeps its two holes around its plugs at every level", "[simplify][regions]") {
    // The link condition must hold in each region: one test over the whole mesh, with every
    // interface in the cone, lets the slab's Euler characteristic go from -1 to 0 here.
    const TetMesh input = read_mesh(test::data_path("gmsh/blade_regions.msh"));
    SimplifyOptions o;
    o.keep_ratio = 0.0;
    // A plug's tets inside its cylinder (radius 0.4 about x = 1 or 3, y = 1), the slab's outside
    // both; Gmsh puts the walls' vertices on the cylinders, to rounding.
    const auto in_place = [](double region, const Vec3& p) {
        const double left = std::hypot(p[0] - 1, p[1] - 1), right = std::hypot(p[0] - 3, p[1] - 1);
        constexpr double r = 0.4, slack = 1e-9;
        if (region == 2) return left <= r + slack;
        if (region == 3) return right <= r + slack;
        return left >= r - slack && right >= r - slack;
    };
    check_regions(input, o, "gmsh:physical", 24, in_place, false);
}

TEST_CASE("regions: TetGen's region attributes (-A) are found and kept apart at every level", "[simplify][regions][tetgen]") {
    if (!test::program_available("tetgen")) {
        WARN("tetgen is not installed: skipped");
        return;
    }
    // Two unit boxes sharing the facet x = 1, with region points 7 (left) and 9 (right).
    test::ScratchDir dir("tetgen-regions");
    test::write_text(dir.file("two.poly"),
                     "12 3 0 0\n1 0 0 0\n2 1 0 0\n3 2 0 0\n4 0 1 0\n5 1 1 0\n6 2 1 0\n7 0 0 1\n8 1 0 1\n9 2 0 1\n"
                     "10 0 1 1\n11 1 1 1\n12 2 1 1\n11 0\n1\n4 1 2 5 4\n1\n4 2 3 6 5\n1\n4 7 8 11 10\n1\n4 8 9 12 11\n"
                     "1\n4 1 2 8 7\n1\n4 2 3 9 8\n1\n4 4 5 11 10\n1\n4 5 6 12 11\n1\n4 1 4 10 7\n1\n4 3 6 12 9\n1\n"
                     "4 2 5 11 8\n0\n2\n1 0.5 0.5 0.5 7 0\n2 1.5 0.5 0.5 9 0\n");
    const auto r = test::run_program("tetgen", {"-pqa0.01AQ", dir.file("two.poly")});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    const TetMesh input = read_mesh(dir.file("two.1.ele"));
    REQUIRE(input.cell_fields.size() == 1);
    CHECK(input.cell_fields[0].name == "tetgen:ref");  // meshio's name for TetGen's region attribute
    SimplifyOptions o;
    o.keep_ratio = 0.0;
    REQUIRE(region_field(input, o) == "tetgen:ref");
    check_regions(input, o, "tetgen:ref", 16, [](double region, const Vec3& p) { return region == 7 ? p[0] <= 1 : p[0] >= 1; });
}

TEST_CASE("regions: three slabs and a ball in a cube stay apart at every level, endpoint and midpoint placement",
          "[simplify][regions]") {
    SimplifyOptions o;
    o.keep_ratio = 0.0;
    o.regions = "zone";
    SECTION("slabs: planar interfaces meeting the boundary") {
        const auto slab = [](const Vec3& p) { return std::floor(3 * p[0]); };
        const TetMesh input = zoned_cube(6, slab);
        const auto in_slab = [](double r, const Vec3& p) { return p[0] >= r / 3 - 1e-15 && p[0] <= (r + 1) / 3 + 1e-15; };
        check_regions(input, o, "zone", 16, in_slab);
        o.placement = Placement::midpoint;
        check_regions(input, o, "zone", 16, in_slab);
    }
    SECTION("a ball of cells: a closed interface of staircase creases inside the domain") {
        const auto ball = [](const Vec3& p) { return norm(p - Vec3{0.5, 0.5, 0.5}) < 0.3 ? 1.0 : 0.0; };
        const TetMesh input = zoned_cube(6, ball);
        // The ball's cells are whole cubes: its tets stay inside their bounding box.
        Box box{{1, 1, 1}, {0, 0, 0}};
        const Field& zone = input.cell_fields[0];
        for (std::size_t t = 0; t < input.tets.size(); ++t)
            if (zone.values[t] == 1)
                for (VertexId v : input.tets[t]) box.include(input.points[static_cast<std::size_t>(v)]);
        const auto in_ball_box = [&](double r, const Vec3& p) {
            if (r == 0) return true;
            for (int k = 0; k < 3; ++k)
                if (p[k] < box.lo[k] || p[k] > box.hi[k]) return false;
            return true;
        };
        check_regions(input, o, "zone", 16, in_ball_box);
    }
}

TEST_CASE("regions: the field is found, named or refused", "[simplify][regions]") {
    TetMesh m = unit_cube_of_tets(1);
    SimplifyOptions o;
    CHECK(region_field(m, o) == "");  // auto, none there
    m.cell_fields.push_back({kGmshGeometrical, 1, std::vector<double>(m.tets.size(), 4)});
    CHECK(region_field(m, o) == "gmsh:geometrical");  // Gmsh's volumes, without groups
    m.cell_fields.push_back({kTetgenRef, 1, std::vector<double>(m.tets.size(), 5)});
    CHECK(region_field(m, o) == "tetgen:ref");
    m.cell_fields.push_back({kMeditRef, 1, std::vector<double>(m.tets.size(), 3)});
    CHECK(region_field(m, o) == "medit:ref");
    m.cell_fields.push_back({kGmshPhysical, 1, std::vector<double>(m.tets.size(), 2)});
    CHECK(region_field(m, o) == "gmsh:physical");  // Gmsh's groups first
    m.cell_fields.push_back({"density", 1, std::vector<double>(m.tets.size(), 0.5)});
    o.regions = "none";
    CHECK(region_field(m, o) == "");
    o.regions = "medit:ref";
    CHECK(region_field(m, o) == "medit:ref");
    o.regions = "zone";
    CHECK_THROWS_WITH(region_field(m, o), "regions: expected a cell field 'zone', found gmsh:geometrical, tetgen:ref, medit:ref, gmsh:physical, density");
    o.regions = "density";
    CHECK_THROWS_WITH(region_field(m, o), "regions: expected cell field 'density' to hold one whole number that fits an int a tet");
    CHECK_THROWS_WITH(simplify(m, o), "regions: expected cell field 'density' to hold one whole number that fits an int a tet");
}

TEST_CASE("regions: a vertex of an interface moves only along it", "[simplify][regions]") {
    // The 4x4x4 grid in two regions, x below and above 1/2: the interface is the plane x = 1/2.
    TetMesh m = zoned_cube(4, [](const Vec3& p) { return p[0] < 0.5 ? 1.0 : 2.0; });
    SimplifyOptions o;
    o.regions = "zone";
    // The centre (1/2, 1/2, 1/2) is inside the interface; its neighbour at x = 1/4 is inside
    // the domain, off the interface, the one at z = 1/4 on it.
    const auto at = [&](const Vec3& p) {
        for (std::size_t v = 0; v < m.points.size(); ++v)
            if (m.points[v] == p) return static_cast<VertexId>(v);
        FAIL("no vertex at the point");
        return VertexId{-1};
    };
    const VertexId centre = at({0.5, 0.5, 0.5});
    const VertexId off = at({0.25, 0.5, 0.5});
    const VertexId on = at({0.5, 0.5, 0.25});
    // Onto a vertex off the interface: the interface would dent, refused as the boundary is.
    const auto across = check_collapse(m, centre, off, o);
    INFO("refusal " << (across ? static_cast<int>(*across) : -1));
    CHECK(across == Refusal::dent);
    // Without regions it is an interior vertex and may go.
    SimplifyOptions plain;
    plain.regions = "none";
    CHECK(check_collapse(m, centre, off, plain) != Refusal::dent);
    // Along the interface the static tests let it go (the dynamic ones decide).
    const auto along = check_collapse(m, centre, on, o);
    CHECK((!along || (*along != Refusal::dent && *along != Refusal::interior_edge_between_boundary_vertices)));

    // Where the interface meets the boundary z = 0 (a junction), a vertex slides only along that
    // line: not onto the interface above it, nor onto the boundary beside it.
    const VertexId junction = at({0.5, 0.5, 0});
    CHECK(check_collapse(m, junction, at({0.5, 0.5, 0.25}), o) == Refusal::feature_edge);
    CHECK(check_collapse(m, junction, at({0.25, 0.5, 0}), o) == Refusal::feature_edge);
    CHECK(check_collapse(m, junction, at({0.5, 0.25, 0}), o) == std::nullopt);
    CHECK(check_collapse(m, junction, at({0.5, 0.25, 0}), plain) == std::nullopt);  // a boundary vertex without regions
    // Where the junction turns, at the cube's edge, the vertex is a corner.
    CHECK(check_collapse(m, at({0.5, 0, 0}), at({0.5, 0.25, 0}), o) == Refusal::corner);
}

TEST_CASE("ptet simplify --regions: the field used is recorded, a wrong one is refused before any output", "[simplify][regions][cli]") {
    test::ScratchDir dir("simplify_regions");
    const std::string input = test::data_path("gmsh/two_regions.msh");
    const auto run = test::run_ptet({"simplify", input, "-o", dir.file("r.ptet.h5"), "-q"});
    INFO(run.err);
    REQUIRE(run.exit_code == 0);
    const auto info = test::run_ptet({"info", dir.file("r.ptet.h5")});
    CHECK(info.out.find(" regions=gmsh:physical ") != std::string::npos);
    REQUIRE(test::run_ptet({"simplify", input, "-o", dir.file("n.ptet.h5"), "-q", "--regions", "none"}).exit_code == 0);
    CHECK(test::run_ptet({"info", dir.file("n.ptet.h5")}).out.find(" regions=none ") != std::string::npos);

    const auto level = test::run_ptet({"simplify", input, "-o", dir.file("l.vtu"), "--ratio", "0.5"});
    CHECK(level.err.find(" s, regions kept apart by gmsh:physical\n") != std::string::npos);
    const auto plain = test::run_ptet({"simplify", test::data_path("cylinder.vtu"), "-o", dir.file("c.vtu"), "--ratio", "0.5"});
    CHECK(plain.err.find("regions") == std::string::npos);

    const auto bad = test::run_ptet({"simplify", input, "-o", dir.file("bad.vtu"), "--ratio", "0.5", "--regions", "zone"});
    CHECK(bad.exit_code == 1);
    CHECK(bad.err.find("two_regions.msh: regions: expected a cell field 'zone', found gmsh:physical, gmsh:geometrical") != std::string::npos);
    CHECK(dir.files() == std::vector<std::string>{"c.vtu", "l.vtu", "n.ptet.h5", "r.ptet.h5"});
}
