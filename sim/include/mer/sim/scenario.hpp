// scenario.hpp — one sol, as a scenario file (SPEC.md "Scenario files") describes it.
//
// Loading is strict: unknown keys, wrong types, out-of-range values, NaN/inf, unknown commands,
// modes, fault kinds or motor names, YAML syntax errors, empty or binary files are a
// ScenarioError (an InputError: a kind to match on, the file, the 1-based line, the key path and
// the problem). The reading is the generic strict YAML reader (sim/src/yaml/strict_yaml.hpp); this
// header and scenario.cpp are the schema. Nothing is ever clamped or
// defaulted silently: a value that is absent takes the documented default below; a value that is
// present must be valid.
//
// Units in the structs are SI and radians (the file speaks degrees where SPEC.md says `_deg`);
// times of day are milliseconds since local midnight.
//
//   auto s = mer::sim::load_scenario("scenarios/vl1.yaml");
//   if (!s) { std::cerr << s.error().text() << "\n"; return 2; }
//   if (s.error().kind == mer::sim::InputErrorKind::unknown_key) ...
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <tl/expected.hpp>

#include "mer/kernel/faults.hpp"
#include "mer/kernel/types.hpp"
#include "mer/sim/input_error.hpp"
#include "mer/sim/terrain.hpp"
#include "mer/sim/types.hpp"

namespace mer::sim {

// ---- commands -------------------------------------------------------------------------------

struct ArcCommand {
  double length_m = 0.0;        // signed; negative backs up
  double curvature_per_m = 0.0; // from radius_m (1/r) or curvature_per_m; 0 = straight
                                // (neither key = straight). A radius tighter than the
                                // kernel's min_turn_radius_m (|r| < 1 m) loads: limits are
                                // parameters, so the kernel vetoes it at run time (envelope).
  kernel::DrivingMode mode = kernel::DrivingMode::directed;  // directed visodom guarded guarded_visodom
};
struct TurnInPlaceCommand {
  bool absolute = false;  // heading_deg (absolute, site frame) or by_deg (relative)
  double angle_rad = 0.0;
};
struct SteerCommand {
  std::array<double, 4> angles_rad{};  // lf, lr, rf, rr
};
struct GoToWaypointCommand {
  double x_m = 0.0;
  double y_m = 0.0;
  double tolerance_m = 0.5;
  kernel::DrivingMode mode = kernel::DrivingMode::blind_goto;  // blind_goto visodom_goto autonav autonav_visodom
};
struct TurnToRockCommand {
  double wedge_min_rad = 0.0;
  double wedge_max_rad = 0.0;
};
struct StopDrivingCommand {};
struct CalSteeringCommand {};
struct KeepoutCommand {
  bool clear = false;                   // `clear: true`
  std::vector<kernel::Keepout> add;     // `add: [{x, y, radius_m}]`
};
struct ClearMotionErrorCommand {};
struct SetParamCommand {
  std::string name;  // checked against the parameter registry at load time
  double value = 0.0;
};
struct WaitCommand {
  double duration_s = 0.0;
};

using CommandSpec =
    std::variant<ArcCommand, TurnInPlaceCommand, SteerCommand, GoToWaypointCommand,
                 TurnToRockCommand, StopDrivingCommand, CalSteeringCommand, KeepoutCommand,
                 ClearMotionErrorCommand, SetParamCommand, WaitCommand>;

static_assert(std::variant_size_v<CommandSpec> == kCommandKindCount,
              "CommandSpec's alternatives are CommandKind's values, in order");

struct SequencedCommand {
  CommandSpec body;
  std::optional<double> timeout_s;  // > 0 when present
  int line = 0;               // where it is in the file

  [[nodiscard]] CommandKind kind() const noexcept { return static_cast<CommandKind>(body.index()); }
};

struct RealtimeCommand {
  double at_s = 0.0;          // seconds after the sol's start
  SequencedCommand command;   // only STOP_DRIVING, KEEPOUT, CLEAR_MOTION_ERROR, SET_PARAM
};

// ---- faults ---------------------------------------------------------------------------------

// FaultKind, kMotorNames: types.hpp. The names a fault's `target` may take (the loader checks them
// per kind):
//   motor_stall, motor_overheat, encoder_loss: any motor; pot_bad: a steering motor only;
//   camera_fail, image_corrupt: a camera; message_loss, message_delay: a route "FROM->TO";
//   every other kind takes no target. Absent = the kind's default (fault_injector.hpp).
inline constexpr std::array<std::string_view, 3> kCameraNames = {"navcam", "front_hazcam",
                                                                 "rear_hazcam"};
// Message routes are "FROM->TO", each end an object of the flight software's message bus as
// platform::name(ObjectId) spells it (HW MOT IMU DRIVE KRN SAPP ARB ACM CMD MOBM IMG NAV), e.g.
// "DRIVE->KRN" (DRIVE's step completions) or "NAV->MOBM" (NAV's path proposals).

struct FaultSpec {
  FaultKind kind = FaultKind::motor_stall;
  std::optional<double> at_s;           // exactly one of at_s / at_step
  std::optional<std::uint32_t> at_step; // the Nth drive primitive of the sol (1-based)
  std::string target;                   // motor name (wheel_lf ... steer_rr), camera, or route;
                                        // empty = the kind's default (see sim/README.md)
  std::optional<double> duration_s;     // absent = until the end of the sol
  std::optional<double> magnitude;      // kind-specific (imu_bias: deg/s; imu_spike: deg; ...)
  int line = 0;
};

// ---- a campaign's random fault schedules (the optional top-level `campaign:` block) ---------
//
// Read only by `rover campaign` and by `rover drive --campaign-faults` (the replay of one of its
// runs); a plain `rover drive` ignores it. The draw is mer::sim::draw_fault_schedule
// (campaign/plan.hpp), seeded from the run's seed:
//
//   campaign:
//     faults:
//       rate_per_hour: 6        # Poisson rate of fault onsets inside the window
//       window_s: [0, 1200]     # onsets uniform in [from, to] seconds after the sol's start
//       max_count: 4            # at most this many a run (default 8)
//       kinds:                  # each onset picks one entry uniformly
//         - {kind: motor_stall, targets: [wheel_lf, wheel_rr], duration_s: [5, 60]}
//         - {kind: imu_spike, magnitude: [35, 60]}
struct CampaignFaultKind {
  FaultKind kind = FaultKind::motor_stall;
  std::vector<std::string> targets;                  // one drawn uniformly; empty = the default
  std::optional<std::array<double, 2>> duration_s;   // uniform in [lo, hi]; absent = to the end
  std::optional<std::array<double, 2>> magnitude;    // uniform in [lo, hi] (kinds with a magnitude)
  int line = 0;
};

struct CampaignFaults {
  double rate_per_hour = 0.0;           // >= 0
  std::array<double, 2> window_s{};     // 0 <= from <= to <= kMaxTime_s
  std::uint32_t max_count = 8;          // 1 .. kMaxFaults
  std::vector<CampaignFaultKind> kinds; // at least one
  int line = 0;
};

struct CampaignSpec {
  std::optional<CampaignFaults> faults;
  int line = 0;  // where `campaign:` is in the file
};

// ---- the scenario ---------------------------------------------------------------------------

struct RoverStart {
  double x_m = 0.0;
  double y_m = 0.0;
  double heading_rad = 0.0;
  int line = 0;  // where `rover:` is in the file (0: absent, the default start)
};

struct SolSpec {
  kernel::SolTimeMs start_ms = 11U * 3'600'000U;        // "11:00"
  std::optional<kernel::SolTimeMs> tod_limit_ms;        // "15:30"; absent = no TOD limit
};

struct ParamOverride {
  std::string name;
  double value = 0.0;
  int line = 0;
};

// ---- what a scenario test expects (the optional top-level `expect:` block) -----------------
//
// The loader only checks the block's shape and names; the runner compares it with the run.
// Every field is optional: absent = not checked.
struct FinalWithin {
  double x_m = 0.0;       // the true final position must lie within radius_m of (x_m, y_m)
  double y_m = 0.0;
  double radius_m = 0.0;  // > 0
};

struct Expectation {
  // One per sequence command, in order (the loader checks the count): success | goal_error |
  // motion_error | vetoed | not_run, spelled as in report.json.
  std::optional<std::vector<CommandOutcome>> outcomes;
  // Table 1 types ("TILT", "MOT", ...) expected in report.json's kernel.faults, in that order
  // (the whole list: an empty list means "no fault at all").
  std::optional<std::vector<kernel::FaultType>> faults;
  std::optional<FinalWithin> final_within_m;
  std::optional<std::uint64_t> hazard_contacts_max;  // safety.hazard_contacts <= this
  std::optional<std::uint64_t> keepout_entries_max;  // safety.keepout_entries <= this
  int line = 0;  // where `expect:` is in the file (0: absent)

  [[nodiscard]] bool empty() const noexcept {
    return !outcomes && !faults && !final_within_m && !hazard_contacts_max &&
           !keepout_entries_max;
  }
};

struct Scenario {
  std::string file;           // the path it was loaded from ("<built-in>" for the default)
  std::string name;
  std::uint64_t seed = 0;
  ProfileName profile = ProfileName::spirit;
  std::vector<ParamOverride> params;   // checked against the registry's ranges at load time
  TerrainSpec terrain;                 // size_m -> size, origin so the field is centred on
                                       // the rover's start in y and starts 5 m behind it in x
                                       // unless `origin: [x, y]` is given. resolution_m keeps
                                       // its default: the runner sets it from the
                                       // sim.heightfield_m parameter (the file cannot).
  RoverStart rover;
  SolSpec sol;
  std::vector<SequencedCommand> sequence;
  std::vector<RealtimeCommand> realtime;
  std::vector<FaultSpec> faults;
  Expectation expect;                  // `expect:`; empty() when absent
  std::optional<CampaignSpec> campaign;  // `campaign:`; only campaigns read it
};

// What is wrong with a scenario file: kind, file, line, key path, message (input_error.hpp).
using ScenarioError = InputError;

// Reads and validates a file. Errors (InputErrorKind): unreadable, too large, not text (a NUL
// byte, a control character or invalid UTF-8), empty, YAML syntax (with yaml-cpp's line), several
// documents, and the schema's: unknown / duplicate / missing key, empty value, wrong type,
// non-finite, out of range, unknown name, not allowed here, conflicting keys, inconsistent values.
[[nodiscard]] tl::expected<Scenario, ScenarioError> load_scenario(const std::string& path);
// The same from text; `file` is used in messages.
[[nodiscard]] tl::expected<Scenario, ScenarioError> parse_scenario(std::string_view text,
                                                                   const std::string& file);

// The built-in default (`rover drive` with no SCENARIO): scenarios/default.yaml, embedded in the
// binary at build time (a CMake-generated source), parsed by the same loader under the name
// kDefaultScenarioFile. A 100 m drive across VL-I-like terrain (k = 0.07), 130 x 40 m field,
// GO_TO_WAYPOINT to (100, 0).
inline constexpr std::string_view kDefaultScenarioFile = "<built-in default>";
[[nodiscard]] std::string_view default_scenario_yaml() noexcept;
[[nodiscard]] tl::expected<Scenario, ScenarioError> default_scenario();

// The ground's keep-out zones and when each is in force (the FCL oracle's only source of zones;
// ground_truth.hpp). Facts of the scenario alone, never of the flight software:
//   - a sequence KEEPOUT `add` is in force from the start of the sol (t = 0): the whole sequence
//     is uplinked then, before any of it runs, so its zones are the ground's intent from then on;
//   - a real-time KEEPOUT `add` is in force from its `at_s`;
//   - a real-time `clear: true` at `at_s` lifts the real-time zones added before it (earlier
//     `at_s`, or the same `at_s` earlier in the list);
//   - a sequence `clear: true` lifts nothing, and a real-time clear lifts no sequence zone: when
//     the sequence reaches a command depends on how the drive goes, which only the flight software
//     knows. The oracle keeps those zones in force to the end of the sol (conservative: it may
//     count an entry the ground meant to allow, it never misses one the ground forbade).
// Zones equal in (x, y, radius) to one already in force at the same time are merged (one zone,
// the earliest start). Order: sequence zones in sequence order, then real-time ones by at_s.
[[nodiscard]] std::vector<KeepoutInForce> ground_keepouts(const Scenario& scenario);

}  // namespace mer::sim
