#include "converters/vtk_cells.h"

#include "common/error.h"

#include <vtkCellType.h>
#include <vtkCellTypes.h>

namespace ptet::vtk_cells {

std::string type_name(int type) {
    const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
    return name && *name ? name : "unknown";
}

bool lower_dimensional(int type) {
    switch (type) {
        case VTK_EMPTY_CELL: case VTK_VERTEX: case VTK_POLY_VERTEX: case VTK_LINE: case VTK_POLY_LINE:
        case VTK_TRIANGLE: case VTK_TRIANGLE_STRIP: case VTK_POLYGON: case VTK_PIXEL: case VTK_QUAD:
        case VTK_QUADRATIC_EDGE: case VTK_QUADRATIC_TRIANGLE: case VTK_QUADRATIC_QUAD:
        case VTK_QUADRATIC_POLYGON: case VTK_BIQUADRATIC_QUAD: case VTK_BIQUADRATIC_TRIANGLE:
        case VTK_QUADRATIC_LINEAR_QUAD: case VTK_CUBIC_LINE: case VTK_LAGRANGE_CURVE:
        case VTK_LAGRANGE_TRIANGLE: case VTK_LAGRANGE_QUADRILATERAL: case VTK_BEZIER_CURVE:
        case VTK_BEZIER_TRIANGLE: case VTK_BEZIER_QUADRILATERAL:
            return true;
        default:
            return false;
    }
}

bool kept(int type, const ReadOptions& options) {
    return type == VTK_TETRA || (type == VTK_QUADRATIC_TETRA && options.linearize);
}

int point_ids(int type) { return type == VTK_TETRA ? 4 : 10; }

void TypeCounts::add(int type, const ReadOptions& options) {
    if (kept(type, options)) return;
    ++(lower_dimensional(type) ? skipped : refused)[type];
}

void TypeCounts::report(const std::string& path, const std::string& place, const ReadOptions& options) const {
    if (!refused.empty()) {
        std::string found;
        for (const auto& [type, count] : refused) {
            found += (found.empty() ? "" : ", ") + std::to_string(count) + " cells of VTK type " + std::to_string(type) +
                     " (" + type_name(type) + ")";
        }
        const bool quadratic = refused.count(VTK_QUADRATIC_TETRA) > 0;
        fail(path, place,
             "expected only linear tetrahedra (VTK type 10), found " + found +
                 (quadratic ? "; --linearize keeps the corners of quadratic tetrahedra" : ""));
    }
    if (!skipped.empty() && options.notes) {
        std::string what;
        for (const auto& [type, count] : skipped) {
            what += (what.empty() ? "" : ", ") + std::to_string(count) + " " + type_name(type);
        }
        options.notes->push_back(path + ": skipped the lower-dimensional cells (" + what + ")");
    }
}

}  // namespace ptet::vtk_cells
