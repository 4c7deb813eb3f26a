#pragma once
// Region tags: the whole number a format keeps with each tet to say which part of the domain it
// belongs to (a material, a zone of the flow). They travel as one-component cell fields under
// meshio's names: "gmsh:physical" (Gmsh's physical group), "gmsh:geometrical" (Gmsh's elementary
// entity) and "medit:ref" (Medit's reference). A writer whose format has region tags takes its
// own field, else the other format's, so that a Gmsh mesh converted to Medit keeps its groups as
// references and the other way round.
#include "mesh/tet_mesh.h"

#include <string>
#include <vector>

namespace ptet {

inline constexpr const char* kGmshPhysical = "gmsh:physical";
inline constexpr const char* kGmshGeometrical = "gmsh:geometrical";
inline constexpr const char* kMeditRef = "medit:ref";

// The field `name` if it can be written as tags: one component of whole numbers that fit an
// int32. Else nullptr (the field is then written as data like any other).
const Field* integer_tags(const std::vector<Field>& fields, const std::string& name);

// The cell field a format with region tags writes as them: `own` if usable, else `other`.
const Field* region_tags(const std::vector<Field>& cell_fields, const std::string& own, const std::string& other);

}  // namespace ptet
