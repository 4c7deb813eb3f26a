// triangles_at_level: a finer level's tagged triangles taken to a coarser one.
#include "mesh/level_triangles.h"

#include <catch2/catch.hpp>

#include <stdexcept>

using namespace ptet;

TEST_CASE("a tagged triangle's image is kept once, in order, if it is a face of a tet of the level", "[mesh][triangles]") {
    // Two tets on the face {1, 2, 3}; finer vertex 5 is vertex 3 at the level.
    const std::vector<Tet> tets = {{0, 1, 2, 3}, {1, 2, 3, 4}};
    const std::vector<VertexId> level_vertex = {0, 1, 2, 3, 4, 3};
    TaggedTriangles finer;
    finer.corners = {{0, 1, 2}, {2, 4, 1}, {0, 1, 5}, {1, 3, 0}, {0, 4, 1}, {5, 3, 2}, {3, 2, 1}};
    finer.tags = {5, 6, 7, 8, 9, 10, 11};
    finer.names = {{6, "outlet"}};
    const TaggedTriangles level = triangles_at_level(finer, level_vertex, tets, 5);
    // {0, 1, 5} becomes {0, 1, 3}, which {1, 3, 0} then repeats; {0, 4, 1} is no face; {5, 3, 2}
    // loses a corner; the inner face {3, 2, 1} is a face too.
    CHECK(level.corners == std::vector<Triangle>{{0, 1, 2}, {2, 4, 1}, {0, 1, 3}, {3, 2, 1}});
    CHECK(level.tags == std::vector<std::int32_t>{5, 6, 7, 11});
    CHECK(level.names == finer.names);
    // Nothing in, nothing out (the names still carried).
    TaggedTriangles none;
    none.names = finer.names;
    CHECK(triangles_at_level(none, level_vertex, tets, 5).names == finer.names);
    // A corner with no vertex at the level is the caller's mistake.
    CHECK_THROWS_AS(triangles_at_level(finer, {0, 1, 2, 3, 4, 5}, tets, 5), std::logic_error);
}
