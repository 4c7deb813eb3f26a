// `ptet stats ORIGINAL SIMPLIFIED [--field NAME]... [--regions FIELD] [--json]`: the quality
// figures of a simplified mesh against its original (quality/compare.h defines each one).
//
// Without --field, every point field the two meshes share (same name, same component count)
// is compared; the top-level field_rms and field_max are those of the worst field (the
// largest RMS and the largest max, which may come from two different fields), and --json
// lists each field under "fields".
#include "common/error.h"
#include "converters/converters.h"
#include "quality/compare.h"
#include "tools/command.h"

#include <iostream>
#include <memory>

namespace ptet::tools {

namespace {

struct StatsArgs {
    std::string original, simplified;
    std::vector<std::string> fields;
    bool json = false;
    bool no_intersections = false;
    std::string regions = "auto";
};

int run_stats(const StatsArgs& args) {
    const TetMesh original = read_mesh(args.original);
    const TetMesh simplified = read_mesh(args.simplified);
    CompareOptions options;
    options.fields = args.fields;
    options.check_self_intersections = !args.no_intersections;
    options.regions = args.regions;
    QualityReport report;
    try {
        report = compare_meshes(original, simplified, options);
    } catch (const Error& e) {
        throw Error(args.original + " vs " + args.simplified + ": " + e.what());
    }
    if (args.json) {
        std::cout << quality_report_json(report) << "\n";
    } else {
        std::cout << args.simplified << " against " << args.original << "\n" << quality_report_text(report);
    }
    return kExitOk;
}

}  // namespace

Subcommand add_stats_command(CLI::App& app) {
    auto args = std::make_shared<StatsArgs>();
    CLI::App* sub = app.add_subcommand(
        "stats", "Quality of a simplified mesh against its original: field error, domain error, boundary "
                 "Hausdorff distance, validity and dihedral angles");
    sub->add_option("ORIGINAL", args->original, "the original mesh")->required();
    sub->add_option("SIMPLIFIED", args->simplified, "the simplified mesh")->required();
    sub->add_option("--field", args->fields,
                    "point field to compare (repeatable; default: every point field both meshes have)")
        ->allow_extra_args(false);
    sub->add_option("--regions", args->regions,
                    "cell field of region tags: report the original's volume the simplified mesh puts in another "
                    "region (default auto: gmsh:physical, medit:ref, tetgen:ref or gmsh:geometrical, if both have it; none)");
    sub->add_flag("--json", args->json, "print one JSON object");
    sub->add_flag("--no-intersections", args->no_intersections,
                  "skip the boundary self-intersection test (reported as 0)");
    return {sub, [args] { return run_stats(*args); }};
}

}  // namespace ptet::tools
