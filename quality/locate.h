#pragma once
// Point queries against a tet mesh, through uniform grids (quality/spatial_grid.h):
// which tet contains a point (with its barycentric coordinates), and the nearest point of a
// triangle surface. Both are read-only after construction and safe to query from threads.
#include "mesh/topology.h"
#include "quality/spatial_grid.h"

#include <array>
#include <vector>

namespace ptet::quality {

// The closest point of triangle (a, b, c) to p, as barycentric weights (w_a, w_b, w_c) >= 0
// summing to 1, and its squared distance.
struct TrianglePoint {
    double squared_distance = 0;
    std::array<double, 3> weights{1, 0, 0};
};
TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

struct Location {
    TetId tet = -1;                    // -1: no tet contains the point
    std::array<double, 4> weights{};   // barycentric, clamped to >= 0 and summing to 1
};

class TetLocator {
public:
    // Keeps references to `points` and `tets`: they must outlive the locator.
    TetLocator(const std::vector<Vec3>& points, const std::vector<Tet>& tets);

    // A tet containing p (closed; for a point on shared faces, any one of them). Tets with
    // zero volume are never returned; inverted tets are, with their own orientation.
    Location locate(const Vec3& p) const;

private:
    const std::vector<Vec3>& points_;
    const std::vector<Tet>& tets_;
    std::vector<ItemBox> boxes_;
    SpatialGrid grid_;
};

struct SurfacePoint {
    std::size_t triangle = 0;
    TrianglePoint point;
    bool found = false;  // false only for an empty surface
};

class SurfaceLocator {
public:
    // Keeps references to `points` and `triangles`: they must outlive the locator.
    SurfaceLocator(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles);

    // The nearest triangle to p and the closest point on it (exact search: grid rings are
    // visited outward until no unvisited cell can hold anything nearer).
    SurfacePoint nearest(const Vec3& p) const;
    bool empty() const { return triangles_.empty(); }

private:
    const std::vector<Vec3>& points_;
    const std::vector<Triangle>& triangles_;
    std::vector<ItemBox> boxes_;
    SpatialGrid grid_;
};

}  // namespace ptet::quality
