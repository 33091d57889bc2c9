// Breadth-first exploration of the kernel's abstract state space (explorer.hpp).
#include "explorer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <ostream>
#include <sstream>
#include <unordered_map>

#include "invariants.hpp"

namespace mer::kernel::exhaustive {

namespace {

// ---- the abstract key ----------------------------------------------------------------------
//
// Fields, in packing order (width in bits):
//   mode 2 | latched fault 5 | NORTH on 1 | tables on 1 | unknown vetoes 1 | max Visodom 5 |
//   sw, ARB, ACM, IDD, tables OK 1 each | keep-outs: bucket 2 (0 none, 1 some, 2 full) + near 1
//   + rover disc at the origin within reach of one 1 | pose known 1 |
//   active: kind 3 | driving mode 3 | timeout 1 | TOD-limited 1 | TOD window across midnight 1 |
//           deadline wraps 2^32 1 | timed out 1 | outside TOD window 1 | Visodom failures 3 |
//           arc forward 1 | stepped-arc progress 2 (0 no step driven before, 1 some, 2 n/a) |
//           TURN_TO_A_ROCK turned some 1 |
//   moving: primitive kind 2 | step deadline wraps 1 | step timed out 1 | arc done after it 1 |
//           pose moved since admission 1
struct Packer {
  AbstractKey key = 0;
  unsigned shift = 0;
  void put(std::uint64_t v, unsigned bits) {
    key |= (v & ((std::uint64_t{1} << bits) - 1U)) << shift;
    shift += bits;
  }
};

struct Unpacker {
  AbstractKey key;
  unsigned shift = 0;
  std::uint64_t get(unsigned bits) {
    const std::uint64_t v = (key >> shift) & ((std::uint64_t{1} << bits) - 1U);
    shift += bits;
    return v;
  }
};

constexpr double kStepTolerance_m = 1e-6;
constexpr double kNearRadius_m = 10.0;  // a zone this close to the origin can meet a step

bool wraps(std::uint32_t start, std::uint32_t span) {
  return span > 0U && start > 0xFFFFFFFFU - span;
}

bool in_tod_window(SolTimeMs now, SolTimeMs start, SolTimeMs limit) {
  return start <= limit ? (start <= now && now < limit) : (start <= now || now < limit);
}

bool deadline_selector(TimeSel t) {
  switch (t) {
    case TimeSel::cmd_0:
    case TimeSel::cmd_p1:
    case TimeSel::step_0:
    case TimeSel::step_p1:
    case TimeSel::tod_0:
    case TimeSel::tod_p1: return true;
    case TimeSel::same:
    case TimeSel::plus_8hz:
    case TimeSel::cmd_m1:
    case TimeSel::step_m1:
    case TimeSel::tod_m1:
    case TimeSel::wrap_jump:
    case TimeSel::late_sol_jump: return false;
  }
  return false;
}

std::uint8_t outcome_label(Outcome o) {
  return static_cast<std::uint8_t>(1U + static_cast<unsigned>(o));
}

}  // namespace

AbstractKey abstract_key(const Node& n) noexcept {
  const KernelState& s = n.state;
  Packer p;
  p.put(s.mode.index(), 2);
  const auto* latched = std::get_if<Latched>(&s.mode);
  p.put(latched != nullptr ? static_cast<unsigned>(latched->fault) : 0U, 5);
  p.put(s.limits.north_check ? 1U : 0U, 1);
  p.put(s.limits.drive_tables_enabled ? 1U : 0U, 1);
  p.put(s.limits.unknown_vetoes ? 1U : 0U, 1);
  p.put(std::min<std::uint32_t>(s.limits.max_visodom_failures, 31U), 5);
  const Resources& r = s.resources;
  p.put(r.sw_enabled, 1);
  p.put(r.arb_granted, 1);
  p.put(r.acm_ok_to_drive, 1);
  p.put(r.idd_stowed, 1);
  p.put(r.tables_ok, 1);
  const unsigned bucket = s.keepout_count == 0U ? 0U : s.keepout_count >= kMaxKeepouts ? 2U : 1U;
  bool near = false;
  bool stands_in = false;
  for (std::size_t i = 0; i < s.keepout_count && i < kMaxKeepouts; ++i) {
    const double d = std::hypot(s.keepouts[i].x_m, s.keepouts[i].y_m);
    near = near || d <= kNearRadius_m;
    stands_in = stands_in ||
                d <= s.limits.rover_disc_radius_m + s.keepouts[i].radius_m + s.limits.keepout_margin_m;
  }
  p.put(bucket, 2);
  p.put(near, 1);
  p.put(stands_in, 1);
  p.put(s.pose.has_value(), 1);
  const ActiveCommand* cmd = active_command(s.mode);
  if (cmd != nullptr) {
    p.put(static_cast<unsigned>(cmd->kind), 3);
    p.put(static_cast<unsigned>(cmd->mode), 3);
    p.put(cmd->timeout_ms > 0U, 1);
    p.put(cmd->tod_limited, 1);
    p.put(cmd->tod_limited && cmd->tod_limit_ms < cmd->tod_start_ms, 1);
    p.put(wraps(cmd->started_ms, cmd->timeout_ms), 1);
    p.put(cmd->timeout_ms > 0U &&
              static_cast<std::uint32_t>(n.now.t_ms - cmd->started_ms) >= cmd->timeout_ms,
          1);
    p.put(cmd->tod_limited && !in_tod_window(n.now.tod_ms, cmd->tod_start_ms, cmd->tod_limit_ms),
          1);
    p.put(std::min<std::uint32_t>(cmd->visodom_failures, 7U), 3);
    const bool stepped_arc = cmd->kind == CommandKind::arc && steps_between_images(cmd->mode);
    p.put(cmd->kind == CommandKind::arc && cmd->remaining_m > 0.0, 1);
    // Stationary: has a step been driven yet? Moving: is this the first step (steps counts the
    // admitted ones, this one included)?
    const std::uint32_t driven = std::holds_alternative<Moving>(s.mode) ? 1U : 0U;
    p.put(!stepped_arc ? 2U : cmd->steps <= driven ? 0U : 1U, 2);
    p.put(cmd->kind == CommandKind::turn_to_rock && cmd->turned_rad != 0.0, 1);
  } else {
    p.put(0, 3 + 3 + 1 + 1 + 1 + 1 + 1 + 1 + 3 + 1 + 2 + 1);
  }
  if (const auto* m = std::get_if<Moving>(&s.mode)) {
    p.put(static_cast<unsigned>(m->primitive.kind), 2);
    p.put(wraps(m->step_started_ms, m->step_timeout_ms), 1);
    p.put(static_cast<std::uint32_t>(n.now.t_ms - m->step_started_ms) >= m->step_timeout_ms, 1);
    const bool done_after =
        m->cmd.kind == CommandKind::arc &&
        std::fabs(m->cmd.remaining_m - m->primitive.length_m) <= kStepTolerance_m;
    p.put(done_after, 1);
    const bool moved = s.pose.has_value() &&
                       (s.pose->x_m != m->start_pose.x_m || s.pose->y_m != m->start_pose.y_m);
    p.put(moved, 1);
  }
  return p.key;
}

ModeId key_mode(AbstractKey key) noexcept { return static_cast<ModeId>(key & 3U); }

KeyFields decode(AbstractKey key) noexcept {
  Unpacker u{key};
  KeyFields k;
  k.mode = static_cast<ModeId>(u.get(2));
  k.latched_fault = static_cast<FaultType>(u.get(5));
  k.north_check = u.get(1) != 0U;
  k.tables_enabled = u.get(1) != 0U;
  k.unknown_vetoes = u.get(1) != 0U;
  k.max_visodom_failures = static_cast<std::uint8_t>(u.get(5));
  k.sw_enabled = u.get(1) != 0U;
  k.arb_granted = u.get(1) != 0U;
  k.acm_ok_to_drive = u.get(1) != 0U;
  k.idd_stowed = u.get(1) != 0U;
  k.tables_ok = u.get(1) != 0U;
  k.keepouts = static_cast<std::uint8_t>(u.get(2));
  k.near_keepout = u.get(1) != 0U;
  k.stands_in = u.get(1) != 0U;
  k.pose_known = u.get(1) != 0U;
  k.kind = static_cast<CommandKind>(u.get(3));
  k.driving_mode = static_cast<DrivingMode>(u.get(3));
  k.has_timeout = u.get(1) != 0U;
  k.tod_limited = u.get(1) != 0U;
  k.tod_across_midnight = u.get(1) != 0U;
  k.deadline_wraps = u.get(1) != 0U;
  k.timed_out = u.get(1) != 0U;
  k.tod_out = u.get(1) != 0U;
  k.visodom_failures = static_cast<std::uint8_t>(u.get(3));
  k.arc_forward = u.get(1) != 0U;
  k.arc_progress = static_cast<std::uint8_t>(u.get(2));
  k.rock_turned = u.get(1) != 0U;
  k.primitive = static_cast<PrimitiveKind>(u.get(2));
  k.step_wraps = u.get(1) != 0U;
  k.step_timed_out = u.get(1) != 0U;
  k.last_step = u.get(1) != 0U;
  k.pose_moved = u.get(1) != 0U;
  return k;
}

std::string describe(AbstractKey key) {
  const KeyFields k = decode(key);
  std::ostringstream os;
  os << name(k.mode);
  if (k.mode == ModeId::latched) os << "(" << name(k.latched_fault) << ")";
  os << " params[north=" << k.north_check << " tables=" << k.tables_enabled
     << " unknown_vetoes=" << k.unknown_vetoes << " visodom_max=" << int{k.max_visodom_failures}
     << "]";
  os << " res[sw=" << k.sw_enabled << " arb=" << k.arb_granted << " acm=" << k.acm_ok_to_drive
     << " idd=" << k.idd_stowed << " tables_ok=" << k.tables_ok << "]";
  os << " keepouts="
     << (k.keepouts == 0U   ? "none"
         : k.keepouts == 1U ? "some"
                            : "full")
     << (k.near_keepout ? "(near)" : "") << (k.stands_in ? "(stands in one)" : "");
  os << " pose=" << (k.pose_known ? "known" : "unknown");
  if (k.mode == ModeId::stationary || k.mode == ModeId::moving) {
    static constexpr std::array<const char*, 6> kKinds = {"arc", "turn", "steer",
                                                          "cal", "goto", "rock"};
    static constexpr std::array<const char*, 8> kModes = {
        "directed", "visodom",         "blind_goto", "visodom_goto",
        "guarded",  "guarded_visodom", "autonav",    "autonav_visodom"};
    const auto kind = static_cast<std::size_t>(k.kind);
    const auto dmode = static_cast<std::size_t>(k.driving_mode);
    os << " cmd[" << (kind < kKinds.size() ? kKinds[kind] : "?") << " "
       << (dmode < kModes.size() ? kModes[dmode] : "?");
    if (k.kind == CommandKind::arc) os << (k.arc_forward ? " fwd" : " back");
    if (k.has_timeout) os << " timeout";
    if (k.tod_limited) os << (k.tod_across_midnight ? " tod(midnight)" : " tod");
    if (k.deadline_wraps) os << " wraps";
    if (k.timed_out) os << " timed_out";
    if (k.tod_out) os << " tod_out";
    os << " visodom_failures=" << int{k.visodom_failures};
    if (k.arc_progress != 2U) os << (k.arc_progress == 0U ? " full" : " partial");
    if (k.rock_turned) os << " turned";
    os << "]";
    if (k.mode == ModeId::moving) {
      static constexpr std::array<const char*, 4> kPrims = {"arc", "turn", "steer", "cal"};
      os << " prim[" << kPrims[static_cast<std::size_t>(k.primitive) & 3U]
         << (k.step_wraps ? " step_wraps" : "") << (k.step_timed_out ? " step_timed_out" : "")
         << (k.last_step ? " last" : "") << (k.pose_moved ? " moved" : "") << "]";
    }
  }
  return os.str();
}

// ---- labels --------------------------------------------------------------------------------

std::uint32_t Labels::pack() const noexcept {
  std::uint32_t w = 0;
  w |= admit ? 1U : 0U;
  w |= (stop ? 1U : 0U) << 1U;
  w |= (veto ? 1U : 0U) << 2U;
  w |= (nonfinite ? 1U : 0U) << 3U;
  w |= (progress ? 1U : 0U) << 4U;
  w |= static_cast<std::uint32_t>(fault & 31U) << 5U;
  w |= static_cast<std::uint32_t>(fclass & 3U) << 10U;
  w |= static_cast<std::uint32_t>(cmp_new & 7U) << 12U;
  w |= static_cast<std::uint32_t>(cmp_act & 7U) << 15U;
  w |= (zone_ahead ? 1U : 0U) << 18U;
  w |= (breach ? 1U : 0U) << 19U;
  w |= (due ? 1U : 0U) << 20U;
  return w;
}

Labels Labels::unpack(std::uint32_t w) noexcept {
  Labels l;
  l.admit = (w & 1U) != 0U;
  l.stop = ((w >> 1U) & 1U) != 0U;
  l.veto = ((w >> 2U) & 1U) != 0U;
  l.nonfinite = ((w >> 3U) & 1U) != 0U;
  l.progress = ((w >> 4U) & 1U) != 0U;
  l.fault = static_cast<std::uint8_t>((w >> 5U) & 31U);
  l.fclass = static_cast<std::uint8_t>((w >> 10U) & 3U);
  l.cmp_new = static_cast<std::uint8_t>((w >> 12U) & 7U);
  l.cmp_act = static_cast<std::uint8_t>((w >> 15U) & 7U);
  l.zone_ahead = ((w >> 18U) & 1U) != 0U;
  l.breach = ((w >> 19U) & 1U) != 0U;
  l.due = ((w >> 20U) & 1U) != 0U;
  return l;
}

Labels labels_of(const Node& pre, const Event& event, const EventMeta& meta,
                 const StepResult& result) noexcept {
  Labels l;
  const ActiveCommand* before = active_command(pre.state.mode);
  const auto* g = std::get_if<GroundCommand>(&event.body);
  for (const Action& a : result.actions) {
    if (std::holds_alternative<AdmitMotion>(a)) l.admit = true;
    if (std::holds_alternative<StopAllMotors>(a)) l.stop = true;
    if (std::holds_alternative<Veto>(a)) l.veto = true;
    if (const auto* f = std::get_if<FaultRaised>(&a)) {
      l.fault = static_cast<std::uint8_t>(1U + static_cast<unsigned>(f->type));
      l.fclass = f->cls == FaultClass::goal ? 1U : 2U;
    }
    if (const auto* c = std::get_if<Completion>(&a)) {
      if (g != nullptr && c->command == g->id) l.cmp_new = outcome_label(c->outcome);
      if (before != nullptr && c->command == before->id) l.cmp_act = outcome_label(c->outcome);
    }
  }
  l.nonfinite = meta.nonfinite || meta.nonfinite_map;
  l.progress = before != nullptr && deadline_selector(meta.time);
  const auto* moving = std::get_if<Moving>(&pre.state.mode);
  l.zone_ahead = moving != nullptr && meta.zone_on_rest.value_or(false) &&
                 (moving->primitive.kind == PrimitiveKind::arc ||
                  moving->primitive.kind == PrimitiveKind::turn_in_place);
  l.breach = before != nullptr && meta.truth.has_value() &&
             !meta.truth->expected_faults(pre.state.limits).empty();
  l.due = before != nullptr && !due_timing_faults(pre.state, event.at).empty();
  return l;
}

bool Edge::operator<(const Edge& o) const noexcept {
  if (cls != o.cls) return cls < o.cls;
  if (to != o.to) return to < o.to;
  return labels < o.labels;
}
bool Edge::operator==(const Edge& o) const noexcept {
  return cls == o.cls && to == o.to && labels == o.labels;
}

// ---- the search ----------------------------------------------------------------------------

std::vector<std::string> Result::trace_to(std::uint32_t state) const {
  std::vector<std::string> t;
  while (state != 0U && state < parent.size()) {
    t.push_back(event_names[parent[state].second]);
    state = parent[state].first;
  }
  std::reverse(t.begin(), t.end());
  return t;
}

Result explore(const Options& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Result res;
  const std::vector<EventSpec> alphabet = make_alphabet(options);
  res.alphabet = alphabet.size();
  for (const EventSpec& e : alphabet) res.event_names.push_back(e.name);

  const auto violation = [&](const std::string& inv, const std::string& detail,
                             std::vector<std::string> trace) {
    ++res.violation_count;
    if (res.violations.size() < options.max_violations_kept)
      res.violations.push_back({inv, detail, std::move(trace)});
  };

  std::optional<KernelState> init = initial_state(options.profile_a);
  if (!init) {
    violation("setup", "profile A is not a valid parameter set", {});
    return res;
  }
  std::vector<Node> nodes;
  std::unordered_map<AbstractKey, std::uint32_t> index;
  nodes.push_back(Node{*init, options.start});
  res.keys.push_back(abstract_key(nodes[0]));
  res.parent.emplace_back(0U, 0U);
  index.emplace(res.keys[0], 0U);

  std::vector<Edge> edges;
  for (std::uint32_t i = 0; i < nodes.size(); ++i) {
    edges.clear();
    const Node here = nodes[i];  // copy: `nodes` may grow below
    for (std::uint32_t e = 0; e < alphabet.size(); ++e) {
      const EventSpec& spec = alphabet[e];
      Node pre;
      Event ev;
      if (!realise(spec, here, pre, ev)) continue;
      const StepResult r = step(pre.state, ev);
      ++res.transitions;
      res.max_actions = std::max(res.max_actions, r.actions.size());

      for (const Finding& f : check_transition(pre.state, ev, spec.meta, r.state, r.actions)) {
        std::vector<std::string> trace = res.trace_to(i);
        trace.push_back(spec.name);
        violation(f.invariant, f.detail + " — in " + describe(res.keys[i]), std::move(trace));
      }
      for (const Action& a : r.actions) {
        if (const auto* f = std::get_if<FaultRaised>(&a))
          ++res.fault_reach[static_cast<std::size_t>(f->type)];
        if (const auto* v = std::get_if<Veto>(&a))
          ++res.veto_reach[static_cast<std::size_t>(v->reason)];
        if (const auto* c = std::get_if<Completion>(&a))
          ++res.outcome_reach[static_cast<std::size_t>(c->outcome)];
      }

      const Node next{r.state, ev.at};
      const AbstractKey key = abstract_key(next);
      auto [it, inserted] = index.emplace(key, static_cast<std::uint32_t>(nodes.size()));
      if (inserted) {
        if (nodes.size() >= options.max_states) {
          violation("bound", "more than max_states abstract states", {});
          res.seconds =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          return res;
        }
        nodes.push_back(next);
        res.keys.push_back(key);
        res.parent.emplace_back(i, e);
      }
      edges.push_back(Edge{it->second, labels_of(pre, ev, spec.meta, r).pack(), spec.meta.cls});
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    res.edges += edges.size();
    res.out.push_back(edges);
  }
  res.states = nodes.size();
  for (const AbstractKey k : res.keys) ++res.mode_reach[static_cast<std::size_t>(key_mode(k))];

  // I10: every reachable state can get back to Idle (reverse reachability from the Idle states).
  std::vector<std::vector<std::uint32_t>> rev(res.states);
  for (std::uint32_t s = 0; s < res.states; ++s) {
    for (const Edge& e : res.out[s]) rev[e.to].push_back(s);
  }
  std::vector<bool> back(res.states, false);
  std::deque<std::uint32_t> work;
  for (std::uint32_t s = 0; s < res.states; ++s) {
    if (key_mode(res.keys[s]) == ModeId::idle) {
      back[s] = true;
      work.push_back(s);
    }
  }
  while (!work.empty()) {
    const std::uint32_t s = work.front();
    work.pop_front();
    for (const std::uint32_t p : rev[s]) {
      if (!back[p]) {
        back[p] = true;
        work.push_back(p);
      }
    }
  }
  for (std::uint32_t s = 0; s < res.states; ++s) {
    if (!back[s]) {
      ++res.dead_ends;
      violation("I10", "no way back to Idle from " + describe(res.keys[s]), res.trace_to(s));
    }
  }

  // I9: every fault type, every veto reason and every mode is reached.
  for (std::size_t f = 0; f < kFaultTypeCount; ++f) {
    if (res.fault_reach[f] == 0U)
      violation(
          "I9",
          std::string("fault type never raised: ") + std::string(name(static_cast<FaultType>(f))),
          {});
  }
  for (std::size_t v = 0; v < kVetoReasonCount; ++v) {
    if (res.veto_reach[v] == 0U)
      violation(
          "I9",
          std::string("veto reason never given: ") + std::string(name(static_cast<VetoReason>(v))),
          {});
  }
  for (std::size_t m = 0; m < kModeCount; ++m) {
    if (res.mode_reach[m] == 0U)
      violation("I9",
                std::string("mode never reached: ") + std::string(name(static_cast<ModeId>(m))),
                {});
  }
  // I9, continued: the abstraction's corners are realised (else a time or counter mutant could
  // hide behind an unreached case).
  for (const AbstractKey k : res.keys) {
    const KeyFields f = decode(k);
    const bool active = f.mode == ModeId::stationary || f.mode == ModeId::moving;
    res.features[0] += active && f.deadline_wraps ? 1U : 0U;
    res.features[1] += f.mode == ModeId::moving && f.step_wraps ? 1U : 0U;
    res.features[2] += active && f.tod_across_midnight ? 1U : 0U;
    res.features[3] += active && f.visodom_failures > 0U ? 1U : 0U;
    res.features[4] += active && f.arc_progress == 1U ? 1U : 0U;
    res.features[5] += f.keepouts == 2U ? 1U : 0U;
    res.features[6] += active && f.near_keepout ? 1U : 0U;
    res.features[7] += active && f.north_check ? 1U : 0U;
    res.features[8] += active && !f.tables_enabled ? 1U : 0U;
    res.features[9] += f.mode == ModeId::moving && f.last_step && f.arc_progress == 1U ? 1U : 0U;
    res.features[10] += f.mode == ModeId::moving && f.pose_moved ? 1U : 0U;
    res.features[11] += active && f.rock_turned ? 1U : 0U;
    res.features[12] += active && f.stands_in ? 1U : 0U;
  }
  for (std::size_t i = 0; i < res.features.size(); ++i) {
    if (res.features[i] == 0U)
      violation("I9", std::string("abstract corner never reached: ") + kFeatureNames[i], {});
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

void Result::report(std::ostream& os) const {
  os << "kernel exhaustive exploration\n"
     << "  events in the alphabet: " << alphabet << "\n"
     << "  abstract states:        " << states << "  (idle " << mode_reach[0] << ", latched "
     << mode_reach[1] << ", stationary " << mode_reach[2] << ", moving " << mode_reach[3] << ")\n"
     << "  transitions stepped:    " << transitions << "\n"
     << "  distinct edges:         " << edges << "  (state, class, successor, labels)\n"
     << "  max actions in a step:  " << max_actions << " (capacity " << kMaxActions << ")\n"
     << "  dead ends (I10):        " << dead_ends << "\n"
     << "  time:                   " << seconds << " s\n"
     << "  faults raised, per type (transitions):\n";
  for (std::size_t f = 0; f < kFaultTypeCount; ++f) {
    const auto t = static_cast<FaultType>(f);
    os << "    " << name(t) << " (" << name(class_of(t)) << "): " << fault_reach[f] << "\n";
  }
  os << "  vetoes, per reason:\n";
  for (std::size_t v = 0; v < kVetoReasonCount; ++v) {
    os << "    " << name(static_cast<VetoReason>(v)) << ": " << veto_reach[v] << "\n";
  }
  os << "  completions, per outcome:\n";
  for (std::size_t o = 0; o < outcome_reach.size(); ++o) {
    os << "    " << name(static_cast<Outcome>(o)) << ": " << outcome_reach[o] << "\n";
  }
  os << "  abstract corners, states per feature:\n";
  for (std::size_t i = 0; i < features.size(); ++i)
    os << "    " << kFeatureNames[i] << ": " << features[i] << "\n";
  os << "  violations: " << violation_count << "\n";
  for (const Violation& v : violations) {
    os << "    [" << v.invariant << "] " << v.detail << "\n      trace:";
    for (const std::string& s : v.trace) os << " " << s << ";";
    os << "\n";
  }
}

}  // namespace mer::kernel::exhaustive
