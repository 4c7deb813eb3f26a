// Gmsh MSH reader (Gmsh reference manual, "MSH file format", versions 4.1 and 2.2), ASCII or
// little-endian binary:
//   $MeshFormat   version, file type (0 ASCII, 1 binary), data size; binary: the int 1
//   $Nodes        2.2: n, then "tag x y z" (binary: int tag, 3 doubles);
//                 4.1: blocks "dim entity parametric n" (binary: 3 ints, size_t), their tags, then
//                 their coordinates (with u, v, w when parametric)
//   $Elements     2.2: n, then "tag type ntags tags... nodes..." (binary: groups of one type
//                 behind "type count ntags" ints); 4.1: blocks "dim entity type n", then
//                 "tag nodes..." (binary: size_t)
//   $NodeData / $ElementData   string tags (the first the name), real tags, integer tags (time
//                 step, components, entries), then "tag values..." (binary: int tag, doubles)
//   $Entities     4.1: the physical groups of each entity (a volume's give its tets' group)
//   $PhysicalNames  n, then "dimension tag "name"" (ASCII in binary files too): the names of
//                 the volume groups (dimension 3) become the labels of "gmsh:physical", those
//                 of the surface groups (dimension 2) the names of the triangles' tags
// Every other section ($Periodic, ...) is skipped to its end. Node tags may be
// sparse and in any order; vertices are numbered in the order the nodes come. Cells as in VTU
// (vtk_cells.h): 4-node tets, 10-node tets with --linearize, other volume elements refused;
// 3-node triangles (6-node with --linearize) kept as tagged triangles with their physical group
// (TetMesh::triangles), other elements of dimension 0..2 skipped with a note. A data section of
// a name met before (another time step) replaces it, with a note. Each tet's physical group and elementary entity become the
// cell fields "gmsh:physical" and "gmsh:geometrical" (mesh/region_tags.h), unless all tets have
// the same one, it is 0 or 1 and it has no name: that is what writers without regions put
// there, ptet's among them.
#include "converters/gmsh/gmsh.h"

#include "common/error.h"
#include "converters/byte_reader.h"
#include "mesh/region_tags.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string_view>
#include <unordered_map>

namespace ptet::gmsh {

namespace {

// Element types (the manual's list, "MSH file format version 2"): node count and dimension.
struct ElementType {
    int nodes = 0;
    int dimension = -1;
    const char* name = "";
};

ElementType element_type(std::int64_t type) {
    switch (type) {
        case 15: return {1, 0, "point"};
        case 1: return {2, 1, "2-node line"};
        case 8: return {3, 1, "3-node line"};
        case 26: return {4, 1, "4-node line"};
        case 27: return {5, 1, "5-node line"};
        case 28: return {6, 1, "6-node line"};
        case 2: return {3, 2, "3-node triangle"};
        case 3: return {4, 2, "4-node quadrangle"};
        case 9: return {6, 2, "6-node triangle"};
        case 10: return {9, 2, "9-node quadrangle"};
        case 16: return {8, 2, "8-node quadrangle"};
        case 20: return {9, 2, "9-node triangle"};
        case 21: return {10, 2, "10-node triangle"};
        case 22: return {12, 2, "12-node triangle"};
        case 23: return {15, 2, "15-node triangle"};
        case 24: return {15, 2, "15-node triangle"};
        case 25: return {21, 2, "21-node triangle"};
        case 4: return {4, 3, "4-node tetrahedron"};
        case 11: return {10, 3, "10-node tetrahedron"};
        case 29: return {20, 3, "20-node tetrahedron"};
        case 30: return {35, 3, "35-node tetrahedron"};
        case 31: return {56, 3, "56-node tetrahedron"};
        case 5: return {8, 3, "8-node hexahedron"};
        case 12: return {27, 3, "27-node hexahedron"};
        case 17: return {20, 3, "20-node hexahedron"};
        case 92: return {64, 3, "64-node hexahedron"};
        case 93: return {125, 3, "125-node hexahedron"};
        case 6: return {6, 3, "6-node prism"};
        case 13: return {18, 3, "18-node prism"};
        case 18: return {15, 3, "15-node prism"};
        case 7: return {5, 3, "5-node pyramid"};
        case 14: return {14, 3, "14-node pyramid"};
        case 19: return {13, 3, "13-node pyramid"};
        default: return {};
    }
}

constexpr std::int64_t kTet4 = 4, kTet10 = 11, kTriangle3 = 2, kTriangle6 = 9;

class Reader : private ByteReader {
public:
    Reader(const std::string& path, const ReadOptions& options) : ByteReader(path), options_(options) {}
    TetMesh read();

private:
    struct Data {
        std::string name;
        int components = 0;
        std::vector<std::int64_t> tags;
        std::vector<double> values;
        std::size_t steps = 1;
    };

    // Room for `count` items of `size` bytes (binary) or of `tokens` tokens of a character and a
    // separator each (ASCII) in what is left of the file, checked before anything is allocated.
    void check_fits(std::uint64_t count, std::uint64_t size, std::uint64_t tokens, const std::string& what) {
        const std::uint64_t need_per = binary_ ? size : 2 * tokens;
        if (need_per > 0 && count > (left() + 1) / need_per) {
            fail_here("expected " + std::to_string(count) + " " + what + ", found " + std::to_string(left()) +
                      " bytes left in the file, too few to hold them");
        }
    }
    template <class T>
    T raw(const std::string& what) {
        if (left() < sizeof(T)) fail_here("expected " + what + ", found the end of the file");
        T v;
        std::memcpy(&v, data_.data() + pos_, sizeof(T));
        pos_ += sizeof(T);
        return v;
    }
    // An unsigned count of `size_t_` bytes (4.1 binary) or a token (ASCII).
    std::int64_t size_value(const std::string& what) {
        if (!binary_) return integer(what);
        std::uint64_t v = size_t_ == 4 ? raw<std::uint32_t>(what) : raw<std::uint64_t>(what);
        if (v > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) fail_here("expected " + what + " that fits 63 bits");
        return static_cast<std::int64_t>(v);
    }
    std::int64_t int_value(const std::string& what) { return binary_ ? raw<std::int32_t>(what) : integer(what, std::numeric_limits<std::int32_t>::min()); }
    double double_value(const std::string& what) { return binary_ ? raw<double>(what) : real(what); }
    void end_of(const std::string& name) {
        skip_space();
        const std::string end = "$End" + name;
        if (pos_ >= data_.size() || data_.compare(pos_, end.size(), end) != 0) fail_here("expected " + end + ", found " + found_here());
        pos_ += end.size();
    }

    void mesh_format();
    void nodes();
    void elements();
    void data(bool node_data);
    void entities();
    void physical_names();
    void element(std::int64_t tag, std::int64_t type, const std::vector<std::int64_t>& node_tags, std::int64_t physical, std::int64_t entity);
    void add_tag_field(const char* name, const std::vector<std::int64_t>& tags, std::vector<FieldLabel> labels,
                       std::vector<Field>& cell_fields) const;

    const ReadOptions& options_;
    bool binary_ = false;
    int version_ = 0;  // 22 or 41
    int size_t_ = 8;
    bool have_nodes_ = false, have_elements_ = false;

    std::vector<Vec3> points_;
    std::vector<std::int64_t> node_tags_;  // of vertex i
    std::vector<std::array<std::int64_t, 4>> tet_nodes_;  // node tags until the nodes are known
    std::vector<std::int64_t> tet_tags_;   // element tag of each tet
    // Each tet's physical group (2.2: its first tag) and elementary entity (2.2: its second
    // tag; 4.1: its block's entity), 0 where the file gives none.
    std::vector<std::int64_t> tet_physical_, tet_entity_;
    // 4.1 $Entities: the physical groups of each volume entity.
    std::map<std::int64_t, std::vector<std::int64_t>> volume_groups_;
    bool have_entities_ = false;
    // $PhysicalNames: the names of the volume groups, by tag.
    std::map<std::int32_t, std::string> volume_names_;
    // Triangles (3-node; 6-node with --linearize) as tets are: node tags, element tag, group
    // and entity; 4.1: each surface entity's groups, and the surface groups' names.
    std::vector<std::array<std::int64_t, 3>> triangle_nodes_;
    std::vector<std::int64_t> triangle_tags_, triangle_physical_, triangle_entity_;
    std::map<std::int64_t, std::vector<std::int64_t>> surface_groups_;
    std::map<std::int32_t, std::string> surface_names_;
    bool have_names_ = false;
    std::map<std::int64_t, std::size_t> skipped_, refused_;  // by element type
    std::vector<Data> node_data_, element_data_;
};

void Reader::mesh_format() {
    const std::string_view version = token_view("the format version");
    if (version == "2.2" || version == "2.1" || version == "2.0") {
        version_ = 22;
    } else if (version == "4.1") {
        version_ = 41;
    } else {
        fail_here("expected MSH format version 4.1 or 2.2, found " + std::string(version) +
                  (version == "4" || version == "4.0" ? " (resave it from Gmsh: it writes 4.1)" : ""));
    }
    const std::int64_t type = integer("the file type (0 ASCII, 1 binary)", 0, 1);
    size_t_ = static_cast<int>(integer("the data size", 4, 8));
    if (size_t_ != 4 && size_t_ != 8) fail_here("expected a data size of 4 or 8, found " + std::to_string(size_t_));
    binary_ = type == 1;
    if (binary_) {
        to_next_line();
        const auto one = raw<std::int32_t>("the binary int 1");
        if (one != 1) fail_here("expected the binary int 1 of a little-endian file, found " + std::to_string(one) + " (a big-endian file?)");
    }
    end_of("MeshFormat");
}

void Reader::nodes() {
    if (have_nodes_) fail_here("expected one $Nodes section, found another");
    have_nodes_ = true;
    const std::int64_t most = std::numeric_limits<VertexId>::max();
    if (version_ == 22) {
        const std::int64_t n = integer("the number of nodes", 0, most);
        if (binary_) to_next_line();
        check_fits(static_cast<std::uint64_t>(n), 4 + 3 * 8, 4, "nodes");
        points_.resize(static_cast<std::size_t>(n));
        node_tags_.resize(static_cast<std::size_t>(n));
        for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
            node_tags_[i] = int_value("a node tag");
            for (int k = 0; k < 3; ++k) points_[i][k] = double_value("a coordinate");
        }
    } else {
        if (binary_) to_next_line();  // 4.1 binary: all of it after the section's line
        const std::int64_t blocks = size_value("the number of node blocks");
        const std::int64_t n = size_value("the number of nodes");
        size_value("the smallest node tag");
        size_value("the largest node tag");
        if (n > most) fail_here("expected at most " + std::to_string(most) + " nodes, found " + std::to_string(n));
        check_fits(static_cast<std::uint64_t>(n), 8 + 3 * 8, 4, "nodes");
        check_fits(static_cast<std::uint64_t>(blocks), 3 * 4 + 8, 4, "node blocks");
        points_.reserve(static_cast<std::size_t>(n));
        node_tags_.reserve(static_cast<std::size_t>(n));
        for (std::int64_t b = 0; b < blocks; ++b) {
            const std::int64_t dimension = int_value("the dimension of a node block");
            int_value("the entity of a node block");
            const std::int64_t parametric = int_value("whether a node block is parametric");
            if (dimension < 0 || dimension > 3) fail_here("expected a node block of dimension 0 to 3, found " + std::to_string(dimension));
            const std::int64_t count = size_value("the number of nodes in a block");
            if (count > n - static_cast<std::int64_t>(points_.size())) {
                fail_here("expected at most " + std::to_string(n) + " nodes in all, found a block of " + std::to_string(count) + " more");
            }
            const std::size_t first = points_.size();
            for (std::int64_t i = 0; i < count; ++i) node_tags_.push_back(size_value("a node tag"));
            points_.resize(first + static_cast<std::size_t>(count));
            // Parametric nodes carry u (curves), u v (surfaces), u v w after x y z: read past.
            const std::int64_t parameters = parametric != 0 ? dimension : 0;
            for (std::size_t i = first; i < points_.size(); ++i) {
                for (int k = 0; k < 3; ++k) points_[i][k] = double_value("a coordinate");
                for (std::int64_t k = 0; k < parameters; ++k) double_value("a parametric coordinate");
            }
        }
        if (static_cast<std::int64_t>(points_.size()) != n) {
            fail_here("expected " + std::to_string(n) + " nodes in the blocks, found " + std::to_string(points_.size()));
        }
    }
    for (std::size_t i = 0; i < points_.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            if (!std::isfinite(points_[i][k])) {
                fail_here("expected finite coordinates, found " + std::string(std::isnan(points_[i][k]) ? "NaN" : "Inf") + " at node " +
                          std::to_string(node_tags_[i]));
            }
        }
    }
    end_of("Nodes");
}

void Reader::element(std::int64_t tag, std::int64_t type, const std::vector<std::int64_t>& node_tags, std::int64_t physical,
                     std::int64_t entity) {
    if (type == kTet4 || (type == kTet10 && options_.linearize)) {
        tet_nodes_.push_back({node_tags[0], node_tags[1], node_tags[2], node_tags[3]});
        tet_tags_.push_back(tag);
        tet_physical_.push_back(physical);
        tet_entity_.push_back(entity);
    } else if (type == kTriangle3 || (type == kTriangle6 && options_.linearize)) {
        triangle_nodes_.push_back({node_tags[0], node_tags[1], node_tags[2]});
        triangle_tags_.push_back(tag);
        triangle_physical_.push_back(physical);
        triangle_entity_.push_back(entity);
    } else if (element_type(type).dimension < 3) {
        ++skipped_[type];
    } else {
        ++refused_[type];
    }
}

void Reader::elements() {
    if (have_elements_) fail_here("expected one $Elements section, found another");
    have_elements_ = true;
    std::vector<std::int64_t> node_tags;
    const auto known = [&](std::int64_t type) {
        const ElementType e = element_type(type);
        if (e.nodes == 0) fail_here("expected a known element type (the MSH manual's list), found type " + std::to_string(type));
        return e;
    };
    if (version_ == 22) {
        const std::int64_t n = integer("the number of elements");
        if (binary_) to_next_line();
        check_fits(static_cast<std::uint64_t>(n), 4 * 3, 4, "elements");
        std::int64_t done = 0;
        while (done < n) {
            if (binary_) {
                // A group of one type: "type count tags" ints, then each element's ints.
                const std::int64_t type = raw<std::int32_t>("an element type");
                const std::int64_t count = raw<std::int32_t>("an element count");
                const std::int64_t tags = raw<std::int32_t>("an element's tag count");
                const ElementType e = known(type);
                if (count < 1 || count > n - done || tags < 0 || tags > 1000) {
                    fail_here("expected a group of 1 to " + std::to_string(n - done) + " elements with 0 to 1000 tags, found " +
                              std::to_string(count) + " with " + std::to_string(tags));
                }
                check_fits(static_cast<std::uint64_t>(count), static_cast<std::uint64_t>(4 * (1 + tags + e.nodes)), 0, "elements");
                node_tags.resize(static_cast<std::size_t>(e.nodes));
                for (std::int64_t i = 0; i < count; ++i) {
                    const std::int64_t tag = raw<std::int32_t>("an element tag");
                    std::int64_t physical = 0, entity = 0;
                    for (std::int64_t k = 0; k < tags; ++k) {
                        const std::int64_t t = raw<std::int32_t>("a tag of element " + std::to_string(tag));
                        if (k == 0) physical = t;
                        if (k == 1) entity = t;
                    }
                    for (auto& x : node_tags) x = raw<std::int32_t>("a node tag");
                    element(tag, type, node_tags, physical, entity);
                }
                done += count;
            } else {
                const std::int64_t tag = integer("an element tag", std::numeric_limits<std::int32_t>::min());
                const std::int64_t type = integer("an element type");
                const ElementType e = known(type);
                const std::int64_t tags = integer("the number of tags of element " + std::to_string(tag), 0, 1000);
                std::int64_t physical = 0, entity = 0;
                for (std::int64_t k = 0; k < tags; ++k) {
                    const std::int64_t t = integer("a tag of element " + std::to_string(tag), std::numeric_limits<std::int32_t>::min(),
                                                   std::numeric_limits<std::int32_t>::max());
                    if (k == 0) physical = t;
                    if (k == 1) entity = t;
                }
                node_tags.resize(static_cast<std::size_t>(e.nodes));
                for (auto& x : node_tags) x = integer("a node of element " + std::to_string(tag), std::numeric_limits<std::int64_t>::min());
                element(tag, type, node_tags, physical, entity);
                ++done;
            }
        }
    } else {
        if (binary_) to_next_line();
        const std::int64_t blocks = size_value("the number of element blocks");
        const std::int64_t n = size_value("the number of elements");
        size_value("the smallest element tag");
        size_value("the largest element tag");
        check_fits(static_cast<std::uint64_t>(n), 8 * 2, 2, "elements");
        check_fits(static_cast<std::uint64_t>(blocks), 3 * 4 + 8, 4, "element blocks");
        std::int64_t done = 0;
        for (std::int64_t b = 0; b < blocks; ++b) {
            int_value("the dimension of an element block");
            const std::int64_t entity = int_value("the entity of an element block");
            const std::int64_t type = int_value("the element type of a block");
            const ElementType e = known(type);
            const std::int64_t count = size_value("the number of elements in a block");
            if (count > n - done) fail_here("expected at most " + std::to_string(n) + " elements in all, found a block of " + std::to_string(count) + " more");
            check_fits(static_cast<std::uint64_t>(count), static_cast<std::uint64_t>(size_t_) * static_cast<std::uint64_t>(1 + e.nodes), static_cast<std::uint64_t>(1 + e.nodes), "elements");
            node_tags.resize(static_cast<std::size_t>(e.nodes));
            for (std::int64_t i = 0; i < count; ++i) {
                const std::int64_t tag = size_value("an element tag");
                for (auto& x : node_tags) x = size_value("a node tag");
                element(tag, type, node_tags, 0, entity);  // the group comes from $Entities
            }
            done += count;
        }
        if (done != n) fail_here("expected " + std::to_string(n) + " elements in the blocks, found " + std::to_string(done));
    }
    end_of("Elements");
}

void Reader::data(bool node_data) {
    const std::string kind = node_data ? "NodeData" : "ElementData";
    Data d;
    const std::int64_t strings = integer("the number of string tags", 0, 1000);
    for (std::int64_t i = 0; i < strings; ++i) {
        skip_space();
        std::string s = rest_of_line();
        if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
        if (i == 0) d.name = s;
    }
    if (d.name.empty()) d.name = node_data ? "node_data" : "element_data";
    const std::int64_t reals = integer("the number of real tags", 0, 1000);
    for (std::int64_t i = 0; i < reals; ++i) real("a real tag");
    const std::int64_t ints = integer("the number of integer tags", 3, 1000);
    integer("the time step", std::numeric_limits<std::int64_t>::min());
    d.components = static_cast<int>(integer("the number of components of " + d.name, 1, kMaxFieldComponents));
    const std::int64_t entries = integer("the number of entries of " + d.name);
    for (std::int64_t i = 3; i < ints; ++i) integer("an integer tag", std::numeric_limits<std::int64_t>::min());
    if (binary_) to_next_line();
    check_fits(static_cast<std::uint64_t>(entries), static_cast<std::uint64_t>(4 + 8 * d.components), static_cast<std::uint64_t>(1 + d.components), "entries of " + d.name);
    d.tags.resize(static_cast<std::size_t>(entries));
    d.values.resize(static_cast<std::size_t>(entries) * static_cast<std::size_t>(d.components));
    for (std::size_t i = 0; i < d.tags.size(); ++i) {
        d.tags[i] = binary_ ? raw<std::int32_t>("an entry's tag") : integer("an entry's tag", std::numeric_limits<std::int64_t>::min());
        for (int c = 0; c < d.components; ++c) d.values[i * static_cast<std::size_t>(d.components) + static_cast<std::size_t>(c)] = double_value("a value of " + d.name);
    }
    end_of(kind);
    auto& all = node_data ? node_data_ : element_data_;
    const auto same = std::find_if(all.begin(), all.end(), [&](const Data& e) { return e.name == d.name; });
    if (same != all.end()) {
        d.steps = same->steps + 1;
        *same = std::move(d);
    } else {
        all.push_back(std::move(d));
    }
}

// 4.1 only: four counts (points, curves, surfaces, volumes), then each entity: its tag, its
// bounding box (a point: its position), its physical groups, and (but for points) the entities
// that bound it.
void Reader::entities() {
    if (have_entities_) fail_here("expected one $Entities section, found another");
    have_entities_ = true;
    if (binary_) to_next_line();
    std::int64_t counts[4];
    for (auto& c : counts) c = size_value("the number of entities of a dimension");
    for (int d = 0; d < 4; ++d) {
        // At least its tag, its box and its group count; then, but for points, its bound count.
        const std::uint64_t least = 4 + 8 * (d == 0 ? 3 : 6) + static_cast<std::uint64_t>(size_t_) * (d == 0 ? 1 : 2);
        check_fits(static_cast<std::uint64_t>(counts[d]), least, d == 0 ? 5 : 9, "entities of dimension " + std::to_string(d));
        for (std::int64_t i = 0; i < counts[d]; ++i) {
            const std::int64_t tag = int_value("an entity tag");
            const std::string of = "entity " + std::to_string(tag) + " of dimension " + std::to_string(d);
            for (int k = 0; k < (d == 0 ? 3 : 6); ++k) double_value("a bounding box coordinate of " + of);
            const std::int64_t groups = size_value("the number of physical groups of " + of);
            check_fits(static_cast<std::uint64_t>(groups), 4, 1, "physical groups of " + of);
            std::vector<std::int64_t> physical(static_cast<std::size_t>(groups));
            for (auto& p : physical) p = int_value("a physical group of " + of);
            if (d == 3 && !volume_groups_.emplace(tag, std::move(physical)).second) {
                fail_here("expected each volume entity once, found " + std::to_string(tag) + " twice");
            }
            if (d == 2 && !surface_groups_.emplace(tag, std::move(physical)).second) {
                fail_here("expected each surface entity once, found " + std::to_string(tag) + " twice");
            }
            if (d == 0) continue;
            const std::int64_t bounds = size_value("the number of entities bounding " + of);
            check_fits(static_cast<std::uint64_t>(bounds), 4, 1, "entities bounding " + of);
            for (std::int64_t k = 0; k < bounds; ++k) int_value("an entity bounding " + of);
        }
    }
    end_of("Entities");
}

void Reader::physical_names() {
    if (have_names_) fail_here("expected one $PhysicalNames section, found another");
    have_names_ = true;
    const std::int64_t n = integer("the number of physical names");
    check_fits(static_cast<std::uint64_t>(n), 6, 3, "physical names");  // at least 3 1 "" a line
    for (std::int64_t i = 0; i < n; ++i) {
        const std::int64_t dimension = integer("the dimension of a physical group", 0, 3);
        const auto tag = static_cast<std::int32_t>(integer("the tag of a physical group", std::numeric_limits<std::int32_t>::min(),
                                                           std::numeric_limits<std::int32_t>::max()));
        // The rest of this line, blanks around it dropped: the name may hold spaces.
        while (pos_ < data_.size() && (data_[pos_] == ' ' || data_[pos_] == '\t')) ++pos_;
        const std::size_t line_start = pos_;
        std::string quoted = rest_of_line();
        while (!quoted.empty() && (quoted.back() == ' ' || quoted.back() == '\t')) quoted.pop_back();
        if (quoted.size() < 2 || quoted.front() != '"' || quoted.back() != '"') {
            pos_ = line_start;  // the failure names this line
            constexpr std::size_t kShown = 40;
            fail_here("expected the name of physical group " + std::to_string(tag) + " in double quotes, found '" +
                      printable(quoted.substr(0, kShown)) + (quoted.size() > kShown ? "...'" : "'"));
        }
        if (dimension == 3 && !volume_names_.emplace(tag, quoted.substr(1, quoted.size() - 2)).second) {
            fail_here("expected each volume group's name once, found group " + std::to_string(tag) + " twice");
        }
        if (dimension == 2 && !surface_names_.emplace(tag, quoted.substr(1, quoted.size() - 2)).second) {
            fail_here("expected each surface group's name once, found group " + std::to_string(tag) + " twice");
        }
    }
    end_of("PhysicalNames");
}

void Reader::add_tag_field(const char* name, const std::vector<std::int64_t>& tags, std::vector<FieldLabel> labels,
                           std::vector<Field>& cell_fields) const {
    const auto named = [&](std::int64_t t) {
        return std::any_of(labels.begin(), labels.end(), [&](const FieldLabel& l) { return l.value == t; });
    };
    const bool regions = std::any_of(tags.begin(), tags.end(), [&](std::int64_t t) { return t != tags.front(); }) ||
                         (!tags.empty() && ((tags.front() != 0 && tags.front() != 1) || named(tags.front())));
    if (!regions) return;
    const bool as_data = std::any_of(element_data_.begin(), element_data_.end(), [&](const Data& d) { return d.name == name; });
    if (as_data) {
        // An $ElementData section of that name says more than the tags.
        if (options_.notes) options_.notes->push_back(path_ + ": kept the $ElementData " + name + ", not the element tags of that name");
        return;
    }
    cell_fields.push_back({name, 1, std::vector<double>(tags.begin(), tags.end()), std::move(labels)});
}

TetMesh Reader::read() {
    bool have_format = false;
    for (;;) {
        skip_space();
        if (pos_ >= data_.size()) break;
        if (data_[pos_] != '$') fail_here("expected a section ($MeshFormat, $Nodes, $Elements, ...), found " + found_here());
        const std::string name(token_view("a section name").substr(1));
        section_ = "$" + name;
        if (!have_format && name != "MeshFormat") fail_here("expected $MeshFormat first, found $" + printable(name));
        if (name == "MeshFormat") {
            if (have_format) fail_here("expected one $MeshFormat, found another");
            have_format = true;
            mesh_format();
        } else if (name == "Nodes") {
            nodes();
        } else if (name == "Elements") {
            elements();
        } else if (name == "NodeData" || name == "ElementData") {
            data(name == "NodeData");
        } else if (name == "Entities" && version_ == 41) {
            entities();
        } else if (name == "PhysicalNames") {
            physical_names();
        } else if (name.rfind("End", 0) == 0) {
            fail_here("expected a section, found $" + printable(name) + " with no section open");
        } else {
            // Any other section: to its end.
            const std::string end = "$End" + name;
            std::size_t at = data_.find(end, pos_);
            while (at != std::string::npos && at > 0 && data_[at - 1] != '\n') at = data_.find(end, at + 1);
            if (at == std::string::npos) fail_here("expected " + end + ", found the end of the file");
            pos_ = at + end.size();
        }
        section_.clear();
    }
    if (!have_format) fail(path_, "line 1", "expected $MeshFormat, found " + (data_.empty() ? std::string("an empty file") : "'" + printable(data_.substr(0, 24)) + "'"));
    if (!have_nodes_) fail(path_, "", "expected a $Nodes section, found none");
    if (!have_elements_) fail(path_, "", "expected an $Elements section, found none");

    // Node tags to vertex ids: a table when the tags are dense enough, else a hash map.
    TetMesh mesh;
    mesh.points = std::move(points_);
    std::int64_t largest = 0;
    for (std::int64_t t : node_tags_) largest = std::max(largest, t);
    const bool table = largest <= 4 * static_cast<std::int64_t>(node_tags_.size()) + 1024;
    std::vector<VertexId> by_tag(table ? static_cast<std::size_t>(largest) + 1 : 0, -1);
    std::unordered_map<std::int64_t, VertexId> by_tag_map;
    for (std::size_t i = 0; i < node_tags_.size(); ++i) {
        const std::int64_t t = node_tags_[i];
        bool repeated;
        if (table && t >= 0) {
            repeated = by_tag[static_cast<std::size_t>(t)] >= 0;
            by_tag[static_cast<std::size_t>(t)] = static_cast<VertexId>(i);
        } else {
            repeated = !by_tag_map.emplace(t, static_cast<VertexId>(i)).second;
        }
        if (repeated) fail(path_, "$Nodes", "expected each node tag once, found " + std::to_string(t) + " twice");
    }
    const auto vertex_of = [&](std::int64_t t) -> VertexId {
        if (table) return t >= 0 && t <= largest ? by_tag[static_cast<std::size_t>(t)] : -1;
        const auto it = by_tag_map.find(t);
        return it == by_tag_map.end() ? -1 : it->second;
    };

    if (!refused_.empty()) {
        std::string found;
        for (const auto& [type, count] : refused_) {
            found += (found.empty() ? "" : ", ") + std::to_string(count) + " elements of type " + std::to_string(type) + " (" +
                     element_type(type).name + ")";
        }
        fail(path_, "$Elements", "expected only 4-node tetrahedra (type 4), found " + found +
                                     (refused_.count(kTet10) ? "; --linearize keeps the corners of 10-node tetrahedra" : ""));
    }
    if (!skipped_.empty() && options_.notes) {
        std::string what;
        for (const auto& [type, count] : skipped_) what += (what.empty() ? "" : ", ") + std::to_string(count) + " " + element_type(type).name + "s";
        options_.notes->push_back(path_ + ": skipped the elements of dimension 0 to 2 other than triangles (" + what + ")");
    }
    // The vertex of node `node` of element `element`.
    const auto element_vertex = [&](std::int64_t node, std::int64_t element) {
        const VertexId v = vertex_of(node);
        if (v < 0) {
            fail(path_, "$Elements", "expected node tags of existing nodes, found " + std::to_string(node) + " in element " + std::to_string(element));
        }
        return v;
    };
    // Triangles, tagged with their physical group (4.1: their surface's first).
    mesh.triangles.corners.resize(triangle_nodes_.size());
    mesh.triangles.tags.resize(triangle_nodes_.size());
    for (std::size_t e = 0; e < triangle_nodes_.size(); ++e) {
        for (int k = 0; k < 3; ++k) mesh.triangles.corners[e][k] = element_vertex(triangle_nodes_[e][k], triangle_tags_[e]);
        std::int64_t group = triangle_physical_[e];
        if (version_ == 41) {
            const auto it = surface_groups_.find(triangle_entity_[e]);
            group = it == surface_groups_.end() || it->second.empty() ? 0 : it->second.front();
        }
        if (group < std::numeric_limits<std::int32_t>::min() || group > std::numeric_limits<std::int32_t>::max()) {
            fail(path_, "$Entities", "expected physical group tags that fit 32 bits, found " + std::to_string(group));
        }
        mesh.triangles.tags[e] = static_cast<std::int32_t>(group);
    }
    for (const auto& [tag, group] : surface_names_) mesh.triangles.names.push_back({tag, group});
    mesh.tets.resize(tet_nodes_.size());
    for (std::size_t e = 0; e < tet_nodes_.size(); ++e) {
        for (int k = 0; k < 4; ++k) mesh.tets[e][k] = element_vertex(tet_nodes_[e][k], tet_tags_[e]);
    }

    // Fields: every vertex (every tet) must have its entry; entries of skipped elements are dropped.
    std::unordered_map<std::int64_t, std::size_t> tet_of_tag;
    if (!element_data_.empty()) {
        tet_of_tag.reserve(tet_tags_.size());
        for (std::size_t e = 0; e < tet_tags_.size(); ++e) tet_of_tag.emplace(tet_tags_[e], e);
    }
    const auto take = [&](std::vector<Data>& all, bool node_data, std::vector<Field>& out) {
        for (Data& d : all) {
            const std::size_t rows = node_data ? mesh.points.size() : mesh.tets.size();
            const auto c = static_cast<std::size_t>(d.components);
            Field f{d.name, d.components, std::vector<double>(rows * c, 0.0)};
            std::vector<char> seen(rows, 0);
            std::size_t filled = 0;
            for (std::size_t i = 0; i < d.tags.size(); ++i) {
                std::int64_t row = -1;
                if (node_data) {
                    row = vertex_of(d.tags[i]);
                    if (row < 0) fail(path_, "$NodeData " + d.name, "expected node tags of existing nodes, found " + std::to_string(d.tags[i]));
                } else {
                    const auto it = tet_of_tag.find(d.tags[i]);
                    if (it == tet_of_tag.end()) continue;  // an element that was skipped
                    row = static_cast<std::int64_t>(it->second);
                }
                filled += seen[static_cast<std::size_t>(row)] == 0;
                seen[static_cast<std::size_t>(row)] = 1;
                std::copy_n(d.values.begin() + static_cast<std::ptrdiff_t>(i * c), c, f.values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(row) * c));
            }
            if (filled != rows) {
                fail(path_, std::string(node_data ? "$NodeData " : "$ElementData ") + d.name,
                     "expected a value for each of the " + std::to_string(rows) + (node_data ? " nodes" : " tetrahedra") + ", found " + std::to_string(filled));
            }
            if (d.steps > 1 && options_.notes) {
                options_.notes->push_back(path_ + ": kept the last of " + std::to_string(d.steps) + " time steps of " + d.name);
            }
            out.push_back(std::move(f));
        }
    };
    // The tets' physical groups in 4.1 are their volume's (the first, if it is in several).
    if (version_ == 41) {
        std::map<std::int64_t, std::size_t> several;  // volume -> its group count
        for (std::size_t e = 0; e < tet_entity_.size(); ++e) {
            const auto it = volume_groups_.find(tet_entity_[e]);
            if (it == volume_groups_.end() || it->second.empty()) continue;
            tet_physical_[e] = it->second.front();
            if (it->second.size() > 1) several.emplace(it->first, it->second.size());
        }
        if (!several.empty() && options_.notes) {
            std::string which;
            for (const auto& [volume, count] : several) which += (which.empty() ? "" : ", ") + std::to_string(volume) + " (" + std::to_string(count) + ")";
            options_.notes->push_back(path_ + ": volumes in several physical groups, their tets keep the first: " + which);
        }
    }
    std::vector<FieldLabel> group_names;
    for (const auto& [tag, group] : volume_names_) group_names.push_back({tag, group});
    add_tag_field(kGmshPhysical, tet_physical_, std::move(group_names), mesh.cell_fields);
    add_tag_field(kGmshGeometrical, tet_entity_, {}, mesh.cell_fields);
    take(node_data_, true, mesh.point_fields);
    take(element_data_, false, mesh.cell_fields);
    check_field_shapes(mesh, path_);
    return mesh;
}

}  // namespace

TetMesh read(const std::string& path, const ReadOptions& options) { return Reader(path, options).read(); }

}  // namespace ptet::gmsh
