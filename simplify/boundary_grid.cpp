#include "simplify/boundary_grid.h"

#include <algorithm>
#include <cmath>

namespace ptet {

Box triangle_box(const std::vector<Vec3>& points, const Triangle& t) {
    Box b{points[t[0]], points[t[0]]};
    for (int i = 1; i < 3; ++i) b.include(points[t[i]]);
    return b;
}

namespace {
double mean_side(const Box& b) { return ((b.hi[0] - b.lo[0]) + (b.hi[1] - b.lo[1]) + (b.hi[2] - b.lo[2])) / 3.0; }
// Cell coordinates are clamped to this range per axis (21 bits each in the key).
constexpr std::int32_t kMaxCell = (1 << 21) - 1;
}  // namespace

void BoundaryGrid::build(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                         const std::vector<char>& alive) {
    cells_.clear();
    range_.assign(triangles.size(), CellRange{});
    indexed_.assign(triangles.size(), 0);
    seen_.assign(triangles.size(), 0);
    query_ = 0;
    extent_sum_ = 0;
    indexed_count_ = 0;
    Box all{{0, 0, 0}, {0, 0, 0}};
    bool first = true;
    double extent = 0;
    std::int64_t count = 0;
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        if (!alive[i]) continue;
        const Box b = triangle_box(points, triangles[i]);
        if (first) {
            all = b;
            first = false;
        }
        for (int k = 0; k < 3; ++k) {
            all.lo[k] = std::min(all.lo[k], b.lo[k]);
            all.hi[k] = std::max(all.hi[k], b.hi[k]);
        }
        extent += mean_side(b);
        ++count;
    }
    // About two cells per triangle side, and never more than 2^21 cells along an axis.
    cell_ = count > 0 ? 1.5 * extent / static_cast<double>(count) : 1.0;
    cell_ = std::max(cell_, all.diagonal() / 1.0e6);
    if (!(cell_ > 0)) cell_ = 1.0;
    // Room below the box for vertices that move (midpoints stay inside the hull anyway).
    origin_ = all.lo - Vec3{cell_, cell_, cell_};
    cells_.reserve(static_cast<std::size_t>(count) * 2);
    for (std::size_t i = 0; i < triangles.size(); ++i) {
        if (alive[i]) insert(static_cast<std::int32_t>(i), triangles[i], points);
    }
}

std::uint64_t BoundaryGrid::key(std::int32_t x, std::int32_t y, std::int32_t z) const {
    return (static_cast<std::uint64_t>(x) << 42) | (static_cast<std::uint64_t>(y) << 21) | static_cast<std::uint64_t>(z);
}

double BoundaryGrid::span_in_cells(const CellRange& r) {
    return ((r.hi[0] - r.lo[0]) + (r.hi[1] - r.lo[1]) + (r.hi[2] - r.lo[2])) / 3.0;
}

BoundaryGrid::CellRange BoundaryGrid::cells_of(const Box& box) const {
    CellRange r;
    for (int k = 0; k < 3; ++k) {
        const auto cell = [&](double x) {
            const double c = std::floor((x - origin_[k]) / cell_);
            return static_cast<std::int32_t>(std::clamp(c, 0.0, static_cast<double>(kMaxCell)));
        };
        r.lo[k] = cell(box.lo[k]);
        r.hi[k] = cell(box.hi[k]);
    }
    return r;
}

void BoundaryGrid::insert(std::int32_t id, const Triangle& corners, const std::vector<Vec3>& points) {
    if (static_cast<std::size_t>(id) >= range_.size()) {
        range_.resize(id + 1);
        indexed_.resize(id + 1, 0);
        seen_.resize(id + 1, 0);
    }
    const Box b = triangle_box(points, corners);
    const CellRange r = cells_of(b);
    range_[id] = r;
    indexed_[id] = 1;
    extent_sum_ += span_in_cells(r);
    ++indexed_count_;
    for (std::int32_t x = r.lo[0]; x <= r.hi[0]; ++x)
        for (std::int32_t y = r.lo[1]; y <= r.hi[1]; ++y)
            for (std::int32_t z = r.lo[2]; z <= r.hi[2]; ++z) cells_[key(x, y, z)].push_back(id);
}

void BoundaryGrid::remove(std::int32_t id) {
    if (!indexed_[id]) return;
    const CellRange r = range_[id];
    for (std::int32_t x = r.lo[0]; x <= r.hi[0]; ++x)
        for (std::int32_t y = r.lo[1]; y <= r.hi[1]; ++y)
            for (std::int32_t z = r.lo[2]; z <= r.hi[2]; ++z) {
                const auto it = cells_.find(key(x, y, z));
                auto& list = it->second;
                const auto pos = std::find(list.begin(), list.end(), id);
                *pos = list.back();
                list.pop_back();
                if (list.empty()) cells_.erase(it);
            }
    indexed_[id] = 0;
    extent_sum_ -= span_in_cells(r);
    --indexed_count_;
}

bool BoundaryGrid::wants_rebuild() const {
    // Triangles spanning more than about three extra cells per axis on average.
    return indexed_count_ > 64 && extent_sum_ / static_cast<double>(indexed_count_) > 3.0;
}

}  // namespace ptet
