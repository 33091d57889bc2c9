// outputs/map_png.cpp — map.png, the OpenCV adapter (outputs/map_png.hpp): everything OpenCV is
// here and nowhere else in the writers.
#include "mer/sim/outputs/map_png.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "mer/platform/math.hpp"
#include "mer/sim/outputs/text.hpp"

namespace mer::sim {

namespace {

constexpr int kMapMinLongSide_px = 400;
constexpr int kMapMaxSide_px = 2000;
constexpr double kMapDefaultPpm = 8.0;
constexpr double kMapMaxPpm = 64.0;
constexpr int kLegendRow_px = 18;
constexpr int kLegendPad_px = 6;
constexpr double kFontScale = 0.4;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar to_scalar(const Bgr& c) {
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

cv::Scalar white() { return {255, 255, 255}; }
cv::Scalar black() { return {0, 0, 0}; }
cv::Scalar rock_fill() { return {45, 55, 70}; }
cv::Scalar rock_outline() { return {20, 25, 30}; }
cv::Scalar hazard_cross() { return {0, 0, 255}; }
cv::Scalar legend_background() { return {38, 38, 38}; }

constexpr Bgr kGoodRed = {0, 0, 220};
constexpr Bgr kGoodYellow = {0, 215, 235};
constexpr Bgr kGoodGreen = {0, 185, 30};
constexpr Bgr kUnknownGrey = {128, 128, 128};

Bgr lerp(const Bgr& a, const Bgr& b, int t, int t_max) {
  Bgr out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const int weighted = static_cast<int>(a[i]) * (t_max - t) + static_cast<int>(b[i]) * t;
    const int v = (weighted + t_max / 2) / t_max;
    out[i] = static_cast<std::uint8_t>(v);
  }
  return out;
}

// 0 obstacle (red) -> 128 rough (yellow) -> 255 safe (green); integer arithmetic only.
Bgr goodness_colour(std::uint8_t goodness) {
  const int g = goodness;
  if (g < 128) return lerp(kGoodRed, kGoodYellow, g, 128);
  return lerp(kGoodYellow, kGoodGreen, g - 128, 127);
}

// A "nice" scale-bar length (1, 2 or 5 x 10^k m) no longer than max_m.
double nice_length(double max_m) {
  double best = 0.01;
  for (int k = -2; k <= 5; ++k) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double len = mantissa * std::pow(10.0, k);
      if (len <= max_m) best = len;
    }
  }
  return best;
}

std::string length_label(double len_m) {
  if (len_m >= 1.0) return fixed(len_m, 0) + " m";
  return fixed(len_m * 100.0, 0) + " cm";
}

enum class Swatch : std::uint8_t {
  scale_bar,
  solid_line,
  dashed_line,
  start,
  end,
  rock,
  hazard_rock,
  keepout,
  cross,
  fill
};

struct LegendItem {
  Swatch swatch;
  cv::Scalar colour;
  std::string label;
};

std::vector<LegendItem> legend_items(double ppm) {
  const double bar_m = nice_length(100.0 / ppm);
  return {
      {Swatch::scale_bar, white(), length_label(bar_m)},
      {Swatch::solid_line, to_scalar(kMapTruePathBgr), "true path"},
      {Swatch::dashed_line, to_scalar(kMapEstimatedPathBgr), "estimated path"},
      {Swatch::start, white(), "start"},
      {Swatch::end, white(), "end"},
      {Swatch::rock, rock_fill(), "rock"},
      {Swatch::hazard_rock, to_scalar(kMapHazardRockBgr), "rock > 0.25 m high"},
      {Swatch::keepout, to_scalar(kMapKeepoutBgr), "keep-out"},
      {Swatch::cross, hazard_cross(), "hazard contact"},
      {Swatch::fill, to_scalar(kGoodGreen), "safe"},
      {Swatch::fill, to_scalar(kGoodYellow), "rough"},
      {Swatch::fill, to_scalar(kGoodRed), "obstacle"},
      {Swatch::fill, to_scalar(kUnknownGrey), "unknown"},
  };
}

int swatch_width_px(const LegendItem& item, double ppm) {
  if (item.swatch == Swatch::scale_bar) {
    return static_cast<int>(std::lround(nice_length(100.0 / ppm) * ppm));
  }
  return 22;
}

struct PlacedItem {
  std::size_t item = 0;
  int x = 0;
  int row = 0;
};

// Flow layout: items left to right, wrapping to a new row when the width runs out.
std::vector<PlacedItem> layout_legend(const std::vector<LegendItem>& items, double ppm, int width) {
  std::vector<PlacedItem> placed;
  int x = kLegendPad_px;
  int row = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(items[i].label, kFont, kFontScale, 1, &baseline);
    const int w = swatch_width_px(items[i], ppm) + 4 + text.width;
    if (x != kLegendPad_px && x + w > width - kLegendPad_px) {
      x = kLegendPad_px;
      ++row;
    }
    placed.push_back({i, x, row});
    x += w + 12;
  }
  return placed;
}

// The pixel whose area contains (x, y): the same rule as MapGeometry::to_pixel.
cv::Point pixel(const MapGeometry& g, double x_m, double y_m) {
  const auto p = g.to_pixel(x_m, y_m);
  return {p[0], p[1]};
}

void draw_dashed_polyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& colour,
                          int thickness, double on_px, double off_px) {
  double phase = 0.0;  // distance into the current on+off period
  const double period = on_px + off_px;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double ax = pts[i - 1].x;
    const double ay = pts[i - 1].y;
    const double dx = pts[i].x - ax;
    const double dy = pts[i].y - ay;
    const double len = std::hypot(dx, dy);
    double s = 0.0;
    while (s < len) {
      const bool on = phase < on_px;
      const double left_in_state = on ? on_px - phase : period - phase;
      const double step = std::min(left_in_state, len - s);
      if (on) {
        const cv::Point p0(static_cast<int>(std::lround(ax + dx * s / len)),
                           static_cast<int>(std::lround(ay + dy * s / len)));
        const cv::Point p1(static_cast<int>(std::lround(ax + dx * (s + step) / len)),
                           static_cast<int>(std::lround(ay + dy * (s + step) / len)));
        cv::line(img, p0, p1, colour, thickness, cv::LINE_8);
      }
      s += step;
      phase += step;
      if (phase >= period) phase -= period;
    }
  }
}

void draw_swatch(cv::Mat& img, const LegendItem& item, int x, int y_mid, double ppm) {
  const int w = swatch_width_px(item, ppm);
  switch (item.swatch) {
    case Swatch::scale_bar:
      cv::rectangle(img, cv::Point(x, y_mid - 2), cv::Point(x + w - 1, y_mid + 2), white(),
                    cv::FILLED, cv::LINE_8);
      cv::line(img, cv::Point(x, y_mid - 5), cv::Point(x, y_mid + 5), white(), 1, cv::LINE_8);
      cv::line(img, cv::Point(x + w - 1, y_mid - 5), cv::Point(x + w - 1, y_mid + 5), white(), 1,
               cv::LINE_8);
      return;
    case Swatch::solid_line:
      cv::line(img, cv::Point(x, y_mid), cv::Point(x + w - 1, y_mid), item.colour, 2, cv::LINE_8);
      return;
    case Swatch::dashed_line:
      draw_dashed_polyline(img, {cv::Point(x, y_mid), cv::Point(x + w - 1, y_mid)}, item.colour, 2,
                           5.0, 3.0);
      return;
    case Swatch::start:
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, item.colour, cv::FILLED, cv::LINE_8);
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, black(), 1, cv::LINE_8);
      return;
    case Swatch::end:
      cv::rectangle(img, cv::Point(x + w / 2 - 4, y_mid - 4), cv::Point(x + w / 2 + 4, y_mid + 4),
                    item.colour, cv::FILLED, cv::LINE_8);
      cv::rectangle(img, cv::Point(x + w / 2 - 4, y_mid - 4), cv::Point(x + w / 2 + 4, y_mid + 4),
                    black(), 1, cv::LINE_8);
      return;
    case Swatch::rock:  // a light rim so the dark rock shows on the dark strip
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, rock_fill(), cv::FILLED, cv::LINE_8);
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, cv::Scalar(150, 150, 150), 1, cv::LINE_8);
      return;
    case Swatch::hazard_rock:
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, rock_fill(), cv::FILLED, cv::LINE_8);
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, item.colour, 2, cv::LINE_8);
      return;
    case Swatch::keepout:
      cv::circle(img, cv::Point(x + w / 2, y_mid), 6, item.colour, 2, cv::LINE_8);
      return;
    case Swatch::cross:
      cv::drawMarker(img, cv::Point(x + w / 2, y_mid), white(), cv::MARKER_CROSS, 11, 4, cv::LINE_8);
      cv::drawMarker(img, cv::Point(x + w / 2, y_mid), item.colour, cv::MARKER_CROSS, 11, 2,
                     cv::LINE_8);
      return;
    case Swatch::fill:
      cv::rectangle(img, cv::Point(x + 3, y_mid - 5), cv::Point(x + w - 4, y_mid + 5), item.colour,
                    cv::FILLED, cv::LINE_8);
      return;
  }
}

// A map layer whose vectors do not match rows * cols (or whose cell size is not positive).
std::optional<std::string> inconsistency(const MapLayer& m) {
  const auto cells = static_cast<std::size_t>(std::max(m.cols, 0)) * static_cast<std::size_t>(std::max(m.rows, 0));
  if (m.cols >= 0 && m.rows >= 0 && m.goodness.size() == cells && m.known.size() == cells && m.cell_m > 0.0) {
    return std::nullopt;
  }
  return "map layer is inconsistent: " + std::to_string(m.cols) + " x " + std::to_string(m.rows) +
         " cells of " + fixed(m.cell_m, 3, "nan") + " m but " + std::to_string(m.goodness.size()) +
         " goodness and " + std::to_string(m.known.size()) + " known values";
}

// Terrain: height tint (dark to light tan) times a hillshade lit from the upper left.
void draw_terrain(cv::Mat& img, const MapGeometry& g, const Terrain& terrain) {
  const std::vector<double>& heights = terrain.heights();
  double h_min = 0.0;
  double h_max = 0.0;
  if (!heights.empty()) {
    const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
    h_min = *lo;
    h_max = *hi;
  }
  const double h_range = h_max - h_min > 1e-9 ? h_max - h_min : 1.0;
  constexpr double kLightAzimuth_rad = math::deg_to_rad(135.0);  // from the upper left
  constexpr double kLightAltitude_rad = math::deg_to_rad(45.0);
  const double lx = std::cos(kLightAltitude_rad) * std::cos(kLightAzimuth_rad);
  const double ly = std::cos(kLightAltitude_rad) * std::sin(kLightAzimuth_rad);
  const double lz = std::sin(kLightAltitude_rad);
  constexpr std::array<double, 3> kLow = {45.0, 70.0, 115.0};  // BGR
  constexpr std::array<double, 3> kHigh = {125.0, 170.0, 215.0};
  for (int r = 0; r < g.map_height_px; ++r) {
    auto* row = img.ptr<cv::Vec3b>(r);
    const double y = g.top_y_m - (r + 0.5) / g.pixels_per_m;
    for (int c = 0; c < g.map_width_px; ++c) {
      const double x = g.origin_x_m + (c + 0.5) / g.pixels_per_m;
      const double h = (terrain.height_at(x, y) - h_min) / h_range;
      const auto grad = terrain.gradient_at(x, y);
      const double n_norm = std::sqrt(grad[0] * grad[0] + grad[1] * grad[1] + 1.0);
      const double n_dot_l = (-grad[0] * lx - grad[1] * ly + lz) / n_norm;
      const double shade = std::clamp(0.35 + 0.65 * std::max(n_dot_l, 0.0) / lz, 0.25, 1.25);
      for (std::size_t k = 0; k < 3; ++k) {
        const double v = (kLow[k] + (kHigh[k] - kLow[k]) * h) * shade;
        row[c][static_cast<int>(k)] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  }
}

// The goodness layer, 50 % over the terrain, wherever the map has cells.
void draw_goodness(cv::Mat& img, const MapGeometry& g, const MapLayer& m) {
  for (int r = 0; r < g.map_height_px; ++r) {
    auto* row = img.ptr<cv::Vec3b>(r);
    const double y = g.top_y_m - (r + 0.5) / g.pixels_per_m;
    const double cy = std::floor((y - m.origin_y_m) / m.cell_m);
    if (cy < 0.0 || cy >= m.rows) continue;
    for (int c = 0; c < g.map_width_px; ++c) {
      const double x = g.origin_x_m + (c + 0.5) / g.pixels_per_m;
      const double cx = std::floor((x - m.origin_x_m) / m.cell_m);
      if (cx < 0.0 || cx >= m.cols) continue;
      const std::size_t idx =
          static_cast<std::size_t>(cy) * static_cast<std::size_t>(m.cols) + static_cast<std::size_t>(cx);
      const Bgr layer = m.known[idx] != 0 ? goodness_colour(m.goodness[idx]) : kUnknownGrey;
      for (std::size_t k = 0; k < 3; ++k) {
        const int ch = static_cast<int>(k);
        row[c][ch] = static_cast<std::uint8_t>((static_cast<int>(row[c][ch]) + static_cast<int>(layer[k]) + 1) / 2);
      }
    }
  }
}

// Rocks to scale (hazardous ones outlined red; sub-pixel small ones a single dark pixel).
void draw_rocks(cv::Mat& map_area, const MapGeometry& g, const Terrain& terrain) {
  for (const Rock& rock : terrain.rocks()) {
    const cv::Point p = pixel(g, rock.x_m, rock.y_m);
    const double radius_px = 0.5 * rock.diameter_m * g.pixels_per_m;
    const bool hazardous = rock.height_m > kHazardRockHeight_m;
    if (radius_px < 0.75 && !hazardous) {
      if (p.x >= 0 && p.y >= 0 && p.x < map_area.cols && p.y < map_area.rows) {
        map_area.at<cv::Vec3b>(p) = cv::Vec3b(45, 55, 70);
      }
      continue;
    }
    const int rad = std::max(1, static_cast<int>(std::lround(radius_px)));
    cv::circle(map_area, p, rad, rock_fill(), cv::FILLED, cv::LINE_8);
    if (hazardous) {
      cv::circle(map_area, p, std::max(rad, 2), to_scalar(kMapHazardRockBgr), 2, cv::LINE_8);
    } else if (rad >= 3) {
      cv::circle(map_area, p, rad, rock_outline(), 1, cv::LINE_8);
    }
  }
}

// The true path (solid) and the estimated one (dashed), the start (disc) and end (square) markers.
void draw_paths(cv::Mat& map_area, const MapGeometry& g, const std::vector<TelemetryRow>& telemetry) {
  std::vector<cv::Point> true_path;
  std::vector<cv::Point> est_path;
  const auto add = [&](std::vector<cv::Point>& path, double x_m, double y_m) {
    if (!std::isfinite(x_m) || !std::isfinite(y_m)) return;
    const cv::Point p = pixel(g, x_m, y_m);
    if (path.empty() || path.back() != p) path.push_back(p);
  };
  for (const TelemetryRow& t : telemetry) {
    add(est_path, t.est_pose.x_m, t.est_pose.y_m);
    add(true_path, t.true_pose.x_m, t.true_pose.y_m);
  }
  // Dashes 9 px on, 7 px off: the 2 px pen's round caps eat about 2 px of each gap.
  draw_dashed_polyline(map_area, est_path, to_scalar(kMapEstimatedPathBgr), 2, 9.0, 7.0);
  if (true_path.size() >= 2) {
    cv::polylines(map_area, true_path, false, to_scalar(kMapTruePathBgr), 2, cv::LINE_8);
  }
  if (!true_path.empty()) {
    const cv::Point s = true_path.front();
    cv::circle(map_area, s, 6, white(), cv::FILLED, cv::LINE_8);
    cv::circle(map_area, s, 6, black(), 1, cv::LINE_8);
    const cv::Point e = true_path.back();
    cv::rectangle(map_area, e - cv::Point(5, 5), e + cv::Point(5, 5), white(), cv::FILLED, cv::LINE_8);
    cv::rectangle(map_area, e - cv::Point(5, 5), e + cv::Point(5, 5), black(), 1, cv::LINE_8);
  }
}

void draw_legend(cv::Mat& img, const MapGeometry& g, int width) {
  const std::vector<LegendItem> items = legend_items(g.pixels_per_m);
  for (const PlacedItem& placed : layout_legend(items, g.pixels_per_m, width)) {
    const LegendItem& item = items[placed.item];
    const int y_mid = g.map_height_px + kLegendPad_px + placed.row * kLegendRow_px + kLegendRow_px / 2;
    draw_swatch(img, item, placed.x, y_mid, g.pixels_per_m);
    cv::putText(img, item.label, cv::Point(placed.x + swatch_width_px(item, g.pixels_per_m) + 4, y_mid + 4),
                kFont, kFontScale, white(), 1, cv::LINE_8);
  }
}

tl::expected<cv::Mat, std::string> render_map(const RunRecord& run, const Terrain& terrain) {
  if (run.map) {
    if (auto bad = inconsistency(*run.map)) return tl::make_unexpected(*bad);
  }
  const MapGeometry g = map_geometry(terrain);
  const int width = g.image_width_px();
  cv::Mat img(g.image_height_px(), width, CV_8UC3, legend_background());
  draw_terrain(img, g, terrain);
  if (run.map && run.map->cols > 0 && run.map->rows > 0) draw_goodness(img, g, *run.map);
  // Everything else is clipped to the map area (the legend strip stays clean).
  cv::Mat map_area = img(cv::Rect(0, 0, g.map_width_px, g.map_height_px));
  draw_rocks(map_area, g, terrain);
  for (const kernel::Keepout& k : run.keepouts) {
    const int rad = std::max(2, static_cast<int>(std::lround(k.radius_m * g.pixels_per_m)));
    cv::circle(map_area, pixel(g, k.x_m, k.y_m), rad, to_scalar(kMapKeepoutBgr), 2, cv::LINE_8);
  }
  draw_paths(map_area, g, run.telemetry);
  for (const HazardEvent& h : run.safety.events) {
    const cv::Point p = pixel(g, h.x_m, h.y_m);
    cv::drawMarker(map_area, p, white(), cv::MARKER_CROSS, 13, 4, cv::LINE_8);
    cv::drawMarker(map_area, p, hazard_cross(), cv::MARKER_CROSS, 13, 2, cv::LINE_8);
  }
  draw_legend(img, g, width);
  return img;
}

}  // namespace

std::array<int, 2> MapGeometry::to_pixel(double x_m, double y_m) const {
  return {static_cast<int>(std::floor((x_m - origin_x_m) * pixels_per_m)),
          static_cast<int>(std::floor((top_y_m - y_m) * pixels_per_m))};
}

MapGeometry map_geometry(const Terrain& terrain) {
  const TerrainSpec& spec = terrain.spec();
  const double long_side_m = std::max(spec.size_x_m, spec.size_y_m);
  double ppm = kMapDefaultPpm;
  if (long_side_m * ppm < kMapMinLongSide_px) {
    ppm = std::min(kMapMaxPpm, kMapMinLongSide_px / long_side_m);
  }
  if (long_side_m * ppm > kMapMaxSide_px) ppm = kMapMaxSide_px / long_side_m;
  MapGeometry g;
  g.origin_x_m = spec.origin_x_m;
  g.top_y_m = spec.origin_y_m + spec.size_y_m;
  g.pixels_per_m = ppm;
  const auto side = [&](double size_m) {
    return static_cast<int>(std::clamp(std::lround(size_m * ppm), 1L, long{kMapMaxSide_px}));
  };
  g.map_width_px = side(spec.size_x_m);
  g.map_height_px = side(spec.size_y_m);
  const std::vector<PlacedItem> placed = layout_legend(legend_items(ppm), ppm, g.image_width_px());
  const int rows = placed.empty() ? 0 : placed.back().row + 1;
  g.legend_height_px = 2 * kLegendPad_px + rows * kLegendRow_px;
  return g;
}

tl::expected<std::vector<std::uint8_t>, std::string> map_png(const RunRecord& run,
                                                             const Terrain& terrain) {
  auto img = render_map(run, terrain);
  if (!img) return tl::make_unexpected(img.error());
  std::vector<std::uint8_t> bytes;
  try {
    if (!cv::imencode(".png", *img, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6})) {
      return tl::make_unexpected(std::string("map.png: PNG encoding failed"));
    }
  } catch (const cv::Exception& e) {
    return tl::make_unexpected(std::string("map.png: PNG encoding failed: ") + e.what());
  }
  return bytes;
}

tl::expected<std::vector<std::uint8_t>, std::string> goodness_png(const MapLayer& map) {
  const MapLayer& m = map;
  const auto cells = static_cast<std::size_t>(m.rows) * static_cast<std::size_t>(std::max(m.cols, 0));
  if (m.rows <= 0 || m.cols <= 0 || m.goodness.size() != cells || m.known.size() != cells) {
    return tl::make_unexpected(std::string("goodness map: no cells, or its vectors do not match rows x cols"));
  }
  cv::Mat img(m.rows, m.cols, CV_8UC3);
  for (int r = 0; r < m.rows; ++r) {
    auto* row = img.ptr<cv::Vec3b>(m.rows - 1 - r);  // map row 0 is the southern edge
    for (int c = 0; c < m.cols; ++c) {
      const std::size_t idx = static_cast<std::size_t>(r) * static_cast<std::size_t>(m.cols) + static_cast<std::size_t>(c);
      const Bgr colour = m.known[idx] != 0 ? goodness_colour(m.goodness[idx]) : kUnknownGrey;
      row[c] = cv::Vec3b(colour[0], colour[1], colour[2]);
    }
  }
  std::vector<std::uint8_t> bytes;
  try {
    if (!cv::imencode(".png", img, bytes, {cv::IMWRITE_PNG_COMPRESSION, 9})) {
      return tl::make_unexpected(std::string("goodness map: PNG encoding failed"));
    }
  } catch (const cv::Exception& e) {
    return tl::make_unexpected(std::string("goodness map: PNG encoding failed: ") + e.what());
  }
  return bytes;
}

}  // namespace mer::sim
