#pragma once
// The keywords of the Gamma Mesh Format that ptet's Medit reader and writer know: their codes
// (which binary files store) and what one entry holds, after the keyword table of libMeshb 7.
#include <cstddef>
#include <cstdint>

namespace ptet::medit {

enum Keyword : int {
    kVersionFormatted = 1,
    kDimension = 3,
    kVertices = 4,
    kEdges = 5,
    kTriangles = 6,
    kQuadrilaterals = 7,
    kTetrahedra = 8,
    kPrisms = 9,
    kHexahedra = 10,
    kTetrahedraP2 = 30,
    kHexahedraQ2 = 33,
    kPyramids = 49,
    kEnd = 54,
    kSolAtVertices = 62,
    kSolAtTetrahedra = 66,
    kComments = 81,        // lines of text: 256 bytes each in binary files
    kLastKeyword = 1000,   // binary codes above are refused
};

// How an entry of a keyword's table is laid out: `ints` integers and `reals` reals (`reals_per_dim`
// of them times the dimension), or a solution (a type list in the header, reals after it).
struct KeywordInfo {
    int code = 0;
    const char* name = "";
    int ints = 0;
    int reals = 0;
    int cell_dimension = -1;  // elements: 0 to 3; -1 for anything else
    bool solution = false;
};

// The entry of `code`, or nullptr.
const KeywordInfo* keyword_by_code(int code);
// The entry named `name` (exactly, as libMeshb matches them), or nullptr.
const KeywordInfo* keyword_by_name(const char* name, std::size_t length);

constexpr std::size_t kCommentBytes = 256;  // libMeshb: 64 words of 4 bytes

// Components of a solution type in 3D: 1 scalar, 2 vector, 3 symmetric matrix, 4 matrix; 0 if
// the type is none of these.
inline int solution_components(std::int64_t type) {
    switch (type) {
        case 1: return 1;
        case 2: return 3;
        case 3: return 6;
        case 4: return 9;
        default: return 0;
    }
}

}  // namespace ptet::medit
