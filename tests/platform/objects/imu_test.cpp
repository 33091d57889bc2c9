// IMU alone (platform/src/objects/imu.hpp): levelling from the accelerometers at the start,
// heading from the ground, gyro propagation, the complementary levelling, heading unwrapping,
// dropouts.
#include "objects/imu.hpp"

#include <gtest/gtest.h>

#include "mer/platform/math.hpp"
#include "support/component_harness.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
constexpr double kG = 3.71;

class ImuTest : public ::testing::Test {
 protected:
  Imu imu{0.7};  // start heading from the ground
  ComponentHarness h{ObjectId::imu, imu};
  double t_s = 0.0;

  // One 8 Hz sample: the gravity a body at (pitch, roll) feels, and the body rate.
  void sample(double pitch_rad, double roll_rad, const math::Vec3& rate_rad_per_s = math::Vec3::Zero(),
              bool valid = true) {
    t_s += kCycle_s;
    HardwareFrame f;
    f.t_s = t_s;
    f.imu.valid = valid;
    const math::Vec3 g_B = math::from_heading_pitch_roll(0.0, pitch_rad, roll_rad).conjugate() * math::Vec3{0, 0, kG};
    for (int i = 0; i < 3; ++i) {
      f.imu.accel_mps2[static_cast<std::size_t>(i)] = g_B[i];
      f.imu.rate_rad_per_s[static_cast<std::size_t>(i)] = rate_rad_per_s[i];
    }
    h.set_time(t_s);
    h.post(ObjectId::hw, HwReadings{f});
  }
};

TEST_F(ImuTest, LevelsFromTheAccelerometersAndTakesTheHeadingFromTheGround) {
  sample(0.1, -0.05);
  const ImuState& s = imu.state();
  EXPECT_TRUE(s.valid);
  EXPECT_NEAR(s.pitch_rad, 0.1, 1e-12);
  EXPECT_NEAR(s.roll_rad, -0.05, 1e-12);
  EXPECT_NEAR(s.yaw_rad, 0.7, 1e-12);
  EXPECT_NEAR(math::heading_pitch_roll(s.q_SB).heading_rad, 0.7, 1e-12);
  for (const ObjectId to : {ObjectId::sapp, ObjectId::drive, ObjectId::img}) {
    ASSERT_EQ(h.sent<ImuState>(to).size(), 1U);
    EXPECT_NEAR(h.sent<ImuState>(to)[0].pitch_rad, 0.1, 1e-12);
  }
}

TEST_F(ImuTest, IntegratesTheGyroHeading) {
  sample(0.0, 0.0);
  for (int i = 0; i < 8; ++i) sample(0.0, 0.0, {0.0, 0.0, 0.2});  // 1 s at 0.2 rad/s
  EXPECT_NEAR(imu.state().yaw_rad, 0.9, 1e-9);
  EXPECT_NEAR(imu.state().pitch_rad, 0.0, 1e-9);
}

TEST_F(ImuTest, UnwrapsTheHeadingPastHalfATurn) {
  sample(0.0, 0.0);
  for (int i = 0; i < 40; ++i) sample(0.0, 0.0, {0.0, 0.0, 1.0});  // 5 rad in 5 s
  EXPECT_NEAR(imu.state().yaw_rad, 5.7, 1e-9);
  EXPECT_NEAR(math::heading_pitch_roll(imu.state().q_SB).heading_rad, math::wrap_pi(5.7), 1e-9);
}

TEST_F(ImuTest, PullsRollAndPitchTowardGravityWithItsTimeConstant) {
  sample(0.0, 0.0);
  // The body now feels gravity tilted by 0.1 rad of pitch but the gyro saw no rotation: the
  // complementary filter closes the gap with a 5 s time constant.
  for (int i = 0; i < 40; ++i) sample(0.1, 0.0);  // 5 s
  EXPECT_GT(imu.state().pitch_rad, 0.1 * (1.0 - 0.45));
  EXPECT_LT(imu.state().pitch_rad, 0.1 * (1.0 - 0.30));
  for (int i = 0; i < 400; ++i) sample(0.1, 0.0);
  EXPECT_NEAR(imu.state().pitch_rad, 0.1, 1e-4);
}

TEST_F(ImuTest, ADropoutIsAnInvalidState) {
  sample(0.0, 0.0);
  sample(0.0, 0.0, math::Vec3::Zero(), /*valid=*/false);
  EXPECT_FALSE(imu.state().valid);
  EXPECT_FALSE(h.last<ImuState>(ObjectId::sapp)->valid);
}

}  // namespace
}  // namespace mer::platform
