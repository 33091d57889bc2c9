// outputs/report_json.hpp — report.json (SPEC.md "Outputs of rover drive"), from a RunRecord.
//
// The document is built as an nlohmann::ordered_json (keys in the order below; strings escaped by
// nlohmann, invalid UTF-8 replaced by U+FFFD) and laid out by a small printer of ours:
// 2-space indent, one key per line, every element of an array on its own line, and each
// element that is an object (commands[], kernel.faults[], safety.events[], steps[],
// keepouts[]) on one line, as are the fixed-shape objects drive.final_pose_true,
// drive.final_pose_estimated and terrain.rocks_by_min_diameter_m. It ends in a newline.
//
// Numbers (json_number): integers (counts, indices, the seed) as integers; doubles as the shortest
// text that round-trips (std::to_chars: 0.1, 12.5, 1e-07), with ".0" appended when that text has
// no '.' or exponent (1.0, never 1), so a double always reads as one; -0 is written 0.0; NaN and
// ±inf are written null (JSON has none). nlohmann's own float printer (Grisu2) is not used for
// them: it is not always shortest (it wrote 0.8932060000000001 for 0.893206 in a measurement
// over 2 million doubles, 971 of which it printed differently) and it would change the bytes of
// every existing report. Angles are converted rad -> deg (math::rad_to_deg) before printing.
//
// Top-level keys in this order: scenario, scenario_file, seed, profile, version, commands, drive,
// kernel, safety, visodom, timing, terrain, steps, keepouts, messages. Fields beyond SPEC.md:
// commands[].veto (string|null) and .realtime; safety.events[] {t_s, part, what, x, y};
// timing.physics_wall_s, .ground_truth_wall_s, .flight_software_wall_s, .physics_steps; steps[]
// (StepRecord, turn in degrees, veto string|null); keepouts[] {x, y, radius_m}: the ground's zones
// (scenario.hpp ground_keepouts); messages[] (strings). kernel.vetoed lists reasons by name, in
// name order. The seed is a JSON integer (values above 2^53 lose precision in JavaScript readers).
//
// Determinism: a pure function of the record: the same RunRecord gives the same bytes.
//
//   const std::string text = mer::sim::report_json(run);
#pragma once

#include <string>
#include <string_view>

#include "mer/sim/run_record.hpp"

namespace mer::sim {

[[nodiscard]] std::string report_json(const RunRecord& run);
// The same text without the "timing" object: the part that must be byte-identical for the same
// scenario, seed and version (SPEC.md), used by the determinism tests.
[[nodiscard]] std::string report_json_without_timing(const RunRecord& run);

// The JSON number text of the rule above ("null" for NaN/inf).
[[nodiscard]] std::string json_number(double value);
// A JSON string literal, with the surrounding quotes (nlohmann's escaping; invalid UTF-8 becomes
// U+FFFD).
[[nodiscard]] std::string json_escape(std::string_view text);

}  // namespace mer::sim
