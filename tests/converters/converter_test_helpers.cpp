#include "tests/converters/converter_test_helpers.h"

#include "mesh/topology.h"

#include "common/error.h"
#include "converters/converters.h"

#include <catch2/catch.hpp>

#include <algorithm>

#include <cmath>
#include <cstring>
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
                   const std::string& output, const std::string& named) {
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
    CHECK(r.err.find(named.empty() ? input : named) != std::string::npos);
    for (const auto& e : expected) CHECK(r.err.find(e) != std::string::npos);
    CHECK(dir.files() == inputs);
}

TetMesh read_noting(const std::string& path, std::vector<std::string>& notes) {
    ReadOptions options;
    options.notes = &notes;
    return read_mesh(path, options);
}

void check_same_geometry(const TetMesh& mesh, const TetMesh& reference, double margin) {
    CHECK(mesh.tets == reference.tets);
    REQUIRE(mesh.points.size() == reference.points.size());
    for (std::size_t i = 0; i < mesh.points.size(); ++i) {
        for (int k = 0; k < 3; ++k) CHECK(mesh.points[i][k] == Approx(reference.points[i][k]).margin(margin));
    }
}

bool same_field(const Field& a, const Field& b) {
    return a.name == b.name && a.components == b.components && a.values.size() == b.values.size() &&
           std::memcmp(a.values.data(), b.values.data(), a.values.size() * sizeof(double)) == 0;
}

std::size_t check_truncations(const std::string& whole, const std::string& extension, const TetMesh& mesh,
                              const std::function<bool(std::size_t)>& may_read) {
    ScratchDir dir("truncated");
    const std::string cut = dir.file("cut" + extension);
    std::size_t read = 0;
    for (std::size_t n = 0; n < whole.size(); ++n) {
        write_text(cut, whole.substr(0, n));
        try {
            const TetMesh back = read_mesh(cut);
            ++read;
            INFO("cut after " << n << " of " << whole.size() << " bytes");
            CHECK(may_read(n));
            CHECK(back.points == mesh.points);
            CHECK(back.tets == mesh.tets);
            REQUIRE(back.point_fields.size() <= mesh.point_fields.size());
            REQUIRE(back.cell_fields.size() <= mesh.cell_fields.size());
            for (std::size_t f = 0; f < back.point_fields.size(); ++f) CHECK(same_field(back.point_fields[f], mesh.point_fields[f]));
            for (std::size_t f = 0; f < back.cell_fields.size(); ++f) CHECK(same_field(back.cell_fields[f], mesh.cell_fields[f]));
        } catch (const Error& e) {
            CHECK(std::string(e.what()).find(cut) != std::string::npos);
        }
    }
    return read;
}

}  // namespace ptet::test
