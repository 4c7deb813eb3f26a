// VTU files of appended raw data read without VTK ("VTK File Formats", XML section: "Appended
// data", "Compressed data"). Only one layout is taken: the XML head holds the VTKFile,
// UnstructuredGrid (with a FieldData of numeric arrays or none) and one Piece with its
// PointData, CellData, Points and Cells, each DataArray format="appended" (no InformationKey
// inside), only linear tets; little-endian, UInt32 or UInt64 headers, zlib or no compressor.
// Anything else returns nothing and VTK's reader takes the file; so does any inconsistency,
// since VTK's path words the refusals. Arrays are checked against the file before anything is
// allocated for them: a block may claim at most 1032 times its deflated size (deflate's limit),
// and every byte must lie within the file.
#include "converters/vtu/vtu_appended.h"

#include "common/deflate_handles.h"
#include "common/huge_pages.h"
#include "common/reused_thread.h"
#include "converters/vtu/group_names.h"

#include <libdeflate.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <memory>

namespace ptet::vtu {

namespace {

// The XML head must lie in the file's first bytes (a VTK head is a few KiB for any mesh size).
constexpr std::streamoff kMaxHeadBytes = 1 << 20;
constexpr int kVtkTetra = 10;  // vtkCellType.h

// Bytes left uninitialized (every one is written before it is read), in transparent huge pages
// where the kernel gives them: on this kind of VM a 4 KiB page fault costs microseconds, and a
// large mesh's arrays are tens of thousands of pages.
struct Buffer {
    std::unique_ptr<std::uint8_t[]> bytes;
    std::size_t size = 0;
    void allocate(std::size_t n) {
        if (n == size && bytes) return;
        bytes.reset(new std::uint8_t[n]);
        size = n;
        advise_huge_pages(bytes.get(), n);
    }
    std::uint8_t* data() { return bytes.get(); }
    const std::uint8_t* data() const { return bytes.get(); }
};

struct Tag {
    enum Kind { open, close, empty } kind = open;  // <a>, </a>, <a/>
    std::string name;
    std::map<std::string, std::string> attributes;
    std::string attribute(const std::string& key) const {
        const auto it = attributes.find(key);
        return it == attributes.end() ? std::string() : it->second;
    }
};

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// An attribute value as an XML parser gives it: references decoded, a literal tab, newline or
// carriage return as a space. False on a reference it does not know.
bool decode_value(const char* p, const char* end, std::string& out) {
    out.clear();
    while (p < end) {
        if (*p != '&') {
            out += is_space(*p) ? ' ' : *p;
            ++p;
            continue;
        }
        const char* semi = static_cast<const char*>(std::memchr(p, ';', static_cast<std::size_t>(end - p)));
        if (!semi) return false;
        const std::string ref(p + 1, semi);
        if (ref == "amp") out += '&';
        else if (ref == "lt") out += '<';
        else if (ref == "gt") out += '>';
        else if (ref == "quot") out += '"';
        else if (ref == "apos") out += '\'';
        else if (ref.size() > 1 && ref[0] == '#') {
            const bool hex = ref[1] == 'x';
            const std::string digits = ref.substr(hex ? 2 : 1);
            if (digits.empty() || digits.size() > 6 || digits.find_first_not_of(hex ? "0123456789abcdefABCDEF" : "0123456789") != std::string::npos) return false;
            const unsigned long code = std::stoul(digits, nullptr, hex ? 16 : 10);
            if (code > 0x7F || (code < 0x20 && code != 9 && code != 10 && code != 13)) return false;  // ASCII only; VTK's path takes the rest
            out += static_cast<char>(code);
        } else {
            return false;
        }
        p = semi + 1;
    }
    return true;
}

bool name_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':'; }
bool name_char(char c) { return name_start(c) || (c >= '0' && c <= '9') || c == '.' || c == '-'; }

// An XML name at p (ASCII: any other goes to VTK's path); p moves past it.
bool take_name(const char*& p, const char* end, std::string& out) {
    const char* first = p;
    if (p >= end || !name_start(*p)) return false;
    while (p < end && name_char(*p)) ++p;
    out.assign(first, p);
    return true;
}

// The tags of the XML head [p, end), as strictly as an XML parser reads them: the declaration
// (only at the start, only the plain one), comments, tags and white space between them, ASCII
// only. False on anything else, which VTK's path then reads or refuses (VTK's InformationKey
// elements among them: VTK checks their contents); `at_start` says whether p is the file's
// first byte.
bool parse_tags(const char* p, const char* end, bool at_start, std::vector<Tag>& tags) {
    static const char kDeclaration[] = "<?xml version=\"1.0\"?>";
    const std::size_t declaration = sizeof kDeclaration - 1;
    if (at_start && static_cast<std::size_t>(end - p) >= declaration && std::memcmp(p, kDeclaration, declaration) == 0) {
        p += declaration;
    }
    for (const char* q = p; q < end; ++q) {
        const auto c = static_cast<unsigned char>(*q);
        if (c >= 0x80 || (c < 0x20 && !is_space(*q))) return false;
    }
    while (p < end) {
        if (*p != '<') {
            if (!is_space(*p)) return false;
            ++p;
            continue;
        }
        const auto starts = [&](const char* s) { return static_cast<std::size_t>(end - p) >= std::strlen(s) && std::memcmp(p, s, std::strlen(s)) == 0; };
        if (starts("<!--")) {
            const char* q = p + 4;
            while (q + 2 <= end && std::memcmp(q, "--", 2) != 0) ++q;  // "--" ends a comment, and only with '>'
            if (q + 3 > end || q[2] != '>') return false;
            p = q + 3;
            continue;
        }
        if (starts("<?") || starts("<!")) return false;  // a declaration elsewhere, CDATA, DOCTYPE
        Tag tag;
        ++p;
        if (p < end && *p == '/') {
            tag.kind = Tag::close;
            ++p;
        }
        if (!take_name(p, end, tag.name)) return false;
        for (;;) {
            const char* before = p;
            while (p < end && is_space(*p)) ++p;
            if (p >= end) return false;
            if (*p == '>') {
                ++p;
                break;
            }
            if (*p == '/') {
                if (tag.kind == Tag::close || p + 1 >= end || p[1] != '>') return false;
                tag.kind = Tag::empty;
                p += 2;
                break;
            }
            std::string key;
            if (tag.kind == Tag::close || p == before || !take_name(p, end, key)) return false;  // white space before each attribute
            while (p < end && is_space(*p)) ++p;
            if (p >= end || *p != '=') return false;
            ++p;
            while (p < end && is_space(*p)) ++p;
            if (p >= end || (*p != '"' && *p != '\'')) return false;
            const char quote = *p++;
            const char* value = p;
            while (p < end && *p != quote) {
                if (*p == '<') return false;
                ++p;
            }
            if (p >= end) return false;
            std::string v;
            if (!decode_value(value, p, v) || !tag.attributes.emplace(key, v).second) return false;  // repeated attribute
            ++p;
        }
        tags.push_back(std::move(tag));
    }
    return true;
}

enum class Type { i8, u8, i16, u16, i32, u32, i64, u64, f32, f64 };

bool type_named(const std::string& name, Type& type) {
    static const std::pair<const char*, Type> kTypes[] = {
        {"Int8", Type::i8},   {"UInt8", Type::u8},   {"Int16", Type::i16}, {"UInt16", Type::u16}, {"Int32", Type::i32},
        {"UInt32", Type::u32}, {"Int64", Type::i64}, {"UInt64", Type::u64}, {"Float32", Type::f32}, {"Float64", Type::f64}};
    for (const auto& [n, t] : kTypes) {
        if (name == n) {
            type = t;
            return true;
        }
    }
    return false;
}

std::size_t type_size(Type t) {
    switch (t) {
        case Type::i8: case Type::u8: return 1;
        case Type::i16: case Type::u16: return 2;
        case Type::i32: case Type::u32: case Type::f32: return 4;
        default: return 8;
    }
}

// Value i of a raw little-endian array as VTK's GetComponent gives it: a double.
double value_at(const std::uint8_t* raw, Type t, std::size_t i) {
    const auto get = [&](auto v) {
        std::memcpy(&v, raw + i * sizeof(v), sizeof(v));
        return static_cast<double>(v);
    };
    switch (t) {
        case Type::i8: return get(std::int8_t{});
        case Type::u8: return get(std::uint8_t{});
        case Type::i16: return get(std::int16_t{});
        case Type::u16: return get(std::uint16_t{});
        case Type::i32: return get(std::int32_t{});
        case Type::u32: return get(std::uint32_t{});
        case Type::i64: return get(std::int64_t{});
        case Type::u64: return get(std::uint64_t{});
        case Type::f32: return get(float{});
        default: return get(double{});
    }
}

struct Array {
    std::string name;
    Type type = Type::f64;
    std::uint64_t components = 1, tuples = 0, offset = 0;
    Buffer raw;  // the bytes as they are, unless `store` takes them
    // Takes bytes [at, at + n) of the array (whole values) into the mesh; false if a value is
    // not what the mesh may hold. Called from two threads at once, on distinct ranges.
    std::function<bool(std::uint64_t at, const std::uint8_t* bytes, std::size_t n)> store;
};

// The values of n bytes of an array of any type, as doubles into out.
void store_doubles(Type type, const std::uint8_t* bytes, std::size_t n, double* out) {
    if (type == Type::f64) {
        std::memcpy(out, bytes, n);
        return;
    }
    const std::size_t size = type_size(type);
    for (std::size_t i = 0; i < n / size; ++i) out[i] = value_at(bytes, type, i);
}

bool array_of(const Tag& tag, std::uint64_t tuples, Array& a) {
    if (tag.name != "DataArray" || tag.attribute("format") != "appended" || !type_named(tag.attribute("type"), a.type)) return false;
    if (!parse_whole_number(tag.attribute("offset"), a.offset)) return false;
    const std::string components = tag.attribute("NumberOfComponents");
    if (!components.empty() && !parse_whole_number(components, a.components)) return false;
    if (a.components < 1 || a.components > static_cast<std::uint64_t>(kMaxFieldComponents)) return false;
    a.name = tag.attribute("Name");
    if (a.name.empty()) return false;  // VTK's path names unnamed arrays
    a.tuples = tuples;
    return true;
}

// One block to inflate (or, uncompressed, copy): bytes [from, from + size) of the file, which
// give exactly `out` bytes of the array from byte `to` on.
struct Block {
    Array* array;
    std::uint64_t from, size, to, out;
    bool deflated;
};

// Where each array's bytes lie, checked against the file: false on anything VTK's path should word.
bool plan(std::vector<Array*>& arrays, const Buffer& file, std::uint64_t data, bool compressed, std::uint64_t word,
          std::vector<Block>& pieces) {
    const std::uint64_t size = file.size;
    const auto read_word = [&](std::uint64_t at, std::uint64_t& v) {
        if (at > size || size - at < word) return false;
        v = 0;
        std::memcpy(&v, file.data() + at, static_cast<std::size_t>(word));
        return true;
    };
    for (Array* a : arrays) {
        if (a->tuples > static_cast<std::uint64_t>(kMaxElements)) return false;
        const std::uint64_t bytes = a->tuples * a->components * type_size(a->type);
        if (a->offset > size - data) return false;
        const std::uint64_t at = data + a->offset;
        std::uint64_t first = 0;
        if (!read_word(at, first)) return false;
        if (!compressed) {
            if (first != bytes || size - at - word < bytes) return false;
            pieces.push_back({a, at + word, bytes, 0, bytes, false});
            continue;
        }
        std::uint64_t block = 0, last = 0;
        if (!read_word(at + word, block) || !read_word(at + 2 * word, last)) return false;
        const std::uint64_t blocks = first;
        if (blocks == 0) {
            if (bytes != 0) return false;
            continue;
        }
        if (block == 0 || last > block || blocks > (size - at) / word) return false;
        const std::uint64_t total = (blocks - 1) * block + (last ? last : block);
        if ((blocks - 1) > bytes / block || total != bytes) return false;
        std::uint64_t from = at + (3 + blocks) * word, to = 0;
        if (from > size) return false;
        for (std::uint64_t b = 0; b < blocks; ++b) {
            std::uint64_t deflated = 0;
            if (!read_word(at + (3 + b) * word, deflated) || deflated > size - from) return false;
            const std::uint64_t out = b + 1 < blocks || last == 0 ? block : last;
            if (out > kDeflateMaxRatio * deflated + 1024) return false;
            pieces.push_back({a, from, deflated, to, out, true});
            from += deflated;
            to += out;
        }
    }
    return true;
}

// Every piece into its array, on this thread and one other; false if any block fails to inflate
// to exactly its size.
bool load(std::vector<Block>& pieces, const Buffer& file) {
    for (const Block& p : pieces) {
        if (!p.array->store) p.array->raw.allocate(static_cast<std::size_t>(p.array->tuples * p.array->components * type_size(p.array->type)));
    }
    std::atomic<std::size_t> next{0};
    std::atomic<bool> ok{true};
    const auto work = [&] {
        const DeflateDecompressor d(libdeflate_alloc_decompressor());
        if (!d) {
            ok = false;
            return;
        }
        std::vector<std::uint8_t> scratch;  // a block for an array that stores its values itself
        for (std::size_t i = next.fetch_add(1); i < pieces.size() && ok; i = next.fetch_add(1)) {
            const Block& p = pieces[i];
            const std::uint8_t* in = file.data() + p.from;
            if (p.array->store && !p.deflated) {
                if (!p.array->store(p.to, in, static_cast<std::size_t>(p.size))) ok = false;
                continue;
            }
            if (p.array->store) scratch.resize(static_cast<std::size_t>(p.out));
            std::uint8_t* out = p.array->store ? scratch.data() : p.array->raw.data() + p.to;
            if (!p.deflated) {
                std::memcpy(out, in, static_cast<std::size_t>(p.size));
                continue;
            }
            // The block's stream must fill exactly its bytes and its size: zlib, in VTK's path,
            // refuses trailing bytes too.
            std::size_t consumed = 0, produced = 0;
            if (libdeflate_zlib_decompress_ex(d.get(), in, static_cast<std::size_t>(p.size), out, static_cast<std::size_t>(p.out), &consumed,
                                              &produced) != LIBDEFLATE_SUCCESS ||
                consumed != p.size || produced != p.out) {
                ok = false;
            } else if (p.array->store && !p.array->store(p.to, out, static_cast<std::size_t>(p.out))) {
                ok = false;
            }
        }
    };
    run_on_both_threads(work);
    return ok;
}

}  // namespace

bool parse_whole_number(const std::string& text, std::uint64_t& out) {
    const std::size_t first = text.find_first_not_of(' '), last = text.find_last_not_of(' ');
    if (first == std::string::npos) return false;
    out = 0;
    for (std::size_t i = first; i <= last; ++i) {
        if (text[i] < '0' || text[i] > '9') return false;
        const auto digit = static_cast<std::uint64_t>(text[i] - '0');
        out = out > (UINT64_MAX - digit) / 10 ? UINT64_MAX : out * 10 + digit;
    }
    return true;
}

std::optional<TetMesh> read_appended(const std::string& path) {
    // The XML head first, from the file's first bytes: only a file of this layout is read whole.
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) return std::nullopt;
    const std::streamoff file_size = in.tellg();
    if (file_size <= 0) return std::nullopt;
    std::vector<char> head_bytes(static_cast<std::size_t>(std::min<std::streamoff>(file_size, kMaxHeadBytes)));
    in.seekg(0);
    if (!in.read(head_bytes.data(), static_cast<std::streamsize>(head_bytes.size()))) return std::nullopt;
    const char* begin = head_bytes.data();
    const char* end = begin + head_bytes.size();
    static const char kAppended[] = "<AppendedData";
    const char* head_end = std::search(begin, end, kAppended, kAppended + sizeof kAppended - 1);
    if (head_end == end) return std::nullopt;
    std::vector<Tag> tags;
    if (!parse_tags(begin, head_end, true, tags)) return std::nullopt;
    // The AppendedData tag, then white space and '_' before the data.
    const char* p = head_end;
    const char* tag_end = static_cast<const char*>(std::memchr(p, '>', static_cast<std::size_t>(end - p)));
    if (!tag_end) return std::nullopt;
    std::vector<Tag> appended;
    if (!parse_tags(p, tag_end + 1, false, appended) || appended.size() != 1 || appended[0].kind != Tag::open ||
        appended[0].attribute("encoding") != "raw") {
        return std::nullopt;
    }
    p = tag_end + 1;
    while (p < end && is_space(*p)) ++p;
    if (p >= end || *p != '_') return std::nullopt;
    const auto data = static_cast<std::uint64_t>(p + 1 - begin);

    // VTKFile > UnstructuredGrid > one Piece > PointData, CellData, Points, Cells; nothing else.
    std::size_t i = 0;
    const auto next_is = [&](const char* name, Tag::Kind kind) { return i < tags.size() && tags[i].name == name && tags[i].kind == kind; };
    if (!next_is("VTKFile", Tag::open)) return std::nullopt;
    const Tag& vtk_file = tags[i++];
    const std::string header = vtk_file.attribute("header_type"), compressor = vtk_file.attribute("compressor");
    // Versions 0.1 and 1.0: offsets end each cell (VTK 9.1 writes 1.0); a later one to VTK.
    const std::string version = vtk_file.attribute("version");
    if (vtk_file.attribute("type") != "UnstructuredGrid" || vtk_file.attribute("byte_order") != "LittleEndian" ||
        (version != "" && version != "0.1" && version != "1.0") ||
        (header != "" && header != "UInt32" && header != "UInt64") || (compressor != "" && compressor != "vtkZLibDataCompressor")) {
        return std::nullopt;
    }
    const std::uint64_t word = header == "UInt64" ? 8 : 4;
    if (!next_is("UnstructuredGrid", Tag::open)) return std::nullopt;
    ++i;
    // The DataArray tags from tag i on, each <DataArray .../> or with nothing before its
    // </DataArray>, of `tuples` tuples each (none given: each its NumberOfTuples), then the end
    // of `section`.
    const auto section_arrays = [&](const char* section, std::optional<std::uint64_t> tuples, std::vector<Array>& out) {
        while (i < tags.size() && tags[i].name == "DataArray") {
            Array a;
            std::uint64_t n = tuples.value_or(0);
            if (tags[i].kind == Tag::close || (!tuples && !parse_whole_number(tags[i].attribute("NumberOfTuples"), n)) || !array_of(tags[i], n, a)) {
                return false;
            }
            if (tags[i++].kind == Tag::open) {
                if (!next_is("DataArray", Tag::close)) return false;
                ++i;
            }
            out.push_back(std::move(a));
        }
        if (!next_is(section, Tag::close)) return false;
        ++i;
        return true;
    };
    // FieldData: arrays of NumberOfTuples tuples each (VTK writes it before the Piece).
    std::vector<Array> field_data;
    if (next_is("FieldData", Tag::empty)) {
        ++i;
    } else if (next_is("FieldData", Tag::open)) {
        ++i;
        if (!section_arrays("FieldData", std::nullopt, field_data)) return std::nullopt;
    }
    if (!next_is("Piece", Tag::open)) return std::nullopt;
    std::uint64_t points = 0, cells = 0;
    if (!parse_whole_number(tags[i].attribute("NumberOfPoints"), points) || !parse_whole_number(tags[i].attribute("NumberOfCells"), cells) ||
        points > static_cast<std::uint64_t>(kMaxElements) || cells > static_cast<std::uint64_t>(kMaxElements)) {
        return std::nullopt;
    }
    ++i;
    std::vector<Array> point_data, cell_data, point_arrays, cell_arrays;
    bool seen[4] = {false, false, false, false};
    while (i < tags.size() && !(tags[i].name == "Piece" && tags[i].kind == Tag::close)) {
        static const char* const kSections[] = {"PointData", "CellData", "Points", "Cells"};
        int section = -1;
        for (int s = 0; s < 4; ++s) {
            if (tags[i].name == kSections[s]) section = s;
        }
        if (section < 0 || seen[section] || tags[i].kind == Tag::close) return std::nullopt;
        seen[section] = true;
        if (tags[i++].kind == Tag::empty) continue;
        std::vector<Array>& out = section == 0 ? point_data : section == 1 ? cell_data : section == 2 ? point_arrays : cell_arrays;
        if (!section_arrays(kSections[section], section == 0 || section == 2 ? points : cells, out)) return std::nullopt;
    }
    if (!next_is("Piece", Tag::close)) return std::nullopt;
    ++i;
    if (!next_is("UnstructuredGrid", Tag::close) || i + 1 != tags.size()) return std::nullopt;

    // Points: one array of 3 components (absent only with no points); cells: connectivity,
    // offsets and types by name (absent only with no cells).
    Array* coordinates = nullptr;
    Array *connectivity = nullptr, *offsets = nullptr, *types = nullptr;
    if (point_arrays.size() > 1 || (points > 0 && point_arrays.empty())) return std::nullopt;
    if (!point_arrays.empty()) {
        coordinates = &point_arrays[0];
        if (coordinates->components != 3 || (coordinates->type != Type::f32 && coordinates->type != Type::f64)) return std::nullopt;
    }
    for (Array& a : cell_arrays) {
        Array** slot = a.name == "connectivity" ? &connectivity : a.name == "offsets" ? &offsets : a.name == "types" ? &types : nullptr;
        if (!slot || *slot || a.components != 1) return std::nullopt;
        *slot = &a;
    }
    if (cells > 0 && (!connectivity || !offsets || !types)) return std::nullopt;
    if (offsets) offsets->tuples = cells;
    if (types) types->tuples = cells;
    Buffer file;
    file.allocate(static_cast<std::size_t>(file_size));
    in.clear();
    in.seekg(0);
    if (!in.read(reinterpret_cast<char*>(file.data()), file_size)) return std::nullopt;

    // First the cell types and offsets: only tets, each four ids after the last (else VTK's
    // path, which skips or refuses other cells). Then every other array, straight into the mesh.
    std::vector<Array*> cell_layout;
    if (offsets) cell_layout.push_back(offsets);
    if (types) cell_layout.push_back(types);
    for (Array& a : field_data) cell_layout.push_back(&a);
    std::vector<Block> pieces;
    if (!plan(cell_layout, file, data, !compressor.empty(), word, pieces) || !load(pieces, file)) return std::nullopt;
    if (cells > 0) {
        if (types->type != Type::u8 || offsets->type == Type::f32 || offsets->type == Type::f64 || connectivity->type == Type::f32 ||
            connectivity->type == Type::f64) {
            return std::nullopt;
        }
        for (std::size_t c = 0; c < cells; ++c) {
            if (types->raw.data()[c] != kVtkTetra || value_at(offsets->raw.data(), offsets->type, c) != 4.0 * static_cast<double>(c + 1)) {
                return std::nullopt;
            }
        }
        connectivity->tuples = 4 * cells;
    }
    // Where every other array lies, checked before the mesh is allocated for it; whole values in
    // every block (a block size that splits one goes to VTK's path).
    std::vector<Array*> values;
    if (coordinates) values.push_back(coordinates);
    if (connectivity && cells > 0) values.push_back(connectivity);
    for (Array& a : point_data) values.push_back(&a);
    for (Array& a : cell_data) values.push_back(&a);
    pieces.clear();
    if (!plan(values, file, data, !compressor.empty(), word, pieces)) return std::nullopt;
    for (const Block& p : pieces) {
        if (p.to % type_size(p.array->type) != 0 || p.out % type_size(p.array->type) != 0) return std::nullopt;
    }

    TetMesh mesh;
    resize_in_huge_pages(mesh.points, static_cast<std::size_t>(points));
    resize_in_huge_pages(mesh.tets, static_cast<std::size_t>(cells));
    if (coordinates) {
        double* out = mesh.points.empty() ? nullptr : mesh.points[0].data();
        const Type type = coordinates->type;
        coordinates->store = [out, type](std::uint64_t at, const std::uint8_t* bytes, std::size_t n) {
            double* first = out + at / type_size(type);
            store_doubles(type, bytes, n, first);
            for (std::size_t i = 0; i < n / type_size(type); ++i) {
                if (!std::isfinite(first[i])) return false;  // VTK's path names the point
            }
            return true;
        };
    }
    if (connectivity && cells > 0) {
        VertexId* out = mesh.tets[0].data();
        const Type type = connectivity->type;
        const auto n_points = static_cast<double>(points);
        connectivity->store = [out, type, n_points](std::uint64_t at, const std::uint8_t* bytes, std::size_t n) {
            const std::size_t size = type_size(type), first = static_cast<std::size_t>(at / size);
            for (std::size_t i = 0; i < n / size; ++i) {
                const double id = value_at(bytes, type, i);
                if (!(id >= 0 && id < n_points)) return false;
                out[first + i] = static_cast<VertexId>(id);
            }
            return true;
        };
    }
    const auto fields_of = [](std::vector<Array>& arrays) {
        std::vector<Field> fields;
        for (Array& array : arrays) {
            Field f{array.name, static_cast<int>(array.components), {}};
            resize_in_huge_pages(f.values, static_cast<std::size_t>(array.tuples * array.components));
            double* out = f.values.data();
            const Type type = array.type;
            array.store = [out, type](std::uint64_t at, const std::uint8_t* bytes, std::size_t n) {
                store_doubles(type, bytes, n, out + at / type_size(type));
                return true;
            };
            fields.push_back(std::move(f));  // the vector's storage stays where `out` points
        }
        return fields;
    };
    mesh.point_fields = fields_of(point_data);
    mesh.cell_fields = fields_of(cell_data);
    if (!load(pieces, file)) return std::nullopt;
    std::vector<TwoValueArray> two_values;
    for (const Array& a : field_data) {
        if (a.tuples * a.components != 2) continue;
        two_values.push_back({a.name, a.type != Type::f32 && a.type != Type::f64, {value_at(a.raw.data(), a.type, 0), value_at(a.raw.data(), a.type, 1)}});
    }
    if (!apply_group_names(two_values, mesh).empty()) return std::nullopt;  // VTK's path words it
    return mesh;
}

}  // namespace ptet::vtu
