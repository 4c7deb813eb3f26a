#pragma once
// Helpers of the converter tests: meshes with every kind of field, and the check that a bad
// input is refused cleanly by `ptet convert`.
#include "converters/converters.h"
#include "mesh/tet_mesh.h"
#include "tests/support/test_support.h"

#include <functional>
#include <string>
#include <vector>

namespace ptet::test {

// cube_of_tets(n) plus a 3-component point field, a point field with awkward values
// (negative zero, denormals, huge, NaN), and a 1- and a 2-component cell field.
TetMesh mesh_with_all_kinds_of_fields(int n);

// Writes `contents` to dir/input (and the optional partner files), runs
// `ptet convert dir/input dir/out.vtu`, and checks: exit code 1, stderr holding the file name
// (`named`, a partner's, if given) and every one of `expected`, and no file left but the inputs.
void check_refused(const std::string& input, const std::string& contents,
                   const std::vector<std::string>& expected,
                   const std::vector<std::pair<std::string, std::string>>& partners = {},
                   const std::string& output = "out.vtu", const std::string& named = "");

// read_mesh with its notes (what the reader read but did not keep) collected in `notes`.
TetMesh read_noting(const std::string& path, std::vector<std::string>& notes);

// The same tets, and points within `margin` of `reference`'s (a file that prints fewer digits).
void check_same_geometry(const TetMesh& mesh, const TetMesh& reference, double margin);

// Name, components and values bit for bit.
bool same_field(const Field& a, const Field& b);

// Every cut of `whole` (each of its prefixes, the whole left out) written as cut.EXTENSION in a
// scratch folder and read. A cut that reads must hold `mesh`'s points and tets and the first of
// its fields of each kind, whole, and `may_read(n)` must allow a cut of n bytes to read; a cut
// refused must be refused with a message naming the file. Returns how many cuts read.
std::size_t check_truncations(const std::string& whole, const std::string& extension, const TetMesh& mesh,
                              const std::function<bool(std::size_t)>& may_read);

}  // namespace ptet::test
