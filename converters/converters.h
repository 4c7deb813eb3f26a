#pragma once
// Mesh file formats behind one table keyed by extension (one reader and one writer per
// format, each in its own folder). An unknown extension is an error that lists the known ones.
#include "mesh/tet_mesh.h"

#include <string>
#include <vector>

namespace ptet {

struct ReadOptions {
    bool linearize = false;  // keep the four corners of quadratic tets instead of refusing them
};

struct WriteOptions {
    std::string field;        // OFF: the point field written as the scalar column ("" = first)
    bool all_fields = false;  // OFF: every point field as extra columns
    bool surface = false;     // write the boundary surface (Geomview OFF) instead of the volume
};

struct FormatInfo {
    std::string name;                     // "vtu", "tetgen", "off"
    std::vector<std::string> extensions;  // with the dot: ".vtu"
    std::string description;
    bool surface_output = false;          // supports WriteOptions::surface
};

const std::vector<FormatInfo>& mesh_formats();

// The format a path names by its extension; throws ptet::Error listing the known extensions.
const FormatInfo& format_for_path(const std::string& path);
bool is_mesh_path(const std::string& path);

// Throws ptet::Error ("FILE: PLACE: expected X, found Y") on anything malformed; the mesh
// returned has passed check_field_shapes.
TetMesh read_mesh(const std::string& path, const ReadOptions& options = {});

// Writes through temporary names renamed at the end: a failure leaves no file behind.
void write_mesh(const std::string& path, const TetMesh& mesh, const WriteOptions& options = {});

}  // namespace ptet
