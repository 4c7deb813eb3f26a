#pragma once
// A heap with four children per node, over a random-access range, used like std::push_heap,
// std::pop_heap and std::make_heap with the same comparator: `less(x, y)` means x sits below y,
// so the front is the greatest element. The simplifier's heap holds about one entry per edge and
// is popped once per candidate; with four 16-byte children per node a sift-down touches half as
// many levels, and the children of a node share one or two cache lines, where a binary heap
// takes a cache miss per level.
#include <cstddef>
#include <iterator>
#include <utility>

namespace ptet {

namespace quaternary_heap_detail {

// The greatest of the children of `node`, or -1 if it has none.
template <class It, class Less>
std::ptrdiff_t greatest_child(It first, std::ptrdiff_t size, std::ptrdiff_t node, Less less) {
    const std::ptrdiff_t child = 4 * node + 1;
    if (child >= size) return -1;
    std::ptrdiff_t best = child;
    const std::ptrdiff_t end = child + 4 < size ? child + 4 : size;
    for (std::ptrdiff_t c = child + 1; c < end; ++c)
        if (less(first[best], first[c])) best = c;
    return best;
}

template <class It, class Less>
void sift_down(It first, std::ptrdiff_t size, std::ptrdiff_t hole, typename std::iterator_traits<It>::value_type value,
               Less less) {
    for (;;) {
        const std::ptrdiff_t best = greatest_child(first, size, hole, less);
        if (best < 0 || !less(value, first[best])) break;
        first[hole] = std::move(first[best]);
        hole = best;
    }
    first[hole] = std::move(value);
}

// `value` rises from `hole` to where its parent is not less than it.
template <class It, class Less>
void sift_up(It first, std::ptrdiff_t hole, typename std::iterator_traits<It>::value_type value, Less less) {
    while (hole > 0) {
        const std::ptrdiff_t parent = (hole - 1) / 4;
        if (!less(first[parent], value)) break;
        first[hole] = std::move(first[parent]);
        hole = parent;
    }
    first[hole] = std::move(value);
}

// The hole at the root goes down to a leaf along the greater children, then `value` rises from
// there (Floyd's variant for pops: `value` comes from the bottom and seldom rises far, so this
// saves the comparison with it on every level on the way down).
template <class It, class Less>
void sift_down_to_leaf(It first, std::ptrdiff_t size, typename std::iterator_traits<It>::value_type value, Less less) {
    std::ptrdiff_t hole = 0;
    for (std::ptrdiff_t best; (best = greatest_child(first, size, hole, less)) >= 0; hole = best) {
        first[hole] = std::move(first[best]);
    }
    sift_up(first, hole, std::move(value), less);
}

}  // namespace quaternary_heap_detail

// The last element of [first, last) joins the heap [first, last - 1).
template <class It, class Less>
void quaternary_push_heap(It first, It last, Less less) {
    const std::ptrdiff_t hole = (last - first) - 1;
    if (hole <= 0) return;
    quaternary_heap_detail::sift_up(first, hole, std::move(first[hole]), less);
}

// The front moves to last - 1; [first, last - 1) is a heap again.
template <class It, class Less>
void quaternary_pop_heap(It first, It last, Less less) {
    const std::ptrdiff_t size = (last - first) - 1;
    if (size <= 0) return;
    auto value = std::move(first[size]);
    first[size] = std::move(first[0]);
    quaternary_heap_detail::sift_down_to_leaf(first, size, std::move(value), less);
}

template <class It, class Less>
void quaternary_make_heap(It first, It last, Less less) {
    const std::ptrdiff_t size = last - first;
    for (std::ptrdiff_t i = (size - 2) / 4; size > 1 && i >= 0; --i) {
        quaternary_heap_detail::sift_down(first, size, i, std::move(first[i]), less);
    }
}

}  // namespace ptet
