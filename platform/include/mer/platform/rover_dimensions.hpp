// mer/platform/rover_dimensions.hpp — the rover's build, in one place: what DRIVE's mobility
// geometry (geometry.hpp) defaults to and what the simulator's rover model (sim/rover_model.hpp)
// is built from, so the machine the flight software steers and the machine the simulator rolls
// cannot drift apart (tests/sim/rover_dimensions_test.cpp checks they agree).
//
// Rover frame R: x forward, y left, z up; the origin is the turn-in-place point on the ground,
// midway between the two middle wheels. Paper §1: six 25 cm wheels, roughly 1 m side to side and
// 1.25 m front to back; the corner wheels sit symmetrically at x = ±0.625 m, every wheel at
// y = ±0.5 m (the flight rover's middle wheels sit a little aft of centre; this model does not
// claim that detail).
//
// Camera mounts (where each CameraId's pair sits on the rover, the mast's pan/tilt axes) belong
// beside these numbers; issue 9 adds them with the camera models.
//
//   for (const auto& w : mer::platform::rover::kWheelContact_m) use(w[0], w[1]);  // x, y in R
#pragma once

#include <array>

namespace mer::platform::rover {

inline constexpr double kWheelRadius_m = 0.125;  // 25 cm diameter
inline constexpr double kWheelWidth_m = 0.16;

// Wheel contact points (x, y) in R, in the kernel's drive-motor order: lf lm lr rf rm rr. The
// wheel centres are kWheelRadius_m above them on flat ground.
inline constexpr std::array<std::array<double, 2>, 6> kWheelContact_m = {{
    {0.625, 0.5},
    {0.0, 0.5},
    {-0.625, 0.5},
    {0.625, -0.5},
    {0.0, -0.5},
    {-0.625, -0.5},
}};

}  // namespace mer::platform::rover
