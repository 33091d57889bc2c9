// sensors.hpp — sensor synthesis from the physics state: noise levels, the device faults the
// fault injector sets, and the IMU model. SimHardware (sim_hardware.hpp) uses these once per
// 8 Hz cycle.
//
// IMU (at the body centre, body axes x fwd, y left, z up), one sample per cycle of length T:
//   rate  = rotation vector of R_WB(t−T)ᵀ·R_WB(t) / T   (the mean rate over the cycle, so that
//           integrating rate·T reproduces the attitude change exactly) + bias + noise;
//   accel = R_WB(t)ᵀ·((v(t) − v(t−T)) / T − g_W) + noise   (specific force: +g on z when level).
// Noise is white Gaussian (1 sigma), Box–Muller over draw_uniform01 from the caller's seeded
// engine; a fixed number of draws per sample whatever the levels, so streams stay aligned.
//
//   mer::sim::SensorNoise noise;            // the registry's sim.* defaults
//   std::mt19937_64 engine(seed);
//   auto imu = mer::sim::synthesize_imu(prev, now, 0.125, 3.71, noise, faults, engine);
#pragma once

#include <array>
#include <random>

#include "mer/platform/hardware.hpp"
#include "mer/sim/rover_physics.hpp"

namespace mer::sim {

// 1-sigma white noise per sample (registry sim.gyro_noise_dps, sim.accel_noise_mps2,
// sim.pot_noise_deg, sim.current_noise_a).
struct SensorNoise {
  double gyro_dps = 0.002;
  double accel_mps2 = 0.002;
  double pot_deg = 0.05;
  double current_a = 0.01;
};

// Device faults, set by the fault injector (indices: kernel::Motor order).
struct DeviceFaults {
  std::array<bool, 10> stall{};         // the joint is physically blocked; the controller reports stalled
  std::array<bool, 10> overheat{};      // status bit; the controller stops driving the motor
  std::array<bool, 10> encoder_loss{};  // status bit; position frozen; the controller stops driving
  bool imu_dropout = false;             // imu.valid = false
  std::array<double, 3> gyro_bias_rad_per_s{};
  double imu_spike_rad = 0.0;  // one-shot: adds imu_spike_rad / T to the z (yaw) rate, then clears
  bool pot_bad = false;        // the lf steering pot reads out of range, steer_pot_valid = false
  bool contact_switch = false; // the body contact switch reads pressed
  bool idd_unstowed = false;   // the IDD stow switch reads not stowed
};

// A standard normal draw: Box–Muller on two draw_uniform01 values (cosine branch only).
[[nodiscard]] double draw_gaussian(std::mt19937_64& engine);

// The IMU sample for a cycle of length period_s from the body kinematics at its start and end.
// Consumes exactly 6 gaussian draws. Clears faults.imu_spike_rad once applied.
[[nodiscard]] platform::ImuReading synthesize_imu(const BodyKinematics& start, const BodyKinematics& end,
                                                  double period_s, double gravity_mps2, const SensorNoise& noise,
                                                  DeviceFaults& faults, std::mt19937_64& engine);

}  // namespace mer::sim
