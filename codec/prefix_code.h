#pragma once
// Static prefix codes over a bit stream (spec/FORMAT.md 4.11), for what must decode fastest: a
// symbol is one table lookup, and raw bits (noise, such as vertex ids or the low bits of a
// value's difference) are read as they lie, where a range coder takes a step per bit. Codes are
// canonical, at most kMaxCodeBits long, described by their lengths; bits are packed least
// significant first.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace ptet::codec {

constexpr int kMaxCodeBits = 10;
constexpr int kCodeLengthBits = 4;  // each symbol's code length (0: unused) in a table

class BitWriter {
public:
    // The low `count` bits of `value` (count <= 32).
    void put(std::uint64_t value, int count) {
        acc_ |= (value & ((std::uint64_t(1) << count) - 1)) << fill_;
        fill_ += count;
        while (fill_ >= 8) {
            out_.push_back(static_cast<std::uint8_t>(acc_));
            acc_ >>= 8;
            fill_ -= 8;
        }
    }
    // The low `count` bits of `value` (count <= 64), the low 32 first: what BitReader::bits_long reads.
    void put_long(std::uint64_t value, int count) {
        put(value, count < 32 ? count : 32);
        if (count > 32) put(value >> 32, count - 32);
    }
    // The bytes, the last one padded with zero bits; the writer is empty again.
    std::vector<std::uint8_t> finish() {
        if (fill_ > 0) out_.push_back(static_cast<std::uint8_t>(acc_));
        acc_ = 0;
        fill_ = 0;
        std::vector<std::uint8_t> done;
        done.swap(out_);  // the writer starts again empty
        return done;
    }

private:
    std::vector<std::uint8_t> out_;
    std::uint64_t acc_ = 0;
    int fill_ = 0;
};

// Reads past the end as zero bits and notes it (overran), so a damaged stream cannot read
// outside its bytes; callers check overran() before trusting what they read.
class BitReader {
public:
    BitReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
    // The next 57 bits at least, not consumed.
    std::uint64_t peek() const {
        const std::size_t byte = static_cast<std::size_t>(position_ >> 3);
        std::uint64_t window = 0;
        if (byte + 8 <= size_) {
            std::memcpy(&window, data_ + byte, 8);  // little-endian hosts (x86-64, aarch64)
        } else {
            for (std::size_t i = 0; i < 8 && byte + i < size_; ++i) window |= static_cast<std::uint64_t>(data_[byte + i]) << (8 * i);
        }
        return window >> (position_ & 7);
    }
    void skip(int count) { position_ += static_cast<std::uint64_t>(count); }
    std::uint32_t bits(int count) {  // count <= 32
        const auto v = static_cast<std::uint32_t>(peek() & ((std::uint64_t(1) << count) - 1));
        skip(count);
        return v;
    }
    std::uint64_t bits_long(int count) {  // count <= 64
        if (count <= 57) {
            const std::uint64_t v = count == 0 ? 0 : peek() & (~std::uint64_t(0) >> (64 - count));
            skip(count);
            return v;
        }
        const std::uint64_t low = bits(32);
        return low | static_cast<std::uint64_t>(bits(count - 32)) << 32;
    }
    bool overran() const { return position_ > 8 * static_cast<std::uint64_t>(size_); }
    // Whole stream read: every byte used, and the padding of the last one zero.
    bool consumed_exactly() const {
        if ((position_ + 7) / 8 != size_) return false;
        return (position_ & 7) == 0 || (data_[size_ - 1] >> (position_ & 7)) == 0;
    }

private:
    const std::uint8_t* data_;
    std::size_t size_;
    std::uint64_t position_ = 0;  // in bits
};

// Code lengths (at most kMaxCodeBits) for symbols seen `counts` times; unseen symbols get 0.
std::vector<std::uint8_t> code_lengths(const std::vector<std::uint64_t>& counts);

class PrefixEncoder {
public:
    explicit PrefixEncoder(std::vector<std::uint8_t> lengths);
    void write_lengths(BitWriter& out) const;
    void put(BitWriter& out, std::uint32_t symbol) const { out.put(code_[symbol], length_[symbol]); }  // a symbol it has

private:
    std::vector<std::uint8_t> length_;
    std::vector<std::uint32_t> code_;  // bit-reversed, to be written least significant first
};

class PrefixDecoder {
public:
    // Reads the lengths of an `alphabet`-symbol code; false if they do not form a prefix code.
    bool read(BitReader& in, std::size_t alphabet);
    // The next symbol, or -1 for bits that start no code of this table.
    int get(BitReader& in) const {
        const std::uint16_t e = table_[static_cast<std::size_t>(in.peek() & ((1u << kMaxCodeBits) - 1))];
        in.skip(e & 15);
        return (e & 15) == 0 ? -1 : static_cast<int>(e >> 4);
    }

private:
    std::vector<std::uint16_t> table_;  // by the next kMaxCodeBits bits: symbol << 4 | length (0: none)
};

}  // namespace ptet::codec
