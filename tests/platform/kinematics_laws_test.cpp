// Laws of DRIVE's Ackermann kinematics (rapidcheck; ctest label `property`, fixed seed in
// tests/platform/CMakeLists.txt): forward/inverse round trips, mirror symmetry, the outside
// wheels travelling farther, and the fastest wheel running at the nominal speed.
#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/math.hpp"

namespace mer::platform {
namespace {

const MobilityGeometry kGeometry{};

// Uniform on [lo, hi] in steps of (hi − lo) / 2e6, including both ends and 0 for symmetric ranges.
rc::Gen<double> uniform(double lo, double hi) {
  return rc::gen::map(rc::gen::inRange(0, 2'000'001), [lo, hi](int step) {
    return lo + (hi - lo) * static_cast<double>(step) / 2'000'000.0;
  });
}
rc::Gen<double> nonzero(double lo, double hi) {
  return rc::gen::suchThat(uniform(lo, hi), [](double v) { return v != 0.0; });
}

RC_GTEST_PROP(KinematicsLaws, ArcRoundTripRecoversCurvatureAndLength, ()) {
  const double curvature_per_m = *uniform(-1.0, 1.0);
  const double length_m = *uniform(-20.0, 20.0);
  const auto plan = plan_arc(kGeometry, curvature_per_m, length_m);
  RC_ASSERT(plan.has_value());
  const auto estimate = arc_from_wheels(kGeometry, plan->steer_rad, plan->revolutions);
  RC_ASSERT(estimate.has_value());
  RC_ASSERT(std::abs(estimate->curvature_per_m - curvature_per_m) <= 1e-12);
  RC_ASSERT(std::abs(estimate->length_m - length_m) <= 1e-9);
}

RC_GTEST_PROP(KinematicsLaws, TurnRoundTripRecoversHeadingChange, ()) {
  const double turn_rad = *uniform(-math::kTwoPi, math::kTwoPi);
  const auto plan = plan_turn_in_place(kGeometry, turn_rad);
  RC_ASSERT(plan.has_value());
  const auto turned = turn_from_wheels(kGeometry, plan->steer_rad, plan->revolutions);
  RC_ASSERT(turned.has_value());
  RC_ASSERT(std::abs(*turned - turn_rad) <= 1e-12);
}

RC_GTEST_PROP(KinematicsLaws, MirroringCurvatureMirrorsLeftAndRight, ()) {
  const double curvature_per_m = *uniform(-1.0, 1.0);
  const double length_m = *uniform(-20.0, 20.0);
  const auto plan = plan_arc(kGeometry, curvature_per_m, length_m);
  const auto mirrored = plan_arc(kGeometry, -curvature_per_m, length_m);
  RC_ASSERT(plan.has_value() && mirrored.has_value());
  const std::pair<Corner, Corner> corner_pairs[] = {{Corner::lf, Corner::rf},
                                                    {Corner::lr, Corner::rr}};
  for (const auto& [left, right] : corner_pairs) {
    RC_ASSERT(mirrored->steer_rad[index(left)] == -plan->steer_rad[index(right)]);
    RC_ASSERT(mirrored->steer_rad[index(right)] == -plan->steer_rad[index(left)]);
  }
  const std::pair<Wheel, Wheel> wheel_pairs[] = {
      {Wheel::lf, Wheel::rf}, {Wheel::lm, Wheel::rm}, {Wheel::lr, Wheel::rr}};
  for (const auto& [left, right] : wheel_pairs) {
    RC_ASSERT(mirrored->path_m[index(left)] == plan->path_m[index(right)]);
    RC_ASSERT(mirrored->path_m[index(right)] == plan->path_m[index(left)]);
  }
}

RC_GTEST_PROP(KinematicsLaws, OutsideWheelsTravelFarther, ()) {
  const double curvature_per_m = *nonzero(-1.0, 1.0);
  const double length_m = *nonzero(-20.0, 20.0);
  const auto plan = plan_arc(kGeometry, curvature_per_m, length_m);
  RC_ASSERT(plan.has_value());
  const bool left_turn = curvature_per_m > 0.0;
  const std::pair<Wheel, Wheel> wheel_pairs[] = {
      {Wheel::lf, Wheel::rf}, {Wheel::lm, Wheel::rm}, {Wheel::lr, Wheel::rr}};
  for (const auto& [left, right] : wheel_pairs) {
    const double outside_m = std::abs(plan->path_m[index(left_turn ? right : left)]);
    const double inside_m = std::abs(plan->path_m[index(left_turn ? left : right)]);
    RC_ASSERT(outside_m > inside_m);
  }
}

RC_GTEST_PROP(KinematicsLaws, FastestWheelRunsAtNominalSpeed, ()) {
  const double curvature_per_m = *uniform(-1.0, 1.0);
  const double length_m = *uniform(-20.0, 20.0);
  const auto plan = plan_arc(kGeometry, curvature_per_m, length_m);
  RC_ASSERT(plan.has_value());
  const double fastest =
      *std::max_element(plan->speed_m_per_s.begin(), plan->speed_m_per_s.end());
  RC_ASSERT(fastest == kGeometry.nominal_speed_m_per_s);
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    // Speeds are proportional to path: every wheel finishes at the same time.
    const double time_s = std::abs(plan->path_m[i]) / plan->speed_m_per_s[i];
    const double reference_s = std::abs(plan->path_m[0]) / plan->speed_m_per_s[0];
    RC_ASSERT(std::abs(time_s - reference_s) <= 1e-9 * (1.0 + reference_s));
  }
}

RC_GTEST_PROP(KinematicsLaws, CurvaturesBeyondTheMinimumRadiusAreRejected, ()) {
  const double magnitude = *uniform(1.0 + 1e-6, 100.0);
  const double sign = *rc::gen::element(-1.0, 1.0);
  const auto plan = plan_arc(kGeometry, sign * magnitude, 1.0);
  RC_ASSERT(!plan.has_value());
  RC_ASSERT(plan.error() == KinematicsError::curvature_beyond_min_radius);
}

}  // namespace
}  // namespace mer::platform
