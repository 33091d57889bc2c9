// The per-transition invariants (invariants.hpp). Each check restates a requirement of
// specs/requirements.md in terms of the kernel's public types only; none calls into kernel.cpp.
#include "invariants.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace mer::kernel::exhaustive {

const ActiveCommand* active_command(const Mode& mode) noexcept {
  if (const auto* s = std::get_if<Stationary>(&mode)) return &s->cmd;
  if (const auto* m = std::get_if<Moving>(&mode)) return &m->cmd;
  return nullptr;
}

bool resources_ok(const KernelState& s) noexcept {
  const Resources& r = s.resources;
  return r.sw_enabled && r.arb_granted && r.acm_ok_to_drive && r.idd_stowed &&
         (!s.limits.drive_tables_enabled || r.tables_ok);
}

FaultSet due_timing_faults(const KernelState& s, const Stamp& at) noexcept {
  FaultSet f;
  const ActiveCommand* cmd = active_command(s.mode);
  if (cmd == nullptr) return f;
  // Elapsed time is modular: now - start (mod 2^32) against the timeout.
  const auto elapsed = [&](std::uint32_t start) {
    return static_cast<std::uint32_t>(at.t_ms - start);
  };
  if (cmd->timeout_ms > 0U && elapsed(cmd->started_ms) >= cmd->timeout_ms)
    f.add(FaultType::WAYPT_TIMEOUT);
  if (cmd->tod_limited) {
    const SolTimeMs now = at.tod_ms;
    const SolTimeMs start = cmd->tod_start_ms;
    const SolTimeMs limit = cmd->tod_limit_ms;
    const bool inside =
        start <= limit ? (start <= now && now < limit) : (start <= now || now < limit);
    if (now >= kSolLengthMs || !inside) f.add(FaultType::TOD);
  }
  if (const auto* m = std::get_if<Moving>(&s.mode)) {
    if (elapsed(m->step_started_ms) >= m->step_timeout_ms) f.add(FaultType::DRIVE_TIMEOUT);
  }
  return f;
}

Pose2 along_arc(const Pose2& X, double k, double sl) noexcept {
  const double th = X.heading_rad;
  if (std::fabs(k * sl) < 1e-9) return Pose2{X.x_m + sl * std::cos(th), X.y_m + sl * std::sin(th), th};
  return Pose2{X.x_m + (std::sin(th + k * sl) - std::sin(th)) / k,
               X.y_m + (std::cos(th) - std::cos(th + k * sl)) / k, th + k * sl};
}

namespace {

bool is_directed_start(const CommandBody& b) {
  if (const auto* a = std::get_if<ArcCmd>(&b)) return !steps_between_images(a->mode);
  return std::holds_alternative<TurnInPlaceCmd>(b) || std::holds_alternative<SteerCmd>(b) ||
         std::holds_alternative<CalSteeringCmd>(b);
}

bool is_mobility(const CommandBody& b) {
  return std::holds_alternative<ArcCmd>(b) || std::holds_alternative<TurnInPlaceCmd>(b) ||
         std::holds_alternative<SteerCmd>(b) || std::holds_alternative<CalSteeringCmd>(b) ||
         std::holds_alternative<GoToWaypointCmd>(b) || std::holds_alternative<TurnToRockCmd>(b);
}

bool needs_pose(const CommandBody& b) {
  return !std::holds_alternative<SteerCmd>(b) && !std::holds_alternative<CalSteeringCmd>(b);
}

std::string mode_name(const Mode& m) { return std::string(name(mode_id(m))); }

// Points along the centre path of `p` from X, 1 cm apart or closer.
std::vector<Pose2> centre_path(const Pose2& X, const Primitive& p) {
  std::vector<Pose2> pts{X};
  if (p.kind != PrimitiveKind::arc || p.length_m == 0.0) return pts;
  const auto n = static_cast<int>(std::ceil(std::fabs(p.length_m) / 0.01));
  for (int i = 1; i <= n; ++i) pts.push_back(along_arc(X, p.curvature_per_m, p.length_m * i / n));
  return pts;
}

struct Checker {
  const KernelState& pre;
  const Event& event;
  const EventMeta& meta;
  const KernelState& post;
  const ActionList& actions;
  std::vector<Finding> findings;

  void fail(const char* inv, const std::string& detail) { findings.push_back({inv, detail}); }
  template <class... A>
  void require(bool ok, const char* inv, A&&... parts) {
    if (ok) return;
    std::ostringstream os;
    (os << ... << parts);
    fail(inv, os.str());
  }

  ModeId pre_mode() const { return mode_id(pre.mode); }
  ModeId post_mode() const { return mode_id(post.mode); }
  const GroundCommand* ground() const { return std::get_if<GroundCommand>(&event.body); }

  std::vector<const Completion*> completions_for(CommandId id) const {
    std::vector<const Completion*> v;
    for (const Action& a : actions) {
      if (const auto* c = std::get_if<Completion>(&a); c != nullptr && c->command == id)
        v.push_back(c);
    }
    return v;
  }

  // ---- I1 / I7: admission -------------------------------------------------------------------
  void admission() {
    const std::size_t admits = actions.count<AdmitMotion>();
    if (admits == 0U) return;
    require(admits == 1U, "I1", "more than one AdmitMotion in a step: ", admits);
    const auto* am = actions.find<AdmitMotion>();
    const GroundCommand* g = ground();
    const bool from_idle = pre_mode() == ModeId::idle && g != nullptr && is_directed_start(g->body);
    const bool from_stationary =
        pre_mode() == ModeId::stationary && std::holds_alternative<Proposal>(event.body);
    require(from_idle || from_stationary, "I1", "AdmitMotion from ", mode_name(pre.mode), " on ",
            g != nullptr                                   ? "a ground command"
            : std::holds_alternative<Proposal>(event.body) ? "a proposal"
                                                           : "an event that is neither");
    require(post_mode() == ModeId::moving, "I1", "AdmitMotion but the next mode is ",
            mode_name(post.mode));
    const ActiveCommand* cmd = active_command(post.mode);
    require(cmd != nullptr && am->grant.command() == cmd->id, "I1",
            "the grant is not for the command now Moving");
    require(resources_ok(pre), "I1", "AdmitMotion without every resource granted before the step");
    require(pre_mode() != ModeId::latched, "I1", "AdmitMotion while latched");
    const bool pose_needed = g == nullptr || needs_pose(g->body);
    require(!pose_needed || pre.pose.has_value(), "I1", "AdmitMotion of a footprint with no pose");
    // I7 (KRN-ADM-002): nothing not finite may be admitted, the map header included, also in
    // the modes that do not read the map.
    require(!meta.nonfinite, "I7", "AdmitMotion on an event carrying NaN/inf");
    if (meta.nonfinite_map) {
      const ActiveCommand* a = active_command(pre.mode);
      require(false, "I7",
              "AdmitMotion on a proposal whose goodness-map header is NaN (driving mode ",
              a != nullptr ? static_cast<int>(a->mode) : -1, ", terrain assessment ",
              a != nullptr && traits(a->mode).terrain_assessment, ")");
    }
    require(due_timing_faults(pre, event.at).empty(), "I1",
            "AdmitMotion although a deadline has passed");
  }

  // ---- I2: faults ---------------------------------------------------------------------------
  void faults() {
    const ActiveCommand* before = active_command(pre.mode);
    const std::size_t raised = actions.count<FaultRaised>();
    require(raised <= 1U, "I2", "more than one FaultRaised in a step: ", raised);
    const auto* fr = actions.find<FaultRaised>();
    if (fr == nullptr) {
      require(post_mode() != ModeId::latched || pre_mode() == ModeId::latched, "I2",
              "entered Latched without a FaultRaised");
      return;
    }
    require(fr->cls == class_of(fr->type), "I2", "FaultRaised ", name(fr->type), " with class ",
            name(fr->cls));
    const bool stop = actions.count<StopAllMotors>() > 0U;
    if (class_of(fr->type) == FaultClass::motion) {
      require(stop, "I2", "Motion fault ", name(fr->type), " without StopAllMotors");
      const auto* l = std::get_if<Latched>(&post.mode);
      require(l != nullptr, "I2", "Motion fault ", name(fr->type), " but next mode ",
              mode_name(post.mode));
      if (l != nullptr) {
        require(l->fault == fr->type, "I2", "latched ", name(l->fault), " but raised ",
                name(fr->type));
      }
      return;
    }
    // A Goal fault: BUSY refuses the arriving command and leaves the running one undisturbed;
    // any other Goal fault ends a command (the active one, or the one that could not start).
    if (fr->type == FaultType::BUSY) {
      require(before != nullptr, "I2", "BUSY with no command running");
      require(post.mode.index() == pre.mode.index(), "I2", "BUSY changed the mode");
      const ActiveCommand* after = active_command(post.mode);
      require(after != nullptr && before != nullptr && after->id == before->id, "I2",
              "BUSY disturbed the running command");
      return;
    }
    require(stop, "I2", "Goal fault ", name(fr->type), " ending a command without StopAllMotors");
    require(post_mode() == ModeId::idle, "I2", "Goal fault ", name(fr->type), " but next mode ",
            mode_name(post.mode));
  }

  // ---- I3: the latch ------------------------------------------------------------------------
  void latch() {
    const auto* l = std::get_if<Latched>(&pre.mode);
    if (l == nullptr) return;
    require(actions.count<AdmitMotion>() == 0U, "I3", "AdmitMotion while latched");
    const GroundCommand* g = ground();
    const bool clear = g != nullptr && std::holds_alternative<ClearMotionErrorCmd>(g->body);
    if (clear) {
      require(post_mode() == ModeId::idle, "I3", "CLEAR_MOTION_ERROR left the kernel ",
              mode_name(post.mode));
      return;
    }
    const auto* l2 = std::get_if<Latched>(&post.mode);
    require(l2 != nullptr, "I3", "left Latched without CLEAR_MOTION_ERROR, to ",
            mode_name(post.mode));
    if (l2 != nullptr) require(l2->fault == l->fault, "I3", "the latched fault changed");
  }

  // ---- I4: STOP_DRIVING ---------------------------------------------------------------------
  void stop_driving() {
    const GroundCommand* g = ground();
    if (g == nullptr || !std::holds_alternative<StopDrivingCmd>(g->body)) return;
    require(actions.count<StopAllMotors>() > 0U, "I4", "STOP_DRIVING without StopAllMotors");
    const auto own = completions_for(g->id);
    require(own.size() == 1U && own[0]->outcome == Outcome::success, "I4",
            "STOP_DRIVING did not complete with success");
    if (const ActiveCommand* a = active_command(pre.mode)) {
      const auto ended = completions_for(a->id);
      require(ended.size() == 1U && ended[0]->outcome == Outcome::goal_error &&
                  ended[0]->fault == FaultType::STOPPED,
              "I4", "STOP_DRIVING did not end the active command with STOPPED");
    }
    const ModeId expect = pre_mode() == ModeId::latched ? ModeId::latched : ModeId::idle;
    require(post_mode() == expect, "I4", "after STOP_DRIVING the mode is ", mode_name(post.mode));
  }

  // ---- I5: completions ----------------------------------------------------------------------
  void completions() {
    const ActiveCommand* before = active_command(pre.mode);
    const ActiveCommand* after = active_command(post.mode);
    const GroundCommand* g = ground();
    for (const Action& a : actions) {
      const auto* c = std::get_if<Completion>(&a);
      if (c == nullptr) continue;
      switch (c->outcome) {
        case Outcome::success:
          require(!c->fault && !c->veto, "I5", "success carrying a fault or veto");
          break;
        case Outcome::goal_error:
          require(c->fault && class_of(*c->fault) == FaultClass::goal && !c->veto, "I5",
                  "goal_error whose fault is not a Goal fault");
          break;
        case Outcome::motion_error:
          require(c->fault && class_of(*c->fault) == FaultClass::motion && !c->veto, "I5",
                  "motion_error whose fault is not a Motion fault");
          break;
        case Outcome::vetoed:
          require(c->veto.has_value() && !c->fault, "I5",
                  "vetoed without a veto reason or with a fault");
          break;
      }
      const bool known =
          (g != nullptr && c->command == g->id) || (before != nullptr && c->command == before->id);
      require(known, "I5", "completion for command ", c->command, ", neither arriving nor active");
      require(completions_for(c->command).size() == 1U, "I5",
              "more than one completion for command ", c->command);
    }
    if (g != nullptr) {
      const bool started =
          is_mobility(g->body) && before == nullptr && after != nullptr && after->id == g->id;
      const std::size_t n = completions_for(g->id).size();
      require(n == (started ? 0U : 1U), "I5", "ground command got ", n,
              " completions (started: ", started, ")");
    }
    if (before != nullptr) {
      const bool continues = after != nullptr && after->id == before->id;
      const std::size_t n = completions_for(before->id).size();
      require(n == (continues ? 0U : 1U), "I5", "active command got ", n,
              " completions (continues: ", continues, ")");
    }
  }

  // ---- I6: resources while active -----------------------------------------------------------
  void resources() {
    const ModeId m = post_mode();
    if (m != ModeId::stationary && m != ModeId::moving) return;
    require(resources_ok(post), "I6", mode_name(post.mode), " without every resource granted");
  }

  // ---- I8: the action list ------------------------------------------------------------------
  void capacity() {
    require(!actions.overflowed() && actions.size() <= kMaxActions, "I8", "action list overflowed");
  }

  // ---- I11: reactive dominance and priority -------------------------------------------------
  void reactive() {
    if (!meta.truth || active_command(pre.mode) == nullptr) return;
    FaultSet expected = meta.truth->expected_faults(pre.limits);
    const FaultSet timing = due_timing_faults(pre, event.at);
    for (const FaultType t : kFaultPriority) {
      if (timing.contains(t)) expected.add(t);
    }
    const auto* fr = actions.find<FaultRaised>();
    if (expected.empty()) {
      require(fr == nullptr, "I11", "a sample breaking nothing raised ",
              fr != nullptr ? name(fr->type) : "");
      require(post.mode.index() == pre.mode.index(), "I11",
              "a sample breaking nothing changed the mode");
      return;
    }
    require(fr != nullptr && fr->type == expected.first(), "I11", "expected ",
            name(expected.first()), " (highest priority of the breached predicates), got ",
            fr != nullptr ? name(fr->type) : std::string_view("nothing"));
    require(actions.count<StopAllMotors>() > 0U, "I11", "a breach without StopAllMotors");
  }

  // ---- I12: mode change reporting -----------------------------------------------------------
  void mode_changes() {
    const std::size_t n = actions.count<ModeChanged>();
    const bool changed = pre.mode.index() != post.mode.index();
    require(n == (changed ? 1U : 0U), "I12", "ModeChanged emitted ", n,
            " times, changed: ", changed);
    if (const auto* mc = actions.find<ModeChanged>()) {
      require(mc->from == pre_mode() && mc->to == post_mode(), "I12",
              "ModeChanged with wrong from/to");
    }
  }

  // ---- I14: deadlines ----------------------------------------------------------------------
  // A tick ends the active command with the highest-priority timing fault exactly when one is
  // due (modular elapsed time, so also across the 2^32 ms wrap and local midnight), never before.
  void deadlines() {
    if (!std::holds_alternative<Tick>(event.body) || active_command(pre.mode) == nullptr) return;
    const FaultSet due = due_timing_faults(pre, event.at);
    const auto* fr = actions.find<FaultRaised>();
    if (due.empty()) {
      require(fr == nullptr && post.mode.index() == pre.mode.index(), "I14",
              "a tick before every deadline ended or changed the command");
      return;
    }
    require(fr != nullptr && fr->type == due.first(), "I14", "a tick at a deadline raised ",
            fr != nullptr ? name(fr->type) : std::string_view("nothing"), ", expected ",
            name(due.first()));
    require(active_command(post.mode) == nullptr, "I14",
            "a tick at a deadline left the command running");
  }

  // ---- I15: subsystem reports ---------------------------------------------------------------
  // While a command runs, a report raises exactly its own fault (VISODOM only once the failures
  // exceed max_visodom_failures, POT only during CAL_STEERING), ranked with the due timing faults.
  void reports() {
    const auto* rep = std::get_if<SubsystemReport>(&event.body);
    const ActiveCommand* a = active_command(pre.mode);
    if (rep == nullptr || a == nullptr) return;
    FaultSet expected = due_timing_faults(pre, event.at);
    switch (rep->report) {
      case Report::img_error: expected.add(FaultType::IMG); break;
      case Report::sapp_error: expected.add(FaultType::SAPP); break;
      case Report::nav_no_path: expected.add(FaultType::NO_PATH); break;
      case Report::no_progress: expected.add(FaultType::NO_PROGRESS); break;
      case Report::visodom_failed:
        if (a->visodom_failures + 1U > pre.limits.max_visodom_failures)
          expected.add(FaultType::VISODOM);
        break;
      case Report::pot_bad:
        if (a->kind == CommandKind::cal_steering) expected.add(FaultType::POT);
        break;
      case Report::tables_bad:
        if (pre.limits.drive_tables_enabled) expected.add(FaultType::BAD_TABLES);
        break;
      case Report::primitive_done:
      case Report::goal_reached:
      case Report::tables_ok: break;
    }
    const auto* fr = actions.find<FaultRaised>();
    if (expected.empty()) {
      require(fr == nullptr, "I15", "a report that raises nothing raised ",
              fr != nullptr ? name(fr->type) : "");
      return;
    }
    require(fr != nullptr && fr->type == expected.first(), "I15", "report expected to raise ",
            name(expected.first()), ", got ",
            fr != nullptr ? name(fr->type) : std::string_view("nothing"));
  }

  // ---- I16: a command's own deadlines at its start ------------------------------------------
  // A mobility command that could start may fail TOD / WAYPT_TIMEOUT at once only when its own
  // window is already over at arrival (an empty TOD window), restated independently.
  void start_deadlines() {
    const GroundCommand* g = ground();
    const auto* fr = actions.find<FaultRaised>();
    if (g == nullptr || fr == nullptr || pre_mode() != ModeId::idle || !is_mobility(g->body))
      return;
    if (fr->type != FaultType::TOD && fr->type != FaultType::WAYPT_TIMEOUT) return;
    KernelState at_start = pre;
    ActiveCommand cmd;
    cmd.started_ms = event.at.t_ms;
    cmd.timeout_ms = g->timeout_ms;
    cmd.tod_limited = g->tod_limited;
    cmd.tod_start_ms = event.at.tod_ms;
    cmd.tod_limit_ms = g->tod_limit_ms;
    at_start.mode = Stationary{cmd};
    require(due_timing_faults(at_start, event.at).contains(fr->type), "I16", "a command failed ",
            name(fr->type), " at its own start although its window is open");
  }

  // ---- I17: keep-out zones uplinked while a command runs ----------------------------------
  // A KEEPOUT add never changes the mode or raises anything, except while an arc or a turn runs
  // and a valid zone meets the rest of it (the event's truth, by construction): then the motors
  // stop in this step and the command ends with the highest-priority of NO_PATH and the timing
  // faults due (KRN-GAT-005); a zone clear of the rest leaves the primitive running.
  void realtime_keepouts() {
    const GroundCommand* g = ground();
    const auto* add = g != nullptr ? std::get_if<KeepoutAddCmd>(&g->body) : nullptr;
    if (add == nullptr) return;
    const auto* m = std::get_if<Moving>(&pre.mode);
    const bool gated = m != nullptr && (m->primitive.kind == PrimitiveKind::arc ||
                                        m->primitive.kind == PrimitiveKind::turn_in_place);
    const Keepout& z = add->zone;
    const bool valid = std::isfinite(z.x_m) && std::isfinite(z.y_m) && std::isfinite(z.radius_m) &&
                       z.radius_m > 0.0 && z.radius_m <= 1000.0;
    const auto* fr = actions.find<FaultRaised>();
    const std::size_t stops = actions.count<StopAllMotors>();
    if (!gated || !valid) {
      require(fr == nullptr && stops == 0U && post.mode.index() == pre.mode.index(), "I17",
              "a KEEPOUT add in ", mode_name(pre.mode),
              " (nothing keep-out gated running) changed the mode or stopped the motors");
      return;
    }
    if (!meta.zone_on_rest) return;
    if (*meta.zone_on_rest) {
      FaultSet expected = due_timing_faults(pre, event.at);
      expected.add(FaultType::NO_PATH);
      require(stops > 0U && fr != nullptr && fr->type == expected.first() &&
                  active_command(post.mode) == nullptr,
              "I17", "a zone uplinked on the rest of the running primitive did not stop it with ",
              name(expected.first()), " (got ",
              fr != nullptr ? name(fr->type) : std::string_view("nothing"), ")");
    } else {
      require(fr == nullptr && stops == 0U && post_mode() == ModeId::moving, "I17",
              "a zone uplinked clear of the rest of the running primitive stopped it");
    }
  }

  // ---- I18: TURN_TO_A_ROCK's wedge --------------------------------------------------------
  // A turn is admitted only when the turns admitted so far plus this one stay inside the
  // commanded wedge, and the command keeps that sum (KRN-ADM-004).
  void rock_wedge() {
    const auto* pr = std::get_if<Proposal>(&event.body);
    const auto* st = std::get_if<Stationary>(&pre.mode);
    if (pr == nullptr || st == nullptr || st->cmd.kind != CommandKind::turn_to_rock) return;
    if (actions.count<AdmitMotion>() == 0U) return;
    const double sum = st->cmd.turned_rad + pr->primitive.turn_rad;
    require(pr->primitive.kind == PrimitiveKind::turn_in_place && sum >= st->cmd.wedge_min_rad &&
                sum <= st->cmd.wedge_max_rad,
            "I18", "TURN_TO_A_ROCK admitted a turn taking it to ", sum, " rad, outside [",
            st->cmd.wedge_min_rad, ", ", st->cmd.wedge_max_rad, "]");
    const ActiveCommand* after = active_command(post.mode);
    require(after != nullptr && after->turned_rad == sum, "I18",
            "TURN_TO_A_ROCK does not keep the sum of its admitted turns");
  }

  // ---- I20: a proposal belongs to its command ------------------------------------------------
  // GO_TO_WAYPOINT admits arcs and turns in place, TURN_TO_A_ROCK turns in place, a stepped ARC
  // steps of its own curvature and direction, no longer than its rest (+ 1 µm) or an imaging
  // step; nothing else awaits a proposal (KRN-ADM-005, KRN-ADM-006).
  void proposal_fits() {
    const auto* pr = std::get_if<Proposal>(&event.body);
    const auto* st = std::get_if<Stationary>(&pre.mode);
    if (pr == nullptr || st == nullptr || actions.count<AdmitMotion>() == 0U) return;
    const Primitive& p = pr->primitive;
    const ActiveCommand& c = st->cmd;
    switch (c.kind) {
      case CommandKind::go_to_waypoint:
        require(p.kind == PrimitiveKind::arc || p.kind == PrimitiveKind::turn_in_place, "I20",
                "GO_TO_WAYPOINT admitted a primitive that is neither an arc nor a turn");
        break;
      case CommandKind::turn_to_rock:
        require(p.kind == PrimitiveKind::turn_in_place, "I20", "TURN_TO_A_ROCK admitted a non-turn");
        break;
      case CommandKind::arc:
        require(p.kind == PrimitiveKind::arc && p.curvature_per_m == c.curvature_per_m &&
                    (p.length_m > 0.0) == (c.remaining_m > 0.0) &&
                    std::fabs(p.length_m) <= std::fabs(c.remaining_m) + 1e-6 &&
                    std::fabs(p.length_m) <= pre.limits.max_image_step_m,
                "I20", "a stepped ARC admitted a step (k ", p.curvature_per_m, ", L ", p.length_m,
                ") that is not one of its own (k ", c.curvature_per_m, ", rest ", c.remaining_m, ")");
        break;
      case CommandKind::turn_in_place:
      case CommandKind::steer:
      case CommandKind::cal_steering:
        require(false, "I20", "a directed command admitted a proposal");
        break;
    }
  }

  // ---- I19: the admitted centre path on the snapshot --------------------------------------
  // In a terrain-assessment mode an admitted proposal's centre path, sampled every centimetre,
  // stays on cells at or above the goodness threshold, and — where unknown terrain vetoes — on
  // known cells inside the snapshot (rows along y, columns along x). Sound, not complete: the
  // gate also checks the path's inflation, this observer only its centre line (KRN-GAT-002/003).
  void admitted_on_map() {
    const auto* pr = std::get_if<Proposal>(&event.body);
    const ActiveCommand* a = active_command(pre.mode);
    if (pr == nullptr || a == nullptr || !pre.pose || actions.count<AdmitMotion>() == 0U) return;
    if (!traits(a->mode).terrain_assessment) return;
    const GoodnessMap& g = pr->map;
    for (const Pose2& q : centre_path(*pre.pose, pr->primitive)) {
      const double u = (q.x_m - g.origin_x_m) / g.cell_m;
      const double v = (q.y_m - g.origin_y_m) / g.cell_m;
      const bool inside = u >= 0.0 && v >= 0.0 && u < g.cols && v < g.rows;
      if (!inside) {
        require(!pre.limits.unknown_vetoes, "I19", "an admitted path leaves the snapshot at (",
                q.x_m, ", ", q.y_m, ")");
        continue;
      }
      const auto col = static_cast<std::size_t>(u);
      const auto row = static_cast<std::size_t>(v);
      if (!g.known(row, col)) {
        require(!pre.limits.unknown_vetoes, "I19", "an admitted path crosses unknown cell (", row,
                ", ", col, ")");
        continue;
      }
      require(g.at(row, col) >= pre.limits.goodness_threshold, "I19",
              "an admitted path crosses bad cell (", row, ", ", col, ") of a ", g.rows, " x ", g.cols,
              " snapshot");
    }
  }

  // ---- I13: proposals -----------------------------------------------------------------------
  void proposals() {
    if (!std::holds_alternative<Proposal>(event.body)) return;
    if (pre_mode() != ModeId::stationary) {
      const auto* v = actions.find<Veto>();
      require(v != nullptr && v->reason == VetoReason::not_awaiting && actions.size() == 1U, "I13",
              "a proposal in ", mode_name(pre.mode), " was not vetoed not_awaiting alone");
      require(post.mode.index() == pre.mode.index(), "I13",
              "a proposal not awaited changed the mode");
      return;
    }
    const ActiveCommand* a = active_command(pre.mode);
    const bool vetoed = actions.count<Veto>() > 0U && actions.count<AdmitMotion>() == 0U;
    if (vetoed && a != nullptr && is_goal(a->kind) && due_timing_faults(pre, event.at).empty()) {
      require(post_mode() == ModeId::stationary, "I13", "a vetoed proposal ended a goal command");
    }
  }
};

}  // namespace

std::vector<Finding> check_transition(const KernelState& pre, const Event& event,
                                      const EventMeta& meta, const KernelState& post,
                                      const ActionList& actions) {
  Checker c{pre, event, meta, post, actions, {}};
  c.admission();
  c.faults();
  c.latch();
  c.stop_driving();
  c.completions();
  c.resources();
  c.capacity();
  c.reactive();
  c.mode_changes();
  c.proposals();
  c.deadlines();
  c.reports();
  c.start_deadlines();
  c.realtime_keepouts();
  c.rock_wedge();
  c.admitted_on_map();
  c.proposal_fits();
  return std::move(c.findings);
}

}  // namespace mer::kernel::exhaustive
