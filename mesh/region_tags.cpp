#include "mesh/region_tags.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ptet {

namespace {

template <class Names>
const Field* first_tags(const std::vector<Field>& cell_fields, const Names& names) {
    for (const char* name : names)
        if (const Field* f = integer_tags(cell_fields, name)) return f;
    return nullptr;
}

}  // namespace

const Field* integer_tags(const std::vector<Field>& fields, const std::string& name) {
    const Field* f = find_field(fields, name);
    if (!f || f->components != 1) return nullptr;
    for (double r : f->values) {
        if (!(r == std::floor(r) && r >= std::numeric_limits<std::int32_t>::min() && r <= std::numeric_limits<std::int32_t>::max())) return nullptr;
    }
    return f;
}

const Field* region_tags(const std::vector<Field>& cell_fields, std::initializer_list<const char*> names) {
    return first_tags(cell_fields, names);
}

const Field* region_tags(const std::vector<Field>& cell_fields) { return first_tags(cell_fields, kRegionTagNames); }

std::vector<const Field*> fields_besides(const std::vector<Field>& fields, std::initializer_list<const Field*> tags) {
    std::vector<const Field*> out;
    for (const Field& f : fields)
        if (std::find(tags.begin(), tags.end(), &f) == tags.end()) out.push_back(&f);
    return out;
}

}  // namespace ptet
