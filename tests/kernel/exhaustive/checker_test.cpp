// The evidence is itself tested (DESIGN.md item 7): the invariant checker the exhaustive search
// relies on must flag hand-built bad transitions, one per invariant, and pass a good one. If the
// checker were vacuous, the exhaustive test could never fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "explorer.hpp"
#include "invariants.hpp"
#include "kernel_harness.hpp"

namespace mer::kernel::exhaustive {
namespace {

using testing::deg;
using testing::ground;
using testing::KernelDriver;
using testing::nominal_sample;
using testing::rolled;

bool flags(const std::vector<Finding>& f, const std::string& inv) {
  return std::any_of(f.begin(), f.end(), [&](const Finding& x) { return x.invariant == inv; });
}

KernelState ready_state() { return KernelDriver::ready(Options::default_profile_a()).state(); }

Event at(EventBody body) { return Event{Stamp{1000, 40'000'000}, std::move(body)}; }

// A real, admitted directed arc from a ready Idle kernel: (pre, event, result).
struct Admitted {
  KernelState pre;
  Event event;
  StepResult result;
};
Admitted admitted_arc() {
  const KernelState pre = ready_state();
  const Event e = at(ground(1, ArcCmd{0.0, 1.0, DrivingMode::directed}));
  return {pre, e, step(pre, e)};
}

TEST(ExhaustiveChecker, AcceptsARealGoodTransition) {
  const Admitted a = admitted_arc();
  ASSERT_EQ(a.result.actions.count<AdmitMotion>(), 1U);
  const auto f = check_transition(a.pre, a.event, EventMeta{}, a.result.state, a.result.actions);
  EXPECT_TRUE(f.empty()) << f.front().invariant << ": " << f.front().detail;
}

TEST(ExhaustiveChecker, FlagsAdmissionWhileLatched) {  // I1, I3
  const Admitted a = admitted_arc();
  KernelState latched = a.pre;
  latched.mode = Latched{FaultType::TILT};
  const auto f = check_transition(latched, a.event, EventMeta{}, a.result.state, a.result.actions);
  EXPECT_TRUE(flags(f, "I1"));
  EXPECT_TRUE(flags(f, "I3"));
}

TEST(ExhaustiveChecker, FlagsAMotionFaultThatDoesNotLatch) {  // I2: "forgets to latch"
  KernelState pre = ready_state();
  ActiveCommand cmd;
  cmd.id = 7;
  pre.mode = Moving{cmd, Primitive::arc(0.0, 1.0), 1000, 60'000};
  SensorSample x = nominal_sample();
  x.q_SB = rolled(deg(40.0));
  KernelState post = pre;
  post.mode = Idle{};
  ActionList acts;
  acts.push(StopAllMotors{});
  acts.push(FaultRaised{FaultType::TILT, FaultClass::motion});
  acts.push(Completion{7, Outcome::motion_error, FaultType::TILT, std::nullopt});
  acts.push(ModeChanged{ModeId::moving, ModeId::idle});
  const auto f = check_transition(pre, at(x), EventMeta{}, post, acts);
  EXPECT_TRUE(flags(f, "I2"));
}

TEST(ExhaustiveChecker, FlagsStopDrivingThatStopsNothing) {  // I4, I5
  const KernelState pre = ready_state();
  ActionList acts;  // no StopAllMotors, no completion
  const auto f = check_transition(pre, at(ground(3, StopDrivingCmd{})), EventMeta{}, pre, acts);
  EXPECT_TRUE(flags(f, "I4"));
  EXPECT_TRUE(flags(f, "I5"));
}

TEST(ExhaustiveChecker, FlagsACompletionOfTheWrongClass) {  // I5
  const KernelState pre = ready_state();
  ActionList acts;
  acts.push(Completion{4, Outcome::goal_error, FaultType::TILT, std::nullopt});
  const auto f = check_transition(pre, at(ground(4, KeepoutClearCmd{})), EventMeta{}, pre, acts);
  EXPECT_TRUE(flags(f, "I5"));
}

TEST(ExhaustiveChecker, FlagsMovingWithoutResources) {  // I6
  const Admitted a = admitted_arc();
  KernelState post = a.result.state;
  post.resources.idd_stowed = false;
  const auto f = check_transition(a.pre, a.event, EventMeta{}, post, a.result.actions);
  EXPECT_TRUE(flags(f, "I6"));
}

TEST(ExhaustiveChecker, FlagsAdmittingANonFiniteEvent) {  // I7
  const Admitted a = admitted_arc();
  EventMeta nan;
  nan.nonfinite = true;
  EXPECT_TRUE(flags(check_transition(a.pre, a.event, nan, a.result.state, a.result.actions), "I7"));
  EventMeta nan_map;
  nan_map.nonfinite_map = true;
  EXPECT_TRUE(
      flags(check_transition(a.pre, a.event, nan_map, a.result.state, a.result.actions), "I7"));
}

TEST(ExhaustiveChecker, FlagsTheWrongReactivePriority) {  // I11
  KernelState pre = ready_state();
  ActiveCommand cmd;
  cmd.id = 9;
  pre.mode = Moving{cmd, Primitive::arc(0.0, 1.0), 1000, 60'000};
  SensorSample x = nominal_sample();
  x.q_SB = rolled(deg(40.0));
  x.contact_switch = true;
  EventMeta meta;
  meta.truth = SampleTruth{};
  meta.truth->tilt = true;
  meta.truth->contact = true;
  KernelState post = pre;
  post.mode = Latched{FaultType::TILT};
  ActionList acts;  // TILT reported although CSW outranks it
  acts.push(StopAllMotors{});
  acts.push(FaultRaised{FaultType::TILT, FaultClass::motion});
  acts.push(Completion{9, Outcome::motion_error, FaultType::TILT, std::nullopt});
  acts.push(ModeChanged{ModeId::moving, ModeId::latched});
  const auto f = check_transition(pre, at(x), meta, post, acts);
  EXPECT_TRUE(flags(f, "I11"));
}

TEST(ExhaustiveChecker, FlagsATickThatMissesItsDeadline) {  // I14, modular across the wrap
  KernelState pre = ready_state();
  ActiveCommand cmd;
  cmd.id = 5;
  cmd.kind = CommandKind::go_to_waypoint;
  cmd.mode = DrivingMode::blind_goto;
  cmd.started_ms = 0xFFFFFFCEU;  // 2^32 - 50
  cmd.timeout_ms = 100;          // deadline at 50, after the wrap
  pre.mode = Stationary{cmd};
  const Event tick{Stamp{50, 40'000'000}, Tick{}};
  ActionList nothing;
  EXPECT_TRUE(flags(check_transition(pre, tick, EventMeta{}, pre, nothing), "I14"));
  const Event early{Stamp{49, 40'000'000}, Tick{}};
  EXPECT_FALSE(flags(check_transition(pre, early, EventMeta{}, pre, nothing), "I14"));
}

TEST(ExhaustiveChecker, FlagsAModeChangeNotReported) {  // I12
  const Admitted a = admitted_arc();
  ActionList without;
  for (const Action& x : a.result.actions) {
    if (!std::holds_alternative<ModeChanged>(x)) without.push(x);
  }
  EXPECT_TRUE(flags(check_transition(a.pre, a.event, EventMeta{}, a.result.state, without), "I12"));
}

}  // namespace
}  // namespace mer::kernel::exhaustive
