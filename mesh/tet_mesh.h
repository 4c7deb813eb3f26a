#pragma once
// The in-memory mesh every part of ptet works on: float64 points, linear tetrahedra given by
// four vertex ids, and any number of named float64 point and cell fields.
//
// Orientation convention (VTK's): a tet (a, b, c, d) is positive when d lies on the side of
// triangle (a, b, c) that its right-hand normal points to, i.e. det[b-a, c-a, d-a] > 0.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ptet {

using VertexId = std::int32_t;
using TetId = std::int32_t;
using Vec3 = std::array<double, 3>;
using Tet = std::array<VertexId, 4>;

// The most ids a mesh may hold: ids are stored as int32.
constexpr std::int64_t kMaxElements = 2'000'000'000;

// The name a file gives one whole-number value of a tag field: Gmsh's physical group names
// ($PhysicalNames) for the groups of "gmsh:physical".
struct FieldLabel {
    std::int32_t value = 0;
    std::string name;

    bool operator==(const FieldLabel& o) const { return value == o.value && name == o.name; }
};

struct Field {
    Field() = default;
    Field(std::string name_, int components_, std::vector<double> values_, std::vector<FieldLabel> labels_ = {})
        : name(std::move(name_)), components(components_), values(std::move(values_)), labels(std::move(labels_)) {}

    std::string name;
    int components = 1;          // 1 to 9
    std::vector<double> values;  // tuple-major: values[i * components + c]
    std::vector<FieldLabel> labels;  // names of some of its values, by increasing value; one component only

    std::size_t tuples() const { return components > 0 ? values.size() / components : 0; }
    double at(std::size_t tuple, int component) const { return values[tuple * components + component]; }
};

constexpr int kMaxFieldComponents = 9;

using Triangle = std::array<VertexId, 3>;

// Triangles a file tags, on the boundary or between regions: Gmsh's physical surfaces, Medit's
// triangle references, TetGen's boundary markers, the patches a solver sets its boundary
// conditions on. Conversion keeps them; simplification does not (a simplified level has none).
struct TaggedTriangles {
    std::vector<Triangle> corners;
    std::vector<std::int32_t> tags;  // one a triangle
    std::vector<FieldLabel> names;   // names of some tags, by increasing tag (Gmsh's surface groups)

    std::size_t size() const { return corners.size(); }
    bool empty() const { return corners.empty(); }
};

struct TetMesh {
    std::vector<Vec3> points;
    std::vector<Tet> tets;
    std::vector<Field> point_fields;  // each with points.size() tuples
    std::vector<Field> cell_fields;   // each with tets.size() tuples
    TaggedTriangles triangles;

    std::size_t vertex_count() const { return points.size(); }
    std::size_t tet_count() const { return tets.size(); }

    const Field* find_point_field(const std::string& name) const;
    const Field* find_cell_field(const std::string& name) const;
};

// A field like `f` (name, components, labels) holding `values`: what code that reorders or
// subsets a field's tuples builds, so that the labels travel with it.
Field with_values(const Field& f, std::vector<double> values);

// The field called `name` among `fields`, or nullptr.
const Field* find_field(const std::vector<Field>& fields, const std::string& name);

// Throws ptet::Error (naming `source`) if field sizes or component counts disagree with the
// point and tet counts, or if names repeat, or if the tagged triangles name no vertex of the
// mesh or miss their tags. Readers call it before returning a mesh.
void check_field_shapes(const TetMesh& mesh, const std::string& source);

// Exact equality: same vertex order, same tets in the same order and corner order, and
// coordinates and field values equal bit for bit (NaN payloads included); the same tagged
// triangles in the same order, tags and names.
bool identical(const TetMesh& a, const TetMesh& b);
// A human-readable description of the first difference, or "" when identical.
std::string first_difference(const TetMesh& a, const TetMesh& b);

// Min and max of component `component` (or of the tuple norm when component < 0).
struct Range {
    double min = 0, max = 0;
};
Range field_range(const Field& field, int component);

}  // namespace ptet
