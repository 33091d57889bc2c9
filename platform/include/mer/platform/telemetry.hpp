// mer/platform/telemetry.hpp — what the flight software records for later transmission (paper §4:
// "the software is recording system state in an array for subsequent transmission"): one
// time-ordered log of typed entries, which the objects append to and the ground (here the
// simulator's run recorder) drains.
//
//   TelemetryLog log;
//   log.add(bus.now_s(), NoteLog{"IMG: camera does not answer"});
//   for (const LogEntry& e : log.drain()) { ... std::get_if<ProposalLog>(&e.body) ... }
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "mer/kernel/actions.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/platform/messages.hpp"

namespace mer::platform {

// MOBM proposed a primitive to the kernel.
struct ProposalLog {
  kernel::Primitive primitive;
  std::uint32_t index = 0;  // the uplink it belongs to
  int candidate = -1;       // NAV's candidate; -1 for MOBM's own (stepped directed arcs)
  bool terrain_assessed = false;  // proposed with a goodness map (autonav, guarded modes)
};
// CMD started an uplinked command.
struct CommandStarted {
  std::uint32_t index = 0;
  kernel::CommandId id = 0;
  bool realtime = false;
};
// DRIVE ended a primitive (nominally or stopped).
struct PrimitiveEndLog {
  std::uint32_t serial = 0;
  bool nominal = false;
  double odometry_m = 0.0;
};
// Free text for a person reading the report (never asserted on).
struct NoteLog {
  std::string text;
};

// Why MOT refused to start a motor group (it holds every motor instead).
enum class MotRefusal : std::uint8_t {
  not_drive,         // the command did not come from DRIVE
  no_live_grant,     // no kernel grant is live
  stale_grant,       // the command names a grant that is not the live one
  wheels_not_granted,  // wheels in a group under a STEER or CAL_STEERING grant
  motor_fault,       // a motor in the group has a fault (stall, overheat, encoder)
};
[[nodiscard]] std::string_view name(MotRefusal r) noexcept;
struct MotRefusalLog {
  ObjectId from = ObjectId::hw;
  std::uint32_t grant = 0;  // the serial the command carried
  MotRefusal reason = MotRefusal::not_drive;
};

// IMG could not deliver a pair or take a buffer back (an IMG error, reported to the kernel).
struct ImgErrorLog {
  ImgError error = ImgError::camera_no_response;
  CameraId camera = CameraId::navcam;
};

// One candidate of a terrain-assessment plan, as the report's Figure 3 draws it (paper §5:
// "candidate motion paths are projected into this map").
struct CandidateVote {
  kernel::Primitive primitive;  // the full-length candidate, as evaluated (before any shortening)
  double obstacle = 0.0;        // obstacle vote from the map, [0, 1]; 0 = blocked by the map
  double waypoint = 0.0;        // waypoint vote, [0, 1]
  double merged = 0.0;          // what select_path ranked: obstacle × waypoint, 0 when vetoed
  bool vetoed = false;          // the kernel vetoed it earlier in this step: never chosen again
};

// What one terrain-assessment plan weighed: the pose it planned from, every candidate and the
// one chosen. A guarded (directed) step has one candidate, the ground's own primitive, with no
// votes (`directed`: the kernel alone judges it).
struct PlanDrawing {
  kernel::Pose2 pose;                     // the rover pose planned from (SAPP's estimate)
  std::vector<CandidateVote> candidates;  // candidate order (path_selection.hpp)
  int chosen = -1;                        // index into candidates; -1: no path
  bool directed = false;
};

// The goodness map NAV planned a step on (terrain assessment; none in blind modes), and what the
// plan weighed on it (absent when the navigator drew nothing). Shared, not copied: a snapshot is
// ~4.6 kB.
struct GoodnessMapLog {
  int candidate = -1;  // the candidate chosen on it (-1: no path)
  std::shared_ptr<const kernel::GoodnessMap> map;
  std::shared_ptr<const PlanDrawing> drawing;
};

// One visual-odometry update (paper §5 "Visual Pose Update"): converged or failed, the motion it
// measured against the motion wheel odometry claimed, and the slip that implies.
struct VisodomLog {
  bool converged = false;
  std::uint32_t features = 0;      // features tracked between the two pairs
  double measured_m = 0.0;         // translation visual odometry measured over the step
  double odometry_m = 0.0;         // what wheel odometry claimed
  double slip = 0.0;               // 1 − measured / odometry, clamped to [0, 1]; 0 when unknown
};

// SAPP received a PoseCorrection: applied (before → after), or refused and why.
enum class CorrectionRefusal : std::uint8_t {
  primitive_running,  // a grant is live: corrections apply only between primitives
  not_finite,         // NaN or infinity in the correction
};
[[nodiscard]] std::string_view name(CorrectionRefusal r) noexcept;
struct PoseCorrectionLog {
  std::uint32_t serial = 0;
  bool applied = false;
  std::optional<CorrectionRefusal> refusal;
  kernel::Pose2 before;  // SAPP's estimate when the correction arrived
  kernel::Pose2 after;   // and after it (== before when refused)
};

using LogBody = std::variant<kernel::Action, ProposalLog, CommandStarted, CommandDone,
                             PrimitiveEndLog, NoteLog, MotRefusalLog, ImgErrorLog, GoodnessMapLog,
                             VisodomLog, PoseCorrectionLog>;
struct LogEntry {
  double t_s = 0.0;
  LogBody body;
};

class TelemetryLog {
 public:
  // Builds the entry in place (no LogBody temporary: GCC 12 at -O3 misreports a variant's move of
  // shared_ptr/string alternatives as maybe-uninitialized).
  template <class Entry>
  void add(double t_s, Entry&& entry) {
    LogEntry& e = entries_.emplace_back();
    e.t_s = t_s;
    e.body.emplace<std::decay_t<Entry>>(std::forward<Entry>(entry));
  }
  [[nodiscard]] std::vector<LogEntry> drain() { return std::exchange(entries_, {}); }

 private:
  std::vector<LogEntry> entries_;
};

}  // namespace mer::platform
