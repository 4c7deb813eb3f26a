// VTU reader: the files VTK and ptet write by default are read without VTK (vtu_appended.h);
// every other one through VTK's vtkXMLUnstructuredGridReader, so every encoding VTK reads is
// accepted (ascii, binary, appended raw or base64, zlib / lz4 / lzma, UInt32 and UInt64
// headers). Format: "VTK File Formats", XML section (VTK User's Guide, chapter 19;
// https://docs.vtk.org/en/latest/design_documents/VTKFileFormats.html).
// Before VTK sees the file, ptet checks that it is an XML UnstructuredGrid, that the
// NumberOfPoints / NumberOfCells it declares could fit in its size and that every
// NumberOfComponents is 1 to 9 (VTK allocates from them).
// After VTK, every value is checked: cell types, offsets, ids in range, finite coordinates.
// Cell types: linear tets (VTK_TETRA = 10); with ReadOptions::linearize, quadratic tets
// (VTK_QUADRATIC_TETRA = 24) keep their four corners. Other volume cells are refused.
// Cells of dimension 0 to 2 (vertices, lines, triangles, quads: the boundary and feature
// annotations Medit and Gmsh meshes carry) are skipped with their cell data, and noted.
// All numeric arrays become float64 fields; FieldData arrays of two whole numbers [tag, 3] name
// the groups of a cell field "gmsh:physical" (group_names.h), and other FieldData is left out.
#include "converters/vtu/vtu.h"

#include "common/error.h"
#include "converters/vtk_cells.h"
#include "converters/vtu/group_names.h"
#include "converters/vtu/vtk_messages.h"
#include "converters/vtu/vtu_appended.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <new>
#include <optional>

namespace ptet::vtu {

namespace {

// zlib compresses at most about 1032:1; a float32 coordinate triple takes 12 bytes and a tet
// (4 ids, an offset and a type) at least 6, so a real file is never smaller than these bounds.
constexpr std::uintmax_t kMaxPointsPerByte = 100;
constexpr std::uintmax_t kMaxCellsPerByte = 200;

struct DeclaredCounts {
    std::uintmax_t points = 0, cells = 0, tuples = 0;
};

// Sums the NumberOfPoints / NumberOfCells attributes of every <Piece> and the NumberOfTuples of
// every FieldData array before the appended (binary) section, reading the file in blocks.
DeclaredCounts declared_counts(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    DeclaredCounts counts;
    std::string text;
    std::vector<char> block(1 << 20);
    bool first_block = true;
    while (in) {
        in.read(block.data(), static_cast<std::streamsize>(block.size()));
        text.append(block.data(), static_cast<std::size_t>(in.gcount()));
        if (first_block) {
            first_block = false;
            std::size_t start = 0;
            if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) start = 3;  // UTF-8 byte order mark
            start = text.find_first_not_of(" \t\r\n", start);
            const bool xml = start != std::string::npos &&
                             (text.compare(start, 5, "<?xml") == 0 || text.compare(start, 8, "<VTKFile") == 0 ||
                              text.compare(start, 4, "<!--") == 0);
            if (!xml) {
                std::string found = start == std::string::npos ? "" : text.substr(start, 16);
                for (auto& c : found)
                    if (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) c = '?';
                fail(path, "line 1", "expected an XML VTK file ('<?xml' or '<VTKFile'), found '" + found + "'");
            }
            const auto file_tag = text.find("<VTKFile");
            const auto tag_end = file_tag == std::string::npos ? file_tag : text.find('>', file_tag);
            if (tag_end == std::string::npos) fail(path, "", "expected a <VTKFile> element, found none");
            const std::string tag = text.substr(file_tag, tag_end - file_tag);
            if (tag.find("type=\"UnstructuredGrid\"") == std::string::npos) {
                const auto t = tag.find("type=\"");
                const std::string type = t == std::string::npos ? "none" : tag.substr(t + 6, tag.find('"', t + 6) - t - 6);
                fail(path, "VTKFile", "expected type=\"UnstructuredGrid\", found type \"" + type + "\"");
            }
        }
        const auto appended = text.find("<AppendedData");
        const bool last_block = appended != std::string::npos || !in;
        const std::size_t end = appended == std::string::npos ? text.size() : appended;
        std::size_t at = 0, resume = 0;
        while ((at = text.find("NumberOf", at)) != std::string::npos && at < end) {
            // An attribute cut by the block boundary is parsed whole with the next block.
            if (!last_block && at + 64 > text.size()) break;
            std::uintmax_t* total = nullptr;
            std::size_t value_start = 0;
            std::uintmax_t components = 0;  // NumberOfComponents: checked, not summed
            for (const auto& [key, sum] : {std::pair<const char*, std::uintmax_t*>{"NumberOfPoints=\"", &counts.points},
                                           std::pair<const char*, std::uintmax_t*>{"NumberOfCells=\"", &counts.cells},
                                           std::pair<const char*, std::uintmax_t*>{"NumberOfTuples=\"", &counts.tuples},
                                           std::pair<const char*, std::uintmax_t*>{"NumberOfComponents=\"", &components}}) {
                if (text.compare(at, std::strlen(key), key) == 0) {
                    total = sum;
                    value_start = at + std::strlen(key);
                }
            }
            const auto quote = total ? text.find('"', value_start) : std::string::npos;
            if (!total || quote == std::string::npos || quote > end) {
                at += 8;
                resume = at;
                continue;
            }
            std::uintmax_t value = 0;
            for (std::size_t i = value_start; i < quote; ++i) {
                const char c = text[i];
                if (c == ' ') continue;
                if (c < '0' || c > '9' || value > (UINTMAX_MAX - 9) / 10) {
                    fail(path, total == &components || total == &counts.tuples ? "DataArray" : "Piece",
                         "expected a whole number in " + text.substr(at, value_start - at - 2) + ", found '" +
                             text.substr(value_start, std::min<std::size_t>(quote - value_start, 24)) + "'");
                }
                value = value * 10 + (c - '0');
            }
            *total = value > UINTMAX_MAX - *total ? UINTMAX_MAX : *total + value;
            // VTK allocates tuples times components before reading a value, and a negative or
            // huge count makes it throw or exhaust memory: only what a field may have passes.
            if (total == &components && (value < 1 || value > static_cast<std::uintmax_t>(kMaxFieldComponents))) {
                fail(path, "DataArray", "expected NumberOfComponents 1 to " + std::to_string(kMaxFieldComponents) +
                                            ", found " + std::to_string(value));
            }
            at = quote + 1;
            resume = at;
        }
        if (last_block) break;
        if (at == std::string::npos || at >= end) resume = std::max(resume, text.size() > 16 ? text.size() - 16 : 0);
        else resume = at;
        text.erase(0, resume);
    }
    return counts;
}

void check_counts_fit(const std::string& path) {
    std::error_code ec;
    const std::uintmax_t size = std::filesystem::file_size(path, ec);
    const DeclaredCounts counts = declared_counts(path);
    const auto check = [&](std::uintmax_t count, std::uintmax_t per_byte, const char* what, const char* place = "Piece") {
        if (count > static_cast<std::uintmax_t>(kMaxElements) || count > size * per_byte) {
            fail(path, place,
                 std::string("expected a ") + what + " the file can hold (at most " +
                     std::to_string(std::min<std::uintmax_t>(size * per_byte, kMaxElements)) + " in " +
                     std::to_string(size) + " bytes), found " + std::to_string(count));
        }
    };
    check(counts.points, kMaxPointsPerByte, "NumberOfPoints");
    check(counts.cells, kMaxCellsPerByte, "NumberOfCells");
    check(counts.tuples, kMaxPointsPerByte, "NumberOfTuples", "FieldData");
}

// The claims of one compressed array's header (VTK File Formats, "Compressed data"): block count,
// block size, last block size (0: full), then `compressed`, each block's compressed size. VTK
// allocates from them before it decompresses anything: no block may claim more than `ratio`
// times its compressed size (and 1024 bytes), the compressed blocks must fit the `available`
// bytes, and an array of no blocks may state blocks of at most 1 MiB.
void check_block_claims(const std::string& path, const std::string& name, std::uint64_t block_size, std::uint64_t last_size,
                        const std::vector<std::uint64_t>& compressed, std::uint64_t available, std::uint64_t ratio) {
    if (compressed.empty()) {
        // An empty array: VTK still allocates the stated block size (its writer states 32 KiB).
        constexpr std::uint64_t kEmptyArrayBlock = std::uint64_t{1} << 20;
        if (block_size > kEmptyArrayBlock || last_size > kEmptyArrayBlock) {
            fail(path, name, "expected the block sizes of an array of no blocks to be at most " + std::to_string(kEmptyArrayBlock) +
                                 ", found " + std::to_string(std::max(block_size, last_size)));
        }
        return;
    }
    std::uint64_t total = 0;
    for (std::size_t i = 0; i < compressed.size(); ++i) {
        if (compressed[i] > available - total) {
            fail(path, name, "expected compressed blocks within the file (" + std::to_string(available) +
                                 " bytes), found block sizes adding up to more");
        }
        total += compressed[i];
        const std::uint64_t size = (i + 1 < compressed.size() || last_size == 0) ? block_size : last_size;
        const std::uint64_t most = ratio * compressed[i] + 1024;  // no overflow: compressed[i] <= available
        if (size > most) {
            fail(path, name, "expected a compressed block of at most " + std::to_string(most) + " bytes from its " +
                                 std::to_string(compressed[i]) + " compressed bytes, found a claim of " + std::to_string(size));
        }
    }
}

// `bytes` bytes of standard base64 (RFC 4648) read from text[at, end), white space skipped;
// false if the text ends, or holds another character, first. `at` moves past what was read.
bool base64_bytes(const std::string& text, std::size_t& at, std::size_t end, std::size_t bytes, std::vector<unsigned char>& out) {
    const auto sextet = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        return c == '+' ? 62 : c == '/' ? 63 : -1;
    };
    out.clear();
    std::uint32_t group = 0;
    int filled = 0;
    while (out.size() < bytes) {
        while (at < end && std::isspace(static_cast<unsigned char>(text[at]))) ++at;
        if (at >= end) return false;
        const int v = sextet(text[at++]);
        if (v < 0) return false;  // padding too: a header ends on whole words, before any '='
        group = (group << 6) | static_cast<std::uint32_t>(v);
        if (++filled == 4) {
            for (int k = 2; k >= 0 && out.size() < bytes; --k) out.push_back(static_cast<unsigned char>(group >> (8 * k)));
            group = 0;
            filled = 0;
        }
    }
    return true;
}

// A compressed array's header from base64 text at `at`: false if the text cannot hold it.
// `words` gets the block count, block size, last block size and every compressed size.
bool base64_header(const std::string& text, std::size_t at, std::size_t end, std::uint64_t word, bool big_endian,
                   std::vector<std::uint64_t>& words) {
    const auto decode = [&](std::size_t count) {
        std::size_t p = at;
        std::vector<unsigned char> bytes;
        // Whole base64 groups: the header was encoded apart from the data, so it ends padded.
        const std::size_t need = count * word;
        if (!base64_bytes(text, p, end, need - need % 3, bytes)) return false;
        if (need % 3 != 0) {
            std::vector<unsigned char> tail;
            std::string group;
            while (p < end && group.size() < 4) {
                if (!std::isspace(static_cast<unsigned char>(text[p]))) group += text[p] == '=' ? 'A' : text[p];
                ++p;
            }
            std::size_t q = 0;
            if (group.size() != 4 || !base64_bytes(group, q, 4, 3, tail)) return false;
            bytes.insert(bytes.end(), tail.begin(), tail.begin() + static_cast<std::ptrdiff_t>(need % 3));
        }
        words.assign(count, 0);
        for (std::size_t i = 0; i < count; ++i) {
            for (std::uint64_t k = 0; k < word; ++k) words[i] |= std::uint64_t{bytes[i * word + (big_endian ? word - 1 - k : k)]} << (8 * k);
        }
        return true;
    };
    if (!decode(3)) return false;
    const std::uint64_t blocks = words[0];
    if (blocks > (end - at) / word) return false;  // more sizes than the text has bytes
    return decode(static_cast<std::size_t>(3 + blocks));
}

// `rows`: the tuples to keep, in order (all of them when null).
std::vector<Field> read_arrays(const std::string& path, vtkDataSetAttributes* data, vtkIdType tuples,
                               const char* kind, const std::vector<vtkIdType>* rows = nullptr) {
    std::vector<Field> fields;
    for (int i = 0; i < data->GetNumberOfArrays(); ++i) {
        vtkAbstractArray* abstract = data->GetAbstractArray(i);
        const char* raw_name = abstract ? abstract->GetName() : nullptr;
        const std::string name = raw_name ? raw_name : std::string(kind) + "_array" + std::to_string(i);
        vtkDataArray* array = vtkDataArray::SafeDownCast(abstract);
        if (!array) {
            fail(path, "array " + name,
                 std::string("expected a numeric ") + kind + " array, found a " +
                     (abstract ? abstract->GetClassName() : "missing array"));
        }
        const int components = array->GetNumberOfComponents();
        if (components < 1 || components > kMaxFieldComponents) {
            fail(path, "array " + name, "expected 1 to 9 components, found " + std::to_string(components));
        }
        if (array->GetNumberOfTuples() != tuples) {
            fail(path, "array " + name,
                 "expected " + std::to_string(tuples) + " tuples, found " + std::to_string(array->GetNumberOfTuples()));
        }
        Field field{name, components, {}};
        const vtkIdType kept = rows ? static_cast<vtkIdType>(rows->size()) : tuples;
        field.values.resize(static_cast<std::size_t>(kept) * components);
        for (vtkIdType t = 0; t < kept; ++t) {
            const vtkIdType row = rows ? (*rows)[t] : t;
            for (int c = 0; c < components; ++c) field.values[t * components + c] = array->GetComponent(row, c);
        }
        fields.push_back(std::move(field));
    }
    return fields;
}

// Returns the ids of the cells kept, in order.
std::vector<vtkIdType> read_cells(const std::string& path, vtkUnstructuredGrid* grid, const ReadOptions& options,
                                  TetMesh& mesh) {
    const vtkIdType cells = grid->GetNumberOfCells();
    std::vector<vtkIdType> kept;
    if (cells == 0) return kept;
    vtkUnsignedCharArray* types = grid->GetCellTypesArray();
    vtkCellArray* cell_array = grid->GetCells();
    if (!types || !cell_array || types->GetNumberOfTuples() != cells) {
        fail(path, "array types", "expected one cell type per cell, found none");
    }
    vtk_cells::TypeCounts counts;
    for (vtkIdType c = 0; c < cells; ++c) {
        const int type = types->GetValue(c);
        if (vtk_cells::kept(type, options)) kept.push_back(c);
        counts.add(type, options);
    }
    counts.report(path, "array types", options);

    vtkDataArray* offsets = cell_array->GetOffsetsArray();
    vtkDataArray* connectivity = cell_array->GetConnectivityArray();
    const vtkIdType ids = connectivity ? connectivity->GetNumberOfTuples() : 0;
    if (!offsets || offsets->GetNumberOfTuples() != cells + 1) {
        fail(path, "array offsets", "expected " + std::to_string(cells) + " offsets, found fewer");
    }
    const auto vertex_count = static_cast<std::int64_t>(mesh.points.size());
    mesh.tets.resize(kept.size());
    for (std::size_t t = 0; t < kept.size(); ++t) {
        const vtkIdType c = kept[t];
        const auto begin = static_cast<std::int64_t>(offsets->GetComponent(c, 0));
        const auto end = static_cast<std::int64_t>(offsets->GetComponent(c + 1, 0));
        const std::int64_t expected = vtk_cells::point_ids(types->GetValue(c));
        if (begin < 0 || end > ids || end - begin != expected) {
            fail(path, "array offsets",
                 "expected " + std::to_string(expected) + " point ids for cell " + std::to_string(c) + " (" +
                     vtk_cells::type_name(types->GetValue(c)) + "), found offsets " + std::to_string(begin) + ".." +
                     std::to_string(end) + " in " + std::to_string(ids) + " ids");
        }
        for (int k = 0; k < 4; ++k) {
            const double raw = connectivity->GetComponent(begin + k, 0);
            if (!(raw >= 0 && raw < static_cast<double>(vertex_count))) {
                fail(path, "array connectivity",
                     "expected point ids in [0, " + std::to_string(vertex_count) + "), found " +
                         std::to_string(static_cast<long long>(raw)) + " in cell " + std::to_string(c));
            }
            mesh.tets[t][k] = static_cast<VertexId>(raw);
        }
    }
    return kept;
}

// The element at `at` ('<' of a tag) up to its '>' outside quotes, with `name` set to its name;
// npos when the tag does not end.
std::size_t tag_end(const std::string& text, std::size_t at, std::string& name) {
    std::size_t p = at + 1;
    while (p < text.size() && (std::isalnum(static_cast<unsigned char>(text[p])) || text[p] == '_' || text[p] == ':')) ++p;
    name = text.substr(at + 1, p - at - 1);
    char quote = 0;
    for (; p < text.size(); ++p) {
        if (quote) {
            if (text[p] == quote) quote = 0;
        } else if (text[p] == '"' || text[p] == '\'') {
            quote = text[p];
        } else if (text[p] == '>') {
            return p;
        }
    }
    return std::string::npos;
}

// The attributes of the tag text [at, end) (after its name), quoted either way, as an XML parser
// splits them: a value holding `type="..."` is not taken for the attribute.
std::map<std::string, std::string> attributes_of(const std::string& text, std::size_t at, std::size_t end) {
    std::map<std::string, std::string> out;
    std::size_t p = at;
    while (p < end) {
        while (p < end && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
        const std::size_t key = p;
        while (p < end && text[p] != '=' && !std::isspace(static_cast<unsigned char>(text[p]))) ++p;
        const std::string name = text.substr(key, p - key);
        while (p < end && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
        if (p >= end || text[p] != '=') break;
        ++p;
        while (p < end && std::isspace(static_cast<unsigned char>(text[p]))) ++p;
        if (p >= end || (text[p] != '"' && text[p] != '\'')) break;
        const char quote = text[p++];
        const std::size_t value = p;
        while (p < end && text[p] != quote) ++p;
        out.emplace(name, text.substr(value, p - value));
        ++p;
    }
    return out;
}

// What VTK's reader would trip on, checked before it sees the file; each array is checked where
// its tag is. Compressed data (VTK File Formats, "Compressed data"): each array starts with a
// header of block count, block size, last block size and the compressed size of every block,
// raw or in base64, in the appended data or inline (format="binary"). VTK allocates every block
// as large as the header says before it decompresses anything, so each header is checked first
// (check_block_claims). VTK 9.1's XML reader also dereferences a null array for an array of a
// type it does not know (or of none), and writes past a string array holding more strings than
// its NumberOfTuples. So an unknown type or format (or none) is refused, a string array in the
// point or cell data is refused as every non-numeric array is, and string arrays in FieldData
// (Exodus's QA records, say), which ptet does not keep, are cut from the XML VTK reads. Returns
// the text VTK is to read instead of the file, if any was cut.
std::optional<std::string> xml_for_vtk(const std::string& path) {
    std::string text;
    {
        std::ifstream in(path, std::ios::binary);
        text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t appended = text.find("<AppendedData");
    const std::size_t head = appended == std::string::npos ? text.size() : appended;
    std::string name;
    const auto attributes_at = [&](std::size_t at, std::size_t end) {
        return attributes_of(text, at + 1 + name.size(), text[end - 1] == '/' ? end - 1 : end);
    };
    const auto value_of = [](const std::map<std::string, std::string>& attributes, const char* key) {
        const auto it = attributes.find(key);
        return it == attributes.end() ? std::string() : it->second;
    };

    // How compressed headers are written: the VTKFile's attributes; where the appended data
    // starts: after the '_' that follows its tag (anything but white space before it would make
    // VTK look elsewhere than these checks do).
    std::string compressor, encoding;
    std::uint64_t word = 4, data_start = 0;
    bool big_endian = false;
    if (const std::size_t file_tag = text.find("<VTKFile"); file_tag < head) {
        const std::size_t end = tag_end(text, file_tag, name);
        if (end != std::string::npos) {
            const auto file = attributes_at(file_tag, end);
            compressor = value_of(file, "compressor");
            word = value_of(file, "header_type") == "UInt64" ? 8 : 4;
            big_endian = value_of(file, "byte_order") == "BigEndian";
        }
    }
    const std::uint64_t ratio = compressor.find("LZMA") != std::string::npos ? 100000 : kDeflateMaxRatio;
    if (appended != std::string::npos && !compressor.empty()) {
        const std::size_t end = tag_end(text, appended, name);
        if (end != std::string::npos) encoding = value_of(attributes_at(appended, end), "encoding");
        if (encoding == "raw" || encoding == "base64") {
            data_start = end + 1;
            for (;; ++data_start) {
                if (data_start >= text.size()) fail(path, "AppendedData", "expected '_' before the appended data, found the end of the file");
                const char c = text[data_start];
                if (c == '_') break;
                if (c != ' ' && c != '\n' && c != '\r' && c != '\t') {
                    fail(path, "AppendedData", "expected only white space before its '_', found byte " +
                                                   std::to_string(static_cast<unsigned char>(c)));
                }
            }
            ++data_start;  // past '_'
        } else {
            encoding.clear();  // VTK's to read or refuse
        }
    }
    const std::uint64_t file_size = text.size();
    const auto raw_words = [&](std::uint64_t at, std::uint64_t count, std::vector<std::uint64_t>& out) {
        if (at > file_size || count > (file_size - at) / word) return false;
        out.assign(count, 0);
        for (std::uint64_t i = 0; i < count; ++i) {
            for (std::uint64_t k = 0; k < word; ++k) {
                out[i] |= std::uint64_t{static_cast<unsigned char>(text[at + i * word + (big_endian ? word - 1 - k : k)])} << (8 * k);
            }
        }
        return true;
    };

    static const char* const kNumeric[] = {"Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64", "Float32", "Float64", "Bit"};
    std::vector<std::pair<std::size_t, std::size_t>> cuts;  // [begin, end) of FieldData string arrays
    bool in_field_data = false;
    for (std::size_t at = text.find('<'); at < head; at = text.find('<', at + 1)) {
        const std::size_t end = tag_end(text, at, name);
        if (end == std::string::npos || end >= head) break;  // VTK's parser words it
        if (name.empty() && at + 1 < text.size() && text[at + 1] == '/') {
            if (text.compare(at, 12, "</FieldData>") == 0) in_field_data = false;
            at = end;
            continue;
        }
        if (name == "FieldData") in_field_data = text[end - 1] != '/';
        if (name != "DataArray" && name != "Array") {
            at = end;
            continue;
        }
        const auto attributes = attributes_at(at, end);
        const std::string type = value_of(attributes, "type"), array_name = value_of(attributes, "Name");
        const std::string array = "array " + (array_name.empty() ? std::string("(unnamed)") : array_name);
        const bool numeric = std::find_if(std::begin(kNumeric), std::end(kNumeric), [&](const char* t) { return type == t; }) != std::end(kNumeric);
        if (!numeric && type != "String") {
            fail(path, array, "expected an array type VTK reads (Int8 to UInt64, Float32, Float64, Bit or String), found " +
                                  (type.empty() ? std::string("none") : "'" + type + "'"));
        }
        const std::string format = value_of(attributes, "format");
        if (format != "ascii" && format != "binary" && format != "appended") {
            fail(path, array, "expected format ascii, binary or appended, found " + (format.empty() ? std::string("none") : "'" + format + "'"));
        }
        if (type == "String" && !in_field_data) {
            fail(path, array, "expected a numeric array, found a String array (ptet keeps numeric fields only)");
        }
        if (type == "String") {
            std::size_t close = end + 1;
            if (text[end - 1] != '/') {
                const std::string closing = "</" + name + ">";
                close = text.find(closing, end);
                if (close == std::string::npos || close >= head) fail(path, array, "expected " + closing + ", found none");
                close += closing.size();
            }
            cuts.push_back({at, close});
            at = close - 1;
            continue;
        }
        if (format == "binary" && !compressor.empty()) {
            // The text runs to the element's end; a file cut before it holds no whole array.
            const std::size_t close = text[end - 1] == '/' ? end + 1 : text.find('<', end);
            const std::size_t data_end = std::min(close, head);
            std::vector<std::uint64_t> words;
            if (close == std::string::npos || !base64_header(text, end + 1, data_end, word, big_endian, words)) {
                fail(path, array, "expected a compressed-data header in its base64 text, found too little text for it");
            }
            check_block_claims(path, array, words[1], words[2], std::vector<std::uint64_t>(words.begin() + 3, words.end()),
                               (data_end - end) * 3 / 4, ratio);
        }
        const std::string offset_text = value_of(attributes, "offset");
        if (format == "appended" && !encoding.empty() && !offset_text.empty()) {  // no offset: VTK's to refuse
            // VTK reads the leading digits of what it is given ("1.5" as 1): a header there would
            // be one these checks never saw.
            std::uint64_t offset = 0;
            if (!parse_whole_number(offset_text, offset)) {
                fail(path, array, "expected a whole number as the offset, found '" + offset_text.substr(0, 24) + "'");
            }
            if (offset > file_size - data_start) fail(path, array, "expected a compressed-data header within the file, found offset " + offset_text);
            const std::uint64_t header_at = data_start + offset;
            std::vector<std::uint64_t> words;
            if (encoding == "base64") {
                // The header in base64 at the offset, encoded apart from the data (padded).
                if (!base64_header(text, static_cast<std::size_t>(header_at), text.size(), word, big_endian, words)) {
                    fail(path, array, "expected a compressed-data header in the base64 data at offset " + offset_text + ", found too little text for it");
                }
                check_block_claims(path, array, words[1], words[2], std::vector<std::uint64_t>(words.begin() + 3, words.end()),
                                   (file_size - header_at) * 3 / 4, ratio);
            } else {
                if (!raw_words(header_at, 3, words)) fail(path, array, "expected a compressed-data header within the file, found offset " + offset_text);
                const std::uint64_t blocks = words[0];
                std::vector<std::uint64_t> compressed;
                if (blocks > 0 && !raw_words(header_at + 3 * word, blocks, compressed)) {
                    fail(path, array, "expected " + std::to_string(blocks) + " compressed block sizes within the file");
                }
                check_block_claims(path, array, words[1], words[2], compressed, file_size, ratio);
            }
        }
        at = end;
    }
    if (cuts.empty()) return std::nullopt;
    std::string kept;
    kept.reserve(text.size());
    std::size_t from = 0;
    for (const auto& [begin, end] : cuts) {
        kept.append(text, from, begin - from);
        from = end;
    }
    kept.append(text, from, std::string::npos);
    return kept;
}

}  // namespace

TetMesh read(const std::string& path, const ReadOptions& options) {
    try {
        if (std::optional<TetMesh> mesh = read_appended(path)) {
            check_field_shapes(*mesh, path);
            return std::move(*mesh);
        }
    } catch (const std::exception&) {
        // Repeated names, say (VTK keeps one array of a name, and its path says which), or no
        // memory for what the file claims: VTK's path words it.
    }
    return read_with_vtk(path, options);
}

TetMesh read_with_vtk(const std::string& path, const ReadOptions& options) {
    require_regular_file(path);
    check_counts_fit(path);
    const std::optional<std::string> xml = xml_for_vtk(path);

    VtkMessageCapture messages;
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    messages.observe(reader);
    if (xml) {
        reader->ReadFromInputStringOn();
        reader->SetInputString(*xml);
    } else {
        reader->SetFileName(path.c_str());
    }
    try {
        reader->Update();
    } catch (const std::bad_alloc&) {
        // VTK allocates a compressed block as large as its header says before decompressing it.
        fail(path, "", "VTK cannot read it: a size the file states is too large to allocate (std::bad_alloc)");
    } catch (const std::exception& e) {
        // VTK's reader lets some other malformed files through to a throwing allocation.
        fail(path, "", std::string("VTK cannot read it: its reader failed (") + e.what() + ")");
    }
    vtkUnstructuredGrid* grid = reader->GetOutput();
    if (messages.has_errors() || !grid) {
        fail(path, "", "VTK cannot read it: " + (messages.has_errors() ? messages.first_error() : "no output"));
    }

    TetMesh mesh;
    const vtkIdType points = grid->GetNumberOfPoints();
    if (points > kMaxElements || grid->GetNumberOfCells() > kMaxElements) {
        fail(path, "Piece", "expected at most " + std::to_string(kMaxElements) + " points and cells");
    }
    if (points > 0) {
        vtkDataArray* coordinates = grid->GetPoints() ? grid->GetPoints()->GetData() : nullptr;
        if (!coordinates || coordinates->GetNumberOfComponents() != 3 || coordinates->GetNumberOfTuples() != points) {
            fail(path, "array Points", "expected " + std::to_string(points) + " points of 3 coordinates");
        }
        mesh.points.resize(points);
        for (vtkIdType i = 0; i < points; ++i) {
            for (int k = 0; k < 3; ++k) {
                const double x = coordinates->GetComponent(i, k);
                if (!std::isfinite(x)) {
                    fail(path, "array Points",
                         "expected finite coordinates, found " + std::string(std::isnan(x) ? "NaN" : "Inf") +
                             " at point " + std::to_string(i));
                }
                mesh.points[i][k] = x;
            }
        }
    }
    const std::vector<vtkIdType> kept_cells = read_cells(path, grid, options, mesh);
    mesh.point_fields = read_arrays(path, grid->GetPointData(), points, "point");
    mesh.cell_fields = read_arrays(path, grid->GetCellData(), grid->GetNumberOfCells(), "cell", &kept_cells);
    std::vector<TwoValueArray> two_values;
    if (vtkFieldData* field_data = grid->GetFieldData()) {
        for (int i = 0; i < field_data->GetNumberOfArrays(); ++i) {
            vtkDataArray* a = field_data->GetArray(i);  // null for a string array
            if (!a || !a->GetName() || a->GetNumberOfValues() != 2) continue;
            const int type = a->GetDataType();
            two_values.push_back({a->GetName(), type != VTK_FLOAT && type != VTK_DOUBLE, {a->GetComponent(0, 0), a->GetNumberOfComponents() == 2 ? a->GetComponent(0, 1) : a->GetComponent(1, 0)}});
        }
    }
    if (const std::string problem = apply_group_names(two_values, mesh); !problem.empty()) fail(path, "FieldData", problem);
    check_field_shapes(mesh, path);
    return mesh;
}

}  // namespace ptet::vtu
