// Medit writer: ASCII (.mesh + .sol, MeshVersionFormatted 2) or binary (.meshb + .solb, version 2,
// or 3 when a file passes 2 GiB), as libMeshb lays them out: Dimension 3, Vertices with their
// references, Tetrahedra with theirs, the tagged triangles as Triangles with their tags as
// references, End. The references are the fields "medit:ref" when they
// are whole numbers that fit an int (else 0, and the field goes to the solution file like any
// other); tets without such a field take their Gmsh physical groups (mesh/region_tags.h). Every
// other point field goes to SolAtVertices and every other cell field to SolAtTetrahedra, as a
// scalar, vector, symmetric matrix or matrix (1, 3, 6, 9 components) or as that many scalars;
// the .sol names them in a "# ptet point fields:" comment, the .solb in the same line of a
// Comments keyword (if the line fits its 255 bytes). Without such fields no solution file is
// written, and one of the same name is reported obsolete (WriteResult), since readers of the
// mesh would take it for its fields. The files are renamed into place together.
#include "converters/medit/medit.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "converters/medit/medit_keywords.h"
#include "converters/text_io.h"
#include "mesh/region_tags.h"

#include <cstring>

namespace ptet::medit {

namespace {

template <class T>
void append_raw(std::string& out, T value) {  // this machine's byte order, which the int 1 records
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

// The solution types of the fields, in order: one a field of 1, 3, 6 or 9 components, else one
// scalar a component.
std::vector<int> solution_types(const std::vector<const Field*>& fields) {
    std::vector<int> types;
    for (const Field* f : fields) {
        switch (f->components) {
            case 1: types.push_back(1); break;
            case 3: types.push_back(2); break;
            case 6: types.push_back(3); break;
            case 9: types.push_back(4); break;
            default: types.insert(types.end(), static_cast<std::size_t>(f->components), 1);
        }
    }
    return types;
}

int total_components(const std::vector<const Field*>& fields) {
    int n = 0;
    for (const Field* f : fields) n += f->components;
    return n;
}

// Writes one Gamma Mesh Format file keyword by keyword, ASCII or binary. Binary keywords carry
// the position of the next one, so each table's size is given before its entries.
class GmfWriter {
public:
    // Version 2 stores positions as 4-byte ints: files past 2 GiB (less a margin for the
    // headers the size estimate leaves out) take version 3.
    static constexpr std::uint64_t kLargestVersion2 = 0x7fffffffu - (1u << 20);

    GmfWriter(const std::string& temp_path, const std::string& shown_path, bool binary, std::uint64_t estimated_size)
        : out_(temp_path, shown_path), binary_(binary), version_(estimated_size > kLargestVersion2 ? 3 : 2) {
        std::string& b = out_.buffer();
        if (binary_) {
            append_raw(b, std::int32_t{1});
            append_raw(b, std::int32_t{version_});
            at_ = 8;
            keyword(kDimension, 4);
            append_raw(b, std::int32_t{3});
            at_ += 4;
        } else {
            b += "MeshVersionFormatted 2\n\nDimension 3\n";
        }
    }
    std::string& buffer() { return out_.buffer(); }
    void maybe_flush() { out_.maybe_flush(); }
    bool binary() const { return binary_; }

    // A table keyword of `count` entries of `entry_bytes` each (binary), after `comment` (ASCII).
    void table(int code, const char* name, std::size_t count, std::size_t entry_bytes, const std::vector<int>& types = {},
               const std::string& comment = "") {
        std::string& b = out_.buffer();
        if (!binary_) {
            b += "\n" + comment + name + "\n" + std::to_string(count) + "\n";
            if (!types.empty()) {
                b += std::to_string(types.size());
                for (int t : types) b += " " + std::to_string(t);
                b += "\n";
            }
            return;
        }
        const std::size_t header = 4 + (types.empty() ? 0 : 4 * (1 + types.size()));
        keyword(code, header + count * entry_bytes);
        append_raw(b, static_cast<std::int32_t>(count));
        if (!types.empty()) {
            append_raw(b, static_cast<std::int32_t>(types.size()));
            for (int t : types) append_raw(b, std::int32_t{t});
        }
        at_ += header + count * entry_bytes;
    }
    // A binary Comments keyword: each line NUL-padded to its 256 bytes.
    void comments(const std::vector<std::string>& lines) {
        if (lines.empty()) return;
        table(kComments, "Comments", lines.size(), kCommentBytes);
        for (const auto& line : lines) {
            out_.buffer() += line;
            out_.buffer().append(kCommentBytes - line.size(), '\0');
        }
    }
    void close() {
        if (binary_) {
            append_raw(out_.buffer(), std::int32_t{kEnd});
            append_position(0);
        } else {
            out_.buffer() += "\nEnd\n";
        }
        out_.close();
    }

private:
    // A binary keyword's code and the position of the next one, `body` bytes after this header.
    void keyword(int code, std::size_t body) {
        append_raw(out_.buffer(), std::int32_t{code});
        const std::uint64_t header = version_ >= 3 ? 12 : 8;
        append_position(at_ + header + body);
        at_ += header;
    }
    void append_position(std::uint64_t p) {
        if (version_ >= 3) {
            append_raw(out_.buffer(), p);
        } else {
            append_raw(out_.buffer(), static_cast<std::uint32_t>(p));
        }
    }

    text_io::TextWriter out_;
    bool binary_;
    int version_;
    std::uint64_t at_ = 0;  // bytes written so far (binary)
};

void append_values(GmfWriter& w, const std::vector<const Field*>& fields, std::size_t row) {
    std::string& b = w.buffer();
    bool first = true;
    for (const Field* f : fields) {
        for (int c = 0; c < f->components; ++c) {
            const double x = f->at(row, c);
            if (w.binary()) {
                append_raw(b, x);
            } else {
                if (!first) b += ' ';
                text_io::append_number(b, x);
                first = false;
            }
        }
    }
    if (!w.binary()) b += '\n';
}

// A table's entries after its header: each element's 1-based vertex ids, then its reference.
template <class Element, class RefOf>
void write_elements(GmfWriter& w, const std::vector<Element>& elements, const RefOf& ref_of) {
    std::string& b = w.buffer();
    for (std::size_t e = 0; e < elements.size(); ++e) {
        const std::int32_t ref = ref_of(e);
        if (w.binary()) {
            for (VertexId v : elements[e]) append_raw(b, static_cast<std::int32_t>(v + 1));
            append_raw(b, ref);
        } else {
            for (VertexId v : elements[e]) {
                text_io::append_number(b, static_cast<std::int64_t>(v + 1));
                b += ' ';
            }
            text_io::append_number(b, std::int64_t{ref});
            b += '\n';
        }
        w.maybe_flush();
    }
}

void write_mesh_file(GmfWriter& w, const TetMesh& mesh, const Field* vertex_refs, const Field* tet_refs) {
    std::string& b = w.buffer();
    w.table(kVertices, "Vertices", mesh.points.size(), 3 * 8 + 4);
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        const auto ref = static_cast<std::int32_t>(vertex_refs ? vertex_refs->values[i] : 0);
        if (w.binary()) {
            for (double x : mesh.points[i]) append_raw(b, x);
            append_raw(b, ref);
        } else {
            for (double x : mesh.points[i]) {
                text_io::append_number(b, x);
                b += ' ';
            }
            text_io::append_number(b, std::int64_t{ref});
            b += '\n';
        }
        w.maybe_flush();
    }
    w.table(kTetrahedra, "Tetrahedra", mesh.tets.size(), 5 * 4);
    write_elements(w, mesh.tets, [&](std::size_t t) { return static_cast<std::int32_t>(tet_refs ? tet_refs->values[t] : 0); });
    if (!mesh.triangles.empty()) {
        w.table(kTriangles, "Triangles", mesh.triangles.size(), 4 * 4);
        write_elements(w, mesh.triangles.corners, [&](std::size_t f) { return mesh.triangles.tags[f]; });
    }
    w.close();
}

// "# ptet point fields: NAME:COMPONENTS ...\n", the comment that names the solution's fields.
std::string names_comment(const char* kind, const std::vector<const Field*>& fields) {
    std::vector<text_io::FieldLayout> layout;
    for (const Field* f : fields) layout.push_back({f->name, f->components});
    return fields.empty() ? "" : text_io::field_comment(kind, layout);
}

void write_solution(GmfWriter& w, int code, const char* name, const char* kind, std::size_t rows, const std::vector<const Field*>& fields) {
    if (fields.empty()) return;
    w.table(code, name, rows, static_cast<std::size_t>(total_components(fields)) * 8, solution_types(fields),
            w.binary() ? "" : names_comment(kind, fields));
    for (std::size_t row = 0; row < rows; ++row) {
        append_values(w, fields, row);
        w.maybe_flush();
    }
}

}  // namespace

WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options) {
    if (options.surface) fail(path, "", "expected a volume format for --surface, found Medit (use .off)");
    const bool binary = is_binary_path(path);
    const Field* vertex_refs = integer_tags(mesh.point_fields, kMeditRef);
    const Field* tet_refs = region_tags(mesh.cell_fields, {kMeditRef, kGmshPhysical, kTetgenRef});
    const auto at_vertices = fields_besides(mesh.point_fields, {vertex_refs});
    const auto at_tets = fields_besides(mesh.cell_fields, {tet_refs});

    WriteResult result;
    AtomicFileSet files;
    {
        const std::uint64_t size = 64 + mesh.points.size() * 28 + mesh.tets.size() * 20 + mesh.triangles.size() * 16;
        GmfWriter w(files.add(path).temp_path(), path, binary, size);
        write_mesh_file(w, mesh, vertex_refs, tet_refs);
        result.files.push_back(path);
    }
    const std::string sol = solution_path(path);
    const bool with_solution = !at_vertices.empty() || !at_tets.empty();
    if (with_solution) {
        const std::uint64_t size = 128 + 8 * (mesh.points.size() * static_cast<std::uint64_t>(total_components(at_vertices)) +
                                              mesh.tets.size() * static_cast<std::uint64_t>(total_components(at_tets)));
        GmfWriter w(files.add(sol).temp_path(), sol, binary, size);
        if (binary) {
            // A binary file keeps the names in a Comments keyword: lines of at most 255 bytes.
            std::vector<std::string> lines;
            for (std::string line : {names_comment("point", at_vertices), names_comment("cell", at_tets)}) {
                if (line.empty()) continue;
                line = line.substr(2, line.size() - 3);  // without "# " and the line's end
                if (line.size() < kCommentBytes) {
                    lines.push_back(line);
                } else {
                    result.warnings.push_back("the names of the fields take more than the " + std::to_string(kCommentBytes - 1) +
                                              " bytes of a .solb comment: they read back as sol0, sol1, ...");
                }
            }
            w.comments(lines);
        }
        write_solution(w, kSolAtVertices, "SolAtVertices", "point", mesh.points.size(), at_vertices);
        write_solution(w, kSolAtTetrahedra, "SolAtTetrahedra", "cell", mesh.tets.size(), at_tets);
        w.close();
        result.files.push_back(sol);
    }
    files.commit_all();
    if (!with_solution) result.obsolete.push_back(sol);
    return result;
}

}  // namespace ptet::medit
