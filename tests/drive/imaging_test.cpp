// The imaging seam in whole sols (label `scenario`): every step of an imaging goal command takes a
// stereo pair through IMG's pool and NAV gives it back, so a drive of many steps never runs the
// pool dry (8 buffers = 4 pairs: a pair lost per step would end the drive with IMG by step 5);
// and a camera that stops answering mid-drive is the IMG motion error of Table 1.
#include <gtest/gtest.h>

#include <string>

#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim {
namespace {

RunRecord run_text(const std::string& yaml) {
  auto s = parse_scenario(yaml, "<imaging>");
  if (!s) {
    ADD_FAILURE() << s.error().text();
    return {};
  }
  RunOptions o;
  o.telemetry = false;
  auto r = run_scenario(*s, o);
  if (!r) {
    ADD_FAILURE() << r.error().message;
    return {};
  }
  return std::move(r->record);
}

std::string sol(const std::string& faults) {
  return "name: imaging\nseed: 6\nprofile: spirit\nterrain: {size_m: [20, 12]}\n"
         "rover: {x: 0, y: 0, heading_deg: 0}\nsol: {start: \"11:00\", tod_limit: \"13:00\"}\n"
         "sequence:\n  - {cmd: GO_TO_WAYPOINT, x: 7, y: 0, tolerance_m: 0.5, mode: visodom_goto, timeout_s: 3000}\n"
         "faults: " + faults + "\n";
}

TEST(Imaging, EveryStepsPairGoesBackToThePool) {
  const RunRecord r = run_text(sol("[]"));
  ASSERT_EQ(r.commands.at(0).outcome, CommandOutcome::success);
  EXPECT_GE(r.drive.steps, 7U);  // 7 m in steps of at most 1 m, a pair before each
  EXPECT_TRUE(r.kernel.faults.empty());
}

TEST(Imaging, ACameraThatStopsAnsweringIsAnImgMotionError) {
  const RunRecord r = run_text(sol("[{at_step: 3, kind: camera_fail, target: navcam}]"));
  EXPECT_EQ(r.commands.at(0).outcome, CommandOutcome::motion_error);
  EXPECT_EQ(r.commands.at(0).fault, kernel::FaultType::IMG);
  EXPECT_EQ(r.drive.steps, 3U);  // the pair before the 4th step could not be grabbed
}

}  // namespace
}  // namespace mer::sim
