// The `ptet` command line: info, convert, check, formats; exit codes 0 / 1 / 2; --help.
#include "converters/converters.h"
#include "tests/support/test_support.h"

#include <catch2/catch.hpp>

#include <csignal>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace ptet;
using ptet::test::run_ptet;
using ptet::test::ScratchDir;

TEST_CASE("ptet info summarizes a mesh", "[cli][info]") {
    const auto r = run_ptet({"info", test::data_path("cylinder.vtu")});
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("vertices: 465\n") != std::string::npos);
    CHECK(r.out.find("tets: 1522\n") != std::string::npos);
    CHECK(r.out.find("bounding box: [") != std::string::npos);
    CHECK(r.out.find("boundary: ") != std::string::npos);
    CHECK(r.out.find("velocity (3 components): [") != std::string::npos);
    CHECK(r.out.find("vel_norm (1 component): [0, ") != std::string::npos);
    CHECK(r.out.find("cell fields: none") != std::string::npos);
}

TEST_CASE("ptet info names the regions simplify keeps apart", "[cli][info][regions]") {
    // Counted by meshio too: 100 tets in each box, 14 faces between them; its field_data has
    // the same names ({"solid": [7, 3], "fluid": [9, 3]}).
    const auto r = run_ptet({"info", test::data_path("gmsh/two_regions.msh")});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("regions (gmsh:physical): 2, 7 \"solid\": 100 tets, 9 \"fluid\": 100 tets; 14 faces between two\n") != std::string::npos);
    CHECK(r.out.find("gmsh:physical (1 component): [7, 9]; names: 7 \"solid\", 9 \"fluid\"\n") != std::string::npos);
    const auto j = run_ptet({"info", test::data_path("gmsh/two_regions.msh"), "--json"});
    CHECK(j.out.find("\"regions\": {\"field\": \"gmsh:physical\", \"tets\": {\"7\": 100, \"9\": 100}, \"names\": {\"7\": \"solid\", \"9\": "
                     "\"fluid\"}, \"interface_faces\": 14}, \"tagged_triangles\": {\"count\": 0, ") != std::string::npos);
    CHECK(j.out.find("\"labels\": {\"7\": \"solid\", \"9\": \"fluid\"}") != std::string::npos);
    const auto none = run_ptet({"info", test::data_path("cylinder.vtu"), "--json"});
    CHECK(none.out.find("\"regions\": null, \"tagged_triangles\": {\"count\": 0, \"tags\": {}, \"names\": {}, \"inside\": 0, \"cutting\": 0, \"baffles\": 0, \"no_face\": 0}}") !=
          std::string::npos);
    CHECK(run_ptet({"info", test::data_path("cylinder.vtu")}).out.find("regions") == std::string::npos);
}

TEST_CASE("ptet info counts the tagged triangles inside the domain, which simplify keeps as interfaces or baffles", "[cli][info][triangles]") {
    const std::string baffle = test::data_path("gmsh/baffle.msh");
    const auto r = run_ptet({"info", baffle});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.find("tagged triangles: 1522, tag 11 \"walls\": 1456, tag 12 \"baffle\": 66; 66 inside the domain, 66 of them baffles\n") !=
          std::string::npos);
    CHECK(run_ptet({"info", baffle, "--json"}).out.find("\"inside\": 66, \"cutting\": 0, \"baffles\": 66, \"no_face\": 0}") != std::string::npos);
    const std::string shell_mesh = test::data_path("gmsh/inner_shell.msh");
    CHECK(run_ptet({"info", shell_mesh}).out.find("; 264 inside the domain, 264 of them cutting it into pieces\n") != std::string::npos);
    CHECK(run_ptet({"info", shell_mesh, "--json"}).out.find("\"inside\": 264, \"cutting\": 264, \"baffles\": 0, \"no_face\": 0}") !=
          std::string::npos);
    test::ScratchDir dir("cli-baffle");
    const auto s = run_ptet({"simplify", baffle, "--ratio", "0.2", "-o", dir.file("level.msh")});
    REQUIRE(s.exit_code == 0);
    CHECK(s.err.find(", the 66 of those inside the domain that cut nothing off kept as baffles\n") != std::string::npos);
    const auto n = run_ptet({"simplify", baffle, "--ratio", "0.2", "--patches", "none", "-o", dir.file("free.msh")});
    REQUIRE(n.exit_code == 0);
    CHECK(n.err.find("baffles") == std::string::npos);
    // A tagged surface that cuts the domain in two is kept as an interface instead.
    const auto shell = run_ptet({"simplify", test::data_path("gmsh/inner_shell.msh"), "--ratio", "0.2", "-o", dir.file("shell.msh")});
    REQUIRE(shell.exit_code == 0);
    CHECK(shell.err.find(", the 264 of those inside the domain that cut it into pieces kept as interfaces\n") != std::string::npos);
    CHECK(shell.err.find("baffles") == std::string::npos);
    // A triangle that is no face of a tet is counted apart.
    TetMesh mesh = test::cube_of_tets(2);
    mesh.triangles.corners = {{0, 1, 26}};
    mesh.triangles.tags = {3};
    write_mesh(dir.file("stray.msh"), mesh);
    CHECK(run_ptet({"info", dir.file("stray.msh")}).out.find("tagged triangles: 1, tag 3: 1; 1 no face of a tet\n") != std::string::npos);
}

TEST_CASE("ptet info --json", "[cli][info]") {
    const auto r = run_ptet({"info", test::data_path("post.vtu"), "--json"});
    REQUIRE(r.exit_code == 0);
    CHECK(r.out.front() == '{');
    CHECK(r.out.find("\"vertices\": 2288") != std::string::npos);
    CHECK(r.out.find("\"tets\": 8750") != std::string::npos);
    CHECK(r.out.find("\"point_fields\": [{\"name\": \"Pressure\", \"components\": 1, \"ranges\": [[") != std::string::npos);
    CHECK(r.out.find("\"boundary\": {\"faces\": ") != std::string::npos);
    CHECK(r.out.find("\"cell_fields\": []") != std::string::npos);
}

TEST_CASE("ptet info on a bad file exits 1 with the message", "[cli][info]") {
    ScratchDir dir("info-bad");
    test::write_text(dir.file("m.off"), "4 1\n0 0 0\n# " + std::string(100, '-') + "\n");
    const auto r = run_ptet({"info", dir.file("m.off")});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("m.off: line 4: expected vertex 1 of 4") != std::string::npos);
}

TEST_CASE("ptet convert writes all three TetGen files for .ele and .node", "[cli][convert]") {
    ScratchDir dir("convert");
    REQUIRE(run_ptet({"convert", test::data_path("cube.vtu"), dir.file("a.ele")}).exit_code == 0);
    REQUIRE(run_ptet({"convert", dir.file("a.node"), dir.file("b.node")}).exit_code == 0);
    CHECK(dir.files() == std::vector<std::string>{"a.ele", "a.face", "a.node", "b.ele", "b.face", "b.node"});
    CHECK(test::read_text(dir.file("a.ele")) == test::read_text(dir.file("b.ele")));
}

TEST_CASE("ptet convert notes skipped cells and warns about dropped fields", "[cli][convert]") {
    ScratchDir dir("convert-warn");
    const auto r = run_ptet({"convert", test::data_path("cube.vtu"), dir.file("c.off")});
    REQUIRE(r.exit_code == 0);
    CHECK(r.err.find("note: ") != std::string::npos);
    CHECK(r.err.find("300 vtkTriangle") != std::string::npos);
    const auto w = run_ptet({"convert", test::data_path("cylinder.vtu"), dir.file("d.off")});
    REQUIRE(w.exit_code == 0);
    CHECK(w.err.find("warning: 1 point field(s) not written") != std::string::npos);
    const auto all = run_ptet({"convert", test::data_path("cylinder.vtu"), dir.file("e.off"), "--all-fields"});
    REQUIRE(all.exit_code == 0);
    CHECK(all.err.empty());
    CHECK(first_difference(read_mesh(test::data_path("cylinder.vtu")), read_mesh(dir.file("e.off"))) == "");
    const auto one = run_ptet({"convert", test::data_path("cylinder.vtu"), dir.file("f.off"), "--field", "vel_norm"});
    REQUIRE(one.exit_code == 0);
    CHECK(read_mesh(dir.file("f.off")).point_fields.at(0).name == "vel_norm");
}

TEST_CASE("ptet convert --surface needs an OFF output", "[cli][convert]") {
    ScratchDir dir("convert-surface");
    const auto r = run_ptet({"convert", test::data_path("cube.vtu"), dir.file("s.vtu"), "--surface"});
    CHECK(r.exit_code == 1);
    CHECK(r.err.find("s.vtu: expected an .off output for --surface, found vtu") != std::string::npos);
    CHECK(dir.files().empty());
    CHECK(run_ptet({"convert", test::data_path("cube.vtu"), dir.file("s.off"), "--surface"}).exit_code == 0);
}

TEST_CASE("ptet check reports a valid mesh", "[cli][check]") {
    const auto r = run_ptet({"check", test::data_path("torus.vtu")});
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("valid\n") != std::string::npos);
}

TEST_CASE("ptet check exits 1 on an invalid mesh and lists the problems", "[cli][check]") {
    ScratchDir dir("check");
    // Tet 1 is inverted, vertex 5 is unused.
    test::write_text(dir.file("m.off"), "6 2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 0 -1\n9 9 9\n0 1 2 3\n0 1 2 4\n");
    const auto r = run_ptet({"check", dir.file("m.off")});
    CHECK(r.exit_code == 1);
    CHECK(r.out.find("tets with volume <= 0: 1 (e.g. 1)") != std::string::npos);
    CHECK(r.out.find("vertices no tet uses: 1 (e.g. 5)") != std::string::npos);
    CHECK(r.out.find("invalid") != std::string::npos);
    CHECK(r.err.find("m.off: invalid mesh") != std::string::npos);
}

TEST_CASE("ptet formats lists the table", "[cli][formats]") {
    const auto r = run_ptet({"formats"});
    CHECK(r.exit_code == 0);
    CHECK(r.out.find("vtu\t.vtu") != std::string::npos);
    CHECK(r.out.find("tetgen\t.node .ele") != std::string::npos);
    CHECK(r.out.find("off\t.off") != std::string::npos);
    CHECK(r.out.find("vtk\t.vtk") != std::string::npos);
    CHECK(r.out.find("gmsh\t.msh") != std::string::npos);
}

TEST_CASE("--help for each command", "[cli]") {
    for (const char* command : {"info", "convert", "check", "formats"}) {
        INFO(command);
        const auto r = run_ptet({command, "--help"});
        CHECK(r.exit_code == 0);
        CHECK(r.out.find(command) != std::string::npos);
    }
}

TEST_CASE("wrong usage exits 2", "[cli]") {
    CHECK(run_ptet({"convert", "only-one.vtu"}).exit_code == 2);
    CHECK(run_ptet({"info"}).exit_code == 2);
    CHECK(run_ptet({"convert", "a.vtu", "b.vtu", "--no-such-flag"}).exit_code == 2);
    CHECK(run_ptet({}).exit_code == 2);
}

TEST_CASE("a run terminated while it writes leaves no file behind", "[cli]") {
    // SIGTERM as soon as the output's temporary file appears: the handler removes it, and the
    // process still ends by the signal.
    test::ScratchDir in("cli-signal-in"), out("cli-signal-out");
    const std::string input = in.file("big.vtu");
    write_mesh(input, test::cube_of_tets(40));  // 384,000 tets: a .msh of some 20 MB to write
    for (const int signal_number : {SIGTERM, SIGHUP}) {
        INFO("signal " << signal_number);
        // A signal this process ignores (SIGHUP under nohup) stays ignored in ptet, as it should.
        struct sigaction inherited {};
        if (::sigaction(signal_number, nullptr, &inherited) == 0 && inherited.sa_handler == SIG_IGN) continue;
        const pid_t pid = ::fork();
        REQUIRE(pid >= 0);
        if (pid == 0) {
            const int null = ::open("/dev/null", O_WRONLY);
            ::dup2(null, 1);
            ::dup2(null, 2);
            ::execl(PTET_EXECUTABLE, PTET_EXECUTABLE, "convert", input.c_str(), out.file("big.msh").c_str(), static_cast<char*>(nullptr));
            ::_exit(127);
        }
        bool seen = false;
        for (int i = 0; i < 20000 && !seen; ++i) {
            for (const auto& name : out.files()) seen = seen || name.find(".tmp-") != std::string::npos;
            if (!seen) ::usleep(500);
        }
        CHECK(seen);
        ::kill(pid, signal_number);
        int status = 0;
        ::waitpid(pid, &status, 0);
        CHECK(WIFSIGNALED(status));
        CHECK((WIFSIGNALED(status) && WTERMSIG(status) == signal_number));
        CHECK(out.files().empty());
    }
}

TEST_CASE("ptet simplify of a file without tetrahedra exits 1 and writes nothing", "[cli]") {
    test::ScratchDir dir("cli-no-tets");
    TetMesh points_only;
    points_only.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    write_mesh(dir.file("surface.vtu"), points_only);
    for (const std::string out : {"out.ptet.h5", "out.vtu"}) {
        const auto r = run_ptet({"simplify", dir.file("surface.vtu"), "--ratio", "0.5", "-o", dir.file(out)});
        CHECK(r.exit_code == 1);
        CHECK(r.err.find(dir.file("surface.vtu") + ": expected tetrahedra, found none") != std::string::npos);
    }
    CHECK(dir.files() == std::vector<std::string>{"surface.vtu"});
}
