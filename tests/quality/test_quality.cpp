// The quality figures of quality/compare.h, each on hand-built meshes whose answer is known
// in closed form, and the spatial queries behind them against brute force.
#include "common/error.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"
#include "quality/compare.h"
#include "quality/locate.h"
#include "quality/svg_plot.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

using namespace ptet;

namespace {

TetMesh transformed(TetMesh m, double scale, const Vec3& shift) {
    for (auto& p : m.points) p = scale * p + shift;
    return m;
}

void set_field(TetMesh& m, const std::string& name, double (*f)(const Vec3&)) {
    Field field{name, 1, {}};
    for (const auto& p : m.points) field.values.push_back(f(p));
    m.point_fields.erase(std::remove_if(m.point_fields.begin(), m.point_fields.end(),
                                        [&](const Field& g) { return g.name == name; }),
                         m.point_fields.end());
    m.point_fields.push_back(field);
}

TetMesh regular_tet() {
    TetMesh m;
    m.points = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
    m.tets = {{0, 1, 2, 3}};
    if (signed_volume(m, 0) < 0) std::swap(m.tets[0][2], m.tets[0][3]);
    return m;
}

}  // namespace

TEST_CASE("a mesh compared with itself has no error at all", "[quality]") {
    const TetMesh m = test::cube_of_tets(3);
    const QualityReport r = compare_meshes(m, m);
    REQUIRE(r.fields.size() == 1);
    CHECK(r.fields[0].name == "f");
    CHECK(r.field_rms == Approx(0).margin(1e-14));
    CHECK(r.field_max == Approx(0).margin(1e-14));
    CHECK(r.outside == 0);
    CHECK(r.vol_ratio == Approx(1.0));
    CHECK(r.hausdorff == 0.0);
    CHECK(r.nonpositive_tets == 0);
    CHECK(r.nonmanifold_faces == 0);
    CHECK(r.self_intersections == 0);
    CHECK(r.tets == m.tet_count());
    CHECK(r.verts == m.vertex_count());
    CHECK(r.original_tets == m.tet_count());
}

TEST_CASE("a unit cube against a cube shrunk to half its size about its centre", "[quality]") {
    // Original: the unit cube with vertices on the grid i/4. Simplified: [0.25, 0.75]^3.
    const TetMesh original = test::cube_of_tets(4);
    const TetMesh shrunk = transformed(test::cube_of_tets(1), 0.5, {0.25, 0.25, 0.25});
    const QualityReport r = compare_meshes(original, shrunk);
    // Inside the closed small cube: coordinates in {0.25, 0.5, 0.75}^3, 27 of the 125 vertices.
    CHECK(r.outside == 125 - 27);
    CHECK(r.outside_fraction == Approx(98.0 / 125.0));
    CHECK(r.vol_ratio == Approx(0.125));
    // Farthest original boundary vertex from the small cube: a corner, sqrt(3)/4 away; the
    // small cube's corners are 1/4 from the unit cube's faces. Diagonal: sqrt(3).
    CHECK(r.hausdorff_to_simplified == Approx(std::sqrt(3.0) / 4));
    CHECK(r.hausdorff_to_original == Approx(0.25));
    CHECK(r.bbox_diagonal == Approx(std::sqrt(3.0)));
    CHECK(r.hausdorff == Approx(0.25));
    CHECK(r.nonpositive_tets == 0);
}

TEST_CASE("a linear field is reproduced exactly by a coarser mesh of the same domain", "[quality]") {
    TetMesh original = test::cube_of_tets(4);
    TetMesh coarse = test::cube_of_tets(1);
    const auto linear = [](const Vec3& p) { return 1 + 2 * p[0] - 3 * p[1] + 0.5 * p[2]; };
    set_field(original, "g", linear);
    set_field(coarse, "g", linear);
    CompareOptions options;
    options.fields = {"g"};
    const QualityReport r = compare_meshes(original, coarse, options);
    REQUIRE(r.fields.size() == 1);
    CHECK(r.field_max < 1e-14);
    CHECK(r.field_rms < 1e-14);
    // Every original vertex lies in the closed unit cube, faces included (exact test).
    CHECK(r.outside == 0);
    CHECK(r.vol_ratio == Approx(1.0));
    CHECK(r.hausdorff < 1e-15);
}

TEST_CASE("a quadratic field has its known largest error at the removed mid-edge vertices", "[quality]") {
    // f = x + 2 y^2 + 3 z (the fixture's field). On the 1-cube, the linear interpolant of
    // 2 y^2 through y = 0 and y = 1 is 2 y, so the error at y = 1/2 is 2 (1/2)(1/2) = 1/2,
    // and 0 at y in {0, 1}. The original's range is [0, 6].
    const TetMesh original = test::cube_of_tets(2);
    const TetMesh coarse = test::cube_of_tets(1);
    const QualityReport r = compare_meshes(original, coarse);
    REQUIRE(r.fields.size() == 1);
    CHECK(r.fields[0].range == Approx(6.0));
    CHECK(r.field_max == Approx(0.5 / 6.0));
    // Nine of the 27 vertices have y = 1/2.
    CHECK(r.field_rms == Approx(std::sqrt(9.0 / 27.0) * 0.5 / 6.0));
    const Vec3 worst = original.points[r.fields[0].max_vertex];
    CHECK(worst[1] == 0.5);
    CHECK(r.outside == 0);
}

TEST_CASE("vertices outside the simplified mesh take the value of its nearest point", "[quality]") {
    // Original [0, 2]^3, simplified [0, 1]^3, both with f = x. The original corner (2, y, z)
    // is nearest to (1, min(y, 1), min(z, 1)) where f = 1: error |2 - 1| / 2 = 1/2.
    TetMesh original = transformed(test::cube_of_tets(1), 2.0, {0, 0, 0});
    TetMesh small = test::cube_of_tets(1);
    set_field(original, "x", [](const Vec3& p) { return p[0]; });
    set_field(small, "x", [](const Vec3& p) { return p[0]; });
    CompareOptions options;
    options.fields = {"x"};
    const QualityReport r = compare_meshes(original, small, options);
    CHECK(r.outside == 7);  // all corners but the origin
    CHECK(r.outside_fraction == Approx(7.0 / 8.0));
    CHECK(r.field_max == Approx(0.5));
    CHECK(r.field_rms == Approx(std::sqrt(4 * 0.25 / 8)));
    CHECK(r.vol_ratio == Approx(0.125));
    // (2, 2, 2) is sqrt(3) from (1, 1, 1); the diagonal is 2 sqrt(3).
    CHECK(r.hausdorff_to_simplified == Approx(std::sqrt(3.0)));
    CHECK(r.hausdorff_to_original == Approx(1.0));
    CHECK(r.hausdorff == Approx(0.5));
}

TEST_CASE("every point field common to both meshes is compared, the worst one reported", "[quality]") {
    TetMesh original = test::cube_of_tets(2);
    TetMesh coarse = test::cube_of_tets(1);
    set_field(original, "lin", [](const Vec3& p) { return p[0] + p[2]; });
    set_field(coarse, "lin", [](const Vec3& p) { return p[0] + p[2]; });
    set_field(original, "only_here", [](const Vec3& p) { return p[1]; });
    const QualityReport r = compare_meshes(original, coarse);
    REQUIRE(r.fields.size() == 2);
    CHECK(r.fields[0].name == "f");
    CHECK(r.fields[1].name == "lin");
    CHECK(r.fields[1].max < 1e-14);
    CHECK(r.field_max == Approx(r.fields[0].max));
    CHECK(r.field_rms == Approx(r.fields[0].rms));
}

TEST_CASE("a field named but missing from either mesh is refused", "[quality]") {
    const TetMesh m = test::cube_of_tets(1);
    CompareOptions options;
    options.fields = {"pressure"};
    CHECK_THROWS_AS(compare_meshes(m, m, options), Error);
    TetMesh other = m;
    other.point_fields.clear();
    options.fields = {"f"};
    CHECK_THROWS_WITH(compare_meshes(m, other, options), Catch::Contains("only in the original"));
}

TEST_CASE("a multi-component field: the worst component relative to its own range", "[quality]") {
    TetMesh original = test::cube_of_tets(2);
    TetMesh coarse = test::cube_of_tets(1);
    const auto vector_field = [](const TetMesh& m) {
        Field v{"v", 2, {}};
        for (const auto& p : m.points) {
            v.values.push_back(10 * p[0]);         // linear: no error
            v.values.push_back(p[1] * p[1]);       // error y (1 - y) at y = 1/2: 1/4, range 1
        }
        return v;
    };
    original.point_fields = {vector_field(original)};
    coarse.point_fields = {vector_field(coarse)};
    const QualityReport r = compare_meshes(original, coarse);
    REQUIRE(r.fields.size() == 1);
    CHECK(r.fields[0].components == 2);
    CHECK(r.field_max == Approx(0.25));
}

TEST_CASE("an inverted tet is counted and subtracts its volume", "[quality]") {
    const TetMesh original = test::single_tet();
    TetMesh inverted = original;
    std::swap(inverted.tets[0][0], inverted.tets[0][1]);
    const QualityReport r = compare_meshes(original, inverted);
    CHECK(r.nonpositive_tets == 1);
    CHECK(r.vol_ratio == Approx(-1.0));
    CHECK(compare_meshes(original, original).nonpositive_tets == 0);

    TetMesh flat = original;
    flat.points[3] = {0.3, 0.3, 0.0};
    CHECK(compare_meshes(original, flat).nonpositive_tets == 1);
}

TEST_CASE("a face shared by three tets is counted", "[quality]") {
    TetMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.2, 0.2, 1}, {0.2, 0.2, -1}, {0.3, 0.3, 2}};
    m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}};
    for (std::size_t t = 0; t < m.tets.size(); ++t) REQUIRE(signed_volume(m, static_cast<TetId>(t)) > 0);
    const QualityReport r = compare_meshes(m, m);
    CHECK(r.nonmanifold_faces == 1);
    CHECK(r.nonpositive_tets == 0);
}

TEST_CASE("interpenetrating tets give boundary self-intersections", "[quality]") {
    TetMesh two = test::single_tet();
    const TetMesh moved = transformed(test::single_tet(), 1.0, {0.2, 0.2, 0.2});
    const TetMesh original = two;
    for (const auto& p : moved.points) two.points.push_back(p);
    two.tets.push_back({4, 5, 6, 7});
    const QualityReport r = compare_meshes(original, two);
    CHECK(r.self_intersections > 0);

    TetMesh apart = original;
    const TetMesh far = transformed(test::single_tet(), 1.0, {5, 0, 0});
    for (const auto& p : far.points) apart.points.push_back(p);
    apart.tets.push_back({4, 5, 6, 7});
    CHECK(compare_meshes(original, apart).self_intersections == 0);

    CompareOptions options;
    options.check_self_intersections = false;
    CHECK(compare_meshes(original, two, options).self_intersections == 0);
}

TEST_CASE("the regular tet's dihedral angles are arccos(1/3)", "[quality]") {
    const TetMesh m = regular_tet();
    const QualityReport r = compare_meshes(m, m);
    const double expected = std::acos(1.0 / 3.0) * 180.0 / M_PI;  // 70.5288 degrees
    CHECK(expected == Approx(70.53).margin(0.005));
    CHECK(r.min_dihedral_deg == Approx(expected));
    CHECK(r.p01_dihedral_deg == Approx(expected));
}

TEST_CASE("the 1st-percentile dihedral angle is the nearest-rank one", "[quality]") {
    // 6 * 6 * 8 = 288 tets of the Kuhn cube, all congruent: angles 45, 60 and 90 degrees.
    const TetMesh m = test::cube_of_tets(2);
    const QualityReport r = compare_meshes(m, m);
    CHECK(r.min_dihedral_deg == Approx(45.0));
    CHECK(r.p01_dihedral_deg == Approx(45.0));
    // Move one interior vertex: the minimum drops, and the 1st percentile is the angle of
    // rank ceil(0.01 N) in sorted order.
    TetMesh moved = test::cube_of_tets(4);  // 384 tets, 2304 angles: rank 24
    for (auto& p : moved.points) {
        if (p == Vec3{0.5, 0.5, 0.5}) p = {0.5, 0.55, 0.6};
    }
    std::vector<double> all;
    for (const auto& t : moved.tets) {
        const auto a = dihedral_angles_deg(moved.points[t[0]], moved.points[t[1]], moved.points[t[2]], moved.points[t[3]]);
        all.insert(all.end(), a.begin(), a.end());
    }
    std::sort(all.begin(), all.end());
    REQUIRE(all.size() == 2304);
    const QualityReport s = compare_meshes(moved, moved);
    CHECK(s.min_dihedral_deg == all.front());
    CHECK(s.min_dihedral_deg < 44.0);
    CHECK(s.p01_dihedral_deg == all[23]);
}

TEST_CASE("an empty simplified mesh: everything outside, no field value", "[quality]") {
    const TetMesh original = test::cube_of_tets(1);
    TetMesh empty;
    empty.point_fields.push_back({"f", 1, {}});
    const QualityReport r = compare_meshes(original, empty);
    CHECK(r.outside == original.vertex_count());
    CHECK(std::isnan(r.field_max));
    CHECK(r.vol_ratio == 0.0);
    CHECK(std::isinf(r.hausdorff));
    const std::string json = quality_report_json(r);
    CHECK(json.find("\"field_max\": null") != std::string::npos);
}

TEST_CASE("point location agrees with a brute-force containment test", "[quality][locate]") {
    TetMesh m = test::cube_of_tets(4);
    // Jiggle interior vertices so that tets differ in size and shape.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jiggle(-0.03, 0.03), coordinate(-0.2, 1.2);
    for (auto& p : m.points) {
        bool interior = true;
        for (double x : p) interior = interior && x > 0 && x < 1;
        if (interior)
            for (double& x : p) x += jiggle(rng);
    }
    for (std::size_t t = 0; t < m.tets.size(); ++t) REQUIRE(signed_volume(m, static_cast<TetId>(t)) > 0);
    const quality::TetLocator locator(m.points, m.tets);
    for (int i = 0; i < 800; ++i) {
        const Vec3 p = {coordinate(rng), coordinate(rng), coordinate(rng)};
        const auto loc = locator.locate(p);
        bool inside_any = false;
        for (const auto& t : m.tets) {
            const double vol = signed_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], m.points[t[3]]);
            const double w[4] = {signed_volume(p, m.points[t[1]], m.points[t[2]], m.points[t[3]]) / vol,
                                 signed_volume(m.points[t[0]], p, m.points[t[2]], m.points[t[3]]) / vol,
                                 signed_volume(m.points[t[0]], m.points[t[1]], p, m.points[t[3]]) / vol,
                                 signed_volume(m.points[t[0]], m.points[t[1]], m.points[t[2]], p) / vol};
            if (std::min({w[0], w[1], w[2], w[3]}) >= -1e-12) inside_any = true;
        }
        INFO("point " << p[0] << " " << p[1] << " " << p[2]);
        REQUIRE((loc.tet >= 0) == inside_any);
        if (loc.tet >= 0) {
            // The weights reproduce the point.
            Vec3 q{0, 0, 0};
            for (int k = 0; k < 4; ++k) q = q + loc.weights[k] * m.points[m.tets[loc.tet][k]];
            CHECK(std::sqrt(squared_distance(p, q)) < 1e-12);
        }
    }
}

TEST_CASE("nearest surface point agrees with brute force", "[quality][locate]") {
    const TetMesh m = test::cube_of_tets(4);
    const auto faces = boundary_faces(m.tets);
    std::vector<Triangle> triangles;
    for (const auto& f : faces) triangles.push_back(f.corners);
    const quality::SurfaceLocator locator(m.points, triangles);
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> coordinate(-3.0, 4.0);
    for (int i = 0; i < 1000; ++i) {
        const Vec3 p = {coordinate(rng), coordinate(rng), coordinate(rng)};
        double best = INFINITY;
        for (const auto& t : triangles)
            best = std::min(best, point_triangle_squared_distance(p, m.points[t[0]], m.points[t[1]], m.points[t[2]]));
        const auto q = locator.nearest(p);
        REQUIRE(q.found);
        CHECK(q.point.squared_distance == Approx(best).margin(1e-14));
        const auto& t = triangles[q.triangle];
        const Vec3 c = q.point.weights[0] * m.points[t[0]] + q.point.weights[1] * m.points[t[1]] +
                       q.point.weights[2] * m.points[t[2]];
        CHECK(squared_distance(p, c) == Approx(best).margin(1e-12));
    }
}

TEST_CASE("region mismatch: the original volume a simplified mesh puts in another region", "[quality][regions]") {
    TetMesh m = test::cube_of_tets(2);
    Field physical{"gmsh:physical", 1, {}};
    for (const Tet& t : m.tets) {
        double x = 0;
        for (VertexId v : t) x += m.points[static_cast<std::size_t>(v)][0] / 4;
        physical.values.push_back(x < 0.5 ? 1 : 2);
    }
    TetMesh tagged = m;
    tagged.cell_fields.push_back(physical);
    // Without tags in both meshes there is no figure.
    CHECK(std::isnan(compare_meshes(tagged, m).region_mismatch));
    CHECK(compare_meshes(tagged, m).region_field.empty());

    const QualityReport same = compare_meshes(tagged, tagged);
    CHECK(same.region_field == "gmsh:physical");
    CHECK(same.region_mismatch == 0);
    CHECK(same.region_mismatched_tets == 0);

    // Every tet in region 1: the half x > 1/2 is in another region.
    TetMesh one = tagged;
    std::fill(one.cell_fields[0].values.begin(), one.cell_fields[0].values.end(), 1.0);
    const QualityReport half = compare_meshes(tagged, one);
    CHECK(half.region_mismatch == Approx(0.5).epsilon(1e-12));
    CHECK(half.region_mismatched_tets == m.tets.size() / 2);
    CHECK(quality_report_text(half).find("regions        50 % of the volume in another region (24 original tets, by gmsh:physical)") !=
          std::string::npos);
    CHECK(quality_report_json(half).find("\"region_field\": \"gmsh:physical\", \"region_mismatch\": 0.5, \"region_mismatched_tets\": 24") !=
          std::string::npos);

    // A field named for them; none; one the simplified mesh lacks.
    TetMesh zoned = tagged, zoned_one = one;
    zoned.cell_fields[0].name = zoned_one.cell_fields[0].name = "zone";
    CompareOptions options;
    CHECK(compare_meshes(zoned, zoned_one, options).region_field.empty());  // auto does not know "zone"
    options.regions = "zone";
    CHECK(compare_meshes(zoned, zoned_one, options).region_mismatch == Approx(0.5).epsilon(1e-12));
    options.regions = "none";
    CHECK(std::isnan(compare_meshes(tagged, one, options).region_mismatch));
    options.regions = "zone";
    CHECK_THROWS_WITH(compare_meshes(zoned, m, options),
                      "regions: expected a cell field 'zone' of whole numbers in both meshes, found it in the original only");
}

TEST_CASE("the JSON report carries the documented keys", "[quality]") {
    const TetMesh m = test::cube_of_tets(1);
    const std::string json = quality_report_json(compare_meshes(m, m));
    for (const char* key : {"field_rms", "field_max", "outside", "vol_ratio", "hausdorff", "nonpos", "nonmanifold",
                            "self_intersections", "min_dihedral_deg", "p01_dihedral_deg", "tets", "verts"}) {
        INFO(key);
        CHECK(json.find("\"" + std::string(key) + "\": ") != std::string::npos);
    }
    CHECK(json.front() == '{');
    CHECK(json.back() == '}');
    CHECK(quality_report_text(compare_meshes(m, m)).find("hausdorff") != std::string::npos);
}

TEST_CASE("an SVG plot has one polyline per series and escapes its text", "[quality][svg]") {
    Plot plot;
    plot.title = "error <vs> tets & more";
    plot.x_label = "tets";
    plot.y_label = "RMS field error";
    plot.log_x = plot.log_y = true;
    plot.series.push_back({"ptet", "", {1000, 10000, 100000}, {1e-2, 3e-3, 1e-4}, true});
    plot.series.push_back({"VTK", "", {1000, 10000, 100000}, {2e-2, 0.0, 2e-4}, true});  // 0 skipped on log
    const std::string svg = svg_plots({plot, plot});
    CHECK(svg.rfind("<?xml", 0) == 0);
    CHECK(svg.find("</svg>") != std::string::npos);
    std::size_t polylines = 0, circles = 0;
    for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
    for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
    CHECK(polylines == 4);
    CHECK(circles == 2 * (3 + 2));
    CHECK(svg.find("error &lt;vs&gt; tets &amp; more") != std::string::npos);
    CHECK(svg.find("<vs>") == std::string::npos);
}

TEST_CASE("level sampling keeps the ends, increases, and stays within the count", "[quality][svg]") {
    CHECK(sample_levels(0).empty());
    CHECK(sample_levels(5, 10) == std::vector<std::size_t>{0, 1, 2, 3, 4});
    for (const std::size_t levels : {std::size_t{11}, std::size_t{1000}, std::size_t{1234567}}) {
        const auto s = sample_levels(levels, 50);
        REQUIRE(!s.empty());
        CHECK(s.front() == 0);
        CHECK(s.back() == levels - 1);
        CHECK(s.size() <= 51);
        for (std::size_t i = 1; i < s.size(); ++i) CHECK(s[i] > s[i - 1]);
    }
}

TEST_CASE("the level curves: one error series per field and the volume change", "[quality][svg]") {
    LevelCurves c;
    c.tets = {100, 1000, 10000};
    c.field_names = {"p", "T"};
    c.field_error = {{0.1, 0.01, 0.0}, {0.2, 0.02, 0.0}};
    c.volume_change = {-0.02, -0.005, 0.0};
    const std::string svg = svg_level_curves(c, "blade.ptet.h5");
    std::size_t polylines = 0;
    for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
    CHECK(polylines == 3);
    CHECK(svg.find("volume change (%)") != std::string::npos);
    CHECK(svg.find(">T<") != std::string::npos);
}
