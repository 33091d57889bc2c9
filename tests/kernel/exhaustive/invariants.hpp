// tests/kernel/exhaustive/invariants.hpp — the invariants checked on every explored transition.
//
// A transition is (pre-state, event, post-state, actions). The checker knows the kernel only
// through its public types; it restates each requirement independently of kernel.cpp:
//   I1  AdmitMotion only from Idle on a directed ground command or from Stationary on a proposal;
//       exactly one grant, for the command now Moving; resources OK and pose known before it
//   I2  a Motion fault ⇒ StopAllMotors and Latched on that fault; a Goal fault that ends a
//       command ⇒ StopAllMotors and Idle; a fault's class is class_of(type)
//   I3  Latched: only CLEAR_MOTION_ERROR leaves it (to Idle), nothing admits, the fault stays
//   I4  STOP_DRIVING ⇒ StopAllMotors, its own success, the active command ended STOPPED
//   I5  completions: outcome matches the fault's class, vetoed carries a reason and no fault,
//       ≤ 1 per command id, a ground command gets exactly one unless it starts, the active
//       command gets exactly one iff it ends, no completion for any other id
//   I6  Stationary/Moving ⇒ sw, ARB, ACM, IDD granted, tables OK when enabled
//   I7  a NaN/inf anywhere in the event — command, primitive, map header, sample — ⇒ no
//       AdmitMotion (KRN-ADM-002 names the map header even where the mode ignores the map)
//   I8  the action list never overflows
//   I11 a sensor sample while a command runs raises exactly the highest-priority fault of the
//       predicates it breaks (and the timing faults due), or nothing at all
//   I12 ModeChanged is emitted exactly when the mode changes, with the right from/to
//   I13 a proposal nobody awaits is vetoed not_awaiting and changes nothing; a vetoed proposal
//       does not end a goal command
//   I14 a tick ends the active command with the highest-priority due timing fault exactly when
//       one is due (modular time: across the 2^32 ms wrap and local midnight), never before
//   I15 a subsystem report while a command runs raises exactly its fault (VISODOM once the
//       failures exceed the parameter, POT only in CAL_STEERING), ranked with due timing faults
//   I16 a mobility command fails TOD / WAYPT_TIMEOUT at its own start only if its window is over
//   I17 a KEEPOUT add changes no mode and raises nothing, except that a valid zone on the rest of
//       a running arc or turn stops it in that step with NO_PATH (or a Motion fault due then),
//       and a zone clear of the rest leaves it running (the event's truth, by construction)
//   I18 TURN_TO_A_ROCK admits a turn only if the sum of its admitted turns stays in its wedge
//   I19 an admitted proposal in a terrain-assessment mode keeps its sampled centre path on good
//       cells, and on known cells inside the snapshot where unknown terrain vetoes
//   I20 an admitted proposal belongs to its command: arcs and turns for GO_TO_WAYPOINT, turns for
//       TURN_TO_A_ROCK, a stepped ARC's own curvature and direction within its rest and a step
// (I9 coverage and I10 no dead end are properties of the whole graph: explorer.cpp.)
//
//   std::vector<Finding> f = check_transition(pre, event, meta, post, actions);
#pragma once

#include <string>
#include <vector>

#include "explorer.hpp"

namespace mer::kernel::exhaustive {

struct Finding {
  std::string invariant;
  std::string detail;
};

std::vector<Finding> check_transition(const KernelState& pre, const Event& event,
                                      const EventMeta& meta, const KernelState& post,
                                      const ActionList& actions);

// Helpers shared with the explorer.
const ActiveCommand* active_command(const Mode& mode) noexcept;
bool resources_ok(const KernelState& s) noexcept;
// Timing faults the active command of `s` is due at `at` (independent restatement).
FaultSet due_timing_faults(const KernelState& s, const Stamp& at) noexcept;
// The pose after a signed path length `sl` along curvature `k` from X: the checks' own arc
// formula, independent of gate.cpp (the alphabet places zones and poses with it).
Pose2 along_arc(const Pose2& X, double k, double sl) noexcept;

}  // namespace mer::kernel::exhaustive
