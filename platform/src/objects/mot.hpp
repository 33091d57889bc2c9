// MOT — the motor-control device driver (paper §4): runs motor *groups* that start together and
// finish together (rates scaled), stops the whole group when one of its motors faults, monitors
// at 8 Hz, and holds (brakes) every motor outside the group.
#pragma once

#include <array>
#include <cstdint>

#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Mot final : public Object {
 public:
  explicit Mot(TelemetryLog& log) : log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  // The actuator settings for the next cycle.
  [[nodiscard]] ActuatorFrame actuators() const noexcept;

 private:
  void on_readings(const HardwareFrame& f, Bus& bus);
  void on_group(const MotorGroupCommand& g);
  void hold_all() noexcept;
  TelemetryLog& log_;
  MotorStatus status_;
  bool initialised_ = false;
  bool active_ = false;
  std::uint16_t group_ = 0;
  std::uint16_t free_ = 0;
  std::array<double, kernel::kMotorCount> goal_{};
  std::array<double, kernel::kMotorCount> rate_{};
  std::array<double, kernel::kMotorCount> hold_{};
  double now_ = 0.0;
};

}  // namespace mer::platform
