#pragma once
// The ptet archive: one HDF5 file holding a whole progressive tetrahedralization, from which
// any level is extracted by a bounded replay or cut. spec/FORMAT.md is the contract; this is the
// reader of format versions 1 to 6 and the writer of versions 5.1 and 6.0 (5.2 and 6.1 with labels).
#include "common/error.h"
#include "mesh/tet_mesh.h"
#include "progressive/progressive.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ptet {

// The writer writes format 6.0 when it stores the finest level (vsplit stream 5, checkpoint 3,
// the input's tet order in its table only), else 5.1 (the same, the input's tet order in the
// vsplit stream, nothing of the finest level stored), which a 5.0 reader reads too. The reader
// reads majors 1 to 6 and refuses any other. Newer minors are read for what this reader knows.
constexpr int kArchiveFormatMajor = 6;
constexpr int kArchiveFormatMinor = 0;
constexpr int kReplayArchiveFormatMajor = 5;  // without the finest level stored
constexpr int kReplayArchiveFormatMinor = 1;
// One minor higher (6.1, 5.2) when the archive names values of a field (/ptet/point_fields/<i>/labels,
// /ptet/cell_fields/<i>/labels): an archive that names none stays at the lower minor, byte for
// byte what it was, and a reader of that minor reads the rest of one that does.
constexpr int kLabelsMinorStep = 1;
// Three minors higher (6.3, 5.4) when the archive holds the input's tagged triangles
// (/ptet/triangles) and every checkpoint's vertex of each of their corners, labels or not; the
// same rule: without them it stays as it was. (6.2 and 5.3 held the triangles without those.)
constexpr int kTrianglesMinorStep = 3;
constexpr int kFirstArchiveFormatMajor = 1;

struct ArchiveOptions {
    std::string creator = "ptet 0.1.0";
    std::string input_name;  // the input file, as given
    // Every simplification parameter, as name and text value (stored as attributes).
    std::vector<std::pair<std::string, std::string>> parameters;
    std::int64_t preview_tets = -1;  // the /VTKHDF level: the smallest with this many tets; -1: 1 % of the input
    int quantize_bits = 0;           // 0: lossless; 1..52: coordinates and fields on a uniform grid
    std::size_t splits_per_chunk = 4096;
    // Checkpoints at the first chunk boundary at or above the level holding each of these
    // fractions of the input's tets. Every level below a checkpoint is cut from it, with no
    // replay (spec/FORMAT.md 5), and levels above it replay from there. A checkpoint costs 3 to 4
    // bytes per tet it holds. The default keeps one of about a fifth of the input: the most that
    // keeps the 1.18M-tet blade's lossless archive under half of VTK's zlib VTU (0.489 of it; one
    // of a quarter makes it 0.503), and it cuts every level up to it at VTK's speed or better
    // (bench/RESULTS.md, "The default checkpoint at a fifth").
    std::vector<double> checkpoint_fractions = {0.2};
    // Tets per checkpoint block, each decodable on its own (so on several threads).
    std::size_t checkpoint_block_tets = 4096;
    // Levels per HDF5 chunk of the level index's tet counts: choosing a level by its tets, and
    // planning its extraction, decodes the chunk or two near it (4 KiB each by default).
    std::size_t level_index_block = 512;
    // The finest level as a checkpoint too, with the input order as tables (format 6.0): every
    // level is then cut, never replayed, at 6.0 to 6.5 bytes more per input tet (spec/FORMAT.md 4.12).
    bool finest_checkpoint = false;
    // Threads to encode with: 1, or 2 (the chunks in two runs at once); 0 for two when the
    // hierarchy is big. The bytes are the same.
    unsigned threads = 0;

    // `ptet simplify --fast-levels`: the finest level stored, and checkpoints at about 10 % and
    // 30 % (a level cut from the finest level decodes the heads of every split; the one at 30 %
    // keeps that for the levels above it).
    void use_fast_levels() {
        finest_checkpoint = true;
        checkpoint_fractions = {0.1, 0.3};
    }
};

// Writes `progressive` to `path` through a temporary file renamed at the end. Throws
// ptet::Error on I/O failure, std::logic_error if `progressive` is inconsistent.
void write_archive(const std::string& path, const Progressive& progressive, const ArchiveOptions& options = {});

// The grid a quantized archive puts `progressive` on (what reading it back gives): values
// snapped per column. Lossless (bits 0) returns the input unchanged.
Progressive quantized_progressive(const Progressive& progressive, int bits);

struct LevelInfo {
    std::int64_t vertices = 0;
    std::int64_t tets = 0;
    double volume_change = 0;          // (volume of this level - volume of the finest) / volume of the finest
    std::vector<double> field_error;   // per point field: the collapse error bound (spec/FORMAT.md)
};

struct ArchiveSummary {
    int version_major = 0, version_minor = 0;
    std::string creator, input_name, placement;
    std::vector<std::pair<std::string, std::string>> parameters;
    std::int64_t input_vertices = 0, input_tets = 0;
    std::int64_t base_vertices = 0, base_tets = 0;
    std::int64_t levels = 0, chunks = 0, preview_level = 0, preview_tets = 0;
    std::vector<std::int64_t> checkpoint_levels;  // the finest's last, if stored
    bool finest_checkpoint = false;
    std::uint64_t finest_checkpoint_bytes = 0;    // it and the input id tables (in checkpoint_bytes)
    int quantize_bits = 0;
    std::vector<double> error_bounds;  // per vertex column (x, y, z, point components), 0 if lossless
    struct FieldInfo {
        std::string name;
        int components = 1;
        bool cell = false;
        std::vector<FieldLabel> labels = {};  // names of its values
    };
    std::vector<FieldInfo> fields;
    // Bytes in the file, by region (dataset storage after filters).
    std::uint64_t file_bytes = 0, base_bytes = 0, vsplit_bytes = 0, checkpoint_bytes = 0, index_bytes = 0,
                  preview_bytes = 0, metadata_bytes = 0, triangle_bytes = 0;
    std::int64_t triangles = 0;  // the input's tagged triangles (/ptet/triangles)
    // Vsplit bytes by section: header, heads, vertex values, topology, cell values, input order.
    std::vector<std::uint64_t> vsplit_section_bytes;
};

struct VerifyReport {
    std::vector<std::string> problems;  // empty when everything holds
    std::vector<std::string> checked;   // what was checked, one line each
    bool ok() const { return problems.empty(); }
};

// How an extraction reaches a level in the archive's order (spec/FORMAT.md 5): as stored (the
// base or a checkpoint), by a replay from the stored level `from` below it, or cut from the
// checkpoint at level `from` above it.
struct LevelRoute {
    enum Kind { stored, replay, cut };
    Kind kind = stored;
    std::size_t from = 0;
};

class Archive {
public:
    // Reads the metadata, the chunk table and the checkpoint list; throws ptet::Error if the
    // file is not a ptet archive, has a newer major version, or is inconsistent.
    static Archive open(const std::string& path);

    const std::string& path() const { return path_; }
    std::size_t levels() const { return static_cast<std::size_t>(splits_) + 1; }
    std::size_t finest_level() const { return static_cast<std::size_t>(splits_); }
    LevelInfo level_info(std::size_t level) const;

    // The smallest level with at least `tets` tets (the finest if none has that many).
    std::size_t level_with_tets(std::int64_t tets) const;
    // The level whose tet count is nearest to ratio * input tets (ratio in (0, 1]).
    std::size_t level_for_ratio(double ratio) const;
    // The coarsest level whose every point-field error is at most `error`.
    std::size_t level_for_field_error(double error) const;

    // Level `level`; the finest level comes in the input's own order (equal to the input),
    // coarser levels in the archive's order (vertex i of level k is vertex i of every finer one).
    // Every level carries the input's tagged triangles as they are at that level
    // (mesh/level_triangles.h), as extract_level gives them.
    TetMesh extract(std::size_t level) const;
    // Several levels, each as extract() gives it, handed to `each` in increasing order (each
    // level once). One replay serves the levels it passes: the levels a replay reaches are
    // decoded as far as the highest of them once, not once each.
    void extract_levels(std::vector<std::size_t> levels, const std::function<void(std::size_t level, TetMesh mesh)>& each) const;
    // Level `level` in the archive's order, the finest included.
    TetMesh extract_renumbered(std::size_t level) const;
    // The route extract_renumbered takes (extract takes it too, but for the finest level, which
    // in the input's order comes from the finest checkpoint and the tables if they are stored,
    // else from a replay from the base).
    LevelRoute route_to(std::size_t level) const;
    // Everything: the Progressive the archive was written from (after quantization), replayed
    // from the base (format 6: with the input tet order from its table).
    Progressive read_progressive() const;

    // Every checksum, every chunk decoded, every checkpoint and the preview against the
    // replay, the level index against the replay; with `original` the finest level against it.
    VerifyReport verify(const TetMesh* original = nullptr) const;
    ArchiveSummary summary() const;

    struct Impl;
    Archive(const Archive&) = delete;
    Archive(Archive&&) noexcept;
    ~Archive();

private:
    Archive();
    std::string path_;
    std::int64_t splits_ = 0;
    std::unique_ptr<Impl> impl_;
};

Archive open_archive(const std::string& path);

// Whether `path` names an archive by its extension (.ptet.h5, or .h5 / .hdf5 in general).
bool is_archive_path(const std::string& path);

}  // namespace ptet
