#include "common/text_scanner.h"

#include "common/error.h"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace ptet {

TextScanner::TextScanner(const std::string& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) fail(path, "", "cannot open the file for reading");
    std::error_code ec;
    file_size_ = std::filesystem::file_size(path, ec);
    if (ec) file_size_ = 0;
}

bool TextScanner::next_line() {
    while (std::getline(in_, line_)) {
        ++line_number_;
        tokens_.clear();
        std::string_view text(line_);
        const auto hash = text.find('#');
        if (hash != std::string_view::npos) {
            std::string_view comment = text.substr(hash + 1);
            text = text.substr(0, hash);
            if (text.find_first_not_of(" \t\r,") == std::string_view::npos) {
                comments_.emplace_back(comment);
            }
        }
        std::size_t i = 0;
        while (i < text.size()) {
            while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' ||
                                       text[i] == ',')) {
                ++i;
            }
            std::size_t j = i;
            while (j < text.size() && text[j] != ' ' && text[j] != '\t' && text[j] != '\r' &&
                   text[j] != ',') {
                ++j;
            }
            if (j > i) tokens_.emplace_back(text.substr(i, j - i));
            i = j;
        }
        for (char c : line_) {
            // Binary junk: a text format never holds NUL or other control bytes.
            const auto u = static_cast<unsigned char>(c);
            if (u == 0 || (u < 32 && c != '\t' && c != '\r' && c != '\n')) {
                fail_here("expected text, found binary data");
            }
        }
        if (!tokens_.empty()) return true;
    }
    tokens_.clear();
    return false;
}

void TextScanner::require_line(const std::string& what) {
    if (!next_line()) {
        fail(path_, "line " + std::to_string(line_number_ + 1),
             "expected " + what + ", found the end of the file");
    }
}

void TextScanner::require_tokens(std::size_t count, const std::string& what) const {
    if (tokens_.size() < count) {
        fail_here("expected " + what + " (" + std::to_string(count) + " values), found " +
                  std::to_string(tokens_.size()));
    }
}

std::int64_t TextScanner::integer(std::size_t i, const std::string& what) const {
    if (i >= tokens_.size()) {
        fail_here("expected " + what + ", found the end of the line");
    }
    std::int64_t value = 0;
    if (!parse_integer(tokens_[i], value)) {
        fail_here("expected " + what + " (an integer), found '" + tokens_[i] + "'");
    }
    return value;
}

double TextScanner::real(std::size_t i, const std::string& what) const {
    if (i >= tokens_.size()) {
        fail_here("expected " + what + ", found the end of the line");
    }
    double value = 0;
    if (!parse_real(tokens_[i], value)) {
        fail_here("expected " + what + " (a number), found '" + tokens_[i] + "'");
    }
    return value;
}

void TextScanner::fail_here(const std::string& what) const {
    fail(path_, "line " + std::to_string(line_number_), what);
}

bool parse_integer(std::string_view token, std::int64_t& value) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    const auto* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    return result.ec == std::errc() && result.ptr == end && !token.empty();
}

bool parse_real(std::string_view token, double& value) {
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    const auto* end = token.data() + token.size();
    const auto result = std::from_chars(token.data(), end, value);
    // from_chars also parses "nan" and "inf"; callers check finiteness where it matters.
    return result.ec == std::errc() && result.ptr == end && !token.empty();
}

}  // namespace ptet
