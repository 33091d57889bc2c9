// mer/platform/ackermann.hpp — DRIVE's kinematics: Ackermann steering on flat ground (paper §4).
//
// Forward: an arc of signed curvature κ (+ = left) and signed length L (negative backs up), or a
// turn in place by Δθ (+ = left), becomes the four corner steering angles, each wheel's signed
// path length and expected revolutions, and the wheel speed scaling (the fastest wheel runs at
// the nominal speed, the others slower in proportion to their path). Inverse: measured steering
// angles and wheel rotations give back κ and L, or Δθ. Termination helpers implement the paper's
// nominal rules: an arc ends when at least half the wheels have rotated their precomputed amount,
// a turn in place when the heading change is reached.
//
// Arc model: the turn centre lies on the rover's y axis at (0, 1/κ); each wheel's axle points at
// it, so wheel i at p_RW = (x, y) steers to δ = atan2(κ·x, 1 − κ·y) and travels
// L·sqrt((κ·x)² + (1 − κ·y)²). Both forms stay finite at κ = 0 (straight: δ = 0, path = L).
// Turn in place: every wheel tangent to the circle about the origin, δ = −atan(x / y), path
// ±r·|Δθ| with r = |p_RW|.
//
// Steering angles are measured from the rover's +x axis, counter-clockwise positive, in
// (−π/2, π/2); a wheel's signed path is along its steered heading (+ = forward rolling).
// Errors are values: non-finite input, a curvature tighter than the minimum turn radius, or an
// unusable geometry are rejected, never clamped.
//
//   const MobilityGeometry geometry;
//   auto plan = plan_arc(geometry, /*curvature_per_m=*/0.5, /*length_m=*/2.0);
//   if (plan) { command(plan->steer_rad); run(plan->revolutions, plan->speed_m_per_s); }
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include <tl/expected.hpp>

#include "mer/platform/geometry.hpp"

namespace mer::platform {

enum class KinematicsError : std::uint8_t {
  non_finite_input,             // NaN or ±inf in curvature, length, angle or rotation
  curvature_beyond_min_radius,  // |κ| > 1 / min_turn_radius_m
  invalid_geometry,             // radius ≤ 0, non-finite mount, unsteered corner, or a wheel
                                // outside the minimum turn radius (|y| ≥ min_turn_radius_m)
  steering_out_of_range,        // an inverse input angle with |δ| ≥ π/2
  not_an_arc,                   // steering is in turn-in-place pose: no finite κ fits
};

[[nodiscard]] std::string_view to_string(KinematicsError error) noexcept;

using CornerAngles = std::array<double, kCornerCount>;  // lf, lr, rf, rr (kernel::Primitive order)
using PerWheel = std::array<double, kWheelCount>;       // lf, lm, lr, rf, rm, rr

struct ArcPlan {
  double curvature_per_m = 0.0;
  double length_m = 0.0;
  CornerAngles steer_rad{};
  PerWheel path_m{};          // signed, along each wheel's heading
  PerWheel revolutions{};     // path_m / (2π r), signed
  PerWheel speed_scale{};     // path ratio to the longest path, in (0, 1]; independent of L
  PerWheel speed_m_per_s{};   // nominal_speed_m_per_s × speed_scale (unsigned)
};

struct TurnPlan {
  double turn_rad = 0.0;
  CornerAngles steer_rad{};
  PerWheel path_m{};          // signed, along each wheel's heading; |path| = r_i·|Δθ|
  PerWheel revolutions{};
  PerWheel speed_scale{};     // r_i / max r
  PerWheel speed_m_per_s{};
};

struct ArcEstimate {
  double curvature_per_m = 0.0;
  double length_m = 0.0;
};

// Checks the geometry's invariants (see KinematicsError::invalid_geometry).
[[nodiscard]] bool geometry_valid(const MobilityGeometry& geometry) noexcept;

[[nodiscard]] tl::expected<ArcPlan, KinematicsError> plan_arc(const MobilityGeometry& geometry,
                                                double curvature_per_m, double length_m) noexcept;

[[nodiscard]] tl::expected<TurnPlan, KinematicsError> plan_turn_in_place(const MobilityGeometry& geometry,
                                                           double turn_rad) noexcept;

// Paper §4: an arc ends nominally when at least half the wheels have rotated (in the commanded
// direction) at least their precomputed amount. Non-finite measurements never count.
[[nodiscard]] bool arc_terminated(const ArcPlan& plan, const PerWheel& rotated_revolutions) noexcept;

// Paper §4: a turn in place ends when the heading change is reached, within tolerance_rad ≥ 0.
// turned_rad is the heading change since the start (e.g. from the IMU gyro), unwrapped.
[[nodiscard]] bool turn_terminated(const TurnPlan& plan, double turned_rad, double tolerance_rad) noexcept;

// Inverse: the curvature whose Ackermann angles best fit the measured corner angles (least
// squares on tan δ = κ·(x + y·tan δ)).
[[nodiscard]] tl::expected<double, KinematicsError> curvature_from_steering(const MobilityGeometry& geometry,
                                                              const CornerAngles& steer_rad) noexcept;

// Inverse: κ from the steering, then L as the least-squares fit of the wheels' rotations.
[[nodiscard]] tl::expected<ArcEstimate, KinematicsError> arc_from_wheels(const MobilityGeometry& geometry,
                                                           const CornerAngles& steer_rad,
                                                           const PerWheel& revolutions) noexcept;

// Inverse: Δθ as the least-squares fit of the wheels' rotations with the measured steering.
[[nodiscard]] tl::expected<double, KinematicsError> turn_from_wheels(const MobilityGeometry& geometry,
                                                       const CornerAngles& steer_rad,
                                                       const PerWheel& revolutions) noexcept;

}  // namespace mer::platform
