// outputs_test.cpp — report.json, telemetry.csv, map.png, report.html, the summary and
// write_outputs, from a hand-made RunRecord and a small generated Terrain.
#include "mer/sim/outputs.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace mer::sim {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr double kPi = std::numbers::pi;
constexpr int kRows = 100;

// Telemetry: the rover goes from (2, 0) towards +x at 0.12 m per row; the estimate runs 1 m to
// its left (+y), so the two paths never share pixels.
Pose6 true_pose_at(int i) {
  Pose6 p;
  p.x_m = 2.0 + 0.12 * i;
  p.y_m = 0.0;
  p.z_m = 0.01 * i;
  p.heading_rad = kPi / 2.0 * (i == 0 ? 1.0 : 0.0);  // row 0 heading 90 deg, then 0
  p.roll_rad = 0.01 * i;
  p.pitch_rad = -0.02;
  return p;
}

Terrain make_terrain() {
  TerrainSpec spec;
  spec.origin_x_m = 0.0;
  spec.origin_y_m = -5.0;
  spec.size_x_m = 20.0;
  spec.size_y_m = 10.0;
  spec.resolution_m = 0.1;
  spec.hills.push_back({10.0, 3.0, 3.0, 0.5});
  spec.rock_list.push_back({6.0, -3.0, 0.8, 0.4, false, RockShape::dome});  // hazardous
  spec.rock_list.push_back({14.0, -3.0, 0.3, 0.15, false, RockShape::dome});
  spec.rock_list.push_back({16.0, 3.5, 0.12, 0.06, false, RockShape::dome});
  spec.rock_list.push_back({3.0, 4.0, 1.2, 0.6, false, RockShape::block});  // hazardous
  auto terrain = generate_terrain(spec, 7);
  EXPECT_TRUE(terrain.has_value());
  return *terrain;
}

RunRecord make_record(const Terrain& terrain) {
  RunRecord r;
  r.scenario = "vl1 <script>alert(1)</script> & \"q\"";
  r.scenario_file = "scenarios/vl1.yaml";
  r.seed = 42;
  r.profile = "spirit";
  r.version = "0.1.0";
  r.commands = {
      {0, "ARC", "success", std::nullopt, std::nullopt, 0.0, 5.5, false},
      {1, "GO_TO_WAYPOINT", "motion_error", std::string("TILT"), std::nullopt, 5.5, 12.375, false},
      {2, "TURN_IN_PLACE", "vetoed", std::nullopt, std::string("KEEPOUT"), 12.375, 12.375, false},
      {3, "STOP_DRIVING", "success", std::nullopt, std::nullopt, 12.4, 12.5, true},
  };
  r.drive.odometry_distance_m = 12.25;
  r.drive.true_distance_m = 11.88;
  r.drive.steps = 5;
  r.drive.autonav_steps = 3;
  r.drive.final_pose_true = true_pose_at(kRows - 1);
  r.drive.final_pose_estimated = {13.9, 1.0, 0.0, kPi / 4.0, 0.0, 0.0};
  r.drive.position_error_m = 1.0;
  r.kernel.admitted = 5;
  r.kernel.vetoed = {{"KEEPOUT", 1}, {"CURVATURE", 2}};
  r.kernel.faults = {{9.25, "TILT", "motion"}, {11.0, "GOAL_UNREACHABLE", "goal"}};
  r.safety.hazard_contacts = 1;
  r.safety.keepout_entries = 0;
  r.safety.max_tilt_deg = 17.5;
  r.safety.min_clearance_m = 0.125;
  r.safety.events = {{7.0, "body", "rock", 6.0, -3.0}};
  r.visodom = {12, 1, 0.35};
  r.timing = {12.5, 0.5, 25.0, 0.3, 0.1, 0.05, 12500};
  r.terrain.area_m2 = terrain.area_m2();
  r.terrain.rocks_total = terrain.rocks().size();
  r.terrain.rocks_by_min_diameter = count_rocks_by_min_diameter(terrain.rocks());
  for (int i = 1; i <= 6; ++i) {
    StepRecord s;
    s.index = i;
    s.t_s = 2.0 * i;
    s.command_index = i <= 2 ? 0 : 1;
    s.kind = i == 4 ? "turn_in_place" : "arc";
    s.curvature_per_m = 0.1 * i;
    s.length_m = 2.5;
    s.turn_deg = i == 4 ? 30.0 : 0.0;
    s.admitted = i != 5;
    s.veto = s.admitted ? "" : "CURVATURE";
    s.end_s = s.t_s + 1.5;
    s.true_distance_m = s.admitted ? 2.4 : 0.0;
    s.odometry_distance_m = s.admitted ? 2.45 : 0.0;
    s.max_tilt_deg = 5.0 + i;
    s.autonav = i >= 3;
    r.steps.push_back(s);
  }
  for (int i = 0; i < kRows; ++i) {
    TelemetryRow t;
    t.t_s = 0.125 * i;
    t.true_pose = true_pose_at(i);
    t.est_pose = {t.true_pose.x_m, t.true_pose.y_m + 1.0, t.true_pose.heading_rad};
    t.tilt_deg = 3.0 + 0.1 * i;
    t.rocker_deg = 1.5;
    t.bogie_left_deg = -2.25;
    t.bogie_right_deg = 2.25;
    for (std::size_t m = 0; m < t.current_a.size(); ++m)
      t.current_a[m] = 0.5 + 0.1 * static_cast<double>(m);
    t.kernel_mode = i < kRows - 1 ? "moving" : "stationary";
    t.primitive = i < kRows - 1 ? "arc" : "";
    r.telemetry.push_back(t);
  }
  r.keepouts = {{12.0, -2.0, 1.0}};
  MapLayer map;
  map.origin_x_m = 0.0;
  map.origin_y_m = -5.0;
  map.cell_m = 1.0;
  map.cols = 20;
  map.rows = 10;
  for (int cy = 0; cy < map.rows; ++cy) {
    for (int cx = 0; cx < map.cols; ++cx) {
      map.goodness.push_back(cx < 10 ? 255 : 0);  // left half safe, right half obstacle
      map.known.push_back(cy < 9 ? 1 : 0);        // top row (y in [4, 5)) unknown
    }
  }
  r.map = map;
  r.messages = {"t=9.3 s: TILT fault", "t=11.0 s: </li><script>x</script>"};
  return r;
}

class OutputsTest : public ::testing::Test {
 protected:
  Terrain terrain = make_terrain();
  RunRecord run = make_record(terrain);
};

// ---- report.json ----------------------------------------------------------------------------

TEST_F(OutputsTest, ReportJsonHasEverySpecFieldInOrderWithTypesAndValues) {
  const std::string text = report_json(run);
  const ordered_json j = ordered_json::parse(text);

  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  const std::vector<std::string> expected = {
      "scenario", "scenario_file", "seed",   "profile", "version", "commands", "drive",   "kernel",
      "safety",   "visodom",       "timing", "terrain", "steps",   "keepouts", "messages"};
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
  EXPECT_EQ(cmds[2]["veto"], "KEEPOUT");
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
  EXPECT_NEAR(d["final_pose_true"]["roll_deg"].get<double>(), 0.99 * 180.0 / kPi, 1e-12);
  EXPECT_NEAR(d["final_pose_true"]["x"].get<double>(), 2.0 + 0.12 * 99, 1e-12);

  const auto& k = j["kernel"];
  EXPECT_EQ(k["admitted"], 5);
  EXPECT_EQ(k["vetoed"]["KEEPOUT"], 1);
  EXPECT_EQ(k["vetoed"]["CURVATURE"], 2);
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
  EXPECT_EQ(j["steps"][4]["veto"], "CURVATURE");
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

TEST(OutputsBase64, Rfc4648Vectors) {
  const auto enc = [](std::string_view s) {
    std::vector<std::uint8_t> b(s.begin(), s.end());
    return base64_encode(b);
  };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foob"), "Zm9vYg==");
  EXPECT_EQ(enc("fooba"), "Zm9vYmE=");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
}

// ---- telemetry.csv --------------------------------------------------------------------------

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (const char c : text) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

TEST_F(OutputsTest, TelemetryCsvHeaderRowsAndFixedFormatting) {
  const std::string csv = telemetry_csv(run);
  ASSERT_FALSE(csv.empty());
  EXPECT_EQ(csv.back(), '\n');
  std::vector<std::string> lines = split(csv.substr(0, csv.size() - 1), '\n');
  ASSERT_EQ(lines.size(), static_cast<std::size_t>(kRows) + 1);
  const std::vector<std::string> header = split(lines[0], ',');
  ASSERT_EQ(header.size(), 26U);
  EXPECT_EQ(header, telemetry_columns());
  EXPECT_EQ(header[0], "t_s");
  EXPECT_EQ(header[14], "current_wheel_lf_a");
  EXPECT_EQ(header[23], "current_steer_rr_a");
  EXPECT_EQ(header[24], "kernel_mode");
  EXPECT_EQ(header[25], "primitive");
  for (std::size_t i = 1; i < lines.size(); ++i) {
    EXPECT_EQ(split(lines[i], ',').size(), 26U) << "row " << i;
  }
  const std::vector<std::string> row0 = split(lines[1], ',');
  EXPECT_EQ(row0[0], "0.000");
  EXPECT_EQ(row0[1], "2.0000");
  EXPECT_EQ(row0[4], "90.000");  // heading in degrees
  EXPECT_EQ(row0[6], "-1.146");  // pitch -0.02 rad
  EXPECT_EQ(row0[8], "1.0000");  // estimated y
  EXPECT_EQ(row0[12], "-2.250");
  EXPECT_EQ(row0[14], "0.500");
  EXPECT_EQ(row0[23], "1.400");
  EXPECT_EQ(row0[24], "moving");
  EXPECT_EQ(row0[25], "arc");
  const std::vector<std::string> last = split(lines.back(), ',');
  EXPECT_EQ(last[0], "12.375");
  EXPECT_EQ(last[24], "stationary");
  EXPECT_EQ(last[25], "");
  EXPECT_EQ(csv, telemetry_csv(run));
}

// ---- map.png --------------------------------------------------------------------------------

cv::Mat decode(const std::vector<std::uint8_t>& png) { return cv::imdecode(png, cv::IMREAD_COLOR); }

bool has_colour_near(const cv::Mat& img, std::array<int, 2> px, const Bgr& c, int radius) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = px[0] + dx;
      const int y = px[1] + dy;
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const auto v = img.at<cv::Vec3b>(y, x);
      if (v[0] == c[0] && v[1] == c[1] && v[2] == c[2]) return true;
    }
  }
  return false;
}

TEST_F(OutputsTest, MapPngHasTheRightSizeAndTheLayers) {
  const MapGeometry g = map_geometry(terrain);
  // 20 m x 10 m: 8 px/m would give 160 px, so it is raised to 400 / 20 = 20 px/m.
  EXPECT_DOUBLE_EQ(g.pixels_per_m, 20.0);
  EXPECT_EQ(g.map_width_px, 400);
  EXPECT_EQ(g.map_height_px, 200);
  EXPECT_GT(g.legend_height_px, 0);

  auto png = map_png(run, terrain);
  ASSERT_TRUE(png.has_value()) << png.error();
  EXPECT_EQ(*png, *map_png(run, terrain));  // deterministic bytes
  const cv::Mat img = decode(*png);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, g.image_width_px());
  EXPECT_EQ(img.cols, 420);
  EXPECT_EQ(img.rows, g.image_height_px());

  // True path: solid, so every interior telemetry point lies on its colour.
  int on_true = 0;
  for (int i = 10; i < 90; ++i) {
    const Pose6 p = true_pose_at(i);
    on_true += has_colour_near(img, g.to_pixel(p.x_m, p.y_m), kMapTruePathBgr, 0) ? 1 : 0;
  }
  EXPECT_EQ(on_true, 80);
  // Estimated path: dashed (9 px on, 7 px off), 1 m (20 px) to the left: along its row about
  // 65 % of the columns carry its colour (the pen's caps shorten the gaps), and there are gaps.
  const auto est_from = g.to_pixel(3.0, 1.0);
  const auto est_to = g.to_pixel(13.0, 1.0);
  int on_est = 0;
  int gaps = 0;
  bool was_on = true;
  for (int x = est_from[0]; x < est_to[0]; ++x) {
    const bool on = has_colour_near(img, {x, est_from[1]}, kMapEstimatedPathBgr, 0) ||
                    has_colour_near(img, {x, est_from[1] - 1}, kMapEstimatedPathBgr, 0) ||
                    has_colour_near(img, {x, est_from[1] + 1}, kMapEstimatedPathBgr, 0);
    on_est += on ? 1 : 0;
    gaps += (was_on && !on) ? 1 : 0;
    was_on = on;
  }
  const int columns = est_to[0] - est_from[0];
  EXPECT_EQ(columns, 200);
  EXPECT_GT(on_est, columns * 4 / 10);
  EXPECT_LT(on_est, columns * 8 / 10);
  EXPECT_GT(gaps, 8);
  // And the true path is not drawn there.
  EXPECT_FALSE(has_colour_near(img, g.to_pixel(8.0, 1.0), kMapTruePathBgr, 2));

  // The hazardous rock at (6, -3) has a red outline 0.4 m (8 px) from its centre.
  EXPECT_TRUE(has_colour_near(img, g.to_pixel(6.0 + 0.4, -3.0), kMapHazardRockBgr, 1));
  // The small rock at (14, -3) (0.15 m high) does not.
  EXPECT_FALSE(has_colour_near(img, g.to_pixel(14.0 + 0.15, -3.0), kMapHazardRockBgr, 2));
  // Keep-out at (12, -2), radius 1 m.
  EXPECT_TRUE(has_colour_near(img, g.to_pixel(12.0, -1.0), kMapKeepoutBgr, 1));

  // Goodness: safe (left half) greenish, obstacle (right half) reddish, unknown (top row) grey.
  const auto at = [&](double x, double y) {
    const auto p = g.to_pixel(x, y);
    return img.at<cv::Vec3b>(p[1], p[0]);
  };
  const cv::Vec3b safe = at(2.5, -4.5);
  const cv::Vec3b obstacle = at(17.5, -4.5);
  const cv::Vec3b unknown = at(17.5, 4.5);
  EXPECT_GT(safe[1], safe[2]);                                 // G > R
  EXPECT_GT(obstacle[2], obstacle[1]);                         // R > G
  EXPECT_LT(std::abs(int{unknown[1]} - int{unknown[2]}), 40);  // no strong hue

  // Without the goodness layer the same place is plain terrain (R > B, tan), not green.
  RunRecord blind = run;
  blind.map.reset();
  const cv::Mat plain = decode(*map_png(blind, terrain));
  const auto p = g.to_pixel(2.5, -4.5);
  const cv::Vec3b tan = plain.at<cv::Vec3b>(p[1], p[0]);
  EXPECT_GT(tan[2], tan[0]);
  EXPECT_NE(tan, safe);
}

TEST_F(OutputsTest, MapPngRejectsAnInconsistentMapLayer) {
  run.map->goodness.pop_back();
  const auto png = map_png(run, terrain);
  ASSERT_FALSE(png.has_value());
  EXPECT_NE(png.error().find("199 goodness"), std::string::npos) << png.error();
}

TEST(OutputsMapGeometry, LargeTerrainIsClampedTo2000PxKeepingAspect) {
  TerrainSpec spec;
  spec.size_x_m = 400.0;
  spec.size_y_m = 100.0;
  spec.resolution_m = 1.0;
  const auto terrain = generate_terrain(spec, 1);
  ASSERT_TRUE(terrain.has_value());
  const MapGeometry g = map_geometry(*terrain);
  EXPECT_DOUBLE_EQ(g.pixels_per_m, 5.0);
  EXPECT_EQ(g.map_width_px, 2000);
  EXPECT_EQ(g.map_height_px, 500);
}

// ---- report.html ----------------------------------------------------------------------------

TEST_F(OutputsTest, ReportHtmlIsSelfContainedAndEscaped) {
  const auto png = map_png(run, terrain);
  ASSERT_TRUE(png.has_value());
  const std::string html = report_html(run, *png);
  EXPECT_EQ(html, report_html(run, *png));
  EXPECT_NE(html.find("data:image/png;base64," + base64_encode(*png) + "\""), std::string::npos);
  std::size_t svgs = 0;
  for (std::size_t pos = html.find("<svg"); pos != std::string::npos;
       pos = html.find("<svg", pos + 1)) {
    ++svgs;
  }
  EXPECT_EQ(svgs, 4U);
  EXPECT_NE(html.find("Tilt"), std::string::npos);
  EXPECT_NE(html.find("Distance per step"), std::string::npos);
  EXPECT_NE(html.find("Path in the plane"), std::string::npos);
  EXPECT_NE(html.find("Motor currents"), std::string::npos);
  // No scripts, no external references; user text escaped.
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos);
  EXPECT_NE(html.find("vl1 &lt;script&gt;alert(1)&lt;/script&gt; &amp; &quot;q&quot;"),
            std::string::npos);
  EXPECT_NE(html.find("&lt;/li&gt;&lt;script&gt;x&lt;/script&gt;"), std::string::npos);
  // Summary and tables carry the numbers and the faults/vetoes with times.
  EXPECT_NE(html.find("motion_error"), std::string::npos);
  EXPECT_NE(html.find("GOAL_UNREACHABLE"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"n\">9.25</td><td>TILT</td>"), std::string::npos);
  EXPECT_NE(html.find("vetoed: CURVATURE"), std::string::npos);
  EXPECT_NE(html.find("<td class=\"n\">10.00</td><td class=\"n\">5</td><td>CURVATURE</td>"),
            std::string::npos);  // the vetoed step, at t = 10 s
  EXPECT_NE(html.find("11.880"), std::string::npos);
  // Bars: 5 admitted steps, 3 of them autonav (green), 2 directed (red).
  std::size_t green = 0;
  for (std::size_t pos = html.find("fill=\"#2e9e44\"><title>step"); pos != std::string::npos;
       pos = html.find("fill=\"#2e9e44\"><title>step", pos + 1)) {
    ++green;
  }
  EXPECT_EQ(green, 3U);
  // Without a map the page says so and carries no data URI.
  const std::string no_map = report_html(run, {});
  EXPECT_EQ(no_map.find("data:image/png"), std::string::npos);
}

// ---- summary --------------------------------------------------------------------------------

TEST_F(OutputsTest, SummaryFitsOneScreenAndNamesTheOutcome) {
  run.scenario = "evil\x1b[2Jname";
  const std::string s = summary_text(run);
  const auto lines = static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  EXPECT_LE(lines, 25U);
  EXPECT_GE(lines, 8U);
  EXPECT_EQ(s.find('\x1b'), std::string::npos);
  EXPECT_NE(s.find("evil?[2Jname"), std::string::npos);
  EXPECT_NE(s.find("motion_error TILT"), std::string::npos);
  EXPECT_NE(s.find("true 11.88 m, odometry 12.25 m"), std::string::npos);
  EXPECT_NE(s.find("1 hazard contacts"), std::string::npos);
  EXPECT_NE(s.find("real-time factor 25.0"), std::string::npos);
  for (int i = 0; i < 30; ++i) run.commands.push_back(run.commands[0]);
  const std::string many = summary_text(run);
  EXPECT_LE(static_cast<std::size_t>(std::count(many.begin(), many.end(), '\n')), 25U);
  EXPECT_NE(many.find("... 26 more"), std::string::npos);
}

// ---- write_outputs --------------------------------------------------------------------------

class OutputsWriteTest : public OutputsTest {
 protected:
  void SetUp() override {
    base = fs::path(::testing::TempDir()) /
           ("mer_outputs_test_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(base);
    fs::create_directories(base);
  }
  void TearDown() override {
    std::error_code ec;
    fs::permissions(base, fs::perms::owner_all, ec);
    fs::remove_all(base, ec);
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  static std::set<std::string> entries(const fs::path& p) {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(p)) out.insert(e.path().filename().string());
    return out;
  }
  fs::path base;
};

TEST_F(OutputsWriteTest, WritesTheFourFilesAndNoTemporaries) {
  const fs::path out = base / "a" / "b" / "out";
  auto ok = write_outputs(run, terrain, out);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(entries(out),
            (std::set<std::string>{"report.json", "telemetry.csv", "map.png", "report.html"}));
  EXPECT_EQ(entries(base / "a" / "b"), (std::set<std::string>{"out"}));  // temp dir gone
  EXPECT_EQ(slurp(out / "report.json"), report_json(run));
  EXPECT_EQ(slurp(out / "telemetry.csv"), telemetry_csv(run));
  const cv::Mat img = cv::imread((out / "map.png").string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, map_geometry(terrain).image_width_px());
  EXPECT_NE(slurp(out / "report.html").find("data:image/png;base64,"), std::string::npos);

  // Again, over the old files, with a trailing slash and another record.
  run.seed = 43;
  ok = write_outputs(run, terrain, out.string() + "/");
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(json::parse(slurp(out / "report.json"))["seed"], 43);
  EXPECT_EQ(entries(base / "a" / "b"), (std::set<std::string>{"out"}));
}

TEST_F(OutputsWriteTest, FailsWhenTheDirectoryCannotBeCreatedAndLeavesNothing) {
  const fs::path blocker = base / "blocker";
  std::ofstream(blocker) << "a regular file";
  const fs::path out = blocker / "out";
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find(out.string()), std::string::npos) << ok.error();
  EXPECT_NE(ok.error().find("Not a directory"), std::string::npos) << ok.error();
  EXPECT_EQ(entries(base), (std::set<std::string>{"blocker"}));
  EXPECT_EQ(slurp(blocker), "a regular file");
}

TEST_F(OutputsWriteTest, FailsBeforeAnyRenameWhenATargetIsADirectory) {
  const fs::path out = base / "out";
  fs::create_directories(out / "report.html");  // cannot be replaced by a file
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find((out / "report.html").string()), std::string::npos) << ok.error();
  EXPECT_EQ(entries(out), (std::set<std::string>{"report.html"}));  // no new file half-set
  EXPECT_EQ(entries(base), (std::set<std::string>{"out"}));         // temp dir gone
}

TEST_F(OutputsWriteTest, FailsInAnUnwritableDirectoryAndLeavesNoFiles) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  const fs::path parent = base / "ro";
  fs::create_directories(parent);
  fs::permissions(parent, fs::perms::owner_read | fs::perms::owner_exec);
  const fs::path out = parent / "out";
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find(out.string()), std::string::npos) << ok.error();
  EXPECT_NE(ok.error().find("Permission denied"), std::string::npos) << ok.error();
  EXPECT_TRUE(entries(parent).empty());
}

// An existing, writable DIR in a parent that refuses new entries: the temporary directory goes
// inside DIR instead, and is gone afterwards. (As root the parent's permissions do not bite, and
// the ordinary path is taken; the outcome checked is the same.)
TEST_F(OutputsWriteTest, ExistingDirectoryInAReadOnlyParentStillWorks) {
  const fs::path parent = base / "ro";
  const fs::path out = parent / "out";
  fs::create_directories(out);
  fs::permissions(parent, fs::perms::owner_read | fs::perms::owner_exec);
  const auto ok = write_outputs(run, terrain, out);
  fs::permissions(parent, fs::perms::owner_all);
  ASSERT_TRUE(ok.has_value()) << ok.error();
  EXPECT_EQ(entries(out),
            (std::set<std::string>{"report.json", "telemetry.csv", "map.png", "report.html"}));
  EXPECT_EQ(entries(parent), (std::set<std::string>{"out"}));
}

TEST_F(OutputsWriteTest, ARenderingErrorWritesNothing) {
  run.map->known.clear();
  const fs::path out = base / "out";
  const auto ok = write_outputs(run, terrain, out);
  ASSERT_FALSE(ok.has_value());
  EXPECT_NE(ok.error().find(out.string()), std::string::npos) << ok.error();
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace mer::sim
