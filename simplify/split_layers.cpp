#include "simplify/split_layers.h"

#include <algorithm>
#include <cmath>

namespace ptet {

SplitLayers::SplitLayers(std::size_t tets, VertexId vertices, const Box& box, std::size_t boundary_triangles)
    : tet_layer_(tets, 0), next_epoch_below_(static_cast<double>(vertices) / (1 + kEpochGrowth)) {
    // About four cells per boundary triangle over the box, in its proportions: a collapse's box
    // covers a few cells, and collapses a few triangles apart do not share one.
    const double target = std::min(16.0e6, 4.0 * static_cast<double>(std::max<std::size_t>(1, boundary_triangles)));
    Vec3 extent = box.hi - box.lo;
    const double longest = std::max({extent[0], extent[1], extent[2]});
    if (!(longest > 0) || !std::isfinite(longest)) {
        cell_layer_.assign(1, 0);  // one cell: every boundary collapse depends on the one before
        return;
    }
    for (double& e : extent) e = std::max(e, longest * 1e-3);
    const double cell = std::cbrt(extent[0] * extent[1] * extent[2] / target);
    for (int i = 0; i < 3; ++i) {
        cells_[i] = std::max(1, std::min(4096, static_cast<int>(std::ceil(extent[i] / cell))));
        cell_size_[i] = extent[i] / cells_[i];
    }
    origin_ = box.lo;
    cell_layer_.assign(static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2], 0);
}

void SplitLayers::cell_range(const Box& b, int lo[3], int hi[3]) const {
    for (int i = 0; i < 3; ++i) {
        const auto at = [&](double x) {
            const double c = std::floor((x - origin_[i]) / cell_size_[i]);
            return static_cast<int>(std::max(0.0, std::min(static_cast<double>(cells_[i] - 1), c)));
        };
        // Not finite: the whole axis, which only adds dependencies.
        lo[i] = std::isfinite(b.lo[i]) ? at(b.lo[i]) : 0;
        hi[i] = std::isfinite(b.hi[i]) ? at(b.hi[i]) : cells_[i] - 1;
    }
}

std::uint32_t SplitLayers::record(const std::vector<const std::vector<TetId>*>& touched, const Box* boundary,
                                  std::int64_t alive_vertices) {
    if (static_cast<double>(alive_vertices) < next_epoch_below_) {
        epoch_first_ = top_ + 1;
        next_epoch_below_ = static_cast<double>(alive_vertices) / (1 + kEpochGrowth);
    }
    std::uint32_t layer = epoch_first_;
    for (const auto* tets : touched)
        for (TetId t : *tets) layer = std::max(layer, tet_layer_[t] + 1);
    int lo[3] = {0, 0, 0}, hi[3] = {-1, -1, -1};  // no cells
    if (boundary) cell_range(*boundary, lo, hi);
    for_each_cell(lo, hi, [&](std::uint32_t& cell) { layer = std::max(layer, cell + 1); });
    for (const auto* tets : touched)
        for (TetId t : *tets) tet_layer_[t] = layer;
    for_each_cell(lo, hi, [&](std::uint32_t& cell) { cell = layer; });
    top_ = std::max(top_, layer);
    return layer;
}

}  // namespace ptet
