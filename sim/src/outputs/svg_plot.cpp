// outputs/svg_plot.cpp — the SVG plot pieces of report.html (svg_plot.hpp).
#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "mer/sim/outputs/text.hpp"

namespace mer::sim::svg {



// A 1-2-5 step giving about `ticks` intervals over the range.
double tick_step(double span, int ticks) {
  const double raw = span / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

int decimals_for(double step) {
  if (step >= 1.0) return 0;
  return std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

Range data_range(const std::vector<Series>& series, std::size_t axis) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const Series& s : series) {
    for (const auto& p : s.points) {
      if (std::isfinite(p[0]) && std::isfinite(p[1])) {
        lo = std::min(lo, p[axis]);
        hi = std::max(hi, p[axis]);
      }
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi - lo < 1e-9) {
    const double pad = std::max(1.0, std::abs(lo) * 0.1);
    return {lo - pad, hi + pad};
  }
  return {lo, hi};
}

Range nice_range(Range r) {
  const double step = tick_step(r.hi - r.lo, 5);
  return {std::floor(r.lo / step) * step, std::ceil(r.hi / step) * step, step};
}

std::string num(double v, int decimals) { return fixed(v, decimals, "0"); }

// Keeps a polyline's shape with at most ~2 points per pixel column: for each column, the points of
// least and greatest y, in their original order. x must be non-decreasing.
std::vector<std::array<double, 2>> decimate(const std::vector<std::array<double, 2>>& pts, Range xr,
                                            int columns) {
  if (pts.size() <= 2 * static_cast<std::size_t>(columns)) return pts;
  std::vector<std::array<double, 2>> out;
  std::size_t i = 0;
  while (i < pts.size()) {
    if (!std::isfinite(pts[i][0]) || !std::isfinite(pts[i][1])) {
      out.push_back(pts[i]);
      ++i;
      continue;
    }
    const auto col = static_cast<long>(std::floor((pts[i][0] - xr.lo) / (xr.hi - xr.lo) * columns));
    std::size_t lo = i;
    std::size_t hi = i;
    std::size_t j = i;
    while (j < pts.size() && std::isfinite(pts[j][0]) && std::isfinite(pts[j][1]) &&
           std::floor((pts[j][0] - xr.lo) / (xr.hi - xr.lo) * columns) ==
               static_cast<double>(col)) {
      if (pts[j][1] < pts[lo][1]) lo = j;
      if (pts[j][1] > pts[hi][1]) hi = j;
      ++j;
    }
    out.push_back(pts[std::min(lo, hi)]);
    if (lo != hi) out.push_back(pts[std::max(lo, hi)]);
    i = j;
  }
  return out;
}

std::string svg_open(int w, int h, std::string_view title) {
  return "<svg width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) +
         "\" viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) +
         R"(" role="img" aria-label=")" + html_escape(title) + "\">\n<title>" + html_escape(title) +
         "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
}


std::string svg_axes(const Axes& a, std::string_view title, std::string_view xlabel,
                     std::string_view ylabel, bool x_ticks, double x_min_step) {
  std::string s;
  s += "<text x=\"" + std::to_string(a.left) + R"(" y="18" font-size="14" font-weight="bold">)" +
       html_escape(title) + "</text>\n";
  const double ys = a.y.step > 0.0 ? a.y.step : tick_step(a.y.hi - a.y.lo, 5);
  const int yd = decimals_for(ys);
  const double y0 = std::ceil(a.y.lo / ys - 1e-9) * ys;
  for (int k = 0; k <= 100 && y0 + k * ys <= a.y.hi + ys * 1e-6; ++k) {
    const double v = y0 + k * ys;
    const std::string y = num(a.py(v));
    s += "<line x1=\"" + std::to_string(a.left) + "\" x2=\"" + std::to_string(a.left + a.width) + "\" y1=\"";
    s.append(y).append("\" y2=\"").append(y).append(R"(" stroke="#e4e4e4"/>)");
    s += "<text x=\"" + std::to_string(a.left - 6) + "\" y=\"" + num(a.py(v) + 4) +
         R"(" font-size="11" text-anchor="end">)" + num(v, yd) + "</text>\n";
  }
  if (x_ticks) {
    const double xs = std::max(tick_step(a.x.hi - a.x.lo, 8), x_min_step);
    const int xd = decimals_for(xs);
    const double x0 = std::ceil(a.x.lo / xs - 1e-9) * xs;
    for (int k = 0; k <= 100 && x0 + k * xs <= a.x.hi + xs * 1e-6; ++k) {
      const double v = x0 + k * xs;
      s += "<text x=\"" + num(a.px(v)) + "\" y=\"" + std::to_string(a.top + a.height + 16) +
           R"(" font-size="11" text-anchor="middle">)" + num(v, xd) + "</text>";
    }
    s += "\n";
  }
  s += "<rect x=\"" + std::to_string(a.left) + "\" y=\"" + std::to_string(a.top) + "\" width=\"" +
       std::to_string(a.width) + "\" height=\"" + std::to_string(a.height) +
       "\" fill=\"none\" stroke=\"#444\"/>\n";
  s += "<text x=\"" + std::to_string(a.left + a.width / 2) + "\" y=\"" +
       std::to_string(a.top + a.height + 36) + R"(" font-size="12" text-anchor="middle">)" +
       html_escape(xlabel) + "</text>\n";
  s += "<text transform=\"translate(14 " + std::to_string(a.top + a.height / 2) +
       ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">" + html_escape(ylabel) +
       "</text>\n";
  return s;
}

std::string svg_path(const Axes& a, const std::vector<std::array<double, 2>>& pts,
                     const std::string& colour, bool dashed) {
  std::string d;
  bool pen_down = false;
  for (const auto& p : pts) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
      pen_down = false;
      continue;
    }
    d += pen_down ? " L" : (d.empty() ? "M" : " M");
    d += num(a.px(p[0])) + " " + num(a.py(p[1]));
    pen_down = true;
  }
  if (d.empty()) return "";
  return "<path d=\"" + d + R"(" fill="none" stroke=")" + colour + R"(" stroke-width="1.5")" +
         (dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
}


LegendPlacement place_legend(const std::vector<Series>& series) {
  LegendPlacement placement;
  int x = kMarginL;
  int row = 0;
  for (const Series& ser : series) {
    const int w = 24 + 6 * static_cast<int>(ser.label.size()) + 10;  // ~6 px a character at 11 px
    if (x != kMarginL && x + w > kPlotW - kMarginR) {
      x = kMarginL;
      ++row;
    }
    placement.xy.push_back({x, kLegendTop + row * kLegendRowH});
    x += w;
  }
  placement.rows = series.empty() ? 0 : row + 1;
  return placement;
}

// Axes whose top leaves room for the title and the legend rows.
Axes axes_below_legend(const LegendPlacement& legend) {
  Axes a;
  a.top = kLegendTop + std::max(legend.rows - 1, 0) * kLegendRowH + 10;
  return a;
}

std::string svg_legend(const LegendPlacement& legend, const std::vector<Series>& series) {
  std::string s;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const int lx = legend.xy[i][0];
    const int ly = legend.xy[i][1];
    s += "<line x1=\"" + std::to_string(lx) + "\" x2=\"" + std::to_string(lx + 18) + "\" y1=\"" +
         std::to_string(ly - 4) + "\" y2=\"" + std::to_string(ly - 4) + "\" stroke=\"" +
         series[i].colour + R"(" stroke-width="2")" +
         (series[i].dashed ? " stroke-dasharray=\"4 2\"" : "") + "/>";
    s += "<text x=\"" + std::to_string(lx + 22) + "\" y=\"" + std::to_string(ly) +
         R"(" font-size="11">)" + html_escape(series[i].label) + "</text>\n";
  }
  return s;
}

void equalise_aspect(Axes& a) {
  // Same metres per pixel on both axes: widen the tighter range around its centre.
  const double mpp = std::max((a.x.hi - a.x.lo) / a.width, (a.y.hi - a.y.lo) / a.height);
  const double cx = 0.5 * (a.x.lo + a.x.hi);
  const double cy = 0.5 * (a.y.lo + a.y.hi);
  a.x = {cx - 0.5 * mpp * a.width, cx + 0.5 * mpp * a.width};
  a.y = {cy - 0.5 * mpp * a.height, cy + 0.5 * mpp * a.height};
}

std::string line_plot(std::string_view title, std::string_view xlabel, std::string_view ylabel,
                          std::vector<Series> series, bool equal_aspect) {
  const LegendPlacement legend = place_legend(series);
  Axes a = axes_below_legend(legend);
  // Time axes span the data exactly; value axes (and the plane) round out to ticks.
  a.x = equal_aspect ? nice_range(data_range(series, 0)) : data_range(series, 0);
  a.y = nice_range(data_range(series, 1));
  if (equal_aspect) equalise_aspect(a);
  std::string s = svg_open(kPlotW, a.svg_height(), title);
  s += svg_axes(a, title, xlabel, ylabel);
  s += "<g clip-path=\"none\">\n";
  for (Series& ser : series) {
    std::vector<std::array<double, 2>> pts;
    if (equal_aspect) {
      const std::size_t stride = std::max<std::size_t>(1, ser.points.size() / 2000 + 1);
      for (std::size_t i = 0; i < ser.points.size(); i += stride) pts.push_back(ser.points[i]);
      if (!ser.points.empty() && (ser.points.size() - 1) % stride != 0) {
        pts.push_back(ser.points.back());
      }
    } else {
      pts = decimate(ser.points, a.x, a.width);
    }
    s += svg_path(a, pts, ser.colour, ser.dashed);
  }
  s += "</g>\n";
  s += svg_legend(legend, series);
  s += "</svg>\n";
  return s;
}
}  // namespace mer::sim::svg
