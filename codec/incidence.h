#pragma once
// Vertex -> tets incidence of a replay: per vertex, its tets in increasing id. A replay touches
// every list at every split around it, so the lists live in one pool instead of a heap block
// each: a list that outgrows its block moves to one twice as large, and the block it leaves is
// reused by the next list of that size. No allocation per split, and the pool is one array the
// kernel can back with huge pages.
#include "mesh/tet_mesh.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptet::codec {

class Incidence {
public:
    // `vertices` empty lists, room for about `entries` tets over all of them.
    void reset(std::size_t vertices, std::size_t entries);
    void clear() { reset(0, 0); }
    // The lists of `vertices` vertices as the tets of `tets` give them (each in increasing order,
    // in the block push would have grown it to), room for about `entries` tets over all of them.
    void assign(const std::vector<Tet>& tets, std::size_t vertices, std::size_t entries);
    // Adds empty lists up to `vertices`.
    void grow_to(std::size_t vertices) {
        if (lists_.size() < vertices) lists_.resize(vertices);
    }
    void reserve_vertices(std::size_t vertices) { lists_.reserve(vertices); }
    std::size_t vertices() const { return lists_.size(); }

    const TetId* begin(VertexId x) const { return pool_.data() + lists_[x].offset; }
    const TetId* end(VertexId x) const { return begin(x) + lists_[x].size; }
    const void* header(VertexId x) const { return lists_.data() + x; }  // for prefetching

    // Appends t (greater than every tet in the list).
    void push(VertexId x, TetId t) {
        List& l = lists_[x];
        if (l.size == capacity(l)) move_to_larger(x, l.size + 1);
        pool_[lists_[x].offset + lists_[x].size++] = t;
    }
    // Room for n tets in x's list without another move.
    void reserve(VertexId x, std::size_t n) {
        if (n > capacity(lists_[x])) move_to_larger(x, n);
    }
    // Keeps the first n tets (n <= size).
    void truncate(VertexId x, std::size_t n) { lists_[x].size = static_cast<std::uint32_t>(n); }
    TetId* data(VertexId x) { return pool_.data() + lists_[x].offset; }

private:
    struct List {
        std::size_t offset = 0;
        std::uint32_t size = 0;
        std::uint32_t size_class = 0;  // capacity 2^size_class, 0: none
    };
    static std::size_t capacity(const List& l) { return l.size_class == 0 ? 0 : std::size_t(1) << l.size_class; }
    void move_to_larger(VertexId x, std::size_t needed);

    std::vector<TetId> pool_;
    std::vector<List> lists_;
    std::vector<std::vector<std::size_t>> free_blocks_;  // by size class, offsets into pool_
};

}  // namespace ptet::codec
