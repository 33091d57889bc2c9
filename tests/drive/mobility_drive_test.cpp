// mobility_drive_test.cpp — the rover behaves like MER through the whole stack (issue 11): the
// scenarios of scenarios/ that show it, run by the real runner (Bullet rover, platform objects,
// kernel, FCL ground truth), checked on what their `expect:` blocks cannot say. Label `scenario`.
//   - a rock taller than a wheel under one wheel line: the hidden truth counts the wheels'
//     contacts, and the reactive layer (SUSPENSION, TILT or MOT) stops the drive before the arc
//     is done; a 20 cm rock is driven over with no hazard;
//   - 2 m up 25 deg: done, with true slip (from the true poses) near DRIVE's slip table;
//   - a start the rover cannot stand on (45 deg): no error, TILT before any motion, and the slide
//     shows in the truth;
//   - an hour parked: the pose holds, the odometry does not move, no drive current.
// Truth comes from the world (true poses, GroundTruth), never from flight-software state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mer/platform/drive_tables.hpp"
#include "mer/platform/geometry.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"
#include "drive_support.hpp"

namespace mer::sim {
namespace {

constexpr double kDeg = math::deg_to_rad(1.0);

RunResult run_file(const std::string& name) {
  return test::run_loaded(load_scenario(std::string(MER_SCENARIO_DIR) + "/" + name));
}

double moved_m(const Pose6& a, const Pose6& b) { return std::hypot(a.x_m - b.x_m, a.y_m - b.y_m, a.z_m - b.z_m); }

TEST(MobilityDrive, ARockTallerThanAWheelIsAHazardAndTheReactiveLayerStopsTheDrive) {
  const RunResult r = run_file("tall-rock.yaml");
  const RunRecord& rec = r.record;
  ASSERT_EQ(rec.commands.at(0).outcome, CommandOutcome::motion_error);
  ASSERT_FALSE(rec.kernel.faults.empty());
  const kernel::FaultType f = rec.kernel.faults.front().type;
  EXPECT_TRUE(f == kernel::FaultType::SUSPENSION || f == kernel::FaultType::TILT || f == kernel::FaultType::MOT);
  ASSERT_GE(rec.safety.hazard_contacts, 1U);
  EXPECT_EQ(rec.safety.events.front().what, ObstacleKind::rock);
  EXPECT_LE(rec.safety.events.front().t_s, rec.kernel.faults.front().t_s);
  EXPECT_LT(rec.drive.true_distance_m, 2.0);  // stopped on the rock, short of the 3 m
  std::printf("tall rock: first contact %.1f s (%s), %s at %.1f s, %llu contacts, %.2f m driven\n",
              rec.safety.events.front().t_s, std::string(name(rec.safety.events.front().part)).c_str(),
              std::string(kernel::name(f)).c_str(), rec.kernel.faults.front().t_s,
              static_cast<unsigned long long>(rec.safety.hazard_contacts), rec.drive.true_distance_m);
}

TEST(MobilityDrive, ATwentyCentimetreRockIsDrivenOverWithoutAHazard) {
  const RunResult r = run_file("rock-climb-20cm.yaml");
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success);
  EXPECT_EQ(r.record.safety.hazard_contacts, 0U);
  EXPECT_GT(r.record.drive.final_pose_true.x_m, 2.5);
  double max_tilt = 0.0;
  for (const TelemetryRow& t : r.record.telemetry) max_tilt = std::max(max_tilt, t.tilt_deg);
  EXPECT_GT(max_tilt, 4.0);  // it went over the rock, not around it
}

TEST(MobilityDrive, TwoMetresUpTwentyFiveDegreesSlipNearTheSlipTable) {
  const RunResult r = run_file("slope-25.yaml");
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success);
  const Pose6 start = r.record.telemetry.front().true_pose;
  const double travelled = moved_m(start, r.record.drive.final_pose_true);
  const double slip = 1.0 - travelled / r.record.drive.odometry_distance_m;
  const auto tables = platform::make_default_tables(platform::MobilityGeometry{});
  const double table = *platform::interpolate(tables.slip_vs_tilt, 25.0 * kDeg);
  std::printf("25 deg: odometry %.3f m, true %.3f m up the slope, slip %.3f (table %.3f)\n",
              r.record.drive.odometry_distance_m, travelled, slip, table);
  EXPECT_NEAR(r.record.drive.odometry_distance_m, 2.0, 0.02);
  EXPECT_NEAR(slip, table, 0.04);
}

TEST(MobilityDrive, AStartTheRoverCannotStandOnIsNoErrorAndTiltStopsItBeforeAnyMotion) {
  const RunResult r = run_file("steep-start.yaml");
  const RunRecord& rec = r.record;
  ASSERT_EQ(rec.commands.at(0).outcome, CommandOutcome::motion_error);
  ASSERT_FALSE(rec.kernel.faults.empty());
  EXPECT_EQ(rec.kernel.faults.front().type, kernel::FaultType::TILT);
  EXPECT_LT(rec.kernel.faults.front().t_s, 1.0);
  EXPECT_LT(rec.drive.odometry_distance_m, 0.01);  // no wheel turned ...
  EXPECT_GT(rec.drive.true_distance_m, 0.1);       // ... and the rover slid: the world says so
}

TEST(MobilityDrive, AnHourParkedHoldsThePoseWithoutOdometryOrDriveCurrent) {
  const RunResult r = run_file("park-1h.yaml");
  ASSERT_EQ(r.record.commands.at(0).outcome, CommandOutcome::success);
  const Pose6 start = r.record.telemetry.front().true_pose;
  const Pose6& end = r.record.drive.final_pose_true;
  double current = 0.0;
  for (const TelemetryRow& t : r.record.telemetry) {
    for (std::size_t k = 0; k < kernel::kDriveMotorCount; ++k) current = std::max(current, t.current_a[k]);
  }
  std::printf("1 h parked: moved %.2e m, turned %.2e deg, odometry %.2e m, max drive current %.3f A, %llu steps\n",
              moved_m(start, end), std::fabs(end.heading_rad - start.heading_rad) / kDeg,
              r.record.drive.odometry_distance_m, current,
              static_cast<unsigned long long>(r.record.timing.physics_steps));
  EXPECT_LT(moved_m(start, end), 0.005);
  EXPECT_LT(std::fabs(end.heading_rad - start.heading_rad), 0.2 * kDeg);
  EXPECT_LT(r.record.drive.odometry_distance_m, 0.005);
  EXPECT_EQ(current, 0.0);
}

}  // namespace
}  // namespace mer::sim
