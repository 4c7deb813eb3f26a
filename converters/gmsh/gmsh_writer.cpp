// Gmsh MSH writer: version 2.2, binary (the version every reader of the format takes: Gmsh,
// meshio, FEM codes' importers). Nodes tagged 1..n in vertex order, tets as 4-node elements tagged
// 1..T in tet order. Each tet's physical group is its "gmsh:physical" field, else its
// "medit:ref", else its "tetgen:ref" (mesh/region_tags.h), else 1; its elementary entity its
// "gmsh:geometrical" field, else 1 (FEM codes want a group of at least 1). The names of the
// group field's values (its labels) are the volume groups' names, in $PhysicalNames. The tagged
// triangles follow the tets as 3-node triangles, their tag the physical group (its names the
// surface groups' names) and the elementary entity (at least 1). Each other
// point field is a $NodeData and each other cell field an $ElementData section. Gmsh's data
// sections hold 1, 3 or 9 components: a field of another count is written as one section a
// component, NAME:0, NAME:1, ..., with a warning. Names keep their bytes but for '"' and control
// bytes, written as '_'.
#include "converters/gmsh/gmsh.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "converters/text_io.h"
#include "mesh/region_tags.h"

#include <cstdint>
#include <cstring>
#include <limits>

namespace ptet::gmsh {

namespace {

template <class T>
void append_raw(std::string& out, T value) {  // little-endian, as this machine and Gmsh's files
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out.append(bytes, sizeof(T));
}

// `what` says whose name it is in the warning: "field" or "physical group".
std::string quoted_name(const std::string& name, std::vector<std::string>& warnings, const char* what = "field") {
    std::string out = name;
    bool changed = false;
    for (char& c : out) {
        if (c == '"' || static_cast<unsigned char>(c) < 0x20) {
            c = '_';
            changed = true;
        }
    }
    if (changed) warnings.push_back(std::string(what) + " '" + out + "': '\"' and control bytes in its name are written as '_'");
    return "\"" + out + "\"";
}

// One data section of `rows` entries tagged 1..rows, `components` values each, taken from
// `values` (`stride` wide, starting at `offset`).
void append_data(text_io::TextWriter& w, const char* section, const std::string& quoted, std::size_t rows, int components,
                 const std::vector<double>& values, std::size_t stride, std::size_t offset) {
    std::string& out = w.buffer();
    out += std::string("$") + section + "\n1\n" + quoted + "\n1\n0\n3\n0\n" + std::to_string(components) + "\n" + std::to_string(rows) + "\n";
    for (std::size_t i = 0; i < rows; ++i) {
        append_raw(out, static_cast<std::int32_t>(i + 1));
        for (int c = 0; c < components; ++c) append_raw(out, values[i * stride + offset + static_cast<std::size_t>(c)]);
        w.maybe_flush();
    }
    out += std::string("\n$End") + section + "\n";
}

void append_fields(text_io::TextWriter& w, const char* section, std::size_t rows, const std::vector<const Field*>& fields,
                   std::vector<std::string>& warnings) {
    for (const Field* field : fields) {
        const Field& f = *field;
        const auto width = static_cast<std::size_t>(f.components);
        if (f.components == 1 || f.components == 3 || f.components == 9) {
            append_data(w, section, quoted_name(f.name, warnings), rows, f.components, f.values, width, 0);
            continue;
        }
        warnings.push_back("field '" + f.name + "' has " + std::to_string(f.components) +
                           " components; Gmsh's hold 1, 3 or 9: written as " + f.name + ":0 to " + f.name + ":" +
                           std::to_string(f.components - 1));
        for (std::size_t c = 0; c < width; ++c) {
            append_data(w, section, quoted_name(f.name + ":" + std::to_string(c), warnings), rows, 1, f.values, width, c);
        }
    }
}

}  // namespace

WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions&) {
    constexpr auto kMost = static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max());
    if (mesh.points.size() > kMost || mesh.tets.size() + mesh.triangles.size() > kMost) {
        fail(path, "$Nodes", "expected at most 2^31 - 1 nodes and elements for MSH 2.2's int tags, found " +
                                 std::to_string(mesh.points.size()) + " and " + std::to_string(mesh.tets.size() + mesh.triangles.size()));
    }
    const Field* physical = region_tags(mesh.cell_fields, {kGmshPhysical, kMeditRef, kTetgenRef});
    const Field* elementary = integer_tags(mesh.cell_fields, kGmshGeometrical);
    const auto tag_of = [](const Field* f, std::size_t t) { return f ? static_cast<std::int32_t>(f->values[t]) : std::int32_t{1}; };
    WriteResult result;
    result.files.push_back(path);
    AtomicFile file(path);
    {
        text_io::TextWriter w(file.temp_path(), path);
        std::string& out = w.buffer();
        out += "$MeshFormat\n2.2 1 8\n";
        append_raw(out, std::int32_t{1});
        out += "\n$EndMeshFormat\n";
        for (const auto* fields : {&mesh.point_fields, &mesh.cell_fields}) {
            for (const Field& f : *fields) {
                if (f.labels.empty() || &f == physical) continue;
                result.warnings.push_back("the names of values of field '" + f.name + "' are not written: Gmsh keeps those of the group tags only");
            }
        }
        const std::vector<FieldLabel> no_labels;
        const std::vector<FieldLabel>& volume_names = physical ? physical->labels : no_labels;
        const std::vector<FieldLabel>& surface_names = mesh.triangles.names;
        if (!volume_names.empty() || !surface_names.empty()) {
            // ASCII in a binary file too; dimension 3: volume groups, 2: surface groups.
            out += "$PhysicalNames\n" + std::to_string(volume_names.size() + surface_names.size()) + "\n";
            for (const FieldLabel& l : surface_names) out += "2 " + std::to_string(l.value) + " " + quoted_name(l.name, result.warnings, "physical group") + "\n";
            for (const FieldLabel& l : volume_names) out += "3 " + std::to_string(l.value) + " " + quoted_name(l.name, result.warnings, "physical group") + "\n";
            out += "$EndPhysicalNames\n";
        }
        out += "$Nodes\n" + std::to_string(mesh.points.size()) + "\n";
        for (std::size_t i = 0; i < mesh.points.size(); ++i) {
            append_raw(out, static_cast<std::int32_t>(i + 1));
            for (const double x : mesh.points[i]) append_raw(out, x);
            w.maybe_flush();
        }
        out += "\n$EndNodes\n$Elements\n" + std::to_string(mesh.tets.size() + mesh.triangles.size()) + "\n";
        if (!mesh.tets.empty()) {
            // One group: type 4 (4-node tetrahedron), every tet, two tags (physical, elementary).
            append_raw(out, std::int32_t{4});
            append_raw(out, static_cast<std::int32_t>(mesh.tets.size()));
            append_raw(out, std::int32_t{2});
            for (std::size_t t = 0; t < mesh.tets.size(); ++t) {
                append_raw(out, static_cast<std::int32_t>(t + 1));
                append_raw(out, tag_of(physical, t));
                append_raw(out, tag_of(elementary, t));
                for (const VertexId x : mesh.tets[t]) append_raw(out, static_cast<std::int32_t>(x + 1));
                w.maybe_flush();
            }
        }
        if (!mesh.triangles.empty()) {
            // Then the tagged triangles: type 2 (3-node triangle), tagged on from T + 1, their tag
            // as the physical group and (at least 1) the elementary entity.
            append_raw(out, std::int32_t{2});
            append_raw(out, static_cast<std::int32_t>(mesh.triangles.size()));
            append_raw(out, std::int32_t{2});
            for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
                const std::int32_t tag = mesh.triangles.tags[f];
                append_raw(out, static_cast<std::int32_t>(mesh.tets.size() + f + 1));
                append_raw(out, tag);
                append_raw(out, tag > 0 ? tag : std::int32_t{1});
                for (const VertexId x : mesh.triangles.corners[f]) append_raw(out, static_cast<std::int32_t>(x + 1));
                w.maybe_flush();
            }
        }
        out += "\n$EndElements\n";
        append_fields(w, "NodeData", mesh.points.size(), fields_besides(mesh.point_fields, {}), result.warnings);
        append_fields(w, "ElementData", mesh.tets.size(), fields_besides(mesh.cell_fields, {physical, elementary}), result.warnings);
        w.close();
    }
    file.commit();
    return result;
}

}  // namespace ptet::gmsh
