#pragma once
// Pieces the text formats (TetGen, OFF, Medit) share: shortest round-trip printing of doubles,
// a buffered output file with checked writes, the field-name comment ptet writes, and the
// "can this file hold that many lines" test applied before anything is allocated.
#include "mesh/tet_mesh.h"

#include <cstdint>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

namespace ptet::text_io {

// Appends the shortest decimal that reads back to the same double (std::to_chars), so that
// text round trips are bit-exact. NaN and Inf print as "nan", "inf", "-inf".
void append_number(std::string& out, double value);
void append_number(std::string& out, std::int64_t value);

// Writes text to a file in large blocks; every failure becomes ptet::Error naming the file.
class TextWriter {
public:
    TextWriter(const std::string& write_path, const std::string& shown_path);
    ~TextWriter();
    TextWriter(const TextWriter&) = delete;
    TextWriter& operator=(const TextWriter&) = delete;

    std::string& buffer() { return buffer_; }  // append here, then call maybe_flush()
    void maybe_flush() {
        if (buffer_.size() >= kBlock) flush();
    }
    void close();  // flushes and closes; throws if anything failed

private:
    static constexpr std::size_t kBlock = 1 << 20;
    void flush();
    std::FILE* file_ = nullptr;
    std::string shown_path_;
    std::string buffer_;
};

// The comment that names the fields stored as columns: "ptet point fields: NAME:COMPONENTS ..."
// with names percent-encoded (space, '%', ':' and control bytes), so any name survives.
struct FieldLayout {
    std::string name;
    int components = 1;
};
std::string field_comment(const std::string& kind, const std::vector<FieldLayout>& fields);
// Finds the comment for `kind` ("point" or "cell") among comment lines and returns its layout
// if its components add up to `columns`; otherwise generic names PREFIX0, PREFIX1, ... of one
// component each.
// The layout of the first such comment whose components add up to `columns`, if there is one.
std::optional<std::vector<FieldLayout>> layout_from_comments(const std::vector<std::string>& comments,
                                                             const std::string& kind, std::size_t columns);
std::vector<FieldLayout> fields_from_comments(const std::vector<std::string>& comments,
                                              const std::string& kind, std::size_t columns,
                                              const std::string& generic_prefix);

// Every data line holds at least `tokens_per_line` tokens of one character plus a separator:
// a count that needs more bytes than the file has is refused before any allocation.
void check_count_fits(const std::string& path, std::size_t line, const std::string& what,
                      std::int64_t count, std::int64_t tokens_per_line, std::uintmax_t file_size);

}  // namespace ptet::text_io
