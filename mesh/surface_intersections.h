#pragma once
// Self-intersections of a triangulated surface (a mesh boundary), found with a uniform grid
// over triangle bounding boxes and decided with the exact predicates.
#include "mesh/predicates.h"

#include <utility>
#include <vector>

namespace ptet {

// Vertices are identified by their coordinates as well as by id: two vertices at exactly the
// same point are one point of the surface. Pairs that then still overlap, but only because two
// sides of a zero-thickness seam (coincident, coplanar faces of separately numbered vertices,
// as in multi-block CFD grids) lie on each other, are seam contacts, not self-intersections.
struct SurfaceIntersections {
    std::vector<std::pair<std::size_t, std::size_t>> crossings;  // (i, j), i < j, sorted
    std::size_t seam_contacts = 0;
};
// Stops after `max_pairs` crossings (0: no limit).
SurfaceIntersections find_surface_intersections(const std::vector<Vec3>& points,
                                                const std::vector<Triangle>& triangles, std::size_t max_pairs = 0);

// The crossings of find_surface_intersections.
std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, std::size_t max_pairs = 0);

// Every pair tested: the reference the grid version is checked against.
SurfaceIntersections find_surface_intersections_brute_force(const std::vector<Vec3>& points,
                                                            const std::vector<Triangle>& triangles);
std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections_brute_force(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles);

}  // namespace ptet
