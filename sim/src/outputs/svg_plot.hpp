// outputs/svg_plot.hpp (internal) — the SVG plots of report.html: axes with 1-2-5 ticks, polylines
// (NaN breaks a line), legends that wrap, and a line plot put together from them. Text-only, no
// scripts; numbers fixed-point (text.hpp). report_html.cpp uses them; tests/sim tests them alone.
//
//   mer::sim::svg::Series tilt{{{0.0, 1.0}, {1.0, 2.5}}, "#c8372d", "tilt", false};
//   std::string svg = mer::sim::svg::line_plot("Tilt", "time (s)", "tilt (deg)", {tilt}, false);
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

namespace mer::sim::svg {

constexpr int kPlotW = 760;
constexpr int kPlotAreaH = 208;  // the axes' box; the SVG adds the title, legend rows and labels
constexpr int kMarginL = 64;
constexpr int kMarginR = 16;
constexpr int kLegendTop = 34;  // baseline of the first legend row (the title is at 18)
constexpr int kLegendRowH = 15;
constexpr int kMarginB = 44;

struct Series {
  std::vector<std::array<double, 2>> points;  // (x, y); NaN breaks the line
  std::string colour;
  std::string label;
  bool dashed = false;
};

struct Range {
  double lo = 0.0;
  double hi = 1.0;
  double step = 0.0;  // tick spacing when the range was rounded out to ticks; 0: choose one
};

struct Axes {
  Range x;
  Range y;
  int left = kMarginL;
  int top = kLegendTop + 6;
  int width = kPlotW - kMarginL - kMarginR;
  int height = kPlotAreaH;
  [[nodiscard]] int svg_height() const { return top + height + kMarginB; }
  [[nodiscard]] double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * width; }
  [[nodiscard]] double py(double v) const {
    return top + height - (v - y.lo) / (y.hi - y.lo) * height;
  }
};

// Legend entries left to right under the title, wrapping into more rows when needed.
struct LegendPlacement {
  std::vector<std::array<int, 2>> xy;  // line start x, text baseline y, per series
  int rows = 0;
};

// A 1-2-5 step giving about `ticks` intervals over the span.
[[nodiscard]] double tick_step(double span, int ticks);
// Decimals that show a tick step (0 for steps >= 1).
[[nodiscard]] int decimals_for(double step);
// The finite data's range along axis 0 (x) or 1 (y); [0, 1] when there is none, padded when flat.
[[nodiscard]] Range data_range(const std::vector<Series>& series, std::size_t axis);
// The range rounded out to a tick step of about 5 intervals.
[[nodiscard]] Range nice_range(Range r);
// Fixed-point, "0" for NaN/inf.
[[nodiscard]] std::string num(double v, int decimals = 1);
// At most ~2 points per pixel column (the least and greatest y of each), in their order.
[[nodiscard]] std::vector<std::array<double, 2>> decimate(const std::vector<std::array<double, 2>>& pts,
                                                          Range xr, int columns);
[[nodiscard]] std::string svg_open(int w, int h, std::string_view title);
[[nodiscard]] std::string svg_axes(const Axes& a, std::string_view title, std::string_view xlabel,
                                   std::string_view ylabel, bool x_ticks = true,
                                   double x_min_step = 0.0);
[[nodiscard]] std::string svg_path(const Axes& a, const std::vector<std::array<double, 2>>& pts,
                                   const std::string& colour, bool dashed);
[[nodiscard]] LegendPlacement place_legend(const std::vector<Series>& series);
// Axes whose top leaves room for the title and the legend rows.
[[nodiscard]] Axes axes_below_legend(const LegendPlacement& legend);
[[nodiscard]] std::string svg_legend(const LegendPlacement& legend, const std::vector<Series>& series);
// Widens the tighter of the two ranges about its centre so that both axes have the same units
// per pixel (maps, the plane).
void equalise_aspect(Axes& a);
// A whole line plot. Time axes span the data exactly; value axes (and the plane, with
// equal_aspect: the same metres per pixel on both axes) round out to ticks.
[[nodiscard]] std::string line_plot(std::string_view title, std::string_view xlabel,
                                    std::string_view ylabel, std::vector<Series> series,
                                    bool equal_aspect);

}  // namespace mer::sim::svg
