// Reading filtered datasets chunk by chunk past HDF5's pipeline (h5::Dataset::read_chunks_directly):
// the same values as written for every layout the archive writer uses, HDF5's own path for any
// other, and damage still reported; the cached read driver reading what HDF5's own reads; and
// every object's links and attributes in its checksummed header.
#include "common/error.h"
#include "format/archive.h"
#include "format/h5.h"
#include "format/h5_read_driver.h"
#include "tests/archive/archive_fixtures.h"
#include "tests/support/test_support.h"

#include <hdf5.h>

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

template <class T>
std::vector<T> ramp(std::size_t n, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<T> v(n);
    for (std::size_t i = 0; i < n; ++i) {
        if constexpr (std::is_floating_point_v<T>) {
            v[i] = std::uniform_real_distribution<T>(-1e3, 1e3)(rng);
        } else {
            v[i] = static_cast<T>(i / 3 + rng() % 17);  // compressible, not constant
        }
    }
    return v;
}

std::vector<char> file_bytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

TEST_CASE("filtered chunked datasets read chunk by chunk equal what was written", "[archive][h5]") {
    const ScratchDir dir("h5_direct");
    const std::string path = dir.file("d.h5");
    const auto i64 = ramp<std::int64_t>(4 * 2503, 1);  // 2503 rows of 4: the last chunk is partial
    const auto f64 = ramp<double>(3 * 1001, 2);
    const auto i32 = ramp<std::int32_t>(777, 3);
    const auto u8 = ramp<std::uint8_t>(1235, 4);  // odd chunk bytes: Fletcher-32's odd tail
    const h5::DatasetOptions every{100, true, 6, true}, deflate_only{64, false, 6, false}, sum_only{50, false, 0, true},
        shuffle_sum{128, true, 0, true}, whole{0, true, 6, true};
    {
        h5::File f = h5::File::create(path);
        const h5::Group g = f.root();
        g.write("i64_every", i64, 4, every);
        g.write("i64_deflate", i64, 4, deflate_only);
        g.write("i64_whole", i64, 4, whole);
        g.write("f64_sum", f64, 3, sum_only);
        g.write("f64_shuffle_sum", f64, 3, shuffle_sum);
        g.write("i32_every", i32, 0, every);
        g.write("u8_every", u8, 0, h5::DatasetOptions{247, true, 6, true});
        g.write("contiguous", i64, 4, h5::DatasetOptions{0, false, 0, false});
        f.close();
    }
    const h5::File f = h5::File::open_read(path);
    const h5::Group g = f.root();
    const auto direct = [&](const char* name, auto expected) {
        INFO(name);
        using T = typename decltype(expected)::value_type;
        const h5::Dataset d = g.open_dataset(name);
        std::vector<T> got(expected.size());
        CHECK(d.read_chunks_directly(h5::Type<T>::memory(), got.data()));
        CHECK(got == expected);
        CHECK(d.read<T>() == expected);
    };
    direct("i64_every", i64);
    direct("i64_deflate", i64);
    direct("i64_whole", i64);
    direct("f64_sum", f64);
    direct("f64_shuffle_sum", f64);
    direct("i32_every", i32);
    direct("u8_every", u8);

    // Row ranges: within a chunk, across chunks, to the partial last one.
    {
        const h5::Dataset d = g.open_dataset("i64_every");
        for (const auto& [first, count] : std::vector<std::pair<std::uint64_t, std::uint64_t>>{{0, 1}, {37, 20}, {95, 10}, {150, 700}, {2400, 103}, {2502, 1}}) {
            INFO("rows " << first << " + " << count);
            std::vector<std::int64_t> rows(4 * count);
            REQUIRE(d.read_rows_directly(h5::Type<std::int64_t>::memory(), first, count, rows.data()));
            CHECK(std::equal(rows.begin(), rows.end(), i64.begin() + static_cast<std::ptrdiff_t>(4 * first)));
            CHECK(d.read_rows<std::int64_t>(first, count) == rows);
        }
        std::vector<std::int64_t> past(8);
        CHECK_FALSE(d.read_rows_directly(h5::Type<std::int64_t>::memory(), 2502, 2, past.data()));
        CHECK_THROWS_AS(d.read_rows<std::int64_t>(2502, 2), Error);
    }
    // Stored otherwise, or asked for in another type: HDF5's own path, which converts.
    std::vector<std::int64_t> untouched(i64.size());
    CHECK_FALSE(g.open_dataset("contiguous").read_chunks_directly(h5::Type<std::int64_t>::memory(), untouched.data()));
    CHECK(g.open_dataset("contiguous").read<std::int64_t>() == i64);
    std::vector<double> as_double(i64.size());
    CHECK_FALSE(g.open_dataset("i64_every").read_chunks_directly(h5::Type<double>::memory(), as_double.data()));
    const auto converted = g.open_dataset("i64_every").read<double>();
    CHECK(converted[5] == static_cast<double>(i64[5]));
}

TEST_CASE("a damaged chunk is not read directly, and HDF5 reports it", "[archive][h5][damage]") {
    const ScratchDir dir("h5_direct_damage");
    const std::string path = dir.file("d.h5");
    const auto values = ramp<std::int64_t>(4 * 900, 5);
    {
        h5::File f = h5::File::create(path);
        f.root().write("tets", values, 4, h5::DatasetOptions{300, true, 6, true});
        f.close();
    }
    // The stored bytes of the second chunk, found in the file and one of them inverted.
    std::vector<std::uint8_t> stored;
    {
        const h5::File f = h5::File::open_read(path);
        const h5::Dataset d = f.root().open_dataset("tets");
        const hsize_t offset[2] = {300, 0};
        hsize_t size = 0;
        REQUIRE(H5Dget_chunk_storage_size(d.id(), offset, &size) >= 0);
        stored.resize(static_cast<std::size_t>(size));
        std::uint32_t mask = 0;
        REQUIRE(H5Dread_chunk(d.id(), H5P_DEFAULT, offset, &mask, stored.data()) >= 0);
    }
    std::vector<char> bytes = file_bytes(path);
    const auto at = std::search(bytes.begin(), bytes.end(), stored.begin(), stored.end(),
                                [](char a, std::uint8_t b) { return static_cast<std::uint8_t>(a) == b; });
    REQUIRE(at != bytes.end());
    for (const std::size_t flip : {std::size_t(0), stored.size() / 2, stored.size() - 1}) {
        INFO("byte " << flip << " of " << stored.size());
        std::vector<char> damaged = bytes;
        damaged[static_cast<std::size_t>(at - bytes.begin()) + flip] ^= 0x10;
        const std::string copy = dir.file("damaged.h5");
        std::ofstream(copy, std::ios::binary).write(damaged.data(), static_cast<std::streamsize>(damaged.size()));
        const h5::File f = h5::File::open_read(copy);
        const h5::Dataset d = f.root().open_dataset("tets");
        std::vector<std::int64_t> got(values.size());
        CHECK_FALSE(d.read_chunks_directly(h5::Type<std::int64_t>::memory(), got.data()));
        CHECK_THROWS_AS(d.read<std::int64_t>(), Error);
    }
}

TEST_CASE("a missing object is named as missing, one that does not open as such", "[archive][h5][damage]") {
    const ScratchDir dir("h5_missing");
    const std::string path = dir.file("m.h5");
    {
        h5::File f = h5::File::create(path);
        f.root().create_group("g").set_attribute<std::int32_t>("a", 1);
        f.root().write("d", std::vector<std::int64_t>{1, 2, 3}, 0, h5::DatasetOptions{});
        f.close();
    }
    const h5::File f = h5::File::open_read(path);
    const h5::Group root = f.root();
    const auto message = [](const auto& call) {
        try {
            call();
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    CHECK_THAT(message([&] { root.open_group("none"); }), Catch::Contains("/none: expected a group, found nothing"));
    CHECK_THAT(message([&] { root.open_dataset("none"); }), Catch::Contains("/none: expected a dataset, found nothing"));
    CHECK_THAT(message([&] { root.open_group("d"); }), Catch::Contains("/d: cannot open the group"));
    CHECK_THAT(message([&] { root.open_dataset("g"); }), Catch::Contains("/g: cannot open the dataset"));
    CHECK_THAT(message([&] { root.open_group("g").attribute<std::int32_t>("b"); }), Catch::Contains("/g@b: expected an attribute, found none"));
    CHECK(root.open_group("g").attribute<std::int32_t>("a") == std::vector<std::int32_t>{1});
    CHECK_THAT(message([&] { h5::File::open_read(dir.file("absent.h5")); }), Catch::Contains("expected an HDF5 file, found none"));
    // A file cut short says so: HDF5's reason is kept, not lost to the question what it is.
    const std::vector<char> bytes = file_bytes(path);
    std::ofstream(dir.file("cut.h5"), std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
    CHECK_THAT(message([&] { h5::File::open_read(dir.file("cut.h5")); }),
               Catch::Contains("cannot open the HDF5 file") && Catch::Contains("truncated file"));
}

namespace {

// Every dataset and attribute of the file's groups g0..g9 and the root, as bytes, or "error"
// at the first read that fails: what a reader sees of the file.
std::string contents_seen(const std::string& path, hid_t fapl) {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
    if (file < 0) return "no file";
    std::string seen;
    const auto read_object = [&](hid_t group, const std::string& name) {
        const hid_t d = H5Dopen2(group, name.c_str(), H5P_DEFAULT);
        if (d < 0) return false;
        const hid_t space = H5Dget_space(d);
        const hssize_t n = space >= 0 ? H5Sget_simple_extent_npoints(space) : -1;
        const hid_t type = H5Dget_type(d);
        const std::size_t element = type >= 0 ? H5Tget_size(type) : 0;
        std::string bytes(n > 0 ? static_cast<std::size_t>(n) * element : 0, '\0');
        const bool ok = n >= 0 && element > 0 && (n == 0 || H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) >= 0);
        if (type >= 0) H5Tclose(type);
        if (space >= 0) H5Sclose(space);
        H5Dclose(d);
        seen += name + "=" + bytes + ";";
        return ok;
    };
    bool ok = true;
    for (int i = 0; i <= 10 && ok; ++i) {
        const hid_t g = i < 10 ? H5Gopen2(file, ("g" + std::to_string(i)).c_str(), H5P_DEFAULT) : H5Gopen2(file, "/", H5P_DEFAULT);
        if (g < 0) {
            ok = false;
            break;
        }
        std::int64_t value = 0;
        const hid_t a = H5Aopen(g, "counter", H5P_DEFAULT);
        ok = a >= 0 && H5Aread(a, H5T_NATIVE_INT64, &value) >= 0;
        if (a >= 0) H5Aclose(a);
        seen += "counter=" + std::to_string(value) + ";";
        for (const char* name : {"small", "chunked", "contiguous"}) ok = ok && read_object(g, name);
        H5Gclose(g);
    }
    H5Fclose(file);
    H5Eclear2(H5E_DEFAULT);
    return ok ? seen : "error";
}

}  // namespace

TEST_CASE("an object behind a damaged header is named as damaged, not as missing", "[archive][h5][damage]") {
    const ScratchDir dir("h5_damaged_header");
    const std::string path = dir.file("h.h5");
    {
        h5::File f = h5::File::create(path);
        f.root().create_group("g").create_group("h").set_attribute<std::int32_t>("a", 1);
        f.close();
    }
    haddr_t g_header = HADDR_UNDEF;
    {
        const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        REQUIRE(file >= 0);
        H5O_info_t info;
        REQUIRE(H5Oget_info_by_name2(file, "g", &info, H5O_INFO_BASIC, H5P_DEFAULT) >= 0);
        g_header = info.addr;
        H5Fclose(file);
    }
    std::vector<char> bytes = file_bytes(path);
    REQUIRE(g_header + 12 < bytes.size());
    bytes[g_header + 12] = static_cast<char>(bytes[g_header + 12] ^ 0x5a);  // inside g's checksummed header
    {
        std::ofstream out(path, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    }
    const h5::File f = h5::File::open_read(path);
    std::string message = "no error";
    try {
        f.root().open_group("g/h");
    } catch (const Error& e) {
        message = e.what();
    }
    CHECK_THAT(message, Catch::Contains("/g/h: cannot open the group (nor can it be looked up: the file is damaged there)"));
    CHECK_THAT(message, !Catch::Contains("found nothing"));
}

TEST_CASE("the cached read driver reads what HDF5's own driver reads, whole or truncated", "[archive][h5][damage]") {
    // Metadata spread over many blocks (ten groups, each with an attribute and three datasets),
    // raw data small, chunked and filtered, and contiguous across block boundaries.
    const ScratchDir dir("h5_driver");
    const std::string path = dir.file("d.h5");
    {
        h5::File f = h5::File::create(path);
        for (int i = 0; i <= 10; ++i) {
            const h5::Group g = i < 10 ? f.root().create_group("g" + std::to_string(i)) : f.root();
            g.set_attribute<std::int64_t>("counter", i * 1000 + 7);
            g.write("small", ramp<std::int32_t>(5 + static_cast<std::size_t>(i), 10 + i), 0, h5::DatasetOptions{});
            g.write("chunked", ramp<double>(3 * 700, 20 + i), 3, h5::DatasetOptions{256, true, 6, true});
            g.write("contiguous", ramp<std::uint8_t>(20000 + 3001 * static_cast<std::size_t>(i), 30 + i), 0,
                    h5::DatasetOptions{0, false, 0, false});
        }
        f.close();
    }
    const hid_t cached = h5::cached_read_access();
    REQUIRE(cached >= 0);
    const std::string whole = contents_seen(path, H5P_DEFAULT);
    REQUIRE(whole != "error");
    CHECK(contents_seen(path, cached) == whole);
    // Through the wrappers too: File::open_read takes the driver.
    CHECK(h5::File::open_read(path).root().open_group("g3").open_dataset("contiguous").read<std::uint8_t>() ==
          ramp<std::uint8_t>(20000 + 3001 * 3, 33));
    // Cut anywhere, the file reads the same through both: refused alike, never other values.
    const std::vector<char> bytes = file_bytes(path);
    const std::string cut = dir.file("cut.h5");
    for (std::size_t size = 0; size < bytes.size(); size += bytes.size() / 53 + 1) {
        INFO("first " << size << " of " << bytes.size() << " bytes");
        std::ofstream(cut, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(size));
        CHECK(contents_seen(cut, cached) == contents_seen(cut, H5P_DEFAULT));
    }
    H5Pclose(cached);
}

namespace {

// A dataset made through the C API with creation properties `dcpl`, of `rows` x `width` i64 (rank
// 1 when width is 0); `write(dataset)` fills what it wants of it.
template <class Write>
void make_dataset(const std::string& path, const char* name, hsize_t rows, hsize_t width, hid_t dcpl, const Write& write) {
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    REQUIRE(file >= 0);
    const hsize_t dims[2] = {rows, width};
    const hid_t space = H5Screate_simple(width == 0 ? 1 : 2, dims, nullptr);
    const hid_t d = H5Dcreate2(file, name, H5T_STD_I64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    INFO(name);
    REQUIRE(d >= 0);
    write(d);
    H5Dclose(d);
    H5Sclose(space);
    H5Fclose(file);
}

}  // namespace

TEST_CASE("a dataset holding less than its extent claims is refused before anything is allocated for it", "[archive][h5][damage]") {
    const ScratchDir dir("h5_claims");
    const std::string path = dir.file("c.h5");
    h5::File::create(path).close();
    const auto values = ramp<std::int64_t>(3 * 1000, 7);
    const auto refused = [&](const char* name, const std::string& why) {
        INFO(name);
        const h5::File f = h5::File::open_read(path);
        const h5::Dataset d = f.root().open_dataset(name);
        CHECK_THROWS_WITH(d.read<std::int64_t>(), Catch::Contains(std::string("/") + name) && Catch::Contains(why));
        CHECK_THROWS_WITH(d.read_rows<std::int64_t>(0, 1), Catch::Contains(why));
    };
    const hid_t chunked = H5Pcreate(H5P_DATASET_CREATE);
    const hsize_t chunk[2] = {100, 3};
    H5Pset_chunk(chunked, 2, chunk);
    H5Pset_shuffle(chunked);
    H5Pset_deflate(chunked, 6);
    H5Pset_fletcher32(chunked);

    // Only the first 100 of 1000 rows written: HDF5 would read zeros for the other nine chunks.
    make_dataset(path, "part", 1000, 3, chunked, [&](hid_t d) {
        const hid_t file_space = H5Dget_space(d);
        const hsize_t start[2] = {0, 0}, count[2] = {100, 3};
        H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr);
        const hid_t memory = H5Screate_simple(2, count, nullptr);
        H5Dwrite(d, H5T_NATIVE_INT64, memory, file_space, H5P_DEFAULT, values.data());
        H5Sclose(memory);
        H5Sclose(file_space);
    });
    refused("part", "9 of its 10 chunks are missing");

    // A billion rows claimed in a file of a few kilobytes, nothing written.
    make_dataset(path, "billion", 1000000000, 3, chunked, [](hid_t) {});
    refused("billion", "10000000 of its 10000000 chunks are missing");

    // A chunk of 2^20 values whose stored bytes claim to be deflated: far more than any deflate
    // stream of 16 bytes inflates to.
    const hid_t one_chunk = H5Pcreate(H5P_DATASET_CREATE);
    const hsize_t big_chunk[1] = {hsize_t(1) << 20};
    H5Pset_chunk(one_chunk, 1, big_chunk);
    H5Pset_deflate(one_chunk, 6);
    make_dataset(path, "bomb", hsize_t(1) << 20, 0, one_chunk, [](hid_t d) {
        const hsize_t offset[1] = {0};
        const std::uint8_t bytes[16] = {0x78, 0x9c};
        REQUIRE(H5Dwrite_chunk(d, H5P_DEFAULT, 0, offset, sizeof bytes, bytes) >= 0);
    });
    refused("bomb", "more than its 16 stored bytes inflate to");

    // Contiguous, its space never allocated.
    const hid_t late = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_layout(late, H5D_CONTIGUOUS);
    H5Pset_alloc_time(late, H5D_ALLOC_TIME_LATE);
    make_dataset(path, "unwritten", 1000, 0, late, [](hid_t) {});
    refused("unwritten", "holds 0 bytes of the 8000 its extent claims");

    // Data in another file: a reader of the archive must not read whatever that names.
    const hid_t external = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_external(external, dir.file("elsewhere.bin").c_str(), 0, 8000);
    make_dataset(path, "external", 1000, 0, external, [&](hid_t d) {
        H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    });
    refused("external", "external files");

    // A filter the archive never uses (HDF5's scale-offset, which stores a constant in no bytes).
    const hid_t scaled = H5Pcreate(H5P_DATASET_CREATE);
    const hsize_t rows_chunk[1] = {500};
    H5Pset_chunk(scaled, 1, rows_chunk);
    H5Pset_scaleoffset(scaled, H5Z_SO_INT, H5Z_SO_INT_MINBITS_DEFAULT);
    make_dataset(path, "scaled", 1000, 0, scaled, [&](hid_t d) {
        H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    });
    refused("scaled", "uses HDF5 filter 6; expected only shuffle, deflate and Fletcher32");

    // All of it written: read as before.
    make_dataset(path, "whole", 1000, 3, chunked, [&](hid_t d) {
        H5Dwrite(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
    });
    for (const hid_t p : {chunked, one_chunk, late, external, scaled}) H5Pclose(p);
    const h5::File f = h5::File::open_read(path);
    CHECK(f.root().open_dataset("whole").read<std::int64_t>() == values);
    CHECK(f.root().open_dataset("whole").read_rows<std::int64_t>(999, 1) == std::vector<std::int64_t>(values.end() - 3, values.end()));
}

TEST_CASE("every object of an archive keeps its links and attributes in its checksummed header", "[archive][h5][damage]") {
    // Past 8 links or attributes HDF5 moves them to a fractal heap whose blocks carry no
    // checksum, and HDF5 1.10 crashed on a damaged one (fuzz_archive). The writer keeps them
    // compact in every group and dataset, the root group too, up to its caps: the labels of a
    // field with more named values than kCompactAttributes go to dense storage, since HDF5 takes
    // a time growing with their count for each one added to a header.
    const bool many_labels = GENERATE(false, true);
    const ScratchDir dir("h5_compact");
    const std::string path = dir.file("a.ptet.h5");
    ArchiveOptions options;
    options.splits_per_chunk = 16;
    options.checkpoint_fractions = {0.3, 0.6};
    options.finest_checkpoint = true;
    options.parameters = {{"a", "1"}, {"b", "2"}, {"c", "3"}, {"d", "4"}, {"e", "5"}, {"f", "6"}, {"g", "7"}, {"h", "8"}, {"i", "9"}};
    Progressive p = test::random_progressive(3, 60, 7, Placement::midpoint);
    const std::size_t label_count = many_labels ? h5::kCompactAttributes + 500 : 12;
    Field tagged{"zone", 1, {}};
    for (std::size_t t = 0; t < p.mesh.tets.size(); ++t) tagged.values.push_back(static_cast<double>(t % 3));
    for (std::size_t i = 0; i < label_count; ++i) tagged.labels.push_back({static_cast<std::int32_t>(i), "value " + std::to_string(i)});
    p.mesh.cell_fields.push_back(tagged);
    write_archive(path, p, options);

    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    REQUIRE(file >= 0);
    struct Seen {
        int objects = 0, groups = 0, dense_groups = 0, dense_attributes = 0, dense_past_cap = 0;
        std::size_t most_links = 0, most_attributes = 0;
    } seen;
    const auto visit = [](hid_t root, const char* name, const H5O_info_t* info, void* data) -> herr_t {
        auto& s = *static_cast<Seen*>(data);
        ++s.objects;
        H5O_info_t sizes;
        if (H5Oget_info_by_name2(root, name, &sizes, H5O_INFO_META_SIZE | H5O_INFO_NUM_ATTRS, H5P_DEFAULT) < 0) return -1;
        const bool dense = sizes.meta_size.attr.heap_size > 0 || sizes.meta_size.attr.index_size > 0;
        const bool past_cap = sizes.num_attrs > h5::kCompactAttributes;
        s.dense_attributes += dense && !past_cap;
        s.dense_past_cap += dense && past_cap;
        s.most_attributes = std::max<std::size_t>(s.most_attributes, static_cast<std::size_t>(sizes.num_attrs));
        if (info->type == H5O_TYPE_GROUP) {
            ++s.groups;
            H5G_info_t group;
            if (H5Gget_info_by_name(root, name, &group, H5P_DEFAULT) < 0) return -1;
            s.dense_groups += group.storage_type != H5G_STORAGE_TYPE_COMPACT;
            s.most_links = std::max<std::size_t>(s.most_links, static_cast<std::size_t>(group.nlinks));
        }
        return 0;
    };
    const herr_t rc = H5Ovisit2(file, H5_INDEX_NAME, H5_ITER_INC, visit, &seen, H5O_INFO_BASIC);
    H5Fclose(file);
    REQUIRE(rc >= 0);
    CHECK(seen.groups > 5);
    CHECK(seen.objects > 30);
    CHECK(seen.most_links > 8);  // where HDF5's default would have gone dense
    CHECK(seen.most_attributes > 8);
    CHECK(seen.dense_groups == 0);
    CHECK(seen.dense_attributes == 0);
    CHECK(seen.dense_past_cap == (many_labels ? 1 : 0));
    CHECK(open_archive(path).extract(0).cell_fields.back().labels == tagged.labels);
}
