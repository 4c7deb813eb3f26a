// OFF writer (formats described in off_reader.cpp). The volume is written as the tetrahedral
// OFF of volume renderers: "nV nT", vertex lines "x y z s...", tet lines "a b c d", and, after
// the data where plain readers stop looking, a "# ptet point fields:" comment naming the columns.
// Columns: the field chosen with WriteOptions::field (default the first point field, all its
// components), or every point field with all_fields -- only then is the round trip lossless.
// OFF has no cell fields: they are dropped with a warning. With `surface` the boundary is
// written as Geomview OFF ("OFF", "nV nF 0", "3 a b c" outward triangles) over the boundary
// vertices only, in their original order.
#include "converters/off/off.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "converters/text_io.h"
#include "mesh/topology.h"

namespace ptet::off {

namespace {

std::vector<const Field*> columns_to_write(const std::string& path, const TetMesh& mesh,
                                           const WriteOptions& options, WriteResult& result) {
    std::vector<const Field*> chosen;
    if (options.all_fields) {
        for (const auto& f : mesh.point_fields) chosen.push_back(&f);
    } else if (!options.field.empty()) {
        const Field* f = mesh.find_point_field(options.field);
        if (!f) {
            std::string known;
            for (const auto& g : mesh.point_fields) known += (known.empty() ? "" : ", ") + g.name;
            fail(path, "", "expected --field to name a point field (" + (known.empty() ? "the mesh has none" : known) +
                               "), found '" + options.field + "'");
        }
        chosen.push_back(f);
    } else if (!mesh.point_fields.empty()) {
        chosen.push_back(&mesh.point_fields.front());
    }
    if (chosen.size() < mesh.point_fields.size()) {
        result.warnings.push_back(std::to_string(mesh.point_fields.size() - chosen.size()) +
                                  " point field(s) not written (OFF holds the one chosen field; --all-fields "
                                  "writes every one)");
    }
    if (!mesh.cell_fields.empty()) {
        result.warnings.push_back(std::to_string(mesh.cell_fields.size()) +
                                  " cell field(s) not written: OFF has no cell data");
    }
    return chosen;
}

void write_volume(text_io::TextWriter& out, const TetMesh& mesh, const std::vector<const Field*>& fields) {
    std::string& b = out.buffer();
    b += std::to_string(mesh.points.size()) + " " + std::to_string(mesh.tets.size()) + "\n";
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            if (k) b += ' ';
            text_io::append_number(b, mesh.points[i][k]);
        }
        for (const Field* f : fields) {
            for (int c = 0; c < f->components; ++c) {
                b += ' ';
                text_io::append_number(b, f->at(i, c));
            }
        }
        b += '\n';
        out.maybe_flush();
    }
    for (const Tet& t : mesh.tets) {
        for (int k = 0; k < 4; ++k) {
            if (k) b += ' ';
            text_io::append_number(b, static_cast<std::int64_t>(t[k]));
        }
        b += '\n';
        out.maybe_flush();
    }
    if (!fields.empty()) {
        std::vector<text_io::FieldLayout> layout;
        for (const Field* f : fields) layout.push_back({f->name, f->components});
        b += text_io::field_comment("point", layout);
    }
    out.close();
}

void write_surface(text_io::TextWriter& out, const TetMesh& mesh) {
    const auto faces = boundary_faces(mesh.tets);
    const auto on_boundary = boundary_vertex_flags(faces, mesh.points.size());
    std::vector<std::int64_t> new_id(mesh.points.size(), -1);
    std::int64_t kept = 0;
    for (std::size_t i = 0; i < mesh.points.size(); ++i)
        if (on_boundary[i]) new_id[i] = kept++;

    std::string& b = out.buffer();
    b += "OFF\n" + std::to_string(kept) + " " + std::to_string(faces.size()) + " 0\n";
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        if (!on_boundary[i]) continue;
        for (int k = 0; k < 3; ++k) {
            if (k) b += ' ';
            text_io::append_number(b, mesh.points[i][k]);
        }
        b += '\n';
        out.maybe_flush();
    }
    for (const auto& f : faces) {
        b += '3';
        for (VertexId v : f.corners) {
            b += ' ';
            text_io::append_number(b, new_id[v]);
        }
        b += '\n';
        out.maybe_flush();
    }
    out.close();
}

}  // namespace

WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options) {
    WriteResult result;
    AtomicFile file(path);
    text_io::TextWriter out(file.temp_path(), path);
    if (options.surface) {
        if (!mesh.point_fields.empty() || !mesh.cell_fields.empty()) {
            result.warnings.push_back("fields not written: the surface OFF holds geometry only");
        }
        write_surface(out, mesh);
    } else {
        write_volume(out, mesh, columns_to_write(path, mesh, options, result));
    }
    file.commit();
    result.files.push_back(path);
    return result;
}

}  // namespace ptet::off
