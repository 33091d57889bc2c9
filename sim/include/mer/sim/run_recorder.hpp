// run_recorder.hpp — the run record (run_record.hpp) made from what a sol produced: the flight
// software's telemetry log (commands started and done, kernel actions, proposals, primitive ends,
// notes, goodness maps, visodom results), the simulator's true states, and the 8 Hz telemetry
// rows. It judges nothing: outcomes, faults and vetoes are reported as the flight software logged
// them; distances, tilts and poses as the world had them.
//
// Order within a cycle (the runner's loop): truth(now), then log(entry) for each drained entry,
// then end_cycle(), then telemetry(row). At the end of the sol, finish(t).
//
//   mer::sim::RunRecorder recorder(scenario, seed, profile, terrain);
//   recorder.truth(hw.truth());
//   for (const auto& e : fsw.drain_log()) recorder.log(e);
//   recorder.end_cycle();
//   ...
//   recorder.finish(t_s);
//   mer::sim::RunRecord record = std::move(recorder).take();
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mer/platform/telemetry.hpp"
#include "mer/sim/rover_model.hpp"
#include "mer/sim/run_record.hpp"
#include "mer/sim/scenario.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::sim {

// The site-frame pose and tilt of a true state (math.hpp's z-y-x convention).
[[nodiscard]] Pose6 pose_of(const TrueRoverState& state);
[[nodiscard]] double tilt_deg(const TrueRoverState& state);
[[nodiscard]] double northerly_tilt_deg(const TrueRoverState& state);  // math::northerly_tilt_rad

class RunRecorder {
 public:
  // The record's header (scenario, seed, profile, version, terrain) and one CommandRecord per
  // sequence and real-time command, not_run until the flight software reports it.
  RunRecorder(const Scenario& scenario, std::uint64_t seed, ProfileName profile,
              const Terrain& terrain);

  // The true state at the end of a cycle: adds the horizontal distance moved since the last one.
  void truth(const TrueRoverState& state);
  // One entry of the flight software's telemetry log, in log order.
  void log(const platform::LogEntry& entry);
  // After the cycle's log: the primitive in motion takes the true tilt into its max_tilt_deg.
  void end_cycle();
  void telemetry(const TelemetryRow& row) { record_.telemetry.push_back(row); }
  void message(std::string text) { record_.messages.push_back(std::move(text)); }
  std::vector<std::string>& messages() { return record_.messages; }

  // The sol ended at t_s: a command started but never completed stays not_run, ending at t_s.
  void finish(double t_s);

  [[nodiscard]] std::uint32_t admitted_steps() const noexcept { return record_.kernel.admitted; }
  [[nodiscard]] double true_distance_m() const noexcept { return true_distance_m_; }
  [[nodiscard]] const RunRecord& record() const noexcept { return record_; }
  [[nodiscard]] RunRecord& record() noexcept { return record_; }

 private:
  void on_action(double t_s, const kernel::Action& action);
  void on_started(double ts, const platform::CommandStarted& cs);
  void on_done(double ts, const platform::CommandDone& cd);
  void on_primitive_end(double ts, const platform::PrimitiveEndLog& pe);

  RunRecord record_;
  std::map<kernel::CommandId, std::uint32_t> command_of_id_;
  std::vector<bool> started_;
  std::vector<bool> completed_;
  std::optional<std::size_t> open_step_;  // index into record_.steps of the primitive in motion
  double step_true_start_m_ = 0.0;
  double true_distance_m_ = 0.0;
  std::optional<TrueRoverState> last_;
};

}  // namespace mer::sim
