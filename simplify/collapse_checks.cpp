#include "simplify/collapse_checks.h"

#include "mesh/geometry.h"
#include "mesh/predicates.h"

#include <algorithm>

namespace ptet {

namespace {

bool boxes_overlap(const Box& x, const Box& y) {
    for (int k = 0; k < 3; ++k) {
        if (x.hi[k] < y.lo[k] || y.hi[k] < x.lo[k]) return false;
    }
    return true;
}

constexpr double kSurelyPositive = 1e-9;

bool has(const Triangle& t, VertexId v) { return t[0] == v || t[1] == v || t[2] == v; }

}  // namespace

std::optional<Refusal> check_tets(const WorkingMesh& mesh, const EdgeNeighbourhood& edge, const MovedVertices& move,
                                  double min_relative_volume, std::vector<float>& relative_volumes) {
    relative_volumes.clear();
    const auto& P = mesh.points;
    // The threshold never asks for more than the worst deformed tet already has.
    double threshold = min_relative_volume;
    const auto lower_threshold = [&](const std::vector<TetId>& tets) {
        for (TetId t : tets) threshold = std::min(threshold, static_cast<double>(mesh.tet_relative_volume[t]));
    };
    lower_threshold(edge.only(move.removed));
    if (move.kept_moves) lower_threshold(edge.only(move.kept));

    std::optional<Refusal> refusal;
    const auto test = [&](const std::vector<TetId>& tets, VertexId moving) {
        for (TetId t : tets) {
            const Tet& c = mesh.tets[t];
            Vec3 q[4];
            for (int i = 0; i < 4; ++i) q[i] = c[i] == moving ? move.position : P[c[i]];
            // A relative volume this far above zero proves the orientation positive: the
            // rounding error of the determinant is below 1e-13 of the mean edge length cubed.
            // Only the others go to the exact predicate.
            const double relative = relative_volume(q[0], q[1], q[2], q[3]);
            relative_volumes.push_back(static_cast<float>(relative));
            if (!(relative > kSurelyPositive) && orient3d(q[0], q[1], q[2], q[3]) <= 0) {
                refusal = Refusal::inverted_tet;
                return;
            }
            if (relative < threshold) refusal = Refusal::flat_tet;
        }
    };
    test(edge.only(move.removed), move.removed);
    if (refusal == Refusal::inverted_tet) return refusal;
    if (move.kept_moves) test(edge.only(move.kept), move.kept);
    return refusal;
}

std::optional<Refusal> BoundaryCheck::check(WorkingMesh& mesh, BoundaryGrid& grid, const EdgeNeighbourhood& edge,
                                            const MovedVertices& move) {
    const auto& removed_triangles = edge.triangles_only(move.removed);
    const auto& kept_triangles = edge.triangles_only(move.kept);
    if (removed_triangles.empty() && !(move.kept_moves && !kept_triangles.empty())) return std::nullopt;

    auto& P = mesh.points;
    const Vec3 kept_before = P[move.kept];

    // The changed triangles with their new corners, and the flip test against their old normal.
    changed_.clear();
    changed_ids_.clear();
    const auto add = [&](const std::vector<TriangleId>& ids) {
        for (TriangleId id : ids) {
            Triangle t = mesh.triangles[id];
            for (auto& v : t) {
                if (v == move.removed) v = move.kept;
            }
            changed_.push_back(t);
            changed_ids_.push_back(id);
        }
    };
    add(removed_triangles);
    if (move.kept_moves) add(kept_triangles);

    auto& old_normals = old_normals_;
    old_normals.resize(changed_.size());
    for (std::size_t i = 0; i < changed_.size(); ++i) {
        const Triangle& t = mesh.triangles[changed_ids_[i]];
        old_normals[i] = triangle_normal(P[t[0]], P[t[1]], P[t[2]]);
    }
    P[move.kept] = move.position;
    std::optional<Refusal> refusal;
    for (std::size_t i = 0; i < changed_.size() && !refusal; ++i) {
        const Triangle& t = changed_[i];
        if (!(dot(triangle_normal(P[t[0]], P[t[1]], P[t[2]]), old_normals[i]) > 0)) refusal = Refusal::boundary_flip;
    }

    // Changed triangles against every nearby triangle that survives unchanged ...
    for (std::size_t i = 0; i < changed_.size() && !refusal; ++i) {
        const Triangle& t = changed_[i];
        const Box box = triangle_box(P, t);
        grid.for_each_near(box, [&](TriangleId other) {
            if (refusal) return;
            const Triangle& s = mesh.triangles[other];
            // Triangles holding `removed` vanish or are among the changed ones (in their new
            // form); with a moving kept vertex, so are those holding `kept`.
            if (has(s, move.removed) || (move.kept_moves && has(s, move.kept))) return;
            if (!boxes_overlap(box, triangle_box(P, s))) return;
            if (surface_triangles_cross(P, t, s)) refusal = Refusal::boundary_intersection;
        });
    }
    // ... and against each other.
    for (std::size_t i = 0; i < changed_.size() && !refusal; ++i)
        for (std::size_t j = i + 1; j < changed_.size() && !refusal; ++j)
            if (surface_triangles_cross(P, changed_[i], changed_[j])) refusal = Refusal::boundary_intersection;

    P[move.kept] = kept_before;
    return refusal;
}

}  // namespace ptet
