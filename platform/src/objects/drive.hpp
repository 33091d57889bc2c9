// DRIVE — the only code that knows the mobility geometry (paper §4): executes an admitted
// primitive (steering phase, then the wheels), its termination rules, the drive tables, wheel
// dragging and CAL_STEERING; sends the kernel its 8 Hz monitoring sample.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/drive_tables.hpp"
#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Drive final : public Object {
 public:
  Drive(const ParamSet& params, const MobilityGeometry& geometry, TelemetryLog& log)
      : params_(params), geometry_(geometry), tables_(make_default_tables(geometry)), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  void corrupt_tables() noexcept;

 private:
  enum class Phase : std::uint8_t { idle, steering, driving, calibrating };
  void start(const kernel::MotionGrant& grant, Bus& bus);
  void command_steering(const CornerAngles& target, Bus& bus);
  void start_wheels(Bus& bus);
  void progress(double t_s, Bus& bus);
  void finish(Bus& bus);
  void stop(Bus& bus, bool nominal);
  void fail(Bus& bus, const char* why);
  [[nodiscard]] bool steering_reached() const noexcept;
  [[nodiscard]] bool sapp_attitude_valid() const noexcept;
  [[nodiscard]] std::uint16_t wheel_group(std::uint16_t& free_mask) const;
  [[nodiscard]] static CornerAngles cal_target(std::size_t i) noexcept;

  ParamSet params_;
  MobilityGeometry geometry_;
  DriveTables tables_;
  TelemetryLog& log_;
  bool tables_reported_ = false;
  kernel::Report last_tables_ = kernel::Report::tables_ok;
  MotorStatus motors_;
  PoseEstimate pose_;
  ImuState imu_;
  kernel::Quaternion last_attitude_;
  std::optional<kernel::MotionGrant> grant_;
  Phase phase_ = Phase::idle;
  double phase_started_s_ = 0.0;
  ArcPlan arc_;
  TurnPlan turn_;
  CornerAngles steer_target_{};
  std::array<double, kWheelCount> wheel_start_{};
  double yaw_at_start_ = 0.0;
  double odometry_at_start_ = 0.0;
  std::size_t cal_index_ = 0;
  bool cal_bad_ = false;
};

}  // namespace mer::platform
