// `ptet simplify IN -o OUT (--tets N | --ratio R) [--field NAME]... [--placement endpoint|midpoint|fitted|quadric]
//  [--w-field X --w-grad X --w-vol X --w-equi X --w-len X] [--allow-dents] [--patches keep|none] [--feature-angle DEG]
//  [--min-relative-volume Q] [--stats] [--quiet]`
// Simplifies a mesh by edge collapse (simplify/simplify.h) and writes the coarsest level asked
// for, with every point and cell field and the tagged triangles as they are at that level.
#include "common/error.h"
#include "converters/converters.h"
#include "format/archive.h"
#include "progressive/progressive.h"
#include "simplify/simplify.h"
#include "tools/command.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace ptet::tools {

namespace {

std::vector<std::string> placement_names() {
    std::vector<std::string> names;
    for (const Placement p : kPlacements) names.emplace_back(placement_name(p));
    return names;
}

struct SimplifyArgs {
    std::string input, output;
    std::int64_t tets = -1;
    double ratio = -1;
    std::string placement = placement_name(Placement::endpoint);
    bool stats = false;
    bool quiet = false;
    std::int64_t preview_tets = -1;  // archive output only
    int quantize_bits = 0;           // archive output only
    std::vector<double> checkpoints;  // archive output only; empty: the default
    bool fast_levels = false;         // archive output only
    std::size_t splits_per_chunk = ArchiveOptions{}.splits_per_chunk;  // archive output only
    std::string patches = "keep";  // SimplifyOptions::keep_patches
    SimplifyOptions options;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A one-line bar on stderr, redrawn at most every percent.
class ProgressBar {
public:
    void operator()(const SimplifyProgress& p) {
        const double span = static_cast<double>(p.tets_start - p.tets_target);
        const double done = span > 0 ? static_cast<double>(p.tets_start - p.tets_now) / span : 1.0;
        const int percent = static_cast<int>(std::min(1.0, std::max(0.0, done)) * 100.0);
        if (percent == last_) return;
        last_ = percent;
        const int width = 40, filled = percent * width / 100;
        std::fprintf(stderr, "\rsimplify [%s%s] %3d%%  %lld tets", std::string(filled, '#').c_str(),
                     std::string(width - filled, ' ').c_str(), percent, static_cast<long long>(p.tets_now));
        std::fflush(stderr);
    }
    // Ends the line once drawing is over.
    void finish() {
        if (last_ >= 0) std::fprintf(stderr, "\n");
        last_ = -1;
    }

private:
    int last_ = -1;
};

// The mesh-format output: the one level the simplification stopped at.
void write_level(const std::string& path, const TetMesh& input, const SimplifyResult& result) {
    const Progressive progressive = build_progressive(input, result.sequence);
    const TetMesh level = extract_level(progressive, 0);
    const WriteResult written = write_mesh(path, level);
    for (const auto& warning : written.warnings) std::cerr << "ptet simplify: warning: " << warning << "\n";
}

void print_stats(const SimplifyStats& s, double seconds) {
    std::cout << "collapses: " << s.collapses << "\n"
              << "tets: " << s.tets_start << " -> " << s.tets_end << " (target " << s.tets_target << ")\n"
              << "vertices: " << s.vertices_start << " -> " << s.vertices_end << "\n"
              << "stopped: " << stop_reason_name(s.stop) << "\n"
              << "candidates tested: " << s.candidates_popped << "\n"
              << "cost evaluations: " << s.edges_evaluated << "\n"
              << "refused (hits):\n";
    for (std::size_t r = 0; r < kRefusalCount; ++r) {
        std::cout << "  " << refusal_name(static_cast<Refusal>(r)) << ": " << s.refusals[r] << "\n";
    }
    std::cout << "simplify seconds: " << seconds << " (setup " << s.seconds_setup << ", initial costs "
              << s.seconds_initial_costs << ", collapsing " << s.seconds_collapsing << ")\n";
}

std::string text(double x) {
    std::ostringstream s;
    s.precision(17);
    s << x;
    return s.str();
}

// The archive output (`-o NAME.ptet.h5`): every level of the progressive mesh, with every
// simplification parameter recorded (format/archive.h, spec/FORMAT.md). Takes over the
// collapses, reordered into batches (progressive.h), which the archive codes compactly.
void write_progressive_archive(const SimplifyArgs& args, const TetMesh& input, const SimplifyOptions& options,
                               SimplifyResult& result) {
    const auto vertices = static_cast<VertexId>(input.points.size());
    const Progressive progressive = build_progressive(input, batch_collapses(std::move(result.sequence), vertices));
    ArchiveOptions archive;
    archive.input_name = args.input;
    archive.preview_tets = args.preview_tets;
    archive.quantize_bits = args.quantize_bits;
    if (args.fast_levels) archive.use_fast_levels();
    if (!args.checkpoints.empty()) archive.checkpoint_fractions = args.checkpoints;
    archive.splits_per_chunk = args.splits_per_chunk;
    std::string fields;
    for (const auto& f : options.fields) fields += (fields.empty() ? "" : ",") + f;
    archive.parameters = {{"target_tets", std::to_string(options.target_tets)},
                          {"keep_ratio", text(options.keep_ratio)},
                          {"fields", fields.empty() ? "(all point fields)" : fields},
                          {"w_field", text(options.w_field)},
                          {"w_grad", text(options.w_grad)},
                          {"w_vol", text(options.w_vol)},
                          {"w_equi", text(options.w_equi)},
                          {"w_len", text(options.w_len)},
                          {"placement", args.placement},
                          {"allow_dents", options.allow_dents ? "true" : "false"},
                          {"feature_angle_deg", text(options.feature_angle_deg)},
                          {"regions", result.region_field.empty() ? "none" : result.region_field},
                          {"min_relative_volume", text(options.min_relative_volume)},
                          {"stop", stop_reason_name(result.stats.stop)}};
    // Only with tagged triangles: an archive of a mesh without them stays the same bytes.
    if (!input.triangles.empty()) archive.parameters.push_back({"patches", args.patches});
    write_archive(args.output, progressive, archive);
}

int run_simplify(SimplifyArgs& args) {
    // An archive holds every level: it may simplify as far as the tests allow (no --tets/--ratio).
    const bool archive = is_archive_path(args.output);
    if ((args.tets >= 0 && args.ratio >= 0) || (!archive && args.tets < 0 && args.ratio < 0)) {
        std::cerr << "ptet simplify: expected exactly one of --tets N and --ratio R"
                  << (archive ? "" : " (or neither, for an archive output .ptet.h5)") << "\n";
        return kExitUsage;
    }
    // Decide the output kind before the (possibly long) read and simplification.
    // Branch point: an archive output (`-o NAME.ptet.h5`, the whole progressive mesh) is chosen
    // here, next to the mesh-format case below.
    if (!archive) format_for_path(args.output);  // throws, listing the known extensions, if unknown

    SimplifyOptions options = args.options;
    options.target_tets = args.tets;
    if (args.ratio >= 0) options.keep_ratio = args.ratio;
    options.placement = *placement_named(args.placement);  // one of them: CLI11 checked it
    if (archive && args.tets < 0 && args.ratio < 0) options.target_tets = 0;  // as far as the tests allow

    options.keep_patches = args.patches == "keep";

    const TetMesh input = read_mesh(args.input);
    // A surface mesh, or a file of other cells only: nothing to simplify, most likely the wrong file.
    if (input.tets.empty()) fail(args.input, "", "expected tetrahedra, found none");
    ProgressBar bar;
    if (!args.quiet && isatty(STDERR_FILENO)) options.progress = [&bar](const SimplifyProgress& p) { bar(p); };
    const auto start = std::chrono::steady_clock::now();
    SimplifyResult result;
    try {
        result = simplify(input, options);
    } catch (const Error& e) {
        fail(args.input, "", e.what());  // name the file: the input's tets or the options
    }
    const double simplify_seconds = seconds_since(start);
    bar.finish();

    if (archive) {
        write_progressive_archive(args, input, options, result);
    } else {
        write_level(args.output, input, result);
    }

    const auto& s = result.stats;
    if (!args.quiet) {
        const double reduction = s.tets_start > 0 ? 100.0 * (1.0 - double(s.tets_end) / double(s.tets_start)) : 0.0;
        std::cerr << "ptet simplify: " << args.input << ": " << s.tets_start << " -> " << s.tets_end << " tets ("
                  << reduction << " % reduction, " << s.collapses << " collapses, " << stop_reason_name(s.stop)
                  << ") in " << simplify_seconds << " s";
        if (!result.region_field.empty()) std::cerr << ", regions kept apart by " << result.region_field;
        if (!input.triangles.empty()) {
            std::cerr << ", " << input.triangles.size() << " tagged triangles on every level"
                      << (options.keep_patches ? ", their patches' borders kept" : "");
            if (s.inner_interfaces > 0) std::cerr << ", the " << s.inner_interfaces << " of those inside the domain that cut it into pieces kept as interfaces";
            if (s.baffle_triangles > 0) std::cerr << ", the " << s.baffle_triangles << " of those inside the domain that cut nothing off kept as baffles";
        }
        std::cerr << "\n";
    }
    if (args.stats) print_stats(s, simplify_seconds);
    return kExitOk;
}

}  // namespace

Subcommand add_simplify_command(CLI::App& app) {
    auto args = std::make_shared<SimplifyArgs>();
    auto& o = args->options;
    CLI::App* sub = app.add_subcommand(
        "simplify", "Simplify a tet mesh by edge collapse (Staadt & Gross 1998) and write the coarse level");
    sub->add_option("IN", args->input, "input mesh (.vtu, .vtk, .msh, .mesh or .meshb, .node or .ele, .off)")->required();
    sub->add_option("-o,--output", args->output, "output mesh (.vtu, .vtk, .msh, .mesh/.meshb, .node/.ele, .off)")->required();
    auto* tets = sub->add_option("--tets", args->tets, "stop at this many tets (or fewer)")->check(non_negative());
    sub->add_option("--ratio", args->ratio,
                    "fraction of the tets to KEEP: 0.1 keeps 10 % of them (a 90 % reduction)")
        ->check(in_range(0, 1))
        ->excludes(tets);
    sub->add_option("--field", o.fields, "point field driving the field costs; repeatable (default: all)")
        ->take_all();
    sub->add_option("--placement", args->placement,
                    "endpoint: half-edge collapse, every level keeps original vertices and values (default); "
                    "midpoint: the paper's choice, coordinates and fields averaged; "
                    "fitted: vertices kept, the cost fields' values fitted to the tets merged into them; "
                    "quadric: fitted, and an interior kept vertex may move along the edge to where the fitted field error is least "
                    "(lowest field error)")
        ->check(CLI::IsMember(placement_names()));
    sub->add_option("--w-field", o.w_field, "weight of the field error quadric term (default 100)")
        ->check(non_negative());
    sub->add_option("--w-grad", o.w_grad, "weight of the field gradient term (default 1)")->check(non_negative());
    sub->add_option("--w-vol", o.w_vol, "weight of the volume change term (default 1)")->check(non_negative());
    sub->add_option("--w-equi", o.w_equi, "weight of the edge-length spread term, eq. 7 (default 0)")
        ->check(non_negative());
    sub->add_option("--w-len", o.w_len, "weight of the edge length term (default 0.25)")->check(non_negative());
    sub->add_flag("--allow-dents", o.allow_dents, "let boundary vertices collapse onto interior ones (the paper's dent)");
    sub->add_option("--regions", o.regions,
                    "cell field of whole numbers naming each tet's region (material, zone); faces between regions "
                    "are kept as the boundary is, so no level mixes them. auto: the first of gmsh:physical, medit:ref, "
                    "tetgen:ref and gmsh:geometrical the input has (default); none: no regions");
    sub->add_option("--patches", args->patches,
                    "keep: borders between the input's boundary patches (tagged triangles: Gmsh physical surfaces, "
                    "Medit Triangles, TetGen .face markers) stay where they are, as creases do, and tagged surfaces "
                    "inside the domain are kept as interfaces (default); none: a border may move within the surface, and "
                    "inner tagged triangles may move or vanish. Every level carries the tagged triangles either way")
        ->check(CLI::IsMember({"keep", "none"}));
    sub->add_option("--feature-angle", o.feature_angle_deg,
                    "boundary edges with a crease angle above this are kept as features (default 30 degrees)")
        ->check(in_range(0, 180));
    sub->add_option("--min-relative-volume", o.min_relative_volume,
                    "smallest relative volume a collapse may leave (1: regular tet; default 0.02)")
        ->check(in_range(0, 1));
    sub->add_option("--preview-tets", args->preview_tets,
                    "archive output: tets of the preview level VTK opens (default: 1 % of the input)")
        ->check(non_negative());
    sub->add_option("--quantize", args->quantize_bits,
                    "archive output: store coordinates and fields on a grid of BITS bits per column (lossy, "
                    "the bound is recorded); default lossless")
        ->check(CLI::Range(1, 52));
    sub->add_option("--checkpoints", args->checkpoints,
                    "archive output: complete meshes at about these fractions of the input's tets, comma "
                    "separated; every level below one is read from it without a replay (default 0.2; 0: none)")
        ->delimiter(',')
        ->check(in_range(0, 1));
    sub->add_flag("--fast-levels", args->fast_levels,
                  "archive output: store the finest level as a checkpoint too, with the input order, so "
                  "that every level (the input included) is read without a replay; checkpoints default to 0.1,0.3 "
                  "with it; about 6 bytes more per input tet (archive format 6.0)");
    sub->add_option("--splits-per-chunk", args->splits_per_chunk,
                    "archive output: vertex splits per independently decodable chunk; checkpoints lie on chunk "
                    "boundaries (default 4096)")
        ->check(CLI::Range(std::size_t(1), std::size_t(1) << 20));
    sub->add_flag("--stats", args->stats, "print collapses, the stop reason and how often each test refused");
    sub->add_flag("-q,--quiet", args->quiet, "no progress bar and no summary line");
    return {sub, [args] { return run_simplify(*args); }};
}

}  // namespace ptet::tools
