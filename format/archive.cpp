// Writing a ptet archive (spec/FORMAT.md): format 5.1, or 6.0 with the finest level stored.
#include "format/archive.h"

#include "codec/bytes.h"
#include "codec/decoder.h"
#include "codec/encoder.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/first_seen.h"
#include "common/reused_thread.h"
#include "common/second_thread.h"
#include "format/h5.h"
#include "format/layout.h"
#include "mesh/geometry.h"

#include <libdeflate.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <sys/stat.h>

namespace ptet {

namespace {

using codec::ColumnCoding;
using codec::ReplayState;
using codec::StreamLayout;
using namespace archive_layout;

std::size_t cell_width(const TetMesh& m) {
    std::size_t w = 0;
    for (const auto& f : m.cell_fields) w += static_cast<std::size_t>(f.components);
    return w;
}

template <class T>
std::vector<T> first_differences(const std::vector<T>& values) {
    std::vector<T> out(values.size());
    for (std::size_t i = 0; i < values.size(); ++i) out[i] = i == 0 ? values[0] : values[i] - values[i - 1];
    return out;
}

void check_progressive(const Progressive& p) {
    const auto bad = [](const std::string& what) { throw std::logic_error("write_archive: " + what); };
    const std::size_t n = p.mesh.points.size(), t = p.mesh.tets.size();
    if (p.input_vertex.size() != n || p.input_tet.size() != t) bad("permutations do not match the mesh");
    if (p.base_vertices < 0 || static_cast<std::size_t>(p.base_vertices) + p.splits() != n) bad("vertex counts disagree");
    if (p.level_tets.size() != p.splits() + 1 || static_cast<std::size_t>(p.level_tets.back()) != t) bad("level_tets");
    if (kept_vertex_changes(p.placement) && p.split_coarse_values.size() != p.splits() * vertex_value_size(p.mesh)) {
        bad("midpoint values");
    }
    for (const auto& f : p.mesh.point_fields) {
        if (f.values.size() != n * static_cast<std::size_t>(f.components)) bad("point field size");
    }
    for (const auto& f : p.mesh.cell_fields) {
        if (f.values.size() != t * static_cast<std::size_t>(f.components)) bad("cell field size");
    }
}

// Per column of vertex values: every value the column takes (fine and coarse).
template <class F>
void for_each_vertex_column_value(const Progressive& p, std::size_t column, F f) {
    const std::size_t W = vertex_value_size(p.mesh);
    if (column < 3) {
        for (const auto& q : p.mesh.points) f(q[column]);
    } else {
        std::size_t o = 3;
        for (const auto& fd : p.mesh.point_fields) {
            if (column < o + fd.components) {
                for (std::size_t i = 0; i < fd.tuples(); ++i) f(fd.values[i * fd.components + (column - o)]);
                break;
            }
            o += fd.components;
        }
    }
    for (std::size_t k = 0; k < p.split_coarse_values.size() / (W ? W : 1); ++k) f(p.split_coarse_values[k * W + column]);
}

ColumnCoding grid_for(double lo, double hi, int bits) {
    ColumnCoding c;
    if (bits <= 0 || !std::isfinite(lo) || !std::isfinite(hi)) return c;
    c.coding = codec::ValueCoding::quantized;
    c.origin = lo;
    const double cells = std::ldexp(1.0, bits) - 1;
    c.step = hi > lo ? (hi - lo) / cells : 1.0;
    return c;
}

double snap(const ColumnCoding& c, double x) { return codec::key_value(c, codec::value_key(c, x)); }

struct Quantization {
    std::vector<ColumnCoding> vertex, cell;
};

Quantization plan_quantization(const Progressive& p, int bits) {
    Quantization q;
    const std::size_t W = vertex_value_size(p.mesh);
    for (std::size_t c = 0; c < W; ++c) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        bool finite = true;
        for_each_vertex_column_value(p, c, [&](double x) {
            if (!std::isfinite(x)) finite = false;
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        });
        q.vertex.push_back(finite && lo <= hi ? grid_for(lo, hi, bits) : ColumnCoding{});
    }
    for (const auto& f : p.mesh.cell_fields) {
        for (int c = 0; c < f.components; ++c) {
            double lo = std::numeric_limits<double>::infinity(), hi = -lo;
            bool finite = true;
            for (std::size_t i = 0; i < f.tuples(); ++i) {
                const double x = f.values[i * f.components + c];
                if (!std::isfinite(x)) finite = false;
                lo = std::min(lo, x);
                hi = std::max(hi, x);
            }
            q.cell.push_back(finite && lo <= hi ? grid_for(lo, hi, bits) : ColumnCoding{});
        }
    }
    return q;
}

Progressive apply_quantization(const Progressive& p, const Quantization& q) {
    Progressive out = p;
    const std::size_t W = vertex_value_size(p.mesh);
    for (auto& pt : out.mesh.points) {
        for (int c = 0; c < 3; ++c) pt[c] = snap(q.vertex[c], pt[c]);
    }
    std::size_t o = 3;
    for (auto& f : out.mesh.point_fields) {
        for (std::size_t i = 0; i < f.tuples(); ++i) {
            for (int c = 0; c < f.components; ++c) f.values[i * f.components + c] = snap(q.vertex[o + c], f.values[i * f.components + c]);
        }
        o += f.components;
    }
    for (std::size_t i = 0; i < out.split_coarse_values.size(); ++i) {
        out.split_coarse_values[i] = snap(q.vertex[i % W], out.split_coarse_values[i]);
    }
    o = 0;
    for (auto& f : out.mesh.cell_fields) {
        for (std::size_t i = 0; i < f.tuples(); ++i) {
            for (int c = 0; c < f.components; ++c) f.values[i * f.components + c] = snap(q.cell[o + c], f.values[i * f.components + c]);
        }
        o += f.components;
    }
    return out;
}

// Field ranges (over all components) of the point fields, for normalising errors.
std::vector<double> point_field_ranges(const TetMesh& m) {
    std::vector<double> r;
    for (const auto& f : m.point_fields) {
        double lo = std::numeric_limits<double>::infinity(), hi = -lo;
        for (double x : f.values) {
            if (!std::isfinite(x)) continue;
            lo = std::min(lo, x);
            hi = std::max(hi, x);
        }
        r.push_back(hi > lo ? hi - lo : 0.0);
    }
    return r;
}

void write_field_datasets(const h5::Group& g, const std::string& prefix, const std::vector<Field>& fields) {
    for (std::size_t i = 0; i < fields.size(); ++i) {
        const auto& f = fields[i];
        g.write(prefix + std::to_string(i), f.values, f.components > 1 ? static_cast<std::uint64_t>(f.components) : 0);
    }
}

// With `base` (the preview is level 0) the arrays /base holds already are linked, not copied.
void write_vtkhdf(const h5::Group& root, const TetMesh& m, const h5::Group* base) {
    const h5::Group g = root.create_group("VTKHDF");
    g.set_attribute<std::int64_t>("Version", std::vector<std::int64_t>{1, 0});
    g.set_string_attribute("Type", "UnstructuredGrid");
    const auto n = static_cast<std::int64_t>(m.points.size()), t = static_cast<std::int64_t>(m.tets.size());
    g.write("NumberOfPoints", std::vector<std::int64_t>{n});
    g.write("NumberOfCells", std::vector<std::int64_t>{t});
    g.write("NumberOfConnectivityIds", std::vector<std::int64_t>{4 * t});
    std::vector<double> points;
    points.reserve(m.points.size() * 3);
    for (const auto& p : m.points) points.insert(points.end(), p.begin(), p.end());
    if (base) {
        g.link("Points", *base, "points");
    } else {
        g.write("Points", points, 3);
    }
    std::vector<std::int64_t> connectivity, offsets{0};
    for (const auto& tet : m.tets) {
        connectivity.insert(connectivity.end(), tet.begin(), tet.end());
        offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    }
    if (base) {
        g.link("Connectivity", *base, "tets");
    } else {
        g.write("Connectivity", connectivity);
    }
    g.write("Offsets", offsets);
    g.write("Types", std::vector<std::uint8_t>(m.tets.size(), 10));  // VTK_TETRA
    const auto write_fields = [&](const h5::Group& group, const std::vector<Field>& fields, const char* base_prefix) {
        for (std::size_t i = 0; i < fields.size(); ++i) {
            const Field& f = fields[i];
            if (base) {
                group.link(f.name, *base, base_prefix + std::to_string(i));
            } else {
                group.write(f.name, f.values, f.components > 1 ? static_cast<std::uint64_t>(f.components) : 0);
            }
        }
    };
    write_fields(g.create_group("PointData"), m.point_fields, "point_field_");
    write_fields(g.create_group("CellData"), m.cell_fields, "cell_field_");
}

std::vector<std::size_t> checkpoint_levels(const Progressive& p, const ArchiveOptions& o) {
    std::vector<std::size_t> levels;
    const std::size_t S = o.splits_per_chunk;
    for (double f : o.checkpoint_fractions) {
        if (!(f > 0) || !(f < 1)) continue;
        const auto target = static_cast<std::int64_t>(std::llround(f * static_cast<double>(p.mesh.tets.size())));
        const std::size_t level = level_with_tets(p, target);
        const std::size_t aligned = (level + S - 1) / S * S;  // the level is cut from it
        if (aligned == 0 || aligned >= p.finest_level()) continue;
        levels.push_back(aligned);
    }
    std::sort(levels.begin(), levels.end());
    levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
    return levels;
}

}  // namespace

Progressive quantized_progressive(const Progressive& progressive, int bits) {
    if (bits == 0) return progressive;
    return apply_quantization(progressive, plan_quantization(progressive, bits));
}

void write_archive(const std::string& path, const Progressive& input, const ArchiveOptions& options) {
    check_progressive(input);
    if (options.quantize_bits < 0 || options.quantize_bits > 52) {
        throw Error(path + ": --quantize: expected 1 to 52 bits, found " + std::to_string(options.quantize_bits));
    }
    if (options.splits_per_chunk == 0) throw std::logic_error("write_archive: splits_per_chunk must be positive");
    if (options.checkpoint_block_tets == 0) throw std::logic_error("write_archive: checkpoint_block_tets must be positive");
    if (options.level_index_block == 0) throw std::logic_error("write_archive: level_index_block must be positive");
    Quantization q = plan_quantization(input, options.quantize_bits);
    const Progressive quantized = options.quantize_bits > 0 ? apply_quantization(input, q) : Progressive{};
    const Progressive& p = options.quantize_bits > 0 ? quantized : input;
    const std::size_t W = vertex_value_size(p.mesh), Wc = cell_width(p.mesh);

    StreamLayout layout;
    layout.placement = p.placement;
    layout.base_vertices = p.base_vertices;
    layout.vertex_columns = q.vertex;
    layout.cell_columns = q.cell;
    // Format 6.0: with the finest level stored, its tables alone hold the input's order.
    const bool finest_stored = options.finest_checkpoint && p.splits() > 0;
    codec::ChunkEncoder encoder(p, layout);
    if (finest_stored) encoder.leave_input_order_to_tables();
    // A big hierarchy's chunks are encoded in two runs at once: the second on another thread,
    // from its first level made directly (ChunkEncoder::state_at). Each chunk's bytes depend on
    // the level it starts from alone, so the archive is the same.
    const std::size_t S = options.splits_per_chunk;
    const std::size_t chunk_count = (p.splits() + S - 1) / S;
    const bool two_runs = options.threads == 0 ? second_thread_pays(p.mesh.tets.size()) : options.threads > 1;
    const std::size_t second_run = two_runs && chunk_count >= 2 ? chunk_count / 2 : chunk_count;
    const std::size_t middle = std::min(p.splits(), second_run * S);  // the second run's first split
    ReplayState state = encoder.state_at(0, middle);
    const std::vector<Tet> level0 = state.tets;

    AtomicFile out(path);
    h5::File file = h5::File::create(out.temp_path(), path);
    const h5::Group root = file.root();
    const h5::Group top = root.create_group("ptet");
    const auto labelled = [](const std::vector<Field>& fields) {
        return std::any_of(fields.begin(), fields.end(), [](const Field& f) { return !f.labels.empty(); });
    };
    const int minor_step = !p.input_triangles.empty()                                    ? kTrianglesMinorStep
                           : labelled(p.mesh.point_fields) || labelled(p.mesh.cell_fields) ? kLabelsMinorStep
                                                                                           : 0;
    top.set_attribute<std::int32_t>("format_version", finest_stored ? std::vector<std::int32_t>{kArchiveFormatMajor, kArchiveFormatMinor + minor_step}
                                                                    : std::vector<std::int32_t>{kReplayArchiveFormatMajor, kReplayArchiveFormatMinor + minor_step});
    top.set_string_attribute("creator", options.creator);
    top.set_string_attribute("input_name", options.input_name);
    top.set_attribute<std::int64_t>("input_vertices", static_cast<std::int64_t>(p.mesh.points.size()));
    top.set_attribute<std::int64_t>("input_tets", static_cast<std::int64_t>(p.mesh.tets.size()));
    top.set_attribute<std::int64_t>("base_vertices", p.base_vertices);
    top.set_attribute<std::int64_t>("base_tets", p.level_tets[0]);
    top.set_attribute<std::int64_t>("splits", static_cast<std::int64_t>(p.splits()));
    top.set_string_attribute("placement", placement_name(p.placement));
    top.set_attribute<std::int32_t>("quantize_bits", options.quantize_bits);
    top.set_attribute<std::int64_t>("splits_per_chunk", static_cast<std::int64_t>(options.splits_per_chunk));

    const h5::Group params = top.create_group("parameters");
    for (const auto& [name, value] : options.parameters) params.set_string_attribute(name, value);

    // Fields and their value columns.
    const auto write_fields = [&](const std::string& name, const std::vector<Field>& fields) {
        const h5::Group g = top.create_group(name);
        for (std::size_t i = 0; i < fields.size(); ++i) {
            const h5::Group f = g.create_group(std::to_string(i));
            f.set_string_attribute("name", fields[i].name);
            f.set_attribute<std::int32_t>("components", fields[i].components);
            if (fields[i].labels.empty()) continue;
            const h5::Group labels = f.create_group("labels");
            for (const FieldLabel& l : fields[i].labels) labels.set_string_attribute(std::to_string(l.value), l.name);
        }
    };
    write_fields("point_fields", p.mesh.point_fields);
    write_fields("cell_fields", p.mesh.cell_fields);
    // The input's tagged triangles, in its vertex ids: the finest level in the input's order
    // carries them.
    if (!p.input_triangles.empty()) {
        const TaggedTriangles& t = p.input_triangles;
        const h5::Group g = top.create_group("triangles");
        g.set_attribute<std::int64_t>("count", static_cast<std::int64_t>(t.size()));
        std::vector<std::int32_t> corners;
        corners.reserve(3 * t.size());
        for (const Triangle& c : t.corners) corners.insert(corners.end(), c.begin(), c.end());
        g.write("corners", corners, 3);
        g.write("tags", t.tags);
        g.set_attribute<std::int64_t>("crc32", static_cast<std::int64_t>(triangles_crc32(corners, t.tags)));
        if (!t.names.empty()) {
            const h5::Group labels = g.create_group("labels");
            for (const FieldLabel& l : t.names) labels.set_string_attribute(std::to_string(l.value), l.name);
        }
    }
    const auto write_columns = [&](const std::string& prefix, const std::vector<ColumnCoding>& cols, const std::vector<double>& bounds) {
        std::vector<std::uint8_t> coding;
        std::vector<double> origin, step;
        for (const auto& c : cols) {
            coding.push_back(static_cast<std::uint8_t>(c.coding));
            origin.push_back(c.origin);
            step.push_back(c.step);
        }
        const h5::Group g = top.open_group("columns");
        g.write(prefix + "_coding", coding);
        g.write(prefix + "_origin", origin);
        g.write(prefix + "_step", step);
        g.write(prefix + "_error_bound", bounds);
    };
    top.create_group("columns");
    {
        // The recorded bound: the largest difference quantization made in each column.
        std::vector<double> vb(W, 0.0), cb(Wc, 0.0);
        if (options.quantize_bits > 0) {
            for (std::size_t c = 0; c < W; ++c) {
                if (q.vertex[c].coding == codec::ValueCoding::quantized) vb[c] = q.vertex[c].step / 2;
            }
            for (std::size_t c = 0; c < Wc; ++c) {
                if (q.cell[c].coding == codec::ValueCoding::quantized) cb[c] = q.cell[c].step / 2;
            }
        }
        write_columns("vertex", q.vertex, vb);
        write_columns("cell", q.cell, cb);
    }

    // Base mesh: level 0 as the replay starts from it.
    {
        const h5::Group base = top.create_group("base");
        const std::size_t nb = static_cast<std::size_t>(p.base_vertices);
        std::vector<double> points(nb * 3);
        for (std::size_t i = 0; i < nb; ++i) {
            for (int c = 0; c < 3; ++c) points[i * 3 + c] = state.vertex_values[i * W + c];
        }
        base.write("points", points, 3);
        std::size_t o = 3;
        for (std::size_t f = 0; f < p.mesh.point_fields.size(); ++f) {
            const int comps = p.mesh.point_fields[f].components;
            std::vector<double> values(nb * static_cast<std::size_t>(comps));
            for (std::size_t i = 0; i < nb; ++i) {
                for (int c = 0; c < comps; ++c) values[i * comps + c] = state.vertex_values[i * W + o + c];
            }
            base.write("point_field_" + std::to_string(f), values, comps > 1 ? static_cast<std::uint64_t>(comps) : 0);
            o += static_cast<std::size_t>(comps);
        }
        // Flat, as VTK's Connectivity, so that a level-0 preview shares it.
        std::vector<std::int64_t> tets;
        for (const Tet& t : state.tets) tets.insert(tets.end(), t.begin(), t.end());
        base.write("tets", tets);
        std::vector<Field> base_cells;
        o = 0;
        for (const auto& f : p.mesh.cell_fields) {
            Field b = with_values(f, {});
            for (std::size_t t = 0; t < state.tets.size(); ++t) {
                for (int c = 0; c < f.components; ++c) b.values.push_back(state.cell_values[t * Wc + o + c]);
            }
            o += static_cast<std::size_t>(f.components);
            base_cells.push_back(std::move(b));
        }
        write_field_datasets(base, "cell_field_", base_cells);
        base.write("input_vertex_delta", first_differences(state.input_vertex));
        base.write("input_tet_delta", first_differences(state.input_tet));
    }

    // Level 0 figures.
    const double volume = codec::level_volume(state).signed_sum;

    // Vsplit chunks, checkpoints on their boundaries.
    const std::vector<std::size_t> cp_levels = checkpoint_levels(p, options);
    struct Run {
        std::vector<std::vector<std::uint8_t>> chunks, checkpoints;
        codec::SectionBytes section_bytes;
        std::vector<codec::VolumeSum> volume_delta;
    };
    const auto encode_run = [&](ReplayState& s, std::size_t first_chunk, std::size_t last_chunk, Run& run, unsigned threads) {
        for (std::size_t c = first_chunk; c < last_chunk; ++c) {
            const std::size_t k1 = std::min(p.splits(), (c + 1) * S);
            run.chunks.push_back(encoder.encode(s, k1, &run.section_bytes, &run.volume_delta));
            if (std::binary_search(cp_levels.begin(), cp_levels.end(), k1)) {
                const codec::CheckpointOrigins origins = codec::origins_at(level0, s, p.base_vertices);
                run.checkpoints.push_back(
                    codec::encode_checkpoint(s.tets, s.vertex_count(), origins, options.checkpoint_block_tets, threads));
            }
        }
    };
    Run runs[2];
    ReplayState later;  // the second run's
    {
        const bool two = second_run < chunk_count;
        const auto first = [&] { encode_run(state, 0, second_run, runs[0], two ? 1 : 0); };
        if (two) {
            run_alongside(
                [&] {
                    later = encoder.state_at(middle, p.splits());
                    encode_run(later, second_run, chunk_count, runs[1], 1);
                },
                first);
        } else {
            first();
        }
        // The first run must have ended where the second one started.
        if (two && !encoder.is_state_at(state, middle)) {
            throw std::logic_error("write_archive: the encoder's replay does not reach the level the second run started from");
        }
        if (two) state = std::move(later);
    }
    // The replay must have rebuilt the hierarchy exactly.
    if (state.tets != p.mesh.tets || state.input_vertex != p.input_vertex || state.input_tet != p.input_tet) {
        throw std::logic_error("write_archive: the encoder's replay does not reproduce the hierarchy");
    }
    std::vector<std::vector<std::uint8_t>> checkpoints;
    std::vector<std::uint8_t> stream;
    std::vector<std::int64_t> table;
    codec::SectionBytes section_bytes;
    std::vector<codec::VolumeSum> volume_delta;
    for (Run& run : runs) {
        for (const auto& chunk : run.chunks) {
            const std::size_t k0 = table.size() / kChunkColumns * S, k1 = std::min(p.splits(), k0 + S);
            table.insert(table.end(), {static_cast<std::int64_t>(stream.size()), static_cast<std::int64_t>(chunk.size()),
                                       static_cast<std::int64_t>(crc32_of(chunk.data(), chunk.size())), static_cast<std::int64_t>(k0),
                                       static_cast<std::int64_t>(k1 - k0), p.level_tets[k0], p.level_tets[k1] - p.level_tets[k0]});
            stream.insert(stream.end(), chunk.begin(), chunk.end());
        }
        for (auto& cp : run.checkpoints) checkpoints.push_back(std::move(cp));
        section_bytes.header += run.section_bytes.header;
        for (int i = 0; i < codec::kSectionCount; ++i) section_bytes.section[i] += run.section_bytes.section[i];
        volume_delta.insert(volume_delta.end(), run.volume_delta.begin(), run.volume_delta.end());
    }
    // The finest level (in the archive's order) and the input's order, read without a replay.
    std::vector<std::uint8_t> finest, input_tets, input_vertices;
    if (finest_stored) {
        const codec::CheckpointOrigins origins = codec::origins_at(level0, state, p.base_vertices);
        finest = codec::encode_checkpoint(state.tets, state.vertex_count(), origins, options.checkpoint_block_tets);
        input_tets = codec::encode_input_id_table(codec::InputIdTable::tets, state.input_tet);
        input_vertices = codec::encode_input_id_table(codec::InputIdTable::vertices, state.input_vertex);
    }
    {
        const h5::Group vs = top.create_group("vsplits");
        // Contiguous and unfiltered: the chunks are compressed already and carry their own CRC32,
        // and any byte range reads directly.
        vs.write("bytes", stream, 0, h5::DatasetOptions{0, false, 0, false});
        vs.write("chunks", table, kChunkColumns);
        std::vector<std::int64_t> sb{static_cast<std::int64_t>(section_bytes.header)};
        for (auto b : section_bytes.section) sb.push_back(static_cast<std::int64_t>(b));
        vs.set_attribute<std::int64_t>("section_bytes", sb);
    }
    {
        const h5::Group cp = top.create_group("checkpoints");
        std::vector<std::int64_t> lv(cp_levels.begin(), cp_levels.end());
        cp.write("levels", lv);
        std::vector<std::int64_t> crc;
        for (std::size_t i = 0; i < checkpoints.size(); ++i) {
            cp.write("tets_" + std::to_string(i), checkpoints[i], 0, h5::DatasetOptions{0, false, 0, false});
            crc.push_back(static_cast<std::int64_t>(crc32_of(checkpoints[i].data(), checkpoints[i].size())));
        }
        cp.write("crc32", crc);
        if (!finest.empty()) {
            cp.write("finest", finest, 0, h5::DatasetOptions{0, false, 0, false});
            cp.write("input_tets", input_tets, 0, h5::DatasetOptions{0, false, 0, false});
            cp.write("input_vertices", input_vertices, 0, h5::DatasetOptions{0, false, 0, false});
            std::vector<std::int64_t> crc;
            for (const auto* d : {&finest, &input_tets, &input_vertices}) {
                crc.push_back(static_cast<std::int64_t>(crc32_of(d->data(), d->size())));
            }
            cp.write("finest_crc32", crc);
        }
    }
    // Every checkpoint's vertex of each corner of the tagged triangles (formats 6.3, 5.4): a level
    // below one takes its triangles' corners from there down, so its reader decodes the heads up
    // to that checkpoint only. Format 5.4 keeps the finest level's too (the archive ids), so that
    // a level above the last checkpoint needs no input vertex ids (6.3 has its vertex table).
    if (!p.input_triangles.empty() && (!cp_levels.empty() || !finest_stored)) {
        const h5::Group g = top.open_group("triangles");
        std::vector<std::size_t> levels = cp_levels;
        if (!finest_stored) levels.push_back(p.splits());
        const std::vector<std::vector<VertexId>> at = triangle_vertices_at(p, levels);
        for (std::size_t i = 0; i < at.size(); ++i) {
            const h5::Group c = g.create_group(i < cp_levels.size() ? "checkpoint_" + std::to_string(i) : std::string("finest"));
            const std::vector<std::int32_t> vertices(at[i].begin(), at[i].end());
            c.set_attribute<std::int64_t>("count", static_cast<std::int64_t>(vertices.size()));
            c.write("vertices", vertices);
            c.set_attribute<std::int64_t>("crc32", static_cast<std::int64_t>(triangles_crc32(vertices, {})));
        }
    }

    // Level index.
    {
        const std::size_t L = p.splits() + 1;
        const std::vector<float> volume_change = archive_layout::volume_change_column(archive_layout::accumulated_volumes(volume, volume_delta));
        const std::vector<std::int64_t> tets(p.level_tets.begin(), p.level_tets.end());
        std::vector<std::int64_t> chunk_offsets;
        for (std::size_t c = 0; c < table.size() / kChunkColumns; ++c) chunk_offsets.push_back(table[c * kChunkColumns + kByteOffset]);
        const archive_layout::DerivedLevelIndex derived = archive_layout::derived_level_index(p, encoder, S, chunk_offsets);
        const std::size_t F = p.mesh.point_fields.size();
        const h5::Group lv = top.create_group("levels");
        lv.write("vertices", derived.vertices);
        // Small HDF5 chunks: a level is chosen, and its route planned, from the block of counts
        // near it (a small level's 4096-row chunk took a tenth of its extraction).
        h5::DatasetOptions blocks;
        blocks.chunk_rows = options.level_index_block;
        lv.write("tets", tets, 0, blocks);
        lv.write("chunk", derived.chunk);
        lv.write("split_in_chunk", derived.split_in_chunk);
        lv.write("byte_offset", derived.byte_offset);
        lv.write("volume_change", volume_change);
        lv.write("field_error", derived.field_error, F > 0 ? L : 0);
    }

    // Preview for VTK.
    std::int64_t preview_tets = options.preview_tets;
    if (preview_tets < 0) preview_tets = static_cast<std::int64_t>(p.mesh.tets.size() / 100);
    const std::size_t preview_level = level_with_tets(p, preview_tets);
    top.set_attribute<std::int64_t>("preview_level", static_cast<std::int64_t>(preview_level));
    const h5::Group base = top.open_group("base");
    write_vtkhdf(root, extract_level(p, preview_level), preview_level == 0 ? &base : nullptr);

    file.close();
    out.commit();
}

namespace archive_layout {

std::vector<double> accumulated_volumes(double level0_volume, const std::vector<codec::VolumeSum>& split_changes) {
    std::vector<double> volumes(split_changes.size() + 1);
    volumes[0] = level0_volume;
    for (std::size_t k = 0; k < split_changes.size(); ++k) volumes[k + 1] = volumes[k] + split_changes[k].signed_sum;
    return volumes;
}

std::vector<float> volume_change_column(const std::vector<double>& volumes) {
    const double finest = volumes.back();
    std::vector<float> change(volumes.size());
    for (std::size_t k = 0; k < volumes.size(); ++k) {
        change[k] = finest != 0 ? static_cast<float>((volumes[k] - finest) / std::fabs(finest)) : 0.0f;
    }
    return change;
}

std::vector<double> endpoint_level_volumes(const Progressive& p, double& magnitude) {
    if (kept_vertex_changes(p.placement)) throw std::logic_error("endpoint_level_volumes: a placement that moves vertices");
    const std::size_t K = p.splits();
    const auto B = p.base_vertices;
    const auto volume_of = [&](const Tet& t) {
        return signed_volume(p.mesh.points[t[0]], p.mesh.points[t[1]], p.mesh.points[t[2]], p.mesh.points[t[3]]);
    };
    // from_here[k] is added to every level at or below k: a volume held at levels lo .. hi is
    // added at hi and taken away again at lo - 1.
    std::vector<double> from_here(K + 1, 0.0);
    magnitude = 0;
    std::size_t birth = 0;  // the level tet t appears at: the first k with t < level_tets[k]
    for (std::size_t t = 0; t < p.mesh.tets.size(); ++t) {
        while (static_cast<std::size_t>(p.level_tets[birth]) <= t) ++birth;
        Tet corners = p.mesh.tets[t];
        std::size_t hi = K;  // corners hold at levels [lo, hi]
        for (;;) {
            // Going coarser, the newest corner is the first to become its parent: below the level
            // after the split that created it.
            std::size_t lo = birth;
            int newest = -1;
            for (int c = 0; c < 4; ++c) {
                if (corners[c] < B) continue;
                const auto created = static_cast<std::size_t>(corners[c] - B) + 1;  // it exists from this level
                if (created > lo) {
                    lo = created;
                    newest = c;
                }
            }
            const double volume = volume_of(corners);
            magnitude += std::fabs(volume);
            from_here[hi] += volume;
            if (lo > 0) from_here[lo - 1] -= volume;
            if (newest < 0) break;  // the corners held down to the tet's birth
            corners[newest] = p.split_parent[static_cast<std::size_t>(corners[newest] - B)];
            hi = lo - 1;
        }
    }
    std::vector<double> volumes(K + 1);
    double running = 0;
    for (std::size_t k = K + 1; k-- > 0;) {
        running += from_here[k];
        volumes[k] = running;
    }
    return volumes;
}

std::vector<codec::VolumeSum> split_volume_changes(const Progressive& p, const codec::ChunkEncoder& encoder, std::size_t S) {
    const std::size_t K = p.splits(), chunk_count = (K + S - 1) / S;
    const std::size_t middle = std::min(K, chunk_count / 2 * S);  // the second run's first split
    const auto run = [&](std::size_t from, std::size_t to, std::vector<codec::VolumeSum>& out) {
        ReplayState s = encoder.state_at(from, to);
        out.reserve(to - from);
        for (std::size_t k = from; k < to; k = std::min(to, k + S)) (void)encoder.encode(s, std::min(to, k + S), nullptr, &out);
    };
    std::vector<codec::VolumeSum> changes, later;
    if (chunk_count >= 2) {
        run_alongside([&] { run(middle, K, later); }, [&] { run(0, middle, changes); });
    } else {
        run(0, K, changes);
    }
    changes.insert(changes.end(), later.begin(), later.end());
    return changes;
}

DerivedLevelIndex derived_level_index(const Progressive& p, const codec::ChunkEncoder& encoder, std::size_t S,
                                      const std::vector<std::int64_t>& chunk_offsets) {
    const std::size_t K = p.splits(), L = K + 1;
    DerivedLevelIndex d;
    d.vertices.resize(L);
    d.chunk.resize(L);
    d.split_in_chunk.resize(L);
    d.byte_offset.resize(L);
    for (std::size_t k = 0; k < L; ++k) {
        d.vertices[k] = p.base_vertices + static_cast<std::int64_t>(k);
        d.chunk[k] = K == 0 ? -1 : static_cast<std::int64_t>(std::min(k, K - 1) / S);
        d.split_in_chunk[k] = d.chunk[k] < 0 ? 0 : static_cast<std::int64_t>(k) - d.chunk[k] * static_cast<std::int64_t>(S);
        d.byte_offset[k] = d.chunk[k] < 0 ? 0 : chunk_offsets.at(static_cast<std::size_t>(d.chunk[k]));
    }
    // Field errors: per split the normalised largest difference between the removed vertex's
    // value and the value of the vertex it was collapsed onto; per level the largest over the
    // splits still to come (so it never grows toward finer levels).
    const std::size_t F = p.mesh.point_fields.size();
    const std::vector<double> ranges = point_field_ranges(p.mesh);
    const std::size_t W = vertex_value_size(p.mesh);
    d.field_error.assign(F * L, 0.0f);
    std::vector<double> vrow(W), urow(W);
    std::vector<double> running(F, 0.0);
    for (std::size_t k = K; k-- > 0;) {
        const VertexId v = p.base_vertices + static_cast<VertexId>(k);
        encoder.value_at(v, k + 1, vrow.data());
        encoder.value_at(p.split_parent[k], k, urow.data());
        std::size_t o = 3;
        for (std::size_t f = 0; f < F; ++f) {
            const int comps = p.mesh.point_fields[f].components;
            double e = 0;
            for (int c = 0; c < comps; ++c) {
                const double diff = std::fabs(vrow[o + c] - urow[o + c]);
                if (std::isfinite(diff)) e = std::max(e, diff);
            }
            if (ranges[f] > 0) e /= ranges[f];
            running[f] = std::max(running[f], e);
            d.field_error[f * L + k] = static_cast<float>(running[f]);
            o += static_cast<std::size_t>(comps);
        }
    }
    return d;
}

std::uint32_t crc32_of(const std::uint8_t* data, std::size_t size) {
    // libdeflate's CRC-32 is zlib's, several times as fast (carry-less multiplication).
    return libdeflate_crc32(0, data, size);
}

TriangleCorners distinct_corners(const TaggedTriangles& triangles) {
    struct Hash {
        std::uint64_t operator()(VertexId x) const { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(x)) * 0x9E3779B97F4A7C15ull; }
    };
    // A closed surface has about half as many vertices as triangles: room for that from the start.
    FirstSeen<VertexId, Hash> seen(triangles.size() / 2);
    TriangleCorners out;
    out.index.reserve(3 * triangles.size());
    for (const Triangle& t : triangles.corners)
        for (const VertexId x : t) out.index.push_back(seen.insert(x).first);
    out.vertices = seen.take_keys();
    return out;
}

std::optional<std::vector<VertexId>> archive_vertex_ids(const std::vector<VertexId>& input_vertex) {
    std::vector<VertexId> archive_vertex(input_vertex.size(), -1);
    for (std::size_t a = 0; a < input_vertex.size(); ++a) {
        const auto i = static_cast<std::size_t>(input_vertex[a]);
        if (input_vertex[a] < 0 || i >= archive_vertex.size() || archive_vertex[i] >= 0) return std::nullopt;
        archive_vertex[i] = static_cast<VertexId>(a);
    }
    return archive_vertex;
}

std::vector<std::vector<VertexId>> triangle_vertices_at(const Progressive& p, const std::vector<std::size_t>& levels) {
    const std::optional<std::vector<VertexId>> archive_vertex = archive_vertex_ids(p.input_vertex);
    if (!archive_vertex) throw std::logic_error("triangle_vertices_at: the input vertex order is no permutation");
    const std::vector<VertexId> corners = distinct_corners(p.input_triangles).vertices;
    const auto B = static_cast<std::size_t>(p.base_vertices);
    std::vector<std::vector<VertexId>> out;
    for (const std::size_t level : levels) {
        std::vector<VertexId>& at = out.emplace_back();
        at.reserve(corners.size());
        for (const VertexId x : corners) {
            auto a = static_cast<std::size_t>((*archive_vertex)[static_cast<std::size_t>(x)]);
            while (a >= B + level) a = static_cast<std::size_t>(p.split_parent[a - B]);
            at.push_back(static_cast<VertexId>(a));
        }
    }
    return out;
}

std::uint32_t triangles_crc32(const std::vector<std::int32_t>& corners, const std::vector<std::int32_t>& tags) {
    // Little-endian int32s, a block at a time (one call per value took milliseconds).
    std::uint32_t crc = 0;
    std::uint8_t bytes[4096];
    for (const auto* values : {&corners, &tags}) {
        for (std::size_t i = 0; i < values->size();) {
            std::size_t n = 0;
            for (; n < sizeof bytes && i < values->size(); ++i, n += 4) {
                const auto u = static_cast<std::uint32_t>((*values)[i]);
                bytes[n] = static_cast<std::uint8_t>(u);
                bytes[n + 1] = static_cast<std::uint8_t>(u >> 8);
                bytes[n + 2] = static_cast<std::uint8_t>(u >> 16);
                bytes[n + 3] = static_cast<std::uint8_t>(u >> 24);
            }
            crc = libdeflate_crc32(crc, bytes, n);
        }
    }
    return crc;
}

namespace {

// The first n vertex rows of `vertex_values` (W wide) and `tets` with their cell rows (Wc wide).
TetMesh mesh_of_rows(const double* vertex_values, std::size_t n, std::size_t W, const double* cell_values, std::size_t Wc,
                     std::vector<Tet> tets, const std::vector<FieldShape>& point_fields, const std::vector<FieldShape>& cell_fields) {
    TetMesh m;
    const double* const v = vertex_values;
    const std::size_t t = tets.size();
    m.points.resize(n);
    for (std::size_t i = 0; i < n; ++i) m.points[i] = {v[i * W], v[i * W + 1], v[i * W + 2]};
    std::size_t o = 3;
    for (const auto& shape : point_fields) {
        Field fd{shape.name, shape.components, {}, shape.labels};
        fd.values.resize(n * static_cast<std::size_t>(fd.components));
        for (std::size_t i = 0; i < n; ++i) {
            for (int c = 0; c < fd.components; ++c) fd.values[i * fd.components + c] = v[i * W + o + c];
        }
        o += static_cast<std::size_t>(fd.components);
        m.point_fields.push_back(std::move(fd));
    }
    m.tets = std::move(tets);
    o = 0;
    for (const auto& shape : cell_fields) {
        Field fd{shape.name, shape.components, {}, shape.labels};
        fd.values.resize(t * static_cast<std::size_t>(fd.components));
        for (std::size_t i = 0; i < t; ++i) {
            for (int c = 0; c < fd.components; ++c) fd.values[i * fd.components + c] = cell_values[i * Wc + o + c];
        }
        o += static_cast<std::size_t>(fd.components);
        m.cell_fields.push_back(std::move(fd));
    }
    return m;
}

// `tets`: the state's first tet_count() tets.
TetMesh mesh_with_tets(const codec::ReplayState& s, std::vector<Tet> tets, const std::vector<FieldShape>& point_fields,
                       const std::vector<FieldShape>& cell_fields) {
    return mesh_of_rows(s.vertex_values.data(), static_cast<std::size_t>(s.vertex_count()), s.vertex_width, s.cell_values.data(),
                        s.cell_width, std::move(tets), point_fields, cell_fields);
}

}  // namespace

TetMesh mesh_from_state(const codec::ReplayState& s, const std::vector<FieldShape>& point_fields,
                        const std::vector<FieldShape>& cell_fields) {
    const auto t = static_cast<std::ptrdiff_t>(s.tet_count());
    return mesh_with_tets(s, std::vector<Tet>(s.tets.begin(), s.tets.begin() + t), point_fields, cell_fields);
}

TetMesh coarser_mesh_from_state(const codec::ReplayState& s, std::size_t level, bool coarse_values,
                                const std::vector<FieldShape>& point_fields, const std::vector<FieldShape>& cell_fields) {
    if (level > s.level || s.split_parent.size() != s.level || s.level_tets.size() <= s.level) {
        throw std::logic_error("coarser_mesh_from_state: the state is not at or above the level");
    }
    const std::size_t W = s.vertex_width;
    const std::size_t base = static_cast<std::size_t>(s.vertex_count()) - s.level;
    const auto n = static_cast<VertexId>(base + level);
    const auto t = static_cast<std::size_t>(s.level_tets[level]);
    // The rows as the state has them, copied only where coarse values replace some of them.
    const double* vertex_rows = s.vertex_values.data();
    std::vector<double> rows;
    if (coarse_values) {
        if (s.split_coarse_values.size() != s.level * W) throw std::logic_error("coarser_mesh_from_state: no coarse values");
        rows.assign(s.vertex_values.begin(), s.vertex_values.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(n) * W));
        // From the last split down, so that the earliest one at or after the level is written last.
        for (std::size_t j = s.level; j-- > level;) {
            const VertexId u = s.split_parent[j];
            if (u < n) std::copy_n(s.split_coarse_values.begin() + static_cast<std::ptrdiff_t>(j * W), W, rows.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(u) * W));
        }
        vertex_rows = rows.data();
    }
    std::vector<Tet> tets(s.tets.begin(), s.tets.begin() + static_cast<std::ptrdiff_t>(t));
    for (Tet& tet : tets) {
        for (VertexId& x : tet) {
            while (x >= n) x = s.split_parent[static_cast<std::size_t>(x) - base];
        }
    }
    return mesh_of_rows(vertex_rows, static_cast<std::size_t>(n), W, s.cell_values.data(), s.cell_width, std::move(tets), point_fields,
                        cell_fields);
}

TetMesh take_mesh_from_state(codec::ReplayState& s, const std::vector<FieldShape>& point_fields,
                             const std::vector<FieldShape>& cell_fields) {
    std::vector<Tet> tets = std::move(s.tets);
    s.tets.clear();
    tets.resize(static_cast<std::size_t>(s.tet_count()));
    return mesh_with_tets(s, std::move(tets), point_fields, cell_fields);
}

}  // namespace archive_layout

}  // namespace ptet
