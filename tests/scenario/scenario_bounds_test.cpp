// scenario_bounds_test.cpp — the documented range of every number and list in a scenario
// (scenario_bounds.hpp, sim/README.md "Bounds of a scenario"), and the inputs that used to pass the
// loader and then crash, hang or run without meaning: each refused at the line and key the user
// wrote, with its kind.
#include <sys/stat.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "mer/sim/scenario.hpp"
#include "mer/sim/scenario_bounds.hpp"

namespace {

using Kind = mer::sim::InputErrorKind;
using mer::sim::parse_scenario;

// Lines: 1 name, 2 terrain, 3 size_m, 4 rover, 5 sequence, 6 the command; `terrain_extra` lines
// go after size_m (shifting the rest).
std::string scenario(const std::string& command, const std::string& terrain_extra = "",
                     const std::string& rover = "{x: 0, y: 0}", const std::string& tail = "") {
  return "name: b\nterrain:\n  size_m: [20, 10]\n" + terrain_extra + "rover: " + rover +
         "\nsequence:\n  - " + command + "\n" + tail;
}

struct Case {
  std::string text;
  int line;
  Kind kind;
  std::string key;
};

void expect_refused(const Case& c) {
  const auto s = parse_scenario(c.text, "b.yaml");
  ASSERT_FALSE(s.has_value()) << "loaded but should not:\n" << c.text;
  EXPECT_EQ(s.error().kind, c.kind) << s.error().text();
  EXPECT_EQ(s.error().line, c.line) << s.error().text();
  EXPECT_EQ(s.error().key, c.key) << s.error().text();
  EXPECT_EQ(s.error().text().find('\n'), std::string::npos) << s.error().text();
}

const std::string kGo = "{cmd: GO_TO_WAYPOINT, x: 5, y: 0}";

TEST(ScenarioBounds, ReferenceScenarioLoads) {
  const auto s = parse_scenario(scenario(kGo), "b.yaml");
  ASSERT_TRUE(s.has_value()) << s.error().text();
}

// The magnitudes, and one value past each documented bound.
TEST(ScenarioBounds, EveryNumberHasARange) {
  const std::vector<Case> cases = {
      {scenario(kGo, "", "{x: 1e12, y: 0}"), 4, Kind::out_of_range, "rover.x"},
      {scenario(kGo, "", "{x: 0, y: 1e300}"), 4, Kind::out_of_range, "rover.y"},
      {scenario(kGo, "", "{x: 0, y: 0, heading_deg: 1e300}"), 4, Kind::out_of_range, "rover.heading_deg"},
      {scenario(kGo, "  origin: [-1e15, 0]\n"), 4, Kind::out_of_range, "terrain.origin[0]"},
      {scenario(kGo, "  slope_direction_deg: 1e300\n"), 4, Kind::out_of_range, "terrain.slope_direction_deg"},
      {scenario(kGo, "  hills: [{x: 0, y: 0, radius_m: 2, height_m: 1e300}]\n"), 4, Kind::out_of_range,
       "terrain.hills[0].height_m"},
      {scenario(kGo, "  hills: [{x: 0, y: 0, radius_m: 2, height_m: -101}]\n"), 4, Kind::out_of_range,
       "terrain.hills[0].height_m"},
      {scenario(kGo, "  hills: [{x: 1e200, y: 0, radius_m: 2, height_m: 1}]\n"), 4, Kind::out_of_range,
       "terrain.hills[0].x"},
      {scenario(kGo, "  soils: [{x: 0, y: 0, radius_m: 1e20, slip: 0.5}]\n"), 4, Kind::out_of_range,
       "terrain.soils[0].radius_m"},
      {scenario(kGo, "  rock_list: [{x: 3, y: 0, diameter_m: 4000, height_m: 1}]\n"), 4, Kind::out_of_range,
       "terrain.rock_list[0].diameter_m"},
      {scenario(kGo, "  rock_list: [{x: 3, y: 0, diameter_m: 1, height_m: 11}]\n"), 4, Kind::out_of_range,
       "terrain.rock_list[0].height_m"},
      {scenario(kGo, "  rock_list: [{x: 3, y: -1e13, diameter_m: 1, height_m: 1}]\n"), 4, Kind::out_of_range,
       "terrain.rock_list[0].y"},
      {scenario("{cmd: GO_TO_WAYPOINT, x: 1e15, y: 0}"), 6, Kind::out_of_range, "sequence[0].x"},
      {scenario("{cmd: GO_TO_WAYPOINT, x: 1, y: 0, tolerance_m: 1e9}"), 6, Kind::out_of_range,
       "sequence[0].tolerance_m"},
      {scenario("{cmd: ARC, length_m: 1e9}"), 6, Kind::out_of_range, "sequence[0].length_m"},
      {scenario("{cmd: ARC, length_m: 1, curvature_per_m: 1e9}"), 6, Kind::out_of_range,
       "sequence[0].curvature_per_m"},
      {scenario("{cmd: ARC, length_m: 1, radius_m: 1e-9}"), 6, Kind::out_of_range, "sequence[0].radius_m"},
      {scenario("{cmd: TURN_IN_PLACE, by_deg: 1e300}"), 6, Kind::out_of_range, "sequence[0].by_deg"},
      {scenario("{cmd: TURN_IN_PLACE, heading_deg: 361}"), 6, Kind::out_of_range, "sequence[0].heading_deg"},
      {scenario("{cmd: WAIT, duration_s: 1e300}"), 6, Kind::out_of_range, "sequence[0].duration_s"},
      // Below 0.5 ms a timeout rounded to 0 ms, which is "no timeout".
      {scenario("{cmd: WAIT, duration_s: 1, timeout_s: 0.0004}"), 6, Kind::out_of_range, "sequence[0].timeout_s"},
      {scenario("{cmd: WAIT, duration_s: 1, timeout_s: 1e300}"), 6, Kind::out_of_range, "sequence[0].timeout_s"},
      {scenario("{cmd: KEEPOUT, add: [{x: 1, y: 1, radius_m: 1e300}]}"), 6, Kind::out_of_range,
       "sequence[0].add[0].radius_m"},
      {scenario(kGo, "", "{x: 0, y: 0}", "faults: [{at_s: 1, kind: imu_bias, magnitude: 1e300}]\n"), 7,
       Kind::out_of_range, "faults[0].magnitude"},
      {scenario(kGo, "", "{x: 0, y: 0}", "faults: [{at_s: 1, kind: imu_spike, magnitude: 1000}]\n"), 7,
       Kind::out_of_range, "faults[0].magnitude"},
      {scenario(kGo, "", "{x: 0, y: 0}", "faults: [{at_s: 1, kind: message_delay, magnitude: 1e300}]\n"), 7,
       Kind::out_of_range, "faults[0].magnitude"},
      {scenario(kGo, "", "{x: 0, y: 0}", "faults: [{at_s: 1e300, kind: imu_dropout}]\n"), 7, Kind::out_of_range,
       "faults[0].at_s"},
      {scenario(kGo, "", "{x: 0, y: 0}", "faults: [{at_s: 1, kind: sw_disable, duration_s: 1e300}]\n"), 7,
       Kind::out_of_range, "faults[0].duration_s"},
      {scenario(kGo, "", "{x: 0, y: 0}", "realtime: [{at_s: 1e300, cmd: STOP_DRIVING}]\n"), 7, Kind::out_of_range,
       "realtime[0].at_s"},
      {"name: " + std::string(300, 'n') + "\n" + scenario(kGo).substr(scenario(kGo).find('\n') + 1), 1,
       Kind::out_of_range, "name"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.key);
    expect_refused(c);
  }
}

// A 10 001-entry rock_list from one anchor and its aliases: a small file whose every alias would
// cost a rock in the world index and in Bullet's compound shape.
TEST(ScenarioBounds, ListsAreBoundedAliasesIncluded) {
  std::string rocks = "  rock_list:\n    - &r {x: 3, y: 0, diameter_m: 1, height_m: 0.5}\n";
  for (std::size_t i = 0; i < mer::sim::bounds::kMaxRockList; ++i) rocks += "    - *r\n";
  expect_refused({scenario(kGo, rocks), 5, Kind::out_of_range, "terrain.rock_list"});  // its first item
  // At the bound it loads.
  rocks = "  rock_list:\n    - &r {x: 3, y: 0, diameter_m: 1, height_m: 0.5}\n";
  for (std::size_t i = 1; i < mer::sim::bounds::kMaxRockList; ++i) rocks += "    - *r\n";
  const auto s = parse_scenario(scenario(kGo, rocks), "b.yaml");
  ASSERT_TRUE(s.has_value()) << s.error().text();
  EXPECT_EQ(s->terrain.rock_list.size(), mer::sim::bounds::kMaxRockList);
}

// The generated rocks' mean count is checked at load time, at the key the user wrote (it was a
// run-time error naming kMaxGeneratedRocks).
TEST(ScenarioBounds, GeneratedRockCountIsCheckedAtTheUsersKey) {
  expect_refused({"name: b\nterrain:\n  size_m: [400, 400]\n  rocks: {model: golombek-rapp, k: 0.5}\n"
                  "sequence: [{cmd: CAL_STEERING}]\n",
                  4, Kind::out_of_range, "terrain.rocks.k"});
}

// The simulated rover needs 1 m of field on every side of its start (it was an exit 1 from the
// physics after loading): at the rover's line.
TEST(ScenarioBounds, StartMustBeOneMetreInsideTheField) {
  expect_refused({scenario(kGo, "  origin: [-0.5, -5]\n"), 5, Kind::inconsistent, "rover"});
  expect_refused({"name: b\nterrain:\n  size_m: [1.5, 10]\n  origin: [-0.75, -5]\nrover: {x: 0, y: 0}\n"
                  "sequence: [{cmd: CAL_STEERING}]\n",
                  5, Kind::inconsistent, "rover"});
  const auto s = parse_scenario(scenario(kGo, "  origin: [-1, -5]\n"), "b.yaml");
  EXPECT_TRUE(s.has_value()) << s.error().text();
}

// Messages of the reader: CR line endings were "empty file", deep nesting "bad file".
TEST(ScenarioReader, CarriageReturnLineEndingsAreNamed) {
  const auto s = parse_scenario("name: b\rterrain: {size_m: [20, 10]}\r", "b.yaml");
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().kind, Kind::not_text) << s.error().text();
  EXPECT_EQ(s.error().line, 1);
  // CRLF stays fine.
  const auto crlf = parse_scenario("name: b\r\nterrain: {size_m: [20, 10]}\r\nsequence: [{cmd: CAL_STEERING}]\r\n",
                                   "b.yaml");
  EXPECT_TRUE(crlf.has_value()) << crlf.error().text();
}

TEST(ScenarioReader, DeepNestingIsTooDeep) {
  const auto s = parse_scenario("name: b\nterrain: " + std::string(3000, '[') + std::string(3000, ']') + "\n",
                                "b.yaml");
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().kind, Kind::too_deep) << s.error().text();
  EXPECT_EQ(s.error().line, 2);
}

// A FIFO with no writer used to block the loader forever; a device or socket likewise.
TEST(ScenarioReader, APathThatIsNotARegularFileIsRefusedWithoutBlocking) {
  const std::filesystem::path fifo =
      std::filesystem::path(::testing::TempDir()) / ("mer_fifo_" + std::to_string(::getpid()));
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto s = mer::sim::load_scenario(fifo.string());
  std::filesystem::remove(fifo);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().kind, Kind::unreadable) << s.error().text();
  const auto dev = mer::sim::load_scenario("/dev/zero");
  ASSERT_FALSE(dev.has_value());
  EXPECT_EQ(dev.error().kind, Kind::unreadable) << dev.error().text();
}

}  // namespace
