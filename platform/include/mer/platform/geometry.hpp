// mer/platform/geometry.hpp — the MER mobility geometry, as DRIVE knows it (paper §1, §4).
//
// Rover frame R: x forward, y left, z up; the origin is the turn-in-place point, midway between
// the two middle wheels. Six 25 cm wheels; the four corners steer. The defaults are the rover's
// build (rover_dimensions.hpp: corners at x = ±0.625 m, every wheel at y = ±0.5 m), the one
// source the simulator's rover model is built from too.
//
// DRIVE is the only flight code that knows these numbers (paper §4): nothing else in the flight
// software reasons about wheels.
//
//   const MobilityGeometry geometry;                        // the paper's rover
//   double r_m = geometry.wheels[index(Wheel::lf)].y_m;     // 0.5
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "mer/platform/math.hpp"
#include "mer/platform/rover_dimensions.hpp"

namespace mer::platform {

// The six wheels, in the order of the kernel's drive motors (kernel::Motor::wheel_lf …).
enum class Wheel : std::uint8_t { lf, lm, lr, rf, rm, rr };
inline constexpr std::size_t kWheelCount = 6;

// The four steered corners, in the order of kernel::Primitive::steer_rad: lf, lr, rf, rr.
enum class Corner : std::uint8_t { lf, lr, rf, rr };
inline constexpr std::size_t kCornerCount = 4;

[[nodiscard]] constexpr std::size_t index(Wheel wheel) noexcept { return static_cast<std::size_t>(wheel); }
[[nodiscard]] constexpr std::size_t index(Corner corner) noexcept { return static_cast<std::size_t>(corner); }

// The wheel each corner steers.
[[nodiscard]] constexpr Wheel wheel_of(Corner corner) noexcept {
  switch (corner) {
    case Corner::lf: return Wheel::lf;
    case Corner::lr: return Wheel::lr;
    case Corner::rf: return Wheel::rf;
    case Corner::rr: return Wheel::rr;
  }
  return Wheel::lf;  // unreachable for valid enumerators
}

// One wheel's contact point p_RW in the rover frame, and whether it has a steering actuator.
struct WheelMount {
  double x_m = 0.0;
  double y_m = 0.0;
  bool steered = false;
};

struct MobilityGeometry {
  double wheel_radius_m = rover::kWheelRadius_m;
  // Not in the paper; used only for the conservative swept volume of the wheels
  // (swept_wheel_volumes): the tread width and how far the rocker-bogie lets a wheel rise or drop
  // relative to the body.
  double wheel_width_m = rover::kWheelWidth_m;
  double suspension_travel_m = 0.2;
  std::array<WheelMount, kWheelCount> wheels{{
      {.x_m = rover::kWheelContact_m[0][0], .y_m = rover::kWheelContact_m[0][1], .steered = true},   // lf
      {.x_m = rover::kWheelContact_m[1][0], .y_m = rover::kWheelContact_m[1][1], .steered = false},  // lm
      {.x_m = rover::kWheelContact_m[2][0], .y_m = rover::kWheelContact_m[2][1], .steered = true},   // lr
      {.x_m = rover::kWheelContact_m[3][0], .y_m = rover::kWheelContact_m[3][1], .steered = true},   // rf
      {.x_m = rover::kWheelContact_m[4][0], .y_m = rover::kWheelContact_m[4][1], .steered = false},  // rm
      {.x_m = rover::kWheelContact_m[5][0], .y_m = rover::kWheelContact_m[5][1], .steered = true},   // rr
  }};
  double min_turn_radius_m = 1.0;             // tightest arc, measured at the rover origin
  double nominal_speed_m_per_s = 0.0375;      // straight-line driving speed (3.75 cm/s)
  double turn_rate_rad_per_s = math::deg_to_rad(2.1);  // turn in place, ~2.1 deg/s

  [[nodiscard]] constexpr const WheelMount& mount(Wheel wheel) const noexcept { return wheels[index(wheel)]; }
  [[nodiscard]] constexpr const WheelMount& mount(Corner corner) const noexcept {
    return wheels[index(wheel_of(corner))];
  }
};

// The volume one wheel can sweep (paper §4: GESTALT's wheel-removal filters "consider swept-out
// volumes of the mobility system"; §5, Moving Vehicle Mask): a vertical cylinder about the
// wheel's nominal contact point, wide enough for any steering angle (the half-diagonal of the
// wheel's side silhouette, radius × half-width) plus half the suspension travel for the bogie's
// fore-aft play, and tall enough for the suspension travel up and down; all grown by `margin_m`.
// It contains every wheel pose whose steering angle is anything and whose suspension motion stays
// within ±suspension_travel_m vertically and ±suspension_travel_m/2 fore-aft (assumed bounds, not
// flight numbers).
struct WheelSweptVolume {
  double x_m = 0.0;       // axis, rover frame
  double y_m = 0.0;
  double radius_m = 0.0;
  double z_min_m = 0.0;   // rover-frame z range (the ground plane is z = 0)
  double z_max_m = 0.0;
};

inline std::array<WheelSweptVolume, kWheelCount> swept_wheel_volumes(const MobilityGeometry& g,
                                                                     double margin_m) {
  std::array<WheelSweptVolume, kWheelCount> out{};
  const double steer_radius = std::hypot(g.wheel_radius_m, 0.5 * g.wheel_width_m);
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    out[i] = WheelSweptVolume{g.wheels[i].x_m, g.wheels[i].y_m,
                              steer_radius + 0.5 * g.suspension_travel_m + margin_m,
                              -g.suspension_travel_m - margin_m,
                              2.0 * g.wheel_radius_m + g.suspension_travel_m + margin_m};
  }
  return out;
}

}  // namespace mer::platform
