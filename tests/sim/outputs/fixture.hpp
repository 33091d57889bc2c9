// tests/sim/outputs/fixture.hpp — the hand-made RunRecord and small Terrain every writer test
// renders: four commands (one realtime), six steps (one vetoed), 100 telemetry rows, a hazard
// event, a keep-out, a goodness map, and user text that needs escaping.
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "mer/platform/math.hpp"
#include "mer/sim/run_record.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::sim::test {

inline constexpr double kPi = math::kPi;
inline constexpr int kRows = 100;

// Telemetry: the rover goes from (2, 0) towards +x at 0.12 m per row; the estimate runs 1 m to
// its left (+y), so the two paths never share pixels.
inline Pose6 true_pose_at(int i) {
  Pose6 p;
  p.x_m = 2.0 + 0.12 * i;
  p.y_m = 0.0;
  p.z_m = 0.01 * i;
  p.heading_rad = kPi / 2.0 * (i == 0 ? 1.0 : 0.0);  // row 0 heading 90 deg, then 0
  p.roll_rad = 0.01 * i;
  p.pitch_rad = -0.02;
  return p;
}

inline Terrain make_terrain() {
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

inline RunRecord make_record(const Terrain& terrain) {
  RunRecord r;
  r.scenario = "vl1 <script>alert(1)</script> & \"q\"";
  r.scenario_file = "scenarios/vl1.yaml";
  r.seed = 42;
  r.profile = ProfileName::spirit;
  r.version = "0.1.0";
  r.commands = {
      {0, CommandKind::arc, CommandOutcome::success, std::nullopt, std::nullopt, 0.0, 5.5, false, {}},
      {1, CommandKind::go_to_waypoint, CommandOutcome::motion_error, kernel::FaultType::TILT,
       std::nullopt, 5.5, 12.375, false, {}},
      {2, CommandKind::turn_in_place, CommandOutcome::vetoed, std::nullopt,
       kernel::VetoReason::keepout, 12.375, 12.375, false, {}},
      {3, CommandKind::stop_driving, CommandOutcome::success, std::nullopt, std::nullopt, 12.4,
       12.5, true, {}},
  };
  r.drive.odometry_distance_m = 12.25;
  r.drive.true_distance_m = 11.88;
  r.drive.steps = 5;
  r.drive.autonav_steps = 3;
  r.drive.final_pose_true = true_pose_at(kRows - 1);
  r.drive.final_pose_estimated = {13.9, 1.0, 0.0, kPi / 4.0, 0.0, 0.0};
  r.drive.position_error_m = 1.0;
  r.kernel.admitted = 5;
  r.kernel.vetoed = {{kernel::VetoReason::keepout, 1}, {kernel::VetoReason::envelope, 2}};
  r.kernel.faults = {{9.25, kernel::FaultType::TILT, kernel::FaultClass::motion},
                     {11.0, kernel::FaultType::NO_PATH, kernel::FaultClass::goal}};
  r.safety.hazard_contacts = 1;
  r.safety.keepout_entries = 0;
  r.safety.max_tilt_deg = 17.5;
  r.safety.min_clearance_m = 0.125;
  r.safety.events = {{7.0, TruthPart::body, ObstacleKind::rock, 6.0, -3.0}};
  r.visodom = {12, 1, 0.35};
  r.timing = {12.5, 0.5, 25.0, 0.3, 0.1, 0.05, 12500};
  r.timing.render_wall_s = 0.02;
  r.timing.stereo_wall_s = 0.004;
  r.timing.gestalt_wall_s = 0.002;
  r.timing.path_selection_wall_s = 0.001;
  r.nav.modes = {kernel::DrivingMode::autonav, kernel::DrivingMode::guarded};
  r.nav.pairs_processed = 3;
  r.nav.mean_points_per_pair = 15000.5;
  r.nav.assessments = 3;
  r.nav.skipped_assessments = 1;
  r.nav.terrain_steps = 4;
  r.nav.no_path_steps = 1;
  r.nav.guarded_checks = 0;
  r.terrain.area_m2 = terrain.area_m2();
  r.terrain.rocks_total = terrain.rocks().size();
  r.terrain.rocks_by_min_diameter = count_rocks_by_min_diameter(terrain.rocks());
  for (int i = 1; i <= 6; ++i) {
    StepRecord s;
    s.index = i;
    s.t_s = 2.0 * i;
    s.command_index = i <= 2 ? 0 : 1;
    s.kind = i == 4 ? kernel::PrimitiveKind::turn_in_place : kernel::PrimitiveKind::arc;
    s.curvature_per_m = 0.1 * i;
    s.length_m = 2.5;
    s.turn_deg = i == 4 ? 30.0 : 0.0;
    s.admitted = i != 5;
    if (!s.admitted) s.veto = kernel::VetoReason::envelope;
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
    t.kernel_mode = i < kRows - 1 ? kernel::ModeId::moving : kernel::ModeId::stationary;
    if (i < kRows - 1) t.primitive = kernel::PrimitiveKind::arc;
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

// A golden file: tests/sim/outputs/golden/NAME. With MER_UPDATE_GOLDEN=1 in the environment the
// test writes `actual` there instead of comparing (then review the diff and commit it).
inline void expect_golden(const std::string& name, const std::string& actual) {
  const std::string path = std::string(MER_GOLDEN_DIR) + "/" + name;
  if (const char* update = std::getenv("MER_UPDATE_GOLDEN"); update != nullptr && std::string(update) == "1") {
    std::ofstream(path, std::ios::binary) << actual;
    return;
  }
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in.good()) << path << " missing (run with MER_UPDATE_GOLDEN=1 to write it)";
  std::ostringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(actual, ss.str()) << name << " differs from its golden file " << path;
}

}  // namespace mer::sim::test
