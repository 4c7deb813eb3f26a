// spec/reader/ptet_reader.py is a second reader of the archive, written from spec/FORMAT.md alone
// (not from codec/ or format/). That it decodes every kind of archive ptet writes to the same
// levels, bit for bit, by every route, is what shows the spec to be a contract one can read
// from. Skipped, with a warning, where Python or its h5py is missing (scripts/setup.sh installs it).
#include "format/archive.h"
#include "tests/archive/archive_fixtures.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

using namespace ptet;

namespace {

// Debian's h5py is installed for the system interpreter, not for any other python on PATH.
const char* const kPython = "/usr/bin/python3";

std::string reader_script() { return std::string(PTET_SOURCE_DIR) + "/spec/reader/ptet_reader.py"; }

// What the reader writes: the level's vertex rows (x, y, z, then every point-field component),
// tets and cell rows, and for an archive with tagged triangles the level's (three corners and
// the tag each), as its command line documents.
struct Dump {
    std::int64_t vertices = 0, tets = 0, width = 0, cell_width = 0;
    std::vector<double> rows, cell_rows;
    std::vector<std::int64_t> corners;
    bool has_triangles = false;
    std::vector<std::int64_t> triangles;  // 4 a triangle
};

Dump read_dump(const std::string& path) {
    const std::string bytes = test::read_text(path);
    Dump d;
    std::size_t at = 0;
    const auto take = [&](void* out, std::size_t n) {
        if (at + n > bytes.size()) throw std::runtime_error(path + ": the dump ends early");
        if (n > 0) std::memcpy(out, bytes.data() + at, n);  // an empty array's data() may be null
        at += n;
    };
    char magic[8];
    take(magic, 8);
    if (std::memcmp(magic, "PTETDUMP", 8) != 0) throw std::runtime_error(path + ": not a dump");
    take(&d.vertices, 8);
    take(&d.tets, 8);
    take(&d.width, 8);
    take(&d.cell_width, 8);
    d.rows.resize(static_cast<std::size_t>(d.vertices * d.width));
    d.corners.resize(static_cast<std::size_t>(d.tets * 4));
    d.cell_rows.resize(static_cast<std::size_t>(d.tets * d.cell_width));
    take(d.rows.data(), d.rows.size() * 8);
    take(d.corners.data(), d.corners.size() * 8);
    take(d.cell_rows.data(), d.cell_rows.size() * 8);
    if (at < bytes.size()) {
        std::int64_t n = 0;
        take(&n, 8);
        if (n < 0 || static_cast<std::uint64_t>(n) > (bytes.size() - at) / 32) throw std::runtime_error(path + ": bad triangle count");
        d.has_triangles = true;
        d.triangles.resize(static_cast<std::size_t>(n) * 4);
        take(d.triangles.data(), d.triangles.size() * 8);
    }
    if (at != bytes.size()) throw std::runtime_error(path + ": bytes after the dump");
    return d;
}

// The same layout from ptet's own extraction; `triangles`: the archive has tagged triangles.
Dump dump_of(const TetMesh& m, bool triangles) {
    Dump d;
    d.has_triangles = triangles;
    for (std::size_t i = 0; i < m.triangles.size(); ++i) {
        d.triangles.insert(d.triangles.end(), m.triangles.corners[i].begin(), m.triangles.corners[i].end());
        d.triangles.push_back(m.triangles.tags[i]);
    }
    d.vertices = static_cast<std::int64_t>(m.vertex_count());
    d.tets = static_cast<std::int64_t>(m.tet_count());
    d.width = 3;
    for (const auto& f : m.point_fields) d.width += f.components;
    for (const auto& f : m.cell_fields) d.cell_width += f.components;
    for (std::size_t i = 0; i < m.vertex_count(); ++i) {
        d.rows.insert(d.rows.end(), m.points[i].begin(), m.points[i].end());
        for (const auto& f : m.point_fields) {
            for (int c = 0; c < f.components; ++c) d.rows.push_back(f.at(i, c));
        }
    }
    for (const auto& t : m.tets) d.corners.insert(d.corners.end(), t.begin(), t.end());
    for (std::size_t t = 0; t < m.tet_count(); ++t) {
        for (const auto& f : m.cell_fields) {
            for (int c = 0; c < f.components; ++c) d.cell_rows.push_back(f.at(t, c));
        }
    }
    return d;
}

// Bit for bit: NaN payloads and signed zeros count.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

std::string difference(const Dump& ours, const Dump& theirs) {
    std::ostringstream s;
    if (ours.vertices != theirs.vertices || ours.tets != theirs.tets || ours.width != theirs.width ||
        ours.cell_width != theirs.cell_width) {
        s << "counts: ptet " << ours.vertices << " vertices, " << ours.tets << " tets, " << ours.width << " + "
          << ours.cell_width << " columns; the spec reader " << theirs.vertices << ", " << theirs.tets << ", "
          << theirs.width << " + " << theirs.cell_width;
    } else if (ours.corners != theirs.corners) {
        std::size_t i = 0;
        while (ours.corners[i] == theirs.corners[i]) ++i;
        s << "tet " << i / 4 << " corner " << i % 4 << ": ptet " << ours.corners[i] << ", the spec reader " << theirs.corners[i];
    } else if (!same_bits(ours.rows, theirs.rows)) {
        s << "vertex rows differ";
    } else if (!same_bits(ours.cell_rows, theirs.cell_rows)) {
        s << "cell rows differ";
    } else if (ours.has_triangles != theirs.has_triangles || ours.triangles != theirs.triangles) {
        s << "tagged triangles: ptet " << ours.triangles.size() / 4 << ", the spec reader " << theirs.triangles.size() / 4
          << (ours.has_triangles == theirs.has_triangles ? " (or other ones)" : " (one has none at all)");
    }
    return s.str();
}

// One reading the spec reader is asked for: a level (or "finest": the input's order), a route.
struct Reading {
    std::string level;  // a number, or "finest"
    std::string route;  // "auto", "replay" or "cut"
};

// Runs the spec reader once for all `readings` of `archive`; false (after a warning) when it
// cannot run here. Each reading's dump goes to scratch/<index>.dump.
bool run_reader(const std::string& archive, const std::vector<Reading>& readings, const test::ScratchDir& scratch,
                test::RunResult& result) {
    if (!std::ifstream(kPython)) {
        WARN("no " << kPython << ": skipped");
        return false;
    }
    std::vector<std::string> args{reader_script(), archive};
    for (std::size_t i = 0; i < readings.size(); ++i) {
        args.push_back("--read");
        args.push_back(readings[i].level + ":" + readings[i].route + ":" + scratch.file(std::to_string(i) + ".dump"));
    }
    result = test::run_program(kPython, args);
    if (result.exit_code != 0 && (result.err.find("No module named 'h5py'") != std::string::npos ||
                                  result.err.find("No module named 'numpy'") != std::string::npos)) {
        WARN("h5py or numpy is not installed for " << kPython << ": skipped");
        return false;
    }
    return true;
}

// The readings of `archive` that cover it: the base, the first split, the middle, every
// checkpoint and its neighbours and the finest level, in the archive's order, each by the
// reader's own route choice, by the replay from the base and by the cut from above where there
// is one; and the finest level in the input's order.
std::vector<Reading> readings_of(const Archive& archive) {
    const ArchiveSummary s = archive.summary();
    const std::int64_t K = s.levels - 1;
    std::vector<std::int64_t> levels{0, 1, K / 2, K};
    for (std::int64_t L : s.checkpoint_levels) {
        if (L < K) levels.insert(levels.end(), {L - 1, L, L + 1});
    }
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    std::vector<Reading> readings;
    for (std::int64_t k : levels) {
        if (k < 0 || k > K) continue;
        readings.push_back({std::to_string(k), "auto"});
        readings.push_back({std::to_string(k), "replay"});
        // A cut needs a checkpoint above the level (the finest's counts when it is stored).
        const bool above = std::any_of(s.checkpoint_levels.begin(), s.checkpoint_levels.end(), [&](std::int64_t L) { return L > k; });
        if (above) readings.push_back({std::to_string(k), "cut"});
    }
    // The input's order: from the finest checkpoint and the tables when stored, else replayed
    // with section 4; by a replay from the base in either case.
    readings.push_back({"finest", "auto"});
    readings.push_back({"finest", "replay"});
    return readings;
}

// Every reading of `path` by the spec reader equals ptet's extraction of the same level.
void check_archive(const std::string& path) {
    const Archive archive = open_archive(path);
    const std::vector<Reading> readings = readings_of(archive);
    test::ScratchDir scratch("spec_reader");
    test::RunResult run;
    if (!run_reader(path, readings, scratch, run)) return;
    INFO(path << "\nthe spec reader said:\n" << run.err);
    REQUIRE(run.exit_code == 0);
    for (std::size_t i = 0; i < readings.size(); ++i) {
        const Reading& r = readings[i];
        INFO("level " << r.level << ", route " << r.route);
        const std::size_t level = r.level == "finest" ? archive.finest_level() : std::stoul(r.level);
        const Dump ours = dump_of(r.level == "finest" ? archive.extract(level) : archive.extract_renumbered(level),
                                  archive.summary().triangles > 0);
        const Dump theirs = read_dump(scratch.file(std::to_string(i) + ".dump"));
        CHECK(difference(ours, theirs) == "");
    }
}

}  // namespace

TEST_CASE("the spec reader decodes simplified meshes' archives as ptet does, every route", "[spec_reader]") {
    test::ScratchDir dir("spec_reader_cli");
    // The simplifier's own hierarchies: batches of independent splits, several chunks and
    // checkpoints, one point field (post) or two, one of three components (cylinder).
    struct Case {
        const char* mesh;
        std::vector<std::string> options;
    };
    const Case cases[] = {
        {"post.vtu", {"--ratio", "0.1", "--splits-per-chunk", "128", "--checkpoints", "0.3,0.6"}},
        {"post.vtu", {"--ratio", "0.1", "--splits-per-chunk", "128", "--fast-levels"}},
        {"cylinder.vtu", {"--ratio", "0.3", "--splits-per-chunk", "32", "--placement", "quadric", "--checkpoints", "0.5"}},
        {"cylinder.vtu", {"--ratio", "0.3", "--splits-per-chunk", "32", "--placement", "midpoint", "--fast-levels"}},
        {"torus.vtu", {"--ratio", "0.05", "--quantize", "24"}},
    };
    int n = 0;
    for (const Case& c : cases) {
        const std::string out = dir.file("a" + std::to_string(n++) + ".ptet.h5");
        std::vector<std::string> args{"simplify", test::data_path(c.mesh), "-o", out, "-q"};
        args.insert(args.end(), c.options.begin(), c.options.end());
        const test::RunResult r = test::run_ptet(args);
        INFO(c.mesh << ": " << r.err);
        REQUIRE(r.exit_code == 0);
        check_archive(out);
    }
}

TEST_CASE("the spec reader decodes a hierarchy with cell fields, stored and replayed alike", "[spec_reader]") {
    // Random collapses on a cube with a 3-component point field and a 2-component cell field.
    test::ScratchDir dir("spec_reader_cells");
    for (const Placement placement : {Placement::endpoint, Placement::midpoint}) {
        const Progressive p = test::random_progressive(4, 150, 7, placement);
        for (const bool fast : {false, true}) {
            ArchiveOptions options;
            options.splits_per_chunk = 16;
            options.checkpoint_fractions = {0.4};
            if (fast) options.finest_checkpoint = true;
            const std::string out = dir.file(std::string(placement_name(placement)) + (fast ? "_fast" : "") + ".ptet.h5");
            write_archive(out, p, options);
            check_archive(out);
        }
    }
}

TEST_CASE("the spec reader decodes every frozen golden archive, formats 1.0 to 6.0", "[spec_reader]") {
    for (const char* placement : {"endpoint", "midpoint"}) {
        for (const char* version : {"1", "2", "3", "4", "5", "5_1", "6"}) {
            check_archive(test::data_path(std::string("golden/cube2-") + placement + "-v" + version + ".ptet.h5"));
        }
    }
}

TEST_CASE("the spec reader gives every level the tagged triangles ptet gives it, formats 6.2, 5.3 and later", "[spec_reader][triangles]") {
    test::ScratchDir dir("spec_reader_triangles");
    for (const Placement placement : {Placement::endpoint, Placement::midpoint}) {
        Progressive p = test::random_progressive(4, 150, 41, placement);
        p.input_triangles = test::boundary_tagged_in_turn(restore_input(p), 3);
        for (const bool fast : {false, true}) {
            ArchiveOptions options;
            options.splits_per_chunk = 16;
            options.checkpoint_fractions = {0.4};
            options.finest_checkpoint = fast;
            const std::string out = dir.file(std::string(placement_name(placement)) + (fast ? "_fast" : "") + ".ptet.h5");
            write_archive(out, p, options);
            check_archive(out);
        }
        // The frozen goldens of both formats.
        for (const char* version : {"5_3", "6_2", "5_4", "6_3"}) {
            check_archive(test::data_path(std::string("golden/cube2-") + placement_name(placement) + "-v" + version + ".ptet.h5"));
        }
    }
}

TEST_CASE("the spec reader keeps NaN payloads, infinities and signed zeros as ptet does", "[spec_reader]") {
    TetMesh input = test::fielded_cube(3);
    auto& v = input.point_fields[0].values;
    v[1] = std::numeric_limits<double>::quiet_NaN();
    v[5] = -std::numeric_limits<double>::infinity();
    v[9] = -0.0;
    std::uint64_t payload = 0x7FF8000000ABCDEFull;  // a NaN with a payload of its own
    std::memcpy(&v[13], &payload, sizeof payload);
    test::ScratchDir dir("spec_reader_nan");
    for (const Placement placement : {Placement::endpoint, Placement::midpoint}) {
        const Progressive p = build_progressive(input, test::random_collapses(input, 60, 11, placement));
        ArchiveOptions options;
        options.splits_per_chunk = 8;
        const std::string out = dir.file(std::string(placement_name(placement)) + ".ptet.h5");
        write_archive(out, p, options);
        check_archive(out);
    }
}

TEST_CASE("the spec reader decodes archives that name values, formats 5.2 and 6.1, ignoring the names", "[spec_reader]") {
    TetMesh input = test::fielded_cube(3);
    input.cell_fields.push_back({"gmsh:physical", 1, std::vector<double>(input.tets.size(), 3), {{3, "solid"}}});
    test::ScratchDir dir("spec_reader_labels");
    const Progressive p = build_progressive(input, test::random_collapses(input, 60, 12, Placement::endpoint));
    for (const bool fast : {false, true}) {
        ArchiveOptions options;
        options.splits_per_chunk = 8;
        options.finest_checkpoint = fast;
        const std::string out = dir.file(fast ? "fast.ptet.h5" : "plain.ptet.h5");
        write_archive(out, p, options);
        REQUIRE(open_archive(out).summary().version_minor == (fast ? 1 : 2));
        check_archive(out);
    }
}

// Collapses that make the split forest wide and deep: `fan` neighbours collapsed one after the
// other onto vertex `hub` (one vertex with that many children), then a chain of `chain`
// collapses, each vertex onto a neighbour of it that the next collapse removes (a path that
// deep). The archive must store any hierarchy, whatever its geometry.
CollapseSequence fan_and_chain(const TetMesh& mesh, VertexId hub, std::size_t fan, std::size_t chain) {
    std::vector<Tet> tets = mesh.tets;
    CollapseSequence seq;
    const auto neighbour_of = [&](VertexId x) {
        for (const Tet& t : tets) {
            if (std::find(t.begin(), t.end(), x) == t.end()) continue;
            for (VertexId w : t) {
                if (w != x) return w;
            }
        }
        return VertexId{-1};
    };
    const auto collapse = [&](VertexId removed, VertexId kept) {
        seq.collapses.push_back({removed, kept});
        tets = test::collapse_naively(tets, removed, kept);
    };
    for (std::size_t i = 0; i < fan; ++i) {
        const VertexId w = neighbour_of(hub);
        if (w < 0) break;
        collapse(w, hub);
    }
    VertexId current = neighbour_of(hub);
    for (std::size_t i = 0; i < chain && current >= 0; ++i) {
        VertexId next = -1;
        for (const Tet& t : tets) {  // a neighbour other than the hub, so the chain walks away
            if (std::find(t.begin(), t.end(), current) == t.end()) continue;
            for (VertexId w : t) {
                if (w != current && w != hub) next = w;
            }
            if (next >= 0) break;
        }
        if (next < 0) break;
        collapse(current, next);
        current = next;
    }
    return seq;
}

TEST_CASE("the spec reader decodes a forest 40 children wide and 40 splits deep, and non-finite coordinates", "[spec_reader]") {
    // Checkpoint 3 codes child indices and path lengths of 31 or more with an escape and 32 raw
    // bits; a tet with a non-finite coordinate orders its corners without an orientation.
    TetMesh input = test::fielded_cube(5);
    input.points[7][1] = std::numeric_limits<double>::quiet_NaN();
    input.points[100][2] = std::numeric_limits<double>::infinity();
    const CollapseSequence seq = fan_and_chain(input, 108, 40, 40);
    REQUIRE(seq.collapses.size() == 80);
    const Progressive p = build_progressive(input, seq);
    test::ScratchDir dir("spec_reader_forest");
    for (const bool fast : {false, true}) {
        ArchiveOptions options;
        options.splits_per_chunk = 16;
        options.checkpoint_fractions = {0.5};
        options.finest_checkpoint = fast;
        const std::string out = dir.file(fast ? "fast.ptet.h5" : "default.ptet.h5");
        write_archive(out, p, options);
        check_archive(out);
    }
}

TEST_CASE("the spec reader reads a newer minor version of its major, and refuses a newer major", "[spec_reader]") {
    test::ScratchDir dir("spec_reader_versions");
    ArchiveOptions options;
    options.splits_per_chunk = 8;
    options.finest_checkpoint = true;
    const auto relabelled = [&](const std::string& name, int major, int minor) {
        const std::string path = dir.file(name);
        write_archive(path, test::random_progressive(3, 40, 5), options);
        const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        REQUIRE(file >= 0);
        const hid_t group = H5Gopen2(file, "/ptet", H5P_DEFAULT);
        const hid_t attribute = H5Aopen(group, "format_version", H5P_DEFAULT);
        const std::int32_t version[2] = {major, minor};
        const herr_t written = H5Awrite(attribute, H5T_NATIVE_INT32, version);
        H5Aclose(attribute);
        H5Gclose(group);
        H5Fclose(file);
        REQUIRE(written >= 0);
        return path;
    };
    check_archive(relabelled("minor.ptet.h5", kArchiveFormatMajor, 9));

    const std::string major = relabelled("major.ptet.h5", kArchiveFormatMajor + 1, 0);
    REQUIRE_THROWS(open_archive(major));
    test::RunResult run;
    if (!run_reader(major, {{"finest", "auto"}}, dir, run)) return;
    INFO(run.err);
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.err, Catch::Contains(std::to_string(kArchiveFormatMajor + 1)));
    CHECK(run.err.find("Traceback") == std::string::npos);
}

TEST_CASE("the spec reader refuses a damaged chunk by name", "[spec_reader]") {
    test::ScratchDir dir("spec_reader_damage");
    const std::string path = dir.file("a.ptet.h5");
    ArchiveOptions options;
    options.splits_per_chunk = 8;
    write_archive(path, test::random_progressive(3, 40, 3), options);
    // One byte of /ptet/vsplits/bytes (contiguous, unfiltered) flipped in the file itself: the
    // CRC-32 of the chunk holding it no longer holds.
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hid_t bytes = H5Dopen2(file, "/ptet/vsplits/bytes", H5P_DEFAULT);
    const haddr_t offset = H5Dget_offset(bytes);
    const hsize_t size = H5Dget_storage_size(bytes);
    H5Dclose(bytes);
    H5Fclose(file);
    REQUIRE(offset != HADDR_UNDEF);
    REQUIRE(size > 16);
    std::string data = test::read_text(path);
    data[static_cast<std::size_t>(offset + size / 2)] ^= 0x10;
    const std::string damaged = dir.file("damaged.ptet.h5");
    test::write_text(damaged, data);
    const Archive archive = open_archive(damaged);
    REQUIRE_THROWS(archive.extract_renumbered(archive.finest_level()));

    test::RunResult run;
    if (!run_reader(damaged, {{std::to_string(archive.finest_level()), "replay"}}, dir, run)) return;
    INFO(run.err);
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.err, Catch::Contains("chunk"));
    CHECK(run.err.find("Traceback") == std::string::npos);
}
