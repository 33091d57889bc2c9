// outputs/step_figure.hpp (internal) — report.html's per-step figures, after the paper's Figure 3
// ("Illustration of Terrain Assessment and Path Selection"): one inline SVG per terrain-assessment
// plan, drawn from the flight software's own telemetry (RunRecord::figures). Text only, no
// scripts; the goodness map is embedded as a data-URI PNG (one pixel per 20 cm cell, drawn
// pixelated), which keeps a 100 m drive's page small.
//
//   for (std::size_t i : mer::sim::svg::figures_to_draw(run.figures.size(), kMaxStepFigures))
//     html += mer::sim::svg::step_figure(run.figures[i], png_of[i]);
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mer/sim/run_record.hpp"

namespace mer::sim::svg {

// Figures drawn at most: beyond, evenly spaced ones and the last (a NO_PATH end is often the
// one to look at). About 20 kB each, so a page stays under ~1.5 MB whatever the drive's length.
inline constexpr std::size_t kMaxStepFigures = 60;

// Indices of the figures report.html draws, increasing: all of them when count <= cap, else cap
// of them, evenly spaced, the first and the last among them.
[[nodiscard]] std::vector<std::size_t> figures_to_draw(std::size_t count, std::size_t cap);

// One figure: the map (map_png: goodness_png of f.map; empty: no map drawn), the rover's
// footprint, heading and 2.6 m disc, every candidate path coloured by its merged vote (pale to
// dark blue, dark = the plan's best merged vote), the chosen
// one in magenta, the vetoed ones black dashed with a cross, the blocked ones (merged vote 0)
// dotted grey, each with a tooltip of its three votes; under the map a strip of the obstacle,
// waypoint and merged votes per candidate, in candidate order. Guarded steps show the directed
// primitive alone.
[[nodiscard]] std::string step_figure(const StepFigure& f, std::span<const std::uint8_t> map_png);

}  // namespace mer::sim::svg
