#include "converters/text_io.h"

#include "common/error.h"
#include "common/text_scanner.h"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <sstream>

namespace ptet::text_io {

void append_number(std::string& out, double value) {
    char text[32];
    const auto result = std::to_chars(text, text + sizeof text, value);
    out.append(text, result.ptr);
}

void append_number(std::string& out, std::int64_t value) {
    char text[24];
    const auto result = std::to_chars(text, text + sizeof text, value);
    out.append(text, result.ptr);
}

TextWriter::TextWriter(const std::string& write_path, const std::string& shown_path)
    : shown_path_(shown_path) {
    file_ = std::fopen(write_path.c_str(), "wb");
    if (!file_) fail(shown_path_, "", std::string("cannot create the file: ") + std::strerror(errno));
    buffer_.reserve(kBlock + 4096);
}

TextWriter::~TextWriter() {
    if (file_) std::fclose(file_);
}

void TextWriter::flush() {
    if (!buffer_.empty() && std::fwrite(buffer_.data(), 1, buffer_.size(), file_) != buffer_.size()) {
        fail(shown_path_, "", std::string("cannot write the file: ") + std::strerror(errno));
    }
    buffer_.clear();
}

void TextWriter::close() {
    flush();
    std::FILE* f = file_;
    file_ = nullptr;
    if (std::fclose(f) != 0) {
        fail(shown_path_, "", std::string("cannot write the file: ") + std::strerror(errno));
    }
}

namespace {
std::string encode_name(const std::string& name) {
    static const char* hex = "0123456789ABCDEF";
    std::string out;
    for (unsigned char c : name) {
        if (c <= ' ' || c == '%' || c == ':' || c == ',' || c == '#' || c >= 127) {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += static_cast<char>(c);
        }
    }
    return out.empty() ? "%" : out;  // a lone '%' stands for the empty name
}

bool decode_name(const std::string& text, std::string& name) {
    name.clear();
    if (text == "%") return true;
    for (std::size_t i = 0; i < text.size(); ++i) {
        if (text[i] != '%') {
            name += text[i];
            continue;
        }
        if (i + 2 >= text.size()) return false;
        int value = 0;
        for (int k = 1; k <= 2; ++k) {
            const char h = text[i + k];
            value *= 16;
            if (h >= '0' && h <= '9') value += h - '0';
            else if (h >= 'A' && h <= 'F') value += h - 'A' + 10;
            else if (h >= 'a' && h <= 'f') value += h - 'a' + 10;
            else return false;
        }
        name += static_cast<char>(value);
        i += 2;
    }
    return true;
}

bool parse_components(const std::string& text, std::int64_t& components) {
    return parse_integer(text, components) && components >= 1 && components <= kMaxFieldComponents;
}

std::string comment_prefix(const std::string& kind) { return "ptet " + kind + " fields:"; }
}  // namespace

std::string field_comment(const std::string& kind, const std::vector<FieldLayout>& fields) {
    std::string line = "# " + comment_prefix(kind);
    for (const auto& f : fields) line += " " + encode_name(f.name) + ":" + std::to_string(f.components);
    return line + "\n";
}

std::optional<std::vector<FieldLayout>> layout_from_comments(const std::vector<std::string>& comments,
                                                             const std::string& kind, std::size_t columns) {
    const std::string prefix = comment_prefix(kind);
    for (const auto& comment : comments) {
        const auto start = comment.find_first_not_of(" \t");
        if (start == std::string::npos || comment.compare(start, prefix.size(), prefix) != 0) continue;
        std::istringstream words(comment.substr(start + prefix.size()));
        std::vector<FieldLayout> layout;
        std::size_t total = 0;
        bool ok = true;
        std::string word;
        while (ok && words >> word) {
            const auto colon = word.rfind(':');
            FieldLayout f;
            std::int64_t components = 0;
            ok = colon != std::string::npos && decode_name(word.substr(0, colon), f.name) &&
                 parse_components(word.substr(colon + 1), components);
            if (!ok) break;
            f.components = static_cast<int>(components);
            total += f.components;
            layout.push_back(f);
        }
        if (ok && total == columns) return layout;
    }
    return std::nullopt;
}

std::vector<FieldLayout> fields_from_comments(const std::vector<std::string>& comments,
                                              const std::string& kind, std::size_t columns,
                                              const std::string& generic_prefix) {
    if (auto layout = layout_from_comments(comments, kind, columns)) return *layout;
    std::vector<FieldLayout> generic;
    for (std::size_t i = 0; i < columns; ++i) generic.push_back({generic_prefix + std::to_string(i), 1});
    return generic;
}

void check_count_fits(const std::string& path, std::size_t line, const std::string& what,
                      std::int64_t count, std::int64_t tokens_per_line, std::uintmax_t file_size) {
    if (count < 0) {
        fail(path, "line " + std::to_string(line),
             "expected a non-negative " + what + ", found " + std::to_string(count));
    }
    if (count > kMaxElements) {
        fail(path, "line " + std::to_string(line),
             "expected a " + what + " of at most " + std::to_string(kMaxElements) + ", found " +
                 std::to_string(count));
    }
    const std::uintmax_t bytes_per_line = 2 * static_cast<std::uintmax_t>(tokens_per_line);
    if (static_cast<std::uintmax_t>(count) > file_size / bytes_per_line) {
        fail(path, "line " + std::to_string(line),
             "expected a " + what + " the file can hold (at most " +
                 std::to_string(file_size / bytes_per_line) + " lines in " +
                 std::to_string(file_size) + " bytes), found " + std::to_string(count));
    }
}

}  // namespace ptet::text_io
