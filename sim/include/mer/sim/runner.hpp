// runner.hpp — one simulated sol: the scenario's terrain, the Bullet rover, the flight software
// (platform objects + the safety kernel + autonomy's path selection), the fault injector
// (fault_injector.hpp) and the FCL ground truth (ground_truth.hpp), stepped together at 8 Hz; the
// run recorder (run_recorder.hpp) makes the RunRecord, which outputs.hpp writes.
//
// The loop, per 8 Hz cycle (t → t + 0.125 s):
//   1. the fault injector applies what is due (device faults, resources, bus routes, tables);
//      real-time commands that are due are uplinked;
//   2. the hardware applies the actuator frame and advances 0.125 s of physics;
//   3. the flight software reads the hardware frame and runs its objects (one scheduler cycle),
//      giving the actuator frame for the next cycle — so a stop decided in a cycle is applied at
//      the very next physics step;
//   4. the ground truth checks the swept body; telemetry and the log are recorded.
// The sol ends when the sequence is done (plus one settling second), or at the time-of-day limit
// plus a margin, or after `max_sol_s`.
//
//   auto run = mer::sim::run_scenario(scenario, {});
//   if (!run) { std::cerr << run.error().text(); return run.error().bad_input() ? 2 : 1; }
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <tl/expected.hpp>

#include "mer/platform/registry.hpp"
#include "mer/sim/expectation.hpp"
#include "mer/sim/run_record.hpp"
#include "mer/sim/scenario.hpp"
#include "mer/sim/sim_camera.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::sim {

struct RunOptions {
  std::optional<std::uint64_t> seed;               // --seed (overrides the scenario's)
  std::optional<ProfileName> profile;              // --profile
  std::vector<std::pair<std::string, double>> params;  // --param NAME=VALUE, after the scenario's
  bool progress = false;                           // progress lines on stderr
  double max_sol_s = 30'000.0;                     // hard stop (simulated seconds)
  bool telemetry = true;                           // keep 8 Hz telemetry rows in the record
  bool save_images = false;                        // keep every stereo pair (RunResult::images)
  // Called once, after every start-up check passed and before the first cycle (so a refusal is
  // never preceded by a "started" line); may be empty.
  std::function<void()> started;
};

// Why a run could not start, as a value: what kind of problem, where (the scenario file and line
// when the scenario holds it), and a one-line message.
enum class RunErrorKind : std::uint8_t {
  bad_parameter,    // a scenario `params:` entry or a --param refused by the registry
  unsupported_fault,  // a fault the injector cannot apply (fault_injector.hpp unsupported())
  bad_terrain,      // the terrain cannot be generated from the spec
  bad_time_step,    // sim.dt_s does not divide the 8 Hz cycle
  bad_flight_software_config,  // the parameters do not make a valid flight software
  start_refused,    // the simulated rover cannot be placed and settled at the scenario's start
  simulator,        // an internal failure of the simulator (exit 1); none is known today
};

struct RunError {
  RunErrorKind kind = RunErrorKind::simulator;
  std::string file;     // the scenario file, when the problem is in it ("" for --param)
  int line = 0;         // 1-based line in `file`; 0 when not at a line
  std::string message;

  // Bad input (exit 2) for everything but an internal simulator failure (exit 1).
  [[nodiscard]] bool bad_input() const noexcept { return kind != RunErrorKind::simulator; }
  // "file:line: message", "file: message" or the message alone.
  [[nodiscard]] std::string text() const {
    if (file.empty()) return message;
    return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
  }
};

struct RunResult {
  RunRecord record;
  Terrain terrain;
  std::vector<std::string> expectation_failures;  // empty when `expect:` is met or absent
  std::vector<SavedPair> images;                  // with RunOptions::save_images: every pair IMG took
};

// The parameters a run uses: the profile (options, else the scenario's), the scenario's
// `params:`, then --param; and the faults checked as run_scenario checks them. The campaign's
// monitors take the run's limits from it.
[[nodiscard]] tl::expected<platform::ParamSet, RunError> run_parameters(const Scenario& scenario,
                                                                       const RunOptions& options);

[[nodiscard]] tl::expected<RunResult, RunError> run_scenario(const Scenario& scenario,
                                                            const RunOptions& options);

// Everything run_scenario refuses before its sol runs — parameters, faults, the terrain, the
// rover placed and settled at its start, the flight software — by the same code: a start-up and
// one 8 Hz cycle, no outputs. What `rover check` runs after loading, so it finds everything
// `rover drive` would refuse. Costs the terrain generation and the 1 s settle.
[[nodiscard]] tl::expected<void, RunError> check_start(const Scenario& scenario, const RunOptions& options);


}  // namespace mer::sim
