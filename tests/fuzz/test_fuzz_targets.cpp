// The fuzz targets (tools/fuzz/fuzz_targets.h) on their seeds and on seeded mutations of them:
// flipped bits, cut and repeated ranges, inserted bytes, and numbers swapped for huge, negative
// or malformed ones. Every input must be accepted or refused with a ptet::Error; a crash or
// another exception fails the test (and, in the sanitizer build, any memory error). This is a
// short deterministic run of what the libFuzzer binaries do for as long as they are let.
#include "tools/fuzz/fuzz_targets.h"
#include "format/archive.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <fstream>
#include <random>

using namespace ptet;
using fuzz::Bytes;

namespace {

Bytes mutated(const Bytes& seed, std::mt19937& rng) {
    Bytes b = seed;
    const auto pick = [&](std::size_t n) { return n ? static_cast<std::size_t>(rng() % n) : 0; };
    static const char* const numbers[] = {"0", "-1", "1e308", "nan", "2147483648", "99999999999999999999", "-0",
                                          "4294967295", "1.5", "inf", ""};
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
        switch (rng() % 6) {
            case 0:  // flip a bit
                if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
                break;
            case 1:  // cut the end
                b.resize(pick(b.size() + 1));
                break;
            case 2: {  // cut a range out
                const std::size_t at = pick(b.size() + 1), n = std::min<std::size_t>(pick(64), b.size() - at);
                b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
                break;
            }
            case 3: {  // repeat a range
                const std::size_t at = pick(b.size() + 1), n = std::min<std::size_t>(pick(64), b.size() - at);
                const Bytes piece(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
                b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), piece.begin(), piece.end());
                break;
            }
            case 4:  // insert a random byte
                b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), static_cast<std::uint8_t>(rng()));
                break;
            default: {  // a digit run becomes another number (text formats' counts and ids)
                std::size_t at = pick(b.size());
                while (at < b.size() && !(b[at] >= '0' && b[at] <= '9')) ++at;
                std::size_t end = at;
                while (end < b.size() && b[end] >= '0' && b[end] <= '9') ++end;
                const std::string number = numbers[rng() % (sizeof(numbers) / sizeof(numbers[0]))];
                b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(end));
                b.insert(b.begin() + static_cast<std::ptrdiff_t>(at), number.begin(), number.end());
                break;
            }
        }
    }
    return b;
}

void run_target(const std::string& name, int mutations) {
    const fuzz::Target& target = fuzz::target(name);
    const std::vector<Bytes> seeds = target.seeds();
    REQUIRE(!seeds.empty());
    std::mt19937 rng(20261216);
    for (const Bytes& seed : seeds) REQUIRE_NOTHROW(target.run(seed.data(), seed.size()));
    for (int i = 0; i < mutations; ++i) {
        const Bytes input = mutated(seeds[static_cast<std::size_t>(i) % seeds.size()], rng);
        INFO("target " << name << ", mutation " << i << ", " << input.size() << " bytes");
        REQUIRE_NOTHROW(target.run(input.data(), input.size()));
    }
}

}  // namespace

TEST_CASE("fuzz target tetgen: mutated .node/.ele pairs are read or refused", "[fuzz]") { run_target("tetgen", 1500); }
TEST_CASE("fuzz target off: mutated OFF files are read or refused", "[fuzz]") { run_target("off", 1500); }
TEST_CASE("fuzz target vtu: mutated VTU files are read or refused", "[fuzz]") { run_target("vtu", 400); }
TEST_CASE("fuzz target vtk: mutated legacy VTK files are read or refused", "[fuzz]") { run_target("vtk", 1500); }
TEST_CASE("fuzz target gmsh: mutated Gmsh files are read or refused", "[fuzz]") { run_target("gmsh", 1500); }
TEST_CASE("fuzz target medit: mutated .mesh/.sol pairs are read or refused", "[fuzz]") { run_target("medit", 1500); }
TEST_CASE("fuzz target meshb: mutated .meshb/.solb pairs are read or refused", "[fuzz]") { run_target("meshb", 1500); }
TEST_CASE("fuzz target vsplit_chunk: mutated chunks are decoded or refused", "[fuzz]") { run_target("vsplit_chunk", 1500); }
TEST_CASE("fuzz target checkpoint: mutated checkpoints are decoded or refused", "[fuzz]") { run_target("checkpoint", 1500); }
TEST_CASE("fuzz target input_id_table: mutated tables are decoded or refused", "[fuzz]") { run_target("input_id_table", 1500); }
TEST_CASE("fuzz target archive: mutated archive files are read or refused", "[fuzz]") { run_target("archive", 1500); }

TEST_CASE("fuzz target vsplit_chunk: the inputs libFuzzer found are refused", "[fuzz]") {
    // tests/data/fuzz/vsplit_chunk: input-tet-rank-overflow.bin made an input tet id's rank
    // overflow (base + a 64-bit residual), which the sanitizer build stops at.
    const fuzz::Target& target = fuzz::target("vsplit_chunk");
    for (const char* name : {"input-tet-rank-overflow.bin"}) {
        INFO(name);
        const std::string bytes = test::read_text(test::data_path(std::string("fuzz/vsplit_chunk/") + name));
        REQUIRE(!bytes.empty());
        REQUIRE_NOTHROW(target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()));
    }
}

TEST_CASE("fuzz target archive: its seeds are whole archives, every level decoded and verified", "[fuzz]") {
    // The target takes refusals as they come, so a seed it could not read would start every
    // mutation from nothing.
    const test::ScratchDir dir("fuzz_archive_seeds");
    const std::vector<Bytes> seeds = fuzz::target("archive").seeds();
    REQUIRE(seeds.size() == 4);
    for (std::size_t i = 0; i < seeds.size(); ++i) {
        INFO("seed " << i);
        const std::string path = dir.file("seed-" + std::to_string(i) + ".ptet.h5");
        {
            std::ofstream out(path, std::ios::binary);
            out.write(reinterpret_cast<const char*>(seeds[i].data()), static_cast<std::streamsize>(seeds[i].size()));
        }
        const Archive archive = open_archive(path);
        CHECK(archive.verify().ok());
        CHECK(archive.levels() > 20);
        CHECK(archive.extract(archive.finest_level()).tets.size() == 384);
    }
}

TEST_CASE("every fuzz target has a test case here") {
    std::vector<std::string> names;
    for (const auto& t : fuzz::targets()) names.push_back(t.name);
    CHECK(names == std::vector<std::string>{"tetgen", "off", "vtu", "vtk", "gmsh", "medit", "meshb", "vsplit_chunk", "checkpoint", "input_id_table",
                                             "archive"});
}
