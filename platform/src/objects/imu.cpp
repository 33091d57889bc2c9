// IMU: attitude and heading (imu.hpp).
#include "imu.hpp"

#include <algorithm>
#include <cmath>

#include "mer/platform/math.hpp"

namespace mer::platform {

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
  const math::Vec3 accel{r.accel_mps2[0], r.accel_mps2[1], r.accel_mps2[2]};
  if (!started_) {
    // Level from the accelerometers, heading from the ground (the start-of-sol pose).
    const double roll = std::atan2(accel.y(), accel.z());
    const double pitch = std::atan2(-accel.x(), std::hypot(accel.y(), accel.z()));
    q_ = math::from_heading_pitch_roll(start_heading_, pitch, roll);
    yaw_unwrapped_ = start_heading_;
    started_ = true;
  } else {
    const double dt = std::max(t - last_t_, 0.0);
    // Propagate with the gyro (mean rate over the cycle) ...
    const math::Vec3 w_B{r.rate_rad_per_s[0], r.rate_rad_per_s[1], r.rate_rad_per_s[2]};
    const double w = w_B.norm();
    if (w * dt > 0.0) q_ = (q_ * math::Quat(Eigen::AngleAxisd(w * dt, w_B / w))).normalized();
    // ... and pull roll and pitch toward the accelerometers' gravity (complementary filter, time
    // constant kLevelTau_s): a small rotation about the axis between predicted and measured up.
    const math::Vec3 up_pred_B = q_.conjugate() * math::Vec3::UnitZ();
    const double an = accel.norm();
    if (an > 0.0) {
      const math::Vec3 up_meas_B = accel / an;
      const math::Vec3 axis = up_pred_B.cross(up_meas_B);
      const double s = axis.norm();
      const double angle = std::atan2(s, up_pred_B.dot(up_meas_B));
      const double gain = std::min(1.0, dt / kLevelTau_s);
      // Rotating the body by -axis moves the predicted up toward the measured one.
      if (s > 1e-12) q_ = (q_ * math::Quat(Eigen::AngleAxisd(-gain * angle, axis / s))).normalized();
    }
    yaw_unwrapped_ += math::wrap_pi(math::heading_pitch_roll(q_).heading_rad - math::wrap_pi(yaw_unwrapped_));
  }
  last_t_ = t;
  const math::HeadingPitchRoll hpr = math::heading_pitch_roll(q_);
  state_.valid = true;
  state_.q_SB = q_;
  state_.pitch_rad = hpr.pitch_rad;
  state_.roll_rad = hpr.roll_rad;
  state_.yaw_rad = yaw_unwrapped_;
  for (const ObjectId to : {ObjectId::sapp, ObjectId::drive, ObjectId::img}) bus.post(ObjectId::imu, to, state_);
}

}  // namespace mer::platform
