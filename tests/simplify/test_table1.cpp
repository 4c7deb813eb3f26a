// The static tests: Table 1 of Staadt & Gross 1998 as a permission table (vertex_kinds.h), one
// test per case, each on a mesh built so that the case arises.
#include "simplify/simplify.h"
#include "simplify/vertex_kinds.h"
#include "simplify/working_mesh.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>

using namespace ptet;

namespace {

constexpr VertexKind kInterior = VertexKind::interior, kSurface = VertexKind::surface,
                     kCrease = VertexKind::crease, kCorner = VertexKind::corner;
constexpr EdgeKind kInteriorEdge{false, false}, kBoundaryEdge{true, false}, kCreaseEdge{true, true};

// The vertex of cube_of_tets(n) at grid position (i, j, k).
VertexId grid_vertex(int n, int i, int j, int k) { return static_cast<VertexId>((k * (n + 1) + j) * (n + 1) + i); }

// An octahedron (vertices 0..5 at +-x, +-y, +-z) around an interior centre (vertex 6): 8 tets.
TetMesh octahedron_with_centre() {
    TetMesh m;
    m.points = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, 0, 0}};
    for (VertexId x : {0, 1})
        for (VertexId y : {2, 3})
            for (VertexId z : {4, 5}) {
                Tet t{6, x, y, z};
                // Positive when the octant's axes form a right-handed frame.
                const int flips = (x == 1) + (y == 3) + (z == 5);
                if (flips % 2) std::swap(t[2], t[3]);
                m.tets.push_back(t);
            }
    return m;
}

bool is_static(const std::optional<Refusal>& r) {
    return r && (*r == Refusal::interior_edge_between_boundary_vertices || *r == Refusal::dent ||
                 *r == Refusal::feature_edge || *r == Refusal::corner);
}

}  // namespace

TEST_CASE("Table 1 as a permission table", "[simplify][table1]") {
    // Interior vertices may go onto anything (cases 1, 2, 3).
    for (VertexKind kept : {kInterior, kSurface, kCrease, kCorner}) {
        CHECK_FALSE(static_refusal(kInterior, kept, kInteriorEdge, false));
    }
    // A boundary vertex onto an interior one: the paper's dent, only when allowed.
    CHECK(static_refusal(kSurface, kInterior, kInteriorEdge, false) == Refusal::dent);
    CHECK_FALSE(static_refusal(kSurface, kInterior, kInteriorEdge, true));
    // Case 4: an interior edge between two boundary vertices, never.
    for (VertexKind removed : {kSurface, kCrease})
        for (VertexKind kept : {kSurface, kCrease, kCorner}) {
            if (removed == kCrease && kept == kSurface) continue;  // a feature refusal first
            CHECK(static_refusal(removed, kept, kInteriorEdge, true) == Refusal::interior_edge_between_boundary_vertices);
        }
    // Along the boundary.
    for (VertexKind kept : {kSurface, kCrease, kCorner}) CHECK_FALSE(static_refusal(kSurface, kept, kBoundaryEdge, false));
    // Crease vertices only along their crease.
    CHECK(static_refusal(kCrease, kSurface, kBoundaryEdge, false) == Refusal::feature_edge);
    CHECK(static_refusal(kCrease, kCrease, kBoundaryEdge, false) == Refusal::feature_edge);
    CHECK(static_refusal(kCrease, kInterior, kInteriorEdge, true) == Refusal::feature_edge);
    CHECK_FALSE(static_refusal(kCrease, kCrease, kCreaseEdge, false));
    CHECK_FALSE(static_refusal(kCrease, kCorner, kCreaseEdge, false));
    // Corners never go.
    for (VertexKind kept : {kInterior, kSurface, kCrease, kCorner})
        for (EdgeKind e : {kInteriorEdge, kBoundaryEdge, kCreaseEdge}) CHECK(static_refusal(kCorner, kept, e, true) == Refusal::corner);
}

TEST_CASE("vertex kinds of a tet grid: corners, creases, faces, inside", "[simplify][table1]") {
    const WorkingMesh w = make_working_mesh(test::cube_of_tets(2), 30.0);
    CHECK(w.kind[grid_vertex(2, 0, 0, 0)] == kCorner);
    CHECK(w.kind[grid_vertex(2, 1, 0, 0)] == kCrease);
    CHECK(w.kind[grid_vertex(2, 1, 1, 0)] == kSurface);
    CHECK(w.kind[grid_vertex(2, 1, 1, 1)] == kInterior);
    // With creases only above 180 degrees nothing is a feature.
    const WorkingMesh smooth = make_working_mesh(test::cube_of_tets(2), 180.0);
    CHECK(smooth.kind[grid_vertex(2, 0, 0, 0)] == kSurface);
}

TEST_CASE("case 1: an interior edge between interior vertices may collapse", "[simplify][table1]") {
    // Two interior vertices of a 4x4x4 grid joined by a grid edge: no static test objects.
    const TetMesh grid = test::cube_of_tets(4);
    const auto r = check_collapse(grid, grid_vertex(4, 1, 2, 2), grid_vertex(4, 2, 2, 2));
    CHECK_FALSE(is_static(r));
}

TEST_CASE("cases 2 and 3: an interior vertex collapses onto the boundary, never the other way", "[simplify][table1]") {
    const TetMesh octahedron = octahedron_with_centre();
    SimplifyOptions o;
    o.feature_angle_deg = 180;  // no corners: the octahedron's vertices are plain boundary vertices
    CHECK_FALSE(check_collapse(octahedron, 6, 0, o));  // centre onto +x: the octahedron in 4 tets
    CHECK(check_collapse(octahedron, 0, 6, o) == Refusal::dent);
    o.allow_dents = true;
    CHECK_FALSE(check_collapse(octahedron, 0, 6, o));  // the paper's dent, when asked for
}

TEST_CASE("case 4: an interior edge between two boundary vertices is never collapsed", "[simplify][table1]") {
    const TetMesh grid = test::cube_of_tets(2);
    const WorkingMesh w = make_working_mesh(grid, 180.0);
    SimplifyOptions o;
    o.feature_angle_deg = 180;
    // Find such an edge: both ends on the boundary, no boundary triangle holds it.
    int found = 0;
    for (const Tet& t : grid.tets)
        for (const auto& e : kTetEdgeCorners) {
            const VertexId a = t[e[0]], b = t[e[1]];
            if (!w.on_boundary(a) || !w.on_boundary(b) || w.is_boundary_edge(a, b)) continue;
            ++found;
            CHECK(check_collapse(grid, a, b, o) == Refusal::interior_edge_between_boundary_vertices);
            CHECK(check_collapse(grid, b, a, o) == Refusal::interior_edge_between_boundary_vertices);
        }
    CHECK(found > 0);
}

TEST_CASE("boundary edges may collapse along the boundary", "[simplify][table1]") {
    // A face-centre vertex of the grid onto a neighbour on the same face.
    const TetMesh grid = test::cube_of_tets(2);
    CHECK_FALSE(is_static(check_collapse(grid, grid_vertex(2, 1, 1, 0), grid_vertex(2, 1, 0, 0))));
}

TEST_CASE("feature edges: a crease vertex stays on its crease", "[simplify][table1]") {
    const TetMesh grid = test::cube_of_tets(2);
    // (1,0,0) lies on the cube's edge y = z = 0; (1,1,0) is the centre of the face z = 0.
    CHECK(check_collapse(grid, grid_vertex(2, 1, 0, 0), grid_vertex(2, 1, 1, 0)) == Refusal::feature_edge);
    // Along the crease it is no static test's business.
    CHECK_FALSE(is_static(check_collapse(grid, grid_vertex(2, 1, 0, 0), grid_vertex(2, 0, 0, 0))));
}

TEST_CASE("corners are kept", "[simplify][table1]") {
    const TetMesh grid = test::cube_of_tets(2);
    CHECK(check_collapse(grid, grid_vertex(2, 0, 0, 0), grid_vertex(2, 1, 0, 0)) == Refusal::corner);
    // And a whole simplification keeps all eight.
    SimplifyOptions o;
    o.keep_ratio = 0;
    const auto r = simplify(test::cube_of_tets(3), o);
    for (const auto& c : r.sequence.collapses) {
        for (int i : {0, 3})
            for (int j : {0, 3})
                for (int k : {0, 3}) CHECK(c.removed != grid_vertex(3, i, j, k));
    }
}

TEST_CASE("every collapse of a simplification obeys the table", "[simplify][table1]") {
    const TetMesh input = test::cube_of_tets(4);
    const WorkingMesh w = make_working_mesh(input, 30.0);
    SimplifyOptions o;
    o.keep_ratio = 0.05;
    const auto r = simplify(input, o);
    REQUIRE(r.stats.collapses > 0);
    for (const auto& c : r.sequence.collapses) {
        const VertexKind removed = w.kind[c.removed], kept = w.kind[c.kept];
        CHECK(removed != kCorner);
        if (removed != kInterior) CHECK(kept != kInterior);  // no dents unless asked
        if (removed == kCrease) CHECK((kept == kCrease || kept == kCorner));
    }
}
