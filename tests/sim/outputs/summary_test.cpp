// summary_test.cpp — the stdout summary (outputs/summary.hpp): one screen, terminal-safe.
#include "mer/sim/outputs/summary.hpp"

#include <algorithm>

#include "fixture.hpp"

namespace mer::sim::test {
namespace {

TEST_F(OutputsTest, SummaryFitsOneScreenAndNamesTheOutcome) {
  run.scenario = "evil\x1b[2Jname";
  const std::string s = summary_text(run);
  const auto lines = static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n'));
  EXPECT_LE(lines, 25U);
  EXPECT_GE(lines, 8U);
  EXPECT_EQ(s.find('\x1b'), std::string::npos);
  EXPECT_NE(s.find("evil?[2Jname"), std::string::npos);
  EXPECT_NE(s.find("motion_error TILT"), std::string::npos);
  EXPECT_NE(s.find("true 11.88 m, odometry 12.25 m"), std::string::npos);
  EXPECT_NE(s.find("1 hazard contacts"), std::string::npos);
  EXPECT_NE(s.find("real-time factor 25.0"), std::string::npos);
  for (int i = 0; i < 30; ++i) run.commands.push_back(run.commands[0]);
  const std::string many = summary_text(run);
  EXPECT_LE(static_cast<std::size_t>(std::count(many.begin(), many.end(), '\n')), 25U);
  EXPECT_NE(many.find("... 26 more"), std::string::npos);
}

}  // namespace
}  // namespace mer::sim::test
