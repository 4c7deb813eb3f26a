#pragma once
// Large arrays that a replay fills once, front to back (tets, vertex rows, input ids), are
// touched page by page; at 4 KiB a page the faults alone take a tenth of an extraction. Asking
// the kernel for 2 MiB pages on such a buffer, before it is written, removes most of them.
#include <cstddef>
#include <cstdint>
#include <vector>

#ifdef __linux__
#include <sys/mman.h>
#endif

namespace ptet {

// Advises transparent huge pages for the whole 2 MiB pages inside [data, data + bytes). Only
// a hint: without support (or below 4 MiB) nothing changes.
inline void advise_huge_pages(const void* data, std::size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    constexpr std::uintptr_t kPage = std::uintptr_t(1) << 21;
    if (bytes < 2 * kPage) return;
    const auto begin = reinterpret_cast<std::uintptr_t>(data);
    const std::uintptr_t first = (begin + kPage - 1) & ~(kPage - 1), last = (begin + bytes) & ~(kPage - 1);
    if (last > first) madvise(reinterpret_cast<void*>(first), last - first, MADV_HUGEPAGE);
#else
    (void)data;
    (void)bytes;
#endif
}

// The same for a vector's reserved storage (call after reserve, before filling it).
template <class T>
void advise_huge_pages(const std::vector<T>& v) {
    advise_huge_pages(v.data(), v.capacity() * sizeof(T));
}

// `v` resized to n elements in storage advised so before it is first written.
template <class T>
void resize_in_huge_pages(std::vector<T>& v, std::size_t n) {
    v.reserve(n);
    advise_huge_pages(v);
    v.resize(n);
}

}  // namespace ptet
