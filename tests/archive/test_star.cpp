// The star analysis both sides of the vsplit stream share (codec/replay.h). Its edge order, edge
// tets and breadth-first order are on the wire, so every way of computing them must agree with
// the plain definition below: stars of a valid mesh, stars with more link vertices than one
// 64-bit row holds, and a star with a repeated corner.
#include "codec/replay.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <map>
#include <tuple>

using namespace ptet;
using namespace ptet::codec;

namespace {

// The definition: each star tet's three link corners sorted; its corner pairs (0,1), (0,2), (1,2)
// are its edges; edges sorted by (a, b), the tets of each in increasing index; a tet's edges in
// increasing edge index; its neighbours the other tets of each of its edges, edge by edge; the
// order breadth-first over them, unreached tets starting new searches in index order.
struct ReferenceStar {
    std::vector<std::array<VertexId, 2>> edges;
    std::vector<std::vector<int>> edge_tets;
    std::vector<std::vector<int>> neighbours;
    std::vector<int> order;
    std::vector<VertexId> link_vertices;
};

ReferenceStar reference_star(const std::vector<Tet>& tets, VertexId u) {
    std::vector<int> star;
    for (std::size_t t = 0; t < tets.size(); ++t) {
        if (std::find(tets[t].begin(), tets[t].end(), u) != tets[t].end()) star.push_back(static_cast<int>(t));
    }
    const std::size_t d = star.size();
    std::vector<std::array<VertexId, 3>> link(d);
    for (std::size_t i = 0; i < d; ++i) {
        // The corners other than u (as vertex 0 where a damaged tet has fewer than three).
        std::vector<VertexId> other;
        for (VertexId w : tets[star[i]]) {
            if (w != u && other.size() < 3) other.push_back(w);
        }
        other.resize(3, 0);
        std::sort(other.begin(), other.end());
        link[i] = {other[0], other[1], other[2]};
    }
    std::vector<std::tuple<VertexId, VertexId, int>> keys;
    for (std::size_t i = 0; i < d; ++i) {
        keys.emplace_back(link[i][0], link[i][1], static_cast<int>(i));
        keys.emplace_back(link[i][0], link[i][2], static_cast<int>(i));
        keys.emplace_back(link[i][1], link[i][2], static_cast<int>(i));
    }
    std::sort(keys.begin(), keys.end());
    ReferenceStar r;
    std::vector<std::vector<int>> tet_edges(d);
    for (const auto& [a, b, i] : keys) {
        if (r.edges.empty() || r.edges.back() != std::array<VertexId, 2>{a, b}) {
            r.edges.push_back({a, b});
            r.edge_tets.emplace_back();
        }
        r.edge_tets.back().push_back(i);
        if (tet_edges[i].size() < 3) tet_edges[i].push_back(static_cast<int>(r.edges.size()) - 1);
    }
    r.neighbours.resize(d);
    for (std::size_t i = 0; i < d; ++i) {
        for (int e : tet_edges[i]) {
            for (int j : r.edge_tets[e]) {
                if (j != static_cast<int>(i)) r.neighbours[i].push_back(j);
            }
        }
    }
    std::vector<char> seen(d, 0);
    for (std::size_t root = 0; root < d; ++root) {
        if (seen[root]) continue;
        seen[root] = 1;
        std::size_t head = r.order.size();
        r.order.push_back(static_cast<int>(root));
        while (head < r.order.size()) {
            for (int j : r.neighbours[r.order[head++]]) {
                if (!seen[j]) {
                    seen[j] = 1;
                    r.order.push_back(j);
                }
            }
        }
    }
    for (const auto& l : link) r.link_vertices.insert(r.link_vertices.end(), l.begin(), l.end());
    std::sort(r.link_vertices.begin(), r.link_vertices.end());
    r.link_vertices.erase(std::unique(r.link_vertices.begin(), r.link_vertices.end()), r.link_vertices.end());
    return r;
}

ReplayState state_of(const std::vector<Tet>& tets, VertexId vertices) {
    ReplayState s;
    s.vertex_width = 3;
    s.vertex_values.assign(static_cast<std::size_t>(vertices) * 3, 0.0);
    s.level_tets = {static_cast<TetId>(tets.size())};
    set_level_tets(s, tets);
    ensure_incidence(s);
    return s;
}

void check_star(const ReplayState& state, VertexId u, Star& star) {
    analyse_star(state, u, star);
    const ReferenceStar r = reference_star(state.tets, u);
    CHECK(star.link_vertices == r.link_vertices);
    REQUIRE(star.edges == r.edges);
    for (std::size_t e = 0; e < r.edges.size(); ++e) {
        const std::vector<int> got(star.edge_tets.begin() + star.edge_begin[e], star.edge_tets.begin() + star.edge_begin[e + 1]);
        CHECK(got == r.edge_tets[e]);
    }
    REQUIRE(star.neighbour_begin.size() == r.neighbours.size() + 1);
    for (std::size_t i = 0; i < r.neighbours.size(); ++i) {
        const std::vector<int> got(star.neighbours.begin() + star.neighbour_begin[i], star.neighbours.begin() + star.neighbour_begin[i + 1]);
        CHECK(got == r.neighbours[i]);
    }
    CHECK(star.order == r.order);
}

// A block of n^3 cubes, six tets each around the cube's diagonal.
std::vector<Tet> cube_block(int n, VertexId& vertices) {
    const auto id = [n](int x, int y, int z) { return static_cast<VertexId>((z * (n + 1) + y) * (n + 1) + x); };
    std::vector<Tet> tets;
    for (int z = 0; z < n; ++z) {
        for (int y = 0; y < n; ++y) {
            for (int x = 0; x < n; ++x) {
                const VertexId c[8] = {id(x, y, z),         id(x + 1, y, z),         id(x, y + 1, z),         id(x + 1, y + 1, z),
                                       id(x, y, z + 1),     id(x + 1, y, z + 1),     id(x, y + 1, z + 1),     id(x + 1, y + 1, z + 1)};
                static constexpr int kPaths[6][2] = {{1, 3}, {3, 2}, {2, 6}, {6, 4}, {4, 5}, {5, 1}};
                for (const auto& p : kPaths) tets.push_back({c[0], c[p[0]], c[p[1]], c[7]});
            }
        }
    }
    vertices = id(n, n, n) + 1;
    return tets;
}

}  // namespace

TEST_CASE("the star of every vertex of a valid mesh matches its definition", "[archive][star]") {
    VertexId vertices = 0;
    const std::vector<Tet> tets = cube_block(4, vertices);
    const ReplayState state = state_of(tets, vertices);
    Star star;
    for (VertexId u = 0; u < vertices; ++u) check_star(state, u, star);
}

TEST_CASE("a star with more link vertices than one row holds matches its definition", "[archive][star]") {
    // u = 0 at the centre of a double fan: 100 rim vertices and two apexes, 200 tets.
    std::vector<Tet> tets;
    const int rim = 100;
    for (int i = 0; i < rim; ++i) {
        const VertexId a = 3 + i, b = 3 + (i + 1) % rim;
        tets.push_back({0, a, b, 1});
        tets.push_back({0, b, a, 2});
    }
    const ReplayState state = state_of(tets, 3 + rim);
    Star star;
    check_star(state, 0, star);
    CHECK(star.link_vertices.size() == rim + 2);
    check_star(state, 1, star);  // an apex: 100 link vertices
    check_star(state, 5, star);  // a rim vertex: small again, after the large ones
}

TEST_CASE("a star with a repeated corner matches its definition", "[archive][star]") {
    VertexId vertices = 0;
    std::vector<Tet> tets = cube_block(2, vertices);
    const VertexId u = 13;  // the block's centre
    tets.push_back({u, 0, 0, 1});  // vertex 0 twice: a link corner of u and of 1 repeats
    const ReplayState state = state_of(tets, vertices);
    Star star;
    check_star(state, u, star);
    check_star(state, 1, star);
    check_star(state, 2, star);  // a valid star after the damaged ones
}
