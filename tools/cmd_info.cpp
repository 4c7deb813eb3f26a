// `ptet info FILE [--json]`: what a mesh file holds -- counts, bounding box, every field with
// the range of each component, the size of the boundary, and the regions the simplifier would
// keep apart (simplify.h: SimplifyOptions::regions, auto).
#include "common/error.h"
#include "converters/converters.h"
#include "mesh/geometry.h"
#include "mesh/topology.h"
#include "common/json_text.h"
#include "simplify/simplify.h"
#include "simplify/working_mesh.h"
#include "tools/command.h"

#include <charconv>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace ptet::tools {

namespace {

struct InfoArgs {
    std::string path;
    bool json = false;
    std::string plot;  // --plot FILE.svg (archives only)
};

std::string number(double x) {
    if (!std::isfinite(x)) return std::isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf");
    char text[32];
    return std::string(text, std::to_chars(text, text + sizeof text, x).ptr);
}

std::string json_number(double x) { return std::isfinite(x) ? number(x) : "null"; }

std::string json_vec(const Vec3& v) {
    return "[" + json_number(v[0]) + ", " + json_number(v[1]) + ", " + json_number(v[2]) + "]";
}

// The name `labels` give `value` (a field's values, the tagged triangles' tags), or nullptr.
const std::string* label_of(const std::vector<FieldLabel>& labels, double value) {
    for (const FieldLabel& l : labels)
        if (static_cast<double>(l.value) == value) return &l.name;
    return nullptr;
}


void print_fields_text(std::ostream& out, const char* kind, const std::vector<Field>& fields) {
    if (fields.empty()) {
        out << kind << " fields: none\n";
        return;
    }
    out << kind << " fields: " << fields.size() << "\n";
    for (const auto& f : fields) {
        out << "  " << f.name << " (" << f.components << (f.components == 1 ? " component" : " components") << "):";
        for (int c = 0; c < f.components; ++c) {
            const Range r = field_range(f, c);
            out << (c ? ", " : " ") << "[" << number(r.min) << ", " << number(r.max) << "]";
        }
        if (!f.labels.empty()) out << "; names: " << labels_text(f.labels);
        out << "\n";
    }
}

std::string fields_json(const std::vector<Field>& fields) {
    std::string out = "[";
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const Field& f = fields[i];
        out += std::string(i ? ", " : "") + "{\"name\": " + json_quoted(f.name) +
               ", \"components\": " + std::to_string(f.components) + ", \"ranges\": [";
        for (int c = 0; c < f.components; ++c) {
            const Range r = field_range(f, c);
            out += std::string(c ? ", " : "") + "[" + json_number(r.min) + ", " + json_number(r.max) + "]";
        }
        out += "]";
        if (!f.labels.empty()) out += ", \"labels\": " + labels_json(f.labels);
        out += "}";
    }
    return out + "]";
}

// The regions `ptet simplify` would find by itself: the tets of each, and the faces between two.
struct RegionSummary {
    std::string field;                                // "" without regions
    std::vector<std::pair<double, std::size_t>> tets;  // by region, in increasing order
    std::size_t interface_faces = 0;
};

RegionSummary region_summary(const TetMesh& mesh, const FaceAdjacency& adjacency) {
    RegionSummary s;
    s.field = region_field(mesh, SimplifyOptions{});
    if (s.field.empty()) return s;
    const std::vector<double>& tags = mesh.find_cell_field(s.field)->values;
    std::vector<double> sorted = tags;
    std::sort(sorted.begin(), sorted.end());
    for (std::size_t i = 0; i < sorted.size();) {
        std::size_t j = i;
        while (j < sorted.size() && sorted[j] == sorted[i]) ++j;
        s.tets.push_back({sorted[i], j - i});
        i = j;
    }
    for (std::size_t t = 0; t < mesh.tets.size(); ++t)
        for (TetId n : adjacency.neighbor[t])
            if (n > static_cast<TetId>(t) && tags[static_cast<std::size_t>(n)] != tags[t]) ++s.interface_faces;
    return s;
}

// The tagged triangles' count of each tag, by increasing tag.
std::vector<std::pair<double, std::size_t>> triangles_by_tag(const TaggedTriangles& triangles) {
    std::map<std::int32_t, std::size_t> counts;
    for (const std::int32_t t : triangles.tags) ++counts[t];
    return {counts.begin(), counts.end()};
}

// "PREFIX value "name": count UNIT" for the first few values, by increasing value; a list of
// many values is more likely data than regions or patches.
void print_counts(std::ostream& out, const std::vector<std::pair<double, std::size_t>>& counts, const std::vector<FieldLabel>& names,
                  const char* prefix, const char* unit) {
    constexpr std::size_t kListed = 12;
    for (std::size_t i = 0; i < counts.size() && i < kListed; ++i) {
        out << (i ? ", " : "") << prefix << number(counts[i].first);
        if (const std::string* name = label_of(names, counts[i].first)) out << " " << json_quoted(*name);
        out << ": " << counts[i].second << unit;
    }
    if (counts.size() > kListed) out << ", ...";
}

}  // namespace

std::string labels_text(const std::vector<FieldLabel>& labels) {
    std::string out;
    for (const FieldLabel& l : labels) out += (out.empty() ? "" : ", ") + std::to_string(l.value) + " " + json_quoted(l.name);
    return out;
}

std::string labels_json(const std::vector<FieldLabel>& labels) {
    std::string out = "{";
    for (std::size_t i = 0; i < labels.size(); ++i) {
        out += std::string(i ? ", " : "") + "\"" + std::to_string(labels[i].value) + "\": " + json_quoted(labels[i].name);
    }
    return out + "}";
}

// The summary of a mesh file (any format of the converter table). An archive summary lives
// beside it, chosen in run_info by the file name.
int print_mesh_info(const std::string& path, bool json, std::ostream& out) {
    std::vector<std::string> notes;
    ReadOptions options;
    options.notes = &notes;
    const TetMesh mesh = read_mesh(path, options);
    for (const auto& note : notes) std::cerr << "ptet info: note: " << note << "\n";
    const FormatInfo& format = format_for_path(path);
    const Box box = bounding_box(mesh.points);
    const FaceAdjacency adjacency = face_adjacency(mesh.tets);
    const auto faces = boundary_faces(mesh.tets, adjacency);
    const RegionSummary regions = region_summary(mesh, adjacency);
    std::size_t boundary_vertices = 0;
    for (char flag : boundary_vertex_flags(faces, mesh.points.size())) boundary_vertices += flag ? 1 : 0;
    // Tagged triangles inside the domain (faces of two tets: a region interface or an inner
    // surface, which the simplifier keeps as an interface between the pieces it cuts off or as a
    // baffle) and those that are no face at all.
    std::size_t inner_triangles = 0, stray_triangles = 0;
    InnerSurfaces inner;
    if (!mesh.triangles.empty()) {
        const VertexTets around = vertex_tets(mesh.tets, mesh.points.size());
        for (const Triangle& c : mesh.triangles.corners) {
            const std::size_t n = tets_on_face(mesh.tets, around, c);
            inner_triangles += n >= 2 ? 1 : 0;
            stray_triangles += n == 0 ? 1 : 0;
        }
        if (inner_triangles > 0) {
            std::vector<std::int32_t> tet_regions;
            if (!regions.field.empty()) {
                const std::vector<double>& tags = mesh.find_cell_field(regions.field)->values;
                tet_regions.assign(tags.begin(), tags.end());  // whole numbers that fit (region_field)
            }
            inner = classify_inner_surfaces(mesh, tet_regions, adjacency, around);
        }
    }

    if (json) {
        out << "{\"file\": " << json_quoted(path) << ", \"format\": " << json_quoted(format.name)
            << ", \"vertices\": " << mesh.points.size() << ", \"tets\": " << mesh.tets.size()
            << ", \"bounding_box\": {\"min\": " << json_vec(box.lo) << ", \"max\": " << json_vec(box.hi) << "}"
            << ", \"boundary\": {\"faces\": " << faces.size() << ", \"vertices\": " << boundary_vertices << "}"
            << ", \"point_fields\": " << fields_json(mesh.point_fields)
            << ", \"cell_fields\": " << fields_json(mesh.cell_fields) << ", \"regions\": ";
        if (regions.field.empty()) {
            out << "null";
        } else {
            out << "{\"field\": " << json_quoted(regions.field) << ", \"tets\": {";
            for (std::size_t i = 0; i < regions.tets.size(); ++i) {
                out << (i ? ", " : "") << "\"" << number(regions.tets[i].first) << "\": " << regions.tets[i].second;
            }
            out << "}, \"names\": " << labels_json(mesh.find_cell_field(regions.field)->labels)
                << ", \"interface_faces\": " << regions.interface_faces << "}";
        }
        out << ", \"tagged_triangles\": {\"count\": " << mesh.triangles.size() << ", \"tags\": {";
        const auto by_tag = triangles_by_tag(mesh.triangles);
        for (std::size_t i = 0; i < by_tag.size(); ++i) out << (i ? ", " : "") << "\"" << number(by_tag[i].first) << "\": " << by_tag[i].second;
        out << "}, \"names\": " << labels_json(mesh.triangles.names) << ", \"inside\": " << inner_triangles
            << ", \"cutting\": " << inner.interfaces << ", \"baffles\": " << inner.baffles << ", \"no_face\": " << stray_triangles
            << "}";
        out << "}\n";
        return kExitOk;
    }
    out << "file: " << path << " (" << format.name << ")\n"
        << "vertices: " << mesh.points.size() << "\n"
        << "tets: " << mesh.tets.size() << "\n"
        << "bounding box: [" << number(box.lo[0]) << ", " << number(box.lo[1]) << ", " << number(box.lo[2])
        << "] .. [" << number(box.hi[0]) << ", " << number(box.hi[1]) << ", " << number(box.hi[2]) << "]\n"
        << "boundary: " << faces.size() << " faces, " << boundary_vertices << " vertices\n";
    print_fields_text(out, "point", mesh.point_fields);
    print_fields_text(out, "cell", mesh.cell_fields);
    if (!regions.field.empty()) {
        out << "regions (" << regions.field << "): " << regions.tets.size() << ", ";
        print_counts(out, regions.tets, mesh.find_cell_field(regions.field)->labels, "", " tets");
        out << "; " << regions.interface_faces << " faces between two\n";
    }
    if (!mesh.triangles.empty()) {
        out << "tagged triangles: " << mesh.triangles.size() << ", ";
        print_counts(out, triangles_by_tag(mesh.triangles), mesh.triangles.names, "tag ", "");
        if (inner_triangles > 0) {
            out << "; " << inner_triangles << " inside the domain";
            if (inner.interfaces > 0) out << ", " << inner.interfaces << " of them cutting it into pieces";
            if (inner.baffles > 0) out << ", " << inner.baffles << " of them baffles";
        }
        if (stray_triangles > 0) out << "; " << stray_triangles << " no face of a tet";
        out << "\n";
    }
    return kExitOk;
}

namespace {
int run_info(const InfoArgs& args) {
    // Archives (*.ptet.h5) get their own summary here, next to the mesh one.
    if (!args.plot.empty()) {
        if (!is_archive_file(args.path)) {
            std::cerr << "ptet info: --plot: expected an archive (.ptet.h5), found " << args.path << "\n";
            return kExitUsage;
        }
        write_archive_plot(args.path, args.plot);
    }
    if (is_archive_file(args.path)) return print_archive_info(args.path, args.json, std::cout);
    return print_mesh_info(args.path, args.json, std::cout);
}
}  // namespace

Subcommand add_info_command(CLI::App& app) {
    auto args = std::make_shared<InfoArgs>();
    CLI::App* sub = app.add_subcommand("info", "Summarize a mesh: counts, bounding box, fields and their ranges, boundary");
    sub->add_option("FILE", args->path, "mesh file (.vtu, .vtk, .msh, .mesh/.meshb, .node/.ele, .off)")->required();
    sub->add_flag("--json", args->json, "print one JSON object instead of text");
    sub->add_option("--plot", args->plot, "archives: also draw field error and volume change per level (SVG)");
    return {sub, [args] { return run_info(*args); }};
}

}  // namespace ptet::tools
