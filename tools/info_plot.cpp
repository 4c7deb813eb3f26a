// `ptet info ARCHIVE --plot FILE.svg`: the level index drawn as curves, so that a level can be
// picked by looking: each point field's error bound and the volume change (spec/FORMAT.md
// defines both) against the tet count, over a log-spaced sample of the levels.
#include "common/atomic_file.h"
#include "common/error.h"
#include "format/archive.h"
#include "quality/svg_plot.h"
#include "tools/command.h"

#include <filesystem>
#include <fstream>

namespace ptet::tools {

void write_archive_plot(const std::string& archive_path, const std::string& svg_path) {
    const Archive archive = open_archive(archive_path);
    const ArchiveSummary summary = archive.summary();
    LevelCurves curves;
    for (const auto& f : summary.fields)
        if (!f.cell) curves.field_names.push_back(f.name);
    curves.field_error.resize(curves.field_names.size());
    for (const std::size_t level : sample_levels(archive.levels())) {
        const LevelInfo info = archive.level_info(level);
        curves.tets.push_back(static_cast<double>(info.tets));
        curves.volume_change.push_back(info.volume_change);
        for (std::size_t f = 0; f < curves.field_error.size(); ++f)
            curves.field_error[f].push_back(f < info.field_error.size() ? info.field_error[f] : NAN);
    }
    AtomicFile out(svg_path);
    {
        std::ofstream file(out.temp_path(), std::ios::binary);
        file << svg_level_curves(curves, std::filesystem::path(archive_path).filename().string());
        if (!file) throw Error(svg_path + ": could not write the plot");
    }
    out.commit();
}

}  // namespace ptet::tools
