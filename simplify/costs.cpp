#include "simplify/costs.h"

#include "common/error.h"
#include "mesh/geometry.h"

#include <algorithm>
#include <cmath>

namespace ptet {

namespace {

// Edge-length spread of one tet, the quantity whose change eq. 7 measures: zero for the regular
// tet, growing as it departs from equilateral. Measured on squared lengths,
// Σ (l_i^2 - m)^2 / (6 m) with m the mean squared length, which needs no square roots and for
// small deviations is proportional to Σ (l_i - mean l)^2 (by 2/3); it is a squared length, like
// the scale it is divided by.
double length_spread(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) {
    const double l[6] = {squared_distance(p0, p1), squared_distance(p0, p2), squared_distance(p0, p3),
                         squared_distance(p1, p2), squared_distance(p1, p3), squared_distance(p2, p3)};
    const double m = (l[0] + l[1] + l[2] + l[3] + l[4] + l[5]) / 6.0;
    if (!(m > 0)) return 0.0;
    double sum = 0;
    for (double x : l) sum += (x - m) * (x - m);
    return sum / (6.0 * m);
}

}  // namespace

CollapseCost::CollapseCost(const std::vector<Vec3>& points, const std::vector<Tet>& tets,
                           const std::vector<Field>& point_fields, const SimplifyOptions& options)
    : w_field_(options.w_field), w_grad_(options.w_grad), w_vol_(options.w_vol), w_equi_(options.w_equi),
      w_len_(options.w_len) {
    std::vector<const Field*> chosen;
    if (options.fields.empty()) {
        for (const auto& f : point_fields) chosen.push_back(&f);
    } else {
        for (const auto& name : options.fields) {
            const Field* f = find_field(point_fields, name);
            if (!f) {
                std::string known;
                for (const auto& g : point_fields) known += (known.empty() ? "" : ", ") + g.name;
                throw Error("--field " + name + ": expected a point field of the input (" +
                            (known.empty() ? std::string("it has none") : known) + ")");
            }
            chosen.push_back(f);
        }
    }
    for (const Field* f : chosen) {
        int offset = 0;
        for (const auto& g : point_fields) {
            if (&g == f) break;
            offset += g.components;
        }
        fields_.push_back({width_, f->components});
        for (int c = 0; c < f->components; ++c) {
            const Range r = field_range(*f, c);
            const double span = r.max - r.min;
            inverse_range_.push_back(std::isfinite(span) && span > 0 ? 1.0 / span : 0.0);
            min_.push_back(r.min);
            max_.push_back(r.max);
            column_in_all_.push_back(offset + c);
        }
        width_ += f->components;
    }
    const std::size_t n = points.size();
    values_.resize(n * static_cast<std::size_t>(width_));
    for (std::size_t k = 0; k < chosen.size(); ++k) {
        const Field& f = *chosen[k];
        for (std::size_t v = 0; v < n; ++v)
            for (int c = 0; c < f.components; ++c) values_[v * width_ + fields_[k].first + c] = f.at(v, c);
    }

    // Scales of the input: mean tet volume, mean squared and mean edge length (over tet edges,
    // each edge counted once per tet: a cheap and stable stand-in for the unique edges).
    double volume = 0, sq = 0, len = 0;
    for (const Tet& t : tets) {
        const Vec3 &p0 = points[t[0]], &p1 = points[t[1]], &p2 = points[t[2]], &p3 = points[t[3]];
        volume += std::abs(signed_volume(p0, p1, p2, p3));
        for (const auto& e : kTetEdgeCorners) {
            const double d = squared_distance(points[t[e[0]]], points[t[e[1]]]);
            sq += d;
            len += std::sqrt(d);
        }
    }
    fit_ = (options.placement == Placement::fitted || options.placement == Placement::quadric) && width_ > 0;
    if ((w_field_ != 0 || fit_) && width_ > 0) {
        std::vector<double> weight(static_cast<std::size_t>(width_));
        for (const auto& f : fields_)
            for (int c = 0; c < f.components; ++c) weight[f.first + c] = 1.0 / f.components;
        quadrics_ = FieldQuadrics(points, tets, values_, width_, inverse_range_, weight);
        if (w_field_ != 0) inverse_field_error_scale_ = inverse_mean_edge_error(points, tets);
    }
    if (w_equi_ != 0) {
        spread_.resize(tets.size());
        for (std::size_t t = 0; t < tets.size(); ++t) {
            const Tet& c = tets[t];
            spread_[t] = length_spread(points[c[0]], points[c[1]], points[c[2]], points[c[3]]);
        }
    }
    const double tet_count = static_cast<double>(std::max<std::size_t>(1, tets.size()));
    if (volume > 0) inverse_mean_volume_ = tet_count / volume;
    if (sq > 0) inverse_mean_squared_edge_ = 6 * tet_count / sq;
    if (len > 0) inverse_mean_edge_ = 6 * tet_count / len;
}

void CollapseCost::update_spread(const WorkingMesh& mesh, const std::vector<TetId>& tets) {
    if (spread_.empty()) return;
    for (TetId t : tets) {
        const Tet& c = mesh.tets[t];
        spread_[t] = length_spread(mesh.points[c[0]], mesh.points[c[1]], mesh.points[c[2]], mesh.points[c[3]]);
    }
}

double CollapseCost::gradient_term(VertexId a, VertexId b) const {
    double total = 0;
    const double* sa = values_.data() + static_cast<std::size_t>(a) * width_;
    const double* sb = values_.data() + static_cast<std::size_t>(b) * width_;
    for (const auto& f : fields_) {
        double sum = 0;
        for (int c = 0; c < f.components; ++c) {
            const double d = (sa[f.first + c] - sb[f.first + c]) * inverse_range_[f.first + c];
            sum += d * d;
        }
        const double term = std::sqrt(sum / f.components);
        if (std::isfinite(term)) total += term;
    }
    return total;
}

// The scale of the field term: the mean quadric error of collapsing one end of an input edge
// onto the other, over a sample of edges (the first edge of every k-th tet, about 20,000).
double CollapseCost::inverse_mean_edge_error(const std::vector<Vec3>& points, const std::vector<Tet>& tets) const {
    if (quadrics_.empty()) return 1;
    const std::size_t step = tets.size() / 20000 + 1;
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t t = 0; t < tets.size(); t += step) {
        const VertexId a = tets[t][0], b = tets[t][1];
        sum += quadrics_.merged_error(a, b, points[b], values_.data() + static_cast<std::size_t>(b) * width_);
        ++count;
    }
    return sum > 0 ? static_cast<double>(count) / sum : 1.0;
}

void CollapseCost::fitted_values(VertexId removed, VertexId kept, const Vec3& position, double* out) const {
    std::copy_n(values_of(kept), width_, out);
    quadrics_.fit(removed, kept, position, out);
    // Within the input's range; constant or non-finite components (scale 0) were left alone.
    for (int c = 0; c < width_; ++c) {
        if (inverse_range_[c] != 0) out[c] = std::min(max_[c], std::max(min_[c], out[c]));
    }
}

double CollapseCost::field_error_term(VertexId removed, VertexId kept, const Vec3& position, bool kept_moves) const {
    const double* sa = values_.data() + static_cast<std::size_t>(removed) * width_;
    const double* sb = values_.data() + static_cast<std::size_t>(kept) * width_;
    // Per thread: the simplifier costs the input's edges on two threads.
    thread_local std::vector<double> values;
    if (fit_) {
        values.resize(static_cast<std::size_t>(width_));
        fitted_values(removed, kept, position, values.data());
        return quadrics_.merged_error(removed, kept, position, values.data()) * inverse_field_error_scale_;
    }
    if (!kept_moves) return quadrics_.merged_error(removed, kept, position, sb) * inverse_field_error_scale_;
    std::vector<double>& mean = values;
    mean.resize(static_cast<std::size_t>(width_));
    for (int c = 0; c < width_; ++c) mean[c] = 0.5 * (sa[c] + sb[c]);
    return quadrics_.merged_error(removed, kept, position, mean.data()) * inverse_field_error_scale_;
}

void CollapseCost::collapsed(VertexId removed, VertexId kept, const Vec3& position, bool kept_moves) {
    if (fit_) {
        // The fit of both quadrics, computed before they merge.
        scratch_values_.resize(static_cast<std::size_t>(width_));
        fitted_values(removed, kept, position, scratch_values_.data());
        std::copy_n(scratch_values_.data(), width_, values_.data() + static_cast<std::size_t>(kept) * width_);
    }
    quadrics_.merge(removed, kept);
    if (!kept_moves || fit_) return;
    double* sa = values_.data() + static_cast<std::size_t>(removed) * width_;
    double* sb = values_.data() + static_cast<std::size_t>(kept) * width_;
    for (int c = 0; c < width_; ++c) sb[c] = 0.5 * (sa[c] + sb[c]);
}

// The net volume change of the tets around the edge (deformed ones minus vanished ones), from
// the boundary triangles that move instead of the tets: signed tet volumes, inverted or not,
// sum to (1/6) Σ det(p0, p1, p2) over the outward boundary triangles (the interior faces
// cancel), so only triangles holding a moving vertex change the sum. About the kept vertex's
// old position, where a triangle through it and the removed one contributes exactly nothing.
// Interfaces between regions (working_mesh.h) sum apart, to the volume one region takes from
// the other; the change is the domain's and that one's, in magnitude.
double CollapseCost::boundary_volume_change(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, VertexId removed,
                                            VertexId kept, const Vec3& position, bool kept_moves) {
    const auto& P = mesh.points;
    const Vec3 o = P[kept];
    const auto moved = [&](VertexId x) { return x == removed || (kept_moves && x == kept) ? position : P[x]; };
    double sum = 0, across_interfaces = 0;
    const auto add = [&](const std::vector<TriangleId>& triangles) {
        for (TriangleId t : triangles) {
            const Triangle& c = mesh.triangles[t];
            const Vec3 n0 = moved(c[0]) - o, n1 = moved(c[1]) - o, n2 = moved(c[2]) - o;
            const Vec3 p0 = P[c[0]] - o, p1 = P[c[1]] - o, p2 = P[c[2]] - o;
            const bool interface = mesh.has_regions() && mesh.triangle_sides[t].interface;
            (interface ? across_interfaces : sum) += dot(cross(n0, n1), n2) - dot(cross(p0, p1), p2);
        }
    };
    add(edge.triangles_only(removed));
    if (kept_moves) {
        add(edge.triangles_shared);
        add(edge.triangles_only(kept));
    }
    if (across_interfaces == 0) return sum / 6.0;
    return (std::abs(sum) + std::abs(across_interfaces)) / 6.0;
}

double CollapseCost::placed_terms(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, VertexId removed,
                                  VertexId kept, const Vec3& position, bool kept_moves,
                                  const double* field_error) const {
    const auto& P = mesh.points;
    // Moving interior vertices cannot change the volume of a valid mesh (the deformed tets tile
    // the same star): only boundary moves are measured.
    const bool volume_may_change = mesh.on_boundary(removed) || (kept_moves && mesh.on_boundary(kept));
    const double volume_change = volume_may_change ? boundary_volume_change(mesh, edge, removed, kept, position, kept_moves) : 0.0;
    double spread_change = 0;
    if (w_equi_ != 0) {
        // Tets that deform: the moving vertex is replaced by `position`.
        const auto deform = [&](const std::vector<TetId>& tets, VertexId moving) {
            for (TetId t : tets) {
                const Tet& c = mesh.tets[t];
                Vec3 q[4];
                for (int i = 0; i < 4; ++i) q[i] = c[i] == moving ? position : P[c[i]];
                spread_change += length_spread(q[0], q[1], q[2], q[3]) - spread_[t];
            }
        };
        deform(edge.only(removed), removed);
        if (kept_moves) deform(edge.only(kept), kept);
    }
    double cost = 0;
    if (w_field_ != 0 && !quadrics_.empty())
        cost += w_field_ * (field_error ? *field_error : field_error_term(removed, kept, position, kept_moves));
    cost += w_vol_ * std::abs(volume_change) * inverse_mean_volume_;
    cost += w_equi_ * spread_change * inverse_mean_squared_edge_;
    return cost;
}

double CollapseCost::unplaced_terms(const WorkingMesh& mesh, VertexId removed, VertexId kept) const {
    double cost = 0;
    if (w_grad_ != 0 && width_ > 0) cost += w_grad_ * gradient_term(removed, kept);
    cost += w_len_ * std::sqrt(squared_distance(mesh.points[removed], mesh.points[kept])) * inverse_mean_edge_;
    return cost;
}

// Divided by the square of the tets the collapse removes. Targets count tets: once per tet
// makes the order go furthest towards the target for the least cost, and the second factor
// favours collapses that remove many tets per vertex, which leaves more vertices to carry the
// field at a given tet count (simplify/README.md has the measurements).
double CollapseCost::per_removed_tet(const EdgeNeighbourhood& edge, double cost) {
    const double removed_tets = static_cast<double>(std::max<std::size_t>(1, edge.shared.size()));
    return cost / (removed_tets * removed_tets);
}

double CollapseCost::cost(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, VertexId removed, VertexId kept,
                          const Vec3& position, bool kept_moves) const {
    return per_removed_tet(edge, unplaced_terms(mesh, removed, kept) +
                                     placed_terms(mesh, edge, removed, kept, position, kept_moves));
}

CollapseCost::Place CollapseCost::quadric_place(const WorkingMesh& mesh, const EdgeNeighbourhood& edge,
                                                VertexId removed, VertexId kept, double min_move,
                                                double* reverse_cost) const {
    const Vec3& from = mesh.points[kept];
    const Vec3& to = mesh.points[removed];
    thread_local FieldQuadrics::Segment segment;
    thread_local std::vector<double> values;
    quadrics_.segment(removed, kept, from, to, segment);
    const double t = segment.minimum();
    values.resize(static_cast<std::size_t>(width_));
    // At `at`; components that are not fitted keep the values of `survivor`, the end that stays.
    const auto field_error = [&](double at, VertexId survivor, bool* unclamped) {
        std::copy_n(values_of(survivor), width_, values.data());
        return segment.fitted_error(at, min_.data(), max_.data(), values.data(), unclamped) * inverse_field_error_scale_;
    };
    // The same both ways: the gradient and length terms are symmetric.
    const double unplaced = unplaced_terms(mesh, removed, kept);
    if (reverse_cost) {
        const double error = field_error(1, removed, nullptr);
        *reverse_cost = per_removed_tet(edge, unplaced + placed_terms(mesh, edge, kept, removed, to, false, &error));
    }
    const auto staying = [&] {
        const double error = field_error(0, kept, nullptr);
        return Place{from, false, per_removed_tet(edge, unplaced + placed_terms(mesh, edge, removed, kept, from, false, &error))};
    };
    if (!(t > min_move)) return staying();
    const Vec3 there = (1 - t) * from + t * to;
    bool unclamped = false;
    const double moved_error = field_error(t, kept, &unclamped);
    const Place moved{there, true, per_removed_tet(edge, unplaced + placed_terms(mesh, edge, removed, kept, there, true, &moved_error))};
    // Inside the domain and without the spread term, the field error is the only term that
    // depends on the place; fitted as it is, it is least at t, so staying cannot cost less.
    const bool only_field_error_placed = w_field_ != 0 && w_equi_ == 0 && !mesh.on_boundary(removed) &&
                                         !mesh.on_boundary(kept);
    if (only_field_error_placed && unclamped) return moved;
    const Place stay = staying();
    return moved.cost < stay.cost ? moved : stay;
}

Vec3 CollapseCost::quadric_target(const WorkingMesh& mesh, VertexId removed, VertexId kept) const {
    thread_local FieldQuadrics::Segment segment;  // its buffers reused from call to call
    quadrics_.segment(removed, kept, mesh.points[kept], mesh.points[removed], segment);
    const double t = segment.minimum();
    return (1 - t) * mesh.points[kept] + t * mesh.points[removed];
}

}  // namespace ptet
