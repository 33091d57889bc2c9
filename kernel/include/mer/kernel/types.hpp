// mer/kernel/types.hpp — the kernel's vocabulary: time, poses, primitives, driving modes.
//
// Units are in the names (_m, _rad, _ms, _a). Frames follow the site frame of SPEC.md:
// right-handed, z up, heading counter-clockwise from +x (north), so + turns and + curvatures are
// to the left. Everything here is a plain value type: no heap, no pointers, trivially copyable,
// so it can travel in self-contained messages (paper §2).
//
//   Primitive p = Primitive::arc(/*curvature_per_m=*/0.5, /*length_m=*/1.0);
//   Pose2 X_SR{.x_m = 1.0, .y_m = 2.0, .heading_rad = 0.3};
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace mer::kernel {

static_assert(std::numeric_limits<double>::is_iec559, "the kernel's proofs assume IEEE-754 binary64");

// Mission elapsed time in milliseconds. It wraps every 2^32 ms (49.7 days); all arithmetic on it
// is modular (see guards.hpp, `elapsed_ms`), valid while two compared stamps are < 2^32 ms apart.
using TicksMs = std::uint32_t;

// Local solar time of day in milliseconds since local midnight, in [0, kSolLengthMs).
using SolTimeMs = std::uint32_t;
inline constexpr SolTimeMs kSolLengthMs = 88'775'244;  // one Mars sol = 24 h 39 min 35.244 s

// Identifies a ground command; chosen by the sequencer (CMD), echoed in its one completion.
using CommandId = std::uint32_t;

// When an event happened: both clocks, as the platform read them.
struct Stamp {
  TicksMs t_ms = 0;
  SolTimeMs tod_ms = 0;
};

// Pose of the rover R in the site frame S, projected on the ground plane.
struct Pose2 {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
};

// Attitude of the rover body B in the site frame, as a unit quaternion (w, x, y, z).
struct Quaternion {
  double w = 1.0;
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

// The six drive motors then the four steering motors, in the order of SPEC.md's motor names.
enum class Motor : std::uint8_t {
  wheel_lf, wheel_lm, wheel_lr, wheel_rf, wheel_rm, wheel_rr,
  steer_lf, steer_lr, steer_rf, steer_rr,
};
inline constexpr std::size_t kMotorCount = 10;
inline constexpr std::size_t kDriveMotorCount = 6;
inline constexpr std::size_t kSteerMotorCount = 4;

// The eight driving modes: the rows of the paper's Table 2.
enum class DrivingMode : std::uint8_t {
  directed,         // no terrain assessment, no path selection, no visodom
  visodom,          // directed, visual odometry between steps
  blind_goto,       // path selection only
  visodom_goto,     // path selection + visodom
  guarded,          // directed + terrain assessment (the rover may veto the commanded arc)
  guarded_visodom,  // guarded + visodom
  autonav,          // terrain assessment + path selection
  autonav_visodom,  // all three
};
inline constexpr std::size_t kDrivingModeCount = 8;

struct ModeTraits {
  bool terrain_assessment;
  bool path_selection;
  bool visual_odometry;
};

// Table 2's columns for each row.
[[nodiscard]] constexpr ModeTraits traits(DrivingMode mode) noexcept {
  switch (mode) {
    case DrivingMode::directed: return {false, false, false};
    case DrivingMode::visodom: return {false, false, true};
    case DrivingMode::blind_goto: return {false, true, false};
    case DrivingMode::visodom_goto: return {false, true, true};
    case DrivingMode::guarded: return {true, false, false};
    case DrivingMode::guarded_visodom: return {true, false, true};
    case DrivingMode::autonav: return {true, true, false};
    case DrivingMode::autonav_visodom: return {true, true, true};
  }
  return {true, true, true};  // unreachable for valid enumerators; the most demanding traits
}

// A mode "steps" when the rover stops between bounded steps to take images (terrain assessment
// or visodom); its steps are then bounded by the maximum distance between image acquisitions.
[[nodiscard]] constexpr bool steps_between_images(DrivingMode mode) noexcept {
  const ModeTraits t = traits(mode);
  return t.terrain_assessment || t.visual_odometry;
}

// A drive primitive: what DRIVE can execute and the kernel can admit.
enum class PrimitiveKind : std::uint8_t {
  arc,            // drive along a circular arc (straight line when curvature is 0)
  turn_in_place,  // rotate about the point between the middle wheels
  steer,          // only position the four corner steering actuators
  cal_steering,   // steering calibration sweep
};

struct Primitive {
  PrimitiveKind kind = PrimitiveKind::arc;
  double curvature_per_m = 0.0;  // arc: signed, + = left; |κ| ≤ 1/min turn radius
  double length_m = 0.0;         // arc: signed path length, negative backs up
  double turn_rad = 0.0;         // turn_in_place: signed heading change, + = left
  std::array<double, kSteerMotorCount> steer_rad{};  // steer: lf, lr, rf, rr

  [[nodiscard]] static constexpr Primitive arc(double curvature_per_m, double length_m) noexcept {
    Primitive p;
    p.kind = PrimitiveKind::arc;
    p.curvature_per_m = curvature_per_m;
    p.length_m = length_m;
    return p;
  }
  [[nodiscard]] static constexpr Primitive turn(double turn_rad) noexcept {
    Primitive p;
    p.kind = PrimitiveKind::turn_in_place;
    p.turn_rad = turn_rad;
    return p;
  }
  [[nodiscard]] static constexpr Primitive steer(std::array<double, kSteerMotorCount> angles_rad) noexcept {
    Primitive p;
    p.kind = PrimitiveKind::steer;
    p.steer_rad = angles_rad;
    return p;
  }
  [[nodiscard]] static constexpr Primitive cal_steering() noexcept {
    Primitive p;
    p.kind = PrimitiveKind::cal_steering;
    return p;
  }
};

// A ground keep-out zone: a disc in the site frame no part of the rover may enter.
struct Keepout {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};
inline constexpr std::size_t kMaxKeepouts = 16;

static_assert(std::is_trivially_copyable_v<Primitive>);
static_assert(std::is_trivially_copyable_v<Pose2>);

}  // namespace mer::kernel
