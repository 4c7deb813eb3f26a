// Reading a ptet archive (format versions 1.0 to 6.0, spec/FORMAT.md): open, level queries, extraction
// by replay from the nearest checkpoint below or cut from one above, verification and the summary.
#include "codec/decoder.h"
#include "common/error.h"
#include "common/huge_pages.h"
#include "common/reused_thread.h"
#include "format/archive.h"
#include "format/h5.h"
#include "format/layout.h"
#include "mesh/level_triangles.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstring>
#include <functional>
#include <future>
#include <iterator>
#include <memory>
#include <optional>
#include <system_error>
#include <thread>
#include <sys/stat.h>

namespace ptet {

using namespace archive_layout;
using codec::ReplayState;

namespace {

// /ptet/*_fields/<i>/labels: one string attribute a named value, the value in decimal as its
// name (spec/FORMAT.md 3). Returned by increasing value.
template <class Bad>
std::vector<FieldLabel> read_labels(const h5::Group& g, int components, const Bad& bad) {
    if (components != 1) bad("expected value names only on a field of one component, found " + std::to_string(components));
    std::vector<FieldLabel> labels;
    for (const std::string& key : g.attribute_names()) {
        // Decimal as std::to_string writes it: no sign but '-', no leading zeros, nothing after.
        std::int32_t value = 0;
        const auto [end, error] = std::from_chars(key.data(), key.data() + key.size(), value);
        if (error != std::errc() || end != key.data() + key.size() || std::to_string(value) != key) {
            bad("expected attributes named by whole numbers that fit an int32, found '" + key + "'");
        }
        labels.push_back({value, g.string_attribute(key)});
    }
    std::sort(labels.begin(), labels.end(), [](const FieldLabel& x, const FieldLabel& y) { return x.value < y.value; });
    return labels;
}

}  // namespace

struct Archive::Impl {
    h5::File file;
    // Opened once: every read goes through them (HDF5 opens cost microseconds each).
    std::optional<h5::Group> top_group;       // /ptet
    std::optional<h5::Dataset> vsplit_bytes;  // /ptet/vsplits/bytes
    std::string path;
    int major = 0, minor = 0;
    std::int64_t input_vertices = 0, input_tets = 0, base_vertices = 0, base_tets = 0, splits = 0;
    std::int64_t splits_per_chunk = 1, preview_level = 0;
    int quantize_bits = 0;
    codec::StreamLayout layout;
    std::vector<FieldShape> point_fields, cell_fields;
    mutable std::vector<double> vertex_bounds;  // read on first use (summary, verify)
    const std::vector<double>& load_vertex_bounds() const;
    std::vector<std::int64_t> chunks;  // the chunk table, kChunkColumns per row
    std::vector<std::int64_t> checkpoint_levels;  // the finest level last if it is stored (formats 5.1, 6)
    std::size_t finest_index = static_cast<std::size_t>(-1);  // its index there, if so
    // The level index, read on first use: the tet counts alone (all that choosing a level by
    // tets and replaying need), or with the errors.
    mutable bool level_tets_loaded = false, levels_loaded = false;
    mutable std::vector<std::int64_t> level_tets;
    mutable std::vector<float> volume_change, field_error;

    explicit Impl(h5::File f) : file(std::move(f)) {}

    const h5::Group& top() const { return *top_group; }
    [[noreturn]] void bad(const std::string& place, const std::string& what) const { fail(path, place, what); }
    std::size_t chunk_count() const { return chunks.size() / kChunkColumns; }
    std::int64_t chunk(std::size_t c, ChunkColumn col) const { return chunks[c * kChunkColumns + col]; }

    void load_level_tets() const;
    void load_levels() const;
    // The tet counts of the block of levels holding `level`: one HDF5 chunk of /ptet/levels/tets
    // (the writer's: 512 levels), read alone, so that choosing and extracting a level reads the
    // level index near it only. The last block is kept (choosing a level, then extracting it,
    // ask for the same block); the reference holds until the next call. `first`: its first level.
    const std::vector<std::int64_t>& level_tets_block(std::size_t level, std::size_t& first) const;
    mutable std::optional<h5::Dataset> level_tets_set;
    mutable std::uint64_t block_levels = 0;
    mutable std::size_t block_first = static_cast<std::size_t>(-1);
    mutable std::vector<std::int64_t> block_tets;
    std::int64_t tets_at(std::size_t level) const;
    // The first level of chunk c with at least `tets` tets, the chunk's first having fewer and its
    // last at least as many.
    std::size_t first_level_with_tets(std::size_t c, std::int64_t tets) const;
    // The base: values, tets, input vertex ids (unless !vertex_ids) and input tet ids (input_order).
    ReplayState base_state(bool input_order, bool vertex_ids = true) const;
    // Chunk c's bytes, checksum checked, into `bytes` (its storage reused from chunk to chunk).
    void chunk_bytes(std::size_t c, std::vector<std::uint8_t>& bytes) const;
    codec::ChunkExpect expect(std::size_t c) const;  // what chunk c must hold, from the chunk table
    std::string chunk_place(std::size_t c) const;    // chunk c, for messages
    void run_to(ReplayState& state, std::size_t level) const;
    LevelRoute route_to(std::size_t level) const;
    LevelRoute replay_route(std::size_t level) const;  // from below only
    // Level `level` by its route. With `carry_on` set, a replay's state is made so that it can
    // replay on (input vertex ids kept, room made up to `room_level`), and *carry_on tells
    // whether the result is such a replay (else it is a cut or a stored level).
    ReplayState state_at(std::size_t level, bool* carry_on = nullptr, std::size_t room_level = 0) const;
    // Level `level` cut from checkpoint i at or above it (LevelRoute::cut; at it: the start of a
    // replay, which needs the input vertex ids too). Room is made up to `room_level`.
    ReplayState cut_state(std::size_t level, std::size_t i, bool vertex_ids, std::size_t room_level) const;
    // Checkpoint i's bytes, checksum checked, and the tets it holds (those before its level's chunk).
    std::vector<std::uint8_t> checkpoint_bytes(std::size_t i) const;
    std::int64_t checkpoint_tet_count(std::size_t i) const;
    std::string checkpoint_name(std::size_t i) const {
        return i == finest_index ? "/ptet/checkpoints/finest" : "/ptet/checkpoints/tets_" + std::to_string(i);
    }
    bool finest_stored() const { return finest_index < checkpoint_levels.size(); }
    // The checkpoints /ptet/checkpoints/levels lists (the finest one, if stored, is not among them).
    std::size_t listed_checkpoints() const { return checkpoint_levels.size() - (finest_stored() ? 1 : 0); }
    // The replay from the base to the finest level, with the input order but for format 6's tet
    // table; `at_checkpoint` (if set) is called at every checkpoint on the way with the base tets
    // and the replay at its level. progressive_from makes the hierarchy of it (format 6: the tet
    // order from the table).
    // `at_level` (if set) is called likewise at each of `levels` (increasing, below the finest).
    using CheckpointCheck = std::function<void(std::size_t, const std::vector<Tet>&, const ReplayState&)>;
    using LevelVisit = std::function<void(const ReplayState&)>;
    ReplayState replay_from_base(const CheckpointCheck& at_checkpoint, const std::vector<std::size_t>& levels = {},
                                 const LevelVisit& at_level = {}) const;
    Progressive progressive_from(ReplayState s) const;
    // Format 6: sections 4 and 5 are empty, the input's tet and vertex order are
    // /ptet/checkpoints/input_tets and input_vertices alone.
    bool order_in_tables() const { return major >= 6; }
    // Format 6: the first entries of the input vertex table, as many as a replay to its level
    // needs, read (on this thread, before a replay's second thread starts) when a replay needs
    // input vertex ids; expect() then hands them to the decoder.
    mutable std::optional<std::vector<std::int32_t>> vertex_table;
    void load_vertex_table(std::size_t entries) const {
        if (order_in_tables() && (!vertex_table || vertex_table->size() < entries)) {
            vertex_table = input_id_table(codec::InputIdTable::vertices, entries);
        }
    }
    // An input id table of /ptet/checkpoints (input_tets or input_vertices), its CRC-32 checked:
    // all of it, a permutation, or its first `entries` ids (each in range).
    std::vector<std::int32_t> input_id_table(codec::InputIdTable kind, std::size_t entries = static_cast<std::size_t>(-1)) const;
    // The finest level from its checkpoint and the input id tables, in the archive's order with
    // the input ids: what restore_input takes.
    Progressive finest_from_checkpoint() const;
    // /ptet/triangles (formats 6.2, 5.3 and later), the input's tagged triangles (none without
    // it), which the finest level in the input's order carries; its ids checked against the
    // input's. Read on first use: a level's triangles and the finest level's both take them.
    mutable std::optional<TaggedTriangles> input_triangles_read;
    const TaggedTriangles& input_triangles() const;
    // Every vertex's input id from section 5 of every chunk (formats 5.3 and later), decoded on
    // first use for the tagged triangles of levels above the last stored corners; the heads
    // decoded on the way become known_parents.
    mutable std::optional<std::vector<VertexId>> chunk_input_vertex;
    const std::vector<VertexId>& input_vertex_from_chunks() const;
    // Level `level`'s tagged triangles, its tets given: none without /ptet/triangles.
    TaggedTriangles level_triangles(std::size_t level, const std::vector<Tet>& tets) const;
    // The distinct corners of the input's triangles, in the order they first appear, found on
    // first use.
    mutable std::optional<archive_layout::TriangleCorners> triangle_corners_found;
    const archive_layout::TriangleCorners& triangle_corners() const;
    // The vertex of each of those corners at a checkpoint's level or the finest (formats 6.3,
    // 5.4; spec/FORMAT.md 3.4), checked, or nothing if the archive has none: checkpoint i's for
    // i < listed_checkpoints(), the finest level's (format 5.4: the archive ids) for i equal to it.
    std::string corners_name(std::size_t i) const;
    std::size_t corners_level(std::size_t i) const;
    std::optional<std::vector<VertexId>> stored_corner_vertices(std::size_t i) const;
    // The archive id of each of those corners, from every vertex's input id (`where` names
    // their source when they are no permutation).
    std::vector<VertexId> corner_archive_ids(const std::vector<VertexId>& input_vertex, const std::string& where) const;
    bool triangle_corners_expected() const {
        return top().exists("triangles") && ((major == 6 && minor >= 3) || (major == 5 && minor >= 4));
    }
    // The parents of the first splits, as far as a cut or parents_to last decoded them.
    mutable std::vector<VertexId> known_parents;
    const std::vector<VertexId>& parents_to(std::size_t splits) const;
    // /ptet/checkpoints/finest_crc32, read on first use: the finest checkpoint and both tables
    // are checked against it, often in one extraction.
    mutable std::vector<std::int64_t> finest_crc;
    const std::vector<std::int64_t>& load_finest_crc() const;
    // The index of the checkpoint at level L, or checkpoint_levels.size() if there is none.
    std::size_t checkpoint_at(std::size_t L) const {
        return static_cast<std::size_t>(std::find(checkpoint_levels.begin(), checkpoint_levels.end(), static_cast<std::int64_t>(L)) -
                                        checkpoint_levels.begin());
    }
    // Room for everything a replay up to `level` adds, allocated once instead of grown chunk by chunk.
    void reserve_to(ReplayState& state, std::size_t level) const;
    // `level0`: the base tets at level 0; `state`: a replay at least at the checkpoint's level.
    std::vector<Tet> checkpoint_tets(std::size_t i, const std::vector<Tet>& level0, const ReplayState& state) const;
};

namespace {

std::vector<std::int64_t> widen(const std::vector<std::int32_t>& v) { return {v.begin(), v.end()}; }

// The finest level stored in /ptet/checkpoints (formats 5.1 and 6): the three datasets
// finest_crc32 covers, in its order, then finest_crc32; all four or none.
constexpr const char* kFinestDatasetNames[] = {"finest", "input_tets", "input_vertices", "finest_crc32"};
constexpr std::uint64_t kFinestDatasets = 3;

// A stored CRC-32 (a non-negative i64 below 2^32) that matches the bytes.
bool crc_matches(const std::vector<std::uint8_t>& bytes, std::int64_t stored) {
    return stored >= 0 && stored <= 0xFFFFFFFFll && crc32_of(bytes.data(), bytes.size()) == static_cast<std::uint32_t>(stored);
}

// Input ids must be a permutation, or restoring the input order would be wrong.
template <class Id>
void check_permutation(const std::vector<Id>& ids, const std::string& file, const char* what) {
    std::vector<char> seen(ids.size(), 0);
    for (const Id x : ids) {
        if (x < 0 || static_cast<std::size_t>(x) >= ids.size() || seen[static_cast<std::size_t>(x)]) {
            fail(file, what, "input ids are not a permutation (id " + std::to_string(x) + " repeats or is out of range)");
        }
        seen[static_cast<std::size_t>(x)] = 1;
    }
}

template <class T>
std::vector<T> read_checked(const h5::Group& g, const std::string& name, std::uint64_t rows, std::uint64_t width,
                            const std::string& file) {
    const h5::Dataset d = g.open_dataset(name);
    const auto s = d.shape();
    const bool ok = width == 0 ? (s.size() == 1 && s[0] == rows) : (s.size() == 2 && s[0] == rows && s[1] == width);
    if (!ok) {
        std::string found;
        for (auto x : s) found += (found.empty() ? "" : " x ") + std::to_string(x);
        fail(file, d.path(), "expected " + std::to_string(rows) + (width ? " x " + std::to_string(width) : "") +
                                 " elements, found " + (found.empty() ? "a scalar" : found));
    }
    return d.read<T>();
}

std::int64_t scalar_int(const h5::Group& g, const std::string& name) {
    const auto v = g.attribute<std::int64_t>(name);
    if (v.size() != 1) fail(g.file(), g.path() + "@" + name, "expected one value, found " + std::to_string(v.size()));
    return v[0];
}

}  // namespace

const std::vector<std::int64_t>& Archive::Impl::load_finest_crc() const {
    if (finest_crc.empty()) finest_crc = read_checked<std::int64_t>(top().open_group("checkpoints"), "finest_crc32", kFinestDatasets, 0, path);
    return finest_crc;
}

const std::vector<double>& Archive::Impl::load_vertex_bounds() const {
    if (vertex_bounds.empty()) {
        vertex_bounds = read_checked<double>(top().open_group("columns"), "vertex_error_bound", layout.vertex_columns.size(), 0, path);
    }
    return vertex_bounds;
}

Archive::Archive() = default;
Archive::Archive(Archive&&) noexcept = default;
Archive::~Archive() = default;

Archive open_archive(const std::string& path) { return Archive::open(path); }

bool is_archive_path(const std::string& path) {
    const auto ends = [&](const std::string& s) { return path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0; };
    return ends(".ptet.h5") || ends(".h5") || ends(".hdf5");
}

Archive Archive::open(const std::string& path) {
    require_regular_file(path);
    Archive a;
    a.path_ = path;
    a.impl_ = std::make_unique<Impl>(h5::File::open_read(path));
    Impl& m = *a.impl_;
    m.path = path;
    const h5::Group root = m.file.root();
    if (!root.exists("ptet")) m.bad("/ptet", "expected a ptet archive (group /ptet), found none");
    m.top_group.emplace(root.open_group("ptet"));
    const h5::Group& top = *m.top_group;
    const auto version = top.attribute<std::int32_t>("format_version");
    if (version.size() != 2) m.bad("/ptet@format_version", "expected two integers (major, minor)");
    m.major = version[0];
    m.minor = version[1];
    if (m.major < kFirstArchiveFormatMajor || m.major > kArchiveFormatMajor) {
        m.bad("/ptet@format_version", "archive format version " + std::to_string(m.major) + "." + std::to_string(m.minor) +
                                          "; this reader reads versions " + std::to_string(kFirstArchiveFormatMajor) +
                                          ".x to " + std::to_string(kArchiveFormatMajor) + ".x only");
    }
    m.input_vertices = scalar_int(top, "input_vertices");
    m.input_tets = scalar_int(top, "input_tets");
    m.base_vertices = scalar_int(top, "base_vertices");
    m.base_tets = scalar_int(top, "base_tets");
    m.splits = scalar_int(top, "splits");
    m.splits_per_chunk = scalar_int(top, "splits_per_chunk");
    m.preview_level = scalar_int(top, "preview_level");
    const auto qb = top.attribute<std::int32_t>("quantize_bits");
    m.quantize_bits = qb.empty() ? 0 : qb[0];
    if (m.input_vertices < 0 || m.input_vertices > kMaxElements || m.input_tets < 0 || m.input_tets > kMaxElements ||
        m.base_vertices < 0 || m.base_vertices > m.input_vertices || m.base_tets < 0 || m.base_tets > m.input_tets ||
        m.splits != m.input_vertices - m.base_vertices || m.splits_per_chunk < 1 || m.preview_level < 0 ||
        m.preview_level > m.splits) {
        m.bad("/ptet", "inconsistent counts in the attributes");
    }
    const std::string placement = top.string_attribute("placement");
    if (const auto named = placement_named(placement)) {
        m.layout.placement = *named;
    } else {
        m.bad("/ptet@placement", "expected endpoint, midpoint, fitted or quadric, found '" + placement + "'");
    }
    m.layout.base_vertices = static_cast<VertexId>(m.base_vertices);
    const auto read_fields = [&](const std::string& name, std::vector<FieldShape>& out) {
        const h5::Group g = top.open_group(name);
        const std::size_t n = g.member_names().size();
        for (std::size_t i = 0; i < n; ++i) {
            const h5::Group f = g.open_group(std::to_string(i));
            FieldShape s{f.string_attribute("name"), 0};
            const auto comps = f.attribute<std::int32_t>("components");
            if (comps.size() != 1 || comps[0] < 1 || comps[0] > kMaxFieldComponents) {
                m.bad(f.path(), "expected 1 to 9 components");
            }
            s.components = comps[0];
            if (f.exists("labels")) s.labels = read_labels(f.open_group("labels"), s.components, [&](const std::string& what) { m.bad(f.path() + "/labels", what); });
            out.push_back(s);
        }
    };
    read_fields("point_fields", m.point_fields);
    read_fields("cell_fields", m.cell_fields);
    std::size_t W = 3, Wc = 0;
    for (const auto& f : m.point_fields) W += static_cast<std::size_t>(f.components);
    for (const auto& f : m.cell_fields) Wc += static_cast<std::size_t>(f.components);
    const h5::Group cols = top.open_group("columns");
    // Only what decoding needs: no column, nothing to read; lossless columns, their codings
    // alone (origin and step are a quantized column's; the error bounds are read on first use).
    const auto read_columns = [&](const std::string& prefix, std::size_t width, std::vector<codec::ColumnCoding>& out) {
        if (width == 0) return;
        const auto coding = read_checked<std::uint8_t>(cols, prefix + "_coding", width, 0, path);
        const bool quantized = std::any_of(coding.begin(), coding.end(), [](std::uint8_t c) { return c != 0; });
        std::vector<double> origin(width, 0.0), step(width, 0.0);
        if (quantized) {
            origin = read_checked<double>(cols, prefix + "_origin", width, 0, path);
            step = read_checked<double>(cols, prefix + "_step", width, 0, path);
        }
        for (std::size_t c = 0; c < width; ++c) {
            codec::ColumnCoding col;
            if (coding[c] == static_cast<std::uint8_t>(codec::ValueCoding::quantized)) {
                if (!std::isfinite(origin[c]) || !(step[c] > 0) || !std::isfinite(step[c])) {
                    m.bad(cols.path() + "/" + prefix + "_step", "expected a positive finite step");
                }
                col.coding = codec::ValueCoding::quantized;
                col.origin = origin[c];
                col.step = step[c];
            } else if (coding[c] != 0) {
                m.bad(cols.path() + "/" + prefix + "_coding", "unknown value coding " + std::to_string(coding[c]));
            }
            out.push_back(col);
        }
    };
    read_columns("vertex", W, m.layout.vertex_columns);
    read_columns("cell", Wc, m.layout.cell_columns);

    // The chunk table must tile the splits, the re-created tets and the byte stream.
    const h5::Group vs = top.open_group("vsplits");
    const auto S = static_cast<std::uint64_t>(m.splits_per_chunk);
    const std::uint64_t nchunks = (static_cast<std::uint64_t>(m.splits) + S - 1) / S;
    m.chunks = read_checked<std::int64_t>(vs, "chunks", nchunks, kChunkColumns, path);
    m.vsplit_bytes.emplace(vs.open_dataset("bytes"));
    const auto stream_shape = m.vsplit_bytes->shape();
    if (stream_shape.size() != 1) m.bad("/ptet/vsplits/bytes", "expected a byte array");
    std::int64_t offset = 0, split = 0, tet = m.base_tets;
    for (std::size_t c = 0; c < nchunks; ++c) {
        const std::string place = "/ptet/vsplits/chunks row " + std::to_string(c);
        if (m.chunk(c, kByteOffset) != offset || m.chunk(c, kByteSize) < 0 || m.chunk(c, kFirstSplit) != split ||
            m.chunk(c, kSplits) != std::min<std::int64_t>(m.splits_per_chunk, m.splits - split) ||
            m.chunk(c, kFirstTet) != tet || m.chunk(c, kTets) < 0 || m.chunk(c, kCrc32) < 0 ||
            m.chunk(c, kCrc32) > 0xFFFFFFFFll) {
            m.bad(place, "chunk does not continue where the previous one ended");
        }
        offset += m.chunk(c, kByteSize);
        split += m.chunk(c, kSplits);
        tet += m.chunk(c, kTets);
        if (offset > static_cast<std::int64_t>(stream_shape[0]) || tet > m.input_tets) m.bad(place, "chunk outside the stream");
    }
    if (split != m.splits || tet != m.input_tets || offset != static_cast<std::int64_t>(stream_shape[0])) {
        m.bad("/ptet/vsplits/chunks", "chunks do not cover the splits, tets and bytes exactly");
    }
    const h5::Group cp = top.open_group("checkpoints");
    m.checkpoint_levels = cp.open_dataset("levels").read<std::int64_t>();
    for (std::size_t i = 0; i < m.checkpoint_levels.size(); ++i) {
        const std::int64_t L = m.checkpoint_levels[i];
        if (L <= 0 || L >= m.splits || L % m.splits_per_chunk != 0 || (i > 0 && L <= m.checkpoint_levels[i - 1])) {
            m.bad("/ptet/checkpoints/levels", "checkpoint level " + std::to_string(L) + " is not a chunk boundary in order");
        }
    }
    // Formats 5.1 and 6: the finest level as a checkpoint, with the input id tables. Without all
    // four datasets it is not used (verify says so), and the finest level is replayed (format 6:
    // in the input's tet order only with input_tets).
    const auto stored = [&](const char* name) { return cp.exists(name); };
    if (m.splits > 0 && std::all_of(std::begin(kFinestDatasetNames), std::end(kFinestDatasetNames), stored)) {
        m.finest_index = m.checkpoint_levels.size();
        m.checkpoint_levels.push_back(m.splits);
    }
    a.splits_ = m.splits;
    return a;
}

void Archive::Impl::load_level_tets() const {
    if (level_tets_loaded) return;
    const h5::Group lv = top().open_group("levels");
    const auto L = static_cast<std::uint64_t>(splits + 1);
    level_tets = read_checked<std::int64_t>(lv, "tets", L, 0, path);
    for (std::size_t k = 0; k < L; ++k) {
        if ((k == 0 && level_tets[0] != base_tets) || (k > 0 && level_tets[k] < level_tets[k - 1]) ||
            level_tets[k] > input_tets) {
            fail(path, "/ptet/levels/tets", "tet counts must grow from the base to the input");
        }
    }
    level_tets_loaded = true;
}

const std::vector<std::int64_t>& Archive::Impl::level_tets_block(std::size_t level, std::size_t& first) const {
    const auto L = static_cast<std::uint64_t>(splits + 1);
    if (!level_tets_set) {
        level_tets_set.emplace(top().open_group("levels").open_dataset("tets"));
        const auto shape = level_tets_set->shape();
        if (shape.size() != 1 || shape[0] != L) fail(path, "/ptet/levels/tets", "expected " + std::to_string(L) + " tet counts");
        // Whole HDF5 chunks are decoded anyway; a contiguous index is read a vsplit chunk at a time.
        const std::uint64_t rows = level_tets_set->chunk_rows();
        block_levels = rows > 0 && rows <= (std::uint64_t(1) << 20) ? rows : static_cast<std::uint64_t>(splits_per_chunk);
    }
    first = static_cast<std::size_t>(level / block_levels * block_levels);
    if (first == block_first) return block_tets;
    const std::uint64_t count = std::min<std::uint64_t>(block_levels, L - first);
    auto tets = level_tets_set->read_rows<std::int64_t>(first, count);
    // The whole index's rule, within the block: counts grow, and each lies within its chunk's
    // tets as the chunk table has them (a chunk's first level: exactly its first tet).
    const auto S = static_cast<std::size_t>(splits_per_chunk);
    for (std::size_t i = 0; i < tets.size(); ++i) {
        const std::size_t k = first + i;
        bool ok = i == 0 || tets[i] >= tets[i - 1];
        if (k == static_cast<std::size_t>(splits)) {
            ok = ok && tets[i] == input_tets;
        } else {
            const std::int64_t lo = chunk(k / S, kFirstTet), hi = lo + chunk(k / S, kTets);
            ok = ok && tets[i] >= lo && tets[i] <= hi && (k % S != 0 || tets[i] == lo);
        }
        if (!ok) fail(path, "/ptet/levels/tets", "tet counts must grow from the base to the input (level " + std::to_string(k) + ")");
    }
    block_tets = std::move(tets);
    block_first = first;
    return block_tets;
}

std::int64_t Archive::Impl::tets_at(std::size_t level) const {
    if (level == static_cast<std::size_t>(splits)) return input_tets;
    const std::size_t c = level / static_cast<std::size_t>(splits_per_chunk);
    // A chunk's first level (the base among them) is in the chunk table.
    if (level % static_cast<std::size_t>(splits_per_chunk) == 0 && c < chunk_count()) return chunk(c, kFirstTet);
    if (level_tets_loaded) return level_tets[level];
    std::size_t first = 0;
    const auto& block = level_tets_block(level, first);
    return block[level - first];
}

std::size_t Archive::Impl::first_level_with_tets(std::size_t c, std::int64_t tets) const {
    // The answer lies in (lo, hi]. Each block read is guessed by interpolation (counts grow about
    // evenly within a chunk) and rules itself out or holds the answer: a block or two, not all
    // of the chunk's.
    auto lo = static_cast<std::size_t>(chunk(c, kFirstSplit));
    std::size_t hi = lo + static_cast<std::size_t>(chunk(c, kSplits));
    std::int64_t lo_tets = chunk(c, kFirstTet), hi_tets = lo_tets + chunk(c, kTets);
    if (level_tets_loaded) {
        const auto from = level_tets.begin() + static_cast<std::ptrdiff_t>(lo + 1);
        return lo + 1 + static_cast<std::size_t>(std::lower_bound(from, level_tets.begin() + static_cast<std::ptrdiff_t>(hi), tets) - from);
    }
    while (hi - lo > 1) {
        const double f = static_cast<double>(tets - lo_tets) / static_cast<double>(hi_tets - lo_tets);
        const auto step = static_cast<std::size_t>(std::llround(f * static_cast<double>(hi - lo)));
        const std::size_t guess = lo + std::min(std::max<std::size_t>(step, 1), hi - lo - 1);
        std::size_t first = 0;
        const auto& block = level_tets_block(guess, first);
        // The block's levels within (lo, hi), in order: [begin, end) of the block's rows.
        const std::size_t begin = std::max(first, lo + 1) - first, end = std::min(first + block.size(), hi) - first;
        if (block[end - 1] < tets) {
            lo = first + end - 1;
            lo_tets = block[end - 1];
        } else if (block[begin] >= tets) {
            hi = first + begin;
            hi_tets = block[begin];
        } else {
            const auto row = std::lower_bound(block.begin() + static_cast<std::ptrdiff_t>(begin), block.begin() + static_cast<std::ptrdiff_t>(end), tets);
            return first + static_cast<std::size_t>(row - block.begin());
        }
    }
    return hi;
}

void Archive::Impl::load_levels() const {
    if (levels_loaded) return;
    load_level_tets();
    const h5::Group lv = top().open_group("levels");
    const auto L = static_cast<std::uint64_t>(splits + 1);
    volume_change = read_checked<float>(lv, "volume_change", L, 0, path);
    const std::uint64_t F = point_fields.size();
    field_error = F > 0 ? read_checked<float>(lv, "field_error", F, L, path) : std::vector<float>{};
    levels_loaded = true;
}

ReplayState Archive::Impl::base_state(bool input_order, bool vertex_ids) const {
    const h5::Group base = top().open_group("base");
    ReplayState s;
    s.input_order = input_order;
    s.vertex_ids = vertex_ids;
    s.vertex_width = layout.vertex_columns.size();
    s.cell_width = layout.cell_columns.size();
    const auto nb = static_cast<std::uint64_t>(base_vertices), nt = static_cast<std::uint64_t>(base_tets);
    const auto points = read_checked<double>(base, "points", nb, 3, path);
    s.vertex_values.resize(nb * s.vertex_width);
    for (std::size_t i = 0; i < nb; ++i) {
        for (int c = 0; c < 3; ++c) s.vertex_values[i * s.vertex_width + c] = points[i * 3 + c];
    }
    std::size_t o = 3;
    for (std::size_t f = 0; f < point_fields.size(); ++f) {
        const auto comps = static_cast<std::size_t>(point_fields[f].components);
        const auto values = read_checked<double>(base, "point_field_" + std::to_string(f), nb, comps > 1 ? comps : 0, path);
        for (std::size_t i = 0; i < nb; ++i) {
            for (std::size_t c = 0; c < comps; ++c) s.vertex_values[i * s.vertex_width + o + c] = values[i * comps + c];
        }
        o += comps;
    }
    // Format 1: i32 [T0 x 4]; formats 2 and 3: i64 [4 T0], as VTK's Connectivity.
    const auto tets = major >= 2 ? read_checked<std::int64_t>(base, "tets", 4 * nt, 0, path)
                                 : widen(read_checked<std::int32_t>(base, "tets", nt, 4, path));
    std::vector<Tet> level0(nt);
    for (std::size_t t = 0; t < nt; ++t) {
        for (int c = 0; c < 4; ++c) {
            const std::int64_t x = tets[t * 4 + c];
            if (x < 0 || x >= base_vertices) fail(path, "/ptet/base/tets", "tet " + std::to_string(t) + " names vertex " + std::to_string(x) + ", outside the base");
            level0[t][c] = static_cast<VertexId>(x);
        }
    }
    set_level_tets(s, std::move(level0));
    s.cell_values.resize(nt * s.cell_width);
    o = 0;
    for (std::size_t f = 0; f < cell_fields.size(); ++f) {
        const auto comps = static_cast<std::size_t>(cell_fields[f].components);
        const auto values = read_checked<double>(base, "cell_field_" + std::to_string(f), nt, comps > 1 ? comps : 0, path);
        for (std::size_t i = 0; i < nt; ++i) {
            for (std::size_t c = 0; c < comps; ++c) s.cell_values[i * s.cell_width + o + c] = values[i * comps + c];
        }
        o += comps;
    }
    s.level_tets = {static_cast<TetId>(base_tets)};
    // Input vertex ids: a replay codes its corner order relative to them.
    std::int64_t x = 0;
    if (vertex_ids) {
        const auto dv = read_checked<std::int32_t>(base, "input_vertex_delta", nb, 0, path);
        for (std::size_t i = 0; i < nb; ++i) {
            x += dv[i];
            if (x < 0 || x >= input_vertices) fail(path, "/ptet/base/input_vertex_delta", "input id out of range");
            s.input_vertex.push_back(static_cast<VertexId>(x));
        }
    }
    if (input_order) {
        const auto dt = read_checked<std::int32_t>(base, "input_tet_delta", nt, 0, path);
        x = 0;
        for (std::size_t i = 0; i < nt; ++i) {
            x += dt[i];
            if (x < 0 || x >= input_tets) fail(path, "/ptet/base/input_tet_delta", "input id out of range");
            s.input_tet.push_back(static_cast<TetId>(x));
        }
    }
    return s;
}

void Archive::Impl::chunk_bytes(std::size_t c, std::vector<std::uint8_t>& bytes) const {
    const h5::Dataset& d = *vsplit_bytes;
    d.read_rows_into(static_cast<std::uint64_t>(chunk(c, kByteOffset)), static_cast<std::uint64_t>(chunk(c, kByteSize)), bytes);
    if (!crc_matches(bytes, chunk(c, kCrc32))) {
        fail(path, "/ptet/vsplits chunk " + std::to_string(c), "CRC32 mismatch: the chunk is damaged");
    }
}

codec::ChunkExpect Archive::Impl::expect(std::size_t c) const {
    codec::ChunkExpect e;
    e.first_split = static_cast<std::uint64_t>(chunk(c, kFirstSplit));
    e.splits = static_cast<std::uint64_t>(chunk(c, kSplits));
    e.first_tet = static_cast<std::uint64_t>(chunk(c, kFirstTet));
    e.tets = static_cast<std::uint64_t>(chunk(c, kTets));
    e.input_vertices = static_cast<std::uint64_t>(input_vertices);
    e.input_tets = static_cast<std::uint64_t>(input_tets);
    // A format n archive holds stream n chunks (format 6: stream 5, sections 4 and 5 empty).
    e.stream_major = static_cast<std::uint8_t>(std::min(major, 5));
    e.order_in_tables = order_in_tables();
    e.input_vertex_table = vertex_table ? &*vertex_table : nullptr;
    return e;
}

std::string Archive::Impl::chunk_place(std::size_t c) const { return path + ": /ptet/vsplits chunk " + std::to_string(c); }

void Archive::Impl::run_to(ReplayState& state, std::size_t level) const {
    if (state.level >= level) return;
    if (state.vertex_ids) load_vertex_table(static_cast<std::size_t>(base_vertices) + level);
    const auto S = static_cast<std::size_t>(splits_per_chunk);
    const std::size_t first = state.level / S, last = (level - 1) / S;
    // One buffer for every chunk, as large as the largest: no chunk allocates or faults it in again.
    std::vector<std::uint8_t> bytes;
    std::int64_t largest = 0;
    for (std::size_t c = first; c <= last; ++c) largest = std::max(largest, chunk(c, kByteSize));
    bytes.reserve(static_cast<std::size_t>(largest));
    // Not second_thread_pays()'s rule: that one weighs a thread's memory against a simplifier's
    // heap; a replay over two chunks or more gains from it at any size.
    if (!state.topology || first == last || std::thread::hardware_concurrency() < 2) {
        for (std::size_t c = first; c <= last; ++c) {
            chunk_bytes(c, bytes);
            codec::decode_chunk(bytes.data(), bytes.size(), layout, expect(c), state, level, chunk_place(c));
        }
        return;
    }
    // Two threads: while this one replays the topology of chunk c, the other decodes what needs
    // none: the heads and values of chunk c + 1, in a replay of its own, and (input order) the
    // input tet ids of chunk c - 1 from the reference tets its replay noted. HDF5 is called from
    // this thread only.
    ReplayState ahead = codec::values_only(state);
    const bool order = state.input_order;
    std::vector<TetId> input_tet = std::move(state.input_tet);  // the other thread's during the replay
    codec::FreeIds free_tet_ids = std::move(state.free_tet_ids);
    state.input_tet.clear();
    state.free_tet_ids = codec::FreeIds{};
    std::vector<std::uint8_t> next_bytes;
    next_bytes.reserve(bytes.capacity());
    codec::ChunkValues values, next_values;
    codec::ChunkOrder noted, noted_before;  // chunk c's references, chunk c - 1's
    bool before = false;                    // noted_before holds chunk c - 1's
    chunk_bytes(first, bytes);
    codec::decode_chunk(bytes.data(), bytes.size(), layout, expect(first), ahead, level, chunk_place(first), &values);
    for (std::size_t c = first; c <= last; ++c) {
        OtherThreadTask other_thread;  // waited for even when this chunk throws
        const bool more = c < last;
        if (more) chunk_bytes(c + 1, next_bytes);
        if (more || before) {
            const auto work = [&, c, more, before] {
                if (more) {
                    codec::decode_chunk(next_bytes.data(), next_bytes.size(), layout, expect(c + 1), ahead, level,
                                        chunk_place(c + 1), &next_values);
                }
                if (before) codec::decode_input_order(noted_before, input_tet, free_tet_ids, chunk_place(c - 1));
            };
            try {
                other_thread = run_on_other_thread(work);
            } catch (const std::system_error&) {
                work();  // no thread to be had (a process limit): the same work, in turn
            }
        }
        codec::decode_chunk(bytes.data(), bytes.size(), layout, expect(c), state, level, chunk_place(c), nullptr, &values,
                            order ? &noted : nullptr);
        if (other_thread.valid()) other_thread.get();
        std::swap(bytes, next_bytes);
        std::swap(values, next_values);
        std::swap(noted, noted_before);
        before = order;
    }
    if (before) codec::decode_input_order(noted_before, input_tet, free_tet_ids, chunk_place(last));
    state.input_tet = std::move(input_tet);
    state.free_tet_ids = std::move(free_tet_ids);
}

std::vector<std::uint8_t> Archive::Impl::checkpoint_bytes(std::size_t i) const {
    const h5::Group cp = top().open_group("checkpoints");
    const bool finest = i == finest_index;
    const std::int64_t expected =
        finest ? load_finest_crc()[0] : read_checked<std::int64_t>(cp, "crc32", listed_checkpoints(), 0, path)[i];
    auto bytes = cp.open_dataset(finest ? "finest" : "tets_" + std::to_string(i)).read<std::uint8_t>();
    if (!crc_matches(bytes, expected)) {
        fail(path, checkpoint_name(i), "CRC32 mismatch: the checkpoint is damaged");
    }
    return bytes;
}

std::int64_t Archive::Impl::checkpoint_tet_count(std::size_t i) const {
    if (i == finest_index) return input_tets;
    return chunk(static_cast<std::size_t>(checkpoint_levels[i] / splits_per_chunk), kFirstTet);
}

std::vector<std::int32_t> Archive::Impl::input_id_table(codec::InputIdTable kind, std::size_t entries) const {
    const bool tets = kind == codec::InputIdTable::tets;
    const char* name = tets ? "input_tets" : "input_vertices";
    const std::string place = std::string("/ptet/checkpoints/") + name;
    const h5::Group cp = top().open_group("checkpoints");
    if (!cp.exists(name) || !cp.exists("finest_crc32")) {
        fail(path, place, order_in_tables() ? std::string("missing, and a format 6 archive keeps the input's ") + (tets ? "tet" : "vertex") +
                                                  " order nowhere else"
                                            : std::string("missing (or finest_crc32 is)"));
    }
    const std::int64_t expected = load_finest_crc()[tets ? 1 : 2];
    const auto bytes = cp.open_dataset(name).read<std::uint8_t>();
    if (!crc_matches(bytes, expected)) fail(path, place, "CRC32 mismatch: the table is damaged");
    return codec::decode_input_id_table(kind, bytes.data(), bytes.size(), static_cast<std::uint64_t>(tets ? input_tets : input_vertices),
                                        path + ": " + place, entries);
}

Progressive Archive::Impl::finest_from_checkpoint() const {
    const auto K = static_cast<std::size_t>(splits);
    // The input vertex ids come from their table, not from section 5's ranks.
    ReplayState s = cut_state(K, finest_index, false, K);
    Progressive p;
    p.input_tet = input_id_table(codec::InputIdTable::tets);
    p.input_vertex = input_id_table(codec::InputIdTable::vertices);
    p.mesh = take_mesh_from_state(s, point_fields, cell_fields);
    p.base_vertices = static_cast<VertexId>(base_vertices);
    return p;
}

const TaggedTriangles& Archive::Impl::input_triangles() const {
    if (input_triangles_read) return *input_triangles_read;
    TaggedTriangles t;
    if (!top().exists("triangles")) return input_triangles_read.emplace(std::move(t));
    const h5::Group g = top().open_group("triangles");
    const std::int64_t n = scalar_int(g, "count");
    if (n < 0 || n > kMaxElements) fail(path, "/ptet/triangles@count", "expected 0 to " + std::to_string(kMaxElements) + " triangles, found " + std::to_string(n));
    const auto rows = static_cast<std::uint64_t>(n);
    const std::vector<std::int32_t> corners = read_checked<std::int32_t>(g, "corners", rows, 3, path);
    t.tags = read_checked<std::int32_t>(g, "tags", rows, 0, path);
    if (static_cast<std::int64_t>(archive_layout::triangles_crc32(corners, t.tags)) != scalar_int(g, "crc32")) {
        fail(path, "/ptet/triangles", "CRC-32 of the corners and tags does not match @crc32 (damaged)");
    }
    t.corners.resize(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < t.corners.size(); ++i) {
        for (int k = 0; k < 3; ++k) {
            const std::int32_t v = corners[3 * i + static_cast<std::size_t>(k)];
            if (v < 0 || v >= input_vertices) {
                fail(path, "/ptet/triangles/corners", "expected input vertex ids from 0 to " + std::to_string(input_vertices - 1) + ", found " +
                                                          std::to_string(v) + " in triangle " + std::to_string(i));
            }
            t.corners[i][k] = v;
        }
        const Triangle& c = t.corners[i];
        if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) {
            fail(path, "/ptet/triangles/corners", "expected three distinct corners, found a repeated one in triangle " + std::to_string(i));
        }
    }
    if (g.exists("labels")) {
        t.names = read_labels(g.open_group("labels"), 1, [&](const std::string& what) { fail(path, "/ptet/triangles/labels", what); });
    }
    return input_triangles_read.emplace(std::move(t));
}

std::string Archive::Impl::corners_name(std::size_t i) const {
    return i < listed_checkpoints() ? "/ptet/triangles/checkpoint_" + std::to_string(i) : std::string("/ptet/triangles/finest");
}

std::size_t Archive::Impl::corners_level(std::size_t i) const {
    return i < listed_checkpoints() ? static_cast<std::size_t>(checkpoint_levels[i]) : static_cast<std::size_t>(splits);
}

const archive_layout::TriangleCorners& Archive::Impl::triangle_corners() const {
    if (!triangle_corners_found) triangle_corners_found = archive_layout::distinct_corners(input_triangles());
    return *triangle_corners_found;
}

std::optional<std::vector<VertexId>> Archive::Impl::stored_corner_vertices(std::size_t i) const {
    const std::string where = corners_name(i), name = where.substr(std::string("/ptet/triangles/").size());
    if (!top().exists("triangles") || !top().open_group("triangles").exists(name)) return std::nullopt;
    const h5::Group g = top().open_group("triangles").open_group(name);
    const std::size_t m = triangle_corners().vertices.size();
    if (scalar_int(g, "count") != static_cast<std::int64_t>(m)) {
        fail(path, where + "@count", "expected " + std::to_string(m) + ", the distinct corners of /ptet/triangles, found " +
                                         std::to_string(scalar_int(g, "count")));
    }
    const std::vector<std::int32_t> vertices = read_checked<std::int32_t>(g, "vertices", m, 0, path);
    if (static_cast<std::int64_t>(archive_layout::triangles_crc32(vertices, {})) != scalar_int(g, "crc32")) {
        fail(path, where, "CRC-32 of the vertices does not match @crc32 (damaged)");
    }
    const std::size_t L = corners_level(i);
    const std::int64_t n = base_vertices + static_cast<std::int64_t>(L);
    for (std::size_t j = 0; j < m; ++j) {
        if (vertices[j] < 0 || vertices[j] >= n) {
            fail(path, where + "/vertices", "expected vertex ids of level " + std::to_string(L) + " from 0 to " + std::to_string(n - 1) +
                                                ", found " + std::to_string(vertices[j]) + " at " + std::to_string(j));
        }
    }
    return std::vector<VertexId>(vertices.begin(), vertices.end());
}

std::vector<VertexId> Archive::Impl::corner_archive_ids(const std::vector<VertexId>& input_vertex, const std::string& where) const {
    const std::optional<std::vector<VertexId>> archive_vertex = archive_layout::archive_vertex_ids(input_vertex);
    if (!archive_vertex) fail(path, where, "the input vertex ids are no permutation (one repeats or is out of range)");
    std::vector<VertexId> at;
    for (const VertexId x : triangle_corners().vertices) at.push_back((*archive_vertex)[static_cast<std::size_t>(x)]);
    return at;
}

const std::vector<VertexId>& Archive::Impl::parents_to(std::size_t n) const {
    if (known_parents.size() >= n) return known_parents;
    const std::size_t S = static_cast<std::size_t>(splits_per_chunk);
    const std::size_t first = known_parents.size() / S, last = std::min(chunk_count(), (n + S - 1) / S);
    // The chunks read on this thread (HDF5 stays here), their heads decoded in two halves, one
    // on each thread (a chunk's heads need only its first split and tet).
    std::vector<std::vector<std::uint8_t>> bytes(last - first);
    for (std::size_t c = first; c < last; ++c) chunk_bytes(c, bytes[c - first]);
    const std::size_t middle = first + (last - first) / 2;
    std::vector<VertexId> later;
    const auto decode = [&](std::size_t from, std::size_t to, std::vector<VertexId>& parent) {
        std::vector<std::uint32_t> created(parent.size());
        for (std::size_t c = from; c < to; ++c) {
            if (parent.size() != c * S) parent.resize(c * S);  // the other half's splits, filled in after
            codec::decode_heads(bytes[c - first].data(), bytes[c - first].size(), expect(c), parent, created,
                                static_cast<std::uint64_t>(chunk(c, kFirstTet)), static_cast<VertexId>(base_vertices), chunk_place(c));
        }
    };
    run_alongside([&] { decode(middle, last, later); }, [&] { decode(first, middle, known_parents); });
    known_parents.insert(known_parents.end(), later.begin() + static_cast<std::ptrdiff_t>(known_parents.size()), later.end());
    if (known_parents.size() < n) fail(path, "/ptet/vsplits", "the chunks end before split " + std::to_string(n));
    return known_parents;
}

const std::vector<VertexId>& Archive::Impl::input_vertex_from_chunks() const {
    if (chunk_input_vertex) return *chunk_input_vertex;
    // Sections 0 and 5 of every chunk, no values and no topology. Only formats 5.3 and later
    // hold triangles without a vertex table, so section 0 holds no ids.
    if (major < 5) fail(path, "/ptet/triangles", "expected in formats 5.3 and 6.2 and later only");
    const std::size_t C = chunk_count(), S = static_cast<std::size_t>(splits_per_chunk);
    std::vector<std::vector<std::uint8_t>> bytes(C);
    for (std::size_t c = 0; c < C; ++c) chunk_bytes(c, bytes[c]);  // HDF5 stays on this thread
    std::vector<VertexId> input_vertex = base_state(false, true).input_vertex;
    input_vertex.reserve(static_cast<std::size_t>(input_vertices));
    // The heads on this thread; section 5 of each chunk on the other as soon as its parents are
    // known (each chunk's copied out, as the whole list may still move).
    std::vector<VertexId> parent;
    std::vector<std::vector<VertexId>> chunk_parent(C);
    std::atomic<std::size_t> heads_done{0};
    std::atomic<bool> heads_failed{false};
    const auto heads = [&] {
        try {
            std::vector<std::uint32_t> created;
            std::uint64_t tets = static_cast<std::uint64_t>(base_tets);
            for (std::size_t c = 0; c < C; ++c) {
                codec::decode_heads(bytes[c].data(), bytes[c].size(), expect(c), parent, created, tets,
                                    static_cast<VertexId>(base_vertices), chunk_place(c));
                for (std::size_t j = c * S; j < created.size(); ++j) tets += created[j];
                chunk_parent[c].assign(parent.begin() + static_cast<std::ptrdiff_t>(c * S), parent.end());
                heads_done.store(c + 1, std::memory_order_release);
            }
        } catch (...) {
            heads_failed.store(true);
            throw;
        }
    };
    const auto vertex_order = [&] {
        codec::FreeIds free;
        for (std::size_t c = 0; c < C; ++c) {
            while (heads_done.load(std::memory_order_acquire) <= c) {
                if (heads_failed.load()) return;  // its error is the one to report
                std::this_thread::yield();
            }
            codec::decode_vertex_order(bytes[c].data(), bytes[c].size(), expect(c), chunk_parent[c].data(), input_vertex, free,
                                       static_cast<VertexId>(base_vertices), chunk_place(c));
            std::vector<VertexId>().swap(chunk_parent[c]);
        }
    };
    run_alongside(vertex_order, heads);
    if (parent.size() != static_cast<std::size_t>(splits) || input_vertex.size() != static_cast<std::size_t>(input_vertices)) {
        fail(path, "/ptet/vsplits", "the chunks hold " + std::to_string(parent.size()) + " splits and " +
                                        std::to_string(input_vertex.size()) + " vertices, the archive " + std::to_string(splits) +
                                        " and " + std::to_string(input_vertices));
    }
    if (parent.size() > known_parents.size()) known_parents = std::move(parent);  // parents_to need not decode them again
    return chunk_input_vertex.emplace(std::move(input_vertex));
}

TaggedTriangles Archive::Impl::level_triangles(std::size_t level, const std::vector<Tet>& tets) const {
    if (!top().exists("triangles")) return {};
    const TaggedTriangles& input = input_triangles();  // its damage refuses the level
    if (input.empty()) return TaggedTriangles{{}, {}, input.names};
    // The input's triangles with `at`, the vertex at level L of each distinct corner, taken on
    // down to this level: each vertex's vertex at the level is itself below it, else its
    // parent's (parents come first).
    const auto B = static_cast<std::size_t>(base_vertices), n = B + level;
    const auto from = [&](const std::vector<VertexId>& at, std::size_t L) {
        const std::vector<std::uint32_t>& index = triangle_corners().index;
        TaggedTriangles at_level{std::vector<Triangle>(input.size()), input.tags, input.names};
        for (std::size_t t = 0; t < input.size(); ++t) {
            for (int c = 0; c < 3; ++c) at_level.corners[t][c] = at[index[3 * t + static_cast<std::size_t>(c)]];
        }
        const std::vector<VertexId>& parent = parents_to(L);
        std::vector<VertexId> level_vertex(B + L);
        for (std::size_t x = 0; x < level_vertex.size(); ++x) {
            level_vertex[x] = x < n ? static_cast<VertexId>(x) : level_vertex[static_cast<std::size_t>(parent[x - B])];
        }
        return triangles_at_level(at_level, level_vertex, tets, n);
    };
    // The stored vertices of the corners (formats 6.3, 5.4) at the first checkpoint at or above
    // the level, else at the finest level: the parents up to there are what a cut from it has
    // decoded already, and no input vertex id is needed. Damaged or missing ones leave the next
    // to take down, which give the same.
    for (std::size_t i = 0; i <= listed_checkpoints(); ++i) {
        const std::size_t L = corners_level(i);
        if (L < level) continue;
        std::optional<std::vector<VertexId>> at;
        try {
            at = stored_corner_vertices(i);
        } catch (const Error&) {
            continue;
        }
        if (at) return from(*at, L);
    }
    // Else the finest level's corners, from every vertex's input id: the vertex table (format 6)
    // or section 5 of every chunk.
    const auto K = static_cast<std::size_t>(splits);
    if (order_in_tables()) {
        load_vertex_table(static_cast<std::size_t>(input_vertices));
        return from(corner_archive_ids(*vertex_table, "/ptet/checkpoints/input_vertices"), K);
    }
    return from(corner_archive_ids(input_vertex_from_chunks(), "/ptet/vsplits"), K);
}

std::vector<Tet> Archive::Impl::checkpoint_tets(std::size_t i, const std::vector<Tet>& level0, const ReplayState& state) const {
    const std::int64_t L = checkpoint_levels[i];
    const auto bytes = checkpoint_bytes(i);
    const codec::CheckpointOrigins origins = codec::origins_at(level0, state, static_cast<VertexId>(base_vertices));
    return codec::decode_checkpoint(bytes.data(), bytes.size(), static_cast<std::uint64_t>(checkpoint_tet_count(i)),
                                    static_cast<VertexId>(base_vertices + L), origins, path + ": " + checkpoint_name(i));
}

ReplayState Archive::Impl::cut_state(std::size_t level, std::size_t i, bool vertex_ids, std::size_t room_level) const {
    const auto L = static_cast<std::size_t>(checkpoint_levels[i]);
    const auto S = static_cast<std::size_t>(splits_per_chunk);
    // Every chunk up to the checkpoint and the checkpoint itself, read first (HDF5 stays on this
    // thread): the other thread starts on the heads while this one reads the base.
    const std::size_t last = (L - 1) / S;
    // Up to the replay's level that follows (room_level), so that its run_to reads the table no more.
    if (vertex_ids) load_vertex_table(static_cast<std::size_t>(base_vertices) + std::max(level, room_level));
    std::vector<std::vector<std::uint8_t>> bytes(last + 1);
    for (std::size_t c = 0; c <= last; ++c) chunk_bytes(c, bytes[c]);
    const std::vector<std::uint8_t> cp_bytes = checkpoint_bytes(i);
    std::vector<Tet> level0;  // the base tets, the origins of the checkpoint's first ones
    std::promise<void> base_read;
    std::shared_future<void> base_ready = base_read.get_future().share();
    // The other thread: the heads of every split before the checkpoint (its corners are coded down
    // their split forest), then the checkpoint's first tets, taken to this level. Its blocks are
    // shared out between both threads once this one has the values.
    std::vector<Tet> tets;
    std::vector<VertexId> parent;
    std::vector<std::uint32_t> created;
    std::vector<TetId> level_tets{static_cast<TetId>(base_tets)};
    codec::CheckpointOrigins origins;
    codec::CheckpointCut cut;
    std::optional<codec::CheckpointReader> reader;
    std::promise<void> reader_made;
    std::shared_future<void> reader_ready = reader_made.get_future().share();
    std::atomic<std::size_t> next_block{0};
    const auto decode_blocks = [&] {
        for (std::size_t b = next_block.fetch_add(1); b < reader->blocks(); b = next_block.fetch_add(1)) reader->decode(b, tets);
    };
    // The vertex residuals of the chunks up to the level, taken chunk by chunk by both threads
    // (they depend on no value); this one then rebuilds the rows from them in order.
    const std::size_t value_chunks = level > 0 ? (level - 1) / S + 1 : 0;
    std::vector<std::vector<std::uint64_t>> residuals(value_chunks);
    std::vector<std::exception_ptr> residual_error(value_chunks);
    std::unique_ptr<std::atomic<bool>[]> residuals_done(new std::atomic<bool>[value_chunks]);
    for (std::size_t c = 0; c < value_chunks; ++c) residuals_done[c].store(false);
    std::atomic<std::size_t> next_residuals{0};
    const auto decode_residuals = [&] {
        for (std::size_t c = next_residuals.fetch_add(1); c < value_chunks; c = next_residuals.fetch_add(1)) {
            try {
                residuals[c] =
                    codec::decode_vertex_residuals(bytes[c].data(), bytes[c].size(), layout, expect(c), level, chunk_place(c));
            } catch (...) {
                residual_error[c] = std::current_exception();
            }
            residuals_done[c].store(true, std::memory_order_release);
        }
    };
    const auto open_checkpoint = [&] {
        // Room as reserve_to makes it: what the archive claims, up to 2^26 at once.
        const std::size_t room = std::min(L, std::size_t(1) << 26);
        parent.reserve(room);
        created.reserve(room);
        level_tets.reserve(room + 1);
        for (std::size_t c = 0; c <= last; ++c) {
            codec::decode_heads(bytes[c].data(), bytes[c].size(), expect(c), parent, created,
                                static_cast<std::uint64_t>(level_tets.back()), static_cast<VertexId>(base_vertices), chunk_place(c));
            for (std::size_t j = level_tets.size() - 1; j < created.size(); ++j) {
                level_tets.push_back(level_tets.back() + static_cast<TetId>(created[j]));
            }
        }
        if (parent.size() < L) fail(path, checkpoint_name(i), "the chunks end before the checkpoint's level");
        base_ready.get();  // rethrows what the base's reading threw
        origins.level0 = &level0;
        origins.split_parent = &parent;
        origins.level_tets = &level_tets;
        origins.base_vertices = static_cast<VertexId>(base_vertices);
        cut.tets = static_cast<std::uint64_t>(level_tets[level]);
        cut.vertices = static_cast<VertexId>(base_vertices + static_cast<std::int64_t>(level));
        cut.split_parent = &parent;
        cut.base_vertices = static_cast<VertexId>(base_vertices);
        reader.emplace(cp_bytes.data(), cp_bytes.size(), static_cast<std::uint64_t>(level_tets[L]),
                       static_cast<VertexId>(base_vertices + static_cast<std::int64_t>(L)), origins, path + ": " + checkpoint_name(i), &cut);
        tets.resize(reader->tets());
    };
    const auto cut_work = [&] {
        try {
            open_checkpoint();
        } catch (...) {
            reader_made.set_exception(std::current_exception());
            throw;
        }
        reader_made.set_value();
        decode_residuals();
        decode_blocks();
    };
    OtherThreadTask other_thread;  // waited for even when this thread throws
    try {
        other_thread = run_on_other_thread(cut_work);
    } catch (const std::system_error&) {
        // No thread to be had: the same work, in turn, once the base is read.
    }
    ReplayState s;
    try {
        s = base_state(false, vertex_ids);  // a cut decodes no corner order against input vertex ids
    } catch (...) {
        base_read.set_exception(std::current_exception());
        throw;
    }
    level0 = std::move(s.tets);
    s.tets.clear();
    base_read.set_value();
    if (!other_thread.valid()) cut_work();
    s.topology = false;
    reserve_to(s, room_level);
    // Meanwhile, this thread: the values up to the level, from their residuals and the heads the
    // other thread decoded for the split forest (not twice; the heads carry the input vertex ids
    // only in formats before 6, so those decode their own when the ids are wanted).
    decode_residuals();
    const bool heads_shared = !vertex_ids || order_in_tables();
    if (heads_shared) reader_ready.get();
    for (std::size_t c = 0; c < value_chunks; ++c) {
        while (!residuals_done[c].load(std::memory_order_acquire)) std::this_thread::yield();  // a chunk the other thread took
        if (residual_error[c]) std::rethrow_exception(residual_error[c]);
        codec::DecodedSections decoded;
        decoded.vertex_residuals = &residuals[c];
        if (heads_shared) {
            const std::size_t from = c * S;
            decoded.parent = parent.data() + from;
            decoded.created = created.data() + from;
            decoded.heads = parent.size() - from;
        }
        codec::decode_chunk(bytes[c].data(), bytes[c].size(), layout, expect(c), s, level, chunk_place(c), nullptr, nullptr,
                            nullptr, &decoded);
        std::vector<std::uint64_t>().swap(residuals[c]);
    }
    // Then this thread takes blocks of the checkpoint too.
    std::exception_ptr failed;
    try {
        reader_ready.get();
        decode_blocks();
    } catch (...) {
        failed = std::current_exception();
    }
    if (other_thread.valid()) other_thread.get();
    if (failed) std::rethrow_exception(failed);
    if (tets.size() != static_cast<std::size_t>(s.tet_count())) {
        fail(path, checkpoint_name(i), "the cut holds " + std::to_string(tets.size()) + " tets, the level " + std::to_string(s.tet_count()));
    }
    set_level_tets(s, std::move(tets));
    s.topology = true;
    if (parent.size() > known_parents.size()) known_parents = std::move(parent);  // for the level's triangles
    return s;
}

void Archive::Impl::reserve_to(ReplayState& s, std::size_t level) const {
    // The counts are what the archive claims: room is made up to 2^26 tets (and vertices) at
    // once, beyond that the arrays grow as splits are actually decoded.
    constexpr std::size_t kReservedAtOnce = std::size_t(1) << 26;
    const std::size_t vertices = std::min(static_cast<std::size_t>(base_vertices) + level, kReservedAtOnce);
    const auto tets = std::min(static_cast<std::size_t>(tets_at(level)), kReservedAtOnce);
    s.vertex_values.reserve(vertices * s.vertex_width);
    s.cell_values.reserve(tets * s.cell_width);
    if (s.vertex_ids) s.input_vertex.reserve(vertices);
    const std::size_t splits_reserved = std::min(level, kReservedAtOnce);
    s.split_parent.reserve(splits_reserved);
    s.level_tets.reserve(splits_reserved + 1);
    if (kept_vertex_changes(layout.placement)) s.split_coarse_values.reserve(splits_reserved * s.vertex_width);
    if (s.topology) {
        s.tets.reserve(tets);
        s.incident.reserve_vertices(vertices);
    }
    if (s.input_order) s.input_tet.reserve(tets);
    for (const auto* v : {&s.vertex_values, &s.cell_values, &s.split_coarse_values}) advise_huge_pages(*v);
    advise_huge_pages(s.tets);
    advise_huge_pages(s.input_tet);
    advise_huge_pages(s.input_vertex);
}

LevelRoute Archive::Impl::replay_route(std::size_t level) const {
    // From the base or the last checkpoint at or below the level.
    std::size_t start = 0;
    for (auto L : checkpoint_levels) {
        if (static_cast<std::size_t>(L) <= level) start = static_cast<std::size_t>(L);
    }
    return {start == level ? LevelRoute::stored : LevelRoute::replay, start};
}

LevelRoute Archive::Impl::route_to(std::size_t level) const {
    const LevelRoute replay = replay_route(level);
    if (replay.kind == LevelRoute::stored || major < 2) return replay;
    const auto above = std::find_if(checkpoint_levels.begin(), checkpoint_levels.end(),
                                    [&](std::int64_t L) { return static_cast<std::size_t>(L) > level; });
    if (above == checkpoint_levels.end()) return replay;
    // Work in units of one checkpoint 3 tet decoded (about 0.055 us here): a split replayed costs
    // about 80 of them (its star analysed), a head 1. The replay decodes its starting checkpoint
    // too; the cut decodes the level's tets and the heads up to the checkpoint above. Both read the
    // base and decode the values up to the level. (A checkpoint 2 tet costs about twice as much:
    // older archives take a cut a little more often than would pay.)
    double replay_cost = 80.0 * static_cast<double>(level - replay.from);
    const std::size_t start = checkpoint_at(replay.from);
    if (start < checkpoint_levels.size()) replay_cost += static_cast<double>(checkpoint_tet_count(start));
    const double cut_cost = static_cast<double>(tets_at(level)) + static_cast<double>(*above);
    if (cut_cost < replay_cost) return {LevelRoute::cut, static_cast<std::size_t>(*above)};
    return replay;
}

ReplayState Archive::Impl::state_at(std::size_t level, bool* carry_on, std::size_t room_level) const {
    if (carry_on) *carry_on = false;
    room_level = std::max(room_level, level);
    LevelRoute route = route_to(level);
    if (route.kind == LevelRoute::cut) {
        try {
            return cut_state(level, checkpoint_at(route.from), false, level);
        } catch (const Error&) {
            // A damaged or missing checkpoint: the level is still a replay away. What is damaged
            // fails that replay too, or shows in verify.
            route = replay_route(level);
        }
    }
    const std::size_t cp = checkpoint_at(route.from);
    // From a checkpoint: its tets and the values up to it on two threads, as a cut at its own
    // level (with the input vertex ids if a replay follows: it codes corner orders against them).
    try {
        const bool ids = level > route.from || carry_on;
        ReplayState s = cp < checkpoint_levels.size() ? cut_state(route.from, cp, ids, room_level) : base_state(false);
        reserve_to(s, room_level);
        run_to(s, level);
        if (carry_on) *carry_on = true;
        return s;
    } catch (const Error&) {
        // Format 6: a replay takes its input vertex ids from their table; without it, the level
        // is still cut from the finest checkpoint.
        if (!order_in_tables() || !finest_stored() || level >= static_cast<std::size_t>(splits)) throw;
        return cut_state(level, finest_index, false, level);
    }
}

LevelInfo Archive::level_info(std::size_t level) const {
    if (level > finest_level()) throw Error(path_ + ": no level " + std::to_string(level) + " (the finest is " + std::to_string(finest_level()) + ")");
    impl_->load_levels();
    LevelInfo info;
    info.vertices = impl_->base_vertices + static_cast<std::int64_t>(level);
    info.tets = impl_->level_tets[level];
    info.volume_change = impl_->volume_change[level];
    const std::size_t L = levels();
    for (std::size_t f = 0; f < impl_->point_fields.size(); ++f) info.field_error.push_back(impl_->field_error[f * L + level]);
    return info;
}

std::size_t Archive::level_with_tets(std::int64_t tets) const {
    const Impl& m = *impl_;
    if (tets <= m.base_tets || m.chunk_count() == 0) return 0;
    // The first chunk that ends with at least `tets` tets holds the level; all before it end with fewer.
    std::size_t lo = 0, hi = m.chunk_count();
    while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (m.chunk(mid, kFirstTet) + m.chunk(mid, kTets) >= tets) {
            hi = mid;
        } else {
            lo = mid + 1;
        }
    }
    if (lo == m.chunk_count()) return finest_level();
    return m.first_level_with_tets(lo, tets);
}

std::size_t Archive::level_for_ratio(double ratio) const {
    if (!(ratio > 0) || ratio > 1) throw Error(path_ + ": --ratio: expected a value in (0, 1], found " + std::to_string(ratio));
    if (ratio == 1) return finest_level();
    const auto target = static_cast<std::int64_t>(std::llround(ratio * static_cast<double>(impl_->input_tets)));
    std::size_t k = level_with_tets(target);
    if (k > 0 && target - impl_->tets_at(k - 1) < impl_->tets_at(k) - target) --k;
    return k;
}

std::size_t Archive::level_for_field_error(double error) const {
    if (!(error >= 0)) throw Error(path_ + ": --max-field-error: expected a value >= 0");
    impl_->load_levels();
    const std::size_t L = levels(), F = impl_->point_fields.size();
    for (std::size_t k = 0; k < L; ++k) {
        bool ok = true;
        for (std::size_t f = 0; f < F; ++f) ok = ok && impl_->field_error[f * L + k] <= error;
        if (ok) return k;
    }
    return finest_level();
}

LevelRoute Archive::route_to(std::size_t level) const {
    if (level > finest_level()) throw Error(path_ + ": no level " + std::to_string(level) + " (the finest is " + std::to_string(finest_level()) + ")");
    return impl_->route_to(level);
}

TetMesh Archive::extract_renumbered(std::size_t level) const {
    if (level > finest_level()) throw Error(path_ + ": no level " + std::to_string(level) + " (the finest is " + std::to_string(finest_level()) + ")");
    ReplayState s = impl_->state_at(level);
    TetMesh mesh = take_mesh_from_state(s, impl_->point_fields, impl_->cell_fields);
    mesh.triangles = impl_->level_triangles(level, mesh.tets);
    return mesh;
}

ReplayState Archive::Impl::replay_from_base(const CheckpointCheck& at_checkpoint, const std::vector<std::size_t>& levels,
                                             const LevelVisit& at_level) const {
    ReplayState s = base_state(true);
    // Format 6: the replay takes no input tet ids from the stream (progressive_from takes them
    // from the table); the base's stay in input_tet, untouched, to be checked against it. The
    // vertex table is read whole at once, not again at every checkpoint's prefix.
    if (order_in_tables()) s.input_order = false;
    load_vertex_table(static_cast<std::size_t>(input_vertices));
    reserve_to(s, static_cast<std::size_t>(splits));
    const std::vector<Tet> level0 = at_checkpoint ? s.tets : std::vector<Tet>{};
    // The checkpoints and the levels asked for, in increasing order (both are).
    constexpr std::size_t kNone = static_cast<std::size_t>(-1);
    std::size_t i = 0, j = 0;
    for (;;) {
        const std::size_t checkpoint = at_checkpoint && i < checkpoint_levels.size() ? static_cast<std::size_t>(checkpoint_levels[i]) : kNone;
        const std::size_t visit = at_level && j < levels.size() ? levels[j] : kNone;
        const std::size_t next = std::min(checkpoint, visit);
        if (next == kNone) break;
        run_to(s, next);
        if (next == checkpoint) at_checkpoint(i++, level0, s);
        if (next == visit) at_level(s), ++j;
    }
    run_to(s, static_cast<std::size_t>(splits));
    return s;
}

Progressive Archive::Impl::progressive_from(ReplayState s) const {
    if (order_in_tables()) {
        const std::vector<TetId> base_input_tets = std::move(s.input_tet);
        s.input_tet = input_id_table(codec::InputIdTable::tets);
        if (!std::equal(base_input_tets.begin(), base_input_tets.end(), s.input_tet.begin())) {
            fail(path, "/ptet/checkpoints/input_tets", "disagrees with /ptet/base/input_tet_delta on the base tets");
        }
        // The replay took every later vertex's id from the table (now whole: a permutation).
        load_vertex_table(static_cast<std::size_t>(input_vertices));
        if (!std::equal(s.input_vertex.begin(), s.input_vertex.end(), vertex_table->begin(), vertex_table->end())) {
            fail(path, "/ptet/checkpoints/input_vertices", "disagrees with /ptet/base/input_vertex_delta on the base vertices");
        }
    }
    Progressive p;
    p.mesh = take_mesh_from_state(s, point_fields, cell_fields);
    p.base_vertices = static_cast<VertexId>(base_vertices);
    p.split_parent = std::move(s.split_parent);
    p.level_tets = std::move(s.level_tets);
    p.placement = layout.placement;
    p.split_coarse_values = std::move(s.split_coarse_values);
    check_permutation(s.input_vertex, path, "input vertex order");
    check_permutation(s.input_tet, path, "input tet order");
    p.input_vertex = std::move(s.input_vertex);
    p.input_tet = std::move(s.input_tet);
    return p;
}

Progressive Archive::read_progressive() const {
    Progressive p = impl_->progressive_from(impl_->replay_from_base({}));
    p.input_triangles = impl_->input_triangles();
    return p;
}

void Archive::extract_levels(std::vector<std::size_t> levels, const std::function<void(std::size_t, TetMesh)>& each) const {
    const Impl& m = *impl_;
    const std::size_t K = finest_level();
    for (std::size_t level : levels) {
        if (level > K) throw Error(path_ + ": no level " + std::to_string(level) + " (the finest is " + std::to_string(K) + ")");
    }
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    if (levels.empty()) return;
    const bool finest = levels.back() == K;
    if (finest) levels.pop_back();
    // A replay stops at chunk ends only (a chunk decodes from its start): a level inside a chunk
    // is taken from the replay at that chunk's end, as a cut takes it from a checkpoint above.
    const auto S = static_cast<std::size_t>(m.splits_per_chunk);
    const auto stop_for = [&](std::size_t level) { return std::min(K, (level + S - 1) / S * S); };
    const bool coarse_values = m.layout.placement != Placement::endpoint;
    const auto give = [&](std::size_t level, TetMesh mesh) {
        mesh.triangles = m.level_triangles(level, mesh.tets);
        each(level, std::move(mesh));
    };
    const auto take_level = [&](const ReplayState& s, std::size_t level) {
        give(level, coarser_mesh_from_state(s, level, coarse_values, m.point_fields, m.cell_fields));
    };

    if (finest && !m.finest_stored()) {
        // The finest level in the input's order is a replay from the base, which passes every
        // other level on its way.
        std::vector<std::size_t> stops;
        for (std::size_t level : levels) {
            if (stop_for(level) < K && (stops.empty() || stops.back() != stop_for(level))) stops.push_back(stop_for(level));
        }
        std::size_t next = 0;
        ReplayState s = m.replay_from_base({}, stops, [&](const ReplayState& at) {
            for (; next < levels.size() && stop_for(levels[next]) == at.level; ++next) take_level(at, levels[next]);
        });
        for (; next < levels.size(); ++next) take_level(s, levels[next]);  // those in the last chunk
        Progressive p = m.progressive_from(std::move(s));
        p.input_triangles = m.input_triangles();
        each(K, restore_input(p));
        return;
    }
    // A replay carries on to the next level when it is already past where that level's own
    // replay would start: never more splits than starting anew.
    std::optional<ReplayState> replay;
    const std::size_t last_stop = levels.empty() ? 0 : stop_for(levels.back());
    for (std::size_t level : levels) {
        const LevelRoute route = m.route_to(level);
        if (route.kind != LevelRoute::replay) {
            ReplayState s = m.state_at(level);
            give(level, take_mesh_from_state(s, m.point_fields, m.cell_fields));
            continue;
        }
        const std::size_t stop = stop_for(level);
        const auto alone = [&] {
            ReplayState s = m.state_at(level);
            give(level, take_mesh_from_state(s, m.point_fields, m.cell_fields));
        };
        if (replay && replay->level >= route.from && replay->level <= stop) {
            m.run_to(*replay, stop);
        } else if (m.route_to(stop).kind == LevelRoute::cut) {
            alone();  // that chunk end is cut from a checkpoint above: no replay to carry on
            continue;
        } else {
            bool carry_on = false;
            ReplayState s = m.state_at(stop, &carry_on, last_stop);
            if (!carry_on) {  // a damaged checkpoint made it a cut after all
                alone();
                continue;
            }
            replay = std::move(s);
        }
        take_level(*replay, level);
    }
    if (finest) {
        replay.reset();  // its memory, before the finest level's
        each(K, extract(K));
    }
}

TetMesh Archive::extract(std::size_t level) const {
    if (level != finest_level()) return extract_renumbered(level);
    const TaggedTriangles& triangles = impl_->input_triangles();  // their damage is no reason to replay
    if (impl_->finest_stored()) {
        try {
            Progressive p = impl_->finest_from_checkpoint();
            p.input_triangles = triangles;
            return restore_input(p);
        } catch (const Error&) {
            // A damaged finest checkpoint or table: the replay still gives the level (or says
            // what else is damaged).
        }
    }
    Progressive p = impl_->progressive_from(impl_->replay_from_base({}));
    p.input_triangles = triangles;
    return restore_input(p);
}

namespace {

bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
               return std::memcmp(&x, &y, sizeof x) == 0;
           });
}

// Quantized archives: same structure, every value within the recorded bound of its column.
std::string within_bounds(const TetMesh& got, const TetMesh& original, const std::vector<double>& bounds) {
    if (got.points.size() != original.points.size() || got.tets != original.tets) return "connectivity differs";
    for (std::size_t i = 0; i < got.points.size(); ++i) {
        for (int c = 0; c < 3; ++c) {
            if (!(std::fabs(got.points[i][c] - original.points[i][c]) <= bounds[c] * (1 + 1e-9))) {
                return "vertex " + std::to_string(i) + " coordinate " + std::to_string(c) + " outside the recorded bound";
            }
        }
    }
    std::size_t o = 3;
    for (std::size_t f = 0; f < got.point_fields.size() && f < original.point_fields.size(); ++f) {
        const auto& a = got.point_fields[f];
        const auto& b = original.point_fields[f];
        if (a.values.size() != b.values.size()) return "point field '" + a.name + "' size differs";
        for (std::size_t i = 0; i < a.values.size(); ++i) {
            const double bound = bounds[o + i % a.components];
            if (!(std::fabs(a.values[i] - b.values[i]) <= bound * (1 + 1e-9))) return "point field '" + a.name + "' outside the recorded bound";
        }
        o += a.components;
    }
    return "";
}

}  // namespace

VerifyReport Archive::verify(const TetMesh* original) const {
    VerifyReport r;
    const Impl& m = *impl_;
    const auto attempt = [&](const std::string& what, const auto& f) {
        try {
            f();
            r.checked.push_back(what);
            return true;
        } catch (const Error& e) {
            r.problems.push_back(what + ": " + e.what());
        } catch (const std::bad_alloc&) {
            r.problems.push_back(what + ": out of memory (damaged sizes?)");
        } catch (const std::exception& e) {
            // A hierarchy the writer's own code refuses (re-encoding for the level index): the
            // archive holds what no writer makes.
            r.problems.push_back(what + ": " + e.what());
        }
        return false;
    };
    // The level index's volume_change against the volumes of the replayed hierarchy (spec/FORMAT.md
    // 6). Summed in another order (or by another build: another compiler's rounding, fused
    // multiply-adds) they differ in the last bits: the comparison allows for float32 storage and
    // for a rounding of a billionth of the sums' absolute terms, far below what damage of the
    // column shows.
    // Endpoint placement (no vertex row ever changes) has a cheaper way to the same sums than
    // encoding every split again: each tet's life (archive_layout::endpoint_level_volumes).
    const auto check_volume_change = [&](const Progressive& p, const codec::ChunkEncoder& encoder) {
        std::vector<double> volumes;
        double magnitude = 0;
        if (!kept_vertex_changes(p.placement)) {
            volumes = archive_layout::endpoint_level_volumes(p, magnitude);
        } else {
            const codec::VolumeSum level0 = codec::level_volume(m.base_state(false, false));
            const std::vector<codec::VolumeSum> changes =
                archive_layout::split_volume_changes(p, encoder, static_cast<std::size_t>(m.splits_per_chunk));
            volumes = archive_layout::accumulated_volumes(level0.signed_sum, changes);
            magnitude = level0.magnitude;
            for (const codec::VolumeSum& d : changes) magnitude += d.magnitude;
        }
        const std::vector<float> expected = archive_layout::volume_change_column(volumes);
        const double finest = volumes.back();
        const double slack = finest != 0 ? 1e-9 * magnitude / std::fabs(finest) : 0.0;
        for (std::size_t k = 0; k < expected.size(); ++k) {
            const double stored = m.volume_change[k], want = expected[k];
            if (!(std::fabs(stored - want) <= 1e-6 * std::fabs(want) + slack)) {
                fail(m.path, "/ptet/levels/volume_change", "level " + std::to_string(k) + " says " + std::to_string(stored) +
                                                               ", the hierarchy's volumes give " + std::to_string(want));
            }
        }
    };
    // 1. Every chunk's checksum.
    std::size_t bad_chunks = 0;
    std::vector<std::uint8_t> bytes;
    for (std::size_t c = 0; c < m.chunk_count(); ++c) {
        try {
            m.chunk_bytes(c, bytes);
        } catch (const Error& e) {
            ++bad_chunks;
            r.problems.push_back(e.what());
        }
    }
    if (bad_chunks == 0) r.checked.push_back("CRC32 of all " + std::to_string(m.chunk_count()) + " vsplit chunks");
    // 2. The full replay: every chunk decoded, checkpoints and the level index against it.
    Progressive p;
    bool replayed = false;
    if (bad_chunks == 0) {
        // One replay serves the checkpoints, the input order and everything after.
        ReplayState replay;
        replayed = attempt("decoding every chunk from the base", [&] {
            replay = m.replay_from_base([&](std::size_t i, const std::vector<Tet>& level0, const ReplayState& s) {
                if (m.checkpoint_tets(i, level0, s) != s.tets) {
                    fail(m.path, m.checkpoint_name(i),
                         "checkpoint of level " + std::to_string(m.checkpoint_levels[i]) + " differs from the replay");
                }
            });
        });
        if (replayed) {
            replayed = attempt("input order permutations", [&] { p = m.progressive_from(std::move(replay)); });
        }
        if (replayed && !m.checkpoint_levels.empty()) {
            r.checked.push_back(std::to_string(m.checkpoint_levels.size()) + " checkpoints equal the replay" +
                                (m.finest_stored() ? " (the finest level's among them)" : ""));
        }
        if (replayed && m.finest_stored() && m.order_in_tables()) {
            // Format 6: the replay took its input order from the tables, and progressive_from checked
            // them whole (permutations) and against the base; the finest checkpoint was compared
            // with the replay above. Nothing else to compare them with.
            r.checked.push_back("input id tables (permutations that agree with the base; the replay's input order)");
        } else if (replayed && m.finest_stored()) {
            attempt("input id tables equal the replay's input order", [&] {
                const Progressive finest = m.finest_from_checkpoint();
                if (finest.input_tet != p.input_tet) {
                    fail(m.path, "/ptet/checkpoints/input_tets", "differs from the replay's input order");
                }
                if (finest.input_vertex != p.input_vertex) {
                    fail(m.path, "/ptet/checkpoints/input_vertices", "differs from the replay's input vertex order");
                }
            });
        }
    }
    {
        const h5::Group cp = m.top().open_group("checkpoints");
        std::size_t present = 0;
        for (const char* name : kFinestDatasetNames) present += cp.exists(name) ? 1 : 0;
        const std::size_t all = std::size(kFinestDatasetNames);
        if (present > 0 && present < all) {
            r.problems.push_back(m.path + ": /ptet/checkpoints: finest, input_tets, input_vertices and finest_crc32 go " +
                                 "together; " + std::to_string(all - present) + " of them missing, so the finest level is replayed" +
                                 (m.order_in_tables() ? " (in the input's tet order only with input_tets and finest_crc32)" : ""));
        }
    }
    attempt("level index", [&] {
        m.load_levels();
        if (replayed) {
            for (std::size_t k = 0; k < levels(); ++k) {
                if (m.level_tets[k] != p.level_tets[k]) {
                    fail(m.path, "/ptet/levels/tets", "level " + std::to_string(k) + " says " + std::to_string(m.level_tets[k]) +
                                                          " tets, the replay gives " + std::to_string(p.level_tets[k]));
                }
            }
        }
        const std::size_t L = levels();
        for (std::size_t f = 0; f < m.point_fields.size(); ++f) {
            for (std::size_t k = 1; k < L; ++k) {
                if (!(m.field_error[f * L + k] <= m.field_error[f * L + k - 1])) {
                    fail(m.path, "/ptet/levels/field_error", "field error grows toward finer levels at level " + std::to_string(k));
                }
            }
        }
        for (std::size_t k = 0; k < L; ++k) {
            if (!std::isfinite(m.volume_change[k]) || (k + 1 == L && m.volume_change[k] != 0)) {
                fail(m.path, "/ptet/levels/volume_change", "expected a finite change, 0 at the finest level; level " + std::to_string(k) +
                                                               " says " + std::to_string(m.volume_change[k]));
            }
        }
        if (!replayed) return;
        // The columns that follow from the hierarchy, recomputed as the writer computes them.
        std::vector<std::int64_t> offsets;
        for (std::size_t c = 0; c < m.chunk_count(); ++c) offsets.push_back(m.chunk(c, kByteOffset));
        const codec::ChunkEncoder encoder(p, m.layout);
        const archive_layout::DerivedLevelIndex derived =
            archive_layout::derived_level_index(p, encoder, static_cast<std::size_t>(m.splits_per_chunk), offsets);
        const h5::Group lv = m.top().open_group("levels");
        const auto compare = [&](const char* name, const std::vector<std::int64_t>& expected) {
            const auto stored = read_checked<std::int64_t>(lv, name, L, 0, m.path);
            for (std::size_t k = 0; k < L; ++k) {
                if (stored[k] != expected[k]) {
                    fail(m.path, std::string("/ptet/levels/") + name, "level " + std::to_string(k) + " says " + std::to_string(stored[k]) +
                                                                          ", the hierarchy gives " + std::to_string(expected[k]));
                }
            }
        };
        compare("vertices", derived.vertices);
        compare("chunk", derived.chunk);
        compare("split_in_chunk", derived.split_in_chunk);
        compare("byte_offset", derived.byte_offset);
        for (std::size_t i = 0; i < derived.field_error.size(); ++i) {
            if (m.field_error[i] != derived.field_error[i]) {
                fail(m.path, "/ptet/levels/field_error", "field " + std::to_string(i / L) + ", level " + std::to_string(i % L) + " says " +
                                                             std::to_string(m.field_error[i]) + ", the replay's values give " +
                                                             std::to_string(derived.field_error[i]));
            }
        }
        check_volume_change(p, encoder);
    });
    // The value columns' codings and recorded bounds (section 3.2).
    attempt("value columns", [&] {
        const h5::Group cols = m.top().open_group("columns");
        for (const bool vertex : {true, false}) {
            const auto& columns = vertex ? m.layout.vertex_columns : m.layout.cell_columns;
            const std::string prefix = vertex ? "vertex" : "cell";
            const std::size_t W = columns.size();
            // Origins and steps, W each (a quantized column's were checked on opening).
            (void)read_checked<double>(cols, prefix + "_origin", W, 0, m.path);
            const auto step = read_checked<double>(cols, prefix + "_step", W, 0, m.path);
            const auto bound = read_checked<double>(cols, prefix + "_error_bound", W, 0, m.path);
            for (std::size_t c = 0; c < W; ++c) {
                const bool quantized = columns[c].coding == codec::ValueCoding::quantized;
                const double expected = quantized ? step[c] / 2 : 0.0;
                if (!(bound[c] == expected)) {
                    fail(m.path, "/ptet/columns/" + prefix + "_error_bound", "column " + std::to_string(c) + " says " + std::to_string(bound[c]) +
                                                                                 ", its coding gives " + std::to_string(expected));
                }
            }
        }
    });
    // The checkpoint table: a checksum for each listed checkpoint, and the checkpoint itself.
    attempt("checkpoint table", [&] {
        const h5::Group cp = m.top().open_group("checkpoints");
        const std::size_t listed = m.listed_checkpoints();
        (void)read_checked<std::int64_t>(cp, "crc32", listed, 0, m.path);
        for (std::size_t i = 0; i < listed; ++i) {
            if (!cp.exists("tets_" + std::to_string(i))) fail(m.path, m.checkpoint_name(i), "listed in /ptet/checkpoints/levels, missing");
        }
        if (cp.exists("tets_" + std::to_string(listed))) {
            fail(m.path, "/ptet/checkpoints/tets_" + std::to_string(listed), "a checkpoint /ptet/checkpoints/levels does not list");
        }
    });
    // 3. The preview against its level.
    if (replayed) {
        attempt("preview /VTKHDF equals level " + std::to_string(m.preview_level), [&] {
            const TetMesh level = extract_level(p, static_cast<std::size_t>(m.preview_level));
            const h5::Group g = m.file.root().open_group("VTKHDF");
            const auto n = static_cast<std::uint64_t>(level.points.size()), t = static_cast<std::uint64_t>(level.tets.size());
            const auto points = read_checked<double>(g, "Points", n, 3, m.path);
            const auto conn = read_checked<std::int64_t>(g, "Connectivity", 4 * t, 0, m.path);
            for (std::size_t i = 0; i < n; ++i) {
                for (int c = 0; c < 3; ++c) {
                    if (std::memcmp(&points[i * 3 + c], &level.points[i][c], sizeof(double)) != 0) {
                        fail(m.path, "/VTKHDF/Points", "point " + std::to_string(i) + " differs from the level");
                    }
                }
            }
            for (std::size_t i = 0; i < t; ++i) {
                for (int c = 0; c < 4; ++c) {
                    if (conn[i * 4 + c] != level.tets[i][c]) fail(m.path, "/VTKHDF/Connectivity", "tet " + std::to_string(i) + " differs from the level");
                }
            }
            const h5::Group pd = g.open_group("PointData");
            for (const auto& f : level.point_fields) {
                const auto v = read_checked<double>(pd, f.name, n, f.components > 1 ? f.components : 0, m.path);
                if (!same_values(v, f.values)) fail(m.path, "/VTKHDF/PointData/" + f.name, "differs from the level");
            }
        });
    }
    // 4. The original.
    // The input's tagged triangles: their ids within the input's vertices, and with --against the
    // original's.
    const bool has_triangles = m.top().exists("triangles");
    const bool triangles_read = has_triangles && attempt("tagged triangles (/ptet/triangles)", [&] { p.input_triangles = m.input_triangles(); });
    // Every checkpoint's vertex of each of their corners (formats 6.3, 5.4; 5.4 the finest
    // level's too), which the levels below take down.
    if (replayed && triangles_read) {
        const h5::Group g = m.top().open_group("triangles");
        const std::size_t P = m.listed_checkpoints();
        const bool expected = m.triangle_corners_expected();
        std::vector<std::size_t> groups;  // as corners_name numbers them
        for (std::size_t i = 0; i < P; ++i) {
            if (expected || g.exists("checkpoint_" + std::to_string(i))) groups.push_back(i);
        }
        const bool finest = g.exists("finest") || (expected && !m.finest_stored());
        if (finest) groups.push_back(P);
        const bool unlisted = g.exists("checkpoint_" + std::to_string(P));
        if (!groups.empty() || unlisted) {
            const std::size_t checkpoints = groups.size() - (finest ? 1 : 0);
            const std::string what = checkpoints == 0 ? std::string("the finest level")
                                                      : std::to_string(checkpoints) + (checkpoints == 1 ? " checkpoint" : " checkpoints") +
                                                            (finest ? " and the finest level" : "");
            attempt("the corners of the tagged triangles at " + what, [&] {
                if (unlisted) {
                    fail(m.path, "/ptet/triangles/checkpoint_" + std::to_string(P), "the corners at a checkpoint /ptet/checkpoints/levels does not list");
                }
                std::vector<std::size_t> levels;
                for (std::size_t i : groups) levels.push_back(m.corners_level(i));
                const std::vector<std::vector<VertexId>> want = triangle_vertices_at(p, levels);
                for (std::size_t k = 0; k < groups.size(); ++k) {
                    const std::size_t i = groups[k];
                    const std::optional<std::vector<VertexId>> got = m.stored_corner_vertices(i);
                    if (!got) fail(m.path, m.corners_name(i), "missing (formats 6.3 and 5.4 keep them)");
                    for (std::size_t j = 0; j < got->size(); ++j) {
                        if ((*got)[j] != want[k][j]) {
                            fail(m.path, m.corners_name(i) + "/vertices", "entry " + std::to_string(j) + " is " + std::to_string((*got)[j]) +
                                                                            ", the hierarchy's vertex at level " + std::to_string(levels[k]) + " " +
                                                                            std::to_string(want[k][j]));
                        }
                    }
                }
            });
        }
    }
    if (original && replayed && (triangles_read || !has_triangles)) {
        attempt("finest level equals " + std::string(m.quantize_bits ? "the original within the quantization bound" : "the original exactly"), [&] {
            const TetMesh finest = restore_input(p);
            const std::string diff = m.quantize_bits ? within_bounds(finest, *original, m.load_vertex_bounds()) : first_difference(finest, *original);
            if (!diff.empty()) fail(m.path, "finest level", "differs from the original: " + diff);
        });
    }
    return r;
}

ArchiveSummary Archive::summary() const {
    const Impl& m = *impl_;
    ArchiveSummary s;
    s.version_major = m.major;
    s.version_minor = m.minor;
    const h5::Group& top = m.top();
    s.creator = top.string_attribute("creator");
    s.input_name = top.string_attribute("input_name");
    s.placement = top.string_attribute("placement");
    const h5::Group params = top.open_group("parameters");
    for (const auto& name : params.attribute_names()) s.parameters.push_back({name, params.string_attribute(name)});
    s.input_vertices = m.input_vertices;
    s.input_tets = m.input_tets;
    s.base_vertices = m.base_vertices;
    s.base_tets = m.base_tets;
    s.levels = m.splits + 1;
    s.chunks = static_cast<std::int64_t>(m.chunk_count());
    s.preview_level = m.preview_level;
    m.load_levels();
    s.preview_tets = m.level_tets[static_cast<std::size_t>(m.preview_level)];
    s.checkpoint_levels = m.checkpoint_levels;
    s.finest_checkpoint = m.finest_stored();
    s.quantize_bits = m.quantize_bits;
    s.error_bounds = m.load_vertex_bounds();
    for (const auto& f : m.point_fields) s.fields.push_back({f.name, f.components, false, f.labels});
    for (const auto& f : m.cell_fields) s.fields.push_back({f.name, f.components, true, f.labels});
    // Datasets of the preview linked to /base (a level-0 preview) are counted with the base.
    const auto group_bytes = [&](const h5::Group& g, bool skip_shared = false) {
        std::uint64_t total = 0;
        for (const auto& name : g.member_names()) {
            H5O_info_t info;
            if (H5Oget_info_by_name2(g.id(), name.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) < 0) continue;
            if (info.type == H5O_TYPE_DATASET && !(skip_shared && info.rc > 1)) total += g.open_dataset(name).storage_size();
        }
        return total;
    };
    s.base_bytes = group_bytes(top.open_group("base"));
    s.vsplit_bytes = top.open_group("vsplits").open_dataset("bytes").storage_size();
    s.checkpoint_bytes = group_bytes(top.open_group("checkpoints"));
    if (s.finest_checkpoint) {
        const h5::Group cp = top.open_group("checkpoints");
        for (std::size_t i = 0; i < kFinestDatasets; ++i) {
            s.finest_checkpoint_bytes += cp.open_dataset(kFinestDatasetNames[i]).storage_size();
        }
    }
    s.index_bytes = group_bytes(top.open_group("levels")) + top.open_group("vsplits").open_dataset("chunks").storage_size();
    if (top.exists("triangles")) {
        const h5::Group t = top.open_group("triangles");
        s.triangles = scalar_int(t, "count");
        s.triangle_bytes = group_bytes(t);
        for (const auto& name : t.member_names()) {
            if (name.rfind("checkpoint_", 0) == 0 || name == "finest") s.triangle_bytes += group_bytes(t.open_group(name));
        }
    }
    const h5::Group vtk = m.file.root().open_group("VTKHDF");
    s.preview_bytes = group_bytes(vtk, true) + group_bytes(vtk.open_group("PointData"), true) +
                      group_bytes(vtk.open_group("CellData"), true);
    const auto sb = top.open_group("vsplits").attribute<std::int64_t>("section_bytes");
    for (auto b : sb) s.vsplit_section_bytes.push_back(static_cast<std::uint64_t>(b));
    struct stat st;
    if (::stat(m.path.c_str(), &st) == 0) s.file_bytes = static_cast<std::uint64_t>(st.st_size);
    const std::uint64_t known = s.base_bytes + s.vsplit_bytes + s.checkpoint_bytes + s.index_bytes + s.preview_bytes + s.triangle_bytes;
    s.metadata_bytes = s.file_bytes > known ? s.file_bytes - known : 0;
    return s;
}

}  // namespace ptet
