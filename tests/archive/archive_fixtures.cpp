#include "tests/archive/archive_fixtures.h"

#include "tests/support/random_collapses.h"
#include "tests/support/test_support.h"

#include <cmath>

namespace ptet::test {

TetMesh fielded_cube(int n) {
    TetMesh m = cube_of_tets(n);
    Field velocity{"velocity", 3, {}};
    for (const auto& p : m.points) {
        velocity.values.push_back(std::sin(3 * p[0]) + p[1]);
        velocity.values.push_back(p[0] * p[2] - 0.25);
        velocity.values.push_back(-1e-3 * p[1] + 1.0 / 3);
    }
    m.point_fields.push_back(velocity);
    Field stress{"stress", 2, {}};
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        stress.values.push_back(std::cos(0.1 * static_cast<double>(t)));
        stress.values.push_back(static_cast<double>(t % 7) * 1e5);
    }
    m.cell_fields.push_back(stress);
    return m;
}

Progressive random_progressive(int n, std::size_t count, unsigned seed, Placement placement) {
    const TetMesh input = fielded_cube(n);
    return build_progressive(input, random_collapses(input, count, seed, placement));
}

}  // namespace ptet::test
