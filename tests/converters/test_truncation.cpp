// Every truncated prefix of a valid file either reads (a shorter file can still be valid) or
// fails with ptet::Error -- never a crash, a hang or another exception. Run under the
// sanitizer build, this is the cheap cousin of a fuzzer for each reader.
#include "converters/converters.h"
#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include "common/error.h"

using namespace ptet;
using ptet::test::ScratchDir;

namespace {

// Cuts `path` at every `step`-th byte and reads each prefix (under the same name).
void read_every_prefix(const ScratchDir& dir, const std::string& name, std::size_t step,
                       const std::string& partner = "") {
    const std::string whole = test::read_text(dir.file(name));
    std::size_t refused = 0;
    for (std::size_t cut = 0; cut < whole.size(); cut += step) {
        test::write_text(dir.file(name), whole.substr(0, cut));
        try {
            read_mesh(dir.file(partner.empty() ? name : partner));
        } catch (const Error& e) {
            ++refused;
            INFO("cut at " << cut << ": " << e.what());
            CHECK(std::string(e.what()).find(name) != std::string::npos);
        }
    }
    CHECK(refused > 0);
    test::write_text(dir.file(name), whole);
}

}  // namespace

TEST_CASE("truncated .node files are refused cleanly", "[converters][truncation]") {
    ScratchDir dir("truncation");
    write_mesh(dir.file("m.node"), test::mesh_with_all_kinds_of_fields(1));
    read_every_prefix(dir, "m.node", 2);
}

TEST_CASE("truncated .ele files are refused cleanly", "[converters][truncation]") {
    ScratchDir dir("truncation");
    write_mesh(dir.file("m.node"), test::mesh_with_all_kinds_of_fields(1));
    read_every_prefix(dir, "m.ele", 2);
}

TEST_CASE("truncated OFF files are refused cleanly", "[converters][truncation]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(1);
    ScratchDir dir("truncation");
    WriteOptions all;
    all.all_fields = true;
    write_mesh(dir.file("m.off"), mesh, all);
    read_every_prefix(dir, "m.off", 2);
}

TEST_CASE("truncated VTU files are refused cleanly", "[converters][truncation][vtu]") {
    const TetMesh mesh = test::mesh_with_all_kinds_of_fields(1);
    ScratchDir dir("truncation-vtu");
    write_mesh(dir.file("m.vtu"), mesh);
    read_every_prefix(dir, "m.vtu", 41);
}
