#include "mesh/unit_cube.h"

#include <utility>

namespace ptet {

TetMesh unit_cube_of_tets(int n) {
    TetMesh m;
    const auto id = [n](int i, int j, int k) { return static_cast<VertexId>((k * (n + 1) + j) * (n + 1) + i); };
    for (int k = 0; k <= n; ++k)
        for (int j = 0; j <= n; ++j)
            for (int i = 0; i <= n; ++i) m.points.push_back({double(i) / n, double(j) / n, double(k) / n});
    // Each tet is a path from corner (0,0,0) to (1,1,1) of its cube, one axis step at a time.
    const int paths[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                for (const auto& path : paths) {
                    int c[3] = {i, j, k};
                    Tet t;
                    t[0] = id(c[0], c[1], c[2]);
                    for (int s = 0; s < 3; ++s) {
                        ++c[path[s]];
                        t[s + 1] = id(c[0], c[1], c[2]);
                    }
                    // The orientation alternates with the parity of the path.
                    const bool odd = (path[0] == 0 && path[1] == 2) || (path[0] == 1 && path[1] == 0) ||
                                     (path[0] == 2 && path[1] == 1);
                    if (odd) std::swap(t[2], t[3]);
                    m.tets.push_back(t);
                }
    return m;
}

}  // namespace ptet
