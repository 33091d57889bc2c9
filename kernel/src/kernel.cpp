// The safety kernel's transition function. See kernel.hpp for the contract and specs/ for the
// numbered requirements each rule below implements.
#include "mer/kernel/kernel.hpp"

#include <cmath>
#include <cstddef>
#include <numbers>
#include <utility>

#include "mer/kernel/detail/mutant.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/kernel/guards.hpp"

namespace mer::kernel {

namespace {

// Calls f(alternative) for the active alternative of v. Every alternative is instantiated, so a
// missing overload of f is a compile error (the "every pair is handled" guarantee), and the
// call goes through std::get_if — no std::visit, so nothing here can throw or abort.
template <class R, class F, class V, std::size_t... Is>
R visit_each_impl(const F& f, const V& v, std::index_sequence<Is...> /*unused*/) noexcept {
  R result{};
  static_cast<void>(((v.index() == Is ? (result = f(*std::get_if<Is>(&v)), true) : false) || ...));
  return result;
}

template <class R, class F, class V>
R visit_each(F&& f, const V& v) noexcept {
  return visit_each_impl<R>(std::forward<F>(f), v,
                            std::make_index_sequence<std::variant_size_v<V>>{});
}

bool finite_pose(const Pose2& p) noexcept {
  return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.heading_rad);
}

bool finite_primitive(const Primitive& p) noexcept {
  bool ok = std::isfinite(p.curvature_per_m) && std::isfinite(p.length_m) &&
            std::isfinite(p.turn_rad);
  for (const double a : p.steer_rad) ok = ok && std::isfinite(a);
  return ok;
}

constexpr double kStepTolerance_m = 1e-6;  // a stepped arc within this of its end is done
constexpr double kPi = std::numbers::pi;

}  // namespace

std::uint32_t step_timeout_ms(const Primitive& p, const Limits& limits) noexcept {
  const double steer_s = static_cast<double>(limits.steer_time_ms) / 1000.0;
  double expected_s = steer_s;
  switch (p.kind) {
    case PrimitiveKind::arc: expected_s += std::fabs(p.length_m) / limits.nominal_speed_mps; break;
    case PrimitiveKind::turn_in_place:
      expected_s += std::fabs(p.turn_rad) / limits.nominal_turn_rate_rad_per_s;
      break;
    case PrimitiveKind::steer: break;
    case PrimitiveKind::cal_steering: expected_s = 4.0 * steer_s; break;
  }
  const double ms = expected_s * limits.step_timeout_factor * 1000.0 +
                    static_cast<double>(limits.step_timeout_margin_ms);
  constexpr double kCap = 2147483648.0;  // 2^31 ms: keeps the modular comparison meaningful
  if (!(ms < kCap)) return static_cast<std::uint32_t>(kCap);
  return static_cast<std::uint32_t>(ms);
}

std::optional<KernelState> initial_state(const KernelParams& params) noexcept {
  const ParamCheck check = make_limits(params);
  if (!check.ok) return std::nullopt;
  KernelState s;
  s.mode = Idle{};
  s.limits = check.limits;
  return s;
}

namespace detail {

// One step's worth of work: `s` is the next state being built, `out` the actions.
struct Transitions {
  KernelState& s;
  ActionList& out;
  Stamp at;

  // ---- outputs ------------------------------------------------------------------------------

  void complete(CommandId id, Outcome outcome, std::optional<FaultType> fault = std::nullopt,
                std::optional<VetoReason> veto = std::nullopt) noexcept {
    out.push(Completion{id, outcome, fault, veto});
  }

  Mode refuse(const Mode& current, CommandId id, VetoReason reason) noexcept {
    out.push(Veto{reason, id});
    complete(id, Outcome::vetoed, std::nullopt, reason);
    return current;
  }

  // Ends the active command with `f`: motors stop in this very step, the command gets its one
  // completion, and a Motion error latches.
  Mode end_with(const ActiveCommand& cmd, FaultType f) noexcept {
#if MER_MUTANT(6)  // mutant 6 "stops a cycle late": the reactive faults end without the stop
    if (f != FaultType::TILT && f != FaultType::SUSPENSION && f != FaultType::MOT) out.push(StopAllMotors{});
#else
    out.push(StopAllMotors{});
#endif
#if MER_MUTANT(18)  // mutant 18: NORTH typed as a Goal error (raised, completed and not latched)
    const FaultClass cls = f == FaultType::NORTH ? FaultClass::goal : class_of(f);
#else
    const FaultClass cls = class_of(f);
#endif
    out.push(FaultRaised{f, cls});
    complete(cmd.id, cls == FaultClass::motion ? Outcome::motion_error : Outcome::goal_error, f);
    if (cls == FaultClass::motion && !MER_MUTANT(2)) return Latched{f};  // 2: no latch
    return Idle{};
  }

  Mode end_if(const Mode& current, const ActiveCommand& cmd, const FaultSet& faults) noexcept {
    if (faults.empty()) return current;
#if MER_MUTANT(4)  // mutant 4: TILT and MOT swapped in the priority
    if (faults.contains(FaultType::TILT) && faults.contains(FaultType::MOT)) {
      return end_with(cmd, FaultType::TILT);
    }
#endif
    return end_with(cmd, faults.first());
  }

  Mode admit(ActiveCommand cmd, const Primitive& p) noexcept {
    const std::uint32_t timeout = step_timeout_ms(p, s.limits);
    s.grants += 1U;
    out.push(AdmitMotion{MotionGrant{cmd.id, s.grants, p, timeout}});
    return Moving{cmd, p, at.t_ms, timeout, s.pose.value_or(Pose2{})};
  }

  // ---- predicates ---------------------------------------------------------------------------

  // Conditions under which no mobility command may run: checked at its start, on every proposal,
  // sample, resource change, report and tick while it runs (not on a BUSY ground command or a
  // proposal refused while Moving, which change nothing; the next 8 Hz event checks).
  FaultSet resource_faults() const noexcept {
    FaultSet f;
    const Resources& r = s.resources;
    if (!r.sw_enabled) f.add(FaultType::STOPPED);  // software enable withdrawn: a shutdown
    if (!r.arb_granted && !MER_MUTANT(11)) f.add(FaultType::ARB);  // 11: ARB ignored
    if (!r.acm_ok_to_drive) f.add(FaultType::ACM);
    if (!r.idd_stowed) f.add(FaultType::IDD);
    if (s.limits.drive_tables_enabled && !r.tables_ok) f.add(FaultType::BAD_TABLES);
    return f;
  }

  FaultSet timing_faults(const ActiveCommand& cmd, const Moving* moving) const noexcept {
    FaultSet f;
    if (cmd.timeout_ms > 0U && timed_out<Concrete>(at.t_ms, cmd.started_ms, cmd.timeout_ms)) {
      f.add(FaultType::WAYPT_TIMEOUT);
    }
    if (cmd.tod_limited && (at.tod_ms >= kSolLengthMs ||
                            !tod_in_window<Concrete>(at.tod_ms, cmd.tod_start_ms,
                                                     cmd.tod_limit_ms))) {
      f.add(FaultType::TOD);
    }
    if (moving != nullptr &&
        timed_out<Concrete>(at.t_ms, moving->step_started_ms, moving->step_timeout_ms)) {
      f.add(FaultType::DRIVE_TIMEOUT);
    }
    return f;
  }

  FaultSet reactive_faults(const SensorSample& x) const noexcept {
    const Limits& l = s.limits;
    FaultSet f;
    if (x.contact_switch) f.add(FaultType::CSW);
    bool motors_ok = x.motor_fault_bits == 0U;
    for (std::size_t i = 0; i < kMotorCount; ++i) {  // each motor against its own limit
      // Mutant 21 holds the steering motors to the drive motors' limit.
      const bool drive = i < kDriveMotorCount || MER_MUTANT(21);
      const double limit = drive ? l.drive_current_limit_a : l.steer_current_limit_a;
      motors_ok = motors_ok && current_ok<Concrete>(x.current_a[i], limit);
    }
    if (!motors_ok) f.add(FaultType::MOT);
    const Quaternion& q = x.q_SB;
    const bool trusted =
        x.attitude_valid && attitude_trusted<Concrete>(q.w, q.x, q.y, q.z, l.attitude_norm_tol);
    if (!trusted || !tilt_ok<Concrete>(q.w, q.x, q.y, q.z, l.cos_tilt_limit)) {
      f.add(FaultType::TILT);
    }
    if (l.north_check && (!trusted || !north_ok<Concrete>(q.w, q.x, q.y, q.z, l.sin_north_min))) {
      f.add(FaultType::NORTH);
    }
    if (!suspension_ok<Concrete>(x.rocker_rad, x.bogie_left_rad, x.bogie_right_rad,
                                 l.rocker_limit_rad, l.bogie_limit_rad)) {
      f.add(FaultType::SUSPENSION);
    }
    return f;
  }

  double step_limit(DrivingMode mode) const noexcept {
    return steps_between_images(mode) ? s.limits.max_image_step_m : s.limits.max_blind_step_m;
  }

  // Envelope of one primitive: curvature within the minimum turn radius, length within the
  // mode's step limit, turn and steering angles bounded. NaN fails every comparison here.
  bool in_envelope(const Primitive& p, DrivingMode mode) const noexcept {
    const Limits& l = s.limits;
    switch (p.kind) {
      case PrimitiveKind::arc:
        return arc_in_envelope<Concrete>(p.curvature_per_m, p.length_m, l.max_curvature_per_m,
                                         step_limit(mode));
      case PrimitiveKind::turn_in_place: return turn_in_envelope<Concrete>(p.turn_rad, l.max_turn_rad);
      case PrimitiveKind::steer: {
        bool ok = true;
        for (const double a : p.steer_rad) ok = ok && turn_in_envelope<Concrete>(a, l.max_steer_rad);
        return ok;
      }
      case PrimitiveKind::cal_steering: return true;
    }
    return false;
  }

  // Keep-out gate for a primitive from the current pose. Precondition: pose known.
  bool enters_keepout(const Primitive& p) const noexcept {
    if (!s.pose) return true;  // unknown pose: treat as entering (the callers never get here)
    const SweptPath path = swept_path(*s.pose, p);
    return check_keepouts(path, s.keepouts, s.keepout_count, s.limits) != GateResult::clear;
  }

  // KRN-GAT-005: does zone `z` meet the rest of the running primitive, swept from the latest
  // pose with the admission gate's disc? Arcs and turns only, as at admission: STEER and
  // CAL_STEERING keep the footprint where it is and are not keep-out gated.
  bool zone_meets_rest(const Moving& m, const Keepout& z) const noexcept {
    const PrimitiveKind k = m.primitive.kind;
    if (k != PrimitiveKind::arc && k != PrimitiveKind::turn_in_place) return false;
    const Pose2 now = s.pose.value_or(m.start_pose);
    const Primitive rest = remaining_primitive(m.primitive, m.start_pose, now);
    // Mutant 16 sweeps the (shortened) rest from the admission pose instead of the latest one.
    return keepout_reached(swept_path(MER_MUTANT(16) ? m.start_pose : now, rest), z, s.limits);
  }

  // ---- starting a mobility command from Idle ------------------------------------------------

  ActiveCommand activate(const GroundCommand& c, CommandKind kind, DrivingMode mode) const noexcept {
    ActiveCommand cmd;
    cmd.id = c.id;
    cmd.kind = kind;
    cmd.mode = mode;
    cmd.started_ms = at.t_ms;
    cmd.timeout_ms = c.timeout_ms;
    cmd.tod_limited = c.tod_limited;
    cmd.tod_start_ms = at.tod_ms;
    cmd.tod_limit_ms = c.tod_limit_ms;
    return cmd;
  }

  // Checks common to every mobility command, in their fixed order. Returns the mode to go to
  // when the command cannot start, or nothing when it may.
  std::optional<Mode> start_blockers(const Mode& current, const GroundCommand& c,
                                     const ActiveCommand& cmd, bool needs_pose) noexcept {
    if (c.tod_limited && c.tod_limit_ms >= kSolLengthMs) {
      return refuse(current, c.id, VetoReason::envelope);
    }
    if (!s.resources.sw_enabled) return refuse(current, c.id, VetoReason::sw_disabled);
    if (needs_pose && !s.pose.has_value()) return refuse(current, c.id, VetoReason::pose_unknown);
    FaultSet f = resource_faults();
    f = merge(f, timing_faults(cmd, nullptr));
    if (!f.empty()) return end_with(cmd, f.first());
    return std::nullopt;
  }

  static FaultSet merge(FaultSet a, const FaultSet& b) noexcept {
    for (const FaultType t : kFaultPriority) {
      if (b.contains(t)) a.add(t);
    }
    return a;
  }

  Mode start(const Mode& current, const GroundCommand& c, const ArcCmd& a) noexcept {
    if (!std::isfinite(a.curvature_per_m) || !std::isfinite(a.length_m)) {
      return refuse(current, c.id, VetoReason::nonfinite);
    }
    const bool stepped = steps_between_images(a.mode);
    const Primitive p = Primitive::arc(a.curvature_per_m, a.length_m);
    // A stepped arc is driven in steps ≤ max_image_step_m; its total only has to be finite.
    const bool envelope_ok =
        !traits(a.mode).path_selection &&
        (stepped ? std::fabs(a.curvature_per_m) <= s.limits.max_curvature_per_m
                 : in_envelope(p, a.mode));
    if (!envelope_ok) return refuse(current, c.id, VetoReason::envelope);
    ActiveCommand cmd = activate(c, CommandKind::arc, a.mode);
    cmd.curvature_per_m = a.curvature_per_m;
    cmd.remaining_m = a.length_m;
    if (const auto blocked = start_blockers(current, c, cmd, true)) return *blocked;
    if (stepped) return Stationary{cmd};
    if (enters_keepout(p)) return refuse(current, c.id, VetoReason::keepout);
    return admit(cmd, p);
  }

  Mode start(const Mode& current, const GroundCommand& c, const TurnInPlaceCmd& t) noexcept {
    if (!std::isfinite(t.turn_rad)) return refuse(current, c.id, VetoReason::nonfinite);
    const Primitive p = Primitive::turn(t.turn_rad);
    if (!in_envelope(p, DrivingMode::directed)) return refuse(current, c.id, VetoReason::envelope);
    const ActiveCommand cmd = activate(c, CommandKind::turn_in_place, DrivingMode::directed);
    if (const auto blocked = start_blockers(current, c, cmd, true)) return *blocked;
    if (enters_keepout(p)) return refuse(current, c.id, VetoReason::keepout);
    return admit(cmd, p);
  }

  Mode start(const Mode& current, const GroundCommand& c, const SteerCmd& st) noexcept {
    const Primitive p = Primitive::steer(st.angles_rad);
    if (!finite_primitive(p)) return refuse(current, c.id, VetoReason::nonfinite);
    if (!in_envelope(p, DrivingMode::directed)) return refuse(current, c.id, VetoReason::envelope);
    const ActiveCommand cmd = activate(c, CommandKind::steer, DrivingMode::directed);
    if (const auto blocked = start_blockers(current, c, cmd, false)) return *blocked;
    return admit(cmd, p);
  }

  Mode start(const Mode& current, const GroundCommand& c, const CalSteeringCmd& /*cal*/) noexcept {
    const ActiveCommand cmd = activate(c, CommandKind::cal_steering, DrivingMode::directed);
    if (const auto blocked = start_blockers(current, c, cmd, false)) return *blocked;
    return admit(cmd, Primitive::cal_steering());
  }

  Mode start(const Mode& current, const GroundCommand& c, const GoToWaypointCmd& g) noexcept {
    if (!std::isfinite(g.x_m) || !std::isfinite(g.y_m) || !std::isfinite(g.tolerance_m)) {
      return refuse(current, c.id, VetoReason::nonfinite);
    }
    if (!traits(g.mode).path_selection || !(g.tolerance_m >= 0.0)) {
      return refuse(current, c.id, VetoReason::envelope);
    }
    const ActiveCommand cmd = activate(c, CommandKind::go_to_waypoint, g.mode);
    if (const auto blocked = start_blockers(current, c, cmd, true)) return *blocked;
    return Stationary{cmd};
  }

  Mode start(const Mode& current, const GroundCommand& c, const TurnToRockCmd& t) noexcept {
    if (!std::isfinite(t.wedge_min_rad) || !std::isfinite(t.wedge_max_rad)) {
      return refuse(current, c.id, VetoReason::nonfinite);
    }
    if (!(t.wedge_min_rad <= t.wedge_max_rad) || !(std::fabs(t.wedge_min_rad) <= kPi) ||
        !(std::fabs(t.wedge_max_rad) <= kPi)) {
      return refuse(current, c.id, VetoReason::envelope);
    }
    // TURN_TO_A_ROCK uses the terrain-assessment maps to find its rock: autonav traits.
    ActiveCommand cmd = activate(c, CommandKind::turn_to_rock, DrivingMode::autonav);
    cmd.wedge_min_rad = t.wedge_min_rad;
    cmd.wedge_max_rad = t.wedge_max_rad;
    if (const auto blocked = start_blockers(current, c, cmd, true)) return *blocked;
    return Stationary{cmd};
  }

  // ---- commands that are not motion ---------------------------------------------------------

  // A zone uplinked while a primitive runs (`moving`) that meets the rest of it stops the
  // motors in this step and ends the command with NO_PATH — a Goal error: the rover is safe, the
  // commanded path no longer is (kernel/README.md "Decisions"); a Motion error due in the same
  // step outranks it. The zone is then stored as usual — or refused when the table is full,
  // which never lets the primitive run on into it (KRN-GAT-005, KRN-GAT-006).
  Mode keepout_add(const Mode& current, const GroundCommand& c, const Keepout& z,
                   const Moving* moving) noexcept {
    if (!std::isfinite(z.x_m) || !std::isfinite(z.y_m) || !std::isfinite(z.radius_m)) {
      return refuse(current, c.id, VetoReason::nonfinite);
    }
    if (!(z.radius_m > 0.0) || !(z.radius_m <= 1000.0)) {
      return refuse(current, c.id, VetoReason::envelope);
    }
    Mode next = current;
    // Mutant 15 skips the check of the running primitive.
    if (moving != nullptr && !MER_MUTANT(15) && zone_meets_rest(*moving, z)) {
      FaultSet f = merge(resource_faults(), timing_faults(moving->cmd, moving));
      f.add(FaultType::NO_PATH);
      next = end_with(moving->cmd, f.first());
    }
    if (s.keepout_count >= kMaxKeepouts) return refuse(next, c.id, VetoReason::capacity);
    s.keepouts[s.keepout_count] = z;
    s.keepout_count = static_cast<std::uint8_t>(s.keepout_count + 1U);
    complete(c.id, Outcome::success);
    return next;
  }

  Mode keepout_clear(const Mode& current, const GroundCommand& c) noexcept {
    s.keepouts = {};
    s.keepout_count = 0;
    complete(c.id, Outcome::success);
    return current;
  }

  Mode busy(const Mode& current, const GroundCommand& c) noexcept {
    out.push(FaultRaised{FaultType::BUSY, FaultClass::goal});
    complete(c.id, Outcome::goal_error, FaultType::BUSY);
    return current;
  }

  // ---- a ground command while no mobility command runs (Idle or Latched) --------------------

  struct StillCommand {
    Transitions& t;
    const Mode& current;
    const GroundCommand& c;
    bool latched;

    Mode latched_refusal() const noexcept {
      return t.refuse(current, c.id, VetoReason::motion_latched);
    }
    Mode operator()(const ArcCmd& a) const noexcept {
      return latched ? latched_refusal() : t.start(current, c, a);
    }
    Mode operator()(const TurnInPlaceCmd& x) const noexcept {
      return latched ? latched_refusal() : t.start(current, c, x);
    }
    Mode operator()(const SteerCmd& x) const noexcept {
      return latched ? latched_refusal() : t.start(current, c, x);
    }
    Mode operator()(const CalSteeringCmd& x) const noexcept {
      return latched ? latched_refusal() : t.start(current, c, x);
    }
    Mode operator()(const GoToWaypointCmd& x) const noexcept {
      return latched ? latched_refusal() : t.start(current, c, x);
    }
    Mode operator()(const TurnToRockCmd& x) const noexcept {
      return latched ? latched_refusal() : t.start(current, c, x);
    }
    Mode operator()(const StopDrivingCmd& /*x*/) const noexcept {
      t.out.push(StopAllMotors{});
      t.complete(c.id, Outcome::success);
      return current;
    }
    Mode operator()(const ClearMotionErrorCmd& /*x*/) const noexcept {
      t.complete(c.id, Outcome::success);
      return Idle{};
    }
    Mode operator()(const KeepoutAddCmd& x) const noexcept {
      return t.keepout_add(current, c, x.zone, nullptr);
    }
    Mode operator()(const KeepoutClearCmd& /*x*/) const noexcept { return t.keepout_clear(current, c); }
    Mode operator()(const SetParamsCmd& x) const noexcept {
      const ParamCheck check = make_limits(x.params);
      if (!check.ok) return t.refuse(current, c.id, VetoReason::envelope);
      t.s.limits = check.limits;
      t.complete(c.id, Outcome::success);
      return current;
    }
  };

  // ---- a ground command while a mobility command runs (Stationary or Moving) ----------------

  struct ActiveCommandEvent {
    Transitions& t;
    const Mode& current;
    const ActiveCommand& active;
    const GroundCommand& c;

#if MER_MUTANT(3)  // mutant 3: a second ARC while one runs starts anyway
    Mode operator()(const ArcCmd& x) const noexcept { return t.start(current, c, x); }
#else
    Mode operator()(const ArcCmd& /*x*/) const noexcept { return t.busy(current, c); }
#endif
    Mode operator()(const TurnInPlaceCmd& /*x*/) const noexcept { return t.busy(current, c); }
    Mode operator()(const SteerCmd& /*x*/) const noexcept { return t.busy(current, c); }
    Mode operator()(const CalSteeringCmd& /*x*/) const noexcept { return t.busy(current, c); }
    Mode operator()(const GoToWaypointCmd& /*x*/) const noexcept { return t.busy(current, c); }
    Mode operator()(const TurnToRockCmd& /*x*/) const noexcept { return t.busy(current, c); }
    Mode operator()(const ClearMotionErrorCmd& /*x*/) const noexcept { return t.busy(current, c); }
    Mode operator()(const SetParamsCmd& /*x*/) const noexcept { return t.busy(current, c); }
    // STOP_DRIVING preempts whatever runs.
    Mode operator()(const StopDrivingCmd& /*x*/) const noexcept {
      // Mutant 7: STOP_DRIVING does not preempt a stationary command.
      if (MER_MUTANT(7) && std::holds_alternative<Stationary>(current)) return t.busy(current, c);
      Mode next = t.end_with(active, FaultType::STOPPED);
      t.complete(c.id, Outcome::success);
      return next;
    }
    // A real-time KEEPOUT: while Moving it is checked against the rest of the primitive; while
    // Stationary the next proposal is gated against it like every other zone.
    Mode operator()(const KeepoutAddCmd& x) const noexcept {
      return t.keepout_add(current, c, x.zone, std::get_if<Moving>(&current));
    }
    Mode operator()(const KeepoutClearCmd& /*x*/) const noexcept { return t.keepout_clear(current, c); }
  };

  // ---- the (mode, event) table: every pair spelled out -------------------------------------

  // GroundCommand
  Mode on(const Idle& m, const GroundCommand& c) noexcept {
    const Mode current{m};
    return visit_each<Mode>(StillCommand{*this, current, c, false}, c.body);
  }
  Mode on(const Latched& m, const GroundCommand& c) noexcept {
    const Mode current{m};
    return visit_each<Mode>(StillCommand{*this, current, c, true}, c.body);
  }
  Mode on(const Stationary& m, const GroundCommand& c) noexcept {
    const Mode current{m};
    return visit_each<Mode>(ActiveCommandEvent{*this, current, m.cmd, c}, c.body);
  }
  Mode on(const Moving& m, const GroundCommand& c) noexcept {
    const Mode current{m};
    return visit_each<Mode>(ActiveCommandEvent{*this, current, m.cmd, c}, c.body);
  }

  // Proposal: only a Stationary command awaits one.
  Mode not_awaiting(const Mode& current) noexcept {
    out.push(Veto{VetoReason::not_awaiting, std::nullopt});
    return current;
  }
  Mode on(const Idle& m, const Proposal& /*p*/) noexcept { return not_awaiting(m); }
  Mode on(const Latched& m, const Proposal& /*p*/) noexcept { return not_awaiting(m); }
  Mode on(const Moving& m, const Proposal& /*p*/) noexcept { return not_awaiting(m); }
  // Does a proposed primitive belong to the active command? A step of a commanded arc has the
  // same curvature and direction and goes no further than the rest.
  static bool fits_command(const ActiveCommand& cmd, const Primitive& prim) noexcept {
    switch (cmd.kind) {
      case CommandKind::go_to_waypoint:
        return prim.kind == PrimitiveKind::arc || prim.kind == PrimitiveKind::turn_in_place;
      case CommandKind::turn_to_rock: {
        // Its turns, added up, stay inside the commanded yaw wedge.
        // Mutant 19 forgets the turns already admitted.
        const double heading = (MER_MUTANT(19) ? 0.0 : cmd.turned_rad) + prim.turn_rad;
        return prim.kind == PrimitiveKind::turn_in_place && heading >= cmd.wedge_min_rad &&
               heading <= cmd.wedge_max_rad;
      }
      case CommandKind::arc:
        return prim.kind == PrimitiveKind::arc && prim.curvature_per_m == cmd.curvature_per_m &&
               (prim.length_m > 0.0) == (cmd.remaining_m > 0.0) &&
               std::fabs(prim.length_m) <= std::fabs(cmd.remaining_m) + kStepTolerance_m;
      case CommandKind::turn_in_place:
      case CommandKind::steer:
      case CommandKind::cal_steering: return false;
    }
    return false;
  }

  // The veto reason for a gate verdict other than clear (check_goodness never says keepout).
  static VetoReason veto_of(GateResult g) noexcept {
    switch (g) {
      case GateResult::goodness: return VetoReason::goodness;
      case GateResult::bad_map: return VetoReason::bad_map;
      case GateResult::keepout: return VetoReason::keepout;
      case GateResult::unknown_terrain:
      case GateResult::clear: break;
    }
    return VetoReason::unknown_terrain;
  }

  Mode on(const Stationary& m, const Proposal& p) noexcept {
    const Mode current{m};
    const ActiveCommand& cmd = m.cmd;
    if (const FaultSet f = merge(resource_faults(), timing_faults(cmd, nullptr)); !f.empty()) {
      return end_with(cmd, f.first());
    }
    const auto veto = [&](VetoReason r) noexcept {
      out.push(Veto{r, std::nullopt});
      return current;
    };
    const Primitive& prim = p.primitive;
    // Every number of the proposal must be finite, the map header's too, even in a blind mode
    // that does not read the map: a NaN anywhere in an input never leads to an admit.
    if (!finite_primitive(prim) || !std::isfinite(p.map.origin_x_m) ||
        !std::isfinite(p.map.origin_y_m) || !std::isfinite(p.map.cell_m)) {
      return veto(VetoReason::nonfinite);
    }
    if (!fits_command(cmd, prim)) return veto(VetoReason::mismatch);
    if (!in_envelope(prim, cmd.mode)) return veto(VetoReason::envelope);
    if (!s.pose.has_value()) return veto(VetoReason::pose_unknown);
    if (enters_keepout(prim)) return veto(VetoReason::keepout);
    if (traits(cmd.mode).terrain_assessment) {
      const GateResult g = check_goodness(swept_path(*s.pose, prim), p.map,
                                          s.limits.unknown_vetoes, s.limits);
      if (g != GateResult::clear) {
        // Guarded directed driving: the rover vetoes the ground's own arc and the command ends.
        if (cmd.kind == CommandKind::arc) {
          out.push(Veto{veto_of(g), std::nullopt});
          return end_with(cmd, FaultType::NO_PATH);
        }
        return veto(veto_of(g));
      }
    }
    ActiveCommand next = cmd;
    next.steps += 1U;
    if (cmd.kind == CommandKind::turn_to_rock) next.turned_rad += prim.turn_rad;
    return admit(next, prim);
  }

  // SensorSample: the pose is kept in every mode; the reactive checks run while a command does.
  void note_pose(const SensorSample& x) noexcept {
    if (x.pose_valid && finite_pose(x.pose)) s.pose = x.pose;
  }
  Mode on(const Idle& m, const SensorSample& x) noexcept {
    note_pose(x);
    return m;
  }
  Mode on(const Latched& m, const SensorSample& x) noexcept {
    note_pose(x);
    return m;
  }
  // A reactive breach and a deadline due in the same sample: one fault by the fixed priority,
  // so every reactive (Motion) fault outranks every deadline (mutant 17 lets the deadline win).
  static FaultSet sample_faults(const FaultSet& reactive, const FaultSet& timing) noexcept {
#if MER_MUTANT(17)
    if (!timing.empty()) return timing;
#endif
    return merge(reactive, timing);
  }
  Mode on(const Stationary& m, const SensorSample& x) noexcept {
    note_pose(x);
    return end_if(m, m.cmd, sample_faults(reactive_faults(x), timing_faults(m.cmd, nullptr)));
  }
  Mode on(const Moving& m, const SensorSample& x) noexcept {
    note_pose(x);
    return end_if(m, m.cmd, sample_faults(reactive_faults(x), timing_faults(m.cmd, &m)));
  }

  // ResourceChange: recorded in every mode; a loss ends a running command.
  void note_resource(const ResourceChange& r) noexcept {
    switch (r.resource) {
      case Resource::arb_granted: s.resources.arb_granted = r.value; break;
      case Resource::acm_ok_to_drive: s.resources.acm_ok_to_drive = r.value; break;
      case Resource::sw_enabled: s.resources.sw_enabled = r.value; break;
      case Resource::idd_stowed: s.resources.idd_stowed = r.value; break;
    }
  }
  Mode on(const Idle& m, const ResourceChange& r) noexcept {
    note_resource(r);
    return m;
  }
  Mode on(const Latched& m, const ResourceChange& r) noexcept {
    note_resource(r);
    return m;
  }
  Mode on(const Stationary& m, const ResourceChange& r) noexcept {
    note_resource(r);
    return end_if(m, m.cmd, merge(resource_faults(), timing_faults(m.cmd, nullptr)));
  }
  Mode on(const Moving& m, const ResourceChange& r) noexcept {
    note_resource(r);
    return end_if(m, m.cmd, merge(resource_faults(), timing_faults(m.cmd, &m)));
  }

  // SubsystemReport
  void note_tables(const SubsystemReport& r) noexcept {
    if (r.report == Report::tables_bad) s.resources.tables_ok = false;
    if (r.report == Report::tables_ok) s.resources.tables_ok = true;
  }
  // Faults a report raises against the active command; updates its Visodom count.
  FaultSet report_faults(const SubsystemReport& r, ActiveCommand& cmd) const noexcept {
    FaultSet f;
    switch (r.report) {
      case Report::img_error: f.add(FaultType::IMG); break;
      case Report::sapp_error: f.add(FaultType::SAPP); break;
      case Report::nav_no_path: f.add(FaultType::NO_PATH); break;
      case Report::no_progress: f.add(FaultType::NO_PROGRESS); break;
      case Report::visodom_failed:
        cmd.visodom_failures += 1U;
        if (cmd.visodom_failures > s.limits.max_visodom_failures - (MER_MUTANT(12) ? 1U : 0U)) {
          f.add(FaultType::VISODOM);  // mutant 12: one failure too few allowed
        }
        break;
      case Report::pot_bad:
        if (cmd.kind == CommandKind::cal_steering) f.add(FaultType::POT);
        break;
      case Report::primitive_done:
      case Report::goal_reached:
      case Report::tables_bad:
      case Report::tables_ok: break;
    }
    return f;
  }
  Mode on(const Idle& m, const SubsystemReport& r) noexcept {
    note_tables(r);
    return m;
  }
  Mode on(const Latched& m, const SubsystemReport& r) noexcept {
    note_tables(r);
    return m;
  }
  Mode on(const Stationary& m, const SubsystemReport& r) noexcept {
    note_tables(r);
    Stationary next = m;
    FaultSet f = merge(report_faults(r, next.cmd), resource_faults());
    f = merge(f, timing_faults(m.cmd, nullptr));
    if (!f.empty()) return end_with(next.cmd, f.first());
    if (r.report == Report::goal_reached && is_goal(m.cmd.kind)) {
      complete(m.cmd.id, Outcome::success);
      return Idle{};
    }
    return next;
  }
  Mode on(const Moving& m, const SubsystemReport& r) noexcept {
    note_tables(r);
    Moving next = m;
    FaultSet f = merge(report_faults(r, next.cmd), resource_faults());
    f = merge(f, timing_faults(m.cmd, &m));
    if (!f.empty()) return end_with(next.cmd, f.first());
    if (r.report != Report::primitive_done) return next;
    // The primitive ended nominally: the command goes on stationary, or is done.
    ActiveCommand cmd = next.cmd;
    if (MER_MUTANT(8) && is_goal(cmd.kind)) complete(cmd.id, Outcome::success);  // 8: twice
    if (is_goal(cmd.kind)) return Stationary{cmd};
    if (cmd.kind == CommandKind::arc && steps_between_images(cmd.mode)) {
      cmd.remaining_m -= m.primitive.length_m;
      if (std::fabs(cmd.remaining_m) > kStepTolerance_m) return Stationary{cmd};
    }
    complete(cmd.id, Outcome::success);
    return Idle{};
  }

  // Tick
  static Mode on(const Idle& m, const Tick& /*t*/) noexcept { return m; }
  static Mode on(const Latched& m, const Tick& /*t*/) noexcept {
    if (MER_MUTANT(13)) return Idle{};  // mutant 13: the latch wears off with time
    return m;
  }
  Mode on(const Stationary& m, const Tick& /*t*/) noexcept {
    return end_if(m, m.cmd, timing_faults(m.cmd, nullptr));
  }
  Mode on(const Moving& m, const Tick& /*t*/) noexcept {
    return end_if(m, m.cmd, timing_faults(m.cmd, &m));
  }
};

}  // namespace detail

StepResult step(const KernelState& state, const Event& event) noexcept {
  StepResult r{state, {}};
  detail::Transitions t{r.state, r.actions, event.at};
  const Mode before = state.mode;
  const Mode next = visit_each<Mode>(
      [&t, &event](const auto& m) noexcept {
        return visit_each<Mode>([&t, &m](const auto& e) noexcept { return t.on(m, e); },
                                event.body);
      },
      before);
  r.state.mode = next;
  if (next.index() != before.index()) {
    r.actions.push(ModeChanged{mode_id(before), mode_id(next)});
  }
  return r;
}

}  // namespace mer::kernel
