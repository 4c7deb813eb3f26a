#pragma once
// A uniform grid over the bounding boxes of geometric items (tets or triangles), stored as
// compressed rows: cell -> the items whose box overlaps it. Used by the quality figures for
// point location and nearest-triangle queries, so that none of them is quadratic.
#include "mesh/tet_mesh.h"

#include <cstdint>
#include <vector>

namespace ptet::quality {

struct ItemBox {
    Vec3 lo, hi;
};

class SpatialGrid {
public:
    // Cell size: the mean item extent (mean over items of the largest box side) times
    // `cell_scale`, enlarged if needed so that the grid has at most about
    // `max_cells_per_item` cells per item.
    explicit SpatialGrid(const std::vector<ItemBox>& boxes, double cell_scale = 1.0,
                         double max_cells_per_item = 8.0);

    bool empty() const { return items_ == 0; }
    double cell_size() const { return h_; }
    std::array<std::int64_t, 3> dims() const { return {n_[0], n_[1], n_[2]}; }

    // Cell coordinates of p, clamped to the grid.
    std::array<std::int64_t, 3> cell_of(const Vec3& p) const;

    // Items whose box overlaps cell (i, j, k); the cell must be inside the grid.
    const std::uint32_t* cell_begin(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return ids_.data() + offsets_[index(i, j, k)];
    }
    const std::uint32_t* cell_end(std::int64_t i, std::int64_t j, std::int64_t k) const {
        return ids_.data() + offsets_[index(i, j, k) + 1];
    }

private:
    std::int64_t index(std::int64_t i, std::int64_t j, std::int64_t k) const { return (k * n_[1] + j) * n_[0] + i; }

    std::size_t items_ = 0;
    Vec3 origin_{0, 0, 0};
    double h_ = 1.0;
    std::int64_t n_[3] = {1, 1, 1};
    std::vector<std::int64_t> offsets_;  // cells + 1
    std::vector<std::uint32_t> ids_;
};

}  // namespace ptet::quality
