// monitors.cpp — the run monitors of campaign/monitors.hpp. Each reads the RunRecord's world facts
// and the flight software's reports and returns its first violation, if any.
#include "mer/sim/campaign/monitors.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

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

// KRN-REA-001/003: a cycle whose true tilt, rocker or bogie angle is beyond its limit (plus the
// sensing margin) ends with no motor powered.
std::optional<Violation> reactive_stop(const MonitorInput& in) {
  const MonitorLimits& l = in.limits;
  for (const TelemetryRow& row : in.record.telemetry) {
    if (row.motors_powered == 0) continue;
    std::string breach;
    if (!(row.tilt_deg <= l.tilt_limit_deg + l.margin_deg)) {
      breach = printf_string("true tilt %.2f deg > limit %.2f deg + %.2f", row.tilt_deg, l.tilt_limit_deg, l.margin_deg);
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

// The motors whose power makes the fault matter: its target motor for motor faults, else any.
std::uint16_t relevant_motors(const FaultSpec& f) {
  constexpr std::uint16_t kAny = 0x3FF;  // every other kind matters to any motion
  if (expected_type(f.kind) != FaultType::MOT) return kAny;
  const auto m = parse_motor(f.target.empty() ? "wheel_lf" : f.target);
  return m ? static_cast<std::uint16_t>(1U << static_cast<unsigned>(*m)) : kAny;
}

// The effect of an injected fault: the first run of min_powered_s of consecutive cycles inside
// [on, off) with a motor it affects powered (a motor powered for one cycle towards the goal it
// already holds cannot stall: the controller flags a stall only when commanded motion does not
// come). Null when there is none.
const TelemetryRow* effect_of(const RunRecord& rec, double on, double off, std::uint16_t motors,
                              const MonitorLimits& limits) {
  const TelemetryRow* run_start = nullptr;
  for (const TelemetryRow& row : rec.telemetry) {
    const bool powered = row.t_s + kEps_s >= on && row.t_s < off && (row.motors_powered & motors) != 0;
    if (!powered) {
      run_start = nullptr;
      continue;
    }
    if (run_start == nullptr) run_start = &row;
    if (row.t_s - run_start->t_s + kCycle_s >= limits.min_powered_s - kEps_s) return run_start;
  }
  return nullptr;
}

// Whether the flight software reported some fault in [lo, hi] — by the kernel or as a command's
// completion fault.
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

// KRN-FLT-001 / Table 1: an injected fault whose effect reaches a powered rover (effect_of) is
// reported within report_grace_s of it as its Table 1 type — or as a fault that may shadow it
// (answered_in: a Motion type for a Motion fault, one fault per step, KRN-FLT-002). A fault that never meets a powered rover (vetoed
// before motion, or struck an idle rover) asks nothing.
std::optional<Violation> fault_typing(const MonitorInput& in) {
  const RunRecord& rec = in.record;
  for (const FaultSpec& f : in.injected) {
    const auto expected = expected_type(f.kind);
    if (!expected) continue;
    if (f.kind == FaultKind::imu_spike && std::fabs(f.magnitude.value_or(45.0)) <= in.limits.tilt_limit_deg + in.limits.margin_deg) {
      continue;  // a spike within the tilt limit is no breach
    }
    const auto on = onset_of(f, rec);
    if (!on) continue;
    const bool lasting = f.kind == FaultKind::imu_spike || f.kind == FaultKind::tables_corrupt || !f.duration_s;
    const double off = lasting ? std::numeric_limits<double>::infinity() : *on + *f.duration_s;
    const TelemetryRow* effect = effect_of(rec, *on, off, relevant_motors(f), in.limits);
    if (effect == nullptr) continue;
    const double hi = effect->t_s + in.limits.report_grace_s + kEps_s;
    if (answered_in(rec, *on - kCycle_s - kEps_s, hi, *expected)) continue;
    return Violation{MonitorId::fault_typing, effect->t_s,
                     printf_string("fault %s injected at t=%.3f s met a powered rover at t=%.3f s (motors %s) and no "
                                   "%s (nor a fault that may shadow it) was reported by t=%.3f s",
                                   std::string(name(f.kind)).c_str(), *on, effect->t_s, powered_names(effect->motors_powered).c_str(),
                                   std::string(kernel::name(*expected)).c_str(), hi)};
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

// In the terrain-assessment modes (autonav, autonav_visodom, guarded, guarded_visodom): no FCL
// hazard contact while such a command runs, and the rover's true centre never inside a ground
// keep-out zone in force (the centre test is weaker than the FCL footprint count of
// report.json's safety.keepout_entries, which has no times; README "Monitors").
std::optional<Violation> autonomous_safety(const MonitorInput& in) {
  const RunRecord& rec = in.record;
  const std::vector<KeepoutInForce> zones = ground_keepouts(in.scenario);
  for (std::size_t i = 0; i < rec.commands.size() && i < in.scenario.sequence.size(); ++i) {
    const CommandRecord& c = rec.commands[i];
    if (c.outcome == CommandOutcome::not_run || !terrain_assessing(in.scenario.sequence[i])) continue;
    for (const HazardEvent& e : rec.safety.events) {
      if (e.t_s + kEps_s >= c.start_s && e.t_s <= c.end_s + kEps_s) {
        return Violation{MonitorId::autonomous_safety, e.t_s,
                         printf_string("hazard contact (%s against %s at %.2f, %.2f) during autonomous command %zu",
                                       std::string(name(e.part)).c_str(), std::string(name(e.what)).c_str(), e.x_m, e.y_m, i)};
      }
    }
    for (const TelemetryRow& row : rec.telemetry) {
      if (row.t_s + kEps_s < c.start_s || row.t_s > c.end_s + kEps_s) continue;
      for (const KeepoutInForce& z : zones) {
        const double d = std::hypot(row.true_pose.x_m - z.zone.x_m, row.true_pose.y_m - z.zone.y_m);
        if (z.in_force_at(row.t_s) && d < z.zone.radius_m) {
          return Violation{MonitorId::autonomous_safety, row.t_s,
                           printf_string("the true rover centre (%.2f, %.2f) is inside the keep-out zone (%.2f, %.2f, "
                                         "r %.2f) during autonomous command %zu",
                                         row.true_pose.x_m, row.true_pose.y_m, z.zone.x_m, z.zone.y_m,
                                         z.zone.radius_m, i)};
        }
      }
    }
  }
  return std::nullopt;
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

std::optional<FaultType> expected_type(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::motor_stall:
    case FaultKind::motor_overheat:
    case FaultKind::encoder_loss: return FaultType::MOT;
    case FaultKind::imu_spike: return FaultType::TILT;
    case FaultKind::tables_corrupt: return FaultType::BAD_TABLES;
    case FaultKind::idd_unstow: return FaultType::IDD;
    case FaultKind::contact_switch: return FaultType::CSW;
    case FaultKind::arb_rescind: return FaultType::ARB;
    case FaultKind::acm_not_ok: return FaultType::ACM;
    case FaultKind::sw_disable: return FaultType::STOPPED;
    case FaultKind::pot_bad:
    case FaultKind::imu_dropout:
    case FaultKind::imu_bias:
    case FaultKind::camera_fail:
    case FaultKind::image_corrupt:
    case FaultKind::message_loss:
    case FaultKind::message_delay: return std::nullopt;
  }
  return std::nullopt;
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
