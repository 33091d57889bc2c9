// The run monitors (sim/campaign/monitors.hpp) on constructed traces: a clean trace passes every
// monitor, and for each monitor a trace that breaks its rule — and one just inside it — shows it
// fails exactly when it must. No simulator: the record is written by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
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
  CommandRecord c;
  c.index = 0;
  c.cmd = CommandKind::go_to_waypoint;
  c.outcome = CommandOutcome::success;
  c.start_s = 0.0;
  c.end_s = 20.0;
  c.completions = 1;
  r.commands.push_back(c);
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
  r.kernel.faults.push_back({8.25, FaultType::MOT, FaultClass::motion});
  stop_from(r, 8.5);  // powered 8.0 … 8.375 s: four cycles, the fault met a powered rover
  EXPECT_FALSE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
  // Reported too late (beyond the 2 s grace) is as bad as not at all.
  r.kernel.faults.back().t_s = 11.0;
  EXPECT_TRUE(violated(check(scenario_with(), r, stall), MonitorId::fault_typing));
}

// A Motion fault must be answered by a Motion type (its own, or another that outranks it in the
// step, KRN-FLT-002); a Goal type, which does not latch, is a mistyping. A Goal fault may be
// answered by any report.
TEST(RunMonitors, FaultTypingFailsWhenAMotionFaultIsReportedAsAGoalType) {
  RunRecord r = clean_record();
  stop_from(r, 8.5);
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
  RunRecord wheels_only = clean_record();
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

// A motor powered for one cycle (towards the goal it holds) cannot stall; powered for 0.5 s it can.
TEST(RunMonitors, FaultTypingNeedsTheMotorPoweredForHalfASecond) {
  RunRecord r = clean_record();
  FaultSpec steer = injected(FaultKind::motor_stall, 8.0, 10.0);
  steer.target = "steer_rr";
  r.telemetry[79].motors_powered = 0x3C0;  // t = 10 s: the four steering motors, one cycle
  EXPECT_FALSE(violated(check(scenario_with(), r, {steer}), MonitorId::fault_typing));
  for (std::size_t i = 79; i < 83; ++i) r.telemetry[i].motors_powered = 0x3C0;  // 4 cycles
  EXPECT_TRUE(violated(check(scenario_with(), r, {steer}), MonitorId::fault_typing));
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

TEST(RunMonitors, AutonomousSafetyFailsOnAKeepoutEntryInAutonav) {
  Scenario s = scenario_with(kernel::DrivingMode::autonav);
  RealtimeCommand rt;
  rt.at_s = 2.0;
  rt.command.body = KeepoutCommand{false, {{0.5, 0.0, 0.2}}};  // around x = 0.5 m, reached at ~13 s
  s.realtime.push_back(rt);
  RunRecord r = clean_record();
  EXPECT_TRUE(violated(check(s, r), MonitorId::autonomous_safety));
  s.realtime.front().at_s = 19.0;  // in force only after the rover passed (x = 0.71 m)
  EXPECT_FALSE(violated(check(s, r), MonitorId::autonomous_safety));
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
