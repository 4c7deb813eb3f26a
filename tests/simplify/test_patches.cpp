// Boundary patches (SimplifyOptions::keep_patches): the input's tagged triangles. Every level
// carries them as their images (mesh/level_triangles.h), the boundary of its tets, each with
// its patch's tag; kept, a border between patches stays on its line as a crease does, even
// across a flat face, where the feature angle alone would let it move.
#include "converters/converters.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"
#include "mesh/validity.h"
#include "quality/compare.h"
#include "simplify/working_mesh.h"
#include "tests/simplify/level_checks.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

using namespace ptet;

namespace {

// The cube's bottom face (z = 0) in two patches, 1 for x < 1/2 and 2 beyond, its other faces
// patch 3: the border x = 1/2 crosses a flat face.
TetMesh cube_with_split_bottom(int n) {
    TetMesh mesh = test::cube_of_tets(n);
    for (const BoundaryFace& f : boundary_faces(mesh.tets)) {
        const auto& p = mesh.points;
        const Vec3 a = p[f.corners[0]], b = p[f.corners[1]], c = p[f.corners[2]];
        const bool bottom = a[2] == 0 && b[2] == 0 && c[2] == 0;
        const double x = (a[0] + b[0] + c[0]) / 3;
        mesh.triangles.corners.push_back(f.corners);
        mesh.triangles.tags.push_back(bottom ? (x < 0.5 ? 1 : 2) : 3);
    }
    mesh.triangles.names = {{1, "inlet"}, {2, "outlet"}};
    return mesh;
}

// "" if every triangle of patch 1 (2) lies on the bottom at x <= 1/2 (>= 1/2) and none of
// patch 3 does, else the first that does not.
std::string patch_out_of_place(const TetMesh& level) {
    for (std::size_t i = 0; i < level.triangles.size(); ++i) {
        const int tag = level.triangles.tags[i];
        bool bottom = true, left = true, right = true;
        for (VertexId v : level.triangles.corners[i]) {
            const Vec3& x = level.points[static_cast<std::size_t>(v)];
            bottom = bottom && x[2] == 0;
            left = left && x[0] <= 0.5;
            right = right && x[0] >= 0.5;
        }
        const bool in_place = tag == 3 ? !bottom : bottom && (tag == 1 ? left : right);
        if (!in_place) return "triangle " + std::to_string(i) + " of patch " + std::to_string(tag) + " is out of place";
    }
    return "";
}

// What ptet info says of the inner tagged triangles (from the mesh's own adjacency), with each
// tet's region from `region_field` (none if empty).
InnerSurfaces info_classifies(const TetMesh& m, const std::string& region_field = "") {
    std::vector<std::int32_t> regions;
    if (!region_field.empty())
        for (double r : m.find_cell_field(region_field)->values) regions.push_back(static_cast<std::int32_t>(r));
    return classify_inner_surfaces(m, regions, face_adjacency(m.tets), vertex_tets(m.tets, m.points.size()));
}

// The total area of the triangles tagged `tag`.
double tag_area(const TetMesh& m, int tag) {
    double area = 0;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        if (m.triangles.tags[i] != tag) continue;
        const auto& c = m.triangles.corners[i];
        const auto at = [&](int k) { return m.points[static_cast<std::size_t>(c[k])]; };
        area += 0.5 * norm(triangle_normal(at(0), at(1), at(2)));
    }
    return area;
}

// Whether every corner of the triangles tagged `tag` has coordinate `axis` equal to `value`.
bool tag_on_plane(const TetMesh& m, int tag, int axis, double value) {
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        if (m.triangles.tags[i] != tag) continue;
        for (VertexId v : m.triangles.corners[i])
            if (m.points[static_cast<std::size_t>(v)][axis] != value) return false;
    }
    return true;
}

// `input` simplified to `ratio` of its tets, its patches kept or not.
test::SimplifiedMesh simplify_to(const TetMesh& input, double ratio, bool keep_patches) {
    SimplifyOptions options;
    options.keep_ratio = ratio;
    options.keep_patches = keep_patches;
    return test::simplify_and_build(input, options);
}

}  // namespace

TEST_CASE("every level carries the boundary patches, and a border across a flat face stays where it is", "[simplify][triangles]") {
    const Placement placement = GENERATE(Placement::endpoint, Placement::midpoint, Placement::quadric);
    INFO(placement_name(placement));
    const TetMesh input = cube_with_split_bottom(8);
    REQUIRE(patch_out_of_place(input) == "");
    SimplifyOptions options;
    options.keep_ratio = 0.1;
    options.placement = placement;
    const test::SimplifiedMesh s = test::simplify_and_build(input, options);
    const Progressive& p = s.progressive;
    CHECK(s.result.stats.tets_end <= static_cast<std::int64_t>(input.tets.size()) / 5);
    for (std::size_t level = 0; level <= p.finest_level(); ++level) {
        const TetMesh m = extract_level(p, level);
        INFO("level " << level);
        REQUIRE(test::triangles_are_the_boundary(m));
        REQUIRE(patch_out_of_place(m) == "");
        REQUIRE(m.triangles.names == input.triangles.names);
        // Every triangle a face of a tet (the full check, with its intersection search, on some).
        if (level % 16 == 0) REQUIRE(check_validity(m).stray_triangles == 0);
    }
    const TetMesh base = extract_level(p, 0);
    CHECK(std::set<int>(base.triangles.tags.begin(), base.triangles.tags.end()) == std::set<int>{1, 2, 3});
    // The finest level in the input's order is the input, triangles as they were.
    CHECK(restore_input(p).triangles.corners == input.triangles.corners);
}

TEST_CASE("without keeping the patches, the border moves off its line (what the test above would see)", "[simplify][triangles]") {
    const TetMesh input = cube_with_split_bottom(8);
    SimplifyOptions options;
    options.keep_ratio = 0.1;
    options.keep_patches = false;
    const test::SimplifiedMesh s = test::simplify_and_build(input, options);
    const TetMesh base = extract_level(s.progressive, 0);
    // The triangles still are the boundary, each with the tag of a triangle it came from.
    CHECK(test::triangles_are_the_boundary(base));
    CHECK(patch_out_of_place(base) != "");
}

TEST_CASE("tagged triangles that cut the domain in two are an interface: every level keeps the whole surface, in place",
          "[simplify][triangles]") {
    const Placement placement = GENERATE(Placement::endpoint, Placement::midpoint, Placement::quadric);
    const bool keep = GENERATE(true, false);
    INFO(placement_name(placement) << (keep ? ", patches kept" : ", --patches none"));
    // The cube's inner faces on the plane x = 1/2, tagged 7, and its boundary tagged 1.
    TetMesh input = test::cube_of_tets(8);
    input.triangles = test::boundary_tagged_in_turn(input, 1);
    const std::size_t boundary = input.triangles.size();
    std::set<Triangle> seen;
    for (const Tet& t : input.tets) {
        for (const auto& f : kTetFaceCorners) {
            Triangle c{t[f[0]], t[f[1]], t[f[2]]};
            if (std::any_of(c.begin(), c.end(), [&](VertexId v) { return input.points[static_cast<std::size_t>(v)][0] != 0.5; })) continue;
            std::sort(c.begin(), c.end());
            if (seen.insert(c).second) {
                input.triangles.corners.push_back(c);
                input.triangles.tags.push_back(7);
            }
        }
    }
    const std::size_t inner = input.triangles.size() - boundary;
    REQUIRE(inner == 2 * 8 * 8);
    SimplifyOptions options;
    options.keep_ratio = 0.1;
    options.placement = placement;
    options.keep_patches = keep;
    const test::SimplifiedMesh s = test::simplify_and_build(input, options);
    const Progressive& p = s.progressive;
    CHECK(s.result.stats.inner_interfaces == (keep ? static_cast<std::int64_t>(inner) : 0));
    CHECK(s.result.stats.baffle_triangles == 0);
    CHECK(s.result.stats.tets_end <= static_cast<std::int64_t>(input.tets.size()) / 5);
    std::size_t fewest = inner;
    bool all_in_place = true;
    for (std::size_t level = 0; level <= p.finest_level(); level += 5) {
        const TetMesh m = extract_level(p, level);
        INFO("level " << level);
        // The plane's triangles on it and covering it (area 1), and no tet across it.
        const auto on_plane = static_cast<std::size_t>(std::count(m.triangles.tags.begin(), m.triangles.tags.end(), 7));
        all_in_place = all_in_place && tag_on_plane(m, 7, 0, 0.5);
        const double area = tag_area(m, 7);
        fewest = std::min(fewest, on_plane);
        for (const Tet& t : m.tets) {
            bool left = false, right = false;
            for (VertexId v : t) {
                left = left || m.points[static_cast<std::size_t>(v)][0] < 0.5;
                right = right || m.points[static_cast<std::size_t>(v)][0] > 0.5;
            }
            all_in_place = all_in_place && !(left && right);
        }
        if (!keep) continue;
        REQUIRE(all_in_place);
        REQUIRE(area == Approx(1.0).epsilon(1e-12));
        if (level % 20 == 0) REQUIRE(check_validity(m).stray_triangles == 0);
    }
    // Kept, the surface is simplified with the mesh; without keeping it, some level
    // loses its place or its triangles (what the checks above would see).
    if (keep) CHECK(fewest < inner / 2);
    if (!keep) CHECK((!all_in_place || fewest < inner));
}

TEST_CASE("a tagged face inside the domain that cuts nothing off is a baffle, kept, beside a surface that does",
          "[simplify][triangles]") {
    // The plane x = 1/2 cuts the cube in two (an interface); one more inner face, tagged 9, in
    // the left half, is a baffle of one triangle: each of its edges is its free border, so no
    // collapse may merge two of them, and it stays where it is.
    TetMesh input = test::cube_of_tets(4);
    input.triangles = test::boundary_tagged_in_turn(input, 1);
    std::set<Triangle> seen;
    Triangle lone{-1, -1, -1};
    for (const Tet& t : input.tets) {
        for (const auto& f : kTetFaceCorners) {
            Triangle c{t[f[0]], t[f[1]], t[f[2]]};
            const auto x = [&](int k) { return input.points[static_cast<std::size_t>(c[k])][0]; };
            if (x(0) == 0.5 && x(1) == 0.5 && x(2) == 0.5) {
                std::sort(c.begin(), c.end());
                if (seen.insert(c).second) {
                    input.triangles.corners.push_back(c);
                    input.triangles.tags.push_back(7);
                }
            } else if (lone[0] < 0 && x(0) < 0.5 && x(1) < 0.5 && x(2) < 0.5 && x(0) > 0 && x(1) > 0 && x(2) > 0) {
                lone = c;
            }
        }
    }
    REQUIRE(lone[0] >= 0);
    input.triangles.corners.push_back(lone);
    input.triangles.tags.push_back(9);
    SimplifyOptions options;
    options.keep_ratio = 0.05;
    const test::SimplifiedMesh s = test::simplify_and_build(input, options);
    CHECK(s.result.stats.inner_interfaces == 2 * 4 * 4);
    CHECK(s.result.stats.baffle_triangles == 1);
    CHECK(info_classifies(input).interfaces == 2 * 4 * 4);
    CHECK(info_classifies(input).baffles == 1);
    for (std::size_t level = 0; level <= s.progressive.finest_level(); ++level) {
        const TetMesh m = extract_level(s.progressive, level);
        INFO("level " << level);
        const auto it = std::find(m.triangles.tags.begin(), m.triangles.tags.end(), 9);
        REQUIRE(it != m.triangles.tags.end());
        REQUIRE(std::count(it + 1, m.triangles.tags.end(), 9) == 0);
        std::set<Vec3> there, was;
        for (VertexId v : m.triangles.corners[static_cast<std::size_t>(it - m.triangles.tags.begin())])
            there.insert(m.points[static_cast<std::size_t>(v)]);
        for (VertexId v : lone) was.insert(input.points[static_cast<std::size_t>(v)]);
        REQUIRE(there == was);
    }
}

TEST_CASE("a baffle with a hole keeps its hole and its corners on every level", "[simplify][triangles]") {
    // The cube's faces on the plane x = 1/2 between the squares |y - 1/2|, |z - 1/2| <= 3/8 and
    // <= 1/8, tagged 7: a square ring of 256 triangles inside the domain, its two sides one piece.
    // Collapsing an edge across the ring would pinch it; sliding a border vertex round a corner
    // of a square would cut it off.
    TetMesh input = test::cube_of_tets(16);
    input.triangles = test::boundary_tagged_in_turn(input, 1);
    std::set<Triangle> seen;
    for (const Tet& t : input.tets) {
        for (const auto& f : kTetFaceCorners) {
            Triangle c{t[f[0]], t[f[1]], t[f[2]]};
            Vec3 centre{0, 0, 0};
            for (VertexId v : c) centre = centre + (1.0 / 3) * input.points[static_cast<std::size_t>(v)];
            const bool on_plane = std::all_of(c.begin(), c.end(), [&](VertexId v) { return input.points[static_cast<std::size_t>(v)][0] == 0.5; });
            const double r = std::max(std::fabs(centre[1] - 0.5), std::fabs(centre[2] - 0.5));
            std::sort(c.begin(), c.end());
            if (on_plane && r > 0.125 && r < 0.375 && seen.insert(c).second) {
                input.triangles.corners.push_back(c);
                input.triangles.tags.push_back(7);
            }
        }
    }
    REQUIRE(seen.size() == 256);
    // Euler characteristic and area of the ring's triangles, and whether all lie on the plane.
    struct Ring {
        long euler = 0;
        double area = 0;
        bool on_plane = true;
        std::size_t triangles = 0;
    };
    const auto ring = [](const TetMesh& m) {
        Ring r;
        std::set<VertexId> vertices;
        std::set<std::pair<VertexId, VertexId>> edges;
        for (std::size_t i = 0; i < m.triangles.size(); ++i) {
            if (m.triangles.tags[i] != 7) continue;
            const auto& c = m.triangles.corners[i];
            ++r.triangles;
            for (int k = 0; k < 3; ++k) {
                vertices.insert(c[k]);
                edges.insert(std::minmax(c[k], c[(k + 1) % 3]));
            }
        }
        r.on_plane = tag_on_plane(m, 7, 0, 0.5);
        r.area = tag_area(m, 7);
        r.euler = static_cast<long>(vertices.size()) - static_cast<long>(edges.size()) + static_cast<long>(r.triangles);
        return r;
    };
    REQUIRE(ring(input).euler == 0);
    REQUIRE(ring(input).area == Approx(0.5));
    SimplifyOptions options;
    options.keep_ratio = 0.001;  // as far as it goes
    const test::SimplifiedMesh s = test::simplify_and_build(input, options);
    CHECK(s.result.stats.baffle_triangles == 256);
    for (std::size_t level = 0; level <= s.progressive.finest_level(); level += 4) {
        const TetMesh m = extract_level(s.progressive, level);
        INFO("level " << level);
        const Ring r = ring(m);
        REQUIRE(r.euler == 0);
        REQUIRE(r.on_plane);
        REQUIRE(r.area == Approx(0.5).epsilon(1e-12));
        if (level % 256 == 0) REQUIRE(check_validity(m).stray_triangles == 0);
    }
    // The ring is simplified: its eight corners stay, most of the rest go.
    CHECK(ring(extract_level(s.progressive, 0)).triangles < 256 / 4);
}

TEST_CASE("with regions, a baffle in one and a surface cutting the other are kept at every level, each tet in its region",
          "[simplify][triangles][regions]") {
    // Regions 1 (x < 1/2) and 2 of the cube; tagged inside: a plate on z = 1/2 over x in
    // [1/8, 3/8], y in [1/4, 3/4] (tag 8: a baffle in region 1) and the plane x = 3/4 (tag 9,
    // cutting region 2 in two).
    TetMesh input = test::cube_of_tets(8);
    input.triangles = test::boundary_tagged_in_turn(input, 1);
    Field zone{"zone", 1, {}};
    for (const Tet& t : input.tets) {
        double x = 0;
        for (VertexId v : t) x += input.points[static_cast<std::size_t>(v)][0] / 4;
        zone.values.push_back(x < 0.5 ? 1 : 2);
    }
    input.cell_fields.push_back(zone);
    std::set<Triangle> seen;
    for (const Tet& t : input.tets)
        for (const auto& f : kTetFaceCorners) {
            Triangle c{t[f[0]], t[f[1]], t[f[2]]};
            const auto all = [&](int axis, double value) {
                return std::all_of(c.begin(), c.end(), [&](VertexId v) { return input.points[static_cast<std::size_t>(v)][axis] == value; });
            };
            Vec3 centre{0, 0, 0};
            for (VertexId v : c) centre = centre + (1.0 / 3) * input.points[static_cast<std::size_t>(v)];
            const bool plate = all(2, 0.5) && centre[0] > 0.125 && centre[0] < 0.375 && centre[1] > 0.25 && centre[1] < 0.75;
            const bool wall = all(0, 0.75);
            std::sort(c.begin(), c.end());
            if ((plate || wall) && seen.insert(c).second) {
                input.triangles.corners.push_back(c);
                input.triangles.tags.push_back(plate ? 8 : 9);
            }
        }
    REQUIRE(tag_area(input, 8) == Approx(0.125));
    REQUIRE(tag_area(input, 9) == Approx(1.0));
    SimplifyOptions options;
    options.keep_ratio = 0.05;
    options.regions = "zone";
    const test::SimplifiedMesh s = test::simplify_and_build(input, options);
    CHECK(s.result.stats.baffle_triangles == 16);
    CHECK(s.result.stats.inner_interfaces == 128);
    CHECK(info_classifies(input, "zone").baffles == 16);
    CHECK(info_classifies(input, "zone").interfaces == 128);
    CHECK(s.result.stats.tets_end <= static_cast<std::int64_t>(input.tets.size()) / 10);
    for (std::size_t level = 0; level <= s.progressive.finest_level(); level += 3) {
        const TetMesh m = extract_level(s.progressive, level);
        INFO("level " << level);
        REQUIRE(tag_area(m, 8) == Approx(0.125).epsilon(1e-12));
        REQUIRE(tag_area(m, 9) == Approx(1.0).epsilon(1e-12));
        REQUIRE(tag_on_plane(m, 8, 2, 0.5));
        REQUIRE(tag_on_plane(m, 9, 0, 0.75));
        // Each tet on its region's side of x = 1/2 and on one side of x = 3/4.
        const Field& z = m.cell_fields[0];
        for (std::size_t t = 0; t < m.tets.size(); ++t) {
            double low = 1, high = 0;
            for (VertexId v : m.tets[t]) {
                low = std::min(low, m.points[static_cast<std::size_t>(v)][0]);
                high = std::max(high, m.points[static_cast<std::size_t>(v)][0]);
            }
            REQUIRE((z.values[t] == 1 ? high <= 0.5 : low >= 0.5));
            REQUIRE((high <= 0.75 || low >= 0.75));
        }
        if (level % 30 == 0) REQUIRE(check_validity(m).stray_triangles == 0);
    }
}

TEST_CASE("a Gmsh baffle inside the domain is on every level, whole, in its plane, and simplified", "[simplify][triangles]") {
    // tests/data/gmsh/baffle.msh: the unit box with a plate at x = 1/2, y and z in [1/4, 3/4],
    // embedded in its volume: physical surface 12 (66 triangles), its walls 11.
    const TetMesh input = read_mesh(test::data_path("gmsh/baffle.msh"));
    struct Plate {
        std::size_t triangles = 0, off = 0;
        double area = 0;
    };
    const auto plate = [](const TetMesh& m) {
        Plate p;
        const auto at = [&](VertexId v) { return m.points[static_cast<std::size_t>(v)]; };
        for (std::size_t i = 0; i < m.triangles.size(); ++i) {
            if (m.triangles.tags[i] != 12) continue;
            ++p.triangles;
            for (VertexId v : m.triangles.corners[i]) {
                const Vec3 x = at(v);
                p.off += std::fabs(x[0] - 0.5) > 1e-12 || x[1] < 0.25 || x[1] > 0.75 || x[2] < 0.25 || x[2] > 0.75;
            }
        }
        p.area = tag_area(m, 12);
        return p;
    };
    REQUIRE(plate(input).triangles == 66);
    REQUIRE(plate(input).area == Approx(0.25));
    for (const bool keep : {true, false}) {
        INFO((keep ? "patches kept" : "--patches none"));
        const test::SimplifiedMesh s = simplify_to(input, 0.1, keep);
        CHECK(s.result.stats.baffle_triangles == (keep ? 66 : 0));
        CHECK(s.result.stats.inner_interfaces == 0);
        const TetMesh base = extract_level(s.progressive, 0);
        CHECK(base.tets.size() <= input.tets.size() / 9);
        bool whole = true;
        for (std::size_t level = 0; level <= s.progressive.finest_level(); level += 50) {
            INFO("level " << level);
            const TetMesh m = extract_level(s.progressive, level);
            const Plate p = plate(m);
            // Covered by faces of a valid mesh, no tet can cross it.
            whole = whole && p.off == 0 && p.area == Approx(0.25).epsilon(1e-12);
            if (!keep) continue;
            REQUIRE(whole);
            REQUIRE(check_validity(m).stray_triangles == 0);
        }
        if (keep) CHECK(plate(base).triangles < 66 / 2);
        if (!keep) CHECK(!whole);  // what the checks above would see
    }
}

TEST_CASE("a Gmsh shell inside the domain is an interface: every level keeps it whole, on the inner box, and simplifies it",
          "[simplify][triangles]") {
    // tests/data/gmsh/inner_shell.msh: the unit box around the box [0.3, 0.7]^3, one physical
    // volume; the inner box's faces are physical surface 12 (264 triangles, area 0.96).
    const TetMesh input = read_mesh(test::data_path("gmsh/inner_shell.msh"));
    const auto inside = [](const Vec3& x, double margin) {
        return x[0] > 0.3 + margin && x[0] < 0.7 - margin && x[1] > 0.3 + margin && x[1] < 0.7 - margin &&
               x[2] > 0.3 + margin && x[2] < 0.7 - margin;
    };
    struct Shell {
        std::size_t triangles = 0, off = 0, crossing = 0;
        double area = 0;
    };
    const auto shell = [&](const TetMesh& m) {
        Shell s;
        const auto at = [&](VertexId v) { return m.points[static_cast<std::size_t>(v)]; };
        for (std::size_t i = 0; i < m.triangles.size(); ++i) {
            if (m.triangles.tags[i] != 12) continue;
            ++s.triangles;
            for (VertexId v : m.triangles.corners[i]) s.off += inside(at(v), 1e-12) || !inside(at(v), -1e-12);
        }
        s.area = tag_area(m, 12);
        for (const Tet& t : m.tets) {
            bool in = false, out = false;
            for (VertexId v : t) {
                in = in || inside(at(v), 1e-12);
                out = out || !inside(at(v), -1e-12);
            }
            s.crossing += in && out;
        }
        return s;
    };
    REQUIRE(shell(input).triangles == 264);
    REQUIRE(shell(input).area == Approx(0.96));
    for (const bool keep : {true, false}) {
        INFO((keep ? "patches kept" : "--patches none"));
        const test::SimplifiedMesh s = simplify_to(input, 0.05, keep);
        CHECK(s.result.stats.inner_interfaces == (keep ? 264 : 0));
        CHECK(s.result.stats.baffle_triangles == 0);
        CHECK(s.result.stats.tets_end <= static_cast<std::int64_t>(input.tets.size()) / 19);
        bool all_in_place = true;
        for (std::size_t level = 0; level <= s.progressive.finest_level(); level += 25) {
            INFO("level " << level);
            const Shell at = shell(extract_level(s.progressive, level));
            all_in_place = all_in_place && at.off == 0 && at.crossing == 0 && at.area == Approx(0.96);
            if (keep) REQUIRE(all_in_place);
        }
        if (keep) CHECK(shell(extract_level(s.progressive, 0)).triangles < 264 / 8);
        if (!keep) CHECK(!all_in_place);  // what the checks above would see
    }
}

TEST_CASE("a face tagged twice takes its first tag, and a tagged face inside the domain is kept apart from the patches",
          "[simplify][triangles]") {
    TetMesh input = cube_with_split_bottom(4);
    // The first bottom triangle of patch 1 again, as patch 2; an interior face, tagged 9.
    const auto first = std::find(input.triangles.tags.begin(), input.triangles.tags.end(), 1) - input.triangles.tags.begin();
    input.triangles.corners.push_back(input.triangles.corners[static_cast<std::size_t>(first)]);
    input.triangles.tags.push_back(2);
    const Tet& t = input.tets[input.tets.size() / 2];
    input.triangles.corners.push_back({t[0], t[1], t[2]});
    input.triangles.tags.push_back(9);
    SimplifyOptions options;
    options.keep_ratio = 0.2;
    const test::SimplifiedMesh s = test::simplify_and_build(input, options);
    for (std::size_t level = 0; level <= s.progressive.finest_level(); level += 7) {
        const TetMesh m = extract_level(s.progressive, level);
        INFO("level " << level);
        // Each face once, every one a face of a tet.
        REQUIRE(check_validity(m).stray_triangles == 0);
        std::set<Triangle> faces;
        for (Triangle c : m.triangles.corners) {
            std::sort(c.begin(), c.end());
            REQUIRE(faces.insert(c).second);
        }
        CHECK(std::count(m.triangles.tags.begin(), m.triangles.tags.end(), 9) == 1);  // a baffle, kept
        std::vector<int> tags;
        std::copy_if(m.triangles.tags.begin(), m.triangles.tags.end(), std::back_inserter(tags), [](int x) { return x != 9; });
        TetMesh without_inner = m;
        without_inner.triangles.corners.clear();
        for (std::size_t i = 0; i < m.triangles.size(); ++i) {
            if (m.triangles.tags[i] != 9) without_inner.triangles.corners.push_back(m.triangles.corners[i]);
        }
        without_inner.triangles.tags = tags;
        REQUIRE(test::triangles_are_the_boundary(without_inner));
        REQUIRE(patch_out_of_place(without_inner) == "");
    }
}

TEST_CASE("ptet stats measures how far each patch moved: nothing with the borders kept, the border's shift without", "[simplify][triangles][quality]") {
    const TetMesh input = cube_with_split_bottom(8);
    SimplifyOptions options;
    options.keep_ratio = 0.1;
    const TetMesh kept = extract_level(test::simplify_and_build(input, options).progressive, 0);
    options.keep_patches = false;
    const TetMesh free = extract_level(test::simplify_and_build(input, options).progressive, 0);
    const QualityReport with_borders = compare_meshes(input, kept);
    const QualityReport without = compare_meshes(input, free);
    // Every patch is flat with straight borders: kept, each lies where it was.
    CHECK(with_borders.patch_hausdorff < 1e-12);
    CHECK(without.patch_hausdorff > 0.01);
    CHECK((without.patch_hausdorff_tag == 1 || without.patch_hausdorff_tag == 2));
    // The boundary as a whole stays the cube's either way: only the patches tell them apart.
    CHECK(without.hausdorff < 1e-12);
    // No triangles on one side: no figure; a tag only one side has: infinitely far.
    TetMesh bare = kept;
    bare.triangles = {};
    CHECK(std::isnan(compare_meshes(input, bare).patch_hausdorff));
    TetMesh retagged = kept;
    retagged.triangles.tags[0] = 99;
    const QualityReport one_sided = compare_meshes(input, retagged);
    CHECK(std::isinf(one_sided.patch_hausdorff));
    CHECK(quality_report_json(one_sided).find("\"patch_hausdorff\": null") != std::string::npos);
}

TEST_CASE("a tagged triangle naming a vertex the mesh does not have is refused", "[simplify][triangles]") {
    TetMesh input = test::cube_of_tets(2);
    input.triangles.corners = {{0, 1, 2}, {0, 1, static_cast<VertexId>(input.points.size())}};
    input.triangles.tags = {1, 1};
    CHECK_THROWS_WITH(simplify(input, SimplifyOptions{}), Catch::Contains("tagged triangle 1: expected vertex ids below 27"));
    input.triangles.corners[1][2] = -1;
    CHECK_THROWS_WITH(simplify(input, SimplifyOptions{}), Catch::Contains("tagged triangle 1: expected vertex ids below 27"));
}
