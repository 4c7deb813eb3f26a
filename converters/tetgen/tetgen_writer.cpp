// TetGen .node/.ele/.face writer, after the TetGen manual (version 1.6), section 5.2. Writes
// 0-based indices, point fields as node attributes and cell fields as tet attributes (their
// names and component counts in a "# ptet point fields:" / "# ptet cell fields:" comment), no
// boundary markers on nodes, and in .face the tagged triangles with their tags as markers, or,
// for a mesh without them, the boundary triangles (outward) with marker 1 behind a comment that
// tells ptet's reader they are derived.
// The three files are renamed into place together, after all were written.
#include "converters/tetgen/tetgen.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "converters/text_io.h"
#include "mesh/topology.h"

#include <filesystem>

namespace ptet::tetgen {

namespace {

std::vector<text_io::FieldLayout> layout_of(const std::vector<Field>& fields) {
    std::vector<text_io::FieldLayout> layout;
    for (const auto& f : fields) layout.push_back({f.name, f.components});
    return layout;
}

std::int64_t column_count(const std::vector<Field>& fields) {
    std::int64_t n = 0;
    for (const auto& f : fields) n += f.components;
    return n;
}

void append_attributes(std::string& line, const std::vector<Field>& fields, std::size_t item) {
    for (const auto& f : fields) {
        for (int c = 0; c < f.components; ++c) {
            line += ' ';
            text_io::append_number(line, f.at(item, c));
        }
    }
}

void write_nodes(text_io::TextWriter& out, const TetMesh& mesh) {
    std::string& b = out.buffer();
    if (!mesh.point_fields.empty()) b += text_io::field_comment("point", layout_of(mesh.point_fields));
    b += std::to_string(mesh.points.size()) + " 3 " + std::to_string(column_count(mesh.point_fields)) + " 0\n";
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        text_io::append_number(b, static_cast<std::int64_t>(i));
        for (double x : mesh.points[i]) {
            b += ' ';
            text_io::append_number(b, x);
        }
        append_attributes(b, mesh.point_fields, i);
        b += '\n';
        out.maybe_flush();
    }
    out.close();
}

void write_elements(text_io::TextWriter& out, const TetMesh& mesh) {
    std::string& b = out.buffer();
    if (!mesh.cell_fields.empty()) b += text_io::field_comment("cell", layout_of(mesh.cell_fields));
    b += std::to_string(mesh.tets.size()) + " 4 " + std::to_string(column_count(mesh.cell_fields)) + "\n";
    for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
        text_io::append_number(b, static_cast<std::int64_t>(t));
        for (VertexId v : mesh.tets[t]) {
            b += ' ';
            text_io::append_number(b, static_cast<std::int64_t>(v));
        }
        append_attributes(b, mesh.cell_fields, t);
        b += '\n';
        out.maybe_flush();
    }
    out.close();
}

void write_faces(text_io::TextWriter& out, const TetMesh& mesh) {
    std::string& b = out.buffer();
    // The tagged triangles, their tags as boundary markers; else the boundary, marker 1, behind
    // the comment that makes ptet's reader leave it out (tetgen_reader.cpp).
    const bool tagged = !mesh.triangles.empty();
    std::vector<Triangle> boundary;
    if (!tagged) {
        for (const BoundaryFace& f : boundary_faces(mesh.tets)) boundary.push_back(f.corners);
        b += std::string("# ") + kDerivedBoundaryComment + "\n";
    }
    const std::vector<Triangle>& faces = tagged ? mesh.triangles.corners : boundary;
    b += std::to_string(faces.size()) + " 1\n";
    for (std::size_t i = 0; i < faces.size(); ++i) {
        text_io::append_number(b, static_cast<std::int64_t>(i));
        for (VertexId v : faces[i]) {
            b += ' ';
            text_io::append_number(b, static_cast<std::int64_t>(v));
        }
        b += ' ';
        text_io::append_number(b, static_cast<std::int64_t>(tagged ? mesh.triangles.tags[i] : 1));
        b += '\n';
        out.maybe_flush();
    }
    out.close();
}

}  // namespace

WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options) {
    if (options.surface) fail(path, "", "expected a volume format for --surface, found TetGen (use .off)");
    const std::filesystem::path base(path);
    AtomicFileSet files;
    WriteResult result;
    const auto one = [&](const char* extension, void (*write_one)(text_io::TextWriter&, const TetMesh&)) {
        const std::string target = std::filesystem::path(base).replace_extension(extension).string();
        AtomicFile& file = files.add(target);
        text_io::TextWriter out(file.temp_path(), target);
        write_one(out, mesh);
        result.files.push_back(target);
    };
    one(".node", write_nodes);
    one(".ele", write_elements);
    one(".face", write_faces);
    files.commit_all();
    return result;
}

}  // namespace ptet::tetgen
