// IMU — the inertial measurement unit's software object: attitude by gyro propagation (mean rate
// over the cycle) with a complementary accelerometer levelling; heading from the gyro, unwrapped.
#pragma once

#include "mer/platform/scheduler.hpp"

namespace mer::platform {

class Imu final : public Object {
 public:
  explicit Imu(double start_heading_rad) : start_heading_(start_heading_rad) {}
  void receive(const Envelope& e, Bus& bus) override;
  [[nodiscard]] const ImuState& state() const noexcept { return state_; }

 private:
  static constexpr double kLevelTau_s = 5.0;  // complementary filter: accelerometer levelling
  double start_heading_;
  bool started_ = false;
  double last_t_ = 0.0;
  kernel::Quaternion q_;
  double yaw_unwrapped_ = 0.0;
  ImuState state_;
};

}  // namespace mer::platform
