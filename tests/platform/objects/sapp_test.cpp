// SAPP alone (platform/src/objects/sapp.hpp): pose from wheel odometry and the gyro heading, the
// IMU-outage error, parameter changes, and visual-odometry pose corrections (applied only between
// primitives; refused while a grant is live or when not finite; logged either way).
#include "objects/sapp.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "mer/platform/math.hpp"
#include "support/component_harness.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::entries;

class SappTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  Sapp sapp{ParamSet::for_profile(Profile::spirit), MobilityGeometry{}, kernel::Pose2{1.0, 2.0, 0.0}, log};
  ComponentHarness h{ObjectId::sapp, sapp};
  MotorStatus motors;
  ImuState imu;
  double t_s = 0.0;

  SappTest() {
    imu.valid = true;
    cycle();  // the first cycle only records where the wheels are
  }
  void cycle() {
    t_s += kCycle_s;
    h.set_time(t_s);
    h.post(ObjectId::imu, imu);
    h.post(ObjectId::mot, motors);
    h.tick(t_s);
  }
  void roll_wheels(double revolutions) {
    for (std::size_t w = 0; w < kWheelCount; ++w) motors.position_rad[w] += revolutions * math::kTwoPi;
  }
  [[nodiscard]] const kernel::Pose2& pose() const { return sapp.estimate().pose; }
  void correct(const kernel::Pose2& corrects, const kernel::Pose2& corrected, std::uint32_t serial = 1) {
    h.post(ObjectId::nav, PoseCorrection{serial, t_s, corrects, corrected});
  }
};

TEST_F(SappTest, AdvancesByTheWheelsAlongTheGyroHeading) {
  imu.yaw_rad = 0.5;
  roll_wheels(1.0);  // one revolution of 25 cm wheels: 0.785 m
  cycle();
  const double d = math::kTwoPi * 0.125;
  // The heading turned from 0 to 0.5 over the cycle: the step goes along the mean, 0.25.
  EXPECT_NEAR(pose().x_m, 1.0 + d * std::cos(0.25), 1e-9);
  EXPECT_NEAR(pose().y_m, 2.0 + d * std::sin(0.25), 1e-9);
  EXPECT_NEAR(pose().heading_rad, 0.5, 1e-12);
  EXPECT_NEAR(sapp.estimate().odometry_m, d, 1e-9);
  for (const ObjectId to : {ObjectId::drive, ObjectId::mobm, ObjectId::img}) {
    EXPECT_NEAR(h.last<PoseEstimate>(to)->pose.x_m, pose().x_m, 0.0);
  }
}

TEST_F(SappTest, AnImuOutageLongerThanItsTimeoutIsASappError) {
  imu.valid = false;
  for (int i = 0; i < 4; ++i) cycle();  // 0.5 s: not yet (sapp.imu_timeout_s = 0.5)
  EXPECT_TRUE(h.sent<KernelInput>(ObjectId::krn).empty());
  EXPECT_TRUE(sapp.estimate().valid);
  cycle();
  ASSERT_EQ(h.sent<KernelInput>(ObjectId::krn).size(), 1U);
  const auto r = std::get<kernel::SubsystemReport>(h.sent<KernelInput>(ObjectId::krn)[0].body);
  EXPECT_EQ(r.report, kernel::Report::sapp_error);
  EXPECT_FALSE(sapp.estimate().valid);
}

TEST_F(SappTest, ARuntimeParameterChangeTakesEffect) {
  std::array<char, 48> n{};
  const std::string_view name = "sapp.imu_timeout_s";
  std::copy(name.begin(), name.end(), n.begin());
  h.post(ObjectId::cmd, ParamChanged{n, 2.0});
  imu.valid = false;
  for (int i = 0; i < 12; ++i) cycle();  // 1.5 s < 2 s
  EXPECT_TRUE(h.sent<KernelInput>(ObjectId::krn).empty());
}

TEST_F(SappTest, AppliesACorrectionBetweenPrimitivesAndKeepsItUnderTheGyro) {
  const kernel::Pose2 before = pose();
  correct(before, {before.x_m + 0.3, before.y_m - 0.1, before.heading_rad + 0.05});
  EXPECT_NEAR(pose().x_m, 1.3, 1e-12);
  EXPECT_NEAR(pose().y_m, 1.9, 1e-12);
  EXPECT_NEAR(pose().heading_rad, 0.05, 1e-12);
  const auto logged = entries<PoseCorrectionLog>(log.drain());
  ASSERT_EQ(logged.size(), 1U);
  EXPECT_TRUE(logged[0].applied);
  EXPECT_NEAR(logged[0].before.x_m, 1.0, 0.0);
  EXPECT_NEAR(logged[0].after.x_m, 1.3, 1e-12);
  // The gyro still reads 0: the corrected heading survives the next cycles.
  cycle();
  cycle();
  EXPECT_NEAR(pose().heading_rad, 0.05, 1e-12);
}

TEST_F(SappTest, ACorrectionKeepsTheMotionSinceItsImagesWereTaken) {
  const kernel::Pose2 at_images = pose();  // (1, 2, 0)
  roll_wheels(1.0);
  cycle();                                 // 0.785 m along +x since
  const kernel::Pose2 now = pose();
  // Visual odometry: at the images the rover was really at (1, 2.5) facing +y.
  correct(at_images, {1.0, 2.5, math::kHalfPi});
  const math::Pose2 expect = math::from_kernel(kernel::Pose2{1.0, 2.5, math::kHalfPi}) *
                             math::from_kernel(at_images).inverse() * math::from_kernel(now);
  EXPECT_NEAR(pose().x_m, expect.translation().x(), 1e-12);
  EXPECT_NEAR(pose().y_m, expect.translation().y(), 1e-12);
  EXPECT_NEAR(pose().y_m, 2.5 + (now.x_m - 1.0), 1e-12);  // the 0.785 m now run along +y
  EXPECT_NEAR(pose().heading_rad, math::kHalfPi, 1e-12);
}

TEST_F(SappTest, RefusesACorrectionWhileAPrimitiveRuns) {
  h.post(ObjectId::krn, GrantIssued{3, kernel::PrimitiveKind::arc});
  const kernel::Pose2 before = pose();
  correct(before, {5.0, 5.0, 1.0});
  EXPECT_EQ(pose().x_m, before.x_m);
  auto logged = entries<PoseCorrectionLog>(log.drain());
  ASSERT_EQ(logged.size(), 1U);
  EXPECT_FALSE(logged[0].applied);
  EXPECT_EQ(logged[0].refusal, CorrectionRefusal::primitive_running);
  // Once the primitive has ended (the grant revoked), a correction applies.
  h.post(ObjectId::krn, GrantRevoked{3});
  correct(pose(), {5.0, 5.0, 1.0}, 2);
  EXPECT_NEAR(pose().x_m, 5.0, 1e-12);
  logged = entries<PoseCorrectionLog>(log.drain());
  ASSERT_EQ(logged.size(), 1U);
  EXPECT_TRUE(logged[0].applied);
}

TEST_F(SappTest, RefusesANonFiniteCorrection) {
  const kernel::Pose2 before = pose();
  correct(before, {std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
  EXPECT_EQ(pose().x_m, before.x_m);
  const auto logged = entries<PoseCorrectionLog>(log.drain());
  ASSERT_EQ(logged.size(), 1U);
  EXPECT_EQ(logged[0].refusal, CorrectionRefusal::not_finite);
}

}  // namespace
}  // namespace mer::platform
