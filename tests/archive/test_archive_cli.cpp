// The archive commands of the CLI: ptet extract, ptet verify, ptet info on an archive.
#include "converters/converters.h"
#include "format/archive.h"
#include "tests/archive/archive_fixtures.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <fstream>

using namespace ptet;

namespace {

struct Fixture {
    test::ScratchDir dir{"archive-cli"};
    Progressive p = test::random_progressive(3, 40, 12);
    TetMesh input = restore_input(p);
    std::string archive = dir.file("cube.ptet.h5");
    std::string original = dir.file("cube.vtu");
    Fixture() {
        ArchiveOptions o;
        o.splits_per_chunk = 8;
        o.checkpoint_fractions = {0.5};
        write_archive(archive, p, o);
        write_mesh(original, input);
    }
};

}  // namespace

TEST_CASE("ptet extract --ratio 1 gives back the input exactly", "[archive][cli]") {
    Fixture f;
    const auto r = test::run_ptet({"extract", f.archive, "-o", f.dir.file("out.vtu"), "--ratio", "1"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(first_difference(read_mesh(f.dir.file("out.vtu")), f.input) == "");
}

TEST_CASE("ptet extract picks a level by number, tets and field error", "[archive][cli]") {
    Fixture f;
    auto r = test::run_ptet({"extract", f.archive, "-o", f.dir.file("base.vtu"), "--level", "0"});
    REQUIRE(r.exit_code == 0);
    CHECK(first_difference(read_mesh(f.dir.file("base.vtu")), extract_level(f.p, 0)) == "");
    r = test::run_ptet({"extract", f.archive, "-o", f.dir.file("t.off"), "--tets", "100"});
    REQUIRE(r.exit_code == 0);
    CHECK(read_mesh(f.dir.file("t.off")).tets.size() >= 100);
    r = test::run_ptet({"extract", f.archive, "-o", f.dir.file("e.vtu"), "--max-field-error", "0"});
    CHECK(r.exit_code == 0);
}

TEST_CASE("ptet extract: usage errors exit 2, bad input exits 1", "[archive][cli]") {
    Fixture f;
    CHECK(test::run_ptet({"extract", f.archive, "-o", f.dir.file("x.vtu")}).exit_code == 2);
    CHECK(test::run_ptet({"extract", f.archive, "-o", f.dir.file("x.vtu"), "--level", "1", "--tets", "5"}).exit_code == 2);
    const auto r = test::run_ptet({"extract", f.archive, "-o", f.dir.file("x.vtu"), "--level", "100000"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("level") != std::string::npos);
    CHECK(test::run_ptet({"extract", f.dir.file("none.ptet.h5"), "-o", f.dir.file("x.vtu"), "--level", "0"}).exit_code == 1);
    CHECK(test::run_ptet({"extract", f.archive, "-o", f.dir.file("x.xyz"), "--level", "0"}).exit_code == 1);
    // Values out of range are usage errors, each message saying what was expected.
    const std::vector<std::pair<std::vector<std::string>, std::string>> wrong = {
        {{"--ratio", "0"}, "--ratio: expected a fraction in (0, 1], found 0"},
        {{"--ratio", "nan"}, "--ratio: expected a fraction in (0, 1], found nan"},
        {{"--ratio", "0.5,1.5"}, "--ratio: expected a fraction in (0, 1], found 1.5"},
        {{"--tets", "-5"}, "--tets: expected a number of 0 or more, found -5"},
        {{"--max-field-error", "nan"}, "--max-field-error: expected a number of 0 or more, found nan"},
    };
    for (const auto& [options, message] : wrong) {
        std::vector<std::string> args = {"extract", f.archive, "-o", f.dir.file("x.vtu")};
        args.insert(args.end(), options.begin(), options.end());
        const auto w = test::run_ptet(args);
        INFO(w.err);
        CHECK(w.exit_code == 2);
        CHECK(w.err.find(message) != std::string::npos);
    }
    const auto angle = test::run_ptet({"simplify", f.original, "-o", f.dir.file("y.vtu"), "--feature-angle", "nan"});
    CHECK(angle.exit_code == 2);
    CHECK(angle.err.find("--feature-angle: expected a number from 0 to 180, found nan") != std::string::npos);
}

TEST_CASE("ptet extract writes several levels in one run, {} in -o naming each", "[archive][cli]") {
    Fixture f;
    test::ScratchDir out("extract-levels");
    const std::size_t K = f.p.finest_level();
    auto r = test::run_ptet({"extract", f.archive, "-o", out.file("lod-{}.vtu"), "--ratio", "1,0.2,0.6,0.2"});
    INFO(r.out << r.err);
    REQUIRE(r.exit_code == 0);
    const Archive archive = open_archive(f.archive);
    const std::vector<std::size_t> levels = {archive.level_for_ratio(0.2), archive.level_for_ratio(0.6), K};
    std::vector<std::string> names;
    for (std::size_t level : levels) {
        const std::string name = "lod-" + std::to_string(level) + ".vtu";
        names.push_back(name);
        CHECK(r.out.find(out.file(name) + ": level " + std::to_string(level)) != std::string::npos);
        CHECK(first_difference(read_mesh(out.file(name)), level == K ? f.input : extract_level(f.p, level)) == "");
    }
    std::sort(names.begin(), names.end());
    CHECK(out.files() == names);  // one file a level, nothing else left behind
    // TetGen's three files a level, levels by number.
    r = test::run_ptet({"extract", f.archive, "-o", out.file("t{}.node"), "--level", "0,5", "-q"});
    CHECK(r.exit_code == 0);
    CHECK(r.out.empty());
    CHECK(first_difference(read_mesh(out.file("t5.node")), extract_level(f.p, 5)) == "");
    CHECK(std::ifstream(out.file("t0.face")).good());
    // What OFF cannot hold (the cell fields) is said once, for all the levels.
    r = test::run_ptet({"extract", f.archive, "-o", out.file("w{}.off"), "--level", "0,5,9", "-q"});
    CHECK(r.exit_code == 0);
    std::size_t said = 0;
    for (std::size_t at = r.err.find("cell field(s) not written"); at != std::string::npos; at = r.err.find("cell field(s) not written", at + 1)) ++said;
    CHECK(said == 1);
    // One level may be named with {} too.
    CHECK(test::run_ptet({"extract", f.archive, "-o", out.file("one-{}.off"), "--tets", "1", "-q"}).exit_code == 0);
    CHECK(std::ifstream(out.file("one-0.off")).good());
}

TEST_CASE("ptet extract of several levels: no {} is a usage error, damage leaves no file", "[archive][cli]") {
    Fixture f;
    test::ScratchDir out("extract-levels");
    auto r = test::run_ptet({"extract", f.archive, "-o", out.file("x.vtu"), "--level", "1,2"});
    CHECK(r.exit_code == 2);
    CHECK(r.err.find("{}") != std::string::npos);
    CHECK(out.files().empty());
    // The last chunk damaged: the base comes first and is fine, the finest level fails; neither
    // file is left, nor anything written on the way.
    std::string bytes = test::read_text(f.archive);
    const std::size_t at = bytes.rfind("PTVS");
    REQUIRE(at != std::string::npos);
    bytes[at + 20] = static_cast<char>(bytes[at + 20] ^ 0x10);
    const std::string bad = f.dir.file("bad-last.ptet.h5");
    test::write_text(bad, bytes);
    r = test::run_ptet({"extract", bad, "-o", out.file("lod-{}.vtu"), "--level", "0," + std::to_string(f.p.finest_level())});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("chunk") != std::string::npos);
    CHECK(out.files().empty());
    r = test::run_ptet({"extract", f.archive, "-o", out.file("lod-{}.vtu"), "--level", "0,100000"});
    CHECK(r.exit_code == 1);
    CHECK(out.files().empty());
}

TEST_CASE("ptet verify passes a sound archive and names what is damaged", "[archive][cli]") {
    Fixture f;
    auto r = test::run_ptet({"verify", f.archive, "--against", f.original});
    INFO(r.out << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("all checks passed") != std::string::npos);

    std::string bytes = test::read_text(f.archive);
    const std::size_t at = bytes.find("PTVS");
    REQUIRE(at != std::string::npos);
    bytes[at + 40] = static_cast<char>(bytes[at + 40] ^ 0x10);
    test::write_text(f.dir.file("bad.ptet.h5"), bytes);
    r = test::run_ptet({"verify", f.dir.file("bad.ptet.h5")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("CRC32") != std::string::npos);
    r = test::run_ptet({"extract", f.dir.file("bad.ptet.h5"), "-o", f.dir.file("x.vtu"), "--ratio", "1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("chunk") != std::string::npos);

    // Against another mesh: the finest level differs.
    TetMesh other = f.input;
    other.points[3][1] += 1e-9;
    write_mesh(f.dir.file("other.vtu"), other);
    r = test::run_ptet({"verify", f.archive, "--against", f.dir.file("other.vtu")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("differs from the original") != std::string::npos);
}

TEST_CASE("ptet info summarises an archive in text and JSON", "[archive][cli]") {
    Fixture f;
    auto r = test::run_ptet({"info", f.archive});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("ptet archive, format 5.1") != std::string::npos);
    CHECK(r.out.find("vsplits") != std::string::npos);
    // Which levels a replay reaches, and how far.
    const auto last = open_archive(f.archive).summary().checkpoint_levels.back();
    INFO(r.out);
    CHECK(r.out.find("\n  levels above " + std::to_string(last) + " are replayed from it (up to " + std::to_string(40 - last) +
                     " splits), the input's own order from the base (40 splits)") != std::string::npos);
    r = test::run_ptet({"info", f.archive, "--json"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("\"format\": \"ptet-archive\"") != std::string::npos);
    CHECK(r.out.find("\"levels\": 41") != std::string::npos);
}

TEST_CASE("ptet simplify -o NAME.ptet.h5 writes an archive that verifies against its input", "[archive][cli]") {
    test::ScratchDir dir("archive-cli");
    const std::string input = test::data_path("post.vtu");
    auto r = test::run_ptet({"simplify", input, "-o", dir.file("post.ptet.h5"), "--ratio", "0.4", "--quiet",
                             "--preview-tets", "500"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    r = test::run_ptet({"verify", dir.file("post.ptet.h5"), "--against", input});
    INFO(r.out << r.err);
    CHECK(r.exit_code == 0);
    const Archive archive = open_archive(dir.file("post.ptet.h5"));
    CHECK(archive.summary().preview_tets >= 500);
    CHECK(archive.level_info(0).tets <= 3500 + 10);
    const std::string small = test::data_path("cylinder.vtu");
    r = test::run_ptet({"simplify", small, "-o", dir.file("q.ptet.h5"), "--ratio", "0.5", "--quiet", "--quantize", "20"});
    REQUIRE(r.exit_code == 0);
    CHECK(open_archive(dir.file("q.ptet.h5")).summary().quantize_bits == 20);
    CHECK(test::run_ptet({"verify", dir.file("q.ptet.h5"), "--against", small}).exit_code == 0);
    // Checkpoints where asked for (on the chunk boundary at or above the level of each fraction),
    // or none.
    r = test::run_ptet({"simplify", input, "-o", dir.file("cp.ptet.h5"), "--ratio", "0.1", "--quiet", "--checkpoints", "0.3,0.6",
                        "--splits-per-chunk", "256"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    {
        const Archive cp = open_archive(dir.file("cp.ptet.h5"));
        const auto levels = cp.summary().checkpoint_levels;
        REQUIRE(levels.size() == 2);
        const auto input_tets = static_cast<double>(cp.summary().input_tets);
        CHECK(static_cast<double>(cp.level_info(static_cast<std::size_t>(levels[0])).tets) >= 0.3 * input_tets);
        CHECK(static_cast<double>(cp.level_info(static_cast<std::size_t>(levels[1])).tets) >= 0.6 * input_tets);
        CHECK(cp.route_to(static_cast<std::size_t>(levels[0]) - 1).kind != LevelRoute::replay);  // cut, it is so far from the base
    }
    CHECK(test::run_ptet({"verify", dir.file("cp.ptet.h5"), "--against", input}).exit_code == 0);
    r = test::run_ptet({"simplify", input, "-o", dir.file("none.ptet.h5"), "--ratio", "0.1", "--quiet", "--checkpoints", "0",
                        "--splits-per-chunk", "256"});
    REQUIRE(r.exit_code == 0);
    CHECK(open_archive(dir.file("none.ptet.h5")).summary().checkpoint_levels.empty());
    CHECK(test::run_ptet({"info", dir.file("none.ptet.h5")}).out.find("\n  levels are replayed from the base (up to ") != std::string::npos);
    // --fast-levels: the finest level stored too; the input comes back from it.
    r = test::run_ptet({"simplify", input, "-o", dir.file("fast.ptet.h5"), "--ratio", "0.1", "--quiet", "--fast-levels"});
    REQUIRE(r.exit_code == 0);
    r = test::run_ptet({"info", dir.file("fast.ptet.h5")});
    CHECK(r.out.find("(the finest, with the input order") != std::string::npos);
    CHECK(r.out.find("ptet archive, format 6.0") != std::string::npos);
    CHECK(r.out.find("the table /ptet/checkpoints/input_tets instead") != std::string::npos);
    CHECK(r.out.find("the table /ptet/checkpoints/input_vertices instead") != std::string::npos);
    CHECK(r.out.find("finest level and input order: ") != std::string::npos);
    CHECK(test::run_ptet({"info", dir.file("fast.ptet.h5"), "--json"}).out.find("\"finest_checkpoint\": true") != std::string::npos);
    r = test::run_ptet({"verify", dir.file("fast.ptet.h5"), "--against", input});
    INFO(r.out << r.err);
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("input id tables") != std::string::npos);
    CHECK(test::run_ptet({"extract", dir.file("fast.ptet.h5"), "-o", dir.file("fast.vtu"), "--ratio", "1"}).exit_code == 0);
    CHECK(first_difference(read_mesh(dir.file("fast.vtu")), read_mesh(input)) == "");
    CHECK(test::run_ptet({"simplify", input, "-o", dir.file("bad.ptet.h5"), "--checkpoints", "2"}).exit_code == 2);
    CHECK(test::run_ptet({"simplify", input, "-o", dir.file("bad.ptet.h5"), "--splits-per-chunk", "0"}).exit_code == 2);
    // Fitted placement (coarse levels carry refitted values) and quadric placement (kept vertices
    // also move along their edges): the finest level is still the input.
    for (const std::string placement : {"fitted", "quadric"}) {
        INFO("placement " << placement);
        const std::string archive_path = dir.file(placement + ".ptet.h5"), level = dir.file(placement + ".vtu");
        r = test::run_ptet({"simplify", input, "-o", archive_path, "--ratio", "0.2", "--quiet", "--placement", placement});
        REQUIRE(r.exit_code == 0);
        r = test::run_ptet({"verify", archive_path, "--against", input});
        INFO(r.out << r.err);
        CHECK(r.exit_code == 0);
        CHECK(test::run_ptet({"extract", archive_path, "-o", level, "--ratio", "1"}).exit_code == 0);
        CHECK(first_difference(read_mesh(level), read_mesh(input)) == "");
        CHECK(open_archive(archive_path).summary().placement == placement);
    }
}

TEST_CASE("ptet extract --ratio 1 from a --fast-levels archive whose tet table is damaged: exit 1, no output", "[archive][cli]") {
    // Format 6.0 keeps the input tet order in that table alone: the input in its own order is
    // lost, every level of the hierarchy is not.
    Fixture f;
    ArchiveOptions o;
    o.splits_per_chunk = 8;
    o.use_fast_levels();
    const std::string fast = f.dir.file("fast.ptet.h5");
    write_archive(fast, f.p, o);
    std::string bytes = test::read_text(fast);
    const std::size_t at = bytes.find("PTIT");
    REQUIRE(at != std::string::npos);
    bytes[at + 12] = static_cast<char>(bytes[at + 12] ^ 0x04);
    const std::string bad = f.dir.file("bad-table.ptet.h5");
    test::write_text(bad, bytes);
    const std::string out = f.dir.file("lost.vtu");
    auto r = test::run_ptet({"extract", bad, "-o", out, "--ratio", "1"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("/ptet/checkpoints/input_tets") != std::string::npos);
    CHECK(!std::ifstream(out).good());  // no partial output
    const std::string below = std::to_string(f.p.finest_level() - 1);
    r = test::run_ptet({"extract", bad, "-o", f.dir.file("below.vtu"), "--level", below});
    INFO(r.err);
    CHECK(r.exit_code == 0);
    CHECK(first_difference(read_mesh(f.dir.file("below.vtu")), extract_level(f.p, f.p.finest_level() - 1)) == "");
    r = test::run_ptet({"verify", bad, "--against", f.original});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("input_tets") != std::string::npos);
}

TEST_CASE("ptet extract to Medit files writes each level's .sol, and removes one left from before", "[archive][cli][medit]") {
    Fixture f;
    test::ScratchDir out("extract-medit");
    auto r = test::run_ptet({"extract", f.archive, "-o", out.file("m{}.mesh"), "--level", "0,5", "-q"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(out.files() == std::vector<std::string>{"m0.mesh", "m0.sol", "m5.mesh", "m5.sol"});
    CHECK(first_difference(read_mesh(out.file("m5.mesh")), extract_level(f.p, 5)) == "");

    // Levels without fields write no .sol; those left beside their names from before go, since
    // they would be read as the levels' fields. Nothing else is touched.
    TetMesh bare = test::cube_of_tets(3);
    bare.point_fields.clear();
    const Progressive p = build_progressive(bare, test::random_collapses(bare, 20, 5, Placement::endpoint));
    const std::string archive = f.dir.file("bare.ptet.h5");
    write_archive(archive, p, ArchiveOptions{});
    for (const char* stale : {"s0.sol", "s3.sol", "s4.sol"}) test::write_text(out.file(stale), "stale");
    r = test::run_ptet({"extract", archive, "-o", out.file("s{}.mesh"), "--level", "0,3", "-q"});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("removed " + out.file("s0.sol")) != std::string::npos);
    CHECK(r.err.find("removed " + out.file("s3.sol")) != std::string::npos);
    CHECK(out.files() == std::vector<std::string>{"m0.mesh", "m0.sol", "m5.mesh", "m5.sol", "s0.mesh", "s3.mesh", "s4.sol"});
    CHECK(first_difference(read_mesh(out.file("s3.mesh")), extract_level(p, 3)) == "");
}

TEST_CASE("a write that runs out of room exits 1 naming the file and the system's reason, and leaves no file", "[archive][cli]") {
    // The file size limit stands in for a full disk: writes past it fail as they would there
    // (with SIGXFSZ ignored, EFBIG). HDF5 1.10 used to crash at exit after such a failed write.
    test::ScratchDir dir("archive-cli-full");
    const std::string input = test::data_path("post.vtu");
    for (const std::string name : {"post.ptet.h5", "post.vtu", "post.msh", "post.node"}) {
        INFO(name);
        const std::string out = dir.file(name);
        const auto r = test::run_program("sh", {"-c", "ulimit -f 8; trap '' XFSZ; exec \"$0\" \"$@\"", PTET_EXECUTABLE, "simplify", input,
                                                "--ratio", "0.9", "--quiet", "-o", out});
        INFO(r.err);
        CHECK(r.exit_code == 1);
        CHECK(r.err.find(out) != std::string::npos);
        CHECK(r.err.find("File too large") != std::string::npos);
        CHECK(dir.files().empty());
    }
    // Several levels, staged under names of the run's own: the message names the level's file.
    const test::ScratchDir archive_dir("archive-cli-full-levels");
    const std::string archive = archive_dir.file("post.ptet.h5");
    REQUIRE(test::run_ptet({"simplify", input, "--ratio", "0.1", "--quiet", "-o", archive}).exit_code == 0);
    const auto r = test::run_program("sh", {"-c", "ulimit -f 8; trap '' XFSZ; exec \"$0\" \"$@\"", PTET_EXECUTABLE, "extract", archive,
                                            "--ratio", "0.3,0.6", "-o", dir.file("lod-{}.vtu")});
    INFO(r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find(dir.file("lod-")) != std::string::npos);
    CHECK(r.err.find(".ptet-extract-") == std::string::npos);
    CHECK(r.err.find("File too large") != std::string::npos);
    CHECK(dir.files().empty());
}

TEST_CASE("an archive and a simplified level file carry a mesh's tagged triangles on every level", "[archive][cli][triangles]") {
    test::ScratchDir dir("cli-triangles");
    const std::string input = test::data_path("medit/cube.mesh");  // 300 Triangles, the boundary
    const TetMesh original = read_mesh(input);
    REQUIRE(original.triangles.size() == 300);
    REQUIRE(test::triangles_are_the_boundary(original));
    // ptet info counts them by tag.
    CHECK(test::run_ptet({"info", input}).out.find("tagged triangles: 300, tag 0: 300\n") != std::string::npos);
    CHECK(test::run_ptet({"info", input, "--json"}).out.find("\"tagged_triangles\": {\"count\": 300, \"tags\": {\"0\": 300}, \"names\": {}, \"inside\": 0, \"cutting\": 0, \"baffles\": 0, \"no_face\": 0}") !=
          std::string::npos);
    for (const bool fast : {false, true}) {
        INFO((fast ? "--fast-levels" : "default"));
        std::vector<std::string> args = {"simplify", input, "--ratio", "0.5", "-o", dir.file("a.ptet.h5")};
        if (fast) args.push_back("--fast-levels");
        const auto s = test::run_ptet(args);
        INFO(s.err);
        REQUIRE(s.exit_code == 0);
        CHECK(s.err.find(", 300 tagged triangles on every level, their patches' borders kept") != std::string::npos);
        const auto v = test::run_ptet({"verify", dir.file("a.ptet.h5"), "--against", input});
        INFO(v.out << v.err);
        CHECK(v.exit_code == 0);
        CHECK(v.out.find("ok: tagged triangles") != std::string::npos);
        CHECK(test::run_ptet({"info", dir.file("a.ptet.h5")}).out.find(", 300 tagged triangles (on every level)") != std::string::npos);
        // The finest level is the input, triangles and all; a coarser one has their images, the
        // boundary of its tets, in a file as in memory.
        const auto e = test::run_ptet({"extract", dir.file("a.ptet.h5"), "--ratio", "0.7,1", "-o", dir.file("back-{}.mesh")});
        INFO(e.err);
        REQUIRE(e.exit_code == 0);
        const Archive archive = open_archive(dir.file("a.ptet.h5"));
        CHECK(first_difference(read_mesh(dir.file("back-" + std::to_string(archive.finest_level()) + ".mesh")), original) == "");
        CHECK(first_difference(archive.extract(archive.finest_level()), original) == "");
        const std::size_t coarser = archive.level_for_ratio(0.7);
        const TetMesh level = archive.extract(coarser);
        CHECK(test::triangles_are_the_boundary(level));
        CHECK(first_difference(read_mesh(dir.file("back-" + std::to_string(coarser) + ".mesh")), level) == "");
        CHECK(test::triangles_are_the_boundary(archive.extract(0)));
        CHECK(archive.summary().version_minor == (fast ? kArchiveFormatMinor : kReplayArchiveFormatMinor) + kTrianglesMinorStep);
    }
    // Without keeping the borders the levels still carry them; another choice is refused.
    const auto none = test::run_ptet({"simplify", input, "--ratio", "0.5", "--patches", "none", "-o", dir.file("none.mesh")});
    CHECK(none.exit_code == 0);
    CHECK(none.err.find(", 300 tagged triangles on every level\n") != std::string::npos);
    CHECK(test::triangles_are_the_boundary(read_mesh(dir.file("none.mesh"))));
    const auto bad = test::run_ptet({"simplify", input, "--ratio", "0.5", "--patches", "some", "-o", dir.file("bad.mesh")});
    CHECK(bad.exit_code != 0);
    CHECK(bad.err.find("--patches") != std::string::npos);
    const auto files = dir.files();
    CHECK(std::find(files.begin(), files.end(), "bad.mesh") == files.end());
    // A level written as a mesh file has them too.
    const auto level = test::run_ptet({"simplify", input, "--ratio", "0.5", "-q", "-o", dir.file("level.mesh")});
    REQUIRE(level.exit_code == 0);
    CHECK(level.err.empty());
    const TetMesh written = read_mesh(dir.file("level.mesh"));
    CHECK(written.tets.size() < original.tets.size());
    CHECK(test::triangles_are_the_boundary(written));
    CHECK(test::run_ptet({"check", dir.file("level.mesh")}).exit_code == 0);
}
