// Damaged archives: truncated chunks, flipped bytes, missing pieces, unknown versions. Each
// must give a ptet::Error with a message, never a crash and never a silently wrong mesh.
#include "codec/bytes.h"
#include "codec/decoder.h"
#include "codec/encoder.h"
#include "common/error.h"
#include "common/reused_thread.h"
#include "format/archive.h"
#include "format/layout.h"
#include "mesh/geometry.h"
#include "simplify/simplify.h"
#include "tests/archive/archive_fixtures.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <random>

using namespace ptet;

namespace {

// Open, extract the finest level and a middle one: either an error, or exactly the truth.
enum class Outcome { error, intact };
Outcome read_back(const std::string& path, const Progressive& p, std::string& message) {
    try {
        const Archive a = open_archive(path);
        const TetMesh finest = a.extract(a.finest_level());
        const std::size_t mid = a.finest_level() / 2;
        const TetMesh middle = a.extract_renumbered(mid);
        const std::string d1 = first_difference(finest, restore_input(p));
        const std::string d2 = first_difference(middle, extract_level(p, mid));
        if (!d1.empty() || !d2.empty()) {
            message = "silently wrong mesh: " + d1 + " / " + d2;
            return Outcome::intact;  // reported through `message`
        }
        const VerifyReport r = a.verify();
        if (!r.ok()) {
            message = "";
            return Outcome::error;
        }
        return Outcome::intact;
    } catch (const Error& e) {
        message = e.what();
        return Outcome::error;
    }
}

std::size_t find_bytes(const std::string& haystack, const std::string& needle) { return haystack.find(needle); }

// The whole of an open one-dimensional u8 dataset.
std::vector<std::uint8_t> read_bytes(hid_t dataset) {
    const hid_t space = H5Dget_space(dataset);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(space, &n, nullptr);
    H5Sclose(space);
    std::vector<std::uint8_t> data(n);
    H5Dread(dataset, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    return data;
}

// A copy of the archive at `path`, written to `copy` and changed through HDF5 by f(file).
template <class F>
std::string modified_copy(const std::string& path, const std::string& copy, const F& f) {
    test::write_text(copy, test::read_text(path));
    const hid_t file = H5Fopen(copy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    f(file);
    H5Fclose(file);
    return copy;
}

// For modified_copy: /ptet@format_version set to {major, minor}.
auto set_version(int major, int minor) {
    return [major, minor](hid_t file) {
        const hid_t g = H5Gopen2(file, "/ptet", H5P_DEFAULT);
        const hid_t attr = H5Aopen(g, "format_version", H5P_DEFAULT);
        const std::int32_t v[2] = {major, minor};
        H5Awrite(attr, H5T_NATIVE_INT32, v);
        H5Aclose(attr);
        H5Gclose(g);
    };
}

}  // namespace

TEST_CASE("every truncation of a vsplit chunk is refused by the decoder", "[archive][damage]") {
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    const Progressive p = test::random_progressive(2, 14, 3, placement);
    const codec::StreamLayout layout = codec::lossless_layout(p);
    const codec::ChunkEncoder encoder(p, layout);
    const codec::ReplayState start = encoder.initial_state();
    codec::ReplayState s = start;
    const std::vector<std::uint8_t> chunk = encoder.encode(s, p.splits());
    {
        codec::ReplayState ok = start;
        codec::decode_chunk(chunk.data(), chunk.size(), layout, codec::whole_stream_expect(p), ok, p.splits(), "chunk");
        CHECK(ok.tets == p.mesh.tets);
    }
    for (std::size_t n = 0; n < chunk.size(); ++n) {
        codec::ReplayState t = start;
        INFO("truncated to " << n << " of " << chunk.size() << " bytes");
        CHECK_THROWS_AS(codec::decode_chunk(chunk.data(), n, layout, codec::whole_stream_expect(p), t, p.splits(), "chunk"), Error);
    }
    // A byte more is refused too.
    std::vector<std::uint8_t> longer = chunk;
    longer.push_back(0);
    codec::ReplayState t = start;
    CHECK_THROWS_AS(codec::decode_chunk(longer.data(), longer.size(), layout, codec::whole_stream_expect(p), t, p.splits(), "chunk"), Error);
}

TEST_CASE("random byte flips in a vsplit chunk never crash the decoder", "[archive][damage]") {
    const Progressive p = test::random_progressive(2, 14, 8, Placement::midpoint);
    const codec::StreamLayout layout = codec::lossless_layout(p);
    const codec::ChunkEncoder encoder(p, layout);
    const codec::ReplayState start = encoder.initial_state();
    codec::ReplayState s = start;
    const std::vector<std::uint8_t> chunk = encoder.encode(s, p.splits());
    std::mt19937 rng(1234);
    int refused = 0;
    for (int trial = 0; trial < 400; ++trial) {
        std::vector<std::uint8_t> bad = chunk;
        bad[rng() % bad.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        codec::ReplayState t = start;
        try {
            codec::decode_chunk(bad.data(), bad.size(), layout, codec::whole_stream_expect(p), t, p.splits(), "chunk");
        } catch (const Error&) {
            ++refused;
        }
    }
    // Without the archive's CRC some flips decode to other meshes; the point is no crash.
    CHECK(refused > 0);
}

TEST_CASE("a chunk of another stream major version, or with the sections a format 6 archive leaves empty, is refused", "[archive][damage]") {
    const Progressive p = test::random_progressive(2, 6, 3);
    const codec::StreamLayout layout = codec::lossless_layout(p);
    const codec::ChunkEncoder encoder(p, layout);
    codec::ReplayState s = encoder.initial_state();
    const codec::ReplayState start = s;
    std::vector<std::uint8_t> chunk = encoder.encode(s, p.splits());
    // A chunk the archive says is of an older stream than it is.
    codec::ChunkExpect old = codec::whole_stream_expect(p);
    codec::ReplayState t = start;
    for (std::uint8_t major : {1, 2, 3}) {
        old.stream_major = major;
        t = start;
        CHECK_THROWS_WITH(codec::decode_chunk(chunk.data(), chunk.size(), layout, old, t, p.splits(), "chunk"),
                          Catch::Contains("archive of stream " + std::to_string(major) + ".x"));
    }
    // Format 6 keeps the input order in its tables: sections 4 and 5 must be empty, and a replay
    // that wants input vertex ids must be given the vertex table.
    codec::ChunkExpect tables = codec::whole_stream_expect(p);
    tables.order_in_tables = true;
    t = start;
    CHECK_THROWS_WITH(codec::decode_chunk(chunk.data(), chunk.size(), layout, tables, t, p.splits(), "chunk"),
                      Catch::Contains("section 4 holds"));
    {
        codec::ChunkEncoder table_encoder(p, layout);
        table_encoder.leave_input_order_to_tables();
        codec::ReplayState e = table_encoder.initial_state();
        const std::vector<std::uint8_t> lean = table_encoder.encode(e, p.splits());
        t = start;
        CHECK_THROWS_WITH(codec::decode_chunk(lean.data(), lean.size(), layout, tables, t, p.splits(), "chunk"),
                          Catch::Contains("not given"));
        const std::vector<std::int32_t> ids(p.input_vertex.begin(), p.input_vertex.end());
        tables.input_vertex_table = &ids;
        t = start;
        t.input_order = false;
        codec::decode_chunk(lean.data(), lean.size(), layout, tables, t, p.splits(), "chunk");
        CHECK(t.tets == p.mesh.tets);
        CHECK(t.input_vertex == p.input_vertex);
        const std::vector<std::int32_t> short_ids(ids.begin(), ids.end() - 1);
        tables.input_vertex_table = &short_ids;
        t = start;
        t.input_order = false;
        CHECK_THROWS_WITH(codec::decode_chunk(lean.data(), lean.size(), layout, tables, t, p.splits(), "chunk"),
                          Catch::Contains("no entry in the input vertex table"));
    }
    chunk[4] = codec::kStreamMajor + 1;
    t = start;
    CHECK_THROWS_WITH(codec::decode_chunk(chunk.data(), chunk.size(), layout, codec::whole_stream_expect(p), t, p.splits(), "chunk"),
                      Catch::Contains("version " + std::to_string(codec::kStreamMajor + 1) + ".0"));
    chunk[4] = 0;
    t = start;
    CHECK_THROWS_WITH(codec::decode_chunk(chunk.data(), chunk.size(), layout, codec::whole_stream_expect(p), t, p.splits(), "chunk"),
                      Catch::Contains("version 0.0"));
}

TEST_CASE("flipped bytes anywhere in an archive give an error or the right mesh", "[archive][damage]") {
    const Progressive p = test::random_progressive(3, 40, 77, Placement::midpoint);
    const bool finest = GENERATE(false, true);  // with the finest level stored and its input tet table
    INFO("finest level stored: " << finest);
    test::ScratchDir dir("damage");
    const std::string good = dir.file("good.ptet.h5");
    ArchiveOptions o;
    o.splits_per_chunk = 8;
    o.checkpoint_fractions = {0.3, 0.6};
    o.finest_checkpoint = finest;
    write_archive(good, p, o);
    const std::string bytes = test::read_text(good);
    const std::size_t stream = find_bytes(bytes, "PTVS");
    REQUIRE(stream != std::string::npos);

    struct Region {
        const char* name;
        std::size_t begin, end;
    };
    std::vector<Region> regions = {{"superblock", 0, 96},
                                   {"vsplit stream", stream, std::min(bytes.size(), stream + 400)},
                                   {"whole file", 0, bytes.size()}};
    if (finest) {
        const std::size_t table = find_bytes(bytes, "PTIT"), checkpoint = bytes.rfind("PTCP");
        REQUIRE(table != std::string::npos);
        REQUIRE(checkpoint != std::string::npos);
        regions.push_back({"finest checkpoint", checkpoint, std::min(bytes.size(), checkpoint + 200)});
        regions.push_back({"input tet table", table, std::min(bytes.size(), table + 100)});
    }
    std::mt19937 rng(99);
    const std::string bad = dir.file("bad.ptet.h5");
    for (const Region& r : regions) {
        int errors = 0, intact = 0;
        for (int trial = 0; trial < 60; ++trial) {
            std::string copy = bytes;
            const std::size_t at = r.begin + rng() % (r.end - r.begin);
            copy[at] = static_cast<char>(copy[at] ^ (1 << (rng() % 8)));
            test::write_text(bad, copy);
            std::string message;
            INFO(r.name << ": flip at byte " << at);
            const Outcome outcome = read_back(bad, p, message);
            CHECK(message.find("silently wrong") == std::string::npos);
            if (outcome == Outcome::error) {
                ++errors;
            } else {
                ++intact;
            }
        }
        INFO(r.name << ": " << errors << " errors, " << intact << " intact");
        CHECK(errors > 0);
    }
}

TEST_CASE("a missing chunk, checkpoint or group is reported", "[archive][damage]") {
    const Progressive p = test::random_progressive(3, 40, 31);
    test::ScratchDir dir("damage");
    const std::string path = dir.file("a.ptet.h5");
    ArchiveOptions o;
    o.splits_per_chunk = 8;
    o.checkpoint_fractions = {0.5};
    write_archive(path, p, o);
    const Archive intact = open_archive(path);
    REQUIRE(intact.summary().checkpoint_levels.size() == 1);
    const auto modify = [&](const std::string& name, const auto& f) { return modified_copy(path, dir.file(name), f); };
    SECTION("the last chunk's bytes are gone") {
        const std::string copy = modify("short.ptet.h5", [](hid_t file) {
            const hid_t d = H5Dopen2(file, "/ptet/vsplits/bytes", H5P_DEFAULT);
            const std::vector<std::uint8_t> data = read_bytes(d);
            H5Dclose(d);
            H5Ldelete(file, "/ptet/vsplits/bytes", H5P_DEFAULT);
            const hsize_t m = data.size() - 20;
            const hid_t s2 = H5Screate_simple(1, &m, nullptr);
            const hid_t d2 = H5Dcreate2(file, "/ptet/vsplits/bytes", H5T_STD_U8LE, s2, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
            H5Dwrite(d2, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
            H5Dclose(d2);
            H5Sclose(s2);
        });
        CHECK_THROWS_WITH(open_archive(copy), Catch::Contains("chunk"));
    }
    SECTION("the checkpoint is gone") {
        const std::string copy = modify("nocp.ptet.h5", [](hid_t file) { H5Ldelete(file, "/ptet/checkpoints/tets_0", H5P_DEFAULT); });
        const Archive a = open_archive(copy);
        CHECK_THROWS_WITH(a.extract(a.finest_level() - 1), Catch::Contains("tets_0"));
        CHECK(identical(a.extract(1), extract_level(p, 1)));  // levels below it are still there
        CHECK(!a.verify().ok());
    }
    SECTION("a later chunk's heads or input order are damaged behind a valid checksum") {
        // Both are decoded apart from the topology (on the second thread where there is one):
        // their errors must still come out of the extraction, naming the chunk.
        const int section = GENERATE(0, 4);  // heads, input order
        INFO("section " << section);
        const std::string copy = modify("section.ptet.h5", [section](hid_t file) {
            const hid_t d = H5Dopen2(file, "/ptet/vsplits/bytes", H5P_DEFAULT);
            std::vector<std::uint8_t> data = read_bytes(d);
            const hid_t t = H5Dopen2(file, "/ptet/vsplits/chunks", H5P_DEFAULT);
            const hid_t table_space = H5Dget_space(t);
            hsize_t dims[2] = {0, 0};
            H5Sget_simple_extent_dims(table_space, dims, nullptr);
            std::vector<std::int64_t> table(dims[0] * dims[1]);
            H5Dread(t, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, table.data());
            // Chunk 2: the second byte of the section's range coder inverted (its first byte
            // carries nothing; stream 5's section 4 starts with the range-coded part's length),
            // and the chunk's checksum made to match.
            const std::size_t row = 2 * dims[1];
            const auto offset = static_cast<std::size_t>(table[row]), size = static_cast<std::size_t>(table[row + 1]);
            codec::ByteReader in(data.data() + offset, size, "chunk 2");
            in.take(6);
            for (int i = 0; i < 4; ++i) in.varint();
            for (int i = 0; i < section; ++i) in.take(in.varint());
            REQUIRE(in.varint() >= 2);  // the section's length
            if (section == 4) REQUIRE(in.varint() >= 2);  // its range-coded part's
            data[offset + in.position() + 1] ^= 0xFF;
            table[row + 2] = static_cast<std::int64_t>(archive_layout::crc32_of(data.data() + offset, size));
            H5Dwrite(d, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
            H5Dwrite(t, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, table.data());
            H5Sclose(table_space);
            H5Dclose(t);
            H5Dclose(d);
        });
        const Archive a = open_archive(copy);
        CHECK_THROWS_WITH(a.extract(a.finest_level()), Catch::Contains("chunk 2"));
        if (section == 0) {
            CHECK_THROWS_WITH(a.extract(3 * 8 + 1), Catch::Contains("chunk 2"));
        } else {
            // The input order serves the finest level only.
            CHECK(identical(a.extract(3 * 8 + 1), extract_level(p, 3 * 8 + 1)));
        }
        CHECK(identical(a.extract(2 * 8), extract_level(p, 2 * 8)));  // levels before it are still there
        CHECK(!a.verify().ok());
    }
    SECTION("the level index's tet counts disagree with the chunk table") {
        // Rewritten, so that HDF5's checksums hold: only the counts' own rule can tell.
        const std::size_t level = GENERATE(5, 8, 17);  // within a chunk, a chunk's first, the last chunk's
        INFO("level " << level);
        const std::string copy = modify("counts.ptet.h5", [&](hid_t file) {
            const hid_t d = H5Dopen2(file, "/ptet/levels/tets", H5P_DEFAULT);
            std::vector<std::int64_t> tets(p.level_tets.begin(), p.level_tets.end());
            tets[level] = tets.back() + 1;
            H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, tets.data());
            H5Dclose(d);
        });
        const Archive a = open_archive(copy);
        CHECK_THROWS_WITH(a.level_with_tets(p.level_tets[level]), Catch::Contains("/ptet/levels/tets"));
        CHECK_THROWS_WITH(open_archive(copy).level_info(0), Catch::Contains("/ptet/levels/tets"));
    }
    SECTION("the base points hold fewer chunks than their extent") {
        // HDF5 reads fill values (zeros) for chunks never written: a mesh of them would be silently
        // wrong, and a small file could claim any number of vertices.
        const std::string copy = modify("unwritten.ptet.h5", [](hid_t file) {
            const hid_t d = H5Dopen2(file, "/ptet/base/points", H5P_DEFAULT);
            const hid_t space = H5Dget_space(d);
            hsize_t dims[2] = {0, 0};
            H5Sget_simple_extent_dims(space, dims, nullptr);
            std::vector<double> points(dims[0] * dims[1]);
            H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, points.data());
            H5Dclose(d);
            H5Ldelete(file, "/ptet/base/points", H5P_DEFAULT);
            const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
            const hsize_t chunk[2] = {1, 3};
            H5Pset_chunk(dcpl, 2, chunk);
            H5Pset_deflate(dcpl, 6);
            const hid_t d2 = H5Dcreate2(file, "/ptet/base/points", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
            const hsize_t start[2] = {0, 0}, count[2] = {1, 3};  // the first point only
            H5Sselect_hyperslab(space, H5S_SELECT_SET, start, nullptr, count, nullptr);
            const hid_t memory = H5Screate_simple(2, count, nullptr);
            H5Dwrite(d2, H5T_NATIVE_DOUBLE, memory, space, H5P_DEFAULT, points.data());
            H5Sclose(memory);
            H5Dclose(d2);
            H5Pclose(dcpl);
            H5Sclose(space);
        });
        const Archive a = open_archive(copy);
        CHECK_THROWS_WITH(a.extract(0), Catch::Contains("/ptet/base/points") && Catch::Contains("chunks are missing"));
        CHECK_THROWS_WITH(a.extract(a.finest_level()), Catch::Contains("chunks are missing"));
        CHECK(!a.verify().ok());
    }
    SECTION("the vsplit group is gone") {
        const std::string copy = modify("novs.ptet.h5", [](hid_t file) { H5Ldelete(file, "/ptet/vsplits", H5P_DEFAULT); });
        CHECK_THROWS_WITH(open_archive(copy), Catch::Contains("/ptet/vsplits"));
    }
    SECTION("a newer major version is refused, a newer minor version read") {
        const std::string major = modify("v7.ptet.h5", set_version(7, 0));
        CHECK_THROWS_WITH(open_archive(major), Catch::Contains("format version 7.0"));
        const std::string minor = modify("v5_9.ptet.h5", set_version(5, 9));
        const Archive a = open_archive(minor);
        CHECK(identical(a.extract(a.finest_level()), restore_input(p)));
        // Format n names stream-n chunks (and format 1 an i32 /base/tets): a file relabelled
        // older is refused, not misread.
        const std::string older = modify("v1_0.ptet.h5", set_version(1, 0));
        CHECK_THROWS_AS(open_archive(older).extract(a.finest_level()), Error);
        const std::string v2 = modify("v2_0.ptet.h5", set_version(2, 0));
        CHECK_THROWS_WITH(open_archive(v2).extract(a.finest_level()), Catch::Contains("archive of stream 2.x"));
        const std::string v3 = modify("v3_0.ptet.h5", set_version(3, 0));
        CHECK_THROWS_WITH(open_archive(v3).extract(a.finest_level()), Catch::Contains("archive of stream 3.x"));
    }
    SECTION("a file that is no archive") {
        test::write_text(dir.file("text.ptet.h5"), "not hdf5 at all");
        CHECK_THROWS_AS(open_archive(dir.file("text.ptet.h5")), Error);
        CHECK_THROWS_AS(open_archive(dir.file("missing.ptet.h5")), Error);
    }
}

TEST_CASE("names of values that do not name a whole number, or on a field of several components, are refused", "[archive][damage]") {
    TetMesh input = test::fielded_cube(2);
    input.cell_fields.push_back({"gmsh:physical", 1, std::vector<double>(input.tets.size(), 4), {{4, "solid"}}});
    const Progressive p = build_progressive(input, test::random_collapses(input, 10, 3, Placement::endpoint));
    test::ScratchDir dir("damage-labels");
    const std::string path = dir.file("a.ptet.h5");
    write_archive(path, p);
    REQUIRE(open_archive(path).summary().fields.back().labels.size() == 1);
    const auto with_attribute = [](const char* group, const char* name) {
        return [group, name](hid_t file) {
            const hid_t g = H5Gopen2(file, group, H5P_DEFAULT);
            const hid_t type = H5Tcopy(H5T_C_S1);
            H5Tset_size(type, 1);
            const hid_t space = H5Screate(H5S_SCALAR);
            const hid_t a = H5Acreate2(g, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
            H5Awrite(a, type, "x");
            H5Aclose(a);
            H5Sclose(space);
            H5Tclose(type);
            H5Gclose(g);
        };
    };
    for (const char* bad : {"x", "4x", "04", "+4", " 4", "3000000000"}) {
        INFO("attribute '" << bad << "'");
        const std::string copy = modified_copy(path, dir.file("bad.ptet.h5"), with_attribute("/ptet/cell_fields/1/labels", bad));
        CHECK_THROWS_WITH(open_archive(copy), Catch::Contains("/ptet/cell_fields/1/labels") &&
                                                  Catch::Contains("expected attributes named by whole numbers that fit an int32"));
    }
    // Names on the 3-component point field, velocity (the second: the cube's own comes first).
    REQUIRE(open_archive(path).summary().fields[1].components == 3);
    const std::string copy = modified_copy(path, dir.file("wide.ptet.h5"), [&](hid_t file) {
        const hid_t g = H5Gcreate2(file, "/ptet/point_fields/1/labels", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        REQUIRE(g >= 0);
        H5Gclose(g);
        with_attribute("/ptet/point_fields/1/labels", "1")(file);
    });
    CHECK_THROWS_WITH(open_archive(copy), Catch::Contains("expected value names only on a field of one component, found 3"));
}

TEST_CASE("a damaged or missing finest checkpoint or input id table: the finest level is replayed, or the error names the table",
          "[archive][damage]") {
    const Progressive p = test::random_progressive(3, 40, 37);
    const TetMesh input = restore_input(p);
    test::ScratchDir dir("damage");
    const std::string path = dir.file("a.ptet.h5");
    ArchiveOptions o;
    o.splits_per_chunk = 8;
    o.finest_checkpoint = true;
    write_archive(path, p, o);
    REQUIRE(open_archive(path).summary().finest_checkpoint);
    REQUIRE(open_archive(path).summary().version_major == 6);  // the tables are the only input order
    const auto modify = [&](const std::string& name, const auto& f) { return modified_copy(path, dir.file(name), f); };
    const auto flip = [](const char* name) {
        return [name](hid_t file) {
            const hid_t d = H5Dopen2(file, name, H5P_DEFAULT);
            std::vector<std::uint8_t> data = read_bytes(d);
            data[data.size() / 2] ^= 0x10;
            H5Dwrite(d, H5T_NATIVE_UCHAR, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
            H5Dclose(d);
        };
    };
    const auto problems = [](const VerifyReport& r) {
        std::string all;
        for (const auto& x : r.problems) all += x + "\n";
        return all;
    };
    SECTION("a flipped byte in the finest checkpoint") {
        const Archive a = open_archive(modify("cp.ptet.h5", flip("/ptet/checkpoints/finest")));
        CHECK(identical(a.extract(a.finest_level()), input));
        CHECK(identical(a.extract_renumbered(a.finest_level() - 1), extract_level(p, a.finest_level() - 1)));
        const VerifyReport r = a.verify();
        CHECK(!r.ok());
        CHECK_THAT(problems(r), Catch::Contains("/ptet/checkpoints/finest"));
    }
    SECTION("a flipped byte in an input id table: the input's order is lost, every level of the hierarchy is not") {
        const std::string name = GENERATE(std::string("input_tets"), std::string("input_vertices"));
        const std::string dataset = "/ptet/checkpoints/" + name;
        const Archive a = open_archive(modify("table.ptet.h5", flip(dataset.c_str())));
        CHECK_THROWS_WITH(a.extract(a.finest_level()), Catch::Contains(dataset) && Catch::Contains("damaged"));
        // Every other level, those a replay reaches from a checkpoint too (without the vertex
        // table they are cut from the finest checkpoint instead).
        for (std::size_t level = 0; level < a.finest_level(); ++level) {
            INFO("level " << level);
            CHECK(identical(a.extract(level), extract_level(p, level)));
        }
        if (name == "input_tets") CHECK(identical(a.extract_renumbered(a.finest_level()), extract_level(p, a.finest_level())));
        const VerifyReport r = a.verify(&input);
        CHECK(!r.ok());
        CHECK_THAT(problems(r), Catch::Contains(name));
    }
    SECTION("the input tet table is gone") {
        const Archive a = open_archive(
            modify("notable.ptet.h5", [](hid_t file) { H5Ldelete(file, "/ptet/checkpoints/input_tets", H5P_DEFAULT); }));
        CHECK(!a.summary().finest_checkpoint);
        CHECK(a.route_to(a.finest_level() - 1).from != a.finest_level());
        CHECK(identical(a.extract_renumbered(a.finest_level() - 1), extract_level(p, a.finest_level() - 1)));
        CHECK_THROWS_WITH(a.extract(a.finest_level()), Catch::Contains("input_tets") && Catch::Contains("nowhere else"));
        const VerifyReport r = a.verify();
        CHECK(!r.ok());
        CHECK_THAT(problems(r), Catch::Contains("missing"));
    }
    SECTION("sections 4 and 5 of a format 6 chunk are not empty") {
        // The default archive of the same hierarchy has the input order there; relabelled 6.0 it is refused.
        ArchiveOptions plain = o;
        plain.finest_checkpoint = false;
        const std::string replayed = dir.file("plain.ptet.h5");
        write_archive(replayed, p, plain);
        REQUIRE(open_archive(replayed).summary().version_major == 5);
        const Archive a = open_archive(modified_copy(replayed, dir.file("relabelled.ptet.h5"), set_version(6, 0)));
        // Refused, for want of the tables a format 6 archive must have (a chunk with sections 4
        // and 5 is refused too: "a chunk of another stream major version, or with the sections...").
        CHECK_THROWS_WITH(a.extract_renumbered(a.finest_level()), Catch::Contains("input_vertices"));
        CHECK_THROWS_AS(a.extract(a.finest_level()), Error);
    }
}

TEST_CASE("the input id tables: every truncation, a repeated id and the other kind are refused", "[archive][damage]") {
    using codec::InputIdTable;
    const InputIdTable kind = GENERATE(InputIdTable::tets, InputIdTable::vertices);
    const InputIdTable other = kind == InputIdTable::tets ? InputIdTable::vertices : InputIdTable::tets;
    std::vector<std::int32_t> ids(300);
    for (std::size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<std::int32_t>((i * 7) % ids.size());
    const std::vector<std::uint8_t> table = codec::encode_input_id_table(kind, ids);
    CHECK(codec::decode_input_id_table(kind, table.data(), table.size(), ids.size(), "table") == ids);
    CHECK_THROWS_WITH(codec::decode_input_id_table(other, table.data(), table.size(), ids.size(), "table"), Catch::Contains("expected"));
    for (std::size_t n = 0; n < table.size(); ++n) {
        INFO("truncated to " << n << " bytes");
        CHECK_THROWS_AS(codec::decode_input_id_table(kind, table.data(), n, ids.size(), "table"), Error);
    }
    std::vector<std::uint8_t> longer = table;
    longer.push_back(0);
    CHECK_THROWS_WITH(codec::decode_input_id_table(kind, longer.data(), longer.size(), ids.size(), "table"), Catch::Contains("bytes"));
    CHECK_THROWS_WITH(codec::decode_input_id_table(kind, table.data(), table.size(), ids.size() + 1, "table"),
                      Catch::Contains("holds 300"));
    std::vector<std::int32_t> repeated = ids;
    repeated[5] = repeated[4];
    const std::vector<std::uint8_t> bad = codec::encode_input_id_table(kind, repeated);
    CHECK_THROWS_WITH(codec::decode_input_id_table(kind, bad.data(), bad.size(), ids.size(), "table"), Catch::Contains("repeats"));
    // A prefix (what a replay to a coarse level takes): the first ids, the table's size still
    // checked; every truncation is still refused.
    const std::vector<std::int32_t> first(ids.begin(), ids.begin() + 40);
    CHECK(codec::decode_input_id_table(kind, table.data(), table.size(), ids.size(), "table", 40) == first);
    CHECK(codec::decode_input_id_table(kind, table.data(), table.size(), ids.size(), "table", ids.size() + 5) == ids);
    CHECK_THROWS_AS(codec::decode_input_id_table(kind, table.data(), table.size() - 1, ids.size(), "table", 40), Error);
    // A table that claims a billion ids is refused by its count, before anything is allocated.
    std::vector<std::uint8_t> huge(table.begin(), table.begin() + 6);
    codec::put_varint(huge, 1000000000);
    CHECK_THROWS_WITH(codec::decode_input_id_table(kind, huge.data(), huge.size(), 1000000000, "table"), Catch::Contains("bytes"));
}

TEST_CASE("every truncation of a checkpoint stream is refused, flips never crash", "[archive][damage]") {
    const Progressive p = test::random_progressive(3, 30, 5);
    const TetMesh level = extract_level(p, 10);
    const auto vertices = static_cast<VertexId>(level.points.size());
    const std::vector<std::uint8_t> bytes = codec::encode_checkpoint(level.tets, vertices);
    CHECK(codec::decode_checkpoint(bytes.data(), bytes.size(), level.tets.size(), vertices, {}, "cp") == level.tets);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        INFO("truncated to " << n << " of " << bytes.size() << " bytes");
        CHECK_THROWS_AS(codec::decode_checkpoint(bytes.data(), n, level.tets.size(), vertices, {}, "cp"), Error);
    }
    CHECK_THROWS_AS(codec::decode_checkpoint(bytes.data(), bytes.size(), level.tets.size() + 1, vertices, {}, "cp"), Error);
    std::mt19937 rng(5);
    for (int trial = 0; trial < 300; ++trial) {
        std::vector<std::uint8_t> bad = bytes;
        bad[rng() % bad.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        try {
            const auto tets = codec::decode_checkpoint(bad.data(), bad.size(), level.tets.size(), vertices, {}, "cp");
            for (const Tet& t : tets) {
                for (VertexId x : t) REQUIRE((x >= 0 && x < vertices));
            }
        } catch (const Error&) {
        }
    }
}

TEST_CASE("a checkpoint claiming more tets than its bytes can code is refused before room is made for them", "[archive][damage]") {
    const Progressive p = test::random_progressive(3, 30, 5);
    const TetMesh level = extract_level(p, 10);
    const auto vertices = static_cast<VertexId>(level.points.size());
    const std::vector<std::uint8_t> bytes = codec::encode_checkpoint(level.tets, vertices);
    REQUIRE(bytes[4] == 3);
    // Its header up to the code tables, read as the reader does.
    codec::ByteReader in(bytes.data(), bytes.size(), "cp");
    in.take(6);
    in.varint();  // tets
    in.varint();  // vertices
    in.varint();  // base tets
    in.varint();  // tets per block
    const std::uint64_t table_size = in.varint();
    const std::uint8_t* tables = in.take(table_size);
    // A billion tets in one block of one byte.
    const std::uint64_t claimed = 1000000000;
    std::vector<std::uint8_t> bomb(bytes.begin(), bytes.begin() + 6);
    codec::put_varint(bomb, claimed);
    codec::put_varint(bomb, static_cast<std::uint64_t>(vertices));
    codec::put_varint(bomb, 0);
    codec::put_varint(bomb, claimed);
    codec::put_varint(bomb, table_size);
    bomb.insert(bomb.end(), tables, tables + table_size);
    codec::put_varint(bomb, 1);
    bomb.push_back(0);
    CHECK_THROWS_WITH(codec::decode_checkpoint(bomb.data(), bomb.size(), claimed, vertices, {}, "cp"),
                      Catch::Contains("block 0 of 1000000000 tets in 1 bytes; a tet takes 4 bits at least"));
    // The real checkpoint is within the bound.
    CHECK(codec::decode_checkpoint(bytes.data(), bytes.size(), level.tets.size(), vertices, {}, "cp") == level.tets);
}

TEST_CASE("checkpoint corners coded from their origins: truncations refused and flips never crash", "[archive][damage]") {
    // One block, and blocks of 7 tets (each its own bit stream).
    const std::size_t block_tets = GENERATE(codec::kCheckpoint3BlockTets, std::size_t(7));
    INFO("blocks of " << block_tets << " tets");
    const Progressive p = test::random_progressive(3, 40, 9, Placement::midpoint);
    const codec::ChunkEncoder encoder(p, codec::lossless_layout(p));
    codec::ReplayState s = encoder.initial_state();
    const std::vector<Tet> level0 = s.tets;
    encoder.encode(s, 25);
    const codec::CheckpointOrigins origins = codec::origins_at(level0, s, p.base_vertices);
    const VertexId vertices = s.vertex_count();
    const std::vector<std::uint8_t> bytes = codec::encode_checkpoint(s.tets, vertices, origins, block_tets);
    CHECK(bytes[4] == codec::kCheckpointMajor);
    CHECK(codec::decode_checkpoint(bytes.data(), bytes.size(), s.tets.size(), vertices, origins, "cp") == s.tets);
    // The origins pay: without them every changed corner is a vertex id.
    CHECK(bytes.size() < codec::encode_checkpoint(s.tets, vertices, {}, block_tets).size());
    // Without the origins the reader cannot follow them.
    CHECK_THROWS_AS(codec::decode_checkpoint(bytes.data(), bytes.size(), s.tets.size(), vertices, {}, "cp"), Error);
    for (std::size_t n = 0; n < bytes.size(); ++n) {
        INFO("truncated to " << n << " of " << bytes.size() << " bytes");
        CHECK_THROWS_AS(codec::decode_checkpoint(bytes.data(), n, s.tets.size(), vertices, origins, "cp"), Error);
    }
    std::mt19937 rng(11);
    int refused = 0;
    for (int trial = 0; trial < 400; ++trial) {
        std::vector<std::uint8_t> bad = bytes;
        bad[6 + rng() % (bad.size() - 6)] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        try {
            const auto tets = codec::decode_checkpoint(bad.data(), bad.size(), s.tets.size(), vertices, origins, "cp");
            for (const Tet& t : tets) {
                for (VertexId x : t) REQUIRE((x >= 0 && x < vertices));
            }
        } catch (const Error&) {
            ++refused;
        }
    }
    CHECK(refused > 0);
}

TEST_CASE("a checkpoint coded on two threads is the one coded on one", "[archive]") {
    // The halves split at a block; each counts its corners' symbols, and the codes are made from
    // the sums. A finest level of a few thousand tets, every corner coded from its origin.
    const Progressive p = test::random_progressive(7, 600, 17, Placement::endpoint);
    const codec::ChunkEncoder encoder(p, codec::lossless_layout(p));
    codec::ReplayState s = encoder.initial_state();
    const std::vector<Tet> level0 = s.tets;
    encoder.encode(s, p.splits());
    const codec::CheckpointOrigins origins = codec::origins_at(level0, s, p.base_vertices);
    const VertexId vertices = s.vertex_count();
    const std::size_t block_tets = GENERATE(std::size_t(64), std::size_t(1000), codec::kCheckpoint3BlockTets);
    INFO(s.tets.size() << " tets in blocks of " << block_tets);
    const std::vector<std::uint8_t> one = codec::encode_checkpoint(s.tets, vertices, origins, block_tets, 1);
    CHECK(codec::encode_checkpoint(s.tets, vertices, origins, block_tets, 2) == one);
    CHECK(codec::decode_checkpoint(one.data(), one.size(), s.tets.size(), vertices, origins, "cp") == s.tets);
    CHECK(codec::encode_checkpoint(s.tets, vertices, {}, block_tets, 2) == codec::encode_checkpoint(s.tets, vertices, {}, block_tets, 1));
    // Two threads asked for, none to be had (as under a process limit): both halves on this one.
    refuse_other_threads(true);
    std::vector<std::uint8_t> refused;
    try {
        refused = codec::encode_checkpoint(s.tets, vertices, origins, block_tets, 2);
    } catch (...) {
        refuse_other_threads(false);
        throw;
    }
    refuse_other_threads(false);
    CHECK(refused == one);
}

TEST_CASE("a checkpoint cut for a coarser level gives that level's tets, as the replay does", "[archive]") {
    // Every level k below a checkpoint: its first tets, corners taken to their ancestors at k,
    // equal the replay's tets at k in order and corner order; the heads alone give the forest.
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    const Progressive p = test::random_progressive(3, 40, 13, placement);
    const codec::ChunkEncoder encoder(p, codec::lossless_layout(p));
    codec::ReplayState s = encoder.initial_state();
    const std::vector<Tet> level0 = s.tets;
    const std::size_t L = 30;
    const std::vector<std::uint8_t> chunk = encoder.encode(s, L);
    std::vector<VertexId> parent;
    std::vector<std::uint32_t> created;
    codec::ChunkExpect expect = codec::whole_stream_expect(p);
    expect.splits = L;
    expect.tets = static_cast<std::uint64_t>(p.level_tets[L] - p.level_tets[0]);
    codec::decode_heads(chunk.data(), chunk.size(), expect, parent, created, static_cast<std::uint64_t>(p.level_tets[0]),
                        p.base_vertices, "chunk");
    REQUIRE(parent == s.split_parent);
    for (std::size_t j = 0; j < L; ++j) CHECK(static_cast<TetId>(created[j]) == p.level_tets[j + 1] - p.level_tets[j]);
    const codec::CheckpointOrigins origins = codec::origins_at(level0, s, p.base_vertices);
    // One block, and blocks of 5 tets decoded in any order (as two threads may).
    const std::size_t block_tets = GENERATE(codec::kCheckpoint3BlockTets, std::size_t(5));
    INFO("blocks of " << block_tets << " tets");
    const std::vector<std::uint8_t> bytes = codec::encode_checkpoint(s.tets, s.vertex_count(), origins, block_tets);
    for (std::size_t k = 0; k <= L; ++k) {
        INFO("level " << k);
        codec::CheckpointCut cut;
        cut.tets = static_cast<std::uint64_t>(p.level_tets[k]);
        cut.vertices = p.base_vertices + static_cast<VertexId>(k);
        cut.split_parent = &parent;
        cut.base_vertices = p.base_vertices;
        const auto tets = codec::decode_checkpoint(bytes.data(), bytes.size(), s.tets.size(), s.vertex_count(), origins, "cp", &cut);
        CHECK(tets == extract_level(p, k).tets);
        const codec::CheckpointReader reader(bytes.data(), bytes.size(), s.tets.size(), s.vertex_count(), origins, "cp", &cut);
        std::vector<Tet> backwards(reader.tets());
        for (std::size_t b = reader.blocks(); b-- > 0;) reader.decode(b, backwards);
        CHECK(backwards == tets);
    }
    // The values a cut takes with them, decoded without the input vertex ids it has no use for,
    // are the values of a replay that keeps them.
    for (const std::size_t stop : {std::size_t(1), std::size_t(17), L}) {
        INFO("values to " << stop);
        codec::ReplayState with = codec::values_only(encoder.initial_state()), without = with;
        without.vertex_ids = false;
        without.input_vertex.clear();
        codec::decode_chunk(chunk.data(), chunk.size(), codec::lossless_layout(p), expect, with, stop, "chunk");
        codec::decode_chunk(chunk.data(), chunk.size(), codec::lossless_layout(p), expect, without, stop, "chunk");
        CHECK(without.vertex_values == with.vertex_values);
        CHECK(without.cell_values == with.cell_values);
        CHECK(without.split_coarse_values == with.split_coarse_values);
        CHECK(without.level_tets == with.level_tets);
        CHECK(without.split_parent == with.split_parent);
        CHECK(without.input_vertex.empty());
    }
    // A cut past the checkpoint, or without the splits, is refused.
    codec::CheckpointCut beyond;
    beyond.tets = s.tets.size() + 1;
    beyond.vertices = s.vertex_count();
    beyond.split_parent = &parent;
    beyond.base_vertices = p.base_vertices;
    CHECK_THROWS_AS(codec::decode_checkpoint(bytes.data(), bytes.size(), s.tets.size(), s.vertex_count(), origins, "cp", &beyond), Error);
    beyond.tets = 1;
    beyond.split_parent = nullptr;
    CHECK_THROWS_AS(codec::decode_checkpoint(bytes.data(), bytes.size(), s.tets.size(), s.vertex_count(), origins, "cp", &beyond), Error);
    // A chunk claiming a billion splits in a few bytes is refused before anything is sized for them.
    {
        std::vector<std::uint8_t> liar(codec::kChunkMagic, codec::kChunkMagic + 4);
        liar.push_back(codec::kStreamMajor);
        liar.push_back(codec::kStreamMinor);
        for (std::uint64_t x : {std::uint64_t(0), std::uint64_t(1) << 30, std::uint64_t(0), std::uint64_t(0)}) codec::put_varint(liar, x);
        for (int section = 0; section < codec::kSectionCount; ++section) codec::put_varint(liar, 0);
        codec::ChunkExpect claimed;
        claimed.splits = std::uint64_t(1) << 30;
        std::vector<VertexId> none;
        std::vector<std::uint32_t> counts;
        CHECK_THROWS_WITH(codec::decode_heads(liar.data(), liar.size(), claimed, none, counts, 0, p.base_vertices, "chunk"),
                          Catch::Contains("more than its 0 bytes of heads"));
        CHECK(none.capacity() < 1024);
    }
    // Damaged heads are refused, naming them.
    for (std::size_t n : {std::size_t(0), chunk.size() / 2}) {
        std::vector<VertexId> none;
        std::vector<std::uint32_t> counts;
        CHECK_THROWS_AS(codec::decode_heads(chunk.data(), n, expect, none, counts, static_cast<std::uint64_t>(p.level_tets[0]),
                                            p.base_vertices, "chunk"), Error);
    }
}

TEST_CASE("free input ids: rank and select agree with a sorted list", "[archive]") {
    std::mt19937 rng(3);
    for (std::size_t n : {1u, 2u, 7u, 64u, 100u, 513u, 1500u}) {
        codec::FreeIds free;
        free.reset(n);
        std::vector<std::size_t> list(n);
        for (std::size_t i = 0; i < n; ++i) list[i] = i;
        while (!list.empty()) {
            bool same = true;
            for (std::size_t x = 0; x <= n; ++x) {
                same = same && free.rank(x) == static_cast<std::size_t>(std::lower_bound(list.begin(), list.end(), x) - list.begin());
                same = same && (x == n || free.is_free(x) == std::binary_search(list.begin(), list.end(), x));
            }
            for (std::size_t r = 0; r < list.size(); ++r) same = same && free.select(r) == list[r];
            REQUIRE(same);
            const std::size_t r = rng() % list.size();
            free.take(list[r]);
            list.erase(list.begin() + static_cast<std::ptrdiff_t>(r));
            REQUIRE(free.free_count() == list.size());
        }
    }
}

namespace {

// A random hierarchy's splits as one chunk, with the replay state it starts from.
struct OneChunk {
    Progressive p;
    codec::StreamLayout layout;
    codec::ReplayState start;
    std::vector<std::uint8_t> chunk;
    explicit OneChunk(Placement placement)
        : p(test::random_progressive(3, 40, 6, placement)), layout(codec::lossless_layout(p)) {
        const codec::ChunkEncoder encoder(p, layout);
        codec::ReplayState s = encoder.initial_state();
        start = s;
        chunk = encoder.encode(s, p.splits());
    }
};

}  // namespace

TEST_CASE("a chunk's topology replayed from values decoded ahead equals one pass", "[archive]") {
    // What the archive's two threads do: one replay of the values alone records them, the
    // topology replay takes them instead of decoding sections 0, 1, 3 and 5 itself and notes the
    // reference tets of section 4, which is decoded from those afterwards.
    const OneChunk one_chunk(GENERATE(Placement::endpoint, Placement::midpoint));
    const auto& [p, layout, start, chunk] = one_chunk;
    for (const std::size_t stop : {p.splits(), p.splits() / 2, std::size_t(1)}) {
        INFO("stop " << stop);
        codec::ReplayState one = start, ahead = codec::values_only(start), two = start;
        one.input_order = two.input_order = true;
        const auto expect = codec::whole_stream_expect(p);
        codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, one, stop, "chunk");
        codec::ChunkValues values;
        codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, ahead, stop, "chunk", &values);
        codec::ChunkOrder noted;
        codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, two, stop, "chunk", nullptr, &values, &noted);
        CHECK(two.input_tet == start.input_tet);  // section 4 left for later
        CHECK(noted.reference.size() == stop);
        codec::decode_input_order(noted, two.input_tet, two.free_tet_ids, "chunk");
        CHECK(ahead.level == stop);
        CHECK(ahead.vertex_values == one.vertex_values);
        CHECK(two.level == one.level);
        CHECK(two.tets == one.tets);
        CHECK(two.vertex_values == one.vertex_values);
        CHECK(two.cell_values == one.cell_values);
        CHECK(two.split_coarse_values == one.split_coarse_values);
        CHECK(two.input_vertex == one.input_vertex);
        CHECK(two.input_tet == one.input_tet);
        CHECK(two.level_tets == one.level_tets);
        // Values of another chunk do not fit.
        codec::ChunkValues wrong = values;
        wrong.parent.pop_back();
        codec::ReplayState three = start;
        CHECK_THROWS_WITH(codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, three, stop, "chunk", nullptr, &wrong),
                          Catch::Contains("do not fit"));
        // Section 4 decoded ahead of the ids it builds on is refused, and so is a damaged one.
        std::vector<TetId> none;
        codec::FreeIds free;
        CHECK_THROWS_WITH(codec::decode_input_order(noted, none, free, "chunk"), Catch::Contains("incomplete"));
        if (stop == p.splits() && !noted.section.empty()) {  // a whole chunk must use its section exactly
            codec::ChunkOrder cut = noted;
            cut.section.resize(cut.section.size() / 2);
            std::vector<TetId> ids = start.input_tet;
            codec::FreeIds free_ids;
            CHECK_THROWS_WITH(codec::decode_input_order(cut, ids, free_ids, "chunk"), Catch::Contains("input order"));
        }
    }
}

TEST_CASE("a chunk's values rebuilt from heads and residuals decoded ahead equal one pass", "[archive]") {
    // What a cut does: the other thread's heads (for the split forest) and residuals serve the
    // values, which are rebuilt without decoding sections 0 and 1 again.
    const OneChunk one_chunk(GENERATE(Placement::endpoint, Placement::midpoint));
    const auto& [p, layout, start, chunk] = one_chunk;
    const auto expect = codec::whole_stream_expect(p);
    std::vector<VertexId> parent;
    std::vector<std::uint32_t> created;
    codec::decode_heads(chunk.data(), chunk.size(), expect, parent, created, static_cast<std::uint64_t>(start.tet_count()),
                        p.base_vertices, "chunk");
    REQUIRE(parent.size() == p.splits());
    for (const std::size_t stop : {p.splits(), p.splits() / 2, std::size_t(1)}) {
        INFO("stop " << stop);
        codec::ReplayState one = codec::values_only(start);
        one.vertex_ids = false;
        one.input_vertex.clear();
        codec::ReplayState two = one;
        codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, one, stop, "chunk");
        const auto residuals = codec::decode_vertex_residuals(chunk.data(), chunk.size(), layout, expect, stop, "chunk");
        codec::DecodedSections decoded;
        decoded.vertex_residuals = &residuals;
        decoded.parent = parent.data();
        decoded.created = created.data();
        decoded.heads = parent.size();
        codec::ReplayState three = two;
        codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, two, stop, "chunk", nullptr, nullptr, nullptr, &decoded);
        CHECK(two.level == stop);
        CHECK(two.vertex_values == one.vertex_values);
        CHECK(two.cell_values == one.cell_values);
        CHECK(two.split_parent == one.split_parent);
        CHECK(two.level_tets == one.level_tets);
        CHECK(two.split_coarse_values == one.split_coarse_values);
        // Fewer heads than the stop needs, or input vertex ids wanted with no table to take them
        // from, do not fit.
        decoded.heads = stop - 1;
        CHECK_THROWS_WITH(codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, three, stop, "chunk", nullptr, nullptr, nullptr,
                                              &decoded),
                          Catch::Contains("heads decoded ahead do not fit"));
        decoded.heads = parent.size();
        codec::ReplayState with_ids = codec::values_only(start);
        REQUIRE(with_ids.vertex_ids);
        CHECK_THROWS_WITH(codec::decode_chunk(chunk.data(), chunk.size(), layout, expect, with_ids, stop, "chunk", nullptr, nullptr, nullptr,
                                              &decoded),
                          Catch::Contains("heads decoded ahead do not fit"));
    }
}

TEST_CASE("a chunk decoded part way leaves the ids of the later splits free", "[archive][damage]") {
    const Progressive p = test::random_progressive(2, 14, 3);
    const codec::StreamLayout layout = codec::lossless_layout(p);
    const codec::ChunkEncoder encoder(p, layout);
    codec::ReplayState s = encoder.initial_state();
    const codec::ReplayState start = s;
    const std::vector<std::uint8_t> chunk = encoder.encode(s, p.splits());
    for (std::size_t stop = 0; stop <= p.splits(); ++stop) {
        codec::ReplayState t = start;
        t.input_order = true;
        codec::decode_chunk(chunk.data(), chunk.size(), layout, codec::whole_stream_expect(p), t, stop, "chunk");
        CHECK(t.level == stop);
        CHECK(t.free_vertex_ids.free_count() == p.mesh.points.size() - static_cast<std::size_t>(t.vertex_count()));
        for (VertexId x = 0; x < t.vertex_count(); ++x) CHECK(!t.free_vertex_ids.is_free(static_cast<std::size_t>(t.input_vertex[x])));
        CHECK(t.free_tet_ids.free_count() == p.mesh.tets.size() - t.input_tet.size());
    }
}

namespace {

// `p` with the input's boundary as its tagged triangles, tags 1 to 3 in turn, one named.
Progressive with_tagged_triangles(Progressive p) {
    p.input_triangles = test::boundary_tagged_in_turn(restore_input(p), 3);
    p.input_triangles.names = {{2, "inlet"}};
    return p;
}

// `p` written as dir/a.ptet.h5 in chunks of 8 splits, no checkpoint; returns the path.
std::string small_archive(const test::ScratchDir& dir, const Progressive& p) {
    const std::string path = dir.file("a.ptet.h5");
    ArchiveOptions o;
    o.splits_per_chunk = 8;
    write_archive(path, p, o);
    return path;
}

// The paths of every dataset in the file, in name order.
std::vector<std::string> dataset_paths(hid_t file) {
    std::vector<std::string> paths;
    const auto visit = [](hid_t, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(data)->push_back(std::string("/") + name);
        return 0;
    };
    H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, visit, &paths, H5O_INFO_BASIC);
    return paths;
}

// Dataset `path` of `file` replaced by one of the same name, made by `kind` from the original:
// gone, a row short or long, all bytes 0 or 0xFF, or its values in the other kind of number.
void replace_dataset(hid_t file, const std::string& path, const std::string& kind) {
    const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    REQUIRE(d >= 0);
    const hid_t file_type = H5Dget_type(d), type = H5Tget_native_type(file_type, H5T_DIR_ASCEND);
    const hid_t space = H5Dget_space(d);
    const int rank = H5Sget_simple_extent_ndims(space);
    hsize_t dims[2] = {0, 0};
    H5Sget_simple_extent_dims(space, dims, nullptr);
    const std::size_t element = H5Tget_size(type);
    const hsize_t row = rank == 2 ? dims[1] : 1;
    std::vector<std::uint8_t> data(static_cast<std::size_t>(dims[0] * row) * element);
    if (!data.empty()) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    const bool integer = H5Tget_class(type) == H5T_INTEGER;
    H5Sclose(space);
    H5Dclose(d);
    H5Ldelete(file, path.c_str(), H5P_DEFAULT);
    if (kind == "gone") {
        H5Tclose(type);
        H5Tclose(file_type);
        return;
    }
    hid_t new_type = type;
    if (kind == "short" && dims[0] > 0) {
        --dims[0];
    } else if (kind == "long") {
        const std::vector<std::uint8_t> last = data.empty() ? std::vector<std::uint8_t>(row * element, 0)
                                                            : std::vector<std::uint8_t>(data.end() - static_cast<std::ptrdiff_t>(row * element), data.end());
        data.insert(data.end(), last.begin(), last.end());
        ++dims[0];
    } else if (kind == "zeros" || kind == "ones") {
        std::fill(data.begin(), data.end(), kind == "zeros" ? 0 : 0xFF);
    } else if (kind == "other") {
        // The same values through HDF5's conversion to the other kind of 8-byte number.
        new_type = integer ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64;
        std::vector<std::uint8_t> converted(data.size() / element * 8 + 8);
        std::copy(data.begin(), data.end(), converted.begin());
        H5Tconvert(type, new_type, data.size() / element, converted.data(), nullptr, H5P_DEFAULT);
        converted.resize(data.size() / element * 8);
        data = converted;
    }
    const hid_t new_space = H5Screate_simple(rank, dims, nullptr);
    const hid_t nd = H5Dcreate2(file, path.c_str(), new_type, new_space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    REQUIRE(nd >= 0);
    if (dims[0] > 0) H5Dwrite(nd, new_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data());
    H5Dclose(nd);
    H5Sclose(new_space);
    H5Tclose(type);
    H5Tclose(file_type);
}

}  // namespace

TEST_CASE("every dataset replaced by a wrong one, checksums made to hold: refused, reported by verify, or harmless", "[archive][damage]") {
    // What a crafted file can do: HDF5's own checksums hold on every variant, so only ptet's
    // checks stand between it and the decoder. Whatever verify passes must decode to the truth.
    const Progressive p = with_tagged_triangles(test::random_progressive(3, 40, 17));
    const TetMesh truth = restore_input(p);
    test::ScratchDir dir("damage-replaced");
    const bool fast = GENERATE(false, true);
    INFO((fast ? "finest level stored" : "default"));
    const std::string path = dir.file("a.ptet.h5");
    ArchiveOptions o;
    o.splits_per_chunk = 8;
    o.checkpoint_fractions = {0.5};
    o.finest_checkpoint = fast;
    write_archive(path, p, o);
    std::vector<std::string> paths;
    {
        const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        paths = dataset_paths(file);
        H5Fclose(file);
    }
    REQUIRE(paths.size() > 20);
    const Archive intact = open_archive(path);
    int refused = 0, reported = 0, harmless = 0;
    for (const std::string& dataset : paths) {
        for (const std::string kind : {"gone", "short", "long", "zeros", "ones", "other"}) {
            INFO(dataset << ", " << kind);
            const std::string copy = modified_copy(path, dir.file("replaced.ptet.h5"), [&](hid_t file) { replace_dataset(file, dataset, kind); });
            try {
                const Archive a = open_archive(copy);
                const std::size_t mid = a.finest_level() / 2 + 3;  // above the checkpoint: a replay
                const TetMesh finest = a.extract(a.finest_level()), middle = a.extract_renumbered(mid), coarse = a.extract(1);
                (void)a.summary();
                if (!a.verify().ok()) {
                    ++reported;
                    continue;
                }
                ++harmless;
                for (const std::size_t k : {std::size_t(0), mid, a.finest_level()}) {
                    const LevelInfo got = a.level_info(k), want = intact.level_info(k);
                    CHECK(got.tets == want.tets);
                    CHECK(got.field_error == want.field_error);
                    CHECK(got.volume_change == want.volume_change);
                }
                CHECK(a.level_for_field_error(intact.level_info(mid).field_error[0]) == intact.level_for_field_error(intact.level_info(mid).field_error[0]));
                CHECK(first_difference(finest, truth) == "");
                CHECK(first_difference(middle, extract_level(p, mid)) == "");
                CHECK(first_difference(coarse, extract_level(p, 1)) == "");
            } catch (const Error&) {
                ++refused;
            }
        }
    }
    INFO(refused << " refused, " << reported << " reported by verify, " << harmless << " harmless");
    CHECK(refused + reported > harmless);
}

TEST_CASE("verify recomputes the level index's volume change: a changed level is reported, a rounding is not", "[archive][damage]") {
    // Endpoint placement changes the volume only where a boundary vertex moves; midpoint moves u
    // too, before and after the split.
    const Placement placement = GENERATE(Placement::endpoint, Placement::midpoint);
    INFO(placement_name(placement));
    const Progressive p = test::random_progressive(3, 40, 23, placement);
    test::ScratchDir dir("damage-volume");
    const std::string path = small_archive(dir, p);
    const Archive intact = open_archive(path);
    REQUIRE(intact.verify().ok());
    std::vector<float> column(intact.levels());
    std::size_t changed = intact.levels();  // the first level whose volume differs from the finest
    for (std::size_t k = 0; k < column.size(); ++k) {
        column[k] = static_cast<float>(intact.level_info(k).volume_change);
        if (changed == intact.levels() && column[k] != 0) changed = k;
    }
    REQUIRE(changed < intact.levels());
    const auto with_column = [&](const std::string& name, const std::vector<float>& values) {
        return modified_copy(path, dir.file(name), [&](hid_t file) {
            const hid_t d = H5Dopen2(file, "/ptet/levels/volume_change", H5P_DEFAULT);
            REQUIRE(H5Dwrite(d, H5T_NATIVE_FLOAT, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
            H5Dclose(d);
        });
    };
    SECTION("a level's figure a hundredth off") {
        std::vector<float> bad = column;
        bad[changed] *= 1.01f;
        const VerifyReport report = open_archive(with_column("off.ptet.h5", bad)).verify();
        REQUIRE(report.problems.size() == 1);
        CHECK_THAT(report.problems[0], Catch::Contains("/ptet/levels/volume_change: level " + std::to_string(changed) + " says"));
    }
    SECTION("every figure zero") {
        CHECK(!open_archive(with_column("zeros.ptet.h5", std::vector<float>(column.size(), 0.0f))).verify().ok());
    }
    SECTION("every figure one float step off, as another build's rounding may give") {
        std::vector<float> near = column;
        for (float& x : near) x = std::nextafter(x, 1.0f);
        near.back() = 0;
        CHECK(open_archive(with_column("near.ptet.h5", near)).verify().ok());
    }
}

TEST_CASE("damaged tagged triangles: every level is refused naming them, verify reports them", "[archive][damage][triangles]") {
    const Progressive p = with_tagged_triangles(test::random_progressive(3, 40, 29));
    REQUIRE(!p.input_triangles.empty());
    test::ScratchDir dir("damage-triangles");
    const std::string path = small_archive(dir, p);
    // A level below the checkpoint takes its triangles' corners from the checkpoint's vertices;
    // one above it, and the finest, from the finest level's.
    std::size_t below = 0, above = 0, checkpoint = 0;
    {
        const Archive intact = open_archive(path);
        const auto checkpoints = intact.summary().checkpoint_levels;
        REQUIRE(checkpoints.size() == 1);
        checkpoint = static_cast<std::size_t>(checkpoints[0]);
        below = checkpoint / 2;
        above = intact.finest_level() - 1;
        REQUIRE(below > 0);
        REQUIRE(above > checkpoint);
        CHECK(first_difference(intact.extract(intact.finest_level()), restore_input(p)) == "");
        for (const std::size_t k : {std::size_t(1), below, checkpoint, above}) CHECK(first_difference(intact.extract(k), extract_level(p, k)) == "");
        CHECK(intact.read_progressive().input_triangles.tags == p.input_triangles.tags);
        CHECK(intact.verify(nullptr).ok());
    }
    // Damage to /ptet/triangles: every level carries them, without them it would be silently
    // incomplete.
    const auto check_damage = [&](const std::string& name, const auto& change, const std::string& place) {
        INFO(name);
        const Archive a = open_archive(modified_copy(path, dir.file(name), change));
        for (const std::size_t k : {std::size_t(1), below, above, a.finest_level()}) {
            INFO("level " << k);
            CHECK_THROWS_WITH(a.extract(k), Catch::Contains(place));
        }
        const VerifyReport report = a.verify(nullptr);
        REQUIRE(!report.ok());
        CHECK_THAT(report.problems[0], Catch::Contains("tagged triangles") && Catch::Contains(place));
    };
    // Entry `at` of an int32 dataset set to `value` (-1: to the entry before it); its group's
    // @crc32 left, or made to match (over `crc_of` the dataset's values).
    const auto set_entry = [](const std::string& group, const std::string& dataset, std::size_t size, std::size_t at, std::int32_t value,
                              bool fix_crc) {
        return [=](hid_t file) {
            const hid_t d = H5Dopen2(file, (group + "/" + dataset).c_str(), H5P_DEFAULT);
            std::vector<std::int32_t> values(size), tags;
            H5Dread(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
            values[at] = value < 0 ? values[at - 1] : value;
            H5Dwrite(d, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
            H5Dclose(d);
            if (!fix_crc) return;
            if (dataset == "corners") {
                tags.resize(size / 3);
                const hid_t t = H5Dopen2(file, (group + "/tags").c_str(), H5P_DEFAULT);
                H5Dread(t, H5T_NATIVE_INT32, H5S_ALL, H5S_ALL, H5P_DEFAULT, tags.data());
                H5Dclose(t);
            }
            const hid_t g = H5Gopen2(file, group.c_str(), H5P_DEFAULT);
            const hid_t attr = H5Aopen(g, "crc32", H5P_DEFAULT);
            const auto crc = static_cast<std::int64_t>(archive_layout::triangles_crc32(values, tags));
            H5Awrite(attr, H5T_NATIVE_INT64, &crc);
            H5Aclose(attr);
            H5Gclose(g);
        };
    };
    const auto set_count = [](const std::string& group, std::int64_t n) {
        return [=](hid_t file) {
            const hid_t g = H5Gopen2(file, group.c_str(), H5P_DEFAULT);
            const hid_t attr = H5Aopen(g, "count", H5P_DEFAULT);
            H5Awrite(attr, H5T_NATIVE_INT64, &n);
            H5Aclose(attr);
            H5Gclose(g);
        };
    };
    // A corner one past the last vertex, or repeated; the checksum left, or made to match.
    const std::string input = "/ptet/triangles";
    const std::size_t n = 3 * p.input_triangles.size();
    const auto past = static_cast<std::int32_t>(p.mesh.points.size());
    check_damage("corner.ptet.h5", set_entry(input, "corners", n, 7, past, false), "/ptet/triangles: CRC-32 of the corners and tags does not match");
    check_damage("crafted.ptet.h5", set_entry(input, "corners", n, 7, past, true), "/ptet/triangles/corners: expected input vertex ids from 0 to " + std::to_string(past - 1));
    check_damage("repeated.ptet.h5", set_entry(input, "corners", n, 7, -1, true), "/ptet/triangles/corners: expected three distinct corners");
    check_damage("tags.ptet.h5", [](hid_t file) { H5Ldelete(file, "/ptet/triangles/tags", H5P_DEFAULT); }, "tags");
    check_damage("count.ptet.h5", set_count(input, 5), "/ptet/triangles/corners");

    // Damage to the checkpoint's or the finest level's vertices of the corners, or both: every
    // level is still whole, its triangles' corners taken from the next ones or from the input
    // vertex ids; verify names them. (Vertices made to match their checksum, in range, are what
    // verify alone can tell, as for any crafted part of an archive.)
    const std::vector<std::vector<VertexId>> at = archive_layout::triangle_vertices_at(p, {checkpoint, p.finest_level()});
    const std::size_t m = at[0].size();
    REQUIRE(m > 3);
    const auto check_vertex_damage = [&](const std::string& name, const auto& change, const std::string& place) {
        INFO(name);
        const Archive a = open_archive(modified_copy(path, dir.file(name), change));
        for (const std::size_t k : {std::size_t(1), below, checkpoint, above}) CHECK(first_difference(a.extract(k), extract_level(p, k)) == "");
        CHECK(first_difference(a.extract(a.finest_level()), restore_input(p)) == "");
        const VerifyReport report = a.verify(nullptr);
        REQUIRE(report.problems.size() == 1);
        CHECK_THAT(report.problems[0], Catch::Contains("the corners of the tagged triangles at 1 checkpoint and the finest level") &&
                                           Catch::Contains(place));
    };
    for (const std::size_t which : {0, 1}) {
        const std::string group = which == 0 ? "/ptet/triangles/checkpoint_0" : "/ptet/triangles/finest";
        const std::size_t level = which == 0 ? checkpoint : p.finest_level();
        INFO(group);
        const auto beyond = static_cast<std::int32_t>(p.base_vertices + static_cast<VertexId>(level));
        check_vertex_damage("vertex.ptet.h5", set_entry(group, "vertices", m, 2, beyond, false), group + ": CRC-32 of the vertices does not match");
        check_vertex_damage("vertex-range.ptet.h5", set_entry(group, "vertices", m, 2, beyond, true),
                            group + "/vertices: expected vertex ids of level " + std::to_string(level) + " from 0 to " + std::to_string(beyond - 1));
        check_vertex_damage("vertex-count.ptet.h5", set_count(group, static_cast<std::int64_t>(m) - 1), group + "@count: expected " + std::to_string(m));
        check_vertex_damage("vertex-gone.ptet.h5", [&](hid_t file) { H5Ldelete(file, group.c_str(), H5P_DEFAULT); }, group + ": missing");
        // An entry moved to another vertex of the level, its checksum made to match: verify says so.
        const auto other = static_cast<std::int32_t>(at[which][2] == 0 ? 1 : 0);
        const Archive a = open_archive(modified_copy(path, dir.file("vertex-moved.ptet.h5"), set_entry(group, "vertices", m, 2, other, true)));
        const VerifyReport report = a.verify(nullptr);
        REQUIRE(report.problems.size() == 1);
        CHECK_THAT(report.problems[0], Catch::Contains(group + "/vertices: entry 2 is " + std::to_string(other)));
    }
    // Both gone: the input vertex ids give the corners.
    const std::string both = dir.file("vertices-gone.ptet.h5");
    const Archive a = open_archive(modified_copy(path, both, [](hid_t file) {
        H5Ldelete(file, "/ptet/triangles/checkpoint_0", H5P_DEFAULT);
        H5Ldelete(file, "/ptet/triangles/finest", H5P_DEFAULT);
    }));
    for (const std::size_t k : {std::size_t(1), below, checkpoint, above}) CHECK(first_difference(a.extract(k), extract_level(p, k)) == "");
    CHECK(!a.verify(nullptr).ok());
}

TEST_CASE("endpoint placement: each level's volume from its tets' lives is the volume of the level itself", "[archive]") {
    // Random collapses (flat and inverted tets, volumes that cancel) and a simplified mesh.
    const bool simplified = GENERATE(false, true);
    INFO((simplified ? "simplified" : "random collapses"));
    const TetMesh cube = test::fielded_cube(5);
    SimplifyOptions so;
    so.keep_ratio = 0.05;
    const Progressive p = simplified ? build_progressive(cube, batch_collapses(simplify(cube, so).sequence, static_cast<VertexId>(cube.points.size())))
                                     : test::random_progressive(4, 120, 41);
    double magnitude = 0;
    const std::vector<double> volumes = archive_layout::endpoint_level_volumes(p, magnitude);
    REQUIRE(volumes.size() == p.finest_level() + 1);
    double largest = 0;
    for (std::size_t k = 0; k <= p.finest_level(); ++k) {
        const TetMesh level = extract_level(p, k);
        double direct = 0;
        for (std::size_t t = 0; t < level.tets.size(); ++t) direct += signed_volume(level, static_cast<TetId>(t));
        INFO("level " << k);
        CHECK(volumes[k] == Approx(direct).epsilon(1e-12).margin(1e-12 * magnitude));
        largest = std::max(largest, std::fabs(direct));
    }
    CHECK(magnitude >= largest);
    // The writer's sums, split by split, give the same column.
    const codec::ChunkEncoder encoder(p, codec::lossless_layout(p));
    const codec::VolumeSum level0 = codec::level_volume(encoder.initial_state());
    const auto changes = archive_layout::split_volume_changes(p, encoder, 16);
    const std::vector<double> accumulated = archive_layout::accumulated_volumes(level0.signed_sum, changes);
    REQUIRE(accumulated.size() == volumes.size());
    for (std::size_t k = 0; k < volumes.size(); ++k) CHECK(accumulated[k] == Approx(volumes[k]).epsilon(1e-12).margin(1e-12 * magnitude));
    CHECK_THROWS_AS(archive_layout::endpoint_level_volumes(test::random_progressive(3, 20, 5, Placement::midpoint), magnitude), std::logic_error);
}
