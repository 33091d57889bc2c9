// rover_model.hpp — the simulated rover's body: dimensions, masses and the true-state record,
// shared by the Bullet world (rover_physics) and the FCL ground truth (ground_truth), so both
// see the same machine. Ground truth only: the flight software knows the rover through
// platform/geometry.hpp (DRIVE's wheel mounts); both take the wheels from the one description of
// the rover's build, platform/rover_dimensions.hpp (tests/sim/rover_dimensions_test.cpp).
//
// Rover frame R: origin on the ground plane midway between the two middle wheels when the rover
// stands on flat ground, x forward, y left, z up (the turn-in-place point, paper §1).
// Paper §1: six 25 cm wheels, the four corners steered, about 1 m side to side and 1.25 m front to
// back, 30 cm ground clearance under the body, 60 cm from the ground to the solar panel.
#pragma once

#include <array>

#include "mer/platform/rover_dimensions.hpp"

namespace mer::sim {

using Vec3 = std::array<double, 3>;

// An axis-aligned box in frame R: centre and half extents.
struct BoxR {
  Vec3 centre_m{};
  Vec3 half_m{};
};

struct RoverModel {
  double wheel_radius_m = platform::rover::kWheelRadius_m;
  double wheel_width_m = platform::rover::kWheelWidth_m;
  // Wheel centres in R on flat ground (lf lm lr rf rm rr; kernel::Motor order): above the
  // contact points of platform/rover_dimensions.hpp by one wheel radius.
  std::array<Vec3, 6> wheel_centre_m = wheel_centres();

  static constexpr std::array<Vec3, 6> wheel_centres() noexcept {
    std::array<Vec3, 6> c{};
    for (std::size_t i = 0; i < c.size(); ++i) {
      c[i] = {platform::rover::kWheelContact_m[i][0], platform::rover::kWheelContact_m[i][1],
              platform::rover::kWheelRadius_m};
    }
    return c;
  }
  // Warm electronics box: bottom at the 30 cm clearance, top under the deck.
  BoxR body{{0.0, 0.0, 0.45}, {0.5, 0.3, 0.15}};
  // Solar-panel deck: 60 cm above the ground, wider than the wheel track.
  BoxR panel{{0.0, 0.0, 0.615}, {0.8, 0.7, 0.015}};
  // Suspension pivots in R (left side; the right side mirrors y).
  Vec3 rocker_pivot_m{0.15, 0.42, 0.42};  // rocker on the body (the differential couples L/R)
  Vec3 bogie_pivot_m{-0.3125, 0.5, 0.30}; // bogie on the rear leg of the rocker
  // Masses (kg): about 174 kg in all.
  double body_mass_kg = 130.0;
  double rocker_mass_kg = 6.0;
  double bogie_mass_kg = 4.0;
  double upright_mass_kg = 1.5;
  double wheel_mass_kg = 2.5;
  double mars_gravity_mps2 = 3.71;
  // Mechanical hard stops of the suspension joints (assumed; the paper gives none): beyond the
  // kernel's software limits (rocker 25 deg, bogie 30 deg by default), so SUSPENSION trips first.
  double rocker_stop_deg = 45.0;
  double bogie_stop_deg = 55.0;
  // A rock whose exposed height exceeds this is a mobility hazard for a wheel (paper §1:
  // "rocks taller than a wheel are considered mobility hazards": one wheel diameter).
  double step_limit_m = 0.25;
};

// The rover's true state, as the simulator knows it (never visible to the flight software).
struct TrueRoverState {
  double t_s = 0.0;
  Vec3 p_WR{};                      // origin of R in the world
  std::array<double, 4> q_WR{1.0, 0.0, 0.0, 0.0};  // attitude of R, unit quaternion (w, x, y, z)
  std::array<Vec3, 6> wheel_centre_W{};  // wheel centres in the world
  std::array<double, 4> steer_rad{};     // true corner steering angles (lf lr rf rr)
  double rocker_left_rad = 0.0;     // joint angles (rocker vs body, bogie vs rocker)
  double rocker_right_rad = 0.0;
  double bogie_left_rad = 0.0;
  double bogie_right_rad = 0.0;
};

}  // namespace mer::sim
