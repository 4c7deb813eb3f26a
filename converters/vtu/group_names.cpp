#include "converters/vtu/group_names.h"

#include "mesh/region_tags.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ptet::vtu {

namespace {
constexpr double kVolumeDimension = 3;
}

std::string apply_group_names(const std::vector<TwoValueArray>& arrays, TetMesh& mesh) {
    Field* groups = nullptr;
    for (Field& f : mesh.cell_fields) {
        if (f.name == kGmshPhysical && f.components == 1) groups = &f;
    }
    if (!groups) return "";
    std::vector<FieldLabel> labels;
    for (const TwoValueArray& a : arrays) {
        const double tag = a.values[0];
        if (!a.whole_numbers || a.values[1] != kVolumeDimension || tag != std::floor(tag) ||
            tag < std::numeric_limits<std::int32_t>::min() || tag > std::numeric_limits<std::int32_t>::max()) {
            continue;
        }
        labels.push_back({static_cast<std::int32_t>(tag), a.name});
    }
    std::sort(labels.begin(), labels.end(), [](const FieldLabel& x, const FieldLabel& y) {
        return x.value != y.value ? x.value < y.value : x.name < y.name;
    });
    for (std::size_t i = 1; i < labels.size(); ++i) {
        if (labels[i].value == labels[i - 1].value) {
            return "expected one name for each volume group of " + std::string(kGmshPhysical) + ", found group " +
                   std::to_string(labels[i].value) + " named '" + labels[i - 1].name + "' and '" + labels[i].name + "'";
        }
    }
    groups->labels = std::move(labels);
    return "";
}

std::vector<GroupNameArray> group_name_arrays(const TetMesh& mesh, std::vector<std::string>& warnings) {
    std::vector<GroupNameArray> out;
    for (const Field& f : mesh.cell_fields) {
        if (f.labels.empty()) continue;
        if (f.name != kGmshPhysical) {
            warnings.push_back("the names of values of cell field '" + f.name + "' are not written: VTU keeps only those of " +
                               kGmshPhysical + " (as meshio does)");
            continue;
        }
        for (const FieldLabel& l : f.labels) {
            if (l.name.empty()) {
                warnings.push_back("the empty name of group " + std::to_string(l.value) + " is not written: a VTU array needs a name");
                continue;
            }
            out.push_back({l.name, {l.value, static_cast<std::int64_t>(kVolumeDimension)}});
        }
    }
    for (const Field& f : mesh.point_fields) {
        if (!f.labels.empty()) warnings.push_back("the names of values of point field '" + f.name + "' are not written: VTU has no place for them");
    }
    return out;
}

}  // namespace ptet::vtu
