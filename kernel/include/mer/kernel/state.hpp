// mer/kernel/state.hpp — the kernel's state: a mode (one of four types) plus what every mode
// shares (limits, resources, keep-outs, the last pose).
//
// The four modes make the illegal states unrepresentable:
//   Idle        no mobility command; the rover is still
//   Latched     a Motion error stands; nothing moves until CLEAR_MOTION_ERROR
//   Stationary  a mobility command is active, the rover is still (imaging, thinking, awaiting a
//               proposal); the command's data lives only here and in Moving
//   Moving      an admitted primitive is executing under its step timeout, from the pose it was
//               admitted at (the rest of it is checked against keep-outs uplinked meanwhile)
// So "moving while latched" or "a primitive without a command" cannot even be written.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <variant>

#include "mer/kernel/faults.hpp"
#include "mer/kernel/params.hpp"
#include "mer/kernel/types.hpp"

namespace mer::kernel {

enum class CommandKind : std::uint8_t {
  arc, turn_in_place, steer, cal_steering, go_to_waypoint, turn_to_rock,
};

// Goal commands end on the platform's goal_reached; directed ones when their primitive is done.
[[nodiscard]] constexpr bool is_goal(CommandKind k) noexcept {
  switch (k) {
    case CommandKind::go_to_waypoint:
    case CommandKind::turn_to_rock: return true;
    case CommandKind::arc:
    case CommandKind::turn_in_place:
    case CommandKind::steer:
    case CommandKind::cal_steering: return false;
  }
  return true;
}

struct ActiveCommand {
  CommandId id = 0;
  CommandKind kind = CommandKind::arc;
  DrivingMode mode = DrivingMode::directed;
  double curvature_per_m = 0.0;  // stepped directed arc: the commanded curvature
  double remaining_m = 0.0;      // stepped directed arc: signed length still to drive
  TicksMs started_ms = 0;
  std::uint32_t timeout_ms = 0;  // 0: none
  bool tod_limited = false;
  SolTimeMs tod_start_ms = 0;
  SolTimeMs tod_limit_ms = 0;
  std::uint32_t visodom_failures = 0;
  std::uint32_t steps = 0;
  double wedge_min_rad = 0.0;  // TURN_TO_A_ROCK: the yaw wedge, relative to the start heading
  double wedge_max_rad = 0.0;
  double turned_rad = 0.0;     // TURN_TO_A_ROCK: the turns admitted so far
};

struct Idle {};
struct Latched {
  FaultType fault = FaultType::TILT;  // the Motion error that latched
};
struct Stationary {
  ActiveCommand cmd;
};
struct Moving {
  ActiveCommand cmd;
  Primitive primitive;
  TicksMs step_started_ms = 0;
  std::uint32_t step_timeout_ms = 0;
  Pose2 start_pose{};  // the pose estimate at admission (arcs and turns always have one)
};

using Mode = std::variant<Idle, Latched, Stationary, Moving>;
inline constexpr std::size_t kModeCount = std::variant_size_v<Mode>;

enum class ModeId : std::uint8_t { idle, latched, stationary, moving };

[[nodiscard]] constexpr std::string_view name(ModeId m) noexcept {
  switch (m) {
    case ModeId::idle: return "idle";
    case ModeId::latched: return "latched";
    case ModeId::stationary: return "stationary";
    case ModeId::moving: return "moving";
  }
  return "?";
}

// Mode's alternatives are declared in ModeId's order, so index() is always a valid ModeId.
static_assert(std::variant_size_v<Mode> == 4 && ModeId::moving == static_cast<ModeId>(3));
[[nodiscard]] inline ModeId mode_id(const Mode& m) noexcept {
  return static_cast<ModeId>(m.index());  // NOLINT(clang-analyzer-optin.core.EnumCastOutOfRange): see above
}

// Starts all false: nothing is granted until the platform says so.
struct Resources {
  bool arb_granted = false;
  bool acm_ok_to_drive = false;
  bool sw_enabled = false;
  bool idd_stowed = false;
  bool tables_ok = false;
};

struct KernelState {
  Mode mode;
  Limits limits{};
  Resources resources;
  std::array<Keepout, kMaxKeepouts> keepouts{};
  std::uint8_t keepout_count = 0;
  std::optional<Pose2> pose;  // the last finite SAPP pose
  std::uint32_t grants = 0;   // admissions so far (numbers the motion grants)
};

// The initial state for a parameter set; empty when a parameter is outside its range.
[[nodiscard]] std::optional<KernelState> initial_state(const KernelParams& params) noexcept;

}  // namespace mer::kernel
