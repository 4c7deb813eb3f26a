#pragma once
// The unit cube as n^3 small cubes of six positive tets each (the Kuhn split along each cube's
// main diagonal): a valid, conforming mesh of any size, with no fields. Fixtures are built
// from it (the tests, the fuzz targets' hierarchies).
#include "mesh/tet_mesh.h"

namespace ptet {

TetMesh unit_cube_of_tets(int n);

}  // namespace ptet
