#include "mesh/geometry.h"
#include "mesh/topology.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <map>
#include <random>
#include <vector>

using namespace ptet;

TEST_CASE("cube_of_tets is positively oriented and fills the unit cube", "[mesh][topology]") {
    const TetMesh m = test::cube_of_tets(3);
    REQUIRE(m.tets.size() == 27 * 6);
    double volume = 0;
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        const double v = signed_volume(m, static_cast<TetId>(t));
        CHECK(v > 0);
        volume += v;
    }
    CHECK(volume == Approx(1.0));
}

TEST_CASE("boundary faces point outwards and cover the cube's surface", "[mesh][topology]") {
    const TetMesh m = test::cube_of_tets(2);
    const auto faces = boundary_faces(m.tets);
    REQUIRE(faces.size() == 6 * 4 * 2);  // 6 sides, 4 squares each, 2 triangles per square
    const Vec3 centre{0.5, 0.5, 0.5};
    for (const auto& f : faces) {
        const auto& a = m.points[f.corners[0]];
        const auto& b = m.points[f.corners[1]];
        const auto& c = m.points[f.corners[2]];
        const Vec3 n = triangle_normal(a, b, c);
        CHECK(dot(n, a - centre) > 0);
    }
    CHECK(boundary_components(faces) == 1);
    const auto flags = boundary_vertex_flags(faces, m.points.size());
    std::size_t on_boundary = 0;
    for (char f : flags) on_boundary += f;
    CHECK(on_boundary == 27 - 1);  // all but the centre vertex
}

TEST_CASE("edges, incidence and Euler characteristic of a ball", "[mesh][topology]") {
    const TetMesh m = test::cube_of_tets(2);
    const auto edges = unique_edges(m.tets);
    for (std::size_t i = 0; i < edges.size(); ++i) {
        CHECK(edges[i][0] < edges[i][1]);
        if (i) CHECK(edges[i - 1] < edges[i]);
    }
    const auto incidence = vertex_tets(m.tets, m.points.size());
    std::size_t total = 0;
    for (std::size_t v = 0; v < m.points.size(); ++v) total += incidence.count(static_cast<VertexId>(v));
    CHECK(total == 4 * m.tets.size());
    // The centre vertex (1,1,1) of a 2x2x2 Kuhn grid lies in 24 tets.
    CHECK(incidence.count(13) == 24);
    CHECK(euler_characteristic(m.tets) == 1);
}

TEST_CASE("face adjacency marks faces shared by three tets", "[mesh][topology]") {
    TetMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {0, 0, -1}, {1, 1, 1}};
    m.tets = {{0, 1, 2, 3}, {0, 2, 1, 4}, {0, 1, 2, 5}};
    const auto adj = face_adjacency(m.tets);
    CHECK(adj.nonmanifold_faces == 1);
    CHECK(adj.neighbor[0][3] == kNonManifoldFace);
}

TEST_CASE("face adjacency agrees with a plain map of faces on meshes of any ids", "[mesh][topology]") {
    // Tets drawn from a few vertices (so faces repeat, twice or more), with ids that are large,
    // sparse or negative: faces are bucketed by their smallest id, which such ids make collide.
    std::mt19937 rng(5);
    for (int trial = 0; trial < 200; ++trial) {
        const int tets = 1 + static_cast<int>(rng() % 60);
        const int vertices = 4 + static_cast<int>(rng() % 12);
        const VertexId offset = trial % 3 == 0 ? -7 : trial % 3 == 1 ? 1000003 : 0;
        std::vector<Tet> m;
        while (static_cast<int>(m.size()) < tets) {
            Tet t;
            for (VertexId& x : t) x = offset + static_cast<VertexId>(rng() % static_cast<unsigned>(vertices)) * (trial % 2 ? 97 : 1);
            if (t[0] != t[1] && t[0] != t[2] && t[0] != t[3] && t[1] != t[2] && t[1] != t[3] && t[2] != t[3]) m.push_back(t);
        }
        std::map<std::array<VertexId, 3>, std::vector<std::pair<TetId, int>>> faces;
        for (std::size_t t = 0; t < m.size(); ++t) {
            for (int f = 0; f < 4; ++f) {
                std::array<VertexId, 3> key{m[t][kTetFaceCorners[f][0]], m[t][kTetFaceCorners[f][1]], m[t][kTetFaceCorners[f][2]]};
                std::sort(key.begin(), key.end());
                faces[key].push_back({static_cast<TetId>(t), f});
            }
        }
        std::vector<std::array<TetId, 4>> expected(m.size(), {kNoNeighbor, kNoNeighbor, kNoNeighbor, kNoNeighbor});
        std::size_t nonmanifold = 0;
        for (const auto& [key, at] : faces) {
            if (at.size() == 2) {
                expected[at[0].first][at[0].second] = at[1].first;
                expected[at[1].first][at[1].second] = at[0].first;
            } else if (at.size() > 2) {
                ++nonmanifold;
                for (const auto& [t, f] : at) expected[t][f] = kNonManifoldFace;
            }
        }
        INFO("trial " << trial);
        const FaceAdjacency adj = face_adjacency(m);
        CHECK(adj.nonmanifold_faces == nonmanifold);
        CHECK(adj.neighbor == expected);
    }
}

