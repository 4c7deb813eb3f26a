#include "quality/spatial_grid.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace ptet::quality {

SpatialGrid::SpatialGrid(const std::vector<ItemBox>& boxes, double cell_scale, double max_cells_per_item)
    : items_(boxes.size()) {
    assert(boxes.size() < 0xffffffffu);
    if (boxes.empty()) {
        offsets_.assign(2, 0);
        return;
    }
    Vec3 lo = boxes[0].lo, hi = boxes[0].hi;
    double extent_sum = 0;
    for (const auto& b : boxes) {
        double extent = 0;
        for (int k = 0; k < 3; ++k) {
            lo[k] = std::min(lo[k], b.lo[k]);
            hi[k] = std::max(hi[k], b.hi[k]);
            extent = std::max(extent, b.hi[k] - b.lo[k]);
        }
        extent_sum += extent;
    }
    double h = cell_scale * extent_sum / static_cast<double>(boxes.size());
    // Cap the number of cells: the grid's cell count is (volume of the box) / h^3, computed on
    // sides padded by h so that flat or thin boxes are handled.
    const double budget = std::max(1.0, max_cells_per_item * static_cast<double>(boxes.size()));
    const auto cells_for = [&](double size) {
        double c = 1;
        for (int k = 0; k < 3; ++k) c *= std::floor((hi[k] - lo[k]) / size) + 1;
        return c;
    };
    const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                      (hi[2] - lo[2]) * (hi[2] - lo[2]));
    if (!(h > 0)) h = diagonal > 0 ? diagonal / 64.0 : 1.0;
    while (cells_for(h) > budget) h *= 1.25;
    h_ = h;
    origin_ = lo;
    for (int k = 0; k < 3; ++k) n_[k] = static_cast<std::int64_t>(std::floor((hi[k] - lo[k]) / h)) + 1;

    const std::int64_t cells = n_[0] * n_[1] * n_[2];
    offsets_.assign(static_cast<std::size_t>(cells) + 1, 0);
    // Two passes: count per cell, then fill.
    const auto for_cells = [&](const ItemBox& b, auto&& visit) {
        const auto a = cell_of(b.lo), z = cell_of(b.hi);
        for (std::int64_t k = a[2]; k <= z[2]; ++k)
            for (std::int64_t j = a[1]; j <= z[1]; ++j)
                for (std::int64_t i = a[0]; i <= z[0]; ++i) visit(index(i, j, k));
    };
    for (const auto& b : boxes) for_cells(b, [&](std::int64_t c) { ++offsets_[c + 1]; });
    for (std::int64_t c = 0; c < cells; ++c) offsets_[c + 1] += offsets_[c];
    ids_.resize(static_cast<std::size_t>(offsets_[cells]));
    std::vector<std::int64_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::size_t item = 0; item < boxes.size(); ++item)
        for_cells(boxes[item], [&](std::int64_t c) { ids_[fill[c]++] = static_cast<std::uint32_t>(item); });
}

std::array<std::int64_t, 3> SpatialGrid::cell_of(const Vec3& p) const {
    std::array<std::int64_t, 3> c{};
    for (int k = 0; k < 3; ++k) {
        const double x = std::floor((p[k] - origin_[k]) / h_);
        // NaN and far-away points clamp to the grid's edge.
        c[k] = !(x > 0) ? 0 : x >= static_cast<double>(n_[k] - 1) ? n_[k] - 1 : static_cast<std::int64_t>(x);
    }
    return c;
}

}  // namespace ptet::quality
