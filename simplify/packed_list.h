#pragma once
// A growable list of trivially copyable values that costs one pointer while it is empty. The
// simplifier keeps several lists per vertex (its tets, its boundary triangles, its crease
// neighbours, the edges refused there), most of them short and many empty; a std::vector's
// 24-byte header for each would be a tenth of the simplifier's memory on a small mesh.
// The size and capacity sit in front of the values, in the same allocation.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>

namespace ptet {

template <class T>
class PackedList {
    static_assert(std::is_trivially_copyable<T>::value, "values are moved with memcpy");
    static_assert(alignof(T) <= 8, "values follow an 8-byte header");

public:
    PackedList() = default;
    PackedList(const PackedList& other) { assign(other); }
    PackedList(PackedList&& other) noexcept : block_(std::exchange(other.block_, nullptr)) {}
    PackedList& operator=(const PackedList& other) {
        if (this != &other) {
            release();
            assign(other);
        }
        return *this;
    }
    PackedList& operator=(PackedList&& other) noexcept {
        if (this != &other) {
            release();
            block_ = std::exchange(other.block_, nullptr);
        }
        return *this;
    }
    ~PackedList() { release(); }

    std::size_t size() const { return block_ ? block_->size : 0; }
    std::size_t capacity() const { return block_ ? block_->capacity : 0; }
    bool empty() const { return size() == 0; }

    T* begin() { return data(); }
    T* end() { return data() + size(); }
    const T* begin() const { return data(); }
    const T* end() const { return data() + size(); }
    T& operator[](std::size_t i) { return data()[i]; }
    const T& operator[](std::size_t i) const { return data()[i]; }
    T& back() { return data()[size() - 1]; }

    void push_back(const T& value) {
        const T copy = value;  // `value` may live in this list
        if (size() == capacity()) reallocate(std::max<std::size_t>(4, 2 * capacity()));
        data()[block_->size++] = copy;
    }
    void pop_back() { --block_->size; }
    void reserve(std::size_t n) {
        if (n > capacity()) reallocate(n);
    }
    // Keeps the first n values (n <= size()), as after std::remove_if.
    void truncate(std::size_t n) {
        if (block_) block_->size = static_cast<std::uint32_t>(n);
    }
    void clear() { truncate(0); }
    // Empties the list and gives its memory back.
    void release() {
        std::free(block_);
        block_ = nullptr;
    }

private:
    struct alignas(8) Header {
        std::uint32_t size, capacity;
    };

    T* data() const { return block_ ? reinterpret_cast<T*>(block_ + 1) : nullptr; }

    void reallocate(std::size_t capacity) {
        if (capacity > std::numeric_limits<std::uint32_t>::max()) throw std::bad_alloc();
        void* grown = std::realloc(block_, sizeof(Header) + capacity * sizeof(T));
        if (!grown) throw std::bad_alloc();
        const bool fresh = block_ == nullptr;
        block_ = static_cast<Header*>(grown);
        if (fresh) block_->size = 0;
        block_->capacity = static_cast<std::uint32_t>(capacity);
    }

    void assign(const PackedList& other) {
        if (other.empty()) return;
        reallocate(other.size());
        std::memcpy(static_cast<void*>(data()), other.data(), other.size() * sizeof(T));
        block_->size = static_cast<std::uint32_t>(other.size());
    }

    Header* block_ = nullptr;
};

}  // namespace ptet
