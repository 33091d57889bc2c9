// outputs/report_html.hpp — report.html (SPEC.md "Outputs"): a self-contained page a person
// opens, made from a RunRecord and the encoded map.png. Pure function of its arguments.
//
//   const std::string page = mer::sim::report_html(run, *mer::sim::map_png(run, terrain));
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "mer/sim/run_record.hpp"

namespace mer::sim {

// One self-contained page (no scripts, no external URLs): title, summary table, the map as a
// data:image/png;base64 URI (omitted when map_png_bytes is empty), inline SVG plots (tilt vs
// time, distance per step, path in the plane, motor currents vs time), the per-step table,
// faults and vetoes with times, and the messages. All user text is escaped.
//
// Per step, the paper's Figure 3 (when run.figures has any): for each terrain-assessment plan kept
// (all of them up to kMaxStepFigures, else evenly spaced and the last), an inline SVG of the
// goodness map it planned on (figure_maps[i], goodness_png of run.figures[i]; the map is left
// out when that span is shorter), the rover's pose and disc, every candidate arc and point turn
// coloured by its merged vote, the chosen one, the vetoed and the blocked ones marked, a strip of
// the obstacle / waypoint / merged votes per candidate, and the step's stereo pair when
// `--save-images` kept it (run.images of that step: <img> links into images/).
[[nodiscard]] std::string report_html(const RunRecord& run,
                                      std::span<const std::uint8_t> map_png_bytes,
                                      std::span<const std::vector<std::uint8_t>> figure_maps = {});

}  // namespace mer::sim
