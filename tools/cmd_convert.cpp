// `ptet convert IN OUT [--field NAME] [--all-fields] [--surface] [--linearize]`: reads any
// mesh format and writes any other, chosen by extension.
#include "common/error.h"
#include "converters/converters.h"
#include "tools/command.h"

#include <iostream>
#include <memory>

namespace ptet::tools {

namespace {

struct ConvertArgs {
    std::string input, output;
    ReadOptions read;
    WriteOptions write;
};

int run_convert(const ConvertArgs& args) {
    // Check the output's extension before the (possibly long) read.
    const FormatInfo& out_format = format_for_path(args.output);
    if (args.write.surface && !out_format.surface_output) {
        fail(args.output, "", "expected an .off output for --surface, found " + out_format.name);
    }
    if ((!args.write.field.empty() || args.write.all_fields) && out_format.name != "off") {
        std::cerr << "ptet convert: note: --field / --all-fields only choose OFF columns; " << out_format.name
                  << " keeps every field\n";
    }
    std::vector<std::string> notes;
    ReadOptions read = args.read;
    read.notes = &notes;
    const TetMesh mesh = read_mesh(args.input, read);
    for (const auto& note : notes) std::cerr << "ptet convert: note: " << note << "\n";
    const WriteResult result = write_mesh(args.output, mesh, args.write);
    for (const auto& warning : result.warnings) std::cerr << "ptet convert: warning: " << warning << "\n";
    return kExitOk;
}

}  // namespace

Subcommand add_convert_command(CLI::App& app) {
    auto args = std::make_shared<ConvertArgs>();
    CLI::App* sub = app.add_subcommand("convert", "Convert a mesh between VTU, legacy VTK, Gmsh, Medit, TetGen (.node/.ele) and OFF");
    sub->add_option("IN", args->input, "input mesh (.vtu, .vtk, .msh, .mesh or .meshb, .node or .ele, .off)")->required();
    sub->add_option("OUT", args->output,
                    "output mesh; .node or .ele writes BASE.node, BASE.ele and BASE.face, .mesh (.meshb) the fields to BASE.sol (.solb)")->required();
    sub->add_option("--field", args->write.field, "OFF: the point field written as the scalar column (default: the first)");
    sub->add_flag("--all-fields", args->write.all_fields, "OFF: write every point field as columns (lossless)");
    sub->add_flag("--surface", args->write.surface, "write the boundary as a Geomview surface OFF (outward triangles)");
    sub->add_flag("--linearize", args->read.linearize, "keep the four corners of quadratic tetrahedra");
    return {sub, [args] { return run_convert(*args); }};
}

}  // namespace ptet::tools
