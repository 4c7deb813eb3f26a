// The one table of mesh formats, keyed by extension (meshio keeps the same kind of table).
#include "converters/converters.h"

#include "common/error.h"
#include "converters/gmsh/gmsh.h"
#include "converters/medit/medit.h"
#include "converters/off/off.h"
#include "converters/tetgen/tetgen.h"
#include "converters/vtk_legacy/vtk_legacy.h"
#include "converters/vtu/vtu.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace ptet {

namespace {

struct Format {
    FormatInfo info;
    TetMesh (*read)(const std::string&, const ReadOptions&);
    WriteResult (*write)(const std::string&, const TetMesh&, const WriteOptions&);
    bool writes_labels = false;  // its writer keeps the names of values (Field::labels) it can, and warns of the rest
    bool writes_triangles = false;  // its writer keeps the tagged triangles (TetMesh::triangles)
};

const std::vector<Format>& formats() {
    static const std::vector<Format> table = {
        {{"vtu", {".vtu"}, "VTK XML unstructured grid (appended raw binary with zlib written; every layout VTK reads read)", false},
         vtu::read, vtu::write, true},
        {{"vtk", {".vtk"}, "legacy VTK unstructured grid (ASCII or binary read; binary version 4.2 written)", false},
         vtk_legacy::read, vtk_legacy::write},
        {{"gmsh", {".msh"}, "Gmsh MSH (versions 4.1 and 2.2, ASCII or binary, read; binary 2.2 written)", false},
         gmsh::read, gmsh::write, true, true},
        {{"medit", {".mesh", ".meshb"}, "Medit / Gamma Mesh Format (MMG, TetGen -g): .mesh ASCII, .meshb binary, fields in .sol/.solb beside", false},
         medit::read, medit::write, false, true},
        {{"tetgen", {".node", ".ele"}, "TetGen .node/.ele pair, and .face: the tagged triangles (else the boundary, written)", false},
         tetgen::read, tetgen::write, false, true},
        {{"off", {".off"}, "tetrahedral OFF of volume renderers; --surface writes Geomview OFF", true},
         off::read, off::write},
    };
    return table;
}

std::string extension_of(const std::string& path) {
    std::string extension = std::filesystem::path(path).extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension;
}

const Format* find_format(const std::string& path) {
    const std::string extension = extension_of(path);
    for (const auto& format : formats()) {
        const auto& e = format.info.extensions;
        if (std::find(e.begin(), e.end(), extension) != e.end()) return &format;
    }
    return nullptr;
}

const Format& format_or_fail(const std::string& path) {
    const Format* format = find_format(path);
    if (!format) {
        std::string known;
        for (const auto& f : formats())
            for (const auto& e : f.info.extensions) known += (known.empty() ? "" : ", ") + e;
        const std::string extension = extension_of(path);
        fail(path, "", "expected a mesh file extension (" + known + "), found " +
                           (extension.empty() ? "none" : "'" + extension + "'"));
    }
    return *format;
}

}  // namespace

const std::vector<FormatInfo>& mesh_formats() {
    static const std::vector<FormatInfo> infos = [] {
        std::vector<FormatInfo> v;
        for (const auto& f : formats()) v.push_back(f.info);
        return v;
    }();
    return infos;
}

const FormatInfo& format_for_path(const std::string& path) { return format_or_fail(path).info; }

bool is_mesh_path(const std::string& path) { return find_format(path) != nullptr; }

TetMesh read_mesh(const std::string& path, const ReadOptions& options) {
    const Format& format = format_or_fail(path);
    require_regular_file(path);
    return format.read(path, options);
}

WriteResult write_mesh(const std::string& path, const TetMesh& mesh, const WriteOptions& options) {
    const Format& format = format_or_fail(path);
    if (options.surface && !format.info.surface_output) {
        fail(path, "", "expected an output format that holds a surface for --surface (.off), found " +
                           format.info.name);
    }
    WriteResult result = format.write(path, mesh, options);
    if (!format.writes_labels && !options.surface) {
        for (const auto* fields : {&mesh.point_fields, &mesh.cell_fields}) {
            for (const Field& f : *fields) {
                if (f.labels.empty()) continue;
                result.warnings.push_back("the names of values of " + std::string(fields == &mesh.cell_fields ? "cell" : "point") +
                                          " field '" + f.name + "' are not written: " + format.info.name +
                                          " has no place for them (.msh, .vtu and .ptet.h5 keep them)");
            }
        }
    }
    if (!format.writes_triangles && !options.surface && !mesh.triangles.empty()) {
        result.warnings.push_back("the " + std::to_string(mesh.triangles.size()) + " tagged triangles (boundary patches) are not written: " +
                                  format.info.name + " here holds tets only (.msh, .mesh and .node/.ele/.face keep them)");
    } else if (format.writes_triangles && !format.writes_labels && !mesh.triangles.names.empty()) {
        result.warnings.push_back("the names of the tagged triangles' tags are not written: " + format.info.name +
                                  " has no place for them (.msh keeps them)");
    }
    remove_obsolete(result.obsolete, result.warnings);
    return result;
}

void remove_obsolete(const std::vector<std::string>& obsolete, std::vector<std::string>& warnings) {
    for (const std::string& file : obsolete) {
        std::error_code ec;
        if (!std::filesystem::exists(file, ec)) continue;
        std::filesystem::remove(file, ec);
        warnings.push_back(ec ? "could not remove " + file + ", left from before, which readers would take for part of this mesh: " + ec.message()
                              : "removed " + file + ", left from before, which readers would have taken for part of this mesh");
    }
}

}  // namespace ptet
