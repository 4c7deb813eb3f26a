#pragma once
// Byte-level pieces of the vsplit stream: LEB128 varints with bounds-checked reads, and
// value residuals stored as byte planes under deflate (spec/FORMAT.md, "Value sections").
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace ptet::codec {

void put_varint(std::vector<std::uint8_t>& out, std::uint64_t value);

// Reads from a byte range; every read is checked, failures throw ptet::Error naming `what`.
class ByteReader {
public:
    ByteReader(const std::uint8_t* data, std::size_t size, std::string what)
        : data_(data), size_(size), what_(std::move(what)) {}
    std::uint8_t byte();
    std::uint64_t varint();
    // A pointer to the next `count` bytes, which are then skipped.
    const std::uint8_t* take(std::uint64_t count);
    std::size_t remaining() const { return size_ - position_; }
    std::size_t position() const { return position_; }
    [[noreturn]] void fail(const std::string& message) const;

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t position_ = 0;
    std::string what_;
};

// rows x width residuals (row-major) -> column by column, most significant byte plane first
// over all rows -> zlib stream. Empty input gives an empty section.
std::vector<std::uint8_t> pack_planes(const std::vector<std::uint64_t>& residuals, std::size_t rows, std::size_t width);
// The inverse; throws ptet::Error (naming `what`) unless the section inflates to exactly
// rows * width * 8 bytes with nothing after the zlib stream.
std::vector<std::uint64_t> unpack_planes(const std::uint8_t* data, std::size_t size, std::size_t rows,
                                         std::size_t width, const std::string& what);

// Deflate and its exact inverse for byte arrays (also used by the archive for its index).
std::vector<std::uint8_t> deflate_bytes(const std::vector<std::uint8_t>& bytes);
std::vector<std::uint8_t> inflate_exact(const std::uint8_t* data, std::size_t size, std::size_t expected,
                                        const std::string& what);

}  // namespace ptet::codec
