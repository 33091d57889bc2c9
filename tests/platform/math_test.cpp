// The math vocabulary (mer/platform/math.hpp): unit conversions, angle wrapping, the z-y-x
// attitude convention of SPEC.md's poses, tilt, and the kernel boundary conversions.
#include "mer/platform/math.hpp"

#include <gtest/gtest.h>

namespace mer::math {
namespace {

TEST(Math, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), kPi);
  EXPECT_DOUBLE_EQ(rad_to_deg(kHalfPi), 90.0);
  EXPECT_DOUBLE_EQ(rad_to_deg(deg_to_rad(37.5)), 37.5);
}

TEST(Math, WrapPi) {
  EXPECT_NEAR(wrap_pi(3.0 * kPi / 2.0), -kHalfPi, 1e-15);
  EXPECT_NEAR(wrap_pi(-3.0 * kPi / 2.0), kHalfPi, 1e-15);
  EXPECT_NEAR(wrap_pi(10.0 * kTwoPi + 0.25), 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(wrap_pi(0.5), 0.5);
}

TEST(Math, HeadingPitchRollRoundTrip) {
  // A known attitude: 30° heading, 10° nose down (positive pitch about +y), 5° roll to the right.
  const double h = deg_to_rad(30.0), p = deg_to_rad(10.0), r = deg_to_rad(5.0);
  const Quat q = from_heading_pitch_roll(h, p, r);
  const HeadingPitchRoll e = heading_pitch_roll(q);
  EXPECT_NEAR(e.heading_rad, h, 1e-14);
  EXPECT_NEAR(e.pitch_rad, p, 1e-14);
  EXPECT_NEAR(e.roll_rad, r, 1e-14);
  // The body's x axis points along the heading, raised by -pitch.
  const Vec3 x_W = q * Vec3::UnitX();
  EXPECT_NEAR(std::atan2(x_W.y(), x_W.x()), h, 1e-14);
  EXPECT_NEAR(x_W.z(), -std::sin(p), 1e-14);
}

TEST(Math, TiltIsTheAngleOfTheBodyZAxis) {
  EXPECT_DOUBLE_EQ(tilt_rad(Quat::Identity()), 0.0);
  // Heading does not tilt; pitch and roll do, and combine into the angle of body z from up.
  EXPECT_NEAR(tilt_rad(from_heading_pitch_roll(2.0, 0.0, 0.0)), 0.0, 1e-15);
  EXPECT_NEAR(tilt_rad(from_heading_pitch_roll(0.7, deg_to_rad(20.0), 0.0)), deg_to_rad(20.0), 1e-14);
  const Quat q = from_heading_pitch_roll(-1.0, deg_to_rad(12.0), deg_to_rad(-9.0));
  const Vec3 z_W = q * Vec3::UnitZ();
  EXPECT_NEAR(tilt_rad(q), std::acos(z_W.z()), 1e-12);
  // Small angles keep their digits (acos of cos(1e-9) would return 0 or ~2e-8).
  EXPECT_NEAR(tilt_rad(from_heading_pitch_roll(0.0, 1e-9, 0.0)), 1e-9, 1e-22);
  // Upside down.
  EXPECT_NEAR(tilt_rad(from_heading_pitch_roll(0.0, 0.0, kPi)), kPi, 1e-15);
}

// NORTH's angle: the elevation of body z towards site +x. Facing north, a nose-down pitch (+ about
// y) tips body z north; facing west (+y) the same pitch tips it west, not north; a roll facing
// north tips it sideways. Any attitude: asin of body z's x component; scale-free.
TEST(Math, NortherlyTiltIsTheNorthComponentOfTheBodyZAxis) {
  EXPECT_DOUBLE_EQ(northerly_tilt_rad(Quat::Identity()), 0.0);
  EXPECT_NEAR(northerly_tilt_rad(from_heading_pitch_roll(0.0, deg_to_rad(10.0), 0.0)), deg_to_rad(10.0), 1e-14);
  EXPECT_NEAR(northerly_tilt_rad(from_heading_pitch_roll(0.0, deg_to_rad(-7.0), 0.0)), deg_to_rad(-7.0), 1e-14);
  EXPECT_NEAR(northerly_tilt_rad(from_heading_pitch_roll(kHalfPi, deg_to_rad(10.0), 0.0)), 0.0, 1e-15);
  EXPECT_NEAR(northerly_tilt_rad(from_heading_pitch_roll(0.0, 0.0, deg_to_rad(15.0))), 0.0, 1e-15);
  const Quat q = from_heading_pitch_roll(-1.0, deg_to_rad(12.0), deg_to_rad(-9.0));
  EXPECT_NEAR(northerly_tilt_rad(q), std::asin((q * Vec3::UnitZ()).x()), 1e-14);
  const Quat scaled(2.0 * q.w(), 2.0 * q.x(), 2.0 * q.y(), 2.0 * q.z());
  EXPECT_NEAR(northerly_tilt_rad(scaled), northerly_tilt_rad(q), 1e-15);
}

TEST(Math, KernelBoundary) {
  const Quat q = from_heading_pitch_roll(0.3, -0.2, 0.1);
  const kernel::Quaternion k = to_kernel(q);
  EXPECT_DOUBLE_EQ(k.w, q.w());
  EXPECT_DOUBLE_EQ(k.x, q.x());
  EXPECT_DOUBLE_EQ(k.y, q.y());
  EXPECT_DOUBLE_EQ(k.z, q.z());
  const Quat back = from_kernel(k);
  EXPECT_EQ(back.coeffs(), q.coeffs());
  const kernel::Pose2 X = to_kernel_pose2(Vec3{1.0, -2.0, 3.0}, q);
  EXPECT_DOUBLE_EQ(X.x_m, 1.0);
  EXPECT_DOUBLE_EQ(X.y_m, -2.0);
  EXPECT_NEAR(X.heading_rad, 0.3, 1e-14);
  EXPECT_EQ(position(X), Vec2(1.0, -2.0));
}

}  // namespace
}  // namespace mer::math
