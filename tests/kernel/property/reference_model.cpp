// The reference model: the kernel's rules, written out imperatively, one event kind at a time.
// Where a rule's source is a header comment, the comment is quoted next to the code.
#include "reference_model.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <type_traits>

#include "mer/kernel/gate.hpp"
#include "mer/kernel/guards.hpp"

namespace mer::kernel::model {

namespace {

constexpr double kPi = 3.14159265358979323846;
// types.hpp/state.hpp: a stepped arc within this of its commanded length is done.
constexpr double kStepDone_m = 1e-6;

std::uint32_t bit(FaultType f) noexcept { return std::uint32_t{1} << static_cast<unsigned>(f); }

}  // namespace

// The paper's Table 1, copied here rather than taken from faults.hpp so that a slip there (a fault
// in the wrong class, two priorities swapped) shows up as a disagreement: the lower ten are
// Motion errors ("the vehicle has already entered into an unexpected state").
bool is_motion_error(FaultType f) noexcept {
  switch (f) {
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
  }
  return true;
}

namespace {

// faults.hpp's reporting priority, most urgent first (a golden copy of kFaultPriority).
constexpr std::array<FaultType, kFaultTypeCount> kReportOrder = {
    FaultType::CSW,        FaultType::MOT,           FaultType::TILT,    FaultType::NORTH,
    FaultType::SUSPENSION, FaultType::IDD,           FaultType::IMG,     FaultType::SAPP,
    FaultType::BAD_TABLES, FaultType::DRIVE_TIMEOUT, FaultType::STOPPED, FaultType::ARB,
    FaultType::ACM,        FaultType::TOD,           FaultType::WAYPT_TIMEOUT, FaultType::POT,
    FaultType::NO_PATH,    FaultType::NO_PROGRESS,   FaultType::VISODOM, FaultType::BUSY,
};

// The fault reported when several strike in one step.
std::optional<FaultType> most_urgent(std::uint32_t bits) noexcept {
  for (const FaultType f : kReportOrder) {
    if ((bits & bit(f)) != 0U) return f;
  }
  return std::nullopt;
}

Outcome outcome_for(FaultType f) noexcept {
  return is_motion_error(f) ? Outcome::motion_error : Outcome::goal_error;
}

bool fin(double v) noexcept { return std::isfinite(v); }

// Time, written here rather than taken from guards.hpp so that a slip in the kernel's time guards
// shows up as a disagreement. types.hpp: mission time wraps every 2^32 ms and is compared modulo;
// "timed out" once the elapsed time reaches the timeout.
bool expired(TicksMs now, TicksMs start, std::uint32_t timeout) noexcept {
  const auto elapsed = static_cast<std::uint32_t>(now - start);
  return elapsed >= timeout;
}

// "Within a bound": a comparison that NaN fails.
bool within(double v, double bound) noexcept { return std::fabs(v) <= bound; }

// guards.hpp: the window [start, limit) of local solar time may cross midnight; start == limit is
// empty.
bool within_tod(SolTimeMs now, SolTimeMs start, SolTimeMs limit) noexcept {
  if (start == limit) return false;
  if (start < limit) return start <= now && now < limit;
  return now >= start || now < limit;  // crosses midnight
}

bool all_finite(const Primitive& p) noexcept {
  if (!fin(p.curvature_per_m) || !fin(p.length_m) || !fin(p.turn_rad)) return false;
  for (const double a : p.steer_rad) {
    if (!fin(a)) return false;
  }
  return true;
}

// Table 2: a mode steps between images when it assesses terrain or runs Visodom.
bool images_between_steps(DrivingMode m) noexcept {
  const ModeTraits t = traits(m);
  return t.terrain_assessment || t.visual_odometry;
}

bool is_motion_command(const CommandBody& b) noexcept {
  return std::holds_alternative<ArcCmd>(b) || std::holds_alternative<TurnInPlaceCmd>(b) ||
         std::holds_alternative<SteerCmd>(b) || std::holds_alternative<CalSteeringCmd>(b) ||
         std::holds_alternative<GoToWaypointCmd>(b) || std::holds_alternative<TurnToRockCmd>(b);
}

}  // namespace

std::string_view name(Mode m) noexcept {
  switch (m) {
    case Mode::idle: return "idle";
    case Mode::latched: return "latched";
    case Mode::stationary: return "stationary";
    case Mode::moving: return "moving";
  }
  return "?";
}

std::string_view name(Job j) noexcept {
  switch (j) {
    case Job::arc: return "ARC";
    case Job::turn_in_place: return "TURN_IN_PLACE";
    case Job::steer: return "STEER";
    case Job::cal_steering: return "CAL_STEERING";
    case Job::go_to_waypoint: return "GO_TO_WAYPOINT";
    case Job::turn_to_rock: return "TURN_TO_A_ROCK";
  }
  return "?";
}

std::string describe(const Expected& e) {
  std::ostringstream os;
  os << "next=" << name(e.next) << " stopped=" << e.stopped;
  if (e.fault) os << " fault=" << name(*e.fault);
  for (const Completion& c : e.completions) {
    os << " completion{" << c.command << ' ' << name(c.outcome);
    if (c.fault) os << ' ' << name(*c.fault);
    if (c.veto) os << ' ' << name(*c.veto);
    os << '}';
  }
  for (const Veto& v : e.vetoes) {
    os << " veto{" << name(v.reason);
    if (v.command) os << " cmd " << *v.command;
    os << '}';
  }
  if (e.admitted) {
    os << " admit{cmd " << e.admitted->command << " serial " << e.admitted->serial << " timeout "
       << e.admitted->step_timeout_ms << '}';
  }
  return os.str();
}

bool params_valid(const KernelParams& p) noexcept {
  for (const ParamDesc& d : kParamTable) {
    const double v = p.*(d.field);
    if (!std::isfinite(v) || v < d.min || v > d.max) return false;
    if (d.type == ParamType::count && std::floor(v) != v) return false;
    if (d.type == ParamType::flag && v != 0.0 && v != 1.0) return false;
  }
  return true;
}

std::optional<ReferenceModel> ReferenceModel::make(const KernelParams& p, Options o) {
  if (!params_valid(p)) return std::nullopt;
  const ParamCheck check = make_limits(p);
  if (!check.ok) return std::nullopt;
  ReferenceModel m;
  m.options = o;
  m.params = p;
  m.limits = check.limits;
  return m;
}

bool ReferenceModel::stepped_arc() const noexcept {
  return job == Job::arc && images_between_steps(driving_mode);
}

// kernel.hpp: "factor × expected duration + margin, saturated at 2^31 ms". The expected duration
// is the steering phase plus the motion at the nominal speed or turn rate; steering alone for STEER;
// four steering phases for the calibration sweep.
std::uint32_t ReferenceModel::step_timeout_for(const Primitive& p) const noexcept {
  const double steer_s = static_cast<double>(limits.steer_time_ms) / 1000.0;
  double expected_s = 0.0;
  switch (p.kind) {
    case PrimitiveKind::arc: expected_s = steer_s + std::fabs(p.length_m) / limits.nominal_speed_mps; break;
    case PrimitiveKind::turn_in_place:
      expected_s = steer_s + std::fabs(p.turn_rad) / limits.nominal_turn_rate_rad_per_s;
      break;
    case PrimitiveKind::steer: expected_s = steer_s; break;
    case PrimitiveKind::cal_steering: expected_s = 4.0 * steer_s; break;
  }
  const double ms = expected_s * limits.step_timeout_factor * 1000.0 +
                    static_cast<double>(limits.step_timeout_margin_ms);
  if (ms >= 2147483648.0 || std::isnan(ms)) return 2147483648U;
  return static_cast<std::uint32_t>(ms);
}

// ---- outputs ----------------------------------------------------------------------------------

void ReferenceModel::refuse(Expected& e, CommandId id, VetoReason r) const {
  e.vetoes.push_back(Veto{r, id});
  e.completions.push_back(Completion{id, Outcome::vetoed, std::nullopt, r});
}

// DESIGN.md: a breach stops all motors in the same cycle; a Goal error ends the command with the
// rover safe; a Motion error latches.
void ReferenceModel::end_command(Expected& e, FaultType f) {
  e.stopped = true;
  e.fault = f;
  e.completions.push_back(Completion{cmd_id, outcome_for(f), f, std::nullopt});
  if (is_motion_error(f)) {
    mode = Mode::latched;
    latched_fault = f;
  } else {
    mode = Mode::idle;
  }
}

void ReferenceModel::admit(Expected& e, Stamp at, const Primitive& p) {
  std::uint32_t timeout = step_timeout_for(p);
  if (options.directed_timeout_caps_step && !goal_job() && cmd_timeout_ms > 0U) {
    timeout = std::min(timeout, cmd_timeout_ms);
  }
  grants += 1U;
  e.admitted = Admission{cmd_id, grants, p, timeout};
  primitive = p;
  step_started_ms = at.t_ms;
  step_timeout_ms = timeout;
  start_pose = pose_known ? pose : Pose2{};
  mode = Mode::moving;
}

// gate.hpp, remaining_primitive / KRN-GAT-005: the rest of the running primitive is the primitive
// from the latest pose, an arc shortened by the straight-line distance the estimate has moved
// since admission (never below zero), direction and curvature kept; a turn in place is its own
// rest. Does zone `z` meet it, with the admission gate's disc? STEER and CAL_STEERING are not
// keep-out gated, at admission or after.
bool ReferenceModel::zone_meets_rest(const Keepout& z) const noexcept {
  if (primitive.kind != PrimitiveKind::arc && primitive.kind != PrimitiveKind::turn_in_place) return false;
  Primitive rest = primitive;
  if (rest.kind == PrimitiveKind::arc) {
    const double dx = pose.x_m - start_pose.x_m;
    const double dy = pose.y_m - start_pose.y_m;
    const double left = std::fabs(primitive.length_m) - std::sqrt(dx * dx + dy * dy);
    rest.length_m = std::copysign(left > 0.0 ? left : 0.0, primitive.length_m);
  }
  std::array<Keepout, kMaxKeepouts> one{};
  one[0] = z;
  return check_keepouts(swept_path(pose, rest), one, 1, limits) != GateResult::clear;
}

// ---- fault detectors --------------------------------------------------------------------------

std::uint32_t ReferenceModel::resource_fault_bits() const noexcept {
  std::uint32_t f = 0;
  if (!sw_enabled) f |= bit(FaultType::STOPPED);  // the software enable withdrawn: a shutdown
  if (!arb_granted) f |= bit(FaultType::ARB);
  if (!acm_ok) f |= bit(FaultType::ACM);
  if (!idd_stowed) f |= bit(FaultType::IDD);
  if (limits.drive_tables_enabled && !tables_ok) f |= bit(FaultType::BAD_TABLES);
  return f;
}

std::uint32_t ReferenceModel::timing_fault_bits(Stamp at, bool include_step) const noexcept {
  std::uint32_t f = 0;
  if (cmd_timeout_ms > 0U && expired(at.t_ms, cmd_started_ms, cmd_timeout_ms)) {
    f |= bit(FaultType::WAYPT_TIMEOUT);
  }
  // A time of day outside [0, sol) is not a time of day: the limit cannot be shown to hold.
  if (tod_limited &&
      (at.tod_ms >= kSolLengthMs || !within_tod(at.tod_ms, tod_start_ms, tod_limit_ms))) {
    f |= bit(FaultType::TOD);
  }
  if (include_step && expired(at.t_ms, step_started_ms, step_timeout_ms)) {
    f |= bit(FaultType::DRIVE_TIMEOUT);
  }
  return f;
}

std::uint32_t ReferenceModel::reactive_fault_bits(const SensorSample& x) const noexcept {
  std::uint32_t f = 0;
  if (x.contact_switch) f |= bit(FaultType::CSW);
  bool mot = x.motor_fault_bits != 0U;
  for (std::size_t i = 0; i < kMotorCount; ++i) {
    const double lim = i < kDriveMotorCount ? limits.drive_current_limit_a : limits.steer_current_limit_a;
    if (!within(x.current_a[i], lim)) mot = true;
  }
  if (mot) f |= bit(FaultType::MOT);
  const Quaternion& q = x.q_SB;
  const bool trusted = x.attitude_valid && attitude_trusted<Concrete>(q.w, q.x, q.y, q.z, limits.attitude_norm_tol);
  // "excessive or unknown tilt"
  if (!trusted || !tilt_ok<Concrete>(q.w, q.x, q.y, q.z, limits.cos_tilt_limit)) f |= bit(FaultType::TILT);
  if (limits.north_check && (!trusted || !north_ok<Concrete>(q.w, q.x, q.y, q.z, limits.sin_north_min))) {
    f |= bit(FaultType::NORTH);
  }
  if (!within(x.rocker_rad, limits.rocker_limit_rad) || !within(x.bogie_left_rad, limits.bogie_limit_rad) ||
      !within(x.bogie_right_rad, limits.bogie_limit_rad)) {
    f |= bit(FaultType::SUSPENSION);
  }
  return f;
}

// ---- envelope ---------------------------------------------------------------------------------

bool ReferenceModel::arc_envelope(double curvature, double length, DrivingMode m) const noexcept {
  const double step = images_between_steps(m) ? limits.max_image_step_m : limits.max_blind_step_m;
  return within(curvature, limits.max_curvature_per_m) && within(length, step);
}

bool ReferenceModel::primitive_envelope(const Primitive& p, DrivingMode m) const noexcept {
  switch (p.kind) {
    case PrimitiveKind::arc: return arc_envelope(p.curvature_per_m, p.length_m, m);
    case PrimitiveKind::turn_in_place: return within(p.turn_rad, limits.max_turn_rad);
    case PrimitiveKind::steer:
      for (const double a : p.steer_rad) {
        if (!within(a, limits.max_steer_rad)) return false;
      }
      return true;
    case PrimitiveKind::cal_steering: return true;
  }
  return false;
}

// ---- events -----------------------------------------------------------------------------------

Expected ReferenceModel::on(const Event& e) {
  const EventBody& b = e.body;
  if (const auto* c = std::get_if<GroundCommand>(&b)) return on_command(e.at, *c);
  if (const auto* p = std::get_if<Proposal>(&b)) return on_proposal(e.at, *p);
  if (const auto* x = std::get_if<SensorSample>(&b)) return on_sample(e.at, *x);
  if (const auto* r = std::get_if<ResourceChange>(&b)) return on_resource(e.at, *r);
  if (const auto* s = std::get_if<SubsystemReport>(&b)) return on_report(e.at, *s);
  return on_tick(e.at);
}

// A mobility command while none runs: its own numbers first (non-finite, then the envelope), then
// the checks common to all (TOD limit in range, software enable, pose, resources and timing), then
// the footprint against the keep-outs; then it moves at once (directed) or waits stationary
// (stepped arcs, goal commands) for a proposal.
Expected ReferenceModel::start_motion(Stamp at, const GroundCommand& c) {
  Expected e;
  const CommandBody& b = c.body;
  Job new_job = Job::arc;
  DrivingMode new_mode = DrivingMode::directed;
  bool needs_pose = true;
  bool waits = false;  // goes Stationary instead of moving
  Primitive p{};
  double curvature = 0.0;
  double length = 0.0;
  double wedge_min = 0.0;  // TURN_TO_A_ROCK
  double wedge_max = 0.0;

  if (const auto* a = std::get_if<ArcCmd>(&b)) {
    if (!fin(a->curvature_per_m) || !fin(a->length_m)) {
      refuse(e, c.id, VetoReason::nonfinite);
      e.next = mode;
      return e;
    }
    const bool stepped = images_between_steps(a->mode);
    // ArcCmd::mode is "one without path selection"; a stepped arc is driven in image-sized steps
    // so only its curvature is bounded here.
    bool ok = !traits(a->mode).path_selection;
    if (ok) {
      ok = stepped ? std::fabs(a->curvature_per_m) <= limits.max_curvature_per_m
                   : arc_envelope(a->curvature_per_m, a->length_m, a->mode);
    }
    if (!ok) {
      refuse(e, c.id, VetoReason::envelope);
      e.next = mode;
      return e;
    }
    new_job = Job::arc;
    new_mode = a->mode;
    curvature = a->curvature_per_m;
    length = a->length_m;
    waits = stepped;
    p = Primitive::arc(a->curvature_per_m, a->length_m);
  } else if (const auto* t = std::get_if<TurnInPlaceCmd>(&b)) {
    if (!fin(t->turn_rad)) {
      refuse(e, c.id, VetoReason::nonfinite);
      e.next = mode;
      return e;
    }
    if (!within(t->turn_rad, limits.max_turn_rad)) {
      refuse(e, c.id, VetoReason::envelope);
      e.next = mode;
      return e;
    }
    new_job = Job::turn_in_place;
    p = Primitive::turn(t->turn_rad);
  } else if (const auto* s = std::get_if<SteerCmd>(&b)) {
    p = Primitive::steer(s->angles_rad);
    if (!all_finite(p)) {
      refuse(e, c.id, VetoReason::nonfinite);
      e.next = mode;
      return e;
    }
    if (!primitive_envelope(p, DrivingMode::directed)) {
      refuse(e, c.id, VetoReason::envelope);
      e.next = mode;
      return e;
    }
    new_job = Job::steer;
    needs_pose = false;  // the centre does not move
  } else if (std::holds_alternative<CalSteeringCmd>(b)) {
    new_job = Job::cal_steering;
    needs_pose = false;
    p = Primitive::cal_steering();
  } else if (const auto* g = std::get_if<GoToWaypointCmd>(&b)) {
    if (!fin(g->x_m) || !fin(g->y_m) || !fin(g->tolerance_m)) {
      refuse(e, c.id, VetoReason::nonfinite);
      e.next = mode;
      return e;
    }
    // GoToWaypointCmd::mode is "one with path selection"; the tolerance is a distance.
    if (!traits(g->mode).path_selection || !(g->tolerance_m >= 0.0)) {
      refuse(e, c.id, VetoReason::envelope);
      e.next = mode;
      return e;
    }
    new_job = Job::go_to_waypoint;
    new_mode = g->mode;
    waits = true;
  } else if (const auto* r = std::get_if<TurnToRockCmd>(&b)) {
    if (!fin(r->wedge_min_rad) || !fin(r->wedge_max_rad)) {
      refuse(e, c.id, VetoReason::nonfinite);
      e.next = mode;
      return e;
    }
    if (!(r->wedge_min_rad <= r->wedge_max_rad) || !(std::fabs(r->wedge_min_rad) <= kPi) ||
        !(std::fabs(r->wedge_max_rad) <= kPi)) {
      refuse(e, c.id, VetoReason::envelope);
      e.next = mode;
      return e;
    }
    new_job = Job::turn_to_rock;
    new_mode = DrivingMode::autonav;  // it finds its rock in the terrain-assessment maps
    wedge_min = r->wedge_min_rad;
    wedge_max = r->wedge_max_rad;
    waits = true;
  }

  // Common checks, fixed order.
  if (c.tod_limited && c.tod_limit_ms >= kSolLengthMs) {
    refuse(e, c.id, VetoReason::envelope);
    e.next = mode;
    return e;
  }
  if (!sw_enabled) {
    refuse(e, c.id, VetoReason::sw_disabled);
    e.next = mode;
    return e;
  }
  if (needs_pose && !pose_known) {
    refuse(e, c.id, VetoReason::pose_unknown);
    e.next = mode;
    return e;
  }
  // The command is now the active one (for its completion), whatever happens next.
  cmd_id = c.id;
  job = new_job;
  driving_mode = new_mode;
  arc_curvature_per_m = curvature;
  arc_remaining_m = length;
  cmd_started_ms = at.t_ms;
  cmd_timeout_ms = c.timeout_ms;
  tod_limited = c.tod_limited;
  tod_start_ms = at.tod_ms;
  tod_limit_ms = c.tod_limit_ms;
  visodom_failures = 0;
  wedge_min_rad = wedge_min;
  wedge_max_rad = wedge_max;
  turned_rad = 0.0;
  if (const auto f = most_urgent(resource_fault_bits() | timing_fault_bits(at, false))) {
    end_command(e, *f);  // Idle → Idle (goal) or Latched (motion)
    e.next = mode;
    return e;
  }
  if (waits) {
    mode = Mode::stationary;
    e.next = mode;
    return e;
  }
  if (p.kind == PrimitiveKind::arc || p.kind == PrimitiveKind::turn_in_place) {
    if (check_keepouts(swept_path(pose, p), keepouts, keepout_count, limits) != GateResult::clear) {
      refuse(e, c.id, VetoReason::keepout);
      e.next = mode;
      return e;
    }
  }
  admit(e, at, p);
  e.next = mode;
  return e;
}

Expected ReferenceModel::on_command(Stamp at, const GroundCommand& c) {
  const CommandBody& b = c.body;
  // Keep-out zones may be edited in every mode. A valid zone uplinked while a primitive runs
  // that meets the rest of it ends the command with NO_PATH, the motors stopped (a Motion error
  // due in the same step outranks it); the zone is then stored, or refused when the table is
  // full (KRN-GAT-005).
  if (const auto* k = std::get_if<KeepoutAddCmd>(&b)) {
    Expected e;
    const Keepout& z = k->zone;
    const bool valid = fin(z.x_m) && fin(z.y_m) && fin(z.radius_m) && z.radius_m > 0.0 && z.radius_m <= 1000.0;
    if (valid && mode == Mode::moving && zone_meets_rest(z)) {
      const std::uint32_t due = resource_fault_bits() | timing_fault_bits(at, true);
      end_command(e, *most_urgent(due | bit(FaultType::NO_PATH)));
    }
    if (!fin(z.x_m) || !fin(z.y_m) || !fin(z.radius_m)) {
      refuse(e, c.id, VetoReason::nonfinite);
    } else if (!(z.radius_m > 0.0 && z.radius_m <= 1000.0)) {
      refuse(e, c.id, VetoReason::envelope);
    } else if (keepout_count >= kMaxKeepouts) {
      refuse(e, c.id, VetoReason::capacity);
    } else {
      keepouts[keepout_count] = z;
      keepout_count += 1;
      e.completions.push_back(Completion{c.id, Outcome::success, std::nullopt, std::nullopt});
    }
    e.next = mode;
    return e;
  }
  if (std::holds_alternative<KeepoutClearCmd>(b)) {
    Expected e;
    keepouts = {};
    keepout_count = 0;
    e.completions.push_back(Completion{c.id, Outcome::success, std::nullopt, std::nullopt});
    e.next = mode;
    return e;
  }

  if (active()) {
    Expected e;
    if (std::holds_alternative<StopDrivingCmd>(b)) {
      // STOP_DRIVING always preempts: the running command ends STOPPED, the stop succeeds.
      end_command(e, FaultType::STOPPED);
      e.completions.push_back(Completion{c.id, Outcome::success, std::nullopt, std::nullopt});
    } else {
      // One command at a time: anything else is a sequencing error.
      e.fault = FaultType::BUSY;
      e.completions.push_back(Completion{c.id, Outcome::goal_error, FaultType::BUSY, std::nullopt});
    }
    e.next = mode;
    return e;
  }

  // Idle or Latched.
  if (is_motion_command(b)) {
    if (mode == Mode::latched) {
      Expected e;
      refuse(e, c.id, VetoReason::motion_latched);
      e.next = mode;
      return e;
    }
    return start_motion(at, c);
  }
  Expected e;
  if (std::holds_alternative<StopDrivingCmd>(b)) {
    e.stopped = true;
    e.completions.push_back(Completion{c.id, Outcome::success, std::nullopt, std::nullopt});
  } else if (std::holds_alternative<ClearMotionErrorCmd>(b)) {
    mode = Mode::idle;
    e.completions.push_back(Completion{c.id, Outcome::success, std::nullopt, std::nullopt});
  } else if (const auto* sp = std::get_if<SetParamsCmd>(&b)) {
    if (!params_valid(sp->params)) {
      refuse(e, c.id, VetoReason::envelope);
    } else {
      params = sp->params;
      limits = make_limits(params).limits;
      e.completions.push_back(Completion{c.id, Outcome::success, std::nullopt, std::nullopt});
    }
  }
  e.next = mode;
  return e;
}

// A proposal only means something to a Stationary command. Resources and timing first (the
// command may already be over), then the proposal: finite (the map header too), part of the command, in the envelope,
// placed by a known pose, clear of the keep-outs and, with terrain assessment, of the map's bad
// and (when required) unknown cells. A guarded directed arc that fails the map check ends NO_PATH:
// the rover vetoes the ground's own arc.
Expected ReferenceModel::on_proposal(Stamp at, const Proposal& pr) {
  Expected e;
  if (mode != Mode::stationary) {
    e.vetoes.push_back(Veto{VetoReason::not_awaiting, std::nullopt});
    e.next = mode;
    return e;
  }
  if (const auto f = most_urgent(resource_fault_bits() | timing_fault_bits(at, false))) {
    end_command(e, *f);
    e.next = mode;
    return e;
  }
  const auto veto = [&e, this](VetoReason r) {
    e.vetoes.push_back(Veto{r, std::nullopt});
    e.next = mode;
    return e;
  };
  const Primitive& p = pr.primitive;
  // faults.hpp, VetoReason::nonfinite: "NaN or infinity in the primitive, the command or the map
  // header" — the header's numbers count in every mode, even one that does not read the map.
  if (!all_finite(p) || !fin(pr.map.origin_x_m) || !fin(pr.map.origin_y_m) || !fin(pr.map.cell_m)) {
    return veto(VetoReason::nonfinite);
  }
  bool part_of_command = false;
  switch (job) {
    case Job::go_to_waypoint:
      part_of_command = p.kind == PrimitiveKind::arc || p.kind == PrimitiveKind::turn_in_place;
      break;
    case Job::turn_to_rock:
      // TURN_TO_A_ROCK: its turns, summed from the start heading, stay inside the yaw wedge.
      part_of_command = p.kind == PrimitiveKind::turn_in_place &&
                        turned_rad + p.turn_rad >= wedge_min_rad &&
                        turned_rad + p.turn_rad <= wedge_max_rad;
      break;
    case Job::arc:
      // One step of the commanded arc: its curvature, its direction, no further than what is left.
      part_of_command = p.kind == PrimitiveKind::arc && p.curvature_per_m == arc_curvature_per_m &&
                        ((p.length_m > 0.0) == (arc_remaining_m > 0.0)) &&
                        std::fabs(p.length_m) <= std::fabs(arc_remaining_m) + kStepDone_m;
      break;
    case Job::turn_in_place:
    case Job::steer:
    case Job::cal_steering: part_of_command = false; break;
  }
  if (!part_of_command) return veto(VetoReason::mismatch);
  if (!primitive_envelope(p, driving_mode)) return veto(VetoReason::envelope);
  if (!pose_known) return veto(VetoReason::pose_unknown);
  const SweptPath path = swept_path(pose, p);
  if (check_keepouts(path, keepouts, keepout_count, limits) != GateResult::clear) {
    return veto(VetoReason::keepout);
  }
  if (traits(driving_mode).terrain_assessment) {
    std::optional<VetoReason> why;
    switch (check_goodness(path, pr.map, limits.unknown_vetoes, limits)) {
      case GateResult::clear: break;
      case GateResult::goodness: why = VetoReason::goodness; break;
      case GateResult::unknown_terrain: why = VetoReason::unknown_terrain; break;
      case GateResult::bad_map: why = VetoReason::bad_map; break;
      case GateResult::keepout: why = VetoReason::keepout; break;
    }
    if (why) {
      e.vetoes.push_back(Veto{*why, std::nullopt});
      if (job == Job::arc) end_command(e, FaultType::NO_PATH);
      e.next = mode;
      return e;
    }
  }
  if (job == Job::turn_to_rock) turned_rad += p.turn_rad;
  admit(e, at, p);
  e.next = mode;
  return e;
}

// The 8 Hz sample: a finite, valid pose is always kept; while a command runs the reactive limits
// and the timing are checked (the step timeout only while moving).
Expected ReferenceModel::on_sample(Stamp at, const SensorSample& x) {
  Expected e;
  if (x.pose_valid && fin(x.pose.x_m) && fin(x.pose.y_m) && fin(x.pose.heading_rad)) {
    pose = x.pose;
    pose_known = true;
  }
  if (active()) {
    if (const auto f = most_urgent(reactive_fault_bits(x) | timing_fault_bits(at, mode == Mode::moving))) {
      end_command(e, *f);
    }
  }
  e.next = mode;
  return e;
}

Expected ReferenceModel::on_resource(Stamp at, const ResourceChange& r) {
  Expected e;
  switch (r.resource) {
    case Resource::arb_granted: arb_granted = r.value; break;
    case Resource::acm_ok_to_drive: acm_ok = r.value; break;
    case Resource::sw_enabled: sw_enabled = r.value; break;
    case Resource::idd_stowed: idd_stowed = r.value; break;
  }
  if (active()) {
    if (const auto f = most_urgent(resource_fault_bits() | timing_fault_bits(at, mode == Mode::moving))) {
      end_command(e, *f);
    }
  }
  e.next = mode;
  return e;
}

Expected ReferenceModel::on_report(Stamp at, const SubsystemReport& r) {
  Expected e;
  if (r.report == Report::tables_bad) tables_ok = false;
  if (r.report == Report::tables_ok) tables_ok = true;
  if (!active()) {
    e.next = mode;
    return e;
  }
  std::uint32_t f = 0;
  switch (r.report) {
    case Report::img_error: f |= bit(FaultType::IMG); break;
    case Report::sapp_error: f |= bit(FaultType::SAPP); break;
    case Report::nav_no_path: f |= bit(FaultType::NO_PATH); break;
    case Report::no_progress: f |= bit(FaultType::NO_PROGRESS); break;
    case Report::visodom_failed:
      visodom_failures += 1U;  // "too many Visodom steps failed to converge": more than allowed
      if (visodom_failures > limits.max_visodom_failures) f |= bit(FaultType::VISODOM);
      break;
    case Report::pot_bad:
      if (job == Job::cal_steering) f |= bit(FaultType::POT);  // "CAL_STEERING using a bad pot"
      break;
    case Report::primitive_done:
    case Report::goal_reached:
    case Report::tables_bad:
    case Report::tables_ok: break;
  }
  f |= resource_fault_bits() | timing_fault_bits(at, mode == Mode::moving);
  if (const auto first = most_urgent(f)) {
    end_command(e, *first);
    e.next = mode;
    return e;
  }
  if (mode == Mode::stationary) {
    // Goal commands end when the platform says the objective is met.
    if (r.report == Report::goal_reached && goal_job()) {
      e.completions.push_back(Completion{cmd_id, Outcome::success, std::nullopt, std::nullopt});
      mode = Mode::idle;
    }
  } else if (r.report == Report::primitive_done) {
    // The primitive ended nominally.
    if (goal_job()) {
      mode = Mode::stationary;
    } else if (stepped_arc()) {
      arc_remaining_m -= primitive.length_m;
      if (std::fabs(arc_remaining_m) > kStepDone_m) {
        mode = Mode::stationary;
      } else {
        e.completions.push_back(Completion{cmd_id, Outcome::success, std::nullopt, std::nullopt});
        mode = Mode::idle;
      }
    } else {
      e.completions.push_back(Completion{cmd_id, Outcome::success, std::nullopt, std::nullopt});
      mode = Mode::idle;
    }
  }
  e.next = mode;
  return e;
}

Expected ReferenceModel::on_tick(Stamp at) {
  Expected e;
  if (active()) {
    if (const auto f = most_urgent(timing_fault_bits(at, mode == Mode::moving))) end_command(e, *f);
  }
  e.next = mode;
  return e;
}

}  // namespace mer::kernel::model
