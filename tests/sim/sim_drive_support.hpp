// sim_drive_support.hpp — shared by the simulated-hardware tests (physics_test.cpp,
// mobility_test.cpp): terrains, a SimHardware on them, and drives commanded through
// platform::ActuatorFrame the way MOT commands them (steer the corners with the wheels held, then
// roll every wheel to its goal at its rate), with what the tests measure along the way.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "mer/platform/math.hpp"
#include "mer/sim/sim_hardware.hpp"

namespace mer::sim::test {

// What the tests name, brought into this namespace: `using namespace mer::sim::test;` is enough.
using mer::platform::ActuatorFrame;
using mer::platform::HardwareFrame;
using mer::sim::SimHardware;
using mer::sim::SimHardwareConfig;
using mer::sim::Terrain;
using mer::sim::TerrainSpec;
using mer::sim::TrueRoverState;

namespace math = mer::math;
using mer::math::kPi;
inline constexpr double kWheelRadius = 0.125;
inline constexpr double kWheelRate = 0.3;  // rad/s = 3.75 cm/s

inline Terrain make_terrain(const TerrainSpec& spec) {
  auto t = generate_terrain(spec, 1);
  EXPECT_TRUE(t.has_value());
  return *t;
}

inline TerrainSpec flat_spec() {
  TerrainSpec spec;
  spec.size_x_m = 12.0;
  spec.size_y_m = 10.0;
  spec.resolution_m = 0.1;
  return spec;
}

inline std::unique_ptr<SimHardware> make_hardware(const Terrain& terrain, double x, double y, double heading,
                                                  std::uint64_t seed = 7, const SimHardwareConfig& config = {}) {
  auto hw = SimHardware::create(terrain, x, y, heading, config, seed);
  EXPECT_TRUE(hw.has_value()) << (hw ? "" : hw.error());
  return hw ? std::move(*hw) : nullptr;
}

inline math::Quat quat_of(const TrueRoverState& s) { return {s.q_WR[0], s.q_WR[1], s.q_WR[2], s.q_WR[3]}; }
inline double yaw_of(const TrueRoverState& s) { return math::heading_pitch_roll(quat_of(s)).heading_rad; }

struct DriveResult {
  HardwareFrame last{};
  int cycles = 0;
  double peak_current_a[6] = {};
  double max_wheel_rise_m[6] = {};
  double max_differential_rad = 0.0;
  double max_bogie_rad = 0.0;  // largest |bogie angle| either side
  bool stalled = false;        // some motor reported stalled
  // Per left wheel k (0..2): the mean current of wheel k and of its right-side twin k + 3 over
  // the cycles during which wheel k was rising (more than 1 mm a cycle) and over 3 cm above its
  // start height: its climb.
  double climbing_mean_a[3] = {};
  double twin_mean_a[3] = {};
  bool finished = false;
};

// Steers the corners to `steer` (wheels held), then rolls each wheel by `travel_rad` at
// `rate_rad_per_s` until every wheel's rate-limited setpoint has reached its goal, plus one second (or
// max_cycles). `each_cycle`, when given, sees the hardware after every cycle of the roll.
inline DriveResult steer_and_drive(SimHardware& hw, const std::array<double, 4>& steer,
                                   const std::array<double, 6>& travel_rad, const std::array<double, 6>& rate_rad_per_s,
                                   int max_cycles, const std::function<void(SimHardware&)>& each_cycle = {}) {
  DriveResult out;
  ActuatorFrame cmd;
  HardwareFrame in = hw.exchange(cmd);  // read the encoders
  for (std::size_t k = 0; k < 6; ++k) cmd.motors[k] = {true, in.motors[k].position_rad, 0.3};
  for (std::size_t k = 0; k < 4; ++k) cmd.motors[6 + k] = {true, steer[k], 0.2};
  for (int c = 0; c < 100; ++c) {
    in = hw.exchange(cmd);
    bool all = true;
    for (std::size_t k = 0; k < 4; ++k) all = all && in.motors[6 + k].at_goal;
    if (all) break;
  }
  const double z0[6] = {hw.truth().wheel_centre_W[0][2], hw.truth().wheel_centre_W[1][2], hw.truth().wheel_centre_W[2][2],
                        hw.truth().wheel_centre_W[3][2], hw.truth().wheel_centre_W[4][2], hw.truth().wheel_centre_W[5][2]};
  for (std::size_t k = 0; k < 6; ++k) {
    cmd.motors[k] = {true, in.motors[k].position_rad + travel_rad[k], rate_rad_per_s[k]};
  }
  double climbing_sum[3] = {}, twin_sum[3] = {}, last_rise[3] = {};
  int climbing_cycles[3] = {};
  for (out.cycles = 0; out.cycles < max_cycles; ++out.cycles) {
    in = hw.exchange(cmd);
    const auto& t = hw.truth();
    if (each_cycle) each_cycle(hw);
    out.max_differential_rad = std::max(out.max_differential_rad, std::fabs(t.rocker_left_rad + t.rocker_right_rad));
    out.max_bogie_rad = std::max({out.max_bogie_rad, std::fabs(t.bogie_left_rad), std::fabs(t.bogie_right_rad)});
    for (std::size_t k = 0; k < 10; ++k) out.stalled = out.stalled || in.motors[k].stalled;
    // MOT's view: the drive is over when every wheel's rate-limited setpoint has reached its
    // goal; then one more second lets the position loops close (coupled through the ground,
    // the six wheels need not all end inside the 0.01 rad dead band).
    bool all = true;
    for (std::size_t k = 0; k < 3; ++k) {
      const double rise = t.wheel_centre_W[k][2] - z0[k];
      const bool ascending = rise > 0.03 && rise > last_rise[k] + 0.001;
      last_rise[k] = rise;
      if (ascending) {
        climbing_sum[k] += in.motors[k].current_a;
        twin_sum[k] += in.motors[k + 3].current_a;
        ++climbing_cycles[k];
      }
    }
    for (std::size_t k = 0; k < 6; ++k) {
      out.peak_current_a[k] = std::max(out.peak_current_a[k], in.motors[k].current_a);
      out.max_wheel_rise_m[k] = std::max(out.max_wheel_rise_m[k], t.wheel_centre_W[k][2] - z0[k]);
      all = all && hw.controller(k).setpoint_rad() == cmd.motors[k].goal_rad;
    }
    if (all) {
      for (int c = 0; c < 8; ++c) in = hw.exchange(cmd);
      out.finished = true;
      break;
    }
  }
  for (std::size_t k = 0; k < 3; ++k) {
    if (climbing_cycles[k] > 0) {
      out.climbing_mean_a[k] = climbing_sum[k] / climbing_cycles[k];
      out.twin_mean_a[k] = twin_sum[k] / climbing_cycles[k];
    }
  }
  out.last = in;
  if (!out.finished) {
    for (std::size_t k = 0; k < 10; ++k) {
      std::printf("  unfinished: motor %zu goal %.4f position %.4f current %.3f\n", k, cmd.motors[k].goal_rad,
                  in.motors[k].position_rad, in.motors[k].current_a);
    }
  }
  return out;
}

// A planned arc or turn in place (platform::ArcPlan / TurnPlan): its steering, each wheel's
// revolutions, each wheel at the cruise rate scaled as DRIVE scales it.
template <class Plan>
DriveResult drive_plan(SimHardware& hw, const Plan& plan, int max_cycles,
                       const std::function<void(SimHardware&)>& each_cycle = {}) {
  std::array<double, 6> travel{}, rate{};
  for (std::size_t k = 0; k < 6; ++k) {
    travel[k] = plan.revolutions[k] * mer::math::kTwoPi;
    rate[k] = kWheelRate * plan.speed_scale[k];
  }
  return steer_and_drive(hw, plan.steer_rad, travel, rate, max_cycles, each_cycle);
}

inline DriveResult drive_straight(SimHardware& hw, double distance_m, int max_cycles,
                                  const std::function<void(SimHardware&)>& each_cycle = {}) {
  std::array<double, 6> travel{}, rate{};
  travel.fill(distance_m / kWheelRadius);
  rate.fill(kWheelRate);
  return steer_and_drive(hw, {0, 0, 0, 0}, travel, rate, max_cycles, each_cycle);
}

// Progress along the start heading, and lateral offset, of the R origin.
inline std::array<double, 2> progress(const TrueRoverState& start, const TrueRoverState& end) {
  const double h = yaw_of(start);
  const double dx = end.p_WR[0] - start.p_WR[0], dy = end.p_WR[1] - start.p_WR[1];
  return {dx * std::cos(h) + dy * std::sin(h), -dx * std::sin(h) + dy * std::cos(h)};
}

}  // namespace mer::sim::test
