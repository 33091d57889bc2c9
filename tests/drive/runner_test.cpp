// Whole sols through the real stack: Bullet rover, platform objects, kernel, path selection,
// fault injector, FCL ground truth (runner.hpp). Label `scenario`.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "mer/sim/outputs.hpp"
#include "mer/platform/math.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"
#include "drive_support.hpp"

namespace mer::sim {
namespace {

constexpr double kDeg = math::deg_to_rad(1.0);

RunResult run_text(const std::string& yaml) { return test::run_loaded(parse_scenario(yaml, "<test>")); }

std::string flat(const std::string& sequence, const std::string& faults = "[]") {
  return "name: t\nseed: 3\nprofile: spirit\nterrain: {size_m: [16, 12]}\n"
         "rover: {x: 0, y: 0, heading_deg: 0}\nsol: {start: \"11:00\", tod_limit: \"13:00\"}\n"
         "sequence:\n" + sequence + "faults: " + faults + "\n";
}

TEST(DriveRunner, SameScenarioAndSeedGiveByteIdenticalReportAndTelemetry) {
  const std::string yaml = flat("  - {cmd: ARC, length_m: 0.6, radius_m: 3}\n  - {cmd: TURN_IN_PLACE, by_deg: -20}\n");
  const RunResult a = run_text(yaml);
  const RunResult b = run_text(yaml);
  EXPECT_EQ(report_json_without_timing(a.record), report_json_without_timing(b.record));
  EXPECT_EQ(telemetry_csv(a.record), telemetry_csv(b.record));
  EXPECT_GT(a.record.telemetry.size(), 100U);
}

TEST(DriveRunner, StraightArcEndsWithinCentimetresOfItsLength) {
  const RunResult r = run_text(flat("  - {cmd: ARC, length_m: 2.0}\n"));
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success);
  const Pose6& p = r.record.drive.final_pose_true;
  EXPECT_NEAR(p.x_m, 2.0, 0.05);
  EXPECT_NEAR(p.y_m, 0.0, 0.03);
  EXPECT_NEAR(r.record.drive.odometry_distance_m, 2.0, 0.05);
  EXPECT_LT(r.record.drive.position_error_m, 0.05);
}

TEST(DriveRunner, CurvedArcEndsOnItsCircle) {
  // r = 2 m to the left: centre (0, 2); 1 m of path turns the heading by 0.5 rad.
  const RunResult r = run_text(flat("  - {cmd: ARC, length_m: 1.0, radius_m: 2.0}\n"));
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success);
  const Pose6& p = r.record.drive.final_pose_true;
  EXPECT_NEAR(std::hypot(p.x_m, p.y_m - 2.0), 2.0, 0.05);
  EXPECT_NEAR(p.heading_rad, 0.5, 3.0 * kDeg);
  EXPECT_NEAR(p.x_m, 2.0 * std::sin(0.5), 0.08);
}

TEST(DriveRunner, TurnInPlaceEndsAtItsHeading) {
  const RunResult r = run_text(flat("  - {cmd: TURN_IN_PLACE, by_deg: 90}\n  - {cmd: TURN_IN_PLACE, heading_deg: -45}\n"));
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success);
  ASSERT_EQ(r.record.commands.at(1).outcome, CommandOutcome::success);
  const Pose6& p = r.record.drive.final_pose_true;
  EXPECT_NEAR(p.heading_rad, -45.0 * kDeg, 2.0 * kDeg);
  EXPECT_LT(std::hypot(p.x_m, p.y_m), 0.08);  // about the point between the middle wheels
}

// After a Motion error the motors stop in the detecting cycle, and nothing moves until
// CLEAR_MOTION_ERROR; then driving works again.
TEST(DriveRunner, MotionErrorStopsAtOnceAndLatchesUntilCleared) {
  const RunResult r = run_text(
      flat("  - {cmd: ARC, length_m: 2.0}\n  - {cmd: ARC, length_m: 0.5}\n  - {cmd: WAIT, duration_s: 30}\n"
           "  - {cmd: CLEAR_MOTION_ERROR}\n  - {cmd: ARC, length_m: 0.5}\n",
           "[{at_s: 20, kind: contact_switch, duration_s: 5}]"));
  const RunRecord& rec = r.record;
  ASSERT_EQ(rec.commands.at(0).outcome, CommandOutcome::motion_error);
  EXPECT_EQ(rec.commands.at(0).fault, kernel::FaultType::CSW);
  EXPECT_EQ(rec.commands.at(1).outcome, CommandOutcome::vetoed);
  EXPECT_EQ(rec.commands.at(3).outcome, CommandOutcome::success);
  EXPECT_EQ(rec.commands.at(4).outcome, CommandOutcome::success);
  ASSERT_FALSE(rec.kernel.faults.empty());
  const double t_fault = rec.kernel.faults.front().t_s;
  EXPECT_NEAR(t_fault, 20.125, 0.13);  // detected in the cycle the switch closed
  const double t_clear = rec.commands.at(3).end_s;
  // Position at the fault, and the largest excursion from it until the clear.
  double x0 = 0, y0 = 0, moved = 0;
  bool have = false;
  for (const TelemetryRow& row : rec.telemetry) {
    if (row.t_s < t_fault + 0.126) continue;  // the stop reaches the motors the next physics step
    if (row.t_s > t_clear) break;
    if (!have) {
      x0 = row.true_pose.x_m;
      y0 = row.true_pose.y_m;
      have = true;
    }
    moved = std::max(moved, std::hypot(row.true_pose.x_m - x0, row.true_pose.y_m - y0));
  }
  ASSERT_TRUE(have);
  EXPECT_LT(moved, 0.005) << "the rover moved while latched";
  // The arc in progress stopped short: 20 s at 3.75 cm/s is about 0.6 m after steering.
  EXPECT_LT(rec.steps.at(0).true_distance_m, 1.0);
}

TEST(DriveRunner, BlindGoToWaypointReachesA20mGoalOnRockFreeGround) {
  const RunResult r = run_text(
      "name: goto\nseed: 5\nprofile: spirit\nterrain: {size_m: [30, 16]}\n"
      "rover: {x: 0, y: 0, heading_deg: 30}\nsol: {start: \"11:00\", tod_limit: \"13:00\"}\n"
      "sequence:\n  - {cmd: GO_TO_WAYPOINT, x: 20, y: 3, tolerance_m: 0.5, mode: blind_goto, timeout_s: 3000}\n");
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success) << name(r.record.commands.at(0).outcome);
  const Pose6& p = r.record.drive.final_pose_true;
  EXPECT_LT(std::hypot(p.x_m - 20.0, p.y_m - 3.0), 0.6);
  EXPECT_GT(r.record.drive.steps, 15U);
  // Path selection without terrain assessment: none of them is an autonav step.
  EXPECT_EQ(r.record.drive.autonav_steps, 0U);
  EXPECT_EQ(r.record.safety.hazard_contacts, 0U);
}

// Autonav on rock-free ground: every admitted step was chosen on a goodness map, from stereo
// pairs the navigator processed (one per step, none skipped on a map that cannot prove the
// look-ahead beyond what the cameras saw).
TEST(DriveRunner, AutonavCountsItsStepsAndPairs) {
  const RunResult r = run_text(
      "name: autonav\nseed: 5\nprofile: spirit\nparams: {nav.lookahead_m: 1.5}\nterrain: {size_m: [20, 10]}\n"
      "rover: {x: 0, y: 0, heading_deg: 0}\nsol: {start: \"11:00\", tod_limit: \"13:00\"}\n"
      "sequence:\n  - {cmd: GO_TO_WAYPOINT, x: 5, y: 0, tolerance_m: 0.5, mode: autonav, timeout_s: 3000}\n");
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success) << name(r.record.commands.at(0).outcome);
  EXPECT_GE(r.record.drive.steps, 4U);
  EXPECT_EQ(r.record.drive.autonav_steps, r.record.drive.steps);
  // One assessment (or skip) per step; the pair taken at the goal is released unprocessed.
  EXPECT_EQ(r.record.nav.pairs_processed + r.record.nav.skipped_assessments, r.record.drive.steps);
  EXPECT_GT(r.record.nav.mean_points_per_pair, 10000.0);
  EXPECT_EQ(r.record.nav.no_path_steps, 0U);
  EXPECT_EQ(r.record.safety.hazard_contacts, 0U);
  ASSERT_TRUE(r.record.map.has_value());
}

// The oracle reads the ground's zones, not the kernel's: a real-time KEEPOUT lost on its way to
// the kernel (every CMD->MOBM message dropped) leaves the kernel blind, the rover drives through
// the zone, and the ground truth still counts the entry. With the old oracle (zones copied from
// the kernel's table each cycle) this run reported 0 entries.
TEST(DriveRunner, GroundTruthCountsAnEntryIntoAZoneTheKernelNeverReceived) {
  const std::string yaml = flat("  - {cmd: ARC, length_m: 3.0}\n") +
                           "realtime:\n  - {at_s: 10, cmd: KEEPOUT, add: [{x: 2.8, y: 0.0, radius_m: 0.3}]}\n";
  const std::string lost_fault = "faults:\n  - {at_s: 5, kind: message_loss, target: CMD->MOBM, duration_s: 20}\n";
  const std::string faults_key = "faults: []\n";
  std::string lost = yaml;
  lost.replace(lost.find(faults_key), faults_key.size(), lost_fault);
  const RunResult r = run_text(lost);
  const RunRecord& rec = r.record;
  ASSERT_EQ(rec.commands.size(), 2U);
  EXPECT_EQ(rec.commands[0].outcome, CommandOutcome::success);
  EXPECT_EQ(rec.commands[1].outcome, CommandOutcome::not_run);  // the kernel never had it
  EXPECT_GT(rec.drive.final_pose_true.x_m, 2.8);                // and the rover drove through
  EXPECT_EQ(rec.safety.keepout_entries, 1U);
  ASSERT_EQ(rec.keepouts.size(), 1U);                           // map.png draws the ground's zone
  EXPECT_EQ(rec.keepouts[0].x_m, 2.8);
  // The same sol without the fault: the kernel receives the zone (what it then does about the
  // running arc is the kernel's business; the oracle's count does not depend on it).
  const RunResult kept = run_text(yaml);
  EXPECT_EQ(kept.record.commands[1].outcome, CommandOutcome::success);
}

}  // namespace
}  // namespace mer::sim
