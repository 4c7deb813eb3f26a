#include "codec/prefix_code.h"

#include <algorithm>
#include <functional>
#include <queue>
#include <utility>

namespace ptet::codec {

namespace {

// Huffman code lengths of the nonzero counts (0 for the others), unlimited.
std::vector<int> huffman_lengths(const std::vector<std::uint64_t>& counts) {
    const std::size_t n = counts.size();
    std::vector<int> lengths(n, 0);
    // Nodes 0..n-1 are the symbols; merged nodes follow, each with its parent.
    std::vector<std::size_t> parent;
    using Item = std::pair<std::uint64_t, std::size_t>;  // (count, node)
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
    for (std::size_t s = 0; s < n; ++s) {
        if (counts[s] > 0) queue.emplace(counts[s], s);
    }
    parent.assign(n, 0);
    if (queue.size() == 1) {
        lengths[queue.top().second] = 1;  // a code of one symbol still takes a bit
        return lengths;
    }
    while (queue.size() > 1) {
        const Item a = queue.top();
        queue.pop();
        const Item b = queue.top();
        queue.pop();
        const std::size_t node = parent.size();
        parent.push_back(node);  // the root points at itself until merged
        parent[a.second] = node;
        parent[b.second] = node;
        queue.emplace(a.first + b.first, node);
    }
    for (std::size_t s = 0; s < n; ++s) {
        if (counts[s] == 0) continue;
        int depth = 0;
        for (std::size_t x = s; parent[x] != x; x = parent[x]) ++depth;
        lengths[s] = depth;
    }
    return lengths;
}

// Canonical codes from lengths: by length, then symbol; returned bit-reversed. Empty if the
// lengths over-subscribe the code space.
std::vector<std::uint32_t> canonical_codes(const std::vector<std::uint8_t>& lengths) {
    std::vector<std::uint32_t> count(kMaxCodeBits + 1, 0), next(kMaxCodeBits + 2, 0);
    for (std::uint8_t l : lengths) ++count[l];
    count[0] = 0;
    std::uint64_t space = 0;  // in units of 2^-kMaxCodeBits
    for (int l = 1; l <= kMaxCodeBits; ++l) space += static_cast<std::uint64_t>(count[l]) << (kMaxCodeBits - l);
    if (space > (std::uint64_t(1) << kMaxCodeBits)) return {};
    std::uint32_t code = 0;
    for (int l = 1; l <= kMaxCodeBits; ++l) {
        code = (code + count[l - 1]) << 1;
        next[l] = code;
    }
    std::vector<std::uint32_t> codes(lengths.size(), 0);
    for (std::size_t s = 0; s < lengths.size(); ++s) {
        const int l = lengths[s];
        if (l == 0) continue;
        const std::uint32_t c = next[l]++;
        std::uint32_t reversed = 0;
        for (int i = 0; i < l; ++i) reversed |= ((c >> i) & 1u) << (l - 1 - i);
        codes[s] = reversed;
    }
    return codes;
}

}  // namespace

std::vector<std::uint8_t> code_lengths(const std::vector<std::uint64_t>& counts) {
    // Too long a code: halve the counts (keeping every seen symbol) until none is.
    std::vector<std::uint64_t> scaled = counts;
    for (;;) {
        const std::vector<int> lengths = huffman_lengths(scaled);
        if (*std::max_element(lengths.begin(), lengths.end()) <= kMaxCodeBits) {
            return std::vector<std::uint8_t>(lengths.begin(), lengths.end());
        }
        for (auto& c : scaled) {
            if (c > 0) c = std::max<std::uint64_t>(1, c / 2);
        }
    }
}

PrefixEncoder::PrefixEncoder(std::vector<std::uint8_t> lengths) : length_(std::move(lengths)), code_(canonical_codes(length_)) {}

void PrefixEncoder::write_lengths(BitWriter& out) const {
    for (std::uint8_t l : length_) out.put(l, kCodeLengthBits);
}

bool PrefixDecoder::read(BitReader& in, std::size_t alphabet) {
    std::vector<std::uint8_t> lengths(alphabet);
    for (auto& l : lengths) {
        l = static_cast<std::uint8_t>(in.bits(kCodeLengthBits));
        if (l > kMaxCodeBits) return false;
    }
    if (in.overran()) return false;
    const std::vector<std::uint32_t> codes = canonical_codes(lengths);
    if (codes.empty()) return false;
    table_.assign(std::size_t(1) << kMaxCodeBits, 0);
    for (std::size_t s = 0; s < alphabet; ++s) {
        const int l = lengths[s];
        if (l == 0) continue;
        for (std::uint32_t high = 0; high < (1u << (kMaxCodeBits - l)); ++high) {
            table_[codes[s] | (high << l)] = static_cast<std::uint16_t>(s << 4 | static_cast<std::size_t>(l));
        }
    }
    return true;
}

}  // namespace ptet::codec
