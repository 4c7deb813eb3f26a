// The link condition (simplify/link_condition.h) against its definition, computed the slow way:
// every simplex of Lk(a) ∩ Lk(b) and of Lk(ab) enumerated as a set, in the complex where the
// boundary is coned to a virtual vertex. On real meshes and on what the simplifier leaves of them
// (coarse meshes, where many edges fail), every edge checked both ways must agree.
#include "converters/converters.h"
#include "mesh/topology.h"
#include "simplify/edge_neighbourhood.h"
#include "simplify/link_condition.h"
#include "simplify/simplify.h"
#include "simplify/working_mesh.h"
#include "tests/simplify/level_checks.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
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

// The top simplices (tets, and the virtual vertex ω over each boundary triangle but baffles,
// which bound no region) holding all of `ends`, and the link of `ends`: their faces without the
// ends. This is the domain's complex.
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
        if (mesh.is_baffle(t)) continue;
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

namespace {

// The baffles' complex by definition (link_condition.h): the baffle triangles, and the virtual
// vertex ω over each edge of them in no other baffle triangle (their free border).
std::set<Simplex> baffle_link_of(const WorkingMesh& mesh, const std::vector<VertexId>& ends, VertexId omega) {
    std::vector<Triangle> baffles;
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
        if (mesh.triangle_alive[t] && mesh.is_baffle(static_cast<TriangleId>(t))) baffles.push_back(mesh.triangles[t]);
    std::map<std::pair<VertexId, VertexId>, int> uses;
    for (const Triangle& c : baffles)
        for (int k = 0; k < 3; ++k) ++uses[std::minmax(c[k], c[(k + 1) % 3])];
    std::vector<std::vector<VertexId>> tops;
    for (const Triangle& c : baffles) tops.push_back({c[0], c[1], c[2]});
    for (const auto& [edge, n] : uses)
        if (n == 1) tops.push_back({edge.first, edge.second, omega});
    std::set<Simplex> link;
    for (const auto& corners : tops) {
        const bool holds_all = std::all_of(ends.begin(), ends.end(), [&](VertexId e) {
            return std::find(corners.begin(), corners.end(), e) != corners.end();
        });
        if (holds_all) add_faces(corners, ends, link);
    }
    return link;
}

template <class LinkOf>
bool holds_by_definition(LinkOf link_of, VertexId a, VertexId b) {
    const std::set<Simplex> la = link_of({a}), lb = link_of({b});
    std::set<Simplex> both;
    std::set_intersection(la.begin(), la.end(), lb.begin(), lb.end(), std::inserter(both, both.end()));
    return both == link_of({a, b});
}

// The inner faces of cube_of_tets(8) on the plane x = 1/2 between the squares |y - 1/2|,
// |z - 1/2| <= 3/8 and <= 1/8 tagged 7, a ring with two sides in one piece: a baffle.
TetMesh cube_with_baffle_ring() {
    TetMesh mesh = test::cube_of_tets(8);
    mesh.triangles = test::boundary_tagged_in_turn(mesh, 1);
    std::set<Triangle> seen;
    for (const Tet& t : mesh.tets)
        for (const auto& f : kTetFaceCorners) {
            Triangle c{t[f[0]], t[f[1]], t[f[2]]};
            double y = 0, z = 0;
            bool on_plane = true;
            for (VertexId v : c) {
                const Vec3& x = mesh.points[static_cast<std::size_t>(v)];
                on_plane = on_plane && x[0] == 0.5;
                y += x[1] / 3;
                z += x[2] / 3;
            }
            const double r = std::max(std::fabs(y - 0.5), std::fabs(z - 0.5));
            std::sort(c.begin(), c.end());
            if (on_plane && r > 0.125 && r < 0.375 && seen.insert(c).second) {
                mesh.triangles.corners.push_back(c);
                mesh.triangles.tags.push_back(7);
            }
        }
    return mesh;
}

}  // namespace

TEST_CASE("with baffles, the link condition agrees with its definition in the domain and in the baffles",
          "[simplify][link][triangles]") {
    // Both ends on baffles: ab must be an edge of them, the condition must hold in their complex
    // as well as in the domain's (an edge where three or more baffle triangles meet is refused,
    // which the definition alone need not). On the inputs and on their levels simplified as far
    // as they go, with their triangles, every edge of a tet both ways round.
    int edges = 0, on_baffles = 0, failing_in_baffles = 0;
    for (const TetMesh& input : {read_mesh(test::data_path("gmsh/baffle.msh")), cube_with_baffle_ring()}) {
        SimplifyOptions options;
        options.keep_ratio = 0;
        const test::SimplifiedMesh s = test::simplify_and_build(input, options);
        for (const TetMesh& mesh : {input, extract_level(s.progressive, 0), extract_level(s.progressive, s.progressive.finest_level() / 2)}) {
            const WorkingMesh w = make_working_mesh(mesh, 30.0);
            REQUIRE(w.baffle_triangles > 0);
            const auto omega = static_cast<VertexId>(mesh.points.size());
            LinkCondition link;
            EdgeNeighbourhood edge;
            std::set<std::pair<VertexId, VertexId>> done;
            for (const Tet& t : mesh.tets)
                for (int i = 0; i < 4; ++i)
                    for (int j = i + 1; j < 4; ++j) {
                        const VertexId a = t[i], b = t[j];
                        if (!done.insert(std::minmax(a, b)).second) continue;
                        const auto on_baffle = [&](VertexId v) {
                            const auto& around = w.vertex_triangles[v];
                            return std::any_of(around.begin(), around.end(), [&](TriangleId x) { return w.is_baffle(x); });
                        };
                        int shared = 0;
                        for (TriangleId x : w.vertex_triangles[a]) {
                            const Triangle& c = w.triangles[x];
                            shared += w.is_baffle(x) && (c[0] == b || c[1] == b || c[2] == b);
                        }
                        bool in_baffles = true;
                        if (on_baffle(a) && on_baffle(b)) {
                            ++on_baffles;
                            in_baffles = shared > 0 && holds_by_definition(
                                                           [&](const std::vector<VertexId>& e) { return baffle_link_of(w, e, omega); }, a, b);
                            failing_in_baffles += !in_baffles;
                        }
                        const bool in_domain = holds_by_definition(
                            [&](const std::vector<VertexId>& e) { return link_of(w, e, omega); }, a, b);
                        for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
                            edge.gather(w, x, y);
                            INFO("edge " << x << " " << y << ", " << shared << " baffle triangles on it");
                            if (shared > 2) CHECK(!link.holds(w, edge));
                            else CHECK(link.holds(w, edge) == (in_domain && in_baffles));
                        }
                        ++edges;
                    }
        }
    }
    INFO("edges " << edges << ", on baffles at both ends " << on_baffles << ", failing in the baffles " << failing_in_baffles);
    CHECK(on_baffles > 250);
    CHECK(failing_in_baffles > 25);
}
