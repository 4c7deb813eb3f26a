// Legacy VTK reader, written for ptet (VTK's own legacy reader allocates from the counts a file
// claims before it reads anything). The layout:
//   # vtk DataFile Version X.Y        (X below 5: cells as counts and ids; 5.x: OFFSETS, CONNECTIVITY)
//   a title line
//   ASCII | BINARY                     (binary: big-endian, each block after the line that announces it)
//   DATASET UNSTRUCTURED_GRID
//   then, in any order: POINTS n TYPE, CELLS a b, CELL_TYPES n, FIELD (the data set's own, skipped),
//   METADATA (skipped to the next blank line), POINT_DATA n / CELL_DATA n followed by SCALARS,
//   COLOR_SCALARS, LOOKUP_TABLE (skipped), VECTORS, NORMALS, TEXTURE_COORDINATES, TENSORS,
//   TENSORS6, GLOBAL_IDS, PEDIGREE_IDS and FIELD arrays.
// Keywords and type names are case-insensitive, as VTK reads them; array names are
// percent-decoded (VTK writes a space as %20). Every array becomes a float64 field.
#include "converters/vtk_legacy/vtk_legacy.h"

#include "common/error.h"
#include "common/text_scanner.h"
#include "converters/byte_reader.h"
#include "converters/vtk_cells.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

namespace ptet::vtk_legacy {

namespace {

std::string upper(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
    return s;
}

// A data type of the format: its size in binary, and how its bits read.
struct DataType {
    std::string name;
    int size = 0;
    enum Kind { signed_int, unsigned_int, real } kind = real;
};

bool data_type(const std::string& token, DataType& type) {
    struct Known {
        const char* name;
        int size;
        DataType::Kind kind;
    };
    // "long" is 8 bytes: what VTK writes on the 64-bit systems it runs on.
    static const Known known[] = {
        {"UNSIGNED_CHAR", 1, DataType::unsigned_int}, {"CHAR", 1, DataType::signed_int},
        {"UNSIGNED_SHORT", 2, DataType::unsigned_int}, {"SHORT", 2, DataType::signed_int},
        {"UNSIGNED_INT", 4, DataType::unsigned_int},  {"INT", 4, DataType::signed_int},
        {"UNSIGNED_LONG", 8, DataType::unsigned_int}, {"LONG", 8, DataType::signed_int},
        {"FLOAT", 4, DataType::real},                 {"DOUBLE", 8, DataType::real},
        {"VTKTYPEINT8", 1, DataType::signed_int},     {"VTKTYPEUINT8", 1, DataType::unsigned_int},
        {"VTKTYPEINT16", 2, DataType::signed_int},    {"VTKTYPEUINT16", 2, DataType::unsigned_int},
        {"VTKTYPEINT32", 4, DataType::signed_int},    {"VTKTYPEUINT32", 4, DataType::unsigned_int},
        {"VTKTYPEINT64", 8, DataType::signed_int},    {"VTKTYPEUINT64", 8, DataType::unsigned_int},
        {"VTKIDTYPE", 8, DataType::signed_int},       {"SIGNED_CHAR", 1, DataType::signed_int},
    };
    const std::string u = upper(token);
    for (const Known& k : known) {
        if (u == k.name) {
            type = {token, k.size, k.kind};
            return true;
        }
    }
    return false;
}

std::string percent_decoded(const std::string& name) {
    std::string out;
    for (std::size_t i = 0; i < name.size(); ++i) {
        const auto hex = [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; };
        if (name[i] == '%' && i + 2 < name.size() && hex(name[i + 1]) && hex(name[i + 2])) {
            out += static_cast<char>(std::stoi(name.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += name[i];
        }
    }
    return out;
}

class Reader : private ByteReader {
public:
    Reader(const std::string& path, const ReadOptions& options) : ByteReader(path), options_(options) {}

    TetMesh read();

private:
    enum class Attributes { none, point, cell };

    // The keyword `word` (any case) next, else an error that shows what is there instead.
    void expect_keyword(const std::string& word, const std::string& where) {
        skip_space();
        const std::size_t at = pos_;
        if (upper(token(word + where)) != word) {
            pos_ = at;
            fail_here("expected " + word + where + ", found " + found_here());
        }
    }
    DataType type_token(const std::string& what) {
        const std::size_t at = pos_;
        const std::string t = token("the data type of " + what);
        DataType type;
        if (!data_type(t, type)) {
            pos_ = at;
            skip_space();
            fail_here("expected the data type of " + what +
                      " (char, unsigned_char, short, unsigned_short, int, unsigned_int, long, unsigned_long, float, "
                      "double, vtktypeint64, ...), found " + found_here());
        }
        return type;
    }
    // `n` values of `type` as doubles (integers exact up to 2^53), checked against what is left
    // of the file before any room is made.
    std::vector<double> reals(const DataType& type, std::int64_t n, const std::string& what) {
        std::vector<double> out;
        read_values(type, n, what, [&](std::size_t size) { out.resize(size); },
                    [&](std::size_t i, double x) { out[i] = x; });
        return out;
    }
    // Read past, nothing kept (what is not mesh data takes no memory).
    void skip_values(const DataType& type, std::int64_t n, const std::string& what) {
        read_values(type, n, what, [](std::size_t) {}, [](std::size_t, double) {});
    }
    std::vector<std::int64_t> integers(const DataType& type, std::int64_t n, const std::string& what) {
        if (type.kind == DataType::real) fail_here("expected an integer type for " + what + ", found '" + type.name + "'");
        std::vector<std::int64_t> out;
        read_values(type, n, what, [&](std::size_t size) { out.resize(size); },
                    [&](std::size_t i, double x) { out[i] = static_cast<std::int64_t>(x); }, &out);
        return out;
    }
    template <class Resize, class Put>
    void read_values(const DataType& type, std::int64_t n, const std::string& what, Resize resize, Put put,
                     std::vector<std::int64_t>* exact = nullptr);
    Field field_array(const std::string& name, int components, std::int64_t tuples, const DataType& type, const std::string& what);
    void attribute(const std::string& keyword, std::int64_t tuples, std::vector<Field>& arrays);
    void field(std::vector<Field>* arrays, std::int64_t tuples);
    void skip_metadata();

    const ReadOptions& options_;
    bool binary_ = false;
};

template <class Resize, class Put>
void Reader::read_values(const DataType& type, std::int64_t n, const std::string& what, Resize resize, Put put,
                         std::vector<std::int64_t>* exact) {
    if (binary_) {
        to_next_line();
        const std::size_t rest = left();
        if (static_cast<std::uint64_t>(n) > rest / static_cast<std::size_t>(type.size)) {
            fail_here("expected " + std::to_string(n) + " binary " + type.name + " values of " + what + " (" +
                      std::to_string(n) + " x " + std::to_string(type.size) + " bytes), found " + std::to_string(rest) +
                      " bytes left in the file");
        }
        resize(static_cast<std::size_t>(n));
        const auto* p = reinterpret_cast<const unsigned char*>(data_.data() + pos_);
        for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i, p += type.size) {
            std::uint64_t bits = 0;
            for (int b = 0; b < type.size; ++b) bits = bits << 8 | p[b];  // big-endian
            double x;
            if (type.kind == DataType::real) {
                if (type.size == 4) {
                    const auto b32 = static_cast<std::uint32_t>(bits);
                    float f;
                    std::memcpy(&f, &b32, 4);
                    x = f;
                } else {
                    std::memcpy(&x, &bits, 8);
                }
            } else if (type.kind == DataType::signed_int) {
                const int shift = 64 - 8 * type.size;
                const auto v = static_cast<std::int64_t>(bits << shift) >> shift;  // sign-extended
                if (exact) (*exact)[i] = v;
                x = static_cast<double>(v);
            } else {
                if (exact) (*exact)[i] = bits > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()) ? -1 : static_cast<std::int64_t>(bits);
                x = static_cast<double>(bits);
            }
            if (!exact) put(i, x);
        }
        pos_ += static_cast<std::size_t>(n) * static_cast<std::size_t>(type.size);
        return;
    }
    // ASCII: every value takes at least one character and a separator.
    if (static_cast<std::uint64_t>(n) > (left() + 1) / 2) {
        fail_here("expected " + std::to_string(n) + " values of " + what + ", found a file of " + std::to_string(left()) +
                  " bytes left, too few to hold them");
    }
    resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
        skip_space();
        const std::size_t at = pos_;
        if (at >= data_.size()) fail_here("expected value " + std::to_string(i) + " of " + std::to_string(n) + " of " + what + ", found the end of the file");
        while (pos_ < data_.size() && !std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
        const std::string_view t(data_.data() + at, pos_ - at);  // no copy: millions of values
        if (type.kind == DataType::real) {
            double x;
            if (!parse_real(t, x)) {
                pos_ = at;
                fail_here("expected a number (value " + std::to_string(i) + " of " + what + "), found " + found_here());
            }
            put(i, x);
        } else {
            std::int64_t v;
            if (!parse_integer(t, v)) {
                pos_ = at;
                fail_here("expected a whole number (value " + std::to_string(i) + " of " + what + "), found " + found_here());
            }
            if (exact) (*exact)[i] = v;
            else put(i, static_cast<double>(v));
        }
    }
}

Field Reader::field_array(const std::string& name, int components, std::int64_t tuples, const DataType& type,
                                  const std::string& what) {
    if (components < 1 || components > kMaxFieldComponents) {
        fail_here("expected 1 to " + std::to_string(kMaxFieldComponents) + " components for " + what + ", found " +
                  std::to_string(components));
    }
    if (tuples > std::numeric_limits<std::int64_t>::max() / components) fail_here("expected a size that fits for " + what);
    return {percent_decoded(name), components, reals(type, tuples * components, what)};
}

// One array of POINT_DATA or CELL_DATA (`tuples` rows) after its keyword.
void Reader::attribute(const std::string& keyword, std::int64_t tuples, std::vector<Field>& arrays) {
    if (keyword == "FIELD") return field(&arrays, tuples);
    if (keyword == "LOOKUP_TABLE") {  // a colour table of SCALARS: not mesh data
        token("the name of the lookup table");
        const std::int64_t size = integer("the size of the lookup table", 0, std::int64_t(1) << 40);
        skip_values(binary_ ? DataType{"unsigned_char", 1, DataType::unsigned_int} : DataType{"float", 4, DataType::real}, size * 4,
                    "the lookup table");
        return;
    }
    const std::string name = token("the name of the " + keyword + " array");
    const std::string what = keyword + " " + name;
    if (keyword == "COLOR_SCALARS") {
        const int components = static_cast<int>(integer("the number of values of " + what, 0, kMaxFieldComponents));
        // Binary: bytes, 0..255 for 0..1; ASCII: floats in 0..1.
        Field a = field_array(name, components, tuples,
                              binary_ ? DataType{"unsigned_char", 1, DataType::unsigned_int} : DataType{"float", 4, DataType::real}, what);
        if (binary_) {
            for (double& x : a.values) x /= 255.0;
        }
        arrays.push_back(std::move(a));
        return;
    }
    int components = 1;
    DataType type;
    if (keyword == "TEXTURE_COORDINATES") {
        components = static_cast<int>(integer("the dimension of " + what, 0, 3));
        type = type_token(what);
    } else {
        type = type_token(what);
        if (keyword == "SCALARS") {
            // An optional component count ends the line; a LOOKUP_TABLE line follows, as VTK requires.
            std::string rest = rest_of_line();
            rest.erase(0, rest.find_first_not_of(" \t"));
            rest.erase(rest.find_last_not_of(" \t") + 1);
            if (!rest.empty()) {
                std::int64_t n;
                if (!parse_integer(rest, n) || n < 1 || n > kMaxFieldComponents) {
                    fail_here("expected 1 to " + std::to_string(kMaxFieldComponents) + " components for " + what + ", found '" +
                              rest.substr(0, 24) + "'");
                }
                components = static_cast<int>(n);
            }
            expect_keyword("LOOKUP_TABLE", " after " + what);
            token("the name of the lookup table of " + what);
        } else if (keyword == "VECTORS" || keyword == "NORMALS") {
            components = 3;
        } else if (keyword == "TENSORS") {
            components = 9;
        } else if (keyword == "TENSORS6") {
            components = 6;
        } else if (keyword == "GLOBAL_IDS" || keyword == "PEDIGREE_IDS") {
            components = 1;
        } else {
            fail_here("expected an array keyword (SCALARS, VECTORS, NORMALS, TENSORS, FIELD, ...), found '" + keyword + "'");
        }
    }
    arrays.push_back(field_array(name, components, tuples, type, what));
}

// FIELD NAME k, then k arrays "NAME components tuples TYPE" with their values. `arrays` null:
// the data set's own field data, read past; else every array must have `tuples` tuples.
void Reader::field(std::vector<Field>* arrays, std::int64_t tuples) {
    const std::string field_name = token("the name of the FIELD");
    const std::int64_t k = integer("the number of arrays of FIELD " + field_name, 0, 1 << 20);
    for (std::int64_t i = 0; i < k; ++i) {
        const std::string name = token("the name of array " + std::to_string(i) + " of FIELD " + field_name);
        if (upper(name) == "NULL_ARRAY") continue;
        const std::string what = "array " + name;
        const auto components = integer("the number of components of " + what, 0, 1 << 20);
        const std::int64_t n = integer("the number of tuples of " + what);
        const DataType type = type_token(what);
        if (!arrays) {
            if (n > std::numeric_limits<std::int64_t>::max() / std::max<std::int64_t>(components, 1)) fail_here("expected a size that fits for " + what);
            skip_values(type, n * components, what);
            continue;
        }
        if (n != tuples) {
            fail_here("expected " + std::to_string(tuples) + " tuples in " + what + ", found " + std::to_string(n));
        }
        arrays->push_back(field_array(name, static_cast<int>(components), n, type, what));
    }
}

// METADATA: text lines up to the next blank one (component names, information keys).
void Reader::skip_metadata() {
    rest_of_line();
    while (pos_ < data_.size()) {
        const std::string line = rest_of_line();
        if (line.find_first_not_of(" \t\r") == std::string::npos) return;
    }
}

TetMesh Reader::read() {
    const std::string head = rest_of_line();
    const std::string magic = "# vtk DataFile Version";
    if (upper(head.substr(0, magic.size())) != upper(magic)) {
        pos_ = 0;
        fail_here("expected a legacy VTK file ('" + magic + " X.Y'), found '" + printable(head.substr(0, 40)) + "'");
    }
    std::int64_t version_major = 0;
    {
        std::string version = head.substr(magic.size());
        version.erase(0, version.find_first_not_of(" \t"));
        version = version.substr(0, version.find('.'));
        if (!parse_integer(version, version_major) || version_major < 1) {
            pos_ = 0;
            fail_here("expected a version X.Y after '" + magic + "', found '" + printable(head.substr(magic.size(), 24)) + "'");
        }
    }
    rest_of_line();  // the title
    skip_space();
    const std::size_t encoding_at = pos_;
    const std::string encoding = upper(token("ASCII or BINARY"));
    if (encoding != "ASCII" && encoding != "BINARY") {
        pos_ = encoding_at;
        fail_here("expected ASCII or BINARY, found " + found_here());
    }
    binary_ = encoding == "BINARY";
    expect_keyword("DATASET", "");
    const std::string dataset = token("the data set type");
    if (upper(dataset) != "UNSTRUCTURED_GRID") {
        fail_here("expected DATASET UNSTRUCTURED_GRID (a mesh of tetrahedra), found DATASET " + dataset);
    }

    std::vector<double> points;
    std::int64_t point_count = -1, cell_count = -1;
    std::vector<std::int64_t> offsets, connectivity, types;
    std::vector<Field> point_arrays, cell_arrays;
    Attributes current = Attributes::none;
    std::int64_t attribute_tuples = 0;
    while (!at_end()) {
        const std::size_t at = pos_;
        const std::string keyword = upper(token("a keyword"));
        if (keyword == "POINTS") {
            if (point_count >= 0) fail_here("expected one POINTS section, found another");
            point_count = integer("the number of points", 0, std::numeric_limits<VertexId>::max());
            points = reals(type_token("POINTS"), point_count * 3, "POINTS");
        } else if (keyword == "CELLS") {
            if (cell_count >= 0) fail_here("expected one CELLS section, found another");
            const std::int64_t a = integer("the number of cells"), b = integer("the size of the cell list");
            if (version_major >= 5) {
                // a: offsets (cells + 1, or 0), b: connectivity ids; each a typed array.
                expect_keyword("OFFSETS", " (a version 5 cell list)");
                offsets = integers(type_token("OFFSETS"), a, "OFFSETS");
                expect_keyword("CONNECTIVITY", " (a version 5 cell list)");
                connectivity = integers(type_token("CONNECTIVITY"), b, "CONNECTIVITY");
                cell_count = a > 0 ? a - 1 : 0;
                if (!offsets.empty() && (offsets.front() != 0 || offsets.back() != b)) {
                    fail_here("expected OFFSETS from 0 to " + std::to_string(b) + ", found " + std::to_string(offsets.front()) +
                              " to " + std::to_string(offsets.back()));
                }
            } else {
                // a cells, b ints: each cell its id count, then its ids.
                const std::vector<std::int64_t> list = integers(DataType{"int", 4, DataType::signed_int}, b, "CELLS");
                cell_count = a;
                if (cell_count > b) fail_here("expected a cell list of at least " + std::to_string(a) + " ints, found " + std::to_string(b));
                offsets.assign(static_cast<std::size_t>(a + 1), 0);
                connectivity.reserve(static_cast<std::size_t>(b - a));
                std::size_t i = 0;
                for (std::int64_t c = 0; c < a; ++c) {
                    if (i >= list.size()) fail_here("expected " + std::to_string(a) + " cells in the cell list, found " + std::to_string(c));
                    const std::int64_t n = list[i++];
                    if (n < 0 || static_cast<std::uint64_t>(n) > list.size() - i) {
                        fail_here("expected cell " + std::to_string(c) + "'s id count within the cell list, found " + std::to_string(n));
                    }
                    connectivity.insert(connectivity.end(), list.begin() + static_cast<std::ptrdiff_t>(i),
                                        list.begin() + static_cast<std::ptrdiff_t>(i + static_cast<std::size_t>(n)));
                    i += static_cast<std::size_t>(n);
                    offsets[static_cast<std::size_t>(c + 1)] = static_cast<std::int64_t>(connectivity.size());
                }
                if (i != list.size()) fail_here("expected a cell list of " + std::to_string(i) + " ints, found " + std::to_string(b));
            }
            for (std::size_t c = 1; c < offsets.size(); ++c) {
                if (offsets[c] < offsets[c - 1]) fail_here("expected OFFSETS that never decrease, found " + std::to_string(offsets[c]) + " after " + std::to_string(offsets[c - 1]));
            }
        } else if (keyword == "CELL_TYPES") {
            const std::int64_t n = integer("the number of cell types");
            if (cell_count < 0 || n != cell_count) {
                fail_here("expected CELL_TYPES after CELLS, as many as cells (" + std::to_string(std::max<std::int64_t>(cell_count, 0)) + "), found " + std::to_string(n));
            }
            types = integers(DataType{"int", 4, DataType::signed_int}, n, "CELL_TYPES");
        } else if (keyword == "METADATA") {
            skip_metadata();
        } else if (keyword == "FIELD" && current == Attributes::none) {
            field(nullptr, 0);
        } else if (keyword == "POINT_DATA" || keyword == "CELL_DATA") {
            const bool point = keyword == "POINT_DATA";
            attribute_tuples = integer("the number of tuples of " + keyword);
            const std::int64_t expected = point ? point_count : cell_count;
            if (attribute_tuples != expected) {
                fail_here("expected " + keyword + " " + std::to_string(std::max<std::int64_t>(expected, 0)) + " (after " +
                          (point ? "POINTS" : "CELLS") + ", one tuple per " + (point ? "point" : "cell") + "), found " +
                          std::to_string(attribute_tuples));
            }
            current = point ? Attributes::point : Attributes::cell;
        } else if (current != Attributes::none &&
                   (keyword == "SCALARS" || keyword == "COLOR_SCALARS" || keyword == "LOOKUP_TABLE" || keyword == "VECTORS" ||
                    keyword == "NORMALS" || keyword == "TEXTURE_COORDINATES" || keyword == "TENSORS" || keyword == "TENSORS6" ||
                    keyword == "GLOBAL_IDS" || keyword == "PEDIGREE_IDS" || keyword == "FIELD")) {
            attribute(keyword, attribute_tuples, current == Attributes::point ? point_arrays : cell_arrays);
        } else {
            pos_ = at;
            fail_here("expected a keyword of an unstructured grid (POINTS, CELLS, CELL_TYPES, POINT_DATA, CELL_DATA, "
                      "SCALARS, VECTORS, FIELD, ...), found " + found_here());
        }
    }
    if (point_count < 0) fail_here("expected POINTS, found the end of the file");
    if (cell_count < 0) fail_here("expected CELLS, found the end of the file");
    if (static_cast<std::int64_t>(types.size()) != cell_count) fail_here("expected CELL_TYPES, found the end of the file");

    TetMesh mesh;
    mesh.points.resize(static_cast<std::size_t>(point_count));
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            const double x = points[3 * i + static_cast<std::size_t>(k)];
            if (!std::isfinite(x)) {
                fail(path_, "POINTS", "expected finite coordinates, found " + std::string(std::isnan(x) ? "NaN" : "Inf") + " at point " + std::to_string(i));
            }
            mesh.points[i][k] = x;
        }
    }
    vtk_cells::TypeCounts counts;
    std::vector<std::size_t> kept;
    for (std::size_t c = 0; c < types.size(); ++c) {
        const auto type = types[c];
        const int t = type < 0 || type > 255 ? -1 : static_cast<int>(type);
        if (vtk_cells::kept(t, options_)) kept.push_back(c);
        counts.add(t, options_);
    }
    counts.report(path_, "CELL_TYPES", options_);
    mesh.tets.resize(kept.size());
    for (std::size_t k = 0; k < kept.size(); ++k) {
        const std::size_t c = kept[k];
        const std::int64_t begin = offsets[c], end = offsets[c + 1];
        const int expected = vtk_cells::point_ids(static_cast<int>(types[c]));
        if (end - begin != expected) {
            fail(path_, "CELLS", "expected " + std::to_string(expected) + " point ids for cell " + std::to_string(c) + " (" +
                                     vtk_cells::type_name(static_cast<int>(types[c])) + "), found " + std::to_string(end - begin));
        }
        for (int q = 0; q < 4; ++q) {
            const std::int64_t id = connectivity[static_cast<std::size_t>(begin + q)];
            if (id < 0 || id >= point_count) {
                fail(path_, "CELLS", "expected point ids in [0, " + std::to_string(point_count) + "), found " + std::to_string(id) +
                                         " in cell " + std::to_string(c));
            }
            mesh.tets[k][q] = static_cast<VertexId>(id);
        }
    }
    mesh.point_fields = std::move(point_arrays);
    for (Field& a : cell_arrays) {
        Field f{std::move(a.name), a.components, {}};
        f.values.reserve(kept.size() * static_cast<std::size_t>(a.components));
        for (std::size_t c : kept) {
            f.values.insert(f.values.end(), a.values.begin() + static_cast<std::ptrdiff_t>(c * static_cast<std::size_t>(a.components)),
                            a.values.begin() + static_cast<std::ptrdiff_t>((c + 1) * static_cast<std::size_t>(a.components)));
        }
        mesh.cell_fields.push_back(std::move(f));
    }
    check_field_shapes(mesh, path_);
    return mesh;
}

}  // namespace

TetMesh read(const std::string& path, const ReadOptions& options) { return Reader(path, options).read(); }

}  // namespace ptet::vtk_legacy
