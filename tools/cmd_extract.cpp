// `ptet extract ARCHIVE -o OUT (--level I | --tets N | --ratio R | --max-field-error E)`: levels
// of an archive, written in any mesh format. The finest level (--ratio 1) comes back in the
// input's own order, equal to the input; coarser levels in the archive's order. Each option takes
// a comma-separated list: the levels are then extracted in one pass (one replay serves the levels
// it passes) and OUT names each file with `{}` where the level number goes.
#include "common/atomic_file.h"
#include "common/error.h"
#include "converters/converters.h"
#include "format/archive.h"
#include "tools/command.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

namespace ptet::tools {

namespace {

struct ExtractArgs {
    std::string archive, output;
    std::vector<std::int64_t> level, tets;
    std::vector<double> ratio, max_field_error;
    bool quiet = false;
};

constexpr const char* kLevelSlot = "{}";

std::vector<std::size_t> chosen_levels(const Archive& archive, const ExtractArgs& args) {
    std::vector<std::size_t> levels;
    for (std::int64_t level : args.level) {
        if (static_cast<std::uint64_t>(level) > archive.finest_level()) {
            fail(args.archive, "--level", "expected a level from 0 to " + std::to_string(archive.finest_level()) +
                                              ", found " + std::to_string(level));
        }
        levels.push_back(static_cast<std::size_t>(level));
    }
    for (std::int64_t tets : args.tets) levels.push_back(archive.level_with_tets(tets));
    for (double ratio : args.ratio) levels.push_back(archive.level_for_ratio(ratio));
    for (double error : args.max_field_error) levels.push_back(archive.level_for_field_error(error));
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    return levels;
}

std::string output_for_level(const std::string& pattern, std::size_t level) {
    std::string path = pattern;
    for (std::size_t at = path.find(kLevelSlot); at != std::string::npos; at = path.find(kLevelSlot, at)) {
        const std::string number = std::to_string(level);
        path.replace(at, 2, number);
        at += number.size();
    }
    return path;
}

// Several levels' files appear together or not at all: each is written beside its final name
// under a name of this run's own, and all are renamed once every level is written.
class StagedOutputs {
public:
    StagedOutputs() : prefix_(".ptet-extract-" + std::to_string(::getpid()) + "-") {}
    ~StagedOutputs() {
        for (const auto& f : files_) std::remove(f.first.c_str());
    }
    std::string staged_path(const std::string& final_path) const {
        const std::size_t slash = final_path.find_last_of('/');
        const std::size_t name = slash == std::string::npos ? 0 : slash + 1;
        return final_path.substr(0, name) + prefix_ + final_path.substr(name);
    }
    // A writer's message about a staged file, naming its final name instead.
    std::string final_names_in(std::string message) const {
        for (std::size_t at = message.find(prefix_); at != std::string::npos; at = message.find(prefix_, at)) message.erase(at, prefix_.size());
        return message;
    }
    void written(const WriteResult& result) {
        for (const std::string& staged : result.files) {
            files_.emplace_back(staged, final_path(staged));
            removed_on_signal_.push_back(std::make_unique<RemovedOnSignal>(staged));
        }
        for (const std::string& staged : result.obsolete) obsolete_.push_back(final_path(staged));
    }
    // Renames every file to its final name, then removes the obsolete companions of the final
    // names (a warning each, in `warnings`).
    void commit_all(std::vector<std::string>& warnings) {
        while (!files_.empty()) {
            const auto& f = files_.front();
            if (std::rename(f.first.c_str(), f.second.c_str()) != 0) throw Error(f.second + ": cannot rename the finished file to this name");
            files_.erase(files_.begin());
        }
        remove_obsolete(obsolete_, warnings);
    }

private:
    std::string final_path(const std::string& staged) const {
        const std::size_t at = staged.rfind(prefix_);
        if (at == std::string::npos) throw Error(staged + ": a file outside the staged outputs");
        return staged.substr(0, at) + staged.substr(at + prefix_.size());
    }

    std::string prefix_;
    std::vector<std::pair<std::string, std::string>> files_;  // staged, final
    std::vector<std::unique_ptr<RemovedOnSignal>> removed_on_signal_;  // the staged files until renamed
    std::vector<std::string> obsolete_;                       // final names
};

std::string summary_line(const std::string& path, const Archive& archive, std::size_t level, const TetMesh& mesh) {
    std::ostringstream line;
    line << path << ": level " << level << " of " << archive.finest_level() << ", " << mesh.points.size() << " vertices, "
         << mesh.tets.size() << " tets" << (level == archive.finest_level() ? " (the input, in its own order)" : "");
    return line.str();
}

int run_extract(const ExtractArgs& args) {
    const std::size_t values = args.level.size() + args.tets.size() + args.ratio.size() + args.max_field_error.size();
    const bool slot = args.output.find(kLevelSlot) != std::string::npos;
    if (values > 1 && !slot) {
        std::cerr << "ptet extract: several levels need " << kLevelSlot << " in -o where the level number goes (e.g. -o lod-"
                  << kLevelSlot << ".vtu)\n";
        return kExitUsage;
    }
    format_for_path(args.output);  // an unknown extension fails before the work
    const Archive archive = open_archive(args.archive);
    const std::vector<std::size_t> levels = chosen_levels(archive, args);

    // What the output format could not hold (OFF: cell fields), said once.
    std::vector<std::string> warnings;
    const auto warn = [&](const WriteResult& written) {
        for (const std::string& w : written.warnings) {
            if (std::find(warnings.begin(), warnings.end(), w) == warnings.end()) {
                warnings.push_back(w);
                std::cerr << "ptet extract: warning: " << w << "\n";
            }
        }
    };
    if (levels.size() == 1) {
        const std::string path = output_for_level(args.output, levels[0]);
        const TetMesh mesh = archive.extract(levels[0]);
        warn(write_mesh(path, mesh));
        if (!args.quiet) std::cout << summary_line(path, archive, levels[0], mesh) << "\n";
        return kExitOk;
    }
    StagedOutputs staged;
    std::vector<std::string> lines;
    archive.extract_levels(levels, [&](std::size_t level, TetMesh mesh) {
        const std::string path = output_for_level(args.output, level);
        WriteResult written;
        try {
            written = write_mesh(staged.staged_path(path), mesh);
        } catch (const Error& e) {
            throw Error(staged.final_names_in(e.what()));
        }
        staged.written(written);
        warn(written);
        lines.push_back(summary_line(path, archive, level, mesh));
    });
    WriteResult removed;
    staged.commit_all(removed.warnings);
    warn(removed);
    if (!args.quiet) {
        for (const std::string& line : lines) std::cout << line << "\n";
    }
    return kExitOk;
}

}  // namespace

Subcommand add_extract_command(CLI::App& app) {
    auto args = std::make_shared<ExtractArgs>();
    CLI::App* sub = app.add_subcommand("extract", "Write levels of a progressive archive as mesh files");
    sub->add_option("ARCHIVE", args->archive, "archive (.ptet.h5)")->required();
    sub->add_option("-o,--output", args->output,
                    "mesh file to write (.vtu, .vtk, .msh, .mesh/.meshb, .node/.ele, .off); {} in it is replaced by the level number, "
                    "which several levels need")
        ->required();
    CLI::Option_group* which = sub->add_option_group("level", "which levels (one option; each takes a comma-separated list)");
    which->add_option("--level", args->level, "level number: 0 is the base mesh, the last one the input")
        ->delimiter(',')
        ->check(non_negative());
    which->add_option("--tets", args->tets, "the smallest level with at least N tets")->delimiter(',')->check(non_negative());
    which->add_option("--ratio", args->ratio, "the level nearest R times the input's tets; 1 gives the input exactly")
        ->delimiter(',')
        ->check(fraction_above_0());
    which->add_option("--max-field-error", args->max_field_error,
                      "the coarsest level whose collapse error bound is at most E for every point field "
                      "(normalised by the field's range)")
        ->delimiter(',')
        ->check(non_negative());
    which->require_option(1);
    sub->add_flag("-q,--quiet", args->quiet, "print nothing on success");
    return {sub, [args] { return run_extract(*args); }};
}

}  // namespace ptet::tools
