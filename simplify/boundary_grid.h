#pragma once
// A dynamic spatial index over the boundary triangles: a hashed uniform grid of their bounding
// boxes, with insert and remove as collapses change the boundary. It finds every triangle whose
// box meets a query box, so the self-intersection test sees all nearby triangles, not only
// those a few rings away (the paper's S = 2 traversal missed 1.2 % of intersections).
#include "mesh/geometry.h"
#include "mesh/topology.h"

#include <cstdint>
#include <unordered_map>
#include <vector>

namespace ptet {

class BoundaryGrid {
public:
    // Indexes the alive triangles; the cell is sized from their mean extent.
    void build(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
               const std::vector<char>& alive);

    void insert(std::int32_t id, const Triangle& corners, const std::vector<Vec3>& points);
    void remove(std::int32_t id);

    // Calls visit(id) once for every indexed triangle whose cell range meets the box's.
    template <class Visit>
    void for_each_near(const Box& box, Visit&& visit);

    // True when triangles have grown so much (collapses make them larger) that a rebuild with
    // bigger cells pays off.
    bool wants_rebuild() const;

private:
    struct CellRange {
        std::int32_t lo[3], hi[3];
    };
    CellRange cells_of(const Box& box) const;
    static double span_in_cells(const CellRange& r);
    std::uint64_t key(std::int32_t x, std::int32_t y, std::int32_t z) const;

    double cell_ = 1.0;
    Vec3 origin_{0, 0, 0};
    std::unordered_map<std::uint64_t, std::vector<std::int32_t>> cells_;
    std::vector<CellRange> range_;     // per triangle id, where it was inserted
    std::vector<char> indexed_;
    std::vector<std::uint32_t> seen_;  // visit marks, one stamp per query
    std::uint32_t query_ = 0;
    double extent_sum_ = 0;            // sum over indexed triangles of extra cells spanned per axis
    std::int64_t indexed_count_ = 0;
};

Box triangle_box(const std::vector<Vec3>& points, const Triangle& t);

template <class Visit>
void BoundaryGrid::for_each_near(const Box& box, Visit&& visit) {
    if (++query_ == 0) {
        std::fill(seen_.begin(), seen_.end(), 0);
        query_ = 1;
    }
    const CellRange r = cells_of(box);
    for (std::int32_t x = r.lo[0]; x <= r.hi[0]; ++x)
        for (std::int32_t y = r.lo[1]; y <= r.hi[1]; ++y)
            for (std::int32_t z = r.lo[2]; z <= r.hi[2]; ++z) {
                const auto it = cells_.find(key(x, y, z));
                if (it == cells_.end()) continue;
                for (std::int32_t id : it->second) {
                    if (seen_[id] == query_) continue;
                    seen_[id] = query_;
                    visit(id);
                }
            }
}

}  // namespace ptet
