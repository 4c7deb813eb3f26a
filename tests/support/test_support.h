#pragma once
// Shared helpers of the test suite: fixtures, scratch folders, running the `ptet` binary.
#include "mesh/tet_mesh.h"

#include <string>
#include <vector>

namespace ptet::test {

// tests/data/NAME
std::string data_path(const std::string& name);

// A fresh empty folder under the build tree, removed when the object dies.
class ScratchDir {
public:
    explicit ScratchDir(const std::string& label = "scratch");
    ~ScratchDir();
    ScratchDir(const ScratchDir&) = delete;
    ScratchDir& operator=(const ScratchDir&) = delete;
    const std::string& path() const { return path_; }
    std::string file(const std::string& name) const { return path_ + "/" + name; }
    // Names of the files in the folder, sorted.
    std::vector<std::string> files() const;

private:
    std::string path_;
};

struct RunResult {
    int exit_code = -1;
    std::string out;  // stdout
    std::string err;  // stderr
};
// Runs the ptet executable with the given arguments (no shell quoting needed).
RunResult run_ptet(const std::vector<std::string>& args);
// Runs any program found on PATH.
RunResult run_program(const std::string& program, const std::vector<std::string>& args);
bool program_available(const std::string& program);

void write_text(const std::string& path, const std::string& text);
std::string read_text(const std::string& path);

// Small hand-built meshes.
TetMesh single_tet();                 // one positive tet
TetMesh cube_of_tets(int n);          // n^3 cubes, 6 tets each (Kuhn split), positive, with a point field "f"

// The boundary faces of `mesh` as tagged triangles, tagged 1, 2, ..., `tags`, 1, ... in turn.
TaggedTriangles boundary_tagged_in_turn(const TetMesh& mesh, int tags);

// Whether the tagged triangles are the boundary faces of the tets, each once (in any order and
// orientation).
bool triangles_are_the_boundary(const TetMesh& mesh);

}  // namespace ptet::test
