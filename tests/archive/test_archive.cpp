// Round trips through the archive: every level, the input order, determinism, quantization,
// the VTK preview.
#include "codec/codec_constants.h"
#include "codec/encoder.h"
#include "common/reused_thread.h"
#include "format/archive.h"
#include "mesh/geometry.h"
#include "quality/compare.h"
#include "simplify/simplify.h"
#include "tests/archive/archive_fixtures.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <vtkHDFReader.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>
#include <vtkCellData.h>
#include <vtkPointData.h>
#include <vtkUnstructuredGrid.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>

using namespace ptet;

namespace {

ArchiveOptions small_chunks(std::size_t splits_per_chunk) {
    ArchiveOptions o;
    o.input_name = "cube";
    o.splits_per_chunk = splits_per_chunk;
    o.checkpoint_fractions = {0.2, 0.5, 0.8};
    return o;
}

// Levels 0, `step`, 2 `step`, ... (all by default).
void check_every_level(const Archive& archive, const Progressive& p, std::size_t step = 1) {
    REQUIRE(archive.levels() == p.finest_level() + 1);
    for (std::size_t level = 0; level <= p.finest_level(); level += step) {
        INFO("level " << level);
        const TetMesh expected = extract_level(p, level);
        CHECK(first_difference(archive.extract_renumbered(level), expected) == "");
        CHECK(archive.level_info(level).tets == static_cast<std::int64_t>(expected.tets.size()));
    }
}

// The archive as VTK's vtkHDFReader sees it: its /VTKHDF preview.
vtkSmartPointer<vtkUnstructuredGrid> read_with_vtk(const std::string& path) {
    vtkNew<vtkHDFReader> reader;
    REQUIRE(reader->CanReadFile(path.c_str()));
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkSmartPointer<vtkUnstructuredGrid> grid = vtkUnstructuredGrid::SafeDownCast(reader->GetOutputDataObject(0));
    REQUIRE(grid != nullptr);
    return grid;
}

}  // namespace

TEST_CASE("every level of an archive equals the progressive mesh's level", "[archive]") {
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    const std::size_t chunk = GENERATE(5, 16, 8192);
    const Progressive p = test::random_progressive(3, 45, 5 + static_cast<unsigned>(chunk), placement);
    const TetMesh input = restore_input(p);
    test::ScratchDir dir("archive");
    const std::string path = dir.file("cube.ptet.h5");
    write_archive(path, p, small_chunks(chunk));
    const Archive archive = open_archive(path);
    check_every_level(archive, p);
    CHECK(first_difference(archive.extract(archive.finest_level()), input) == "");
    const Progressive back = archive.read_progressive();
    CHECK(identical(back.mesh, p.mesh));
    CHECK(back.input_vertex == p.input_vertex);
    CHECK(back.input_tet == p.input_tet);
    CHECK(back.split_parent == p.split_parent);
    CHECK(back.level_tets == p.level_tets);
    CHECK(back.split_coarse_values == p.split_coarse_values);
    const VerifyReport report = archive.verify(&input);
    INFO(report.problems.size() << " problems, first: " << (report.ok() ? "" : report.problems[0]));
    CHECK(report.ok());
}

TEST_CASE("an archive of a bigger hierarchy, with checkpoints, decodes every level", "[archive]") {
    const Progressive p = test::random_progressive(5, 190, 17);
    test::ScratchDir dir("archive");
    const std::string path = dir.file("cube.ptet.h5");
    ArchiveOptions o = small_chunks(32);
    write_archive(path, p, o);
    const Archive archive = open_archive(path);
    CHECK(archive.summary().checkpoint_levels.size() >= 2);
    check_every_level(archive, p);
    CHECK(identical(archive.extract(archive.finest_level()), restore_input(p)));
}

TEST_CASE("levels below a checkpoint are cut from it, and equal the progressive mesh's", "[archive]") {
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    // One checkpoint block, and blocks of 50 tets shared out between the threads.
    const std::size_t block_tets = GENERATE(std::size_t(4096), std::size_t(50));
    INFO("checkpoint blocks of " << block_tets << " tets");
    const Progressive p = test::random_progressive(5, 190, 23, placement);
    test::ScratchDir dir("archive");
    const std::string path = dir.file("cube.ptet.h5");
    ArchiveOptions o = small_chunks(16);
    o.checkpoint_fractions = {0.9};
    o.checkpoint_block_tets = block_tets;
    write_archive(path, p, o);
    const Archive archive = open_archive(path);
    REQUIRE(archive.summary().checkpoint_levels.size() == 1);
    const auto L = static_cast<std::size_t>(archive.summary().checkpoint_levels[0]);
    std::size_t cut = 0;
    for (std::size_t level = 0; level <= archive.finest_level(); ++level) {
        INFO("level " << level);
        const LevelRoute route = archive.route_to(level);
        if (level == 0 || level == L) {
            CHECK(route.kind == LevelRoute::stored);
        } else if (route.kind == LevelRoute::cut) {
            CHECK(route.from == L);
            CHECK(level < L);
            ++cut;
        } else {
            CHECK(route.kind == LevelRoute::replay);
            CHECK(route.from == (level > L ? L : 0));
        }
        CHECK(first_difference(archive.extract_renumbered(level), extract_level(p, level)) == "");
    }
    // Replays of a few splits stay replays; most levels below the checkpoint are cut.
    CHECK(archive.route_to(1).kind == LevelRoute::replay);
    CHECK(cut > L / 2);
}

TEST_CASE("several levels extracted in one pass equal each level extracted alone", "[archive]") {
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    // Checkpoints and chunks of 7 splits, so that levels fall inside chunks and between
    // checkpoints; the finest level stored or not; no checkpoint at all.
    const int kind = GENERATE(0, 1, 2);
    INFO("archive kind " << kind);
    const Progressive p = test::random_progressive(5, 190, 31, placement);
    test::ScratchDir dir("archive");
    const std::string path = dir.file("cube.ptet.h5");
    ArchiveOptions o = small_chunks(7);
    if (kind == 1) o.use_fast_levels();
    if (kind == 2) o.checkpoint_fractions.clear();
    write_archive(path, p, o);
    const Archive archive = open_archive(path);
    const std::size_t K = archive.finest_level();
    const auto expected = [&](std::size_t level) { return level == K ? restore_input(p) : extract_level(p, level); };

    std::vector<std::size_t> all(K + 1);
    for (std::size_t level = 0; level <= K; ++level) all[level] = level;
    // Unsorted, repeated, with and without the finest; one inside the last chunk.
    const std::vector<std::vector<std::size_t>> sets = {
        all, {K - 1, 3, 40, 3, 41, K, 0}, {150, 20, 90, 91, 13}, {K}, {K - 2}, {}};
    for (const auto& levels : sets) {
        std::vector<std::size_t> wanted = levels;
        std::sort(wanted.begin(), wanted.end());
        wanted.erase(std::unique(wanted.begin(), wanted.end()), wanted.end());
        std::vector<std::size_t> handed;
        archive.extract_levels(levels, [&](std::size_t level, TetMesh mesh) {
            INFO("level " << level << " of " << levels.size() << " asked for");
            CHECK(first_difference(mesh, expected(level)) == "");
            handed.push_back(level);
        });
        CHECK(handed == wanted);  // each once, in increasing order
    }
    CHECK_THROWS_AS(archive.extract_levels({1, K + 1}, [](std::size_t, TetMesh) {}), Error);
}

TEST_CASE("with the finest level stored, every level is cut and the input comes back without a replay", "[archive]") {
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    const std::size_t block_tets = GENERATE(std::size_t(4096), std::size_t(50));
    INFO("checkpoint blocks of " << block_tets << " tets");
    const Progressive p = test::random_progressive(5, 190, 29, placement);
    const TetMesh input = restore_input(p);
    test::ScratchDir dir("archive");
    const std::string plain = dir.file("plain.ptet.h5"), fast = dir.file("fast.ptet.h5");
    ArchiveOptions o = small_chunks(16);
    o.checkpoint_fractions = {0.3};
    o.checkpoint_block_tets = block_tets;
    write_archive(plain, p, o);
    o.finest_checkpoint = true;
    write_archive(fast, p, o);
    const Archive archive = open_archive(fast);
    const ArchiveSummary s = archive.summary();
    REQUIRE(s.finest_checkpoint);
    REQUIRE(s.checkpoint_levels.size() == 2);
    const auto L = static_cast<std::size_t>(s.checkpoint_levels[0]);
    const std::size_t K = archive.finest_level();
    CHECK(s.checkpoint_levels[1] == static_cast<std::int64_t>(K));
    CHECK(s.finest_checkpoint_bytes > 0);
    CHECK(s.finest_checkpoint_bytes < s.checkpoint_bytes);
    CHECK(s.file_bytes > open_archive(plain).summary().file_bytes);
    // Format 6.0: the tables are the input order, sections 4 and 5 of every chunk are empty; the
    // archive without the finest level stays format 5.1 and codes the order there.
    const ArchiveSummary ps = open_archive(plain).summary();
    CHECK(s.version_major == 6);
    CHECK(s.version_minor == 0);
    CHECK(ps.version_major == 5);
    CHECK(ps.version_minor == 1);
    REQUIRE(s.vsplit_section_bytes.size() == ps.vsplit_section_bytes.size());
    const auto row = [](codec::Section x) { return 1 + static_cast<std::size_t>(x); };  // after the headers
    for (const auto x : {codec::Section::input_order, codec::Section::vertex_order}) {
        CHECK(s.vsplit_section_bytes[row(x)] == 0);
        CHECK(ps.vsplit_section_bytes[row(x)] > 0);
    }
    for (std::size_t i = 0; i < s.vsplit_section_bytes.size(); ++i) {
        if (i != row(codec::Section::input_order) && i != row(codec::Section::vertex_order)) {
            CHECK(s.vsplit_section_bytes[i] == ps.vsplit_section_bytes[i]);
        }
    }
    std::size_t cut_from_finest = 0;
    for (std::size_t level = 0; level <= K; ++level) {
        INFO("level " << level);
        const LevelRoute route = archive.route_to(level);
        if (route.kind == LevelRoute::cut && route.from == K) ++cut_from_finest;
        // Replays above the lower checkpoint are only ever of a few splits.
        if (route.kind == LevelRoute::replay) CHECK(level - route.from < 40);
        CHECK(first_difference(archive.extract_renumbered(level), extract_level(p, level)) == "");
    }
    CHECK(archive.route_to(K).kind == LevelRoute::stored);
    CHECK(cut_from_finest > (K - L) / 2);
    // The input's own order from the table, exactly.
    CHECK(identical(archive.extract(K), input));
    const VerifyReport report = archive.verify(&input);
    INFO(report.problems.size() << " problems, first: " << (report.ok() ? "" : report.problems[0]));
    CHECK(report.ok());
    CHECK(std::any_of(report.checked.begin(), report.checked.end(),
                      [](const std::string& c) { return c.find("input id tables") != std::string::npos; }));
}

TEST_CASE("every level of an archive carries the tagged triangles of the progressive mesh's level, by every route",
          "[archive][triangles]") {
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    // A checkpoint, the finest level stored too, or no checkpoint (every level a replay).
    const int kind = GENERATE(0, 1, 2);
    INFO("archive kind " << kind);
    Progressive p = test::random_progressive(5, 190, 37, placement);
    const TetMesh input = restore_input(p);
    p.input_triangles = test::boundary_tagged_in_turn(input, 4);
    p.input_triangles.names = {{3, "wall"}};
    // Also inner faces, triangles that are no face (whose images may become faces), and a face
    // twice: a level whose corners come from a checkpoint or the finest level's stored corners
    // must keep and drop them as those from the input vertex ids do.
    for (std::size_t t = 0; t < input.tets.size(); t += 7) {
        const Tet& a = input.tets[t];
        p.input_triangles.corners.push_back({a[0], a[1], a[2]});
        const Tet& b = input.tets[(t * 13 + 5) % input.tets.size()];
        if (a[0] != b[1] && a[0] != b[2] && b[1] != b[2]) p.input_triangles.corners.push_back({a[0], b[1], b[2]});
    }
    p.input_triangles.corners.push_back(p.input_triangles.corners[0]);
    p.input_triangles.tags.resize(p.input_triangles.corners.size(), 9);
    test::ScratchDir dir("archive-triangles");
    const std::string path = dir.file("cube.ptet.h5");
    ArchiveOptions o = small_chunks(16);
    o.checkpoint_fractions = {0.3, 0.6};
    if (kind == 1) o.use_fast_levels();
    if (kind == 2) o.checkpoint_fractions.clear();
    write_archive(path, p, o);
    const Archive archive = open_archive(path);
    const std::size_t K = archive.finest_level();
    std::set<LevelRoute::Kind> routes;
    for (std::size_t level = 0; level <= K; ++level) {
        INFO("level " << level);
        routes.insert(archive.route_to(level).kind);
        const TetMesh expected = extract_level(p, level);
        REQUIRE(!expected.triangles.empty());
        CHECK(first_difference(archive.extract_renumbered(level), expected) == "");
    }
    if (kind != 1) CHECK(routes.count(LevelRoute::replay) == 1);
    if (kind != 2) CHECK(routes.count(LevelRoute::cut) == 1);
    // In one pass, the finest level in the input's order.
    std::vector<std::size_t> all(K + 1);
    for (std::size_t level = 0; level <= K; ++level) all[level] = level;
    archive.extract_levels(all, [&](std::size_t level, TetMesh mesh) {
        INFO("level " << level << " in one pass");
        CHECK(first_difference(mesh, level == K ? restore_input(p) : extract_level(p, level)) == "");
    });
}

TEST_CASE("a progressive mesh without splits or fields is an archive too", "[archive]") {
    const TetMesh input = test::single_tet();
    const Progressive p = build_progressive(input, {});
    test::ScratchDir dir("archive");
    write_archive(dir.file("one.ptet.h5"), p);
    const Archive archive = open_archive(dir.file("one.ptet.h5"));
    CHECK(archive.levels() == 1);
    CHECK(identical(archive.extract(0), input));
    CHECK(archive.verify(&input).ok());
}

TEST_CASE("names of a field's values travel through the archive, one minor version up", "[archive]") {
    TetMesh input = test::fielded_cube(3);
    Field group{"gmsh:physical", 1, {}, {{-2, "minus two"}, {7, "solid"}, {9, "fluid \"9\""}}};
    for (const Tet& t : input.tets) group.values.push_back(input.points[static_cast<std::size_t>(t[0])][0] < 0.5 ? 7 : 9);
    input.cell_fields.push_back(group);
    const Progressive p = build_progressive(input, test::random_collapses(input, 60, 5, Placement::endpoint));
    test::ScratchDir dir("archive-labels");
    for (const bool fast : {false, true}) {
        INFO((fast ? "finest level stored" : "replayed"));
        ArchiveOptions o = small_chunks(8);
        o.finest_checkpoint = fast;
        const std::string path = dir.file(fast ? "fast.ptet.h5" : "plain.ptet.h5");
        write_archive(path, p, o);
        const Archive archive = open_archive(path);
        const ArchiveSummary s = archive.summary();
        CHECK(s.version_major == (fast ? 6 : 5));
        CHECK(s.version_minor == (fast ? 1 : 2));
        REQUIRE(s.fields.size() == input.point_fields.size() + input.cell_fields.size());
        CHECK(s.fields.back().name == "gmsh:physical");
        CHECK(s.fields.back().labels == group.labels);
        for (std::size_t i = 0; i + 1 < s.fields.size(); ++i) CHECK(s.fields[i].labels.empty());
        for (std::size_t level = 0; level <= archive.finest_level(); level += 7) {
            INFO("level " << level);
            CHECK(first_difference(archive.extract_renumbered(level), extract_level(p, level)) == "");
            CHECK(archive.extract_renumbered(level).cell_fields.back().labels == group.labels);
        }
        CHECK(identical(archive.extract(archive.finest_level()), input));
        CHECK(archive.verify(&input).ok());
        // Without the names, the same archive at the lower minor; and verify --against sees them.
        TetMesh unnamed = input;
        unnamed.cell_fields.back().labels.clear();
        const VerifyReport report = archive.verify(&unnamed);
        REQUIRE_FALSE(report.ok());
        CHECK(report.problems[0].find("value names differ") != std::string::npos);
    }
    write_archive(dir.file("none.ptet.h5"), test::random_progressive(3, 60, 5, Placement::endpoint), small_chunks(8));
    CHECK(open_archive(dir.file("none.ptet.h5")).summary().version_minor == 1);
}

TEST_CASE("the same input and options give a byte-identical archive", "[archive]") {
    const Progressive p = test::random_progressive(3, 40, 9, Placement::midpoint);
    test::ScratchDir dir("archive");
    write_archive(dir.file("a.ptet.h5"), p, small_chunks(8));
    write_archive(dir.file("b.ptet.h5"), p, small_chunks(8));
    const std::string a = test::read_text(dir.file("a.ptet.h5")), b = test::read_text(dir.file("b.ptet.h5"));
    REQUIRE(!a.empty());
    CHECK(a == b);
    // Only the archive is left: the temporary files were renamed.
    CHECK(dir.files() == std::vector<std::string>{"a.ptet.h5", "b.ptet.h5"});
}

TEST_CASE("quantized archives decode to the values on their grid, within the recorded bound", "[archive]") {
    const Progressive p = test::random_progressive(3, 40, 21);
    const TetMesh input = restore_input(p);
    test::ScratchDir dir("archive");
    ArchiveOptions o = small_chunks(8);
    o.quantize_bits = 16;
    write_archive(dir.file("q.ptet.h5"), p, o);
    const Archive archive = open_archive(dir.file("q.ptet.h5"));
    const Progressive q = quantized_progressive(p, 16);
    check_every_level(archive, q);
    const ArchiveSummary s = archive.summary();
    REQUIRE(s.error_bounds.size() == 7);  // x, y, z, f, velocity
    CHECK(s.error_bounds[0] > 0);
    CHECK(s.error_bounds[0] <= 0.5 / 65535 + 1e-12);
    const TetMesh finest = archive.extract(archive.finest_level());
    for (std::size_t i = 0; i < input.points.size(); ++i) {
        CHECK(std::fabs(finest.points[i][0] - input.points[i][0]) <= s.error_bounds[0]);
    }
    CHECK(archive.verify(&input).ok());
}

TEST_CASE("a level's replay state made directly from the hierarchy is the replay's, and encodes the same chunks", "[archive]") {
    // The writer encodes the later chunks of a big archive on a second thread from such a state.
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    const Progressive p = test::random_progressive(3, 45, 21, placement);
    const codec::ChunkEncoder encoder(p, codec::lossless_layout(p));
    const auto same_doubles = [](const std::vector<double>& a, const std::vector<double>& b) {
        return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](double x, double y) {
                   return std::memcmp(&x, &y, sizeof x) == 0;  // bit for bit, NaN included
               });
    };
    codec::ReplayState replayed = encoder.initial_state();
    for (std::size_t level : {std::size_t(0), std::size_t(1), std::size_t(17), p.splits() - 1, p.splits()}) {
        INFO("level " << level);
        if (level > replayed.level) encoder.encode(replayed, level);
        const codec::ReplayState made = encoder.state_at(level, p.splits());
        CHECK(made.level == replayed.level);
        CHECK(made.tets == replayed.tets);
        CHECK(same_doubles(made.vertex_values, replayed.vertex_values));
        CHECK(same_doubles(made.cell_values, replayed.cell_values));
        CHECK(same_doubles(made.split_coarse_values, replayed.split_coarse_values));
        CHECK(made.split_parent == replayed.split_parent);
        CHECK(made.level_tets == replayed.level_tets);
        CHECK(made.input_vertex == replayed.input_vertex);
        CHECK(made.input_tet == replayed.input_tet);
        REQUIRE(made.incident.vertices() == replayed.incident.vertices());
        for (VertexId x = 0; x < static_cast<VertexId>(made.incident.vertices()); ++x) {
            CHECK(std::vector<TetId>(made.incident.begin(x), made.incident.end(x)) ==
                  std::vector<TetId>(replayed.incident.begin(x), replayed.incident.end(x)));
        }
        // The rest of the splits, in two chunks, from either state.
        codec::ReplayState a = replayed, b = made;
        const std::size_t middle = (level + p.splits()) / 2;
        CHECK(encoder.encode(a, middle) == encoder.encode(b, middle));
        CHECK(encoder.encode(a, p.splits()) == encoder.encode(b, p.splits()));
        CHECK(b.tets == p.mesh.tets);
    }
}

TEST_CASE("an archive encoded on two threads is the one encoded on one", "[archive]") {
    // The second run of chunks starts from its level made directly; checkpoints fall in either.
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    const bool finest = GENERATE(false, true);
    const std::size_t chunk = GENERATE(5, 9);
    INFO("chunks of " << chunk << " splits, finest level stored " << finest);
    const Progressive p = test::random_progressive(3, 45, 23, placement);
    test::ScratchDir dir("archive");
    ArchiveOptions o = small_chunks(chunk);
    o.finest_checkpoint = finest;
    o.threads = 1;
    write_archive(dir.file("one.ptet.h5"), p, o);
    o.threads = 2;
    write_archive(dir.file("two.ptet.h5"), p, o);
    const std::string one = test::read_text(dir.file("one.ptet.h5"));
    REQUIRE(!one.empty());
    CHECK(test::read_text(dir.file("two.ptet.h5")) == one);
    check_every_level(open_archive(dir.file("two.ptet.h5")), p);
}

TEST_CASE("the level index's volume change is each level's own volume against the finest one's", "[archive]") {
    // The writer sums the change split by split while it encodes; here each level's volume is
    // summed from its own tets. With midpoint placement a split also moves its vertex u.
    const auto placement = GENERATE(Placement::endpoint, Placement::midpoint);
    const Progressive p = test::random_progressive(3, 45, 11, placement);
    test::ScratchDir dir("archive");
    write_archive(dir.file("a.ptet.h5"), p, small_chunks(16));
    const Archive archive = open_archive(dir.file("a.ptet.h5"));
    const auto volume_of = [](const TetMesh& m) {
        double v = 0;
        for (TetId t = 0; t < static_cast<TetId>(m.tets.size()); ++t) v += signed_volume(m, t);
        return v;
    };
    const double finest = volume_of(extract_level(p, p.finest_level()));
    REQUIRE(finest > 0);
    bool changes = false;
    for (std::size_t level = 0; level <= p.finest_level(); ++level) {
        INFO("level " << level);
        const double expected = (volume_of(extract_level(p, level)) - finest) / finest;
        changes = changes || std::fabs(expected) > 1e-6;
        CHECK(archive.level_info(level).volume_change == Approx(expected).epsilon(1e-5).margin(1e-7));
    }
    CHECK(changes);  // the levels do differ in volume: the figures are tested
}

TEST_CASE("level queries pick levels by tets, ratio and field error", "[archive]") {
    const Progressive p = test::random_progressive(3, 40, 4);
    test::ScratchDir dir("archive");
    write_archive(dir.file("a.ptet.h5"), p, small_chunks(8));
    const Archive archive = open_archive(dir.file("a.ptet.h5"));
    CHECK(archive.level_for_ratio(1.0) == archive.finest_level());
    CHECK(archive.level_with_tets(0) == 0);
    CHECK(archive.level_with_tets(1 << 30) == archive.finest_level());
    CHECK(archive.level_for_field_error(0.0) <= archive.finest_level());
    CHECK(archive.level_for_field_error(1e9) == 0);
    for (std::size_t k = 1; k < archive.levels(); ++k) {
        const auto a = archive.level_info(k - 1), b = archive.level_info(k);
        CHECK(a.tets <= b.tets);
        for (std::size_t f = 0; f < a.field_error.size(); ++f) CHECK(a.field_error[f] >= b.field_error[f]);
    }
    CHECK(archive.level_info(archive.finest_level()).volume_change == 0);
    CHECK_THROWS_AS(archive.extract(archive.finest_level() + 1), Error);
    // Choosing by tets or ratio reads the counts near the level only, a block or two of one
    // chunk's (5 chunks here, of 8 splits; blocks of 1, 3 or 8 levels, or all in one); it must
    // choose as a search of all the counts would, and so must an index read whole.
    REQUIRE(archive.summary().chunks >= 4);
    const std::size_t block = GENERATE(1, 3, 8, 512);
    ArchiveOptions o = small_chunks(8);
    o.level_index_block = block;
    write_archive(dir.file("b.ptet.h5"), p, o);
    const Archive blocked = open_archive(dir.file("b.ptet.h5"));
    const Archive whole = open_archive(dir.file("b.ptet.h5"));
    whole.level_info(0);  // reads the whole index
    INFO("levels per block " << block);
    for (std::int64_t tets = 0; tets <= p.level_tets.back() + 1; ++tets) {
        INFO("tets " << tets);
        CHECK(archive.level_with_tets(tets) == level_with_tets(p, tets));
        CHECK(blocked.level_with_tets(tets) == level_with_tets(p, tets));
        CHECK(whole.level_with_tets(tets) == level_with_tets(p, tets));
    }
    for (int i = 1; i <= 200; ++i) {
        const double ratio = i / 200.0;
        const auto target = static_cast<std::int64_t>(std::llround(ratio * static_cast<double>(p.level_tets.back())));
        // The level whose count is nearest the target, the finer one on a tie.
        std::size_t nearest = 0;
        for (std::size_t k = 1; k < p.level_tets.size(); ++k) {
            const auto d = std::llabs(p.level_tets[k] - target), best = std::llabs(p.level_tets[nearest] - target);
            if (d < best || (d == best && p.level_tets[k] > p.level_tets[nearest])) nearest = k;
        }
        INFO("ratio " << ratio);
        CHECK(archive.level_info(archive.level_for_ratio(ratio)).tets == p.level_tets[nearest]);
        CHECK(p.level_tets[blocked.level_for_ratio(ratio)] == p.level_tets[nearest]);
    }
}

TEST_CASE("VTK's vtkHDFReader opens the preview level", "[archive]") {
    const Progressive p = test::random_progressive(4, 120, 13);
    test::ScratchDir dir("archive");
    ArchiveOptions o = small_chunks(16);
    o.preview_tets = 100;
    write_archive(dir.file("a.ptet.h5"), p, o);
    const Archive archive = open_archive(dir.file("a.ptet.h5"));
    const ArchiveSummary s = archive.summary();
    const TetMesh level = extract_level(p, static_cast<std::size_t>(s.preview_level));
    CHECK(level.tets.size() >= 100);

    const auto grid = read_with_vtk(dir.file("a.ptet.h5"));
    CHECK(grid->GetNumberOfPoints() == static_cast<vtkIdType>(level.points.size()));
    CHECK(grid->GetNumberOfCells() == static_cast<vtkIdType>(level.tets.size()));
    REQUIRE(grid->GetPointData()->GetArray("velocity") != nullptr);
    CHECK(grid->GetPointData()->GetArray("velocity")->GetNumberOfComponents() == 3);
    double q[3];
    grid->GetPoint(1, q);
    CHECK(q[0] == level.points[1][0]);
    CHECK(q[2] == level.points[1][2]);
}

TEST_CASE("a level-0 preview shares the base's datasets and VTK reads it", "[archive]") {
    const Progressive p = test::random_progressive(4, 60, 21);
    test::ScratchDir dir("archive");
    ArchiveOptions o = small_chunks(16);
    o.preview_tets = 0;  // level 0
    write_archive(dir.file("a.ptet.h5"), p, o);
    o.preview_tets = static_cast<std::int64_t>(p.mesh.tets.size());  // the finest level: nothing shared
    write_archive(dir.file("b.ptet.h5"), p, o);
    const Archive archive = open_archive(dir.file("a.ptet.h5"));
    const ArchiveSummary s = archive.summary();
    REQUIRE(s.preview_level == 0);
    // Only the offsets, types and counts are the preview's own.
    CHECK(s.preview_bytes < 200);
    CHECK(s.file_bytes < open_archive(dir.file("b.ptet.h5")).summary().file_bytes);
    check_every_level(archive, p);
    CHECK(archive.verify().ok());

    const TetMesh level = extract_level(p, 0);
    const auto grid = read_with_vtk(dir.file("a.ptet.h5"));
    REQUIRE(grid->GetNumberOfPoints() == static_cast<vtkIdType>(level.points.size()));
    REQUIRE(grid->GetNumberOfCells() == static_cast<vtkIdType>(level.tets.size()));
    for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
        vtkIdType n = 0;
        const vtkIdType* ids = nullptr;
        grid->GetCellPoints(c, n, ids);
        REQUIRE(n == 4);
        for (int i = 0; i < 4; ++i) CHECK(ids[i] == level.tets[static_cast<std::size_t>(c)][i]);
    }
    REQUIRE(grid->GetPointData()->GetArray("velocity") != nullptr);
    const auto velocity = std::find_if(level.point_fields.begin(), level.point_fields.end(),
                                       [](const Field& f) { return f.name == "velocity"; });
    REQUIRE(velocity != level.point_fields.end());
    CHECK(grid->GetPointData()->GetArray("velocity")->GetComponent(2, 1) == velocity->values[2 * 3 + 1]);
    REQUIRE(grid->GetCellData()->GetNumberOfArrays() == static_cast<int>(level.cell_fields.size()));
}

TEST_CASE("values that were float32 round trip exactly and cost far less than full doubles", "[archive]") {
    // Stream 3 shifts out the 29 low mantissa bits such values leave zero.
    TetMesh input = test::fielded_cube(4);
    TetMesh rounded = input;
    for (auto& f : rounded.point_fields) {
        for (double& x : f.values) x = static_cast<double>(static_cast<float>(x));
    }
    test::ScratchDir dir("archive");
    std::uint64_t bytes[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
        const TetMesh& m = i == 0 ? input : rounded;
        const Progressive p = build_progressive(m, test::random_collapses(m, 150, 8));
        const std::string path = dir.file("f" + std::to_string(i) + ".ptet.h5");
        write_archive(path, p, small_chunks(40));
        const Archive archive = open_archive(path);
        check_every_level(archive, p);
        CHECK(first_difference(archive.extract(archive.finest_level()), m) == "");
        bytes[i] = archive.summary().vsplit_section_bytes.at(2);  // vertex values
    }
    CHECK(bytes[1] < bytes[0] * 3 / 4);
}

TEST_CASE("batched splits decode to the same levels and code their split vertices in fewer bytes", "[archive]") {
    const TetMesh input = test::fielded_cube(12);
    SimplifyOptions options;
    options.keep_ratio = 0.05;
    const SimplifyResult r = simplify(input, options);
    test::ScratchDir dir("archive");
    std::uint64_t heads[2] = {0, 0};
    for (int batched = 0; batched < 2; ++batched) {
        const Progressive p = build_progressive(
            input, batched ? batch_collapses(r.sequence, static_cast<VertexId>(input.points.size())) : r.sequence);
        const std::string path = dir.file("b" + std::to_string(batched) + ".ptet.h5");
        write_archive(path, p, small_chunks(200));
        const Archive archive = open_archive(path);
        INFO((batched ? "batched" : "in the simplifier's order"));
        check_every_level(archive, p, 37);
        CHECK(first_difference(archive.extract(archive.finest_level()), input) == "");
        CHECK(archive.verify(&input).ok());
        heads[batched] = archive.summary().vsplit_section_bytes.at(1);  // section 0, heads
    }
    INFO("heads: " << heads[0] << " bytes in the simplifier's order, " << heads[1] << " batched");
    CHECK(heads[1] < heads[0] * 9 / 10);
}

TEST_CASE("with no second thread to be had, the simplifier, the archive, its levels and verify give what two threads give",
          "[archive][threads]") {
    // refuse_other_threads stands for a process limit that allows no more threads: every piece
    // of work meant for a second thread then runs on this one, to the same result.
    struct Refused {
        Refused() { refuse_other_threads(true); }
        ~Refused() { refuse_other_threads(false); }
    };
    // 20,250 tets: big enough for every second thread; its boundary tagged, so that every
    // level's triangles are read too (the heads on one thread, the vertex order on the other).
    TetMesh input = test::fielded_cube(15);
    input.triangles = test::boundary_tagged_in_turn(input, 3);
    SimplifyOptions so;
    so.keep_ratio = 0.1;
    so.threads = 2;
    const SimplifyResult two = simplify(input, so);
    const Progressive p = build_progressive(input, batch_collapses(two.sequence, static_cast<VertexId>(input.points.size())));
    const TetMesh coarse = extract_level(p, p.finest_level() / 4);
    CompareOptions co;
    co.threads = 2;
    const std::string report_two = quality_report_json(compare_meshes(input, coarse, co));
    {
        const Refused refused;
        const SimplifyResult one = simplify(input, so);
        CHECK(one.final_tets == two.final_tets);
        CHECK(one.final_tet_ids == two.final_tet_ids);
        CHECK(quality_report_json(compare_meshes(input, coarse, co)) == report_two);
    }

    test::ScratchDir dir("one-thread");
    ArchiveOptions o = small_chunks(64);
    o.threads = 2;  // the writer's two runs of chunks
    const bool fast = GENERATE(false, true);
    o.finest_checkpoint = fast;
    INFO((fast ? "finest level stored" : "default"));
    write_archive(dir.file("two.ptet.h5"), p, o);
    {
        const Refused refused;
        write_archive(dir.file("one.ptet.h5"), p, o);
    }
    CHECK(test::read_text(dir.file("one.ptet.h5")) == test::read_text(dir.file("two.ptet.h5")));

    const Archive archive = open_archive(dir.file("two.ptet.h5"));
    std::vector<TetMesh> with_two;
    const std::size_t levels[] = {1, archive.finest_level() / 3, archive.finest_level() / 2 + 1, archive.finest_level()};
    for (std::size_t level : levels) with_two.push_back(archive.extract(level));
    for (const TetMesh& level : with_two) CHECK(test::triangles_are_the_boundary(level));
    const Refused refused;
    const Archive again = open_archive(dir.file("two.ptet.h5"));
    for (std::size_t i = 0; i < std::size(levels); ++i) {
        INFO("level " << levels[i] << ", route kind " << static_cast<int>(again.route_to(levels[i]).kind));
        CHECK(first_difference(again.extract(levels[i]), with_two[i]) == "");
    }
    const VerifyReport report = again.verify(&input);
    CHECK(report.ok());
    for (const auto& problem : report.problems) UNSCOPED_INFO(problem);
}
