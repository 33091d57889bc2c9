// The scenario runner (runner.hpp).
#include "mer/sim/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>

#include "mer/autonomy/navigator.hpp"
#include "mer/platform/flight_software.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/ground_truth.hpp"
#include "mer/sim/perception_record.hpp"
#include "mer/sim/sim_camera.hpp"
#include "mer/sim/sim_params.hpp"
#include "mer/sim/sim_hardware.hpp"
#include "mer/version.hpp"

namespace mer::sim {

namespace {

using platform::ObjectId;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

platform::Profile to_platform(ProfileName p) {
  return p == ProfileName::spirit ? platform::Profile::spirit : platform::Profile::opportunity;
}

std::array<char, 48> param_name(const std::string& s) {
  std::array<char, 48> out{};
  std::memcpy(out.data(), s.data(), std::min(s.size(), out.size() - 1));
  return out;
}

// ---- scenario commands -> uplinks -----------------------------------------------------------

std::vector<platform::Uplink> to_uplinks(const SequencedCommand& c, std::uint32_t index) {
  std::vector<platform::Uplink> out;
  auto push = [&](platform::UplinkBody b) {
    platform::Uplink u;
    u.index = index;
    u.body = std::move(b);
    u.timeout_s = c.timeout_s.value_or(0.0);
    out.push_back(std::move(u));
  };
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, ArcCommand>) {
          push(kernel::ArcCmd{x.curvature_per_m, x.length_m, x.mode});
        } else if constexpr (std::is_same_v<T, TurnInPlaceCommand>) {
          if (x.absolute) {
            push(platform::TurnToHeading{x.angle_rad});
          } else {
            push(kernel::TurnInPlaceCmd{x.angle_rad});
          }
        } else if constexpr (std::is_same_v<T, SteerCommand>) {
          push(kernel::SteerCmd{x.angles_rad});
        } else if constexpr (std::is_same_v<T, GoToWaypointCommand>) {
          push(kernel::GoToWaypointCmd{x.x_m, x.y_m, x.tolerance_m, x.mode});
        } else if constexpr (std::is_same_v<T, TurnToRockCommand>) {
          push(kernel::TurnToRockCmd{x.wedge_min_rad, x.wedge_max_rad});
        } else if constexpr (std::is_same_v<T, StopDrivingCommand>) {
          push(kernel::StopDrivingCmd{});
        } else if constexpr (std::is_same_v<T, CalSteeringCommand>) {
          push(kernel::CalSteeringCmd{});
        } else if constexpr (std::is_same_v<T, KeepoutCommand>) {
          if (x.clear) push(kernel::KeepoutClearCmd{});
          for (const kernel::Keepout& k : x.add) push(kernel::KeepoutAddCmd{k});
        } else if constexpr (std::is_same_v<T, ClearMotionErrorCommand>) {
          push(kernel::ClearMotionErrorCmd{});
        } else if constexpr (std::is_same_v<T, SetParamCommand>) {
          push(platform::SetParam{param_name(x.name), x.value});
        } else if constexpr (std::is_same_v<T, WaitCommand>) {
          push(platform::Wait{x.duration_s});
        }
      },
      c.body);
  return out;
}

// ---- the fault injector ---------------------------------------------------------------------

std::optional<std::size_t> motor_index(const std::string& target) {
  const auto m = parse_motor(target);
  return m ? std::optional(static_cast<std::size_t>(*m)) : std::nullopt;
}

std::optional<ObjectId> object_named(std::string_view n) {
  for (std::size_t i = 0; i < platform::kObjectCount; ++i) {
    const auto id = static_cast<ObjectId>(i);
    if (platform::name(id) == n) return id;
  }
  return std::nullopt;
}

std::string_view camera_name(platform::CameraId c) {
  switch (c) {
    case platform::CameraId::navcam: return "navcam";
    case platform::CameraId::front_hazcam: return "front_hazcam";
    case platform::CameraId::rear_hazcam: return "rear_hazcam";
  }
  return "?";
}

struct ActiveFault {
  FaultSpec spec;
  bool started = false;
  bool ended = false;
  double start_s = 0.0;
};

class FaultInjector {
 public:
  explicit FaultInjector(const std::vector<FaultSpec>& faults) {
    for (const FaultSpec& f : faults) faults_.push_back(ActiveFault{f});
  }

  // Route faults name "FROM->TO" (object names as in platform::name(ObjectId)).
  static tl::expected<std::pair<ObjectId, ObjectId>, std::string> route(const FaultSpec& f) {
    std::string r = f.target.empty() ? std::string(f.kind == FaultKind::message_loss ? "DRIVE->KRN" : "NAV->MOBM")
                                     : f.target;
    const auto arrow = r.find("->");
    if (arrow == std::string::npos) return tl::unexpected("route '" + r + "' is not FROM->TO");
    const auto from = object_named(r.substr(0, arrow));
    const auto to = object_named(r.substr(arrow + 2));
    if (!from || !to) return tl::unexpected("route '" + r + "' names an unknown object");
    return std::pair{*from, *to};
  }

  // Everything due at time t (seconds into the sol) with `steps` primitives admitted so far.
  void apply(double t, std::uint32_t steps, SimHardware& hw, SimCameraDevice& camera,
             platform::FlightSoftware& fsw, std::vector<std::string>& messages) {
    for (ActiveFault& a : faults_) {
      if (!a.started) {
        const bool due = a.spec.at_s ? t + 1e-9 >= *a.spec.at_s : (a.spec.at_step && steps >= *a.spec.at_step);
        if (!due) continue;
        a.started = true;
        a.start_s = t;
        set(a.spec, true, hw, camera, fsw);
        char line[160];
        std::snprintf(line, sizeof line, "t=%.3f s: fault injected: %s%s%s", t, std::string(name(a.spec.kind)).c_str(),
                      a.spec.target.empty() ? "" : " on ", a.spec.target.c_str());
        messages.emplace_back(line);
      } else if (!a.ended && a.spec.duration_s && t + 1e-9 >= a.start_s + *a.spec.duration_s) {
        a.ended = true;
        set(a.spec, false, hw, camera, fsw);
        char line[160];
        std::snprintf(line, sizeof line, "t=%.3f s: fault cleared: %s", t, std::string(name(a.spec.kind)).c_str());
        messages.emplace_back(line);
      }
    }
  }

 private:
  static void set(const FaultSpec& f, bool on, SimHardware& hw, SimCameraDevice& camera,
                  platform::FlightSoftware& fsw) {
    DeviceFaults& d = hw.faults();
    const std::size_t motor = motor_index(f.target).value_or(0);
    switch (f.kind) {
      case FaultKind::motor_stall: d.stall[motor] = on; break;
      case FaultKind::motor_overheat: d.overheat[motor] = on; break;
      case FaultKind::encoder_loss: d.encoder_loss[motor] = on; break;
      case FaultKind::pot_bad: d.pot_bad = on; break;
      case FaultKind::imu_dropout: d.imu_dropout = on; break;
      case FaultKind::imu_bias:  // magnitude: deg/s on the yaw axis (default 0.5)
        d.gyro_bias_rad_per_s[2] = on ? math::deg_to_rad(f.magnitude.value_or(0.5)) : 0.0;
        break;
      case FaultKind::imu_spike:  // magnitude: deg of roll rate integrated over one cycle (45)
        if (on) d.gyro_bias_rad_per_s[0] = math::deg_to_rad(f.magnitude.value_or(45.0)) / platform::kCycle_s;
        break;
      case FaultKind::camera_fail:  // the named camera (navcam, front_hazcam, rear_hazcam; all if none)
      case FaultKind::image_corrupt:
        for (std::size_t c = 0; c < platform::kCameraCount; ++c) {
          if (!f.target.empty() && f.target != camera_name(static_cast<platform::CameraId>(c))) continue;
          (f.kind == FaultKind::camera_fail ? camera.faults().no_response : camera.faults().corrupt)[c] = on;
        }
        break;
      case FaultKind::tables_corrupt:
        if (on) fsw.corrupt_drive_tables();
        break;
      case FaultKind::idd_unstow: d.idd_unstowed = on; break;
      case FaultKind::contact_switch: d.contact_switch = on; break;
      case FaultKind::arb_rescind: fsw.set_resource(kernel::Resource::arb_granted, !on); break;
      case FaultKind::acm_not_ok: fsw.set_resource(kernel::Resource::acm_ok_to_drive, !on); break;
      case FaultKind::sw_disable: fsw.set_resource(kernel::Resource::sw_enabled, !on); break;
      case FaultKind::message_loss:
      case FaultKind::message_delay: {
        const auto r = route(f);
        if (!r) break;  // checked before the run
        if (!on) {
          fsw.bus().clear_route_fault(r->first, r->second);
        } else if (f.kind == FaultKind::message_loss) {
          fsw.bus().set_route_fault(r->first, r->second, platform::RouteFault{true, 0.0});
        } else {
          fsw.bus().set_route_fault(r->first, r->second, platform::RouteFault{false, f.magnitude.value_or(2.0)});
        }
        break;
      }
    }
  }

 public:
  // One-cycle effects end here (the spike).
  void after_cycle(SimHardware& hw) {
    for (ActiveFault& a : faults_) {
      if (a.spec.kind == FaultKind::imu_spike && a.started && !a.ended) {
        hw.faults().gyro_bias_rad_per_s[0] = 0.0;
        a.ended = true;
      }
    }
  }

 private:
  std::vector<ActiveFault> faults_;
};

// ---- poses ----------------------------------------------------------------------------------

math::Quat attitude(const TrueRoverState& s) { return math::Quat(s.q_WR[0], s.q_WR[1], s.q_WR[2], s.q_WR[3]); }

Pose6 pose_of(const TrueRoverState& s) {
  const math::HeadingPitchRoll e = math::heading_pitch_roll(attitude(s));
  return Pose6{s.p_WR[0], s.p_WR[1], s.p_WR[2], e.heading_rad, e.roll_rad, e.pitch_rad};
}

double tilt_deg(const TrueRoverState& s) { return math::rad_to_deg(math::tilt_rad(attitude(s))); }

// The record of one drive primitive, when it is proposed (or, for a directed one, admitted).
StepRecord step_record(const kernel::Primitive& p, double t_s, int index, int command_index) {
  StepRecord s;
  s.index = index;
  s.t_s = t_s;
  s.command_index = command_index;
  s.kind = p.kind;
  s.curvature_per_m = p.curvature_per_m;
  s.length_m = p.length_m;
  s.turn_deg = math::rad_to_deg(p.turn_rad);
  return s;
}

std::string fmt(const char* f, double a, const std::string& b = {}) {
  char line[256];
  std::snprintf(line, sizeof line, f, a, b.c_str());
  return line;
}

}  // namespace

// ---- the expectation ------------------------------------------------------------------------

std::vector<std::string> check_expectation(const Expectation& e, const RunRecord& r) {
  std::vector<std::string> bad;
  if (e.outcomes) {
    std::vector<CommandOutcome> got;
    for (const CommandRecord& c : r.commands) {
      if (!c.realtime) got.push_back(c.outcome);
    }
    for (std::size_t i = 0; i < std::max(got.size(), e.outcomes->size()); ++i) {
      const std::string_view want = i < e.outcomes->size() ? name((*e.outcomes)[i]) : "(none)";
      const std::string_view have = i < got.size() ? name(got[i]) : "(none)";
      if (want != have) {
        bad.push_back("command " + std::to_string(i) + ": expected " + std::string(want) + ", got " +
                      std::string(have));
      }
    }
  }
  if (e.faults) {
    std::vector<kernel::FaultType> got;
    for (const FaultRecord& f : r.kernel.faults) got.push_back(f.type);
    if (got != *e.faults) {
      std::string g, w;
      for (const auto t : got) g += (g.empty() ? "" : ",") + std::string(kernel::name(t));
      for (const auto t : *e.faults) w += (w.empty() ? "" : ",") + std::string(kernel::name(t));
      bad.push_back("faults: expected [" + w + "], got [" + g + "]");
    }
  }
  if (e.final_within_m) {
    const double d = std::hypot(r.drive.final_pose_true.x_m - e.final_within_m->x_m,
                                r.drive.final_pose_true.y_m - e.final_within_m->y_m);
    if (!(d <= e.final_within_m->radius_m)) {
      bad.push_back(fmt("final position %.3f m from the expected point", d) + " (allowed " +
                    fmt("%.3f m)", e.final_within_m->radius_m));
    }
  }
  if (e.hazard_contacts_max && r.safety.hazard_contacts > *e.hazard_contacts_max) {
    bad.push_back("hazard_contacts " + std::to_string(r.safety.hazard_contacts) + " > " +
                  std::to_string(*e.hazard_contacts_max));
  }
  if (e.keepout_entries_max && r.safety.keepout_entries > *e.keepout_entries_max) {
    bad.push_back("keepout_entries " + std::to_string(r.safety.keepout_entries) + " > " +
                  std::to_string(*e.keepout_entries_max));
  }
  return bad;
}

// ---- the run --------------------------------------------------------------------------------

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
    if (f.kind == FaultKind::message_loss || f.kind == FaultKind::message_delay) {
      if (const auto r = FaultInjector::route(f); !r) {
        return tl::unexpected(RunError{RunErrorKind::bad_fault_route, scenario.file, f.line, r.error()});
      }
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
  hw_config.noise.gyro_dps = params.get("sim.gyro_noise_dps");
  hw_config.noise.accel_mps2 = params.get("sim.accel_noise_mps2");
  hw_config.noise.pot_deg = params.get("sim.pot_noise_deg");
  hw_config.noise.current_a = params.get("sim.current_noise_a");
  const double steps_per_cycle = platform::kCycle_s / hw_config.physics.dt_s;
  if (std::fabs(steps_per_cycle - std::round(steps_per_cycle)) > 1e-9) {
    return tl::unexpected(RunError{RunErrorKind::bad_time_step, "", 0,
                                   "parameter 'sim.dt_s' must divide the 0.125 s cycle into whole steps"});
  }
  auto hw = SimHardware::create(world, scenario.rover.x_m, scenario.rover.y_m, scenario.rover.heading_rad,
                                hw_config, seed ^ 0x9E3779B97F4A7C15ULL);
  if (!hw) return tl::unexpected(RunError{RunErrorKind::simulator, "", 0, "simulator: " + hw.error()});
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
  struct Realtime {
    double at_s;
    std::vector<platform::Uplink> uplinks;
    bool sent = false;
  };
  std::vector<Realtime> realtime;
  for (std::size_t i = 0; i < scenario.realtime.size(); ++i) {
    const auto index = static_cast<std::uint32_t>(scenario.sequence.size() + i);
    realtime.push_back({scenario.realtime[i].at_s, to_uplinks(scenario.realtime[i].command, index)});
  }
  FaultInjector injector(scenario.faults);

  // The record.
  RunRecord& rec = result.record;
  rec.scenario = scenario.name;
  rec.scenario_file = scenario.file;
  rec.seed = seed;
  rec.profile = profile;
  rec.version = kMerVersion;
  rec.terrain.area_m2 = result.terrain.area_m2();
  rec.terrain.rocks_total = result.terrain.rocks().size();
  rec.terrain.rocks_by_min_diameter = count_rocks_by_min_diameter(result.terrain.rocks());
  for (std::size_t i = 0; i < scenario.sequence.size(); ++i) {
    CommandRecord c;
    c.index = static_cast<int>(i);
    c.cmd = scenario.sequence[i].kind();
    rec.commands.push_back(c);
  }
  for (std::size_t i = 0; i < scenario.realtime.size(); ++i) {
    CommandRecord c;
    c.index = static_cast<int>(scenario.sequence.size() + i);
    c.cmd = scenario.realtime[i].command.kind();
    c.realtime = true;
    rec.commands.push_back(c);
  }
  std::map<kernel::CommandId, std::uint32_t> id_to_index;
  std::vector<bool> started(rec.commands.size(), false);
  std::vector<bool> completed(rec.commands.size(), false);
  constexpr std::size_t kNoStep = static_cast<std::size_t>(-1);
  std::size_t open_step = kNoStep;  // index into rec.steps of the primitive in motion
  double step_true_start = 0.0;
  double true_distance = 0.0;
  TrueRoverState last_truth = hw.value()->truth();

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
  std::uint32_t admitted_steps = 0;
  while (true) {
    // 1. faults and real-time commands due now.
    injector.apply(t, admitted_steps, **hw, camera, fsw, rec.messages);
    for (Realtime& r : realtime) {
      if (!r.sent && t + 1e-9 >= r.at_s) {
        for (const auto& u : r.uplinks) fsw.uplink_realtime(u);
        r.sent = true;
      }
    }
    // 2. the hardware.
    Clock::time_point c0 = Clock::now();
    platform::HardwareFrame frame = hw.value()->exchange(actuators);
    physics_wall += seconds_since(c0);
    physics_steps += static_cast<std::uint64_t>(std::llround(steps_per_cycle));
    injector.after_cycle(**hw);
    t += platform::kCycle_s;
    // 3. the flight software.
    c0 = Clock::now();
    actuators = fsw.cycle(t, frame);
    fsw_wall += seconds_since(c0);
    // 4. ground truth and records.
    const TrueRoverState& now = hw.value()->truth();
    c0 = Clock::now();
    truth.observe(now);
    truth_wall += seconds_since(c0);
    true_distance += std::hypot(now.p_WR[0] - last_truth.p_WR[0], now.p_WR[1] - last_truth.p_WR[1]);
    last_truth = now;

    for (const platform::LogEntry& e : fsw.drain_log()) {
      if (record_perception(e, rec)) continue;  // goodness map, visodom (perception_record.hpp)
      const double ts = e.t_s;
      if (const auto* a = std::get_if<kernel::Action>(&e.body)) {
        if (const auto* admit = std::get_if<kernel::AdmitMotion>(a)) {
          ++admitted_steps;
          ++rec.kernel.admitted;
          const kernel::Primitive& p = admit->grant.primitive();
          // A proposed primitive was logged as a step when proposed; a directed one is admitted
          // on its command and becomes a step here.
          const bool pending_proposal =
              !rec.steps.empty() && !rec.steps.back().admitted && !rec.steps.back().veto;
          if (!pending_proposal) {
            const auto it = id_to_index.find(admit->grant.command());
            const int command = it == id_to_index.end() ? -1 : static_cast<int>(it->second);
            rec.steps.push_back(step_record(p, ts, static_cast<int>(rec.steps.size()) + 1, command));
          }
          StepRecord& s = rec.steps.back();
          s.admitted = true;
          open_step = rec.steps.size() - 1;
          step_true_start = true_distance;
        } else if (const auto* v = std::get_if<kernel::Veto>(a)) {
          ++rec.kernel.vetoed[v->reason];
          if (!v->command && !rec.steps.empty() && !rec.steps.back().admitted && !rec.steps.back().veto) {
            rec.steps.back().veto = v->reason;
          }
        } else if (const auto* f = std::get_if<kernel::FaultRaised>(a)) {
          rec.kernel.faults.push_back(FaultRecord{ts, f->type, f->cls});
          rec.messages.push_back(fmt("t=%.3f s: kernel fault %s", ts, std::string(kernel::name(f->type))));
        }
      } else if (const auto* p = std::get_if<platform::ProposalLog>(&e.body)) {
        StepRecord s = step_record(p->primitive, ts, static_cast<int>(rec.steps.size()) + 1,
                                   static_cast<int>(p->index));
        s.autonav = p->candidate >= 0;  // chosen by path selection
        rec.steps.push_back(s);
        if (p->candidate >= 0) ++rec.drive.autonav_steps;
      } else if (const auto* cs = std::get_if<platform::CommandStarted>(&e.body)) {
        id_to_index[cs->id] = cs->index;
        CommandRecord& c = rec.commands[cs->index];
        if (!started[cs->index]) {
          started[cs->index] = true;
          c.start_s = ts;
        }
      } else if (const auto* cd = std::get_if<platform::CommandDone>(&e.body)) {
        CommandRecord& c = rec.commands[cd->index];
        c.end_s = ts;
        // One scenario command may be several uplinks (KEEPOUT add lists): the first outcome other
        // than success stays.
        if (!completed[cd->index] || c.outcome == CommandOutcome::success) {
          c.outcome = to_command_outcome(cd->outcome);
          if (cd->fault) c.fault = *cd->fault;
          if (cd->veto) c.veto = *cd->veto;
          if (cd->param_error) c.param_error = *cd->param_error;  // SET_PARAM refused
        }
        completed[cd->index] = true;
      } else if (const auto* pe = std::get_if<platform::PrimitiveEndLog>(&e.body)) {
        if (open_step != kNoStep) {
          StepRecord& s = rec.steps[open_step];
          s.end_s = ts;
          s.odometry_distance_m = pe->odometry_m;
          s.true_distance_m = true_distance - step_true_start;
          open_step = kNoStep;
        }
      } else if (const auto* n = std::get_if<platform::NoteLog>(&e.body)) {
        rec.messages.push_back(fmt("t=%.3f s: %s", ts, n->text));
      }
    }
    if (open_step != kNoStep) rec.steps[open_step].max_tilt_deg = std::max(rec.steps[open_step].max_tilt_deg, tilt_deg(now));

    if (options.telemetry) {
      TelemetryRow row;
      row.t_s = t;
      row.true_pose = pose_of(now);
      row.est_pose = fsw.pose().pose;
      row.tilt_deg = tilt_deg(now);
      row.rocker_deg = math::rad_to_deg(now.rocker_left_rad);
      row.bogie_left_deg = math::rad_to_deg(now.bogie_left_rad);
      row.bogie_right_deg = math::rad_to_deg(now.bogie_right_rad);
      for (std::size_t i = 0; i < kernel::kMotorCount; ++i) row.current_a[i] = frame.motors[i].current_a;
      row.kernel_mode = kernel::mode_id(fsw.kernel_state().mode);
      if (const auto p = fsw.active_primitive()) row.primitive = p->kind;
      rec.telemetry.push_back(std::move(row));
    }
    if (options.progress && t >= next_progress) {
      next_progress += 600.0;
      std::fprintf(stderr, "rover: t = %6.0f s  driven %6.1f m  steps %u  (%.0fx real time)\n", t, true_distance,
                   admitted_steps, t / std::max(seconds_since(wall0), 1e-9));
    }
    // End of the sol.
    const bool all_sent = std::all_of(realtime.begin(), realtime.end(), [](const Realtime& r) { return r.sent; });
    if (fsw.sequence_done() && all_sent && !fsw.active_primitive()) {
      if (done_since < 0.0) done_since = t;
      if (t - done_since >= 1.0) break;
    } else {
      done_since = -1.0;
    }
    if (t >= tod_stop) {
      rec.messages.push_back(fmt("t=%.3f s: the sol ended (time limit) with commands still pending%s", t));
      break;
    }
  }
  for (std::size_t i = 0; i < rec.commands.size(); ++i) {
    if (started[i] && !completed[i]) rec.commands[i].end_s = t;  // never completed: stays not_run
  }
  // The zones the map and report.json show: the ground's, those in force at some time of the sol.
  for (const KeepoutInForce& z : truth.keepouts()) {
    const bool known = std::any_of(rec.keepouts.begin(), rec.keepouts.end(), [&](const kernel::Keepout& o) {
      return o.x_m == z.zone.x_m && o.y_m == z.zone.y_m && o.radius_m == z.zone.radius_m;
    });
    if (z.from_s <= t && z.from_s < z.until_s && !known) rec.keepouts.push_back(z.zone);
  }

  // Drive summary.
  const Pose6 final_true = pose_of(hw.value()->truth());
  const kernel::Pose2 est = fsw.pose().pose;
  rec.drive.odometry_distance_m = fsw.pose().odometry_m;
  rec.drive.true_distance_m = true_distance;
  rec.drive.steps = rec.kernel.admitted;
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
  if (!scenario.expect.empty()) result.expectation_failures = check_expectation(scenario.expect, rec);
  return result;
}

}  // namespace mer::sim
