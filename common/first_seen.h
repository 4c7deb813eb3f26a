#pragma once
// Keys numbered in the order they are first met. An open-addressing table of the numbers
// (linear probing, doubled when half full) over the keys themselves: finding a key is a probe or
// two, and nothing is sorted. `Hash` maps a key to 64 bits whose high half is well mixed.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace ptet {

template <class Key, class Hash>
class FirstSeen {
public:
    // Room for `expected` keys before the table first grows.
    explicit FirstSeen(std::size_t expected) {
        std::size_t capacity = 16;
        while (capacity < 2 * expected) capacity *= 2;
        table_.assign(capacity, kEmpty);
        keys_.reserve(expected);
    }

    // The number of `key`, and whether this is its first meeting (it then gets the next number).
    std::pair<std::uint32_t, bool> insert(const Key& key) {
        std::size_t at = slot_of(key);
        if (table_[at] != kEmpty) return {table_[at], false};
        if (2 * (keys_.size() + 1) > table_.size()) {
            table_.assign(2 * table_.size(), kEmpty);
            for (std::size_t i = 0; i < keys_.size(); ++i) table_[slot_of(keys_[i])] = static_cast<std::uint32_t>(i);
            at = slot_of(key);
        }
        table_[at] = static_cast<std::uint32_t>(keys_.size());
        keys_.push_back(key);
        return {table_[at], true};
    }

    // The keys by number.
    const std::vector<Key>& keys() const { return keys_; }
    std::vector<Key> take_keys() { return std::move(keys_); }

private:
    static constexpr std::uint32_t kEmpty = 0xFFFFFFFFu;

    // The slot holding `key`'s number, or the empty one where it would go.
    std::size_t slot_of(const Key& key) const {
        const std::size_t mask = table_.size() - 1;
        std::size_t at = static_cast<std::size_t>(Hash{}(key) >> 32) & mask;
        while (table_[at] != kEmpty && !(keys_[table_[at]] == key)) at = (at + 1) & mask;
        return at;
    }

    std::vector<std::uint32_t> table_;
    std::vector<Key> keys_;
};

}  // namespace ptet
