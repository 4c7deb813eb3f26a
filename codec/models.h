#pragma once
// The adaptive models of the range-coded sections, created fresh for every chunk, so that a
// chunk decodes without any state of the chunks before it.
#include "codec/codec_constants.h"
#include "codec/range_coder.h"

#include <array>
#include <vector>

namespace ptet::codec {

struct HeadModels {
    UIntModel parent;        // streams 1-3: vertices - 1 - u
    UIntModel batch;         // stream 4: splits in the batch - 1
    UIntModel gap;           // stream 4: u - the previous u of the batch - 1 (the first: u itself)
    UIntModel created;       // tets the split re-creates
    UIntModel input_vertex;  // zigzag(input id of v - input id of u); streams 2 to 4: of their ranks (stream 4: section 5)
};

// Stream 2 and 3 value sections: one UInt per value column and row kind, for the zigzagged residual
// of the column's key.
struct ValueModels {
    std::vector<UIntModel> column;
    explicit ValueModels(std::size_t columns) : column(columns) {}
};

struct TopologyModels {
    std::array<std::uint16_t, kMovedContexts> moved;
    std::array<std::uint16_t, kCandidateClasses> candidate;
    std::uint16_t extra_in_link = kProbInit;
    std::array<BitTreeModel<4>, kPermutationContexts> digit;
    UIntModel long_digit;
    std::array<BitTreeModel<5>, kOrientContexts> corner_order;  // symbol < 24, by orientation sign
    TopologyModels() {
        moved.fill(kProbInit);
        candidate.fill(kProbInit);
    }
};

struct OrderModels {
    // zigzag(input id of the first re-created tet - that of its reference tet); streams 2, 3: of
    // their ranks among the free ids.
    UIntModel first_tet;
    UIntModel next_tet;   // the same for the others, from the previous re-created tet
};

struct CheckpointModels {
    std::array<BitTreeModel<4>, 4> corner;  // per corner position: 0..7 repeats, 8 a new vertex id, 9 and 10 origins
    // Checkpoint 2, the path from an origin down the split forest: go deeper (1) or stop (0), by
    // depth min(d, 3); the child's index when the vertex has more than one child.
    std::array<std::uint16_t, 4> deeper{kProbInit, kProbInit, kProbInit, kProbInit};
    UIntModel child;
};

// Context of a moved bit from the already coded face neighbours in the star.
inline int moved_context(int moved_neighbours, int kept_neighbours) {
    return (moved_neighbours < 2 ? moved_neighbours : 2) * 3 + (kept_neighbours < 2 ? kept_neighbours : 2);
}
constexpr int kFirstMovedContext = 9;

}  // namespace ptet::codec
