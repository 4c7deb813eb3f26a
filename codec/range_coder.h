#pragma once
// Binary adaptive range coder (the LZMA scheme: 11-bit probabilities, shift-5 adaptation,
// carry propagation through a cached byte) and the small models built on it. Both sides of
// the vsplit stream use these; spec/FORMAT.md section "Range coder" is the normative text.
//
// The decoder never reads outside its buffer: past the end it sees zero bytes and counts
// them, so a caller checks consumed_exactly() once the section is decoded.
#include "codec/prefix_code.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace ptet::codec {

constexpr int kProbBits = 11;
constexpr std::uint16_t kProbOne = 1u << kProbBits;
constexpr std::uint16_t kProbInit = kProbOne / 2;
constexpr int kAdaptShift = 5;
constexpr std::uint32_t kTopValue = 1u << 24;

class RangeEncoder {
public:
    void bit(std::uint16_t& prob, unsigned value) {
        const std::uint32_t bound = (range_ >> kProbBits) * prob;
        if (value == 0) {
            range_ = bound;
            prob = static_cast<std::uint16_t>(prob + ((kProbOne - prob) >> kAdaptShift));
        } else {
            low_ += bound;
            range_ -= bound;
            prob = static_cast<std::uint16_t>(prob - (prob >> kAdaptShift));
        }
        normalize();
    }
    // `count` (<= 32) equiprobable bits of `value`, most significant first.
    void direct(std::uint32_t value, int count) {
        for (int i = count - 1; i >= 0; --i) {
            range_ >>= 1;
            if ((value >> i) & 1u) low_ += range_;
            normalize();
        }
    }
    std::vector<std::uint8_t> finish() {
        for (int i = 0; i < 5; ++i) shift_low();
        return std::move(out_);
    }

private:
    void normalize() {
        while (range_ < kTopValue) {
            range_ <<= 8;
            shift_low();
        }
    }
    void shift_low() {
        if (static_cast<std::uint32_t>(low_) < 0xFF000000u || (low_ >> 32) != 0) {
            const auto carry = static_cast<std::uint8_t>(low_ >> 32);
            std::uint8_t byte = cache_;
            do {
                out_.push_back(static_cast<std::uint8_t>(byte + carry));
                byte = 0xFF;
            } while (--cache_size_ != 0);
            cache_ = static_cast<std::uint8_t>(low_ >> 24);
        }
        ++cache_size_;
        low_ = (low_ & 0x00FFFFFFu) << 8;
    }

    std::uint64_t low_ = 0;
    std::uint32_t range_ = 0xFFFFFFFFu;
    std::uint8_t cache_ = 0;
    std::uint64_t cache_size_ = 1;
    std::vector<std::uint8_t> out_;
};

class RangeDecoder {
public:
    RangeDecoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {
        for (int i = 0; i < 5; ++i) code_ = (code_ << 8) | next_byte();
    }
    unsigned bit(std::uint16_t& prob) {
        const std::uint32_t bound = (range_ >> kProbBits) * prob;
        unsigned value;
        if (code_ < bound) {
            range_ = bound;
            prob = static_cast<std::uint16_t>(prob + ((kProbOne - prob) >> kAdaptShift));
            value = 0;
        } else {
            code_ -= bound;
            range_ -= bound;
            prob = static_cast<std::uint16_t>(prob - (prob >> kAdaptShift));
            value = 1;
        }
        normalize();
        return value;
    }
    std::uint32_t direct(int count) {
        std::uint32_t value = 0;
        // Without branches: these bits are noise, a branch on them would mispredict half the time.
        for (int i = 0; i < count; ++i) {
            range_ >>= 1;
            const std::uint32_t b = code_ >= range_ ? 1u : 0u;
            code_ -= range_ & (0u - b);
            value = (value << 1) | b;
            normalize();
        }
        return value;
    }
    // The encoder's flush writes exactly the bytes this decoder reads.
    bool consumed_exactly() const { return position_ == size_; }
    bool overran() const { return position_ > size_; }
    // What a section's decoder must be once done: not past its end, and at it exactly if the
    // whole section was to be decoded (`whole`).
    bool consistent(bool whole) const { return !overran() && (!whole || consumed_exactly()); }

private:
    std::uint32_t next_byte() {
        const std::uint32_t b = position_ < size_ ? data_[position_] : 0u;
        ++position_;
        return b;
    }
    void normalize() {
        while (range_ < kTopValue) {
            range_ <<= 8;
            code_ = (code_ << 8) | next_byte();
        }
    }

    const std::uint8_t* data_;
    std::size_t size_;
    std::size_t position_ = 0;
    std::uint32_t code_ = 0;
    std::uint32_t range_ = 0xFFFFFFFFu;
};

// A symbol of `Bits` bits coded MSB first through a binary tree of adaptive probabilities.
template <int Bits>
struct BitTreeModel {
    std::array<std::uint16_t, (1u << Bits)> probs;
    BitTreeModel() { probs.fill(kProbInit); }

    void encode(RangeEncoder& rc, std::uint32_t symbol) {
        std::uint32_t node = 1;
        for (int i = Bits - 1; i >= 0; --i) {
            const unsigned b = (symbol >> i) & 1u;
            rc.bit(probs[node], b);
            node = (node << 1) | b;
        }
    }
    std::uint32_t decode(RangeDecoder& rc) {
        std::uint32_t node = 1;
        for (int i = 0; i < Bits; ++i) node = (node << 1) | rc.bit(probs[node]);
        return node - (1u << Bits);
    }
};

// Unsigned integers up to 2^64-1, Elias-gamma style: the bit length (0..64) through an
// adaptive tree, the two bits below the leading one adaptive per length, the rest direct.
struct UIntModel {
    BitTreeModel<7> length;
    std::array<BitTreeModel<2>, 65> high;

    // With `raw` (stream 5), the bits below the adaptive ones go there as they are, least
    // significant first, instead of as direct bits.
    void encode(RangeEncoder& rc, std::uint64_t value, BitWriter* raw = nullptr) {
        int n = 0;
        while (n < 64 && (value >> n) != 0) ++n;
        length.encode(rc, static_cast<std::uint32_t>(n));
        if (n <= 1) return;
        int rest = n - 1;  // bits below the leading one
        const int adaptive = rest < 2 ? rest : 2;
        const auto top = static_cast<std::uint32_t>((value >> (rest - adaptive)) & ((1u << adaptive) - 1));
        if (adaptive == 2) {
            high[n].encode(rc, top);
        } else {
            rc.bit(high[n].probs[1], top);
        }
        rest -= adaptive;
        if (raw) {
            raw->put_long(value, rest);
            return;
        }
        while (rest > 0) {
            const int take = rest > 16 ? 16 : rest;
            rest -= take;
            rc.direct(static_cast<std::uint32_t>((value >> rest) & ((1u << take) - 1)), take);
        }
    }
    // Returns false on a length the format does not allow (> 64).
    bool decode(RangeDecoder& rc, std::uint64_t& value, BitReader* raw = nullptr) {
        const std::uint32_t n = length.decode(rc);
        if (n > 64) return false;
        if (n <= 1) {
            value = n;
            return true;
        }
        int rest = static_cast<int>(n) - 1;
        const int adaptive = rest < 2 ? rest : 2;
        std::uint64_t v = 1;
        if (adaptive == 2) {
            v = (v << 2) | high[n].decode(rc);
        } else {
            v = (v << 1) | rc.bit(high[n].probs[1]);
        }
        rest -= adaptive;
        if (raw) {
            value = (v << rest) | raw->bits_long(rest);
            return true;
        }
        while (rest > 0) {
            const int take = rest > 16 ? 16 : rest;
            rest -= take;
            v = (v << take) | rc.direct(take);
        }
        value = v;
        return true;
    }
};

inline std::uint64_t zigzag(std::int64_t v) {
    return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
}
inline std::int64_t unzigzag(std::uint64_t v) {
    return static_cast<std::int64_t>((v >> 1) ^ (~(v & 1) + 1));
}

// Bits needed to write any value below `count` (0 for count <= 1).
inline int bits_for(std::uint64_t count) {
    int n = 0;
    while (n < 64 && count > 1 && ((count - 1) >> n) != 0) ++n;
    return n;
}

}  // namespace ptet::codec
