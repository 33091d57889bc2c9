// sim_hardware.hpp — the simulated rover hardware below platform/hardware.hpp: the Bullet rover
// (RoverPhysics), the ten 1 kHz motor controllers (MotorController) and the sensors.
//
// exchange(cmd) applies an ActuatorFrame, advances exactly one 8 Hz cycle (0.125 s of physics
// steps; per step each controller runs its 1 kHz ticks, sets its joint motor, and reads back the
// applied torque) and returns the HardwareFrame read at the end of the cycle:
//   imu          synthesize_imu over the cycle (sensors.hpp);
//   motors       encoder = joint angle − angle at power-on (the end of settling), rate = joint
//                velocity, current = controller's DC-motor model + noise (|I|), status bits;
//   steer pots   true steering angles + noise; suspension pots: rocker/bogie angles + noise;
//   contact      the body box touching terrain or a rock, or the contact_switch fault;
//   idd_stowed   !faults.idd_unstowed.
// A motor that is not driven (disabled, or stopped by a fault) has its joint locked where it
// stopped: the gear train (1500:1, 2000:1) is not back-drivable (a position hold, see
// RoverPhysics::set_locked).
// Faults (DeviceFaults, set between exchanges): stall → the joint is locked rigidly (jammed)
// while the controller keeps driving (current at its limit, stalled after 1 s); overheat /
// encoder_loss → status bit set and the controller stops driving (encoder position frozen on
// loss); imu_dropout → imu.valid = false; pot_bad → steer_pot_valid = false and the lf pot reads
// 4 rad (out of range).
//
//   auto hw = mer::sim::SimHardware::create(terrain, 5.0, 2.0, 0.0, {}, /*seed=*/7);
//   mer::platform::ActuatorFrame cmd;
//   cmd.motors[0] = {.enabled = true, .goal_rad = 16.0, .max_rate_rad_per_s = 0.3};
//   mer::platform::HardwareFrame in = (*hw)->exchange(cmd);
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include <tl/expected.hpp>

#include "mer/platform/hardware.hpp"
#include "mer/sim/motor_controller.hpp"
#include "mer/sim/rover_physics.hpp"
#include "mer/sim/sensors.hpp"

namespace mer::sim {

struct SimHardwareConfig {
  PhysicsConfig physics{};
  SensorNoise noise{};
  MotorParams wheel_motor = wheel_motor_params();
  MotorParams steer_motor = steer_motor_params();
};

class SimHardware {
 public:
  static constexpr double kCycle_s = 0.125;
  static constexpr int kTicksPerCycle = 125;  // the FPGA's 1 kHz loop

  [[nodiscard]] static tl::expected<std::unique_ptr<SimHardware>, std::string> create(
      const Terrain& terrain, double x_m, double y_m, double heading_rad, const SimHardwareConfig& config,
      std::uint64_t seed);

  platform::HardwareFrame exchange(const platform::ActuatorFrame& cmd);

  [[nodiscard]] const TrueRoverState& truth() const { return truth_; }
  DeviceFaults& faults() { return faults_; }
  [[nodiscard]] RoverPhysics& physics() { return *physics_; }
  [[nodiscard]] const RoverPhysics& physics() const { return *physics_; }
  [[nodiscard]] const MotorController& controller(std::size_t motor) const { return controllers_.at(motor); }

 private:
  SimHardware(std::unique_ptr<RoverPhysics> physics, const SimHardwareConfig& config, std::uint64_t seed);

  std::unique_ptr<RoverPhysics> physics_;
  SimHardwareConfig config_;
  std::mt19937_64 engine_;
  std::array<MotorController, 10> controllers_;
  std::array<double, 10> encoder_zero_rad_{};
  std::array<double, 10> encoder_frozen_rad_{};
  std::array<bool, 10> encoder_was_lost_{};
  DeviceFaults faults_{};
  TrueRoverState truth_{};
  std::uint64_t cycles_ = 0;
};

}  // namespace mer::sim
