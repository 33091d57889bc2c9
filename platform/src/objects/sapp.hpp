// SAPP — surface attitude, position and pointing: the rover's pose at 8 Hz from wheel odometry
// (least squares over the six wheels and the steering pots) and the IMU gyro heading; an IMU
// outage longer than sapp.imu_timeout_s is a SAPP error.
//
// Visual odometry corrects it between primitives (paper §1): a PoseCorrection is applied only
// while no kernel grant is live (KRN's GrantIssued / GrantRevoked); one that arrives while a
// primitive runs is refused, not queued (visual odometry measured a motion that has not ended;
// it must measure again), and a non-finite one is refused. Every correction, applied or refused,
// is a PoseCorrectionLog entry. An applied correction also shifts the gyro heading from then on
// (heading_correction_rad_), so the next tick's gyro reading does not undo it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "mer/platform/geometry.hpp"
#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Sapp final : public Object {
 public:
  Sapp(const ParamSet& params, const MobilityGeometry& geometry, const kernel::Pose2& start,
       TelemetryLog& log)
      : params_(params), geometry_(geometry), log_(log), heading_(start.heading_rad) {
    estimate_.pose = start;
    estimate_.valid = true;
  }
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  [[nodiscard]] const PoseEstimate& estimate() const noexcept { return estimate_; }

 private:
  void on_correction(const PoseCorrection& c, double t_s);
  ParamSet params_;
  MobilityGeometry geometry_;
  TelemetryLog& log_;
  std::optional<std::uint32_t> live_grant_;  // a primitive is running
  double heading_correction_rad_ = 0.0;      // added to the gyro heading (visual odometry)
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
