// mer/kernel/faults.hpp — the paper's Table 1, typed.
//
// Every one of the 20 Mobility Manager fault types maps to exactly one class. A Goal error ends
// the command with the rover safe; a Motion error latches and precludes any motion until the
// ground sends CLEAR_MOTION_ERROR. When several faults are detected in the same step the one
// reported is the first in `kFaultPriority` (all Motion faults outrank all Goal faults).
//
//   static_assert(class_of(FaultType::TILT) == FaultClass::motion);
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace mer::kernel {

// Names are Table 1's, letter for letter, so reports and telemetry read like the paper.
enum class FaultType : std::uint8_t {
  // Goal errors: the vehicle is not necessarily in a dangerous state.
  ARB,            // resource rescinded, may be due to comm pass
  ACM,            // ACM said not-OK-to-drive
  POT,            // CAL_STEERING using a bad potentiometer
  TOD,            // time-of-day limit reached during command
  STOPPED,        // STOP_DRIVING or a shutdown command
  WAYPT_TIMEOUT,  // GO_TO_WAYPOINT command timed out
  NO_PATH,        // NAV could not find a safe path
  NO_PROGRESS,    // insufficient progress, limit cycle or stuck
  BUSY,           // sequencing error, mobility already running
  VISODOM,        // too many Visodom steps failed to converge
  // Motion errors: reactive hazard detection — something bad DID happen with the hardware.
  IMG,            // IMG reported an error grabbing images
  SAPP,           // SAPP error, probably a problem with the IMU
  MOT,            // MOT reported error other than contact switch
  IDD,            // IDD unstowed during drive
  DRIVE_TIMEOUT,  // single step timed out
  CSW,            // motion was stopped due to contact switch
  TILT,           // excessive or unknown tilt during drive
  SUSPENSION,     // excessive or unknown suspension during drive
  BAD_TABLES,     // drive tables enabled but corrupted
  NORTH,          // insufficient northerly tilt angle
};
inline constexpr std::size_t kFaultTypeCount = 20;

enum class FaultClass : std::uint8_t { goal, motion };

[[nodiscard]] constexpr FaultClass class_of(FaultType f) noexcept {
  switch (f) {
    case FaultType::ARB:
    case FaultType::ACM:
    case FaultType::POT:
    case FaultType::TOD:
    case FaultType::STOPPED:
    case FaultType::WAYPT_TIMEOUT:
    case FaultType::NO_PATH:
    case FaultType::NO_PROGRESS:
    case FaultType::BUSY:
    case FaultType::VISODOM: return FaultClass::goal;
    case FaultType::IMG:
    case FaultType::SAPP:
    case FaultType::MOT:
    case FaultType::IDD:
    case FaultType::DRIVE_TIMEOUT:
    case FaultType::CSW:
    case FaultType::TILT:
    case FaultType::SUSPENSION:
    case FaultType::BAD_TABLES:
    case FaultType::NORTH: return FaultClass::motion;
  }
  return FaultClass::motion;  // unreachable for valid enumerators; the safe answer
}

[[nodiscard]] constexpr std::string_view name(FaultType f) noexcept {
  switch (f) {
    case FaultType::ARB: return "ARB";
    case FaultType::ACM: return "ACM";
    case FaultType::POT: return "POT";
    case FaultType::TOD: return "TOD";
    case FaultType::STOPPED: return "STOPPED";
    case FaultType::WAYPT_TIMEOUT: return "WAYPT_TIMEOUT";
    case FaultType::NO_PATH: return "NO_PATH";
    case FaultType::NO_PROGRESS: return "NO_PROGRESS";
    case FaultType::BUSY: return "BUSY";
    case FaultType::VISODOM: return "VISODOM";
    case FaultType::IMG: return "IMG";
    case FaultType::SAPP: return "SAPP";
    case FaultType::MOT: return "MOT";
    case FaultType::IDD: return "IDD";
    case FaultType::DRIVE_TIMEOUT: return "DRIVE_TIMEOUT";
    case FaultType::CSW: return "CSW";
    case FaultType::TILT: return "TILT";
    case FaultType::SUSPENSION: return "SUSPENSION";
    case FaultType::BAD_TABLES: return "BAD_TABLES";
    case FaultType::NORTH: return "NORTH";
  }
  return "?";
}

[[nodiscard]] constexpr std::string_view name(FaultClass c) noexcept {
  switch (c) {
    case FaultClass::goal: return "goal";
    case FaultClass::motion: return "motion";
  }
  return "?";
}

// Fixed reporting priority, most urgent first. Motion faults come before Goal faults; among
// the Motion faults physical contact and motor trouble come first (they are what the hardware
// is doing now), then attitude, then the subsystems; STOPPED leads the Goal faults because the
// ground asked for it explicitly.
inline constexpr std::array<FaultType, kFaultTypeCount> kFaultPriority = {
    FaultType::CSW,     FaultType::MOT,           FaultType::TILT,    FaultType::NORTH,
    FaultType::SUSPENSION, FaultType::IDD,        FaultType::IMG,     FaultType::SAPP,
    FaultType::BAD_TABLES, FaultType::DRIVE_TIMEOUT,
    FaultType::STOPPED, FaultType::ARB,           FaultType::ACM,     FaultType::TOD,
    FaultType::WAYPT_TIMEOUT, FaultType::POT,     FaultType::NO_PATH, FaultType::NO_PROGRESS,
    FaultType::VISODOM, FaultType::BUSY,
};

[[nodiscard]] constexpr std::size_t priority_rank(FaultType f) noexcept {
  for (std::size_t i = 0; i < kFaultPriority.size(); ++i) {
    if (kFaultPriority[i] == f) return i;
  }
  return kFaultPriority.size();
}

// A set of faults detected in one step; `first()` applies the fixed priority.
class FaultSet {
 public:
  constexpr void add(FaultType f) noexcept { bits_ |= bit(f); }
  [[nodiscard]] constexpr bool empty() const noexcept { return bits_ == 0U; }
  [[nodiscard]] constexpr bool contains(FaultType f) const noexcept { return (bits_ & bit(f)) != 0U; }
  [[nodiscard]] constexpr std::uint32_t bits() const noexcept { return bits_; }
  // Precondition: !empty().
  [[nodiscard]] constexpr FaultType first() const noexcept {
    for (const FaultType f : kFaultPriority) {
      if (contains(f)) return f;
    }
    return FaultType::CSW;
  }

 private:
  [[nodiscard]] static constexpr std::uint32_t bit(FaultType f) noexcept {
    return std::uint32_t{1} << static_cast<std::uint32_t>(f);
  }
  std::uint32_t bits_ = 0;
};

// Why the kernel refused a command or a proposal without a fault (nothing moved, nothing broke).
enum class VetoReason : std::uint8_t {
  nonfinite,        // NaN or infinity in the primitive, the command or the map header
  envelope,         // outside the primitive bounds (curvature, step length, turn angle)
  motion_latched,   // a Motion error is latched: no motion until CLEAR_MOTION_ERROR
  sw_disabled,      // mobility software enable is off
  pose_unknown,     // no finite pose estimate to place the footprint
  keepout,          // the swept footprint enters a ground keep-out zone
  goodness,         // the swept footprint crosses a cell below the goodness threshold
  unknown_terrain,  // ... or an unknown cell where the mode requires known terrain
  bad_map,          // the goodness-map snapshot is malformed
  not_awaiting,     // a proposal arrived while no command is waiting for one
  mismatch,         // a guarded/visodom step that is not part of the commanded primitive
  capacity,         // no room left (keep-out table full)
};
inline constexpr std::size_t kVetoReasonCount = 12;

[[nodiscard]] constexpr std::string_view name(VetoReason v) noexcept {
  switch (v) {
    case VetoReason::nonfinite: return "nonfinite";
    case VetoReason::envelope: return "envelope";
    case VetoReason::motion_latched: return "motion_latched";
    case VetoReason::sw_disabled: return "sw_disabled";
    case VetoReason::pose_unknown: return "pose_unknown";
    case VetoReason::keepout: return "keepout";
    case VetoReason::goodness: return "goodness";
    case VetoReason::unknown_terrain: return "unknown_terrain";
    case VetoReason::bad_map: return "bad_map";
    case VetoReason::not_awaiting: return "not_awaiting";
    case VetoReason::mismatch: return "mismatch";
    case VetoReason::capacity: return "capacity";
  }
  return "?";
}

// How a command ended (SPEC.md's `outcome`, minus `not_run`, which only the sequencer knows).
enum class Outcome : std::uint8_t { success, goal_error, motion_error, vetoed };

[[nodiscard]] constexpr std::string_view name(Outcome o) noexcept {
  switch (o) {
    case Outcome::success: return "success";
    case Outcome::goal_error: return "goal_error";
    case Outcome::motion_error: return "motion_error";
    case Outcome::vetoed: return "vetoed";
  }
  return "?";
}

[[nodiscard]] constexpr Outcome outcome_of(FaultType f) noexcept {
  return class_of(f) == FaultClass::motion ? Outcome::motion_error : Outcome::goal_error;
}

// Table 1, checked at compile time: ten of each class, and the priority is a permutation
// with every Motion fault ahead of every Goal fault.
namespace detail {
[[nodiscard]] constexpr bool table1_well_formed() noexcept {
  std::size_t goal = 0;
  std::size_t motion = 0;
  std::array<bool, kFaultTypeCount> seen{};
  bool motion_phase = true;
  for (const FaultType f : kFaultPriority) {
    const auto i = static_cast<std::size_t>(f);
    if (i >= kFaultTypeCount || seen[i]) return false;
    seen[i] = true;
    const bool is_motion = class_of(f) == FaultClass::motion;
    if (is_motion && !motion_phase) return false;
    if (!is_motion) motion_phase = false;
    (is_motion ? motion : goal) += 1;
  }
  return goal == 10 && motion == 10;
}
}  // namespace detail
static_assert(detail::table1_well_formed(), "Table 1: 10 goal + 10 motion types, priority total");

}  // namespace mer::kernel
