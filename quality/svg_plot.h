#pragma once
// Line plots as standalone SVG text: field error against tet count in the benchmarks, and
// the per-level curves of `ptet info ARCHIVE --plot`. No plotting library; axes with ticks
// at 1-2-5 steps (linear) or powers of ten (logarithmic), a legend, and one polyline with
// point markers per series.
#include <string>
#include <vector>

namespace ptet {

struct PlotSeries {
    std::string label;
    std::string color;        // any SVG colour ("#1f77b4", "crimson"); "" picks one
    std::vector<double> x, y; // equal lengths; non-finite points (and <= 0 on a log axis) are skipped
    bool markers = true;
};

struct Plot {
    std::string title;
    std::string x_label, y_label;
    bool log_x = false, log_y = false;
    std::vector<PlotSeries> series;
};

// One SVG document holding the plots stacked top to bottom, each `width` x `height` pixels.
std::string svg_plots(const std::vector<Plot>& plots, int width = 760, int height = 440);

// The curves of `ptet info ARCHIVE --plot`: for a sample of levels, each point field's error
// figure and the volume change, against the level's tet count.
struct LevelCurves {
    std::vector<double> tets;                      // per sampled level
    std::vector<std::string> field_names;
    std::vector<std::vector<double>> field_error;  // [field][sampled level]
    std::vector<double> volume_change;             // per sampled level, a fraction (0.01 = 1 %)
};
// Two stacked plots: field error (log-log) and volume change in percent (log tets).
std::string svg_level_curves(const LevelCurves& curves, const std::string& title);

// At most `count` (>= 2) level indices out of [0, levels), increasing, always with the first
// and the last, spaced evenly on a logarithmic scale of level + 1 so that coarse levels
// (few tets, fast-changing figures) are sampled as densely as fine ones.
std::vector<std::size_t> sample_levels(std::size_t levels, std::size_t count = 400);

}  // namespace ptet
