// Static prefix codes and raw bits (codec/prefix_code.h, spec/FORMAT.md 4.11): what checkpoint 3
// and the two-part sections of stream 5 are written in.
#include "codec/prefix_code.h"

#include <catch2/catch.hpp>

#include <random>

using namespace ptet::codec;

TEST_CASE("prefix codes round trip symbols and raw bits, and keep to their length limit", "[archive][prefix]") {
    // Counts from Fibonacci numbers: unlimited Huffman codes would reach 30 bits.
    std::vector<std::uint64_t> counts(32, 0);
    std::uint64_t a = 1, b = 1;
    for (int s = 0; s < 31; ++s) {
        counts[s] = a;
        const std::uint64_t c = a + b;
        a = b;
        b = c;
    }
    const std::vector<std::uint8_t> lengths = code_lengths(counts);
    for (int s = 0; s < 32; ++s) {
        INFO("symbol " << s);
        CHECK(lengths[s] <= kMaxCodeBits);
        CHECK((lengths[s] == 0) == (counts[s] == 0));
    }
    const PrefixEncoder code(lengths);
    std::mt19937_64 rng(3);
    std::vector<std::pair<std::uint32_t, std::uint64_t>> written;  // symbol, then raw bits of its length
    BitWriter out;
    code.write_lengths(out);
    for (int i = 0; i < 5000; ++i) {
        const auto symbol = static_cast<std::uint32_t>(rng() % 31);
        const std::uint64_t raw = rng() & ((std::uint64_t(1) << (symbol + 1)) - 1);
        code.put(out, symbol);
        out.put(raw, static_cast<int>(symbol) + 1);
        written.emplace_back(symbol, raw);
    }
    const std::vector<std::uint8_t> bytes = out.finish();
    BitReader in(bytes.data(), bytes.size());
    PrefixDecoder decoder;
    REQUIRE(decoder.read(in, 32));
    for (const auto& [symbol, raw] : written) {
        REQUIRE(decoder.get(in) == static_cast<int>(symbol));
        REQUIRE(in.bits_long(static_cast<int>(symbol) + 1) == raw);
    }
    CHECK(!in.overran());
    CHECK(in.consumed_exactly());
    in.bits(8);
    CHECK(in.overran());
}

TEST_CASE("raw values of up to 64 bits read back whole", "[archive][prefix]") {
    std::mt19937_64 rng(8);
    std::vector<std::pair<int, std::uint64_t>> written;
    BitWriter out;
    for (int i = 0; i < 2000; ++i) {
        const int n = static_cast<int>(rng() % 65);
        const std::uint64_t v = n == 0 ? 0 : rng() >> (64 - n);
        out.put_long(v, n);
        written.emplace_back(n, v);
    }
    const std::vector<std::uint8_t> bytes = out.finish();
    BitReader in(bytes.data(), bytes.size());
    for (const auto& [n, v] : written) REQUIRE(in.bits_long(n) == v);
    CHECK(in.consumed_exactly());
}

TEST_CASE("a code of one symbol takes a bit, and bits that start no code are told apart", "[archive][prefix]") {
    std::vector<std::uint64_t> counts(17, 0);
    counts[9] = 100;
    const std::vector<std::uint8_t> lengths = code_lengths(counts);
    CHECK(lengths[9] == 1);
    BitWriter out;
    const PrefixEncoder code(lengths);
    code.write_lengths(out);
    code.put(out, 9);
    out.put(1, 1);  // the other one-bit pattern: no code
    const std::vector<std::uint8_t> bytes = out.finish();
    BitReader in(bytes.data(), bytes.size());
    PrefixDecoder decoder;
    REQUIRE(decoder.read(in, 17));
    CHECK(decoder.get(in) == 9);
    CHECK(decoder.get(in) == -1);
}

TEST_CASE("code tables that over-subscribe the code space or exceed the length limit are refused", "[archive][prefix]") {
    const auto table = [](const std::vector<int>& lengths) {
        BitWriter out;
        for (int l : lengths) out.put(static_cast<std::uint64_t>(l), kCodeLengthBits);
        return out.finish();
    };
    PrefixDecoder decoder;
    // Three codes of one bit.
    std::vector<std::uint8_t> bytes = table({1, 1, 1, 0});
    BitReader a(bytes.data(), bytes.size());
    CHECK(!decoder.read(a, 4));
    // A code of 11 bits.
    bytes = table({1, 11, 0, 0});
    BitReader b(bytes.data(), bytes.size());
    CHECK(!decoder.read(b, 4));
    // A table cut short.
    bytes = table({1, 2});
    BitReader c(bytes.data(), bytes.size());
    CHECK(!decoder.read(c, 4));
    // Complete and incomplete codes are fine.
    bytes = table({1, 2, 2, 0});
    BitReader d(bytes.data(), bytes.size());
    CHECK(decoder.read(d, 4));
    bytes = table({2, 2, 0, 0});
    BitReader e(bytes.data(), bytes.size());
    CHECK(decoder.read(e, 4));
}
