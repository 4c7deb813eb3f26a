#include "quality/compare.h"

#include "common/error.h"
#include "common/json_text.h"
#include "common/reused_thread.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"
#include "mesh/predicates.h"
#include "mesh/region_tags.h"
#include "mesh/surface_intersections.h"
#include "quality/locate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <sstream>
#include <thread>

namespace ptet {

namespace {

using quality::Location;
using quality::SurfaceLocator;
using quality::SurfacePoint;
using quality::TetLocator;

// Runs body(begin, end) over [0, n) split into one contiguous block per thread.
template <class Body>
void parallel_blocks(std::size_t n, unsigned threads, Body&& body) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    // Small inputs are not worth a thread.
    const std::size_t useful = std::max<std::size_t>(1, n / 4096);
    threads = static_cast<unsigned>(std::min<std::size_t>(threads, useful));
    if (threads <= 1) {
        body(std::size_t{0}, n);
        return;
    }
    // Block 0 here, the others on threads of their own (or here too when none is to be had);
    // what any block throws comes out of this call once all are done.
    std::vector<OtherThreadTask> others;
    const std::size_t block = (n + threads - 1) / threads;
    for (unsigned t = 1; t < threads; ++t) {
        const std::size_t b = std::min(n, t * block), e = std::min(n, b + block);
        try {
            others.push_back(run_on_other_thread([&body, b, e] { body(b, e); }));
        } catch (const std::system_error&) {
            body(b, e);
        }
    }
    body(std::size_t{0}, std::min(n, block));
    for (auto& other : others) other.get();
}

bool finite(const Vec3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

std::vector<Triangle> triangles_of(const std::vector<BoundaryFace>& faces) {
    std::vector<Triangle> triangles;
    triangles.reserve(faces.size());
    for (const auto& f : faces) triangles.push_back(f.corners);
    return triangles;
}

// Largest distance from the flagged vertices of `points` to the surface behind `locator`.
double one_sided_hausdorff(const std::vector<Vec3>& points, const std::vector<char>& flags,
                           const SurfaceLocator& locator, unsigned threads) {
    if (locator.empty()) return std::numeric_limits<double>::infinity();
    std::vector<VertexId> samples;
    for (std::size_t v = 0; v < flags.size(); ++v)
        if (flags[v]) samples.push_back(static_cast<VertexId>(v));
    if (samples.empty()) return 0.0;
    std::vector<double> worst(samples.size(), 0.0);
    parallel_blocks(samples.size(), threads, [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i) {
            const SurfacePoint q = locator.nearest(points[samples[i]]);
            worst[i] = q.point.squared_distance;
        }
    });
    return std::sqrt(*std::max_element(worst.begin(), worst.end()));
}

// patch_hausdorff (compare.h): the largest over the tags of either mesh of the symmetric
// distance between the two meshes' triangles of that tag, sampled at their vertices; `tag`
// gets the tag it is reached at. NaN unless both meshes have tagged triangles.
double patch_hausdorff(const TetMesh& original, const TetMesh& simplified, unsigned threads, std::int32_t& tag) {
    if (original.triangles.empty() || simplified.triangles.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::vector<std::int32_t> tags = original.triangles.tags;
    tags.insert(tags.end(), simplified.triangles.tags.begin(), simplified.triangles.tags.end());
    std::sort(tags.begin(), tags.end());
    tags.erase(std::unique(tags.begin(), tags.end()), tags.end());
    // One side's triangles of a tag, and the flags of their vertices.
    const auto patch = [](const TetMesh& m, std::int32_t t, std::vector<Triangle>& triangles, std::vector<char>& flags) {
        triangles.clear();
        flags.assign(m.vertex_count(), 0);
        for (std::size_t i = 0; i < m.triangles.size(); ++i) {
            if (m.triangles.tags[i] != t) continue;
            triangles.push_back(m.triangles.corners[i]);
            for (VertexId v : m.triangles.corners[i]) flags[static_cast<std::size_t>(v)] = 1;
        }
    };
    double worst = -1;
    std::vector<Triangle> a, b;
    std::vector<char> a_flags, b_flags;
    for (const std::int32_t t : tags) {
        patch(original, t, a, a_flags);
        patch(simplified, t, b, b_flags);
        const SurfaceLocator on_original(original.points, a), on_simplified(simplified.points, b);
        // one_sided_hausdorff is infinite toward an empty side, 0 from one.
        const double d = std::max(one_sided_hausdorff(original.points, a_flags, on_simplified, threads),
                                  one_sided_hausdorff(simplified.points, b_flags, on_original, threads));
        if (d > worst) worst = d, tag = t;
    }
    return worst;
}

struct ComparedField {
    const Field* original;
    const Field* simplified;
};

std::vector<ComparedField> select_fields(const TetMesh& original, const TetMesh& simplified,
                                         const CompareOptions& options) {
    std::vector<ComparedField> out;
    if (options.fields.empty()) {
        for (const auto& f : original.point_fields) {
            const Field* s = simplified.find_point_field(f.name);
            if (s && s->components == f.components) out.push_back({&f, s});
        }
        return out;
    }
    const auto names = [](const TetMesh& m) {
        std::string list;
        for (const auto& f : m.point_fields) list += (list.empty() ? "" : ", ") + f.name;
        return list.empty() ? std::string("none") : list;
    };
    for (const auto& name : options.fields) {
        const Field* o = original.find_point_field(name);
        const Field* s = simplified.find_point_field(name);
        if (!o || !s) {
            throw Error("point field '" + name + "': expected in both meshes, found it " +
                        (o ? "only in the original" : s ? "only in the simplified mesh" : "in neither") +
                        " (original has: " + names(original) + "; simplified has: " + names(simplified) + ")");
        }
        if (o->components != s->components) {
            throw Error("point field '" + name + "': expected the same number of components in both meshes, found " +
                        std::to_string(o->components) + " and " + std::to_string(s->components));
        }
        out.push_back({o, s});
    }
    return out;
}

// The region tags of both meshes that region_mismatch compares (compare.h), or two nulls.
struct RegionFields {
    const Field* original = nullptr;
    const Field* simplified = nullptr;
};

RegionFields select_region_fields(const TetMesh& original, const TetMesh& simplified, const CompareOptions& options) {
    if (options.regions == "none") return {};
    if (options.regions != "auto") {
        const Field* from = integer_tags(original.cell_fields, options.regions);
        const Field* to = integer_tags(simplified.cell_fields, options.regions);
        if (!from || !to) {
            throw Error("regions: expected a cell field '" + options.regions + "' of whole numbers in both meshes, found it " +
                        (from ? "in the original only" : to ? "in the simplified mesh only" : "in neither"));
        }
        return {from, to};
    }
    for (const char* name : kRegionTagNames) {
        const Field* from = integer_tags(original.cell_fields, name);
        const Field* to = integer_tags(simplified.cell_fields, name);
        if (from && to) return {from, to};
    }
    return {};
}

// region_mismatch (compare.h): each original tet's centroid located among the simplified tets.
void regions_figure(const TetMesh& original, const RegionFields& regions, const TetLocator& locator, unsigned threads,
                    QualityReport& r) {
    if (!regions.original) return;
    const Field* from = regions.original;
    const Field* to = regions.simplified;
    r.region_field = from->name;
    std::vector<double> volume(original.tets.size(), 0.0);
    std::vector<char> mismatched(original.tets.size(), 0);
    parallel_blocks(original.tets.size(), threads, [&](std::size_t b, std::size_t e) {
        for (std::size_t t = b; t < e; ++t) {
            const Tet& c = original.tets[t];
            const auto& P = original.points;
            volume[t] = std::abs(signed_volume(original, static_cast<TetId>(t)));
            const Vec3 centroid = 0.25 * (P[c[0]] + P[c[1]] + P[c[2]] + P[c[3]]);
            const Location loc = locator.locate(centroid);
            mismatched[t] = loc.tet < 0 || to->values[static_cast<std::size_t>(loc.tet)] != from->values[t];
        }
    });
    double total = 0, wrong = 0;
    for (std::size_t t = 0; t < volume.size(); ++t) {
        total += volume[t];
        if (mismatched[t]) {
            wrong += volume[t];
            ++r.region_mismatched_tets;
        }
    }
    r.region_mismatch = total > 0 ? wrong / total : 0.0;
}

double total_volume(const TetMesh& mesh) {
    double sum = 0;
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) sum += signed_volume(mesh, static_cast<TetId>(t));
    return sum;
}

}  // namespace

QualityReport compare_meshes(const TetMesh& original, const TetMesh& simplified, const CompareOptions& options) {
    QualityReport r;
    r.original_verts = original.vertex_count();
    r.original_tets = original.tet_count();
    r.verts = simplified.vertex_count();
    r.tets = simplified.tet_count();
    const auto fields = select_fields(original, simplified, options);
    const RegionFields region_fields = select_region_fields(original, simplified, options);

    // Boundaries of both meshes (the two face adjacencies side by side: they dominate the
    // cost on large meshes), and a nearest-point index over each.
    std::vector<BoundaryFace> original_faces, simplified_faces;
    std::size_t nonmanifold = 0;
    {
        const auto simplified_side = [&] {
            const FaceAdjacency adjacency = face_adjacency(simplified.tets);
            nonmanifold = adjacency.nonmanifold_faces;
            simplified_faces = boundary_faces(simplified.tets, adjacency);
        };
        const unsigned threads = options.threads ? options.threads : std::thread::hardware_concurrency();
        const auto original_side = [&] { original_faces = boundary_faces(original.tets); };
        if (threads > 1 && original.tets.size() + simplified.tets.size() > 20000) {
            run_alongside(simplified_side, original_side);
        } else {
            simplified_side();
            original_side();
        }
    }
    const auto original_triangles = triangles_of(original_faces);
    const auto simplified_triangles = triangles_of(simplified_faces);
    const SurfaceLocator original_surface(original.points, original_triangles);
    const SurfaceLocator simplified_surface(simplified.points, simplified_triangles);

    // Locate every original vertex: in a simplified tet, or else at the nearest point of the
    // simplified boundary. Each vertex keeps four (vertex, weight) pairs.
    const std::size_t n = original.vertex_count();
    std::vector<std::array<VertexId, 4>> corner(n, {-1, -1, -1, -1});
    std::vector<std::array<double, 4>> weight(n, {0, 0, 0, 0});
    std::vector<char> outside(n, 0);
    const TetLocator locator(simplified.points, simplified.tets);
    {
        parallel_blocks(n, options.threads, [&](std::size_t b, std::size_t e) {
            for (std::size_t v = b; v < e; ++v) {
                const Location loc = locator.locate(original.points[v]);
                if (loc.tet >= 0) {
                    corner[v] = simplified.tets[loc.tet];
                    weight[v] = loc.weights;
                    continue;
                }
                outside[v] = 1;
                const SurfacePoint q = simplified_surface.nearest(original.points[v]);
                if (!q.found) continue;  // empty simplified mesh: no value at all
                const Triangle& t = simplified_triangles[q.triangle];
                corner[v] = {t[0], t[1], t[2], t[0]};
                weight[v] = {q.point.weights[0], q.point.weights[1], q.point.weights[2], 0.0};
            }
        });
    }
    r.outside = static_cast<std::size_t>(std::count(outside.begin(), outside.end(), 1));
    r.outside_fraction = n ? static_cast<double>(r.outside) / static_cast<double>(n) : 0.0;

    // Field errors.
    for (const auto& cf : fields) {
        FieldErrorFigures fe;
        fe.name = cf.original->name;
        fe.components = cf.original->components;
        const int nc = fe.components;
        std::vector<double> scale(nc, 1.0);
        for (int c = 0; c < nc; ++c) {
            const Range range = field_range(*cf.original, c);
            const double width = range.max - range.min;
            fe.range = std::max(fe.range, width);
            scale[c] = width > 0 && std::isfinite(width) ? 1.0 / width : 1.0;
        }
        double sum_sq = 0;
        double worst = 0;
        bool any_nan = false;
        for (std::size_t v = 0; v < n; ++v) {
            double err = 0;
            if (corner[v][0] < 0) {
                err = std::numeric_limits<double>::quiet_NaN();
            } else {
                for (int c = 0; c < nc; ++c) {
                    double value = 0;
                    for (int i = 0; i < 4; ++i) {
                        if (weight[v][i] != 0) value += weight[v][i] * cf.simplified->at(corner[v][i], c);
                    }
                    err = std::max(err, std::abs(value - cf.original->at(v, c)) * scale[c]);
                    if (std::isnan(value - cf.original->at(v, c))) err = std::numeric_limits<double>::quiet_NaN();
                }
            }
            if (std::isnan(err)) {
                any_nan = true;
                continue;
            }
            sum_sq += err * err;
            if (err > worst || fe.max_vertex < 0) {
                worst = err;
                fe.max_vertex = static_cast<std::int64_t>(v);
            }
        }
        fe.rms = n ? std::sqrt(sum_sq / static_cast<double>(n)) : 0.0;
        fe.max = worst;
        if (any_nan) fe.rms = fe.max = std::numeric_limits<double>::quiet_NaN();
        r.fields.push_back(fe);
    }
    // The worst field; NaN (no value somewhere) counts as the worst of all.
    const auto worse = [](double candidate, double current) {
        return std::isnan(candidate) || (!std::isnan(current) && candidate > current);
    };
    for (std::size_t i = 0; i < r.fields.size(); ++i) {
        if (i == 0 || worse(r.fields[i].rms, r.field_rms)) r.field_rms = r.fields[i].rms;
        if (i == 0 || worse(r.fields[i].max, r.field_max)) r.field_max = r.fields[i].max;
    }

    regions_figure(original, region_fields, locator, options.threads, r);

    // Domain.
    r.original_volume = total_volume(original);
    r.volume = total_volume(simplified);
    r.vol_ratio = r.original_volume != 0 ? r.volume / r.original_volume : std::numeric_limits<double>::quiet_NaN();

    // Boundary Hausdorff distance, sampled at boundary vertices, both ways.
    r.bbox_diagonal = bounding_box(original.points).diagonal();
    r.hausdorff_to_simplified =
        one_sided_hausdorff(original.points, boundary_vertex_flags(original_faces, original.vertex_count()),
                            simplified_surface, options.threads);
    r.hausdorff_to_original =
        one_sided_hausdorff(simplified.points, boundary_vertex_flags(simplified_faces, simplified.vertex_count()),
                            original_surface, options.threads);
    const double h = std::max(r.hausdorff_to_simplified, r.hausdorff_to_original);
    r.hausdorff = r.bbox_diagonal > 0 ? h / r.bbox_diagonal : h;
    const double ph = patch_hausdorff(original, simplified, options.threads, r.patch_hausdorff_tag);
    r.patch_hausdorff = r.bbox_diagonal > 0 ? ph / r.bbox_diagonal : ph;

    // Validity of the simplified mesh: the counts of mesh/validity.h, from the adjacency above.
    {
        std::vector<std::size_t> counts;
        std::mutex lock;
        parallel_blocks(simplified.tets.size(), options.threads, [&](std::size_t b, std::size_t e) {
            std::size_t count = 0;
            for (std::size_t t = b; t < e; ++t) {
                const Tet& v = simplified.tets[t];
                // A corner with NaN or infinite coordinates: no orientation, counted as not positive.
                if (!finite(simplified.points[v[0]]) || !finite(simplified.points[v[1]]) ||
                    !finite(simplified.points[v[2]]) || !finite(simplified.points[v[3]])) {
                    ++count;
                    continue;
                }
                if (orient3d(simplified.points[v[0]], simplified.points[v[1]], simplified.points[v[2]],
                             simplified.points[v[3]]) <= 0) {
                    ++count;
                }
            }
            const std::lock_guard<std::mutex> guard(lock);
            counts.push_back(count);
        });
        for (const std::size_t c : counts) r.nonpositive_tets += c;
    }
    r.nonmanifold_faces = nonmanifold;
    const bool all_finite = std::all_of(simplified.points.begin(), simplified.points.end(), finite);
    if (options.check_self_intersections && all_finite) {
        r.self_intersections = surface_self_intersections(simplified.points, simplified_triangles).size();
    }

    // Shape: all dihedral angles of the simplified mesh.
    if (!simplified.tets.empty()) {
        std::vector<double> angles(simplified.tets.size() * 6);
        parallel_blocks(simplified.tets.size(), options.threads, [&](std::size_t b, std::size_t e) {
            for (std::size_t t = b; t < e; ++t) {
                const Tet& v = simplified.tets[t];
                const auto a = dihedral_angles_deg(simplified.points[v[0]], simplified.points[v[1]],
                                                   simplified.points[v[2]], simplified.points[v[3]]);
                std::copy(a.begin(), a.end(), angles.begin() + static_cast<std::ptrdiff_t>(6 * t));
            }
        });
        r.min_dihedral_deg = *std::min_element(angles.begin(), angles.end());
        // Nearest rank: the smallest angle with at least 1 % of all angles at or below it.
        const auto rank = static_cast<std::size_t>(std::ceil(0.01 * static_cast<double>(angles.size())));
        const std::size_t k = rank > 0 ? rank - 1 : 0;
        std::nth_element(angles.begin(), angles.begin() + static_cast<std::ptrdiff_t>(k), angles.end());
        r.p01_dihedral_deg = angles[k];
    }
    return r;
}

namespace {

std::string number(double x) {
    if (!std::isfinite(x)) return "null";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", x);
    return buffer;
}

}  // namespace

std::string quality_report_json(const QualityReport& r) {
    std::ostringstream o;
    o << "{\"field_rms\": " << number(r.field_rms) << ", \"field_max\": " << number(r.field_max)
      << ", \"outside\": " << number(r.outside_fraction) << ", \"vol_ratio\": " << number(r.vol_ratio)
      << ", \"hausdorff\": " << number(r.hausdorff) << ", \"nonpos\": " << r.nonpositive_tets
      << ", \"nonmanifold\": " << r.nonmanifold_faces << ", \"self_intersections\": " << r.self_intersections
      << ", \"min_dihedral_deg\": " << number(r.min_dihedral_deg)
      << ", \"p01_dihedral_deg\": " << number(r.p01_dihedral_deg) << ", \"tets\": " << r.tets
      << ", \"verts\": " << r.verts << ", \"original_tets\": " << r.original_tets
      << ", \"original_verts\": " << r.original_verts << ", \"outside_count\": " << r.outside
      << ", \"volume\": " << number(r.volume) << ", \"original_volume\": " << number(r.original_volume)
      << ", \"bbox_diagonal\": " << number(r.bbox_diagonal)
      << ", \"hausdorff_to_simplified\": " << number(r.hausdorff_to_simplified)
      << ", \"hausdorff_to_original\": " << number(r.hausdorff_to_original)
      << ", \"patch_hausdorff\": " << number(r.patch_hausdorff)
      << ", \"patch_hausdorff_tag\": " << (std::isnan(r.patch_hausdorff) ? std::string("null") : std::to_string(r.patch_hausdorff_tag))
      << ", \"region_field\": " << (r.region_field.empty() ? std::string("null") : json_quoted(r.region_field))
      << ", \"region_mismatch\": " << number(r.region_mismatch) << ", \"region_mismatched_tets\": " << r.region_mismatched_tets
      << ", \"fields\": [";
    for (std::size_t i = 0; i < r.fields.size(); ++i) {
        const auto& f = r.fields[i];
        o << (i ? ", " : "") << "{\"name\": " << json_quoted(f.name) << ", \"components\": " << f.components
          << ", \"range\": " << number(f.range) << ", \"rms\": " << number(f.rms) << ", \"max\": " << number(f.max)
          << ", \"max_vertex\": " << f.max_vertex << "}";
    }
    o << "]}";
    return o.str();
}

std::string quality_report_text(const QualityReport& r) {
    std::ostringstream o;
    const auto pct = [](double x) { return number(100.0 * x) + " %"; };
    o << "tets           " << r.tets << " of " << r.original_tets << " (" << pct(r.original_tets
                                                                              ? double(r.tets) / r.original_tets
                                                                              : 0.0)
      << ")\n";
    o << "vertices       " << r.verts << " of " << r.original_verts << "\n";
    for (const auto& f : r.fields) {
        o << "field " << f.name << ": rms " << number(f.rms) << ", max " << number(f.max) << " (of range "
          << number(f.range) << ", at original vertex " << f.max_vertex << ")\n";
    }
    if (r.fields.empty()) o << "field error    no point field in both meshes\n";
    o << "outside        " << r.outside << " original vertices (" << pct(r.outside_fraction) << ")\n";
    o << "volume ratio   " << number(r.vol_ratio) << "\n";
    o << "hausdorff      " << number(r.hausdorff) << " of the bounding-box diagonal (original->simplified "
      << number(r.hausdorff_to_simplified) << ", simplified->original " << number(r.hausdorff_to_original)
      << ")\n";
    o << "tets with volume <= 0          " << r.nonpositive_tets << "\n";
    o << "faces in more than two tets    " << r.nonmanifold_faces << "\n";
    o << "boundary self-intersections    " << r.self_intersections << "\n";
    o << "dihedral angle  min " << number(r.min_dihedral_deg) << " deg, 1st percentile "
      << number(r.p01_dihedral_deg) << " deg\n";
    if (!std::isnan(r.patch_hausdorff)) {
        o << "patches        hausdorff " << number(r.patch_hausdorff) << " of the bounding-box diagonal (largest at tag "
          << r.patch_hausdorff_tag << ")\n";
    }
    if (!r.region_field.empty()) {
        o << "regions        " << pct(r.region_mismatch) << " of the volume in another region (" << r.region_mismatched_tets
          << " original tets, by " << r.region_field << ")\n";
    }
    return o.str();
}

}  // namespace ptet
