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

TEST(ExhaustiveChecker, FlagsARunningPrimitiveThatIgnoresAZoneOnItsRest) {  // I17
  KernelState pre = ready_state();
  ActiveCommand cmd;
  cmd.id = 3;
  pre.mode = Moving{cmd, Primitive::arc(0.0, 3.0), 1000, 600'000, Pose2{}};
  const Event e = at(ground(4, KeepoutAddCmd{Keepout{4.0, 0.0, 0.3}}));
  KernelState post = pre;
  post.keepouts[0] = Keepout{4.0, 0.0, 0.3};
  post.keepout_count = 1;
  ActionList acts;  // accepted, and the arc drives on
  acts.push(Completion{4, Outcome::success, std::nullopt, std::nullopt});
  EventMeta meta;
  meta.cls = EventClass::uplink;
  meta.zone_on_rest = true;
  EXPECT_TRUE(flags(check_transition(pre, e, meta, post, acts), "I17"));
  // ... and the real kernel does stop it.
  const StepResult r = step(pre, e);
  EXPECT_FALSE(flags(check_transition(pre, e, meta, r.state, r.actions), "I17"));
}

TEST(ExhaustiveChecker, FlagsATurnPastWhatIsLeftOfTheWedge) {  // I18, I20
  KernelState pre = ready_state();
  ActiveCommand cmd;
  cmd.id = 5;
  cmd.kind = CommandKind::turn_to_rock;
  cmd.mode = DrivingMode::autonav;
  cmd.wedge_min_rad = -1.0;
  cmd.wedge_max_rad = 1.0;
  cmd.turned_rad = 0.75;
  pre.mode = Stationary{cmd};
  Proposal p;
  p.primitive = Primitive::turn(0.5);
  p.map = testing::uniform_map(255);
  const Event e = at(p);
  // A kernel that forgot the 0.75 rad already turned: it admits 0.5 more.
  const StepResult r = step(pre, e);
  ASSERT_EQ(r.actions.count<AdmitMotion>(), 0U) << "the real kernel refuses it";
  ActiveCommand moved = cmd;
  moved.turned_rad = 0.5;
  KernelState post = pre;
  post.mode = Moving{moved, p.primitive, 1000, 60'000, Pose2{}};
  ActionList forged;  // an AdmitMotion (a grant can only come from the kernel: take a real one)
  const StepResult ok = step(KernelDriver::ready(Options::default_profile_a()).state(),
                             at(ground(9, ArcCmd{0.0, 0.5})));
  for (const Action& x : ok.actions) {
    if (std::holds_alternative<AdmitMotion>(x)) forged.push(x);
  }
  EXPECT_TRUE(flags(check_transition(pre, e, EventMeta{}, post, forged), "I18"));
  // A stepped arc admitting a step of another curvature.
  KernelState arc_pre = ready_state();
  ActiveCommand arc;
  arc.id = 6;
  arc.kind = CommandKind::arc;
  arc.mode = DrivingMode::visodom;
  arc.curvature_per_m = 0.5;
  arc.remaining_m = 1.5;
  arc_pre.mode = Stationary{arc};
  Proposal q;
  q.primitive = Primitive::arc(0.25, 1.0);
  EXPECT_TRUE(flags(check_transition(arc_pre, at(q), EventMeta{}, post, forged), "I20"));
}

TEST(ExhaustiveChecker, FlagsAnAdmittedPathOverABadCellOfAWideMap) {  // I19
  KernelState pre = ready_state();
  ActiveCommand cmd;
  cmd.id = 7;
  cmd.kind = CommandKind::go_to_waypoint;
  cmd.mode = DrivingMode::autonav;
  pre.mode = Stationary{cmd};
  Proposal p;
  p.primitive = Primitive::arc(0.0, 0.5);
  p.map = testing::uniform_map(255, -0.3, -0.3, 20, 3, 0.2);
  for (std::size_t r = 0; r < 3; ++r) p.map.set(r, 3, 0);
  const Event e = at(p);
  const StepResult real = step(pre, e);
  ASSERT_EQ(real.actions.count<AdmitMotion>(), 0U) << "the real kernel vetoes it";
  ActionList forged;
  const StepResult ok = step(ready_state(), at(ground(9, ArcCmd{0.0, 0.5})));
  for (const Action& x : ok.actions) {
    if (std::holds_alternative<AdmitMotion>(x)) forged.push(x);
  }
  KernelState post = pre;
  post.mode = Moving{cmd, p.primitive, 1000, 60'000, Pose2{}};
  EXPECT_TRUE(flags(check_transition(pre, e, EventMeta{}, post, forged), "I19"));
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
