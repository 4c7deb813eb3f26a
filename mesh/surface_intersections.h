#pragma once
// Self-intersections of a triangulated surface (a mesh boundary), found with a uniform grid
// over triangle bounding boxes and decided with the exact predicates.
#include "mesh/predicates.h"

#include <utility>
#include <vector>

namespace ptet {

// Pairs (i, j), i < j, of triangles that cross (see surface_triangles_cross). Stops after
// `max_pairs` pairs (0: no limit).
std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, std::size_t max_pairs = 0);

// Every pair tested: the reference the grid version is checked against.
std::vector<std::pair<std::size_t, std::size_t>> surface_self_intersections_brute_force(
    const std::vector<Vec3>& points, const std::vector<Triangle>& triangles);

}  // namespace ptet
