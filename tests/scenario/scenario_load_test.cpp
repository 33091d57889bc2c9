// scenario_load_test.cpp — the strict scenario loader (sim/include/mer/sim/scenario.hpp):
// every file in scenarios/ and the built-in default load with the values they spell; and one
// test per class of malformed input, asserting the exact 1-based line and the key phrase of the
// message (and the key path, where there is one).
#include "mer/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <variant>
#include <vector>

namespace {

using mer::sim::FaultKind;
using mer::sim::parse_scenario;
using mer::sim::Scenario;
using mer::sim::ScenarioError;

constexpr double kPi = 3.14159265358979323846;

// A valid scenario whose lines are numbered; tests replace or append lines.
//   1 name, 2 seed, 3 terrain, 4 size_m, 5 rover, 6 sol, 7 sequence, 8 first command
const std::string kHead =
    "name: t\n"                                   // 1
    "seed: 3\n"                                   // 2
    "terrain:\n"                                  // 3
    "  size_m: [20, 10]\n"                        // 4
    "rover: {x: 1, y: 2, heading_deg: 90}\n"      // 5
    "sol: {start: \"11:00\", tod_limit: \"12:30:15\"}\n"  // 6
    "sequence:\n";                                // 7

ScenarioError error_of(const std::string& text) {
  const auto s = parse_scenario(text, "t.yaml");
  EXPECT_FALSE(s.has_value()) << "loaded but should not:\n" << text;
  if (s.has_value()) return {};
  return s.error();
}

Scenario load_ok(const std::string& text) {
  const auto s = parse_scenario(text, "t.yaml");
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().text()) << "\n" << text;
  return s.has_value() ? *s : Scenario{};
}

// Asserts the line and that the message contains every phrase.
void expect_error(const std::string& text, int line, std::initializer_list<std::string> phrases) {
  const ScenarioError e = error_of(text);
  EXPECT_EQ(e.file, "t.yaml");
  EXPECT_EQ(e.line, line) << e.text();
  for (const std::string& p : phrases) {
    EXPECT_NE(e.message.find(p), std::string::npos) << "missing '" << p << "' in: " << e.text();
  }
  EXPECT_EQ(e.text().find('\n'), std::string::npos) << "message must be one line: " << e.text();
}

// ---- the library and the default -----------------------------------------------------------

TEST(ScenarioLibrary, EveryFileInScenariosLoadsWithAnExpectation) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(MER_SCENARIOS_DIR)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  // 6 top-level scenarios + one per SPEC.md fault kind.
  EXPECT_GE(files.size(), 6U + mer::sim::kFaultKindCount);
  for (const auto& path : files) {
    const auto s = mer::sim::load_scenario(path.string());
    ASSERT_TRUE(s.has_value()) << s.error().text();
    EXPECT_EQ(s->file, path.string());
    EXPECT_FALSE(s->name.empty());
    EXPECT_FALSE(s->sequence.empty()) << path;
    EXPECT_FALSE(s->expect.empty()) << path << " has no expect: block";
    if (s->expect.outcomes) {
      EXPECT_EQ(s->expect.outcomes->size(), s->sequence.size()) << path;
    }
  }
}

TEST(ScenarioLibrary, EachFaultKindHasItsOwnFileThatInjectsThatKind) {
  const std::filesystem::path dir = std::filesystem::path(MER_SCENARIOS_DIR) / "faults";
  for (std::size_t k = 0; k < mer::sim::kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    const std::filesystem::path file = dir / (std::string(mer::sim::name(kind)) + ".yaml");
    const auto s = mer::sim::load_scenario(file.string());
    ASSERT_TRUE(s.has_value()) << file << ": " << (s ? "" : s.error().text());
    ASSERT_EQ(s->faults.size(), 1U) << file;
    EXPECT_EQ(s->faults[0].kind, kind) << file;
    ASSERT_TRUE(s->expect.faults.has_value()) << file;
  }
}

TEST(ScenarioLibrary, FlatArcsSpellsTheFourPrimitives) {
  const auto s = mer::sim::load_scenario(std::string(MER_SCENARIOS_DIR) + "/flat-arcs.yaml");
  ASSERT_TRUE(s.has_value()) << s.error().text();
  ASSERT_EQ(s->sequence.size(), 4U);
  const auto& a0 = std::get<mer::sim::ArcCommand>(s->sequence[0].body);
  EXPECT_EQ(a0.length_m, 2.0);
  EXPECT_EQ(a0.curvature_per_m, 0.0);
  const auto& a1 = std::get<mer::sim::ArcCommand>(s->sequence[1].body);
  EXPECT_EQ(a1.curvature_per_m, 0.5);
  const auto& t = std::get<mer::sim::TurnInPlaceCommand>(s->sequence[2].body);
  EXPECT_FALSE(t.absolute);
  EXPECT_NEAR(t.angle_rad, kPi / 2.0, 1e-15);
  EXPECT_EQ(std::get<mer::sim::ArcCommand>(s->sequence[3].body).length_m, -1.0);
  ASSERT_TRUE(s->expect.final_within_m.has_value());
  EXPECT_EQ(s->expect.final_within_m->x_m, 3.438);
  EXPECT_EQ(*s->expect.hazard_contacts_max, 0U);
}

TEST(DefaultScenario, LoadsWithTheDocumentedValues) {
  const auto s = parse_scenario(mer::sim::default_scenario_yaml(), "<built-in>");
  ASSERT_TRUE(s.has_value()) << s.error().text();
  EXPECT_EQ(s->file, "<built-in>");
  EXPECT_EQ(s->name, "vl1-blind-100m");
  EXPECT_EQ(s->profile, mer::sim::ProfileName::spirit);
  EXPECT_EQ(s->terrain.size_x_m, 130.0);
  EXPECT_EQ(s->terrain.size_y_m, 40.0);
  EXPECT_EQ(s->terrain.origin_x_m, -5.0);   // 5 m behind the rover
  EXPECT_EQ(s->terrain.origin_y_m, -20.0);  // centred on it in y
  EXPECT_EQ(s->terrain.resolution_m, mer::sim::TerrainSpec{}.resolution_m);  // the runner's
  EXPECT_EQ(s->terrain.rocks.k, 0.07);
  EXPECT_NEAR(s->terrain.rocks.q_per_m, 1.79 + 0.152 / 0.07, 1e-12);
  EXPECT_EQ(s->rover.x_m, 0.0);
  EXPECT_EQ(s->rover.heading_rad, 0.0);
  EXPECT_EQ(s->sol.start_ms, 11U * 3'600'000U);
  ASSERT_TRUE(s->sol.tod_limit_ms.has_value());
  EXPECT_EQ(*s->sol.tod_limit_ms, 15U * 3'600'000U + 30U * 60'000U);
  ASSERT_EQ(s->sequence.size(), 1U);
  EXPECT_EQ(s->sequence[0].cmd, "GO_TO_WAYPOINT");
  const auto& g = std::get<mer::sim::GoToWaypointCommand>(s->sequence[0].body);
  EXPECT_EQ(g.x_m, 100.0);
  EXPECT_EQ(g.y_m, 0.0);
  EXPECT_EQ(g.tolerance_m, 1.0);
  EXPECT_EQ(g.mode, mer::kernel::DrivingMode::blind_goto);
  EXPECT_EQ(*s->sequence[0].timeout_s, 20000.0);
  EXPECT_TRUE(s->faults.empty());
  EXPECT_TRUE(s->expect.empty());
}

TEST(ScenarioValues, DefaultsAndConversions) {
  const Scenario s = load_ok(kHead +
                             "  - {cmd: ARC, length_m: 1.5, radius_m: -4}\n"        // 8
                             "  - {cmd: GO_TO_WAYPOINT, x: 3, y: 4}\n"               // 9
                             "  - {cmd: TURN_IN_PLACE, heading_deg: -45}\n"          // 10
                             "  - {cmd: STEER, angles_deg: [10, -10, 20, -20]}\n"    // 11
                             "  - {cmd: TURN_TO_A_ROCK, wedge_deg: [-30, 30]}\n"     // 12
                             "  - {cmd: KEEPOUT, clear: true}\n"                     // 13
                             "  - {cmd: SET_PARAM, name: tilt_limit_deg, value: 20}\n"  // 14
                             "  - {cmd: WAIT, duration_s: 2.5, timeout_s: 10}\n"     // 15
                             "realtime: [{at_s: 5, cmd: STOP_DRIVING}]\n"            // 16
                             "faults:\n"                                             // 17
                             "  - {at_step: 2, kind: pot_bad, target: steer_rr, duration_s: 4}\n");
  EXPECT_EQ(s.seed, 3U);
  EXPECT_EQ(s.terrain.origin_x_m, 1.0 - 5.0);
  EXPECT_EQ(s.terrain.origin_y_m, 2.0 - 5.0);
  EXPECT_NEAR(s.rover.heading_rad, kPi / 2.0, 1e-15);
  EXPECT_EQ(s.sol.start_ms, 39'600'000U);
  EXPECT_EQ(*s.sol.tod_limit_ms, (12U * 3600U + 30U * 60U + 15U) * 1000U);
  ASSERT_EQ(s.sequence.size(), 8U);
  EXPECT_EQ(s.sequence[0].line, 8);
  EXPECT_EQ(std::get<mer::sim::ArcCommand>(s.sequence[0].body).curvature_per_m, -0.25);
  EXPECT_EQ(std::get<mer::sim::ArcCommand>(s.sequence[0].body).mode,
            mer::kernel::DrivingMode::directed);
  EXPECT_FALSE(s.sequence[0].timeout_s.has_value());
  const auto& g = std::get<mer::sim::GoToWaypointCommand>(s.sequence[1].body);
  EXPECT_EQ(g.tolerance_m, 0.5);
  EXPECT_EQ(g.mode, mer::kernel::DrivingMode::blind_goto);
  const auto& t = std::get<mer::sim::TurnInPlaceCommand>(s.sequence[2].body);
  EXPECT_TRUE(t.absolute);
  EXPECT_NEAR(t.angle_rad, -kPi / 4.0, 1e-15);
  EXPECT_NEAR(std::get<mer::sim::SteerCommand>(s.sequence[3].body).angles_rad[3], -kPi / 9.0, 1e-15);
  EXPECT_NEAR(std::get<mer::sim::TurnToRockCommand>(s.sequence[4].body).wedge_max_rad, kPi / 6.0,
              1e-15);
  EXPECT_TRUE(std::get<mer::sim::KeepoutCommand>(s.sequence[5].body).clear);
  EXPECT_EQ(std::get<mer::sim::SetParamCommand>(s.sequence[6].body).value, 20.0);
  EXPECT_EQ(*s.sequence[7].timeout_s, 10.0);
  ASSERT_EQ(s.realtime.size(), 1U);
  EXPECT_EQ(s.realtime[0].at_s, 5.0);
  EXPECT_EQ(s.realtime[0].command.cmd, "STOP_DRIVING");
  ASSERT_EQ(s.faults.size(), 1U);
  EXPECT_EQ(s.faults[0].kind, FaultKind::pot_bad);
  EXPECT_EQ(*s.faults[0].at_step, 2U);
  EXPECT_FALSE(s.faults[0].at_s.has_value());
  EXPECT_EQ(s.faults[0].target, "steer_rr");
  EXPECT_EQ(*s.faults[0].duration_s, 4.0);
  EXPECT_EQ(s.faults[0].line, 18);
}

TEST(ScenarioValues, ARadiusUnderOneMetreLoadsTheKernelVetoesItAtRunTime) {
  const Scenario s = load_ok(kHead + "  - {cmd: ARC, length_m: 1, radius_m: 0.5}\n");
  EXPECT_EQ(std::get<mer::sim::ArcCommand>(s.sequence[0].body).curvature_per_m, 2.0);
}

TEST(ScenarioValues, ExplicitOriginAndTerrainLists) {
  const Scenario s = load_ok(
      "name: t\n"
      "terrain:\n"
      "  size_m: [10, 10]\n"
      "  origin: [-2, -3]\n"
      "  slope_deg: 5\n"
      "  slope_direction_deg: 90\n"
      "  rocks: {k: 0.1}\n"
      "  rock_list: [{x: 1, y: 1, diameter_m: 0.3, height_m: 0.15, shape: block}]\n"
      "  hills: [{x: 2, y: 2, radius_m: 3, height_m: -0.5}]\n"
      "  soils: [{x: 0, y: 0, radius_m: 1, slip: 1}]\n"
      "sequence: [{cmd: CAL_STEERING}]\n");
  EXPECT_EQ(s.terrain.origin_x_m, -2.0);
  EXPECT_EQ(s.terrain.origin_y_m, -3.0);
  EXPECT_EQ(s.terrain.slope_deg, 5.0);
  EXPECT_EQ(s.terrain.slope_direction_deg, 90.0);
  EXPECT_EQ(s.terrain.rocks.k, 0.1);
  ASSERT_EQ(s.terrain.rock_list.size(), 1U);
  EXPECT_EQ(s.terrain.rock_list[0].shape, mer::sim::RockShape::block);
  EXPECT_FALSE(s.terrain.rock_list[0].generated);
  EXPECT_EQ(s.terrain.hills.at(0).height_m, -0.5);
  EXPECT_EQ(s.terrain.soils.at(0).slip, 1.0);
  EXPECT_FALSE(s.sol.tod_limit_ms.has_value());  // absent = no TOD limit
  EXPECT_EQ(s.sol.start_ms, 11U * 3'600'000U);
  EXPECT_EQ(s.seed, 0U);
}

TEST(ScenarioValues, ParamsAreCheckedForTheProfile) {
  // Table 3: max_image_step_m up to 1.5 m for Spirit, 2 m for Opportunity.
  const std::string tail =
      "terrain: {size_m: [10, 10]}\n"
      "params: {max_image_step_m: 1.8}\n"
      "sequence: [{cmd: CAL_STEERING}]\n";
  const Scenario s = load_ok("name: t\nprofile: opportunity\n" + tail);
  ASSERT_EQ(s.params.size(), 1U);
  EXPECT_EQ(s.params[0].name, "max_image_step_m");
  EXPECT_EQ(s.params[0].value, 1.8);
  EXPECT_EQ(s.params[0].line, 4);
  expect_error("name: t\nprofile: spirit\n" + tail, 4, {"params.max_image_step_m", "1.8"});
}

TEST(ScenarioValues, ExpectBlock) {
  const Scenario s = load_ok(kHead +
                             "  - {cmd: ARC, length_m: 1}\n"
                             "expect:\n"
                             "  outcomes: [motion_error]\n"
                             "  faults: [TILT]\n"
                             "  final_within_m: {x: 1, y: 2, radius_m: 0.5}\n"
                             "  hazard_contacts_max: 0\n"
                             "  keepout_entries_max: 3\n");
  EXPECT_EQ(s.expect.line, 9);
  EXPECT_EQ(*s.expect.outcomes, std::vector<std::string>{"motion_error"});
  EXPECT_EQ(*s.expect.faults, std::vector<std::string>{"TILT"});
  EXPECT_EQ(s.expect.final_within_m->radius_m, 0.5);
  EXPECT_EQ(*s.expect.hazard_contacts_max, 0U);
  EXPECT_EQ(*s.expect.keepout_entries_max, 3U);
}

// ---- one test per malformed-input class ----------------------------------------------------

TEST(ScenarioErrors, UnknownKeyNamesItAndTheAllowedOnes) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\nrocks: []\n", 9,
               {"rocks: unknown key", "allowed: name, seed, profile"});
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\n  - {cmd: ARC, length_m: 1, radius: 2}\n", 9,
               {"sequence[1].radius: unknown key for ARC", "radius_m", "curvature_per_m"});
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  hills: [{x: 0, y: 0, r: 1, height_m: 1}]\n"
               "sequence: [{cmd: WAIT, duration_s: 1}]\n",
               4, {"terrain.hills[0].r: unknown key", "allowed: x, y, radius_m, height_m"});
}

TEST(ScenarioErrors, WrongTypes) {
  expect_error(kHead + "  - {cmd: ARC, length_m: \"2\"}\n", 8,
               {"sequence[0].length_m", "expected a number", "quoted string '2'"});
  expect_error(kHead + "  - {cmd: ARC, length_m: two}\n", 8, {"expected a number", "'two'"});
  expect_error("name: t\nterrain: {size_m: [10, 10]}\nsequence:\n  cmd: ARC\n", 4,
               {"sequence: expected a list, got a mapping"});
  expect_error("name: t\nterrain: {size_m: 10}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               {"terrain.size_m", "list of 2 numbers"});
  expect_error("name: [a]\nterrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n", 1,
               {"name: expected a string, got a list"});
  expect_error(kHead + "  - {cmd: KEEPOUT, clear: yes}\n", 8, {"sequence[0].clear", "true or false"});
  expect_error(kHead + "  - {cmd: ARC,\n     length_m: 1,\n     mode: [directed]}\n", 10,
               {"sequence[0].mode: expected a string"});
}

TEST(ScenarioErrors, MissingRequiredKeys) {
  expect_error("terrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n", 1,
               {"missing required key 'name'"});
  expect_error("name: t\nsequence: [{cmd: CAL_STEERING}]\n", 1, {"missing required key 'terrain'"});
  expect_error("name: t\nterrain: {size_m: [10, 10]}\n", 1, {"missing required key 'sequence'"});
  expect_error(kHead + "  - {length_m: 1}\n", 8, {"sequence[0]: missing required key 'cmd'"});
  expect_error(kHead + "  - {cmd: GO_TO_WAYPOINT, x: 1}\n", 8, {"missing required key 'y'"});
  expect_error("name: t\nterrain: {size_m: [10, 10]}\nsequence: []\n", 3,
               {"sequence: must hold at least one command"});
  expect_error(kHead + "  - cmd: ARC\n    length_m:\n", 9, {"sequence[0].length_m: has no value"});
}

TEST(ScenarioErrors, OutOfRange) {
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  hills:\n    - {x: 0, y: 0, radius_m: -2, height_m: 1}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               5, {"terrain.hills[0].radius_m: must be > 0, got -2"});
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  soils: [{x: 0, y: 0, radius_m: 1, slip: 1.5}]\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               4, {"terrain.soils[0].slip: must be in [0, 1], got 1.5"});
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  rocks: {model: golombek-rapp, k: 0.6}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               4, {"terrain.rocks.k: must be in [0, 0.5], got 0.6"});
  expect_error(kHead + "  - {cmd: GO_TO_WAYPOINT, x: 1, y: 1, tolerance_m: 0}\n", 8,
               {"sequence[0].tolerance_m: must be > 0, got 0"});
  expect_error(kHead + "  - {cmd: WAIT, duration_s: 1, timeout_s: -5}\n", 8,
               {"sequence[0].timeout_s: must be > 0, got -5"});
  expect_error("name: t\nterrain: {size_m: [10, -1]}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               {"terrain.size_m[1]: must be > 0"});
  expect_error("name: t\nterrain: {size_m: [10, 10], slope_deg: 61}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               {"terrain.slope_deg: must be in [0, 60]"});
  expect_error("name: t\nterrain: {size_m: [100000, 100000]}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               {"terrain.size_m", "grid points"});
  expect_error(kHead + "  - {cmd: TURN_TO_A_ROCK, wedge_deg: [30, -30]}\n", 8,
               {"sequence[0].wedge_deg", "must be less than max"});
  // The default origin puts the rover 5 m from the back edge: a field shorter than that
  // cannot hold it.
  expect_error("name: t\nrover: {x: 50}\nterrain: {size_m: [4, 10]}\nsequence: [{cmd: CAL_STEERING}]\n",
               2, {"rover: start (50, 0) is outside the terrain [45, 49]"});
  expect_error("name: t\nrover: {x: 50}\nterrain: {size_m: [10, 10], origin: [0, 0]}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               2, {"outside the terrain [0, 10] x [0, 10]"});
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, radius_m: 0}\n", 8,
               {"sequence[0].radius_m: must not be 0", "TURN_IN_PLACE"});
  expect_error(kHead + "  - {cmd: SET_PARAM, name: tilt_limit_deg, value: 99}\n", 8,
               {"sequence[0].value", "tilt_limit_deg", "99"});
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  expect_error(kHead + "  - {cmd: TURN_IN_PLACE, heading_deg: .nan}\n", 8,
               {"sequence[0].heading_deg: must be a finite number, got '.nan'"});
  expect_error(kHead + "  - {cmd: ARC, length_m: -.inf}\n", 8, {"must be a finite number", "-.inf"});
  expect_error("name: t\nrover: {heading_deg: .Inf}\nterrain: {size_m: [10, 10]}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               2, {"rover.heading_deg: must be a finite number"});
  expect_error(kHead + "  - {cmd: ARC, length_m: 1e999}\n", 8, {"out of the range of a double"});
}

TEST(ScenarioErrors, UnknownCommand) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\n  - {cmd: DRIVE_FAST}\n", 9,
               {"sequence[1].cmd: unknown command 'DRIVE_FAST'", "GO_TO_WAYPOINT"});
}

TEST(ScenarioErrors, UnknownModeAndModeNotAllowedForTheCommand) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, mode: turbo}\n", 8,
               {"sequence[0].mode: unknown driving mode 'turbo'", "autonav_visodom"});
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, mode: autonav}\n", 8,
               {"mode 'autonav' is not allowed for ARC",
                "allowed: directed, visodom, guarded, guarded_visodom"});
  expect_error(kHead + "  - {cmd: GO_TO_WAYPOINT, x: 1, y: 1, mode: guarded}\n", 8,
               {"mode 'guarded' is not allowed for GO_TO_WAYPOINT",
                "blind_goto, visodom_goto, autonav, autonav_visodom"});
}

TEST(ScenarioErrors, Faults) {
  const std::string seq = kHead + "  - {cmd: ARC, length_m: 1}\nfaults:\n";  // faults[0] on line 10
  expect_error(seq + "  - {at_s: 1, kind: gremlins}\n", 10,
               {"faults[0].kind: unknown fault kind 'gremlins'", "motor_stall", "message_delay"});
  expect_error(seq + "  - {at_s: 1, kind: motor_stall, target: wheel_xx}\n", 10,
               {"faults[0].target: unknown motor 'wheel_xx'", "wheel_lf"});
  expect_error(seq + "  - {at_s: 1, kind: pot_bad, target: wheel_lf}\n", 10,
               {"pot_bad needs a steering motor"});
  expect_error(seq + "  - {at_s: 1, kind: camera_fail, target: pancam}\n", 10,
               {"unknown camera 'pancam'", "navcam"});
  expect_error(seq + "  - {at_s: 1, kind: message_loss, target: telepathy}\n", 10,
               {"message route 'telepathy' is not FROM->TO", "DRIVE->KRN"});
  expect_error(seq + "  - {at_s: 1, kind: message_delay, target: NAV->ELVIS}\n", 10,
               {"names an unknown object 'ELVIS'", "MOBM"});
  EXPECT_EQ(load_ok(seq + "  - {at_s: 1, kind: message_delay, target: NAV->MOBM, magnitude: 3}\n")
                .faults.at(0).target,
            "NAV->MOBM");
  expect_error(seq + "  - {at_s: 1, kind: idd_unstow, target: wheel_lf}\n", 10,
               {"idd_unstow takes no target"});
  expect_error(seq + "  - {at_s: 1, kind: idd_unstow, magnitude: 3}\n", 10,
               {"faults[0].magnitude", "takes no magnitude"});
  expect_error(seq + "  - {at_s: 1, at_step: 2, kind: imu_dropout}\n", 10,
               {"faults[0]: give only one of 'at_s' and 'at_step'"});
  expect_error(seq + "  - {kind: imu_dropout}\n", 10, {"faults[0]: needs one of 'at_s' or 'at_step'"});
  expect_error(seq + "  - {at_step: 0, kind: imu_dropout}\n", 10, {"faults[0].at_step: must be >= 1"});
  expect_error(seq + "  - {at_step: 1.5, kind: imu_dropout}\n", 10, {"expected a non-negative integer"});
  expect_error(seq + "  - {at_s: -1, kind: imu_dropout}\n", 10, {"faults[0].at_s: must be >= 0"});
  expect_error(seq + "  - {at_s: 1, kind: imu_dropout, duration_s: 0}\n", 10,
               {"faults[0].duration_s: must be > 0"});
}

TEST(ScenarioErrors, BothRadiusAndCurvature) {
  expect_error(kHead + "  - cmd: ARC\n    length_m: 1\n    radius_m: 2\n    curvature_per_m: 0.5\n", 11,
               {"sequence[0]: give only one of 'radius_m' and 'curvature_per_m'"});
  expect_error(kHead + "  - {cmd: TURN_IN_PLACE}\n", 8, {"needs one of 'heading_deg' or 'by_deg'"});
  expect_error(kHead + "  - {cmd: KEEPOUT, add: [{x: 1, y: 1, radius_m: 1}], clear: true}\n", 8,
               {"give only one of 'add' and 'clear'"});
}

TEST(ScenarioErrors, TimesOfDay) {
  const std::string tail = "sequence: [{cmd: CAL_STEERING}]\n";
  const std::string head = "name: t\nterrain: {size_m: [10, 10]}\n";
  EXPECT_EQ(load_ok(head + "sol: {start: \"09:05:07\"}\n" + tail).sol.start_ms,
            (9U * 3600U + 5U * 60U + 7U) * 1000U);
  EXPECT_EQ(load_ok(head + "sol: {start: 9:05}\n" + tail).sol.start_ms, 32'700'000U);
  expect_error(head + "sol: {start: \"24:00\"}\n" + tail, 3, {"sol.start", "out of range"});
  expect_error(head + "sol: {start: \"11:60\"}\n" + tail, 3, {"out of range"});
  expect_error(head + "sol: {start: \"11:00:61\"}\n" + tail, 3, {"out of range"});
  expect_error(head + "sol: {start: \"11h00\"}\n" + tail, 3, {"\"HH:MM\" or \"HH:MM:SS\""});
  expect_error(head + "sol: {start: \"11:0\"}\n" + tail, 3, {"\"HH:MM\" or \"HH:MM:SS\""});
  expect_error(head + "sol: {start: \"11:00:00:00\"}\n" + tail, 3, {"\"HH:MM\" or \"HH:MM:SS\""});
  expect_error(head + "sol: {start: 11}\n" + tail, 3, {"\"HH:MM\""});
}

TEST(ScenarioErrors, TodLimitNotAfterStart) {
  const std::string text =
      "name: t\nterrain: {size_m: [10, 10]}\nsol:\n  start: \"13:00\"\n  tod_limit: \"12:59\"\n"
      "sequence: [{cmd: CAL_STEERING}]\n";
  expect_error(text, 5, {"sol.tod_limit", "not after the start"});
}

TEST(ScenarioErrors, YamlSyntaxKeepsYamlCppsLine) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\n  - {cmd: ARC, length_m: 1\nfaults: []\n", 10,
               {"YAML syntax error"});
  expect_error("name: t\n  bad indent: 1\nterrain: {}\n", 2, {"YAML syntax error"});
  expect_error("name: t\nterrain: {size_m: [10, 10]}\n\tsequence: []\n", 3, {"YAML syntax error"});
}

TEST(ScenarioErrors, EmptyFile) {
  expect_error("", 0, {"empty file"});
  expect_error("\n  \n# only a comment\n", 0, {"empty file"});
}

TEST(ScenarioErrors, BinaryFiles) {
  expect_error(std::string("name: t\nsequence: \0\n", 20), 2, {"not a text file", "NUL byte"});
  expect_error("name: t\nterrain: x\n\xff\xfe\n", 3, {"not a text file", "invalid UTF-8"});
  expect_error("name: \xc3\n", 1, {"invalid UTF-8"});            // truncated sequence
  expect_error("name: \xc0\xaf\n", 1, {"invalid UTF-8"});        // overlong '/'
  expect_error("name: \xed\xa0\x80\n", 1, {"invalid UTF-8"});    // a surrogate
  expect_error("a: 1\n\x01\n", 2, {"control character 0x01"});
  // Valid UTF-8 (an em dash in a comment) is text.
  load_ok("# \xe2\x80\x94 dash\n" + kHead + "  - {cmd: CAL_STEERING}\n");
}

TEST(ScenarioErrors, TopLevelNotAMapping) {
  expect_error("- name: t\n- seed: 1\n", 1, {"top level must be a mapping", "a list"});
  expect_error("# comment\n\njust words\n", 3, {"top level must be a mapping", "'just words'"});
}

TEST(ScenarioErrors, DuplicateKeys) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\nseed: 4\n", 9,
               {"seed: duplicate key (first given on line 2)"});
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, length_m: 2}\n", 8,
               {"sequence[0].length_m: duplicate key"});
}

TEST(ScenarioErrors, SeveralDocuments) {
  // Reported at the second document's first node.
  expect_error(kHead + "  - {cmd: CAL_STEERING}\n---\nname: u\n", 10, {"2 YAML documents"});
}

TEST(ScenarioErrors, SeedIsANonNegativeInteger) {
  const std::string tail = "terrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n";
  EXPECT_EQ(load_ok("name: t\nseed: 18446744073709551615\n" + tail).seed, 18446744073709551615ULL);
  expect_error("name: t\nseed: -1\n" + tail, 2, {"seed: expected a non-negative integer"});
  expect_error("name: t\nseed: 1.5\n" + tail, 2, {"seed: expected a non-negative integer"});
  expect_error("name: t\nseed: 18446744073709551616\n" + tail, 2, {"non-negative integer"});
}

TEST(ScenarioErrors, ParamsAndProfiles) {
  const std::string tail = "terrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n";
  expect_error("name: t\nparams: {no_such_param: 1}\n" + tail, 2,
               {"params.no_such_param: unknown parameter 'no_such_param'"});
  expect_error("name: t\nparams: {tilt_limit_deg: 50}\n" + tail, 2,
               {"params.tilt_limit_deg", "50", "45"});
  expect_error("name: t\nprofile: curiosity\n" + tail, 2, {"unknown profile 'curiosity'"});
  expect_error("name: t\nterrain: {size_m: [10, 10]}\nsequence:\n  - {cmd: SET_PARAM, name: bogus, value: 1}\n",
               4, {"sequence[0].name: unknown parameter 'bogus'"});
}

TEST(ScenarioErrors, RealtimeTakesOnlyRealtimeCommands) {
  expect_error(kHead + "  - {cmd: CAL_STEERING}\nrealtime:\n  - {at_s: 1, cmd: ARC, length_m: 1}\n", 10,
               {"realtime[0].cmd", "cannot be real-time"});
  expect_error(kHead + "  - {cmd: CAL_STEERING}\nrealtime:\n  - {cmd: STOP_DRIVING}\n", 10,
               {"realtime[0]: missing required key 'at_s'"});
}

TEST(ScenarioErrors, ExpectBlock) {
  const std::string seq = kHead + "  - {cmd: CAL_STEERING}\nexpect:\n";  // line 9
  expect_error(seq + "  outcomes: [success, success]\n", 10, {"expect.outcomes: lists 2 outcomes for 1"});
  expect_error(seq + "  outcomes: [fine]\n", 10, {"expect.outcomes[0]: unknown outcome 'fine'"});
  expect_error(seq + "  faults: [MOT, OOPS]\n", 10, {"expect.faults[1]: unknown Table 1 fault type 'OOPS'"});
  expect_error(seq + "  hazard_contacts_max: -1\n", 10, {"expect.hazard_contacts_max"});
  expect_error(seq + "  final_within_m: {x: 1, y: 1}\n", 10,
               {"expect.final_within_m: missing required key 'radius_m'"});
  expect_error(seq + "  surprise: 1\n", 10, {"expect.surprise: unknown key"});
}

TEST(ScenarioErrors, UnreadableFiles) {
  const auto missing = mer::sim::load_scenario("/nonexistent/dir/none.yaml");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().line, 0);
  EXPECT_EQ(missing.error().text(),
            "/nonexistent/dir/none.yaml: cannot open: No such file or directory");
  const auto dir = mer::sim::load_scenario(MER_SCENARIOS_DIR);
  ASSERT_FALSE(dir.has_value());
  EXPECT_NE(dir.error().message.find("is a directory"), std::string::npos);
}

TEST(ScenarioErrors, TextFormat) {
  EXPECT_EQ((ScenarioError{"a.yaml", 3, "x: bad"}).text(), "a.yaml:3: x: bad");
  EXPECT_EQ((ScenarioError{"a.yaml", 0, "empty file"}).text(), "a.yaml: empty file");
}

TEST(FaultKinds, NamesRoundTrip) {
  for (std::size_t k = 0; k < mer::sim::kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    const auto back = mer::sim::parse_fault_kind(mer::sim::name(kind));
    ASSERT_TRUE(back.has_value()) << k;
    EXPECT_EQ(*back, kind);
  }
  EXPECT_EQ(mer::sim::name(FaultKind::message_delay), "message_delay");
  EXPECT_FALSE(mer::sim::parse_fault_kind("MOTOR_STALL").has_value());
}

}  // namespace
