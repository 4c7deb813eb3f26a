#include "tests/support/test_support.h"

#include "mesh/topology.h"
#include "mesh/unit_cube.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/wait.h>
#include <unistd.h>

namespace ptet::test {

namespace fs = std::filesystem;

std::string data_path(const std::string& name) { return std::string(PTET_TEST_DATA) + "/" + name; }

ScratchDir::ScratchDir(const std::string& label) {
    static std::atomic<int> counter{0};
    path_ = (fs::current_path() / ("scratch-" + label + "-" + std::to_string(::getpid()) + "-" +
                                   std::to_string(counter++)))
                .string();
    fs::remove_all(path_);
    fs::create_directories(path_);
}

ScratchDir::~ScratchDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
}

std::vector<std::string> ScratchDir::files() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(path_)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}


RunResult run_program(const std::string& program, const std::vector<std::string>& args) {
    // stdout and stderr go to temporary files, so that neither pipe can fill up and block.
    ScratchDir capture("capture");
    const std::string out_path = capture.file("out"), err_path = capture.file("err");
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
        FILE* out = std::fopen(out_path.c_str(), "w");
        FILE* err = std::fopen(err_path.c_str(), "w");
        if (!out || !err) ::_exit(127);
        ::dup2(fileno(out), 1);
        ::dup2(fileno(err), 2);
        std::vector<char*> argv;
        argv.push_back(const_cast<char*>(program.c_str()));
        for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        ::execvp(program.c_str(), argv.data());
        ::_exit(127);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    RunResult result;
    result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    result.out = read_text(out_path);
    result.err = read_text(err_path);
    return result;
}

RunResult run_ptet(const std::vector<std::string>& args) { return run_program(PTET_EXECUTABLE, args); }

bool program_available(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (!path) return false;
    std::stringstream dirs(path);
    std::string dir;
    while (std::getline(dirs, dir, ':')) {
        if (!dir.empty() && ::access((dir + "/" + program).c_str(), X_OK) == 0) return true;
    }
    return false;
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
}

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

TetMesh single_tet() {
    TetMesh m;
    m.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    m.tets = {{0, 1, 2, 3}};
    return m;
}

TaggedTriangles boundary_tagged_in_turn(const TetMesh& mesh, int tags) {
    TaggedTriangles t;
    for (const BoundaryFace& f : boundary_faces(mesh.tets)) {
        t.corners.push_back(f.corners);
        t.tags.push_back(1 + static_cast<std::int32_t>(t.tags.size() % static_cast<std::size_t>(tags)));
    }
    return t;
}

TetMesh cube_of_tets(int n) {
    TetMesh m = unit_cube_of_tets(n);
    Field f{"f", 1, {}};
    for (const auto& p : m.points) f.values.push_back(p[0] + 2 * p[1] * p[1] + 3 * p[2]);
    m.point_fields.push_back(f);
    return m;
}

bool triangles_are_the_boundary(const TetMesh& mesh) {
    const auto sorted = [](Triangle t) {
        std::sort(t.begin(), t.end());
        return t;
    };
    std::vector<Triangle> boundary, tagged;
    for (const BoundaryFace& f : boundary_faces(mesh.tets)) boundary.push_back(sorted(f.corners));
    for (const Triangle& t : mesh.triangles.corners) tagged.push_back(sorted(t));
    std::sort(boundary.begin(), boundary.end());
    std::sort(tagged.begin(), tagged.end());
    return !tagged.empty() && tagged == boundary;
}

}  // namespace ptet::test
