#pragma once
// How subcommands plug into the `ptet` program: each tools/cmd_*.cpp adds its CLI11
// subcommand and the function that runs it. main.cpp lists them in one table.
#include "mesh/tet_mesh.h"

#include <CLI/CLI.hpp>

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace ptet::tools {

// Exit codes of the command line (DESIGN.md): 0 success, 1 bad or invalid input, 2 usage.
constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;

// Option checks that say what they want: CLI11's NonNegativeNumber names its range up to the
// largest double, and its Range lets NaN through.
const CLI::Validator& non_negative();      // a number >= 0
const CLI::Validator& fraction_above_0();  // a number in (0, 1]
CLI::Validator in_range(double lo, double hi);  // a number in [lo, hi]

struct Subcommand {
    CLI::App* app;
    std::function<int()> run;  // returns an exit code; throws ptet::Error for bad input
};
using Subcommands = std::vector<Subcommand>;

// One per subcommand file (tools/cmd_NAME.cpp):
Subcommand add_info_command(CLI::App& app);      // cmd_info.cpp
Subcommand add_convert_command(CLI::App& app);   // cmd_convert.cpp
Subcommand add_check_command(CLI::App& app);     // cmd_check.cpp
Subcommand add_formats_command(CLI::App& app);   // cmd_formats.cpp
Subcommand add_stats_command(CLI::App& app);     // cmd_stats.cpp
Subcommand add_simplify_command(CLI::App& app);  // cmd_simplify.cpp

Subcommand add_extract_command(CLI::App& app);   // cmd_extract.cpp
Subcommand add_verify_command(CLI::App& app);    // cmd_verify.cpp

// The text or JSON summary of a progressive archive (archive_info.cpp), for `ptet info`, and
// whether a path names an archive (.ptet.h5, .h5, .hdf5).
int print_archive_info(const std::string& path, bool json, std::ostream& out);
bool is_archive_file(const std::string& path);
// `ptet info ARCHIVE --plot FILE.svg` (info_plot.cpp): field error and volume change per level.
void write_archive_plot(const std::string& archive_path, const std::string& svg_path);

// The text or JSON summary of a mesh file (cmd_info.cpp); the archive summary sits beside it.
int print_mesh_info(const std::string& path, bool json, std::ostream& out);
// A field's value names as both summaries print them (cmd_info.cpp): `7 "solid", 9 "fluid"`, and
// the JSON object {"7": "solid", "9": "fluid"}.
std::string labels_text(const std::vector<FieldLabel>& labels);
std::string labels_json(const std::vector<FieldLabel>& labels);

}  // namespace ptet::tools
