#include "simplify/spatial_order.h"

#include "mesh/geometry.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace ptet {

namespace {

// Spreads the low 21 bits of x so that two zero bits follow each.
std::uint64_t spread_bits(std::uint64_t x) {
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
}

}  // namespace

std::vector<std::uint64_t> morton_codes(const std::vector<Vec3>& points) {
    const Box box = bounding_box(points);
    double extent = 0;
    for (int k = 0; k < 3; ++k) extent = std::max(extent, box.hi[k] - box.lo[k]);
    const double scale = extent > 0 ? static_cast<double>((1 << 21) - 1) / extent : 0.0;
    std::vector<std::uint64_t> code(points.size());
    for (std::size_t v = 0; v < points.size(); ++v) {
        std::uint64_t c = 0;
        for (int k = 0; k < 3; ++k) {
            const double q = std::floor((points[v][k] - box.lo[k]) * scale);
            const auto cell = static_cast<std::uint64_t>(std::clamp(q, 0.0, static_cast<double>((1 << 21) - 1)));
            c |= spread_bits(cell) << k;
        }
        code[v] = c;
    }
    return code;
}

SpatialOrder spatial_order(const TetMesh& mesh) {
    SpatialOrder order;
    const std::size_t n = mesh.points.size();
    const std::vector<std::uint64_t> code = morton_codes(mesh.points);
    order.input_vertex.resize(n);
    std::iota(order.input_vertex.begin(), order.input_vertex.end(), 0);
    std::sort(order.input_vertex.begin(), order.input_vertex.end(), [&](VertexId a, VertexId b) {
        return code[a] != code[b] ? code[a] < code[b] : a < b;
    });
    std::vector<VertexId> new_id(n);
    for (std::size_t i = 0; i < n; ++i) new_id[order.input_vertex[i]] = static_cast<VertexId>(i);

    // Tets by their smallest new vertex id, ties in input order: a counting sort, which needs
    // no per-tet key or merge buffer beside the result (this runs before the working state is
    // built, and its peak adds to the simplifier's).
    const auto smallest = [&](const Tet& c) {
        return std::min(std::min(new_id[c[0]], new_id[c[1]]), std::min(new_id[c[2]], new_id[c[3]]));
    };
    std::vector<TetId> start(n + 1, 0);
    for (const Tet& c : mesh.tets) ++start[static_cast<std::size_t>(smallest(c)) + 1];
    for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
    order.input_tet.resize(mesh.tets.size());
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
        order.input_tet[start[smallest(mesh.tets[t])]++] = static_cast<TetId>(t);
    }
    return order;
}

TetMesh reorder(const TetMesh& mesh, const SpatialOrder& order) {
    const std::size_t n = mesh.points.size();
    std::vector<VertexId> new_id(n);
    for (std::size_t i = 0; i < n; ++i) new_id[order.input_vertex[i]] = static_cast<VertexId>(i);
    TetMesh out;
    out.points.resize(n);
    for (std::size_t i = 0; i < n; ++i) out.points[i] = mesh.points[order.input_vertex[i]];
    out.tets.resize(mesh.tets.size());
    for (std::size_t i = 0; i < mesh.tets.size(); ++i) {
        const Tet& c = mesh.tets[order.input_tet[i]];
        out.tets[i] = {new_id[c[0]], new_id[c[1]], new_id[c[2]], new_id[c[3]]};
    }
    for (const Field& f : mesh.point_fields) {
        Field g = with_values(f, std::vector<double>(f.values.size()));
        const auto w = static_cast<std::size_t>(f.components);
        for (std::size_t i = 0; i < n; ++i) {
            std::copy_n(f.values.begin() + static_cast<std::ptrdiff_t>(order.input_vertex[i] * w), w,
                        g.values.begin() + static_cast<std::ptrdiff_t>(i * w));
        }
        out.point_fields.push_back(std::move(g));
    }
    out.triangles = mesh.triangles;
    for (Triangle& t : out.triangles.corners)
        for (VertexId& v : t) v = new_id[static_cast<std::size_t>(v)];
    return out;
}

}  // namespace ptet
