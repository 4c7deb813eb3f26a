// Golden archives, kept forever (STYLE.md 9): each format version's file must still decode
// to its mesh. tests/data/golden/cube2-{endpoint,midpoint}-vN.ptet.h5 are format N.0 archives
// (N = 1 to 6) of fielded_cube(2) after the collapses below, -v5_1 format 5.1 ones with the
// finest level stored (and the input tet order in section 4 too), -v6 format 6.0 ones (the finest
// level stored, the input tet order in its table only); the hidden test case "[.golden-writer]"
// made them once, each with the writer of its version. -v6_2 and -v5_3 are formats 6.2 and 5.3:
// the mesh's boundary as tagged triangles, with and without the finest level stored (the writer
// of 6.2 and 5.3, as "[.golden-writer-6.3]" now writes them). -v6_3 and -v5_4 are formats 6.3 and
// 5.4, the same with the stored vertices of the triangles' corners ("[.golden-writer-6.3]"). Never
// regenerate a frozen file: add new ones instead.
#include "format/archive.h"
#include "tests/archive/archive_fixtures.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cstring>

using namespace ptet;

namespace {

const Collapse kCollapses[] = {{24, 21}, {13, 10}, {15, 12}, {23, 26}, {6, 7},  {16, 4}, {26, 25},
                               {20, 11}, {19, 9},  {8, 4},   {11, 14}, {12, 7}, {4, 10}, {25, 9}};

CollapseSequence golden_sequence(const TetMesh& mesh, Placement placement) {
    CollapseSequence seq;
    seq.placement = placement;
    seq.collapses.assign(std::begin(kCollapses), std::end(kCollapses));
    // The kept vertex moves to the midpoint, its values averaged.
    if (placement == Placement::midpoint) seq.kept_values = test::midpoint_kept_values(mesh, seq.collapses);
    return seq;
}

// FNV-1a over everything a mesh holds, in order.
std::uint64_t fingerprint(const TetMesh& m) {
    std::uint64_t h = 1469598103934665603ull;
    const auto eat = [&](const void* data, std::size_t size) {
        const auto* p = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 1099511628211ull;
    };
    eat(m.points.data(), m.points.size() * sizeof(Vec3));
    eat(m.tets.data(), m.tets.size() * sizeof(Tet));
    for (const auto* fields : {&m.point_fields, &m.cell_fields}) {
        for (const auto& f : *fields) {
            eat(f.name.data(), f.name.size());
            eat(f.values.data(), f.values.size() * sizeof(double));
        }
    }
    return h;
}

std::string golden_path(Placement placement, int version, int minor = 0) {
    return test::data_path(std::string("golden/cube2-") + (placement == Placement::midpoint ? "midpoint" : "endpoint") +
                           "-v" + std::to_string(version) + (minor > 0 ? "_" + std::to_string(minor) : "") + ".ptet.h5");
}

// The golden mesh: fielded_cube(2), with tagged triangles (formats 6.2, 5.3) its boundary tagged
// 1, 2, 3 in turn and tag 2 named.
TetMesh golden_input(bool tagged) {
    TetMesh input = test::fielded_cube(2);
    if (tagged) {
        input.triangles = test::boundary_tagged_in_turn(input, 3);
        input.triangles.names = {{2, "inlet"}};
    }
    return input;
}

// Every format's golden files hold the same meshes, with the same frozen fingerprints,
// independent of today's code. Format 5.1's and 6.x's golden files store the finest level: it
// is read, not replayed.
void check_golden(Placement placement, int version, int minor = 0, bool tagged = false, bool finest_stored = true) {
    const TetMesh input = golden_input(tagged);
    const Progressive p = build_progressive(input, golden_sequence(input, placement));
    const Archive archive = open_archive(golden_path(placement, version, minor));
    const ArchiveSummary s = archive.summary();
    CHECK(s.version_major == version);
    CHECK(s.version_minor == minor);
    finest_stored = finest_stored && (minor > 0 || version >= 6);
    CHECK(s.finest_checkpoint == finest_stored);
    CHECK(s.triangles == static_cast<std::int64_t>(input.triangles.size()));
    if (finest_stored) CHECK(archive.route_to(archive.finest_level()).kind == LevelRoute::stored);
    if (version >= 2) CHECK(!s.checkpoint_levels.empty());  // checkpoint 2 is covered too
    REQUIRE(archive.levels() == p.finest_level() + 1);
    for (std::size_t level = 0; level <= p.finest_level(); ++level) {
        INFO("level " << level);
        CHECK(first_difference(archive.extract_renumbered(level), extract_level(p, level)) == "");
    }
    const TetMesh finest = archive.extract(archive.finest_level());
    CHECK(first_difference(finest, input) == "");
    // Every level in one pass, and the even levels without the finest.
    std::vector<std::size_t> every, even;
    for (std::size_t level = 0; level <= p.finest_level(); ++level) {
        every.push_back(level);
        if (level % 2 == 0 && level < p.finest_level()) even.push_back(level);
    }
    for (const auto& levels : {every, even}) {
        std::size_t handed = 0;
        archive.extract_levels(levels, [&](std::size_t level, TetMesh mesh) {
            INFO("level " << level << " in one pass of " << levels.size());
            CHECK(first_difference(mesh, level == p.finest_level() ? input : extract_level(p, level)) == "");
            ++handed;
        });
        CHECK(handed == levels.size());
    }
    const std::uint64_t base = fingerprint(archive.extract(0));
    CHECK(base == (placement == Placement::endpoint ? 0x23b2d06b5c85ff34ull : 0x8bed4f467b8e1d21ull));
    CHECK(fingerprint(finest) == 0x19a77a77193d8314ull);
    const VerifyReport report = archive.verify(&input);
    CHECK(report.ok());
    // Formats 6.3 and 5.4: the checkpoint's vertices of the triangles' corners (5.4: the finest
    // level's too), checked.
    const bool corners = tagged && minor >= (version == 6 ? 3 : 4);
    const std::string checked = std::string("the corners of the tagged triangles at 1 checkpoint") + (version == 5 ? " and the finest level" : "");
    CHECK(std::count(report.checked.begin(), report.checked.end(), checked) == (corners ? 1 : 0));
}

// The writer's options of every golden file: chunks of 5 splits, a checkpoint at half, a
// preview of 10 tets.
ArchiveOptions golden_options(const std::string& input_name) {
    ArchiveOptions o;
    o.input_name = input_name;
    o.parameters = {{"collapses", "hand-written, tests/archive/test_golden.cpp"}};
    o.splits_per_chunk = 5;
    o.checkpoint_fractions = {0.5};
    o.preview_tets = 10;
    return o;
}

}  // namespace

TEST_CASE("golden archives of format 1.0 still decode to their meshes", "[archive][golden]") {
    check_golden(GENERATE(Placement::endpoint, Placement::midpoint), 1);
}

TEST_CASE("golden archives of format 2.0 still decode to their meshes", "[archive][golden]") {
    check_golden(GENERATE(Placement::endpoint, Placement::midpoint), 2);
}

TEST_CASE("golden archives of format 3.0 still decode to their meshes", "[archive][golden]") {
    check_golden(GENERATE(Placement::endpoint, Placement::midpoint), 3);
}

TEST_CASE("golden archives of format 4.0 still decode to their meshes", "[archive][golden]") {
    check_golden(GENERATE(Placement::endpoint, Placement::midpoint), 4);
}

TEST_CASE("golden archives of format 5.0 still decode to their meshes", "[archive][golden]") {
    check_golden(GENERATE(Placement::endpoint, Placement::midpoint), 5);
}

TEST_CASE("golden archives of format 5.1 still decode to their meshes", "[archive][golden]") {
    check_golden(GENERATE(Placement::endpoint, Placement::midpoint), 5, 1);
}

TEST_CASE("golden archives of format 6.0 still decode to their meshes", "[archive][golden]") {
    check_golden(GENERATE(Placement::endpoint, Placement::midpoint), 6);
}

TEST_CASE("golden archives of formats 6.2 and 5.3 (tagged triangles) still decode to their meshes", "[archive][golden]") {
    const Placement placement = GENERATE(Placement::endpoint, Placement::midpoint);
    check_golden(placement, 6, 2, true);
    check_golden(placement, 5, 3, true, false);
}

TEST_CASE("golden archives of formats 6.3 and 5.4 (tagged triangles, their corners at the checkpoint) still decode to their meshes", "[archive][golden]") {
    const Placement placement = GENERATE(Placement::endpoint, Placement::midpoint);
    check_golden(placement, 6, 3, true);
    check_golden(placement, 5, 4, true, false);
}

TEST_CASE("write the golden archives of formats 6.3 and 5.4 (run once, then freeze)", "[.golden-writer-6.3]") {
    for (const auto placement : {Placement::endpoint, Placement::midpoint}) {
        const TetMesh input = golden_input(true);
        const Progressive p = build_progressive(input, golden_sequence(input, placement));
        ArchiveOptions o = golden_options("fielded_cube(2), its boundary tagged");
        for (const bool finest : {true, false}) {
            o.finest_checkpoint = finest;
            write_archive(finest ? golden_path(placement, 6, 3) : golden_path(placement, 5, 4), p, o);
        }
    }
}

TEST_CASE("write the golden archives (run once, then freeze)", "[.golden-writer]") {
    for (const auto placement : {Placement::endpoint, Placement::midpoint}) {
        const TetMesh input = test::fielded_cube(2);
        const Progressive p = build_progressive(input, golden_sequence(input, placement));
        ArchiveOptions o = golden_options("fielded_cube(2)");
        o.finest_checkpoint = true;  // format 6.0 is the writer's only with the finest level stored
        write_archive(golden_path(placement, kArchiveFormatMajor, kArchiveFormatMinor), p, o);
    }
}
