// The field error quadrics (simplify/field_quadrics.h): exact for linear fields, the hand-worked
// value on one tet, and the simplifier's order they give: a lower field error than without them.
#include "converters/converters.h"
#include "quality/compare.h"
#include "simplify/field_quadrics.h"
#include "simplify/simplify.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace ptet;

namespace {


// Collapses the mesh to `keep_ratio` and measures the RMS field error of the result.
double rms_error(const TetMesh& input, SimplifyOptions o) {
    const SimplifyResult r = simplify(input, o);
    const Progressive p = build_progressive(input, r.sequence);
    const TetMesh level = extract_level(p, 0);
    CompareOptions c;
    c.check_self_intersections = false;
    c.threads = 1;
    return compare_meshes(input, level, c).fields.at(0).rms;
}

}  // namespace

TEST_CASE("field quadrics are exact for a linear field", "[simplify][costs]") {
    TetMesh m = test::cube_of_tets(3);
    auto& f = m.point_fields[0].values;
    const auto linear = [](const Vec3& p) { return 2 * p[0] - 3 * p[1] + p[2] + 5; };
    for (std::size_t v = 0; v < m.points.size(); ++v) f[v] = linear(m.points[v]);
    const FieldQuadrics q(m.points, m.tets, f, 1, {1.0 / 6.0}, {1.0});
    for (const Tet& t : m.tets) {
        for (int i = 0; i < 4; ++i) {
            const VertexId a = t[i], b = t[(i + 1) % 4];
            CHECK(q.merged_error(a, b, m.points[b], &f[b]) == Approx(0).margin(1e-12));
            // The fit at any point is the field there: the interpolants all agree.
            const Vec3 x{0.3, 0.8, 0.1};
            double fitted = 0;
            q.fit(a, b, x, &fitted);
            CHECK(fitted == Approx(linear(x)).epsilon(1e-12));
        }
    }
}

TEST_CASE("field quadrics on one tet give the hand-worked error and fit", "[simplify][costs]") {
    TetMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.tets = {{0, 1, 2, 3}};
    const std::vector<double> z = {0, 0, 0, 1};  // the field is s = z
    // Scale 1/2 (range 2, say) and weight 1: the scaled field is z/2.
    const FieldQuadrics q(m.points, m.tets, z, 1, {0.5}, {1.0});
    // Vertices 0 and 1 each hold the tet once: merged, it counts twice. At the origin with
    // value 1 (scaled 1/2) the interpolant says 0: error 2 * (0 - 1/2)^2.
    const double one = 1;
    CHECK(q.merged_error(0, 1, m.points[0], &one) == Approx(0.5));
    double fitted = 7;
    q.fit(0, 1, {0.2, 0.3, 0.4}, &fitted);
    CHECK(fitted == Approx(0.4));
    // A constant component (scale 0) contributes nothing and keeps its value.
    const FieldQuadrics none(m.points, m.tets, z, 1, {0.0}, {1.0});
    CHECK(none.empty());
    CHECK(none.merged_error(0, 1, m.points[0], &one) == 0);
}

TEST_CASE("the field quadric term lowers the field error of a level", "[simplify][costs]") {
    TetMesh m = test::cube_of_tets(8);
    auto& f = m.point_fields[0].values;
    // A steep layer across an otherwise flat field: the collapses should go where it is flat.
    for (std::size_t v = 0; v < m.points.size(); ++v) f[v] = std::tanh(12 * (m.points[v][0] + 0.5 * m.points[v][1] - 0.6));
    SimplifyOptions o;
    o.keep_ratio = 0.25;
    o.w_field = 0;
    const double without = rms_error(m, o);
    o.w_field = SimplifyOptions{}.w_field;
    const double with = rms_error(m, o);
    INFO("RMS error without the quadric term " << without << ", with it " << with);
    CHECK(with < 0.7 * without);
    // Fitted placement orders by the same term (evaluated at the fitted values).
    o.placement = Placement::fitted;
    const double fitted = rms_error(m, o);
    INFO("fitted " << fitted);
    CHECK(fitted < 0.7 * without);
    // Quadric placement also moves the kept vertex to where the quadric is least: lower still.
    o.placement = Placement::quadric;
    const double quadric = rms_error(m, o);
    INFO("quadric " << quadric);
    CHECK(quadric < fitted);
}

TEST_CASE("the quadric's least point along an edge is the sampled minimum", "[simplify][costs]") {
    TetMesh m = test::cube_of_tets(3);
    auto& f = m.point_fields[0].values;
    for (std::size_t v = 0; v < m.points.size(); ++v) {
        const Vec3& p = m.points[v];
        f[v] = std::sin(3 * p[0]) + p[1] * p[1] - 2 * p[2] * p[0];
    }
    const FieldQuadrics q(m.points, m.tets, f, 1, {0.5}, {1.0});
    int interior_minima = 0;
    for (const Tet& t : m.tets) {
        const VertexId a = t[0], b = t[1];
        const Vec3 &p0 = m.points[b], &p1 = m.points[a];
        // The error with the values fitted at each point, sampled along the edge.
        const auto error_at = [&](double s) {
            const Vec3 x = (1 - s) * p0 + s * p1;
            double value = 0;
            q.fit(a, b, x, &value);
            return q.merged_error(a, b, x, &value);
        };
        double best = 0, least = error_at(0);
        for (int k = 1; k <= 1000; ++k) {
            const double e = error_at(k / 1000.0);
            if (e < least) least = e, best = k / 1000.0;
        }
        const double t_min = q.minimum_along(a, b, p0, p1);
        INFO("sampled " << best << " closed form " << t_min);
        CHECK(t_min == Approx(best).margin(2e-3));
        CHECK(error_at(t_min) <= least + 1e-12);
        if (best > 0.01 && best < 0.99) ++interior_minima;
    }
    CHECK(interior_minima > 0);  // the test sees minima between the ends, not only at them
}

TEST_CASE("a segment's fitted error says when a value was clamped", "[simplify][costs]") {
    TetMesh m = test::cube_of_tets(3);
    auto& f = m.point_fields[0].values;
    for (std::size_t v = 0; v < m.points.size(); ++v) {
        const Vec3& p = m.points[v];
        f[v] = std::sin(3 * p[0]) + p[1] * p[1];
    }
    const FieldQuadrics q(m.points, m.tets, f, 1, {0.5}, {1.0});
    FieldQuadrics::Segment s;
    const Tet& t = m.tets[0];
    q.segment(t[0], t[1], m.points[t[1]], m.points[t[0]], s);
    double wide = 0, narrow = 0;
    bool unclamped = false;
    const double lo = -10, hi = 10;
    const double error = s.fitted_error(0.5, &lo, &hi, &wide, &unclamped);
    CHECK(unclamped);
    // The same point with the range closing in below the fit: clamped, and no better.
    const double tight = wide - 0.25;
    CHECK(s.fitted_error(0.5, &lo, &tight, &narrow, &unclamped) >= error);
    CHECK_FALSE(unclamped);
    CHECK(narrow == tight);
}
