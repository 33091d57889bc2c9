// IMU: attitude and heading (imu.hpp).
#include "imu.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace mer::platform {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
double wrap_pi(double a) noexcept { return std::remainder(a, kTwoPi); }
kernel::Quaternion multiply(const kernel::Quaternion& a, const kernel::Quaternion& b) noexcept {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
kernel::Quaternion normalized(const kernel::Quaternion& q) noexcept {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}
// Rotation of `angle` about the unit axis (x, y, z).
kernel::Quaternion axis_angle(double x, double y, double z, double angle) noexcept {
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), x * s, y * s, z * s};
}
// v expressed in the body frame, for q = attitude of the body in the site frame: q^-1 v q.
std::array<double, 3> to_body(const kernel::Quaternion& q, const std::array<double, 3>& v) noexcept {
  const kernel::Quaternion c{q.w, -q.x, -q.y, -q.z};
  const kernel::Quaternion r = multiply(multiply(c, {0.0, v[0], v[1], v[2]}), q);
  return {r.x, r.y, r.z};
}
kernel::Quaternion from_ypr(double yaw, double pitch, double roll) noexcept {
  const kernel::Quaternion qz = axis_angle(0, 0, 1, yaw);
  const kernel::Quaternion qy = axis_angle(0, 1, 0, pitch);
  const kernel::Quaternion qx = axis_angle(1, 0, 0, roll);
  return multiply(multiply(qz, qy), qx);
}
void ypr(const kernel::Quaternion& q, double& yaw, double& pitch, double& roll) noexcept {
  yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  pitch = std::asin(std::clamp(2.0 * (q.w * q.y - q.z * q.x), -1.0, 1.0));
  roll = std::atan2(2.0 * (q.w * q.x + q.y * q.z), 1.0 - 2.0 * (q.x * q.x + q.y * q.y));
}
}  // namespace

void Imu::receive(const Envelope& e, Bus& bus) {
  const auto* hw = std::get_if<HwReadings>(&e.body);
  if (hw == nullptr) return;
  const ImuReading& r = hw->frame.imu;
  const double t = hw->frame.t_s;
  if (!r.valid) {
    state_.valid = false;
    last_t_ = t;
    for (const ObjectId to : {ObjectId::sapp, ObjectId::drive, ObjectId::img}) bus.post(ObjectId::imu, to, state_);
    return;
  }
  const double ax = r.accel_mps2[0], ay = r.accel_mps2[1], az = r.accel_mps2[2];
  if (!started_) {
    // Level from the accelerometers, heading from the ground (the start-of-sol pose).
    const double roll = std::atan2(ay, az);
    const double pitch = std::atan2(-ax, std::hypot(ay, az));
    q_ = from_ypr(start_heading_, pitch, roll);
    yaw_unwrapped_ = start_heading_;
    started_ = true;
  } else {
    const double dt = std::max(t - last_t_, 0.0);
    // Propagate with the gyro (mean rate over the cycle) ...
    const double wx = r.rate_rad_per_s[0], wy = r.rate_rad_per_s[1], wz = r.rate_rad_per_s[2];
    const double w = std::sqrt(wx * wx + wy * wy + wz * wz);
    if (w * dt > 0.0) q_ = normalized(multiply(q_, axis_angle(wx / w, wy / w, wz / w, w * dt)));
    // ... and pull roll and pitch toward the accelerometers' gravity (complementary filter, time
    // constant kLevelTau_s): a small rotation about the axis between predicted and measured up.
    const std::array<double, 3> up_pred = to_body(q_, {0.0, 0.0, 1.0});
    const double an = std::sqrt(ax * ax + ay * ay + az * az);
    if (an > 0.0) {
      const std::array<double, 3> up_meas = {ax / an, ay / an, az / an};
      const std::array<double, 3> axis = {up_pred[1] * up_meas[2] - up_pred[2] * up_meas[1],
                                          up_pred[2] * up_meas[0] - up_pred[0] * up_meas[2],
                                          up_pred[0] * up_meas[1] - up_pred[1] * up_meas[0]};
      const double s = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
      const double c = up_pred[0] * up_meas[0] + up_pred[1] * up_meas[1] + up_pred[2] * up_meas[2];
      const double angle = std::atan2(s, c);
      const double gain = std::min(1.0, dt / kLevelTau_s);
      // Rotating the body by -axis moves the predicted up toward the measured one.
      if (s > 1e-12) q_ = normalized(multiply(q_, axis_angle(axis[0] / s, axis[1] / s, axis[2] / s, -gain * angle)));
    }
    double yaw = 0.0, pitch = 0.0, roll = 0.0;
    ypr(q_, yaw, pitch, roll);
    yaw_unwrapped_ += wrap_pi(yaw - wrap_pi(yaw_unwrapped_));
  }
  last_t_ = t;
  double yaw = 0.0;
  state_.valid = true;
  state_.q_SB = q_;
  ypr(q_, yaw, state_.pitch_rad, state_.roll_rad);
  state_.yaw_rad = yaw_unwrapped_;
  for (const ObjectId to : {ObjectId::sapp, ObjectId::drive, ObjectId::img}) bus.post(ObjectId::imu, to, state_);
}

}  // namespace mer::platform
