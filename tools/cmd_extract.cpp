// `ptet extract ARCHIVE -o OUT (--level I | --tets N | --ratio R | --max-field-error E)`: one
// level of an archive, written in any mesh format. The finest level (--ratio 1) comes back in
// the input's own order, equal to the input; coarser levels in the archive's order.
#include "common/error.h"
#include "converters/converters.h"
#include "format/archive.h"
#include "tools/command.h"

#include <iostream>
#include <memory>

namespace ptet::tools {

namespace {

struct ExtractArgs {
    std::string archive, output;
    std::int64_t level = -1, tets = -1;
    double ratio = -1, max_field_error = -1;
    bool quiet = false;
};

int run_extract(const ExtractArgs& args) {
    const Archive archive = open_archive(args.archive);
    std::size_t level;
    if (args.level >= 0) {
        if (static_cast<std::uint64_t>(args.level) > archive.finest_level()) {
            fail(args.archive, "--level", "expected a level from 0 to " + std::to_string(archive.finest_level()) +
                                              ", found " + std::to_string(args.level));
        }
        level = static_cast<std::size_t>(args.level);
    } else if (args.tets >= 0) {
        level = archive.level_with_tets(args.tets);
    } else if (args.ratio >= 0) {
        level = archive.level_for_ratio(args.ratio);
    } else {
        level = archive.level_for_field_error(args.max_field_error);
    }
    format_for_path(args.output);  // an unknown extension fails before the work
    const TetMesh mesh = archive.extract(level);
    write_mesh(args.output, mesh);
    if (!args.quiet) {
        std::cout << args.output << ": level " << level << " of " << archive.finest_level() << ", " << mesh.points.size()
                  << " vertices, " << mesh.tets.size() << " tets"
                  << (level == archive.finest_level() ? " (the input, in its own order)" : "") << "\n";
    }
    return kExitOk;
}

}  // namespace

Subcommand add_extract_command(CLI::App& app) {
    auto args = std::make_shared<ExtractArgs>();
    CLI::App* sub = app.add_subcommand("extract", "Write one level of a progressive archive as a mesh file");
    sub->add_option("ARCHIVE", args->archive, "archive (.ptet.h5)")->required();
    sub->add_option("-o,--output", args->output, "mesh file to write (.vtu, .node/.ele, .off)")->required();
    CLI::Option_group* which = sub->add_option_group("level", "which level (exactly one)");
    which->add_option("--level", args->level, "level number: 0 is the base mesh, the last one the input")
        ->check(CLI::NonNegativeNumber);
    which->add_option("--tets", args->tets, "the smallest level with at least N tets")->check(CLI::NonNegativeNumber);
    which->add_option("--ratio", args->ratio, "the level nearest R times the input's tets; 1 gives the input exactly")
        ->check(CLI::Range(0.0, 1.0));
    which->add_option("--max-field-error", args->max_field_error,
                      "the coarsest level whose collapse error bound is at most E for every point field "
                      "(normalised by the field's range)")
        ->check(CLI::NonNegativeNumber);
    which->require_option(1);
    sub->add_flag("-q,--quiet", args->quiet, "print nothing on success");
    return {sub, [args] { return run_extract(*args); }};
}

}  // namespace ptet::tools
