#pragma once
// The mesh as the simplifier changes it: tets with alive flags, vertex -> tets lists, the
// boundary triangles with vertex -> triangle lists, the boundary creases, and the kind of every
// vertex (vertex_kinds.h). Ids are input ids throughout; nothing is ever renumbered, so a
// collapse only renames one vertex in the tets and triangles around it.
//
// With regions (SimplifyOptions::regions), a face between tets of two regions is a boundary
// triangle too, an interface: the static and dynamic tests then keep it as they keep the
// domain's boundary. Which regions a triangle lies between never changes: a collapse only
// renames corners, and when a tet vanishes the tets on its two sides meet in its place, with
// the regions its two faces had faced.
//
// A tagged triangle inside a region that does not divide it (its two sides are one piece) is a
// boundary triangle too, a baffle: an interface with the same region on both sides. The tests
// keep it as an interface, and the link condition holds in the baffles as a surface
// (link_condition.h); an edge of a baffle in no other triangle, its free border, is a crease.
#include "mesh/tet_mesh.h"
#include "mesh/topology.h"
#include "simplify/packed_list.h"
#include "simplify/vertex_kinds.h"

#include <cstdint>
#include <vector>

namespace ptet {

using TriangleId = std::int32_t;

struct WorkingMesh {
    std::vector<Vec3> points;  // current positions (midpoint placement moves kept vertices)
    std::vector<Tet> tets;     // current corners; orientation is kept by renaming in place
    std::vector<char> tet_alive;
    std::vector<float> tet_relative_volume;  // kept current for the deformed-tet threshold
    std::vector<PackedList<TetId>> vertex_tets;
    std::vector<char> vertex_alive;
    std::int64_t alive_tets = 0;
    std::int64_t alive_vertices = 0;

    // Boundary triangles, outward oriented (corner order of the tet face, topology.h).
    std::vector<Triangle> triangles;
    std::vector<char> triangle_alive;
    std::vector<PackedList<TriangleId>> vertex_triangles;  // empty for interior vertices

    // Each tet's region; empty when the mesh is one region. Then also, per triangle, the region
    // it faces out of and, for an interface, the one across it (oriented out of the lower one).
    std::vector<std::int32_t> tet_region;
    struct TriangleSides {
        std::int32_t inside = 0, across = 0;
        bool interface = false;
        bool baffle() const { return interface && inside == across; }
    };
    std::vector<TriangleSides> triangle_sides;
    bool has_regions() const { return !tet_region.empty(); }
    bool is_baffle(TriangleId t) const { return has_regions() && triangle_sides[static_cast<std::size_t>(t)].baffle(); }

    // Per boundary triangle, its patch: 0 for none, else 1 + the rank of its tag among the tags
    // of the input's tagged triangles (TetMesh::triangles) on the boundary; empty without them.
    // A border between two patches is a crease (find_creases), so no collapse moves it off its
    // line and every level keeps each patch's shape.
    std::vector<std::int32_t> triangle_patch;
    bool has_patches() const { return !triangle_patch.empty(); }

    // Neighbours along boundary crease (feature) edges; empty for most vertices.
    std::vector<PackedList<VertexId>> crease_neighbors;
    std::vector<VertexKind> kind;

    // Tagged triangles inside the domain (derive_working_mesh with patches). Where they cut a
    // region into pieces, each piece is a region of its own (tet_region), so that they are
    // interfaces (inner_interfaces counts those triangles); the others, one piece on both sides,
    // are baffles (baffle_triangles counts them). Without regions of its own, a mesh with
    // baffles is one region 0.
    std::size_t inner_interfaces = 0;
    std::size_t baffle_triangles = 0;

    // Found while building; the simplifier refuses such an input.
    std::size_t nonmanifold_faces = 0;  // faces in more than two tets
    std::size_t duplicate_tets = 0;     // pairs of tets on the same four vertices

    bool on_boundary(VertexId v) const { return !vertex_triangles[v].empty(); }
    void update_relative_volume(TetId t);
    bool is_boundary_edge(VertexId a, VertexId b) const;
    bool is_crease_edge(VertexId a, VertexId b) const;
};

// Builds the working state, the mesh's tagged triangles as its patches. Precondition: the mesh
// is valid (no face in more than two tets).
WorkingMesh make_working_mesh(const TetMesh& mesh, double feature_angle_deg);
// The same, taking over the mesh's points and tets instead of copying them.
WorkingMesh make_working_mesh(std::vector<Vec3> points, std::vector<Tet> tets, double feature_angle_deg);
// The same in two steps, so that other state can be built from the points and tets meanwhile:
// they are taken over, then everything else is derived from them, which only reads them.
// `regions`: each tet's region, or empty for one region. `patches`: tagged triangles in the
// same vertex ids, the boundary patches to keep, and the inner tagged faces to hold (none:
// empty).
WorkingMesh adopt_points_and_tets(std::vector<Vec3> points, std::vector<Tet> tets, std::vector<std::int32_t> regions = {});
void derive_working_mesh(WorkingMesh& w, double feature_angle_deg, const TaggedTriangles& patches = {});

// How derive_working_mesh keeps the mesh's tagged triangles inside the domain that are no face
// between two of `regions` (each tet's region, or empty for one): as interfaces between the
// pieces they cut a region into, or as baffles.
struct InnerSurfaces {
    std::size_t interfaces = 0, baffles = 0;
};
// The same as derive_working_mesh finds them, from the mesh's own face adjacency and vertex ->
// tets lists (ptet info has both).
InnerSurfaces classify_inner_surfaces(const TetMesh& mesh, const std::vector<std::int32_t>& regions, const FaceAdjacency& adjacency,
                                      const VertexTets& vertex_tets);

}  // namespace ptet
