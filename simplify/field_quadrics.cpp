#include "simplify/field_quadrics.h"

#include <algorithm>
#include <cmath>

namespace ptet {

namespace {

// Index of (i, j), i <= j, in the upper triangle of a symmetric 4x4 matrix stored by rows.
constexpr int kUpper[4][4] = {{0, 1, 2, 3}, {1, 4, 5, 6}, {2, 5, 7, 8}, {3, 6, 8, 9}};
constexpr int kMatrixSize = 10;

}  // namespace

FieldQuadrics::FieldQuadrics(const std::vector<Vec3>& points, const std::vector<Tet>& tets,
                             const std::vector<double>& values, int width, const std::vector<double>& component_scale,
                             const std::vector<double>& component_weight)
    : width_(width), scale_(component_scale), weight_(component_weight) {
    bool any = false;
    for (double s : scale_) any = any || s != 0;
    if (width_ <= 0 || !any) return;
    stride_ = kMatrixSize + 4 * static_cast<std::size_t>(width_) + 1;
    const Box box = bounding_box(points);
    origin_ = 0.5 * (box.lo + box.hi);
    q_.assign(points.size() * stride_, 0.0);

    std::vector<double> h(4 * static_cast<std::size_t>(width_));
    double tet_matrix[kMatrixSize];
    for (const Tet& t : tets) {
        const Vec3 p0 = points[t[0]] - origin_;
        const Vec3 e1 = points[t[1]] - points[t[0]];
        const Vec3 e2 = points[t[2]] - points[t[0]];
        const Vec3 e3 = points[t[3]] - points[t[0]];
        const Vec3 c23 = cross(e2, e3), c31 = cross(e3, e1), c12 = cross(e1, e2);
        const double det = dot(e1, c23);
        if (!(std::abs(det) > 0)) continue;  // a flat tet has no gradient (the simplifier refuses it anyway)
        std::fill(tet_matrix, tet_matrix + kMatrixSize, 0.0);
        for (int c = 0; c < width_; ++c) {
            double* hc = h.data() + 4 * c;
            if (scale_[c] == 0) {
                std::fill(hc, hc + 4, 0.0);
                continue;
            }
            const double s0 = values[static_cast<std::size_t>(t[0]) * width_ + c] * scale_[c];
            const double d1 = values[static_cast<std::size_t>(t[1]) * width_ + c] * scale_[c] - s0;
            const double d2 = values[static_cast<std::size_t>(t[2]) * width_ + c] * scale_[c] - s0;
            const double d3 = values[static_cast<std::size_t>(t[3]) * width_ + c] * scale_[c] - s0;
            // The gradient solves [e1; e2; e3] g = (d1, d2, d3).
            const Vec3 g = (1.0 / det) * (d1 * c23 + d2 * c31 + d3 * c12);
            hc[0] = g[0];
            hc[1] = g[1];
            hc[2] = g[2];
            hc[3] = s0 - dot(g, p0);
            if (!std::isfinite(hc[0] + hc[1] + hc[2] + hc[3])) {
                std::fill(hc, hc + 4, 0.0);
                continue;
            }
            for (int i = 0; i < 4; ++i)
                for (int j = i; j < 4; ++j) tet_matrix[kUpper[i][j]] += weight_[c] * hc[i] * hc[j];
        }
        for (VertexId v : t) {
            double* q = at(v);
            for (int k = 0; k < kMatrixSize; ++k) q[k] += tet_matrix[k];
            for (int k = 0; k < 4 * width_; ++k) q[kMatrixSize + k] += weight_[k / 4] * h[k];
            q[stride_ - 1] += 1;
        }
    }
}

double FieldQuadrics::merged_error(VertexId a, VertexId b, const Vec3& position, const double* values) const {
    if (stride_ == 0) return 0;
    const double* qa = at(a);
    const double* qb = at(b);
    const Vec3 x = position - origin_;
    const double u[4] = {x[0], x[1], x[2], 1.0};
    double error = 0;
    for (int i = 0; i < 4; ++i) {
        double row = 0;
        for (int j = 0; j < 4; ++j) row += (qa[kUpper[i][j]] + qb[kUpper[i][j]]) * u[j];
        error += row * u[i];
    }
    const double count = qa[stride_ - 1] + qb[stride_ - 1];
    for (int c = 0; c < width_; ++c) {
        if (scale_[c] == 0) continue;
        const double s = values[c] * scale_[c];
        const double* ba = qa + kMatrixSize + 4 * c;
        const double* bb = qb + kMatrixSize + 4 * c;
        double hu = 0;
        for (int i = 0; i < 4; ++i) hu += (ba[i] + bb[i]) * u[i];
        error += -2 * s * hu + weight_[c] * count * s * s;
    }
    // A sum of squares, so never negative but for rounding.
    return error > 0 && std::isfinite(error) ? error : 0.0;
}

void FieldQuadrics::fit(VertexId a, VertexId b, const Vec3& position, double* values) const {
    if (stride_ == 0) return;
    const double* qa = at(a);
    const double* qb = at(b);
    const Vec3 x = position - origin_;
    const double u[4] = {x[0], x[1], x[2], 1.0};
    const double count = qa[stride_ - 1] + qb[stride_ - 1];
    if (!(count > 0)) return;
    for (int c = 0; c < width_; ++c) {
        if (scale_[c] == 0 || weight_[c] == 0) continue;
        const double* ba = qa + kMatrixSize + 4 * c;
        const double* bb = qb + kMatrixSize + 4 * c;
        double hu = 0;
        for (int i = 0; i < 4; ++i) hu += (ba[i] + bb[i]) * u[i];
        const double fitted = hu / (weight_[c] * count) / scale_[c];
        if (std::isfinite(fitted)) values[c] = fitted;
    }
}

void FieldQuadrics::segment(VertexId a, VertexId b, const Vec3& p0, const Vec3& p1, Segment& out) const {
    out.q_ = this;
    out.uau_ = out.uad_ = out.dad_ = out.count_ = 0;
    if (stride_ == 0) return;
    out.bu_.resize(static_cast<std::size_t>(width_));  // every component is written below
    out.bd_.resize(static_cast<std::size_t>(width_));
    const double* qa = at(a);
    const double* qb = at(b);
    const Vec3 x = p0 - origin_, e = p1 - p0;
    const double u[4] = {x[0], x[1], x[2], 1.0};
    const double d[4] = {e[0], e[1], e[2], 0.0};
    for (int i = 0; i < 4; ++i) {
        double row_u = 0, row_d = 0;
        for (int j = 0; j < 4; ++j) {
            const double m = qa[kUpper[i][j]] + qb[kUpper[i][j]];
            row_u += m * u[j];
            row_d += m * d[j];
        }
        out.uau_ += row_u * u[i];
        out.uad_ += row_d * u[i];
        out.dad_ += row_d * d[i];
    }
    out.count_ = qa[stride_ - 1] + qb[stride_ - 1];
    for (int c = 0; c < width_; ++c) {
        const double* ba = qa + kMatrixSize + 4 * c;
        const double* bb = qb + kMatrixSize + 4 * c;
        double bu = 0, bd = 0;
        for (int i = 0; i < 4; ++i) {
            bu += (ba[i] + bb[i]) * u[i];
            bd += (ba[i] + bb[i]) * d[i];
        }
        out.bu_[c] = bu;
        out.bd_[c] = bd;
    }
}

double FieldQuadrics::Segment::minimum() const {
    if (!q_ || q_->stride_ == 0 || !(count_ > 0)) return 0;
    // E(t) = const + 2 linear t + quadratic t^2
    double quadratic = dad_, linear = uad_;
    for (int c = 0; c < q_->width_; ++c) {
        if (q_->scale_[c] == 0 || q_->weight_[c] == 0) continue;
        const double inv = 1.0 / (q_->weight_[c] * count_);
        quadratic -= bd_[c] * bd_[c] * inv;
        linear -= bu_[c] * bd_[c] * inv;
    }
    if (!(quadratic > 0) || !std::isfinite(linear)) return linear < -0.5 * quadratic ? 1.0 : 0.0;
    return std::min(1.0, std::max(0.0, -linear / quadratic));
}

double FieldQuadrics::Segment::fitted_error(double t, const double* lo, const double* hi, double* values,
                                            bool* unclamped) const {
    if (unclamped) *unclamped = true;
    if (!q_ || q_->stride_ == 0) return 0;
    double error = uau_ + t * (2 * uad_ + t * dad_);
    for (int c = 0; c < q_->width_; ++c) {
        const double scale = q_->scale_[c], weight = q_->weight_[c];
        if (scale == 0) continue;
        const double hu = bu_[c] + t * bd_[c];
        bool fit_as_is = false;
        if (weight != 0 && count_ > 0) {
            const double fitted = hu / (weight * count_) / scale;
            if (std::isfinite(fitted)) {
                values[c] = std::min(hi[c], std::max(lo[c], fitted));
                fit_as_is = values[c] == fitted;
            }
        }
        if (unclamped && !fit_as_is) *unclamped = false;
        const double s = values[c] * scale;
        error += -2 * s * hu + weight * count_ * s * s;
    }
    return error > 0 && std::isfinite(error) ? error : 0.0;
}

double FieldQuadrics::minimum_along(VertexId a, VertexId b, const Vec3& p0, const Vec3& p1) const {
    Segment s;
    segment(a, b, p0, p1, s);
    return s.minimum();
}

void FieldQuadrics::merge(VertexId removed, VertexId kept) {
    if (stride_ == 0) return;
    const double* qa = at(removed);
    double* qb = at(kept);
    for (std::size_t k = 0; k < stride_; ++k) qb[k] += qa[k];
}

}  // namespace ptet
