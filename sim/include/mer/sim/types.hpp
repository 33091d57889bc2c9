// types.hpp — the simulator's vocabulary: the closed sets a scenario, a run record and the report
// writers share (profiles, commands, outcomes, fault kinds, ground-truth parts and obstacles), each
// with its one spelling. Strings appear only where a set is read from a file (parse_*) or written
// into one (name); everything in between holds the enum.
//
//   const auto kind = mer::sim::parse_command_kind("ARC");         // CommandKind::arc
//   std::string_view text = mer::sim::name(CommandOutcome::not_run);  // "not_run"
//
// The kernel's own closed sets (kernel::FaultType, FaultClass, VetoReason, PrimitiveKind, ModeId,
// Outcome) are used as they are; this header adds only what the kernel does not know.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>

#include "mer/kernel/faults.hpp"
#include "mer/kernel/types.hpp"

namespace mer::sim {

// ---- spellings of kernel sets the kernel itself does not name -----------------------------------

// Driving modes as SPEC.md and scenario files spell them (the rows of the paper's Table 2).
[[nodiscard]] constexpr std::string_view name(kernel::DrivingMode m) noexcept {
  switch (m) {
    case kernel::DrivingMode::directed: return "directed";
    case kernel::DrivingMode::visodom: return "visodom";
    case kernel::DrivingMode::blind_goto: return "blind_goto";
    case kernel::DrivingMode::visodom_goto: return "visodom_goto";
    case kernel::DrivingMode::guarded: return "guarded";
    case kernel::DrivingMode::guarded_visodom: return "guarded_visodom";
    case kernel::DrivingMode::autonav: return "autonav";
    case kernel::DrivingMode::autonav_visodom: return "autonav_visodom";
  }
  return "?";
}

// Drive primitives as report.json's steps[].kind and telemetry.csv spell them.
[[nodiscard]] constexpr std::string_view name(kernel::PrimitiveKind k) noexcept {
  switch (k) {
    case kernel::PrimitiveKind::arc: return "arc";
    case kernel::PrimitiveKind::turn_in_place: return "turn_in_place";
    case kernel::PrimitiveKind::steer: return "steer";
    case kernel::PrimitiveKind::cal_steering: return "cal_steering";
  }
  return "?";
}

// The text of an enumerator back to the enumerator, by trying every value of a dense enum
// (0 .. count-1) against its name().
// (mer::sim's name() overloads above, or the kernel's through argument-dependent lookup.)
template <typename Enum, std::size_t Count>
[[nodiscard]] constexpr std::optional<Enum> parse_by_name(std::string_view text) noexcept {
  for (std::size_t i = 0; i < Count; ++i) {
    const auto e = static_cast<Enum>(i);
    if (name(e) == text) return e;
  }
  return std::nullopt;
}

// ---- parameter profiles (the paper's Table 3) ------------------------------------------------

enum class ProfileName : std::uint8_t { spirit, opportunity };
inline constexpr std::size_t kProfileNameCount = 2;

[[nodiscard]] constexpr std::string_view name(ProfileName p) noexcept {
  switch (p) {
    case ProfileName::spirit: return "spirit";
    case ProfileName::opportunity: return "opportunity";
  }
  return "?";
}

// ---- ground commands (SPEC.md "Commands"), in the order of scenario.hpp's CommandSpec --------

enum class CommandKind : std::uint8_t {
  arc, turn_in_place, steer, go_to_waypoint, turn_to_a_rock, stop_driving, cal_steering,
  keepout, clear_motion_error, set_param, wait,
};
inline constexpr std::size_t kCommandKindCount = 11;

[[nodiscard]] constexpr std::string_view name(CommandKind c) noexcept {
  switch (c) {
    case CommandKind::arc: return "ARC";
    case CommandKind::turn_in_place: return "TURN_IN_PLACE";
    case CommandKind::steer: return "STEER";
    case CommandKind::go_to_waypoint: return "GO_TO_WAYPOINT";
    case CommandKind::turn_to_a_rock: return "TURN_TO_A_ROCK";
    case CommandKind::stop_driving: return "STOP_DRIVING";
    case CommandKind::cal_steering: return "CAL_STEERING";
    case CommandKind::keepout: return "KEEPOUT";
    case CommandKind::clear_motion_error: return "CLEAR_MOTION_ERROR";
    case CommandKind::set_param: return "SET_PARAM";
    case CommandKind::wait: return "WAIT";
  }
  return "?";
}

// The commands that may be real-time (executed on receipt, SPEC.md `realtime:`).
[[nodiscard]] constexpr bool may_be_realtime(CommandKind c) noexcept {
  switch (c) {
    case CommandKind::stop_driving:
    case CommandKind::keepout:
    case CommandKind::clear_motion_error:
    case CommandKind::set_param: return true;
    case CommandKind::arc:
    case CommandKind::turn_in_place:
    case CommandKind::steer:
    case CommandKind::go_to_waypoint:
    case CommandKind::turn_to_a_rock:
    case CommandKind::cal_steering:
    case CommandKind::wait: return false;
  }
  return false;
}

// ---- how a ground command ended (report.json commands[].outcome) ------------------------------

// The kernel's Outcome plus not_run: the command was never dispatched, or never completed before
// the sol ended.
enum class CommandOutcome : std::uint8_t { success, goal_error, motion_error, vetoed, not_run };
inline constexpr std::size_t kCommandOutcomeCount = 5;

[[nodiscard]] constexpr std::string_view name(CommandOutcome o) noexcept {
  switch (o) {
    case CommandOutcome::success: return "success";
    case CommandOutcome::goal_error: return "goal_error";
    case CommandOutcome::motion_error: return "motion_error";
    case CommandOutcome::vetoed: return "vetoed";
    case CommandOutcome::not_run: return "not_run";
  }
  return "?";
}

[[nodiscard]] constexpr CommandOutcome to_command_outcome(kernel::Outcome o) noexcept {
  switch (o) {
    case kernel::Outcome::success: return CommandOutcome::success;
    case kernel::Outcome::goal_error: return CommandOutcome::goal_error;
    case kernel::Outcome::motion_error: return CommandOutcome::motion_error;
    case kernel::Outcome::vetoed: return CommandOutcome::vetoed;
  }
  return CommandOutcome::motion_error;  // unreachable for valid enumerators
}

// ---- injected faults (SPEC.md "Faults") --------------------------------------------------------

enum class FaultKind : std::uint8_t {
  motor_stall, motor_overheat, encoder_loss, pot_bad, imu_dropout, imu_bias, imu_spike,
  camera_fail, image_corrupt, tables_corrupt, idd_unstow, contact_switch, arb_rescind,
  acm_not_ok, sw_disable, message_loss, message_delay,
};
inline constexpr std::size_t kFaultKindCount = 17;

[[nodiscard]] constexpr std::string_view name(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::motor_stall: return "motor_stall";
    case FaultKind::motor_overheat: return "motor_overheat";
    case FaultKind::encoder_loss: return "encoder_loss";
    case FaultKind::pot_bad: return "pot_bad";
    case FaultKind::imu_dropout: return "imu_dropout";
    case FaultKind::imu_bias: return "imu_bias";
    case FaultKind::imu_spike: return "imu_spike";
    case FaultKind::camera_fail: return "camera_fail";
    case FaultKind::image_corrupt: return "image_corrupt";
    case FaultKind::tables_corrupt: return "tables_corrupt";
    case FaultKind::idd_unstow: return "idd_unstow";
    case FaultKind::contact_switch: return "contact_switch";
    case FaultKind::arb_rescind: return "arb_rescind";
    case FaultKind::acm_not_ok: return "acm_not_ok";
    case FaultKind::sw_disable: return "sw_disable";
    case FaultKind::message_loss: return "message_loss";
    case FaultKind::message_delay: return "message_delay";
  }
  return "?";
}

[[nodiscard]] constexpr std::optional<FaultKind> parse_fault_kind(std::string_view text) noexcept {
  return parse_by_name<FaultKind, kFaultKindCount>(text);
}

// Motors by SPEC.md's names, in kernel::Motor order.
inline constexpr std::array<std::string_view, kernel::kMotorCount> kMotorNames = {
    "wheel_lf", "wheel_lm", "wheel_lr", "wheel_rf", "wheel_rm",
    "wheel_rr", "steer_lf", "steer_lr", "steer_rf", "steer_rr"};

[[nodiscard]] constexpr std::optional<kernel::Motor> parse_motor(std::string_view text) noexcept {
  for (std::size_t i = 0; i < kMotorNames.size(); ++i) {
    if (kMotorNames[i] == text) return static_cast<kernel::Motor>(i);
  }
  return std::nullopt;
}

// ---- the ground truth's parts and obstacles (report.json safety.events[]) ---------------------

// The rover parts the FCL oracle checks, in this order (wheels in kernel::Motor order).
enum class TruthPart : std::uint8_t {
  body, panel, wheel_lf, wheel_lm, wheel_lr, wheel_rf, wheel_rm, wheel_rr,
};
inline constexpr std::size_t kTruthPartCount = 8;

[[nodiscard]] constexpr std::string_view name(TruthPart p) noexcept {
  switch (p) {
    case TruthPart::body: return "body";
    case TruthPart::panel: return "panel";
    case TruthPart::wheel_lf: return "wheel_lf";
    case TruthPart::wheel_lm: return "wheel_lm";
    case TruthPart::wheel_lr: return "wheel_lr";
    case TruthPart::wheel_rf: return "wheel_rf";
    case TruthPart::wheel_rm: return "wheel_rm";
    case TruthPart::wheel_rr: return "wheel_rr";
  }
  return "?";
}

enum class ObstacleKind : std::uint8_t { terrain, rock };

[[nodiscard]] constexpr std::string_view name(ObstacleKind o) noexcept {
  switch (o) {
    case ObstacleKind::terrain: return "terrain";
    case ObstacleKind::rock: return "rock";
  }
  return "?";
}

// ---- a keep-out zone as the ground uplinked it ------------------------------------------------

// A ground keep-out disc and the interval of the sol (seconds after its start) during which the
// ground holds it in force: [from_s, until_s). What "in force" means for sequence and real-time
// KEEPOUT commands is scenario.hpp's ground_keepouts(); the FCL oracle (ground_truth.hpp) counts
// entries against these and against nothing the flight software holds.
struct KeepoutInForce {
  kernel::Keepout zone;
  double from_s = 0.0;
  double until_s = std::numeric_limits<double>::infinity();

  [[nodiscard]] constexpr bool in_force_at(double t_s) const noexcept {
    return t_s + 1e-9 >= from_s && t_s + 1e-9 < until_s;
  }
};

}  // namespace mer::sim
