// SAPP — surface attitude, position and pointing: the rover's pose at 8 Hz from wheel odometry
// (least squares over the six wheels and the steering pots) and the IMU gyro heading; an IMU
// outage longer than sapp.imu_timeout_s is a SAPP error.
#pragma once

#include <array>

#include "mer/platform/geometry.hpp"
#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"

namespace mer::platform {

class Sapp final : public Object {
 public:
  Sapp(const ParamSet& params, const MobilityGeometry& geometry, const kernel::Pose2& start)
      : params_(params), geometry_(geometry), heading_(start.heading_rad) {
    estimate_.pose = start;
    estimate_.valid = true;
  }
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  [[nodiscard]] const PoseEstimate& estimate() const noexcept { return estimate_; }

 private:
  ParamSet params_;
  MobilityGeometry geometry_;
  ImuState imu_;
  MotorStatus motors_;
  bool have_motors_ = false;
  bool started_ = false;
  double last_t_ = 0.0;
  std::array<double, kWheelCount> last_wheels_{};
  double heading_ = 0.0;  // unwrapped
  double outage_s_ = 0.0;
  bool attitude_known_ = false;
  PoseEstimate estimate_;
};

}  // namespace mer::platform
