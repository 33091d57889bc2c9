// scenario_load_test.cpp — the strict scenario loader (sim/include/mer/sim/scenario.hpp):
// every file in scenarios/ and the built-in default load with the values they spell; and one
// test per class of malformed input, asserting the exact 1-based line and the key phrase of the
// message (and the key path, where there is one).
#include "mer/sim/scenario.hpp"
#include "mer/platform/math.hpp"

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
using Kind = mer::sim::InputErrorKind;
using mer::sim::parse_scenario;
using mer::sim::Scenario;
using mer::sim::ScenarioError;

constexpr double kPi = mer::math::kPi;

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

// Asserts the kind, the line and the key path of the error, and that its message is one line
// that names the key path first (the message's wording is for people; tests match the kind).
void expect_error(const std::string& text, int line, Kind kind, const std::string& key) {
  const ScenarioError e = error_of(text);
  EXPECT_EQ(e.file, "t.yaml");
  EXPECT_EQ(e.kind, kind) << mer::sim::name(e.kind) << " instead, for: " << e.text();
  EXPECT_EQ(e.line, line) << e.text();
  EXPECT_EQ(e.key, key) << e.text();
  EXPECT_FALSE(e.message.empty());
  if (!key.empty()) {
    EXPECT_EQ(e.message.rfind(key + ": ", 0), 0U) << e.text();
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
    // default.yaml is what `rover drive` runs with no SCENARIO: no expectation of its own.
    if (path.filename() == "default.yaml") continue;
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

// The built-in default is scenarios/default.yaml, embedded byte for byte at build time.
TEST(DefaultScenario, IsTheFileInScenariosEmbedded) {
  std::ifstream in(std::string(MER_SCENARIOS_DIR) + "/default.yaml", std::ios::binary);
  ASSERT_TRUE(in.good());
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(mer::sim::default_scenario_yaml(), file);
  const auto s = mer::sim::default_scenario();
  ASSERT_TRUE(s.has_value()) << s.error().text();
  EXPECT_EQ(s->file, mer::sim::kDefaultScenarioFile);
}

TEST(DefaultScenario, LoadsWithTheDocumentedValues) {
  const auto s = parse_scenario(mer::sim::default_scenario_yaml(), "<built-in>");
  ASSERT_TRUE(s.has_value()) << s.error().text();
  EXPECT_EQ(s->file, "<built-in>");
  EXPECT_EQ(s->name, "vl1-autonav-100m");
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
  EXPECT_EQ(s->sequence[0].kind(), mer::sim::CommandKind::go_to_waypoint);
  const auto& g = std::get<mer::sim::GoToWaypointCommand>(s->sequence[0].body);
  EXPECT_EQ(g.x_m, 100.0);
  EXPECT_EQ(g.y_m, 0.0);
  EXPECT_EQ(g.tolerance_m, 1.0);
  EXPECT_EQ(g.mode, mer::kernel::DrivingMode::autonav);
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
  EXPECT_EQ(s.realtime[0].command.kind(), mer::sim::CommandKind::stop_driving);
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
  expect_error("name: t\nprofile: spirit\n" + tail, 4, Kind::out_of_range, "params.max_image_step_m");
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
  EXPECT_EQ(*s.expect.outcomes, std::vector<mer::sim::CommandOutcome>{mer::sim::CommandOutcome::motion_error});
  EXPECT_EQ(*s.expect.faults, std::vector<mer::kernel::FaultType>{mer::kernel::FaultType::TILT});
  EXPECT_EQ(s.expect.final_within_m->radius_m, 0.5);
  EXPECT_EQ(*s.expect.hazard_contacts_max, 0U);
  EXPECT_EQ(*s.expect.keepout_entries_max, 3U);
}

// ---- one test per malformed-input class ----------------------------------------------------

TEST(ScenarioErrors, UnknownKeyNamesItAndTheAllowedOnes) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\nrocks: []\n", 9,
               Kind::unknown_key, "rocks");
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\n  - {cmd: ARC, length_m: 1, radius: 2}\n", 9,
               Kind::unknown_key, "sequence[1].radius");
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  hills: [{x: 0, y: 0, r: 1, height_m: 1}]\n"
               "sequence: [{cmd: WAIT, duration_s: 1}]\n",
               4, Kind::unknown_key, "terrain.hills[0].r");
}

TEST(ScenarioErrors, WrongTypes) {
  expect_error(kHead + "  - {cmd: ARC, length_m: \"2\"}\n", 8,
               Kind::wrong_type, "sequence[0].length_m");
  expect_error(kHead + "  - {cmd: ARC, length_m: two}\n", 8, Kind::wrong_type, "sequence[0].length_m");
  expect_error("name: t\nterrain: {size_m: [10, 10]}\nsequence:\n  cmd: ARC\n", 4,
               Kind::wrong_type, "sequence");
  expect_error("name: t\nterrain: {size_m: 10}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               Kind::wrong_type, "terrain.size_m");
  expect_error("name: [a]\nterrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n", 1,
               Kind::wrong_type, "name");
  expect_error(kHead + "  - {cmd: KEEPOUT, clear: yes}\n", 8, Kind::wrong_type, "sequence[0].clear");
  expect_error(kHead + "  - {cmd: ARC,\n     length_m: 1,\n     mode: [directed]}\n", 10,
               Kind::wrong_type, "sequence[0].mode");
}

TEST(ScenarioErrors, MissingRequiredKeys) {
  expect_error("terrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n", 1,
               Kind::missing_key, "");
  expect_error("name: t\nsequence: [{cmd: CAL_STEERING}]\n", 1, Kind::missing_key, "");
  expect_error("name: t\nterrain: {size_m: [10, 10]}\n", 1, Kind::missing_key, "");
  expect_error(kHead + "  - {length_m: 1}\n", 8, Kind::missing_key, "sequence[0]");
  expect_error(kHead + "  - {cmd: GO_TO_WAYPOINT, x: 1}\n", 8, Kind::missing_key, "sequence[0]");
  expect_error("name: t\nterrain: {size_m: [10, 10]}\nsequence: []\n", 3,
               Kind::empty_value, "sequence");
  expect_error(kHead + "  - cmd: ARC\n    length_m:\n", 9, Kind::empty_value, "sequence[0].length_m");
}

TEST(ScenarioErrors, OutOfRange) {
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  hills:\n    - {x: 0, y: 0, radius_m: -2, height_m: 1}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               5, Kind::out_of_range, "terrain.hills[0].radius_m");
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  soils: [{x: 0, y: 0, radius_m: 1, slip: 1.5}]\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               4, Kind::out_of_range, "terrain.soils[0].slip");
  expect_error("name: t\nterrain:\n  size_m: [10, 10]\n  rocks: {model: golombek-rapp, k: 0.6}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               4, Kind::out_of_range, "terrain.rocks.k");
  expect_error(kHead + "  - {cmd: GO_TO_WAYPOINT, x: 1, y: 1, tolerance_m: 0}\n", 8,
               Kind::out_of_range, "sequence[0].tolerance_m");
  expect_error(kHead + "  - {cmd: WAIT, duration_s: 1, timeout_s: -5}\n", 8,
               Kind::out_of_range, "sequence[0].timeout_s");
  expect_error("name: t\nterrain: {size_m: [10, -1]}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               Kind::out_of_range, "terrain.size_m[1]");
  expect_error("name: t\nterrain: {size_m: [10, 10], slope_deg: 61}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               Kind::out_of_range, "terrain.slope_deg");
  expect_error("name: t\nterrain: {size_m: [100000, 100000]}\nsequence: [{cmd: CAL_STEERING}]\n", 2,
               Kind::out_of_range, "terrain.size_m");
  expect_error(kHead + "  - {cmd: TURN_TO_A_ROCK, wedge_deg: [30, -30]}\n", 8,
               Kind::inconsistent, "sequence[0].wedge_deg");
  // The default origin puts the rover 5 m from the back edge: a field shorter than that
  // cannot hold it.
  expect_error("name: t\nrover: {x: 50}\nterrain: {size_m: [4, 10]}\nsequence: [{cmd: CAL_STEERING}]\n",
               2, Kind::inconsistent, "rover");
  expect_error("name: t\nrover: {x: 50}\nterrain: {size_m: [10, 10], origin: [0, 0]}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               2, Kind::inconsistent, "rover");
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, radius_m: 0}\n", 8,
               Kind::out_of_range, "sequence[0].radius_m");
  expect_error(kHead + "  - {cmd: SET_PARAM, name: tilt_limit_deg, value: 99}\n", 8,
               Kind::out_of_range, "sequence[0].value");
}

TEST(ScenarioErrors, NonFiniteNumbers) {
  expect_error(kHead + "  - {cmd: TURN_IN_PLACE, heading_deg: .nan}\n", 8,
               Kind::non_finite, "sequence[0].heading_deg");
  expect_error(kHead + "  - {cmd: ARC, length_m: -.inf}\n", 8, Kind::non_finite, "sequence[0].length_m");
  expect_error("name: t\nrover: {heading_deg: .Inf}\nterrain: {size_m: [10, 10]}\n"
               "sequence: [{cmd: CAL_STEERING}]\n",
               2, Kind::non_finite, "rover.heading_deg");
  expect_error(kHead + "  - {cmd: ARC, length_m: 1e999}\n", 8, Kind::out_of_range, "sequence[0].length_m");
}

TEST(ScenarioErrors, UnknownCommand) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\n  - {cmd: DRIVE_FAST}\n", 9,
               Kind::unknown_name, "sequence[1].cmd");
}

TEST(ScenarioErrors, UnknownModeAndModeNotAllowedForTheCommand) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, mode: turbo}\n", 8,
               Kind::unknown_name, "sequence[0].mode");
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, mode: autonav}\n", 8,
               Kind::not_allowed, "sequence[0].mode");
  expect_error(kHead + "  - {cmd: GO_TO_WAYPOINT, x: 1, y: 1, mode: guarded}\n", 8,
               Kind::not_allowed, "sequence[0].mode");
}

TEST(ScenarioErrors, Faults) {
  const std::string seq = kHead + "  - {cmd: ARC, length_m: 1}\nfaults:\n";  // faults[0] on line 10
  expect_error(seq + "  - {at_s: 1, kind: gremlins}\n", 10,
               Kind::unknown_name, "faults[0].kind");
  expect_error(seq + "  - {at_s: 1, kind: motor_stall, target: wheel_xx}\n", 10,
               Kind::unknown_name, "faults[0].target");
  expect_error(seq + "  - {at_s: 1, kind: pot_bad, target: wheel_lf}\n", 10,
               Kind::not_allowed, "faults[0].target");
  expect_error(seq + "  - {at_s: 1, kind: camera_fail, target: pancam}\n", 10,
               Kind::unknown_name, "faults[0].target");
  expect_error(seq + "  - {at_s: 1, kind: message_loss, target: telepathy}\n", 10,
               Kind::wrong_type, "faults[0].target");
  expect_error(seq + "  - {at_s: 1, kind: message_delay, target: NAV->ELVIS}\n", 10,
               Kind::unknown_name, "faults[0].target");
  EXPECT_EQ(load_ok(seq + "  - {at_s: 1, kind: message_delay, target: NAV->MOBM, magnitude: 3}\n")
                .faults.at(0).target,
            "NAV->MOBM");
  expect_error(seq + "  - {at_s: 1, kind: idd_unstow, target: wheel_lf}\n", 10,
               Kind::not_allowed, "faults[0].target");
  expect_error(seq + "  - {at_s: 1, kind: idd_unstow, magnitude: 3}\n", 10,
               Kind::not_allowed, "faults[0].magnitude");
  expect_error(seq + "  - {at_s: 1, at_step: 2, kind: imu_dropout}\n", 10,
               Kind::conflicting_keys, "faults[0]");
  expect_error(seq + "  - {kind: imu_dropout}\n", 10, Kind::missing_key, "faults[0]");
  expect_error(seq + "  - {at_step: 0, kind: imu_dropout}\n", 10, Kind::out_of_range, "faults[0].at_step");
  expect_error(seq + "  - {at_step: 1.5, kind: imu_dropout}\n", 10, Kind::wrong_type, "faults[0].at_step");
  expect_error(seq + "  - {at_s: -1, kind: imu_dropout}\n", 10, Kind::out_of_range, "faults[0].at_s");
  expect_error(seq + "  - {at_s: 1, kind: imu_dropout, duration_s: 0}\n", 10,
               Kind::out_of_range, "faults[0].duration_s");
}

TEST(ScenarioErrors, BothRadiusAndCurvature) {
  expect_error(kHead + "  - cmd: ARC\n    length_m: 1\n    radius_m: 2\n    curvature_per_m: 0.5\n", 11,
               Kind::conflicting_keys, "sequence[0]");
  expect_error(kHead + "  - {cmd: TURN_IN_PLACE}\n", 8, Kind::missing_key, "sequence[0]");
  expect_error(kHead + "  - {cmd: KEEPOUT, add: [{x: 1, y: 1, radius_m: 1}], clear: true}\n", 8,
               Kind::conflicting_keys, "sequence[0]");
}

TEST(ScenarioErrors, TimesOfDay) {
  const std::string tail = "sequence: [{cmd: CAL_STEERING}]\n";
  const std::string head = "name: t\nterrain: {size_m: [10, 10]}\n";
  EXPECT_EQ(load_ok(head + "sol: {start: \"09:05:07\"}\n" + tail).sol.start_ms,
            (9U * 3600U + 5U * 60U + 7U) * 1000U);
  EXPECT_EQ(load_ok(head + "sol: {start: 9:05}\n" + tail).sol.start_ms, 32'700'000U);
  expect_error(head + "sol: {start: \"24:00\"}\n" + tail, 3, Kind::out_of_range, "sol.start");
  expect_error(head + "sol: {start: \"11:60\"}\n" + tail, 3, Kind::out_of_range, "sol.start");
  expect_error(head + "sol: {start: \"11:00:61\"}\n" + tail, 3, Kind::out_of_range, "sol.start");
  expect_error(head + "sol: {start: \"11h00\"}\n" + tail, 3, Kind::wrong_type, "sol.start");
  expect_error(head + "sol: {start: \"11:0\"}\n" + tail, 3, Kind::wrong_type, "sol.start");
  expect_error(head + "sol: {start: \"11:00:00:00\"}\n" + tail, 3, Kind::wrong_type, "sol.start");
  expect_error(head + "sol: {start: 11}\n" + tail, 3, Kind::wrong_type, "sol.start");
}

TEST(ScenarioErrors, TodLimitNotAfterStart) {
  const std::string text =
      "name: t\nterrain: {size_m: [10, 10]}\nsol:\n  start: \"13:00\"\n  tod_limit: \"12:59\"\n"
      "sequence: [{cmd: CAL_STEERING}]\n";
  expect_error(text, 5, Kind::inconsistent, "sol.tod_limit");
}

TEST(ScenarioErrors, YamlSyntaxKeepsYamlCppsLine) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\n  - {cmd: ARC, length_m: 1\nfaults: []\n", 10,
               Kind::yaml_syntax, "");
  expect_error("name: t\n  bad indent: 1\nterrain: {}\n", 2, Kind::yaml_syntax, "");
  expect_error("name: t\nterrain: {size_m: [10, 10]}\n\tsequence: []\n", 3, Kind::yaml_syntax, "");
}

TEST(ScenarioErrors, EmptyFile) {
  expect_error("", 0, Kind::empty, "");
  expect_error("\n  \n# only a comment\n", 0, Kind::empty, "");
}

TEST(ScenarioErrors, BinaryFiles) {
  expect_error(std::string("name: t\nsequence: \0\n", 20), 2, Kind::not_text, "");
  expect_error("name: t\nterrain: x\n\xff\xfe\n", 3, Kind::not_text, "");
  expect_error("name: \xc3\n", 1, Kind::not_text, "");            // truncated sequence
  expect_error("name: \xc0\xaf\n", 1, Kind::not_text, "");        // overlong '/'
  expect_error("name: \xed\xa0\x80\n", 1, Kind::not_text, "");    // a surrogate
  expect_error("a: 1\n\x01\n", 2, Kind::not_text, "");
  // Valid UTF-8 (an em dash in a comment) is text.
  load_ok("# \xe2\x80\x94 dash\n" + kHead + "  - {cmd: CAL_STEERING}\n");
}

TEST(ScenarioErrors, TopLevelNotAMapping) {
  expect_error("- name: t\n- seed: 1\n", 1, Kind::wrong_type, "");
  expect_error("# comment\n\njust words\n", 3, Kind::wrong_type, "");
}

TEST(ScenarioErrors, DuplicateKeys) {
  expect_error(kHead + "  - {cmd: ARC, length_m: 1}\nseed: 4\n", 9,
               Kind::duplicate_key, "seed");
  expect_error(kHead + "  - {cmd: ARC, length_m: 1, length_m: 2}\n", 8,
               Kind::duplicate_key, "sequence[0].length_m");
}

TEST(ScenarioErrors, SeveralDocuments) {
  // Reported at the second document's first node.
  expect_error(kHead + "  - {cmd: CAL_STEERING}\n---\nname: u\n", 10, Kind::several_documents, "");
}

TEST(ScenarioErrors, SeedIsANonNegativeInteger) {
  const std::string tail = "terrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n";
  EXPECT_EQ(load_ok("name: t\nseed: 18446744073709551615\n" + tail).seed, 18446744073709551615ULL);
  expect_error("name: t\nseed: -1\n" + tail, 2, Kind::wrong_type, "seed");
  expect_error("name: t\nseed: 1.5\n" + tail, 2, Kind::wrong_type, "seed");
  expect_error("name: t\nseed: 18446744073709551616\n" + tail, 2, Kind::wrong_type, "seed");
}

TEST(ScenarioErrors, ParamsAndProfiles) {
  const std::string tail = "terrain: {size_m: [10, 10]}\nsequence: [{cmd: CAL_STEERING}]\n";
  expect_error("name: t\nparams: {no_such_param: 1}\n" + tail, 2,
               Kind::unknown_name, "params.no_such_param");
  expect_error("name: t\nparams: {tilt_limit_deg: 50}\n" + tail, 2,
               Kind::out_of_range, "params.tilt_limit_deg");
  expect_error("name: t\nprofile: curiosity\n" + tail, 2, Kind::unknown_name, "profile");
  expect_error("name: t\nterrain: {size_m: [10, 10]}\nsequence:\n  - {cmd: SET_PARAM, name: bogus, value: 1}\n",
               4, Kind::unknown_name, "sequence[0].name");
}

TEST(ScenarioErrors, RealtimeTakesOnlyRealtimeCommands) {
  expect_error(kHead + "  - {cmd: CAL_STEERING}\nrealtime:\n  - {at_s: 1, cmd: ARC, length_m: 1}\n", 10,
               Kind::not_allowed, "realtime[0].cmd");
  expect_error(kHead + "  - {cmd: CAL_STEERING}\nrealtime:\n  - {cmd: STOP_DRIVING}\n", 10,
               Kind::missing_key, "realtime[0]");
}

TEST(ScenarioErrors, ExpectBlock) {
  const std::string seq = kHead + "  - {cmd: CAL_STEERING}\nexpect:\n";  // line 9
  expect_error(seq + "  outcomes: [success, success]\n", 10, Kind::inconsistent, "expect.outcomes");
  expect_error(seq + "  outcomes: [fine]\n", 10, Kind::unknown_name, "expect.outcomes[0]");
  expect_error(seq + "  faults: [MOT, OOPS]\n", 10, Kind::unknown_name, "expect.faults[1]");
  expect_error(seq + "  hazard_contacts_max: -1\n", 10, Kind::wrong_type, "expect.hazard_contacts_max");
  expect_error(seq + "  final_within_m: {x: 1, y: 1}\n", 10,
               Kind::missing_key, "expect.final_within_m");
  expect_error(seq + "  surprise: 1\n", 10, Kind::unknown_key, "expect.surprise");
}

TEST(ScenarioErrors, UnreadableFiles) {
  const auto missing = mer::sim::load_scenario("/nonexistent/dir/none.yaml");
  ASSERT_FALSE(missing.has_value());
  EXPECT_EQ(missing.error().kind, Kind::unreadable);
  EXPECT_EQ(missing.error().line, 0);
  EXPECT_EQ(missing.error().file, "/nonexistent/dir/none.yaml");
  const auto dir = mer::sim::load_scenario(MER_SCENARIOS_DIR);
  ASSERT_FALSE(dir.has_value());
  EXPECT_EQ(dir.error().kind, Kind::unreadable);
}

TEST(ScenarioErrors, TextFormat) {
  EXPECT_EQ((ScenarioError{Kind::out_of_range, "a.yaml", 3, "x", "x: bad"}).text(), "a.yaml:3: x: bad");
  EXPECT_EQ((ScenarioError{Kind::empty, "a.yaml", 0, "", "empty file"}).text(), "a.yaml: empty file");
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

// ---- the ground's keep-outs (the oracle's zone source) ------------------------------------

TEST(GroundKeepouts, SequenceZonesFromTheStartRealtimeZonesFromTheirTime) {
  const Scenario s = load_ok(kHead +
                             "  - {cmd: ARC, length_m: 1}\n"                                        // 8
                             "  - {cmd: KEEPOUT, add: [{x: 5, y: 0, radius_m: 1}, {x: 6, y: 1, radius_m: 0.5}]}\n"
                             "  - {cmd: KEEPOUT, clear: true}\n"                                    // 10
                             "  - {cmd: KEEPOUT, add: [{x: 5, y: 0, radius_m: 1}]}\n"               // 11
                             "realtime:\n"
                             "  - {at_s: 30, cmd: KEEPOUT, add: [{x: 1, y: 1, radius_m: 0.2}]}\n"
                             "  - {at_s: 10, cmd: KEEPOUT, add: [{x: 2, y: 2, radius_m: 0.2}]}\n"
                             "  - {at_s: 20, cmd: KEEPOUT, clear: true}\n"
                             "  - {at_s: 20, cmd: KEEPOUT, add: [{x: 3, y: 3, radius_m: 0.2}]}\n"
                             "  - {at_s: 40, cmd: KEEPOUT, add: [{x: 5, y: 0, radius_m: 1}]}\n");
  const std::vector<mer::sim::KeepoutInForce> z = mer::sim::ground_keepouts(s);
  ASSERT_EQ(z.size(), 5U);
  // Sequence zones: in force from t = 0 to the end of the sol; the repeated zone is merged and the
  // sequence clear lifts nothing (when the sequence reaches it is the flight software's to know).
  EXPECT_EQ(z[0].zone.x_m, 5.0);
  EXPECT_EQ(z[0].from_s, 0.0);
  EXPECT_TRUE(std::isinf(z[0].until_s));
  EXPECT_EQ(z[1].zone.x_m, 6.0);
  EXPECT_TRUE(z[1].in_force_at(1e6));
  // Real-time zones by at_s: (2, 2) from 10 until the clear at 20; (3, 3) from 20, after the
  // clear in the list; (1, 1) from 30; the real-time re-add of (5, 0) at 40 is the zone already in
  // force.
  EXPECT_EQ(z[2].zone.x_m, 2.0);
  EXPECT_EQ(z[2].from_s, 10.0);
  EXPECT_EQ(z[2].until_s, 20.0);
  EXPECT_FALSE(z[2].in_force_at(20.0));
  EXPECT_TRUE(z[2].in_force_at(19.9));
  EXPECT_EQ(z[3].zone.x_m, 3.0);
  EXPECT_EQ(z[3].from_s, 20.0);
  EXPECT_TRUE(std::isinf(z[3].until_s));
  EXPECT_EQ(z[4].zone.x_m, 1.0);
  EXPECT_EQ(z[4].from_s, 30.0);
  EXPECT_FALSE(z[4].in_force_at(29.9));
}

TEST(GroundKeepouts, NoKeepoutCommandNoZone) {
  EXPECT_TRUE(mer::sim::ground_keepouts(load_ok(kHead + "  - {cmd: ARC, length_m: 1}\n")).empty());
}

}  // namespace
