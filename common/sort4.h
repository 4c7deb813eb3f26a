#pragma once
// Four keys sorted by a network of five compare-exchanges: no branch on the keys, which is what
// the corner sorts of a tet (a value packed with its position or id) spend their time on.
#include <algorithm>
#include <cstdint>

namespace ptet {

inline void sort4(std::uint64_t (&k)[4]) {
    const auto exchange = [&k](int i, int j) {
        const std::uint64_t lo = std::min(k[i], k[j]), hi = std::max(k[i], k[j]);
        k[i] = lo;
        k[j] = hi;
    };
    exchange(0, 1);
    exchange(2, 3);
    exchange(0, 2);
    exchange(1, 3);
    exchange(1, 2);
}

}  // namespace ptet
