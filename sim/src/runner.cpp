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
                           const platform::FlightSoftware& fsw, const platform::ActuatorFrame& actuators) {
  TelemetryRow row;
  row.t_s = t_s;
  row.true_pose = pose_of(now);
  row.est_pose = fsw.pose().pose;
  row.tilt_deg = tilt_deg(now);
  row.north_tilt_deg = northerly_tilt_deg(now);
  for (std::size_t c = 0; c < row.steer_deg.size(); ++c) row.steer_deg[c] = math::rad_to_deg(now.steer_rad[c]);
  row.rocker_deg = math::rad_to_deg(now.rocker_left_rad);
  row.bogie_left_deg = math::rad_to_deg(now.bogie_left_rad);
  row.bogie_right_deg = math::rad_to_deg(now.bogie_right_rad);
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) row.current_a[i] = frame.motors[i].current_a;
  row.kernel_mode = kernel::mode_id(fsw.kernel_state().mode);
  if (const auto p = fsw.active_primitive()) row.primitive = p->kind;
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
    if (actuators.motors[i].enabled) row.motors_powered = static_cast<std::uint16_t>(row.motors_powered | (1U << i));
  }
  return row;
}

// Parameters: the profile, then the scenario's overrides, then --param.
tl::expected<platform::ParamSet, RunError> run_params(const Scenario& scenario, const RunOptions& options,
                                                      ProfileName profile) {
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
  return params;
}

// The world: the scenario's terrain at sim.heightfield_m, the start kept clear of generated rocks.
tl::expected<Terrain, RunError> run_terrain(const Scenario& scenario, const platform::ParamSet& params,
                                            std::uint64_t seed) {
  TerrainSpec spec = scenario.terrain;
  spec.resolution_m = params.get("sim.heightfield_m");
  // The sol starts from a safe pose: no generated rock within the rover's turning disc.
  spec.clear_zones.push_back(ClearZone{scenario.rover.x_m, scenario.rover.y_m, 1.5});
  auto terrain = generate_terrain(spec, seed);
  if (!terrain) {
    return tl::unexpected(
        RunError{RunErrorKind::bad_terrain, scenario.file, 0, "terrain: " + terrain.error().message});
  }
  return std::move(*terrain);
}

tl::expected<SimHardwareConfig, RunError> hardware_config(const platform::ParamSet& params) {
  SimHardwareConfig c;
  c.physics.dt_s = params.get("sim.dt_s");
  c.physics.solver_iterations = static_cast<int>(params.get("sim.solver_iterations"));
  c.physics.friction = params.get("sim.friction");
  c.physics.heightfield_m = params.get("sim.heightfield_m");
  c.physics.shear_slip = params.get("sim.shear_slip");
  c.physics.rest_freeze = params.get("sim.rest_freeze") != 0.0;
  c.noise.gyro_dps = params.get("sim.gyro_noise_dps");
  c.noise.accel_mps2 = params.get("sim.accel_noise_mps2");
  c.noise.pot_deg = params.get("sim.pot_noise_deg");
  c.noise.current_a = params.get("sim.current_noise_a");
  const double steps_per_cycle = platform::kCycle_s / c.physics.dt_s;
  if (std::fabs(steps_per_cycle - std::round(steps_per_cycle)) > 1e-9) {
    return tl::unexpected(RunError{RunErrorKind::bad_time_step, "", 0,
                                   "parameter 'sim.dt_s' must divide the 0.125 s cycle into whole steps"});
  }
  return c;
}

platform::FswConfig flight_software_config(const Scenario& scenario, const platform::ParamSet& params) {
  platform::FswConfig config;
  config.params = params;
  config.start_pose = {scenario.rover.x_m, scenario.rover.y_m, scenario.rover.heading_rad};
  config.sol_start_ms = scenario.sol.start_ms;
  config.tod_limit_ms = scenario.sol.tod_limit_ms;
  return config;
}

// When the runner stops whatever the flight software does: 60 s after the time-of-day limit, or
// at max_sol_s.
double hard_stop_s(const Scenario& scenario, const RunOptions& options) {
  double stop = options.max_sol_s;
  if (scenario.sol.tod_limit_ms) {
    const auto until_ms = (*scenario.sol.tod_limit_ms + kernel::kSolLengthMs - scenario.sol.start_ms) % kernel::kSolLengthMs;
    stop = std::min(stop, static_cast<double>(until_ms) / 1000.0 + 60.0);
  }
  return stop;
}

// Everything one sol steps, built before the loop.
struct Sol {
  SimHardware& hw;
  platform::FlightSoftware& fsw;
  GroundTruth& truth;
  FaultInjector& injector;
  FaultSink& sink;
  RunRecorder& recorder;
  std::vector<Realtime>& realtime;
  const TerrainSpec& field;
  std::uint64_t steps_per_cycle = 4;
};

struct WallTimes {
  double physics_s = 0.0;
  double truth_s = 0.0;
  double fsw_s = 0.0;
  std::uint64_t physics_steps = 0;
};

// The end of the sol: loop control, not a verdict. The flight software reports its sequence done
// and no primitive in motion (for a settling second); the hard stop bounds the sol whatever it
// reports. (A world-side "the rover is at rest" condition was tried: the rover still settles at
// up to 1.5 cm/s and 1.2 deg/s in that second, so any useful threshold would change when existing
// sols end.)
class SolEnd {
 public:
  [[nodiscard]] bool reached(double t_s, const platform::FlightSoftware& fsw, const std::vector<Realtime>& realtime) {
    const bool all_sent = std::all_of(realtime.begin(), realtime.end(), [](const Realtime& r) { return r.sent; });
    if (!fsw.sequence_done() || !all_sent || fsw.active_primitive()) {
      done_since_s_ = -1.0;
      return false;
    }
    if (done_since_s_ < 0.0) done_since_s_ = t_s;
    return t_s - done_since_s_ >= 1.0;
  }

 private:
  double done_since_s_ = -1.0;
};

// A rover that slid or fell off the simulated field has nothing left to drive on.
[[nodiscard]] bool off_the_field(const TrueRoverState& now, const TerrainSpec& field) {
  const bool inside = now.p_WR[0] >= field.origin_x_m && now.p_WR[0] <= field.origin_x_m + field.size_x_m &&
                      now.p_WR[1] >= field.origin_y_m && now.p_WR[1] <= field.origin_y_m + field.size_y_m;
  return !inside;
}

// A start the rover cannot stand still on (a slope past the wheels' friction angle, a rock, a
// spike) is not an error: the sol goes on and the kernel judges the attitude and the suspension
// before any motion. It is said in the messages.
void note_unsettled_start(const SimHardware& hw, RunRecorder& recorder) {
  if (hw.physics().settle_speed_mps() <= 0.01) return;
  std::array<char, 128> line{};
  std::snprintf(line.data(), line.size(), "t=0.000 s: the rover did not come to rest at its start (%.3f m/s after settling)",
                hw.physics().settle_speed_mps());
  recorder.message(line.data());
}

// The 8 Hz loop; returns the sol time it ended at.
double run_loop(Sol& sol, const RunOptions& options, double hard_stop, WallTimes& wall, Clock::time_point wall0) {
  double t = 0.0;
  double next_progress = 600.0;
  platform::ActuatorFrame actuators;
  SolEnd end;
  while (true) {
    // 1. faults and real-time commands due now.
    sol.injector.apply(t, sol.recorder.admitted_steps(), sol.sink, sol.recorder.messages());
    for (Realtime& r : sol.realtime) {
      if (r.sent || t + 1e-9 < r.at_s) continue;
      for (const auto& u : r.uplinks) sol.fsw.uplink_realtime(u);
      r.sent = true;
    }
    // 2. the hardware.
    Clock::time_point c0 = Clock::now();
    const platform::HardwareFrame frame = sol.hw.exchange(actuators);
    wall.physics_s += seconds_since(c0);
    wall.physics_steps += sol.steps_per_cycle;
    sol.injector.after_cycle(sol.sink);
    t += platform::kCycle_s;
    // 3. the flight software.
    c0 = Clock::now();
    actuators = sol.fsw.cycle(t, frame);
    wall.fsw_s += seconds_since(c0);
    // 4. ground truth and records.
    const TrueRoverState& now = sol.hw.truth();
    c0 = Clock::now();
    sol.truth.observe(now);
    wall.truth_s += seconds_since(c0);
    sol.recorder.truth(now);
    for (const platform::LogEntry& e : sol.fsw.drain_log()) sol.recorder.log(e);
    sol.recorder.end_cycle();
    if (options.telemetry) sol.recorder.telemetry(telemetry_row(t, now, frame, sol.fsw, actuators));
    if (options.progress && t >= next_progress) {
      next_progress += 600.0;
      std::fprintf(stderr, "rover: t = %6.0f s  driven %6.1f m  steps %u  (%.0fx real time)\n", t,
                   sol.recorder.true_distance_m(), sol.recorder.admitted_steps(),
                   t / std::max(seconds_since(wall0), 1e-9));
    }
    if (end.reached(t, sol.fsw, sol.realtime)) return t;
    if (off_the_field(now, sol.field)) {
      std::array<char, 96> line{};
      std::snprintf(line.data(), line.size(), "t=%.3f s: the sol ended: the rover left the simulated terrain", t);
      sol.recorder.message(line.data());
      return t;
    }
    if (t >= hard_stop) {
      std::array<char, 96> line{};
      std::snprintf(line.data(), line.size(), "t=%.3f s: the sol ended (time limit) with commands still pending", t);
      sol.recorder.message(line.data());
      return t;
    }
  }
}

// The zones the map and report.json show: the ground's, those in force at some time of the sol.
void record_keepouts(const GroundTruth& truth, double end_s, RunRecord& rec) {
  for (const KeepoutInForce& z : truth.keepouts()) {
    const bool known = std::any_of(rec.keepouts.begin(), rec.keepouts.end(), [&](const kernel::Keepout& o) {
      return o.x_m == z.zone.x_m && o.y_m == z.zone.y_m && o.radius_m == z.zone.radius_m;
    });
    if (z.from_s <= end_s && z.from_s < z.until_s && !known) rec.keepouts.push_back(z.zone);
  }
}

// Drive summary: the true final pose, and the flight software's estimate as it reports it.
void record_drive(const TrueRoverState& final_state, const platform::FlightSoftware& fsw, RunRecord& rec) {
  const Pose6 final_true = pose_of(final_state);
  const kernel::Pose2 est = fsw.pose().pose;
  rec.drive.odometry_distance_m = fsw.pose().odometry_m;
  rec.drive.final_pose_true = final_true;
  rec.drive.final_pose_estimated =
      Pose6{est.x_m, est.y_m, final_true.z_m, est.heading_rad, fsw.imu().roll_rad, fsw.imu().pitch_rad};
  rec.drive.position_error_m = std::hypot(final_true.x_m - est.x_m, final_true.y_m - est.y_m);
}

// The navigator's counts and stage times, and the modes the sequence drove in.
void record_nav(const Scenario& scenario, const autonomy::NavStats& n, RunRecord& rec) {
  for (const SequencedCommand& c : scenario.sequence) {
    std::optional<kernel::DrivingMode> mode;
    if (const auto* a = std::get_if<ArcCommand>(&c.body)) mode = a->mode;
    if (const auto* g = std::get_if<GoToWaypointCommand>(&c.body)) mode = g->mode;
    if (mode && std::find(rec.nav.modes.begin(), rec.nav.modes.end(), *mode) == rec.nav.modes.end()) {
      rec.nav.modes.push_back(*mode);
    }
  }
  rec.nav.pairs_processed = n.pairs_processed;
  rec.nav.mean_points_per_pair =
      n.pairs_processed > 0 ? static_cast<double>(n.points) / static_cast<double>(n.pairs_processed) : 0.0;
  rec.nav.assessments = n.assessments;
  rec.nav.skipped_assessments = n.skipped_assessments;
  rec.nav.terrain_steps = n.terrain_steps;
  rec.nav.no_path_steps = n.no_path_steps;
  rec.nav.limit_cycle_turns = n.limit_cycle_turns;
  rec.nav.guarded_checks = n.guarded_checks;
  rec.nav.stereo_failures = n.stereo_failures;
  rec.timing.stereo_wall_s = n.stereo_wall_s;
  rec.timing.gestalt_wall_s = n.gestalt_wall_s;
  rec.timing.path_selection_wall_s = n.path_selection_wall_s;
}

}  // namespace

namespace {

// The saved pairs' file names, and the step each one was taken for (the first step proposed at or
// after its exposure).
void record_images(const std::vector<SavedPair>& pairs, RunRecord& rec) {
  constexpr std::array<const char*, platform::kCameraCount> kNames = {"navcam", "front_hazcam", "rear_hazcam"};
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const SavedPair& p = pairs[k];
    ImageRecord r;
    r.t_s = p.t_s;
    r.camera = kNames[platform::index(p.camera)];
    for (const StepRecord& st : rec.steps) {
      if (st.t_s >= p.t_s) {
        r.step = st.index;
        break;
      }
    }
    std::string stem = std::to_string(k + 1);
    stem.insert(0, stem.size() < 4 ? 4 - stem.size() : 0, '0');  // 0001, 0002, ...
    stem += "_" + r.camera;
    r.left_png = stem + "_left.png";
    r.right_png = stem + "_right.png";
    r.left_model = stem + "_left.json";
    r.right_model = stem + "_right.json";
    rec.images.push_back(std::move(r));
  }
}

}  // namespace

tl::expected<platform::ParamSet, RunError> run_parameters(const Scenario& scenario, const RunOptions& options) {
  return run_params(scenario, options, options.profile.value_or(scenario.profile));
}

tl::expected<RunResult, RunError> run_scenario(const Scenario& scenario, const RunOptions& options) {
  const Clock::time_point wall0 = Clock::now();
  const std::uint64_t seed = options.seed.value_or(scenario.seed);
  const ProfileName profile = options.profile.value_or(scenario.profile);
  auto params_or = run_params(scenario, options, profile);
  if (!params_or) return tl::unexpected(params_or.error());
  const platform::ParamSet& params = *params_or;
  auto terrain = run_terrain(scenario, params, seed);
  if (!terrain) return tl::unexpected(terrain.error());
  // The terrain lives in the result from here on: the hardware and the ground truth refer to it.
  RunResult result{RunRecord{}, std::move(*terrain), {}, {}};
  const Terrain& world = result.terrain;
  const auto hw_config = hardware_config(params);
  if (!hw_config) return tl::unexpected(hw_config.error());
  auto hw_or = SimHardware::create(world, scenario.rover.x_m, scenario.rover.y_m, scenario.rover.heading_rad,
                                   *hw_config, seed ^ 0x9E3779B97F4A7C15ULL);
  if (!hw_or) {
    // What the hardware refuses is the scenario's start (its place on the field, its ground):
    // bad input, reported at `rover:`.
    return tl::unexpected(RunError{RunErrorKind::start_refused, scenario.file, scenario.rover.line,
                                   "rover: the simulated rover cannot start there: " + hw_or.error()});
  }
  SimHardware& hw = **hw_or;
  // The oracle's inputs: the world (its index, shared with the image renderer to come), the rover
  // model and the ground's keep-outs from the scenario. Never the flight software's state.
  const WorldIndex world_index(world);
  GroundTruth truth(world_index, hw_config->physics.model, params.get("sim.fcl_margin_m"), ground_keepouts(scenario));

  // The flight software, its sequence and the real-time commands.
  autonomy::WaypointNavigator navigator(params);
  // The cameras render the same world the oracle judges, from the rover's true state.
  SimCameraScene camera_scene;
  camera_scene.world = &world_index;
  camera_scene.rover = [&hw] { return hw.truth(); };
  camera_scene.sol_start_h = 24.0 * static_cast<double>(scenario.sol.start_ms) / static_cast<double>(kernel::kSolLengthMs);
  camera_scene.sun = profile == ProfileName::opportunity ? SunSpec{math::deg_to_rad(-1.95), 0.0} : SunSpec{};
  auto camera_or = SimCameraDevice::create(std::move(camera_scene), params, seed ^ 0xCA3E8A5ULL);
  if (!camera_or) return tl::unexpected(RunError{RunErrorKind::simulator, "", 0, "simulator: " + camera_or.error()});
  SimCameraDevice& camera = **camera_or;
  camera.record(options.save_images);
  auto fsw_or = platform::FlightSoftware::create(flight_software_config(scenario, params), navigator, camera);
  if (!fsw_or) return tl::unexpected(RunError{RunErrorKind::bad_flight_software_config, "", 0, fsw_or.error()});
  platform::FlightSoftware& fsw = **fsw_or;
  std::vector<platform::Uplink> sequence;
  for (std::size_t i = 0; i < scenario.sequence.size(); ++i) {
    for (const auto& u : to_uplinks(scenario.sequence[i], static_cast<std::uint32_t>(i))) sequence.push_back(u);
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
  note_unsettled_start(hw, recorder);
  Sol sol{hw, fsw, truth, injector, sink, recorder, realtime, world.spec(),
          static_cast<std::uint64_t>(std::llround(platform::kCycle_s / hw_config->physics.dt_s))};
  WallTimes wall;
  if (options.started) options.started();
  const double t = run_loop(sol, options, hard_stop_s(scenario, options), wall, wall0);
  recorder.finish(t);

  RunRecord& rec = recorder.record();
  record_keepouts(truth, t, rec);
  record_drive(hw.truth(), fsw, rec);
  rec.safety = truth.record();
  rec.timing.sim_time_s = t;
  rec.timing.physics_wall_s = wall.physics_s;
  rec.timing.ground_truth_wall_s = wall.truth_s;
  rec.timing.flight_software_wall_s = wall.fsw_s - camera.render_wall_s();
  rec.timing.render_wall_s = camera.render_wall_s();
  record_nav(scenario, navigator.stats(), rec);
  // Steps actually taken: a parked rover at rest is not stepped (RoverPhysics::resting).
  rec.timing.physics_steps = wall.physics_steps - hw.physics().skipped_steps();
  rec.timing.wall_time_s = seconds_since(wall0);
  rec.timing.real_time_factor = rec.timing.wall_time_s > 0.0 ? t / rec.timing.wall_time_s : 0.0;
  if (options.save_images) record_images(camera.saved(), rec);
  for (const SimCameraDevice::Request& q : camera.requests()) rec.image_requests.push_back({q.t_s, q.camera});
  result.record = std::move(rec);
  result.images = camera.saved();
  if (!scenario.expect.empty()) {
    for (ExpectationMiss& m : check_expectation(scenario.expect, result.record)) {
      result.expectation_failures.push_back(std::move(m.message));
    }
  }
  return result;
}

tl::expected<void, RunError> check_start(const Scenario& scenario, const RunOptions& options) {
  RunOptions once = options;
  once.max_sol_s = 0.0;  // the loop ends after its first cycle
  once.progress = false;
  once.telemetry = false;
  once.started = nullptr;
  auto run = run_scenario(scenario, once);
  if (!run) return tl::unexpected(run.error());
  return {};
}

}  // namespace mer::sim
