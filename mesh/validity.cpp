#include "mesh/validity.h"

#include "mesh/predicates.h"
#include "mesh/surface_intersections.h"
#include "mesh/topology.h"

#include <algorithm>
#include <cmath>

namespace ptet {

namespace {
void note(ValidityReport& report, std::size_t& counter, const char* what, std::vector<std::int64_t> examples,
          std::size_t count) {
    counter = count;
    if (count == 0) return;
    report.problems.push_back({what, count, std::move(examples)});
}
}  // namespace

ValidityReport check_validity(const TetMesh& mesh, const ValidityOptions& options) {
    ValidityReport report;
    const auto n = static_cast<std::int64_t>(mesh.points.size());
    const auto keep = [&](std::vector<std::int64_t>& ex, std::int64_t id) {
        if (ex.size() < options.examples) ex.push_back(id);
    };

    std::vector<std::int64_t> ex;
    std::size_t count = 0;
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
        for (VertexId v : mesh.tets[t]) {
            if (v < 0 || v >= n) {
                ++count;
                keep(ex, static_cast<std::int64_t>(t));
                break;
            }
        }
    }
    note(report, report.ids_out_of_range, "tets with a vertex id out of range", ex, count);
    // Everything below indexes points through tets: stop here if ids are broken.
    if (count > 0) return report;

    ex.clear();
    count = 0;
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        const auto& p = mesh.points[i];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
            ++count;
            keep(ex, static_cast<std::int64_t>(i));
        }
    }
    note(report, report.non_finite_points, "points with NaN or Inf coordinates", ex, count);
    const bool finite = count == 0;

    if (finite) {
        ex.clear();
        count = 0;
        for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
            const auto& v = mesh.tets[t];
            if (orient3d(mesh.points[v[0]], mesh.points[v[1]], mesh.points[v[2]], mesh.points[v[3]]) <= 0) {
                ++count;
                keep(ex, static_cast<std::int64_t>(t));
            }
        }
        note(report, report.nonpositive_tets, "tets with volume <= 0", ex, count);
    }

    {
        std::vector<std::pair<Tet, TetId>> sorted;
        sorted.reserve(mesh.tets.size());
        for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
            Tet s = mesh.tets[t];
            std::sort(s.begin(), s.end());
            sorted.push_back({s, static_cast<TetId>(t)});
        }
        std::sort(sorted.begin(), sorted.end());
        ex.clear();
        count = 0;
        for (std::size_t i = 1; i < sorted.size(); ++i) {
            if (sorted[i].first == sorted[i - 1].first) {
                ++count;
                keep(ex, sorted[i].second);
            }
        }
        note(report, report.duplicate_tets, "duplicate tets (same four vertices)", ex, count);
    }

    const FaceAdjacency adjacency = face_adjacency(mesh.tets);
    ex.clear();
    for (std::size_t t = 0; t < mesh.tets.size() && ex.size() < options.examples; ++t) {
        for (TetId nb : adjacency.neighbor[t]) {
            if (nb == kNonManifoldFace) {
                keep(ex, static_cast<std::int64_t>(t));
                break;
            }
        }
    }
    note(report, report.nonmanifold_faces, "faces shared by more than two tets (tet ids)", ex,
         adjacency.nonmanifold_faces);

    {
        std::vector<char> used(mesh.points.size(), 0);
        for (const auto& t : mesh.tets)
            for (VertexId v : t) used[v] = 1;
        ex.clear();
        count = 0;
        for (std::size_t i = 0; i < used.size(); ++i) {
            if (!used[i]) {
                ++count;
                keep(ex, static_cast<std::int64_t>(i));
            }
        }
        note(report, report.unused_vertices, "vertices no tet uses", ex, count);
    }

    if (!mesh.triangles.empty()) {
        // A tagged triangle names the face of a tet (a boundary patch, or an interface): a tet
        // around its first corner holds the other two.
        const VertexTets around = vertex_tets(mesh.tets, mesh.points.size());
        ex.clear();
        count = 0;
        for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
            const Triangle& c = mesh.triangles.corners[i];
            const bool in_range = std::all_of(c.begin(), c.end(), [&](VertexId v) { return v >= 0 && v < n; });
            const bool face = in_range && c[0] != c[1] && c[1] != c[2] && c[0] != c[2] && is_tet_face(mesh.tets, around, c);
            if (!face) {
                ++count;
                keep(ex, static_cast<std::int64_t>(i));
            }
        }
        note(report, report.stray_triangles, "tagged triangles that are no face of a tet", ex, count);
    }

    const auto faces = boundary_faces(mesh.tets, adjacency);
    report.boundary_faces = faces.size();
    if (options.check_self_intersections && finite) {
        std::vector<Triangle> triangles;
        triangles.reserve(faces.size());
        for (const auto& f : faces) triangles.push_back(f.corners);
        const auto found = find_surface_intersections(mesh.points, triangles);
        const auto& hits = found.crossings;
        report.boundary_seam_contacts = found.seam_contacts;
        ex.clear();
        for (const auto& h : hits) keep(ex, static_cast<std::int64_t>(h.first));
        note(report, report.boundary_self_intersections,
             "pairs of boundary triangles that intersect (first triangle of each pair)", ex, hits.size());
    }
    return report;
}

}  // namespace ptet
