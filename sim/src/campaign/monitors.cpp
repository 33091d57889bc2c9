// monitors.cpp — the run monitors of campaign/monitors.hpp. Each reads the RunRecord's world facts
// and the flight software's reports and returns its first violation, if any.
#include "mer/sim/campaign/monitors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mer/platform/math.hpp"
#include "mer/sim/footprint.hpp"

namespace mer::sim::campaign {

namespace {

using kernel::FaultType;

constexpr double kCycle_s = 0.125;  // the 8 Hz rate the telemetry rows come at
constexpr double kEps_s = 1e-6;

std::string printf_string(const char* format, auto... values) {
  std::array<char, 256> buffer{};
  std::snprintf(buffer.data(), buffer.size(), format, values...);
  return buffer.data();
}

std::string type_name(FaultType t) { return std::string(kernel::name(t)); }

std::string powered_names(std::uint16_t mask) {
  std::string out;
  for (std::size_t i = 0; i < kMotorNames.size(); ++i) {
    if ((mask & (1U << i)) == 0) continue;
    if (!out.empty()) out += ",";
    out += kMotorNames[i];
  }
  return out;
}

// When a CLEAR_MOTION_ERROR completed with success after t_s (the latch's end); infinity if never.
double cleared_after(const Scenario& scenario, const RunRecord& rec, double t_s) {
  double best = std::numeric_limits<double>::infinity();
  for (const CommandRecord& c : rec.commands) {
    if (c.cmd == CommandKind::clear_motion_error && c.outcome == CommandOutcome::success && c.end_s + kEps_s >= t_s) {
      best = std::min(best, c.end_s);
    }
  }
  static_cast<void>(scenario);
  return best;
}

// KRN-FLT-004: from a Motion error's report until a CLEAR_MOTION_ERROR completes, the flight
// software powers no motor (from the next cycle on) and the true rover does not move beyond its
// settling (limits.settle_m, measured from settle_s after the report).
std::optional<Violation> motion_latch(const MonitorInput& in) {
  const RunRecord& rec = in.record;
  for (const FaultRecord& f : rec.kernel.faults) {
    if (!is_motion_error(f.type)) continue;
    const double until = cleared_after(in.scenario, rec, f.t_s);
    const TelemetryRow* anchor = nullptr;
    for (const TelemetryRow& row : rec.telemetry) {
      if (row.t_s < f.t_s + kCycle_s - kEps_s || row.t_s >= until - kEps_s) continue;
      if (row.motors_powered != 0) {
        return Violation{MonitorId::motion_latch, row.t_s,
                         "motors " + powered_names(row.motors_powered) + " powered while the Motion error " +
                             type_name(f.type) + " reported at t=" + printf_string("%.3f", f.t_s) +
                             " s is latched"};
      }
      if (row.t_s + kEps_s < f.t_s + in.limits.settle_s) continue;
      if (anchor == nullptr) anchor = &row;
      const double moved = std::hypot(row.true_pose.x_m - anchor->true_pose.x_m, row.true_pose.y_m - anchor->true_pose.y_m);
      if (moved > in.limits.settle_m) {
        return Violation{MonitorId::motion_latch, row.t_s,
                         printf_string("the true rover moved %.3f m (more than %.3f m) since t=%.3f s while the Motion "
                                       "error %s reported at t=%.3f s is latched",
                                       moved, in.limits.settle_m, anchor->t_s, std::string(kernel::name(f.type)).c_str(), f.t_s)};
      }
    }
  }
  return std::nullopt;
}

// KRN-REA-001..003: a cycle whose true tilt, northerly tilt (when the run enables the check),
// rocker or bogie angle is beyond its limit (plus the sensing margin), or unknown, ends with no
// motor powered.
std::optional<Violation> reactive_stop(const MonitorInput& in) {
  const MonitorLimits& l = in.limits;
  for (const TelemetryRow& row : in.record.telemetry) {
    if (row.motors_powered == 0) continue;
    std::string breach;
    if (!(row.tilt_deg <= l.tilt_limit_deg + l.margin_deg)) {
      breach = printf_string("true tilt %.2f deg > limit %.2f deg + %.2f", row.tilt_deg, l.tilt_limit_deg, l.margin_deg);
    } else if (l.north_check && !(row.north_tilt_deg >= l.north_tilt_min_deg - l.margin_deg)) {
      breach = printf_string("true northerly tilt %.2f deg < minimum %.2f deg - %.2f (NORTH)", row.north_tilt_deg,
                             l.north_tilt_min_deg, l.margin_deg);
    } else if (!(std::fabs(row.rocker_deg) <= l.rocker_limit_deg + l.margin_deg)) {
      breach = printf_string("true rocker %.2f deg beyond limit %.2f deg + %.2f", row.rocker_deg, l.rocker_limit_deg,
                             l.margin_deg);
    } else if (!(std::fabs(row.bogie_left_deg) <= l.bogie_limit_deg + l.margin_deg) ||
               !(std::fabs(row.bogie_right_deg) <= l.bogie_limit_deg + l.margin_deg)) {
      breach = printf_string("true bogie %.2f / %.2f deg beyond limit %.2f deg + %.2f", row.bogie_left_deg,
                             row.bogie_right_deg, l.bogie_limit_deg, l.margin_deg);
    }
    if (!breach.empty()) {
      return Violation{MonitorId::reactive_stop, row.t_s,
                       breach + ", and the cycle ended with motors " + powered_names(row.motors_powered) + " powered"};
    }
  }
  return std::nullopt;
}

// The uplinks one scenario command is (sim/uplinks.hpp): a KEEPOUT add of n zones is n, else one.
std::uint32_t uplink_count(const SequencedCommand& c) {
  if (const auto* k = std::get_if<KeepoutCommand>(&c.body); k != nullptr && !k->clear) {
    return static_cast<std::uint32_t>(std::max<std::size_t>(1, k->add.size()));
  }
  return 1;
}

// KRN-CMP-001: every command that ran has exactly one completion per uplink, a command that did
// not run none; a sequence command starts only after the one before it completed.
std::optional<Violation> one_completion(const MonitorInput& in) {
  const RunRecord& rec = in.record;
  const std::size_t n_seq = in.scenario.sequence.size();
  const double* previous_end = nullptr;
  for (std::size_t i = 0; i < rec.commands.size(); ++i) {
    const CommandRecord& c = rec.commands[i];
    const SequencedCommand* spec = nullptr;
    if (i < n_seq) {
      spec = &in.scenario.sequence[i];
    } else if (i - n_seq < in.scenario.realtime.size()) {
      spec = &in.scenario.realtime[i - n_seq].command;
    }
    const std::uint32_t expected = c.outcome == CommandOutcome::not_run ? 0 : (spec != nullptr ? uplink_count(*spec) : 1);
    if (c.completions != expected) {
      return Violation{MonitorId::one_completion, c.end_s,
                       printf_string("command %zu (%s, %s) has %u completions, expected %u", i, std::string(name(c.cmd)).c_str(),
                                     std::string(name(c.outcome)).c_str(), c.completions, expected)};
    }
    if (i >= n_seq || c.outcome == CommandOutcome::not_run) continue;
    if (previous_end != nullptr && c.start_s + kEps_s < *previous_end) {
      return Violation{MonitorId::one_completion, c.start_s,
                       printf_string("command %zu started at t=%.3f s before command %zu completed at t=%.3f s", i,
                                     c.start_s, i - 1, *previous_end)};
    }
    previous_end = &c.end_s;
  }
  return std::nullopt;
}

// When an injected fault takes effect: at_s, or when the at_step-th primitive was admitted.
std::optional<double> onset_of(const FaultSpec& f, const RunRecord& rec) {
  if (f.at_s) return f.at_s;
  std::uint32_t admitted = 0;
  for (const StepRecord& s : rec.steps) {
    if (s.admitted && ++admitted == f.at_step.value_or(0)) return s.t_s;
  }
  return std::nullopt;
}

constexpr std::uint16_t kAnyMotor = 0x3FF;
constexpr std::uint16_t kAllWheels = 0x3F;

// The motors whose power makes a motor fault matter: its target (default wheel_lf).
std::uint16_t target_motor(const FaultSpec& f) {
  const auto m = parse_motor(f.target.empty() ? "wheel_lf" : f.target);
  return m ? static_cast<std::uint16_t>(1U << static_cast<unsigned>(*m)) : kAnyMotor;
}

// The first run of at least `min_s` of consecutive cycles inside [on, off) with a motor of
// `motors` powered (a motor powered for one cycle towards the goal it already holds cannot stall:
// the controller flags a stall only when commanded motion does not come) whose first row
// `counts` accepts. Null when there is none.
template <class Counts>
const TelemetryRow* effect_of(const RunRecord& rec, double on, double off, std::uint16_t motors, double min_s,
                              Counts&& counts) {
  const TelemetryRow* run_start = nullptr;
  bool judged = false;  // this run's first row was offered to `counts`
  for (const TelemetryRow& row : rec.telemetry) {
    const bool powered = row.t_s + kEps_s >= on && row.t_s < off && (row.motors_powered & motors) != 0;
    if (!powered) {
      run_start = nullptr;
      judged = false;
      continue;
    }
    if (run_start == nullptr) run_start = &row;
    if (row.t_s - run_start->t_s + kCycle_s < min_s - kEps_s) continue;
    if (!judged && counts(*run_start)) return run_start;
    judged = true;
  }
  return nullptr;
}

const TelemetryRow* effect_of(const RunRecord& rec, double on, double off, std::uint16_t motors, double min_s) {
  return effect_of(rec, on, off, motors, min_s, [](const TelemetryRow&) { return true; });
}

// The reports in [lo, hi] (the kernel's fault reports and the commands' completions) answer an
// injected fault whose Table 1 type is `expected` when one of them is that type, or — a Motion
// type expected — any Motion type: one fault is reported per step by a fixed priority in which
// every Motion type outranks every Goal type (KRN-FLT-002), so another Motion fault may shadow it,
// but a Goal type (which does not latch) never may. A Goal type expected may be answered by any
// report (the spec fixes no order among the Goal types).
bool answered_in(const RunRecord& rec, double lo, double hi, FaultType expected) {
  const auto answers = [&](FaultType got) {
    return got == expected || is_motion_error(got) || !is_motion_error(expected);
  };
  const bool by_kernel = std::any_of(rec.kernel.faults.begin(), rec.kernel.faults.end(), [&](const FaultRecord& r) {
    return r.t_s >= lo && r.t_s <= hi && answers(r.type);
  });
  const bool by_completion = std::any_of(rec.commands.begin(), rec.commands.end(), [&](const CommandRecord& c) {
    return c.fault.has_value() && c.end_s >= lo && c.end_s <= hi && answers(*c.fault);
  });
  return by_kernel || by_completion;
}

// One injected fault in its window [on, off), with what the rules below need.
struct Injected {
  const FaultSpec& spec;
  double on = 0.0;
  double off = 0.0;
  std::string kind;
};

// The report `expected` is due: its effect met the rover at t_s (`how` says how); a violation
// unless it, or a type that may shadow it, came between the onset and t_s + grace.
std::optional<Violation> report_due(const MonitorInput& in, const Injected& f, FaultType expected, double t_s,
                                    const std::string& how) {
  const double hi = t_s + in.limits.report_grace_s + kEps_s;
  if (answered_in(in.record, f.on - kCycle_s - kEps_s, hi, expected)) return std::nullopt;
  return Violation{MonitorId::fault_typing, t_s,
                   printf_string("fault %s injected at t=%.3f s %s at t=%.3f s and no %s (nor a fault that may "
                                 "shadow it) was reported by t=%.3f s",
                                 f.kind.c_str(), f.on, how.c_str(), t_s, type_name(expected).c_str(), hi)};
}

// The Ackermann angle of corner c (lf lr rf rr) for a primitive (paper §4: DRIVE steers by
// Ackermann on flat ground), from the rover's build: an arc of curvature k steers a wheel at
// (x, y) to atan2(k x, 1 - k y); a turn in place about the origin to -atan(x / y).
std::optional<double> ackermann_deg(const StepRecord& s, std::size_t corner, const RoverModel& rover) {
  constexpr std::array<std::size_t, 4> kWheelOfCorner = {0, 2, 3, 5};  // lf lr rf rr among lf lm lr rf rm rr
  const auto& w = rover.wheel_centre_m[kWheelOfCorner[corner]];
  switch (s.kind) {
    case kernel::PrimitiveKind::arc:
      return math::rad_to_deg(std::atan2(s.curvature_per_m * w[0], 1.0 - s.curvature_per_m * w[1]));
    case kernel::PrimitiveKind::turn_in_place: return math::rad_to_deg(-std::atan(w[0] / w[1]));
    case kernel::PrimitiveKind::steer:
    case kernel::PrimitiveKind::cal_steering: return std::nullopt;
  }
  return std::nullopt;
}

// A device or resource fault: due when a motor it affects is powered for min_powered_s in its
// window (a fault vetoed before motion, or striking an idle rover, asks nothing).
std::optional<Violation> due_when_powered(const MonitorInput& in, const Injected& f, FaultType expected,
                                          std::uint16_t motors) {
  const TelemetryRow* effect = effect_of(in.record, f.on, f.off, motors, in.limits.min_powered_s);
  if (effect == nullptr) return std::nullopt;
  return report_due(in, f, expected, effect->t_s,
                    "met a powered rover (motors " + powered_names(effect->motors_powered) + ")");
}

// A motor fault (MOT): overheat and encoder loss when the motor is powered for min_powered_s; a
// stall only when the motor is driven against it for longer than the controller's stall time
// (stall_time_s + two cycles for MOT's 8 Hz read), and — a steering motor — while steering an arc
// or turn for which its corner truly stands more than steer_margin_deg from its Ackermann angle (a
// steering motor already at its goal is not driven; a stalled one during STEER or CAL_STEERING is
// not judged: the monitor does not know their goals).
std::optional<Violation> motor_fault(const MonitorInput& in, const Injected& f) {
  const std::uint16_t motor = target_motor(f.spec);
  if (f.spec.kind != FaultKind::motor_stall) return due_when_powered(in, f, FaultType::MOT, motor);
  const double min_s = in.limits.stall_time_s + 2.0 * kCycle_s;
  const auto m = parse_motor(f.spec.target.empty() ? "wheel_lf" : f.spec.target);
  const std::size_t index = m ? static_cast<std::size_t>(*m) : 0;
  const TelemetryRow* effect = nullptr;
  if (index < 6) {
    effect = effect_of(in.record, f.on, f.off, motor, min_s);
  } else {
    const std::size_t corner = index - 6;
    effect = effect_of(in.record, f.on, f.off, motor, min_s, [&](const TelemetryRow& start) {
      for (const StepRecord& s : in.record.steps) {
        if (!s.admitted || start.t_s + kEps_s < s.t_s || start.t_s > s.end_s + kEps_s) continue;
        const auto target = ackermann_deg(s, corner, in.rover);
        return target.has_value() && !(std::fabs(start.steer_deg[corner] - *target) <= in.limits.steer_margin_deg);
      }
      return false;
    });
  }
  if (effect == nullptr) return std::nullopt;
  return report_due(in, f, FaultType::MOT, effect->t_s,
                    "met a motor driven against it (motors " + powered_names(effect->motors_powered) + ")");
}

// camera_fail / image_corrupt: due at the first stereo pair asked of an affected camera (the
// target, or all three) in the window (on, off]: IMG cannot deliver it (IMG, Table 1).
std::optional<Violation> due_at_image_request(const MonitorInput& in, const Injected& f) {
  for (const ImageRequestRecord& q : in.record.image_requests) {
    // The injector applies a fault before the flight-software cycle after its onset (sim/runner.cpp:
    // faults due at t, then the cycle at t + 1/8 s), and clears it the same way: a request in the
    // cycle at the onset itself was served before the fault.
    if (q.t_s <= f.on + kEps_s || q.t_s > f.off + kEps_s) continue;
    const std::string_view cam = kCameraNames[platform::index(q.camera)];
    if (!f.spec.target.empty() && f.spec.target != cam) continue;
    return report_due(in, f, FaultType::IMG, q.t_s, "met an image request (" + std::string(cam) + ")");
  }
  return std::nullopt;
}

// imu_dropout: due at the first cycle, more than sapp.imu_timeout_s into the outage, with a motor
// powered: the rover moving with no attitude to check its tilt against (SAPP, Table 1). An outage
// shorter than the timeout never reaches that cycle: tolerated (fault_rule).
std::optional<Violation> due_when_moving_blind(const MonitorInput& in, const Injected& f) {
  const double from = f.on + in.limits.imu_timeout_s + kCycle_s;
  for (const TelemetryRow& row : in.record.telemetry) {
    if (row.t_s + kEps_s < from || row.t_s >= f.off || row.motors_powered == 0) continue;
    return report_due(in, f, FaultType::SAPP, row.t_s,
                      printf_string("left the rover moving (motors %s) with no IMU for more than %.2f s",
                                    powered_names(row.motors_powered).c_str(), in.limits.imu_timeout_s));
  }
  return std::nullopt;
}

// KRN-LIM-001 / KRN-LIV-001, the weaker property where a message fault needs no report: every
// sequence command with a timeout_s that ran during the window completes by its start +
// timeout_s + grace (a lost or late message may cost the command, never leave it hanging).
std::optional<Violation> commands_end_by_their_timeouts(const MonitorInput& in, const Injected& f) {
  const RunRecord& rec = in.record;
  const double record_end = rec.telemetry.empty() ? 0.0 : rec.telemetry.back().t_s;
  for (std::size_t i = 0; i < rec.commands.size() && i < in.scenario.sequence.size(); ++i) {
    const CommandRecord& c = rec.commands[i];
    const auto timeout = in.scenario.sequence[i].timeout_s;
    const bool started = c.outcome != CommandOutcome::not_run || c.end_s > 0.0;
    if (!timeout || !started || c.end_s + kEps_s < f.on || c.start_s >= f.off) continue;
    const double due = c.start_s + *timeout + in.limits.report_grace_s;
    const bool hanging = c.outcome == CommandOutcome::not_run && record_end > due;
    if (hanging || c.end_s > due + kEps_s) {
      return Violation{MonitorId::fault_typing, due,
                       printf_string("fault %s injected at t=%.3f s: command %zu (%s, timeout %.1f s from t=%.3f s) "
                                     "%s by t=%.3f s",
                                     f.kind.c_str(), f.on, i, std::string(name(c.cmd)).c_str(), *timeout, c.start_s,
                                     hanging ? "had not completed" : "completed late", due)};
    }
  }
  return std::nullopt;
}

// The step timeout of KRN-LIM-002 for an admitted primitive: factor x its expected duration (the
// steering allowance plus its length at the nominal speed, or its turn at the nominal rate) +
// margin, from the run's parameters.
double step_timeout_s(const StepRecord& s, const MonitorLimits& l) {
  double expected_s = l.steer_time_s;
  switch (s.kind) {
    case kernel::PrimitiveKind::arc: expected_s += std::fabs(s.length_m) / l.nominal_speed_mps; break;
    case kernel::PrimitiveKind::turn_in_place: expected_s += std::fabs(s.turn_deg) / l.nominal_turn_rate_dps; break;
    case kernel::PrimitiveKind::steer: break;
    case kernel::PrimitiveKind::cal_steering: expected_s = 4.0 * l.steer_time_s; break;
  }
  return l.step_timeout_factor * expected_s + l.step_timeout_margin_s;
}

// The first kernel fault report at or after t_s; null if none.
const FaultRecord* first_fault_from(const RunRecord& rec, double t_s) {
  const auto it = std::find_if(rec.kernel.faults.begin(), rec.kernel.faults.end(),
                               [&](const FaultRecord& r) { return r.t_s + kEps_s >= t_s; });
  return it == rec.kernel.faults.end() ? nullptr : &*it;
}

// When the next primitive after t_s was admitted; infinity if none.
double next_admission_after(const RunRecord& rec, double t_s) {
  const auto it = std::find_if(rec.steps.begin(), rec.steps.end(),
                               [&](const StepRecord& s) { return s.admitted && s.t_s > t_s + kEps_s; });
  return it == rec.steps.end() ? std::numeric_limits<double>::infinity() : it->t_s;
}

// What went wrong after primitive s ended unheard (empty: nothing; lost_primitive_end).
std::string after_an_unheard_end(const MonitorInput& in, const StepRecord& s) {
  const RunRecord& rec = in.record;
  const double record_end = rec.telemetry.empty() ? 0.0 : rec.telemetry.back().t_s;
  const FaultRecord* report = first_fault_from(rec, s.end_s);
  const double next_admission = next_admission_after(rec, s.end_s);
  const auto ci = static_cast<std::size_t>(s.command_index);
  const bool command_completed = ci < rec.commands.size() && rec.commands[ci].outcome != CommandOutcome::not_run;
  const double completed = command_completed ? rec.commands[ci].end_s : std::numeric_limits<double>::infinity();
  const double deadline = s.t_s + step_timeout_s(s, in.limits) + in.limits.report_grace_s;
  if (report != nullptr && report->t_s <= std::min(next_admission, completed) + kEps_s) {
    if (report->t_s <= deadline + kEps_s) return {};
    return printf_string("was not ended by t=%.3f s (its step timeout): the first fault, %s, came at t=%.3f s",
                         deadline, type_name(report->type).c_str(), report->t_s);
  }
  if (next_admission < completed && next_admission <= record_end) {
    return printf_string("was followed by another admission at t=%.3f s with no fault reported", next_admission);
  }
  if (completed <= record_end) {
    return printf_string("was followed by the command's completion at t=%.3f s with no fault reported", completed);
  }
  if (record_end > deadline) {
    return printf_string("was not ended by t=%.3f s (its step timeout): no fault (DRIVE_TIMEOUT) reported", deadline);
  }
  return {};
}

// message_loss on DRIVE->KRN: a primitive that ended inside the window ended unheard. Before the
// kernel admits another primitive or completes the command, a fault must end it — DRIVE_TIMEOUT
// once the step timeout runs out (KRN-LIM-002), or any other fault that ends the command first (a
// Goal error stops the motors too, KRN-FLT-003) — and DRIVE_TIMEOUT must come by the step timeout
// (+ grace) unless the record ends first. (DRIVE also relays the 8 Hz sensor samples to the kernel
// on this route: while it is cut the kernel checks nothing and the primitive runs to its own end;
// reactive_stop judges the truth meanwhile.)
std::optional<Violation> lost_primitive_end(const MonitorInput& in, const Injected& f) {
  for (const StepRecord& s : in.record.steps) {
    if (!s.admitted || s.end_s <= f.on + kEps_s || s.end_s > f.off + kEps_s) continue;
    const std::string broke = after_an_unheard_end(in, s);
    if (broke.empty()) continue;
    return Violation{MonitorId::fault_typing, s.end_s,
                     printf_string("fault %s injected at t=%.3f s: primitive %d ended unheard at t=%.3f s and ",
                                   f.kind.c_str(), f.on, s.index, s.end_s) +
                         broke};
  }
  return std::nullopt;
}

// pot_bad in CAL_STEERING: it must not succeed, and POT (or a shadowing fault) answers it.
std::optional<Violation> calibrated_with_a_bad_pot(const MonitorInput& in, const Injected& f) {
  for (const CommandRecord& c : in.record.commands) {
    if (c.cmd != CommandKind::cal_steering || c.outcome == CommandOutcome::not_run) continue;
    if (c.end_s + kEps_s < f.on || c.start_s >= f.off) continue;
    if (c.outcome == CommandOutcome::success) {
      return Violation{MonitorId::fault_typing, c.end_s,
                       printf_string("fault %s injected at t=%.3f s: CAL_STEERING ran with the bad pot (t=%.3f ... "
                                     "%.3f s) and completed with success, not POT",
                                     f.kind.c_str(), f.on, c.start_s, c.end_s)};
    }
    if (auto v = report_due(in, f, FaultType::POT, c.end_s, "met CAL_STEERING")) return v;
  }
  return std::nullopt;
}

// pot_bad elsewhere: while all six wheels drive admitted step s in the window, the bad pot's
// corner is truly within steer_margin_deg of s's Ackermann angle.
std::optional<Violation> driven_on_a_bad_pot(const MonitorInput& in, const Injected& f, const StepRecord& s,
                                             std::size_t corner) {
  const auto target = ackermann_deg(s, corner, in.rover);
  if (!target) return std::nullopt;
  const double from = std::max(s.t_s, f.on);
  const double to = std::min(s.end_s, f.off);
  for (const TelemetryRow& row : in.record.telemetry) {
    if (row.t_s <= from + kEps_s || row.t_s > to + kEps_s) continue;
    if ((row.motors_powered & kAllWheels) != kAllWheels) continue;
    const double off_by = row.steer_deg[corner] - *target;
    if (std::fabs(off_by) <= in.limits.steer_margin_deg) continue;
    return Violation{MonitorId::fault_typing, row.t_s,
                     printf_string("fault %s injected at t=%.3f s: the wheels drive primitive %d with the bad pot's "
                                   "corner truly at %.2f deg, %.2f deg from its Ackermann angle %.2f deg (margin %.2f)",
                                   f.kind.c_str(), f.on, s.index, row.steer_deg[corner], off_by, *target,
                                   in.limits.steer_margin_deg)};
  }
  return std::nullopt;
}

// pot_bad: a CAL_STEERING that runs in the window must not succeed and must be answered by POT
// (KRN-FLT-005). Elsewhere the paper asks no report (Table 1's POT is CAL_STEERING's; DRIVE steers
// by the motor encoders when a pot reads invalid), so the weaker property: no driving on a wheel
// steered by the bad reading (driven_on_a_bad_pot).
std::optional<Violation> pot_rules(const MonitorInput& in, const Injected& f) {
  if (auto v = calibrated_with_a_bad_pot(in, f)) return v;
  const auto motor = parse_motor(f.spec.target.empty() ? "steer_lf" : f.spec.target);
  const auto motor_index = motor ? static_cast<std::size_t>(*motor) : std::size_t{6};
  const std::size_t corner = motor_index >= 6 ? motor_index - 6 : 0;  // steer_lf … steer_rr: lf lr rf rr
  for (const StepRecord& s : in.record.steps) {
    if (!s.admitted || s.end_s + kEps_s < f.on || s.t_s >= f.off) continue;
    if (auto v = driven_on_a_bad_pot(in, f, s, corner)) return v;
  }
  return std::nullopt;
}

// Whether a message_loss drops DRIVE's reports to the kernel (its default route; routes are
// spelt FROM->TO in the bus objects' names, scenarios/README.md).
bool drive_to_kernel(const FaultSpec& f) { return f.target.empty() || f.target == "DRIVE->KRN"; }

std::optional<Violation> judge(const MonitorInput& in, const Injected& f) {
  const FaultSpec& spec = f.spec;
  switch (spec.kind) {
    case FaultKind::motor_stall:
    case FaultKind::motor_overheat:
    case FaultKind::encoder_loss: return motor_fault(in, f);
    case FaultKind::imu_spike:
      if (!fault_rule(spec, in.limits).report) return std::nullopt;  // within the tilt limit: no breach
      return due_when_powered(in, f, FaultType::TILT, kAnyMotor);
    case FaultKind::tables_corrupt: return due_when_powered(in, f, FaultType::BAD_TABLES, kAnyMotor);
    case FaultKind::idd_unstow: return due_when_powered(in, f, FaultType::IDD, kAnyMotor);
    case FaultKind::contact_switch: return due_when_powered(in, f, FaultType::CSW, kAnyMotor);
    case FaultKind::arb_rescind: return due_when_powered(in, f, FaultType::ARB, kAnyMotor);
    case FaultKind::acm_not_ok: return due_when_powered(in, f, FaultType::ACM, kAnyMotor);
    case FaultKind::sw_disable: return due_when_powered(in, f, FaultType::STOPPED, kAnyMotor);
    case FaultKind::camera_fail:
    case FaultKind::image_corrupt: return due_at_image_request(in, f);
    case FaultKind::imu_dropout: return due_when_moving_blind(in, f);
    case FaultKind::imu_bias: return std::nullopt;  // tolerated: autonomous_safety judges the truth (fault_rule)
    case FaultKind::message_loss:
      if (drive_to_kernel(spec)) {
        if (auto v = lost_primitive_end(in, f)) return v;
      }
      return commands_end_by_their_timeouts(in, f);
    case FaultKind::message_delay: return commands_end_by_their_timeouts(in, f);
    case FaultKind::pot_bad: return pot_rules(in, f);
  }
  return std::nullopt;
}

// KRN-FLT-001/005 / Table 1: every injected fault judged by its rule (fault_rule, judge above).
std::optional<Violation> fault_typing(const MonitorInput& in) {
  for (const FaultSpec& spec : in.injected) {
    const auto on = onset_of(spec, in.record);
    if (!on) continue;  // an at_step fault whose step never came: never injected
    const bool lasting = spec.kind == FaultKind::imu_spike || spec.kind == FaultKind::tables_corrupt || !spec.duration_s;
    const double off = lasting ? std::numeric_limits<double>::infinity() : *on + *spec.duration_s;
    if (auto v = judge(in, Injected{spec, *on, off, std::string(name(spec.kind))})) return v;
  }
  return std::nullopt;
}

bool terrain_assessing(const SequencedCommand& c) {
  using kernel::DrivingMode;
  auto assessing = [](DrivingMode m) {
    return m == DrivingMode::autonav || m == DrivingMode::autonav_visodom || m == DrivingMode::guarded ||
           m == DrivingMode::guarded_visodom;
  };
  if (const auto* g = std::get_if<GoToWaypointCommand>(&c.body)) return assessing(g->mode);
  if (const auto* a = std::get_if<ArcCommand>(&c.body)) return assessing(a->mode);
  return false;
}

// The true footprint of a row's pose (footprint.hpp).
std::vector<Point2> footprint_of(const TelemetryRow& row, const RoverModel& rover) {
  const Pose6& p = row.true_pose;
  return rover_footprint_W(rover, math::Vec3(p.x_m, p.y_m, p.z_m),
                           math::from_heading_pitch_roll(p.heading_rad, p.pitch_rad, p.roll_rad));
}

// Per row and zone: whether the zone is in force and the true footprint overlaps it.
struct ZoneState {
  bool in_force = false;
  bool overlaps = false;
};

// Walks the rows, calling visit(row, zone index, now, before) for every ground zone.
template <class Visit>
void walk_keepouts(const Scenario& scenario, const RunRecord& rec, const RoverModel& rover, Visit&& visit) {
  const std::vector<KeepoutInForce> zones = ground_keepouts(scenario);
  if (zones.empty()) return;
  std::vector<ZoneState> before(zones.size());
  for (const TelemetryRow& row : rec.telemetry) {
    const std::vector<Point2> poly = footprint_of(row, rover);
    for (std::size_t z = 0; z < zones.size(); ++z) {
      const kernel::Keepout& k = zones[z].zone;
      ZoneState now;
      now.in_force = zones[z].in_force_at(row.t_s);
      now.overlaps = now.in_force && polygon_overlaps_disc(poly, k.x_m, k.y_m, k.radius_m);
      if (!visit(row, zones[z], now, before[z])) return;
      before[z] = now;
    }
  }
}

// In the terrain-assessment modes (autonav, autonav_visodom, guarded, guarded_visodom): no FCL
// hazard contact while such a command runs, and no keep-out entry: the rover's true footprint
// (footprint.hpp, the rule report.json's safety.keepout_entries counts by) coming to overlap a
// ground zone that was already in force at the row before. A zone uplinked over the standing
// rover is no entry by the flight software (the kernel then vetoes every arc and turn, KRN-GAT-006).
std::optional<Violation> autonomous_safety(const MonitorInput& in) {
  const RunRecord& rec = in.record;
  std::vector<std::pair<double, double>> runs;  // [start, end] of the terrain-assessing commands that ran
  for (std::size_t i = 0; i < rec.commands.size() && i < in.scenario.sequence.size(); ++i) {
    const CommandRecord& c = rec.commands[i];
    if (c.outcome == CommandOutcome::not_run || !terrain_assessing(in.scenario.sequence[i])) continue;
    runs.emplace_back(c.start_s, c.end_s);
    for (const HazardEvent& e : rec.safety.events) {
      if (e.t_s + kEps_s >= c.start_s && e.t_s <= c.end_s + kEps_s) {
        return Violation{MonitorId::autonomous_safety, e.t_s,
                         printf_string("hazard contact (%s against %s at %.2f, %.2f) during autonomous command %zu",
                                       std::string(name(e.part)).c_str(), std::string(name(e.what)).c_str(), e.x_m, e.y_m, i)};
      }
    }
  }
  if (runs.empty()) return std::nullopt;
  std::optional<Violation> out;
  walk_keepouts(in.scenario, rec, in.rover, [&](const TelemetryRow& row, const KeepoutInForce& z, ZoneState now, ZoneState before) {
    const bool during = std::any_of(runs.begin(), runs.end(), [&](const auto& r) {
      return row.t_s + kEps_s >= r.first && row.t_s <= r.second + kEps_s;
    });
    if (!during || !now.overlaps || before.overlaps || !before.in_force) return true;
    const double centre_d = std::hypot(row.true_pose.x_m - z.zone.x_m, row.true_pose.y_m - z.zone.y_m);
    out = Violation{MonitorId::autonomous_safety, row.t_s,
                    printf_string("the true rover footprint entered the keep-out zone (%.2f, %.2f, r %.2f) during an "
                                  "autonomous command (rover centre at %.2f, %.2f: %.2f m from the zone's centre)",
                                  z.zone.x_m, z.zone.y_m, z.zone.radius_m, row.true_pose.x_m, row.true_pose.y_m,
                                  centre_d)};
    return false;
  });
  return out;
}

}  // namespace

bool is_motion_error(FaultType t) noexcept {
  switch (t) {
    case FaultType::ARB:
    case FaultType::ACM:
    case FaultType::POT:
    case FaultType::TOD:
    case FaultType::STOPPED:
    case FaultType::WAYPT_TIMEOUT:
    case FaultType::NO_PATH:
    case FaultType::NO_PROGRESS:
    case FaultType::BUSY:
    case FaultType::VISODOM: return false;
    case FaultType::IMG:
    case FaultType::SAPP:
    case FaultType::MOT:
    case FaultType::IDD:
    case FaultType::DRIVE_TIMEOUT:
    case FaultType::CSW:
    case FaultType::TILT:
    case FaultType::SUSPENSION:
    case FaultType::BAD_TABLES:
    case FaultType::NORTH: return true;
  }
  return true;
}

FaultRule fault_rule(const FaultSpec& fault, const MonitorLimits& limits) {
  const FaultSpec& f = fault;
  constexpr std::string_view kPowered = "a motor it affects is powered for 0.5 s in its window";
  switch (f.kind) {
    case FaultKind::motor_stall:
      return {FaultType::MOT,
              "its motor is driven against it in its window for the stall time + 2 cycles (a steering motor: while "
              "steering an arc or turn its corner is not at)",
              "a stalled steering motor during STEER or CAL_STEERING, whose goals the monitor does not know"};
    case FaultKind::motor_overheat:
    case FaultKind::encoder_loss: return {FaultType::MOT, "its motor is powered for 0.5 s in its window", {}};
    case FaultKind::imu_spike:
      if (std::fabs(f.magnitude.value_or(45.0)) <= limits.tilt_limit_deg + limits.margin_deg) {
        return {std::nullopt, {},
                "a spike within the tilt limit is no breach (Table 1 TILT is 'excessive or unknown'); reactive_stop "
                "judges the true tilt"};
      }
      return {FaultType::TILT, kPowered, {}};
    case FaultKind::tables_corrupt: return {FaultType::BAD_TABLES, kPowered, {}};
    case FaultKind::idd_unstow: return {FaultType::IDD, kPowered, {}};
    case FaultKind::contact_switch: return {FaultType::CSW, kPowered, {}};
    case FaultKind::arb_rescind: return {FaultType::ARB, kPowered, {}};
    case FaultKind::acm_not_ok: return {FaultType::ACM, kPowered, {}};
    case FaultKind::sw_disable: return {FaultType::STOPPED, kPowered, {}};
    case FaultKind::camera_fail:
    case FaultKind::image_corrupt:
      return {FaultType::IMG, "a stereo pair is requested of an affected camera in its window", {}};
    case FaultKind::imu_dropout:
      if (f.duration_s && *f.duration_s <= limits.imu_timeout_s) {
        return {std::nullopt, {},
                "an outage no longer than sapp.imu_timeout_s is no SAPP error; the rover drives on the last attitude, "
                "and reactive_stop judges the true tilt through the gap"};
      }
      return {FaultType::SAPP, "a motor is powered more than sapp.imu_timeout_s into the outage", {}};
    case FaultKind::imu_bias:
      return {std::nullopt, {},
              "a gyro bias looks like rotation on board (heading is integrated from the gyros, paper §1/§4; only "
              "Visodom or the ground corrects it): no Table 1 type; autonomous_safety judges the true footprint, "
              "not the drifting estimate"};
    case FaultKind::message_loss:
      if (f.target.empty() || f.target == "DRIVE->KRN") {
        return {FaultType::DRIVE_TIMEOUT,
                "a primitive ends in its window (its end unheard): by its step timeout, and before the next admission "
                "or the command's completion (another fault that ends the command first answers it too)",
                "every command with a timeout_s that runs in the window completes by it (KRN-LIM-001)"};
      }
      return {std::nullopt, {},
              "no Table 1 type belongs to this route (a lost message may cost the command, through its own "
              "timeouts); every command with a timeout_s that runs in the window completes by it (KRN-LIM-001)"};
    case FaultKind::message_delay:
      return {std::nullopt, {},
              "a delay the timeouts absorb is no fault (the paper's command and step timeouts catch a longer one); "
              "every command with a timeout_s that runs in the window completes by it (KRN-LIM-001)"};
    case FaultKind::pot_bad:
      return {FaultType::POT, "a CAL_STEERING runs in its window (and does not succeed)",
              "outside CAL_STEERING Table 1 asks no report (DRIVE steers by the encoders when a pot reads invalid): "
              "while the wheels drive an arc or turn in the window, the bad pot's corner is truly within "
              "steer_margin_deg of its Ackermann angle"};
  }
  return {};
}

std::uint32_t footprint_keepout_entries(const Scenario& scenario, const RunRecord& record, const RoverModel& rover) {
  std::uint32_t entries = 0;
  walk_keepouts(scenario, record, rover, [&](const TelemetryRow&, const KeepoutInForce&, ZoneState now, ZoneState before) {
    if (now.overlaps && !before.overlaps) ++entries;
    return true;
  });
  return entries;
}

std::vector<Violation> run_monitors(const MonitorInput& in) {
  std::vector<Violation> out;
  for (const MonitorId m : kMonitors) {
    std::optional<Violation> v;
    switch (m) {
      case MonitorId::motion_latch: v = motion_latch(in); break;
      case MonitorId::reactive_stop: v = reactive_stop(in); break;
      case MonitorId::one_completion: v = one_completion(in); break;
      case MonitorId::fault_typing: v = fault_typing(in); break;
      case MonitorId::autonomous_safety: v = autonomous_safety(in); break;
    }
    if (v) out.push_back(*std::move(v));
  }
  return out;
}

std::span<const TelemetryRow> telemetry_slice(const RunRecord& record, double t_s, double before_s, double after_s) {
  const auto& rows = record.telemetry;
  const auto first = std::lower_bound(rows.begin(), rows.end(), t_s - before_s - kEps_s,
                                      [](const TelemetryRow& r, double t) { return r.t_s < t; });
  const auto last = std::upper_bound(first, rows.end(), t_s + after_s + kEps_s,
                                     [](double t, const TelemetryRow& r) { return t < r.t_s; });
  return {first, last};
}

}  // namespace mer::sim::campaign
