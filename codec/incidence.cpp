#include "codec/incidence.h"

#include "common/huge_pages.h"

#include <algorithm>

namespace ptet::codec {

namespace {

std::uint32_t class_for(std::size_t n) {
    std::uint32_t c = 2;  // blocks of at least 4 tets
    while ((std::size_t(1) << c) < n) ++c;
    return c;
}

}  // namespace

void Incidence::reset(std::size_t vertices, std::size_t entries) {
    lists_.assign(vertices, List{});
    pool_.clear();
    pool_.reserve(entries);
    advise_huge_pages(pool_);
    free_blocks_.clear();
}

void Incidence::assign(const std::vector<Tet>& tets, std::size_t vertices, std::size_t entries) {
    // Counted, laid out in vertex order, then filled in tet order: one pass each, no block moved.
    lists_.assign(vertices, List{});
    free_blocks_.clear();
    for (const Tet& t : tets) {
        for (VertexId w : t) ++lists_[static_cast<std::size_t>(w)].size;
    }
    std::size_t total = 0;
    for (List& l : lists_) {
        if (l.size > 0) {
            l.size_class = class_for(l.size);
            l.offset = total;
            total += std::size_t(1) << l.size_class;
        }
        l.size = 0;
    }
    pool_.clear();
    pool_.reserve(std::max(entries, total));
    advise_huge_pages(pool_);
    pool_.resize(total);
    for (std::size_t t = 0; t < tets.size(); ++t) {
        for (VertexId w : tets[t]) {
            List& l = lists_[static_cast<std::size_t>(w)];
            pool_[l.offset + l.size++] = static_cast<TetId>(t);
        }
    }
}

void Incidence::move_to_larger(VertexId x, std::size_t needed) {
    const std::uint32_t c = class_for(needed);
    std::size_t offset;
    if (c < free_blocks_.size() && !free_blocks_[c].empty()) {
        offset = free_blocks_[c].back();
        free_blocks_[c].pop_back();
    } else {
        offset = pool_.size();
        pool_.resize(pool_.size() + (std::size_t(1) << c));
    }
    List& l = lists_[x];
    std::copy(pool_.begin() + static_cast<std::ptrdiff_t>(l.offset), pool_.begin() + static_cast<std::ptrdiff_t>(l.offset + l.size),
              pool_.begin() + static_cast<std::ptrdiff_t>(offset));
    if (l.size_class != 0) {
        if (free_blocks_.size() <= l.size_class) free_blocks_.resize(l.size_class + 1);
        free_blocks_[l.size_class].push_back(l.offset);
    }
    l.offset = offset;
    l.size_class = c;
}

}  // namespace ptet::codec
