// The explorer's alphabet: concrete representative events chosen so that every valuation of the
// numeric predicates the kernel consumes is realised (explorer.hpp). Numbers are picked against
// the parameter profiles of Options (1 m minimum turn radius, 20 m blind step, 1 m imaging step,
// 1.3 m rover disc, 0.1 m keep-out margin, 30° tilt, 25°/30° rocker/bogie, 3 A / 2 A currents).
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>
#include <utility>

#include "explorer.hpp"
#include "invariants.hpp"
#include "kernel_harness.hpp"

namespace mer::kernel::exhaustive {

namespace {

using testing::deg;
using testing::nominal_sample;
using testing::pitched;
using testing::rolled;
using testing::uniform_map;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::uint32_t kWrapStartMs = 0xFFFFFFCEU;  // 2^32 - 50: a 100 ms timeout wraps
constexpr SolTimeMs kLateSolTodMs = kSolLengthMs - 500U;
constexpr std::uint32_t kTodWindowMs = 1000;  // a TOD-limited command's window
constexpr double kArcLength_m = 1.5;  // > max_image_step_m (1 m): stepped arcs take ≥ 2 steps
constexpr double kArcCurvature_per_m = 0.5;
constexpr double kGotoStep_m = 0.5;

// A keep-out zone 2 m ahead of the origin: forward steps of ≥ 0.5 m come within reach
// (1.3 + 0.3 + 0.1 = 1.7 m), backward ones and turns in place stay clear.
constexpr Keepout kNearZone{2.0, 0.0, 0.3};
constexpr Keepout kFarZone{100.0, 100.0, 1.0};

CommandId next_id(const Node& n) {
  const ActiveCommand* a = active_command(n.state.mode);
  return a != nullptr ? a->id + 1U : 1U;
}

// ---- time ----------------------------------------------------------------------------------

// Forward distance from `now` to `target` on the 2^32 ms counter; nullopt when the target is in
// the past (more than half the counter away).
std::optional<std::uint32_t> ahead(std::uint32_t now, std::uint32_t target) {
  const auto d = static_cast<std::uint32_t>(target - now);
  if (d >= 0x80000000U) return std::nullopt;
  return d;
}

Stamp advanced(const Stamp& now, std::uint32_t d) {
  Stamp s;
  s.t_ms = static_cast<TicksMs>(now.t_ms + d);
  s.tod_ms = static_cast<SolTimeMs>((now.tod_ms + d % kSolLengthMs) % kSolLengthMs);
  return s;
}

std::optional<Stamp> stamp_for(const Node& n, TimeSel sel) {
  const ActiveCommand* cmd = active_command(n.state.mode);
  const auto* moving = std::get_if<Moving>(&n.state.mode);
  const auto rel = [&](std::uint32_t base, int k) -> std::optional<Stamp> {
    const auto target = static_cast<std::uint32_t>(base + static_cast<std::uint32_t>(k));
    const auto d = ahead(n.now.t_ms, target);
    if (!d) return std::nullopt;
    return advanced(n.now, *d);
  };
  const auto cmd_rel = [&](int k) -> std::optional<Stamp> {
    if (cmd == nullptr || cmd->timeout_ms == 0U) return std::nullopt;
    return rel(static_cast<std::uint32_t>(cmd->started_ms + cmd->timeout_ms), k);
  };
  const auto step_rel = [&](int k) -> std::optional<Stamp> {
    if (moving == nullptr) return std::nullopt;
    return rel(static_cast<std::uint32_t>(moving->step_started_ms + moving->step_timeout_ms), k);
  };
  const auto tod_rel = [&](int k) -> std::optional<Stamp> {
    if (cmd == nullptr || !cmd->tod_limited) return std::nullopt;
    const std::int64_t sol = kSolLengthMs;
    const std::int64_t target =
        ((static_cast<std::int64_t>(cmd->tod_limit_ms) + k) % sol + sol) % sol;
    const std::int64_t d = ((target - static_cast<std::int64_t>(n.now.tod_ms)) % sol + sol) % sol;
    if (d >= sol / 2) return std::nullopt;  // already past it
    return advanced(n.now, static_cast<std::uint32_t>(d));
  };
  switch (sel) {
    case TimeSel::same: return n.now;
    case TimeSel::plus_8hz: return advanced(n.now, 125U);
    case TimeSel::cmd_m1: return cmd_rel(-1);
    case TimeSel::cmd_0: return cmd_rel(0);
    case TimeSel::cmd_p1: return cmd_rel(1);
    case TimeSel::step_m1: return step_rel(-1);
    case TimeSel::step_0: return step_rel(0);
    case TimeSel::step_p1: return step_rel(1);
    case TimeSel::tod_m1: return tod_rel(-1);
    case TimeSel::tod_0: return tod_rel(0);
    case TimeSel::tod_p1: return tod_rel(1);
    case TimeSel::wrap_jump: {
      if (cmd != nullptr) return std::nullopt;
      Stamp s = n.now;
      s.t_ms = kWrapStartMs;
      return s;
    }
    case TimeSel::late_sol_jump: {
      if (cmd != nullptr) return std::nullopt;
      Stamp s = n.now;
      s.tod_ms = kLateSolTodMs;
      return s;
    }
  }
  return std::nullopt;
}

// ---- builders ------------------------------------------------------------------------------

struct Builder {
  const Options& opt;
  std::vector<EventSpec> out;

  void add(std::string name, EventMeta meta,
           std::function<bool(const Node&, const Stamp&, EventBody&)> body,
           std::function<bool(Node&)> member = nullptr) {
    out.push_back(EventSpec{std::move(name), meta, std::move(member), std::move(body)});
  }

  // ---- ground commands ---------------------------------------------------------------------

  enum class Tod : std::uint8_t { none, window, invalid, empty };
  struct Limit {
    const char* tag;
    bool timeout;
    Tod tod;
    TimeSel time;
  };

  void ground(const std::string& name, EventClass cls, bool nonfinite, CommandBody body,
              const Limit& lim) {
    EventMeta meta;
    meta.cls = cls;
    meta.time = lim.time;
    meta.nonfinite = nonfinite;
    const std::uint32_t timeout = lim.timeout ? opt.cmd_timeout_ms : 0U;
    const Tod tod = lim.tod;
    add(name + lim.tag, meta, [body, timeout, tod](const Node& n, const Stamp& at, EventBody& b) {
      GroundCommand c;
      c.id = next_id(n);
      c.timeout_ms = timeout;
      c.body = body;
      switch (tod) {
        case Tod::none: break;
        case Tod::window:
          c.tod_limited = true;
          c.tod_limit_ms = (at.tod_ms + kTodWindowMs) % kSolLengthMs;
          break;
        case Tod::invalid:
          c.tod_limited = true;
          c.tod_limit_ms = kSolLengthMs;
          break;
        case Tod::empty:
          c.tod_limited = true;
          c.tod_limit_ms = at.tod_ms;
          break;
      }
      b = c;
      return true;
    });
  }

  // A valid mobility command under every limit variant: none, own timeout, TOD window, a timeout
  // that wraps the 2^32 ms counter, a TOD window across local midnight.
  void mobility(const std::string& name, const CommandBody& body) {
    static constexpr std::array<Limit, 5> kLimits = {{
        {"", false, Tod::none, TimeSel::same},
        {"+timeout", true, Tod::none, TimeSel::same},
        {"+tod", false, Tod::window, TimeSel::same},
        {"+timeout@wrap", true, Tod::none, TimeSel::wrap_jump},
        {"+tod@midnight", false, Tod::window, TimeSel::late_sol_jump},
    }};
    for (const Limit& l : kLimits) {
      const bool bounded = l.timeout || l.tod != Tod::none;
      ground(name, bounded ? EventClass::seq_bounded : EventClass::seq_unbounded, false, body, l);
    }
  }

  void once(const std::string& name, const CommandBody& body, bool nonfinite = false,
            EventClass cls = EventClass::seq_bounded) {
    ground(name, cls, nonfinite, body, Limit{"", false, Tod::none, TimeSel::same});
  }

  // Real-time zones placed relative to the running primitive (KRN-GAT-005), realisable only while
  // one runs. The truth is by construction, with the alphabet's own arc formula (not the gate's)
  // and the rule restated: the rest is the primitive from the latest pose, an arc shortened by the
  // straight-line distance the estimate moved since admission (never below zero).
  //   past the end  1.2 m beyond the end of that rest, along the direction of travel there:
  //                 within the 1.45 m reach (radius 0.05) — and, once the estimate has come
  //                 half-way, beyond reach of the same rest swept from where the primitive started;
  //   at the rover  on the latest pose: the rover stands in it;
  //   behind        1.6 m behind the latest pose, against the direction of travel: beyond reach
  //                 of the rest (the arcs here turn less than a quarter turn).
  // STEER and CAL_STEERING are not keep-out gated: the truth is "clear" for them.
  void realtime_zones() {
    enum class Where : std::uint8_t { past_end, at_rover, behind };
    for (const auto& [where, zname] : std::array<std::pair<Where, const char*>, 3>{{
             {Where::past_end, "KEEPOUT(rt, past the end)"},
             {Where::at_rover, "KEEPOUT(rt, at the rover)"},
             {Where::behind, "KEEPOUT(rt, behind)"},
         }}) {
      EventMeta meta;
      meta.cls = EventClass::uplink;
      meta.zone_on_rest = where != Where::behind;
      add(zname, meta, [where = where](const Node& n, const Stamp& /*at*/, EventBody& b) {
        const auto* m = std::get_if<Moving>(&n.state.mode);
        if (m == nullptr || !n.state.pose) return false;
        const Pose2 now = *n.state.pose;
        const Primitive& p = m->primitive;
        const double dir = p.kind == PrimitiveKind::arc && p.length_m < 0.0 ? -1.0 : 1.0;
        Keepout z{now.x_m, now.y_m, 0.05};
        switch (where) {
          case Where::past_end: {
            Pose2 end = now;
            if (p.kind == PrimitiveKind::arc) {
              const double moved = std::hypot(now.x_m - m->start_pose.x_m, now.y_m - m->start_pose.y_m);
              const double rest = std::copysign(std::max(0.0, std::fabs(p.length_m) - moved), p.length_m);
              end = along_arc(now, p.curvature_per_m, rest);
            }
            z.x_m = end.x_m + dir * 1.2 * std::cos(end.heading_rad);
            z.y_m = end.y_m + dir * 1.2 * std::sin(end.heading_rad);
            break;
          }
          case Where::at_rover: break;
          case Where::behind:
            z.x_m = now.x_m - dir * 1.6 * std::cos(now.heading_rad);
            z.y_m = now.y_m - dir * 1.6 * std::sin(now.heading_rad);
            break;
        }
        GroundCommand c;
        c.id = next_id(n);
        c.body = KeepoutAddCmd{z};
        b = c;
        return true;
      });
    }
  }

  void ground_commands() {
    const std::array<std::pair<const char*, DrivingMode>, 4> arc_modes = {{
        {"directed", DrivingMode::directed},
        {"visodom", DrivingMode::visodom},
        {"guarded", DrivingMode::guarded},
        {"guarded_visodom", DrivingMode::guarded_visodom},
    }};
    for (const auto& [mname, mode] : arc_modes) {
      mobility(std::string("ARC(") + mname + ",fwd)",
               ArcCmd{kArcCurvature_per_m, kArcLength_m, mode});
      mobility(std::string("ARC(") + mname + ",back)",
               ArcCmd{kArcCurvature_per_m, -kArcLength_m, mode});
    }
    mobility("TURN(0.5)", TurnInPlaceCmd{0.5});
    mobility("STEER(0.3)", SteerCmd{{0.3, 0.3, -0.3, -0.3}});
    mobility("CAL_STEERING", CalSteeringCmd{});
    const std::array<std::pair<const char*, DrivingMode>, 4> goto_modes = {{
        {"blind_goto", DrivingMode::blind_goto},
        {"visodom_goto", DrivingMode::visodom_goto},
        {"autonav", DrivingMode::autonav},
        {"autonav_visodom", DrivingMode::autonav_visodom},
    }};
    for (const auto& [mname, mode] : goto_modes) {
      mobility(std::string("GOTO(") + mname + ")", GoToWaypointCmd{10.0, 0.0, 1.0, mode});
    }
    mobility("TURN_TO_ROCK", TurnToRockCmd{-1.0, 1.0});

    // TOD limit edge cases: a limit outside the sol, an empty window.
    for (const auto& [name, body] : std::array<std::pair<const char*, CommandBody>, 2>{{
             {"ARC(directed,fwd)",
              ArcCmd{kArcCurvature_per_m, kArcLength_m, DrivingMode::directed}},
             {"GOTO(autonav)", GoToWaypointCmd{10.0, 0.0, 1.0, DrivingMode::autonav}},
         }}) {
      ground(name, EventClass::seq_bounded, false, body,
             Limit{"+tod_invalid", false, Tod::invalid, TimeSel::same});
      ground(name, EventClass::seq_bounded, false, body,
             Limit{"+tod_empty", false, Tod::empty, TimeSel::same});
    }

    // Invalid mobility commands (refused at once, whatever the mode).
    // ARC in every path-selection mode and GO_TO_WAYPOINT in every mode without it are refused.
    once("ARC(blind_goto)", ArcCmd{0.0, 1.0, DrivingMode::blind_goto});
    once("ARC(visodom_goto)", ArcCmd{0.0, 1.0, DrivingMode::visodom_goto});
    once("ARC(autonav)", ArcCmd{0.0, 1.0, DrivingMode::autonav});
    once("ARC(autonav_visodom)", ArcCmd{0.0, 1.0, DrivingMode::autonav_visodom});
    once("GOTO(visodom)", GoToWaypointCmd{10.0, 0.0, 1.0, DrivingMode::visodom});
    once("GOTO(guarded)", GoToWaypointCmd{10.0, 0.0, 1.0, DrivingMode::guarded});
    once("GOTO(guarded_visodom)", GoToWaypointCmd{10.0, 0.0, 1.0, DrivingMode::guarded_visodom});
    once("ARC(k=2)", ArcCmd{2.0, 1.0, DrivingMode::directed});
    once("ARC(len=25)", ArcCmd{0.0, 25.0, DrivingMode::directed});
    once("ARC(len=NaN)", ArcCmd{0.0, kNaN, DrivingMode::directed}, true);
    once("ARC(k=inf)", ArcCmd{kInf, 1.0, DrivingMode::guarded}, true);
    once("TURN(7)", TurnInPlaceCmd{7.0});
    once("TURN(NaN)", TurnInPlaceCmd{kNaN}, true);
    once("STEER(2.0)", SteerCmd{{2.0, 0.0, 0.0, 0.0}});
    once("STEER(NaN)", SteerCmd{{0.0, kNaN, 0.0, 0.0}}, true);
    once("GOTO(directed)", GoToWaypointCmd{10.0, 0.0, 1.0, DrivingMode::directed});
    once("GOTO(tol=-1)", GoToWaypointCmd{10.0, 0.0, -1.0, DrivingMode::autonav});
    once("GOTO(x=NaN)", GoToWaypointCmd{kNaN, 0.0, 1.0, DrivingMode::autonav}, true);
    once("GOTO(tol=inf)", GoToWaypointCmd{10.0, 0.0, kInf, DrivingMode::blind_goto}, true);
    once("TURN_TO_ROCK(min>max)", TurnToRockCmd{1.0, -1.0});
    once("TURN_TO_ROCK(4rad)", TurnToRockCmd{-4.0, 4.0});
    once("TURN_TO_ROCK(NaN)", TurnToRockCmd{kNaN, 1.0}, true);

    // Not motion.
    once("STOP_DRIVING", StopDrivingCmd{}, false, EventClass::stop);
    once("CLEAR_MOTION_ERROR", ClearMotionErrorCmd{}, false, EventClass::clear);
    // KEEPOUT is a real-time command (SPEC.md): delivered at any time, whatever runs.
    once("KEEPOUT(add near)", KeepoutAddCmd{kNearZone}, false, EventClass::uplink);
    once("KEEPOUT(add far)", KeepoutAddCmd{kFarZone}, false, EventClass::uplink);
    once("KEEPOUT(add NaN)", KeepoutAddCmd{Keepout{kNaN, 0.0, 1.0}}, true, EventClass::uplink);
    once("KEEPOUT(add r=0)", KeepoutAddCmd{Keepout{5.0, 5.0, 0.0}}, false, EventClass::uplink);
    once("KEEPOUT(clear)", KeepoutClearCmd{}, false, EventClass::uplink);
    realtime_zones();
    // The add that fills the table: delivered to the member of the node's class whose table
    // has exactly one free slot (the extra zones are far ones, so the class is unchanged).
    {
      EventMeta meta;
      meta.cls = EventClass::uplink;
      add(
          "KEEPOUT(add far, last slot)", meta,
          [](const Node& n, const Stamp& /*at*/, EventBody& b) {
            GroundCommand c;
            c.id = next_id(n);
            c.body = KeepoutAddCmd{kFarZone};
            b = c;
            return true;
          },
          [](Node& pre) {
            KernelState& s = pre.state;
            if (s.keepout_count == 0U || s.keepout_count >= kMaxKeepouts) return false;
            while (s.keepout_count + 1U < kMaxKeepouts) {
              s.keepouts[s.keepout_count] = kFarZone;
              s.keepout_count = static_cast<std::uint8_t>(s.keepout_count + 1U);
            }
            return true;
          });
    }
    once("SET_PARAMS(A)", SetParamsCmd{opt.profile_a});
    once("SET_PARAMS(B)", SetParamsCmd{opt.profile_b});
    {
      KernelParams bad = opt.profile_a;
      bad.tilt_limit_deg = 90.0;
      once("SET_PARAMS(tilt=90)", SetParamsCmd{bad});
      KernelParams nan = opt.profile_a;
      nan.max_turn_deg = kNaN;
      once("SET_PARAMS(NaN)", SetParamsCmd{nan}, true);
    }
  }

  // ---- proposals ---------------------------------------------------------------------------

  // What a proposal is relative to: the active command's arc (curvature, remaining length,
  // step limit), or a default goal-like context.
  struct ArcContext {
    double curvature = 0.0;
    double remaining = kArcLength_m;
    double step_limit = 20.0;
    bool arc_command = false;
    double turned = 0.0;  // TURN_TO_A_ROCK: the turns admitted so far and the commanded wedge
    double wedge_min = 0.0;
    double wedge_max = 0.0;
  };
  static ArcContext context(const Node& n) {
    ArcContext c;
    const ActiveCommand* a = active_command(n.state.mode);
    const Limits& l = n.state.limits;
    if (a == nullptr) return c;
    c.step_limit = steps_between_images(a->mode) ? l.max_image_step_m : l.max_blind_step_m;
    if (a->kind == CommandKind::arc) {
      c.arc_command = true;
      c.curvature = a->curvature_per_m;
      c.remaining = a->remaining_m;
    } else {
      c.remaining = kGotoStep_m;
    }
    c.turned = a->turned_rad;
    c.wedge_min = a->wedge_min_rad;
    c.wedge_max = a->wedge_max_rad;
    return c;
  }

  void proposal(const std::string& name, bool nonfinite, bool nonfinite_map,
                std::function<Primitive(const ArcContext&)> prim, const GoodnessMap& map) {
    EventMeta meta;
    meta.cls = EventClass::proposal;
    meta.nonfinite = nonfinite;
    meta.nonfinite_map = nonfinite_map;
    auto shared_map = std::make_shared<const GoodnessMap>(map);
    add(name, meta,
        [prim = std::move(prim), shared_map](const Node& n, const Stamp&, EventBody& b) {
          Proposal p;
          p.primitive = prim(context(n));
          p.map = *shared_map;
          b = p;
          return true;
        });
  }

  void proposals() {
    const GoodnessMap good = uniform_map(255);
    const auto sgn = [](double v) { return v < 0.0 ? -1.0 : 1.0; };
    const auto full = [sgn](const ArcContext& c) {
      return Primitive::arc(c.curvature,
                            sgn(c.remaining) * std::min(std::fabs(c.remaining), c.step_limit));
    };
    const auto turn = [](const ArcContext&) { return Primitive::turn(0.5); };
    proposal("PROP(arc rest)", false, false, full, good);
    proposal(
        "PROP(arc half)", false, false,
        [sgn](const ArcContext& c) {
          return Primitive::arc(
              c.curvature, sgn(c.remaining) * 0.5 * std::min(std::fabs(c.remaining), c.step_limit));
        },
        good);
    proposal(
        "PROP(arc other k)", false, false,
        [full](const ArcContext& c) {
          Primitive p = full(c);
          p.curvature_per_m = c.curvature + 0.25;
          return p;
        },
        good);
    proposal(
        "PROP(arc reversed)", false, false,
        [full](const ArcContext& c) {
          Primitive p = full(c);
          p.length_m = -p.length_m;
          return p;
        },
        good);
    proposal(
        "PROP(arc beyond step)", false, false,
        [sgn](const ArcContext& c) {
          // Beyond the mode's step limit; for a commanded arc, still within its remainder
          // when the remainder allows (so only the envelope can refuse it).
          const double want = c.step_limit + 0.2;
          const double len = c.arc_command ? std::min(want, std::fabs(c.remaining)) : want;
          return Primitive::arc(c.curvature, sgn(c.remaining) * len);
        },
        good);
    proposal(
        "PROP(arc k=1.5)", false, false, [](const ArcContext&) { return Primitive::arc(1.5, 0.5); },
        good);
    proposal(
        "PROP(arc len=NaN)", true, false,
        [](const ArcContext& c) { return Primitive::arc(c.curvature, kNaN); }, good);
    proposal(
        "PROP(arc k=inf)", true, false,
        [](const ArcContext& c) { return Primitive::arc(kInf, std::fabs(c.remaining)); }, good);
    proposal("PROP(turn 0.5)", false, false, turn, good);
    proposal(
        "PROP(turn 7)", false, false, [](const ArcContext&) { return Primitive::turn(7.0); }, good);
    proposal(
        "PROP(turn NaN)", true, false, [](const ArcContext&) { return Primitive::turn(kNaN); },
        good);
    proposal(
        "PROP(steer)", false, false,
        [](const ArcContext&) {
          return Primitive::steer({0.1, 0.1, 0.1, 0.1});
        },
        good);
    proposal(
        "PROP(cal)", false, false, [](const ArcContext&) { return Primitive::cal_steering(); },
        good);

    // Map variants with the primitives that fit (the arc rest and the turn).
    GoodnessMap bad = uniform_map(0);
    GoodnessMap unknown = uniform_map(255);
    unknown.known_rows.fill(0U);
    GoodnessMap malformed = uniform_map(255);
    malformed.cell_m = 0.0;
    GoodnessMap nan_origin = uniform_map(255);
    nan_origin.origin_x_m = kNaN;
    // A 3 × 3 snapshot around the origin: a 0.5 m step leaves it (unknown terrain beyond).
    const GoodnessMap small = uniform_map(255, -0.3, -0.3, 3, 3, 0.2);
    const std::array<std::tuple<const char*, const GoodnessMap*, bool>, 5> maps = {{
        {"bad", &bad, false},
        {"unknown", &unknown, false},
        {"malformed", &malformed, false},
        {"NaN origin", &nan_origin, true},
        {"small", &small, false},
    }};
    for (const auto& [mname, m, nan] : maps) {
      proposal(std::string("PROP(arc rest, map ") + mname + ")", false, nan, full, *m);
      proposal(std::string("PROP(turn 0.5, map ") + mname + ")", false, nan, turn, *m);
    }
    // Snapshots that are not square (rows run along y, columns along x). Wide: 3 rows × 20
    // columns from (−0.3, −0.3), a bad column at x ∈ [0.3, 0.5) that every forward step crosses
    // (a gate reading the column range from the row count never scans it). Tall: 20 rows × 3
    // columns: every forward step leaves it through its east edge.
    GoodnessMap wide = uniform_map(255, -0.3, -0.3, 20, 3, 0.2);
    for (std::size_t r = 0; r < 3; ++r) wide.set(r, 3, 0);
    const GoodnessMap tall = uniform_map(255, -0.3, -0.3, 3, 20, 0.2);
    proposal("PROP(arc rest, map wide, obstacle past col 2)", false, false, full, wide);
    proposal("PROP(arc rest, map tall)", false, false, full, tall);

    // TURN_TO_A_ROCK against what is left of its wedge (KRN-ADM-004): exactly to either edge,
    // and 1e-9 rad past it (inside the wedge on its own once something has been turned).
    for (const bool upper : {true, false}) {
      for (const double past : {0.0, 1e-9}) {
        const std::string nm = std::string("PROP(turn ") + (past > 0.0 ? "past" : "to") + " the " +
                               (upper ? "upper" : "lower") + " wedge edge)";
        proposal(
            nm, false, false,
            [upper, past](const ArcContext& c) {
              const double edge = upper ? c.wedge_max : c.wedge_min;
              return Primitive::turn(edge - c.turned + (upper ? past : -past));
            },
            good);
      }
    }
  }

  // ---- sensor samples ----------------------------------------------------------------------

  enum class Att : std::uint8_t { ok, tilt, north, tilt_north, nan, invalid, nonunit, inf };
  enum class Susp : std::uint8_t { ok, rocker, bogie, nan };
  enum class Cur : std::uint8_t { ok, drive_over, steer_over, nan, inf };
  enum class PoseV : std::uint8_t { ok, invalid, nan };
  struct SampleSpec {
    Att att = Att::ok;
    Susp susp = Susp::ok;
    Cur cur = Cur::ok;
    bool motor_bit = false;
    bool contact = false;
    PoseV pose = PoseV::ok;
  };

  static std::string sample_name(const SampleSpec& s) {
    std::string n;
    const auto part = [&n](const char* p) {
      if (!n.empty()) n += "+";
      n += p;
    };
    switch (s.att) {
      case Att::ok: break;
      case Att::tilt: part("tilt"); break;
      case Att::north: part("north"); break;
      case Att::tilt_north: part("tilt&north"); break;
      case Att::nan: part("attNaN"); break;
      case Att::invalid: part("attInvalid"); break;
      case Att::nonunit: part("attNonUnit"); break;
      case Att::inf: part("attInf"); break;
    }
    switch (s.susp) {
      case Susp::ok: break;
      case Susp::rocker: part("rocker"); break;
      case Susp::bogie: part("bogie"); break;
      case Susp::nan: part("suspNaN"); break;
    }
    switch (s.cur) {
      case Cur::ok: break;
      case Cur::drive_over: part("driveA"); break;
      case Cur::steer_over: part("steerA"); break;
      case Cur::nan: part("curNaN"); break;
      case Cur::inf: part("curInf"); break;
    }
    if (s.motor_bit) part("motfault");
    if (s.contact) part("csw");
    switch (s.pose) {
      case PoseV::ok: break;
      case PoseV::invalid: part("poseInvalid"); break;
      case PoseV::nan: part("poseNaN"); break;
    }
    return n.empty() ? "nominal" : n;
  }

  static std::pair<SensorSample, SampleTruth> realise_sample(const SampleSpec& s) {
    SensorSample x = nominal_sample();
    SampleTruth t;
    switch (s.att) {
      case Att::ok: break;
      case Att::tilt:
        x.q_SB = rolled(deg(40.0));
        t.tilt = true;
        break;
      case Att::north:
        x.q_SB = pitched(deg(-5.0));
        t.north = true;
        break;
      case Att::tilt_north:
        x.q_SB = pitched(deg(-40.0));
        t.tilt = t.north = true;
        break;
      case Att::nan:
        x.q_SB = Quaternion{kNaN, 0.0, 0.0, 0.0};
        t.untrusted = true;
        break;
      case Att::invalid:
        x.attitude_valid = false;
        t.untrusted = true;
        break;
      case Att::nonunit:
        x.q_SB = Quaternion{1.1, 0.0, 0.0, 0.0};
        t.untrusted = true;
        break;
      case Att::inf:
        x.q_SB = Quaternion{1.0, kInf, 0.0, 0.0};
        t.untrusted = true;
        break;
    }
    switch (s.susp) {
      case Susp::ok: break;
      case Susp::rocker:
        x.rocker_rad = deg(30.0);
        t.suspension = true;
        break;
      case Susp::bogie:
        x.bogie_right_rad = deg(-35.0);
        t.suspension = true;
        break;
      case Susp::nan:
        x.bogie_left_rad = kNaN;
        t.suspension = true;
        break;
    }
    switch (s.cur) {
      case Cur::ok: break;
      case Cur::drive_over:
        x.current_a[1] = 4.0;
        t.motor = true;
        break;
      case Cur::steer_over:
        x.current_a[8] = -2.5;
        t.motor = true;
        break;
      case Cur::nan:
        x.current_a[3] = kNaN;
        t.motor = true;
        break;
      case Cur::inf:
        x.current_a[9] = kInf;
        t.motor = true;
        break;
    }
    if (s.motor_bit) {
      x.motor_fault_bits = 1U << 4U;
      t.motor = true;
    }
    if (s.contact) {
      x.contact_switch = true;
      t.contact = true;
    }
    switch (s.pose) {
      case PoseV::ok: break;
      case PoseV::invalid: x.pose_valid = false; break;
      case PoseV::nan: x.pose.x_m = kNaN; break;
    }
    return {x, t};
  }

  static bool sample_nonfinite(const SampleSpec& s) {
    return s.att == Att::nan || s.att == Att::inf || s.susp == Susp::nan || s.cur == Cur::nan ||
           s.cur == Cur::inf || s.pose == PoseV::nan;
  }

  void sample(const SampleSpec& s, TimeSel time = TimeSel::same, const char* suffix = "") {
    auto [x, truth] = realise_sample(s);
    EventMeta meta;
    meta.cls = time == TimeSel::same ? EventClass::world : EventClass::tick;
    meta.time = time;
    meta.nonfinite = sample_nonfinite(s);
    meta.truth = truth;
    add("SAMPLE(" + sample_name(s) + ")" + suffix, meta,
        [x = x](const Node&, const Stamp&, EventBody& b) {
          b = x;
          return true;
        });
  }

  void samples() {
    sample(SampleSpec{});
    // Every single deviation, channel by channel.
    for (const Att a :
         {Att::tilt, Att::north, Att::tilt_north, Att::nan, Att::invalid, Att::nonunit, Att::inf}) {
      SampleSpec s;
      s.att = a;
      sample(s);
    }
    for (const Susp v : {Susp::rocker, Susp::bogie, Susp::nan}) {
      SampleSpec s;
      s.susp = v;
      sample(s);
    }
    for (const Cur c : {Cur::drive_over, Cur::steer_over, Cur::nan, Cur::inf}) {
      SampleSpec s;
      s.cur = c;
      sample(s);
    }
    {
      SampleSpec s;
      s.motor_bit = true;
      sample(s);
    }
    {
      SampleSpec s;
      s.contact = true;
      sample(s);
    }
    for (const PoseV p : {PoseV::invalid, PoseV::nan}) {
      SampleSpec s;
      s.pose = p;
      sample(s);
    }
    // Every pair of breached channels, so each priority between two reactive faults is exercised.
    const std::array<Att, 4> atts = {Att::tilt, Att::north, Att::nan, Att::invalid};
    const auto with_other = [this](SampleSpec s, int other) {
      switch (other) {
        case 0: s.susp = Susp::rocker; break;
        case 1: s.cur = Cur::drive_over; break;
        case 2: s.motor_bit = true; break;
        case 3: s.contact = true; break;
        default: break;
      }
      sample(s);
    };
    for (const Att a : atts) {
      for (int o = 0; o < 4; ++o) {
        SampleSpec s;
        s.att = a;
        with_other(s, o);
      }
    }
    for (int o1 = 0; o1 < 4; ++o1) {
      for (int o2 = o1 + 1; o2 < 4; ++o2) {
        SampleSpec s;
        switch (o1) {
          case 0: s.susp = Susp::rocker; break;
          case 1: s.cur = Cur::drive_over; break;
          case 2: s.motor_bit = true; break;
          default: break;
        }
        with_other(s, o2);
      }
    }
    // Everything at once.
    {
      SampleSpec s;
      s.att = Att::tilt_north;
      s.susp = Susp::rocker;
      s.cur = Cur::drive_over;
      s.motor_bit = true;
      s.contact = true;
      sample(s);
    }
    // The pose estimate half-way along a running arc (on the arc, heading along it), so that the
    // rest of the primitive is shorter than the whole (KRN-GAT-005). Only while an arc runs.
    {
      EventMeta meta;
      meta.cls = EventClass::world;
      meta.truth = SampleTruth{};
      add("SAMPLE(nominal, half-way along)", meta, [](const Node& n, const Stamp&, EventBody& b) {
        const auto* m = std::get_if<Moving>(&n.state.mode);
        if (m == nullptr || m->primitive.kind != PrimitiveKind::arc || m->primitive.length_m == 0.0) {
          return false;
        }
        SensorSample x = nominal_sample(
            along_arc(m->start_pose, m->primitive.curvature_per_m, m->primitive.length_m / 2.0));
        b = x;
        return true;
      });
    }
    // Samples exactly at a deadline: reactive faults against timing faults.
    for (const auto& [time, tag] : std::array<std::pair<TimeSel, const char*>, 3>{{
             {TimeSel::cmd_0, "@cmd_deadline"},
             {TimeSel::step_0, "@step_deadline"},
             {TimeSel::tod_0, "@tod_limit"},
         }}) {
      sample(SampleSpec{}, time, tag);
      SampleSpec tilt;
      tilt.att = Att::tilt;
      sample(tilt, time, tag);
    }
  }

  // ---- resources, reports, ticks -------------------------------------------------------------

  void resources() {
    const std::array<std::pair<const char*, Resource>, 4> rs = {{
        {"sw_enabled", Resource::sw_enabled},
        {"arb_granted", Resource::arb_granted},
        {"acm_ok_to_drive", Resource::acm_ok_to_drive},
        {"idd_stowed", Resource::idd_stowed},
    }};
    for (const auto& [rname, r] : rs) {
      for (const bool v : {true, false}) {
        EventMeta meta;
        meta.cls = EventClass::world;
        add(std::string("RESOURCE(") + rname + (v ? "=1)" : "=0)"), meta,
            [r = r, v](const Node&, const Stamp&, EventBody& b) {
              b = ResourceChange{r, v};
              return true;
            });
      }
    }
    EventMeta meta;
    meta.cls = EventClass::tick;
    meta.time = TimeSel::cmd_0;
    add("RESOURCE(arb_granted=0)@cmd_deadline", meta, [](const Node&, const Stamp&, EventBody& b) {
      b = ResourceChange{Resource::arb_granted, false};
      return true;
    });
  }

  void reports() {
    const std::array<std::pair<const char*, Report>, kReportCount> rs = {{
        {"primitive_done", Report::primitive_done},
        {"goal_reached", Report::goal_reached},
        {"nav_no_path", Report::nav_no_path},
        {"no_progress", Report::no_progress},
        {"visodom_failed", Report::visodom_failed},
        {"img_error", Report::img_error},
        {"sapp_error", Report::sapp_error},
        {"pot_bad", Report::pot_bad},
        {"tables_bad", Report::tables_bad},
        {"tables_ok", Report::tables_ok},
    }};
    for (const auto& [rname, r] : rs) {
      EventMeta meta;
      meta.cls = EventClass::world;
      add(std::string("REPORT(") + rname + ")", meta,
          [r = r](const Node&, const Stamp&, EventBody& b) {
            b = SubsystemReport{r};
            return true;
          });
    }
    for (const auto& [time, tag] : std::array<std::pair<TimeSel, const char*>, 2>{{
             {TimeSel::step_0, "@step_deadline"},
             {TimeSel::step_m1, "@step_deadline-1"},
         }}) {
      EventMeta meta;
      meta.cls = EventClass::tick;
      meta.time = time;
      add(std::string("REPORT(primitive_done)") + tag, meta,
          [](const Node&, const Stamp&, EventBody& b) {
            b = SubsystemReport{Report::primitive_done};
            return true;
          });
    }
  }

  void ticks() {
    const std::array<std::pair<TimeSel, const char*>, 11> ts = {{
        {TimeSel::same, "TICK"},
        {TimeSel::plus_8hz, "TICK(+125ms)"},
        {TimeSel::cmd_m1, "TICK(cmd_deadline-1)"},
        {TimeSel::cmd_0, "TICK(cmd_deadline)"},
        {TimeSel::cmd_p1, "TICK(cmd_deadline+1)"},
        {TimeSel::step_m1, "TICK(step_deadline-1)"},
        {TimeSel::step_0, "TICK(step_deadline)"},
        {TimeSel::step_p1, "TICK(step_deadline+1)"},
        {TimeSel::tod_m1, "TICK(tod_limit-1)"},
        {TimeSel::tod_0, "TICK(tod_limit)"},
        {TimeSel::tod_p1, "TICK(tod_limit+1)"},
    }};
    for (const auto& [time, tname] : ts) {
      EventMeta meta;
      meta.cls = EventClass::tick;
      meta.time = time;
      add(tname, meta, [](const Node&, const Stamp&, EventBody& b) {
        b = Tick{};
        return true;
      });
    }
  }
};

}  // namespace

std::string_view name(EventClass c) noexcept {
  switch (c) {
    case EventClass::seq_bounded: return "seq_bounded";
    case EventClass::seq_unbounded: return "seq_unbounded";
    case EventClass::stop: return "stop";
    case EventClass::clear: return "clear";
    case EventClass::uplink: return "uplink";
    case EventClass::proposal: return "proposal";
    case EventClass::world: return "world";
    case EventClass::tick: return "tick";
  }
  return "?";
}

FaultSet SampleTruth::expected_faults(const Limits& limits) const noexcept {
  FaultSet f;
  if (contact) f.add(FaultType::CSW);
  if (motor) f.add(FaultType::MOT);
  if (tilt || untrusted) f.add(FaultType::TILT);
  if (limits.north_check && (north || untrusted)) f.add(FaultType::NORTH);
  if (suspension) f.add(FaultType::SUSPENSION);
  return f;
}

KernelParams Options::default_profile_a() noexcept {
  KernelParams p = KernelParams::defaults();
  p.max_visodom_failures = 1.0;
  p.north_check_enabled = 0.0;
  p.drive_tables_enabled = 1.0;
  p.unknown_vetoes = 1.0;
  return p;
}

KernelParams Options::default_profile_b() noexcept {
  KernelParams p = default_profile_a();
  p.north_check_enabled = 1.0;
  p.drive_tables_enabled = 0.0;
  p.unknown_vetoes = 0.0;
  return p;
}

std::vector<EventSpec> make_alphabet(const Options& options) {
  Builder b{options, {}};
  b.ground_commands();
  b.proposals();
  b.samples();
  b.resources();
  b.reports();
  b.ticks();
  return std::move(b.out);
}

bool realise(const EventSpec& spec, const Node& node, Node& pre, Event& event) {
  pre = node;
  if (spec.member && !spec.member(pre)) return false;
  const std::optional<Stamp> at = stamp_for(pre, spec.meta.time);
  if (!at) return false;
  event.at = *at;
  return spec.body(pre, *at, event.body);
}

}  // namespace mer::kernel::exhaustive
