// mer/platform/messages.hpp — what the flight-software objects say to each other (paper §2).
//
// Every message is a self-contained value: no pointers into another object's memory, so an object
// owns its state outright and the bus can copy, delay or drop a message without aliasing. The one
// exception the paper names, image buffers, travels as reservation handles into IMG's pool
// (ImagePair; image_pool.hpp).
//
// Routes (who sends what to whom) are the arrows of the paper's Figure 2:
//   hardware -> IMU, MOT, IMG       HwReadings
//   IMU  -> SAPP, DRIVE, IMG        ImuState
//   MOT  -> DRIVE, SAPP, ACM        MotorStatus
//   SAPP -> DRIVE, MOBM, IMG        PoseEstimate
//   DRIVE -> MOT                    MotorGroupCommand (a start carries the live grant's serial)
//   DRIVE, MOBM, SAPP, IMG, ARB, ACM, CMD -> KRN   KernelInput (an event for the safety kernel)
//   KRN  -> DRIVE                   MotionGranted, MotorsStop
//   KRN  -> MOT, SAPP               GrantIssued, GrantRevoked (the only authority to start motors)
//   KRN  -> MOBM                    KernelOutput (completions, vetoes, faults, mode changes)
//   DRIVE -> MOBM                   PrimitiveEnded
//   CMD  -> MOBM                    MobilityCommand;   MOBM -> CMD   CommandDone
//   CMD  -> every reader            ParamChanged
//   MOBM -> NAV                     PlanRequest;       NAV -> MOBM   PlanResult
//   MOBM -> IMG                     ImageRequest;      IMG -> MOBM   ImageReady
//   MOBM, NAV -> IMG                ImageRelease (the pair's buffers go back to the pool)
//   (visual odometry) -> SAPP       PoseCorrection
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>
#include <variant>

#include "mer/kernel/actions.hpp"
#include "mer/kernel/events.hpp"
#include "mer/platform/camera.hpp"
#include "mer/platform/hardware.hpp"
#include "mer/platform/image_pool.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/registry.hpp"

namespace mer::platform {

// The objects, highest scheduling priority first (the scheduler runs a lower value first).
enum class ObjectId : std::uint8_t { hw, mot, imu, drive, krn, sapp, arb, acm, cmd, mobm, img, nav };
inline constexpr std::size_t kObjectCount = 12;
[[nodiscard]] std::string_view name(ObjectId id) noexcept;
[[nodiscard]] constexpr std::size_t index(ObjectId id) noexcept { return static_cast<std::size_t>(id); }

// ---- hardware and estimation ----------------------------------------------------------------

struct HwReadings {
  HardwareFrame frame;
};

struct ImuState {
  bool valid = false;
  math::Quat q_SB = math::Quat::Identity();  // attitude of the body in the site frame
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

inline constexpr std::uint16_t kWheelMotorMask = 0x3F;   // motors 0..5 (kernel::Motor order)
inline constexpr std::uint16_t kSteerMotorMask = 0x3C0;  // motors 6..9
// Bit `motor` of a motor mask (kernel::Motor order) is set.
[[nodiscard]] constexpr bool in_mask(std::uint16_t mask, std::size_t motor) noexcept {
  return ((static_cast<unsigned>(mask) >> motor) & 1U) != 0U;
}

// DRIVE -> MOT: run this group of motors to these goals so that all finish together in
// duration_s (MOT scales each motor's rate), or stop everything. A start is executed only from
// DRIVE and only under the kernel's live grant (`grant` = its serial, GrantIssued); a stop is
// executed from anyone.
struct MotorGroupCommand {
  bool stop = false;
  std::uint16_t mask = 0;       // bit i: motor i is in the group
  std::uint16_t free_mask = 0;  // bit i: motor i is left unpowered (a dragged wheel); MOT leaves
                                // every motor outside the group unpowered anyway
  std::array<double, kernel::kMotorCount> goal_rad{};
  double duration_s = 0.0;
  std::uint32_t grant = 0;      // serial of the MotionGrant the start executes (0: none)
};

// ---- the safety kernel's traffic ------------------------------------------------------------

struct KernelInput {
  kernel::EventBody body;
};
struct MotionGranted {
  kernel::MotionGrant grant;
};
struct MotorsStop {};
// KRN -> MOT, SAPP: the kernel admitted a primitive; this grant is live until GrantRevoked.
// MOT starts motors only under the live grant (a STEER or CAL_STEERING grant moves no wheel).
struct GrantIssued {
  std::uint32_t serial = 0;
  kernel::PrimitiveKind kind = kernel::PrimitiveKind::arc;
};
// KRN -> MOT, SAPP: the grant ended (the primitive completed, was stopped, or its command ended).
// MOT holds every motor of a group still running under it.
struct GrantRevoked {
  std::uint32_t serial = 0;
};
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
  std::optional<ParamErrorKind> param_error;  // a SET_PARAM CMD refused (outcome vetoed): why
};

// CMD -> every object that reads parameters: a SET_PARAM took effect (for a kernel parameter,
// after the kernel accepted it). Each reader applies it to its own ParamSet copy.
struct ParamChanged {
  std::array<char, 48> name{};
  double value = 0.0;
};

// ---- navigation and imaging -----------------------------------------------------------------

// Where the rover was when a stereo pair was exposed: the flight software's own estimate (SAPP's
// pose, the IMU's attitude) at the camera's exposure time, and the camera side's pose source
// (camera.hpp: the NAVCAM's mast pointing). The camera's pose in the site frame follows from this
// and the camera's mount (issue 9's camera models).
struct AcquisitionPose {
  double t_s = 0.0;                // exposure time (CameraPoseSource::t_s)
  kernel::Pose2 pose;              // SAPP: x, y, heading in the site frame
  bool pose_valid = false;
  math::Quat q_SB = math::Quat::Identity();  // IMU: attitude of the body in the site frame
  bool attitude_valid = false;
  std::optional<MastPointing> mast;          // the NAVCAM's mast pan/tilt; nullopt for HAZCAMs
};

// One stereo pair in IMG's pool: whoever holds it releases it (ImageRelease), exactly once.
struct ImagePair {
  CameraId camera = CameraId::navcam;
  ImageHandle left;
  ImageHandle right;
  double exposure_s = 0.0;
  AcquisitionPose acquired;
};
inline constexpr std::size_t kMaxPairsPerPlan = 3;  // paper §6: assessment from more than two images

struct PlanRequest {
  kernel::Pose2 pose;
  double goal_x_m = 0.0;
  double goal_y_m = 0.0;
  double tolerance_m = 0.0;
  kernel::DrivingMode mode = kernel::DrivingMode::blind_goto;
  std::uint32_t attempt = 0;     // proposals already vetoed for this step (NAV blocks them)
  bool new_command = false;      // the first step of a new goal command
  kernel::GoToWaypointCmd goal;  // the command itself (for Navigator::begin)
  // The pairs imaged for this step (first plan of a step only): NAV reads them through IMG's pool
  // and releases them.
  std::array<ImagePair, kMaxPairsPerPlan> images{};
  std::uint8_t image_count = 0;
  // Guarded motion (Table 2 row 5): the step of a directed arc, imaged first. NAV assesses the
  // pairs and proposes exactly this primitive with the map (no path selection, no goal).
  std::optional<kernel::Primitive> directed;
};
enum class PlanVerdict : std::uint8_t { propose, goal_reached, no_path, no_progress };
struct PlanResult {
  PlanVerdict verdict = PlanVerdict::no_path;
  kernel::Primitive primitive;
  int candidate = -1;
  kernel::GoodnessMap map;  // the snapshot the primitive was chosen on
  // False when the map already proves every candidate of the next step safe (the Extended
  // Mission's skip): MOBM then plans the next step without imaging.
  bool assess_next = true;
};

// Why IMG could not deliver (each one an IMG error, Table 1, reported by IMG to the kernel).
enum class ImgError : std::uint8_t {
  camera_no_response,  // the camera device did not answer (CameraDeviceError::no_response)
  camera_bad_request,  // the device refused the request (CameraDeviceError::bad_request)
  checksum,            // a frame's CRC-32 differs from the readout's: corrupted on the way
  pool_exhausted,      // no free buffer for the pair
  stale_handle,        // a release of a handle whose buffer was reserved again since
  double_release,      // a release of a buffer released already
  bad_handle,          // a release of a handle IMG never issued
};
[[nodiscard]] std::string_view name(ImgError e) noexcept;

struct ImageRequest {
  std::uint32_t serial = 0;
  CameraId camera = CameraId::navcam;
};
struct ImageReady {
  std::uint32_t serial = 0;
  bool ok = false;
  std::optional<ImgError> error;  // when !ok
  ImagePair pair;                 // when ok: the requester now holds (and must release) it
};
struct ImageRelease {
  ImageHandle left;
  ImageHandle right;
};

// (visual odometry) -> SAPP: between primitives, a better estimate of where the rover is. The
// correction is relative: SAPP's estimate was `corrects` at t_valid_s (when the images were
// taken), and the rover was really at `corrected` then; SAPP applies corrected ∘ corrects⁻¹ to its
// current estimate (which keeps any motion since, in the rover frame). Applied only while no
// primitive runs (no live grant); refused otherwise (PoseCorrectionLog says why).
struct PoseCorrection {
  std::uint32_t serial = 0;
  double t_valid_s = 0.0;
  kernel::Pose2 corrects;
  kernel::Pose2 corrected;
};

// ---- the envelope ---------------------------------------------------------------------------

using Message = std::variant<HwReadings, ImuState, MotorStatus, PoseEstimate, MotorGroupCommand,
                             KernelInput, MotionGranted, MotorsStop, GrantIssued, GrantRevoked,
                             KernelOutput, PrimitiveEnded, MobilityCommand, CommandDone,
                             ParamChanged, PlanRequest, PlanResult, ImageRequest, ImageReady,
                             ImageRelease, PoseCorrection>;

struct Envelope {
  ObjectId from = ObjectId::hw;
  ObjectId to = ObjectId::hw;
  std::uint64_t seq = 0;   // posting order: the tie-break that keeps delivery deterministic
  Message body;
};

}  // namespace mer::platform
