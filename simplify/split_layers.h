#pragma once
// Layers of collapses that may be undone in any order among themselves, so that the archive can
// store the vsplits of one layer as a batch: the split vertices of a batch, sorted, cost a gap
// of a few bits each instead of a whole vertex id (spec/FORMAT.md 4.3, batch_collapses() in
// progressive/).
//
// A collapse depends on an earlier one when both touch a tet (the tets around either end of the
// edge vanish, are renamed, or have a corner moved), or when both change the boundary and the
// boxes around the boundary triangles they change overlap (checked through grid cells, which
// only adds dependencies). A collapse's layer is one more than every layer it depends on, so one
// layer never holds two collapses that depend on each other. Then, in any order of the layers
// that keeps the dependencies:
//   - every tet goes through the same corners and corner positions in the same order, so no
//     tet inverts and every vertex's star is one the simplifier made;
//   - two boundary triangles that are present at once either were present at once in the
//     simplifier's order, or lie in disjoint boxes, so the boundary never intersects itself.
// Layers also start afresh whenever the alive vertices have fallen by a factor of
// 1 + kEpochGrowth: a collapse moves at most within its epoch, and the levels between stay
// close to the simplifier's cost order.
#include "mesh/geometry.h"
#include "mesh/tet_mesh.h"

#include <cstdint>
#include <vector>

namespace ptet {

class SplitLayers {
public:
    // On the combustor, epochs of 0.02, 0.1, 0.25 and 1 gave 22.6, 21.8, 21.8 and 22.3 bits of
    // connectivity per split: 0.1 keeps the levels closest to the cost order at no cost.
    static constexpr double kEpochGrowth = 0.1;

    // `box` bounds the input's points; `boundary_triangles` sizes the grid.
    SplitLayers(std::size_t tets, VertexId vertices, const Box& box, std::size_t boundary_triangles);

    // The layer of the next collapse, with `alive_vertices` before it. `touched` lists every tet
    // it touches; `boundary` is null if it leaves the boundary as it is, else the box around the
    // boundary triangles it changes, before and after.
    std::uint32_t record(const std::vector<const std::vector<TetId>*>& touched, const Box* boundary,
                         std::int64_t alive_vertices);

private:
    void cell_range(const Box& b, int lo[3], int hi[3]) const;
    template <class F>
    void for_each_cell(const int lo[3], const int hi[3], F f) {
        for (int z = lo[2]; z <= hi[2]; ++z)
            for (int y = lo[1]; y <= hi[1]; ++y)
                for (int x = lo[0]; x <= hi[0]; ++x) f(cell_layer_[(static_cast<std::size_t>(z) * cells_[1] + y) * cells_[0] + x]);
    }

    std::vector<std::uint32_t> tet_layer_;
    std::uint32_t epoch_first_ = 1;  // the lowest layer of the current epoch
    std::uint32_t top_ = 0;          // the highest layer so far
    double next_epoch_below_;        // alive vertices that start the next epoch
    Vec3 origin_{0, 0, 0}, cell_size_{1, 1, 1};
    int cells_[3] = {1, 1, 1};
    std::vector<std::uint32_t> cell_layer_;
};

}  // namespace ptet
