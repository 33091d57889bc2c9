// Ackermann kinematics for DRIVE; see ackermann.hpp for the model and conventions.
#include "mer/platform/ackermann.hpp"

#include <algorithm>
#include <cmath>

#include "mer/platform/math.hpp"

namespace mer::platform {
namespace {

using math::kTwoPi;

bool finite(double value) noexcept { return std::isfinite(value); }

template <std::size_t N>
bool all_finite(const std::array<double, N>& values) noexcept {
  return std::all_of(values.begin(), values.end(), [](double v) { return finite(v); });
}

// The steering angle of a wheel: its corner's angle, or 0 for an unsteered (middle) wheel.
double wheel_angle_rad(Wheel wheel, const CornerAngles& steer_rad) noexcept {
  switch (wheel) {
    case Wheel::lf: return steer_rad[index(Corner::lf)];
    case Wheel::lr: return steer_rad[index(Corner::lr)];
    case Wheel::rf: return steer_rad[index(Corner::rf)];
    case Wheel::rr: return steer_rad[index(Corner::rr)];
    case Wheel::lm:
    case Wheel::rm: return 0.0;
  }
  return 0.0;  // unreachable for valid enumerators
}

// Path-length factor of a wheel on an arc: |v_wheel| / |v_origin| = sqrt((κx)² + (1 − κy)²).
double arc_path_factor(const WheelMount& mount, double curvature_per_m) noexcept {
  return std::hypot(curvature_per_m * mount.x_m, 1.0 - curvature_per_m * mount.y_m);
}

// Signed path per radian of left turn in place along a wheel steered to angle_rad:
// velocity of p = (x, y) under unit yaw rate is (−y, x), projected on the heading (cos δ, sin δ).
double turn_path_factor(const WheelMount& mount, double angle_rad) noexcept {
  return -mount.y_m * std::cos(angle_rad) + mount.x_m * std::sin(angle_rad);
}

void scale_speeds(const MobilityGeometry& geometry, const PerWheel& magnitude, PerWheel& scale,
                  PerWheel& speed) noexcept {
  const double longest = *std::max_element(magnitude.begin(), magnitude.end());
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    scale[i] = longest > 0.0 ? magnitude[i] / longest : 0.0;
    speed[i] = geometry.nominal_speed_m_per_s * scale[i];
  }
}

}  // namespace

std::string_view to_string(KinematicsError error) noexcept {
  switch (error) {
    case KinematicsError::non_finite_input: return "non-finite input";
    case KinematicsError::curvature_beyond_min_radius: return "curvature beyond minimum turn radius";
    case KinematicsError::invalid_geometry: return "invalid mobility geometry";
    case KinematicsError::steering_out_of_range: return "steering angle out of range";
    case KinematicsError::not_an_arc: return "steering does not describe an arc";
  }
  return "unknown kinematics error";
}

bool geometry_valid(const MobilityGeometry& geometry) noexcept {
  if (!finite(geometry.wheel_radius_m) || geometry.wheel_radius_m <= 0.0) return false;
  if (!finite(geometry.min_turn_radius_m) || geometry.min_turn_radius_m <= 0.0) return false;
  if (!finite(geometry.nominal_speed_m_per_s) || geometry.nominal_speed_m_per_s < 0.0) return false;
  // |y| < R_min keeps 1 − κy > 0 for every admissible κ: no wheel sits at or past the turn centre.
  const bool mounts_ok =
      std::all_of(geometry.wheels.begin(), geometry.wheels.end(), [&](const WheelMount& mount) {
        return finite(mount.x_m) && finite(mount.y_m) &&
               std::abs(mount.y_m) < geometry.min_turn_radius_m;
      });
  if (!mounts_ok) return false;
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    const WheelMount& mount = geometry.mount(static_cast<Corner>(c));
    if (!mount.steered || mount.y_m == 0.0) return false;
  }
  // Unsteered wheels must lie on the y axis: they cannot align with an arc elsewhere.
  const auto on_y_axis = [&](Wheel wheel) {
    const WheelMount& mount = geometry.mount(wheel);
    return !mount.steered && mount.x_m == 0.0 && mount.y_m != 0.0;
  };
  return on_y_axis(Wheel::lm) && on_y_axis(Wheel::rm);
}

tl::expected<ArcPlan, KinematicsError> plan_arc(const MobilityGeometry& geometry,
                                                double curvature_per_m, double length_m) noexcept {
  if (!finite(curvature_per_m) || !finite(length_m)) {
    return tl::unexpected(KinematicsError::non_finite_input);
  }
  if (!geometry_valid(geometry)) return tl::unexpected(KinematicsError::invalid_geometry);
  if (std::abs(curvature_per_m) * geometry.min_turn_radius_m > 1.0) {
    return tl::unexpected(KinematicsError::curvature_beyond_min_radius);
  }
  ArcPlan plan;
  plan.curvature_per_m = curvature_per_m;
  plan.length_m = length_m;
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    const WheelMount& mount = geometry.mount(static_cast<Corner>(c));
    plan.steer_rad[c] =
        std::atan2(curvature_per_m * mount.x_m, 1.0 - curvature_per_m * mount.y_m);
  }
  PerWheel factor{};
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    factor[i] = arc_path_factor(geometry.wheels[i], curvature_per_m);
    plan.path_m[i] = length_m * factor[i];
    plan.revolutions[i] = plan.path_m[i] / (kTwoPi * geometry.wheel_radius_m);
  }
  scale_speeds(geometry, factor, plan.speed_scale, plan.speed_m_per_s);
  return plan;
}

tl::expected<TurnPlan, KinematicsError> plan_turn_in_place(const MobilityGeometry& geometry,
                                                           double turn_rad) noexcept {
  if (!finite(turn_rad)) return tl::unexpected(KinematicsError::non_finite_input);
  if (!geometry_valid(geometry)) return tl::unexpected(KinematicsError::invalid_geometry);
  TurnPlan plan;
  plan.turn_rad = turn_rad;
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    const WheelMount& mount = geometry.mount(static_cast<Corner>(c));
    plan.steer_rad[c] = -std::atan(mount.x_m / mount.y_m);  // axle through the origin
  }
  PerWheel radius{};
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    const WheelMount& mount = geometry.wheels[i];
    const double angle_rad = wheel_angle_rad(static_cast<Wheel>(i), plan.steer_rad);
    radius[i] = std::hypot(mount.x_m, mount.y_m);
    plan.path_m[i] = turn_rad * turn_path_factor(mount, angle_rad);
    plan.revolutions[i] = plan.path_m[i] / (kTwoPi * geometry.wheel_radius_m);
  }
  scale_speeds(geometry, radius, plan.speed_scale, plan.speed_m_per_s);
  return plan;
}

bool arc_terminated(const ArcPlan& plan, const PerWheel& rotated_revolutions) noexcept {
  std::size_t done = 0;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    const double expected = plan.revolutions[i];
    const double direction = expected > 0.0 ? 1.0 : (expected < 0.0 ? -1.0 : 0.0);
    // NaN compares false, so a non-finite measurement never counts as done.
    if (finite(rotated_revolutions[i]) &&
        rotated_revolutions[i] * direction >= std::abs(expected)) {
      ++done;
    }
  }
  return 2 * done >= kWheelCount;
}

bool turn_terminated(const TurnPlan& plan, double turned_rad, double tolerance_rad) noexcept {
  if (!finite(turned_rad) || !finite(tolerance_rad) || tolerance_rad < 0.0) return false;
  const double direction = plan.turn_rad > 0.0 ? 1.0 : (plan.turn_rad < 0.0 ? -1.0 : 0.0);
  return turned_rad * direction >= std::abs(plan.turn_rad) - tolerance_rad;
}

tl::expected<double, KinematicsError> curvature_from_steering(const MobilityGeometry& geometry,
                                                              const CornerAngles& steer_rad) noexcept {
  if (!all_finite(steer_rad)) return tl::unexpected(KinematicsError::non_finite_input);
  if (!geometry_valid(geometry)) return tl::unexpected(KinematicsError::invalid_geometry);
  double numerator = 0.0;
  double denominator = 0.0;
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    if (std::abs(steer_rad[c]) >= math::kHalfPi) {
      return tl::unexpected(KinematicsError::steering_out_of_range);
    }
    const WheelMount& mount = geometry.mount(static_cast<Corner>(c));
    const double tan_delta = std::tan(steer_rad[c]);
    const double lever_m = mount.x_m + mount.y_m * tan_delta;  // tan δ = κ · lever
    numerator += tan_delta * lever_m;
    denominator += lever_m * lever_m;
  }
  // All levers vanish only in the turn-in-place pose (tan δ = −x / y at every corner).
  if (denominator < 1e-12) return tl::unexpected(KinematicsError::not_an_arc);
  return numerator / denominator;
}

tl::expected<ArcEstimate, KinematicsError> arc_from_wheels(const MobilityGeometry& geometry,
                                                           const CornerAngles& steer_rad,
                                                           const PerWheel& revolutions) noexcept {
  if (!all_finite(revolutions)) return tl::unexpected(KinematicsError::non_finite_input);
  const auto curvature = curvature_from_steering(geometry, steer_rad);
  if (!curvature) return tl::unexpected(curvature.error());
  double numerator = 0.0;
  double denominator = 0.0;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    const double factor = arc_path_factor(geometry.wheels[i], *curvature);
    numerator += revolutions[i] * kTwoPi * geometry.wheel_radius_m * factor;
    denominator += factor * factor;  // > 0: every factor ≥ 1 − |κ y| > 0 for a valid geometry
  }
  return ArcEstimate{.curvature_per_m = *curvature, .length_m = numerator / denominator};
}

tl::expected<double, KinematicsError> turn_from_wheels(const MobilityGeometry& geometry,
                                                       const CornerAngles& steer_rad,
                                                       const PerWheel& revolutions) noexcept {
  if (!all_finite(steer_rad) || !all_finite(revolutions)) {
    return tl::unexpected(KinematicsError::non_finite_input);
  }
  if (!geometry_valid(geometry)) return tl::unexpected(KinematicsError::invalid_geometry);
  double numerator = 0.0;
  double denominator = 0.0;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    const double angle_rad = wheel_angle_rad(static_cast<Wheel>(i), steer_rad);
    const double factor = turn_path_factor(geometry.wheels[i], angle_rad);
    numerator += revolutions[i] * kTwoPi * geometry.wheel_radius_m * factor;
    denominator += factor * factor;  // ≥ y² of the middle wheels > 0 for a valid geometry
  }
  return numerator / denominator;
}

}  // namespace mer::platform
