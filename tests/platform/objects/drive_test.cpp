// DRIVE alone (platform/src/objects/drive.hpp): an admitted primitive's steering phase then its
// wheels, each start under the grant's serial; the termination rules; stops; wheel dragging;
// CAL_STEERING's bad-pot check; the tables' CRC report; the kernel's 8 Hz sample; parameter
// changes.
#include "objects/drive.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"
#include "support/grants.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::grant_for;

std::array<char, 48> param_name(std::string_view n) {
  std::array<char, 48> out{};
  std::copy(n.begin(), n.end(), out.begin());
  return out;
}

class DriveTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  MobilityGeometry geometry;
  Drive drive{ParamSet::for_profile(Profile::spirit), geometry, log};
  ComponentHarness h{ObjectId::drive, drive};
  MotorStatus motors;
  double t_s = 0.125;

  void status() { h.post(ObjectId::mot, motors); }
  void tick() {
    t_s += kCycle_s;
    h.tick(t_s);
  }
  // The steering pots read what the last steering group commanded.
  void steer_to_last_goal() {
    const auto g = h.last<MotorGroupCommand>(ObjectId::mot);
    for (std::size_t c = 0; c < kCornerCount; ++c) {
      motors.steer_pot_rad[c] = g->goal_rad[6 + c];
      motors.position_rad[6 + c] = g->goal_rad[6 + c];
    }
    status();
  }
  std::vector<kernel::Report> reports() const {
    std::vector<kernel::Report> out;
    for (const KernelInput& k : h.sent<KernelInput>(ObjectId::krn)) {
      if (const auto* r = std::get_if<kernel::SubsystemReport>(&k.body)) out.push_back(r->report);
    }
    return out;
  }
};

TEST_F(DriveTest, SendsTheKernelItsSampleAndTheTablesVerdictEveryCycle) {
  motors.current_a[3] = 1.5;
  motors.rocker_left_rad = 0.1;
  status();
  tick();
  tick();
  const auto inputs = h.sent<KernelInput>(ObjectId::krn);
  int samples = 0;
  for (const KernelInput& k : inputs) {
    if (const auto* s = std::get_if<kernel::SensorSample>(&k.body)) {
      ++samples;
      EXPECT_DOUBLE_EQ(s->current_a[3], 1.5);
      EXPECT_DOUBLE_EQ(s->rocker_rad, 0.1);
    }
  }
  EXPECT_EQ(samples, 2);
  EXPECT_EQ(reports(), std::vector<kernel::Report>{kernel::Report::tables_ok});  // once, then on change
  drive.corrupt_tables();
  tick();
  EXPECT_EQ(reports().back(), kernel::Report::tables_bad);
}

TEST_F(DriveTest, RunsAnArcSteeringFirstThenTheWheelsUnderTheGrantAndEndsWhenHalfTheWheelsAreDone) {
  const kernel::MotionGrant grant = grant_for(kernel::ArcCmd{0.5, 1.0});
  const ArcPlan plan = *plan_arc(geometry, 0.5, 1.0);
  status();
  h.post(ObjectId::krn, MotionGranted{grant});
  auto g = h.last<MotorGroupCommand>(ObjectId::mot);
  ASSERT_TRUE(g);
  EXPECT_EQ(g->mask, kSteerMotorMask);
  EXPECT_EQ(g->grant, grant.serial());
  for (std::size_t c = 0; c < kCornerCount; ++c) EXPECT_DOUBLE_EQ(g->goal_rad[6 + c], plan.steer_rad[c]);
  // The steering phase lasts as long as the largest angle at drive.steer_rate_dps (8 deg/s).
  double worst = 0.0;
  for (const double a : plan.steer_rad) worst = std::max(worst, std::fabs(a));
  EXPECT_NEAR(g->duration_s, worst / math::deg_to_rad(8.0), 1e-12);

  tick();  // steering not there yet: no wheels
  EXPECT_EQ(h.sent<MotorGroupCommand>(ObjectId::mot).size(), 1U);
  steer_to_last_goal();
  tick();
  g = h.last<MotorGroupCommand>(ObjectId::mot);
  EXPECT_EQ(g->mask, kWheelMotorMask);
  EXPECT_EQ(g->grant, grant.serial());
  for (std::size_t w = 0; w < kWheelCount; ++w) EXPECT_NEAR(g->goal_rad[w], plan.revolutions[w] * math::kTwoPi, 1e-12);

  // Two wheels done is not half of six; three is.
  for (std::size_t w : {0U, 1U}) motors.position_rad[w] = g->goal_rad[w];
  status();
  tick();
  EXPECT_TRUE(h.sent<PrimitiveEnded>(ObjectId::mobm).empty());
  motors.position_rad[2] = g->goal_rad[2];
  status();
  tick();
  EXPECT_EQ(reports().back(), kernel::Report::primitive_done);
  EXPECT_TRUE(h.last<MotorGroupCommand>(ObjectId::mot)->stop);
  ASSERT_EQ(h.sent<PrimitiveEnded>(ObjectId::mobm).size(), 1U);
  EXPECT_TRUE(h.sent<PrimitiveEnded>(ObjectId::mobm)[0].nominal);
  EXPECT_EQ(h.sent<PrimitiveEnded>(ObjectId::mobm)[0].serial, grant.serial());
}

// Issue 11: MOT's controllers stop each wheel within a dead band of its goal and idle motors are
// unpowered, so "half the wheels rotated the precomputed amount" can stay a hundredth of a radian
// short for ever. A wheel group MOT completed without a fault ends the arc nominally; a running
// group, or one that ended on a wheel fault, does not.
TEST_F(DriveTest, EndsAnArcWhenMotCompletesTheWheelGroupJustShortOfTheAmount) {
  const kernel::MotionGrant grant = grant_for(kernel::ArcCmd{0.0, 1.0});
  status();
  h.post(ObjectId::krn, MotionGranted{grant});
  tick();
  steer_to_last_goal();
  tick();
  const auto g = h.last<MotorGroupCommand>(ObjectId::mot);
  ASSERT_EQ(g->mask, kWheelMotorMask);
  motors.group_active = true;
  for (std::size_t w = 0; w < kWheelCount; ++w) motors.position_rad[w] = g->goal_rad[w] - 0.01;
  status();
  for (int i = 0; i < 4; ++i) tick();  // running, just short: not done
  EXPECT_TRUE(h.sent<PrimitiveEnded>(ObjectId::mobm).empty());

  motors.fault_bits = 1U << 4;  // the group ended on a wheel fault: not a completion
  motors.group_active = false;
  status();
  tick();
  EXPECT_TRUE(h.sent<PrimitiveEnded>(ObjectId::mobm).empty());

  motors.fault_bits = 0;  // completed, no fault
  status();
  tick();
  EXPECT_EQ(reports().back(), kernel::Report::primitive_done);
  ASSERT_EQ(h.sent<PrimitiveEnded>(ObjectId::mobm).size(), 1U);
  EXPECT_TRUE(h.sent<PrimitiveEnded>(ObjectId::mobm)[0].nominal);
}

TEST_F(DriveTest, IgnoresAGrantThatDoesNotComeFromTheKernelObject) {
  status();
  h.post(ObjectId::mobm, MotionGranted{grant_for(kernel::ArcCmd{0.0, 1.0})});
  EXPECT_TRUE(h.sent<MotorGroupCommand>(ObjectId::mot).empty());
}

TEST_F(DriveTest, StopsOnTheKernelsStopAndSaysThePrimitiveEndedOffNominal) {
  status();
  h.post(ObjectId::krn, MotionGranted{grant_for(kernel::ArcCmd{0.0, 1.0})});
  h.post(ObjectId::krn, MotorsStop{});
  EXPECT_TRUE(h.last<MotorGroupCommand>(ObjectId::mot)->stop);
  ASSERT_EQ(h.sent<PrimitiveEnded>(ObjectId::mobm).size(), 1U);
  EXPECT_FALSE(h.sent<PrimitiveEnded>(ObjectId::mobm)[0].nominal);
  tick();  // nothing more happens
  EXPECT_EQ(h.sent<MotorGroupCommand>(ObjectId::mot).size(), 2U);
}

TEST_F(DriveTest, DragsTheDisabledWheelAfterARuntimeParameterChange) {
  h.post(ObjectId::cmd, ParamChanged{param_name("drive.disabled_wheel"), 2.0});  // lm
  status();
  h.post(ObjectId::krn, MotionGranted{grant_for(kernel::ArcCmd{0.0, 1.0})});
  steer_to_last_goal();
  tick();
  const auto g = h.last<MotorGroupCommand>(ObjectId::mot);
  EXPECT_EQ(g->mask, kWheelMotorMask & ~(1U << 1));
  EXPECT_EQ(g->free_mask, 1U << 1);
}

TEST_F(DriveTest, ASteeringRateChangeChangesTheSteeringPhase) {
  h.post(ObjectId::cmd, ParamChanged{param_name("drive.steer_rate_dps"), 16.0});
  status();
  h.post(ObjectId::krn, MotionGranted{grant_for(kernel::ArcCmd{1.0, 1.0})});
  const ArcPlan plan = *plan_arc(geometry, 1.0, 1.0);
  double worst = 0.0;
  for (const double a : plan.steer_rad) worst = std::max(worst, std::fabs(a));
  EXPECT_NEAR(h.last<MotorGroupCommand>(ObjectId::mot)->duration_s, worst / math::deg_to_rad(16.0), 1e-12);
}

TEST_F(DriveTest, CalSteeringReportsABadPotentiometer) {
  status();
  h.post(ObjectId::krn, MotionGranted{grant_for(kernel::CalSteeringCmd{})});
  EXPECT_EQ(h.last<MotorGroupCommand>(ObjectId::mot)->mask, kSteerMotorMask);  // steering only
  // The encoders reach +20°, one pot reads 5° off.
  const auto g = h.last<MotorGroupCommand>(ObjectId::mot);
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    motors.position_rad[6 + c] = g->goal_rad[6 + c];
    motors.steer_pot_rad[c] = g->goal_rad[6 + c] + (c == 2 ? math::deg_to_rad(5.0) : 0.0);
  }
  motors.group_active = false;
  status();
  for (int i = 0; i < 6; ++i) tick();
  EXPECT_EQ(reports().back(), kernel::Report::pot_bad);
  EXPECT_TRUE(h.last<MotorGroupCommand>(ObjectId::mot)->stop);
}

TEST_F(DriveTest, ATurnInPlaceEndsOnTheGyroHeading) {
  const kernel::MotionGrant grant = grant_for(kernel::TurnInPlaceCmd{0.5});
  ImuState imu;
  imu.valid = true;
  h.post(ObjectId::imu, imu);
  status();
  h.post(ObjectId::krn, MotionGranted{grant});
  steer_to_last_goal();
  tick();
  EXPECT_EQ(h.last<MotorGroupCommand>(ObjectId::mot)->mask, kWheelMotorMask);
  motors.group_active = true;
  status();
  imu.yaw_rad = 0.45;  // 0.05 rad short: more than drive.turn_tolerance_deg (0.5°)
  h.post(ObjectId::imu, imu);
  tick();
  EXPECT_TRUE(h.sent<PrimitiveEnded>(ObjectId::mobm).empty());
  imu.yaw_rad = 0.4995;
  h.post(ObjectId::imu, imu);
  tick();
  EXPECT_EQ(reports().back(), kernel::Report::primitive_done);
}

}  // namespace
}  // namespace mer::platform
