// physics_test.cpp — the simulated rover hardware (sim/: RoverPhysics, MotorController, sensors,
// SimHardware) driven through platform::ActuatorFrame as the flight software drives it:
// straight, arc and turn-in-place accuracy, the differential, determinism, a stall fault, loose
// soil, a 15 cm rock, and the IMU on a 20 degree slope. Measured numbers go to stdout.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/geometry.hpp"
#include "mer/sim/sim_hardware.hpp"
#include "sim_drive_support.hpp"

namespace {

using mer::kernel::Motor;
using mer::platform::index;
using namespace mer::sim::test;

TEST(SimPhysics, SettlesLevelOnFlatGroundAndReadsGravity) {
  const Terrain terrain = make_terrain(flat_spec());
  auto hw = make_hardware(terrain, 3.0, 5.0, 0.0);
  ASSERT_TRUE(hw);
  const HardwareFrame in = hw->exchange(ActuatorFrame{});
  const auto& t = hw->truth();
  EXPECT_NEAR(t.p_WR[2], 0.0, 0.01);  // R origin on the ground
  EXPECT_NEAR(t.wheel_centre_W[1][2], kWheelRadius, 0.01);
  ASSERT_TRUE(in.imu.valid);
  EXPECT_NEAR(in.imu.accel_mps2[2], 3.71, 0.02);
  EXPECT_NEAR(in.imu.accel_mps2[0], 0.0, 0.02);
  EXPECT_NEAR(in.imu.rate_rad_per_s[2], 0.0, 1e-3);
  EXPECT_TRUE(in.idd_stowed);
  EXPECT_FALSE(in.contact_switch);
  hw->faults().imu_dropout = true;
  hw->faults().idd_unstowed = true;
  hw->faults().contact_switch = true;
  hw->faults().pot_bad = true;
  const HardwareFrame bad = hw->exchange(ActuatorFrame{});
  EXPECT_FALSE(bad.imu.valid);
  EXPECT_FALSE(bad.idd_stowed);
  EXPECT_TRUE(bad.contact_switch);
  EXPECT_FALSE(bad.steer_pot_valid);
  EXPECT_GT(std::fabs(bad.steer_pot_rad[0]), math::kHalfPi);
}

TEST(SimPhysics, StraightTwoMetreDriveEndsWithinFewCentimetres) {
  const Terrain terrain = make_terrain(flat_spec());
  auto hw = make_hardware(terrain, 3.0, 5.0, 0.0);
  ASSERT_TRUE(hw);
  const auto start = hw->truth();
  const DriveResult r = drive_straight(*hw, 2.0, 480);
  ASSERT_TRUE(r.finished);
  const auto p = progress(start, hw->truth());
  std::printf("straight 2 m: progress %.4f m, lateral %.4f m, heading change %.3f deg, %d cycles, |qL+qR| max %.2e\n",
              p[0], p[1], math::rad_to_deg(yaw_of(hw->truth()) - yaw_of(start)), r.cycles, r.max_differential_rad);
  EXPECT_NEAR(p[0], 2.0, 0.04);
  EXPECT_LT(std::fabs(p[1]), 0.03);
  EXPECT_LT(std::fabs(yaw_of(hw->truth()) - yaw_of(start)), math::deg_to_rad(1.0));
  EXPECT_LT(r.max_differential_rad, 2e-3);
  // 16 rad at 0.3 rad/s = 53.3 s = 427 cycles.
  EXPECT_NEAR(r.cycles, 427, 3);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_NEAR(r.last.motors[k].position_rad, 16.0 + 0.0, 0.05);
}

TEST(SimPhysics, ArcDriveEndsOnItsCircle) {
  const Terrain terrain = make_terrain(flat_spec());
  auto hw = make_hardware(terrain, 3.0, 4.0, 0.0);
  ASSERT_TRUE(hw);
  const mer::platform::MobilityGeometry geometry;
  const double kappa = 0.5, length = 1.0;
  const auto plan = mer::platform::plan_arc(geometry, kappa, length);
  ASSERT_TRUE(plan.has_value());
  const auto start = hw->truth();
  const DriveResult r = drive_plan(*hw, *plan, 300);
  ASSERT_TRUE(r.finished);
  // The turn centre is (0, 1/kappa) in the start frame.
  const double h0 = yaw_of(start);
  const double cx = start.p_WR[0] - std::sin(h0) / kappa, cy = start.p_WR[1] + std::cos(h0) / kappa;
  const auto& end = hw->truth();
  const double radius = std::hypot(end.p_WR[0] - cx, end.p_WR[1] - cy);
  const double turned = yaw_of(end) - h0;
  std::printf("arc k=0.5 L=1: radius %.4f m (2.0), heading change %.3f deg (%.3f), %d cycles\n", radius,
              math::rad_to_deg(turned), math::rad_to_deg(kappa * length), r.cycles);
  EXPECT_NEAR(radius, 1.0 / kappa, 0.05);
  EXPECT_NEAR(turned, kappa * length, math::deg_to_rad(3.0));
}

TEST(SimPhysics, TurnInPlaceReachesItsHeading) {
  const Terrain terrain = make_terrain(flat_spec());
  auto hw = make_hardware(terrain, 5.0, 5.0, 0.3);
  ASSERT_TRUE(hw);
  const mer::platform::MobilityGeometry geometry;
  const double turn = math::deg_to_rad(30.0);
  const auto plan = mer::platform::plan_turn_in_place(geometry, turn);
  ASSERT_TRUE(plan.has_value());
  const auto start = hw->truth();
  const DriveResult r = drive_plan(*hw, *plan, 300);
  ASSERT_TRUE(r.finished);
  const auto& end = hw->truth();
  const double turned = yaw_of(end) - yaw_of(start);
  const double drift = std::hypot(end.p_WR[0] - start.p_WR[0], end.p_WR[1] - start.p_WR[1]);
  std::printf("turn in place 30 deg: turned %.3f deg, origin drift %.4f m, %d cycles\n", math::rad_to_deg(turned), drift,
              r.cycles);
  EXPECT_NEAR(turned, turn, math::deg_to_rad(1.5));
  EXPECT_LT(drift, 0.05);
}

TEST(SimPhysics, SameInputsGiveTheSameStateHash) {
  const Terrain terrain = make_terrain(flat_spec());
  auto a = make_hardware(terrain, 3.0, 5.0, 0.0, 11);
  auto b = make_hardware(terrain, 3.0, 5.0, 0.0, 11);
  auto c = make_hardware(terrain, 3.0, 5.0, 0.0, 11);
  ASSERT_TRUE(a && b && c);
  EXPECT_EQ(a->physics().state_hash(), b->physics().state_hash());
  ActuatorFrame cmd, other;
  for (std::size_t k = 0; k < 6; ++k) {
    cmd.motors[k] = {true, 1.0, 0.3};
    other.motors[k] = {true, 1.0, 0.29};
  }
  for (int i = 0; i < 24; ++i) {
    const HardwareFrame fa = a->exchange(cmd);
    const HardwareFrame fb = b->exchange(cmd);
    c->exchange(other);
    ASSERT_EQ(fa.imu.accel_mps2, fb.imu.accel_mps2);
    ASSERT_EQ(fa.motors[0].current_a, fb.motors[0].current_a);
  }
  EXPECT_EQ(a->physics().state_hash(), b->physics().state_hash());
  EXPECT_NE(a->physics().state_hash(), c->physics().state_hash());
}

TEST(SimPhysics, StallFaultBlocksTheWheelAndReportsStalledAtCurrentLimit) {
  const Terrain terrain = make_terrain(flat_spec());
  auto hw = make_hardware(terrain, 3.0, 5.0, 0.0);
  ASSERT_TRUE(hw);
  const std::size_t lm = index(Motor::wheel_lm);
  hw->faults().stall[lm] = true;
  ActuatorFrame cmd;
  for (std::size_t k = 0; k < 6; ++k) cmd.motors[k] = {true, 5.0, 0.3};
  HardwareFrame in;
  bool stalled_early = false;
  for (int i = 0; i < 8; ++i) {  // 1 s: not yet stalled
    in = hw->exchange(cmd);
    stalled_early = stalled_early || in.motors[lm].stalled;
  }
  EXPECT_FALSE(stalled_early);
  for (int i = 0; i < 8; ++i) in = hw->exchange(cmd);  // 2 s
  const auto& p = hw->controller(lm).params();
  const double limit_a = p.torque_max_nm / (p.kt_nm_per_a * p.gear_ratio * p.gear_efficiency) + p.no_load_current_a;
  std::printf("stall: wheel_lm current %.3f A (limit %.3f A), position %.4f rad; wheel_lf current %.3f A\n",
              in.motors[lm].current_a, limit_a, in.motors[lm].position_rad, in.motors[0].current_a);
  EXPECT_TRUE(in.motors[lm].stalled);
  EXPECT_NEAR(in.motors[lm].current_a, limit_a, 0.05);
  EXPECT_LT(std::fabs(in.motors[lm].position_rad), 0.01);
  EXPECT_FALSE(in.motors[0].stalled);
  EXPECT_GT(in.motors[0].position_rad, 0.4);
  // Overheat: the status bit, and the controller stops driving (no current).
  hw->faults().stall[lm] = false;
  hw->faults().overheat[0] = true;
  in = hw->exchange(cmd);
  EXPECT_TRUE(in.motors[0].overheated);
  EXPECT_EQ(in.motors[0].current_a, 0.0);
}

TEST(SimPhysics, LooseSoilLosesAboutTheSlipFraction) {
  TerrainSpec firm = flat_spec();
  TerrainSpec soft = flat_spec();
  soft.soils.push_back({.x_m = 4.0, .y_m = 5.0, .radius_m = 3.0, .slip = 0.5});
  const Terrain firm_terrain = make_terrain(firm);
  const Terrain soft_terrain = make_terrain(soft);
  double advance[2] = {};
  for (int i = 0; i < 2; ++i) {
    auto hw = make_hardware(i == 0 ? firm_terrain : soft_terrain, 3.0, 5.0, 0.0);
    ASSERT_TRUE(hw);
    const auto start = hw->truth();
    const DriveResult r = drive_straight(*hw, 1.0, 260);
    ASSERT_TRUE(r.finished);
    advance[i] = progress(start, hw->truth())[0];
  }
  std::printf("1 m of wheel travel: firm %.4f m, slip 0.5 patch %.4f m (ratio %.3f)\n", advance[0], advance[1],
              advance[1] / advance[0]);
  EXPECT_NEAR(advance[0], 1.0, 0.03);
  EXPECT_NEAR(advance[1] / advance[0], 0.5, 0.1);
}

TEST(SimPhysics, ClimbsAFifteenCentimetreRock) {
  TerrainSpec spec = flat_spec();
  spec.rock_list.push_back({.x_m = 4.2, .y_m = 5.5, .diameter_m = 0.4, .height_m = 0.15});
  const Terrain terrain = make_terrain(spec);
  auto hw = make_hardware(terrain, 3.0, 5.0, 0.0);
  ASSERT_TRUE(hw);
  const auto start = hw->truth();
  const DriveResult r = drive_straight(*hw, 2.0, 520);
  const auto p = progress(start, hw->truth());
  std::printf("15 cm rock: progress %.4f m, lf/lm/lr rise %.3f/%.3f/%.3f m, peak current lf %.3f A (rf %.3f A), "
              "|qL+qR| max %.2e\n",
              p[0], r.max_wheel_rise_m[0], r.max_wheel_rise_m[1], r.max_wheel_rise_m[2], r.peak_current_a[0],
              r.peak_current_a[3], r.max_differential_rad);
  for (std::size_t k = 0; k < 3; ++k) {
    std::printf("  left wheel %zu climbing: mean current %.3f A, its right twin %.3f A\n", k, r.climbing_mean_a[k],
                r.twin_mean_a[k]);
  }
  ASSERT_TRUE(r.finished);
  EXPECT_GT(p[0], 1.8);
  // Every left wheel went over the dome (not around it); how high depends on its lateral offset.
  EXPECT_GT(r.max_wheel_rise_m[0], 0.12);
  for (std::size_t k = 1; k < 3; ++k) EXPECT_GT(r.max_wheel_rise_m[k], 0.07) << "left wheel " << k;
  EXPECT_LT(r.max_wheel_rise_m[3], 0.03);  // the right side stays on the ground
  // A climbing wheel works harder than its twin on the flat side: with the wheel's own inertia
  // only (no reflected rotor inertia) the joint motors could not deliver more than ~2.5 N m under
  // Bullet's PGS solver, and every wheel drew the same ~0.3 A whatever it did.
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_GT(r.climbing_mean_a[k], 1.3 * r.twin_mean_a[k]) << "left wheel " << k;
    EXPECT_GT(r.climbing_mean_a[k], 0.3) << "left wheel " << k;
  }
  // Nothing reaches the current limit (2.05 A, a stall).
  for (std::size_t k = 0; k < 6; ++k) EXPECT_LT(r.peak_current_a[k], 1.9) << "wheel " << k;
  EXPECT_LT(r.max_differential_rad, 5e-3);
}

TEST(SimPhysics, ImuReadsTheTiltOnATwentyDegreeSlope) {
  TerrainSpec spec = flat_spec();
  spec.slope_deg = 20.0;
  const Terrain terrain = make_terrain(spec);
  for (const double heading : {0.0, math::kHalfPi}) {
    auto hw = make_hardware(terrain, 5.0, 5.0, heading);
    ASSERT_TRUE(hw);
    ActuatorFrame hold;
    HardwareFrame in = hw->exchange(hold);
    const auto p0 = hw->truth().p_WR;
    for (int i = 0; i < 16; ++i) in = hw->exchange(hold);
    const auto& f = in.imu.accel_mps2;
    const double nose_up = std::atan2(f[0], std::hypot(f[1], f[2]));
    const double left_down = std::atan2(-f[1], f[2]);
    const double moved = std::hypot(hw->truth().p_WR[0] - p0[0], hw->truth().p_WR[1] - p0[1]);
    std::printf("20 deg slope, heading %.0f deg: nose up %.3f deg, left side down %.3f deg, |f| %.4f, slid %.4f m in 2 s\n",
                math::rad_to_deg(heading), math::rad_to_deg(nose_up), math::rad_to_deg(left_down), std::hypot(f[0], f[1], f[2]), moved);
    // Uphill is +x: heading 0 is nose up (f_x = +g sin 20), heading 90 deg is left side down.
    EXPECT_NEAR(nose_up, heading == 0.0 ? math::deg_to_rad(20.0) : 0.0, math::deg_to_rad(0.5));
    EXPECT_NEAR(left_down, heading == 0.0 ? 0.0 : math::deg_to_rad(20.0), math::deg_to_rad(0.5));
    EXPECT_NEAR(std::hypot(f[0], f[1], f[2]), 3.71, 0.02);
    // Idle joints are held by position servos: the parked rover stays put (it crept ~5 cm in 2 s
    // nose-up while idle joints were only reset after each step; now < 1 mm).
    EXPECT_LT(moved, 0.005);
  }
}

// Backing up 1 m on flat ground, straight from the start and after a 90 degree turn in place
// (the whole-drive runner's flat-arcs case): the suspension stays level (|bogie| < 3 deg) and the
// rover ends 1 m behind where it started. Regression: with the old wheel loop gain (Kp 8/s) the
// turned rover (heading 0.5 rad + 90 deg, as in scenarios/flat-arcs.yaml) folded a bogie to ~40 deg
// while its corner wheels fought (0.6-1.0 A against 0.15 A in the middle wheels).
TEST(SimPhysics, BacksUpStraightWithoutFoldingABogie) {
  const Terrain terrain = make_terrain(flat_spec());
  for (const bool turn_first : {false, true}) {
    auto hw = make_hardware(terrain, 6.0, 5.0, turn_first ? 0.5 : 0.0);
    ASSERT_TRUE(hw);
    if (turn_first) {
      const mer::platform::MobilityGeometry geometry;
      const auto plan = mer::platform::plan_turn_in_place(geometry, math::kHalfPi);
      ASSERT_TRUE(plan.has_value());
      ASSERT_TRUE(drive_plan(*hw, *plan, 600).finished);
    }
    double max_bogie = 0.0;
    std::array<double, 6> travel{}, rate{};
    travel.fill(-1.0 / kWheelRadius);
    rate.fill(kWheelRate);
    // Straighten the corners at drive.steer_rate_dps (8 deg/s) with the wheels held, as DRIVE
    // does, then roll every wheel back 1 m / r; the bogie angles are tracked every cycle.
    ActuatorFrame cmd;
    HardwareFrame in = hw->exchange(cmd);
    for (std::size_t k = 0; k < 6; ++k) cmd.motors[k] = {true, in.motors[k].position_rad, 0.3};
    for (std::size_t k = 0; k < 4; ++k) cmd.motors[6 + k] = {true, 0.0, 0.14};  // drive.steer_rate_dps 8
    for (int c = 0; c < 120; ++c) {
      in = hw->exchange(cmd);
      max_bogie = std::max({max_bogie, std::fabs(hw->truth().bogie_left_rad), std::fabs(hw->truth().bogie_right_rad)});
      bool all = true;
      for (std::size_t k = 0; k < 4; ++k) all = all && in.motors[6 + k].at_goal;
      if (all) break;
    }
    const auto start = hw->truth();  // corners straight: now back up
    for (std::size_t k = 0; k < 6; ++k) cmd.motors[k] = {true, in.motors[k].position_rad + travel[k], rate[k]};
    bool finished = false;
    for (int c = 0; c < 320 && !finished; ++c) {
      in = hw->exchange(cmd);
      max_bogie = std::max({max_bogie, std::fabs(hw->truth().bogie_left_rad), std::fabs(hw->truth().bogie_right_rad)});
      finished = true;
      for (std::size_t k = 0; k < 6; ++k) finished = finished && hw->controller(k).setpoint_rad() == cmd.motors[k].goal_rad;
    }
    for (int c = 0; c < 8; ++c) {
      in = hw->exchange(cmd);
      max_bogie = std::max({max_bogie, std::fabs(hw->truth().bogie_left_rad), std::fabs(hw->truth().bogie_right_rad)});
    }
    const auto p = progress(start, hw->truth());
    std::printf("back up 1 m%s: progress %.4f m, lateral %.4f m, max |bogie| %.3f deg, currents lf %.2f lm %.2f lr %.2f "
                "rf %.2f rm %.2f rr %.2f A\n",
                turn_first ? " after a 90 deg turn in place" : "", p[0], p[1], math::rad_to_deg(max_bogie),
                in.motors[0].current_a, in.motors[1].current_a, in.motors[2].current_a, in.motors[3].current_a,
                in.motors[4].current_a, in.motors[5].current_a);
    EXPECT_TRUE(finished);
    EXPECT_LT(max_bogie, math::deg_to_rad(3.0));
    for (std::size_t k = 0; k < 6; ++k) EXPECT_LT(in.motors[k].current_a, 0.6) << "wheel " << k << " fighting";
    EXPECT_LT(std::hypot(p[0] + 1.0, p[1]), 0.05);
  }
}

}  // namespace
