// The `ptet` command line: one subcommand per file in this folder, listed here.
#include "common/error.h"
#include "tools/command.h"

#include <iostream>

int main(int argc, char** argv) {
    using namespace ptet::tools;
    CLI::App app{"ptet: progressive tetrahedral meshes (Staadt & Gross, IEEE Vis 1998)", "ptet"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "ptet 0.1.0");

    Subcommands commands;
    commands.push_back(add_info_command(app));
    commands.push_back(add_convert_command(app));
    commands.push_back(add_check_command(app));
    commands.push_back(add_formats_command(app));
    commands.push_back(add_stats_command(app));
    commands.push_back(add_extract_command(app));
    commands.push_back(add_verify_command(app));
    commands.push_back(add_simplify_command(app));

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);  // prints help, version or the usage error
        return code == 0 ? kExitOk : kExitUsage;
    }
    for (const auto& command : commands) {
        if (!command.app->parsed()) continue;
        try {
            return command.run();
        } catch (const ptet::Error& e) {
            std::cerr << "ptet " << command.app->get_name() << ": " << e.what() << "\n";
            return kExitBadInput;
        } catch (const std::bad_alloc&) {
            std::cerr << "ptet " << command.app->get_name() << ": out of memory\n";
            return kExitBadInput;
        } catch (const std::exception& e) {
            // A broken invariant of ptet's own: said, not a crash (no output file is left either).
            std::cerr << "ptet " << command.app->get_name() << ": internal error: " << e.what() << "\n";
            return kExitBadInput;
        }
    }
    return kExitUsage;
}
