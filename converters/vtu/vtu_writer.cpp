// VTU writer ("VTK File Formats", XML section). It writes the file VTK's
// vtkXMLUnstructuredGridWriter writes with appended raw data, zlib, UInt64 headers and Int64
// ids: points and every point and cell field as Float64 arrays, cells as VTK_TETRA in the
// mesh's order and corner order, each array deflated in 32 KiB blocks behind a header of their
// sizes. The blocks are deflated here by libdeflate on two threads, not one by one through
// VTK's zlib: several times faster (bench figures in converters/FORMATS.md), and any VTK
// reader (ParaView, meshio) reads the file as VTK's own. The names of Gmsh's volume groups go
// in FieldData, where meshio keeps them (group_names.h). Written under a temporary name and
// renamed, so a failure leaves nothing.
#include "converters/vtu/vtu.h"

#include "common/atomic_file.h"
#include "common/deflate_handles.h"
#include "common/error.h"
#include "common/reused_thread.h"
#include "converters/text_io.h"
#include "converters/vtu/group_names.h"

#include <libdeflate.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>

namespace ptet::vtu {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the arrays are copied as they lie in memory, little-endian");
static_assert(sizeof(Vec3) == 3 * sizeof(double), "the points are copied as one array of doubles");

namespace {

constexpr std::size_t kBlockBytes = 32768;  // VTK's block size
constexpr int kVtkTetra = 10;
// libdeflate's level 4: files within 0.1 % of the size VTK's zlib gives them (level 6: 0.5 to 1 %
// smaller, level 1 1 to 2 % larger), deflated at about 130 MB/s a thread here, level 6 at 85.
constexpr int kCompressionLevel = 4;

// One DataArray of the appended section: its XML attributes (all but its offset), its size,
// and how to produce any range of its raw bytes, so that no array is built whole.
struct AppendedArray {
    std::string attributes;
    std::size_t bytes = 0;
    std::function<void(std::size_t begin, std::size_t end, std::uint8_t* out)> fill;
    std::vector<std::vector<std::uint8_t>> blocks;  // deflated, zlib format

    std::size_t block_count() const { return (bytes + kBlockBytes - 1) / kBlockBytes; }
};

std::string xml_escaped(const std::string& text) {
    std::string out;
    for (char c : text) {
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            default:
                // Control bytes as character references: XML would turn a raw tab or newline
                // in an attribute into a space.
                if (static_cast<unsigned char>(c) < 0x20) {
                    out += "&#" + std::to_string(static_cast<int>(c)) + ";";
                } else {
                    out += c;
                }
        }
    }
    return out;
}

// What VTK records of a float array: its range, of the values or, with several components, of
// the tuples' norms. Left out when it is not finite (NaN-only or empty arrays).
std::string range_attributes(const Range& r) {
    if (!std::isfinite(r.min) || !std::isfinite(r.max)) return "";
    std::string out = " RangeMin=\"";
    text_io::append_number(out, r.min);
    out += "\" RangeMax=\"";
    text_io::append_number(out, r.max);
    return out + "\"";
}

AppendedArray float64_array(const std::string& name, int components, const double* values, std::size_t count, const Range& range) {
    AppendedArray a;
    a.attributes = "type=\"Float64\" Name=\"" + xml_escaped(name) + "\" NumberOfComponents=\"" + std::to_string(components) +
                   "\" format=\"appended\"" + range_attributes(range);
    a.bytes = count * sizeof(double);
    const auto* raw = reinterpret_cast<const std::uint8_t*>(values);
    a.fill = [raw](std::size_t begin, std::size_t end, std::uint8_t* out) { std::memcpy(out, raw + begin, end - begin); };
    return a;
}

// Deflates every block of every array: this thread and one other take blocks in turn.
void deflate_blocks(std::vector<AppendedArray>& arrays, const std::string& path) {
    std::vector<std::pair<std::size_t, std::size_t>> jobs;  // array, block
    for (std::size_t a = 0; a < arrays.size(); ++a) {
        arrays[a].blocks.resize(arrays[a].block_count());
        for (std::size_t b = 0; b < arrays[a].block_count(); ++b) jobs.emplace_back(a, b);
    }
    std::atomic<std::size_t> next{0};
    const auto deflate = [&] {
        const DeflateCompressor compressor(libdeflate_alloc_compressor(kCompressionLevel));
        if (!compressor) throw Error(path + ": out of memory for the deflate compressor");
        // Each block is deflated into one buffer of the bound's size, reused, and kept at its own
        // size: a block sized to the bound would be zeroed first and hold thrice its bytes.
        std::vector<std::uint8_t> raw(kBlockBytes);
        std::vector<std::uint8_t> packed(libdeflate_zlib_compress_bound(compressor.get(), kBlockBytes));
        for (std::size_t j = next.fetch_add(1); j < jobs.size(); j = next.fetch_add(1)) {
            AppendedArray& array = arrays[jobs[j].first];
            const std::size_t begin = jobs[j].second * kBlockBytes, end = std::min(array.bytes, begin + kBlockBytes);
            array.fill(begin, end, raw.data());
            const std::size_t size = libdeflate_zlib_compress(compressor.get(), raw.data(), end - begin, packed.data(), packed.size());
            if (size == 0) throw Error(path + ": deflate failed on a block of " + std::to_string(end - begin) + " bytes");
            array.blocks[jobs[j].second].assign(packed.begin(), packed.begin() + static_cast<std::ptrdiff_t>(size));
        }
    };
    run_on_both_threads([&] {
        try {
            deflate();
        } catch (...) {
            next.store(jobs.size());  // the other thread stops after its block
            throw;
        }
    });
}

void append_u64(std::string& out, std::uint64_t v) {
    char bytes[8];
    std::memcpy(bytes, &v, 8);
    out.append(bytes, 8);
}

}  // namespace

WriteResult write(const std::string& path, const TetMesh& mesh, const WriteOptions& options) {
    if (options.surface) fail(path, "", "expected a volume format for --surface, found VTU (use .off)");
    const std::size_t n = mesh.points.size(), T = mesh.tets.size();

    // The arrays in VTK's order: field data, point data, cell data, points, then connectivity,
    // offsets, types.
    WriteResult result{{path}, {}, {}};
    std::vector<AppendedArray> arrays;
    const std::vector<GroupNameArray> group_names = group_name_arrays(mesh, result.warnings);
    for (const GroupNameArray& g : group_names) {
        AppendedArray a;
        a.attributes = "type=\"Int64\" Name=\"" + xml_escaped(g.name) + "\" NumberOfTuples=\"2\" format=\"appended\"" +
                       range_attributes(Range{static_cast<double>(std::min(g.values[0], g.values[1])),
                                              static_cast<double>(std::max(g.values[0], g.values[1]))});
        a.bytes = sizeof g.values;
        const auto* raw = reinterpret_cast<const std::uint8_t*>(g.values.data());
        a.fill = [raw](std::size_t begin, std::size_t end, std::uint8_t* out) { std::memcpy(out, raw + begin, end - begin); };
        arrays.push_back(std::move(a));
    }
    const std::size_t field_arrays = arrays.size();
    for (const Field& f : mesh.point_fields) {
        arrays.push_back(float64_array(f.name, f.components, f.values.data(), f.values.size(), field_range(f, f.components == 1 ? 0 : -1)));
    }
    const std::size_t point_arrays = arrays.size();
    for (const Field& f : mesh.cell_fields) {
        arrays.push_back(float64_array(f.name, f.components, f.values.data(), f.values.size(), field_range(f, f.components == 1 ? 0 : -1)));
    }
    {
        Range r{0, 0};
        if (n > 0) {
            r = Range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
            for (const Vec3& p : mesh.points) {
                const double norm = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
                r.min = std::min(r.min, norm);
                r.max = std::max(r.max, norm);
            }
        }
        arrays.push_back(float64_array("Points", 3, n ? mesh.points[0].data() : nullptr, 3 * n, r));
    }
    AppendedArray connectivity;
    connectivity.attributes = "type=\"Int64\" Name=\"connectivity\" format=\"appended\"";
    connectivity.bytes = 4 * T * sizeof(std::int64_t);
    connectivity.fill = [&](std::size_t begin, std::size_t end, std::uint8_t* out) {
        for (std::size_t k = begin / 8; k < end / 8; ++k, out += 8) {
            const auto id = static_cast<std::int64_t>(mesh.tets[k / 4][k % 4]);
            std::memcpy(out, &id, 8);
        }
    };
    arrays.push_back(std::move(connectivity));
    AppendedArray offsets;  // where each cell's ids end
    offsets.attributes = "type=\"Int64\" Name=\"offsets\" format=\"appended\"";
    offsets.bytes = T * sizeof(std::int64_t);
    offsets.fill = [](std::size_t begin, std::size_t end, std::uint8_t* out) {
        for (std::size_t k = begin / 8; k < end / 8; ++k, out += 8) {
            const auto end_of_cell = static_cast<std::int64_t>(4 * (k + 1));
            std::memcpy(out, &end_of_cell, 8);
        }
    };
    arrays.push_back(std::move(offsets));
    AppendedArray types;
    types.attributes = "type=\"UInt8\" Name=\"types\" format=\"appended\"";
    types.bytes = T;
    types.fill = [](std::size_t begin, std::size_t end, std::uint8_t* out) { std::memset(out, kVtkTetra, end - begin); };
    arrays.push_back(std::move(types));

    deflate_blocks(arrays, path);

    // The XML, each array's offset into the appended data counting the headers before it.
    std::vector<std::uint64_t> offset(arrays.size());
    std::uint64_t at = 0;
    for (std::size_t a = 0; a < arrays.size(); ++a) {
        offset[a] = at;
        at += 8 * (3 + arrays[a].blocks.size());
        for (const auto& b : arrays[a].blocks) at += b.size();
    }
    const auto element = [&](std::size_t a) {
        return "        <DataArray " + arrays[a].attributes + " offset=\"" + std::to_string(offset[a]) + "\"/>\n";
    };
    std::string xml =
        "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\" "
        "compressor=\"vtkZLibDataCompressor\">\n  <UnstructuredGrid>\n";
    if (field_arrays > 0) {
        xml += "    <FieldData>\n";
        for (std::size_t a = 0; a < field_arrays; ++a) xml += element(a).substr(2);  // VTK's indent: one level less
        xml += "    </FieldData>\n";
    }
    xml += "    <Piece NumberOfPoints=\"" + std::to_string(n) + "\" NumberOfCells=\"" + std::to_string(T) + "\">\n      <PointData>\n";
    for (std::size_t a = field_arrays; a < point_arrays; ++a) xml += element(a);
    xml += "      </PointData>\n      <CellData>\n";
    const std::size_t points = arrays.size() - 4;
    for (std::size_t a = point_arrays; a < points; ++a) xml += element(a);
    xml += "      </CellData>\n      <Points>\n" + element(points) + "      </Points>\n      <Cells>\n" + element(points + 1) +
           element(points + 2) + element(points + 3) + "      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n" +
           "  <AppendedData encoding=\"raw\">\n   _";

    AtomicFile file(path);
    {
        text_io::TextWriter out(file.temp_path(), path);
        out.buffer() = std::move(xml);
        for (AppendedArray& array : arrays) {
            // The header: block count, block size, the last block's size if it is partial (0:
            // full), then every block's deflated size.
            std::string& buffer = out.buffer();
            append_u64(buffer, array.blocks.size());
            append_u64(buffer, kBlockBytes);
            append_u64(buffer, array.bytes % kBlockBytes);
            for (const auto& b : array.blocks) append_u64(buffer, b.size());
            for (auto& b : array.blocks) {
                out.buffer().append(reinterpret_cast<const char*>(b.data()), b.size());
                std::vector<std::uint8_t>().swap(b);
                out.maybe_flush();
            }
        }
        out.buffer() += "\n  </AppendedData>\n</VTKFile>\n";
        out.close();
    }
    file.commit();
    return result;
}

}  // namespace ptet::vtu
