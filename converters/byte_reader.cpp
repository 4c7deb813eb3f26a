#include "converters/byte_reader.h"

#include "common/error.h"
#include "common/text_scanner.h"

#include <algorithm>
#include <cctype>
#include <fstream>

namespace ptet {

std::string printable(std::string s) {
    for (char& c : s) {
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = '?';
    }
    return s;
}

ByteReader::ByteReader(const std::string& path) : path_(path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) fail(path, "", "expected a readable file, found none");
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) fail(path, "", "expected a readable file, found one whose size is unknown");
    data_.resize(static_cast<std::size_t>(size));
    in.seekg(0);
    if (size > 0 && !in.read(&data_[0], size)) fail(path, "", "expected to read " + std::to_string(size) + " bytes, found fewer");
}

void ByteReader::fail_here(const std::string& what) const {
    const auto line = std::count(data_.begin(), data_.begin() + static_cast<std::ptrdiff_t>(std::min(pos_, data_.size())), '\n') + 1;
    fail(path_, (section_.empty() ? "" : section_ + ", ") + "line " + std::to_string(line), what);
}

std::string ByteReader::found_here() const {
    if (pos_ >= data_.size()) return "the end of the file";
    std::size_t end = pos_;
    while (end < data_.size() && end - pos_ < 24 && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
    return "'" + printable(data_.substr(pos_, end - pos_)) + "'";
}

void ByteReader::skip_space() {
    for (;;) {
        while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
        if (!hash_comments_ || pos_ >= data_.size() || data_[pos_] != '#') return;
        ++pos_;
        comments_.push_back(rest_of_line());
    }
}

bool ByteReader::at_end() {
    skip_space();
    return pos_ >= data_.size();
}

std::string_view ByteReader::token_view(const std::string& what) {
    skip_space();
    if (pos_ >= data_.size()) fail_here("expected " + what + ", found the end of the file");
    const std::size_t begin = pos_;
    while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    if (const std::size_t length = pos_ - begin; length > kLongestToken) {
        pos_ = begin;
        fail_here("expected " + what + ", found " + std::to_string(length) + " bytes without a space, starting " + found_here());
    }
    return std::string_view(data_.data() + begin, pos_ - begin);
}

std::int64_t ByteReader::integer(const std::string& what, std::int64_t least, std::int64_t most) {
    skip_space();
    const std::size_t at = pos_;
    std::int64_t v;
    if (!parse_integer(token_view(what), v) || v < least || v > most) {
        pos_ = at;
        fail_here("expected " + what + " (a whole number from " + std::to_string(least) +
                  (most < std::numeric_limits<std::int64_t>::max() ? " to " + std::to_string(most) : "") + "), found " + found_here());
    }
    return v;
}

double ByteReader::real(const std::string& what) {
    skip_space();
    const std::size_t at = pos_;
    double x;
    if (!parse_real(token_view(what), x)) {
        pos_ = at;
        fail_here("expected " + what + " (a number), found " + found_here());
    }
    return x;
}

std::string ByteReader::rest_of_line() {
    const std::size_t begin = pos_;
    while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
    std::string text = data_.substr(begin, pos_ - begin);
    if (pos_ < data_.size()) ++pos_;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    return text;
}

void ByteReader::to_next_line() {
    while (pos_ < data_.size() && (data_[pos_] == ' ' || data_[pos_] == '\t' || data_[pos_] == '\r')) ++pos_;
    if (pos_ < data_.size() && data_[pos_] == '\n') ++pos_;
}

}  // namespace ptet
