#pragma once
// Gmsh's volume group names in a VTU, where meshio keeps them (its field_data): FieldData
// arrays named after a group, each the two whole numbers [tag, dimension]. Those of dimension 3
// are the labels of the cell field "gmsh:physical" (mesh/region_tags.h); ptet writes them there
// and both VTU readers take them back by the same rule, here.
#include "mesh/tet_mesh.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ptet::vtu {

// A FieldData array of exactly two values, as a reader found it.
struct TwoValueArray {
    std::string name;
    bool whole_numbers = false;  // of an integer type
    std::array<double, 2> values{};
};

// The labels of mesh's "gmsh:physical" from those arrays: each of whole numbers whose second is
// 3 and whose first fits an int32 names that group. Arrays of any other kind are not names, and
// without that field there is nothing to name. Returns "" or what is wrong (a group named twice).
std::string apply_group_names(const std::vector<TwoValueArray>& arrays, TetMesh& mesh);

// What the writer puts in FieldData: each label of "gmsh:physical" as [tag, 3], by name. Names
// VTK cannot carry (empty ones) are left out, with a warning.
struct GroupNameArray {
    std::string name;
    std::array<std::int64_t, 2> values{};
};
std::vector<GroupNameArray> group_name_arrays(const TetMesh& mesh, std::vector<std::string>& warnings);

}  // namespace ptet::vtu
