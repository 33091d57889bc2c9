// tests/kernel/exhaustive/explorer.hpp — an explicit-state explorer of the safety kernel's
// abstract state space, driving the real `mer::kernel::step` (DESIGN.md "How formally checked is
// earned", item 1; the same relation feeds the SPIN model, item 2).
//
// The abstraction. The kernel's state is discrete except for numbers (times, lengths, the pose,
// keep-out geometry). The explorer keeps, for every abstract state, one concrete representative
// `Node` (a KernelState plus the explorer's clock) and delivers a finite alphabet of concrete
// representative events to it. Events are built *relative to the node*: a tick lands exactly at
// "command deadline - 1 / deadline / deadline + 1" computed from the node's own stored start
// stamps, a proposal is "the rest of the commanded arc" or "half of it", and so on, so that every
// valuation of the numeric predicates the kernel consumes is realised. The successor is mapped
// back to its abstract key (`AbstractKey`): mode, active command kind/mode and limits, latched
// fault, resources, discrete parameters, keep-out bucket, pose known, Visodom failures, stepped-arc
// progress, clock wrap and the time predicates. Every (reachable abstract state, event) pair is
// stepped once and checked against the invariants of invariants.hpp.
//
//   Options opt;                       // small command timeout, two parameter profiles
//   Result r = explore(opt);           // BFS from the initial state
//   r.report(std::cout);               // states, transitions, alphabet, time, reach counts
//   EXPECT_TRUE(r.violations.empty());
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "mer/kernel/kernel.hpp"

namespace mer::kernel::exhaustive {

// ---- the explorer's clock ------------------------------------------------------------------

// A concrete kernel state plus the time of the last event delivered to it. Time only moves
// forward (modulo 2^32), and only by tick-like events; the jumps below happen only when no
// command is active (no deadline is pending, so a jump cannot hide anything).
struct Node {
  KernelState state;
  Stamp now;
};

// When an event is delivered, relative to the node's clock and the deadlines stored in its state.
enum class TimeSel : std::uint8_t {
  same,      // at the node's clock
  plus_8hz,  // one 8 Hz period later (125 ms)
  cmd_m1,    // active command's started_ms + timeout_ms - 1
  cmd_0,     //   ... exactly at it
  cmd_p1,    //   ... one past it
  step_m1,   // moving: step_started_ms + step_timeout_ms - 1
  step_0,
  step_p1,
  tod_m1,  // active command's tod_limit_ms - 1 (local solar time, modulo the sol)
  tod_0,
  tod_p1,
  wrap_jump,      // no command active: the tick counter jumps to 2^32 - 50
  late_sol_jump,  // no command active: the time of day jumps to 500 ms before local midnight
};

// Which environment process of the SPIN model may send an event (proofs/spin/README.md).
enum class EventClass : std::uint8_t {
  seq_bounded,    // sequenced ground command that ends by itself or carries a deadline
  seq_unbounded,  // sequenced mobility command without timeout or TOD limit
  stop,           // real-time STOP_DRIVING
  clear,          // CLEAR_MOTION_ERROR
  uplink,         // real-time KEEPOUT (add, clear): executed on receipt, whatever runs
  proposal,       // autonomy
  world,          // sensor samples, resource changes, subsystem reports (faults strike here)
  tick,           // the scheduler tick (time passes)
};
inline constexpr std::size_t kEventClassCount = 8;
std::string_view name(EventClass c) noexcept;

// The predicate valuation a representative sensor sample realises. `expected_faults` is the
// independent statement of which reactive faults that valuation must raise.
struct SampleTruth {
  bool contact = false;
  bool motor = false;       // a fault bit, or a current over its limit / not finite
  bool tilt = false;        // tilt beyond the limit
  bool north = false;       // northerly tilt below the minimum
  bool untrusted = false;   // attitude invalid, not finite or not a unit quaternion
  bool suspension = false;  // rocker or a bogie beyond its limit, or not finite
  FaultSet expected_faults(const Limits& limits) const noexcept;
};

// What the checker needs to know about the event beyond its body.
struct EventMeta {
  EventClass cls = EventClass::world;
  TimeSel time = TimeSel::same;
  bool nonfinite = false;      // NaN or infinity in a number the kernel reads (primitive, command)
  bool nonfinite_map = false;  // NaN in the goodness-map header (read only in terrain modes)
  std::optional<SampleTruth> truth;  // sensor samples
  // Real-time KEEPOUT adds placed relative to the running primitive: whether the zone meets the
  // rest of it (from the latest pose, with the rover disc), by construction (KRN-GAT-005).
  std::optional<bool> zone_on_rest;
};

// One letter of the alphabet: a named recipe for a concrete event at a node.
struct EventSpec {
  std::string name;
  EventMeta meta;
  // Optionally picks another concrete member of the node's abstract class to deliver the event
  // to (e.g. a keep-out table with exactly one free slot); false: not realisable here.
  std::function<bool(Node& pre)> member;
  // Builds the body for the pre-state and the stamp chosen by `meta.time`; false: not realisable.
  std::function<bool(const Node& pre, const Stamp& at, EventBody& body)> body;
};

// ---- options and the alphabet --------------------------------------------------------------

struct Options {
  // The initial parameter set and the one SET_PARAMS(B) installs; SET_PARAMS(A) restores A.
  KernelParams profile_a = default_profile_a();
  KernelParams profile_b = default_profile_b();
  std::uint32_t cmd_timeout_ms = 100;  // the "small command timeout" of every timed command
  std::size_t max_states = 2'000'000;  // a safety net; exceeding it is reported as a violation
  std::size_t max_violations_kept = 20;
  Stamp start{1000, 11U * 3600U * 1000U};  // t = 1 s, 11:00 local solar time

  // Defaults with max_visodom_failures = 1, NORTH off, drive tables on, unknown cells veto.
  static KernelParams default_profile_a() noexcept;
  // NORTH on, drive tables off, unknown cells do not veto (everything else as A).
  static KernelParams default_profile_b() noexcept;
};

std::vector<EventSpec> make_alphabet(const Options& options);

// Builds the concrete (pre-state, event) for `spec` at `node`; false when not realisable.
bool realise(const EventSpec& spec, const Node& node, Node& pre, Event& event);

// ---- the abstraction -----------------------------------------------------------------------

// The abstract key, packed into 64 bits (see abstract_key for the fields).
using AbstractKey = std::uint64_t;
AbstractKey abstract_key(const Node& node) noexcept;
std::string describe(AbstractKey key);
ModeId key_mode(AbstractKey key) noexcept;

// The key's fields (abstract_key packs them; explorer.cpp lists the widths).
struct KeyFields {
  ModeId mode = ModeId::idle;
  FaultType latched_fault = FaultType::ARB;  // meaningful when latched
  bool north_check = false, tables_enabled = false, unknown_vetoes = false;
  std::uint8_t max_visodom_failures = 0;
  bool sw_enabled = false, arb_granted = false, acm_ok_to_drive = false, idd_stowed = false,
       tables_ok = false;
  std::uint8_t keepouts = 0;  // 0 none, 1 some, 2 full
  bool near_keepout = false;  // a zone close enough to meet a step from the origin
  bool stands_in = false;     // a zone within reach of the rover disc at the origin
  bool pose_known = false;
  // Stationary / Moving only:
  CommandKind kind = CommandKind::arc;
  DrivingMode driving_mode = DrivingMode::directed;
  bool has_timeout = false, tod_limited = false, tod_across_midnight = false;
  bool deadline_wraps = false;              // started_ms + timeout_ms passes 2^32
  bool timed_out = false, tod_out = false;  // the time predicates at the node's clock
  std::uint8_t visodom_failures = 0;
  bool arc_forward = false;
  std::uint8_t arc_progress = 2;  // stepped arc: 0 no step driven before (this one), 1 some; 2 n/a
  bool rock_turned = false;       // TURN_TO_A_ROCK: some turn admitted already
  // Moving only:
  PrimitiveKind primitive = PrimitiveKind::arc;
  bool step_wraps = false, step_timed_out = false;
  bool last_step = false;  // a commanded arc whose rest this primitive covers
  bool pose_moved = false; // the pose estimate has moved since the primitive's admission
};
KeyFields decode(AbstractKey key) noexcept;

// ---- observable labels of one transition (what the SPIN model sees) ------------------------

struct Labels {
  bool admit = false;        // AdmitMotion
  bool stop = false;         // StopAllMotors
  bool veto = false;         // a Veto action
  bool nonfinite = false;    // the event carried a NaN/inf the kernel reads
  bool progress = false;     // delivered at or past a deadline of the active command
  bool zone_ahead = false;   // a real-time zone on the rest of the primitive that was running
  bool breach = false;       // a sample breaching an enabled reactive limit while a command ran
  bool due = false;          // a deadline of the command that was running is due at the event
  std::uint8_t fault = 0;    // FaultRaised: 0 none, else 1 + FaultType
  std::uint8_t fclass = 0;   // 0 none, 1 goal, 2 motion
  std::uint8_t cmp_new = 0;  // completion of the arriving ground command: 0 none, 1 + Outcome
  std::uint8_t cmp_act =
      0;  // completion of the command active before the step: 0 none, 1 + Outcome
  std::uint32_t pack() const noexcept;
  static Labels unpack(std::uint32_t word) noexcept;
};

Labels labels_of(const Node& pre, const Event& event, const EventMeta& meta,
                 const StepResult& result) noexcept;

// ---- results -------------------------------------------------------------------------------

struct Violation {
  std::string invariant;  // "I1" … "I12"
  std::string detail;
  std::vector<std::string> trace;  // event names from the initial state to the offending event
};

// One abstract transition with its class, deduplicated per source state.
struct Edge {
  std::uint32_t to = 0;
  std::uint32_t labels = 0;
  EventClass cls = EventClass::world;
  bool operator<(const Edge& o) const noexcept;
  bool operator==(const Edge& o) const noexcept;
};

struct Result {
  std::size_t alphabet = 0;
  std::size_t states = 0;
  std::size_t transitions = 0;  // (state, event) pairs stepped
  std::size_t edges = 0;        // distinct (state, class, successor, labels)
  double seconds = 0.0;
  std::vector<AbstractKey> keys;       // index = state number; 0 is the initial state
  std::vector<std::vector<Edge>> out;  // per state, sorted, unique
  std::vector<std::pair<std::uint32_t, std::uint32_t>> parent;  // (state, event) it was found by
  std::vector<std::string> event_names;
  std::array<std::uint64_t, kFaultTypeCount> fault_reach{};
  std::array<std::uint64_t, kVetoReasonCount> veto_reach{};
  std::array<std::uint64_t, kModeCount> mode_reach{};  // states per mode
  std::array<std::uint64_t, 4> outcome_reach{};        // completions per Outcome
  std::array<std::uint64_t, 13> features{};            // states per abstract corner (I9)
  std::size_t max_actions = 0;
  std::size_t dead_ends = 0;  // reachable states from which Idle is unreachable (I10)
  std::size_t violation_count = 0;
  std::vector<Violation> violations;  // the first Options::max_violations_kept
  std::vector<std::string> trace_to(std::uint32_t state) const;
  void report(std::ostream& os) const;
};

inline constexpr std::array<const char*, 13> kFeatureNames = {
    "command deadline across the 2^32 ms wrap",
    "step deadline across the 2^32 ms wrap",
    "TOD window across local midnight",
    "Visodom failures counted",
    "stepped arc part-driven",
    "keep-out table full",
    "near keep-out while a command runs",
    "NORTH check on while a command runs",
    "drive tables off while a command runs",
    "last step of a part-driven arc",
    "pose moved along a running arc",
    "TURN_TO_A_ROCK partly turned",
    "rover standing in a keep-out while a command runs"};

Result explore(const Options& options = Options{});

}  // namespace mer::kernel::exhaustive
