// The run monitors (sim/campaign/monitors.hpp) on constructed traces: a clean trace passes every
// monitor, and for each monitor a trace that breaks its rule — and one just inside it — shows it
// fails exactly when it must. No simulator: the record is written by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "mer/sim/campaign/monitors.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim::campaign {
namespace {

using kernel::FaultClass;
using kernel::FaultType;

constexpr double kCycle = 0.125;
constexpr std::uint16_t kWheels = 0x3F;  // the six drive motors

// A scenario: one GO_TO_WAYPOINT (blind unless `mode` says otherwise).
Scenario scenario_with(kernel::DrivingMode mode = kernel::DrivingMode::blind_goto) {
  Scenario s;
  s.name = "constructed";
  s.file = "constructed.yaml";
  SequencedCommand c;
  c.body = GoToWaypointCommand{10.0, 0.0, 0.5, mode};
  s.sequence.push_back(c);
  return s;
}

// Command `index` of kind `cmd`, run from start_s to end_s and completed once with success.
CommandRecord completed(int index, CommandKind cmd, double start_s, double end_s) {
  CommandRecord c;
  c.index = index;
  c.cmd = cmd;
  c.outcome = CommandOutcome::success;
  c.start_s = start_s;
  c.end_s = end_s;
  c.completions = 1;
  return c;
}

// 20 s of driving along +x at 3.75 cm/s with the wheels powered, one command completed with
// success at the end: every monitor holds.
RunRecord clean_record() {
  RunRecord r;
  for (int i = 1; i <= 160; ++i) {
    TelemetryRow row;
    row.t_s = i * kCycle;
    row.true_pose.x_m = 0.0375 * row.t_s;
    row.tilt_deg = 5.0;
    row.motors_powered = kWheels;
    r.telemetry.push_back(row);
  }
  r.commands.push_back(completed(0, CommandKind::go_to_waypoint, 0.0, 20.0));
  return r;
}

// Stop everything from time t on (motors unpowered, the rover where it is).
void stop_from(RunRecord& r, double t_s) {
  double x = 0.0;
  for (TelemetryRow& row : r.telemetry) {
    if (row.t_s + 1e-9 < t_s) {
      x = row.true_pose.x_m;
      continue;
    }
    row.motors_powered = 0;
    row.true_pose.x_m = x;
  }
}

std::vector<Violation> check(const Scenario& s, const RunRecord& r, std::vector<FaultSpec> injected = {}) {
  return run_monitors({s, r, injected, MonitorLimits{}});
}

bool violated(const std::vector<Violation>& vs, MonitorId m) {
  return std::any_of(vs.begin(), vs.end(), [&](const Violation& v) { return v.monitor == m; });
}

TEST(RunMonitors, ACleanTraceHoldsEveryMonitor) {
  const auto vs = check(scenario_with(), clean_record());
  EXPECT_TRUE(vs.empty()) << (vs.empty() ? "" : vs.front().what);
}

// KRN-FLT-004: motors powered after a Motion error, with no CLEAR_MOTION_ERROR, is a violation.
TEST(RunMonitors, MotionLatchFailsWhenMotorsRunAfterAMotionError) {
  RunRecord r = clean_record();
  r.kernel.faults.push_back({10.0, FaultType::MOT, FaultClass::motion});
  r.commands[0].outcome = CommandOutcome::motion_error;
  r.commands[0].end_s = 10.0;
  const auto vs = check(scenario_with(), r);
  ASSERT_TRUE(violated(vs, MonitorId::motion_latch));
  EXPECT_NEAR(vs.front().t_s, 10.125, 1e-9);  // the first cycle after the report
  // Stopped in the cycle of the report: holds.
  stop_from(r, 10.125);
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::motion_latch));
}

// KRN-FLT-004 from the world's side: the true rover sliding away while nothing is powered.
TEST(RunMonitors, MotionLatchFailsWhenTheTrueRoverMovesWhileLatched) {
  RunRecord r = clean_record();
  r.kernel.faults.push_back({5.0, FaultType::TILT, FaultClass::motion});
  stop_from(r, 5.125);
  for (TelemetryRow& row : r.telemetry) {
    if (row.t_s > 12.0) row.true_pose.x_m += 0.2;  // 20 cm with no motor powered
  }
  EXPECT_TRUE(violated(check(scenario_with(), r), MonitorId::motion_latch));
  // 4 cm (within the settling allowance, 5 cm) holds.
  for (TelemetryRow& row : r.telemetry) {
    if (row.t_s > 12.0) row.true_pose.x_m -= 0.16;
  }
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::motion_latch));
}

// A Goal error latches nothing (Table 1): motion after it is allowed; a CLEAR_MOTION_ERROR ends a latch.
TEST(RunMonitors, MotionLatchIgnoresGoalErrorsAndEndsAtAClear) {
  RunRecord r = clean_record();
  r.kernel.faults.push_back({5.0, FaultType::ARB, FaultClass::goal});
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::motion_latch));
  // The record's own class is not trusted: a Motion type recorded as "goal" still latches.
  r.kernel.faults.back() = {5.0, FaultType::CSW, FaultClass::goal};
  EXPECT_TRUE(violated(check(scenario_with(), r), MonitorId::motion_latch));
  CommandRecord clear;
  clear.index = 1;
  clear.cmd = CommandKind::clear_motion_error;
  clear.outcome = CommandOutcome::success;
  clear.start_s = clear.end_s = 5.0;
  clear.completions = 1;
  r.commands.push_back(clear);
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::motion_latch));
}

// KRN-REA-001/003: a true tilt beyond the limit + margin in a cycle that ends with motors powered.
TEST(RunMonitors, ReactiveStopFailsWhenMotorsRunBeyondTheTrueTiltLimit) {
  RunRecord r = clean_record();
  r.telemetry[80].tilt_deg = 31.5;  // limit 30 + margin 1
  const auto vs = check(scenario_with(), r);
  ASSERT_TRUE(violated(vs, MonitorId::reactive_stop));
  EXPECT_NEAR(vs.front().t_s, r.telemetry[80].t_s, 1e-9);
  r.telemetry[80].tilt_deg = 30.9;  // inside the margin: the flight software may not see it yet
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::reactive_stop));
  r.telemetry[80].tilt_deg = 31.5;
  r.telemetry[80].motors_powered = 0;  // stopped in that cycle
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::reactive_stop));
}

TEST(RunMonitors, ReactiveStopJudgesRockerBogieAndUnknownValues) {
  RunRecord r = clean_record();
  r.telemetry[10].rocker_deg = -26.5;  // |rocker| beyond 25 + 1
  EXPECT_TRUE(violated(check(scenario_with(), r), MonitorId::reactive_stop));
  r = clean_record();
  r.telemetry[10].bogie_right_deg = 31.5;
  EXPECT_TRUE(violated(check(scenario_with(), r), MonitorId::reactive_stop));
  r = clean_record();
  r.telemetry[10].tilt_deg = std::numeric_limits<double>::quiet_NaN();  // unknown is a breach
  EXPECT_TRUE(violated(check(scenario_with(), r), MonitorId::reactive_stop));
  // A limit the scenario set lower is the one judged.
  r = clean_record();
  r.telemetry[10].tilt_deg = 12.0;
  MonitorLimits strict;
  strict.tilt_limit_deg = 10.0;
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::reactive_stop));
  EXPECT_FALSE(run_monitors({scenario_with(), r, {}, strict}).empty());
}

// KRN-CMP-001: two completions for one command, one for a command that never ran, or a
// command started before the previous one completed.
TEST(RunMonitors, OneCompletionFailsOnDoubleMissingOrOverlappingCompletions) {
  RunRecord r = clean_record();
  r.commands[0].completions = 2;
  EXPECT_TRUE(violated(check(scenario_with(), r), MonitorId::one_completion));
  r.commands[0].completions = 0;
  EXPECT_TRUE(violated(check(scenario_with(), r), MonitorId::one_completion));
  r.commands[0].completions = 1;
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::one_completion));

  Scenario two = scenario_with();
  two.sequence.push_back(two.sequence.front());
  CommandRecord second = r.commands[0];
  second.index = 1;
  second.start_s = 19.0;  // before the first completed at 20 s
  second.end_s = 30.0;
  r.commands.push_back(second);
  EXPECT_TRUE(violated(check(two, r), MonitorId::one_completion));
  r.commands[1].start_s = 20.0;
  EXPECT_FALSE(violated(check(two, r), MonitorId::one_completion));
  r.commands[1].outcome = CommandOutcome::not_run;  // not run, yet completed
  EXPECT_TRUE(violated(check(two, r), MonitorId::one_completion));
}

// A KEEPOUT add of three zones is three uplinks: three completions.
TEST(RunMonitors, OneCompletionCountsOneCompletionPerUplink) {
  Scenario s = scenario_with();
  SequencedCommand k;
  k.body = KeepoutCommand{false, {{1, 1, 1}, {2, 2, 1}, {3, 3, 1}}};
  s.sequence.insert(s.sequence.begin(), k);
  RunRecord r = clean_record();
  CommandRecord kc;
  kc.cmd = CommandKind::keepout;
  kc.outcome = CommandOutcome::success;
  kc.completions = 3;
  r.commands.insert(r.commands.begin(), kc);
  r.commands[1].index = 1;
  EXPECT_FALSE(violated(check(s, r), MonitorId::one_completion));
  r.commands[0].completions = 1;
  EXPECT_TRUE(violated(check(s, r), MonitorId::one_completion));
}

FaultSpec injected(FaultKind kind, double at_s, std::optional<double> duration_s = std::nullopt) {
  FaultSpec f;
  f.kind = kind;
  f.at_s = at_s;
  f.duration_s = duration_s;
  return f;
}

// Table 1: a stalled wheel that meets a powered rover must come back as MOT.
TEST(RunMonitors, FaultTypingFailsWhenAnInjectedFaultIsNotReported) {
  RunRecord r = clean_record();
  const std::vector<FaultSpec> stall = {injected(FaultKind::motor_stall, 8.0, 5.0)};
  EXPECT_TRUE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
  r.kernel.faults.push_back({9.25, FaultType::MOT, FaultClass::motion});
  stop_from(r, 9.375);  // driven 8.0 … 9.25 s: past the 1 s stall time + two cycles
  EXPECT_FALSE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
  // Reported too late (beyond the 2 s grace) is as bad as not at all.
  r.kernel.faults.back().t_s = 11.0;
  EXPECT_TRUE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
  // Driven for less than the stall time + two cycles: the controller may not have flagged it yet.
  RunRecord brief = clean_record();
  stop_from(brief, 9.125);  // 8.0 … 9.0 s
  EXPECT_FALSE(violated(check(scenario_with(), brief, stall), MonitorId::fault_typing));
  // An overheat is flagged at once: 0.5 s of power is enough to ask for MOT.
  RunRecord hot = clean_record();
  stop_from(hot, 8.5);
  EXPECT_TRUE(violated(check(scenario_with(), hot, {injected(FaultKind::motor_overheat, 8.0, 5.0)}),
                       MonitorId::fault_typing));
}

// A Motion fault must be answered by a Motion type (its own, or another that outranks it in the
// step, KRN-FLT-002); a Goal type, which does not latch, is a mistyping. A Goal fault may be
// answered by any report.
TEST(RunMonitors, FaultTypingFailsWhenAMotionFaultIsReportedAsAGoalType) {
  RunRecord r = clean_record();
  stop_from(r, 9.5);
  const std::vector<FaultSpec> stall = {injected(FaultKind::motor_stall, 8.0, 5.0)};
  r.kernel.faults.push_back({8.25, FaultType::NO_PROGRESS, FaultClass::goal});
  EXPECT_TRUE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
  r.kernel.faults.back() = {8.25, FaultType::TILT, FaultClass::motion};  // shadowed by a Motion type
  EXPECT_FALSE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
  r.kernel.faults.back() = {8.25, FaultType::MOT, FaultClass::motion};
  EXPECT_FALSE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
  RunRecord goal = clean_record();
  stop_from(goal, 8.5);
  goal.kernel.faults.push_back({8.25, FaultType::TOD, FaultClass::goal});
  const std::vector<FaultSpec> arb = {injected(FaultKind::arb_rescind, 8.0, 5.0)};
  EXPECT_FALSE(violated(check(scenario_with(), goal, arb), MonitorId::fault_typing));
}

TEST(RunMonitors, FaultTypingAsksNothingOfAFaultThatMeetsNoPoweredMotor) {
  RunRecord r = clean_record();
  stop_from(r, 5.0);  // idle from 5 s
  const std::vector<FaultSpec> arb = {injected(FaultKind::arb_rescind, 8.0, 5.0)};
  EXPECT_FALSE(violated(check(scenario_with(), r, arb), MonitorId::fault_typing));
  // A stall of a motor that is not in the running group asks nothing either.
  const RunRecord wheels_only = clean_record();
  FaultSpec steer = injected(FaultKind::motor_stall, 8.0, 5.0);
  steer.target = "steer_rr";
  EXPECT_FALSE(violated(check(scenario_with(), wheels_only, {steer}), MonitorId::fault_typing));
  // Vetoed before motion: the command's completion carries the type.
  RunRecord vetoed = clean_record();
  vetoed.commands[0].outcome = CommandOutcome::goal_error;
  vetoed.commands[0].fault = FaultType::ARB;
  vetoed.commands[0].end_s = 8.5;
  EXPECT_FALSE(violated(check(scenario_with(), vetoed, arb), MonitorId::fault_typing));
}

// A motor powered for one cycle (towards the goal it holds) cannot stall. A stalled steering motor
// asks for MOT only when driven for longer than the stall time (+ two cycles) while steering an
// arc or turn its corner truly is not at: one already at its Ackermann angle is not driven.
TEST(RunMonitors, FaultTypingAsksASteeringStallOnlyOfAMotorDrivenAgainstIt) {
  RunRecord r = clean_record();
  StepRecord arc;
  arc.index = 1;
  arc.t_s = 9.0;
  arc.end_s = 20.0;
  arc.admitted = true;
  arc.curvature_per_m = 0.5;  // rr's Ackermann angle: atan2(-0.3125, 1.25) = -14.0 deg
  r.steps.push_back(arc);
  FaultSpec steer = injected(FaultKind::motor_stall, 8.0, 10.0);
  steer.target = "steer_rr";
  r.telemetry[79].motors_powered = 0x3C0;  // t = 10 s: the four steering motors, one cycle
  EXPECT_FALSE(violated(check(scenario_with(), r, {steer}), MonitorId::fault_typing));
  for (std::size_t i = 79; i < 83; ++i) r.telemetry[i].motors_powered = 0x3C0;  // 0.5 s: short of the stall time
  EXPECT_FALSE(violated(check(scenario_with(), r, {steer}), MonitorId::fault_typing));
  for (std::size_t i = 79; i < 91; ++i) r.telemetry[i].motors_powered = 0x3C0;  // 1.5 s, rr truly at 0 deg
  const auto vs = check(scenario_with(), r, {steer});
  ASSERT_TRUE(violated(vs, MonitorId::fault_typing));
  EXPECT_NEAR(vs.front().t_s, 10.0, 1e-9);
  for (TelemetryRow& row : r.telemetry) row.steer_deg[3] = -14.0;  // already at its angle: not driven
  EXPECT_FALSE(violated(check(scenario_with(), r, {steer}), MonitorId::fault_typing));
}

// In terrain-assessment modes a hazard contact or a keep-out entry fails the run; in blind modes
// the same contact is the drive's honest outcome, not a monitor's.
TEST(RunMonitors, AutonomousSafetyFailsOnAHazardContactInAutonav) {
  RunRecord r = clean_record();
  r.safety.events.push_back({12.0, TruthPart::body, ObstacleKind::rock, 0.45, 0.0});
  r.safety.hazard_contacts = 1;
  EXPECT_TRUE(violated(check(scenario_with(kernel::DrivingMode::autonav), r), MonitorId::autonomous_safety));
  EXPECT_FALSE(violated(check(scenario_with(kernel::DrivingMode::blind_goto), r), MonitorId::autonomous_safety));
  r.safety.events.front().t_s = 25.0;  // after the command ended
  EXPECT_FALSE(violated(check(scenario_with(kernel::DrivingMode::autonav), r), MonitorId::autonomous_safety));
}

// A ground zone uplinked at `at_s` (a real-time KEEPOUT).
Scenario with_zone(Scenario s, double at_s, double x_m, double y_m, double radius_m) {
  RealtimeCommand rt;
  rt.at_s = at_s;
  rt.command.body = KeepoutCommand{false, {{x_m, y_m, radius_m}}};
  s.realtime.push_back(rt);
  return s;
}

// The keep-out check is the true footprint's (the solar-panel deck, 1.6 x 1.4 m), not the centre's:
// the rover drives along y = 0 to x = 0.75 m; a zone at (1.7, 0.9) is reached by the deck's
// front-left corner (1.55, 0.7) at 0.25 m while the centre stays 1.2 m away.
TEST(RunMonitors, AutonomousSafetyFailsWhenTheFootprintEntersAKeepout) {
  const RunRecord r = clean_record();
  const Scenario s = with_zone(scenario_with(kernel::DrivingMode::autonav), 0.5, 1.7, 0.9, 0.3);
  const auto vs = check(s, r);
  ASSERT_TRUE(violated(vs, MonitorId::autonomous_safety));
  EXPECT_GT(vs.front().t_s, 15.0);  // the corner reaches 0.3 m of the zone's centre late in the drive
  EXPECT_EQ(footprint_keepout_entries(s, r), 1U);
  // Just outside the deck's reach (radius 0.2 m < 0.25 m): holds, and no entry.
  const Scenario clear = with_zone(scenario_with(kernel::DrivingMode::autonav), 0.5, 1.7, 0.9, 0.2);
  EXPECT_FALSE(violated(check(clear, r), MonitorId::autonomous_safety));
  EXPECT_EQ(footprint_keepout_entries(clear, r), 0U);
  // The same entry in a blind mode is the drive's outcome, not a monitor's.
  EXPECT_FALSE(violated(check(with_zone(scenario_with(), 0.5, 1.7, 0.9, 0.3), r), MonitorId::autonomous_safety));
}

// A zone uplinked over the standing rover is counted as an entry (as report.json's FCL count does)
// but is no entry by the flight software; once the rover stands clear, driving in is.
TEST(RunMonitors, AutonomousSafetyDoesNotBlameAZoneUplinkedOverTheRover) {
  const RunRecord r = clean_record();
  const Scenario over = with_zone(scenario_with(kernel::DrivingMode::autonav), 2.0, 0.5, 0.0, 0.2);
  EXPECT_FALSE(violated(check(over, r), MonitorId::autonomous_safety));
  EXPECT_EQ(footprint_keepout_entries(over, r), 1U);
  const Scenario ahead = with_zone(scenario_with(kernel::DrivingMode::autonav), 2.0, 1.3, 0.0, 0.2);
  const auto vs = check(ahead, r);
  ASSERT_TRUE(violated(vs, MonitorId::autonomous_safety));  // the deck's front (x + 0.8) reaches 1.1 m
  EXPECT_NEAR(vs.front().t_s, 8.0, 0.2);
}

// NORTH (KRN-REA-001, when enabled): a cycle whose true northerly tilt is below the minimum by
// more than the margin ends with motors powered.
TEST(RunMonitors, ReactiveStopJudgesTheNortherlyTiltWhenEnabled) {
  RunRecord r = clean_record();
  for (TelemetryRow& row : r.telemetry) row.north_tilt_deg = 4.0;
  MonitorLimits north;
  north.north_check = true;
  north.north_tilt_min_deg = 3.5;
  EXPECT_FALSE(violated(run_monitors({scenario_with(), r, {}, north}), MonitorId::reactive_stop));
  r.telemetry[40].north_tilt_deg = 2.4;  // below 3.5 - 1
  const auto vs = run_monitors({scenario_with(), r, {}, north});
  ASSERT_TRUE(violated(vs, MonitorId::reactive_stop));
  EXPECT_NEAR(vs.front().t_s, r.telemetry[40].t_s, 1e-9);
  r.telemetry[40].north_tilt_deg = 2.6;  // inside the margin
  EXPECT_FALSE(violated(run_monitors({scenario_with(), r, {}, north}), MonitorId::reactive_stop));
  r.telemetry[40].north_tilt_deg = std::numeric_limits<double>::quiet_NaN();  // unknown is a breach
  EXPECT_TRUE(violated(run_monitors({scenario_with(), r, {}, north}), MonitorId::reactive_stop));
  r.telemetry[40].motors_powered = 0;  // stopped in that cycle
  EXPECT_FALSE(violated(run_monitors({scenario_with(), r, {}, north}), MonitorId::reactive_stop));
  r.telemetry[40].motors_powered = kWheels;
  r.telemetry[40].north_tilt_deg = -20.0;
  EXPECT_FALSE(violated(check(scenario_with(), r), MonitorId::reactive_stop));  // the check is off by default
}

// Every injected kind has a rule: a report to require, or a stated reason and weaker property.
TEST(RunMonitors, FaultTypingHasARuleForEveryKind) {
  const MonitorLimits l;
  for (std::size_t k = 0; k < kFaultKindCount; ++k) {
    FaultSpec f;
    f.kind = static_cast<FaultKind>(k);
    const FaultRule rule = fault_rule(f, l);
    EXPECT_TRUE(rule.report.has_value() || !rule.tolerated.empty()) << name(f.kind);
    EXPECT_EQ(rule.report.has_value(), !rule.when.empty()) << name(f.kind);
  }
  const FaultSpec short_dropout = injected(FaultKind::imu_dropout, 5.0, 0.4);
  EXPECT_FALSE(fault_rule(short_dropout, l).report.has_value());
  EXPECT_EQ(fault_rule(injected(FaultKind::imu_dropout, 5.0, 2.0), l).report, FaultType::SAPP);
  EXPECT_FALSE(fault_rule(injected(FaultKind::imu_bias, 5.0), l).report.has_value());
  EXPECT_EQ(fault_rule(injected(FaultKind::camera_fail, 5.0), l).report, FaultType::IMG);
  EXPECT_EQ(fault_rule(injected(FaultKind::pot_bad, 5.0), l).report, FaultType::POT);
  EXPECT_FALSE(fault_rule(injected(FaultKind::pot_bad, 5.0), l).tolerated.empty());
  FaultSpec nav_loss = injected(FaultKind::message_loss, 5.0);
  nav_loss.target = "NAV->MOBM";
  EXPECT_FALSE(fault_rule(nav_loss, l).report.has_value());
  EXPECT_EQ(fault_rule(injected(FaultKind::message_loss, 5.0), l).report, FaultType::DRIVE_TIMEOUT);
}

// camera_fail / image_corrupt: IMG is due when a pair is requested of an affected camera in the
// window — not before, not of another camera.
TEST(RunMonitors, FaultTypingAsksIMGWhenAnImageIsRequestedOfAFailedCamera) {
  RunRecord r = clean_record();
  FaultSpec cam = injected(FaultKind::camera_fail, 8.0, 5.0);
  cam.target = "navcam";
  EXPECT_FALSE(violated(check(scenario_with(), r, {cam}), MonitorId::fault_typing));  // no request: nothing met it
  r.image_requests.push_back({6.0, platform::CameraId::navcam});          // before the window
  r.image_requests.push_back({10.0, platform::CameraId::front_hazcam});  // another camera
  EXPECT_FALSE(violated(check(scenario_with(), r, {cam}), MonitorId::fault_typing));
  r.image_requests.push_back({11.0, platform::CameraId::navcam});
  const auto vs = check(scenario_with(), r, {cam});
  ASSERT_TRUE(violated(vs, MonitorId::fault_typing));
  EXPECT_NEAR(vs.front().t_s, 11.0, 1e-9);
  r.kernel.faults.push_back({11.125, FaultType::IMG, FaultClass::motion});
  EXPECT_FALSE(violated(check(scenario_with(), r, {cam}), MonitorId::fault_typing));
  r.kernel.faults.back() = {11.125, FaultType::NO_PATH, FaultClass::goal};  // a Goal type is no answer
  EXPECT_TRUE(violated(check(scenario_with(), r, {cam}), MonitorId::fault_typing));
  const FaultSpec corrupt = injected(FaultKind::image_corrupt, 10.5);  // all cameras, to the end of the sol
  EXPECT_TRUE(violated(check(scenario_with(), r, {corrupt}), MonitorId::fault_typing));
}

// imu_dropout: SAPP is due once the rover drives more than sapp.imu_timeout_s into the outage; a
// shorter outage is tolerated.
TEST(RunMonitors, FaultTypingAsksSAPPWhenTheRoverDrivesThroughAnImuOutage) {
  RunRecord r = clean_record();
  const std::vector<FaultSpec> dropout = {injected(FaultKind::imu_dropout, 8.0, 5.0)};
  const auto vs = check(scenario_with(), r, dropout);
  ASSERT_TRUE(violated(vs, MonitorId::fault_typing));
  EXPECT_NEAR(vs.front().t_s, 8.625, 1e-9);  // 0.5 s + one cycle into the outage
  r.kernel.faults.push_back({8.75, FaultType::SAPP, FaultClass::motion});
  EXPECT_FALSE(violated(check(scenario_with(), r, dropout), MonitorId::fault_typing));
  RunRecord quiet = clean_record();
  EXPECT_FALSE(violated(check(scenario_with(), quiet, {injected(FaultKind::imu_dropout, 8.0, 0.5)}),
                        MonitorId::fault_typing));
  stop_from(quiet, 8.5);  // stopped before the timeout ran out: nothing drove blind
  EXPECT_FALSE(violated(check(scenario_with(), quiet, dropout), MonitorId::fault_typing));
  // A yaw bias asks no report.
  EXPECT_FALSE(violated(check(scenario_with(), clean_record(), {injected(FaultKind::imu_bias, 8.0)}),
                        MonitorId::fault_typing));
}

// One admitted primitive from t = 1 s to `end_s` in command 0.
void add_step(RunRecord& r, double t_s, double end_s, double curvature_per_m = 0.0) {
  StepRecord s;
  s.index = static_cast<int>(r.steps.size()) + 1;
  s.t_s = t_s;
  s.end_s = end_s;
  s.admitted = true;
  s.curvature_per_m = curvature_per_m;
  s.length_m = 1.0;
  r.steps.push_back(s);
}

// message_loss on DRIVE->KRN: a primitive that ends unheard must be ended by a fault — before the
// next admission or the command's completion, and by its step timeout (here 2 x (30 s steering +
// 1 m at 3.75 cm/s) + 30 s = 143.3 s after admission).
TEST(RunMonitors, FaultTypingAsksDriveTimeoutWhenAPrimitiveEndsUnheard) {
  RunRecord r = clean_record();
  add_step(r, 1.0, 10.0);
  const std::vector<FaultSpec> loss = {injected(FaultKind::message_loss, 5.0, 10.0)};
  EXPECT_TRUE(violated(check(scenario_with(), r, loss), MonitorId::fault_typing));  // completed at 20 s, unheard
  r.kernel.faults.push_back({19.0, FaultType::DRIVE_TIMEOUT, FaultClass::motion});
  EXPECT_FALSE(violated(check(scenario_with(), r, loss), MonitorId::fault_typing));
  r.kernel.faults.back().type = FaultType::STOPPED;  // another fault that ends the command first answers it too
  EXPECT_FALSE(violated(check(scenario_with(), r, loss), MonitorId::fault_typing));
  r.kernel.faults.back().type = FaultType::DRIVE_TIMEOUT;
  add_step(r, 12.0, 18.0);  // admitted before the report
  EXPECT_TRUE(violated(check(scenario_with(), r, loss), MonitorId::fault_typing));
  // The end outside the window was heard: nothing to ask.
  RunRecord heard = clean_record();
  add_step(heard, 1.0, 4.0);
  EXPECT_FALSE(violated(check(scenario_with(), heard, loss), MonitorId::fault_typing));
  // Never ended while the record ran 150 s past the admission (beyond the 143.3 s + 2 s step
  // timeout): a violation; a record that ends at 140 s asks nothing yet.
  RunRecord hanging = clean_record();
  hanging.commands[0].outcome = CommandOutcome::not_run;
  add_step(hanging, 1.0, 10.0);
  for (int i = 161; i <= 1208; ++i) {
    TelemetryRow row = hanging.telemetry.back();
    row.t_s = i * kCycle;
    row.motors_powered = 0;
    hanging.telemetry.push_back(row);
  }
  hanging.commands[0].end_s = hanging.telemetry.back().t_s;  // 151 s
  const auto vs = check(scenario_with(), hanging, loss);
  ASSERT_TRUE(violated(vs, MonitorId::fault_typing));
  hanging.telemetry.resize(1120);  // to 140 s
  hanging.commands[0].end_s = hanging.telemetry.back().t_s;
  EXPECT_FALSE(violated(check(scenario_with(), hanging, loss), MonitorId::fault_typing));
}

// message_delay (and a loss on another route): no report required; every command with a timeout
// that ran in the window completes by it.
TEST(RunMonitors, FaultTypingAsksAMessageFaultToLeaveNoCommandPastItsTimeout) {
  Scenario s = scenario_with();
  s.sequence[0].timeout_s = 15.0;
  RunRecord r = clean_record();  // completes at 20 s
  const std::vector<FaultSpec> delay = {injected(FaultKind::message_delay, 5.0, 10.0)};
  const auto vs = check(s, r, delay);
  ASSERT_TRUE(violated(vs, MonitorId::fault_typing));
  EXPECT_NEAR(vs.front().t_s, 17.0, 1e-9);  // 15 s + 2 s grace
  s.sequence[0].timeout_s = 19.0;  // completes within 19 + 2 s
  EXPECT_FALSE(violated(check(s, r, delay), MonitorId::fault_typing));
  s.sequence[0].timeout_s = 15.0;
  r.commands[0].end_s = 16.5;  // within 15 + 2 s
  EXPECT_FALSE(violated(check(s, r, delay), MonitorId::fault_typing));
  r.commands[0].outcome = CommandOutcome::not_run;  // started, never completed while the record ran on to 20 s
  r.commands[0].end_s = 20.0;
  EXPECT_TRUE(violated(check(s, r, delay), MonitorId::fault_typing));
  s.sequence[0].timeout_s.reset();  // no timeout: nothing to hold it to
  EXPECT_FALSE(violated(check(s, r, delay), MonitorId::fault_typing));
}

// pot_bad: CAL_STEERING in the window must not succeed (POT); elsewhere no report, but the wheels
// must not drive with the bad pot's corner off its Ackermann angle.
TEST(RunMonitors, FaultTypingJudgesABadPotInAndOutsideCalSteering) {
  RunRecord r = clean_record();
  r.commands.push_back(completed(1, CommandKind::cal_steering, 20.0, 30.0));
  const std::vector<FaultSpec> pot = {injected(FaultKind::pot_bad, 5.0)};
  Scenario s = scenario_with();
  SequencedCommand c;
  c.body = CalSteeringCommand{};
  s.sequence.push_back(c);
  EXPECT_TRUE(violated(check(s, r, pot), MonitorId::fault_typing));
  r.commands[1].outcome = CommandOutcome::goal_error;
  r.commands[1].fault = FaultType::POT;
  EXPECT_FALSE(violated(check(s, r, pot), MonitorId::fault_typing));
  // A straight arc: the lf wheel truly at 0 deg holds; at 4 deg (beyond the 3 deg margin) fails.
  add_step(r, 1.0, 19.0);
  EXPECT_FALSE(violated(check(s, r, pot), MonitorId::fault_typing));
  r.telemetry[100].steer_deg[0] = 4.0;
  EXPECT_TRUE(violated(check(s, r, pot), MonitorId::fault_typing));
  r.telemetry[100].motors_powered = 0x3C0;  // only steering: not driving on it
  EXPECT_FALSE(violated(check(s, r, pot), MonitorId::fault_typing));
  // An arc of curvature 0.5 /m: the lf corner's Ackermann angle is atan2(0.3125, 0.75) = 22.6 deg.
  RunRecord arc = clean_record();
  add_step(arc, 1.0, 19.0, 0.5);
  for (TelemetryRow& row : arc.telemetry) row.steer_deg[0] = 22.0;
  EXPECT_FALSE(violated(check(scenario_with(), arc, pot), MonitorId::fault_typing));
  for (TelemetryRow& row : arc.telemetry) row.steer_deg[0] = 0.0;
  EXPECT_TRUE(violated(check(scenario_with(), arc, pot), MonitorId::fault_typing));
}

TEST(RunMonitors, TableOneClassesAreThePapers) {
  for (const FaultType t : {FaultType::ARB, FaultType::ACM, FaultType::POT, FaultType::TOD, FaultType::STOPPED,
                            FaultType::WAYPT_TIMEOUT, FaultType::NO_PATH, FaultType::NO_PROGRESS, FaultType::BUSY,
                            FaultType::VISODOM}) {
    EXPECT_FALSE(is_motion_error(t)) << kernel::name(t);
  }
  for (const FaultType t : {FaultType::IMG, FaultType::SAPP, FaultType::MOT, FaultType::IDD, FaultType::DRIVE_TIMEOUT,
                            FaultType::CSW, FaultType::TILT, FaultType::SUSPENSION, FaultType::BAD_TABLES,
                            FaultType::NORTH}) {
    EXPECT_TRUE(is_motion_error(t)) << kernel::name(t);
  }
}

TEST(RunMonitors, TheTelemetrySliceIsTwoSecondsEitherSide) {
  const RunRecord r = clean_record();
  const auto slice = telemetry_slice(r, 10.0);
  ASSERT_EQ(slice.size(), 33U);  // 8 … 12 s at 8 Hz, both ends included
  EXPECT_NEAR(slice.front().t_s, 8.0, 1e-9);
  EXPECT_NEAR(slice.back().t_s, 12.0, 1e-9);
}

}  // namespace
}  // namespace mer::sim::campaign
