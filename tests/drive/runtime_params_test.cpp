// Runtime parameters, per group, through whole sols (mer::sim::run_scenario: the Bullet rover, the
// flight software, the kernel): a SET_PARAM takes effect in every object that reads the parameter
// — the kernel's own limits, the kernel limits other objects read (NAV's arc table from
// min_turn_radius_m), DRIVE's, SAPP's, NAV's — and a simulator parameter is refused with its
// reason. Each case runs beside a control without the change, so the difference is the change's.
// Label `scenario`.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mer/platform/math.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim {
namespace {

RunRecord run_text(const std::string& yaml) {
  auto s = parse_scenario(yaml, "<runtime-params>");
  if (!s) {
    ADD_FAILURE() << s.error().text();
    return {};
  }
  auto r = run_scenario(*s, RunOptions{});
  if (!r) {
    ADD_FAILURE() << r.error().text();
    return {};
  }
  return std::move(r->record);
}

// A flat, rock-free sol with `sequence` (YAML list items) and `extra` top-level keys.
std::string sol(const std::string& sequence, const std::string& extra = "") {
  return "name: runtime-params\nseed: 4\nprofile: spirit\nterrain: {size_m: [24, 16]}\n"
         "rover: {x: 0, y: 0, heading_deg: 0}\nsol: {start: \"11:00\", tod_limit: \"13:00\"}\n" +
         extra + "sequence:\n" + sequence;
}

// nav: NAV's path selection must see nav.step_m (it copied its parameters once before).
TEST(RuntimeParams, NavStepLengthChangesTheNextBlindGotoSteps) {
  const std::string go = "  - {cmd: GO_TO_WAYPOINT, x: 6, y: 0, tolerance_m: 0.5, mode: blind_goto, timeout_s: 3000}\n";
  const RunRecord control = run_text(sol(go));
  const RunRecord changed = run_text(sol("  - {cmd: SET_PARAM, name: nav.step_m, value: 2}\n" + go));
  ASSERT_EQ(control.commands.at(0).outcome, CommandOutcome::success);
  ASSERT_EQ(changed.commands.at(0).outcome, CommandOutcome::success);
  ASSERT_EQ(changed.commands.at(1).outcome, CommandOutcome::success);
  ASSERT_FALSE(control.steps.empty());
  ASSERT_FALSE(changed.steps.empty());
  EXPECT_DOUBLE_EQ(control.steps.front().length_m, 1.0);
  EXPECT_DOUBLE_EQ(changed.steps.front().length_m, 2.0);
  EXPECT_NEAR(changed.steps.front().true_distance_m, 2.0, 0.1);
  EXPECT_LE(changed.steps.size(), 4U);   // ~6 m in 2 m steps
  EXPECT_GE(control.steps.size(), 5U);   // ~6 m in 1 m steps
}

// kernel: the kernel's own limit (tilt) — and a kernel limit another object reads: NAV's candidate
// arcs must stay inside min_turn_radius_m, or every tight one is vetoed at the envelope.
TEST(RuntimeParams, KernelTiltLimitTakesEffect) {
  // Across a 10° slope (the rover rolled 10°, not climbing).
  const std::string slope = "terrain: {size_m: [16, 12], slope_deg: 10, slope_direction_deg: 90}\n";
  const auto sol_on_slope = [&](const std::string& sequence) {
    return "name: runtime-tilt\nseed: 3\nprofile: spirit\n" + slope +
           "rover: {x: 0, y: 0, heading_deg: 0}\nsol: {start: \"11:00\", tod_limit: \"12:00\"}\nsequence:\n" +
           sequence;
  };
  const std::string arc = "  - {cmd: ARC, length_m: 0.5}\n";
  const RunRecord control = run_text(sol_on_slope(arc));
  const RunRecord changed = run_text(sol_on_slope("  - {cmd: SET_PARAM, name: tilt_limit_deg, value: 8}\n" + arc));
  EXPECT_EQ(control.commands.at(0).outcome, CommandOutcome::success);  // 10° is inside the default 30°
  ASSERT_EQ(changed.commands.at(0).outcome, CommandOutcome::success);
  EXPECT_EQ(changed.commands.at(1).outcome, CommandOutcome::motion_error);
  EXPECT_EQ(changed.commands.at(1).fault, kernel::FaultType::TILT);
}

// A kernel limit the kernel refuses (BUSY: uplinked in real time while an arc runs) must not take
// effect later, when another kernel limit is set (CMD keeps its copy in step with the kernel's).
TEST(RuntimeParams, AKernelLimitTheKernelRefusedStaysRefused) {
  const std::string yaml =
      "name: runtime-busy\nseed: 3\nprofile: spirit\n"
      "terrain: {size_m: [16, 12], slope_deg: 10, slope_direction_deg: 90}\n"
      "rover: {x: 0, y: 0, heading_deg: 0}\nsol: {start: \"11:00\", tod_limit: \"12:00\"}\n"
      "sequence:\n  - {cmd: ARC, length_m: 0.5}\n  - {cmd: SET_PARAM, name: bogie_limit_deg, value: 40}\n"
      "  - {cmd: ARC, length_m: 0.5}\n"
      "realtime:\n  - {at_s: 5, cmd: SET_PARAM, name: tilt_limit_deg, value: 8}\n";
  const RunRecord r = run_text(yaml);
  ASSERT_EQ(r.commands.size(), 4U);
  EXPECT_EQ(r.commands[3].outcome, CommandOutcome::goal_error);  // the real-time SET_PARAM, refused mid-arc:
  EXPECT_EQ(r.commands[3].fault, kernel::FaultType::BUSY);  // Table 1 BUSY
  EXPECT_EQ(r.commands[0].outcome, CommandOutcome::success);
  EXPECT_EQ(r.commands[1].outcome, CommandOutcome::success);
  EXPECT_EQ(r.commands[2].outcome, CommandOutcome::success) << "the refused 8° tilt limit came back: "
                                              << (r.commands[2].fault ? kernel::name(*r.commands[2].fault) : "");
}

TEST(RuntimeParams, KernelMinTurnRadiusReachesNavsArcTable) {
  // A goal 70° to the left wants the tightest arcs: with a 2 m minimum radius they must not be
  // proposed at all.
  const std::string go = "  - {cmd: GO_TO_WAYPOINT, x: 1.2, y: 3.3, tolerance_m: 0.5, mode: blind_goto, timeout_s: 3000}\n";
  const RunRecord changed = run_text(sol("  - {cmd: SET_PARAM, name: min_turn_radius_m, value: 2}\n" + go));
  ASSERT_EQ(changed.commands.at(0).outcome, CommandOutcome::success);
  EXPECT_EQ(changed.commands.at(1).outcome, CommandOutcome::success);
  EXPECT_EQ(changed.kernel.vetoed.count(kernel::VetoReason::envelope), 0U) << "NAV proposed arcs the kernel's radius forbids";
  for (const StepRecord& s : changed.steps) {
    if (s.kind == kernel::PrimitiveKind::arc) {
      EXPECT_LE(std::fabs(s.curvature_per_m), 0.5 + 1e-12);
    }
  }
}

// drive: DRIVE's wheel dragging follows drive.disabled_wheel.
TEST(RuntimeParams, DriveDisabledWheelIsDragged) {
  const std::string arc = "  - {cmd: ARC, length_m: 1.0}\n";
  // wheel_lm's current once the wheels run (after the first half second of the arc, while the
  // steering phase may still hold every wheel).
  const auto lm_current = [](const RunRecord& r) {
    double sum = 0.0;
    double start = -1.0;
    for (const TelemetryRow& row : r.telemetry) {
      if (row.primitive != kernel::PrimitiveKind::arc) continue;
      if (start < 0.0) start = row.t_s;
      if (row.t_s > start + 0.5) sum += row.current_a[1];
    }
    return sum;
  };
  const RunRecord control = run_text(sol(arc));
  const RunRecord changed = run_text(sol("  - {cmd: SET_PARAM, name: drive.disabled_wheel, value: 2}\n" + arc));
  ASSERT_EQ(changed.commands.at(1).outcome, CommandOutcome::success);
  EXPECT_GT(lm_current(control), 1.0);
  EXPECT_LT(lm_current(changed), 1e-9);  // unpowered all the way
  EXPECT_NEAR(changed.drive.final_pose_true.x_m, 1.0, 0.1);
}

// sapp: heading from wheel odometry instead of the (biased) gyro.
TEST(RuntimeParams, SappHeadingSourceFollowsSappGyroHeading) {
  const std::string arc = "  - {cmd: ARC, length_m: 2.0}\n";
  const std::string bias = "faults: [{at_s: 0, kind: imu_bias, magnitude: 0.5}]\n";  // 0.5°/s on yaw
  const RunRecord control = run_text(sol(arc, bias));
  const RunRecord changed = run_text(sol("  - {cmd: SET_PARAM, name: sapp.gyro_heading, value: 0}\n" + arc, bias));
  ASSERT_EQ(changed.commands.at(1).outcome, CommandOutcome::success);
  const auto heading_error_deg = [](const RunRecord& r) {
    return std::fabs(math::rad_to_deg(math::wrap_pi(r.drive.final_pose_estimated.heading_rad -
                                                    r.drive.final_pose_true.heading_rad)));
  };
  EXPECT_GT(heading_error_deg(control), 10.0);  // ~60 s of 0.5°/s
  EXPECT_LT(heading_error_deg(changed), 2.0);
}

// sim: a simulator parameter describes the world; the rover cannot change it. Refused, with the
// reason in the report (veto: fixed_for_the_sol), and the sequence goes on.
TEST(RuntimeParams, SimParametersAreRefusedAtRunTime) {
  const RunRecord r = run_text(sol("  - {cmd: SET_PARAM, name: sim.friction, value: 0.3}\n  - {cmd: ARC, length_m: 0.5}\n"));
  ASSERT_EQ(r.commands.size(), 2U);
  EXPECT_EQ(r.commands[0].outcome, CommandOutcome::vetoed);
  EXPECT_EQ(r.commands[0].param_error, platform::ParamErrorKind::fixed_for_the_sol);
  EXPECT_EQ(r.commands[1].outcome, CommandOutcome::success);
}

}  // namespace
}  // namespace mer::sim
