#pragma once
// A whole file in memory and a read position, for the formats that mix text and binary (legacy
// VTK, Gmsh MSH, Medit): whitespace-separated tokens, lines, and failures that name the line.
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace ptet {

// Bytes that would garble a message, as '?'.
std::string printable(std::string s);

class ByteReader {
protected:
    explicit ByteReader(const std::string& path);  // reads the whole file; fails naming it

    // "FILE: [SECTION, ]line N: what", N the line of the position.
    [[noreturn]] void fail_here(const std::string& what) const;
    // The token at the position, quoted and printable, or "the end of the file".
    std::string found_here() const;
    void skip_space();
    bool at_end();  // after white space
    // The next token, at most kLongestToken bytes; at the end of the file a failure saying `what`
    // was expected. The view lives as long as the reader.
    std::string_view token_view(const std::string& what);
    std::string token(const std::string& what) { return std::string(token_view(what)); }
    // The next token as a whole number in [least, most], or as a number; else a failure showing
    // what is there instead.
    std::int64_t integer(const std::string& what, std::int64_t least = 0,
                         std::int64_t most = std::numeric_limits<std::int64_t>::max());
    double real(const std::string& what);
    std::string rest_of_line();  // without its end (LF or CR LF)
    void to_next_line();         // past spaces and the line's end: where binary data begins
    std::size_t left() const { return data_.size() - (pos_ < data_.size() ? pos_ : data_.size()); }

    // Keywords, numbers and names are short; binary data read as a token is not.
    static constexpr std::size_t kLongestToken = 4096;

    std::string path_;
    std::string data_;
    std::size_t pos_ = 0;
    std::string section_;  // named in failures when set
    // Formats with '#' comments to the end of the line (Medit): skip_space passes over them and
    // keeps their text, without the '#', in comments_.
    bool hash_comments_ = false;
    std::vector<std::string> comments_;
};

}  // namespace ptet
