#pragma once
// Region tags: the whole number a format keeps with each tet to say which part of the domain it
// belongs to (a material, a zone of the flow). They travel as one-component cell fields under
// meshio's names: "gmsh:physical" (Gmsh's physical group), "gmsh:geometrical" (Gmsh's elementary
// entity), "medit:ref" (Medit's reference) and "tetgen:ref" (TetGen's region attribute, -A). A
// writer whose format has region tags takes its own field, else another format's, so that a Gmsh
// mesh converted to Medit keeps its groups as references and the other way round.
#include "mesh/tet_mesh.h"

#include <array>
#include <initializer_list>
#include <string>
#include <vector>

namespace ptet {

inline constexpr const char* kGmshPhysical = "gmsh:physical";
inline constexpr const char* kGmshGeometrical = "gmsh:geometrical";
inline constexpr const char* kMeditRef = "medit:ref";
inline constexpr const char* kTetgenRef = "tetgen:ref";

// Where a mesh's regions are looked for when no field is named, first choice first: Gmsh's
// groups, the other formats' references, and Gmsh's volumes last (a mesh saved without groups).
inline constexpr std::array<const char*, 4> kRegionTagNames = {kGmshPhysical, kMeditRef, kTetgenRef, kGmshGeometrical};

// The field `name` if it can be written as tags: one component of whole numbers that fit an
// int32. Else nullptr (the field is then written as data like any other).
const Field* integer_tags(const std::vector<Field>& fields, const std::string& name);

// The first of the cell fields `names` that can be written as tags, or nullptr.
const Field* region_tags(const std::vector<Field>& cell_fields, std::initializer_list<const char*> names);
// The same over kRegionTagNames.
const Field* region_tags(const std::vector<Field>& cell_fields);

// The fields of `fields` a writer stores as data: all but `tags`, those it writes as its
// format's tags (null entries stand for none).
std::vector<const Field*> fields_besides(const std::vector<Field>& fields, std::initializer_list<const Field*> tags);

}  // namespace ptet
