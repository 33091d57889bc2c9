// outputs/map_png.hpp — map.png (SPEC.md "Outputs"): the terrain, the goodness map, rocks,
// keep-outs, the true and estimated paths and the hazard contacts, drawn with OpenCV (the one
// adapter that links it) from a RunRecord and the Terrain.
//
// Determinism: OpenCV's 8-connected (non-anti-aliased) primitives, integer colour arithmetic, no
// clock or random source: the same record and terrain give the same pixels (and, with the same
// OpenCV and zlib, the same PNG bytes).
//
//   auto png = mer::sim::map_png(run, terrain);   // tl::expected<std::vector<std::uint8_t>, std::string>
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "mer/sim/run_record.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::sim {

// Colours of the map, BGR (OpenCV order), so tests and readers can find the layers.
using Bgr = std::array<std::uint8_t, 3>;
inline constexpr Bgr kMapTruePathBgr = {255, 64, 0};        // blue, solid
inline constexpr Bgr kMapEstimatedPathBgr = {255, 0, 255};  // magenta, dashed
inline constexpr Bgr kMapKeepoutBgr = {255, 255, 0};        // cyan outline
inline constexpr Bgr kMapHazardRockBgr = {0, 0, 230};       // red outline: exposed height > 0.25 m
inline constexpr double kHazardRockHeight_m = 0.25;

// Where the map's pixels lie. The terrain rectangle is drawn at pixels_per_m, chosen as 8 px/m,
// raised (up to 64 px/m) so the longer side reaches 400 px, and lowered so it never exceeds
// 2000 px; aspect is kept. Below it a legend strip of legend_height_px rows; the image is
// max(map_width_px, kMapLegendMinWidth_px) wide (a narrow map gets a dark margin on its right).
inline constexpr int kMapLegendMinWidth_px = 420;
struct MapGeometry {
  double origin_x_m = 0.0;  // world x of the left edge
  double top_y_m = 0.0;     // world y of the top edge (y grows upwards, rows downwards)
  double pixels_per_m = 8.0;
  int map_width_px = 0;
  int map_height_px = 0;     // the terrain part
  int legend_height_px = 0;  // the strip below it
  [[nodiscard]] int image_height_px() const { return map_height_px + legend_height_px; }
  [[nodiscard]] int image_width_px() const {
    return map_width_px > kMapLegendMinWidth_px ? map_width_px : kMapLegendMinWidth_px;
  }
  // Pixel column/row whose area contains world (x, y) (may be outside the image).
  [[nodiscard]] std::array<int, 2> to_pixel(double x_m, double y_m) const;
};
[[nodiscard]] MapGeometry map_geometry(const Terrain& terrain);

// map.png encoded (8-bit BGR PNG): hillshaded, height-tinted terrain; the goodness layer when
// run.map is present (green safe -> yellow -> red obstacle, grey unknown, 50 % alpha); rocks to
// scale (hazardous ones outlined red); keep-outs; true path (solid) and estimated path (dashed);
// start (white disc) and end (white square) markers; hazard events as crosses; scale bar and
// legend. Error if run.map's vectors do not match rows * cols, or if encoding fails.
[[nodiscard]] tl::expected<std::vector<std::uint8_t>, std::string> map_png(const RunRecord& run,
                                                                           const Terrain& terrain);

// One goodness map alone, one pixel per cell, north (+y) up, encoded as an 8-bit BGR PNG: the same
// colours as map.png's layer (green safe -> yellow -> red obstacle, grey unknown), opaque. What
// report.html's per-step figures (Figure 3) draw under the candidate paths. Error if the map's
// vectors do not match rows * cols, it has no cells, or encoding fails.
[[nodiscard]] tl::expected<std::vector<std::uint8_t>, std::string> goodness_png(const MapLayer& map);

}  // namespace mer::sim
