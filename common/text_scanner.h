#pragma once
// Line-by-line reading of whitespace-separated text formats (TetGen, OFF) with every failure
// reported as "FILE: line N: expected X, found Y". '#' starts a comment anywhere on a line;
// tokens are separated by spaces, tabs or commas; blank lines are skipped.
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace ptet {

class TextScanner {
public:
    explicit TextScanner(const std::string& path);

    // Reads the next line that has at least one token. Returns false at the end of the file.
    bool next_line();
    // The tokens of the current line, and the comment text of the last comment-only line seen.
    const std::vector<std::string>& tokens() const { return tokens_; }
    std::size_t line_number() const { return line_number_; }
    const std::string& path() const { return path_; }
    // Comment lines (without '#') met since the start, in order; used for the field names
    // ptet writes into TetGen headers.
    const std::vector<std::string>& comments() const { return comments_; }
    std::uintmax_t file_size() const { return file_size_; }

    // Like next_line(), but a missing line is an error that says what was expected.
    void require_line(const std::string& what);
    // Token i of the current line, parsed; errors name the line and what was expected.
    std::int64_t integer(std::size_t i, const std::string& what) const;
    double real(std::size_t i, const std::string& what) const;
    void require_tokens(std::size_t count, const std::string& what) const;

    [[noreturn]] void fail_here(const std::string& what) const;

private:
    std::string path_;
    std::ifstream in_;
    std::uintmax_t file_size_ = 0;
    std::string line_;
    std::vector<std::string> tokens_;
    std::vector<std::string> comments_;
    std::size_t line_number_ = 0;
};

// Parses a whole token as a number; false if it is not one (or trails other characters).
bool parse_integer(std::string_view token, std::int64_t& value);
bool parse_real(std::string_view token, double& value);

}  // namespace ptet
