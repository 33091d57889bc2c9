// outputs/step_figure.cpp — report.html's Figure-3 drawings (outputs/step_figure.hpp).
#include "step_figure.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <utility>

#include "mer/platform/math.hpp"
#include "mer/sim/outputs/text.hpp"
#include "svg_plot.hpp"

namespace mer::sim::svg {

namespace {

constexpr int kTitleH = 20;      // the caption row above the map
constexpr int kMapPx = 320;      // the map's longer side
constexpr int kLegendX = kMapPx + 12;
constexpr int kWidth = 480;
constexpr int kStripLabelW = 62;
constexpr int kStripRowH = 11;
constexpr double kTurnRay_m = 0.9;          // a point turn: a ray of this length at its new heading
constexpr int kArcSamples = 9;              // points per drawn arc
constexpr double kFootprintLength_m = 1.25; // paper §1: wheels 1.25 m front to back, 1 m apart
constexpr double kFootprintWidth_m = 1.0;
constexpr double kRoverDiscRadius_m = 1.3;  // the paper's 2.6 m disc
constexpr const char* kChosen = "#e000e0";
constexpr const char* kVetoed = "#000";
constexpr const char* kBlocked = "#555";

// The vote scale: pale blue (0) to dark blue (1), so it reads over the green-to-red map.
std::string vote_colour(double v) {
  const double t = std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 0.0;
  constexpr std::array<int, 3> lo = {0xc6, 0xdb, 0xef};
  constexpr std::array<int, 3> hi = {0x08, 0x30, 0x6b};
  std::array<char, 8> out{};
  std::array<int, 3> c{};
  for (std::size_t k = 0; k < 3; ++k) c[k] = static_cast<int>(std::lround(lo[k] + (hi[k] - lo[k]) * t));
  std::snprintf(out.data(), out.size(), "#%02x%02x%02x", c[0], c[1], c[2]);
  return out.data();
}

struct Frame {
  double origin_x_m = 0.0;
  double top_y_m = 0.0;  // world y of the map's top edge
  double px_per_m = 1.0;
  [[nodiscard]] double px(double x_m) const { return (x_m - origin_x_m) * px_per_m; }
  [[nodiscard]] double py(double y_m) const { return kTitleH + (top_y_m - y_m) * px_per_m; }
  [[nodiscard]] std::string xy(double x_m, double y_m) const { return num(px(x_m)) + "," + num(py(y_m)); }
};

// Points along a candidate from pose X: an arc (forward or backing up) sampled evenly, a point
// turn as a ray along its new heading; nothing for other kinds.
std::vector<std::array<double, 2>> path_points(const kernel::Pose2& X, const kernel::Primitive& p) {
  std::vector<std::array<double, 2>> pts;
  switch (p.kind) {
    case kernel::PrimitiveKind::turn_in_place: {
      const double h = X.heading_rad + p.turn_rad;
      pts = {{X.x_m, X.y_m}, {X.x_m + kTurnRay_m * std::cos(h), X.y_m + kTurnRay_m * std::sin(h)}};
      return pts;
    }
    case kernel::PrimitiveKind::steer:
    case kernel::PrimitiveKind::cal_steering: return pts;
    case kernel::PrimitiveKind::arc: break;
  }
  const double k = p.curvature_per_m;
  for (int i = 0; i < kArcSamples; ++i) {
    const double s = p.length_m * i / (kArcSamples - 1);
    if (std::fabs(k) < 1e-9) {
      pts.push_back({X.x_m + s * std::cos(X.heading_rad), X.y_m + s * std::sin(X.heading_rad)});
    } else {
      pts.push_back({X.x_m + (std::sin(X.heading_rad + k * s) - std::sin(X.heading_rad)) / k,
                     X.y_m + (std::cos(X.heading_rad) - std::cos(X.heading_rad + k * s)) / k});
    }
  }
  return pts;
}

std::string describe(const kernel::Primitive& p) {
  switch (p.kind) {
    case kernel::PrimitiveKind::turn_in_place: return "point turn " + num(math::rad_to_deg(p.turn_rad), 0) + "°";
    case kernel::PrimitiveKind::arc:
      return std::string(p.length_m < 0.0 ? "back-up arc" : "arc") + " κ " + num(p.curvature_per_m, 3) + " /m, " +
             num(p.length_m, 2) + " m";
    case kernel::PrimitiveKind::steer:
    case kernel::PrimitiveKind::cal_steering: break;
  }
  return std::string(name(p.kind));
}

std::string tooltip(const StepFigure& f, std::size_t i) {
  const platform::CandidateVote& v = f.drawing.candidates[i];
  std::string t = "#";  // (appended piecewise: GCC 12's -Wrestrict misfires on "#" + to_string)
  t.append(std::to_string(i)).append(" ").append(describe(v.primitive));
  if (f.drawing.directed) return t + " (guarded: the kernel judges it)";
  t += ": obstacle " + num(v.obstacle, 3) + ", waypoint " + num(v.waypoint, 3) + ", merged " + num(v.merged, 3);
  if (v.vetoed) t += ", vetoed by the kernel";
  if (std::cmp_equal(i, f.drawing.chosen)) t += ", chosen";
  return t;
}

// The rover at the plan's pose: its 2.6 m disc (dashed), wheel footprint and heading.
std::string rover_marker(const Frame& fr, const kernel::Pose2& X) {
  const double c = std::cos(X.heading_rad);
  const double s = std::sin(X.heading_rad);
  const double hl = 0.5 * kFootprintLength_m;
  const double hw = 0.5 * kFootprintWidth_m;
  std::string pts;
  for (const auto& [a, b] : std::array<std::array<double, 2>, 4>{{{hl, hw}, {-hl, hw}, {-hl, -hw}, {hl, -hw}}}) {
    if (!pts.empty()) pts += ' ';
    pts += fr.xy(X.x_m + c * a - s * b, X.y_m + s * a + c * b);
  }
  std::string out = "<circle cx=\"" + num(fr.px(X.x_m)) + "\" cy=\"" + num(fr.py(X.y_m)) + "\" r=\"" +
                    num(kRoverDiscRadius_m * fr.px_per_m) +
                    R"(" fill="none" stroke="#fff" stroke-width="1" stroke-dasharray="4 3"/>)" + "\n";
  out += "<polygon points=\"" + pts + R"(" fill="none" stroke="#fff" stroke-width="2"/>)";
  out += "<polygon points=\"" + pts + R"(" fill="none" stroke="#000" stroke-width="0.8"/>)";
  out += "<line x1=\"" + num(fr.px(X.x_m)) + "\" y1=\"" + num(fr.py(X.y_m)) + "\" x2=\"" +
         num(fr.px(X.x_m + hl * c)) + "\" y2=\"" + num(fr.py(X.y_m + hl * s)) +
         R"(" stroke="#000" stroke-width="2"/>)" + "\n";
  return out;
}

// The best merged vote of a plan (the colour scale's top; 1 when none is positive).
double best_merged(const StepFigure& f) {
  double best = 0.0;
  for (const platform::CandidateVote& v : f.drawing.candidates) best = std::max(best, v.merged);
  return best > 0.0 ? best : 1.0;
}

// One candidate path: its polyline, its tooltip, and a cross at its end when vetoed.
std::string candidate_path(const Frame& fr, const StepFigure& f, std::size_t i) {
  const platform::CandidateVote& v = f.drawing.candidates[i];
  const auto pts = path_points(f.drawing.pose, v.primitive);
  if (pts.size() < 2) return {};
  const bool chosen = std::cmp_equal(i, f.drawing.chosen);
  std::string style;
  if (chosen) {
    style = std::string("stroke=\"") + kChosen + R"(" stroke-width="4")";
  } else if (v.vetoed) {
    style = std::string("stroke=\"") + kVetoed + R"(" stroke-width="2" stroke-dasharray="5 3")";
  } else if (!(v.merged > 0.0) && !f.drawing.directed) {
    style = std::string("stroke=\"") + kBlocked + R"(" stroke-width="1" stroke-dasharray="1 3")";
  } else {
    style = "stroke=\"" + vote_colour(v.merged / best_merged(f)) + R"(" stroke-width="2")";
  }
  std::string line;
  for (const auto& p : pts) {
    if (!line.empty()) line += ' ';
    line += fr.xy(p[0], p[1]);
  }
  std::string out = "<polyline points=\"" + line + R"(" fill="none" )" + style + "><title>" +
                    html_escape(tooltip(f, i)) + "</title></polyline>";
  if (v.vetoed) {
    const double x = fr.px(pts.back()[0]);
    const double y = fr.py(pts.back()[1]);
    out += "<path d=\"M" + num(x - 4) + "," + num(y - 4) + "l8,8m0,-8l-8,8\" stroke=\"" + kVetoed +
           R"(" stroke-width="2"/>)";
  }
  return out + "\n";
}

// The votes per candidate, in candidate order: obstacle and waypoint on the 0–1 scale, merged on
// the scale of the plan's best merged vote (as the paths); the chosen column framed in magenta,
// vetoed merged cells black.
std::string vote_strip(const StepFigure& f, int top) {
  const auto& cands = f.drawing.candidates;
  const double w = static_cast<double>(kWidth - kStripLabelW - 4) / static_cast<double>(std::max<std::size_t>(cands.size(), 1));
  std::string out;
  const std::array<const char*, 3> labels = {"obstacle", "waypoint", "merged"};
  for (std::size_t row = 0; row < labels.size(); ++row) {
    const int y = top + static_cast<int>(row) * kStripRowH;
    out += R"(<text x="0" y=")" + std::to_string(y + kStripRowH - 2) + R"(" font-size="10">)" + labels[row] + "</text>";
    for (std::size_t i = 0; i < cands.size(); ++i) {
      const platform::CandidateVote& v = cands[i];
      const double value = row == 0 ? v.obstacle : (row == 1 ? v.waypoint : v.merged / best_merged(f));
      const std::string fill = row == 2 && v.vetoed ? std::string(kVetoed) : vote_colour(value);
      out += "<rect x=\"" + num(kStripLabelW + w * static_cast<double>(i)) + "\" y=\"" + std::to_string(y) +
             "\" width=\"" + num(w) + "\" height=\"" + std::to_string(kStripRowH - 1) + "\" fill=\"" + fill + "\"/>";
    }
    out += "\n";
  }
  if (f.drawing.chosen >= 0) {
    out += "<rect x=\"" + num(kStripLabelW + w * f.drawing.chosen) + "\" y=\"" + std::to_string(top) +
           "\" width=\"" + num(w) + "\" height=\"" + std::to_string(3 * kStripRowH - 1) + R"(" fill="none" stroke=")" +
           kChosen + "\" stroke-width=\"1.5\"/>\n";
  }
  return out;
}

std::string legend(bool directed) {
  struct Key {
    const char* colour;
    const char* dash;
    double width;
    const char* text;
  };
  const std::array<Key, 5> keys = {{{kChosen, "", 4, "chosen"},
                                    {"#08306b", "", 2, "best merged vote"},
                                    {"#c6dbef", "", 2, "merged vote near 0"},
                                    {kVetoed, "5 3", 2, "vetoed (kernel)"},
                                    {kBlocked, "1 3", 1, "blocked (map)"}}};
  std::string out;
  int y = kTitleH + 14;
  for (const Key& k : keys) {
    if (directed && k.colour != kChosen) continue;
    out += "<line x1=\"" + std::to_string(kLegendX) + "\" x2=\"" + std::to_string(kLegendX + 22) + "\" y1=\"" +
           std::to_string(y - 4) + "\" y2=\"" + std::to_string(y - 4) + "\" stroke=\"" + k.colour +
           "\" stroke-width=\"" + num(k.width) + "\"" +
           (k.dash[0] != '\0' ? std::string(" stroke-dasharray=\"") + k.dash + "\"" : std::string()) + "/>";
    out += "<text x=\"" + std::to_string(kLegendX + 27) + "\" y=\"" + std::to_string(y) + R"(" font-size="10">)" +
           (directed ? "directed step" : k.text) + "</text>\n";
    y += 14;
  }
  out += "<text x=\"" + std::to_string(kLegendX) + "\" y=\"" + std::to_string(y + 6) +
         R"(" font-size="10">map: green safe,</text>)";
  out += "<text x=\"" + std::to_string(kLegendX) + "\" y=\"" + std::to_string(y + 19) +
         R"(" font-size="10">red obstacle, grey unknown</text>)" + "\n";
  return out;
}

}  // namespace

std::vector<std::size_t> figures_to_draw(std::size_t count, std::size_t cap) {
  std::vector<std::size_t> out;
  if (count == 0 || cap == 0) return out;
  if (count <= cap) {
    for (std::size_t i = 0; i < count; ++i) out.push_back(i);
    return out;
  }
  if (cap == 1) return {count - 1};
  for (std::size_t k = 0; k < cap; ++k) out.push_back(k * (count - 1) / (cap - 1));  // 0 … count − 1
  return out;
}

std::string step_figure(const StepFigure& f, std::span<const std::uint8_t> map_png) {
  const MapLayer& m = f.map;
  const double w_m = m.cols * m.cell_m;
  const double h_m = m.rows * m.cell_m;
  const double extent = std::max(w_m, h_m);
  const Frame fr{m.origin_x_m, m.origin_y_m + h_m, extent > 0.0 ? kMapPx / extent : 1.0};
  const bool votes = !f.drawing.directed && !f.drawing.candidates.empty();
  const int strip_top = kTitleH + kMapPx + 8;
  const int height = strip_top + (votes ? 3 * kStripRowH + 4 : 0);
  std::string s = svg_open(kWidth, height, "Terrain assessment and path selection at t = " + num(f.t_s, 2) + " s");
  s += R"(<text x="0" y="14" font-size="12">t = )" + num(f.t_s, 2) + " s, pose (" + num(f.drawing.pose.x_m, 2) +
       ", " + num(f.drawing.pose.y_m, 2) + ") m, heading " + num(math::rad_to_deg(f.drawing.pose.heading_rad), 1) +
       "°</text>\n";
  s += R"(<svg x="0" y=")" + std::to_string(kTitleH) + "\" width=\"" + std::to_string(kMapPx) + "\" height=\"" +
       std::to_string(kMapPx) + R"(" overflow="hidden"><g transform="translate(0,)" + std::to_string(-kTitleH) + ")\">";
  s += R"(<rect x="0" y=")" + std::to_string(kTitleH) + "\" width=\"" + num(w_m * fr.px_per_m) + "\" height=\"" +
       num(h_m * fr.px_per_m) + "\" fill=\"#808080\"/>\n";
  if (!map_png.empty()) {
    s += R"(<image class="goodness" x="0" y=")" + std::to_string(kTitleH) + "\" width=\"" + num(w_m * fr.px_per_m) +
         "\" height=\"" + num(h_m * fr.px_per_m) +
         R"(" preserveAspectRatio="none" style="image-rendering:pixelated" href="data:image/png;base64,)" +
         base64_encode(map_png) + "\"/>\n";
  }
  s += rover_marker(fr, f.drawing.pose);
  // Blocked paths first, then by merged vote (the best on top), vetoed ones, the chosen one last.
  std::vector<std::size_t> order(f.drawing.candidates.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto rank = [&](std::size_t i) {
    const platform::CandidateVote& v = f.drawing.candidates[i];
    if (std::cmp_equal(i, f.drawing.chosen)) return 3.0;
    if (v.vetoed) return 2.0;
    return v.merged > 0.0 ? 1.0 + std::min(v.merged, 0.999) : 0.0;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) < rank(b); });
  for (const std::size_t i : order) s += candidate_path(fr, f, i);
  s += "</g></svg>\n";
  s += R"(<rect x="0" y=")" + std::to_string(kTitleH) + "\" width=\"" + std::to_string(kMapPx) + "\" height=\"" +
       std::to_string(kMapPx) + R"(" fill="none" stroke="#888"/>)" + "\n";
  s += legend(f.drawing.directed);
  if (votes) s += vote_strip(f, strip_top);
  s += "</svg>\n";
  return s;
}

}  // namespace mer::sim::svg
