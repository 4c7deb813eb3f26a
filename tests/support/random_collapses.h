#pragma once
// Random edge collapses for tests of the hierarchy and of the archive, which must handle any
// sequence of collapses, whatever its geometry.
#include "progressive/progressive.h"

#include <vector>

namespace ptet::test {

// Renames `removed` to `kept` and drops the tets that held both.
std::vector<Tet> collapse_naively(const std::vector<Tet>& tets, VertexId removed, VertexId kept);

// The kept values a midpoint-style sequence records for `collapses`: after each, the kept
// vertex's row (xyz, then every point-field component) becomes the mean of both ends' rows.
std::vector<double> midpoint_kept_values(const TetMesh& mesh, const std::vector<Collapse>& collapses);

// `count` collapses along random edges of the current mesh (seeded), endpoint or midpoint
// placement (midpoint: the kept vertex's row becomes the mean of both ends').
CollapseSequence random_collapses(const TetMesh& mesh, std::size_t count, unsigned seed,
                                  Placement placement = Placement::endpoint);

}  // namespace ptet::test
