// mer/platform/math.hpp — the one math vocabulary of every layer above the kernel (platform,
// autonomy, sim, apps): Eigen types for points, rotations and poses, angle units, the Euler
// convention of SPEC.md's poses, and the single conversion to and from the kernel's own
// standard-library types.
//
// Frames and names follow Drake's monogram notation (STYLE.md): p_WB is the position of B in W,
// q_WB / R_WB the attitude of B in W, X_WB the pose (an Isometry3). Units live in the names:
// _m, _rad, _deg, _s; an angular rate is _rad_per_s (never the ambiguous _rps).
//
// The site frame W (SPEC.md): right-handed, z up, heading counter-clockwise from +x. Attitudes
// use the z-y-x (yaw-pitch-roll) convention: q_WB = Rz(heading) · Ry(pitch) · Rx(roll).
//
//   using namespace mer;
//   const math::Quat q_WB = math::from_heading_pitch_roll(math::deg_to_rad(30.0), 0.0, 0.0);
//   const math::Vec3 p_W = q_WB * math::Vec3{1.0, 0.0, 0.0};     // a body point in the site frame
//   const kernel::Quaternion k = math::to_kernel(q_WB);            // what the kernel consumes
//   const double tilt_deg = math::rad_to_deg(math::tilt_rad(q_WB));
//
// The kernel stays standard-library-only (DESIGN.md): it never includes this header. Its
// kernel::Quaternion (w, x, y, z) and kernel::Pose2 cross the boundary through to_kernel /
// from_kernel below and nowhere else.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mer/kernel/types.hpp"

namespace mer::math {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat2 = Eigen::Matrix2d;
using Mat3 = Eigen::Matrix3d;
using Mat23 = Eigen::Matrix<double, 2, 3>;  // a Jacobian: 2-vector (a pixel) w.r.t. a 3-vector
using Quat = Eigen::Quaterniond;    // unit quaternion; Quat(w, x, y, z)
using Pose3 = Eigen::Isometry3d;    // X_AB: rotation R_AB and translation p_AB
using Pose2 = Eigen::Isometry2d;    // X_AB in the ground plane (the site frame's x, y; heading)

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;
inline constexpr double kHalfPi = 0.5 * std::numbers::pi;

[[nodiscard]] constexpr double deg_to_rad(double deg) noexcept { return deg * (kPi / 180.0); }
[[nodiscard]] constexpr double rad_to_deg(double rad) noexcept { return rad * (180.0 / kPi); }

// The angle a, wrapped into [-π, π] (IEEE remainder: exact, no loop).
[[nodiscard]] inline double wrap_pi(double a) noexcept { return std::remainder(a, kTwoPi); }

// Heading, pitch and roll of an attitude (z-y-x). Pitch is in [-π/2, π/2]; at ±π/2 heading and
// roll are not separable and the split follows the formulas below.
struct HeadingPitchRoll {
  double heading_rad = 0.0;
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

[[nodiscard]] inline HeadingPitchRoll heading_pitch_roll(const Quat& q) noexcept {
  const double w = q.w();
  const double x = q.x();
  const double y = q.y();
  const double z = q.z();
  HeadingPitchRoll e;
  e.heading_rad = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  e.pitch_rad = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  e.roll_rad = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  return e;
}

[[nodiscard]] inline Quat from_heading_pitch_roll(double heading_rad, double pitch_rad,
                                                  double roll_rad) noexcept {
  return Quat(Eigen::AngleAxisd(heading_rad, Vec3::UnitZ()) *
              Eigen::AngleAxisd(pitch_rad, Vec3::UnitY()) *
              Eigen::AngleAxisd(roll_rad, Vec3::UnitX()));
}

// The tilt of a body: the angle between its z axis and the site frame's z axis, in [0, π].
// atan2 of the horizontal and vertical parts of the body's z axis: accurate at small angles,
// where acos of the vertical part alone loses half the digits.
[[nodiscard]] inline double tilt_rad(const Quat& q_WB) noexcept {
  const double w = q_WB.w();
  const double x = q_WB.x();
  const double y = q_WB.y();
  const double z = q_WB.z();
  const double zx = 2.0 * (x * z + w * y);       // R(0, 2)
  const double zy = 2.0 * (y * z - w * x);       // R(1, 2)
  const double zz = 1.0 - 2.0 * (x * x + y * y);  // R(2, 2)
  return std::atan2(std::hypot(zx, zy), zz);
}

// The northerly tilt of a body (Table 1 NORTH): the elevation of its z axis towards the site
// frame's +x (north), asin of that axis' north component R(0, 2), in [−π/2, π/2]. The kernel's
// check (kernel/guards.hpp north_ok) compares the same component with sin(north_tilt_min).
[[nodiscard]] inline double northerly_tilt_rad(const Quat& q_WB) noexcept {
  const double zx = 2.0 * (q_WB.x() * q_WB.z() + q_WB.w() * q_WB.y()) / q_WB.squaredNorm();  // R(0, 2)
  return std::asin(std::clamp(zx, -1.0, 1.0));
}

// ---- the kernel boundary --------------------------------------------------------------------

[[nodiscard]] inline kernel::Quaternion to_kernel(const Quat& q) noexcept {
  return kernel::Quaternion{q.w(), q.x(), q.y(), q.z()};
}
[[nodiscard]] inline Quat from_kernel(const kernel::Quaternion& q) noexcept {
  return {q.w, q.x, q.y, q.z};
}

// The ground-plane pose the kernel reasons in, from a position and an attitude.
[[nodiscard]] inline kernel::Pose2 to_kernel_pose2(const Vec3& p_WB, const Quat& q_WB) noexcept {
  return kernel::Pose2{p_WB.x(), p_WB.y(), heading_pitch_roll(q_WB).heading_rad};
}

// The ground-plane pose as an isometry, and back (heading wrapped into [-π, π]).
[[nodiscard]] inline Pose2 from_kernel(const kernel::Pose2& X) noexcept {
  Pose2 out = Pose2::Identity();
  out.linear() = Eigen::Rotation2Dd(X.heading_rad).toRotationMatrix();
  out.translation() = Vec2{X.x_m, X.y_m};
  return out;
}
[[nodiscard]] inline kernel::Pose2 to_kernel(const Pose2& X) noexcept {
  const Mat2 R = X.linear();
  return kernel::Pose2{X.translation().x(), X.translation().y(), std::atan2(R(1, 0), R(0, 0))};
}

// The point (x, y) of a kernel pose.
[[nodiscard]] inline Vec2 position(const kernel::Pose2& X) noexcept { return Vec2{X.x_m, X.y_m}; }

}  // namespace mer::math
