// mobility_test.cpp — the simulated rover behaves like MER (issue 11), at the hardware boundary
// (SimHardware driven through platform::ActuatorFrame the way MOT drives it):
//   - it climbs a rock under one wheel line up to a wheel diameter (25 cm), the climbing wheel
//     drawing more current than its twin on the flat side, and the hidden truth counts no hazard;
//     a taller rock is a hazard contact and folds a bogie past the kernel's SUSPENSION limit;
//   - 2 m straight up, down and across 0–25 deg slopes completes, with true slip that grows with
//     the slope uphill (beside DRIVE's slip table), a small skid downhill and none across;
//   - parked (every motor idle, as MOT leaves them) it holds its pose for an hour to well under
//     5 mm and 0.2 deg, draws no current, and its odometry does not move;
//   - at rest the world is frozen and resumes bit for bit, however long the rest;
//   - straightening the corners after a turn in place does not roll the held wheels;
//   - starts it cannot settle on are not errors.
// Truth comes from the world (true state, GroundTruth over the terrain and rocks), never from the
// flight software. Measured numbers go to stdout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/drive_tables.hpp"
#include "mer/platform/geometry.hpp"
#include "mer/sim/ground_truth.hpp"
#include "mer/sim/sim_hardware.hpp"
#include "sim_drive_support.hpp"

namespace {

using mer::sim::GroundTruth;
using mer::sim::RockShape;
using namespace mer::sim::test;

constexpr double kDeg = math::deg_to_rad(1.0);

double tilt_of(const TrueRoverState& s) { return math::tilt_rad(quat_of(s)); }

bool finite_state(const TrueRoverState& s) {
  bool ok = std::isfinite(s.p_WR[0]) && std::isfinite(s.p_WR[1]) && std::isfinite(s.p_WR[2]);
  for (const double q : s.q_WR) ok = ok && std::isfinite(q);
  return ok;
}

// A dome of height h and diameter d whose near rim is 0.35 m ahead of the left front wheel of a
// rover at (3, 5) heading +x.
TerrainSpec rock_ahead_of_left_wheels(double h, double d) {
  TerrainSpec spec = flat_spec();
  spec.rock_list.push_back({.x_m = 3.0 + 0.625 + 0.125 + 0.35 + 0.5 * d, .y_m = 5.5, .diameter_m = d, .height_m = h});
  return spec;
}

TEST(SimMobility, ClimbsARockUpToAWheelDiameterAndTheClimbingWheelWorksHardest) {
  const mer::sim::RoverModel model;
  for (const double h : {0.20, 0.25}) {
    const Terrain terrain = make_terrain(rock_ahead_of_left_wheels(h, 2.0 * h));
    auto hw = make_hardware(terrain, 3.0, 5.0, 0.0);
    ASSERT_TRUE(hw);
    GroundTruth truth(terrain, model, 0.01);
    const auto start = hw->truth();
    const DriveResult r = drive_straight(*hw, 3.0, 720, [&](SimHardware& h_w) { truth.observe(h_w.truth()); });
    const auto p = progress(start, hw->truth());
    std::printf("%.2f m rock: progress %.3f m of 3, left rise %.3f/%.3f/%.3f m, max bogie %.1f deg, hazard contacts %d\n",
                h, p[0], r.max_wheel_rise_m[0], r.max_wheel_rise_m[1], r.max_wheel_rise_m[2], r.max_bogie_rad / kDeg,
                static_cast<int>(truth.record().hazard_contacts));
    for (std::size_t k = 0; k < 3; ++k) {
      std::printf("  left wheel %zu climbing: %.3f A, its right twin %.3f A\n", k, r.climbing_mean_a[k], r.twin_mean_a[k]);
    }
    ASSERT_TRUE(r.finished);
    EXPECT_FALSE(r.stalled);
    EXPECT_GT(p[0], 2.5);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_GT(r.max_wheel_rise_m[k], 0.9 * h) << "left wheel " << k << " went over the top";
      EXPECT_GT(r.climbing_mean_a[k], 1.3 * r.twin_mean_a[k]) << "left wheel " << k;
    }
    for (std::size_t k = 3; k < 6; ++k) EXPECT_LT(r.max_wheel_rise_m[k], 0.03) << "right wheel " << k;
    // Not taller than the step limit (a wheel diameter): driving over it is no hazard.
    EXPECT_EQ(truth.record().hazard_contacts, 0);
  }
}

TEST(SimMobility, ARockTallerThanAWheelIsAHazardAndFoldsABogiePastTheSuspensionLimit) {
  const mer::sim::RoverModel model;
  const Terrain terrain = make_terrain(rock_ahead_of_left_wheels(0.35, 0.7));
  auto hw = make_hardware(terrain, 3.0, 5.0, 0.0);
  ASSERT_TRUE(hw);
  GroundTruth truth(terrain, model, 0.01);
  const DriveResult r = drive_straight(*hw, 3.0, 720, [&](SimHardware& h_w) { truth.observe(h_w.truth()); });
  std::printf("0.35 m rock: max bogie %.1f deg, hazard contacts %d (first: %s on a %s)\n", r.max_bogie_rad / kDeg,
              static_cast<int>(truth.record().hazard_contacts),
              truth.record().events.empty() ? "-" : std::string(name(truth.record().events.front().part)).c_str(),
              truth.record().events.empty() ? "-" : std::string(name(truth.record().events.front().what)).c_str());
  // The hidden truth sees the wheel touch a rock taller than the step limit ...
  ASSERT_GE(truth.record().hazard_contacts, 1);
  EXPECT_EQ(truth.record().events.front().what, mer::sim::ObstacleKind::rock);
  // ... and the suspension goes past the kernel's default 30 deg bogie limit (SUSPENSION stops
  // such a drive; the closed loop is tested in tests/sim/mobility_scenario_test.cpp).
  EXPECT_GT(r.max_bogie_rad, 30.0 * kDeg);
}

TEST(SimMobility, SlopesUpDownAndAcrossSlipGrowsWithTheSlope) {
  const auto tables = mer::platform::make_default_tables(mer::platform::MobilityGeometry{});
  double previous_up = -1.0;
  std::printf("slope  direction  true slip  slip table  heading change  lateral\n");
  for (const double slope_deg : {0.0, 10.0, 20.0, 25.0}) {
    TerrainSpec spec = flat_spec();
    spec.slope_deg = slope_deg;
    const Terrain terrain = make_terrain(spec);
    for (const double heading_deg : {0.0, 180.0, 90.0}) {
      if (slope_deg == 0.0 && heading_deg != 0.0) continue;
      const double x0 = heading_deg == 180.0 ? 8.0 : (heading_deg == 90.0 ? 6.0 : 3.0);
      const double y0 = heading_deg == 90.0 ? 3.0 : 5.0;
      auto hw = make_hardware(terrain, x0, y0, heading_deg * kDeg);
      ASSERT_TRUE(hw);
      const auto start = hw->truth();
      const DriveResult r = drive_straight(*hw, 2.0, 600);
      ASSERT_TRUE(r.finished) << slope_deg << " deg, heading " << heading_deg;
      const auto& end = hw->truth();
      const double travelled = std::hypot(end.p_WR[0] - start.p_WR[0], end.p_WR[1] - start.p_WR[1], end.p_WR[2] - start.p_WR[2]);
      const double slip = 1.0 - travelled / 2.0;  // true slip: from the world, over 2 m of wheel travel
      const double table = *mer::platform::interpolate(tables.slip_vs_tilt, slope_deg * kDeg);
      const double turned = (yaw_of(end) - yaw_of(start)) / kDeg;
      const double lateral = progress(start, end)[1];
      const char* dir = heading_deg == 0.0 ? "up" : (heading_deg == 180.0 ? "down" : "across");
      std::printf("%4.0f   %-9s  %8.3f   %9.3f   %12.2f   %7.3f\n", slope_deg, dir, slip, table, turned, lateral);
      EXPECT_LT(std::fabs(turned), 1.0);
      if (heading_deg == 0.0) {
        EXPECT_NEAR(slip, table, 0.03) << slope_deg << " deg up";
        EXPECT_GT(slip, previous_up) << "slip grows with the slope";
        previous_up = slip;
      } else if (heading_deg == 180.0) {
        EXPECT_LT(slip, 0.005) << slope_deg << " deg down: no forward slip, a small skid";
        EXPECT_GT(slip, -0.15) << slope_deg << " deg down";
      } else {
        EXPECT_LT(std::fabs(slip), 0.01) << slope_deg << " deg across";
        EXPECT_LT(std::fabs(lateral), 0.05) << slope_deg << " deg across";
      }
    }
  }
}

// What MOT commands while nothing moves: every motor idle (enabled = false), hence locked.
TEST(SimMobility, AParkedRoverHoldsItsPoseForAnHourAndDrawsNoCurrent) {
  for (const double slope_deg : {0.0, 20.0}) {
    TerrainSpec spec = flat_spec();
    spec.slope_deg = slope_deg;
    const Terrain terrain = make_terrain(spec);
    for (const double heading_deg : {0.0, 90.0}) {
      if (slope_deg == 0.0 && heading_deg != 0.0) continue;
      auto hw = make_hardware(terrain, 5.0, 5.0, heading_deg * kDeg);
      ASSERT_TRUE(hw);
      const mer::platform::ActuatorFrame idle;
      HardwareFrame in = hw->exchange(idle);
      const auto start = hw->truth();
      const auto encoders = in.motors;
      double max_current = 0.0;
      for (int c = 0; c < 3600 * 8; ++c) {  // one hour
        in = hw->exchange(idle);
        for (std::size_t k = 0; k < 10; ++k) max_current = std::max(max_current, in.motors[k].current_a);
      }
      const auto& end = hw->truth();
      const double moved = std::hypot(end.p_WR[0] - start.p_WR[0], end.p_WR[1] - start.p_WR[1], end.p_WR[2] - start.p_WR[2]);
      const double turned = std::fabs(yaw_of(end) - yaw_of(start)) / kDeg;
      const double tilted = std::fabs(tilt_of(end) - tilt_of(start)) / kDeg;
      double wheel_travel_m = 0.0;
      for (std::size_t k = 0; k < 6; ++k) {
        wheel_travel_m = std::max(wheel_travel_m, std::fabs(in.motors[k].position_rad - encoders[k].position_rad) * kWheelRadius);
      }
      std::printf("parked 1 h on %.0f deg (heading %.0f): moved %.2e m, turned %.2e deg, tilt change %.2e deg, "
                  "wheel encoders %.2e m, max current %.3f A, physics steps skipped %llu\n",
                  slope_deg, heading_deg, moved, turned, tilted, wheel_travel_m, max_current,
                  static_cast<unsigned long long>(hw->physics().skipped_steps()));
      EXPECT_LT(moved, 0.005);
      EXPECT_LT(turned, 0.2);
      EXPECT_LT(tilted, 0.2);
      EXPECT_LT(wheel_travel_m, 0.005);  // odometry: no phantom distance
      EXPECT_EQ(max_current, 0.0);
      EXPECT_TRUE(hw->physics().resting());
    }
  }
}

// Parks for `rest_cycles`, then drives 0.5 m; returns the physics state hash after the drive and
// checks the hash does not change while the rover rests.
std::uint64_t park_then_drive(const Terrain& terrain, int rest_cycles, bool& hash_constant_at_rest) {
  auto hw = make_hardware(terrain, 3.0, 5.0, 0.0, 11);
  if (!hw) return 0;
  const mer::platform::ActuatorFrame idle;
  std::uint64_t rest_hash = 0;
  hash_constant_at_rest = true;
  for (int c = 0; c < rest_cycles; ++c) {
    hw->exchange(idle);
    if (hw->physics().resting()) {
      if (rest_hash == 0) rest_hash = hw->physics().state_hash();
      hash_constant_at_rest = hash_constant_at_rest && hw->physics().state_hash() == rest_hash;
    }
  }
  drive_straight(*hw, 0.5, 200);
  EXPECT_FALSE(hw->physics().resting());
  return hw->physics().state_hash();
}

TEST(SimMobility, RestFreezesTheWorldAndResumesBitIdenticallyHoweverLong) {
  const Terrain terrain = make_terrain(flat_spec());
  bool constant_a = false, constant_b = false, constant_c = false;
  const std::uint64_t a = park_then_drive(terrain, 40, constant_a);
  const std::uint64_t b = park_then_drive(terrain, 40, constant_b);
  const std::uint64_t c = park_then_drive(terrain, 400, constant_c);
  EXPECT_TRUE(constant_a && constant_b && constant_c);
  EXPECT_EQ(a, b);  // determinism
  EXPECT_EQ(a, c);  // a rest of 5 s or of 50 s: the same frozen state, the same drive after it
}

// Corners straightened at drive.steer_rate_dps after a 90 deg turn in place, the wheels held at
// their positions (enabled, goal = where they are), as DRIVE and MOT do before an arc.
TEST(SimMobility, StraighteningTheCornersDoesNotRollTheHeldWheels) {
  const Terrain terrain = make_terrain(flat_spec());
  auto hw = make_hardware(terrain, 6.0, 5.0, 0.5);
  ASSERT_TRUE(hw);
  const mer::platform::MobilityGeometry geometry;
  const auto plan = mer::platform::plan_turn_in_place(geometry, math::kHalfPi);
  ASSERT_TRUE(plan.has_value());
  ASSERT_TRUE(drive_plan(*hw, *plan, 600).finished);
  mer::platform::ActuatorFrame cmd;
  HardwareFrame in = hw->exchange(cmd);
  const auto before = in.motors;
  const auto start = hw->truth();
  for (std::size_t k = 0; k < 6; ++k) cmd.motors[k] = {true, in.motors[k].position_rad, 0.3};
  for (std::size_t k = 0; k < 4; ++k) cmd.motors[6 + k] = {true, 0.0, 0.14};
  bool straight = false;
  for (int c = 0; c < 120 && !straight; ++c) {
    in = hw->exchange(cmd);
    straight = true;
    for (std::size_t k = 0; k < 4; ++k) straight = straight && in.motors[6 + k].at_goal;
  }
  ASSERT_TRUE(straight);
  double rolled = 0.0;
  for (std::size_t k = 0; k < 6; ++k) rolled = std::max(rolled, std::fabs(in.motors[k].position_rad - before[k].position_rad));
  const auto& end = hw->truth();
  const double moved = std::hypot(end.p_WR[0] - start.p_WR[0], end.p_WR[1] - start.p_WR[1]);
  std::printf("straightening the corners: wheels rolled at most %.4f rad (lf %.4f lr %.4f rf %.4f rr %.4f), body moved %.4f m\n",
              rolled, in.motors[0].position_rad - before[0].position_rad, in.motors[2].position_rad - before[2].position_rad,
              in.motors[3].position_rad - before[3].position_rad, in.motors[5].position_rad - before[5].position_rad, moved);
  EXPECT_LT(rolled, 0.01);
  EXPECT_LT(moved, 0.003);
}

TEST(SimMobility, StartsTheRoverCannotSettleOnAreNotErrors) {
  // Steeper than the wheels' friction angle (atan 0.8 = 38.7 deg): it slides, and the caller sees
  // it (settle_speed_mps); the state stays finite. On a rock under one wheel it settles tilted.
  TerrainSpec steep = flat_spec();
  steep.slope_deg = 60.0;
  const Terrain steep_terrain = make_terrain(steep);
  auto sliding = make_hardware(steep_terrain, 6.0, 5.0, 0.0);
  ASSERT_TRUE(sliding);
  EXPECT_GT(sliding->physics().settle_speed_mps(), 0.05);
  for (int c = 0; c < 16; ++c) sliding->exchange(mer::platform::ActuatorFrame{});
  EXPECT_TRUE(finite_state(sliding->truth()));

  TerrainSpec on_rock = flat_spec();
  on_rock.rock_list.push_back({.x_m = 3.625, .y_m = 5.5, .diameter_m = 0.6, .height_m = 0.3});
  const Terrain rock_terrain = make_terrain(on_rock);
  auto tilted = make_hardware(rock_terrain, 3.0, 5.0, 0.0);
  ASSERT_TRUE(tilted);
  for (int c = 0; c < 16; ++c) tilted->exchange(mer::platform::ActuatorFrame{});
  std::printf("start with the left front wheel on a 0.3 m rock: tilt %.1f deg, settle speed %.3f m/s\n",
              tilt_of(tilted->truth()) / kDeg, tilted->physics().settle_speed_mps());
  EXPECT_TRUE(finite_state(tilted->truth()));
  EXPECT_GT(tilt_of(tilted->truth()), 3.0 * kDeg);

  TerrainSpec spike = flat_spec();
  spike.rock_list.push_back({.x_m = 3.0, .y_m = 5.0, .diameter_m = 0.12, .height_m = 0.6, .shape = RockShape::block});
  const Terrain spike_terrain = make_terrain(spike);
  auto impaled = make_hardware(spike_terrain, 3.0, 5.0, 0.0);
  ASSERT_TRUE(impaled);
  const HardwareFrame in = impaled->exchange(mer::platform::ActuatorFrame{});
  EXPECT_TRUE(finite_state(impaled->truth()));
  EXPECT_TRUE(in.contact_switch);  // the body sits on the spike
}

// The default step (1/32 s, 15 iterations) against a reference (1/240 s, 20 iterations) on the
// same drives: where each ends (position, heading) agrees to millimetres on flat ground, within
// 1 cm after 2 m up a 20 deg slope (the slip builds up over a few steps), to 2 cm and 0.7 deg over
// a 15 cm rock (a climb is path-sensitive; the old 1/80 s step: 1.2 cm and 0.06 deg, sim/README).
TEST(SimMobility, TheDefaultStepAgreesWithAReferenceStepEightTimesFiner) {
  struct Case {
    const char* name;
    TerrainSpec spec;
    double heading_deg, curvature_per_m, length_m, tolerance_m, tolerance_deg;
  };
  TerrainSpec slope = flat_spec();
  slope.slope_deg = 20.0;
  const std::array<Case, 4> cases = {{{"straight 2 m", flat_spec(), 0.0, 0.0, 2.0, 0.003, 0.1},
                                      {"arc r = 2 m, 1 m", flat_spec(), 0.0, 0.5, 1.0, 0.003, 0.2},
                                      {"2 m up 20 deg", slope, 0.0, 0.0, 2.0, 0.01, 0.1},
                                      {"2 m over a 15 cm rock", rock_ahead_of_left_wheels(0.15, 0.4), 0.0, 0.0, 2.0,
                                       0.06, 1.5}}};
  const mer::platform::MobilityGeometry geometry;
  for (const Case& c : cases) {
    const Terrain terrain = make_terrain(c.spec);
    std::array<TrueRoverState, 2> end{};
    for (int fine = 0; fine < 2; ++fine) {
      SimHardwareConfig config;
      if (fine == 1) {
        config.physics.dt_s = 1.0 / 240.0;
        config.physics.solver_iterations = 20;
      }
      auto hw = make_hardware(terrain, 3.0, 5.0, c.heading_deg * kDeg, 7, config);
      ASSERT_TRUE(hw);
      const auto plan = mer::platform::plan_arc(geometry, c.curvature_per_m, c.length_m);
      ASSERT_TRUE(plan.has_value());
      ASSERT_TRUE(drive_plan(*hw, *plan, 600).finished);
      end[static_cast<std::size_t>(fine)] = hw->truth();
    }
    const double apart = std::hypot(end[0].p_WR[0] - end[1].p_WR[0], end[0].p_WR[1] - end[1].p_WR[1],
                                    end[0].p_WR[2] - end[1].p_WR[2]);
    const double turned = std::fabs(yaw_of(end[0]) - yaw_of(end[1])) / kDeg;
    std::printf("%-22s default vs 1/240 s: end positions %.4f m apart, headings %.3f deg apart\n", c.name, apart, turned);
    EXPECT_LT(apart, c.tolerance_m) << c.name;
    EXPECT_LT(turned, c.tolerance_deg) << c.name;
  }
}

}  // namespace
