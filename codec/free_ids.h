#pragma once
// The input ids not yet given to any vertex (or tet) of the replay. Stream 2 codes an input id
// by its rank among the free ones, so ids already taken cost no code space (spec/FORMAT.md,
// "Ranks"). One bit per id, and a Fenwick tree of the free counts of 256-id blocks: the tree
// is small enough to stay in cache, so rank, select and take cost a few cache lines each.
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
        free_ = n;
        ready_ = true;
        words_.assign((n + 63) / 64, ~std::uint64_t(0));
        if (n % 64 != 0) words_.back() = (std::uint64_t(1) << (n % 64)) - 1;
        const std::size_t blocks = (words_.size() + kBlockWords - 1) / kBlockWords;
        tree_.assign(blocks + 1, 0);
        for (std::size_t b = 0; b < blocks; ++b) {
            std::uint32_t count = 0;
            for (std::size_t w = b * kBlockWords; w < words_.size() && w < (b + 1) * kBlockWords; ++w) count += popcount(words_[w]);
            tree_[b + 1] += count;
            const std::size_t up = (b + 1) + ((b + 1) & (~(b + 1) + 1));
            if (up <= blocks) tree_[up] += tree_[b + 1];
        }
        top_ = 1;
        while (top_ * 2 <= blocks) top_ *= 2;
    }
    std::size_t size() const { return size_; }
    std::size_t free_count() const { return free_; }
    // Free ids below x (x <= size()).
    std::size_t rank(std::size_t x) const {
        const std::size_t word = x / 64, block = word / kBlockWords;
        std::size_t r = 0;
        for (std::size_t i = block; i > 0; i -= i & (~i + 1)) r += tree_[i];
        for (std::size_t w = block * kBlockWords; w < word; ++w) r += popcount(words_[w]);
        if (x % 64 != 0) r += popcount(words_[word] & ((std::uint64_t(1) << (x % 64)) - 1));
        return r;
    }
    bool is_free(std::size_t x) const { return (words_[x / 64] >> (x % 64)) & 1u; }
    // The free id with exactly r free ids below it (r < free_count()).
    std::size_t select(std::size_t r) const {
        std::size_t block = 0;  // blocks before the one holding the id
        for (std::size_t step = top_; step > 0; step /= 2) {
            if (block + step < tree_.size() && tree_[block + step] <= r) {
                block += step;
                r -= tree_[block];
            }
        }
        std::size_t w = block * kBlockWords;
        for (;; ++w) {
            const std::size_t c = popcount(words_[w]);
            if (r < c) break;
            r -= c;
        }
        return w * 64 + select_in_word(words_[w], static_cast<std::uint32_t>(r));
    }
    // Marks free id x as taken (x < size(), is_free(x)).
    void take(std::size_t x) {
        words_[x / 64] &= ~(std::uint64_t(1) << (x % 64));
        for (std::size_t i = x / 64 / kBlockWords + 1; i < tree_.size(); i += i & (~i + 1)) --tree_[i];
        --free_;
    }

private:
    static constexpr std::size_t kBlockWords = 4;
    // Bit counting without a library call (the baseline x86-64 target has no popcnt): the set
    // bits of each byte of v, in that byte.
    static std::uint64_t byte_counts(std::uint64_t v) {
        v = v - ((v >> 1) & 0x5555555555555555ull);
        v = (v & 0x3333333333333333ull) + ((v >> 2) & 0x3333333333333333ull);
        return (v + (v >> 4)) & 0x0F0F0F0F0F0F0F0Full;
    }
    static std::uint32_t popcount(std::uint64_t v) { return static_cast<std::uint32_t>((byte_counts(v) * 0x0101010101010101ull) >> 56); }
    static int lowest_bit(std::uint64_t v) { return __builtin_ctzll(v); }
    // The position of set bit r (0: the lowest) of v, which has more than r: its byte found
    // from the running byte counts, then at most 7 bits dropped within the byte.
    static std::size_t select_in_word(std::uint64_t v, std::uint32_t r) {
        const std::uint64_t running = byte_counts(v) * 0x0101010101010101ull;  // byte i: set bits in bytes 0..i
        int byte = 0;
        while (((running >> (8 * byte)) & 0xFF) <= r) ++byte;
        if (byte > 0) r -= static_cast<std::uint32_t>((running >> (8 * (byte - 1))) & 0xFF);
        std::uint64_t bits = (v >> (8 * byte)) & 0xFF;
        for (; r > 0; --r) bits &= bits - 1;
        return static_cast<std::size_t>(8 * byte + lowest_bit(bits));
    }

    std::size_t size_ = 0;
    std::size_t free_ = 0;
    std::size_t top_ = 1;
    bool ready_ = false;
    std::vector<std::uint64_t> words_;
    std::vector<std::uint32_t> tree_;  // Fenwick tree over the blocks' free counts, 1-based
};

}  // namespace ptet::codec
