#include "quality/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace ptet {

namespace {

const char* const kPalette[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};

std::string escape(const std::string& s) {
    std::string out;
    for (const char c : s) {
        switch (c) {
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '&': out += "&amp;"; break;
            case '"': out += "&quot;"; break;
            default: out += c;
        }
    }
    return out;
}

std::string fmt(double x, int precision = 4) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, x);
    return buffer;
}

// A tick label: plain for ordinary magnitudes, 1e-05 style otherwise.
std::string tick_label(double x) {
    if (x == 0) return "0";
    const double a = std::abs(x);
    if (a >= 1e-3 && a < 1e6) return fmt(x, 6);
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.0e", x);
    return buffer;
}

struct Axis {
    bool log = false;
    double lo = 0, hi = 1;  // in data units (log10 units when log)
    std::vector<double> ticks;  // in data units (not log)

    double to_unit(double v) const {  // 0..1 along the axis
        const double t = log ? std::log10(v) : v;
        return hi > lo ? (t - lo) / (hi - lo) : 0.5;
    }
};

bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

Axis make_axis(const std::vector<double>& values, bool log) {
    Axis axis;
    axis.log = log;
    double lo = INFINITY, hi = -INFINITY;
    for (const double v : values) {
        if (!usable(v, log)) continue;
        const double t = log ? std::log10(v) : v;
        lo = std::min(lo, t);
        hi = std::max(hi, t);
    }
    if (!(lo <= hi)) {
        lo = 0;
        hi = 1;
    }
    if (log) {
        lo = std::floor(lo);
        hi = std::ceil(hi);
        if (hi <= lo) hi = lo + 1;
        const int decades = static_cast<int>(hi - lo);
        const int step = std::max(1, decades / 8);
        for (int e = static_cast<int>(lo); e <= static_cast<int>(hi); e += step) axis.ticks.push_back(std::pow(10.0, e));
        // Few decades: label 2 and 5 too.
        if (decades <= 2) {
            for (int e = static_cast<int>(lo); e < static_cast<int>(hi); ++e) {
                axis.ticks.push_back(2 * std::pow(10.0, e));
                axis.ticks.push_back(5 * std::pow(10.0, e));
            }
            std::sort(axis.ticks.begin(), axis.ticks.end());
        }
    } else {
        if (hi == lo) {
            const double pad = lo != 0 ? std::abs(lo) * 0.1 : 1.0;
            lo -= pad;
            hi += pad;
        }
        const double raw = (hi - lo) / 6.0;
        const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
        double step = magnitude;
        for (const double m : {1.0, 2.0, 5.0, 10.0}) {
            step = m * magnitude;
            if (step >= raw) break;
        }
        lo = std::floor(lo / step) * step;
        hi = std::ceil(hi / step) * step;
        for (double t = lo; t <= hi + step * 1e-9; t += step) axis.ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
    }
    axis.lo = lo;
    axis.hi = hi;
    return axis;
}

void draw_plot(std::ostringstream& o, const Plot& plot, int width, int height, int top) {
    const int left = 84, right = 24, title_h = 34, bottom = 56;
    const int pw = width - left - right, ph = height - title_h - bottom;
    const int x0 = left, y0 = top + title_h;  // top-left corner of the plotting area

    std::vector<double> xs, ys;
    for (const auto& s : plot.series) {
        xs.insert(xs.end(), s.x.begin(), s.x.end());
        ys.insert(ys.end(), s.y.begin(), s.y.end());
    }
    const Axis ax = make_axis(xs, plot.log_x), ay = make_axis(ys, plot.log_y);
    const auto px = [&](double v) { return x0 + ax.to_unit(v) * pw; };
    const auto py = [&](double v) { return y0 + (1.0 - ay.to_unit(v)) * ph; };

    o << "<text x=\"" << width / 2 << "\" y=\"" << top + 22 << "\" text-anchor=\"middle\" font-size=\"16\">"
      << escape(plot.title) << "</text>\n";
    o << "<rect x=\"" << x0 << "\" y=\"" << y0 << "\" width=\"" << pw << "\" height=\"" << ph
      << "\" fill=\"none\" stroke=\"#333\"/>\n";
    for (const double t : ax.ticks) {
        const double x = px(t);
        if (x < x0 - 0.5 || x > x0 + pw + 0.5) continue;
        o << "<line x1=\"" << fmt(x, 7) << "\" y1=\"" << y0 << "\" x2=\"" << fmt(x, 7) << "\" y2=\"" << y0 + ph
          << "\" stroke=\"#ddd\"/>\n";
        o << "<text x=\"" << fmt(x, 7) << "\" y=\"" << y0 + ph + 18 << "\" text-anchor=\"middle\" font-size=\"12\">"
          << tick_label(t) << "</text>\n";
    }
    for (const double t : ay.ticks) {
        const double y = py(t);
        if (y < y0 - 0.5 || y > y0 + ph + 0.5) continue;
        o << "<line x1=\"" << x0 << "\" y1=\"" << fmt(y, 7) << "\" x2=\"" << x0 + pw << "\" y2=\"" << fmt(y, 7)
          << "\" stroke=\"#ddd\"/>\n";
        o << "<text x=\"" << x0 - 6 << "\" y=\"" << fmt(y + 4, 7) << "\" text-anchor=\"end\" font-size=\"12\">"
          << tick_label(t) << "</text>\n";
    }
    o << "<text x=\"" << x0 + pw / 2 << "\" y=\"" << y0 + ph + 42 << "\" text-anchor=\"middle\" font-size=\"13\">"
      << escape(plot.x_label) << "</text>\n";
    o << "<text transform=\"translate(" << 18 << "," << y0 + ph / 2
      << ") rotate(-90)\" text-anchor=\"middle\" font-size=\"13\">" << escape(plot.y_label) << "</text>\n";

    for (std::size_t i = 0; i < plot.series.size(); ++i) {
        const auto& s = plot.series[i];
        const std::string color = s.color.empty() ? kPalette[i % 6] : s.color;
        std::vector<std::pair<double, double>> pts;
        for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
            if (usable(s.x[k], plot.log_x) && usable(s.y[k], plot.log_y)) pts.emplace_back(px(s.x[k]), py(s.y[k]));
        }
        if (!pts.empty()) {
            o << "<polyline fill=\"none\" stroke=\"" << escape(color) << "\" stroke-width=\"2\" points=\"";
            for (const auto& p : pts) o << fmt(p.first, 7) << "," << fmt(p.second, 7) << " ";
            o << "\"/>\n";
            if (s.markers && pts.size() <= 400) {
                for (const auto& p : pts)
                    o << "<circle cx=\"" << fmt(p.first, 7) << "\" cy=\"" << fmt(p.second, 7) << "\" r=\"3.5\" fill=\""
                      << escape(color) << "\"/>\n";
            }
        }
        // Legend, top right inside the plotting area.
        const int ly = y0 + 18 + static_cast<int>(i) * 18;
        const int lx = x0 + pw - 190;
        o << "<line x1=\"" << lx << "\" y1=\"" << ly - 4 << "\" x2=\"" << lx + 24 << "\" y2=\"" << ly - 4
          << "\" stroke=\"" << escape(color) << "\" stroke-width=\"2\"/>\n";
        o << "<text x=\"" << lx + 30 << "\" y=\"" << ly << "\" font-size=\"12\">" << escape(s.label) << "</text>\n";
    }
}

}  // namespace

std::string svg_plots(const std::vector<Plot>& plots, int width, int height) {
    std::ostringstream o;
    const int total = height * static_cast<int>(std::max<std::size_t>(1, plots.size()));
    o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << total
      << "\" viewBox=\"0 0 " << width << " " << total << "\" font-family=\"sans-serif\">\n";
    o << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
    for (std::size_t i = 0; i < plots.size(); ++i) draw_plot(o, plots[i], width, height, static_cast<int>(i) * height);
    o << "</svg>\n";
    return o.str();
}

std::string svg_level_curves(const LevelCurves& curves, const std::string& title) {
    Plot error{title + ": field error bound against tet count", "tets", "field error / field range", true, true, {}};
    for (std::size_t f = 0; f < curves.field_error.size(); ++f) {
        PlotSeries s;
        s.label = f < curves.field_names.size() ? curves.field_names[f] : "field " + std::to_string(f);
        s.x = curves.tets;
        s.y = curves.field_error[f];
        s.markers = false;
        error.series.push_back(std::move(s));
    }
    Plot volume{title + ": volume change against tet count", "tets", "volume change (%)", true, false, {}};
    PlotSeries v;
    v.label = "volume change";
    v.color = "#2ca02c";
    v.x = curves.tets;
    for (const double c : curves.volume_change) v.y.push_back(100.0 * c);
    v.markers = false;
    volume.series.push_back(std::move(v));
    return svg_plots({error, volume});
}

std::vector<std::size_t> sample_levels(std::size_t levels, std::size_t count) {
    std::vector<std::size_t> out;
    if (levels == 0) return out;
    count = std::max<std::size_t>(count, 2);
    if (levels <= count) {
        for (std::size_t i = 0; i < levels; ++i) out.push_back(i);
        return out;
    }
    const double top = std::log(static_cast<double>(levels));  // log(last + 1)
    for (std::size_t k = 0; k < count; ++k) {
        const double t = top * static_cast<double>(k) / static_cast<double>(count - 1);
        auto level = static_cast<std::size_t>(std::llround(std::exp(t) - 1.0));
        level = std::min(level, levels - 1);
        if (out.empty() || level > out.back()) out.push_back(level);
    }
    if (out.back() != levels - 1) out.push_back(levels - 1);
    return out;
}

}  // namespace ptet
