#pragma once
// Mesh file formats behind one table keyed by extension (one reader and one writer per
// format, each in its own folder). An unknown extension is an error that lists the known ones.
//
// What each format carries (round trips between them are exact where both carry a thing):
//   .vtu           points, tets, every point and cell field (float64, 1..9 components)
//   .vtk           points, tets, every point and cell field (float64, 1..9 components); legacy
//                  VTK, ASCII or binary, versions up to 5.1 read, binary 4.2 written
//   .msh           points, tets, point fields ($NodeData) and cell fields ($ElementData), the
//                  tets' physical groups and entities (as "gmsh:physical", "gmsh:geometrical");
//                  Gmsh MSH 4.1 and 2.2 read, binary 2.2 written (fields of other than 1, 3 or 9
//                  components split into one a component, with a warning)
//   .mesh/.meshb   points, tets, vertex and tet references (as the fields "medit:ref"); point
//                  and cell fields in the .sol/.solb file beside (SolAtVertices, SolAtTetrahedra),
//                  their names in a "# ptet point fields:" comment of the ASCII .sol
//   .node/.ele     points, tets, point fields as node attributes, cell fields as tet attributes;
//                  field names and component counts in a "# ptet ... fields:" comment line
//   .off           points, tets, point fields as scalar columns (all of them with all_fields,
//                  otherwise the one chosen field); names in a trailing "# ptet point fields:"
//                  comment, else scalar0, scalar1, ...; no cell fields (the writer warns)
#include "mesh/tet_mesh.h"

#include <string>
#include <vector>

namespace ptet {

struct ReadOptions {
    bool linearize = false;  // keep the four corners of quadratic tets instead of refusing them
    // If set, receives notes about what was read but not kept (e.g. the boundary triangles and
    // edge lines a VTU may carry beside its tets: lower-dimensional cells are skipped).
    std::vector<std::string>* notes = nullptr;
};

struct WriteOptions {
    std::string field;        // OFF: the point field written as the scalar column ("" = first)
    bool all_fields = false;  // OFF: every point field as extra columns
    bool surface = false;     // write the boundary surface (Geomview OFF) instead of the volume
};

// What a writer did: the files it created and what the target format could not hold.
struct WriteResult {
    std::vector<std::string> files;
    std::vector<std::string> warnings;  // e.g. "cell fields are not written: OFF has none"
    // Companions of the files that this write does not make (Medit: a .sol when there are no
    // fields): left beside them from before, readers would take them for part of the mesh.
    // write_mesh removes those that exist once the files are in place, with a warning; a caller
    // that writes under staged names maps them to the final names and removes those instead.
    std::vector<std::string> obsolete;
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
WriteResult write_mesh(const std::string& path, const TetMesh& mesh, const WriteOptions& options = {});

// Removes the files of `obsolete` that exist, a warning for each (WriteResult::obsolete).
void remove_obsolete(const std::vector<std::string>& obsolete, std::vector<std::string>& warnings);

}  // namespace ptet
