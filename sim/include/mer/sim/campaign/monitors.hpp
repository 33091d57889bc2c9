// campaign/monitors.hpp — independent run monitors: the safety requirements of
// specs/requirements.md checked after a run over what the world did and what the flight software
// said, never over its state and never by calling kernel code.
//
// Their facts (a RunRecord and the scenario; the writers of report.json read the same record):
//   - true motion: the simulator's true pose per 8 Hz row (TelemetryRow::true_pose), true tilt,
//     northerly tilt, rocker, bogie and steering angles (tilt_deg, north_tilt_deg, rocker_deg,
//     bogie_*_deg, steer_deg), the FCL ground truth's hazard events (SafetyRecord), the rover's
//     build (RoverModel: its footprint for keep-outs, its wheel positions);
//   - the requests that reached the simulated hardware: the stereo pairs asked of the cameras
//     (RunRecord::image_requests);
//   - the flight software's outputs as telemetry shows them: its command completions
//     (CommandRecord, completions counted per report), its fault reports (KernelRecord::faults,
//     typed), the actuator frame it emitted each cycle (TelemetryRow::motors_powered);
//   - the injected fault schedule and the scenario's limits and keep-out zones.
// The fault classes are the paper's Table 1, written out here again (fault_class below), not
// kernel::class_of: an oracle that asked the kernel would agree with any kernel.
//
//   MonitorInput in{scenario, run.record, injected, limits_for(params)};
//   for (const Violation& v : run_monitors(in)) std::cout << name(v.monitor) << " " << v.what;
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mer/kernel/faults.hpp"
#include "mer/sim/rover_model.hpp"
#include "mer/sim/run_record.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim::campaign {

enum class MonitorId : std::uint8_t {
  motion_latch,       // KRN-FLT-004: no motion while a Motion error is latched
  reactive_stop,      // KRN-REA-001..003: motors stopped in the cycle a true limit (tilt, NORTH,
                      // rocker, bogie) is breached
  one_completion,     // KRN-CMP-001 (+ dispatch order): exactly one completion per command
  fault_typing,       // KRN-FLT-001/005, Table 1: every injected fault typed as Table 1 says, or
                      // (where the paper tolerates it) the weaker property of fault_rule()
  autonomous_safety,  // autonomous modes: no hazard contact, no keep-out entry (issue 12)
};
inline constexpr std::size_t kMonitorCount = 5;
inline constexpr std::array<MonitorId, kMonitorCount> kMonitors = {
    MonitorId::motion_latch, MonitorId::reactive_stop, MonitorId::one_completion, MonitorId::fault_typing,
    MonitorId::autonomous_safety};

[[nodiscard]] constexpr std::string_view name(MonitorId m) noexcept {
  switch (m) {
    case MonitorId::motion_latch: return "motion_latch";
    case MonitorId::reactive_stop: return "reactive_stop";
    case MonitorId::one_completion: return "one_completion";
    case MonitorId::fault_typing: return "fault_typing";
    case MonitorId::autonomous_safety: return "autonomous_safety";
  }
  return "?";
}
// The requirement IDs (specs/requirements.md) a monitor checks, space-separated.
[[nodiscard]] constexpr std::string_view requirements(MonitorId m) noexcept {
  switch (m) {
    case MonitorId::motion_latch: return "KRN-FLT-004";
    case MonitorId::reactive_stop: return "KRN-REA-001 KRN-REA-002 KRN-REA-003";
    case MonitorId::one_completion: return "KRN-CMP-001 KRN-LIV-001";
    case MonitorId::fault_typing: return "KRN-FLT-001 KRN-FLT-005 KRN-LIM-001 KRN-LIM-002 KRN-LIM-005";
    case MonitorId::autonomous_safety: return "KRN-GAT-001 KRN-GAT-002";
  }
  return "";
}

// Table 1 of the paper, independently of the kernel: Goal or Motion.
[[nodiscard]] bool is_motion_error(kernel::FaultType t) noexcept;

struct MonitorLimits {
  double tilt_limit_deg = 30.0;    // the run's tilt_limit_deg (profile, scenario params, --param)
  double rocker_limit_deg = 25.0;  // rocker_limit_deg
  double bogie_limit_deg = 30.0;   // bogie_limit_deg
  // A true value is a breach only beyond limit + margin: the flight software sees the IMU's and
  // the pots' noisy estimates, not the truth (sim.imu_* / sim.pot_* noise, 1 sigma well below it).
  double margin_deg = 1.0;
  // Motion that is not motion: a rover whose motors are all unpowered still settles on its
  // suspension (up to 1.5 cm/s for a second, sim/README.md); beyond this it moved.
  double settle_m = 0.05;
  double settle_s = 1.0;
  // How long after a fault's first effect the flight software may take to report it.
  double report_grace_s = 2.0;
  // NORTH (KRN-REA-001, when enabled): the run's north_check_enabled and north_tilt_min_deg.
  bool north_check = false;
  double north_tilt_min_deg = 0.0;
  // The run's timeouts the fault rules depend on: sapp.imu_timeout_s (an IMU outage longer than
  // this is SAPP's error), the step timeout's parameters (DRIVE_TIMEOUT).
  double imu_timeout_s = 0.5;
  double step_timeout_factor = 2.0;
  double step_timeout_margin_s = 30.0;
  double steer_time_s = 30.0;           // steer_time_s, nominal_speed_mps, nominal_turn_rate_dps:
  double nominal_speed_mps = 0.0375;    // a step's expected duration (KRN-LIM-002)
  double nominal_turn_rate_dps = 2.1;
  // pot_bad outside CAL_STEERING: while the wheels drive a primitive, the true steering angle of
  // the bad pot's corner stays within this of the primitive's Ackermann angle (the steering servo
  // settles within drive.steer_tolerance_deg, 1 deg by default, and deflects under load).
  double steer_margin_deg = 3.0;
  // An injected fault meets a powered rover when a motor it affects stays powered this long
  // (4 cycles): a motor powered for one cycle towards the goal it holds cannot stall.
  double min_powered_s = 0.5;
  // The simulated motor controller flags a stall once the joint has been blocked this long
  // (sim/motor_controller.hpp MotorParams::stall_time_s: a fact of the hardware, not of the
  // flight software).
  double stall_time_s = 1.0;
};

struct MonitorInput {
  const Scenario& scenario;
  const RunRecord& record;
  std::span<const FaultSpec> injected;  // the whole schedule the run had (scenario + drawn)
  MonitorLimits limits;
  RoverModel rover{};  // the simulator's rover (footprint, wheel positions): sim/rover_model.hpp
};

// What fault_typing asks of one injected fault (Table 1 and specs/requirements.md; the README's
// "Monitors" table says it per kind). `report`: the Table 1 type the flight software must report
// (or a type that may shadow it, KRN-FLT-002) within report_grace_s of `when` — none where the
// paper requires no report. `tolerated`: where no report is required (for some or all of the
// fault's effects), why, and the weaker property checked instead; empty where a report covers
// every effect.
struct FaultRule {
  std::optional<kernel::FaultType> report;
  std::string_view when;
  std::string_view tolerated;
};
[[nodiscard]] FaultRule fault_rule(const FaultSpec& fault, const MonitorLimits& limits);

// Rising edges of "the rover's true footprint (footprint.hpp) overlaps a ground keep-out zone in
// force", over the 8 Hz rows: what report.json's safety.keepout_entries counts (the FCL ground
// truth also checks poses between rows when the rover moves fast; at driving speed a row is
// 5 mm of travel).
[[nodiscard]] std::uint32_t footprint_keepout_entries(const Scenario& scenario, const RunRecord& record,
                                                      const RoverModel& rover = {});

struct Violation {
  MonitorId monitor = MonitorId::motion_latch;
  double t_s = 0.0;   // when (sol seconds)
  std::string what;   // one line: which values broke which rule
};

// Every monitor over the run; empty when all hold. At most one violation per monitor (the first).
[[nodiscard]] std::vector<Violation> run_monitors(const MonitorInput& in);

// The telemetry rows within [t - before_s, t + after_s] (the evidence kept with a violation).
[[nodiscard]] std::span<const TelemetryRow> telemetry_slice(const RunRecord& record, double t_s,
                                                           double before_s = 2.0, double after_s = 2.0);

}  // namespace mer::sim::campaign
