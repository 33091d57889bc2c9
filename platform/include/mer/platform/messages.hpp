// mer/platform/messages.hpp — what the flight-software objects say to each other (paper §2).
//
// Every message is a self-contained value: no pointers into another object's memory, so an object
// owns its state outright and the bus can copy, delay or drop a message without aliasing. The one
// exception the paper names, image buffers, travels as a reservation handle (ImageReady::buffer).
//
// Routes (who sends what to whom) are the arrows of the paper's Figure 2:
//   hardware -> IMU, MOT            HwReadings
//   IMU  -> SAPP, DRIVE             ImuState
//   MOT  -> DRIVE, SAPP             MotorStatus
//   SAPP -> DRIVE, MOBM             PoseEstimate
//   DRIVE -> MOT                    MotorGroupCommand
//   DRIVE, MOBM, ARB, ACM, CMD -> KRN   KernelInput (an event for the safety kernel)
//   KRN  -> DRIVE                   MotionGranted, MotorsStop
//   KRN  -> MOBM                    KernelOutput (completions, vetoes, faults, mode changes)
//   DRIVE -> MOBM                   PrimitiveEnded
//   CMD  -> MOBM                    MobilityCommand;   MOBM -> CMD   CommandDone
//   MOBM -> NAV                     PlanRequest;       NAV -> MOBM   PlanResult
//   MOBM -> IMG                     ImageRequest;      IMG -> MOBM   ImageReady
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>

#include "mer/kernel/actions.hpp"
#include "mer/kernel/events.hpp"
#include "mer/platform/hardware.hpp"

namespace mer::platform {

// The objects, highest scheduling priority first (the scheduler runs a lower value first).
enum class ObjectId : std::uint8_t { hw, mot, imu, drive, krn, sapp, arb, acm, cmd, mobm, img, nav };
inline constexpr std::size_t kObjectCount = 12;
std::string_view name(ObjectId id) noexcept;
constexpr std::size_t index(ObjectId id) noexcept { return static_cast<std::size_t>(id); }

// ---- hardware and estimation ----------------------------------------------------------------

struct HwReadings {
  HardwareFrame frame;
};

struct ImuState {
  bool valid = false;
  kernel::Quaternion q_SB;   // attitude of the body in the site frame
  double yaw_rad = 0.0;      // gyro-integrated heading, unwrapped
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

struct MotorStatus {
  std::array<double, kernel::kMotorCount> position_rad{};
  std::array<double, kernel::kMotorCount> current_a{};
  std::array<bool, kernel::kMotorCount> at_goal{};
  std::uint16_t fault_bits = 0;   // bit i: motor i stalled, overheated or lost its encoder
  bool group_active = false;      // a motor group is running
  std::array<double, 4> steer_pot_rad{};
  bool steer_pot_valid = true;
  double rocker_left_rad = 0.0;
  double rocker_right_rad = 0.0;
  double bogie_left_rad = 0.0;
  double bogie_right_rad = 0.0;
  bool contact_switch = false;
  bool idd_stowed = true;
};

struct PoseEstimate {
  bool valid = false;
  kernel::Pose2 pose;
  double odometry_m = 0.0;  // path length driven so far (wheel odometry), metres
};

// DRIVE -> MOT: run this group of motors to these goals so that all finish together in
// duration_s (MOT scales each motor's rate), or stop everything.
struct MotorGroupCommand {
  bool stop = false;
  std::uint16_t mask = 0;       // bit i: motor i is in the group
  std::uint16_t free_mask = 0;  // bit i: motor i is left unpowered (a dragged wheel)
  std::array<double, kernel::kMotorCount> goal_rad{};
  double duration_s = 0.0;
};

// ---- the safety kernel's traffic ------------------------------------------------------------

struct KernelInput {
  kernel::EventBody body;
};
struct MotionGranted {
  kernel::MotionGrant grant;
};
struct MotorsStop {};
struct KernelOutput {
  kernel::Action action;
};

// DRIVE -> MOBM: the admitted primitive has ended (nominally, or stopped).
struct PrimitiveEnded {
  std::uint32_t serial = 0;
  bool nominal = false;
  double odometry_m = 0.0;  // distance the primitive drove by odometry
};

// ---- commanding -----------------------------------------------------------------------------

struct TurnToHeading {
  double heading_rad = 0.0;  // absolute, site frame: MOBM resolves it against the pose estimate
};
struct Wait {
  double duration_s = 0.0;
};
struct SetParam {
  std::array<char, 48> name{};  // NUL-terminated registry name
  double value = 0.0;
};

using UplinkBody =
    std::variant<kernel::ArcCmd, kernel::TurnInPlaceCmd, TurnToHeading, kernel::SteerCmd,
                 kernel::CalSteeringCmd, kernel::GoToWaypointCmd, kernel::TurnToRockCmd,
                 kernel::StopDrivingCmd, kernel::ClearMotionErrorCmd, kernel::KeepoutAddCmd,
                 kernel::KeepoutClearCmd, SetParam, Wait>;

// One uplinked command (a sequence entry or a real-time command).
struct Uplink {
  std::uint32_t index = 0;      // its number in the uplink (sequence position)
  UplinkBody body;
  double timeout_s = 0.0;       // 0: none
  bool realtime = false;
};

struct MobilityCommand {
  kernel::GroundCommand command;
  std::uint32_t index = 0;
  bool realtime = false;
  std::optional<double> absolute_heading_rad;  // TURN_IN_PLACE heading_deg, resolved by MOBM
};

struct CommandDone {
  std::uint32_t index = 0;
  kernel::CommandId id = 0;
  bool realtime = false;
  kernel::Outcome outcome = kernel::Outcome::success;
  std::optional<kernel::FaultType> fault;
  std::optional<kernel::VetoReason> veto;
};

struct ParamChanged {
  std::array<char, 48> name{};
  double value = 0.0;
};

// ---- navigation and imaging -----------------------------------------------------------------

struct PlanRequest {
  kernel::Pose2 pose;
  double goal_x_m = 0.0;
  double goal_y_m = 0.0;
  double tolerance_m = 0.0;
  kernel::DrivingMode mode = kernel::DrivingMode::blind_goto;
  std::uint32_t attempt = 0;     // proposals already vetoed for this step (NAV blocks them)
  bool new_command = false;      // the first step of a new goal command
  kernel::GoToWaypointCmd goal;  // the command itself (for Navigator::begin)
};
enum class PlanVerdict : std::uint8_t { propose, goal_reached, no_path, no_progress };
struct PlanResult {
  PlanVerdict verdict = PlanVerdict::no_path;
  kernel::Primitive primitive;
  int candidate = -1;
  kernel::GoodnessMap map;  // the snapshot the primitive was chosen on
};

struct ImageRequest {
  std::uint32_t serial = 0;
};
struct ImageReady {
  std::uint32_t serial = 0;
  bool ok = false;
  std::uint32_t buffer = 0;  // reservation handle in IMG's buffer pool (paper §2's one exception)
};

// ---- the envelope ---------------------------------------------------------------------------

using Message = std::variant<HwReadings, ImuState, MotorStatus, PoseEstimate, MotorGroupCommand,
                             KernelInput, MotionGranted, MotorsStop, KernelOutput, PrimitiveEnded,
                             MobilityCommand, CommandDone, ParamChanged, PlanRequest, PlanResult,
                             ImageRequest, ImageReady>;

struct Envelope {
  ObjectId from = ObjectId::hw;
  ObjectId to = ObjectId::hw;
  std::uint64_t seq = 0;   // posting order: the tie-break that keeps delivery deterministic
  Message body;
};

}  // namespace mer::platform
