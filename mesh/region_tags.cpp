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

const Field* region_tags(const std::vector<Field>& cell_fields, const std::string& own, const std::string& other) {
    if (const Field* f = integer_tags(cell_fields, own)) return f;
    return integer_tags(cell_fields, other);
}

}  // namespace ptet
