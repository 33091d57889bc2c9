// outputs.hpp — the four files `rover drive --out DIR` writes (SPEC.md "Outputs of rover drive"),
// made from one RunRecord: report.json, telemetry.csv, map.png and report.html, plus the
// one-screen stdout summary.
//
// Determinism: every function here is a pure function of its arguments. The same RunRecord (and
// Terrain) gives byte-identical text and pixels: numbers go through std::to_chars (locale-free),
// keys and columns come in a fixed order, maps iterate in key order, drawing uses OpenCV's
// 8-connected (non-anti-aliased) primitives and no clock or random source is read.
//
// Number rules (documented once, used everywhere below):
//   report.json  — integers (counts, indices, seed) as integers; doubles as the shortest text
//                  that round-trips (std::to_chars, e.g. 0.1, 12.5, 1e-07), with ".0" appended
//                  when that text has no '.' or exponent (1.0, never 1), so a double always reads
//                  as one; -0 is written 0.0; NaN and +-inf are written `null` (JSON has none).
//                  Angles are converted rad -> deg (x * 180 / pi) before printing.
//   telemetry.csv — fixed point: t_s 3 decimals, positions 4 (0.1 mm), angles 3 (deg), currents
//                  3 (A); NaN/inf are an empty field.
//   report.html / map.png — for people; fixed-point with few decimals.
// Text is UTF-8: invalid byte sequences in user text (scenario names, messages) are replaced by
// U+FFFD before escaping, so every file is valid UTF-8. JSON strings escape " \ and control
// characters; HTML escapes & < > " '.
//
//   mer::sim::RunRecord run = ...;            // filled by the scenario runner
//   if (auto ok = mer::sim::write_outputs(run, terrain, "out/vl1"); !ok) {
//     std::cerr << ok.error() << "\n";
//     return 1;
//   }
//   std::cout << mer::sim::summary_text(run);
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <tl/expected.hpp>
#include <vector>

#include "mer/sim/run_record.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::sim {

// ---- report.json ----------------------------------------------------------------------------

// report.json, pretty-printed (2-space indent; the elements of commands, faults, events, steps,
// keepouts on one line each), ending in a newline. Top-level keys in this order: scenario,
// scenario_file, seed, profile, version, commands, drive, kernel, safety, visodom, timing,
// terrain, steps, keepouts, messages. Fields beyond SPEC.md: commands[].veto (string|null) and
// .realtime; safety.events[] {t_s, part, what, x, y}; timing.physics_wall_s,
// .ground_truth_wall_s, .flight_software_wall_s, .physics_steps; steps[] (StepRecord, turn in
// degrees, veto string|null); keepouts[] {x, y, radius_m}; messages[] (strings).
// The seed is a JSON integer (values above 2^53 lose precision in JavaScript readers).
[[nodiscard]] std::string report_json(const RunRecord& run);
// The same text without the "timing" object: the part that must be byte-identical for the same
// scenario, seed and version (SPEC.md), used by the determinism tests.
[[nodiscard]] std::string report_json_without_timing(const RunRecord& run);

// ---- telemetry.csv --------------------------------------------------------------------------

// The header's 26 column names, in order:
// t_s, true_x_m, true_y_m, true_z_m, true_heading_deg, true_roll_deg, true_pitch_deg, est_x_m,
// est_y_m, est_heading_deg, tilt_deg, rocker_deg, bogie_left_deg, bogie_right_deg,
// current_<motor>_a for the 10 motors in kernel::Motor order, kernel_mode, primitive.
[[nodiscard]] std::vector<std::string> telemetry_columns();
// Header row plus one row per TelemetryRow, '\n' line ends (RFC 4180 quoting for text fields).
[[nodiscard]] std::string telemetry_csv(const RunRecord& run);

// ---- map.png --------------------------------------------------------------------------------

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

// ---- report.html ----------------------------------------------------------------------------

// One self-contained page (no scripts, no external URLs): title, summary table, the map as a
// data:image/png;base64 URI (omitted when map_png_bytes is empty), inline SVG plots (tilt vs
// time, distance per step, path in the plane, motor currents vs time), the per-step table,
// faults and vetoes with times, and the messages. All user text is escaped.
[[nodiscard]] std::string report_html(const RunRecord& run,
                                      std::span<const std::uint8_t> map_png_bytes);

// ---- stdout ---------------------------------------------------------------------------------

// The one-screen summary `rover drive` prints (at most 25 lines; at most 8 command lines, then
// "... N more").
[[nodiscard]] std::string summary_text(const RunRecord& run);

// ---- helpers (exposed for tests and other writers) ------------------------------------------

// The JSON number text of the rule above ("null" for NaN/inf).
[[nodiscard]] std::string json_number(double value);
[[nodiscard]] std::string json_escape(std::string_view text);  // with the surrounding quotes
[[nodiscard]] std::string html_escape(std::string_view text);
[[nodiscard]] std::string base64_encode(std::span<const std::uint8_t> bytes);

// ---- all four files -------------------------------------------------------------------------

inline constexpr std::array<const char*, 4> kOutputFileNames = {"report.json", "telemetry.csv",
                                                                "map.png", "report.html"};

// Writes the four files into dir (created, with parents, if needed), by write_files.
[[nodiscard]] tl::expected<void, std::string> write_outputs(const RunRecord& run,
                                                            const Terrain& terrain,
                                                            const std::filesystem::path& dir);

// One output file: its name inside the output directory and its bytes.
struct OutputFile {
  std::string name;   // a plain file name (no directory part)
  std::string bytes;
};

// Writes files into dir (created, with parents, if needed). Used by `rover drive` and
// `rover stereo`.
//
// Guarantee: the caller renders everything in memory first; the files are written and
// fsync'ed into a fresh temporary directory next to dir (same parent, so same filesystem:
// "<parent>/.<name>.tmp-XXXXXX"), then each is rename(2)d into dir. Each rename is atomic, so
// no file in dir is ever half-written. Every check that can fail (mkdir, writing, targets that
// are not regular files) happens before the first rename, and an existing older file is
// hard-linked aside first; if a rename still fails, the files already renamed are rolled back
// (old ones restored, new ones removed), so dir ends with either the complete new set or what it
// had before (only a failure of the rollback itself, reported in the message, can leave a mix).
// The temporary directory is removed on every path. Other files in dir are left alone.
// The error message names the path concerned and the OS reason (strerror).
[[nodiscard]] tl::expected<void, std::string> write_files(
    const std::filesystem::path& dir, std::span<const OutputFile> files);

}  // namespace mer::sim
