// MOT — the motor-control device driver (paper §4): runs motor *groups* that start together and
// finish together (rates scaled), stops the whole group when one of its motors faults, monitors
// at 8 Hz, and leaves every motor outside the group unpowered (the gear trains are not
// back-drivable: an idle joint stays put and draws no current).
//
// The motion grant ends here: MOT starts a group only when the command comes from DRIVE and
// names the kernel's live grant (KRN tells MOT of each grant it issues, GrantIssued, and of its
// end, GrantRevoked); a STEER or CAL_STEERING grant moves no wheel. Any other start is refused,
// logged (MotRefusalLog) and answered by holding every motor. A stop is obeyed from anyone, and
// the end of the grant stops the group that ran under it.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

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
  struct LiveGrant {
    std::uint32_t serial = 0;
    kernel::PrimitiveKind kind = kernel::PrimitiveKind::arc;
  };
  void on_readings(const HardwareFrame& f, Bus& bus);
  void on_group(const MotorGroupCommand& g, ObjectId from, double now_s);
  [[nodiscard]] std::optional<MotRefusal> refusal(const MotorGroupCommand& g, ObjectId from) const noexcept;
  void hold_all() noexcept;
  TelemetryLog& log_;
  std::optional<LiveGrant> grant_;
  MotorStatus status_;
  bool initialised_ = false;
  bool active_ = false;
  std::uint16_t group_ = 0;
  std::array<double, kernel::kMotorCount> goal_{};
  std::array<double, kernel::kMotorCount> rate_{};
  std::array<double, kernel::kMotorCount> hold_{};
  double now_ = 0.0;
};

}  // namespace mer::platform
