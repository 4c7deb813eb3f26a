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

}  // namespace ptet
