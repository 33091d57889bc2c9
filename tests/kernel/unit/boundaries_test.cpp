// Each kernel rule at its boundary, through the real step: a value exactly at a limit and the
// next double beyond it, each motor against its own limit, a breach and a deadline due in the same
// sample, TURN_TO_A_ROCK turns against what is left of the wedge, stepped-arc steps against what
// is left of the arc. These are the unit layer for rules that the exhaustive and property checks
// reach only by their generators (tests/mutation/README.md "single points of failure").
// [KRN-REA-001, KRN-REA-003, KRN-FLT-002, KRN-FLT-006, KRN-ADM-004, KRN-ADM-005, KRN-LIM-002]
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "kernel_harness.hpp"

namespace mer::kernel {
namespace {

using testing::completion_of;
using testing::KernelDriver;
using testing::nominal_sample;
using testing::pitched;
using testing::rolled;

constexpr double kInf = std::numeric_limits<double>::infinity();
double above(double x) { return std::nextafter(x, kInf); }

KernelDriver moving(const KernelParams& p = KernelParams::defaults()) {
  KernelDriver k = KernelDriver::ready(p);
  EXPECT_EQ(k.command(1, ArcCmd{0.0, 1.0}).count<AdmitMotion>(), 1U);
  return k;
}

std::optional<FaultType> raised(const ActionList& a) {
  const FaultRaised* f = a.find<FaultRaised>();
  return f != nullptr ? std::optional<FaultType>{f->type} : std::nullopt;
}

std::optional<VetoReason> vetoed(const ActionList& a) {
  const Veto* v = a.find<Veto>();
  return v != nullptr ? std::optional<VetoReason>{v->reason} : std::nullopt;
}

TEST(Boundaries, EachMotorIsHeldToItsOwnCurrentLimit) {
  // Drive motors 0–5 against drive_current_limit_a (3 A), steering motors 6–9 against
  // steer_current_limit_a (2 A): exactly at the limit is within it, the next double is beyond.
  for (std::size_t i = 0; i < kMotorCount; ++i) {
    SCOPED_TRACE(i);
    KernelDriver k = moving();
    const Limits& l = k.state().limits;
    const double limit = i < kDriveMotorCount ? l.drive_current_limit_a : l.steer_current_limit_a;
    SensorSample x = nominal_sample();
    x.current_a[i] = -limit;
    EXPECT_EQ(raised(k.sample(x)), std::nullopt);
    x.current_a[i] = limit;
    EXPECT_EQ(raised(k.sample(x)), std::nullopt);
    x.current_a[i] = above(limit);
    EXPECT_EQ(raised(k.sample(x)), FaultType::MOT);
    EXPECT_EQ(k.mode(), ModeId::latched);
  }
  // A steering motor between its own limit and the drive motors' is over current.
  KernelDriver k = moving();
  SensorSample x = nominal_sample();
  x.current_a[static_cast<std::size_t>(Motor::steer_rf)] = 2.5;
  EXPECT_EQ(raised(k.sample(x)), FaultType::MOT);
}

TEST(Boundaries, TiltNorthAndSuspensionExactlyAtTheirLimits) {
  {  // tilt limit 0°: level is exactly at it (cos = 1, R33 = 1), the least roll is beyond
    KernelParams p = KernelParams::defaults();
    p.tilt_limit_deg = 0.0;
    KernelDriver k = moving(p);
    EXPECT_EQ(raised(k.sample(nominal_sample())), std::nullopt);
    SensorSample x = nominal_sample();
    x.q_SB = rolled(1e-6);
    EXPECT_EQ(raised(k.sample(x)), FaultType::TILT);
  }
  {  // northerly minimum 0°: level is exactly at it, the least southward pitch is below
    KernelParams p = KernelParams::defaults();
    p.north_check_enabled = 1.0;
    p.north_tilt_min_deg = 0.0;
    KernelDriver k = moving(p);
    EXPECT_EQ(raised(k.sample(nominal_sample())), std::nullopt);
    SensorSample x = nominal_sample();
    x.q_SB = pitched(-1e-6);
    EXPECT_EQ(raised(k.sample(x)), FaultType::NORTH);
  }
  for (int which = 0; which < 3; ++which) {  // rocker, left bogie, right bogie
    SCOPED_TRACE(which);
    KernelDriver k = moving();
    const Limits& l = k.state().limits;
    const double limit = which == 0 ? l.rocker_limit_rad : l.bogie_limit_rad;
    SensorSample x = nominal_sample();
    double& v = which == 0 ? x.rocker_rad : which == 1 ? x.bogie_left_rad : x.bogie_right_rad;
    v = -limit;
    EXPECT_EQ(raised(k.sample(x)), std::nullopt);
    v = limit;
    EXPECT_EQ(raised(k.sample(x)), std::nullopt);
    v = above(limit);
    EXPECT_EQ(raised(k.sample(x)), FaultType::SUSPENSION);
  }
}

TEST(Boundaries, AReactiveBreachOutranksADeadlineDueInTheSameSample) {
  {  // the step deadline (DRIVE_TIMEOUT, Motion) and a tilt (TILT, Motion, higher priority)
    KernelDriver k = KernelDriver::ready();
    const auto a = k.command(1, ArcCmd{0.0, 1.0});
    k.advance(a.find<AdmitMotion>()->grant.step_timeout_ms());
    SensorSample x = nominal_sample();
    x.q_SB = rolled(0.7);
    const auto b = k.sample(x);
    EXPECT_EQ(raised(b), FaultType::TILT);
    EXPECT_EQ(completion_of(b, 1)->fault, FaultType::TILT);
    EXPECT_EQ(k.state().mode.index(), 1U);
    EXPECT_EQ(std::get<Latched>(k.state().mode).fault, FaultType::TILT);
  }
  {  // the command's own timeout (WAYPT_TIMEOUT, Goal) and a contact switch (CSW, Motion)
    KernelDriver k = KernelDriver::ready();
    k.command(1, GoToWaypointCmd{10.0, 0.0, 0.5, DrivingMode::autonav}, 5000);
    ASSERT_EQ(k.mode(), ModeId::stationary);
    k.advance(5000);
    SensorSample x = nominal_sample();
    x.contact_switch = true;
    const auto b = k.sample(x);
    EXPECT_EQ(raised(b), FaultType::CSW);
    EXPECT_EQ(k.mode(), ModeId::latched) << "the Motion error latches although a Goal one was due";
  }
  {  // the time-of-day limit (TOD, Goal) and an over-current (MOT, Motion)
    KernelDriver k = KernelDriver::ready();
    GroundCommand c = testing::ground(1, ArcCmd{0.0, 1.0});
    c.tod_limited = true;
    c.tod_limit_ms = k.now().tod_ms + 1000U;
    k.command(c);
    k.advance(1000);
    SensorSample x = nominal_sample();
    x.current_a[0] = 5.0;
    EXPECT_EQ(raised(k.sample(x)), FaultType::MOT);
    EXPECT_EQ(k.mode(), ModeId::latched);
  }
}

TEST(Boundaries, TurnToARockAgainstWhatIsLeftOfItsWedge) {
  // Wedge [−0.5, 0.75] rad (exact in binary64). After 0.25 rad, 0.5 more reaches the upper edge
  // exactly (admitted) and 0.5 + 1e-12 would pass it (mismatch), though it is inside the wedge
  // on its own; from 0.75, −1.25 reaches the lower edge and −1.25 − 1e-12 passes it.
  KernelDriver k = KernelDriver::ready();
  k.command(1, TurnToRockCmd{-0.5, 0.75});
  ASSERT_EQ(k.mode(), ModeId::stationary);
  ASSERT_EQ(k.propose(Primitive::turn(0.25)).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  EXPECT_EQ(vetoed(k.propose(Primitive::turn(0.5 + 1e-12))), VetoReason::mismatch);
  ASSERT_EQ(k.propose(Primitive::turn(0.5)).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  EXPECT_EQ(vetoed(k.propose(Primitive::turn(1e-12))), VetoReason::mismatch);
  EXPECT_EQ(vetoed(k.propose(Primitive::turn(-1.25 - 1e-12))), VetoReason::mismatch);
  ASSERT_EQ(k.propose(Primitive::turn(-1.25)).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  EXPECT_EQ(vetoed(k.propose(Primitive::turn(-1e-12))), VetoReason::mismatch);
  EXPECT_EQ(k.mode(), ModeId::stationary);
  EXPECT_EQ(completion_of(k.report(Report::goal_reached), 1)->outcome, Outcome::success);
}

TEST(Boundaries, SteppedArcStepsAgainstWhatIsLeftOfTheArc) {
  // A visodom arc of 1.5 m with 1 m imaging steps: after 1 m, a step may be the 0.5 m left plus
  // the 1 µm tolerance; the arc is then done.
  for (const double extra : {0.9e-6, 1.1e-6}) {
    SCOPED_TRACE(extra);
    KernelDriver k = KernelDriver::ready();
    k.command(1, ArcCmd{0.0, 1.5, DrivingMode::visodom});
    ASSERT_EQ(k.propose(Primitive::arc(0.0, 1.0)).count<AdmitMotion>(), 1U);
    EXPECT_FALSE(completion_of(k.report(Report::primitive_done), 1).has_value());
    const auto a = k.propose(Primitive::arc(0.0, 0.5 + extra));
    if (extra < 1e-6) {
      ASSERT_EQ(a.count<AdmitMotion>(), 1U);
      EXPECT_EQ(completion_of(k.report(Report::primitive_done), 1)->outcome, Outcome::success);
    } else {
      EXPECT_EQ(vetoed(a), VetoReason::mismatch);
      EXPECT_EQ(k.mode(), ModeId::stationary);
    }
  }
  // The step limit itself (max_image_step_m) is admitted, the next double is not.
  KernelDriver k = KernelDriver::ready();
  k.command(1, ArcCmd{0.0, 3.0, DrivingMode::visodom});
  const double step = k.state().limits.max_image_step_m;
  EXPECT_EQ(vetoed(k.propose(Primitive::arc(0.0, above(step)))), VetoReason::envelope);
  EXPECT_EQ(k.propose(Primitive::arc(0.0, step)).count<AdmitMotion>(), 1U);
}

}  // namespace
}  // namespace mer::kernel
