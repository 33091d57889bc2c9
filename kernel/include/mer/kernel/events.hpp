// mer/kernel/events.hpp — everything that can happen to the kernel, as types.
//
// An Event is a stamp plus one body. The kernel reads time only from stamps. Bodies:
//   GroundCommand   — a mobility command from the sequencer (CMD) or real-time (STOP_DRIVING)
//   Proposal        — an untrusted primitive from autonomy, with the goodness map it used
//   SensorSample    — the 8 Hz monitoring sample (attitude, suspension, motors, contact, pose)
//   ResourceChange  — ARB grant/rescind, ACM OK-to-drive, software enable, IDD stowed
//   SubsystemReport — IMG, SAPP, NAV, Visodom, drive tables, DRIVE progress, goal reached
//   Tick            — time passes (the 8 Hz scheduler tick)
//
//   Event e{Stamp{.t_ms = 1000, .tod_ms = 40'000'000}, Tick{}};
#pragma once

#include <array>
#include <cstdint>
#include <variant>

#include "mer/kernel/gate.hpp"
#include "mer/kernel/params.hpp"
#include "mer/kernel/types.hpp"

namespace mer::kernel {

// ---- ground commands ------------------------------------------------------------------------

struct ArcCmd {
  double curvature_per_m = 0.0;
  double length_m = 0.0;
  DrivingMode mode = DrivingMode::directed;  // one without path selection
};
struct TurnInPlaceCmd {
  double turn_rad = 0.0;  // relative; CMD resolves absolute headings against the pose estimate
};
struct SteerCmd {
  std::array<double, kSteerMotorCount> angles_rad{};
};
struct CalSteeringCmd {};
struct GoToWaypointCmd {
  double x_m = 0.0;
  double y_m = 0.0;
  double tolerance_m = 0.0;
  DrivingMode mode = DrivingMode::blind_goto;  // one with path selection
};
struct TurnToRockCmd {
  double wedge_min_rad = 0.0;
  double wedge_max_rad = 0.0;
};
struct StopDrivingCmd {};
struct ClearMotionErrorCmd {};
struct KeepoutAddCmd {
  Keepout zone;
};
struct KeepoutClearCmd {};
struct SetParamsCmd {
  KernelParams params;
};

using CommandBody = std::variant<ArcCmd, TurnInPlaceCmd, SteerCmd, CalSteeringCmd, GoToWaypointCmd,
                                 TurnToRockCmd, StopDrivingCmd, ClearMotionErrorCmd, KeepoutAddCmd,
                                 KeepoutClearCmd, SetParamsCmd>;

struct GroundCommand {
  CommandId id = 0;
  std::uint32_t timeout_ms = 0;  // 0: no command timeout
  bool tod_limited = false;      // the command must end by `tod_limit_ms` (local solar time)
  SolTimeMs tod_limit_ms = 0;
  CommandBody body;
};

// ---- the other event bodies -----------------------------------------------------------------

struct Proposal {
  Primitive primitive;
  GoodnessMap map;  // the snapshot the primitive was chosen on (ignored in blind modes)
};

struct SensorSample {
  Quaternion q_SB;           // attitude of the body in the site frame (IMU)
  bool attitude_valid = true;
  double rocker_rad = 0.0;   // differential angle
  double bogie_left_rad = 0.0;
  double bogie_right_rad = 0.0;
  std::array<double, kMotorCount> current_a{};
  std::uint16_t motor_fault_bits = 0;  // bit i: MOT reports stall/overheat/encoder on motor i
  bool contact_switch = false;
  bool pose_valid = true;
  Pose2 pose;                // SAPP's estimate, site frame
};

enum class Resource : std::uint8_t { arb_granted, acm_ok_to_drive, sw_enabled, idd_stowed };

struct ResourceChange {
  Resource resource = Resource::arb_granted;
  bool value = false;
};

enum class Report : std::uint8_t {
  primitive_done,  // DRIVE: nominal termination of the active primitive
  goal_reached,    // MOBM: the goal command's objective is met (waypoint within tolerance)
  nav_no_path,     // NAV could not find a safe path
  no_progress,     // MOBM's limit-cycle check
  visodom_failed,  // one Visodom update failed to converge
  img_error,       // IMG could not grab images
  sapp_error,      // SAPP/IMU error
  pot_bad,         // CAL_STEERING found a bad potentiometer
  tables_bad,      // drive-table checksum mismatch
  tables_ok,       // drive-table checksum verified
};
inline constexpr std::size_t kReportCount = 10;

struct SubsystemReport {
  Report report = Report::primitive_done;
};

struct Tick {};

using EventBody =
    std::variant<GroundCommand, Proposal, SensorSample, ResourceChange, SubsystemReport, Tick>;

struct Event {
  Stamp at;
  EventBody body;
};

}  // namespace mer::kernel
