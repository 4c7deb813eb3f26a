#pragma once
// Field error quadrics: per vertex, the squared deviation of its field values from the linear
// interpolants of the input tets merged into it so far, after Garland and Heckbert's quadric
// error metric ("Surface simplification using quadric error metrics", SIGGRAPH 1997), taken to
// a field over a volume as in Garland and Zhou ("Quadric-based simplification in any
// dimension", ACM TOG 2005), but measuring only the field's deviation. Staadt and Gross's
// gradient term |s_a - s_b| sees only the edge; the quadric sees every tet the collapse
// removes or bends, and what earlier collapses already took away, so the order it gives keeps
// the interpolated field close to the input's at the removed vertices.
//
// For a tet T and a scaled field component s (value / range) with linear interpolant
// s_T(x) = g_T . x + c_T, the error of giving a vertex at x the value s is (g_T . x + c_T - s)^2.
// With u = (x, y, z, 1) and h_T = (g_T, c_T) that is u^T (h h^T) u - 2 s h . u + s^2, so a sum
// over tets is kept as A = Σ h h^T (4x4 symmetric, 10 numbers, summed over components too),
// B_c = Σ h (4 per component) and the tet count n: 15 doubles per vertex for one scalar field.
// Every tet counts once (not by volume), because the error that matters is the one measured at
// the input's vertices, which are dense where the tets are small.
#include "mesh/geometry.h"
#include "mesh/tet_mesh.h"

#include <cstddef>
#include <vector>

namespace ptet {

class FieldQuadrics {
public:
    FieldQuadrics() = default;  // no fields: every error is 0
    // `component_scale[c]` multiplies component c of `values` (width per vertex) before it is
    // compared (1 / range, 0 to ignore a constant one); `component_weight[c]` weighs its error
    // (1 / components of its field, so a vector weighs as much as a scalar).
    FieldQuadrics(const std::vector<Vec3>& points, const std::vector<Tet>& tets, const std::vector<double>& values,
                  int width, const std::vector<double>& component_scale, const std::vector<double>& component_weight);

    bool empty() const { return stride_ == 0; }

    // Error of the merged quadric of `a` and `b` at a vertex placed at `position` with the
    // (unscaled) values `values` (width per vertex, as given to the constructor).
    double merged_error(VertexId a, VertexId b, const Vec3& position, const double* values) const;

    // The values (unscaled) that make the merged quadric of `a` and `b` smallest at `position`:
    // per component the mean of the merged tets' interpolants there, which is the least-squares
    // fit. Components with scale 0 (constant ones) keep what `values` holds.
    void fit(VertexId a, VertexId b, const Vec3& position, double* values) const;

    // The merged quadric of `a` and `b` on the segment u(t) = p0 + t (p1 - p0): u^T A u and
    // B_c . u are polynomials in t, so a handful of numbers gathered once give the error with
    // fitted values anywhere on it.
    class Segment {
    public:
        // Where on the segment the error with the values fitted at each point (fit()) is
        // least: that error is u^T A u - Σ_c (B_c . u)^2 / (w_c n), a parabola in t. In [0, 1].
        double minimum() const;
        // The error at u(t) with the values fitted there, each clamped to [lo[c], hi[c]]
        // (unscaled); the fitted values go to `values` (components with scale 0 untouched).
        // `unclamped`, if given, tells whether every compared component took its fit as it
        // was: the error is then the parabola's value, and at minimum() no point of the
        // segment does better.
        double fitted_error(double t, const double* lo, const double* hi, double* values,
                            bool* unclamped = nullptr) const;

    private:
        friend class FieldQuadrics;
        const FieldQuadrics* q_ = nullptr;
        double uau_ = 0, uad_ = 0, dad_ = 0, count_ = 0;
        std::vector<double> bu_, bd_;  // per component
    };
    // Fills `out` (its buffers are reused) for the segment from p0 to p1.
    void segment(VertexId a, VertexId b, const Vec3& p0, const Vec3& p1, Segment& out) const;
    double minimum_along(VertexId a, VertexId b, const Vec3& p0, const Vec3& p1) const;

    // `removed` collapsed into `kept`: the kept vertex answers for both from now on.
    void merge(VertexId removed, VertexId kept);

private:
    double* at(VertexId v) { return q_.data() + static_cast<std::size_t>(v) * stride_; }
    const double* at(VertexId v) const { return q_.data() + static_cast<std::size_t>(v) * stride_; }

    int width_ = 0;
    std::size_t stride_ = 0;  // 10 + 4 * width + 1
    Vec3 origin_{};           // coordinates are taken relative to the bounding box centre
    std::vector<double> scale_, weight_;
    std::vector<double> q_;
};

}  // namespace ptet
