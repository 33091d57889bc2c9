// report_json_test.cpp — report.json (outputs/report_json.hpp): every SPEC.md field with its
// type and value, key order, the layout and the bytes (a golden file), determinism, the number
// rule and the string escaping.
#include "mer/sim/outputs/report_json.hpp"

#include <cstdlib>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fixture.hpp"

namespace mer::sim::test {
namespace {

using nlohmann::json;
using nlohmann::ordered_json;

TEST_F(OutputsTest, ReportJsonHasEverySpecFieldInOrderWithTypesAndValues) {
  const std::string text = report_json(run);
  const ordered_json j = ordered_json::parse(text);

  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const std::vector<std::string> expected = {
      "scenario", "scenario_file", "seed",   "profile", "version", "commands", "drive",   "kernel",
      "safety",   "visodom",       "nav",    "timing", "terrain", "steps",   "keepouts", "messages"};
  EXPECT_EQ(keys, expected);

  EXPECT_EQ(j["scenario"], run.scenario);  // round-trips through the escaping
  EXPECT_TRUE(j["seed"].is_number_unsigned());
  EXPECT_EQ(j["seed"].get<std::uint64_t>(), 42U);
  EXPECT_EQ(j["profile"], "spirit");
  EXPECT_EQ(j["version"], "0.1.0");

  const auto& cmds = j["commands"];
  ASSERT_EQ(cmds.size(), 4U);
  for (const auto& c : cmds) {
    for (const char* k :
         {"index", "cmd", "outcome", "fault", "start_s", "end_s", "veto", "realtime"}) {
      EXPECT_TRUE(c.contains(k)) << k;
    }
    EXPECT_TRUE(c["index"].is_number_integer());
    EXPECT_TRUE(c["start_s"].is_number());
  }
  EXPECT_TRUE(cmds[0]["fault"].is_null());
  EXPECT_EQ(cmds[1]["fault"], "TILT");
  EXPECT_EQ(cmds[1]["outcome"], "motion_error");
  EXPECT_DOUBLE_EQ(cmds[1]["end_s"].get<double>(), 12.375);
  EXPECT_EQ(cmds[2]["veto"], "keepout");
  EXPECT_EQ(cmds[3]["realtime"], true);

  const auto& d = j["drive"];
  EXPECT_DOUBLE_EQ(d["odometry_distance_m"].get<double>(), 12.25);
  EXPECT_DOUBLE_EQ(d["true_distance_m"].get<double>(), 11.88);
  EXPECT_EQ(d["steps"], 5);
  EXPECT_EQ(d["autonav_steps"], 3);
  EXPECT_DOUBLE_EQ(d["position_error_m"].get<double>(), 1.0);
  for (const char* pose : {"final_pose_true", "final_pose_estimated"}) {
    std::vector<std::string> pk;
    for (const auto& [k, v] : d[pose].items()) {
      pk.push_back(k);
      EXPECT_TRUE(v.is_number()) << pose << "." << k;
    }
    EXPECT_EQ(pk,
              (std::vector<std::string>{"x", "y", "z", "heading_deg", "roll_deg", "pitch_deg"}));
  }
  EXPECT_DOUBLE_EQ(d["final_pose_estimated"]["heading_deg"].get<double>(), 45.0);
  EXPECT_NEAR(d["final_pose_true"]["roll_deg"].get<double>(), math::rad_to_deg(0.99), 1e-12);
  EXPECT_NEAR(d["final_pose_true"]["x"].get<double>(), 2.0 + 0.12 * 99, 1e-12);

  const auto& k = j["kernel"];
  EXPECT_EQ(k["admitted"], 5);
  EXPECT_EQ(k["vetoed"]["keepout"], 1);
  EXPECT_EQ(k["vetoed"]["envelope"], 2);
  std::vector<std::string> reasons;  // in name order
  for (const auto& [reason, count] : k["vetoed"].items()) reasons.push_back(reason);
  EXPECT_EQ(reasons, (std::vector<std::string>{"envelope", "keepout"}));
  ASSERT_EQ(k["faults"].size(), 2U);
  EXPECT_DOUBLE_EQ(k["faults"][0]["t_s"].get<double>(), 9.25);
  EXPECT_EQ(k["faults"][0]["type"], "TILT");
  EXPECT_EQ(k["faults"][0]["class"], "motion");
  EXPECT_EQ(k["faults"][1]["class"], "goal");

  const auto& s = j["safety"];
  EXPECT_EQ(s["hazard_contacts"], 1);
  EXPECT_EQ(s["keepout_entries"], 0);
  EXPECT_DOUBLE_EQ(s["max_tilt_deg"].get<double>(), 17.5);
  EXPECT_DOUBLE_EQ(s["min_clearance_m"].get<double>(), 0.125);
  ASSERT_EQ(s["events"].size(), 1U);
  EXPECT_EQ(s["events"][0]["part"], "body");

  EXPECT_EQ(j["visodom"]["updates"], 12);
  EXPECT_EQ(j["visodom"]["failures"], 1);
  EXPECT_DOUBLE_EQ(j["visodom"]["max_slip"].get<double>(), 0.35);

  const auto& n = j["nav"];
  EXPECT_EQ(n["modes"], (std::vector<std::string>{"autonav", "guarded"}));
  EXPECT_EQ(n["stereo_pairs_processed"], 3);
  EXPECT_DOUBLE_EQ(n["mean_xyz_points_per_pair"].get<double>(), 15000.5);
  EXPECT_EQ(n["skipped_assessments"], 1);
  EXPECT_EQ(n["no_path_steps"], 1);
  EXPECT_DOUBLE_EQ(j["timing"]["stereo_wall_s"].get<double>(), 0.004);
  EXPECT_DOUBLE_EQ(j["timing"]["gestalt_wall_s"].get<double>(), 0.002);
  EXPECT_DOUBLE_EQ(j["timing"]["path_selection_wall_s"].get<double>(), 0.001);

  EXPECT_DOUBLE_EQ(j["timing"]["sim_time_s"].get<double>(), 12.5);
  EXPECT_DOUBLE_EQ(j["timing"]["wall_time_s"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(j["timing"]["real_time_factor"].get<double>(), 25.0);
  EXPECT_EQ(j["timing"]["physics_steps"], 12500);

  const auto& t = j["terrain"];
  EXPECT_DOUBLE_EQ(t["area_m2"].get<double>(), 200.0);
  EXPECT_EQ(t["rocks_total"], 4);
  std::vector<std::string> dk;
  for (const auto& [key, v] : t["rocks_by_min_diameter_m"].items()) dk.push_back(key);
  EXPECT_EQ(dk, (std::vector<std::string>{"0.1", "0.2", "0.35", "0.5", "1.0"}));
  // Diameters 0.8, 0.3, 0.12, 1.2.
  EXPECT_EQ(t["rocks_by_min_diameter_m"]["0.1"], 4);
  EXPECT_EQ(t["rocks_by_min_diameter_m"]["0.2"], 3);
  EXPECT_EQ(t["rocks_by_min_diameter_m"]["0.35"], 2);
  EXPECT_EQ(t["rocks_by_min_diameter_m"]["0.5"], 2);
  EXPECT_EQ(t["rocks_by_min_diameter_m"]["1.0"], 1);

  ASSERT_EQ(j["steps"].size(), 6U);
  EXPECT_EQ(j["steps"][4]["admitted"], false);
  EXPECT_EQ(j["steps"][4]["veto"], "envelope");
  EXPECT_TRUE(j["steps"][0]["veto"].is_null());
  EXPECT_EQ(j["steps"][3]["kind"], "turn_in_place");
  EXPECT_DOUBLE_EQ(j["steps"][3]["turn_deg"].get<double>(), 30.0);
  EXPECT_EQ(j["keepouts"][0]["radius_m"], 1.0);
  EXPECT_EQ(j["messages"][1], run.messages[1]);
}

TEST_F(OutputsTest, ReportJsonIsByteIdenticalAndTimingIsTheOnlyDifference) {
  EXPECT_EQ(report_json(run), report_json(run));
  RunRecord other = run;
  other.timing.wall_time_s = 9.75;
  other.timing.real_time_factor = 1.28;
  EXPECT_NE(report_json(run), report_json(other));
  EXPECT_EQ(report_json_without_timing(run), report_json_without_timing(other));
  const json j = json::parse(report_json_without_timing(run));
  EXPECT_FALSE(j.contains("timing"));
  EXPECT_TRUE(j.contains("terrain"));
}

TEST_F(OutputsTest, NonFiniteNumbersBecomeNull) {
  run.safety.min_clearance_m = std::numeric_limits<double>::quiet_NaN();
  run.drive.position_error_m = std::numeric_limits<double>::infinity();
  run.timing.real_time_factor = -std::numeric_limits<double>::infinity();
  const std::string text = report_json(run);
  EXPECT_EQ(text.find("nan"), std::string::npos);
  EXPECT_EQ(text.find("inf"), std::string::npos);
  const json j = json::parse(text);
  EXPECT_TRUE(j["safety"]["min_clearance_m"].is_null());
  EXPECT_TRUE(j["drive"]["position_error_m"].is_null());
  EXPECT_TRUE(j["timing"]["real_time_factor"].is_null());
  EXPECT_DOUBLE_EQ(j["safety"]["max_tilt_deg"].get<double>(), 17.5);
}

TEST(OutputsJsonNumber, ShortestRoundTripRule) {
  EXPECT_EQ(json_number(0.1), "0.1");
  EXPECT_EQ(json_number(-0.0), "0.0");
  EXPECT_EQ(json_number(1.0), "1.0");
  EXPECT_EQ(json_number(-250.0), "-250.0");
  EXPECT_EQ(json_number(1e300), "1e+300");
  EXPECT_EQ(json_number(12.5), "12.5");
  EXPECT_EQ(json_number(1e-7), "1e-07");
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  std::mt19937_64 engine(1234);
  for (int i = 0; i < 2000; ++i) {
    const double v = (draw_uniform01(engine) - 0.5) * std::pow(10.0, i % 20 - 10);
    const std::string s = json_number(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
    EXPECT_TRUE(json::accept(s)) << s;
  }
}

TEST(OutputsJsonEscape, ControlCharactersAndInvalidUtf8) {
  EXPECT_EQ(json_escape("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
  const std::string bad = std::string("ok \xC3\xA9 \xFF\xC3") + "end";  // é, then invalid bytes
  const std::string text = json_escape(bad);
  const json j = json::parse(text);  // nlohmann rejects invalid UTF-8
  EXPECT_EQ(j.get<std::string>(),
            "ok \xC3\xA9 \xEF\xBF\xBD\xEF\xBF\xBD"
            "end");
}

// The whole text, byte for byte: the layout (one line per command, step, fault, event and
// keep-out; poses and the diameter classes inline), the key order and the number spellings.
TEST_F(OutputsTest, ReportJsonMatchesItsGoldenFile) {
  expect_golden("report.json", report_json(run));
}

TEST(OutputsJsonLayout, EmptyListsAndObjectsAreWrittenAsBrackets) {
  RunRecord empty;
  empty.scenario = "e";
  const std::string text = report_json_without_timing(empty);
  EXPECT_NE(text.find("\"commands\": [],"), std::string::npos) << text;
  EXPECT_NE(text.find("\"vetoed\": {},"), std::string::npos) << text;
  EXPECT_NE(text.find("\"messages\": []\n}\n"), std::string::npos) << text;
  EXPECT_TRUE(json::accept(text));
}

}  // namespace
}  // namespace mer::sim::test
