// outputs/report_html.hpp — report.html (SPEC.md "Outputs"): a self-contained page a person
// opens, made from a RunRecord and the encoded map.png. Pure function of its arguments.
//
//   const std::string page = mer::sim::report_html(run, *mer::sim::map_png(run, terrain));
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "mer/sim/run_record.hpp"

namespace mer::sim {

// One self-contained page (no scripts, no external URLs): title, summary table, the map as a
// data:image/png;base64 URI (omitted when map_png_bytes is empty), inline SVG plots (tilt vs
// time, distance per step, path in the plane, motor currents vs time), the per-step table,
// faults and vetoes with times, and the messages. All user text is escaped.
[[nodiscard]] std::string report_html(const RunRecord& run,
                                      std::span<const std::uint8_t> map_png_bytes);

}  // namespace mer::sim
