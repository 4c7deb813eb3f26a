// TetGen .node/.ele(/.face) reader, after the TetGen manual (version 1.6), section 5.2:
//   .node  first line: <# of points> <dimension (3)> <# of attributes> <boundary markers (0 or 1)>
//          then:       <point #> <x> <y> <z> [attributes] [boundary marker]
//   .ele   first line: <# of tetrahedra> <nodes per tetrahedron (4 or 10)> <# of attributes>
//          then:       <tetrahedron #> <node> <node> <node> <node> ... [attributes]
//   .face  (if there is one) first line: <# of faces> <boundary markers (0 or 1)>
//          then:       <face #> <node> <node> <node> [boundary marker]: the tagged triangles
// Indices are numbered consecutively from 0 or 1: the first index decides. '#' starts a comment
// anywhere; blank lines are skipped; separators are spaces, tabs or commas (TextScanner).
// Point attributes become point fields and tet attributes cell fields, named by the
// "# ptet point fields:" / "# ptet cell fields:" comment ptet writes. Otherwise point attributes
// are attribute0, attribute1, ...; tet attributes are TetGen's region attributes (-A), named as
// meshio names them, tetgen:ref, tetgen:ref2, ... (mesh/region_tags.h).
#include "converters/tetgen/tetgen.h"

#include "common/error.h"
#include "common/text_scanner.h"
#include "converters/text_io.h"
#include "mesh/region_tags.h"

#include <cmath>
#include <filesystem>
#include <limits>

namespace ptet::tetgen {

namespace {

// The tet attributes' fields: as ptet's comment names them, else tetgen:ref, tetgen:ref2, ...
std::vector<text_io::FieldLayout> tet_attribute_layout(const std::vector<std::string>& comments, std::int64_t attributes) {
    if (auto layout = text_io::layout_from_comments(comments, "cell", static_cast<std::size_t>(attributes))) return *layout;
    std::vector<text_io::FieldLayout> fields;
    for (std::int64_t i = 0; i < attributes; ++i) fields.push_back({kTetgenRef + (i == 0 ? std::string() : std::to_string(i + 1)), 1});
    return fields;
}

constexpr std::int64_t kMaxAttributes = 10000;

std::string with_extension(const std::string& path, const std::string& extension) {
    return std::filesystem::path(path).replace_extension(extension).string();
}

// Reads "<index>" at token 0 of the current line: the first one sets the base (0 or 1),
// every later one must follow on.
void check_index(const TextScanner& s, std::int64_t& base, std::int64_t i, const char* what) {
    const std::int64_t index = s.integer(0, std::string(what) + " index");
    if (i == 0) {
        if (index != 0 && index != 1) {
            s.fail_here(std::string("expected the first ") + what + " index to be 0 or 1, found " +
                        std::to_string(index));
        }
        base = index;
    } else if (index != base + i) {
        s.fail_here(std::string("expected ") + what + " index " + std::to_string(base + i) +
                    " (indices are consecutive), found " + std::to_string(index));
    }
}

void check_line_width(const TextScanner& s, std::size_t expected, const std::string& what) {
    if (s.tokens().size() != expected) {
        s.fail_here("expected " + std::to_string(expected) + " values (" + what + "), found " +
                    std::to_string(s.tokens().size()));
    }
}

void check_end(TextScanner& s, std::int64_t count, const char* what) {
    if (s.next_line()) {
        s.fail_here("expected the end of the file after " + std::to_string(count) + " " + what +
                    " (the count in the header), found more data");
    }
}

std::int64_t attribute_count(const TextScanner& s, std::size_t token) {
    if (s.tokens().size() <= token) return 0;
    const std::int64_t n = s.integer(token, "the number of attributes");
    if (n < 0 || n > kMaxAttributes) {
        s.fail_here("expected a number of attributes in [0, " + std::to_string(kMaxAttributes) +
                    "], found " + std::to_string(n));
    }
    return n;
}

// Splits `columns` attribute values per item (item-major) into fields laid out as `layout`.
std::vector<Field> fields_from_columns(const std::vector<double>& values, std::size_t items,
                                       const std::vector<text_io::FieldLayout>& layout) {
    std::size_t columns = 0;
    for (const auto& f : layout) columns += f.components;
    std::vector<Field> fields;
    std::size_t first = 0;
    for (const auto& f : layout) {
        Field field{f.name, f.components, {}};
        field.values.resize(items * f.components);
        for (std::size_t i = 0; i < items; ++i)
            for (int c = 0; c < f.components; ++c)
                field.values[i * f.components + c] = values[i * columns + first + c];
        first += f.components;
        fields.push_back(std::move(field));
    }
    return fields;
}

struct Nodes {
    std::int64_t base = 0;
};

// The node index at `token` of the current line, as a vertex id.
VertexId node_at(const TextScanner& s, std::size_t token, const Nodes& nodes, std::int64_t vertex_count) {
    const std::int64_t id = s.integer(token, "a node index");
    if (id < nodes.base || id >= nodes.base + vertex_count) {
        s.fail_here("expected a node index in [" + std::to_string(nodes.base) + ", " + std::to_string(nodes.base + vertex_count - 1) +
                    "], found " + std::to_string(id));
    }
    return static_cast<VertexId>(id - nodes.base);
}

Nodes read_node_file(const std::string& path, TetMesh& mesh) {
    TextScanner s(path);
    s.require_line("the header '<# of points> <dimension> <# of attributes> <boundary markers>'");
    const std::int64_t count = s.integer(0, "the number of points");
    const std::int64_t dimension = s.tokens().size() > 1 ? s.integer(1, "the dimension") : 3;
    if (dimension != 3) s.fail_here("expected dimension 3, found " + std::to_string(dimension));
    const std::int64_t attributes = attribute_count(s, 2);
    const std::int64_t markers = s.tokens().size() > 3 ? s.integer(3, "the number of boundary markers") : 0;
    if (markers != 0 && markers != 1) {
        s.fail_here("expected 0 or 1 boundary markers, found " + std::to_string(markers));
    }
    if (s.tokens().size() > 4) {
        s.fail_here("expected at most 4 values in the header, found " + std::to_string(s.tokens().size()));
    }
    text_io::check_count_fits(path, s.line_number(), "number of points", count, 4 + attributes + markers,
                              s.file_size());

    const std::size_t width = 4 + attributes + markers;
    const std::string shape = "index, x, y, z, " + std::to_string(attributes) + " attributes, " +
                              std::to_string(markers) + " boundary markers";
    mesh.points.resize(count);
    std::vector<double> values(count * attributes);
    Nodes nodes;
    for (std::int64_t i = 0; i < count; ++i) {
        s.require_line("point " + std::to_string(i + 1) + " of " + std::to_string(count));
        check_line_width(s, width, shape);
        check_index(s, nodes.base, i, "point");
        for (int k = 0; k < 3; ++k) {
            const double x = s.real(1 + k, "a coordinate");
            if (!std::isfinite(x)) {
                s.fail_here("expected a finite coordinate, found '" + s.tokens()[1 + k] + "' (point " +
                            std::to_string(i + nodes.base) + ")");
            }
            mesh.points[i][k] = x;
        }
        for (std::int64_t a = 0; a < attributes; ++a) values[i * attributes + a] = s.real(4 + a, "an attribute");
    }
    check_end(s, count, "points");
    mesh.point_fields = fields_from_columns(
        values, count, text_io::fields_from_comments(s.comments(), "point", attributes, "attribute"));
    return nodes;
}

void read_ele_file(const std::string& path, const Nodes& nodes, const ReadOptions& options, TetMesh& mesh) {
    TextScanner s(path);
    s.require_line("the header '<# of tetrahedra> <nodes per tetrahedron> <# of attributes>'");
    const std::int64_t count = s.integer(0, "the number of tetrahedra");
    const std::int64_t corners = s.tokens().size() > 1 ? s.integer(1, "the number of nodes per tetrahedron") : 4;
    if (corners != 4 && !(corners == 10 && options.linearize)) {
        s.fail_here("expected 4 nodes per tetrahedron" +
                    std::string(corners == 10 ? " (10-node tets are read with --linearize)" : "") +
                    ", found " + std::to_string(corners));
    }
    const std::int64_t attributes = attribute_count(s, 2);
    if (s.tokens().size() > 3) {
        s.fail_here("expected at most 3 values in the header, found " + std::to_string(s.tokens().size()));
    }
    text_io::check_count_fits(path, s.line_number(), "number of tetrahedra", count, 1 + corners + attributes,
                              s.file_size());

    const std::size_t width = 1 + corners + attributes;
    const std::string shape = "index, " + std::to_string(corners) + " nodes, " + std::to_string(attributes) +
                              " attributes";
    const auto vertex_count = static_cast<std::int64_t>(mesh.points.size());
    mesh.tets.resize(count);
    std::vector<double> values(count * attributes);
    std::int64_t base = 0;
    for (std::int64_t t = 0; t < count; ++t) {
        s.require_line("tetrahedron " + std::to_string(t + 1) + " of " + std::to_string(count));
        check_line_width(s, width, shape);
        check_index(s, base, t, "tetrahedron");
        for (int k = 0; k < 4; ++k) mesh.tets[t][k] = node_at(s, static_cast<std::size_t>(1 + k), nodes, vertex_count);
        for (std::int64_t k = 4; k < corners; ++k) node_at(s, static_cast<std::size_t>(1 + k), nodes, vertex_count);
        for (std::int64_t a = 0; a < attributes; ++a) {
            values[t * attributes + a] = s.real(1 + corners + a, "an attribute");
        }
    }
    check_end(s, count, "tetrahedra");
    mesh.cell_fields = fields_from_columns(
        values, count, tet_attribute_layout(s.comments(), attributes));
}

// .face: "<# of faces> <boundary markers (0 or 1)>", then "<face #> <node> <node> <node>
// [boundary marker]" (and, from tetgen -nn, the two tets beside it, read past). The faces become
// the tagged triangles, their markers the tags (0 without markers).
void read_face_file(const std::string& path, const Nodes& nodes, TetMesh& mesh) {
    TextScanner s(path);
    s.require_line("the header '<# of faces> <boundary markers>'");
    for (const std::string& comment : s.comments()) {
        if (comment.find(kDerivedBoundaryComment) != std::string::npos) return;
    }
    const std::int64_t count = s.integer(0, "the number of faces");
    const std::int64_t markers = s.tokens().size() > 1 ? s.integer(1, "the number of boundary markers") : 0;
    if (markers != 0 && markers != 1) s.fail_here("expected 0 or 1 boundary markers, found " + std::to_string(markers));
    if (s.tokens().size() > 2) s.fail_here("expected at most 2 values in the header, found " + std::to_string(s.tokens().size()));
    text_io::check_count_fits(path, s.line_number(), "number of faces", count, 4 + markers, s.file_size());
    const auto vertex_count = static_cast<std::int64_t>(mesh.points.size());
    auto& triangles = mesh.triangles;
    triangles.corners.resize(static_cast<std::size_t>(count));
    triangles.tags.assign(static_cast<std::size_t>(count), 0);
    const std::size_t width = 4 + static_cast<std::size_t>(markers);
    std::int64_t base = 0;
    for (std::int64_t f = 0; f < count; ++f) {
        s.require_line("face " + std::to_string(f + 1) + " of " + std::to_string(count));
        if (s.tokens().size() != width && s.tokens().size() != width + 2) {
            s.fail_here("expected " + std::to_string(width) + " values (index, 3 nodes, " + std::to_string(markers) +
                        " boundary markers), or 2 more (the tets beside it), found " + std::to_string(s.tokens().size()));
        }
        check_index(s, base, f, "face");
        for (int k = 0; k < 3; ++k) triangles.corners[static_cast<std::size_t>(f)][k] = node_at(s, static_cast<std::size_t>(1 + k), nodes, vertex_count);
        if (markers) {
            const std::int64_t marker = s.integer(4, "a boundary marker");
            if (marker < std::numeric_limits<std::int32_t>::min() || marker > std::numeric_limits<std::int32_t>::max()) {
                s.fail_here("expected a boundary marker that fits 32 bits, found " + std::to_string(marker));
            }
            triangles.tags[static_cast<std::size_t>(f)] = static_cast<std::int32_t>(marker);
        }
    }
    check_end(s, count, "faces");
}

}  // namespace

TetMesh read(const std::string& path, const ReadOptions& options) {
    const std::string node_path = with_extension(path, ".node");
    const std::string ele_path = with_extension(path, ".ele");
    for (const auto& [needed, other] : {std::pair{node_path, ele_path}, std::pair{ele_path, node_path}}) {
        if (!std::filesystem::exists(needed)) {
            fail(needed, "",
                 "expected the TetGen file that goes with " + other + " (a mesh is a .node and an .ele "
                 "file with one basename), found no such file");
        }
    }
    TetMesh mesh;
    const Nodes nodes = read_node_file(node_path, mesh);
    read_ele_file(ele_path, nodes, options, mesh);
    const std::string face_path = with_extension(path, ".face");
    if (std::filesystem::exists(face_path)) read_face_file(face_path, nodes, mesh);
    check_field_shapes(mesh, path);
    return mesh;
}

}  // namespace ptet::tetgen
