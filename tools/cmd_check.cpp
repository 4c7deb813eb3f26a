// `ptet check FILE`: the validity report (mesh/validity.h); exit code 1 when the mesh is invalid.
#include "common/error.h"
#include "converters/converters.h"
#include "mesh/validity.h"
#include "tools/command.h"

#include <iostream>
#include <memory>

namespace ptet::tools {

namespace {

int run_check(const std::string& path) {
    std::vector<std::string> notes;
    ReadOptions options;
    options.notes = &notes;
    const TetMesh mesh = read_mesh(path, options);
    for (const auto& note : notes) std::cerr << "ptet check: note: " << note << "\n";
    const ValidityReport report = check_validity(mesh);
    std::cout << path << ": " << mesh.points.size() << " vertices, " << mesh.tets.size() << " tets, "
              << report.boundary_faces << " boundary faces\n";
    if (report.boundary_seam_contacts > 0) {
        std::cout << "  note: " << report.boundary_seam_contacts
                  << " pairs of boundary triangles lie on each other across a seam of coincident vertices "
                     "(a zero-thickness interface, not a self-intersection)\n";
    }
    if (report.valid()) {
        std::cout << "valid\n";
        return kExitOk;
    }
    for (const auto& problem : report.problems) {
        std::cout << "  " << problem.what << ": " << problem.count;
        if (!problem.examples.empty()) {
            std::cout << " (e.g.";
            for (std::size_t i = 0; i < problem.examples.size(); ++i) std::cout << (i ? ", " : " ") << problem.examples[i];
            std::cout << ")";
        }
        std::cout << "\n";
    }
    std::cout << "invalid\n";
    std::cerr << "ptet check: " << path << ": invalid mesh: " << report.problems.size() << " kind(s) of problem\n";
    return kExitBadInput;
}

}  // namespace

Subcommand add_check_command(CLI::App& app) {
    auto path = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand("check", "Check a mesh: orientation, duplicates, non-manifold faces, "
                                                "unused vertices, boundary self-intersections, tagged triangles "
                                                "that are no face; exit 1 if invalid");
    sub->add_option("FILE", *path, "mesh file (.vtu, .vtk, .msh, .mesh/.meshb, .node/.ele, .off)")->required();
    return {sub, [path] { return run_check(*path); }};
}

}  // namespace ptet::tools
