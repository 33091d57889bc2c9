// outputs.hpp — the four files `rover drive --out DIR` writes (SPEC.md "Outputs of rover drive"),
// made from one RunRecord, and the one-screen stdout summary. Each writer is a component of its
// own under outputs/:
//   outputs/report_json.hpp    report.json (nlohmann::ordered_json + the layout printer)
//   outputs/telemetry_csv.hpp  telemetry.csv
//   outputs/map_png.hpp        map.png (the OpenCV adapter)
//   outputs/report_html.hpp    report.html (tables and SVG plots; the map embedded)
//   outputs/summary.hpp        the stdout summary
//   outputs/text.hpp           the shared number and text rules (fixed point, UTF-8, escaping)
//   outputs/output_dir.hpp     writing a set of files into a directory all-or-nothing
//
// Determinism: every writer is a pure function of its arguments: the same RunRecord (and
// Terrain) gives byte-identical text and pixels.
//
//   mer::sim::RunRecord run = ...;            // filled by the run recorder
//   if (auto ok = mer::sim::write_outputs(run, terrain, "out/vl1"); !ok) {
//     std::cerr << ok.error() << "\n";
//     return 1;
//   }
//   std::cout << mer::sim::summary_text(run);
#pragma once

#include <array>
#include <filesystem>
#include <string>

#include <tl/expected.hpp>

#include "mer/sim/outputs/map_png.hpp"
#include "mer/sim/outputs/output_dir.hpp"
#include "mer/sim/outputs/report_html.hpp"
#include "mer/sim/outputs/report_json.hpp"
#include "mer/sim/outputs/summary.hpp"
#include "mer/sim/outputs/telemetry_csv.hpp"
#include "mer/sim/outputs/text.hpp"
#include "mer/sim/run_record.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::sim {

inline constexpr std::array<const char*, 4> kOutputFileNames = {"report.json", "telemetry.csv",
                                                                "map.png", "report.html"};

// Renders the four files in memory (a rendering error touches no file: the message names dir),
// then write_files(dir, ...) (outputs/output_dir.hpp: created with parents if needed, no file ever
// half-written, a reader sees the old set or the new one, never a mix).
[[nodiscard]] tl::expected<void, std::string> write_outputs(const RunRecord& run,
                                                            const Terrain& terrain,
                                                            const std::filesystem::path& dir);
// The same into a directory opened (checked and locked) before the run: `rover drive` opens
// --out before simulating so that an unusable or busy directory is bad input found up front.
[[nodiscard]] tl::expected<void, std::string> write_outputs(const RunRecord& run,
                                                            const Terrain& terrain, OutputDir& out);

}  // namespace mer::sim
