#include "tools/fuzz/fuzz_targets.h"

#include "codec/decoder.h"
#include "codec/encoder.h"
#include "common/error.h"
#include "converters/converters.h"
#include "format/archive.h"
#include "mesh/topology.h"
#include "mesh/unit_cube.h"
#include "progressive/progressive.h"
#include "simplify/simplify.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <stdexcept>

namespace ptet::fuzz {

namespace {

namespace fs = std::filesystem;

// The readers take paths: inputs go through one scratch folder per process.
const fs::path& scratch() {
    static const fs::path dir = [] {
        fs::path d = fs::temp_directory_path() / ("ptet-fuzz-" + std::to_string(::getpid()));
        fs::create_directories(d);
        return d;
    }();
    return dir;
}

void write_file(const fs::path& path, const std::uint8_t* data, std::size_t size) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("fuzz: cannot write " + path.string());
}

Bytes read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void read_expecting_errors(const fs::path& path) {
    try {
        (void)read_mesh(path.string());
    } catch (const Error&) {
        // refused with a message: what hostile input must give
    }
}

// The bytes as a file of that name in the scratch folder (its extension picks the reader), read.
void read_as(const char* name, const std::uint8_t* data, std::size_t size) {
    const fs::path path = scratch() / name;
    write_file(path, data, size);
    read_expecting_errors(path);
}

// An input of two files: the first file's bytes, the separator, the second's (the targets that
// read a file with another beside it: TetGen, Medit).
struct TwoFiles {
    std::string first;
    std::optional<std::string> second;  // none without the separator
};

TwoFiles split_at(const std::uint8_t* data, std::size_t size, const std::string& separator) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const std::size_t at = text.find(separator);
    if (at == std::string::npos) return {text, std::nullopt};
    return {text.substr(0, at), text.substr(at + separator.size())};
}

Bytes joined(Bytes first, const std::string& separator, const Bytes& second) {
    first.insert(first.end(), separator.begin(), separator.end());
    first.insert(first.end(), second.begin(), second.end());
    return first;
}

void write_text_file(const fs::path& path, const std::string& text) {
    write_file(path, reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
}

// The mesh and solution file of kMeditSeparator's input, written side by side, then read.
void read_medit_pair(const char* mesh_name, const char* sol_name, const std::uint8_t* data, std::size_t size) {
    const TwoFiles files = split_at(data, size, kMeditSeparator);
    const fs::path sol = scratch() / sol_name;
    std::error_code ec;
    fs::remove(sol, ec);
    if (files.second) write_text_file(sol, *files.second);
    read_as(mesh_name, reinterpret_cast<const std::uint8_t*>(files.first.data()), files.first.size());
}

// A small mesh with a point field (with a jump) and a two-component cell field.
TetMesh small_mesh(int n) {
    TetMesh m = unit_cube_of_tets(n);
    Field p{"p", 1, {}};
    for (const Vec3& x : m.points) p.values.push_back(std::sin(3 * x[0]) + x[1] * x[2] + (x[0] > 0.5 ? 1.0 : 0.0));
    m.point_fields.push_back(std::move(p));
    Field c{"cell", 2, {}};
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        c.values.push_back(static_cast<double>(t));
        c.values.push_back(0.25 * static_cast<double>(t % 7));
    }
    m.cell_fields.push_back(std::move(c));
    return m;
}

Bytes written_as(const TetMesh& mesh, const std::string& name) {
    const fs::path path = scratch() / ("seed-" + name);
    write_mesh(path.string(), mesh);
    return read_file(path);
}

// A hierarchy with its stream layout, the base state, the whole stream as one chunk, and a
// checkpoint at its middle level.
struct Hierarchy {
    Progressive p;
    codec::StreamLayout layout;
    codec::ReplayState start;
    Bytes chunk;
    codec::ReplayState at_checkpoint;  // at the middle level: the state the checkpoint is decoded against
    std::vector<Tet> level0;
    Bytes checkpoint;
    Bytes input_tet_table, input_vertex_table;  // the finest level's input ids
};

Hierarchy make_hierarchy(Placement placement) {
    Hierarchy h;
    TetMesh mesh = small_mesh(4);
    if (placement == Placement::endpoint) mesh.cell_fields.clear();
    SimplifyOptions options;
    options.keep_ratio = 0.1;
    options.placement = placement;
    const SimplifyResult result = simplify(mesh, options);
    h.p = build_progressive(mesh, result.sequence);
    h.layout = codec::lossless_layout(h.p);
    const codec::ChunkEncoder encoder(h.p, h.layout);
    h.start = encoder.initial_state();
    h.level0 = h.start.tets;
    codec::ReplayState whole = h.start;
    h.chunk = encoder.encode(whole, h.p.splits());
    h.at_checkpoint = h.start;
    (void)encoder.encode(h.at_checkpoint, h.p.splits() / 2);
    h.checkpoint = codec::encode_checkpoint(h.at_checkpoint.tets, h.at_checkpoint.vertex_count(),
                                            codec::origins_at(h.level0, h.at_checkpoint, h.p.base_vertices));
    h.input_tet_table = codec::encode_input_id_table(codec::InputIdTable::tets, h.p.input_tet);
    h.input_vertex_table = codec::encode_input_id_table(codec::InputIdTable::vertices, h.p.input_vertex);
    return h;
}

const Hierarchy& hierarchy(std::uint8_t selector) {
    static const Hierarchy endpoint = make_hierarchy(Placement::endpoint);
    static const Hierarchy midpoint = make_hierarchy(Placement::midpoint);
    return selector % 2 == 0 ? endpoint : midpoint;
}

Bytes with_selector(std::uint8_t selector, const Bytes& body) {
    Bytes out(body.size() + 1);
    out[0] = selector;
    std::copy(body.begin(), body.end(), out.begin() + 1);
    return out;
}

// small_mesh(n) with its boundary as tagged triangles, tags 1 to 3 in turn, one of them named.
TetMesh with_tagged_boundary(TetMesh m) {
    std::int32_t next = 0;
    for (const BoundaryFace& f : boundary_faces(m.tets)) {
        m.triangles.corners.push_back(f.corners);
        m.triangles.tags.push_back(1 + next++ % 3);
    }
    m.triangles.names = {{2, "inlet"}};
    return m;
}

// ptet's pair, and ptet's three files of a mesh with tagged triangles.
std::vector<Bytes> tetgen_seeds() {
    const fs::path base = scratch() / "seed-tetgen";
    write_mesh((base.string() + ".node"), small_mesh(2));
    const Bytes pair = joined(read_file(base.string() + ".node"), kTetgenSeparator, read_file(base.string() + ".ele"));
    write_mesh((base.string() + ".node"), with_tagged_boundary(small_mesh(2)));
    const Bytes three = joined(joined(read_file(base.string() + ".node"), kTetgenSeparator, read_file(base.string() + ".ele")),
                               kTetgenSeparator, read_file(base.string() + ".face"));
    return {pair, three};
}

std::vector<Bytes> off_seeds() {
    TetMesh mesh = small_mesh(2);
    mesh.cell_fields.clear();  // OFF has none
    return {written_as(mesh, "mesh.off")};
}

// ptet's VTU, one with a group's name in FieldData, and an ASCII one by hand whose FieldData
// holds a string array (what VTK's reader must not see, vtu_reader.cpp) and a group's name.
std::vector<Bytes> vtu_seeds() {
    TetMesh named = small_mesh(2);
    named.cell_fields.push_back({"gmsh:physical", 1, std::vector<double>(named.tets.size(), 7), {{7, "solid"}}});
    const std::string hand =
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
        "<UnstructuredGrid>\n<FieldData>\n<Array type=\"String\" Name=\"QA\" NumberOfTuples=\"2\" format=\"ascii\">\n"
        "112 116 101 116 0 113 97 0\n</Array>\n<DataArray type=\"Int64\" Name=\"solid\" NumberOfTuples=\"2\" format=\"ascii\">7 3</DataArray>\n"
        "</FieldData>\n<Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n"
        "<CellData><DataArray type=\"Float64\" Name=\"gmsh:physical\" format=\"ascii\">7</DataArray></CellData>\n"
        "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 1</DataArray></Points>\n"
        "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>\n"
        "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>\n"
        "<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray></Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    return {written_as(small_mesh(2), "mesh.vtu"), written_as(named, "named.vtu"), Bytes(hand.begin(), hand.end())};
}

// ptet's binary legacy file, and an ASCII one in the 5.1 layout with every kind of array keyword.
std::vector<Bytes> vtk_legacy_seeds() {
    const std::string ascii =
        "# vtk DataFile Version 5.1\nseed\nASCII\nDATASET UNSTRUCTURED_GRID\nFIELD FieldData 1\nTIME 1 1 double\n0.5\n"
        "POINTS 5 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\nMETADATA\nINFORMATION 0\n\n"
        "CELLS 4 11\nOFFSETS vtktypeint64\n0 4 8 11\nCONNECTIVITY vtktypeint64\n0 1 2 3 1 2 3 4 0 1 2\n"
        "CELL_TYPES 3\n10\n10\n5\n"
        "POINT_DATA 5\nSCALARS p double 2\nLOOKUP_TABLE default\n1 2 3 4 5 6 7 8 9 10\nVECTORS v float\n"
        "1 0 0 0 1 0 0 0 1 1 1 1 0 0 0\nFIELD FieldData 1\nq 1 5 int\n1 2 3 4 5\n"
        "CELL_DATA 3\nSCALARS m int 1\nLOOKUP_TABLE default\n7 8 9\nCOLOR_SCALARS c 1\n0.5 0.25 1\n";
    return {written_as(small_mesh(2), "mesh.vtk"), Bytes(ascii.begin(), ascii.end())};
}

// ptet's binary MSH 2.2, and an ASCII MSH 4.1 with a volume in a named physical group, sparse
// tags and data sections.
std::vector<Bytes> gmsh_seeds() {
    const std::string ascii =
        "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n2\n2 5 \"wall\"\n3 5 \"the volume\"\n$EndPhysicalNames\n"
        "$Entities\n0 0 0 1\n1 0 0 0 1 1 1 1 5 0\n$EndEntities\n"
        "$Nodes\n2 5 1 90\n3 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n2 1 1 2\n40\n90\n0 0 1 0.5 0.5\n1 1 1 0.5 0.5\n$EndNodes\n"
        "$Elements\n2 3 1 9\n3 1 4 2\n1 1 2 3 40\n2 2 3 40 90\n2 1 2 1\n9 1 2 3\n$EndElements\n"
        "$NodeData\n1\n\"p\"\n1\n0\n3\n0\n1\n5\n1 1\n2 2\n3 3\n40 4\n90 5\n$EndNodeData\n"
        "$ElementData\n1\n\"m\"\n1\n0\n3\n0\n3\n2\n1 1 2 3\n2 4 5 6\n$EndElementData\n";
    TetMesh mesh = with_tagged_boundary(small_mesh(2));
    mesh.cell_fields.clear();  // its 2-component field would be split
    return {written_as(mesh, "mesh.msh"), Bytes(ascii.begin(), ascii.end())};
}

// A mesh file and the solution file beside it as one input, joined by kMeditSeparator.
Bytes medit_pair(const TetMesh& mesh, const std::string& mesh_name, const std::string& sol_name) {
    Bytes written = written_as(mesh, mesh_name);
    return joined(std::move(written), kMeditSeparator, read_file(scratch() / ("seed-" + sol_name)));
}

// ptet's files with references and fields, and one by hand with comments, skipped keywords and
// quadratic tets.
std::vector<Bytes> medit_seeds() {
    TetMesh mesh = with_tagged_boundary(small_mesh(2));
    mesh.cell_fields.push_back({"medit:ref", 1, std::vector<double>(mesh.tets.size(), 3)});
    const std::string hand =
        "MeshVersionFormatted 1\n# by hand\nDimension\n3\nVertices\n5\n0 0 0 1\n1 0 0 1\n0 1 0 2\n0 0 1 2\n1 1 1 0\n"
        "Corners\n1\n1\nTriangles\n1\n1 2 3 4\nTetrahedra\n1\n1 2 3 4 0\nTetrahedraP2\n1\n2 3 4 5 1 1 1 1 1 1 9\n"
        "Comments\n1\n ptet point fields: a:1 b:3\nEnd\n" + std::string(kMeditSeparator) +
        "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n5\n2 1 2\n" + std::string(5 * 8, '1') + "\nSolAtTriangles\n1\n1 1\n4\nEnd\n";
    return {medit_pair(mesh, "mesh.mesh", "mesh.sol"), Bytes(hand.begin(), hand.end())};
}

std::vector<Bytes> meshb_seeds() {
    TetMesh mesh = with_tagged_boundary(small_mesh(2));
    mesh.point_fields.push_back({"medit:ref", 1, std::vector<double>(mesh.points.size(), -2)});
    return {medit_pair(mesh, "mesh.meshb", "mesh.solb")};
}

std::vector<Bytes> chunk_seeds() { return {with_selector(0, hierarchy(0).chunk), with_selector(1, hierarchy(1).chunk)}; }

std::vector<Bytes> checkpoint_seeds() {
    return {with_selector(0, hierarchy(0).checkpoint), with_selector(1, hierarchy(1).checkpoint)};
}

std::vector<Bytes> input_id_table_seeds() {
    return {with_selector(0, hierarchy(0).input_tet_table), with_selector(1, hierarchy(1).input_tet_table),
            with_selector(2, hierarchy(2).input_vertex_table), with_selector(3, hierarchy(3).input_vertex_table)};
}

// Small archives of every kind a reader meets: endpoint placement, midpoint with a cell field,
// regions with tagged triangles and the finest level stored, and values quantized.
std::vector<Bytes> archive_seeds() {
    std::vector<Bytes> out;
    const auto archive_of = [&](const TetMesh& mesh, Placement placement, bool fast_levels, int quantize_bits = 0) {
        SimplifyOptions options;
        options.keep_ratio = 0.1;
        options.placement = placement;
        const SimplifyResult result = simplify(mesh, options);
        ArchiveOptions archive;
        archive.splits_per_chunk = 64;  // several chunks, and a checkpoint between them
        archive.checkpoint_fractions = {0.3};
        if (fast_levels) archive.finest_checkpoint = true;
        archive.quantize_bits = quantize_bits;
        const fs::path path = scratch() / "seed.ptet.h5";
        const auto vertices = static_cast<VertexId>(mesh.points.size());
        write_archive(path.string(), build_progressive(mesh, batch_collapses(result.sequence, vertices)), archive);  // as ptet simplify
        out.push_back(read_file(path));
    };
    TetMesh plain = small_mesh(4);
    plain.cell_fields.clear();
    archive_of(plain, Placement::endpoint, false);
    archive_of(small_mesh(4), Placement::midpoint, false);
    TetMesh regions = with_tagged_boundary(small_mesh(4));
    Field region{"gmsh:physical", 1, {}, {{1, "left"}}};
    for (const Tet& t : regions.tets) region.values.push_back(regions.points[t[0]][0] < 0.5 ? 1 : 2);
    regions.cell_fields.push_back(std::move(region));
    archive_of(regions, Placement::endpoint, true);
    archive_of(small_mesh(4), Placement::endpoint, false, 16);
    return out;
}

}  // namespace

void read_tetgen(const std::uint8_t* data, std::size_t size) {
    const TwoFiles files = split_at(data, size, kTetgenSeparator);
    const std::string rest = files.second.value_or("");
    const TwoFiles ele_face = split_at(reinterpret_cast<const std::uint8_t*>(rest.data()), rest.size(), kTetgenSeparator);
    const fs::path base = scratch() / "in";
    write_text_file(base.string() + ".node", files.first);
    write_text_file(base.string() + ".ele", ele_face.first);
    std::error_code ec;
    fs::remove(base.string() + ".face", ec);
    if (ele_face.second) write_text_file(base.string() + ".face", *ele_face.second);
    read_expecting_errors(base.string() + ".node");
}

void read_off(const std::uint8_t* data, std::size_t size) { read_as("in.off", data, size); }

void read_vtk_legacy(const std::uint8_t* data, std::size_t size) { read_as("in.vtk", data, size); }

void read_gmsh(const std::uint8_t* data, std::size_t size) { read_as("in.msh", data, size); }

void read_medit(const std::uint8_t* data, std::size_t size) { read_medit_pair("in.mesh", "in.sol", data, size); }

void read_meshb(const std::uint8_t* data, std::size_t size) { read_medit_pair("in.meshb", "in.solb", data, size); }

void read_vtu(const std::uint8_t* data, std::size_t size) { read_as("in.vtu", data, size); }

void decode_vsplit_chunk(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return;
    const Hierarchy& h = hierarchy(data[0]);
    codec::ReplayState state = h.start;
    try {
        codec::decode_chunk(data + 1, size - 1, h.layout, codec::whole_stream_expect(h.p), state, h.p.splits(), "fuzz chunk");
    } catch (const Error&) {
    }
    // Its vertex residuals alone, as a cut decodes them on either thread.
    try {
        (void)codec::decode_vertex_residuals(data + 1, size - 1, h.layout, codec::whole_stream_expect(h.p), h.p.splits(), "fuzz chunk");
    } catch (const Error&) {
    }
    // Its heads, then its split vertices' input ids, as a level's tagged triangles take them.
    try {
        std::vector<VertexId> parent, input_vertex = h.start.input_vertex;
        std::vector<std::uint32_t> created;
        const codec::ChunkExpect expect = codec::whole_stream_expect(h.p);
        codec::decode_heads(data + 1, size - 1, expect, parent, created, static_cast<std::uint64_t>(h.start.tet_count()),
                            h.p.base_vertices, "fuzz chunk");
        codec::FreeIds free;
        codec::decode_vertex_order(data + 1, size - 1, expect, parent.data(), input_vertex, free, h.p.base_vertices, "fuzz chunk");
    } catch (const Error&) {
    }
}

void decode_checkpoint(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return;
    const Hierarchy& h = hierarchy(data[0]);
    const codec::CheckpointOrigins origins = codec::origins_at(h.level0, h.at_checkpoint, h.p.base_vertices);
    try {
        (void)codec::decode_checkpoint(data + 1, size - 1, static_cast<std::uint64_t>(h.at_checkpoint.tet_count()),
                                       h.at_checkpoint.vertex_count(), origins, "fuzz checkpoint");
    } catch (const Error&) {
    }
}

void decode_input_id_table(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return;
    const Hierarchy& h = hierarchy(data[0]);
    const bool tets = (data[0] & 2) == 0;
    try {
        (void)codec::decode_input_id_table(tets ? codec::InputIdTable::tets : codec::InputIdTable::vertices, data + 1, size - 1,
                                           tets ? h.p.mesh.tets.size() : h.p.mesh.points.size(), "fuzz input id table");
    } catch (const Error&) {
    }
}

void read_archive(const std::uint8_t* data, std::size_t size) {
    const fs::path path = scratch() / "in.ptet.h5";
    write_file(path, data, size);
    try {
        const Archive archive = open_archive(path.string());
        (void)archive.summary();
        const std::size_t finest = archive.finest_level();
        // Levels as ptet extract chooses them (by tets, ratio and field error), then decoded.
        (void)archive.level_info(finest / 2);
        (void)archive.level_with_tets(archive.level_info(finest / 5).tets);
        (void)archive.level_for_ratio(0.5);
        (void)archive.level_for_field_error(0.01);
        archive.extract_levels({0, finest / 3, finest / 2, finest}, [](std::size_t, TetMesh) {});
        (void)archive.extract(finest / 4);
        (void)archive.extract_renumbered(finest);
        (void)archive.verify();
    } catch (const Error&) {
    }
}

const std::vector<Target>& targets() {
    static const std::vector<Target> all = {
        {"tetgen", read_tetgen, tetgen_seeds},
        {"off", read_off, off_seeds},
        {"vtu", read_vtu, vtu_seeds},
        {"vtk", read_vtk_legacy, vtk_legacy_seeds},
        {"gmsh", read_gmsh, gmsh_seeds},
        {"medit", read_medit, medit_seeds},
        {"meshb", read_meshb, meshb_seeds},
        {"vsplit_chunk", decode_vsplit_chunk, chunk_seeds},
        {"checkpoint", decode_checkpoint, checkpoint_seeds},
        {"input_id_table", decode_input_id_table, input_id_table_seeds},
        {"archive", read_archive, archive_seeds},
    };
    return all;
}

const Target& target(const std::string& name) {
    for (const Target& t : targets())
        if (t.name == name) return t;
    throw std::invalid_argument("no fuzz target named " + name);
}

}  // namespace ptet::fuzz
