#include "simplify/working_mesh.h"

#include "common/sort4.h"
#include "mesh/geometry.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace ptet {

bool WorkingMesh::is_boundary_edge(VertexId a, VertexId b) const {
    for (TriangleId t : vertex_triangles[a]) {
        const Triangle& c = triangles[t];
        if (c[0] == b || c[1] == b || c[2] == b) return true;
    }
    return false;
}

void WorkingMesh::update_relative_volume(TetId t) {
    const Tet& c = tets[t];
    tet_relative_volume[t] = static_cast<float>(relative_volume(points[c[0]], points[c[1]], points[c[2]], points[c[3]]));
}

bool WorkingMesh::is_crease_edge(VertexId a, VertexId b) const {
    const auto& n = crease_neighbors[a];
    return std::find(n.begin(), n.end(), b) != n.end();
}

namespace {

// A face as seen from its smallest corner x: the other two corners packed into one key, high
// word first, and one tet holding it with the corner the face is opposite to.
struct LocalFace {
    std::uint64_t others;
    TetId tet;
    int face;
    bool operator<(const LocalFace& o) const { return others < o.others; }
};

std::uint64_t pack(VertexId hi, VertexId lo) {
    return static_cast<std::uint64_t>(static_cast<std::uint32_t>(hi)) << 32 | static_cast<std::uint32_t>(lo);
}

// The face's corners, sorted.
Triangle face_of(VertexId x, const LocalFace& f) {
    return {x, static_cast<VertexId>(f.others >> 32), static_cast<VertexId>(f.others & 0xffffffffu)};
}

// Whether a face is one of the inner tagged faces (sorted): only a face whose three corners all
// lie on them is looked for, so that the mesh's other faces cost no search.
class InnerFaces {
public:
    InnerFaces(const std::vector<Triangle>& sorted, std::size_t vertices) : sorted_(sorted), on_(sorted.empty() ? 0 : vertices, 0) {
        for (const Triangle& c : sorted)
            for (VertexId v : c) on_[static_cast<std::size_t>(v)] = 1;
    }
    bool operator()(const Triangle& sorted_corners) const {
        if (sorted_.empty()) return false;
        for (VertexId v : sorted_corners)
            if (!on_[static_cast<std::size_t>(v)]) return false;
        return std::binary_search(sorted_.begin(), sorted_.end(), sorted_corners);
    }
    bool operator()(VertexId x, const LocalFace& f) const {
        return !sorted_.empty() && on_[static_cast<std::size_t>(x)] && (*this)(face_of(x, f));
    }

private:
    const std::vector<Triangle>& sorted_;
    std::vector<char> on_;
};

// Every face of the mesh once, with the tets holding it: visit(x, first, last) for the faces of
// smallest corner x, [first, last) their LocalFaces in as many tets as hold that face. Each
// face is looked at from its smallest vertex, among the faces of that vertex's tets that it is
// the smallest vertex of: small sorts per vertex, cheaper in time and memory than sorting all
// faces of a big mesh; within one vertex's list the other two corners are all a face needs to be
// compared by.
template <class Visit>
void for_each_face(const WorkingMesh& w, Visit visit) {
    std::vector<LocalFace> faces;
    for (VertexId x = 0; x < static_cast<VertexId>(w.vertex_tets.size()); ++x) {
        faces.clear();
        for (TetId t : w.vertex_tets[x]) {
            const Tet& tet = w.tets[t];
            // Corners sorted by id, each packed with its position.
            std::uint64_t k[4];
            for (int i = 0; i < 4; ++i) k[i] = static_cast<std::uint64_t>(static_cast<std::uint32_t>(tet[i])) << 2 | i;
            sort4(k);
            const auto id = [&k](int i) { return static_cast<VertexId>(k[i] >> 2); };
            const auto at = [&k](int i) { return static_cast<int>(k[i] & 3); };
            if (id(0) == x) {
                // The three faces holding x, each opposite one of the other corners.
                faces.push_back({pack(id(2), id(3)), t, at(1)});
                faces.push_back({pack(id(1), id(3)), t, at(2)});
                faces.push_back({pack(id(1), id(2)), t, at(3)});
            } else if (id(1) == x) {
                faces.push_back({pack(id(2), id(3)), t, at(0)});  // the face without the smallest
            }
        }
        std::sort(faces.begin(), faces.end());
        for (std::size_t i = 0; i < faces.size();) {
            std::size_t j = i + 1;
            while (j < faces.size() && faces[j].others == faces[i].others) ++j;
            visit(x, faces.data() + i, faces.data() + j);
            i = j;
        }
    }
}

// Boundary faces (faces of one tet) and, with regions, interfaces (faces of two tets of
// different regions) and baffles (the `inner` faces between tets of one region), as outward
// triangles.
void find_boundary(WorkingMesh& w, const std::vector<Triangle>& inner) {
    const InnerFaces is_inner(inner, w.vertex_tets.size());
    const auto add_triangle = [&](const LocalFace& from, WorkingMesh::TriangleSides sides) {
        const Tet& tet = w.tets[from.tet];
        const int f = from.face;
        const auto id = static_cast<TriangleId>(w.triangles.size());
        w.triangles.push_back({tet[kTetFaceCorners[f][0]], tet[kTetFaceCorners[f][1]], tet[kTetFaceCorners[f][2]]});
        for (VertexId v : w.triangles.back()) w.vertex_triangles[v].push_back(id);
        if (w.has_regions()) w.triangle_sides.push_back(sides);
    };
    for_each_face(w, [&](VertexId x, const LocalFace* first, const LocalFace* last) {
        const auto count = last - first;
        if (count > 2) ++w.nonmanifold_faces;
        if (count == 2) {
            // Two tets on one face are the same tet if their fourth corners agree.
            const auto fourth = [&](const LocalFace& f) { return w.tets[f.tet][f.face]; };
            if (fourth(first[0]) == fourth(first[1])) ++w.duplicate_tets;
            if (w.has_regions()) {
                const std::int32_t r0 = w.tet_region[first[0].tet], r1 = w.tet_region[first[1].tet];
                if (r0 != r1) {
                    add_triangle(r0 < r1 ? first[0] : first[1], {std::min(r0, r1), std::max(r0, r1), true});
                } else if (is_inner(x, first[0])) {
                    add_triangle(first[0], {r0, r0, true});
                    ++w.baffle_triangles;
                }
            }
        }
        if (count == 1) add_triangle(first[0], {w.has_regions() ? w.tet_region[first[0].tet] : 0, 0, false});
    });
    w.triangle_alive.assign(w.triangles.size(), 1);
}

// The vertex -> tets lists, each reserved to its size.
void fill_vertex_tets(WorkingMesh& w) {
    const std::size_t n = w.points.size();
    w.vertex_tets.resize(n);
    std::vector<std::uint32_t> counts(n, 0);
    for (const Tet& t : w.tets)
        for (VertexId v : t) ++counts[v];
    for (std::size_t v = 0; v < n; ++v) w.vertex_tets[v].reserve(counts[v]);
    for (std::size_t t = 0; t < w.tets.size(); ++t)
        for (VertexId v : w.tets[t]) w.vertex_tets[v].push_back(static_cast<TetId>(t));
}

// A baffle's triangles face out of whichever of their two tets came first; turned so that each
// sheet of them faces one way (each edge between two of them run in opposite directions), as
// an interface faces out of its lower region, so that the feature angle between two of them
// (find_creases) and the volume a collapse sweeps across them (costs.h) mean what they do for
// the boundary. A sheet that cannot be oriented (a Möbius strip) keeps a seam.
void orient_baffles(WorkingMesh& w) {
    if (w.baffle_triangles == 0) return;
    std::vector<char> done(w.triangles.size(), 0);
    std::vector<TriangleId> queue;
    for (std::size_t start = 0; start < w.triangles.size(); ++start) {
        if (done[start] || !w.is_baffle(static_cast<TriangleId>(start))) continue;
        done[start] = 1;
        queue.assign(1, static_cast<TriangleId>(start));
        while (!queue.empty()) {
            const TriangleId t = queue.back();
            queue.pop_back();
            for (int k = 0; k < 3; ++k) {
                const VertexId u = w.triangles[t][k], v = w.triangles[t][(k + 1) % 3];
                for (TriangleId o : w.vertex_triangles[u]) {
                    if (done[o] || !w.is_baffle(o)) continue;
                    Triangle& c = w.triangles[o];
                    const int at = c[0] == u ? 0 : c[1] == u ? 1 : 2;
                    if (c[(at + 2) % 3] != v && c[(at + 1) % 3] != v) continue;  // no edge uv
                    if (c[(at + 1) % 3] == v) std::swap(c[1], c[2]);             // runs u -> v too
                    done[o] = 1;
                    queue.push_back(o);
                }
            }
        }
    }
}

// The tagged triangles that are faces of two tets, corners sorted, sorted and each once: the
// surfaces inside the domain the input names (a baffle, the wall between two volume groups).
// tets_on(c) counts the tets of face c.
template <class TetsOn>
std::vector<Triangle> faces_of_two_tets(const TaggedTriangles& patches, TetsOn tets_on) {
    std::vector<Triangle> inner;
    for (Triangle c : patches.corners) {
        if (tets_on(c) != 2) continue;
        std::sort(c.begin(), c.end());
        inner.push_back(c);
    }
    std::sort(inner.begin(), inner.end());
    inner.erase(std::unique(inner.begin(), inner.end()), inner.end());
    return inner;
}

std::vector<Triangle> inner_tagged_faces(const WorkingMesh& w, const TaggedTriangles& patches) {
    return faces_of_two_tets(patches, [&](const Triangle& c) {
        return tets_on_face(w.tets, w.vertex_tets[c[0]].begin(), w.vertex_tets[c[0]].end(), c);
    });
}

// A union-find of the tets: `each_face(visit)` calls visit(a, b, inner) once for every face of
// exactly two tets a and b of one region, and every such face joins its tets unless it is an
// inner tagged face (`inner`). Those are then counted by whether their two tets ended in one
// piece (a baffle) or in two (an interface).
class TetPieces {
public:
    template <class EachFace>
    TetPieces(std::size_t tet_count, EachFace each_face) : parent_(tet_count) {
        for (std::size_t t = 0; t < tet_count; ++t) parent_[t] = static_cast<TetId>(t);
        std::vector<std::array<TetId, 2>> sides;  // the two tets of each inner tagged face
        each_face([&](TetId a, TetId b, bool inner) {
            if (inner) return sides.push_back({a, b});
            const TetId ra = root(a), rb = root(b);
            if (ra != rb) parent_[std::max(ra, rb)] = std::min(ra, rb);
        });
        for (const auto& side : sides) ++(root(side[0]) != root(side[1]) ? found_.interfaces : found_.baffles);
    }
    const InnerSurfaces& found() const { return found_; }
    // Piece ids numbered in the order of their first tets (a root is its piece's first tet).
    std::vector<std::int32_t> piece_ids() {
        std::vector<std::int32_t> piece(parent_.size());
        std::int32_t pieces = 0;
        for (std::size_t t = 0; t < piece.size(); ++t) {
            const TetId r = root(static_cast<TetId>(t));
            piece[t] = r == static_cast<TetId>(t) ? pieces++ : piece[static_cast<std::size_t>(r)];
        }
        return piece;
    }

private:
    TetId root(TetId t) {
        while (parent_[t] != t) t = parent_[t] = parent_[parent_[t]];  // path halving
        return t;
    }
    std::vector<TetId> parent_;
    InnerSurfaces found_;
};

// The pieces the tagged surfaces inside the domain cut it into, made regions of their own
// (within each region, if the mesh has them), so that where such a surface divides the domain it
// is an interface, kept and simplified as the boundary is. The tets are joined across every face
// of two tets that is no inner tagged face and no face between regions; if no inner tagged face
// then lies between two pieces, the regions stay as they were. The faces with one piece on both
// sides are baffles (find_boundary); a mesh without regions that has any is made one region.
InnerSurfaces separate_by_inner_faces(WorkingMesh& w, const std::vector<Triangle>& inner) {
    if (inner.empty()) return {};
    const InnerFaces is_inner(inner, w.vertex_tets.size());
    TetPieces pieces(w.tets.size(), [&](auto visit) {
        for_each_face(w, [&](VertexId x, const LocalFace* first, const LocalFace* last) {
            if (last - first != 2) return;
            const TetId a = first[0].tet, b = first[1].tet;
            if (w.has_regions() && w.tet_region[a] != w.tet_region[b]) return;
            visit(a, b, is_inner(x, first[0]));
        });
    });
    const InnerSurfaces found = pieces.found();
    if (found.interfaces == 0) {
        if (!w.has_regions() && found.baffles > 0) w.tet_region.assign(w.tets.size(), 0);
        return found;
    }
    w.tet_region = pieces.piece_ids();
    return found;
}

Vec3 unit_normal(const WorkingMesh& w, TriangleId t) {
    const Triangle& c = w.triangles[t];
    const Vec3 n = triangle_normal(w.points[c[0]], w.points[c[1]], w.points[c[2]]);
    const double len = norm(n);
    return len > 0 ? (1.0 / len) * n : n;
}

// Crease edges: boundary edges whose two triangles' normals differ by more than the feature
// angle or whose two triangles lie in different patches, and junctions: edges where interfaces
// meet each other or the boundary (three or more triangles, one of them an interface), which
// bound each sheet as a crease bounds a face, and a baffle's free border (an edge of a baffle in
// no other triangle). Where the boundary alone is not a 2-manifold (an edge in one triangle, or
// in more than two) both ends become corners.
void find_creases(WorkingMesh& w, double feature_angle_deg, std::vector<char>& nonmanifold) {
    const double cos_limit = std::cos(feature_angle_deg * M_PI / 180.0);
    std::vector<TriangleId> others;
    for (std::size_t i = 0; i < w.triangles.size(); ++i) {
        const Triangle& c = w.triangles[i];
        for (int k = 0; k < 3; ++k) {
            const VertexId u = c[k], v = c[(k + 1) % 3];
            others.clear();
            for (TriangleId j : w.vertex_triangles[u]) {
                const Triangle& d = w.triangles[j];
                if (j != static_cast<TriangleId>(i) && (d[0] == v || d[1] == v || d[2] == v)) others.push_back(j);
            }
            if (others.empty() && w.is_baffle(static_cast<TriangleId>(i))) {  // a free border
                w.crease_neighbors[u].push_back(v);
                w.crease_neighbors[v].push_back(u);
                continue;
            }
            if (others.size() != 1) {
                const auto interface = [&](TriangleId t) { return w.has_regions() && w.triangle_sides[t].interface; };
                const bool junction = others.size() >= 2 && (interface(static_cast<TriangleId>(i)) ||
                                                             std::any_of(others.begin(), others.end(), interface));
                if (!junction) {
                    nonmanifold[u] = nonmanifold[v] = 1;
                } else if (*std::min_element(others.begin(), others.end()) > static_cast<TriangleId>(i)) {  // each edge once
                    w.crease_neighbors[u].push_back(v);
                    w.crease_neighbors[v].push_back(u);
                }
                continue;
            }
            if (others[0] < static_cast<TriangleId>(i)) continue;  // each edge once
            const bool patch_border = w.has_patches() && w.triangle_patch[i] != w.triangle_patch[static_cast<std::size_t>(others[0])];
            if (patch_border || dot(unit_normal(w, static_cast<TriangleId>(i)), unit_normal(w, others[0])) < cos_limit) {
                w.crease_neighbors[u].push_back(v);
                w.crease_neighbors[v].push_back(u);
            }
        }
    }
}

// Each boundary triangle's patch (WorkingMesh::triangle_patch) from the tagged triangles on the
// same three vertices; none if no tagged triangle lies on the boundary.
void find_patches(WorkingMesh& w, const TaggedTriangles& patches) {
    if (patches.empty()) return;
    std::vector<std::int32_t> tags = patches.tags;
    std::sort(tags.begin(), tags.end());
    tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
    struct Face {
        Triangle sorted;
        std::int32_t patch;
        bool operator<(const Face& o) const { return sorted < o.sorted; }
    };
    const auto sorted = [](Triangle t) {
        std::sort(t.begin(), t.end());
        return t;
    };
    std::vector<Face> faces(patches.size());
    for (std::size_t i = 0; i < faces.size(); ++i) {
        const auto rank = std::lower_bound(tags.begin(), tags.end(), patches.tags[i]) - tags.begin();
        faces[i] = {sorted(patches.corners[i]), static_cast<std::int32_t>(rank) + 1};
    }
    std::stable_sort(faces.begin(), faces.end());  // a face tagged twice: its first tag
    std::vector<std::int32_t> patch(w.triangles.size(), 0);
    bool any = false;
    for (std::size_t t = 0; t < w.triangles.size(); ++t) {
        const Face key{sorted(w.triangles[t]), 0};
        const auto it = std::lower_bound(faces.begin(), faces.end(), key);
        if (it != faces.end() && it->sorted == key.sorted) patch[t] = it->patch, any = true;
    }
    if (any) w.triangle_patch = std::move(patch);
}

// A boundary vertex is only "surface" or "crease" if its boundary triangles form one disk:
// as many triangles as boundary edges around it, all edges used twice (closed fan).
bool boundary_is_disk_at(const WorkingMesh& w, VertexId v) {
    std::vector<VertexId> ends;
    for (TriangleId t : w.vertex_triangles[v]) {
        for (VertexId x : w.triangles[t]) {
            if (x != v) ends.push_back(x);
        }
    }
    std::sort(ends.begin(), ends.end());
    for (std::size_t i = 0; i < ends.size(); i += 2) {
        if (i + 1 >= ends.size() || ends[i] != ends[i + 1]) return false;
        if (i + 2 < ends.size() && ends[i + 2] == ends[i]) return false;
    }
    // One fan, not several touching at v: walk it.
    const std::size_t n = w.vertex_triangles[v].size();
    std::vector<char> seen(n, 0);
    std::size_t reached = 1;
    seen[0] = 1;
    for (bool grew = true; grew;) {
        grew = false;
        for (std::size_t i = 0; i < n; ++i) {
            if (seen[i]) continue;
            const Triangle& a = w.triangles[w.vertex_triangles[v][i]];
            for (std::size_t j = 0; j < n && !seen[i]; ++j) {
                if (!seen[j]) continue;
                const Triangle& b = w.triangles[w.vertex_triangles[v][j]];
                int common = 0;
                for (VertexId x : a) common += (x == b[0] || x == b[1] || x == b[2]);
                if (common >= 2) {
                    seen[i] = 1;
                    ++reached;
                    grew = true;
                }
            }
        }
    }
    return reached == n;
}

// With regions, a boundary vertex is only "surface" or "crease" if its triangles form one disk
// (boundary_is_disk_at) or, where v is on a junction (find_creases: an edge of v in three or
// more triangles) or a baffle's free border (an edge in one), if the sheets meeting there are
// fans that all run from the one such edge through v to the other: exactly two such edges, in
// as many triangles each, every other edge of v in two, and every triangle of v on such a fan.
bool boundary_is_disk_or_fans_at(const WorkingMesh& w, VertexId v) {
    const auto& triangles = w.vertex_triangles[v];
    const auto other_two = [&](TriangleId t, VertexId out[2]) {
        int k = 0;
        for (VertexId x : w.triangles[t])
            if (x != v) out[k++] = x;
    };
    std::vector<std::pair<VertexId, int>> uses;  // each edge (v, x): the triangles holding it
    for (TriangleId t : triangles) {
        VertexId ends[2];
        other_two(t, ends);
        for (VertexId x : ends) {
            auto it = std::find_if(uses.begin(), uses.end(), [&](const auto& u) { return u.first == x; });
            if (it == uses.end()) uses.push_back({x, 1});
            else ++it->second;
        }
    }
    std::vector<std::pair<VertexId, int>> junctions;  // the edges in one, or three or more, triangles
    for (const auto& use : uses) {
        if (use.second != 2) junctions.push_back(use);
    }
    if (junctions.empty()) return boundary_is_disk_at(w, v);
    if (junctions.size() != 2 || junctions[0].second != junctions[1].second) return false;
    const VertexId junction[2] = {junctions[0].first, junctions[1].first};
    // Walk each fan from the first junction edge; it must end on the second.
    std::vector<char> seen(triangles.size(), 0);
    std::size_t reached = 0;
    for (std::size_t start = 0; start < triangles.size(); ++start) {
        VertexId ends[2];
        other_two(triangles[start], ends);
        if (seen[start] || (ends[0] != junction[0] && ends[1] != junction[0])) continue;
        std::size_t at = start;
        VertexId entered = junction[0];
        for (;;) {
            seen[at] = 1;
            ++reached;
            other_two(triangles[at], ends);
            const VertexId leave = ends[0] == entered ? ends[1] : ends[0];
            if (leave == junction[1]) break;
            if (leave == junction[0]) return false;
            std::size_t next = triangles.size();
            for (std::size_t j = 0; j < triangles.size() && next == triangles.size(); ++j) {
                VertexId e[2];
                other_two(triangles[j], e);
                if (j != at && (e[0] == leave || e[1] == leave)) next = j;
            }
            if (next == triangles.size() || seen[next]) return false;
            at = next;
            entered = leave;
        }
    }
    return reached == triangles.size();
}

// Whether the crease line through v (its two crease neighbours) turns there by more than the
// feature angle: the corner of a patch's border or a baffle's on a flat face, which a crease
// vertex, sliding along the line, would cut off.
bool crease_turns_at(const WorkingMesh& w, VertexId v, double feature_angle_deg) {
    const auto& n = w.crease_neighbors[v];
    const Vec3 in = w.points[v] - w.points[n[0]], out = w.points[n[1]] - w.points[v];
    const double lengths = norm(in) * norm(out);
    return lengths > 0 && dot(in, out) < std::cos(feature_angle_deg * M_PI / 180.0) * lengths;
}

}  // namespace

InnerSurfaces classify_inner_surfaces(const TetMesh& mesh, const std::vector<std::int32_t>& regions, const FaceAdjacency& adjacency,
                                      const VertexTets& vertex_tets) {
    const std::vector<Triangle> inner =
        faces_of_two_tets(mesh.triangles, [&](const Triangle& c) { return tets_on_face(mesh.tets, vertex_tets, c); });
    if (inner.empty()) return {};
    const InnerFaces is_inner(inner, mesh.points.size());
    // The same faces as the working mesh's walk: each face of two tets once, from its lower tet.
    TetPieces pieces(mesh.tets.size(), [&](auto visit) {
        for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
            for (int f = 0; f < 4; ++f) {
                const TetId n = adjacency.neighbor[t][f];
                if (n < 0 || n < static_cast<TetId>(t)) continue;  // no face of two, or seen from n
                const auto a = static_cast<TetId>(t);
                if (!regions.empty() && regions[t] != regions[static_cast<std::size_t>(n)]) continue;
                const Tet& tet = mesh.tets[t];
                Triangle c{tet[kTetFaceCorners[f][0]], tet[kTetFaceCorners[f][1]], tet[kTetFaceCorners[f][2]]};
                std::sort(c.begin(), c.end());
                visit(a, n, is_inner(c));
            }
        }
    });
    return pieces.found();
}

WorkingMesh make_working_mesh(const TetMesh& mesh, double feature_angle_deg) {
    WorkingMesh w = adopt_points_and_tets(mesh.points, mesh.tets);
    derive_working_mesh(w, feature_angle_deg, mesh.triangles);
    return w;
}

WorkingMesh make_working_mesh(std::vector<Vec3> points, std::vector<Tet> tets, double feature_angle_deg) {
    WorkingMesh w = adopt_points_and_tets(std::move(points), std::move(tets));
    derive_working_mesh(w, feature_angle_deg);
    return w;
}

WorkingMesh adopt_points_and_tets(std::vector<Vec3> points, std::vector<Tet> tets, std::vector<std::int32_t> regions) {
    WorkingMesh w;
    w.points = std::move(points);
    w.tets = std::move(tets);
    w.tet_region = std::move(regions);
    return w;
}

void derive_working_mesh(WorkingMesh& w, double feature_angle_deg, const TaggedTriangles& patches) {
    const std::size_t n = w.points.size();
    const std::size_t tet_count = w.tets.size();
    w.tet_alive.assign(tet_count, 1);
    w.tet_relative_volume.resize(tet_count);
    for (std::size_t t = 0; t < tet_count; ++t) w.update_relative_volume(static_cast<TetId>(t));
    w.alive_tets = static_cast<std::int64_t>(tet_count);
    fill_vertex_tets(w);
    w.vertex_alive.assign(n, 0);
    for (std::size_t v = 0; v < n; ++v) {
        w.vertex_alive[v] = !w.vertex_tets[v].empty();
        w.alive_vertices += w.vertex_alive[v];
    }

    const std::vector<Triangle> inner = inner_tagged_faces(w, patches);
    w.inner_interfaces = separate_by_inner_faces(w, inner).interfaces;
    w.vertex_triangles.resize(n);
    find_boundary(w, inner);
    orient_baffles(w);
    find_patches(w, patches);
    w.crease_neighbors.resize(n);
    std::vector<char> nonmanifold(n, 0);
    find_creases(w, feature_angle_deg, nonmanifold);

    w.kind.assign(n, VertexKind::interior);
    for (std::size_t v = 0; v < n; ++v) {
        if (w.vertex_triangles[v].empty()) continue;
        const std::size_t creases = w.crease_neighbors[v].size();
        if (creases == 0) {
            w.kind[v] = VertexKind::surface;
        } else if (creases == 2) {
            w.kind[v] = crease_turns_at(w, static_cast<VertexId>(v), feature_angle_deg) ? VertexKind::corner : VertexKind::crease;
        } else {
            w.kind[v] = VertexKind::corner;
        }
        const auto vertex = static_cast<VertexId>(v);
        const bool shaped = w.has_regions() ? boundary_is_disk_or_fans_at(w, vertex) : boundary_is_disk_at(w, vertex);
        if (nonmanifold[v] || !shaped) w.kind[v] = VertexKind::corner;
    }
}

}  // namespace ptet
