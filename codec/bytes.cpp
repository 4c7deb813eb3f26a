#include "codec/bytes.h"

#include "codec/codec_constants.h"
#include "common/error.h"

#include <zlib.h>

#include <limits>

namespace ptet::codec {

void put_varint(std::vector<std::uint8_t>& out, std::uint64_t value) {
    while (value >= 0x80) {
        out.push_back(static_cast<std::uint8_t>(value | 0x80));
        value >>= 7;
    }
    out.push_back(static_cast<std::uint8_t>(value));
}

void ByteReader::fail(const std::string& message) const {
    throw Error(what_ + ": byte " + std::to_string(position_) + ": " + message);
}

std::uint8_t ByteReader::byte() {
    if (position_ >= size_) fail("expected another byte, found the end of the data");
    return data_[position_++];
}

std::uint64_t ByteReader::varint() {
    std::uint64_t value = 0;
    for (int shift = 0; shift < 64; shift += 7) {
        const std::uint8_t b = byte();
        if (shift == 63 && (b & 0x7E) != 0) fail("varint overflows 64 bits");
        value |= static_cast<std::uint64_t>(b & 0x7F) << shift;
        if ((b & 0x80) == 0) return value;
    }
    fail("varint longer than 10 bytes");
}

const std::uint8_t* ByteReader::take(std::uint64_t count) {
    if (count > remaining()) {
        fail("expected " + std::to_string(count) + " more bytes, found " + std::to_string(remaining()));
    }
    const std::uint8_t* p = data_ + position_;
    position_ += static_cast<std::size_t>(count);
    return p;
}

std::vector<std::uint8_t> deflate_bytes(const std::vector<std::uint8_t>& bytes) {
    if (bytes.empty()) return {};
    uLongf bound = compressBound(static_cast<uLong>(bytes.size()));
    std::vector<std::uint8_t> out(bound);
    if (compress2(out.data(), &bound, bytes.data(), static_cast<uLong>(bytes.size()), 9) != Z_OK) {
        throw std::runtime_error("deflate failed");
    }
    out.resize(bound);
    return out;
}

std::vector<std::uint8_t> inflate_exact(const std::uint8_t* data, std::size_t size, std::size_t expected,
                                        const std::string& what) {
    if (expected == 0) {
        if (size != 0) throw Error(what + ": expected an empty section, found " + std::to_string(size) + " bytes");
        return {};
    }
    if (expected > kMaxSectionBytes * 4) throw Error(what + ": section too large");
    std::vector<std::uint8_t> out(expected);
    z_stream zs{};
    if (inflateInit(&zs) != Z_OK) throw std::runtime_error("inflateInit failed");
    zs.next_in = const_cast<Bytef*>(data);
    zs.avail_in = static_cast<uInt>(size);
    zs.next_out = out.data();
    zs.avail_out = static_cast<uInt>(expected);
    const int rc = inflate(&zs, Z_FINISH);
    const std::size_t produced = expected - zs.avail_out;
    const std::size_t left = zs.avail_in;
    inflateEnd(&zs);
    if (rc != Z_STREAM_END) {
        if (rc == Z_BUF_ERROR && zs.avail_out == 0) {
            throw Error(what + ": expected " + std::to_string(expected) + " bytes after inflating, found more");
        }
        throw Error(what + ": damaged zlib stream (inflated " + std::to_string(produced) + " of " +
                    std::to_string(expected) + " bytes)");
    }
    if (produced != expected) {
        throw Error(what + ": expected " + std::to_string(expected) + " bytes after inflating, found " +
                    std::to_string(produced));
    }
    if (left != 0) throw Error(what + ": " + std::to_string(left) + " trailing bytes after the zlib stream");
    return out;
}

std::vector<std::uint8_t> pack_planes(const std::vector<std::uint64_t>& residuals, std::size_t rows, std::size_t width) {
    if (rows == 0 || width == 0) return {};
    std::vector<std::uint8_t> planes(rows * width * 8);
    std::size_t o = 0;
    for (std::size_t c = 0; c < width; ++c) {
        for (int b = 7; b >= 0; --b) {
            for (std::size_t r = 0; r < rows; ++r) {
                planes[o++] = static_cast<std::uint8_t>(residuals[r * width + c] >> (8 * b));
            }
        }
    }
    return deflate_bytes(planes);
}

std::vector<std::uint64_t> unpack_planes(const std::uint8_t* data, std::size_t size, std::size_t rows,
                                         std::size_t width, const std::string& what) {
    if (rows != 0 && width > std::numeric_limits<std::size_t>::max() / 8 / rows) throw Error(what + ": section too large");
    const std::vector<std::uint8_t> planes = inflate_exact(data, size, rows * width * 8, what);
    std::vector<std::uint64_t> residuals(rows * width, 0);
    std::size_t o = 0;
    for (std::size_t c = 0; c < width; ++c) {
        for (int b = 7; b >= 0; --b) {
            for (std::size_t r = 0; r < rows; ++r) {
                residuals[r * width + c] |= static_cast<std::uint64_t>(planes[o++]) << (8 * b);
            }
        }
    }
    return residuals;
}

}  // namespace ptet::codec
