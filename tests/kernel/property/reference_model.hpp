// tests/kernel/property/reference_model.hpp — an executable reference model of the safety kernel.
//
// Written from the kernel's documented rules (the headers in kernel/include/mer/kernel/, DESIGN.md
// "The kernel", the paper's Table 1), not from kernel.cpp: a flat struct (mode enum, the active
// command's fields, the latched fault, resources, keep-outs, pose) and one function per event kind.
// It reuses only what *is* the specification and is checked elsewhere — the attitude guards of
// guards.hpp (the quaternion formulas, proved with Z3), the footprint gate of gate.hpp (tested
// against FCL), the parameter table's ranges (and `make_limits` for the values the gate consumes) —
// and re-implements the rest, Table 1's classes and the reporting priority included: the mode logic, the check order, BUSY, the
// latch, STOP preemption, completions, the bound checks (envelope, currents, suspension), the time
// predicates (modular timeouts, the TOD window across midnight), Visodom counting, stepped arcs,
// the guarded NO_PATH, the step-timeout formula, the rest of a running primitive against a zone
// uplinked while it runs.
//
// Each `on_*` call advances the model by one event and returns what the kernel must do in that
// step (`Expected`): the next mode, the completions, the vetoes, the fault raised, whether the
// motors were stopped and the motion admitted, if any.
//
//   auto m = ReferenceModel::make(KernelParams::defaults()).value();
//   Expected e = m.on(Event{stamp, ResourceChange{Resource::sw_enabled, true}});
//   if (e.admitted) { ... e.admitted->primitive ... }
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mer/kernel/actions.hpp"
#include "mer/kernel/events.hpp"
#include "mer/kernel/faults.hpp"
#include "mer/kernel/params.hpp"
#include "mer/kernel/types.hpp"

namespace mer::kernel::model {

enum class Mode : std::uint8_t { idle, latched, stationary, moving };
std::string_view name(Mode m) noexcept;

// What the active command is.
enum class Job : std::uint8_t { arc, turn_in_place, steer, cal_steering, go_to_waypoint, turn_to_rock };
std::string_view name(Job j) noexcept;

// Where the model follows the documented rule and the kernel (as reviewed) does not. `documented()`
// is the rule as written; `kernel_as_reviewed()` reproduces the kernel's behaviour for each known
// deviation, so the rest of the kernel can still be checked strictly while a deviation stands.
struct Options {
  // Deviation D1, resolved by the documentation: kernel.hpp, step_timeout_ms — the step timeout
  // is independent of the command's own timeout (kernel/README.md "Decisions"). `true` models the
  // rejected reading in which a directed command's timeout caps the step timeout.
  bool directed_timeout_caps_step = false;

  static constexpr Options documented() noexcept { return {}; }
  static constexpr Options kernel_as_reviewed() noexcept { return {}; }
};

struct Admission {
  CommandId command = 0;
  std::uint32_t serial = 0;
  Primitive primitive{};
  std::uint32_t step_timeout_ms = 0;
};

// What one step must produce.
struct Expected {
  Mode next = Mode::idle;
  std::vector<Completion> completions;
  std::vector<Veto> vetoes;
  std::optional<FaultType> fault;  // at most one is raised per step
  bool stopped = false;
  std::optional<Admission> admitted;
};

std::string describe(const Expected& e);

// Table 1: true for the ten Motion errors.
bool is_motion_error(FaultType f) noexcept;

// The parameter table's rule: every value finite, inside [min, max], integral for counts, 0/1
// for flags.
bool params_valid(const KernelParams& p) noexcept;

struct ReferenceModel {
  // ---- configuration
  Options options;
  KernelParams params{};
  Limits limits{};  // the gate functions' input, derived from `params`

  // ---- the mode
  Mode mode = Mode::idle;
  FaultType latched_fault = FaultType::TILT;

  // ---- the active command (Stationary and Moving)
  CommandId cmd_id = 0;
  Job job = Job::arc;
  DrivingMode driving_mode = DrivingMode::directed;
  double arc_curvature_per_m = 0.0;  // stepped arc
  double arc_remaining_m = 0.0;      // stepped arc
  TicksMs cmd_started_ms = 0;
  std::uint32_t cmd_timeout_ms = 0;
  bool tod_limited = false;
  SolTimeMs tod_start_ms = 0;
  SolTimeMs tod_limit_ms = 0;
  std::uint32_t visodom_failures = 0;
  double wedge_min_rad = 0.0;  // TURN_TO_A_ROCK: commanded yaw wedge, relative to the start
  double wedge_max_rad = 0.0;
  double turned_rad = 0.0;     // TURN_TO_A_ROCK: sum of the admitted turns

  // ---- the executing primitive (Moving)
  Primitive primitive{};
  TicksMs step_started_ms = 0;
  std::uint32_t step_timeout_ms = 0;
  Pose2 start_pose{};  // the pose at its admission

  // ---- shared by every mode
  bool arb_granted = false;
  bool acm_ok = false;
  bool sw_enabled = false;
  bool idd_stowed = false;
  bool tables_ok = false;
  std::array<Keepout, kMaxKeepouts> keepouts{};
  std::size_t keepout_count = 0;
  bool pose_known = false;
  Pose2 pose{};
  std::uint32_t grants = 0;

  // Empty when a parameter is out of range.
  static std::optional<ReferenceModel> make(const KernelParams& p, Options o = Options::documented());

  Expected on(const Event& e);
  Expected on_command(Stamp at, const GroundCommand& c);
  Expected on_proposal(Stamp at, const Proposal& p);
  Expected on_sample(Stamp at, const SensorSample& x);
  Expected on_resource(Stamp at, const ResourceChange& r);
  Expected on_report(Stamp at, const SubsystemReport& r);
  Expected on_tick(Stamp at);

  bool active() const noexcept { return mode == Mode::stationary || mode == Mode::moving; }
  bool goal_job() const noexcept { return job == Job::go_to_waypoint || job == Job::turn_to_rock; }
  bool stepped_arc() const noexcept;

  // The step timeout of a grant for `p` (before any command-timeout cap).
  std::uint32_t step_timeout_for(const Primitive& p) const noexcept;
  // Moving: does zone `z` meet the rest of the running primitive (KRN-GAT-005)?
  bool zone_meets_rest(const Keepout& z) const noexcept;

 private:
  Expected start_motion(Stamp at, const GroundCommand& c);
  void refuse(Expected& e, CommandId id, VetoReason r) const;
  void end_command(Expected& e, FaultType f);
  void admit(Expected& e, Stamp at, const Primitive& p);
  std::uint32_t resource_fault_bits() const noexcept;
  std::uint32_t timing_fault_bits(Stamp at, bool include_step) const noexcept;
  std::uint32_t reactive_fault_bits(const SensorSample& x) const noexcept;
  bool arc_envelope(double curvature, double length, DrivingMode m) const noexcept;
  bool primitive_envelope(const Primitive& p, DrivingMode m) const noexcept;
};

}  // namespace mer::kernel::model
