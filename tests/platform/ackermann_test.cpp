// Known values of DRIVE's Ackermann kinematics (ackermann.hpp) on the paper's geometry:
// corners at (±0.625, ±0.5) m, middle wheels at (0, ±0.5) m, wheel radius 0.125 m.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/math.hpp"

namespace mer::platform {
namespace {

constexpr double kTol = 1e-12;
using math::kPi;
const MobilityGeometry kGeometry{};

std::size_t W(Wheel wheel) { return index(wheel); }
std::size_t C(Corner corner) { return index(corner); }

TEST(Geometry, DefaultsAreThePapersRover) {
  EXPECT_DOUBLE_EQ(kGeometry.wheel_radius_m, 0.125);
  EXPECT_DOUBLE_EQ(kGeometry.mount(Wheel::lf).x_m - kGeometry.mount(Wheel::lr).x_m, 1.25);
  EXPECT_DOUBLE_EQ(kGeometry.mount(Wheel::lm).y_m - kGeometry.mount(Wheel::rm).y_m, 1.0);
  int steered = 0;
  for (const WheelMount& mount : kGeometry.wheels) steered += mount.steered ? 1 : 0;
  EXPECT_EQ(steered, 4);
  EXPECT_FALSE(kGeometry.mount(Wheel::lm).steered);
  EXPECT_FALSE(kGeometry.mount(Wheel::rm).steered);
  EXPECT_TRUE(geometry_valid(kGeometry));
}

TEST(PlanArc, StraightHasZeroSteeringAndEqualPaths) {
  const auto plan = plan_arc(kGeometry, 0.0, 2.0);
  ASSERT_TRUE(plan);
  for (const double angle : plan->steer_rad) EXPECT_EQ(angle, 0.0);
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    EXPECT_NEAR(plan->path_m[i], 2.0, kTol);
    EXPECT_NEAR(plan->revolutions[i], 2.0 / (2.0 * kPi * 0.125), kTol);  // 2.546 rev
    EXPECT_NEAR(plan->speed_scale[i], 1.0, kTol);
    EXPECT_NEAR(plan->speed_m_per_s[i], 0.0375, kTol);
  }
}

TEST(PlanArc, BackingUpNegatesPathsAndKeepsSteering) {
  const auto forward = plan_arc(kGeometry, 0.5, 3.0);
  const auto backward = plan_arc(kGeometry, 0.5, -3.0);
  ASSERT_TRUE(forward && backward);
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    EXPECT_EQ(forward->steer_rad[c], backward->steer_rad[c]);
  }
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    EXPECT_EQ(forward->path_m[i], -backward->path_m[i]);
    EXPECT_EQ(forward->speed_m_per_s[i], backward->speed_m_per_s[i]);
  }
}

// κ = 1/m (left, 1 m radius), L = 1 m. Turn centre at (0, 1) in the rover frame.
//   inner front (lf, p = (0.625, 0.5)):  δ = atan2(0.625, 1 − 0.5) = 51.3402° = 0.8960554 rad,
//                                        path = sqrt(0.625² + 0.5²) = sqrt(0.640625) = 0.8003905 m
//   outer front (rf, p = (0.625, −0.5)): δ = atan2(0.625, 1 + 0.5) = 22.6199° = 0.3947911 rad,
//                                        path = sqrt(0.625² + 1.5²) = sqrt(2.640625) = 1.625 m
//   rears: the same angles negated (the axles still point at the centre), the same paths;
//   middles: δ = 0, paths 0.5 m (lm) and 1.5 m (rm).
//   Speed scale: fastest is the outer corners (1.625 m) → rm 1.5 / 1.625 = 0.9230769,
//   lf 0.8003905 / 1.625 = 0.4925480. Revolutions of rf: 1.625 / (2π·0.125) = 2.0690142.
TEST(PlanArc, UnitCurvatureMatchesHandComputation) {
  const auto plan = plan_arc(kGeometry, 1.0, 1.0);
  ASSERT_TRUE(plan);
  EXPECT_NEAR(plan->steer_rad[C(Corner::lf)], 0.8960553845713439, 1e-12);
  EXPECT_NEAR(plan->steer_rad[C(Corner::rf)], 0.3947911196997615, 1e-12);
  EXPECT_NEAR(plan->steer_rad[C(Corner::lr)], -0.8960553845713439, 1e-12);
  EXPECT_NEAR(plan->steer_rad[C(Corner::rr)], -0.3947911196997615, 1e-12);
  EXPECT_NEAR(plan->path_m[W(Wheel::lf)], 0.8003905296791061, 1e-12);
  EXPECT_NEAR(plan->path_m[W(Wheel::lr)], 0.8003905296791061, 1e-12);
  EXPECT_NEAR(plan->path_m[W(Wheel::lm)], 0.5, 1e-12);
  EXPECT_NEAR(plan->path_m[W(Wheel::rf)], 1.625, 1e-12);
  EXPECT_NEAR(plan->path_m[W(Wheel::rr)], 1.625, 1e-12);
  EXPECT_NEAR(plan->path_m[W(Wheel::rm)], 1.5, 1e-12);
  EXPECT_NEAR(plan->speed_scale[W(Wheel::rf)], 1.0, 1e-12);
  EXPECT_NEAR(plan->speed_scale[W(Wheel::rm)], 1.5 / 1.625, 1e-12);
  EXPECT_NEAR(plan->speed_scale[W(Wheel::lf)], 0.8003905296791061 / 1.625, 1e-12);
  EXPECT_NEAR(plan->speed_m_per_s[W(Wheel::rf)], 0.0375, 1e-15);
  EXPECT_NEAR(plan->revolutions[W(Wheel::rf)], 2.0690142601946393, 1e-12);
}

// Δθ = +90° (left). Corners are r = sqrt(0.625² + 0.5²) = 0.8003905 m from the origin, middles
// 0.5 m, so the arcs are 0.8003905 · π/2 = 1.2572505 m and 0.5 · π/2 = 0.7853982 m; left wheels
// roll backward, right wheels forward. Corner angles: −atan(x / y): lf −51.34°, rf +51.34°,
// lr +51.34°, rr −51.34°.
TEST(PlanTurnInPlace, NinetyDegreesGivesQuarterCircleArcs) {
  const auto plan = plan_turn_in_place(kGeometry, kPi / 2.0);
  ASSERT_TRUE(plan);
  const double corner_r_m = std::hypot(0.625, 0.5);
  EXPECT_NEAR(plan->steer_rad[C(Corner::lf)], -std::atan(0.625 / 0.5), kTol);
  EXPECT_NEAR(plan->steer_rad[C(Corner::rf)], std::atan(0.625 / 0.5), kTol);
  EXPECT_NEAR(plan->steer_rad[C(Corner::lr)], std::atan(0.625 / 0.5), kTol);
  EXPECT_NEAR(plan->steer_rad[C(Corner::rr)], -std::atan(0.625 / 0.5), kTol);
  for (const Wheel wheel : {Wheel::lf, Wheel::lr}) {
    EXPECT_NEAR(plan->path_m[W(wheel)], -corner_r_m * kPi / 2.0, kTol);
  }
  for (const Wheel wheel : {Wheel::rf, Wheel::rr}) {
    EXPECT_NEAR(plan->path_m[W(wheel)], corner_r_m * kPi / 2.0, kTol);
  }
  EXPECT_NEAR(plan->path_m[W(Wheel::lm)], -0.5 * kPi / 2.0, kTol);
  EXPECT_NEAR(plan->path_m[W(Wheel::rm)], 0.5 * kPi / 2.0, kTol);
  EXPECT_NEAR(plan->path_m[W(Wheel::rf)], 1.2572505, 1e-7);
  EXPECT_NEAR(plan->speed_scale[W(Wheel::rm)], 0.5 / corner_r_m, kTol);
  EXPECT_NEAR(plan->revolutions[W(Wheel::rm)], (0.5 * kPi / 2.0) / (2.0 * kPi * 0.125), kTol);
}

TEST(PlanArc, RejectsCurvatureBeyondMinimumTurnRadius) {
  EXPECT_TRUE(plan_arc(kGeometry, 1.0, 1.0));
  EXPECT_TRUE(plan_arc(kGeometry, -1.0, 1.0));
  EXPECT_EQ(plan_arc(kGeometry, std::nextafter(1.0, 2.0), 1.0).error(),
            KinematicsError::curvature_beyond_min_radius);
  EXPECT_EQ(plan_arc(kGeometry, -1.5, 1.0).error(), KinematicsError::curvature_beyond_min_radius);
}

TEST(PlanArc, RejectsNonFiniteInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(plan_arc(kGeometry, nan, 1.0).error(), KinematicsError::non_finite_input);
  EXPECT_EQ(plan_arc(kGeometry, 0.0, inf).error(), KinematicsError::non_finite_input);
  EXPECT_EQ(plan_turn_in_place(kGeometry, -inf).error(), KinematicsError::non_finite_input);
  EXPECT_EQ(arc_from_wheels(kGeometry, {0.0, nan, 0.0, 0.0}, {}).error(),
            KinematicsError::non_finite_input);
  EXPECT_EQ(turn_from_wheels(kGeometry, {}, {0.0, 0.0, 0.0, inf, 0.0, 0.0}).error(),
            KinematicsError::non_finite_input);
}

TEST(PlanArc, RejectsInvalidGeometry) {
  MobilityGeometry bad = kGeometry;
  bad.wheel_radius_m = 0.0;
  EXPECT_EQ(plan_arc(bad, 0.0, 1.0).error(), KinematicsError::invalid_geometry);
  bad = kGeometry;
  bad.wheels[index(Wheel::rf)].steered = false;
  EXPECT_EQ(plan_turn_in_place(bad, 1.0).error(), KinematicsError::invalid_geometry);
  bad = kGeometry;
  bad.min_turn_radius_m = 0.5;  // the inner wheels would sit on the turn centre
  EXPECT_EQ(plan_arc(bad, 0.0, 1.0).error(), KinematicsError::invalid_geometry);
}

TEST(Inverse, TurnInPlaceSteeringIsNotAnArc) {
  const auto turn = plan_turn_in_place(kGeometry, 1.0);
  ASSERT_TRUE(turn);
  EXPECT_EQ(curvature_from_steering(kGeometry, turn->steer_rad).error(),
            KinematicsError::not_an_arc);
  EXPECT_EQ(curvature_from_steering(kGeometry, {kPi / 2.0, 0.0, 0.0, 0.0}).error(),
            KinematicsError::steering_out_of_range);
}

TEST(Inverse, RecoversTurnInPlace) {
  const auto turn = plan_turn_in_place(kGeometry, -2.0);
  ASSERT_TRUE(turn);
  const auto turned = turn_from_wheels(kGeometry, turn->steer_rad, turn->revolutions);
  ASSERT_TRUE(turned);
  EXPECT_NEAR(*turned, -2.0, 1e-12);
}

TEST(Termination, ArcEndsWhenHalfTheWheelsReachedTheirAmount) {
  const auto plan = plan_arc(kGeometry, 0.5, 2.0);
  ASSERT_TRUE(plan);
  PerWheel rotated{};
  EXPECT_FALSE(arc_terminated(*plan, rotated));
  rotated[0] = plan->revolutions[0];
  rotated[1] = plan->revolutions[1];
  EXPECT_FALSE(arc_terminated(*plan, rotated));  // two of six
  rotated[5] = plan->revolutions[5] * 1.01;
  EXPECT_TRUE(arc_terminated(*plan, rotated));   // three of six
  rotated[5] = -plan->revolutions[5];            // the wrong way does not count
  EXPECT_FALSE(arc_terminated(*plan, rotated));
  rotated[5] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(arc_terminated(*plan, rotated));

  const auto backing = plan_arc(kGeometry, 0.0, -1.0);
  ASSERT_TRUE(backing);
  PerWheel backed{};
  for (std::size_t i = 0; i < 3; ++i) backed[i] = backing->revolutions[i];
  EXPECT_TRUE(arc_terminated(*backing, backed));
}

TEST(Termination, TurnEndsWhenHeadingReached) {
  const auto left = plan_turn_in_place(kGeometry, 1.0);
  const auto right = plan_turn_in_place(kGeometry, -1.0);
  ASSERT_TRUE(left && right);
  EXPECT_FALSE(turn_terminated(*left, 0.9, 0.01));
  EXPECT_TRUE(turn_terminated(*left, 0.995, 0.01));
  EXPECT_TRUE(turn_terminated(*left, 1.2, 0.0));
  EXPECT_FALSE(turn_terminated(*left, -1.2, 0.0));
  EXPECT_TRUE(turn_terminated(*right, -1.0, 0.0));
  EXPECT_FALSE(turn_terminated(*right, 1.0, 0.0));
  EXPECT_FALSE(turn_terminated(*left, std::numeric_limits<double>::quiet_NaN(), 0.01));
  EXPECT_FALSE(turn_terminated(*left, 1.0, -0.01));
}

TEST(Errors, EveryErrorHasAName) {
  for (const KinematicsError error :
       {KinematicsError::non_finite_input, KinematicsError::curvature_beyond_min_radius,
        KinematicsError::invalid_geometry, KinematicsError::steering_out_of_range,
        KinematicsError::not_an_arc}) {
    EXPECT_FALSE(to_string(error).empty());
  }
}

}  // namespace
}  // namespace mer::platform
