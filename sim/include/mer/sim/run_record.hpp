// run_record.hpp — everything one simulated sol produced, in the form the outputs are written
// from (report.json, telemetry.csv, map.png, report.html; SPEC.md "Outputs"). The run recorder
// (run_recorder.hpp) fills it from the flight software's telemetry log and the ground truth;
// outputs.hpp writes it. Plain data, no behaviour.
//
// Closed sets are typed (types.hpp and the kernel's enums): outcomes, faults, vetoes, primitive
// kinds, kernel modes, ground-truth parts. Their spellings live in one name() each, used only by
// the writers; nothing here holds a string that a program has to compare.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mer/kernel/faults.hpp"
#include "mer/kernel/state.hpp"
#include "mer/kernel/types.hpp"
#include "mer/platform/hardware.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/types.hpp"

namespace mer::sim {

// A pose in the site frame: right-handed, z up, heading counter-clockwise from +x.
struct Pose6 {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double heading_rad = 0.0;
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
};

struct CommandRecord {
  int index = 0;                       // 0-based position in the sequence (realtime: after them)
  CommandKind cmd = CommandKind::arc;
  CommandOutcome outcome = CommandOutcome::not_run;
  std::optional<kernel::FaultType> fault;   // the Table 1 type, when the outcome is an error
  std::optional<kernel::VetoReason> veto;   // the kernel's reason, when vetoed
  double start_s = 0.0;                // seconds after the sol's start; not_run: 0
  double end_s = 0.0;
  bool realtime = false;
  std::optional<platform::ParamErrorKind> param_error;  // SET_PARAM refused by CMD (vetoed): why
  std::uint32_t completions = 0;       // completion reports CMD sent for it (one per uplink: a
                                       // KEEPOUT add of n zones is n uplinks); the run monitors
                                       // count them (not in report.json)
};

struct FaultRecord {
  double t_s = 0.0;
  kernel::FaultType type = kernel::FaultType::TILT;
  kernel::FaultClass cls = kernel::FaultClass::motion;
};

// One drive primitive the flight software asked for (admitted or vetoed).
struct StepRecord {
  int index = 0;          // 1-based: the Nth drive primitive of the sol
  double t_s = 0.0;       // when it was proposed
  int command_index = 0;
  kernel::PrimitiveKind kind = kernel::PrimitiveKind::arc;
  double curvature_per_m = 0.0;
  double length_m = 0.0;
  double turn_deg = 0.0;
  bool admitted = false;
  std::optional<kernel::VetoReason> veto;  // the reason when vetoed
  double end_s = 0.0;     // admitted: when the primitive ended
  double true_distance_m = 0.0;  // admitted: distance the rover's centre actually moved
  double odometry_distance_m = 0.0;
  double max_tilt_deg = 0.0;
  bool autonav = false;   // chosen by path selection on a goodness map (DriveRecord::autonav_steps)
};

// One 8 Hz cycle.
struct TelemetryRow {
  double t_s = 0.0;
  Pose6 true_pose;
  kernel::Pose2 est_pose;
  double tilt_deg = 0.0;
  double north_tilt_deg = 0.0;  // true northerly tilt (math::northerly_tilt_rad; run monitors only)
  double rocker_deg = 0.0;
  double bogie_left_deg = 0.0;
  double bogie_right_deg = 0.0;
  std::array<double, 4> steer_deg{};  // true corner steering angles, lf lr rf rr (run monitors only)
  std::array<double, kernel::kMotorCount> current_a{};
  kernel::ModeId kernel_mode = kernel::ModeId::idle;
  std::optional<kernel::PrimitiveKind> primitive;  // the primitive in motion, if any
  std::uint16_t motors_powered = 0;  // bit i: motor i (kernel::Motor order) enabled in the actuator
                                     // frame the flight software emitted this cycle (the run
                                     // monitors read it; not in telemetry.csv)
};

// A stereo pair the flight software asked the camera hardware for, as the device saw the request
// (IMG's acquisitions; the run monitors read them; not in report.json).
struct ImageRequestRecord {
  double t_s = 0.0;
  platform::CameraId camera = platform::CameraId::navcam;
};

// A ground-truth contact event (FCL): which part, against what, where.
struct HazardEvent {
  double t_s = 0.0;
  TruthPart part = TruthPart::body;
  ObstacleKind what = ObstacleKind::terrain;
  double x_m = 0.0;
  double y_m = 0.0;
};

struct SafetyRecord {
  std::uint32_t hazard_contacts = 0;   // distinct contact episodes (rising edges) per part
  std::uint32_t keepout_entries = 0;   // rising edges of "the rover footprint overlaps a keep-out"
  double max_tilt_deg = 0.0;
  double min_clearance_m = 0.0;        // smallest body-to-(terrain|rock) distance seen
  std::vector<HazardEvent> events;
};

struct DriveRecord {
  double odometry_distance_m = 0.0;
  double true_distance_m = 0.0;
  std::uint32_t steps = 0;          // admitted drive primitives
  std::uint32_t autonav_steps = 0;  // admitted primitives chosen by path selection with terrain assessment
  Pose6 final_pose_true;
  Pose6 final_pose_estimated;
  double position_error_m = 0.0;    // horizontal distance true - estimated
};

struct KernelRecord {
  std::uint32_t admitted = 0;
  std::map<kernel::VetoReason, std::uint32_t> vetoed;  // count by reason (writers: by name)
  std::vector<FaultRecord> faults;
};

struct VisodomRecord {
  std::uint32_t updates = 0;
  std::uint32_t failures = 0;
  double max_slip = 0.0;
};

// What terrain assessment did (report.json `nav`; autonomy::NavStats): zero in blind sols.
struct NavRecord {
  std::vector<kernel::DrivingMode> modes;  // the sequence's drive commands' modes, in order, once each
  std::uint64_t pairs_processed = 0;       // stereo pairs run through the pipeline
  double mean_points_per_pair = 0.0;       // valid XYZ points per processed pair
  std::uint64_t assessments = 0;           // GESTALT updates
  std::uint64_t skipped_assessments = 0;   // steps planned on the existing map (Extended Mission)
  std::uint64_t terrain_steps = 0;         // plans made on a goodness map
  std::uint64_t no_path_steps = 0;         // terrain-assessment plans that found no path
  std::uint64_t limit_cycle_turns = 0;     // turns in place the limit-cycle check forced
  std::uint64_t guarded_checks = 0;        // guarded directed steps imaged and assessed
  std::uint64_t stereo_failures = 0;
};

struct TimingRecord {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;
  double physics_wall_s = 0.0;      // where the time went
  double ground_truth_wall_s = 0.0;
  double flight_software_wall_s = 0.0;  // without the cameras' rendering
  std::uint64_t physics_steps = 0;
  double render_wall_s = 0.0;           // the simulated cameras' ray casting
  double stereo_wall_s = 0.0;           // the navigator's stages (inside flight_software_wall_s)
  double gestalt_wall_s = 0.0;
  double path_selection_wall_s = 0.0;   // snapshot, obstacle votes, select_path, the skip test
};

struct TerrainRecord {
  double area_m2 = 0.0;
  std::size_t rocks_total = 0;
  std::array<std::size_t, 5> rocks_by_min_diameter{};  // keys kReportMinDiameterKeys
};

// An optional goodness map to draw (autonomy's last map; absent in blind modes).
struct MapLayer {
  double origin_x_m = 0.0;   // world position of cell (0, 0)'s lower-left corner
  double origin_y_m = 0.0;
  double cell_m = 0.2;
  int cols = 0;
  int rows = 0;
  std::vector<std::uint8_t> goodness;  // row-major, 0 obstacle .. 255 safe
  std::vector<std::uint8_t> known;     // 1 known, 0 unknown
};

// A stereo pair kept by `rover drive --save-images`: its files under DIR/images/.
struct ImageRecord {
  double t_s = 0.0;      // exposure
  std::string camera;    // navcam, front_hazcam, rear_hazcam
  int step = 0;          // the step proposed after this pair (StepRecord::index); 0: none
  std::string left_png, right_png, left_model, right_model;  // file names inside images/
};

struct RunRecord {
  std::string scenario;      // scenario name
  std::string scenario_file;
  std::uint64_t seed = 0;
  ProfileName profile = ProfileName::spirit;
  std::string version;
  std::vector<CommandRecord> commands;
  DriveRecord drive;
  KernelRecord kernel;
  SafetyRecord safety;
  VisodomRecord visodom;
  NavRecord nav;
  TimingRecord timing;
  TerrainRecord terrain;
  std::vector<StepRecord> steps;
  std::vector<TelemetryRow> telemetry;
  std::vector<kernel::Keepout> keepouts;  // every ground zone in force at some time of the sol
  std::optional<MapLayer> map;
  std::vector<std::string> messages;      // notable events in time order ("t=12.3 s: TILT ...")
  std::vector<ImageRecord> images;        // --save-images only (not in report.json)
  std::vector<ImageRequestRecord> image_requests;  // every pair requested of the cameras (monitors)
};

}  // namespace mer::sim
