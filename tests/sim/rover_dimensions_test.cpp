// The simulator's rover and the flight software's mobility geometry are the same machine: both
// are built from platform/rover_dimensions.hpp, and this checks the two descriptions agree (wheel
// radius, every wheel's position in the rover frame, the middle wheels on the turn-in-place axis).
#include <gtest/gtest.h>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/geometry.hpp"
#include "mer/sim/rover_model.hpp"

namespace mer::sim {
namespace {

TEST(RoverDimensions, SimulatorModelAndMobilityGeometryAgree) {
  const RoverModel model;
  const platform::MobilityGeometry geometry;
  EXPECT_EQ(model.wheel_radius_m, geometry.wheel_radius_m);
  for (std::size_t i = 0; i < platform::kWheelCount; ++i) {
    EXPECT_EQ(model.wheel_centre_m[i][0], geometry.wheels[i].x_m) << "wheel " << i;
    EXPECT_EQ(model.wheel_centre_m[i][1], geometry.wheels[i].y_m) << "wheel " << i;
    EXPECT_EQ(model.wheel_centre_m[i][2], geometry.wheel_radius_m) << "wheel " << i;  // on flat ground
  }
  EXPECT_TRUE(platform::geometry_valid(geometry));
  // The paper's §1 numbers: about 1 m side to side, 1.25 m front to back.
  EXPECT_NEAR(model.wheel_centre_m[0][1] - model.wheel_centre_m[3][1], 1.0, 0.05);
  EXPECT_NEAR(model.wheel_centre_m[0][0] - model.wheel_centre_m[2][0], 1.25, 0.05);
}

}  // namespace
}  // namespace mer::sim
