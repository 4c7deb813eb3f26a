// The link condition (simplify/link_condition.h) against its definition, computed the slow way:
// every simplex of Lk(a) ∩ Lk(b) and of Lk(ab) enumerated as a set, in the complex where the
// boundary is coned to a virtual vertex. On real meshes and on what the simplifier leaves of them
// (coarse meshes, where many edges fail), every edge checked both ways must agree.
#include "converters/converters.h"
#include "simplify/edge_neighbourhood.h"
#include "simplify/link_condition.h"
#include "simplify/simplify.h"
#include "simplify/working_mesh.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <set>
#include <vector>

using namespace ptet;

namespace {

using Simplex = std::vector<VertexId>;  // sorted corners

// Every nonempty subset of `corners` (sorted) without `drop` (any of them), into `out`.
void add_faces(std::vector<VertexId> corners, const std::vector<VertexId>& drop, std::set<Simplex>& out) {
    corners.erase(std::remove_if(corners.begin(), corners.end(),
                                 [&](VertexId x) { return std::find(drop.begin(), drop.end(), x) != drop.end(); }),
                  corners.end());
    std::sort(corners.begin(), corners.end());
    const int n = static_cast<int>(corners.size());
    for (int mask = 1; mask < (1 << n); ++mask) {
        Simplex s;
        for (int i = 0; i < n; ++i)
            if (mask & (1 << i)) s.push_back(corners[i]);
        out.insert(s);
    }
}

// The top simplices (tets, and the virtual vertex ω over each boundary triangle) holding all of
// `ends`, and the link of `ends`: their faces without the ends.
std::set<Simplex> link_of(const WorkingMesh& mesh, const std::vector<VertexId>& ends, VertexId omega) {
    std::set<Simplex> link;
    const auto holds_all = [&](const std::vector<VertexId>& corners) {
        for (VertexId e : ends)
            if (std::find(corners.begin(), corners.end(), e) == corners.end()) return false;
        return true;
    };
    for (TetId t : mesh.vertex_tets[ends[0]]) {
        const std::vector<VertexId> corners(mesh.tets[t].begin(), mesh.tets[t].end());
        if (holds_all(corners)) add_faces(corners, ends, link);
    }
    for (TriangleId t : mesh.vertex_triangles[ends[0]]) {
        std::vector<VertexId> corners(mesh.triangles[t].begin(), mesh.triangles[t].end());
        corners.push_back(omega);
        if (holds_all(corners)) add_faces(corners, ends, link);
    }
    return link;
}

bool link_condition_by_definition(const WorkingMesh& mesh, VertexId a, VertexId b, VertexId omega) {
    const std::set<Simplex> la = link_of(mesh, {a}, omega), lb = link_of(mesh, {b}, omega);
    std::set<Simplex> both;
    std::set_intersection(la.begin(), la.end(), lb.begin(), lb.end(), std::inserter(both, both.end()));
    return both == link_of(mesh, {a, b}, omega);
}

struct Agreement {
    int edges = 0, failing = 0;
};

// Every `step`-th edge (by its first tet) of `mesh`, both ways round.
Agreement compare_on(const TetMesh& mesh, int step) {
    const WorkingMesh w = make_working_mesh(mesh, 180.0);
    const auto omega = static_cast<VertexId>(mesh.points.size());
    LinkCondition link;
    EdgeNeighbourhood edge;
    Agreement seen;
    std::set<std::pair<VertexId, VertexId>> done;
    for (std::size_t t = 0; t < mesh.tets.size(); t += static_cast<std::size_t>(step)) {
        for (int i = 0; i < 4; ++i)
            for (int j = i + 1; j < 4; ++j) {
                const VertexId a = mesh.tets[t][i], b = mesh.tets[t][j];
                if (!done.insert({std::min(a, b), std::max(a, b)}).second) continue;
                const bool expected = link_condition_by_definition(w, a, b, omega);
                for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
                    edge.gather(w, x, y);
                    CHECK(link.holds(w, edge) == expected);
                }
                ++seen.edges;
                seen.failing += !expected;
            }
    }
    return seen;
}

// What simplification as far as it goes leaves of `mesh`: the survivors with their corners.
TetMesh coarsest(const TetMesh& mesh, bool allow_dents) {
    SimplifyOptions options;
    options.keep_ratio = 0;
    options.feature_angle_deg = 180;
    options.allow_dents = allow_dents;
    const SimplifyResult result = simplify(mesh, options);
    TetMesh out;
    out.points = mesh.points;
    out.tets = result.final_tets;
    return out;
}

}  // namespace

TEST_CASE("the link condition agrees with its definition on every edge checked", "[simplify][link]") {
    int edges = 0, failing = 0;
    for (const char* name : {"torus.vtu", "cube.vtu", "dinosaur.vtu"}) {
        const TetMesh input = read_mesh(test::data_path(name));
        for (const TetMesh& mesh : {input, coarsest(input, false), coarsest(input, true)}) {
            const Agreement a = compare_on(mesh, mesh.tets.size() > 5000 ? 17 : 1);
            edges += a.edges;
            failing += a.failing;
        }
    }
    // Both answers occur often, on edges of the boundary and inside.
    INFO("edges " << edges << ", failing " << failing);
    CHECK(edges > 10000);
    CHECK(failing > 200);
}
