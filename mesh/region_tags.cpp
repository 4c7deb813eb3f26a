#include "mesh/region_tags.h"

#include <cmath>
#include <cstdint>
#include <limits>

namespace ptet {

const Field* integer_tags(const std::vector<Field>& fields, const std::string& name) {
    const Field* f = find_field(fields, name);
    if (!f || f->components != 1) return nullptr;
    for (double r : f->values) {
        if (!(r == std::floor(r) && r >= std::numeric_limits<std::int32_t>::min() && r <= std::numeric_limits<std::int32_t>::max())) return nullptr;
    }
    return f;
}

const Field* region_tags(const std::vector<Field>& cell_fields, std::initializer_list<const char*> names) {
    for (const char* name : names)
        if (const Field* f = integer_tags(cell_fields, name)) return f;
    return nullptr;
}

const Field* region_tags(const std::vector<Field>& cell_fields) {
    for (const char* name : kRegionTagNames)
        if (const Field* f = integer_tags(cell_fields, name)) return f;
    return nullptr;
}

}  // namespace ptet
