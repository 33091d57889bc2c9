// Keep-out zones uplinked while a command runs (issue 8's safety hole). A real-time KEEPOUT whose
// zone meets the rest of the running primitive — swept from the latest pose, with the admission
// gate's disc — stops the motors in that very step and ends the command with NO_PATH (a Goal
// error: kernel/README.md "Decisions"); one that does not leaves it running. Between steps the
// next proposal is gated against the new zone; a zone the rover already stands in stops it when
// moving and vetoes every later footprint move. [KRN-GAT-005, KRN-GAT-006, KRN-GAT-007,
// KRN-GAT-001, KRN-CMP-001, KRN-FLT-002]
//
// Every test that expects a stop fails on the kernel before the fix (it accepted the zone and
// drove on).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kernel_harness.hpp"

namespace mer::kernel {
namespace {

using testing::completion_of;
using testing::deg;
using testing::KernelDriver;
using testing::nominal_sample;
using testing::uniform_map;

// Default reach of a zone of radius r: rover disc 1.3 m + r + margin 0.1 m.
constexpr double kDisc_m = 1.3;
constexpr double kMargin_m = 0.1;

// A directed 3 m straight arc from the origin, heading +x, driven until the pose estimate is at
// `at` (one 8 Hz sample).
KernelDriver driving_straight(Pose2 at, CommandId id = 1) {
  KernelDriver k = KernelDriver::ready();
  EXPECT_EQ(k.command(id, ArcCmd{0.0, 3.0}).count<AdmitMotion>(), 1U);
  k.advance(125);
  EXPECT_EQ(k.sample(nominal_sample(at)).size(), 0U);
  EXPECT_EQ(k.mode(), ModeId::moving);
  return k;
}

// The zone ends command `id` in this step with NO_PATH, motors stopped, and is itself stored.
void expect_stopped_by_zone(const KernelDriver& k, const ActionList& a, CommandId id,
                            CommandId keepout_id) {
  EXPECT_EQ(a.count<StopAllMotors>(), 1U) << "motors not stopped in the step the zone arrived";
  const FaultRaised* f = a.find<FaultRaised>();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->type, FaultType::NO_PATH);
  EXPECT_EQ(f->cls, FaultClass::goal);
  ASSERT_TRUE(completion_of(a, id).has_value());
  EXPECT_EQ(completion_of(a, id)->outcome, Outcome::goal_error);
  EXPECT_EQ(completion_of(a, id)->fault, FaultType::NO_PATH);
  ASSERT_TRUE(completion_of(a, keepout_id).has_value());
  EXPECT_EQ(completion_of(a, keepout_id)->outcome, Outcome::success);
  EXPECT_EQ(k.mode(), ModeId::idle) << "a Goal error does not latch";
  EXPECT_EQ(a.count<AdmitMotion>(), 0U);
}

void expect_runs_on(const KernelDriver& k, const ActionList& a, CommandId id, CommandId keepout_id) {
  EXPECT_EQ(a.count<StopAllMotors>(), 0U);
  EXPECT_EQ(a.count<FaultRaised>(), 0U);
  EXPECT_FALSE(completion_of(a, id).has_value());
  ASSERT_TRUE(completion_of(a, keepout_id).has_value());
  EXPECT_EQ(completion_of(a, keepout_id)->outcome, Outcome::success);
  EXPECT_EQ(k.mode(), ModeId::moving);
}

TEST(RealtimeKeepout, ZoneAheadOnTheRunningArcStopsItInThatStep) {
  KernelDriver k = driving_straight(Pose2{1.0, 0.0, 0.0});
  // Rest: (1, 0) to (3, 0). A zone of radius 0.3 at x = 4 is 1 m beyond its end, within the
  // 1.7 m reach.
  const auto a = k.command(2, KeepoutAddCmd{Keepout{4.0, 0.0, 0.3}});
  expect_stopped_by_zone(k, a, 1, 2);
  EXPECT_EQ(k.state().keepout_count, 1U);
  // Nothing of the arc completes later; a new arc into the zone is vetoed at admission.
  EXPECT_FALSE(completion_of(k.report(Report::primitive_done), 1).has_value());
  EXPECT_EQ(completion_of(k.command(3, ArcCmd{0.0, 3.0}), 3)->veto, VetoReason::keepout);
}

TEST(RealtimeKeepout, ZoneBesideOrBeyondTheRestIsJudgedAtTheReach) {
  // Rest (1, 0) → (3, 0); zone radius 0.3: reach 1.7 m. 2 cm inside it stops, 2 cm outside
  // does not — beyond the end and beside the middle of the rest.
  const double reach = kDisc_m + 0.3 + kMargin_m;
  for (const auto& [x, y] : {std::pair{3.0 + reach, 0.0}, std::pair{2.0, reach}}) {
    const double ux = x > 3.0 ? 1.0 : 0.0;
    const double uy = x > 3.0 ? 0.0 : 1.0;
    {
      KernelDriver k = driving_straight(Pose2{1.0, 0.0, 0.0});
      expect_stopped_by_zone(k, k.command(2, KeepoutAddCmd{Keepout{x - 0.02 * ux, y - 0.02 * uy, 0.3}}),
                             1, 2);
    }
    {
      KernelDriver k = driving_straight(Pose2{1.0, 0.0, 0.0});
      expect_runs_on(k, k.command(2, KeepoutAddCmd{Keepout{x + 0.02 * ux, y + 0.02 * uy, 0.3}}), 1, 2);
    }
  }
}

TEST(RealtimeKeepout, ZoneOnlyOnTheDrivenPartDoesNotStop) {
  // At x = 2.5 the rest is (2.5, 0) → (3, 0). A zone 1.6 m behind the rover would have vetoed
  // the arc at admission (it is within 1.7 m of the start) but is beyond reach of the rest.
  KernelDriver k = driving_straight(Pose2{2.5, 0.0, 0.0});
  const auto a = k.command(2, KeepoutAddCmd{Keepout{0.5, 0.0, 0.3}});
  expect_runs_on(k, a, 1, 2);
  EXPECT_EQ(k.state().keepout_count, 1U);
  // The arc then completes as usual.
  EXPECT_EQ(completion_of(k.report(Report::primitive_done), 1)->outcome, Outcome::success);
}

TEST(RealtimeKeepout, TheRestIsSweptFromTheLatestPoseNotFromThePlan) {
  // The estimate has drifted to (1.0, 0.8) heading 0.6 rad: DRIVE drives on with the commanded
  // curvature from there, 3 − |(1, 0.8)| = 1.72 m (never less than what is left to drive).
  const Pose2 at{1.0, 0.8, 0.6};
  const double rest = 3.0 - std::hypot(1.0, 0.8);
  const double ex = at.x_m + rest * std::cos(0.6);
  const double ey = at.y_m + rest * std::sin(0.6);
  // 1.4 m beyond the end of that rest (reach 1.5 m for radius 0.1): far from the planned line
  // y = 0 and from the same 1.72 m swept from the admission pose.
  const Keepout z{ex + 1.4 * std::cos(0.6), ey + 1.4 * std::sin(0.6), 0.1};
  KernelDriver k = driving_straight(at);
  expect_stopped_by_zone(k, k.command(2, KeepoutAddCmd{z}), 1, 2);
  // The same zone, had the arc been checked only along its plan, would not have stopped it.
  std::array<Keepout, kMaxKeepouts> zones{};
  zones[0] = z;
  EXPECT_EQ(check_keepouts(swept_path(Pose2{}, Primitive::arc(0.0, 3.0)), zones, 1,
                           k.state().limits),
            GateResult::clear);
}

TEST(RealtimeKeepout, RestOfAnArcKeepsItsCurvatureAndDirection) {
  // A backward left arc, κ = 0.5, 2 m, from the origin heading +x: it ends at
  // (−sin 1 / 0.5, (1 − cos 1) / 0.5) = (−1.683, 0.919) heading −1 rad. Half-way (1 m back) the
  // estimate is on the arc; a zone 1.45 m past the end, along the backward direction, is
  // within reach (1.5 m), and 1.55 m past it is not.
  KernelDriver base = KernelDriver::ready();
  ASSERT_EQ(base.command(1, ArcCmd{0.5, -2.0}).count<AdmitMotion>(), 1U);
  const Pose2 half{-std::sin(0.5) / 0.5, (1.0 - std::cos(0.5)) / 0.5, -0.5};
  base.sample(nominal_sample(half));
  const double end_x = -std::sin(1.0) / 0.5;
  const double end_y = (1.0 - std::cos(1.0)) / 0.5;
  // Driving backwards with heading −1 rad moves along (−cos 1, +sin 1).
  const double bx = -std::cos(1.0);
  const double by = std::sin(1.0);
  {
    KernelDriver k = base;
    expect_stopped_by_zone(k, k.command(2, KeepoutAddCmd{Keepout{end_x + 1.45 * bx, end_y + 1.45 * by, 0.1}}),
                           1, 2);
  }
  {
    KernelDriver k = base;
    expect_runs_on(k, k.command(2, KeepoutAddCmd{Keepout{end_x + 1.55 * bx, end_y + 1.55 * by, 0.1}}), 1, 2);
  }
}

TEST(RealtimeKeepout, ZoneTheRoverStandsInStopsEveryFootprintMotion) {
  {  // an arc
    KernelDriver k = driving_straight(Pose2{1.0, 0.0, 0.0});
    expect_stopped_by_zone(k, k.command(2, KeepoutAddCmd{Keepout{1.0, 0.0, 0.2}}), 1, 2);
  }
  {  // a turn in place: its footprint is the disc where it stands
    KernelDriver k = KernelDriver::ready();
    ASSERT_EQ(k.command(1, TurnInPlaceCmd{deg(90.0)}).count<AdmitMotion>(), 1U);
    expect_stopped_by_zone(k, k.command(2, KeepoutAddCmd{Keepout{0.0, 1.5, 0.2}}), 1, 2);
  }
  {  // past the arc's length already: the rest is a point, its disc still counts (reach 1.5 m)
    KernelDriver k = driving_straight(Pose2{3.2, 0.0, 0.0});
    expect_stopped_by_zone(k, k.command(2, KeepoutAddCmd{Keepout{3.2, 1.45, 0.1}}), 1, 2);
  }
}

TEST(RealtimeKeepout, SteeringIsNotKeepoutGatedWhileRunningAsAtAdmission) {
  KernelDriver k = KernelDriver::ready();
  ASSERT_EQ(k.command(1, SteerCmd{{0.3, 0.3, -0.3, -0.3}}).count<AdmitMotion>(), 1U);
  expect_runs_on(k, k.command(2, KeepoutAddCmd{Keepout{0.0, 0.0, 0.5}}), 1, 2);
}

TEST(RealtimeKeepout, AMotionErrorDueInTheSameStepOutranksIt) {
  // The zone arrives exactly at the arc's step deadline: DRIVE_TIMEOUT (Motion) is reported and
  // latches; NO_PATH (Goal) is not.
  KernelDriver k = KernelDriver::ready();
  const auto a = k.command(1, ArcCmd{0.0, 3.0});
  const std::uint32_t t = a.find<AdmitMotion>()->grant.step_timeout_ms();
  k.advance(t);
  const auto b = k.command(2, KeepoutAddCmd{Keepout{4.0, 0.0, 0.3}});
  ASSERT_NE(b.find<FaultRaised>(), nullptr);
  EXPECT_EQ(b.find<FaultRaised>()->type, FaultType::DRIVE_TIMEOUT);
  EXPECT_EQ(b.count<StopAllMotors>(), 1U);
  EXPECT_EQ(k.mode(), ModeId::latched);
  EXPECT_EQ(completion_of(b, 2)->outcome, Outcome::success);
}

TEST(RealtimeKeepout, AFullTableCannotHideAZoneAhead) {
  KernelDriver k = KernelDriver::ready();
  for (CommandId i = 0; i < kMaxKeepouts; ++i) {
    ASSERT_EQ(completion_of(k.command(10 + i, KeepoutAddCmd{Keepout{-100.0, 0.0, 1.0}}), 10 + i)->outcome,
              Outcome::success);
  }
  ASSERT_EQ(k.command(1, ArcCmd{0.0, 3.0}).count<AdmitMotion>(), 1U);
  const auto a = k.command(2, KeepoutAddCmd{Keepout{4.0, 0.0, 0.3}});
  EXPECT_EQ(a.count<StopAllMotors>(), 1U);
  EXPECT_EQ(a.find<FaultRaised>()->type, FaultType::NO_PATH);
  EXPECT_EQ(completion_of(a, 1)->fault, FaultType::NO_PATH);
  EXPECT_EQ(completion_of(a, 2)->veto, VetoReason::capacity) << "the zone itself is refused";
  EXPECT_EQ(k.state().keepout_count, kMaxKeepouts);
  EXPECT_EQ(k.mode(), ModeId::idle);
}

TEST(RealtimeKeepout, MalformedZonesAreRefusedAndTheArcRunsOn) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  KernelDriver k = driving_straight(Pose2{1.0, 0.0, 0.0});
  auto a = k.command(2, KeepoutAddCmd{Keepout{kNaN, 0.0, 0.3}});
  EXPECT_EQ(completion_of(a, 2)->veto, VetoReason::nonfinite);
  EXPECT_EQ(a.count<StopAllMotors>(), 0U);
  a = k.command(3, KeepoutAddCmd{Keepout{2.0, 0.0, 0.0}});
  EXPECT_EQ(completion_of(a, 3)->veto, VetoReason::envelope);
  EXPECT_EQ(k.mode(), ModeId::moving);
  EXPECT_EQ(k.state().keepout_count, 0U);
}

TEST(RealtimeKeepout, BetweenStepsTheNextProposalIsGated) {
  // A GO_TO_WAYPOINT in autonav, stationary between steps: the zone ends nothing (nothing runs),
  // the next proposal into it is vetoed keepout and the command goes on; one away from it moves.
  KernelDriver k = KernelDriver::ready();
  k.command(1, GoToWaypointCmd{10.0, 0.0, 0.5, DrivingMode::autonav});
  ASSERT_EQ(k.mode(), ModeId::stationary);
  auto a = k.command(2, KeepoutAddCmd{Keepout{2.5, 0.0, 0.3}});
  EXPECT_EQ(completion_of(a, 2)->outcome, Outcome::success);
  EXPECT_EQ(a.count<StopAllMotors>(), 0U);
  EXPECT_FALSE(completion_of(a, 1).has_value());
  a = k.propose(Primitive::arc(0.0, 1.0));
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::keepout);
  EXPECT_EQ(k.mode(), ModeId::stationary);
  EXPECT_EQ(k.propose(Primitive::arc(0.0, -1.0)).count<AdmitMotion>(), 1U);

  // A stepped visodom arc between its steps: the next step into the zone is vetoed.
  KernelDriver v = KernelDriver::ready();
  v.command(1, ArcCmd{0.0, 2.0, DrivingMode::visodom});
  ASSERT_EQ(v.propose(Primitive::arc(0.0, 1.0)).count<AdmitMotion>(), 1U);
  v.sample(nominal_sample(Pose2{1.0, 0.0, 0.0}));
  v.report(Report::primitive_done);
  ASSERT_EQ(v.mode(), ModeId::stationary);
  EXPECT_EQ(completion_of(v.command(2, KeepoutAddCmd{Keepout{3.2, 0.0, 0.3}}), 2)->outcome,
            Outcome::success);
  EXPECT_EQ(v.propose(Primitive::arc(0.0, 1.0)).find<Veto>()->reason, VetoReason::keepout);
  EXPECT_EQ(v.mode(), ModeId::stationary);
}

TEST(RealtimeKeepout, AZoneTheRoverStandsInVetoesEveryFootprintMoveUntilCleared) {
  KernelDriver k = KernelDriver::ready();
  EXPECT_EQ(completion_of(k.command(1, KeepoutAddCmd{Keepout{0.2, 0.0, 0.5}}), 1)->outcome,
            Outcome::success);
  EXPECT_EQ(completion_of(k.command(2, ArcCmd{0.0, 1.0}), 2)->veto, VetoReason::keepout);
  EXPECT_EQ(completion_of(k.command(3, ArcCmd{0.0, -1.0}), 3)->veto, VetoReason::keepout)
      << "not even out of it: the way out is the ground's call";
  EXPECT_EQ(completion_of(k.command(4, TurnInPlaceCmd{deg(45.0)}), 4)->veto, VetoReason::keepout);
  // Steering moves no footprint.
  EXPECT_EQ(k.command(5, SteerCmd{}).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  EXPECT_EQ(completion_of(k.command(6, KeepoutClearCmd{}), 6)->outcome, Outcome::success);
  EXPECT_EQ(k.command(7, ArcCmd{0.0, -1.0}).count<AdmitMotion>(), 1U);
}

TEST(RealtimeKeepout, RemainingPrimitiveNeverShorterThanWhatIsLeft) {
  // remaining_primitive: the length shrinks by the straight-line distance moved, never below 0;
  // direction and curvature kept; turns, steers and calibrations are their own rest.
  const Primitive arc = Primitive::arc(0.5, -2.0);
  const Primitive r = remaining_primitive(arc, Pose2{1.0, 1.0, 0.0}, Pose2{1.6, 1.8, 0.3});
  EXPECT_EQ(r.kind, PrimitiveKind::arc);
  EXPECT_DOUBLE_EQ(r.curvature_per_m, 0.5);
  EXPECT_DOUBLE_EQ(r.length_m, -1.0);  // |(0.6, 0.8)| = 1
  const Primitive gone = remaining_primitive(arc, Pose2{}, Pose2{5.0, 0.0, 0.0});
  EXPECT_EQ(gone.length_m, 0.0);
  EXPECT_TRUE(std::signbit(gone.length_m)) << "the direction is kept even at zero";
  const Primitive t = remaining_primitive(Primitive::turn(1.0), Pose2{}, Pose2{0.1, 0.0, 0.5});
  EXPECT_EQ(t.kind, PrimitiveKind::turn_in_place);
  EXPECT_DOUBLE_EQ(t.turn_rad, 1.0);
}

}  // namespace
}  // namespace mer::kernel
