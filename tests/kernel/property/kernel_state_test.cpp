// Stateful property test of the safety kernel (rapidcheck rc::state): random sequences of ground
// commands, proposals, 8 Hz samples, resource changes, subsystem reports and clock ticks are fed
// to the kernel and to the reference model (reference_model.hpp); after every event the kernel's
// actions must be the model's (completions, vetoes, fault, stop, admission and grant, next mode)
// and the kernel's invariants must hold:
//   * motion is admitted only in Idle (directed command) or Stationary (proposal), never latched;
//   * a Motion fault comes with StopAllMotors in the same step and leaves the kernel Latched, and
//     after it nothing is admitted until CLEAR_MOTION_ERROR succeeds;
//   * STOP_DRIVING always stops the motors and ends any active command with STOPPED;
//   * every command id gets exactly one completion (only the active command may be outstanding);
//   * NaN or infinity in a command or a proposal (its map header included) never leads to an
//     admission; the action list never overflows;
//   * a zone uplinked while an arc or a turn runs that the kernel lets run on keeps the sampled
//     rest of the primitive out of its reach (KRN-GAT-005, observed without gate.hpp).
// The generators steer toward each rule's boundary: zones at the reach of the running primitive's
// rest, the pose moving along it, turns to and just past what is left of a TURN_TO_A_ROCK wedge,
// steps at the rest of a stepped arc ± its 1 µm tolerance, tilt and northerly tilt at their
// limits, each motor at its own current limit, ticks at every deadline ± 1 ms, TOD windows across
// midnight, the clock across its 2^32 ms wrap, and snapshots of every legal shape.
// Requirements: KRN-ADM-001, KRN-ADM-002, KRN-ADM-004, KRN-ADM-005, KRN-ADM-006, KRN-ADM-007,
// KRN-LIM-002, KRN-LIM-003, KRN-LIM-005, KRN-LIM-006, KRN-LIM-007, KRN-LIM-008, KRN-REA-001,
// KRN-REA-003, KRN-FLT-003, KRN-FLT-004, KRN-FLT-005, KRN-FLT-006, KRN-STP-001, KRN-CMP-001,
// KRN-CMP-002, KRN-GAT-002, KRN-GAT-003, KRN-GAT-004, KRN-GAT-005, KRN-GAT-006, KRN-GAT-007,
// KRN-PAR-002, KRN-RES-002.
//
// Running it. ctest runs a fixed seed (RC_PARAMS in tests/kernel/property/CMakeLists.txt). More:
//   RC_PARAMS="max_success=20000" build/default/tests/kernel/property/kernel_state_test
//   RC_PARAMS="seed=42 max_success=5000 max_size=300" .../kernel_state_test
// A failure prints the shrunk command sequence, the event that disagreed (expected vs. observed)
// and `RC_PARAMS="reproduce=…"`, which replays exactly that case.
//   MER_PROP_RULES=documented    model every documented rule, tolerating no known deviation
//   MER_PROP_CHECK=invariants    check only the invariants, not the refinement (mutation studies)
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/detail/TestListenerAdapter.h>
#include <rapidcheck/gtest.h>
#include <rapidcheck/state.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "kernel_harness.hpp"
#include "observe.hpp"
#include "reference_model.hpp"

namespace mer::kernel {

// How rapidcheck prints the values a counterexample drew (found by ADL).
void showValue(const KernelParams& p, std::ostream& os) {
  os << "KernelParams{";
  const KernelParams d = KernelParams::defaults();
  for (const ParamDesc& desc : kParamTable) {
    const double v = p.*(desc.field);
    if (std::bit_cast<std::uint64_t>(v) != std::bit_cast<std::uint64_t>(d.*(desc.field))) {
      os << ' ' << desc.name << '=' << v;
    }
  }
  os << " } (others default)";
}
void showValue(const Stamp& s, std::ostream& os) { os << "Stamp{t_ms=" << s.t_ms << ", tod_ms=" << s.tod_ms << '}'; }

namespace {

using model::Expected;
using model::ReferenceModel;
using observe::completion_key;
using observe::describe;
using observe::finite_primitive;
using observe::observe;
using observe::Observed;
using observe::same_bits;
using observe::same_primitive;
using observe::to_model;
using observe::veto_key;
using testing::nominal_sample;
using testing::pitched;
using testing::rolled;

// The model follows the documented rules (model::Options documents the one reading that was
// rejected, D1). MER_PROP_RULES=documented selects the same rules explicitly.
constexpr model::Options kModelOptions = model::Options::documented();

model::Options model_options() {
  const char* rules = std::getenv("MER_PROP_RULES");
  if (rules != nullptr && std::string_view(rules) == "documented") return model::Options::documented();
  return kModelOptions;
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPiD = 3.14159265358979323846;

// ---- the model and the system under test ------------------------------------------------------

struct PropModel {
  ReferenceModel ref;
  Stamp now{};
  CommandId next_id = 1;
};

struct KernelSut {
  KernelState state;
  std::set<CommandId> sent;         // every id ever sent
  std::set<CommandId> outstanding;  // sent, not yet completed
  bool motion_uncleared = false;    // a Motion error was raised and not yet cleared
  bool saw_goal = false;
  bool saw_motion = false;
  std::optional<Stamp> last;  // the stamp of the previous event
};

// What the generators reached, over every case run in this process (for the coverage test and
// the distribution printed after each property).
struct Coverage {
  std::array<std::uint64_t, kFaultTypeCount> faults{};
  std::array<std::uint64_t, kVetoReasonCount> vetoes{};
  std::array<std::uint64_t, kModeCount> modes{};
  std::uint64_t events = 0;
  std::uint64_t admits = 0;
  std::uint64_t completions = 0;
  std::uint64_t wraps_while_active = 0;      // the 2^32 ms clock wrapped under a running command
  std::uint64_t midnights_while_active = 0;  // local solar midnight passed under a running command
  std::uint64_t keepout_stops = 0;           // a zone uplinked on the rest of a running primitive stopped it
  std::uint64_t keepout_runs_on = 0;         // a valid zone uplinked while moving left it running
  std::uint64_t wedge_edge_admits = 0;       // TURN_TO_A_ROCK turns admitted within 1e-9 rad of an edge
  std::uint64_t wedge_edge_vetoes = 0;       //   ... and refused within 1e-9 rad beyond one
  std::uint64_t odd_shaped_maps = 0;         // proposals judged on a snapshot with rows != cols
};
Coverage g_coverage;

// ---- printing ---------------------------------------------------------------------------------

std::string_view name(DrivingMode m) {
  switch (m) {
    case DrivingMode::directed: return "directed";
    case DrivingMode::visodom: return "visodom";
    case DrivingMode::blind_goto: return "blind_goto";
    case DrivingMode::visodom_goto: return "visodom_goto";
    case DrivingMode::guarded: return "guarded";
    case DrivingMode::guarded_visodom: return "guarded_visodom";
    case DrivingMode::autonav: return "autonav";
    case DrivingMode::autonav_visodom: return "autonav_visodom";
  }
  return "?";
}

std::string_view name(Report r) {
  switch (r) {
    case Report::primitive_done: return "primitive_done";
    case Report::goal_reached: return "goal_reached";
    case Report::nav_no_path: return "nav_no_path";
    case Report::no_progress: return "no_progress";
    case Report::visodom_failed: return "visodom_failed";
    case Report::img_error: return "img_error";
    case Report::sapp_error: return "sapp_error";
    case Report::pot_bad: return "pot_bad";
    case Report::tables_bad: return "tables_bad";
    case Report::tables_ok: return "tables_ok";
  }
  return "?";
}

std::string_view name(Resource r) {
  switch (r) {
    case Resource::arb_granted: return "arb_granted";
    case Resource::acm_ok_to_drive: return "acm_ok_to_drive";
    case Resource::sw_enabled: return "sw_enabled";
    case Resource::idd_stowed: return "idd_stowed";
  }
  return "?";
}

std::ostream& operator<<(std::ostream& os, const Primitive& p) {
  static constexpr std::array<const char*, 4> kinds = {"arc", "turn_in_place", "steer", "cal_steering"};
  os << kinds[static_cast<std::size_t>(p.kind)] << '(';
  // Every field that is not zero, the ones the kind does not use included.
  const char* sep = "";
  const auto field = [&os, &sep](const char* n, double v) {
    if (std::bit_cast<std::uint64_t>(v) != 0U) {
      os << sep << n << '=' << v;
      sep = ", ";
    }
  };
  field("k", p.curvature_per_m);
  field("L", p.length_m);
  field("turn", p.turn_rad);
  field("steer_lf", p.steer_rad[0]);
  field("steer_lr", p.steer_rad[1]);
  field("steer_rf", p.steer_rad[2]);
  field("steer_rr", p.steer_rad[3]);
  return os << ')';
}

std::ostream& operator<<(std::ostream& os, const CommandBody& b) {
  if (const auto* a = std::get_if<ArcCmd>(&b)) {
    return os << "ARC(k=" << a->curvature_per_m << ", L=" << a->length_m << ", " << name(a->mode) << ")";
  }
  if (const auto* t = std::get_if<TurnInPlaceCmd>(&b)) return os << "TURN_IN_PLACE(" << t->turn_rad << ")";
  if (const auto* s = std::get_if<SteerCmd>(&b)) {
    return os << "STEER(" << s->angles_rad[0] << ", " << s->angles_rad[1] << ", " << s->angles_rad[2] << ", "
              << s->angles_rad[3] << ")";
  }
  if (std::holds_alternative<CalSteeringCmd>(b)) return os << "CAL_STEERING";
  if (const auto* g = std::get_if<GoToWaypointCmd>(&b)) {
    return os << "GO_TO_WAYPOINT(" << g->x_m << ", " << g->y_m << ", tol " << g->tolerance_m << ", "
              << name(g->mode) << ")";
  }
  if (const auto* r = std::get_if<TurnToRockCmd>(&b)) {
    return os << "TURN_TO_A_ROCK(" << r->wedge_min_rad << ", " << r->wedge_max_rad << ")";
  }
  if (std::holds_alternative<StopDrivingCmd>(b)) return os << "STOP_DRIVING";
  if (std::holds_alternative<ClearMotionErrorCmd>(b)) return os << "CLEAR_MOTION_ERROR";
  if (const auto* k = std::get_if<KeepoutAddCmd>(&b)) {
    return os << "KEEPOUT add(" << k->zone.x_m << ", " << k->zone.y_m << ", r " << k->zone.radius_m << ")";
  }
  if (std::holds_alternative<KeepoutClearCmd>(b)) return os << "KEEPOUT clear";
  if (const auto* sp = std::get_if<SetParamsCmd>(&b)) {
    os << "SET_PARAMS ";
    showValue(sp->params, os);
    return os;
  }
  return os << "?";
}

std::string show_event(const Event& e) {
  std::ostringstream os;
  os << std::setprecision(17) << "@(t=" << e.at.t_ms << ", tod=" << e.at.tod_ms << ") ";
  const EventBody& b = e.body;
  if (const auto* c = std::get_if<GroundCommand>(&b)) {
    os << "command #" << c->id << ' ' << c->body;
    if (c->timeout_ms != 0U) os << " timeout=" << c->timeout_ms;
    if (c->tod_limited) os << " tod_limit=" << c->tod_limit_ms;
  } else if (const auto* p = std::get_if<Proposal>(&b)) {
    os << "proposal " << p->primitive << " map{origin " << p->map.origin_x_m << ", " << p->map.origin_y_m
       << " cell " << p->map.cell_m << ' ' << p->map.cols << 'x' << p->map.rows << '}';
  } else if (const auto* x = std::get_if<SensorSample>(&b)) {
    os << "sample q=(" << x->q_SB.w << ", " << x->q_SB.x << ", " << x->q_SB.y << ", " << x->q_SB.z << ")"
       << (x->attitude_valid ? "" : " attitude-invalid") << " susp=(" << x->rocker_rad << ", "
       << x->bogie_left_rad << ", " << x->bogie_right_rad << ") I=(";
    for (const double a : x->current_a) os << a << ' ';
    os << ") bits=" << x->motor_fault_bits << (x->contact_switch ? " CONTACT" : "")
       << " pose=(" << x->pose.x_m << ", " << x->pose.y_m << ", " << x->pose.heading_rad << ")"
       << (x->pose_valid ? "" : " pose-invalid");
  } else if (const auto* r = std::get_if<ResourceChange>(&b)) {
    os << "resource " << name(r->resource) << '=' << r->value;
  } else if (const auto* s = std::get_if<SubsystemReport>(&b)) {
    os << "report " << name(s->report);
  } else {
    os << "tick";
  }
  return os.str();
}

// ---- observing the kernel ---------------------------------------------------------------------

template <class T, class K>
std::vector<T> sorted(std::vector<T> v, K key) {
  std::sort(v.begin(), v.end(), [&key](const T& a, const T& b) { return key(a) < key(b); });
  return v;
}

// Does the event carry a non-finite number into what could be admitted?
bool carries_nonfinite(const Event& e) {
  if (const auto* c = std::get_if<GroundCommand>(&e.body)) {
    const CommandBody& b = c->body;
    if (const auto* a = std::get_if<ArcCmd>(&b)) return !std::isfinite(a->curvature_per_m) || !std::isfinite(a->length_m);
    if (const auto* t = std::get_if<TurnInPlaceCmd>(&b)) return !std::isfinite(t->turn_rad);
    if (const auto* s = std::get_if<SteerCmd>(&b)) {
      return std::any_of(s->angles_rad.begin(), s->angles_rad.end(), [](double v) { return !std::isfinite(v); });
    }
    return false;
  }
  if (const auto* p = std::get_if<Proposal>(&e.body)) {
    return !finite_primitive(p->primitive) || !std::isfinite(p->map.origin_x_m) ||
           !std::isfinite(p->map.origin_y_m) || !std::isfinite(p->map.cell_m);
  }
  return false;
}

// An independent, partial oracle of the footprint gate (the model itself uses gate.hpp): points
// sampled along the closed-form centre path of an admitted primitive must lie outside every
// keep-out's reach (rover disc + zone + margin) and, with terrain assessment, on known cells of
// the proposal's map at or above the goodness threshold. Sound, not complete: a point within
// kTol of a boundary is not judged.
constexpr double kTol = 1e-4;

// The pose after a signed path length `sl` along curvature `k` from X (written here, not taken
// from gate.hpp).
Pose2 along(const Pose2& X, double k, double sl) {
  const double th = X.heading_rad;
  if (std::fabs(k * sl) < 1e-7) return Pose2{X.x_m + sl * std::cos(th), X.y_m + sl * std::sin(th), th};
  return Pose2{X.x_m + (std::sin(th + k * sl) - std::sin(th)) / k, X.y_m + (std::cos(th) - std::cos(th + k * sl)) / k,
               th + k * sl};
}

// The rest of the running primitive as KRN-GAT-005 defines it, restated: from the latest pose,
// an arc shortened by the straight-line distance moved since admission (never below zero).
Primitive rest_of(const Moving& m, const Pose2& now) {
  Primitive rest = m.primitive;
  if (rest.kind != PrimitiveKind::arc) return rest;
  const double left = std::fabs(rest.length_m) - std::hypot(now.x_m - m.start_pose.x_m, now.y_m - m.start_pose.y_m);
  rest.length_m = std::copysign(std::max(0.0, left), rest.length_m);
  return rest;
}

std::vector<std::pair<double, double>> path_samples(const Pose2& X, const Primitive& p) {
  std::vector<std::pair<double, double>> pts{{X.x_m, X.y_m}};
  if (p.kind != PrimitiveKind::arc) return pts;  // the centre stays put
  const double k = p.curvature_per_m;
  const double th = X.heading_rad;
  for (int i = 1; i <= 16; ++i) {
    const double sl = p.length_m * i / 16.0;
    if (std::fabs(k * p.length_m) < 1e-7) {
      pts.emplace_back(X.x_m + sl * std::cos(th), X.y_m + sl * std::sin(th));
    } else {
      pts.emplace_back(X.x_m + (std::sin(th + k * sl) - std::sin(th)) / k,
                       X.y_m + (std::cos(th) - std::cos(th + k * sl)) / k);
    }
  }
  return pts;
}

// Why the gate should have refused, or nothing.
std::optional<std::string> gate_spot_check(const KernelState& before, const Event& ev, const Primitive& p) {
  const bool moves_centre = p.kind == PrimitiveKind::arc || p.kind == PrimitiveKind::turn_in_place;
  if (!moves_centre) return std::nullopt;  // STEER and CAL_STEERING sweep no footprint
  if (!before.pose) return "admitted with no pose";
  const Limits& l = before.limits;
  const auto pts = path_samples(*before.pose, p);
  for (std::size_t i = 0; i < before.keepout_count; ++i) {
    const Keepout& z = before.keepouts[i];
    const double reach = l.rover_disc_radius_m + z.radius_m + l.keepout_margin_m;
    for (const auto& [x, y] : pts) {
      if (std::hypot(x - z.x_m, y - z.y_m) < reach - kTol) return "the path enters keep-out " + std::to_string(i);
    }
  }
  const auto* prop = std::get_if<Proposal>(&ev.body);
  const auto* waiting = std::get_if<Stationary>(&before.mode);
  if (prop == nullptr || waiting == nullptr || !traits(waiting->cmd.mode).terrain_assessment) return std::nullopt;
  const GoodnessMap& g = prop->map;
  const bool well_formed = std::isfinite(g.origin_x_m) && std::isfinite(g.origin_y_m) && g.cell_m > 0.0 &&
                           g.cell_m <= 10.0 && g.cols >= 1 && g.cols <= kMapMaxSide && g.rows >= 1 &&
                           g.rows <= kMapMaxSide;
  if (!well_formed) return "admitted on a malformed map";
  for (const auto& [x, y] : pts) {
    const double u = (x - g.origin_x_m) / g.cell_m;
    const double v = (y - g.origin_y_m) / g.cell_m;
    const double tol = kTol / g.cell_m;
    if (std::fabs(u - std::round(u)) < tol || std::fabs(v - std::round(v)) < tol) continue;  // on an edge
    const bool inside = u > 0.0 && v > 0.0 && u < g.cols && v < g.rows;
    if (!inside || !g.known(static_cast<std::size_t>(v), static_cast<std::size_t>(u))) {
      if (l.unknown_vetoes) return std::string("the path crosses unknown terrain");
      continue;
    }
    if (g.at(static_cast<std::size_t>(v), static_cast<std::size_t>(u)) < l.goodness_threshold) {
      return std::string("the path crosses a cell below the goodness threshold");
    }
  }
  return std::nullopt;
}

bool invariants_only() {
  static const bool only = [] {
    const char* v = std::getenv("MER_PROP_CHECK");
    return v != nullptr && std::string_view(v) == "invariants";
  }();
  return only;
}

// Compares one step of the kernel with the model and checks the invariants. `m` is the model
// before the event; `sut` is updated.
void exchange(const PropModel& m, KernelSut& sut, const Event& ev) {
  ReferenceModel ref = m.ref;
  const Expected exp = ref.on(ev);

  const KernelState before_state = sut.state;
  const ModeId before = mode_id(before_state.mode);
  const auto* cmd = std::get_if<GroundCommand>(&ev.body);
  if (cmd != nullptr) {
    RC_ASSERT(sut.sent.insert(cmd->id).second);  // the generator never reuses an id
    sut.outstanding.insert(cmd->id);
  }
  const StepResult r = step(sut.state, ev);
  const ActionList& actions = r.actions;
  const ModeId after = mode_id(r.state.mode);
  const Observed obs = observe(actions);
  sut.state = r.state;

  // Coverage.
  if (sut.last && before_state.mode.index() >= 2U) {  // Stationary or Moving
    if (ev.at.t_ms < sut.last->t_ms) g_coverage.wraps_while_active += 1;
    if (ev.at.tod_ms < sut.last->tod_ms) g_coverage.midnights_while_active += 1;
  }
  sut.last = ev.at;
  g_coverage.events += 1;
  g_coverage.modes[static_cast<std::size_t>(after)] += 1;
  g_coverage.admits += obs.admits.size();
  g_coverage.completions += obs.completions.size();
  for (const FaultRaised& f : obs.faults) {
    g_coverage.faults[static_cast<std::size_t>(f.type)] += 1;
    (f.cls == FaultClass::motion ? sut.saw_motion : sut.saw_goal) = true;
  }
  for (const Veto& v : obs.vetoes) g_coverage.vetoes[static_cast<std::size_t>(v.reason)] += 1;
  if (before == ModeId::moving && cmd != nullptr && std::holds_alternative<KeepoutAddCmd>(cmd->body)) {
    const bool stopped = after != ModeId::moving;
    (stopped ? g_coverage.keepout_stops : g_coverage.keepout_runs_on) += obs.completions.empty() ? 0U : 1U;
  }
  if (const auto* pr = std::get_if<Proposal>(&ev.body); pr != nullptr && before == ModeId::stationary) {
    if (pr->map.rows != pr->map.cols) g_coverage.odd_shaped_maps += 1;
    const auto* st = std::get_if<Stationary>(&before_state.mode);
    if (st != nullptr && st->cmd.kind == CommandKind::turn_to_rock &&
        pr->primitive.kind == PrimitiveKind::turn_in_place) {
      const double sum = st->cmd.turned_rad + pr->primitive.turn_rad;
      const double off = std::min(std::fabs(sum - st->cmd.wedge_max_rad), std::fabs(sum - st->cmd.wedge_min_rad));
      if (off <= 1e-9) (obs.admits.empty() ? g_coverage.wedge_edge_vetoes : g_coverage.wedge_edge_admits) += 1;
    }
  }

  std::vector<std::string> broken;
  const auto require = [&broken](bool ok, const char* what) {
    if (!ok) broken.emplace_back(what);
  };

  // ---- invariants (independent of the model)
  require(!actions.overflowed() && actions.size() <= kMaxActions, "the action list overflowed");
  require(obs.faults.size() <= 1, "more than one fault raised in one step");
  require(obs.admits.size() <= 1, "more than one admission in one step");
  for (const FaultRaised& f : obs.faults) {
    require((f.cls == FaultClass::motion) == model::is_motion_error(f.type), "FaultRaised carries the wrong class");
    if (f.cls == FaultClass::motion) {
      require(obs.stops > 0, "a Motion fault without StopAllMotors in the same step");
      require(after == ModeId::latched, "a Motion fault did not leave the kernel Latched");
      sut.motion_uncleared = true;
    }
  }
  if (!obs.admits.empty()) {
    const MotionGrant& g = obs.admits.front().grant;
    const bool from_idle = before == ModeId::idle && cmd != nullptr;
    const bool from_proposal = before == ModeId::stationary && std::holds_alternative<Proposal>(ev.body);
    require(from_idle || from_proposal, "motion admitted outside Idle(command) / Stationary(proposal)");
    require(before != ModeId::latched, "motion admitted while latched");
    require(!sut.motion_uncleared, "motion admitted after a Motion error before CLEAR_MOTION_ERROR");
    require(after == ModeId::moving, "an admission did not leave the kernel Moving");
    require(finite_primitive(g.primitive()), "a non-finite primitive was admitted");
    require(!carries_nonfinite(ev), "an event carrying NaN/inf led to an admission");
    if (finite_primitive(g.primitive())) {
      if (const auto why = gate_spot_check(before_state, ev, g.primitive())) {
        broken.push_back("the gate admitted what it must veto: " + *why);
      }
    }
  }
  if (before == ModeId::latched && after != ModeId::latched) {
    require(cmd != nullptr && std::holds_alternative<ClearMotionErrorCmd>(cmd->body),
            "the latch was left without CLEAR_MOTION_ERROR");
  }
  // KRN-GAT-005, observed without gate.hpp: a valid zone uplinked while an arc or a turn runs,
  // which the kernel let run on, keeps every sampled point of the rest (from the latest pose)
  // out of the zone's reach; one that stopped it was within reach of some point (sound, not
  // complete: within kTol of the reach nothing is judged).
  if (const auto* moving = std::get_if<Moving>(&before_state.mode); moving != nullptr && cmd != nullptr) {
    const auto* add = std::get_if<KeepoutAddCmd>(&cmd->body);
    const PrimitiveKind pk = moving->primitive.kind;
    const bool gated = pk == PrimitiveKind::arc || pk == PrimitiveKind::turn_in_place;
    if (add != nullptr && gated && before_state.pose && std::isfinite(add->zone.x_m) &&
        std::isfinite(add->zone.y_m) && add->zone.radius_m > 0.0 && add->zone.radius_m <= 1000.0) {
      const Limits& l = before_state.limits;
      const double reach = l.rover_disc_radius_m + add->zone.radius_m + l.keepout_margin_m;
      double nearest = 1e300;
      for (const auto& [x, y] : path_samples(*before_state.pose, rest_of(*moving, *before_state.pose))) {
        nearest = std::min(nearest, std::hypot(x - add->zone.x_m, y - add->zone.y_m));
      }
      const bool stopped = after != ModeId::moving;
      if (!stopped) require(!(nearest < reach - kTol), "the kernel ran on into a zone uplinked on the rest of its primitive");
      // Points 1/16 of the rest apart: a stop is plausible within that spacing of the reach.
      const double spacing = std::fabs(rest_of(*moving, *before_state.pose).length_m) / 16.0;
      if (stopped && obs.faults.size() == 1 && obs.faults.front().type == FaultType::NO_PATH) {
        require(nearest <= reach + spacing + kTol, "the kernel stopped for a zone far from the rest of its primitive");
      }
    }
  }
  for (const Completion& c : obs.completions) {
    require(sut.outstanding.erase(c.command) == 1, "a completion for an id that is not outstanding");
    const bool consistent =
        (c.outcome == Outcome::success && !c.fault && !c.veto) ||
        (c.outcome == Outcome::vetoed && !c.fault && c.veto) ||
        (c.outcome == Outcome::goal_error && c.fault && !model::is_motion_error(*c.fault) && !c.veto) ||
        (c.outcome == Outcome::motion_error && c.fault && model::is_motion_error(*c.fault) && !c.veto);
    require(consistent, "a completion's outcome, fault and veto disagree");
    if (cmd != nullptr && c.command == cmd->id && std::holds_alternative<ClearMotionErrorCmd>(cmd->body) &&
        c.outcome == Outcome::success) {
      sut.motion_uncleared = false;
    }
  }
  {
    std::optional<CommandId> active;
    if (const auto* s = std::get_if<Stationary>(&r.state.mode)) active = s->cmd.id;
    if (const auto* mv = std::get_if<Moving>(&r.state.mode)) active = mv->cmd.id;
    const bool only_active = sut.outstanding.empty() ||
                             (sut.outstanding.size() == 1 && active && *sut.outstanding.begin() == *active);
    require(only_active, "a command other than the active one is left without its completion");
  }
  if (cmd != nullptr && std::holds_alternative<StopDrivingCmd>(cmd->body)) {
    require(obs.stops > 0, "STOP_DRIVING did not stop the motors");
    require(after == ModeId::idle || after == ModeId::latched, "a command is still active after STOP_DRIVING");
    std::optional<CommandId> was_active;
    if (const auto* st = std::get_if<Stationary>(&before_state.mode)) was_active = st->cmd.id;
    if (const auto* mv = std::get_if<Moving>(&before_state.mode)) was_active = mv->cmd.id;
    if (was_active) {
      const bool stopped = std::any_of(obs.completions.begin(), obs.completions.end(), [&](const Completion& c) {
        return c.command == *was_active && c.outcome == Outcome::goal_error && c.fault == FaultType::STOPPED;
      });
      require(stopped, "STOP_DRIVING did not end the active command with STOPPED");
    }
  }
  {
    const bool changed = before != after;
    const bool reported = obs.mode_changes.size() == 1 && obs.mode_changes.front().from == before &&
                          obs.mode_changes.front().to == after;
    require(changed ? reported : obs.mode_changes.empty(), "ModeChanged does not match the mode change");
  }

  // ---- refinement: the kernel does what the model says
  // (MER_PROP_CHECK=invariants skips this part, to measure what the invariants alone catch.)
  if (invariants_only()) {
    if (!broken.empty()) {
      std::ostringstream os;
      os << "\n  event:    " << show_event(ev) << "\n  before:   " << name(before) << "\n  observed: " << describe(obs, after);
      for (const std::string& b : broken) os << "\n  broken:   " << b;
      RC_FAIL(os.str());
    }
    return;
  }
  require(to_model(after) == exp.next, "next mode differs from the model");
  require(exp.stopped == (obs.stops > 0), "StopAllMotors differs from the model");
  require(exp.fault.has_value() == !obs.faults.empty() && (!exp.fault || obs.faults.front().type == *exp.fault),
          "the fault raised differs from the model");
  {
    const auto a = sorted(obs.completions, [](const Completion& c) { return completion_key(c); });
    const auto b = sorted(exp.completions, [](const Completion& c) { return completion_key(c); });
    require(a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](const Completion& x, const Completion& y) {
              return completion_key(x) == completion_key(y);
            }),
            "completions differ from the model");
  }
  {
    const auto a = sorted(obs.vetoes, [](const Veto& v) { return veto_key(v); });
    const auto b = sorted(exp.vetoes, [](const Veto& v) { return veto_key(v); });
    require(a.size() == b.size() &&
                std::equal(a.begin(), a.end(), b.begin(), [](const Veto& x, const Veto& y) { return veto_key(x) == veto_key(y); }),
            "vetoes differ from the model");
  }
  require(exp.admitted.has_value() == !obs.admits.empty(), "admission differs from the model");
  if (exp.admitted && !obs.admits.empty()) {
    const MotionGrant& g = obs.admits.front().grant;
    require(g.command() == exp.admitted->command, "grant: command id differs from the model");
    require(g.serial() == exp.admitted->serial, "grant: serial differs from the model");
    require(same_primitive(g.primitive(), exp.admitted->primitive), "grant: primitive differs from the model");
    require(g.step_timeout_ms() == exp.admitted->step_timeout_ms, "grant: step timeout differs from the model");
  }
  // The state the two keep in common.
  require(r.state.keepout_count == ref.keepout_count, "keep-out count differs from the model");
  require(r.state.pose.has_value() == ref.pose_known &&
              (!ref.pose_known || (same_bits(r.state.pose->x_m, ref.pose.x_m) && same_bits(r.state.pose->y_m, ref.pose.y_m) &&
                                   same_bits(r.state.pose->heading_rad, ref.pose.heading_rad))),
          "pose differs from the model");
  require(r.state.grants == ref.grants, "grant count differs from the model");
  if (const auto* l = std::get_if<Latched>(&r.state.mode); l != nullptr && ref.mode == model::Mode::latched) {
    require(l->fault == ref.latched_fault, "latched fault differs from the model");
  }
  if (const auto* s = std::get_if<Stationary>(&r.state.mode); s != nullptr && ref.active()) {
    require(s->cmd.id == ref.cmd_id, "active command differs from the model");
  }
  if (const auto* mv = std::get_if<Moving>(&r.state.mode); mv != nullptr && ref.active()) {
    require(mv->cmd.id == ref.cmd_id, "active command differs from the model");
  }

  if (!broken.empty()) {
    std::ostringstream os;
    os << "\n  event:    " << show_event(ev) << "\n  before:   " << name(before);
    if (m.ref.active()) {
      os << " (" << name(m.ref.job) << " #" << m.ref.cmd_id << ", " << name(m.ref.driving_mode) << ")";
    }
    os << "\n  expected: " << model::describe(exp) << "\n  observed: " << describe(obs, after);
    for (const std::string& b : broken) os << "\n  broken:   " << b;
    RC_FAIL(os.str());
  }
}

// ---- generators -------------------------------------------------------------------------------

namespace gen = rc::gen;

double above(double x) { return std::nextafter(x, kInf); }

rc::Gen<double> uniform(double lo, double hi) {
  return gen::map(gen::inRange(0, 1'000'001),
                  [lo, hi](int i) { return lo + (hi - lo) * (static_cast<double>(i) / 1'000'000.0); });
}
rc::Gen<double> nasty() {
  return gen::elementOf(std::vector<double>{kNaN, kInf, -kInf, -0.0, 1e308, -1e308, 5e-324, -kNaN});
}
// Mostly in [lo, hi], often exactly on an edge, now and then NaN/inf/-0/huge/denormal.
rc::Gen<double> real(double lo, double hi, std::vector<double> edges) {
  return gen::weightedOneOf<double>({{14, uniform(lo, hi)}, {4, gen::elementOf(std::move(edges))}, {1, nasty()}});
}
std::vector<double> edges_of(double limit) {
  return {0.0, -0.0, limit, -limit, above(limit), -above(limit), limit / 2.0};
}
// A value bounded by ±limit: mostly inside, on and just beyond the bound, sometimes well outside.
rc::Gen<double> bounded(double limit) {
  return gen::weightedOneOf<double>({{16, uniform(-limit, limit)},
                                     {4, gen::elementOf(edges_of(limit))},
                                     {1, uniform(-1.5 * limit, 1.5 * limit)},
                                     {1, nasty()}});
}
template <class T>
rc::Gen<T> one_of(std::vector<T> v) {
  return gen::elementOf(std::move(v));
}

rc::Gen<DrivingMode> gen_mode_for_arc() {
  return gen::weightedElement<DrivingMode>({{12, DrivingMode::directed}, {9, DrivingMode::visodom},
                                            {12, DrivingMode::guarded}, {9, DrivingMode::guarded_visodom},
                                            {1, DrivingMode::blind_goto}, {1, DrivingMode::visodom_goto},
                                            {1, DrivingMode::autonav}, {1, DrivingMode::autonav_visodom}});
}
rc::Gen<DrivingMode> gen_mode_for_goto() {
  return gen::weightedElement<DrivingMode>({{12, DrivingMode::blind_goto}, {9, DrivingMode::visodom_goto},
                                            {12, DrivingMode::autonav}, {9, DrivingMode::autonav_visodom},
                                            {1, DrivingMode::directed}, {1, DrivingMode::visodom},
                                            {1, DrivingMode::guarded}, {1, DrivingMode::guarded_visodom}});
}

// Curated in-range values for the parameters that shape the behaviour.
struct Tweak {
  std::string_view param;
  std::vector<double> values;
};
const std::vector<Tweak>& tweaks() {
  static const std::vector<Tweak> t = {
      {"max_visodom_failures", {0, 1, 2, 5, 20}},
      {"north_check_enabled", {0, 1}},
      {"north_tilt_min_deg", {-45, -10, 0, 5, 45}},
      {"drive_tables_enabled", {0, 1}},
      {"unknown_vetoes", {0, 1}},
      {"steer_time_s", {0, 1, 30, 600}},
      {"step_timeout_margin_s", {0, 1, 30, 3600}},
      {"step_timeout_factor", {1, 2, 10}},
      {"max_image_step_m", {0.05, 1, 5}},
      {"max_blind_step_m", {0.05, 20, 100}},
      {"min_turn_radius_m", {1, 2, 1000}},
      {"goodness_threshold", {0, 128, 255}},
      {"map_path_radius_m", {0, 0.3, 1.3}},
      {"keepout_margin_m", {0, 0.1, 2}},
      {"rover_disc_radius_m", {0.5, 1.3, 3}},
      {"max_turn_deg", {1, 90, 360}},
      {"max_steer_deg", {1, 90, 180}},
      {"tilt_limit_deg", {0, 10, 30, 45}},
      {"attitude_norm_tolerance", {1e-9, 1e-3, 0.1}},
      {"rocker_limit_deg", {10, 25, 60}},
      {"bogie_limit_deg", {10, 30, 60}},
      {"drive_current_limit_a", {0.5, 3, 10}},
      {"steer_current_limit_a", {0.5, 2, 10}},
      {"nominal_speed_mps", {0.001, 0.0375, 0.5}},
      {"nominal_turn_rate_dps", {0.1, 2.1, 30}},
  };
  return t;
}

void set_param(KernelParams& p, std::string_view param, double v) {
  for (const ParamDesc& d : kParamTable) {
    if (d.name == param) p.*(d.field) = v;
  }
}

rc::Gen<KernelParams> gen_valid_params(const KernelParams& base, int max_tweaks) {
  return gen::exec([base, max_tweaks] {
    KernelParams p = base;
    const int n = *gen::inRange(0, max_tweaks + 1);
    for (int i = 0; i < n; ++i) {
      const Tweak& t = tweaks()[static_cast<std::size_t>(*gen::inRange<int>(0, static_cast<int>(tweaks().size())))];
      set_param(p, t.param, *one_of(t.values));
    }
    return p;
  });
}

rc::Gen<KernelParams> gen_invalid_params(const KernelParams& base) {
  return gen::exec([base] {
    KernelParams p = base;
    const ParamDesc& d = kParamTable[static_cast<std::size_t>(*gen::inRange<int>(0, static_cast<int>(kParamCount)))];
    std::vector<double> bad = {kNaN, kInf, -kInf, d.min - 1.0, d.max + 1.0, std::nextafter(d.max, kInf),
                               std::nextafter(d.min, -kInf)};
    if (d.type == ParamType::count) bad.push_back(d.min + 0.5);
    if (d.type == ParamType::flag) bad.push_back(0.5);
    p.*(d.field) = *one_of(bad);
    return p;
  });
}

Pose2 pose_or_origin(const ReferenceModel& r) { return r.pose_known ? r.pose : Pose2{}; }

// A zone at the boundary of the running primitive's rest (KRN-GAT-005): a point of the rest — its
// end, its start (the rover) or between — then the reach away in any direction, ± a little.
rc::Gen<CommandBody> gen_zone_near_rest(const ReferenceModel& r) {
  return gen::exec([r]() -> CommandBody {
    const Limits& l = r.limits;
    const Pose2 now = pose_or_origin(r);
    double len = 0.0;
    if (r.primitive.kind == PrimitiveKind::arc) {
      const double left =
          std::fabs(r.primitive.length_m) - std::hypot(now.x_m - r.start_pose.x_m, now.y_m - r.start_pose.y_m);
      len = std::copysign(std::max(0.0, left), r.primitive.length_m);
    }
    const double u = *gen::weightedOneOf<double>({{2, gen::just(1.0)}, {1, gen::just(0.0)}, {2, uniform(0.0, 1.0)}});
    const Pose2 on = along(now, r.primitive.curvature_per_m, u * len);
    KeepoutAddCmd k;
    k.zone.radius_m = *real(0.05, 1.0, {0.05, 0.3, 1.0});
    const double reach = l.rover_disc_radius_m + k.zone.radius_m + l.keepout_margin_m;
    const double delta = *gen::weightedOneOf<double>({{3, one_of<double>({-1e-3, 1e-3, -1e-6, 1e-6, -0.05, 0.05})},
                                                      {2, uniform(-0.5, 0.5)},
                                                      {1, gen::just(-reach)}});
    const double a = *uniform(-kPiD, kPiD);
    k.zone.x_m = on.x_m + (reach + delta) * std::cos(a);
    k.zone.y_m = on.y_m + (reach + delta) * std::sin(a);
    return k;
  });
}

rc::Gen<CommandBody> gen_body(const PropModel& m) {
  const bool latched = m.ref.mode == model::Mode::latched;
  const bool moving = m.ref.mode == model::Mode::moving;
  const Limits l = m.ref.limits;
  const Pose2 at = pose_or_origin(m.ref);
  const KernelParams params = m.ref.params;
  return gen::weightedOneOf<CommandBody>({
      {9, gen::exec([l]() -> CommandBody {
         ArcCmd a;
         a.mode = *gen_mode_for_arc();
         a.curvature_per_m = *bounded(l.max_curvature_per_m);
         const bool stepped = traits(a.mode).terrain_assessment || traits(a.mode).visual_odometry;
         a.length_m = stepped ? *real(-6.0, 6.0, edges_of(l.max_image_step_m)) : *bounded(l.max_blind_step_m);
         return a;
       })},
      {3, gen::exec([l]() -> CommandBody {
         return TurnInPlaceCmd{*bounded(l.max_turn_rad)};
       })},
      {2, gen::exec([l]() -> CommandBody {
         SteerCmd s;
         for (double& a : s.angles_rad) a = *bounded(l.max_steer_rad);
         return s;
       })},
      {2, gen::just<CommandBody>(CalSteeringCmd{})},
      {7, gen::exec([at]() -> CommandBody {
         GoToWaypointCmd g;
         g.mode = *gen_mode_for_goto();
         g.x_m = at.x_m + *real(-20.0, 20.0, {0.0});
         g.y_m = at.y_m + *real(-20.0, 20.0, {0.0});
         g.tolerance_m = *real(0.0, 3.0, {0.0, -0.0, -1e-9, -1.0});
         return g;
       })},
      {2, gen::exec([]() -> CommandBody {
         const std::vector<double> e = {-kPiD, kPiD, above(kPiD), -above(kPiD), 0.0};
         const double lo = *real(-kPiD, kPiD, e);
         const double hi = *gen::weightedOneOf<double>({{4, uniform(lo, kPiD)}, {1, real(-4.0, 4.0, e)}});
         return TurnToRockCmd{lo, hi};
       })},
      {3, gen::just<CommandBody>(StopDrivingCmd{})},
      {latched ? 40U : 3U, gen::just<CommandBody>(ClearMotionErrorCmd{})},
      {4, gen::exec([at]() -> CommandBody {
         KeepoutAddCmd k;
         k.zone.x_m = at.x_m + *real(-8.0, 8.0, {0.0});
         k.zone.y_m = at.y_m + *real(-8.0, 8.0, {0.0});
         k.zone.radius_m = *real(0.05, 3.0, {0.0, -0.0, 1000.0, above(1000.0), -1.0, 5e-324});
         return k;
       })},
      {moving ? 8U : 0U, gen_zone_near_rest(m.ref)},
      {1, gen::just<CommandBody>(KeepoutClearCmd{})},
      {2, gen::exec([params]() -> CommandBody {
         return SetParamsCmd{*gen::weightedOneOf<KernelParams>({{3, gen_valid_params(params, 3)}, {1, gen_invalid_params(params)}})};
       })},
  });
}

// ---- the commands -----------------------------------------------------------------------------

using Cmd = rc::state::Command<PropModel, KernelSut>;

// One event: built from the model state before it (so that "exactly at the deadline" or "a step
// of the active arc" keep their meaning when rapidcheck shrinks the sequence), stepped through the
// model in apply() and through the kernel + model in run().
struct EventCmd : Cmd {
  virtual Event build(const PropModel& m) const = 0;
  void apply(PropModel& m) const override {
    const Event e = build(m);
    m.now = e.at;
    static_cast<void>(m.ref.on(e));
    if (const auto* c = std::get_if<GroundCommand>(&e.body)) m.next_id = c->id + 1U;
  }
  void run(const PropModel& m, KernelSut& sut) const override { exchange(m, sut, build(m)); }
};

struct SendCommand final : EventCmd {
  GroundCommand c;
  explicit SendCommand(const PropModel& m) {
    c.id = m.next_id;
    c.timeout_ms = *gen::weightedOneOf<std::uint32_t>(
        {{10, gen::just(0U)},
         {4, gen::inRange<std::uint32_t>(1U, 600'001U)},
         {1, one_of<std::uint32_t>({1U, 125U, 0x7FFFFFFFU, 0x80000000U, 0xFFFFFFFFU})}});
    c.tod_limited = *gen::weightedElement<bool>({{5, false}, {1, true}});
    if (c.tod_limited) {
      const SolTimeMs tod = m.now.tod_ms % kSolLengthMs;
      c.tod_limit_ms = *gen::weightedOneOf<SolTimeMs>(
          {{6, gen::map(gen::inRange<std::uint32_t>(1U, 4'000'000U),
                        [tod](std::uint32_t d) { return static_cast<SolTimeMs>((tod + d) % kSolLengthMs); })},
           {1, gen::just(tod)},
           {1, gen::just(static_cast<SolTimeMs>((tod + kSolLengthMs - 1U) % kSolLengthMs))},
           {1, one_of<SolTimeMs>({kSolLengthMs, 0xFFFFFFFFU})}});
    }
    c.body = *gen_body(m);
  }
  void checkPreconditions(const PropModel& m) const override { RC_PRE(c.id >= m.next_id); }
  Event build(const PropModel& m) const override { return Event{m.now, c}; }
  void show(std::ostream& os) const override { os << show_event(Event{Stamp{}, c}).substr(14); }
};

// A snapshot around the rover: square 60 × 60 (8 × 8 when `small`) of 0.2 m cells centred on it, or
// (`any_shape`) every legal shape — rows and cols independently 1 … 64, cells 0.1 … 0.5 m — with
// the rover anywhere inside, so that paths leave it through each of its four edges.
struct MapSpec {
  enum class Shape : std::uint8_t {
    good, obstacles, small, all_unknown, nan_origin, inf_origin, nan_cell, zero_cell, huge_cell, no_rows, too_wide,
  } shape = Shape::good;
  int base = 255;
  std::vector<std::tuple<int, int, int>> cells;  // (row offset, col offset, goodness or -1 = unknown)
  bool any_shape = false;
  std::uint16_t rows = 60, cols = 60;
  double cell_m = 0.2;
  double at_x = 0.5, at_y = 0.5;  // where the rover is, as a fraction of the map's width / height
};

GoodnessMap build_map(const MapSpec& s, Pose2 centre) {
  const bool small = s.shape == MapSpec::Shape::small;
  const std::uint16_t cols = s.any_shape ? s.cols : small ? 8 : 60;
  const std::uint16_t rows = s.any_shape ? s.rows : small ? 8 : 60;
  const double cell = s.any_shape ? s.cell_m : 0.2;
  const double fx = s.any_shape ? s.at_x : 0.5;
  const double fy = s.any_shape ? s.at_y : 0.5;
  GoodnessMap g;
  g.cell_m = cell;
  g.cols = cols;
  g.rows = rows;
  g.origin_x_m = centre.x_m - fx * cols * cell;
  g.origin_y_m = centre.y_m - fy * rows * cell;
  const auto base = static_cast<std::uint8_t>(s.shape == MapSpec::Shape::all_unknown ? 0 : s.base);
  if (s.shape != MapSpec::Shape::all_unknown) {
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < cols; ++c) g.set(r, c, base);
    }
  }
  const int row0 = std::min<int>(rows - 1, static_cast<int>(fy * rows));
  const int col0 = std::min<int>(cols - 1, static_cast<int>(fx * cols));
  for (const auto& [dr, dc, good] : s.cells) {
    const int row = row0 + dr;
    const int col = col0 + dc;
    if (row < 0 || col < 0 || row >= rows || col >= cols) continue;
    const auto ur = static_cast<std::size_t>(row);
    const auto uc = static_cast<std::size_t>(col);
    if (good < 0) {
      g.forget(ur, uc);
    } else {
      g.set(ur, uc, static_cast<std::uint8_t>(good));
    }
  }
  switch (s.shape) {
    case MapSpec::Shape::nan_origin: g.origin_x_m = kNaN; break;
    case MapSpec::Shape::inf_origin: g.origin_y_m = -kInf; break;
    case MapSpec::Shape::nan_cell: g.cell_m = kNaN; break;
    case MapSpec::Shape::zero_cell: g.cell_m = 0.0; break;
    case MapSpec::Shape::huge_cell: g.cell_m = 10.5; break;
    case MapSpec::Shape::no_rows: g.rows = 0; break;
    case MapSpec::Shape::too_wide: g.cols = static_cast<std::uint16_t>(kMapMaxSide + 1); break;
    case MapSpec::Shape::good:
    case MapSpec::Shape::obstacles:
    case MapSpec::Shape::small:
    case MapSpec::Shape::all_unknown: break;
  }
  return g;
}

struct Propose final : EventCmd {
  enum class Kind : std::uint8_t { step_of_arc, arc, turn, steer, cal, wedge_edge } kind = Kind::arc;
  double curvature = 0.0, length = 0.0, turn = 0.0, fraction = 1.0;
  double extra = 0.0;       // step_of_arc: added to the step (the 1 µm tolerance of KRN-ADM-005)
  bool upper = true;        // wedge_edge: toward the wedge's upper or lower edge
  double beyond = 0.0;      // wedge_edge: how far past what is left of the wedge (KRN-ADM-004)
  std::array<double, kSteerMotorCount> steer{};
  double junk = 0.0;  // written into a field the primitive's kind does not use
  int junk_field = -1;
  MapSpec map;

  explicit Propose(const PropModel& m) {
    const Limits& l = m.ref.limits;
    const bool rock = m.ref.mode == model::Mode::stationary && m.ref.job == model::Job::turn_to_rock;
    kind = *gen::weightedElement<Kind>({{6, Kind::step_of_arc}, {6, Kind::arc}, {4, Kind::turn}, {1, Kind::steer},
                                        {1, Kind::cal}, {rock ? 8U : 0U, Kind::wedge_edge}});
    extra = *gen::weightedOneOf<double>({{6, gen::just(0.0)}, {1, one_of<double>({0.9e-6, 1e-6, 1.1e-6, -1e-6})}});
    upper = *gen::element(true, false);
    beyond = *gen::weightedOneOf<double>({{2, gen::just(0.0)},
                                          {2, one_of<double>({1e-12, -1e-12, 1e-9, -1e-9, 5e-324, -5e-324})},
                                          {1, uniform(-0.5, 0.5)}});
    curvature = *bounded(l.max_curvature_per_m);
    length = *bounded(l.max_image_step_m);
    turn = *bounded(l.max_turn_rad);
    fraction = *gen::weightedOneOf<double>({{4, gen::just(1.0)}, {1, gen::just(0.5)}, {2, uniform(0.0, 1.2)}, {1, nasty()}});
    if (kind == Kind::steer) {
      for (double& a : steer) a = *real(-l.max_steer_rad, l.max_steer_rad, edges_of(l.max_steer_rad));
    }
    if (*gen::weightedElement<bool>({{12, false}, {1, true}})) {
      junk_field = *gen::inRange(0, 7);
      junk = *gen::weightedOneOf<double>({{1, gen::just(1.0)}, {2, nasty()}});
    }
    map.shape = *gen::weightedElement<MapSpec::Shape>(
        {{8, MapSpec::Shape::good}, {8, MapSpec::Shape::obstacles}, {2, MapSpec::Shape::small},
         {1, MapSpec::Shape::all_unknown}, {1, MapSpec::Shape::nan_origin}, {1, MapSpec::Shape::inf_origin},
         {1, MapSpec::Shape::nan_cell}, {1, MapSpec::Shape::zero_cell}, {1, MapSpec::Shape::huge_cell},
         {1, MapSpec::Shape::no_rows}, {1, MapSpec::Shape::too_wide}});
    map.base = *gen::weightedOneOf<int>({{6, gen::just(255)}, {2, gen::inRange(0, 256)}});
    if (*gen::weightedElement<bool>({{1, false}, {1, true}})) {
      map.any_shape = true;
      map.rows = *gen::weightedOneOf<std::uint16_t>({{3, gen::inRange<std::uint16_t>(1, kMapMaxSide + 1)},
                                                     {1, one_of<std::uint16_t>({1, 2, kMapMaxSide})}});
      map.cols = *gen::weightedOneOf<std::uint16_t>({{3, gen::inRange<std::uint16_t>(1, kMapMaxSide + 1)},
                                                     {1, one_of<std::uint16_t>({1, 2, kMapMaxSide})}});
      map.cell_m = *gen::weightedOneOf<double>({{2, gen::just(0.2)}, {1, uniform(0.1, 0.5)}});
      map.at_x = *gen::weightedOneOf<double>({{2, uniform(0.0, 1.0)}, {1, one_of<double>({0.02, 0.5, 0.98})}});
      map.at_y = *gen::weightedOneOf<double>({{2, uniform(0.0, 1.0)}, {1, one_of<double>({0.02, 0.5, 0.98})}});
    }
    if (map.shape == MapSpec::Shape::obstacles) {
      map.cells = *gen::container<std::vector<std::tuple<int, int, int>>>(
          gen::tuple(gen::inRange(-6, 7), gen::inRange(-6, 7),
                     gen::weightedOneOf<int>({{3, gen::inRange(0, 256)}, {1, gen::just(-1)}})));
    }
  }

  Primitive primitive(const PropModel& m) const {
    const ReferenceModel& r = m.ref;
    switch (kind) {
      case Kind::wedge_edge:
        if (r.mode == model::Mode::stationary && r.job == model::Job::turn_to_rock) {
          const double edge = upper ? r.wedge_max_rad : r.wedge_min_rad;
          return Primitive::turn(edge - r.turned_rad + (upper ? beyond : -beyond));
        }
        return Primitive::turn(turn);
      case Kind::step_of_arc:
        if (r.mode == model::Mode::stationary && r.job == model::Job::arc) {
          const double rest = r.arc_remaining_m;
          const double step = std::min(std::fabs(rest), r.limits.max_image_step_m) * fraction + extra;
          return Primitive::arc(r.arc_curvature_per_m, std::signbit(rest) ? -step : step);
        }
        return Primitive::arc(curvature, length);
      case Kind::arc: return Primitive::arc(curvature, length);
      case Kind::turn: return Primitive::turn(turn);
      case Kind::steer: return Primitive::steer(steer);
      case Kind::cal: return Primitive::cal_steering();
    }
    return Primitive::cal_steering();
  }
  Event build(const PropModel& m) const override {
    Proposal p;
    p.primitive = primitive(m);
    if (junk_field >= 0) {  // a field outside the kind: curvature/length of a turn, turn of an arc, ...
      const PrimitiveKind k = p.primitive.kind;
      const auto f = static_cast<std::size_t>(junk_field);
      if (f == 0 && k != PrimitiveKind::arc) p.primitive.curvature_per_m = junk;
      if (f == 1 && k != PrimitiveKind::arc) p.primitive.length_m = junk;
      if (f == 2 && k != PrimitiveKind::turn_in_place) p.primitive.turn_rad = junk;
      if (f >= 3 && k != PrimitiveKind::steer) p.primitive.steer_rad[f - 3] = junk;
    }
    p.map = build_map(map, pose_or_origin(m.ref));
    return Event{m.now, p};
  }
  void show(std::ostream& os) const override {
    static constexpr std::array<const char*, 6> kinds = {"step_of_arc", "arc", "turn", "steer", "cal", "wedge_edge"};
    os << "proposal " << kinds[static_cast<std::size_t>(kind)] << " k=" << curvature << " L=" << length
       << " turn=" << turn << " fraction=" << fraction << " extra=" << extra << " wedge " << (upper ? "upper" : "lower")
       << " beyond=" << beyond << " map shape " << static_cast<int>(map.shape) << " base " << map.base << " cells "
       << map.cells.size();
    if (map.any_shape) {
      os << " " << map.rows << "x" << map.cols << " cell " << map.cell_m << " at (" << map.at_x << ", " << map.at_y
         << ")";
    }
  }
};

struct Sample final : EventCmd {
  enum class Kind : std::uint8_t {
    nominal, tilt, north, suspension, suspension_at_limit, drive_current, steer_current, current_at_limit,
    motor_bit, contact, attitude_invalid, attitude_nonunit, zero_quaternion, nonfinite_field, pose_invalid,
    pose_nonfinite, combined, tilt_at_limit, north_at_limit, progress,
  } kind = Kind::nominal;
  double fraction = 0.5;  // progress: how far along the running primitive the estimate is
  double tiny = 0.0;      // *_at_limit: how far past the limit
  double magnitude = 0.0, dx = 0.0, dy = 0.0, dh = 0.0, special = kNaN;
  int index = 0;
  std::vector<Kind> together;  // combined: several breaches in one sample

  explicit Sample(const PropModel& /*m*/) {
    kind = *gen::weightedElement<Kind>(
        {{60, Kind::nominal}, {2, Kind::tilt}, {2, Kind::north}, {2, Kind::suspension}, {1, Kind::suspension_at_limit},
         {1, Kind::drive_current}, {1, Kind::steer_current}, {1, Kind::current_at_limit}, {1, Kind::motor_bit},
         {1, Kind::contact}, {1, Kind::attitude_invalid}, {1, Kind::attitude_nonunit}, {1, Kind::zero_quaternion},
         {2, Kind::nonfinite_field}, {1, Kind::pose_invalid}, {1, Kind::pose_nonfinite}, {4, Kind::combined},
         {2, Kind::tilt_at_limit}, {2, Kind::north_at_limit}, {20, Kind::progress}});
    fraction = *gen::weightedOneOf<double>({{3, uniform(0.0, 1.1)}, {1, one_of<double>({0.0, 0.5, 1.0})}});
    tiny = *one_of<double>({-1e-9, 0.0, 1e-9, -1e-15, 1e-15});
    if (kind == Kind::combined) {
      together = *gen::container<std::vector<Kind>>(
          *gen::inRange<std::size_t>(2, 5),
          gen::element(Kind::tilt, Kind::north, Kind::suspension, Kind::drive_current, Kind::steer_current,
                       Kind::motor_bit, Kind::contact, Kind::attitude_invalid, Kind::nonfinite_field));
    }
    magnitude = *uniform(0.001, 0.5);
    index = *gen::inRange(0, 64);
    dx = *uniform(-0.2, 0.2);
    dy = *uniform(-0.2, 0.2);
    dh = *uniform(-0.1, 0.1);
    special = *one_of<double>({kNaN, kInf, -kInf});
  }

  Event build(const PropModel& m) const override {
    const Pose2 p0 = pose_or_origin(m.ref);
    SensorSample x = nominal_sample(Pose2{p0.x_m + dx, p0.y_m + dy, p0.heading_rad + dh});
    if (kind == Kind::progress && m.ref.mode == model::Mode::moving && m.ref.primitive.kind == PrimitiveKind::arc) {
      // The estimate moves along the running arc (the rest is then shorter), now and then off it.
      const Primitive& p = m.ref.primitive;
      x.pose = along(m.ref.start_pose, p.curvature_per_m, fraction * p.length_m);
      if (index % 4 == 0) x.pose = Pose2{x.pose.x_m + dx, x.pose.y_m + dy, x.pose.heading_rad + dh};
    }
    if (kind == Kind::combined) {
      for (const Kind k : together) breach(x, k, m.ref.limits);
    } else {
      breach(x, kind, m.ref.limits);
    }
    return Event{m.now, x};
  }

  void breach(SensorSample& x, Kind k, const Limits& l) const {
    const auto u = static_cast<std::size_t>(index);
    switch (k) {
      case Kind::nominal:
      case Kind::combined: break;
      case Kind::tilt: {
        const double limit = std::acos(std::clamp(l.cos_tilt_limit, -1.0, 1.0));
        x.q_SB = rolled((index % 2 == 0 ? 1.0 : -1.0) * (limit + magnitude));
        break;
      }
      case Kind::north: x.q_SB = pitched(-magnitude); break;
      case Kind::tilt_at_limit: {  // rolled or pitched to the limit, ± a hair
        const double limit = std::acos(std::clamp(l.cos_tilt_limit, -1.0, 1.0)) + tiny;
        x.q_SB = index % 2 == 0 ? rolled(limit) : pitched(-limit);
        break;
      }
      case Kind::north_at_limit:  // pitched to the northerly minimum, ± a hair
        x.q_SB = pitched(std::asin(std::clamp(l.sin_north_min, -1.0, 1.0)) + tiny);
        break;
      case Kind::progress: break;
      case Kind::suspension:
      case Kind::suspension_at_limit: {
        const double limit = u % 3 == 0 ? l.rocker_limit_rad : l.bogie_limit_rad;
        double v = kind == Kind::suspension ? limit + magnitude : (u % 2 == 0 ? limit : above(limit));
        if ((u / 3) % 2 == 1) v = -v;
        (u % 3 == 0 ? x.rocker_rad : u % 3 == 1 ? x.bogie_left_rad : x.bogie_right_rad) = v;
        break;
      }
      case Kind::drive_current: x.current_a[u % kDriveMotorCount] = l.drive_current_limit_a + magnitude; break;
      case Kind::steer_current:
        x.current_a[kDriveMotorCount + u % kSteerMotorCount] = -(l.steer_current_limit_a + magnitude);
        break;
      case Kind::current_at_limit: {
        const std::size_t i = u % kMotorCount;
        const double limit = i < kDriveMotorCount ? l.drive_current_limit_a : l.steer_current_limit_a;
        x.current_a[i] = (u / kMotorCount) % 2 == 0 ? limit : above(limit);
        break;
      }
      case Kind::motor_bit: x.motor_fault_bits = static_cast<std::uint16_t>(1U << (u % 16U)); break;
      case Kind::contact: x.contact_switch = true; break;
      case Kind::attitude_invalid: x.attitude_valid = false; break;
      case Kind::attitude_nonunit: {
        const double s = std::sqrt(1.0 + 2.0 * l.attitude_norm_tol + magnitude);
        x.q_SB = Quaternion{s, 0.0, 0.0, 0.0};
        break;
      }
      case Kind::zero_quaternion: x.q_SB = Quaternion{0.0, 0.0, 0.0, 0.0}; break;
      case Kind::nonfinite_field: {
        std::array<double*, 7 + kMotorCount> fields = {&x.q_SB.w, &x.q_SB.x, &x.q_SB.y, &x.q_SB.z,
                                                       &x.rocker_rad, &x.bogie_left_rad, &x.bogie_right_rad};
        for (std::size_t i = 0; i < kMotorCount; ++i) fields[7 + i] = &x.current_a[i];
        *fields[u % fields.size()] = special;
        break;
      }
      case Kind::pose_invalid:
        x.pose_valid = false;
        x.pose.x_m += 100.0;
        break;
      case Kind::pose_nonfinite:
        (u % 3 == 0 ? x.pose.x_m : u % 3 == 1 ? x.pose.y_m : x.pose.heading_rad) = special;
        break;
    }
  }
  void show(std::ostream& os) const override {
    os << "sample kind " << static_cast<int>(kind) << " fraction " << fraction << " tiny " << tiny;
    for (const Kind k : together) os << '+' << static_cast<int>(k);
    os << " magnitude " << magnitude << " index " << index << " special " << special << " move (" << dx << ", "
       << dy << ", " << dh << ")";
  }
};

struct ChangeResource final : EventCmd {
  ResourceChange change;
  explicit ChangeResource(const PropModel& m) {
    // Mostly a lost resource comes back; otherwise any resource may come or go.
    std::vector<Resource> missing;
    if (!m.ref.sw_enabled) missing.push_back(Resource::sw_enabled);
    if (!m.ref.arb_granted) missing.push_back(Resource::arb_granted);
    if (!m.ref.acm_ok) missing.push_back(Resource::acm_ok_to_drive);
    if (!m.ref.idd_stowed) missing.push_back(Resource::idd_stowed);
    if (!missing.empty() && *gen::weightedElement<bool>({{3, true}, {1, false}})) {
      change = ResourceChange{*one_of(missing), true};
      return;
    }
    change.resource = *one_of<Resource>({Resource::arb_granted, Resource::acm_ok_to_drive, Resource::sw_enabled,
                                         Resource::idd_stowed});
    change.value = *gen::weightedElement<bool>({{4, true}, {1, false}});
  }
  Event build(const PropModel& m) const override { return Event{m.now, change}; }
  void show(std::ostream& os) const override { os << "resource " << name(change.resource) << '=' << change.value; }
};

struct SendReport final : EventCmd {
  Report report = Report::primitive_done;
  explicit SendReport(const PropModel& m) {
    const bool moving = m.ref.mode == model::Mode::moving;
    report = *gen::weightedElement<Report>({{moving ? 12U : 2U, Report::primitive_done},
                                           {5, Report::goal_reached},
                                           {1, Report::nav_no_path},
                                           {1, Report::no_progress},
                                           {4, Report::visodom_failed},
                                           {1, Report::img_error},
                                           {1, Report::sapp_error},
                                           {2, Report::pot_bad},
                                           {1, Report::tables_bad},
                                           {2, Report::tables_ok}});
  }
  Event build(const PropModel& m) const override { return Event{m.now, SubsystemReport{report}}; }
  void show(std::ostream& os) const override { os << "report " << name(report); }
};

// Time passes, then a Tick. Deadlines are taken from the model when the tick is built, so a
// shrunk sequence still lands exactly on (or one ms either side of) the timeout.
struct AdvanceTime final : EventCmd {
  enum class Kind : std::uint8_t { cycle, small, cmd_deadline, step_deadline, tod_deadline, huge, zero, bad_tod } kind =
      Kind::cycle;
  std::int32_t offset = 0;
  std::uint32_t amount = 125;
  bool silent = false;  // the clock moves but no Tick is sent: the next event sees the new time

  explicit AdvanceTime(const PropModel& /*m*/) {
    silent = *gen::weightedElement<bool>({{3, false}, {1, true}});
    kind = *gen::weightedElement<Kind>({{6, Kind::cycle}, {3, Kind::small}, {3, Kind::cmd_deadline},
                                        {4, Kind::step_deadline}, {2, Kind::tod_deadline}, {1, Kind::huge},
                                        {1, Kind::zero}, {1, Kind::bad_tod}});
    offset = *gen::weightedElement<std::int32_t>({{2, 0}, {1, -1}, {1, 1}});
    amount = *gen::inRange<std::uint32_t>(1U, 5'000U);
    if (kind == Kind::huge) {
      amount = *gen::weightedOneOf<std::uint32_t>(
          {{2, one_of<std::uint32_t>({0x7FFFFFFFU, 0x80000000U, 0xFFFFFFFFU, 0xFFFFFF00U})},
           {1, gen::inRange<std::uint32_t>(10'000'000U, 4'000'000'000U)}});
    }
  }

  Stamp next(const PropModel& m) const {
    const ReferenceModel& r = m.ref;
    const Stamp now = m.now;
    const auto target = [&](std::uint32_t deadline) {
      return static_cast<std::uint32_t>(deadline + static_cast<std::uint32_t>(offset) - now.t_ms);
    };
    std::uint32_t delta = 125;
    switch (kind) {
      case Kind::cycle: break;
      case Kind::small: delta = amount; break;
      case Kind::cmd_deadline:
        if (r.active() && r.cmd_timeout_ms > 0U) delta = target(r.cmd_started_ms + r.cmd_timeout_ms);
        break;
      case Kind::step_deadline:
        if (r.mode == model::Mode::moving) delta = target(r.step_started_ms + r.step_timeout_ms);
        break;
      case Kind::tod_deadline:
        if (r.active() && r.tod_limited && now.tod_ms < kSolLengthMs) {
          const std::int64_t d = (static_cast<std::int64_t>(r.tod_limit_ms) + offset - now.tod_ms +
                                  2 * static_cast<std::int64_t>(kSolLengthMs)) %
                                 kSolLengthMs;
          delta = static_cast<std::uint32_t>(d);
        }
        break;
      case Kind::huge: delta = amount; break;
      case Kind::zero: delta = 0; break;
      case Kind::bad_tod: return Stamp{now.t_ms + 125U, kSolLengthMs + amount % 1000U};
    }
    const std::uint64_t tod = (static_cast<std::uint64_t>(now.tod_ms % kSolLengthMs) + delta) % kSolLengthMs;
    return Stamp{now.t_ms + delta, static_cast<SolTimeMs>(tod)};
  }
  Event build(const PropModel& m) const override { return Event{next(m), Tick{}}; }
  void apply(PropModel& m) const override {
    if (silent) {
      m.now = next(m);
    } else {
      EventCmd::apply(m);
    }
  }
  void run(const PropModel& m, KernelSut& sut) const override {
    if (!silent) EventCmd::run(m, sut);
  }
  void show(std::ostream& os) const override {
    static constexpr std::array<const char*, 8> kinds = {"cycle", "small", "cmd_deadline", "step_deadline",
                                                         "tod_deadline", "huge", "zero", "bad_tod"};
    os << "advance " << kinds[static_cast<std::size_t>(kind)] << " offset " << offset << " amount " << amount
       << (silent ? " (no tick)" : " + tick");
  }
};

using CmdSp = std::shared_ptr<const Cmd>;

template <class C>
rc::Gen<CmdSp> make(const PropModel& m) {
  return gen::exec([m] { return CmdSp(std::make_shared<const C>(m)); });
}

// What tends to happen next depends on the mode: a Stationary command waits for proposals, a
// Moving one for samples, reports and time; a Latched kernel for CLEAR_MOTION_ERROR.
rc::Gen<CmdSp> next_command(const PropModel& m) {
  std::size_t cmd = 6, prop = 1, sample = 2, res = 1, rep = 1, time = 1;
  switch (m.ref.mode) {
    case model::Mode::idle: break;
    case model::Mode::latched: cmd = 5; break;
    case model::Mode::stationary:
      prop = 7;
      cmd = 2;
      rep = 3;
      time = 2;
      break;
    case model::Mode::moving:
      cmd = 2;
      sample = 4;
      rep = 4;
      time = 3;
      break;
  }
  return gen::weightedOneOf<CmdSp>({{cmd, make<SendCommand>(m)},
                                    {prop, make<Propose>(m)},
                                    {sample, make<Sample>(m)},
                                    {res, make<ChangeResource>(m)},
                                    {rep, make<SendReport>(m)},
                                    {time, make<AdvanceTime>(m)}});
}

// ---- the property -----------------------------------------------------------------------------

rc::Gen<Stamp> gen_initial_stamp() {
  return gen::exec([] {
    const TicksMs t = *gen::weightedOneOf<TicksMs>({{3, gen::just(1000U)},
                                                   {2, gen::inRange<TicksMs>(0xFFFFFFFFU - 400'000U, 0xFFFFFFFFU)},
                                                   {1, gen::inRange<TicksMs>(0U, 0xFFFFFFFFU)}});
    const SolTimeMs tod = *gen::weightedOneOf<SolTimeMs>({{3, gen::just(11U * 3600U * 1000U)},
                                                         {2, gen::inRange<SolTimeMs>(kSolLengthMs - 400'000U, kSolLengthMs)},
                                                         {1, gen::inRange<SolTimeMs>(0U, kSolLengthMs)}});
    return Stamp{t, tod};
  });
}

void refinement_property() {
  KernelParams params = *gen_valid_params(KernelParams::defaults(), 4);
  set_param(params, "max_visodom_failures", *gen::weightedElement<double>({{2, 0.0}, {2, 1.0}, {1, 2.0}, {1, 5.0}}));
  set_param(params, "north_check_enabled", *gen::element(0.0, 1.0));
  const auto ref = ReferenceModel::make(params, model_options());
  const auto k0 = initial_state(params);
  RC_ASSERT(ref.has_value() == k0.has_value());
  RC_ASSERT(ref.has_value());
  PropModel m{*ref, *gen_initial_stamp(), 1};
  KernelSut sut{*k0, {}, {}, false, false, false, std::nullopt};

  // Set-up, checked like every other step: usually a ready rover, sometimes not quite.
  const auto setup = [&m, &sut](const EventBody& b) {
    const Event e{m.now, b};
    exchange(m, sut, e);
    static_cast<void>(m.ref.on(e));
    if (const auto* c = std::get_if<GroundCommand>(&b)) m.next_id = c->id + 1U;
  };
  for (const Resource r : {Resource::sw_enabled, Resource::arb_granted, Resource::acm_ok_to_drive, Resource::idd_stowed}) {
    if (*gen::weightedElement<bool>({{40, true}, {1, false}})) setup(ResourceChange{r, true});
  }
  if (*gen::weightedElement<bool>({{40, true}, {1, false}})) setup(SubsystemReport{Report::tables_ok});
  if (*gen::weightedElement<bool>({{7, true}, {1, false}})) {
    const Pose2 p{*uniform(-50.0, 50.0), *uniform(-50.0, 50.0), *uniform(-kPiD, kPiD)};
    setup(nominal_sample(p));
  }
  if (*gen::weightedElement<bool>({{1, true}, {8, false}})) {  // a keep-out table nearly or quite full
    const int n = *gen::inRange(14, 17);
    for (int i = 0; i < n; ++i) {
      GroundCommand c;
      c.id = m.next_id;
      c.body = KeepoutAddCmd{Keepout{1.0e4 + 10.0 * i, -1.0e4, 1.0}};
      setup(c);
    }
  }

  rc::state::check(m, sut, next_command);

  const bool latched = std::holds_alternative<Latched>(sut.state.mode);
  RC_TAG(sut.saw_motion ? "motion error reached" : sut.saw_goal ? "goal error only" : "no fault");
  RC_CLASSIFY(latched, "ends latched");
}

void print_coverage(std::ostream& os) {
  os << "coverage: " << g_coverage.events << " events, " << g_coverage.admits << " admissions, "
     << g_coverage.completions << " completions; under a running command the clock wrapped "
     << g_coverage.wraps_while_active << " times and midnight passed " << g_coverage.midnights_while_active
     << " times\n  realtime keep-outs while moving: " << g_coverage.keepout_stops << " stopped the primitive, "
     << g_coverage.keepout_runs_on << " let it run on; TURN_TO_A_ROCK turns within 1e-9 rad of a wedge edge: "
     << g_coverage.wedge_edge_admits << " admitted, " << g_coverage.wedge_edge_vetoes
     << " refused; proposals on odd-shaped maps: " << g_coverage.odd_shaped_maps << "\n  modes after a step:";
  for (std::size_t i = 0; i < kModeCount; ++i) os << ' ' << name(static_cast<ModeId>(i)) << '=' << g_coverage.modes[i];
  os << "\n  faults raised:";
  for (std::size_t i = 0; i < kFaultTypeCount; ++i) os << ' ' << name(static_cast<FaultType>(i)) << '=' << g_coverage.faults[i];
  os << "\n  veto reasons:";
  for (std::size_t i = 0; i < kVetoReasonCount; ++i) os << ' ' << name(static_cast<VetoReason>(i)) << '=' << g_coverage.vetoes[i];
  os << '\n';
}

TEST(KernelStateProperty, KernelRefinesReferenceModel) {
  g_coverage = {};
  rc::detail::checkGTest(&refinement_property);
  print_coverage(std::cout);
}

// The generators must reach every Table 1 fault type and every veto reason; a type never reached
// is a hole in the evidence above. Fixed seed and case count, independent of RC_PARAMS (except
// `reproduce`).
TEST(KernelStateProperty, GeneratorsReachEveryFaultTypeAndVetoReason) {
  g_coverage = {};
  rc::detail::TestParams params;
  params.seed = 0x4D45'5232'3030'3621ULL;
  params.maxSuccess = 2000;
  params.maxSize = 100;
  rc::detail::TestMetadata meta;
  meta.id = "KernelStateProperty/GeneratorsReachEveryFaultTypeAndVetoReason";
  meta.description = "coverage of fault types and veto reasons";
  rc::detail::TestListenerAdapter listener;
  const rc::detail::TestResult result = rc::detail::checkProperty(
      rc::detail::toProperty(&refinement_property), meta, params, listener, rc::detail::configuration().reproduce);
  std::ostringstream msg;
  rc::detail::printResultMessage(result, msg);
  ASSERT_TRUE(result.is<rc::detail::SuccessResult>()) << msg.str();
  print_coverage(std::cout);
  for (std::size_t i = 0; i < kFaultTypeCount; ++i) {
    EXPECT_GT(g_coverage.faults[i], 0U) << "fault type never raised: " << name(static_cast<FaultType>(i));
  }
  for (std::size_t i = 0; i < kVetoReasonCount; ++i) {
    EXPECT_GT(g_coverage.vetoes[i], 0U) << "veto reason never produced: " << name(static_cast<VetoReason>(i));
  }
  for (std::size_t i = 0; i < kModeCount; ++i) {
    EXPECT_GT(g_coverage.modes[i], 0U) << "mode never reached: " << name(static_cast<ModeId>(i));
  }
  EXPECT_GT(g_coverage.wraps_while_active, 0U) << "the mission clock never wrapped under a running command";
  EXPECT_GT(g_coverage.midnights_while_active, 0U) << "midnight never passed under a running command";
  EXPECT_GT(g_coverage.keepout_stops, 0U) << "no zone uplinked on the rest of a running primitive";
  EXPECT_GT(g_coverage.keepout_runs_on, 0U) << "no zone uplinked beside a running primitive";
  EXPECT_GT(g_coverage.wedge_edge_admits, 0U) << "no TURN_TO_A_ROCK turn reached a wedge edge";
  EXPECT_GT(g_coverage.wedge_edge_vetoes, 0U) << "no TURN_TO_A_ROCK turn just past a wedge edge";
  EXPECT_GT(g_coverage.odd_shaped_maps, 0U) << "no proposal on a map with rows != cols";
}

// ---- resolved deviations -------------------------------------------------------------------
//
// The shrunk counterexamples of deviations the property found, kept as regression tests of the
// rule as now documented.

// Regression (was deviation D1, resolved in kernel.hpp's documentation): a directed command's
// own timeout does not cap the step timeout; reaching it is WAYPT_TIMEOUT, a Goal error.
TEST(KernelStateRegression, D1_CommandTimeoutIsAGoalErrorIndependentOfTheStepTimeout) {
  testing::KernelDriver k = testing::KernelDriver::ready();
  const ActionList a = k.command(1, ArcCmd{0.0, 1.0, DrivingMode::directed}, /*timeout_ms=*/5000);
  const AdmitMotion* admit = a.find<AdmitMotion>();
  ASSERT_NE(admit, nullptr);
  EXPECT_EQ(admit->grant.step_timeout_ms(),
            step_timeout_ms(admit->grant.primitive(), k.state().limits));
  k.advance(5000);
  const ActionList t = k.tick();
  const FaultRaised* f = t.find<FaultRaised>();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->type, FaultType::WAYPT_TIMEOUT) << "raised " << name(f->type);
  EXPECT_EQ(k.mode(), ModeId::idle);
}

// Regression (was deviation D2: a non-finite map header was vetoed bad_map, and a guarded arc
// ended NO_PATH). faults.hpp, VetoReason::nonfinite: "NaN or infinity in the primitive, the command
// or the map header" — in every mode, the blind ones included; the command goes on.
TEST(KernelStateRegression, D2_NonFiniteMapHeaderIsVetoedAsNonfinite) {
  for (const DrivingMode mode : {DrivingMode::autonav, DrivingMode::blind_goto}) {
    testing::KernelDriver k = testing::KernelDriver::ready();
    static_cast<void>(k.command(1, GoToWaypointCmd{5.0, 0.0, 0.5, mode}));
    ASSERT_EQ(k.mode(), ModeId::stationary);
    GoodnessMap map = testing::uniform_map(255);
    map.cell_m = kNaN;
    const ActionList a = k.propose(Primitive::arc(0.0, 0.5), map);
    const Veto* v = a.find<Veto>();
    ASSERT_NE(v, nullptr) << name(mode);
    EXPECT_EQ(v->reason, VetoReason::nonfinite) << name(mode) << ": vetoed as " << name(v->reason);
    EXPECT_EQ(a.count<AdmitMotion>(), 0U);
    EXPECT_EQ(k.mode(), ModeId::stationary) << name(mode);
  }
  testing::KernelDriver k = testing::KernelDriver::ready();
  static_cast<void>(k.command(2, ArcCmd{0.0, 0.5, DrivingMode::guarded}));
  GoodnessMap map = testing::uniform_map(255);
  map.origin_x_m = kNaN;
  const ActionList a = k.propose(Primitive::arc(0.0, 0.5), map);
  ASSERT_NE(a.find<Veto>(), nullptr);
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::nonfinite);
  EXPECT_EQ(a.find<FaultRaised>(), nullptr) << "a non-finite proposal must not end the guarded arc";
  EXPECT_EQ(k.mode(), ModeId::stationary);
}

}  // namespace
}  // namespace mer::kernel
