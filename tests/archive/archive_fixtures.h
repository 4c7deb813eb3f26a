#pragma once
// Progressive meshes for the archive tests, made from random edge collapses on a cube of
// tets (geometry is no concern of the archive: it must store any valid hierarchy).
#include "progressive/progressive.h"
#include "tests/support/random_collapses.h"

namespace ptet::test {

// cube_of_tets(n) with extra fields: a 3-component point field and a 2-component cell field.
TetMesh fielded_cube(int n);

// A Progressive of fielded_cube(n) after `count` random collapses.
Progressive random_progressive(int n, std::size_t count, unsigned seed, Placement placement = Placement::endpoint);

}  // namespace ptet::test
