// Tetrahedral OFF reader. The layout is the one unstructured volume renderers read (for example
// the .off data sets of Callahan et al., "Hardware-Assisted Visibility Sorting", IEEE TVCG 2005):
//   nV nT                      counts
//   x y z [s1 s2 ...]          nV vertex lines; the scalar columns are counted on the first one
//   a b c d                    nT tetrahedra, 0-based vertex ids
// Also read: the variant that starts with the keyword "OFF" and writes cells as "4 a b c d"
// (Geomview's OFF syntax, http://www.geomview.org/docs/html/OFF.html, with 4-vertex cells).
// A Geomview surface (cells "3 a b c") is recognised and refused: it must be tetrahedralized
// first. Scalar columns are named by the "# ptet point fields:" comment ptet writes; without
// it they become one-component fields scalar0, scalar1, ...
#include "converters/off/off.h"

#include "common/error.h"
#include "common/text_scanner.h"
#include "converters/text_io.h"

#include <cmath>

namespace ptet::off {

namespace {

constexpr std::int64_t kMaxScalarColumns = 10000;
const char* const kSurfaceHint =
    "this is a Geomview surface OFF; ptet needs a volume mesh: tetrahedralize it first (for example "
    "with 'tetgen -pq FILE.off')";

bool is_number(const std::string& token) {
    double x;
    return parse_real(token, x);
}

}  // namespace

TetMesh read(const std::string& path, const ReadOptions&) {
    TextScanner s(path);
    s.require_line("the OFF header ('nV nT' or 'OFF')");
    std::size_t first = 0;
    bool keyword = false;
    if (!is_number(s.tokens()[0])) {
        const std::string& word = s.tokens()[0];
        if (word == "OFF") {
            keyword = true;
        } else if (word.size() > 3 && word.compare(word.size() - 3, 3, "OFF") == 0) {
            s.fail_here("expected 'OFF' or the counts 'nV nT', found '" + word + "': " + kSurfaceHint);
        } else {
            s.fail_here("expected 'OFF' or the counts 'nV nT', found '" + word + "'");
        }
        if (s.tokens().size() == 1) {
            s.require_line("the counts 'nV nT'");
        } else {
            first = 1;
        }
    }
    const std::size_t count_tokens = s.tokens().size() - first;
    if (count_tokens < 2 || count_tokens > 3) {
        s.fail_here("expected the counts 'nV nT' (or 'nV nF nE'), found " + std::to_string(count_tokens) +
                    " values");
    }
    const std::int64_t vertex_count = s.integer(first, "the number of vertices");
    const std::int64_t cell_count = s.integer(first + 1, "the number of cells");
    if (count_tokens == 3) s.integer(first + 2, "the number of edges");
    // Geomview's syntax (a keyword, or three counts) starts each cell with its vertex count.
    const bool counted_cells = keyword || count_tokens == 3;
    text_io::check_count_fits(path, s.line_number(), "number of vertices", vertex_count, 3, s.file_size());
    text_io::check_count_fits(path, s.line_number(), "number of cells", cell_count, 4, s.file_size());

    TetMesh mesh;
    mesh.points.resize(vertex_count);
    std::vector<double> columns;
    std::size_t scalars = 0;
    for (std::int64_t i = 0; i < vertex_count; ++i) {
        s.require_line("vertex " + std::to_string(i) + " of " + std::to_string(vertex_count) + " ('x y z [s...]')");
        if (i == 0) {
            if (s.tokens().size() < 3) s.require_tokens(3, "the vertex 'x y z [s...]'");
            scalars = s.tokens().size() - 3;
            if (static_cast<std::int64_t>(scalars) > kMaxScalarColumns) {
                s.fail_here("expected at most " + std::to_string(kMaxScalarColumns) + " scalar columns, found " +
                            std::to_string(scalars));
            }
            // Every vertex line has as many values as the first: that bounds the allocation.
            text_io::check_count_fits(path, s.line_number(), "number of vertices", vertex_count, 3 + scalars,
                                      s.file_size());
            columns.resize(vertex_count * scalars);
        }
        if (s.tokens().size() != 3 + scalars) {
            s.fail_here("expected " + std::to_string(3 + scalars) + " values (x y z and " + std::to_string(scalars) +
                        " scalars, as on the first vertex line), found " + std::to_string(s.tokens().size()));
        }
        for (int k = 0; k < 3; ++k) {
            const double x = s.real(k, "a coordinate");
            if (!std::isfinite(x)) {
                s.fail_here("expected a finite coordinate, found '" + s.tokens()[k] + "' (vertex " +
                            std::to_string(i) + ")");
            }
            mesh.points[i][k] = x;
        }
        for (std::size_t c = 0; c < scalars; ++c) columns[i * scalars + c] = s.real(3 + c, "a scalar");
    }

    mesh.tets.resize(cell_count);
    for (std::int64_t t = 0; t < cell_count; ++t) {
        s.require_line("cell " + std::to_string(t) + " of " + std::to_string(cell_count) +
                       (counted_cells ? " ('4 a b c d')" : " ('a b c d')"));
        std::size_t at = 0;
        const auto& tokens = s.tokens();
        if (counted_cells || (tokens.size() == 5 && tokens[0] == "4")) {
            const std::int64_t n = s.integer(0, "the number of vertices of the cell");
            if (n == 3) s.fail_here(std::string("expected a tetrahedron '4 a b c d', found a triangle: ") + kSurfaceHint);
            if (n != 4) s.fail_here("expected a tetrahedron '4 a b c d', found a cell with " + std::to_string(n) + " vertices");
            at = 1;
        }
        if (tokens.size() != at + 4) {
            s.fail_here("expected 4 vertex ids, found " + std::to_string(tokens.size() - at));
        }
        for (int k = 0; k < 4; ++k) {
            const std::int64_t id = s.integer(at + k, "a vertex id");
            if (id < 0 || id >= vertex_count) {
                s.fail_here("expected a vertex id in [0, " + std::to_string(vertex_count) + "), found " +
                            std::to_string(id));
            }
            mesh.tets[t][k] = static_cast<VertexId>(id);
        }
    }
    if (s.next_line()) {
        s.fail_here("expected the end of the file after " + std::to_string(cell_count) +
                    " cells (the count in the header), found more data");
    }

    std::size_t first_column = 0;
    for (const auto& layout : text_io::fields_from_comments(s.comments(), "point", scalars, "scalar")) {
        Field field{layout.name, layout.components, {}};
        field.values.resize(vertex_count * layout.components);
        for (std::int64_t i = 0; i < vertex_count; ++i)
            for (int c = 0; c < layout.components; ++c)
                field.values[i * layout.components + c] = columns[i * scalars + first_column + c];
        first_column += layout.components;
        mesh.point_fields.push_back(std::move(field));
    }
    check_field_shapes(mesh, path);
    return mesh;
}

}  // namespace ptet::off
