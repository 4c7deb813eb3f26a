// `ptet formats`: the mesh formats of the converter table, with their extensions.
#include "converters/converters.h"
#include "tools/command.h"

#include <iostream>

namespace ptet::tools {

Subcommand add_formats_command(CLI::App& app) {
    CLI::App* sub = app.add_subcommand("formats", "List the mesh formats ptet reads and writes");
    return {sub, [] {
                for (const auto& format : mesh_formats()) {
                    std::string extensions;
                    for (const auto& e : format.extensions) extensions += (extensions.empty() ? "" : " ") + e;
                    std::cout << format.name << "\t" << extensions << "\t" << format.description << "\n";
                }
                return kExitOk;
            }};
}

}  // namespace ptet::tools
