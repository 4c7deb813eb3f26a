#include "tests/converters/converter_test_helpers.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

namespace ptet::test {

TetMesh mesh_with_all_kinds_of_fields(int n) {
    TetMesh m = cube_of_tets(n);
    Field velocity{"velocity", 3, {}};
    Field awkward{"awkward values", 1, {}};
    const double specials[] = {-0.0, 5e-324, 1.7976931348623157e308, 0.1, 1.0 / 3.0, -2.5e-17,
                               std::numeric_limits<double>::quiet_NaN()};
    for (std::size_t i = 0; i < m.points.size(); ++i) {
        const auto& p = m.points[i];
        velocity.values.insert(velocity.values.end(), {std::sin(p[0] * 7.1), p[1] / 3.0, -p[2] * 1e-7});
        awkward.values.push_back(specials[i % 7]);
    }
    m.point_fields.push_back(velocity);
    m.point_fields.push_back(awkward);
    Field material{"material", 1, {}};
    Field stress{"stress:xy", 2, {}};
    for (std::size_t t = 0; t < m.tets.size(); ++t) {
        material.values.push_back(static_cast<double>(t % 3));
        stress.values.insert(stress.values.end(), {t * 0.001, -1.0 / (t + 1.0)});
    }
    m.cell_fields.push_back(material);
    m.cell_fields.push_back(stress);
    return m;
}

void check_refused(const std::string& input, const std::string& contents,
                   const std::vector<std::string>& expected,
                   const std::vector<std::pair<std::string, std::string>>& partners,
                   const std::string& output) {
    ScratchDir dir("bad");
    write_text(dir.file(input), contents);
    std::vector<std::string> inputs{input};
    for (const auto& [name, text] : partners) {
        write_text(dir.file(name), text);
        inputs.push_back(name);
    }
    std::sort(inputs.begin(), inputs.end());
    const RunResult r = run_ptet({"convert", dir.file(input), dir.file(output)});
    INFO("stderr: " << r.err);
    CHECK(r.exit_code == 1);
    CHECK(r.err.find(input) != std::string::npos);
    for (const auto& e : expected) CHECK(r.err.find(e) != std::string::npos);
    CHECK(dir.files() == inputs);
}

}  // namespace ptet::test
