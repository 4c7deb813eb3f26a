// Medit reader: the Gamma Mesh Format of libMeshb, ASCII (.mesh, .sol) or binary (.meshb, .solb).
//   ASCII:  "MeshVersionFormatted V", then keywords by name, each table keyword followed by its
//           entry count (a solution keyword also by its type count and types) and its entries;
//           '#' starts a comment to the end of the line; "End" closes the file.
//   binary: the int 1 (byte-swapped in a file of the other byte order), the version V, then
//           keywords by code: the code, the position of the next keyword (8 bytes from V = 3 on,
//           else 4), the entry count (8 bytes in V = 4, else 4) and the entries; the code of End
//           (54) closes the file. Reals are float32 in V = 1, else float64; ints are 8 bytes in
//           V = 4, else 4.
// Vertex ids are 1-based. Tetrahedra are read, TetrahedraP2 with --linearize (the first four of
// their ten nodes are the corners); other volume elements are refused; Triangles are the tagged
// triangles (their references the tags); other lower-dimensional elements and the other keywords
// (corners, ridges, normals, ...) are skipped with a note. A binary keyword ptet does not know is
// skipped through its next-keyword position.
#include "converters/medit/medit.h"

#include "common/error.h"
#include "converters/byte_reader.h"
#include "converters/medit/medit_keywords.h"
#include "converters/text_io.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <map>

namespace ptet::medit {

namespace {

// The entries of one solution keyword: their types' components, and the values, entry-major.
struct Solution {
    std::int64_t count = 0;
    std::vector<int> components;  // one per type
    std::vector<double> values;
    int width() const {
        int w = 0;
        for (int c : components) w += c;
        return w;
    }
};

class Reader : private ByteReader {
public:
    Reader(const std::string& path, const ReadOptions& options)
        : ByteReader(path), options_(options), binary_(is_binary_path(path)) {
        hash_comments_ = !binary_;
    }

    TetMesh read_mesh();
    // The solutions at vertices and at tets of a .sol (.solb) file that goes with `mesh`.
    void read_solutions(TetMesh& mesh);

private:
    // The header of one keyword, whatever the file's kind.
    struct Header {
        int code = 0;
        const KeywordInfo* info = nullptr;  // nullptr: a binary code ptet does not know
        std::string name;
        std::uint64_t next = 0;  // binary: the position of the next keyword (0: not given)
        std::int64_t count = 0;  // table keywords
        Solution solution;       // solution keywords: count and components
    };

    void file_header();
    // The next keyword's header; false at End.
    bool next_keyword(Header& h);
    void skip_entries(const Header& h);
    // Binary: a keyword read to its end must end where its header said the next one starts.
    void check_next(const Header& h) {
        if (binary_ && h.next != 0 && h.next != pos_) {
            fail_at("expected the keyword after " + h.name + " at byte " + std::to_string(h.next) + ", as its header says, found " +
                      h.name + "'s entries ending at byte " + std::to_string(pos_));
        }
    }
    void read_values(Solution& s, const std::string& what);
    // The lines of a Comments keyword, kept with the '#' comments.
    void read_comments(const Header& h);

    template <class T>
    T raw(const std::string& what) {
        if (left() < sizeof(T)) fail_at("expected " + what + ", found the end of the file");
        unsigned char bytes[sizeof(T)];
        std::memcpy(bytes, data_.data() + pos_, sizeof(T));
        if (swapped_) std::reverse(bytes, bytes + sizeof(T));
        T v;
        std::memcpy(&v, bytes, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    std::int64_t int_value(const std::string& what) {
        if (!binary_) return integer(what, std::numeric_limits<std::int64_t>::min());
        return version_ >= 4 ? raw<std::int64_t>(what) : raw<std::int32_t>(what);
    }
    double real_value(const std::string& what) {
        if (!binary_) return real(what);
        return version_ == 1 ? static_cast<double>(raw<float>(what)) : raw<double>(what);
    }
    // Words of a keyword's header are 4 bytes in every binary version (libMeshb's RecWrd).
    std::int64_t header_word(const std::string& what) { return binary_ ? raw<std::int32_t>(what) : integer(what, std::numeric_limits<std::int64_t>::min()); }
    void dimension_keyword(const Header& h) {
        const std::int64_t d = header_word("the dimension");
        if (d != 3) fail_at("expected Dimension 3 (a volume mesh), found " + std::to_string(d));
        have_dimension_ = true;
        check_next(h);
    }
    // A 1-based vertex id of an element, as 0-based (checked against the vertex count once all
    // keywords are read: Vertices may come after).
    VertexId vertex_id() {
        const std::int64_t id = int_value("a vertex id");
        if (id < 1 || id > kMaxElements) fail_at("expected a vertex id from 1, found " + std::to_string(id));
        return static_cast<VertexId>(id - 1);
    }
    // One note for all that was skipped, the keywords with their entry counts.
    void note_skipped(const std::string& what) {
        if (skipped_.empty()) return;
        std::string list;
        for (const auto& [name, count] : skipped_) list += (list.empty() ? "" : ", ") + name + (count >= 0 ? " (" + std::to_string(count) + ")" : "");
        note("skipped " + what + ": " + list);
    }
    // Room for `count` entries of `ints` ints and `reals` reals in what is left, checked before
    // anything is allocated (ASCII: a character and a separator a number at the least, the last
    // one without its separator).
    void check_fits(std::int64_t count, std::int64_t ints, std::int64_t reals, const std::string& what) {
        const std::int64_t per = binary_ ? ints * (version_ >= 4 ? 8 : 4) + reals * (version_ == 1 ? 4 : 8) : 2 * (ints + reals);
        if (per > 0 && static_cast<std::uint64_t>(count) > (left() + (binary_ ? 0 : 1)) / static_cast<std::uint64_t>(per)) {
            fail_at("expected " + std::to_string(count) + " " + what + ", found " + std::to_string(left()) +
                      " bytes left in the file, too few to hold them");
        }
    }
    // "FILE: [SECTION, ]line N: what" in ASCII, "byte N" in binary, N where the reader is.
    [[noreturn]] void fail_at(const std::string& what) const {
        if (!binary_) fail_here(what);
        fail(path_, (section_.empty() ? "" : section_ + ", ") + "byte " + std::to_string(pos_), what);
    }
    void note(const std::string& text) {
        if (options_.notes) options_.notes->push_back(path_ + ": " + text);
    }

    const ReadOptions& options_;
    bool binary_ = false;
    bool swapped_ = false;  // binary, of the other byte order
    int version_ = 0;
    bool have_dimension_ = false;
    std::map<std::string, std::int64_t> skipped_;  // keyword name -> entries
};

void Reader::file_header() {
    if (binary_) {
        if (left() < 4) fail(path_, "byte 0", "expected the int 1 that opens a binary Medit file, found " + std::to_string(left()) + " bytes");
        std::int32_t code;
        std::memcpy(&code, data_.data(), 4);
        if (code == 0x01000000) {
            swapped_ = true;
        } else if (code != 1) {
            fail(path_, "byte 0", "expected the int 1 that opens a binary Medit file, found '" + printable(data_.substr(0, 4)) + "'" +
                                      (data_.compare(0, 4, "Mesh") == 0 ? " (an ASCII file: name it .mesh or .sol)" : ""));
        }
        pos_ = 4;
        version_ = raw<std::int32_t>("the format version");
        if (version_ < 1 || version_ > 4) fail(path_, "byte 4", "expected format version 1 to 4, found " + std::to_string(version_));
        return;
    }
    const std::string_view first = token_view("MeshVersionFormatted");
    if (first != "MeshVersionFormatted") {
        pos_ = 0;
        skip_space();
        fail_at("expected MeshVersionFormatted, found " + found_here() +
                  (data_.size() >= 4 && std::memcmp(data_.data(), "\x01\0\0\0", 4) == 0 ? " (a binary file: name it .meshb or .solb)" : ""));
    }
    version_ = static_cast<int>(integer("the format version", 1, 4));
}

bool Reader::next_keyword(Header& h) {
    h = Header{};
    if (binary_) {
        const std::size_t at = pos_;
        h.code = raw<std::int32_t>("a keyword code or End (54)");
        if (h.code < 1 || h.code > kLastKeyword) {
            pos_ = at;
            fail_at("expected a keyword code from 1 to " + std::to_string(kLastKeyword) + " at byte " + std::to_string(at) + ", found " +
                      std::to_string(h.code));
        }
        h.next = version_ >= 3 ? raw<std::uint64_t>("the position of the next keyword") : raw<std::uint32_t>("the position of the next keyword");
        if (h.code == kEnd) return false;
        h.info = keyword_by_code(h.code);
        h.name = h.code == kDimension ? "Dimension" : h.info ? h.info->name : "keyword " + std::to_string(h.code);
        if (h.next != 0 && (h.next < pos_ || h.next > data_.size())) {
            fail_at("expected the position of the keyword after " + h.name + " between byte " + std::to_string(pos_) + " and the file's end (" +
                      std::to_string(data_.size()) + "), found " + std::to_string(h.next));
        }
        if (h.code == kDimension) return true;
        if (!h.info) return true;  // its layout is unknown: only its position can pass it
    } else {
        skip_space();
        const std::size_t at = pos_;
        const std::string_view word = token_view("a keyword or End");
        if (word == "End") return false;
        if (word == "Dimension") {
            h.code = kDimension;
            h.name = "Dimension";
            return true;
        }
        h.info = keyword_by_name(word.data(), word.size());
        if (!h.info) {
            pos_ = at;
            fail_at("expected a Medit keyword (Vertices, Tetrahedra, SolAtVertices, ..., End), found " + found_here());
        }
        h.code = h.info->code;
        h.name = h.info->name;
    }
    section_ = h.name;
    if (!have_dimension_) fail_at("expected Dimension before " + h.name + ", found none");
    const std::int64_t most = version_ >= 4 ? std::numeric_limits<std::int64_t>::max() : std::numeric_limits<std::int32_t>::max();
    h.count = binary_ ? (version_ >= 4 ? raw<std::int64_t>("the entry count") : raw<std::int32_t>("the entry count"))
                      : integer("the entry count", 0, most);
    if (h.count < 0) fail_at("expected an entry count of 0 or more, found " + std::to_string(h.count));
    if (h.info->solution) {
        const std::int64_t types = header_word("the number of solution types");
        if (types < 1 || types > 1000) fail_at("expected 1 to 1000 solution types, found " + std::to_string(types));
        for (std::int64_t i = 0; i < types; ++i) {
            const std::int64_t type = header_word("a solution type");
            const int components = solution_components(type);
            if (components == 0) {
                fail_at("expected solution type 1 (scalar), 2 (vector), 3 (symmetric matrix) or 4 (matrix), found " + std::to_string(type));
            }
            h.solution.components.push_back(components);
        }
        h.solution.count = h.count;
    }
    return true;
}

void Reader::skip_entries(const Header& h) {
    if (h.info) skipped_[h.name] += h.count;
    else skipped_.emplace(h.name, -1);  // its entry count is not known
    if (binary_ && h.next != 0) {
        pos_ = h.next;
        return;
    }
    if (!h.info) fail_at("expected a keyword of known layout or its next-keyword position, found code " + std::to_string(h.code) + " without one");
    const std::int64_t ints = h.info->ints;
    const std::int64_t reals = h.info->solution ? h.solution.width() : h.info->reals;
    check_fits(h.count, ints, reals, "entries");
    if (binary_) {
        pos_ += static_cast<std::size_t>(h.count) * static_cast<std::size_t>(ints * (version_ >= 4 ? 8 : 4) + reals * (version_ == 1 ? 4 : 8));
        return;
    }
    for (std::int64_t i = 0; i < h.count * (ints + reals); ++i) token_view("an entry of " + h.name);
}

void Reader::read_comments(const Header& h) {
    if (binary_) {
        if (static_cast<std::uint64_t>(h.count) > left() / kCommentBytes) {
            fail_at("expected " + std::to_string(h.count) + " comments of " + std::to_string(kCommentBytes) + " bytes, found " +
                      std::to_string(left()) + " bytes left in the file");
        }
        for (std::int64_t i = 0; i < h.count; ++i) {
            const char* text = data_.data() + pos_;
            comments_.emplace_back(text, strnlen(text, kCommentBytes));
            pos_ += kCommentBytes;
        }
        return;
    }
    check_fits(h.count, 0, 1, "comment lines");
    to_next_line();
    for (std::int64_t i = 0; i < h.count; ++i) {
        if (pos_ >= data_.size()) fail_at("expected " + std::to_string(h.count) + " comment lines, found the end of the file");
        comments_.push_back(rest_of_line());
    }
}

void Reader::read_values(Solution& s, const std::string& what) {
    const int width = s.width();
    check_fits(s.count, 0, width, what);
    s.values.resize(static_cast<std::size_t>(s.count) * static_cast<std::size_t>(width));
    for (double& x : s.values) x = real_value("a solution value");
}

TetMesh Reader::read_mesh() {
    file_header();
    TetMesh mesh;
    std::vector<double> vertex_refs, tet_refs;
    bool have_vertices = false, have_tets = false, have_p2 = false, have_triangles = false;
    std::map<std::string, std::int64_t> refused;
    Header h;
    while (next_keyword(h)) {
        if (h.code == kDimension) {
            dimension_keyword(h);
            continue;
        }
        if (h.code == kVertices) {
            if (have_vertices) fail_at("expected one Vertices keyword, found another");
            have_vertices = true;
            if (h.count > kMaxElements) fail_at("expected at most " + std::to_string(kMaxElements) + " vertices, found " + std::to_string(h.count));
            check_fits(h.count, 1, 3, "vertices");
            mesh.points.resize(static_cast<std::size_t>(h.count));
            vertex_refs.resize(mesh.points.size());
            for (std::size_t i = 0; i < mesh.points.size(); ++i) {
                for (double& x : mesh.points[i]) {
                    x = real_value("a coordinate");
                    if (!std::isfinite(x)) {
                        fail_at("expected finite coordinates, found " + std::string(std::isnan(x) ? "NaN" : "Inf") + " at vertex " + std::to_string(i + 1));
                    }
                }
                vertex_refs[i] = static_cast<double>(int_value("a vertex reference"));
            }
            check_next(h);
        } else if (h.code == kTetrahedra || (h.code == kTetrahedraP2 && options_.linearize)) {
            const bool p2 = h.code == kTetrahedraP2;
            if (p2 ? have_p2 : have_tets) fail_at("expected one " + h.name + " keyword, found another");
            (p2 ? have_p2 : have_tets) = true;
            if (static_cast<std::int64_t>(mesh.tets.size()) + h.count > kMaxElements) {
                fail_at("expected at most " + std::to_string(kMaxElements) + " tetrahedra, found " + std::to_string(h.count));
            }
            const int nodes = p2 ? 10 : 4;
            check_fits(h.count, nodes + 1, 0, "tetrahedra");
            const std::size_t first = mesh.tets.size();
            mesh.tets.resize(first + static_cast<std::size_t>(h.count));
            tet_refs.resize(mesh.tets.size());
            for (std::size_t t = first; t < mesh.tets.size(); ++t) {
                for (int k = 0; k < nodes; ++k) {
                    const VertexId id = vertex_id();
                    if (k < 4) mesh.tets[t][k] = id;
                }
                tet_refs[t] = static_cast<double>(int_value("a tetrahedron reference"));
            }
            check_next(h);
        } else if (h.code == kTriangles) {
            if (have_triangles) fail_at("expected one Triangles keyword, found another");
            have_triangles = true;
            if (h.count > kMaxElements) fail_at("expected at most " + std::to_string(kMaxElements) + " triangles, found " + std::to_string(h.count));
            check_fits(h.count, 4, 0, "triangles");
            auto& triangles = mesh.triangles;
            triangles.corners.resize(static_cast<std::size_t>(h.count));
            triangles.tags.resize(triangles.corners.size());
            for (std::size_t f = 0; f < triangles.corners.size(); ++f) {
                for (VertexId& corner : triangles.corners[f]) corner = vertex_id();
                const std::int64_t ref = int_value("a triangle reference");
                if (ref < std::numeric_limits<std::int32_t>::min() || ref > std::numeric_limits<std::int32_t>::max()) {
                    fail_at("expected a triangle reference that fits 32 bits, found " + std::to_string(ref));
                }
                triangles.tags[f] = static_cast<std::int32_t>(ref);
            }
            check_next(h);
        } else if (h.code == kComments) {
            read_comments(h);
            check_next(h);
        } else if (h.info && h.info->cell_dimension == 3) {
            refused[h.name] += h.count;
            skip_entries(h);
        } else {
            skip_entries(h);
        }
        section_.clear();
    }
    section_.clear();
    if (!have_dimension_) fail(path_, "", "expected Dimension 3, found no Dimension keyword");
    if (!refused.empty()) {
        std::string found;
        for (const auto& [name, count] : refused) found += (found.empty() ? "" : ", ") + std::to_string(count) + " " + name;
        fail(path_, "", "expected only Tetrahedra among the volume elements, found " + found +
                            (refused.count("TetrahedraP2") ? "; --linearize keeps the corners of TetrahedraP2" : ""));
    }
    if (!have_vertices) fail(path_, "", "expected a Vertices keyword, found none");
    if (!have_tets && !have_p2) fail(path_, "", "expected a Tetrahedra keyword, found none");
    // Every element's vertex ids within the Vertices read.
    const auto check_ids = [&](const auto& elements, const char* keyword, const char* element) {
        for (std::size_t e = 0; e < elements.size(); ++e) {
            for (VertexId v : elements[e]) {
                if (static_cast<std::size_t>(v) >= mesh.points.size()) {
                    fail(path_, keyword, "expected vertex ids from 1 to " + std::to_string(mesh.points.size()) + ", found " +
                                             std::to_string(v + 1) + " in " + element + " " + std::to_string(e + 1));
                }
            }
        }
    };
    check_ids(mesh.tets, "Tetrahedra", "tetrahedron");
    check_ids(mesh.triangles.corners, "Triangles", "triangle");
    note_skipped("what is not a vertex, triangle or tetrahedron");
    // References: kept unless all are 0 (what a file without them holds).
    const auto keep_refs = [](std::vector<double>& refs, std::vector<Field>& fields) {
        if (std::any_of(refs.begin(), refs.end(), [](double r) { return r != 0; })) fields.push_back({"medit:ref", 1, std::move(refs)});
    };
    keep_refs(vertex_refs, mesh.point_fields);
    keep_refs(tet_refs, mesh.cell_fields);
    return mesh;
}

void Reader::read_solutions(TetMesh& mesh) {
    file_header();
    Solution at_vertices, at_tets;
    bool have_vertices = false, have_tets = false;
    Header h;
    while (next_keyword(h)) {
        if (h.code == kDimension) {
            dimension_keyword(h);
            continue;
        }
        if (h.code == kSolAtVertices || h.code == kSolAtTetrahedra) {
            const bool vertices = h.code == kSolAtVertices;
            if (vertices ? have_vertices : have_tets) fail_at("expected one " + h.name + " keyword, found another");
            (vertices ? have_vertices : have_tets) = true;
            const std::size_t rows = vertices ? mesh.points.size() : mesh.tets.size();
            if (static_cast<std::uint64_t>(h.count) != rows) {
                fail_at("expected " + std::to_string(rows) + " entries, one for each " + (vertices ? "vertex" : "tetrahedron") + " of the mesh, found " +
                        std::to_string(h.count));
            }
            Solution& s = vertices ? at_vertices : at_tets;
            s = std::move(h.solution);
            read_values(s, "entries");
            check_next(h);
        } else if (h.code == kComments) {
            read_comments(h);
            check_next(h);
        } else {
            skip_entries(h);
        }
        section_.clear();
    }
    section_.clear();
    note_skipped("the solutions not at vertices or tetrahedra");
    // Fields as a ptet comment names them, else one a solution type.
    const auto take = [&](Solution& s, const std::string& kind, const std::string& prefix, std::vector<Field>& out) {
        if (s.components.empty()) return;
        const auto width = static_cast<std::size_t>(s.width());
        std::vector<text_io::FieldLayout> layout;
        if (auto named = text_io::layout_from_comments(comments_, kind, width)) {
            layout = *named;
        } else {
            for (std::size_t i = 0; i < s.components.size(); ++i) layout.push_back({prefix + std::to_string(i), s.components[i]});
        }
        std::size_t offset = 0;
        for (const auto& f : layout) {
            const auto c = static_cast<std::size_t>(f.components);
            Field field{f.name, f.components, std::vector<double>(static_cast<std::size_t>(s.count) * c)};
            for (std::size_t row = 0; row < static_cast<std::size_t>(s.count); ++row) {
                std::copy_n(s.values.begin() + static_cast<std::ptrdiff_t>(row * width + offset), c,
                            field.values.begin() + static_cast<std::ptrdiff_t>(row * c));
            }
            offset += c;
            out.push_back(std::move(field));
        }
    };
    take(at_vertices, "point", "sol", mesh.point_fields);
    take(at_tets, "cell", "tet_sol", mesh.cell_fields);
}

}  // namespace

bool is_binary_path(const std::string& path) {
    const std::string e = std::filesystem::path(path).extension().string();
    return !e.empty() && (e.back() == 'b' || e.back() == 'B');
}

std::string solution_path(const std::string& mesh_path) {
    return std::filesystem::path(mesh_path).replace_extension(is_binary_path(mesh_path) ? ".solb" : ".sol").string();
}

TetMesh read(const std::string& path, const ReadOptions& options) {
    TetMesh mesh = Reader(path, options).read_mesh();
    const std::string sol = solution_path(path);
    std::error_code ec;
    if (std::filesystem::is_regular_file(sol, ec)) {
        try {
            Reader(sol, options).read_solutions(mesh);
        } catch (const Error& e) {
            throw Error(std::string(e.what()) + " (the fields of " + path + ")");
        }
        if (options.notes) options.notes->push_back(path + ": read its fields from " + sol);
    }
    check_field_shapes(mesh, path);
    return mesh;
}

}  // namespace ptet::medit
