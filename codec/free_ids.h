#pragma once
// The input ids not yet given to any vertex (or tet) of the replay. Stream 2 codes an input id
// by its rank among the free ones, so ids already taken cost no code space (spec/FORMAT.md,
// "Ranks"). A Fenwick tree of free counts: rank, select and take in O(log n).
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptet::codec {

class FreeIds {
public:
    bool ready() const { return ready_; }
    // All of [0, n) free.
    void reset(std::size_t n) {
        size_ = n;
        ready_ = true;
        free_ = n;
        tree_.assign(n + 1, 0);
        for (std::size_t i = 1; i <= n; ++i) {
            tree_[i] += 1;
            const std::size_t up = i + (i & (~i + 1));
            if (up <= n) tree_[up] += tree_[i];
        }
    }
    std::size_t size() const { return size_; }
    std::size_t free_count() const { return free_; }
    // Free ids below x (x <= size()).
    std::size_t rank(std::size_t x) const {
        std::size_t r = 0;
        for (std::size_t i = x; i > 0; i -= i & (~i + 1)) r += tree_[i];
        return r;
    }
    bool is_free(std::size_t x) const { return rank(x + 1) - rank(x) == 1; }
    // The free id with exactly r free ids below it (r < free_count()).
    std::size_t select(std::size_t r) const {
        std::size_t pos = 0;
        std::size_t step = 1;
        while (step * 2 <= size_) step *= 2;
        for (; step > 0; step /= 2) {
            if (pos + step <= size_ && tree_[pos + step] <= r) {
                pos += step;
                r -= tree_[pos];
            }
        }
        return pos;  // 0-based: the (pos + 1)-th position holds the id
    }
    // Marks free id x as taken (x < size(), is_free(x)), or a taken one as free again.
    void take(std::size_t x) {
        for (std::size_t i = x + 1; i <= size_; i += i & (~i + 1)) --tree_[i];
        --free_;
    }
    void give_back(std::size_t x) {
        for (std::size_t i = x + 1; i <= size_; i += i & (~i + 1)) ++tree_[i];
        ++free_;
    }

private:
    std::size_t size_ = 0;
    std::size_t free_ = 0;
    bool ready_ = false;
    std::vector<std::uint32_t> tree_;
};

}  // namespace ptet::codec
