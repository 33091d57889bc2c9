// rover_cli_test.cpp — runs the built `rover` binary (MER_ROVER_EXE) and checks the command-line
// contract of SPEC.md: exit codes (0 ok, 2 bad input), what goes to stdout and what to stderr.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "cli_support.hpp"

#include "mer/kernel/params.hpp"
#include "mer/version.hpp"

namespace {

using namespace mer::test::cli;

TEST(RoverCli, VersionPrintsProjectVersion) {
  const RoverResult r = rover("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.out, std::string("rover (mer-mobility) ") + mer::kMerVersion + "\n");
  EXPECT_EQ(std::string(mer::kMerVersion), "0.1.0");
  EXPECT_EQ(r.err, "");
}

TEST(RoverCli, HelpListsSubcommands) {
  const RoverResult r = rover("--help");
  EXPECT_EQ(r.exit_code, 0);
  bool has_params = false;
  bool has_drive = false;
  for (const std::string& line : lines(r.out)) {
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    has_params = has_params || w[0] == "params";
    has_drive = has_drive || w[0] == "drive";
  }
  EXPECT_TRUE(has_params) << r.out;
  EXPECT_TRUE(has_drive) << r.out;
}

TEST(RoverCli, EverySubcommandHasHelp) {
  for (const std::string sub : {"params", "drive", "stereo", "kernel-demo"}) {
    const RoverResult r = rover(sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_EQ(r.out.rfind("usage: rover " + sub, 0), 0U) << sub << ":\n" << r.out;
  }
}

TEST(RoverCli, NoArgumentsIsBadInputWithUsageOnStderr) {
  const RoverResult r = rover("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "usage: rover")) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(RoverCli, UnknownSubcommandIsBadInputNamingIt) {
  const RoverResult r = rover("bogus");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "'bogus'")) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(RoverCli, UnknownOptionIsBadInputNamingIt) {
  const RoverResult top = rover("--frobnicate");
  EXPECT_EQ(top.exit_code, 2);
  EXPECT_TRUE(contains(top.err, "'--frobnicate'")) << top.err;

  const RoverResult sub = rover("params --frobnicate");
  EXPECT_EQ(sub.exit_code, 2);
  EXPECT_TRUE(contains(sub.err, "'--frobnicate'")) << sub.err;
  EXPECT_EQ(sub.out, "");
}

TEST(RoverCli, ParamsListsEveryKernelParameterOnce) {
  const RoverResult r = rover("params");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const mer::kernel::ParamDesc& d : mer::kernel::kParamTable) {
    int rows = 0;
    for (const std::string& line : lines(r.out)) {
      const std::vector<std::string> w = words(line);
      rows += (!w.empty() && w[0] == d.name) ? 1 : 0;
    }
    EXPECT_EQ(rows, 1) << d.name;
  }
}

TEST(RoverCli, ParamsShowsTiltLimitGroupTypeUnitRangeAndDefault) {
  const RoverResult r = rover("params");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> row = param_row(r.out, "tilt_limit_deg");
  ASSERT_GE(row.size(), 8U) << r.out;
  EXPECT_EQ(row[1], "kernel");
  EXPECT_EQ(row[2], "real");
  EXPECT_EQ(row[3], "deg");
  EXPECT_EQ(row[4], "0");
  EXPECT_EQ(row[5], "45");
  EXPECT_EQ(row[6], "30");
}

TEST(RoverCli, ParamsListsThePlatformAutonomyAndSimulatorParameters) {
  const RoverResult r = rover("params");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const std::string name : {"drive.steer_rate_dps", "sapp.imu_timeout_s", "nav.arc_vote_sigma",
                                 "nav.point_turn_sigma_deg", "sim.dt_s"}) {
    EXPECT_FALSE(param_row(r.out, name).empty()) << name;
  }
  const std::vector<std::string> sigma = param_row(r.out, "nav.arc_vote_sigma");
  ASSERT_GE(sigma.size(), 7U);
  EXPECT_EQ(sigma[6], "3.2");  // paper §5: nominally 3.2 curvature units
}

class RoverCliProfile : public ::testing::TestWithParam<std::string> {};

TEST_P(RoverCliProfile, ShowsTheProfileValueColumn) {
  const RoverResult r = rover("params --profile " + GetParam());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::vector<std::string> row = param_row(r.out, "tilt_limit_deg");
  ASSERT_GE(row.size(), 9U) << r.out;
  EXPECT_EQ(row[6], "30");  // default
  EXPECT_EQ(row[7], "30");  // the profile's value, equal to the default
}

TEST_P(RoverCliProfile, AcceptsEqualsForm) {
  EXPECT_EQ(rover("params --profile=" + GetParam()).out,
            rover("params --profile " + GetParam()).out);
}

INSTANTIATE_TEST_SUITE_P(Profiles, RoverCliProfile, ::testing::Values("spirit", "opportunity"));

// Table 3: the grid is 10 m on Spirit and 12 m on Opportunity; the max distance between image
// acquisitions is 0.5-1.5 m on Spirit and 0.5-2 m on Opportunity.
TEST(RoverCli, ProfilesFollowTable3) {
  const RoverResult spirit = rover("params --profile spirit");
  const RoverResult opportunity = rover("params --profile opportunity");
  ASSERT_EQ(spirit.exit_code, 0);
  ASSERT_EQ(opportunity.exit_code, 0);
  EXPECT_EQ(param_row(spirit.out, "nav.grid_size_m").at(7), "10");
  EXPECT_EQ(param_row(opportunity.out, "nav.grid_size_m").at(7), "12");
  EXPECT_EQ(param_row(opportunity.out, "nav.grid_size_m").at(8), "*");  // differs from the default
  EXPECT_EQ(param_row(spirit.out, "max_image_step_m").at(5), "1.5");
  EXPECT_EQ(param_row(opportunity.out, "max_image_step_m").at(5), "2");
}

TEST(RoverCli, ParamsUnknownProfileIsBadInputNamingIt) {
  const RoverResult r = rover("params --profile mars");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "'mars'")) << r.err;
  EXPECT_EQ(r.out, "") << "nothing is half-written";

  const RoverResult missing = rover("params --profile");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_TRUE(contains(missing.err, "--profile")) << missing.err;
}

TEST(RoverCli, DriveMissingScenarioIsBadInputNamingIt) {
  const RoverResult r = rover("drive no-such-file.yaml --out /tmp/mer-cli-never-written");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_TRUE(contains(r.err, "no-such-file.yaml")) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(RoverCli, DriveRejectsBadOptionsNamingThem) {
  for (const std::string args : {"drive --seed -3", "drive --profile mars", "drive --param tilt_limit_deg",
                                 "drive --frobnicate", "drive --param nope=1 --quiet"}) {
    const RoverResult r = rover(args + " --out /tmp/mer-cli-never-written");
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
    EXPECT_EQ(r.out, "") << args;
  }
}

}  // namespace
