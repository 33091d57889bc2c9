// runner.cpp — the loop of one simulated sol (runner.hpp). The pieces it steps are components of
// their own: the fault injector (fault_injector.hpp), the run recorder (run_recorder.hpp), the FCL
// ground truth over the world index (ground_truth.hpp, world_index.hpp), the uplinks
// (uplinks.hpp) and the expectation check (expectation.hpp).
#include "mer/sim/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "mer/autonomy/navigator.hpp"
#include "mer/platform/flight_software.hpp"
#include "mer/platform/math.hpp"
#include "mer/sim/fault_injector.hpp"
#include "mer/sim/ground_truth.hpp"
#include "mer/sim/run_recorder.hpp"
#include "mer/sim/sim_camera.hpp"
#include "mer/sim/sim_hardware.hpp"
#include "mer/sim/sim_params.hpp"
#include "mer/sim/uplinks.hpp"
#include "mer/sim/world_index.hpp"

namespace mer::sim {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

platform::Profile to_platform(ProfileName p) {
  switch (p) {
    case ProfileName::spirit: return platform::Profile::spirit;
    case ProfileName::opportunity: return platform::Profile::opportunity;
  }
  return platform::Profile::spirit;
}

// What the fault injector reaches in the running simulation.
class RunFaultSink final : public FaultSink {
 public:
  RunFaultSink(SimHardware& hw, SimCameraDevice& camera, platform::FlightSoftware& fsw)
      : hw_(hw), camera_(camera), fsw_(fsw) {}
  DeviceFaults& device_faults() override { return hw_.faults(); }
  CameraFaults& camera_faults() override { return camera_.faults(); }
  void corrupt_drive_tables() override { fsw_.corrupt_drive_tables(); }
  void set_resource(kernel::Resource resource, bool value) override { fsw_.set_resource(resource, value); }
  void set_route_fault(platform::ObjectId from, platform::ObjectId to,
                       std::optional<platform::RouteFault> fault) override {
    if (fault) {
      fsw_.bus().set_route_fault(from, to, *fault);
    } else {
      fsw_.bus().clear_route_fault(from, to);
    }
  }

 private:
  SimHardware& hw_;
  SimCameraDevice& camera_;
  platform::FlightSoftware& fsw_;
};

struct Realtime {
  double at_s = 0.0;
  std::vector<platform::Uplink> uplinks;
  bool sent = false;
};

// One 8 Hz telemetry row: the true state, and the flight software's reports (its pose estimate,
// the kernel's mode, the primitive in motion) as telemetry shows them.
TelemetryRow telemetry_row(double t_s, const TrueRoverState& now, const platform::HardwareFrame& frame,
                           const platform::FlightSoftware& fsw) {
  TelemetryRow row;
  row.t_s = t_s;
  row.true_pose = pose_of(now);
  row.est_pose = fsw.pose().pose;
  row.tilt_deg = tilt_deg(now);
  row.rocker_deg = math::rad_to_deg(now.rocker_left_rad);
  row.bogie_left_deg = math::rad_to_deg(now.bogie_left_rad);
  row.bogie_right_deg = math::rad_to_deg(now.bogie_right_rad);
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) row.current_a[i] = frame.motors[i].current_a;
  row.kernel_mode = kernel::mode_id(fsw.kernel_state().mode);
  if (const auto p = fsw.active_primitive()) row.primitive = p->kind;
  return row;
}

}  // namespace

tl::expected<RunResult, RunError> run_scenario(const Scenario& scenario, const RunOptions& options) {
  const Clock::time_point wall0 = Clock::now();
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  const ProfileName profile = options.profile.value_or(scenario.profile);

  // Parameters: the profile, then the scenario's overrides, then --param.
  platform::ParamSet params = params_for(to_platform(profile));
  for (const ParamOverride& p : scenario.params) {
    if (auto err = params.set(p.name, p.value)) {
      return tl::unexpected(RunError{RunErrorKind::bad_parameter, scenario.file, p.line, err->message});
    }
  }
  for (const auto& [n, v] : options.params) {
    if (auto err = params.set(n, v)) {
      return tl::unexpected(RunError{RunErrorKind::bad_parameter, "", 0, "--param: " + err->message});
    }
  }
  for (const FaultSpec& f : scenario.faults) {
    if (const auto why = unsupported(f)) {
      return tl::unexpected(RunError{RunErrorKind::unsupported_fault, scenario.file, f.line, *why});
    }
  }

  // The world.
  TerrainSpec spec = scenario.terrain;
  spec.resolution_m = params.get("sim.heightfield_m");
  // The sol starts from a safe pose: no generated rock within the rover's turning disc.
  spec.clear_zones.push_back(ClearZone{scenario.rover.x_m, scenario.rover.y_m, 1.5});
  auto terrain = generate_terrain(spec, seed);
  if (!terrain) {
    return tl::unexpected(
        RunError{RunErrorKind::bad_terrain, scenario.file, 0, "terrain: " + terrain.error().message});
  }
  // The terrain lives in the result from here on: the hardware and the ground truth refer to it.
  RunResult result{RunRecord{}, std::move(*terrain), {}};
  const Terrain& world = result.terrain;

  SimHardwareConfig hw_config;
  hw_config.physics.dt_s = params.get("sim.dt_s");
  hw_config.physics.solver_iterations = static_cast<int>(params.get("sim.solver_iterations"));
  hw_config.physics.friction = params.get("sim.friction");
  hw_config.physics.heightfield_m = params.get("sim.heightfield_m");
  hw_config.physics.shear_slip = params.get("sim.shear_slip");
  hw_config.physics.rest_freeze = params.get("sim.rest_freeze") != 0.0;
  hw_config.noise.gyro_dps = params.get("sim.gyro_noise_dps");
  hw_config.noise.accel_mps2 = params.get("sim.accel_noise_mps2");
  hw_config.noise.pot_deg = params.get("sim.pot_noise_deg");
  hw_config.noise.current_a = params.get("sim.current_noise_a");
  const double steps_per_cycle = platform::kCycle_s / hw_config.physics.dt_s;
  if (std::fabs(steps_per_cycle - std::round(steps_per_cycle)) > 1e-9) {
    return tl::unexpected(RunError{RunErrorKind::bad_time_step, "", 0,
                                   "parameter 'sim.dt_s' must divide the 0.125 s cycle into whole steps"});
  }
  auto hw_or = SimHardware::create(world, scenario.rover.x_m, scenario.rover.y_m, scenario.rover.heading_rad,
                                   hw_config, seed ^ 0x9E3779B97F4A7C15ULL);
  if (!hw_or) return tl::unexpected(RunError{RunErrorKind::simulator, "", 0, "simulator: " + hw_or.error()});
  SimHardware& hw = **hw_or;
  // The oracle's inputs: the world (its index, shared with the image renderer to come), the rover
  // model and the ground's keep-outs from the scenario. Never the flight software's state.
  const WorldIndex world_index(world);
  GroundTruth truth(world_index, hw_config.physics.model, params.get("sim.fcl_margin_m"),
                    ground_keepouts(scenario));

  // The flight software.
  autonomy::WaypointNavigator navigator(params);
  SimCameraDevice camera;
  platform::FswConfig config;
  config.params = params;
  config.start_pose = {scenario.rover.x_m, scenario.rover.y_m, scenario.rover.heading_rad};
  config.sol_start_ms = scenario.sol.start_ms;
  config.tod_limit_ms = scenario.sol.tod_limit_ms;
  auto fsw_or = platform::FlightSoftware::create(config, navigator, camera);
  if (!fsw_or) {
    return tl::unexpected(RunError{RunErrorKind::bad_flight_software_config, "", 0, fsw_or.error()});
  }
  platform::FlightSoftware& fsw = **fsw_or;

  std::vector<platform::Uplink> sequence;
  for (std::size_t i = 0; i < scenario.sequence.size(); ++i) {
    for (auto& u : to_uplinks(scenario.sequence[i], static_cast<std::uint32_t>(i))) sequence.push_back(u);
  }
  fsw.load_sequence(sequence);
  std::vector<Realtime> realtime;
  for (std::size_t i = 0; i < scenario.realtime.size(); ++i) {
    const auto index = static_cast<std::uint32_t>(scenario.sequence.size() + i);
    realtime.push_back({scenario.realtime[i].at_s, to_uplinks(scenario.realtime[i].command, index)});
  }
  FaultInjector injector(scenario.faults);
  RunFaultSink sink(hw, camera, fsw);
  RunRecorder recorder(scenario, seed, profile, world);
  recorder.truth(hw.truth());
  // A start the rover cannot stand still on (a slope past the wheels' friction angle, a rock, a
  // spike) is not an error: the sol goes on and the kernel judges the attitude and the suspension
  // before any motion. It is said in the messages.
  if (hw.physics().settle_speed_mps() > 0.01) {
    std::array<char, 128> line{};
    std::snprintf(line.data(), line.size(), "t=0.000 s: the rover did not come to rest at its start (%.3f m/s after settling)",
                  hw.physics().settle_speed_mps());
    recorder.message(line.data());
  }

  double physics_wall = 0.0, truth_wall = 0.0, fsw_wall = 0.0;
  double t = 0.0;
  double done_since = -1.0;
  double next_progress = 600.0;
  // Stop a while after the time-of-day limit, whatever the sequence is doing.
  double tod_stop = options.max_sol_s;
  if (scenario.sol.tod_limit_ms) {
    const double until = static_cast<double>((*scenario.sol.tod_limit_ms + kernel::kSolLengthMs - scenario.sol.start_ms) %
                                             kernel::kSolLengthMs) / 1000.0;
    tod_stop = std::min(tod_stop, until + 60.0);
  }
  platform::ActuatorFrame actuators;
  std::uint64_t physics_steps = 0;
  while (true) {
    // 1. faults and real-time commands due now.
    injector.apply(t, recorder.admitted_steps(), sink, recorder.messages());
    for (Realtime& r : realtime) {
      if (!r.sent && t + 1e-9 >= r.at_s) {
        for (const auto& u : r.uplinks) fsw.uplink_realtime(u);
        r.sent = true;
      }
    }
    // 2. the hardware.
    Clock::time_point c0 = Clock::now();
    const platform::HardwareFrame frame = hw.exchange(actuators);
    physics_wall += seconds_since(c0);
    physics_steps += static_cast<std::uint64_t>(std::llround(steps_per_cycle));
    injector.after_cycle(sink);
    t += platform::kCycle_s;
    // 3. the flight software.
    c0 = Clock::now();
    actuators = fsw.cycle(t, frame);
    fsw_wall += seconds_since(c0);
    // 4. ground truth and records.
    const TrueRoverState& now = hw.truth();
    c0 = Clock::now();
    truth.observe(now);
    truth_wall += seconds_since(c0);
    recorder.truth(now);
    for (const platform::LogEntry& e : fsw.drain_log()) recorder.log(e);
    recorder.end_cycle();
    if (options.telemetry) recorder.telemetry(telemetry_row(t, now, frame, fsw));
    if (options.progress && t >= next_progress) {
      next_progress += 600.0;
      std::fprintf(stderr, "rover: t = %6.0f s  driven %6.1f m  steps %u  (%.0fx real time)\n", t,
                   recorder.true_distance_m(), recorder.admitted_steps(),
                   t / std::max(seconds_since(wall0), 1e-9));
    }
    // End of the sol: loop control, not a verdict. The flight software reports its sequence done
    // and no primitive in motion (for a settling second); the time-of-day stop and max_sol_s bound
    // the sol whatever it reports. (A world-side "the rover is at rest" condition was tried: the
    // rover still settles at up to 1.5 cm/s and 1.2 deg/s in that second, so any useful threshold
    // would change when existing sols end.)
    const bool all_sent = std::all_of(realtime.begin(), realtime.end(), [](const Realtime& r) { return r.sent; });
    if (fsw.sequence_done() && all_sent && !fsw.active_primitive()) {
      if (done_since < 0.0) done_since = t;
      if (t - done_since >= 1.0) break;
    } else {
      done_since = -1.0;
    }
    // A rover that slid or fell off the simulated field has nothing left to drive on.
    const TerrainSpec& field = world.spec();
    if (!(now.p_WR[0] >= field.origin_x_m && now.p_WR[0] <= field.origin_x_m + field.size_x_m &&
          now.p_WR[1] >= field.origin_y_m && now.p_WR[1] <= field.origin_y_m + field.size_y_m)) {
      std::array<char, 96> line{};
      std::snprintf(line.data(), line.size(), "t=%.3f s: the sol ended: the rover left the simulated terrain", t);
      recorder.message(line.data());
      break;
    }
    if (t >= tod_stop) {
      std::array<char, 96> line{};
      std::snprintf(line.data(), line.size(), "t=%.3f s: the sol ended (time limit) with commands still pending", t);
      recorder.message(line.data());
      break;
    }
  }
  recorder.finish(t);

  RunRecord& rec = recorder.record();
  // The zones the map and report.json show: the ground's, those in force at some time of the sol.
  for (const KeepoutInForce& z : truth.keepouts()) {
    const bool known = std::any_of(rec.keepouts.begin(), rec.keepouts.end(), [&](const kernel::Keepout& o) {
      return o.x_m == z.zone.x_m && o.y_m == z.zone.y_m && o.radius_m == z.zone.radius_m;
    });
    if (z.from_s <= t && z.from_s < z.until_s && !known) rec.keepouts.push_back(z.zone);
  }
  // Drive summary: the true final pose, and the flight software's estimate as it reports it.
  const Pose6 final_true = pose_of(hw.truth());
  const kernel::Pose2 est = fsw.pose().pose;
  rec.drive.odometry_distance_m = fsw.pose().odometry_m;
  rec.drive.final_pose_true = final_true;
  rec.drive.final_pose_estimated = Pose6{est.x_m, est.y_m, final_true.z_m, est.heading_rad,
                                         fsw.imu().roll_rad, fsw.imu().pitch_rad};
  rec.drive.position_error_m = std::hypot(final_true.x_m - est.x_m, final_true.y_m - est.y_m);
  rec.safety = truth.record();
  rec.timing.sim_time_s = t;
  rec.timing.physics_wall_s = physics_wall;
  rec.timing.ground_truth_wall_s = truth_wall;
  rec.timing.flight_software_wall_s = fsw_wall;
  rec.timing.physics_steps = physics_steps;
  rec.timing.wall_time_s = seconds_since(wall0);
  rec.timing.real_time_factor = rec.timing.wall_time_s > 0.0 ? t / rec.timing.wall_time_s : 0.0;
  result.record = std::move(rec);
  if (!scenario.expect.empty()) {
    for (ExpectationMiss& m : check_expectation(scenario.expect, result.record)) {
      result.expectation_failures.push_back(std::move(m.message));
    }
  }
  return result;
}

}  // namespace mer::sim
