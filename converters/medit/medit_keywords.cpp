#include "converters/medit/medit_keywords.h"

#include <cstring>
#include <iterator>

namespace ptet::medit {

namespace {

// {code, name, ints, reals, cell dimension, solution}: one entry's layout in 3D.
constexpr KeywordInfo kKeywords[] = {
    {kVertices, "Vertices", 1, 3, -1, false},
    {kEdges, "Edges", 3, 0, 1, false},
    {kTriangles, "Triangles", 4, 0, 2, false},
    {kQuadrilaterals, "Quadrilaterals", 5, 0, 2, false},
    {kTetrahedra, "Tetrahedra", 5, 0, 3, false},
    {kPrisms, "Prisms", 7, 0, 3, false},
    {kHexahedra, "Hexahedra", 9, 0, 3, false},
    {13, "Corners", 1, 0, -1, false},
    {14, "Ridges", 1, 0, -1, false},
    {15, "RequiredVertices", 1, 0, -1, false},
    {16, "RequiredEdges", 1, 0, -1, false},
    {17, "RequiredTriangles", 1, 0, -1, false},
    {18, "RequiredQuadrilaterals", 1, 0, -1, false},
    {19, "TangentAtEdgeVertices", 3, 0, -1, false},
    {20, "NormalAtVertices", 2, 0, -1, false},
    {21, "NormalAtTriangleVertices", 3, 0, -1, false},
    {22, "NormalAtQuadrilateralVertices", 4, 0, -1, false},
    {24, "TrianglesP2", 7, 0, 2, false},
    {25, "EdgesP2", 4, 0, 1, false},
    {26, "SolAtPyramids", 0, 0, -1, true},
    {27, "QuadrilateralsQ2", 10, 0, 2, false},
    {kTetrahedraP2, "TetrahedraP2", 11, 0, 3, false},
    {kHexahedraQ2, "HexahedraQ2", 28, 0, 3, false},
    {kPyramids, "Pyramids", 6, 0, 3, false},
    {59, "Tangents", 0, 3, -1, false},
    {60, "Normals", 0, 3, -1, false},
    {61, "TangentAtVertices", 2, 0, -1, false},
    {kSolAtVertices, "SolAtVertices", 0, 0, -1, true},
    {63, "SolAtEdges", 0, 0, -1, true},
    {64, "SolAtTriangles", 0, 0, -1, true},
    {65, "SolAtQuadrilaterals", 0, 0, -1, true},
    {kSolAtTetrahedra, "SolAtTetrahedra", 0, 0, -1, true},
    {67, "SolAtPrisms", 0, 0, -1, true},
    {68, "SolAtHexahedra", 0, 0, -1, true},
    {kComments, "Comments", 0, 0, -1, false},
};

}  // namespace

const KeywordInfo* keyword_by_code(int code) {
    for (const auto& k : kKeywords) {
        if (k.code == code) return &k;
    }
    return nullptr;
}

const KeywordInfo* keyword_by_name(const char* name, std::size_t length) {
    for (const auto& k : kKeywords) {
        if (std::strlen(k.name) == length && std::memcmp(k.name, name, length) == 0) return &k;
    }
    return nullptr;
}

}  // namespace ptet::medit
