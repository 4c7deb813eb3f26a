// ptet_bench: ptet against VTK on one mesh, side by side in one run.
//
//   ptet_bench MESH [--field NAME] [--reductions 0.5,0.9,0.97] [--levels 0.03,0.1,0.3,1]
//              [--out PREFIX] [--work DIR] [--repeat N] [--time-repeat N] [--fitted] [--quadric] [--fast-levels]
//
// For each reduction, in forked children (each method's memory peak is its own):
//   VTK   vtkUnstructuredGridQuadricDecimation (VTK 9.1) towards (1 - reduction) * tets,
//         driven by the one point field (VTK's quadric takes one scalar);
//   ptet  simplify() to the same tet count with the same single field, then build_progressive()
//         (the whole vsplit sequence recorded); with --fitted and --quadric also with those placements.
// Reported per run: wall time (ms) of the method alone (the input already in the method's own
// structure: a vtkUnstructuredGrid for VTK, a TetMesh for ptet), the resident set when it
// started and its high-water mark during the run (VmRSS / VmHWM after resetting the mark
// through /proc/self/clear_refs), and every `ptet stats` figure (quality/compare.h) of the
// result against the input, computed afterwards and not timed. With --time-repeat N every
// method runs N times per reduction, the methods taking turns, and the time is the median of
// the N (the other figures are the first run's; both methods are deterministic).
// Then the archive: ptet's whole archive (every level, from the deepest reduction's run)
// against VTK's zlib VTU of the input, in bytes and write time (and ptet's own VTU writer on
// the same input, the two writers taking turns, --repeat runs each); and extraction of several
// levels (fractions of the input's tets, --levels): ptet opening the archive and extracting
// the level, against VTK's reader reading that same level from a zlib VTU file written by
// VTK (median of --repeat runs each, after one untimed run of each: the first run in a process
// pays its libraries' set-up and the heap's first page faults, and would else fall on whichever
// method runs first; glibc's heap trimming off, for both, so later runs do not).
//
// Output: a table on stdout; PREFIX.json (everything), PREFIX.csv (one row per method and
// reduction), PREFIX_levels.csv (extraction), PREFIX.svg (field error against tet count).
#include "bench/measure.h"
#include "bench/vtk_side.h"
#include "common/error.h"
#include "converters/converters.h"
#include "mesh/geometry.h"
#include "quality/compare.h"
#include "quality/svg_plot.h"

#ifdef PTET_BENCH_HAVE_SIMPLIFY
#include "progressive/progressive.h"
#include "simplify/simplify.h"
#endif
#ifdef PTET_BENCH_HAVE_ARCHIVE
#include "format/archive.h"
#endif

#include <CLI/CLI.hpp>
#include <vtkCellType.h>
#include <vtkPointData.h>

#include <malloc.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

namespace ptet::bench {

namespace {

// ptet_fitted, ptet_quadric: ptet with fitted or quadric placement (--fitted, --quadric), quality
// figures and time, no archive.
enum class Method : int { vtk = 0, ptet = 1, ptet_fitted = 2, ptet_quadric = 3 };
const char* method_name(Method m) {
    switch (m) {
        case Method::vtk: return "VTK";
        case Method::ptet: return "ptet";
        case Method::ptet_fitted: return "ptet fitted";
        case Method::ptet_quadric: return "ptet quadric";
    }
    return "?";
}

// The `ptet stats` figures, as plain numbers (they cross a pipe).
struct Figures {
    double field_rms = NAN, field_max = NAN, outside = NAN, vol_ratio = NAN, hausdorff = NAN;
    double nonpos = NAN, nonmanifold = NAN, self_intersections = NAN, min_dihedral_deg = NAN,
           p01_dihedral_deg = NAN;
};

Figures figures_of(const QualityReport& r) {
    Figures f;
    f.field_rms = r.field_rms;
    f.field_max = r.field_max;
    f.outside = r.outside_fraction;
    f.vol_ratio = r.vol_ratio;
    f.hausdorff = r.hausdorff;
    f.nonpos = static_cast<double>(r.nonpositive_tets);
    f.nonmanifold = static_cast<double>(r.nonmanifold_faces);
    f.self_intersections = static_cast<double>(r.self_intersections);
    f.min_dihedral_deg = r.min_dihedral_deg;
    f.p01_dihedral_deg = r.p01_dihedral_deg;
    return f;
}

struct MethodRun {
    bool ok = false;
    FixedText<240> error;
    int method = 0;
    double reduction = 0, target_tets = 0;
    double tets = 0, verts = 0;
    double ms = 0;        // the method: decimation, or simplify + build_progressive (median of the timed runs)
    double build_ms = 0;  // ptet: of which build_progressive
    int timed_runs = 1;   // --time-repeat: how many alternating runs `ms` is the median of
    double ms_min = 0, ms_max = 0;
    MemoryFigures memory;
    double child_maxrss = 0;  // whole child process (ru_maxrss), input included
    FixedText<64> stop;       // why it stopped
    double stats_ms = 0;
    Figures q;
    // ptet, deepest reduction only: the archive of every level, and the figures of a few
    // intermediate levels of the same hierarchy (extract_level; not separate runs).
    double archive_bytes = 0, archive_ms = 0;
    int curve_count = 0;
    double curve_tets[16] = {}, curve_rms[16] = {}, curve_max[16] = {}, curve_outside[16] = {};
};

struct InputVtu {
    bool ok = false;
    FixedText<240> error;
    double bytes = 0, write_ms = 0, read_ms = 0;
    double ptet_bytes = 0, ptet_write_ms = 0;  // ptet's VTU writer on the same input
};

constexpr int kMaxLevels = 12;
struct LevelExtraction {
    double fraction = 0, level = 0, tets = 0, verts = 0;
    double ptet_ms = 0, vtk_ms = 0, vtu_bytes = 0;
};
struct Extractions {
    bool ok = false;
    FixedText<240> error;
    int count = 0;
    double levels_total = 0;
    LevelExtraction level[kMaxLevels];
};

std::vector<double> parse_list(const std::string& text) {
    std::vector<double> out;
    std::stringstream s(text);
    std::string item;
    while (std::getline(s, item, ',')) {
        if (item.empty()) continue;
        std::size_t used = 0;
        const double v = std::stod(item, &used);
        if (used != item.size()) throw Error("expected a comma-separated list of numbers, found '" + text + "'");
        out.push_back(v);
    }
    return out;
}

std::string num(double x, int precision = 6) {
    if (!std::isfinite(x)) return "null";
    char b[40];
    std::snprintf(b, sizeof b, "%.*g", precision, x);
    return b;
}

// A table cell: fixed decimals or significant digits, "-" for missing values.
std::string cell(double x, const char* format) {
    if (!std::isfinite(x)) return "-";
    char b[40];
    std::snprintf(b, sizeof b, format, x);
    return b;
}

std::string pad(const std::string& s, std::size_t width) {
    return s.size() >= width ? s + " " : std::string(width - s.size(), ' ') + s + " ";
}

struct Config {
    std::string mesh_path, field, out_prefix, work_dir, label;
    std::vector<double> reductions{0.5, 0.9, 0.97};
    std::vector<double> levels{0.03, 0.1, 0.3, 1.0};
    int repeat = 3;
    int time_repeat = 1;  // runs of each simplification, alternating between the methods
    int curve_points = 6;
    std::size_t input_tets = 0, input_verts = 0;
    bool skip_vtk = false, skip_ptet = false;
    bool fast_levels = false;  // the archive stores the finest level too (ArchiveOptions::finest_checkpoint)
    std::size_t splits_per_chunk = 0;  // 0: the writer's choice
    std::vector<double> checkpoints;   // empty: the writer's choice
    bool fitted = false;   // also run ptet with fitted placement
    bool quadric = false;  // also run ptet with quadric placement
};

// The input as each child loads it, untimed: with the allocator's free memory returned to the
// system afterwards, so that the resident set at the start of a method is its input alone.
TetMesh load_input(const Config& config) {
    TetMesh mesh = read_mesh(config.mesh_path);
    ::malloc_trim(0);
    return mesh;
}

// VTK's own reader for VTU inputs (what a VTK program does); other formats through ptet's.
vtkSmartPointer<vtkUnstructuredGrid> load_input_vtk(const Config& config) {
    vtkSmartPointer<vtkUnstructuredGrid> grid;
    if (std::filesystem::path(config.mesh_path).extension() == ".vtu") {
        grid = read_vtu(config.mesh_path);
        bool tets_only = true;
        for (vtkIdType c = 0; c < grid->GetNumberOfCells() && tets_only; ++c) tets_only = grid->GetCellType(c) == VTK_TETRA;
        if (!tets_only) grid = nullptr;
    }
    if (!grid) grid = to_vtk(read_mesh(config.mesh_path));
    grid->GetPointData()->SetActiveScalars(config.field.c_str());
    ::malloc_trim(0);
    return grid;
}

MethodRun run_vtk(const Config& config, double reduction, long long target) {
    MethodRun run;
    run.method = static_cast<int>(Method::vtk);
    run.reduction = reduction;
    run.target_tets = static_cast<double>(target);
    std::string error;
    const bool ok = run_in_child<MethodRun>(
        [&](MethodRun& r) {
            auto grid = load_input_vtk(config);
            r.memory.rss_start = static_cast<double>(current_rss_bytes());
            reset_peak_rss();
            VtkDecimation d = vtk_decimate(grid, config.field, target);
            r.memory.rss_peak = static_cast<double>(peak_rss_bytes());
            r.ms = d.ms;
            r.tets = static_cast<double>(d.output->GetNumberOfCells());
            r.verts = static_cast<double>(d.output->GetNumberOfPoints());
            r.stop.set(r.tets <= static_cast<double>(target) ? "target reached" : "stalled above the target");
            grid = nullptr;
            const TetMesh input = load_input(config);
            const TetMesh simplified = simplified_from_vtk(d.output, config.field);
            CompareOptions options;
            options.fields = {config.field};
            const Stopwatch clock;
            r.q = figures_of(compare_meshes(input, simplified, options));
            r.stats_ms = clock.ms();
            r.ok = true;
        },
        run, error, run.child_maxrss);
    if (!ok) run.error.set(error);
    run.ok = ok;
    return run;
}

#ifdef PTET_BENCH_HAVE_SIMPLIFY
MethodRun run_ptet(const Config& config, double reduction, long long target, const std::string& archive_path,
                   Placement placement = Placement::endpoint) {
    MethodRun run;
    run.method = static_cast<int>(placement == Placement::fitted    ? Method::ptet_fitted
                                  : placement == Placement::quadric ? Method::ptet_quadric
                                                                    : Method::ptet);
    run.reduction = reduction;
    run.target_tets = static_cast<double>(target);
    std::string error;
    const bool ok = run_in_child<MethodRun>(
        [&](MethodRun& r) {
            const TetMesh input = load_input(config);
            SimplifyOptions options;
            options.target_tets = target;
            options.fields = {config.field};
            options.placement = placement;
            r.memory.rss_start = static_cast<double>(current_rss_bytes());
            reset_peak_rss();
            const Stopwatch clock;
            SimplifyResult result = simplify(input, options);
            const Stopwatch build_clock;
            // As `ptet simplify` builds it for an archive: the splits in batches.
            const auto vertices = static_cast<VertexId>(input.points.size());
            const Progressive progressive = build_progressive(input, batch_collapses(std::move(result.sequence), vertices));
            r.build_ms = build_clock.ms();
            r.ms = clock.ms();
            r.memory.rss_peak = static_cast<double>(peak_rss_bytes());
            r.stop.set(stop_reason_name(result.stats.stop));
            const TetMesh simplified = extract_level(progressive, 0);
            r.tets = static_cast<double>(simplified.tet_count());
            r.verts = static_cast<double>(simplified.vertex_count());
            CompareOptions compare;
            compare.fields = {config.field};
            const Stopwatch stats_clock;
            r.q = figures_of(compare_meshes(input, simplified, compare));
            r.stats_ms = stats_clock.ms();
#ifdef PTET_BENCH_HAVE_ARCHIVE
            if (!archive_path.empty()) {
                ArchiveOptions archive;
                archive.input_name = std::filesystem::path(config.mesh_path).filename().string();
                archive.parameters = {{"target_tets", std::to_string(target)}, {"field", config.field}};
                if (config.fast_levels) archive.use_fast_levels();
                if (config.splits_per_chunk > 0) archive.splits_per_chunk = config.splits_per_chunk;
                if (!config.checkpoints.empty()) archive.checkpoint_fractions = config.checkpoints;
                const Stopwatch write_clock;
                write_archive(archive_path, progressive, archive);
                r.archive_ms = write_clock.ms();
                r.archive_bytes = static_cast<double>(std::filesystem::file_size(archive_path));
            }
#endif
            // Intermediate levels, log-spaced in tets between this run's result and the input.
            if (!archive_path.empty() && config.curve_points > 0) {
                const double lo = std::max(1.0, r.tets), hi = static_cast<double>(input.tet_count());
                const int count = std::min(config.curve_points, 16);
                for (int k = 1; k <= count; ++k) {
                    const double want = lo * std::pow(hi / lo, static_cast<double>(k) / (count + 1));
                    const std::size_t level = level_with_tets(progressive, static_cast<std::int64_t>(std::llround(want)));
                    const TetMesh m = extract_level(progressive, level);
                    const QualityReport q = compare_meshes(input, m, compare);
                    const int i = r.curve_count++;
                    r.curve_tets[i] = static_cast<double>(m.tet_count());
                    r.curve_rms[i] = q.field_rms;
                    r.curve_max[i] = q.field_max;
                    r.curve_outside[i] = q.outside_fraction;
                }
            }
            r.ok = true;
        },
        run, error, run.child_maxrss);
    if (!ok) run.error.set(error);
    run.ok = ok;
    return run;
}
#endif

InputVtu run_input_vtu(const Config& config, const std::string& path) {
    InputVtu out;
    std::string error;
    double maxrss = 0;
    const bool ok = run_in_child<InputVtu>(
        [&](InputVtu& r) {
            auto grid = load_input_vtk(config);
            const TetMesh mesh = load_input(config);
            // VTK's writer and ptet's, taking turns (the last VTK file stays for the reads).
            const std::string ptet_path = path + ".ptet.vtu";
            std::vector<double> vtk_writes, ptet_writes;
            for (int i = 0; i < config.repeat; ++i) {
                const Stopwatch ptet_clock;
                write_mesh(ptet_path, mesh);
                ptet_writes.push_back(ptet_clock.ms());
                const Stopwatch clock;
                r.bytes = static_cast<double>(write_zlib_vtu(grid, path));
                vtk_writes.push_back(clock.ms());
            }
            r.write_ms = median(vtk_writes);
            r.ptet_write_ms = median(ptet_writes);
            r.ptet_bytes = static_cast<double>(std::filesystem::file_size(ptet_path));
            std::filesystem::remove(ptet_path);
            std::vector<double> reads;
            for (int i = 0; i < config.repeat; ++i) {
                const Stopwatch read_clock;
                auto back = read_vtu(path);
                reads.push_back(read_clock.ms());
            }
            r.read_ms = median(reads);
            r.ok = true;
        },
        out, error, maxrss);
    if (!ok) out.error.set(error);
    out.ok = ok;
    return out;
}

#ifdef PTET_BENCH_HAVE_ARCHIVE
Extractions run_extractions(const Config& config, const std::string& archive_path) {
    Extractions out;
    std::string error;
    double maxrss = 0;
    const bool ok = run_in_child<Extractions>(
        [&](Extractions& r) {
            // Both methods free what they read before their next run. glibc would give large
            // blocks back to the kernel and fault them in again, or not, by thresholds that move
            // with the sizes freed so far: whether a run pays for fresh pages would depend on
            // what ran before it. Off, for both: every run after the first reuses the heap.
            ::mallopt(M_MMAP_THRESHOLD, 1 << 30);
            ::mallopt(M_TRIM_THRESHOLD, 1 << 30);
            {
                const Archive archive = open_archive(archive_path);
                r.levels_total = static_cast<double>(archive.levels());
            }
            for (const double fraction : config.levels) {
                if (r.count >= kMaxLevels) break;
                LevelExtraction& e = r.level[r.count++];
                e.fraction = fraction;
                const auto ptet_run = [&] {
                    const Stopwatch clock;
                    const Archive archive = open_archive(archive_path);
                    const auto tets = static_cast<std::int64_t>(std::llround(fraction * static_cast<double>(config.input_tets)));
                    const std::size_t index = archive.level_with_tets(tets);
                    TetMesh level = archive.extract(index);
                    const double ms = clock.ms();
                    e.level = static_cast<double>(index);
                    return std::make_pair(ms, std::move(level));
                };
                const std::string vtu = config.work_dir + "/level_" + num(fraction, 4) + ".vtu";
                const auto vtk_run = [&] {
                    const Stopwatch clock;
                    auto grid = read_vtu(vtu);
                    return clock.ms();
                };
                {
                    // Untimed: the level, and VTK's VTU of it.
                    const TetMesh level = ptet_run().second;
                    e.tets = static_cast<double>(level.tet_count());
                    e.verts = static_cast<double>(level.vertex_count());
                    e.vtu_bytes = static_cast<double>(write_zlib_vtu(to_vtk(level), vtu));
                }
                vtk_run();  // untimed
                // The two in turn, run after run: a machine whose speed drifts (this VM's moves by
                // a third at times) weighs on both alike.
                std::vector<double> ptet_times, vtk_times;
                for (int i = 0; i < config.repeat; ++i) {
                    ptet_times.push_back(ptet_run().first);
                    vtk_times.push_back(vtk_run());
                }
                e.ptet_ms = median(ptet_times);
                e.vtk_ms = median(vtk_times);
                std::filesystem::remove(vtu);
            }
            r.ok = true;
        },
        out, error, maxrss);
    if (!ok) out.error.set(error);
    out.ok = ok;
    return out;
}
#endif

// --- output --------------------------------------------------------------------------

const MethodRun* find_run(const std::vector<MethodRun>& runs, Method m, double reduction) {
    for (const auto& r : runs)
        if (r.method == static_cast<int>(m) && r.reduction == reduction) return &r;
    return nullptr;
}

std::string figures_json(const Figures& q) {
    std::ostringstream o;
    o << "\"field_rms\": " << num(q.field_rms) << ", \"field_max\": " << num(q.field_max)
      << ", \"outside\": " << num(q.outside) << ", \"vol_ratio\": " << num(q.vol_ratio, 9)
      << ", \"hausdorff\": " << num(q.hausdorff) << ", \"nonpos\": " << num(q.nonpos, 12)
      << ", \"nonmanifold\": " << num(q.nonmanifold, 12) << ", \"self_intersections\": " << num(q.self_intersections, 12)
      << ", \"min_dihedral_deg\": " << num(q.min_dihedral_deg) << ", \"p01_dihedral_deg\": " << num(q.p01_dihedral_deg);
    return o.str();
}

std::string json_text(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
    }
    return out + "\"";
}

// The first three fields of /proc/loadavg: how busy the machine was.
std::string load_average() {
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    in >> a >> b >> c;
    return a + " " + b + " " + c;
}

void write_outputs(const Config& config, double read_ms, const std::vector<MethodRun>& runs,
                   const InputVtu& vtu, const Extractions* extractions, const std::string& archive_note,
                   const std::string& load_start) {
    const double n = static_cast<double>(config.input_tets);
    const std::string load_end = load_average();
    std::ostringstream table;
    table << config.label << ": " << config.input_tets << " tets, " << config.input_verts << " vertices, field '"
          << config.field << "' (read in " << cell(read_ms, "%.0f") << " ms)\n";
    table << "load average (1, 5, 15 min) at start " << load_start << ", at end " << load_end << "; "
          << std::thread::hardware_concurrency() << " hardware threads\n";
    if (config.time_repeat > 1) {
        table << "time ms: median of " << config.time_repeat
              << " runs per method, the methods taking turns (range in the JSON and CSV)\n";
    }
    table << "\n";
    table << pad("reduction", 9) << pad("method", 6) << pad("tets", 9) << pad("time ms", 9) << pad("peak MB", 8)
          << pad("+MB", 7) << pad("B/tet", 6) << pad("field_rms", 10) << pad("field_max", 10) << pad("outside", 8)
          << pad("vol_ratio", 9) << pad("hausdorff", 10) << pad("nonpos", 6) << pad("nonman", 6) << pad("selfint", 7)
          << pad("min_dih", 7) << pad("p01_dih", 7) << " stop\n";
    for (const auto& r : runs) {
        table << pad(cell(100 * r.reduction, "%.0f %%"), 9) << pad(method_name(static_cast<Method>(r.method)), 6);
        if (!r.ok) {
            table << "  failed: " << r.error.str() << "\n";
            continue;
        }
        table << pad(cell(r.tets, "%.0f"), 9) << pad(cell(r.ms, "%.0f"), 9)
              << pad(cell(r.memory.rss_peak / 1e6, "%.1f"), 8) << pad(cell(r.memory.growth() / 1e6, "%.1f"), 7)
              << pad(cell(r.memory.rss_peak / n, "%.0f"), 6) << pad(cell(r.q.field_rms, "%.3e"), 10)
              << pad(cell(r.q.field_max, "%.3e"), 10) << pad(cell(r.q.outside, "%.4f"), 8)
              << pad(cell(r.q.vol_ratio, "%.5f"), 9) << pad(cell(r.q.hausdorff, "%.3e"), 10)
              << pad(cell(r.q.nonpos, "%.0f"), 6) << pad(cell(r.q.nonmanifold, "%.0f"), 6)
              << pad(cell(r.q.self_intersections, "%.0f"), 7) << pad(cell(r.q.min_dihedral_deg, "%.2f"), 7)
              << pad(cell(r.q.p01_dihedral_deg, "%.2f"), 7) << " " << r.stop.str() << "\n";
    }
    table << "\nratios ptet / VTK (same run; time and peak memory: lower is better for ptet below 1)\n";
    table << pad("reduction", 9) << pad("method", 12) << pad("time", 7) << pad("peak mem", 9) << pad("field_rms", 10)
          << pad("outside", 8) << "\n";
    for (const double red : config.reductions) {
        for (const Method m : {Method::ptet, Method::ptet_fitted, Method::ptet_quadric}) {
            const MethodRun* v = find_run(runs, Method::vtk, red);
            const MethodRun* p = find_run(runs, m, red);
            if (!v || !p || !v->ok || !p->ok) continue;
            const auto ratio = [](double a, double b) { return b > 0 ? a / b : NAN; };
            table << pad(cell(100 * red, "%.0f %%"), 9) << pad(method_name(m), 12)
                  << pad(cell(ratio(p->ms, v->ms), "%.2f"), 7)
                  << pad(cell(ratio(p->memory.rss_peak, v->memory.rss_peak), "%.2f"), 9)
                  << pad(cell(ratio(p->q.field_rms, v->q.field_rms), "%.2f"), 10)
                  << pad(cell(ratio(p->q.outside, v->q.outside), "%.2f"), 8) << "\n";
        }
    }
    for (const auto& r : runs) {
        if (!r.ok || r.curve_count == 0) continue;
        table << "\nptet, intermediate levels of the " << cell(100 * r.reduction, "%.0f %%")
              << " hierarchy (extract_level, same figures)\n"
              << pad("tets", 9) << pad("field_rms", 10) << pad("field_max", 10) << pad("outside", 8) << "\n";
        for (int i = 0; i < r.curve_count; ++i)
            table << pad(cell(r.curve_tets[i], "%.0f"), 9) << pad(cell(r.curve_rms[i], "%.3e"), 10)
                  << pad(cell(r.curve_max[i], "%.3e"), 10) << pad(cell(r.curve_outside[i], "%.4f"), 8) << "\n";
    }
    table << "\nVTK zlib VTU of the input: ";
    if (vtu.ok)
        table << cell(vtu.bytes, "%.0f") << " bytes, written in " << cell(vtu.write_ms, "%.0f") << " ms, read in "
              << cell(vtu.read_ms, "%.0f") << " ms\nptet's zlib VTU of the input: " << cell(vtu.ptet_bytes, "%.0f")
              << " bytes, written in " << cell(vtu.ptet_write_ms, "%.0f") << " ms (median of " << config.repeat
              << " runs each, taking turns with VTK's writer)\n";
    else
        table << "failed: " << vtu.error.str() << "\n";
    const MethodRun* deepest = nullptr;
    for (const auto& r : runs)
        if (r.method == static_cast<int>(Method::ptet) && r.ok && r.archive_bytes > 0) deepest = &r;
    if (deepest) {
        table << "ptet archive (all " << (extractions && extractions->ok ? cell(extractions->levels_total, "%.0f") : "?")
              << " levels, base of " << cell(deepest->tets, "%.0f") << " tets"
              << (config.fast_levels ? ", finest level stored" : "") << "): " << cell(deepest->archive_bytes, "%.0f")
              << " bytes, written in " << cell(deepest->archive_ms, "%.0f") << " ms; size ratio archive / VTU "
              << cell(vtu.ok ? deepest->archive_bytes / vtu.bytes : NAN, "%.3f") << "\n";
    } else {
        table << "ptet archive: " << archive_note << "\n";
    }
    if (extractions && extractions->ok) {
        table << "\nextraction (median of " << config.repeat << "): ptet open + extract from the archive vs VTK reading "
              << "the same level from its zlib VTU\n";
        table << pad("level", 8) << pad("tets", 9) << pad("ptet ms", 9) << pad("VTK ms", 9) << pad("ratio", 6)
              << pad("VTU bytes", 11) << "\n";
        for (int i = 0; i < extractions->count; ++i) {
            const auto& e = extractions->level[i];
            table << pad(cell(e.level, "%.0f"), 8) << pad(cell(e.tets, "%.0f"), 9) << pad(cell(e.ptet_ms, "%.1f"), 9)
                  << pad(cell(e.vtk_ms, "%.1f"), 9) << pad(cell(e.vtk_ms > 0 ? e.ptet_ms / e.vtk_ms : NAN, "%.2f"), 6)
                  << pad(cell(e.vtu_bytes, "%.0f"), 11) << "\n";
        }
    } else if (extractions) {
        table << "extraction failed: " << extractions->error.str() << "\n";
    }
    std::cout << table.str() << std::flush;
    if (config.out_prefix.empty()) return;

    // JSON: everything.
    std::ostringstream j;
    j << "{\"mesh\": " << json_text(config.mesh_path) << ", \"label\": " << json_text(config.label)
      << ", \"field\": " << json_text(config.field) << ", \"tets\": " << config.input_tets
      << ", \"verts\": " << config.input_verts << ", \"read_ms\": " << num(read_ms)
      << ", \"loadavg_start\": " << json_text(load_start) << ", \"loadavg_end\": " << json_text(load_end)
      << ",\n \"runs\": [";
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const auto& r = runs[i];
        j << (i ? ",\n  " : "\n  ") << "{\"method\": " << json_text(method_name(static_cast<Method>(r.method)))
          << ", \"reduction\": " << num(r.reduction) << ", \"ok\": " << (r.ok ? "true" : "false");
        if (!r.ok) {
            j << ", \"error\": " << json_text(r.error.str()) << "}";
            continue;
        }
        j << ", \"target_tets\": " << num(r.target_tets, 12) << ", \"tets\": " << num(r.tets, 12)
          << ", \"verts\": " << num(r.verts, 12) << ", \"ms\": " << num(r.ms) << ", \"timed_runs\": " << r.timed_runs << ", \"ms_min\": " << num(r.ms_min)
          << ", \"ms_max\": " << num(r.ms_max) << ", \"build_ms\": " << num(r.build_ms)
          << ", \"rss_start_bytes\": " << num(r.memory.rss_start, 12)
          << ", \"rss_peak_bytes\": " << num(r.memory.rss_peak, 12)
          << ", \"rss_growth_bytes\": " << num(r.memory.growth(), 12)
          << ", \"child_maxrss_bytes\": " << num(r.child_maxrss, 12) << ", \"stop\": " << json_text(r.stop.str())
          << ", \"stats_ms\": " << num(r.stats_ms) << ", " << figures_json(r.q);
        if (r.archive_bytes > 0)
            j << ", \"archive_bytes\": " << num(r.archive_bytes, 12) << ", \"archive_ms\": " << num(r.archive_ms);
        if (r.curve_count > 0) {
            j << ", \"levels\": [";
            for (int i = 0; i < r.curve_count; ++i)
                j << (i ? ", " : "") << "{\"tets\": " << num(r.curve_tets[i], 12) << ", \"field_rms\": "
                  << num(r.curve_rms[i]) << ", \"field_max\": " << num(r.curve_max[i])
                  << ", \"outside\": " << num(r.curve_outside[i]) << "}";
            j << "]";
        }
        j << "}";
    }
    j << "],\n \"input_vtu\": {\"ok\": " << (vtu.ok ? "true" : "false") << ", \"bytes\": " << num(vtu.bytes, 12)
      << ", \"write_ms\": " << num(vtu.write_ms) << ", \"read_ms\": " << num(vtu.read_ms)
      << ", \"ptet_bytes\": " << num(vtu.ptet_bytes, 12) << ", \"ptet_write_ms\": " << num(vtu.ptet_write_ms) << "}";
    if (extractions && extractions->ok) {
        j << ",\n \"fast_levels\": " << (config.fast_levels ? "true" : "false")
          << ", \"levels_total\": " << num(extractions->levels_total, 12) << ", \"extraction\": [";
        for (int i = 0; i < extractions->count; ++i) {
            const auto& e = extractions->level[i];
            j << (i ? ", " : "") << "{\"fraction\": " << num(e.fraction) << ", \"level\": " << num(e.level, 12)
              << ", \"tets\": " << num(e.tets, 12) << ", \"verts\": " << num(e.verts, 12)
              << ", \"ptet_ms\": " << num(e.ptet_ms) << ", \"vtk_ms\": " << num(e.vtk_ms)
              << ", \"vtu_bytes\": " << num(e.vtu_bytes, 12) << "}";
        }
        j << "]";
    } else {
        j << ",\n \"archive_note\": " << json_text(archive_note);
    }
    j << "}\n";
    std::ofstream(config.out_prefix + ".json") << j.str();

    // CSV: one row per method and reduction.
    std::ofstream csv(config.out_prefix + ".csv");
    csv << "mesh,method,reduction,target_tets,tets,verts,ms,timed_runs,ms_min,ms_max,build_ms,rss_start_bytes,rss_peak_bytes,rss_growth_bytes,"
           "field_rms,field_max,outside,vol_ratio,hausdorff,nonpos,nonmanifold,self_intersections,min_dihedral_deg,"
           "p01_dihedral_deg,stop\n";
    for (const auto& r : runs) {
        if (!r.ok) continue;
        csv << config.label << "," << method_name(static_cast<Method>(r.method)) << "," << num(r.reduction) << ","
            << num(r.target_tets, 12) << "," << num(r.tets, 12) << "," << num(r.verts, 12) << "," << num(r.ms) << ","
            << r.timed_runs << "," << num(r.ms_min) << "," << num(r.ms_max) << "," << num(r.build_ms) << "," << num(r.memory.rss_start, 12) << "," << num(r.memory.rss_peak, 12) << ","
            << num(r.memory.growth(), 12) << "," << num(r.q.field_rms) << "," << num(r.q.field_max) << ","
            << num(r.q.outside) << "," << num(r.q.vol_ratio, 9) << "," << num(r.q.hausdorff) << "," << num(r.q.nonpos)
            << "," << num(r.q.nonmanifold) << "," << num(r.q.self_intersections) << "," << num(r.q.min_dihedral_deg)
            << "," << num(r.q.p01_dihedral_deg) << "," << r.stop.str() << "\n";
    }
    if (extractions && extractions->ok) {
        std::ofstream lcsv(config.out_prefix + "_levels.csv");
        lcsv << "mesh,fraction,level,tets,verts,ptet_ms,vtk_ms,vtu_bytes\n";
        for (int i = 0; i < extractions->count; ++i) {
            const auto& e = extractions->level[i];
            lcsv << config.label << "," << num(e.fraction) << "," << num(e.level, 12) << "," << num(e.tets, 12) << ","
                 << num(e.verts, 12) << "," << num(e.ptet_ms) << "," << num(e.vtk_ms) << "," << num(e.vtu_bytes, 12)
                 << "\n";
        }
    }

    // SVG: field error against tet count, both methods.
    Plot rms{config.label + ": RMS field error against tet count", "tets", "RMS error / field range", true, true, {}};
    Plot mx{config.label + ": max field error against tet count", "tets", "max error / field range", true, true, {}};
    for (const Method m : {Method::ptet, Method::ptet_fitted, Method::ptet_quadric, Method::vtk}) {
        const char* colour = m == Method::ptet           ? "#1f77b4"
                             : m == Method::ptet_fitted  ? "#2ca02c"
                             : m == Method::ptet_quadric ? "#9467bd"
                                                         : "#d62728";
        PlotSeries s_rms{method_name(m), colour, {}, {}, true};
        PlotSeries s_max = s_rms;
        for (const auto& r : runs) {
            if (!r.ok || r.method != static_cast<int>(m)) continue;
            s_rms.x.push_back(r.tets);
            s_rms.y.push_back(r.q.field_rms);
            s_max.x.push_back(r.tets);
            s_max.y.push_back(r.q.field_max);
        }
        if (m != Method::ptet && m != Method::vtk && s_rms.x.empty()) continue;  // not run
        rms.series.push_back(s_rms);
        mx.series.push_back(s_max);
    }
    for (const auto& r : runs) {
        if (!r.ok || r.curve_count == 0) continue;
        PlotSeries s_rms{"ptet, levels of the " + cell(100 * r.reduction, "%.0f %%") + " hierarchy", "#7fb2d9", {}, {},
                         true};
        PlotSeries s_max = s_rms;
        for (int i = 0; i < r.curve_count; ++i) {
            s_rms.x.push_back(r.curve_tets[i]);
            s_rms.y.push_back(r.curve_rms[i]);
            s_max.x.push_back(r.curve_tets[i]);
            s_max.y.push_back(r.curve_max[i]);
        }
        rms.series.push_back(s_rms);
        mx.series.push_back(s_max);
    }
    std::ofstream(config.out_prefix + ".svg") << svg_plots({rms, mx});
}

int run(int argc, char** argv) {
    Config config;
    CLI::App app{"ptet_bench: ptet against VTK's decimator and VTU files on one mesh, in one run", "ptet_bench"};
    std::string reductions = "0.5,0.9,0.97", levels = "0.03,0.1,0.3,1";
    app.add_option("MESH", config.mesh_path, "input mesh (.vtu, .node/.ele, .off)")->required();
    app.add_option("--field", config.field, "the point field both methods use (default: the first non-constant one)");
    app.add_option("--reductions", reductions, "fractions of tets removed, comma-separated")->capture_default_str();
    app.add_option("--levels", levels, "archive levels to extract, as fractions of the input's tets")
        ->capture_default_str();
    app.add_option("--out", config.out_prefix, "write PREFIX.json, PREFIX.csv, PREFIX_levels.csv, PREFIX.svg");
    app.add_option("--work", config.work_dir, "folder for the VTU and archive files (default: beside --out)");
    app.add_option("--label", config.label, "name of the mesh in the outputs (default: the file name)");
    app.add_option("--repeat", config.repeat, "repetitions of each read or extraction (median)")->capture_default_str();
    app.add_option("--time-repeat", config.time_repeat,
                   "runs of each simplification, the methods taking turns; time = median")
        ->capture_default_str();
    app.add_option("--curve", config.curve_points,
                   "intermediate levels of ptet's deepest hierarchy measured for the plot (at most 16)")
        ->capture_default_str();
    app.add_flag("--skip-vtk", config.skip_vtk, "do not run VTK's decimator");
    app.add_flag("--fast-levels", config.fast_levels,
                 "write the archive with the finest level stored too (ptet simplify --fast-levels): every level cut");
    app.add_option("--splits-per-chunk", config.splits_per_chunk,
                   "the archive's vertex splits per chunk (ptet simplify --splits-per-chunk; default: the writer's)");
    app.add_option("--checkpoints", config.checkpoints,
                   "the archive's checkpoints as fractions of the input's tets (ptet simplify --checkpoints; default: the writer's)")
        ->delimiter(',');
    app.add_flag("--skip-ptet", config.skip_ptet, "do not run ptet's simplifier");
    app.add_flag("--fitted", config.fitted, "also run ptet with fitted placement (quality figures, no archive)");
    app.add_flag("--quadric", config.quadric, "also run ptet with quadric placement (quality figures, no archive)");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;
    }
    config.reductions = parse_list(reductions);
    config.levels = parse_list(levels);
    config.repeat = std::max(1, config.repeat);
    config.time_repeat = std::max(1, config.time_repeat);
    if (config.label.empty()) config.label = std::filesystem::path(config.mesh_path).filename().string();
    if (config.work_dir.empty()) {
        config.work_dir = config.out_prefix.empty()
                              ? std::filesystem::temp_directory_path().string()
                              : std::filesystem::path(config.out_prefix).parent_path().string();
        if (config.work_dir.empty()) config.work_dir = ".";
    }
    std::filesystem::create_directories(config.work_dir);

    const std::string load_start = load_average();
    const Stopwatch read_clock;
    TetMesh input = read_mesh(config.mesh_path);
    const double read_ms = read_clock.ms();
    if (config.field.empty()) {
        for (const auto& f : input.point_fields) {
            const Range r = field_range(f, 0);
            if (f.components == 1 && r.max > r.min) {
                config.field = f.name;
                break;
            }
        }
        if (config.field.empty()) throw Error(config.mesh_path + ": expected a non-constant scalar point field, found none");
    } else {
        const Field* f = input.find_point_field(config.field);
        if (!f || f->components != 1)
            throw Error(config.mesh_path + ": expected a scalar point field '" + config.field + "', found none");
    }
    std::cerr << "ptet_bench: " << config.label << ": " << input.tet_count() << " tets, field " << config.field << "\n";
    config.input_tets = input.tet_count();
    config.input_verts = input.vertex_count();
    // Children load the input themselves: release this copy so that none of them inherits it.
    input = TetMesh{};
    ::malloc_trim(0);

    std::vector<MethodRun> runs;
    const std::string stem = std::filesystem::path(config.mesh_path).stem().string();
    const std::string archive_path = config.work_dir + "/" + stem + ".ptet.h5";
    std::string archive_note;
#if !defined(PTET_BENCH_HAVE_SIMPLIFY)
    archive_note = "not measured: this build has no simplifier (simplify/)";
#elif !defined(PTET_BENCH_HAVE_ARCHIVE)
    archive_note = "not measured: this build has no archive writer (format/)";
#endif
    const double deepest = config.reductions.empty()
                               ? 0.0
                               : *std::max_element(config.reductions.begin(), config.reductions.end());
    bool archive_written = false;
    for (const double reduction : config.reductions) {
        const auto target = static_cast<long long>(std::llround((1.0 - reduction) * static_cast<double>(config.input_tets)));
        // Each method runs --time-repeat times, the methods taking turns, so that a slow spell
        // of the machine falls on all of them; the first run of each gives every figure but the
        // time, which is the median over all of them.
        const std::size_t first = runs.size();
        std::vector<std::vector<double>> times;
        for (int round = 0; round < config.time_repeat; ++round) {
            std::size_t k = first;
            const auto timed = [&](MethodRun run) {
                if (round == 0) {
                    runs.push_back(run);
                    times.emplace_back();
                }
                if (run.ok) times[k - first].push_back(run.ms);
                ++k;
            };
            const std::string of = config.time_repeat > 1 ? " (run " + std::to_string(round + 1) + " of " +
                                                                std::to_string(config.time_repeat) + ")"
                                                          : std::string();
            if (!config.skip_vtk) {
                std::cerr << "ptet_bench: VTK at " << 100 * reduction << " % (" << target << " tets)" << of << "\n";
                timed(run_vtk(config, reduction, target));
            }
#ifdef PTET_BENCH_HAVE_SIMPLIFY
            if (!config.skip_ptet) {
                std::cerr << "ptet_bench: ptet at " << 100 * reduction << " % (" << target << " tets)" << of << "\n";
                // The deepest run also writes the archive (when this build has one) and measures
                // intermediate levels of its hierarchy, the first time round.
                const std::string path = reduction == deepest && round == 0 ? archive_path : std::string();
                timed(run_ptet(config, reduction, target, path));
                if (round == 0) archive_written = archive_written || (runs.back().ok && runs.back().archive_bytes > 0);
                if (config.fitted) {
                    std::cerr << "ptet_bench: ptet fitted at " << 100 * reduction << " % (" << target << " tets)" << of
                              << "\n";
                    timed(run_ptet(config, reduction, target, std::string(), Placement::fitted));
                }
                if (config.quadric) {
                    std::cerr << "ptet_bench: ptet quadric at " << 100 * reduction << " % (" << target << " tets)"
                              << of << "\n";
                    timed(run_ptet(config, reduction, target, std::string(), Placement::quadric));
                }
            }
#endif
        }
        for (std::size_t k = first; k < runs.size(); ++k) {
            const std::vector<double>& t = times[k - first];
            if (t.empty()) continue;
            runs[k].ms = median(t);
            runs[k].timed_runs = static_cast<int>(t.size());
            runs[k].ms_min = *std::min_element(t.begin(), t.end());
            runs[k].ms_max = *std::max_element(t.begin(), t.end());
        }
    }
    (void)deepest;
    std::cerr << "ptet_bench: VTK zlib VTU of the input\n";
    const InputVtu vtu = run_input_vtu(config, config.work_dir + "/" + stem + ".zlib.vtu");
    Extractions extractions;
    const Extractions* extracted = nullptr;
#ifdef PTET_BENCH_HAVE_ARCHIVE
    if (archive_written) {
        std::cerr << "ptet_bench: extraction of " << config.levels.size() << " levels\n";
        extractions = run_extractions(config, archive_path);
        extracted = &extractions;
    } else if (archive_note.empty()) {
        archive_note = "not measured: the archive was not written";
    }
#endif
    (void)archive_written;
    write_outputs(config, read_ms, runs, vtu, extracted, archive_note, load_start);
    return 0;
}

}  // namespace

}  // namespace ptet::bench

int main(int argc, char** argv) {
    try {
        return ptet::bench::run(argc, argv);
    } catch (const ptet::Error& e) {
        std::cerr << "ptet_bench: " << e.what() << "\n";
        return 1;
    } catch (const std::exception& e) {
        std::cerr << "ptet_bench: " << e.what() << "\n";
        return 1;
    }
}
