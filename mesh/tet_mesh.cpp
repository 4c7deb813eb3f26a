#include "mesh/tet_mesh.h"

#include "common/error.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <set>

namespace ptet {

const Field* find_field(const std::vector<Field>& fields, const std::string& name) {
    for (const auto& f : fields) {
        if (f.name == name) return &f;
    }
    return nullptr;
}

const Field* TetMesh::find_point_field(const std::string& name) const { return find_field(point_fields, name); }

const Field* TetMesh::find_cell_field(const std::string& name) const { return find_field(cell_fields, name); }

Field with_values(const Field& f, std::vector<double> values) { return {f.name, f.components, std::move(values), f.labels}; }

namespace {
// Names of values (a field's labels, the tagged triangles' tag names) come by increasing value;
// `value` says what the values are ("value", "tag").
void check_names_increasing(const std::vector<FieldLabel>& names, const std::string& source, const std::string& place, const char* value) {
    for (std::size_t i = 1; i < names.size(); ++i) {
        if (names[i].value <= names[i - 1].value) {
            fail(source, place, std::string("expected ") + value + " names by increasing " + value + ", found " + std::to_string(names[i].value) +
                                    " after " + std::to_string(names[i - 1].value));
        }
    }
}

void check_fields(const std::vector<Field>& fields, std::size_t tuples, const char* kind,
                  const std::string& source) {
    std::set<std::string> names;
    for (const auto& f : fields) {
        const std::string place = std::string(kind) + " field '" + f.name + "'";
        if (f.components < 1 || f.components > kMaxFieldComponents) {
            fail(source, place,
                 "expected 1 to 9 components, found " + std::to_string(f.components));
        }
        if (f.values.size() != tuples * static_cast<std::size_t>(f.components)) {
            fail(source, place,
                 "expected " + std::to_string(tuples) + " tuples, found " +
                     std::to_string(f.values.size() / f.components));
        }
        if (!names.insert(f.name).second) fail(source, place, "expected unique field names");
        if (!f.labels.empty() && f.components != 1) {
            fail(source, place, "expected value names only on a field of one component, found " + std::to_string(f.components));
        }
        check_names_increasing(f.labels, source, place, "value");
    }
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() &&
           (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::string compare_fields(const std::vector<Field>& a, const std::vector<Field>& b,
                           const char* kind) {
    if (a.size() != b.size()) {
        return std::string(kind) + " field count " + std::to_string(a.size()) + " vs " +
               std::to_string(b.size());
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i].name != b[i].name) {
            return std::string(kind) + " field " + std::to_string(i) + " name '" + a[i].name +
                   "' vs '" + b[i].name + "'";
        }
        if (a[i].components != b[i].components) {
            return std::string(kind) + " field '" + a[i].name + "' components differ";
        }
        if (a[i].labels != b[i].labels) {
            return std::string(kind) + " field '" + a[i].name + "' value names differ (" + std::to_string(a[i].labels.size()) +
                   " vs " + std::to_string(b[i].labels.size()) + " names)";
        }
        if (!same_bits(a[i].values, b[i].values)) {
            for (std::size_t j = 0; j < std::min(a[i].values.size(), b[i].values.size()); ++j) {
                if (std::memcmp(&a[i].values[j], &b[i].values[j], sizeof(double)) != 0) {
                    return std::string(kind) + " field '" + a[i].name + "' value " +
                           std::to_string(j) + " differs";
                }
            }
            return std::string(kind) + " field '" + a[i].name + "' length differs";
        }
    }
    return "";
}
}  // namespace

void check_field_shapes(const TetMesh& mesh, const std::string& source) {
    check_fields(mesh.point_fields, mesh.points.size(), "point", source);
    check_fields(mesh.cell_fields, mesh.tets.size(), "cell", source);
    const TaggedTriangles& t = mesh.triangles;
    if (t.tags.size() != t.corners.size()) {
        fail(source, "tagged triangles", "expected a tag for each of the " + std::to_string(t.corners.size()) + " triangles, found " +
                                             std::to_string(t.tags.size()));
    }
    const auto n = static_cast<VertexId>(mesh.points.size());
    for (std::size_t i = 0; i < t.corners.size(); ++i) {
        for (const VertexId v : t.corners[i]) {
            if (v < 0 || v >= n) {
                fail(source, "tagged triangle " + std::to_string(i),
                     "expected vertex ids from 0 to " + std::to_string(n - 1) + ", found " + std::to_string(v));
            }
        }
    }
    check_names_increasing(t.names, source, "tagged triangles", "tag");
}

std::string first_difference(const TetMesh& a, const TetMesh& b) {
    if (a.points.size() != b.points.size()) {
        return "vertex count " + std::to_string(a.points.size()) + " vs " +
               std::to_string(b.points.size());
    }
    if (a.tets.size() != b.tets.size()) {
        return "tet count " + std::to_string(a.tets.size()) + " vs " +
               std::to_string(b.tets.size());
    }
    for (std::size_t i = 0; i < a.points.size(); ++i) {
        if (std::memcmp(a.points[i].data(), b.points[i].data(), sizeof(Vec3)) != 0) {
            return "point " + std::to_string(i) + " differs";
        }
    }
    for (std::size_t i = 0; i < a.tets.size(); ++i) {
        if (a.tets[i] != b.tets[i]) return "tet " + std::to_string(i) + " differs";
    }
    std::string d = compare_fields(a.point_fields, b.point_fields, "point");
    if (!d.empty()) return d;
    d = compare_fields(a.cell_fields, b.cell_fields, "cell");
    if (!d.empty()) return d;
    const TaggedTriangles &ta = a.triangles, &tb = b.triangles;
    if (ta.size() != tb.size()) return "tagged triangle count " + std::to_string(ta.size()) + " vs " + std::to_string(tb.size());
    for (std::size_t i = 0; i < ta.size(); ++i) {
        if (ta.corners[i] != tb.corners[i]) return "tagged triangle " + std::to_string(i) + " differs";
        if (ta.tags[i] != tb.tags[i]) return "tagged triangle " + std::to_string(i) + " tag " + std::to_string(ta.tags[i]) + " vs " + std::to_string(tb.tags[i]);
    }
    if (ta.names != tb.names) {
        return "tagged triangles' tag names differ (" + std::to_string(ta.names.size()) + " vs " + std::to_string(tb.names.size()) + " names)";
    }
    return "";
}

bool identical(const TetMesh& a, const TetMesh& b) { return first_difference(a, b).empty(); }

Range field_range(const Field& field, int component) {
    Range r{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    const std::size_t n = field.tuples();
    for (std::size_t i = 0; i < n; ++i) {
        double v;
        if (component >= 0) {
            v = field.at(i, component);
        } else {
            double s = 0;
            for (int c = 0; c < field.components; ++c) s += field.at(i, c) * field.at(i, c);
            v = std::sqrt(s);
        }
        if (v < r.min) r.min = v;
        if (v > r.max) r.max = v;
    }
    if (n == 0) r = Range{};
    return r;
}

}  // namespace ptet
