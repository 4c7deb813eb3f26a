// `ptet verify ARCHIVE [--against ORIGINAL]`: every checksum, every chunk decoded, every
// checkpoint and the preview against the replay, the level index; with --against the finest
// level against the original mesh. Exit 0 when all hold, 1 with what failed and where.
#include "common/error.h"
#include "converters/converters.h"
#include "format/archive.h"
#include "tools/command.h"

#include <iostream>
#include <memory>

namespace ptet::tools {

namespace {

struct VerifyArgs {
    std::string archive, against;
    bool quiet = false;
};

int run_verify(const VerifyArgs& args) {
    const Archive archive = open_archive(args.archive);
    TetMesh original;
    if (!args.against.empty()) original = read_mesh(args.against);
    const VerifyReport report = archive.verify(args.against.empty() ? nullptr : &original);
    if (!args.quiet) {
        for (const auto& line : report.checked) std::cout << "ok: " << line << "\n";
    }
    for (const auto& line : report.problems) std::cerr << "ptet verify: " << args.archive << ": FAILED: " << line << "\n";
    if (!report.ok()) return kExitBadInput;
    if (!args.quiet) std::cout << args.archive << ": all checks passed\n";
    return kExitOk;
}

}  // namespace

Subcommand add_verify_command(CLI::App& app) {
    auto args = std::make_shared<VerifyArgs>();
    CLI::App* sub = app.add_subcommand("verify", "Check a progressive archive: checksums, chunks, checkpoints, index");
    sub->add_option("ARCHIVE", args->archive, "archive (.ptet.h5)")->required();
    sub->add_option("--against", args->against, "the original mesh: the finest level must equal it");
    sub->add_flag("-q,--quiet", args->quiet, "print only failures");
    return {sub, [args] { return run_verify(*args); }};
}

}  // namespace ptet::tools
