// The summary of a progressive archive for `ptet info ARCHIVE [--json]`: format version,
// levels, counts, fields, and where the bytes go (base, vsplits by section, checkpoints,
// index, preview).
#include "common/json_text.h"
#include "format/archive.h"
#include "tools/command.h"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace ptet::tools {

namespace {

std::string percent(std::uint64_t part, std::uint64_t whole) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.1f %%", whole ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0);
    return buf;
}

std::string fixed(double x, int digits = 2) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.*f", digits, x);
    return buf;
}

// The chunk headers, then the chunk sections in stream order (codec_constants.h); archives before
// format 4.0 have the first six.
const char* const kSectionNames[] = {"headers", "heads (split vertex, counts)", "vertex values", "topology",
                                     "cell values", "input order (tets)", "vertex order", "tet order (corner order)"};
const char* const kSectionKeys[] = {"headers", "heads", "vertex_values", "topology", "cell_values", "input_order",
                                    "vertex_order", "tet_order"};
constexpr std::size_t kSectionRows = sizeof kSectionKeys / sizeof kSectionKeys[0];
// Sections 4 and 5, empty in format 6 (its tables hold the input order).
constexpr std::size_t kInputOrderRow = 5, kVertexOrderRow = 6;

}  // namespace

bool is_archive_file(const std::string& path) { return is_archive_path(path); }

int print_archive_info(const std::string& path, bool json, std::ostream& out) {
    const Archive archive = open_archive(path);
    const ArchiveSummary s = archive.summary();
    const double splits = static_cast<double>(s.levels - 1);
    const auto section = [&](std::size_t i) { return i < s.vsplit_section_bytes.size() ? s.vsplit_section_bytes[i] : 0; };
    // Connectivity of the vsplit stream: heads and topology sections, in bits per new vertex. What
    // keeps the input's order: the input order, vertex order and tet order sections (before
    // format 4.0 the vertex and tet order were part of the heads and the topology).
    const double connectivity_bits = splits > 0 ? 8.0 * static_cast<double>(section(1) + section(3)) / splits : 0;
    const double order_bits = splits > 0 ? 8.0 * static_cast<double>(section(5) + section(6) + section(7)) / splits : 0;
    const std::size_t rows = std::min(kSectionRows, std::max<std::size_t>(6, s.vsplit_section_bytes.size()));
    const LevelInfo base = archive.level_info(0);
    if (json) {
        out << "{\"file\": " << json_quoted(path) << ", \"format\": \"ptet-archive\", \"format_version\": [" << s.version_major
            << ", " << s.version_minor << "], \"creator\": " << json_quoted(s.creator) << ", \"input_name\": " << json_quoted(s.input_name)
            << ", \"placement\": " << json_quoted(s.placement) << ", \"input\": {\"vertices\": " << s.input_vertices
            << ", \"tets\": " << s.input_tets << ", \"tagged_triangles\": " << s.triangles << "}, \"base\": {\"vertices\": " << s.base_vertices << ", \"tets\": " << s.base_tets
            << "}, \"levels\": " << s.levels << ", \"chunks\": " << s.chunks << ", \"checkpoint_levels\": [";
        for (std::size_t i = 0; i < s.checkpoint_levels.size(); ++i) out << (i ? ", " : "") << s.checkpoint_levels[i];
        out << "], \"finest_checkpoint\": " << (s.finest_checkpoint ? "true" : "false") << ", \"preview\": {\"level\": "
            << s.preview_level << ", \"tets\": " << s.preview_tets << "}, \"quantize_bits\": " << s.quantize_bits << ", \"fields\": [";
        for (std::size_t i = 0; i < s.fields.size(); ++i) {
            out << (i ? ", " : "") << "{\"name\": " << json_quoted(s.fields[i].name) << ", \"kind\": \""
                << (s.fields[i].cell ? "cell" : "point") << "\", \"components\": " << s.fields[i].components;
            if (!s.fields[i].labels.empty()) out << ", \"labels\": " << labels_json(s.fields[i].labels);
            out << "}";
        }
        out << "], \"parameters\": {";
        for (std::size_t i = 0; i < s.parameters.size(); ++i) {
            out << (i ? ", " : "") << json_quoted(s.parameters[i].first) << ": " << json_quoted(s.parameters[i].second);
        }
        out << "}, \"bytes\": {\"file\": " << s.file_bytes << ", \"base\": " << s.base_bytes << ", \"vsplits\": " << s.vsplit_bytes
            << ", \"checkpoints\": " << s.checkpoint_bytes << ", \"finest_checkpoint\": " << s.finest_checkpoint_bytes
            << ", \"index\": " << s.index_bytes << ", \"preview\": " << s.preview_bytes
            << ", \"triangles\": " << s.triangle_bytes << ", \"hdf5_metadata\": " << s.metadata_bytes << ", \"vsplit_sections\": {";
        for (std::size_t i = 0; i < rows; ++i) out << (i ? ", " : "") << "\"" << kSectionKeys[i] << "\": " << section(i);
        out << "}}, \"bits_per_split\": {\"connectivity\": " << fixed(connectivity_bits) << ", \"input_order\": " << fixed(order_bits)
            << "}, \"base_volume_change\": " << fixed(base.volume_change, 6) << "}\n";
        return kExitOk;
    }
    out << "file: " << path << " (ptet archive, format " << s.version_major << "." << s.version_minor << ", by " << s.creator << ")\n"
        << "input: " << (s.input_name.empty() ? "?" : s.input_name) << ", " << s.input_vertices << " vertices, " << s.input_tets
        << " tets" << (s.triangles > 0 ? ", " + std::to_string(s.triangles) + " tagged triangles (on every level)" : std::string()) << "\n"
        << "levels: " << s.levels << " (base " << s.base_vertices << " vertices, " << s.base_tets << " tets; " << s.placement
        << " placement), " << s.chunks << " vsplit chunks\n"
        << "checkpoints at levels:";
    if (s.checkpoint_levels.empty()) out << " none";
    for (auto l : s.checkpoint_levels) out << " " << l;
    if (s.finest_checkpoint) {
        out << " (the finest, with the input order: every level is cut, none replayed)";
    } else if (s.levels > 1) {
        // What reaching a level costs: a replay applies splits one by one (spec/FORMAT.md 5).
        const std::uint64_t finest = s.levels - 1;
        const std::uint64_t last = s.checkpoint_levels.empty() ? 0 : static_cast<std::uint64_t>(s.checkpoint_levels.back());
        out << "\n  " << (last > 0 ? "levels above " + std::to_string(last) + " are replayed from it" : std::string("levels are replayed from the base"))
            << " (up to " << finest - last << " splits), the input's own order from the base (" << finest
            << " splits); --fast-levels stores the finest level, so that every level is cut";
    }
    out << "\npreview (/VTKHDF): level " << s.preview_level << ", " << s.preview_tets << " tets\n";
    if (s.quantize_bits > 0) {
        out << "values: quantized to " << s.quantize_bits << " bits; coordinate error bound " << s.error_bounds[0] << ", "
            << s.error_bounds[1] << ", " << s.error_bounds[2] << "\n";
    } else {
        out << "values: lossless (float64 bit patterns)\n";
    }
    out << "fields:";
    if (s.fields.empty()) out << " none";
    out << "\n";
    for (const auto& f : s.fields) {
        out << "  " << f.name << " (" << (f.cell ? "cell" : "point") << ", " << f.components << ")";
        if (!f.labels.empty()) out << "; names: " << labels_text(f.labels);
        out << "\n";
    }
    if (!s.parameters.empty()) {
        out << "parameters:";
        for (const auto& [k, v] : s.parameters) out << " " << k << "=" << v;
        out << "\n";
    }
    out << "base level: volume change " << fixed(100 * base.volume_change, 3) << " %";
    for (std::size_t f = 0; f < base.field_error.size(); ++f) out << ", field error " << base.field_error[f];
    out << "\nbytes: " << s.file_bytes << "\n"
        << "  base mesh    " << s.base_bytes << " (" << percent(s.base_bytes, s.file_bytes) << ")\n"
        << "  vsplits      " << s.vsplit_bytes << " (" << percent(s.vsplit_bytes, s.file_bytes) << ")\n";
    for (std::size_t i = 0; i < rows; ++i) {
        out << "    " << kSectionNames[i] << ": " << section(i) << " (" << percent(section(i), s.file_bytes) << ")"
            << (s.version_major >= 6 && i == kInputOrderRow ? ", the table /ptet/checkpoints/input_tets instead"
                : s.version_major >= 6 && i == kVertexOrderRow ? ", the table /ptet/checkpoints/input_vertices instead"
                                                               : "")
            << "\n";
    }
    out << "  checkpoints  " << s.checkpoint_bytes << " (" << percent(s.checkpoint_bytes, s.file_bytes) << ")\n";
    if (s.finest_checkpoint) {
        out << "    finest level and input order: " << s.finest_checkpoint_bytes << " ("
            << percent(s.finest_checkpoint_bytes, s.file_bytes) << ")\n";
    }
    out << "  level index  " << s.index_bytes << " (" << percent(s.index_bytes, s.file_bytes) << ")\n"
        << "  preview      " << s.preview_bytes << " (" << percent(s.preview_bytes, s.file_bytes) << ")\n";
    if (s.triangles > 0) out << "  tagged triangles " << s.triangle_bytes << " (" << percent(s.triangle_bytes, s.file_bytes) << ")\n";
    out << "  HDF5 metadata " << s.metadata_bytes << " (" << percent(s.metadata_bytes, s.file_bytes) << ")\n"
        << "connectivity: " << fixed(connectivity_bits) << " bits per split (heads + topology"
        << (s.version_major < 4 ? ", with the vertex and tet order" : "") << "); input order " << fixed(order_bits)
        << " bits per split" << (s.version_major >= 6 ? " besides the tables" : "") << "\n";
    return kExitOk;
}

}  // namespace ptet::tools
