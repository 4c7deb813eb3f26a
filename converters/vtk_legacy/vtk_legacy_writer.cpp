// Legacy VTK writer: version 4.2 (the cell list as counts and ids, which every reader of the
// format takes, VTK's since 1998 and ParaView's), binary, float64 points and arrays, each field
// a FIELD array so that any component count and name survive, names percent-encoded as VTK
// encodes them. Bit-exact: reading the file back gives the same mesh.
#include "converters/vtk_legacy/vtk_legacy.h"

#include "common/atomic_file.h"
#include "common/error.h"
#include "converters/text_io.h"

#include <cstdint>
#include <cstring>
#include <limits>

namespace ptet::vtk_legacy {

namespace {

// Space, '%', control bytes and non-ASCII bytes as %XX: a name is one token of the format.
std::string percent_encoded(const std::string& name) {
    static const char* const hex = "0123456789ABCDEF";
    std::string out;
    for (const char ch : name) {
        const auto c = static_cast<unsigned char>(ch);
        if (c <= ' ' || c == '%' || c >= 0x7f) {
            out += '%';
            out += hex[c >> 4];
            out += hex[c & 15];
        } else {
            out += ch;
        }
    }
    return out;
}

template <class T>
void append_big_endian(std::string& out, T value) {
    static_assert(sizeof(T) == 4 || sizeof(T) == 8, "4- or 8-byte values");
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof(T));
    for (int b = static_cast<int>(sizeof(T)) - 1; b >= 0; --b) out += static_cast<char>((bits >> (8 * b)) & 0xff);
}

void append_fields(text_io::TextWriter& w, const char* section, std::size_t tuples, const std::vector<Field>& fields) {
    if (fields.empty()) return;
    std::string& out = w.buffer();
    out += std::string(section) + " " + std::to_string(tuples) + "\nFIELD FieldData " + std::to_string(fields.size()) + "\n";
    for (const Field& f : fields) {
        out += percent_encoded(f.name) + " " + std::to_string(f.components) + " " + std::to_string(tuples) + " double\n";
        for (const double x : f.values) {
            append_big_endian(out, x);
            w.maybe_flush();
        }
        out += "\n";
    }
}

}  // namespace

WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions&) {
    if (mesh.points.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
        fail(path, "POINTS", "expected at most 2^31 - 1 points for a version 4.2 cell list, found " + std::to_string(mesh.points.size()));
    }
    AtomicFile file(path);
    {
        text_io::TextWriter w(file.temp_path(), path);
        std::string& out = w.buffer();
        out += "# vtk DataFile Version 4.2\nptet\nBINARY\nDATASET UNSTRUCTURED_GRID\n";
        out += "POINTS " + std::to_string(mesh.points.size()) + " double\n";
        for (const auto& p : mesh.points) {
            for (const double x : p) append_big_endian(out, x);
            w.maybe_flush();
        }
        const std::size_t t = mesh.tets.size();
        out += "\nCELLS " + std::to_string(t) + " " + std::to_string(5 * t) + "\n";
        for (const Tet& tet : mesh.tets) {
            append_big_endian(out, std::int32_t{4});
            for (const VertexId x : tet) append_big_endian(out, static_cast<std::int32_t>(x));
            w.maybe_flush();
        }
        out += "\nCELL_TYPES " + std::to_string(t) + "\n";
        for (std::size_t i = 0; i < t; ++i) {
            append_big_endian(out, std::int32_t{10});  // VTK_TETRA
            w.maybe_flush();
        }
        out += "\n";
        append_fields(w, "POINT_DATA", mesh.points.size(), mesh.point_fields);
        append_fields(w, "CELL_DATA", t, mesh.cell_fields);
        w.close();
    }
    file.commit();
    return {{path}, {}, {}};
}

}  // namespace ptet::vtk_legacy
