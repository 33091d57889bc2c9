// run_recorder_test.cpp — the run recorder alone (sim/include/mer/sim/run_recorder.hpp): a
// scripted telemetry log and scripted true states give the expected record — commands started,
// done and never run, the worst outcome of a multi-uplink command, steps from a directed
// admission and from a vetoed proposal with their true and odometry distances and tilt, kernel
// faults and vetoes, notes. The grants come from the real kernel (only it can mint one).
#include "mer/sim/run_recorder.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "kernel_harness.hpp"
#include "mer/platform/math.hpp"

namespace mer::sim {
namespace {

using kernel::testing::KernelDriver;

Scenario scenario() {
  auto s = parse_scenario(
      "name: rec\nseed: 4\nprofile: opportunity\nterrain: {size_m: [10, 10]}\n"
      "sequence:\n"
      "  - {cmd: ARC, length_m: 1.0}\n"
      "  - {cmd: GO_TO_WAYPOINT, x: 3, y: 0}\n"
      "  - {cmd: KEEPOUT, add: [{x: 2, y: 2, radius_m: 0.5}, {x: 3, y: 3, radius_m: 0.5}]}\n"
      "realtime: [{at_s: 900, cmd: STOP_DRIVING}]\n",
      "rec.yaml");
  EXPECT_TRUE(s.has_value()) << s.error().text();
  return *s;
}

Terrain flat() {
  TerrainSpec spec;
  spec.origin_x_m = -5.0;
  spec.origin_y_m = -5.0;
  spec.size_x_m = 10.0;
  spec.size_y_m = 10.0;
  auto t = generate_terrain(spec, 1);
  EXPECT_TRUE(t.has_value());
  return *t;
}

// A true state at (x, 0), pitched up by `pitch_deg`.
TrueRoverState at(double t_s, double x_m, double pitch_deg = 0.0) {
  TrueRoverState s;
  s.t_s = t_s;
  s.p_WR = {x_m, 0.0, 0.0};
  const math::Quat q = math::from_heading_pitch_roll(0.0, math::deg_to_rad(pitch_deg), 0.0);
  s.q_WR = {q.w(), q.x(), q.y(), q.z()};
  return s;
}

platform::LogEntry entry(double t_s, platform::LogBody body) { return platform::LogEntry{t_s, std::move(body)}; }

// The kernel's AdmitMotion for a directed 1 m arc under command `id`.
kernel::Action admitted_arc(kernel::CommandId id) {
  KernelDriver k = KernelDriver::ready();
  for (const kernel::Action& a : k.command(id, kernel::ArcCmd{0.0, 1.0})) {
    if (std::holds_alternative<kernel::AdmitMotion>(a)) return a;
  }
  ADD_FAILURE() << "the kernel did not admit the arc";
  return kernel::FaultRaised{};
}

TEST(RunRecorder, AScriptedLogGivesTheExpectedRecord) {
  const Scenario s = scenario();
  const Terrain terrain = flat();
  RunRecorder r(s, 4, ProfileName::opportunity, terrain);
  ASSERT_EQ(r.record().commands.size(), 4U);
  EXPECT_EQ(r.record().commands[3].cmd, CommandKind::stop_driving);
  EXPECT_TRUE(r.record().commands[3].realtime);

  // Cycle 1 (t = 0.125): ARC dispatched and admitted; the rover has not moved yet.
  r.truth(at(0.0, 0.0));
  r.truth(at(0.125, 0.0));
  r.log(entry(0.125, platform::CommandStarted{0, 1, false}));
  r.log(entry(0.125, admitted_arc(1)));
  r.end_cycle();
  // Cycles 2, 3: 0.5 m each, pitched 2 then 5 degrees.
  r.truth(at(0.25, 0.5, 2.0));
  r.end_cycle();
  r.truth(at(0.375, 1.0, 5.0));
  r.log(entry(0.375, platform::PrimitiveEndLog{1, true, 0.98}));
  r.log(entry(0.375, platform::CommandDone{0, 1, false, kernel::Outcome::success, {}, {}, {}}));
  r.end_cycle();
  // GO_TO_WAYPOINT: a proposal vetoed on the keep-out, then a TILT.
  r.log(entry(0.5, platform::CommandStarted{1, 2, false}));
  r.log(entry(0.5, platform::ProposalLog{kernel::Primitive::arc(0.5, 1.2), 1, 3, true}));
  r.log(entry(0.5, kernel::Action{kernel::Veto{kernel::VetoReason::keepout, std::nullopt}}));
  r.log(entry(0.625, kernel::Action{kernel::FaultRaised{kernel::FaultType::TILT, kernel::FaultClass::motion}}));
  r.log(entry(0.625, platform::CommandDone{1, 2, false, kernel::Outcome::motion_error,
                                           kernel::FaultType::TILT, {}, {}}));
  // KEEPOUT: two uplinks; the second is vetoed: the first outcome other than success stays.
  r.log(entry(0.75, platform::CommandStarted{2, 3, false}));
  r.log(entry(0.75, platform::CommandDone{2, 3, false, kernel::Outcome::success, {}, {}, {}}));
  r.log(entry(0.75, platform::CommandStarted{2, 4, false}));
  r.log(entry(0.75, platform::CommandDone{2, 4, false, kernel::Outcome::vetoed, {},
                                          kernel::VetoReason::capacity, {}}));
  r.log(entry(0.875, platform::NoteLog{"MOBM: a note"}));
  r.finish(10.0);

  const RunRecord& rec = r.record();
  EXPECT_EQ(rec.scenario, "rec");
  EXPECT_EQ(rec.scenario_file, "rec.yaml");
  EXPECT_EQ(rec.seed, 4U);
  EXPECT_EQ(rec.profile, ProfileName::opportunity);
  EXPECT_EQ(rec.terrain.area_m2, 100.0);

  const auto& c = rec.commands;
  EXPECT_EQ(c[0].outcome, CommandOutcome::success);
  EXPECT_EQ(c[0].start_s, 0.125);
  EXPECT_EQ(c[0].end_s, 0.375);
  EXPECT_EQ(c[1].outcome, CommandOutcome::motion_error);
  EXPECT_EQ(c[1].fault, kernel::FaultType::TILT);
  EXPECT_EQ(c[2].outcome, CommandOutcome::vetoed);
  EXPECT_EQ(c[2].veto, kernel::VetoReason::capacity);
  EXPECT_EQ(c[3].outcome, CommandOutcome::not_run);  // the real-time command never came
  EXPECT_EQ(c[3].start_s, 0.0);
  EXPECT_EQ(c[3].end_s, 0.0);

  ASSERT_EQ(rec.steps.size(), 2U);
  const StepRecord& arc = rec.steps[0];
  EXPECT_EQ(arc.index, 1);
  EXPECT_EQ(arc.command_index, 0);
  EXPECT_EQ(arc.kind, kernel::PrimitiveKind::arc);
  EXPECT_TRUE(arc.admitted);
  EXPECT_FALSE(arc.autonav);
  EXPECT_EQ(arc.t_s, 0.125);
  EXPECT_EQ(arc.end_s, 0.375);
  EXPECT_DOUBLE_EQ(arc.true_distance_m, 1.0);
  EXPECT_EQ(arc.odometry_distance_m, 0.98);
  // The worst true tilt at the end of each cycle the primitive was still running after: 2 deg
  // (it ended in the third cycle's log, so that cycle's 5 deg is not its).
  EXPECT_NEAR(arc.max_tilt_deg, 2.0, 1e-12);
  const StepRecord& proposal = rec.steps[1];
  EXPECT_EQ(proposal.index, 2);
  EXPECT_EQ(proposal.command_index, 1);
  EXPECT_TRUE(proposal.autonav);
  EXPECT_FALSE(proposal.admitted);
  EXPECT_EQ(proposal.veto, kernel::VetoReason::keepout);
  EXPECT_DOUBLE_EQ(proposal.length_m, 1.2);

  EXPECT_EQ(rec.kernel.admitted, 1U);
  EXPECT_EQ(rec.drive.steps, 1U);
  // The autonav proposal was vetoed: autonav_steps counts admitted primitives only.
  EXPECT_EQ(rec.drive.autonav_steps, 0U);
  EXPECT_EQ(rec.kernel.vetoed.at(kernel::VetoReason::keepout), 1U);
  ASSERT_EQ(rec.kernel.faults.size(), 1U);
  EXPECT_EQ(rec.kernel.faults[0].type, kernel::FaultType::TILT);
  EXPECT_EQ(rec.kernel.faults[0].t_s, 0.625);
  EXPECT_DOUBLE_EQ(rec.drive.true_distance_m, 1.0);
  EXPECT_EQ(rec.messages, (std::vector<std::string>{"t=0.625 s: kernel fault TILT", "t=0.875 s: MOBM: a note"}));
}

TEST(RunRecorder, ACommandStartedButNotDoneEndsWithTheSolAsNotRun) {
  const Scenario s = scenario();
  const Terrain terrain = flat();
  RunRecorder r(s, 4, ProfileName::spirit, terrain);
  r.log(entry(0.125, platform::CommandStarted{0, 1, false}));
  r.log(entry(0.125, platform::CommandStarted{9, 2, false}));  // not a scenario command: ignored
  r.finish(42.0);
  EXPECT_EQ(r.record().commands[0].outcome, CommandOutcome::not_run);
  EXPECT_EQ(r.record().commands[0].start_s, 0.125);
  EXPECT_EQ(r.record().commands[0].end_s, 42.0);
  EXPECT_EQ(r.record().commands[1].end_s, 0.0);
}

TEST(RunRecorder, PoseAndTiltOfATrueState) {
  const Pose6 p = pose_of(at(0.0, 2.5, 10.0));
  EXPECT_EQ(p.x_m, 2.5);
  EXPECT_NEAR(p.pitch_rad, math::deg_to_rad(10.0), 1e-15);
  EXPECT_NEAR(p.heading_rad, 0.0, 1e-15);
  EXPECT_NEAR(tilt_deg(at(0.0, 0.0, 10.0)), 10.0, 1e-12);
}

// Every plan NAV logs with a drawing becomes a figure (report.html's Figure 3); a figure is linked
// to the proposal that follows it when that proposal is its chosen candidate; a NO_PATH plan's
// figure stays unlinked, and so does a figure when a later proposal is not its own.
TEST(RunRecorder, PlanDrawingsBecomeFiguresLinkedToTheirProposals) {
  RunRecorder r(scenario(), 4, ProfileName::opportunity, flat());
  kernel::GoodnessMap map;
  map.rows = 2;
  map.cols = 3;
  map.set(1, 2, 40);
  const auto drawing = [](int chosen) {
    platform::PlanDrawing d;
    d.pose = kernel::Pose2{1.0, 0.5, 0.25};
    d.candidates.resize(4);
    d.chosen = chosen;
    return std::make_shared<const platform::PlanDrawing>(d);
  };
  const auto map_log = [&](int chosen) {
    return platform::GoodnessMapLog{chosen, std::make_shared<const kernel::GoodnessMap>(map), drawing(chosen)};
  };
  r.log(entry(0.5, platform::CommandStarted{1, 2, false}));
  r.log(entry(1.0, map_log(2)));
  r.log(entry(1.0, platform::ProposalLog{kernel::Primitive::turn(0.5), 1, 2, true}));
  r.log(entry(2.0, map_log(-1)));  // NO_PATH: nothing proposed
  r.log(entry(3.0, map_log(1)));
  r.log(entry(3.0, platform::ProposalLog{kernel::Primitive::arc(0.0, 1.0), 1, 3, true}));  // not its candidate
  r.log(entry(4.0, platform::GoodnessMapLog{-1, std::make_shared<const kernel::GoodnessMap>(map), nullptr}));
  const RunRecord& rec = r.record();
  ASSERT_EQ(rec.steps.size(), 2U);
  ASSERT_EQ(rec.figures.size(), 3U);  // the map without a drawing is no figure
  EXPECT_EQ(rec.figures[0].step, rec.steps[0].index);
  EXPECT_DOUBLE_EQ(rec.figures[0].t_s, 1.0);
  EXPECT_EQ(rec.figures[0].map.goodness[1 * 3 + 2], 40);
  EXPECT_DOUBLE_EQ(rec.figures[0].drawing.pose.y_m, 0.5);
  EXPECT_EQ(rec.figures[1].step, 0);
  EXPECT_EQ(rec.figures[2].step, 0);
  ASSERT_TRUE(rec.map.has_value());
}

}  // namespace
}  // namespace mer::sim
