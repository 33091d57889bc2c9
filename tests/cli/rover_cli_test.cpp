// rover_cli_test.cpp — runs the built `rover` binary (MER_ROVER_EXE) and checks the command-line
// contract of SPEC.md: exit codes (0 ok, 2 bad input), what goes to stdout and what to stderr.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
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

// --- issue 13: --out checked before simulating, one line per refusal, escaped names ---

// A scratch directory for one test, with a scenario file written into it.
struct Scratch {
  explicit Scratch(const std::string& test) {
    dir = std::filesystem::path(::testing::TempDir()) / ("mer_cli_" + std::to_string(::getpid()) + "_" + test);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name, std::ios::binary) << text;
    std::string quoted(1, '\'');  // (not "'" + ...: g++ 12 warns falsely, -Wrestrict)
    quoted += (dir / name).string();
    quoted += '\'';
    return quoted;
  }
  std::filesystem::path dir;
};

// Found before the run (the default scenario would simulate for minutes): exit 2, one line
// naming --out, nothing on stdout.
TEST(RoverCli, DriveUnusableOutIsBadInputBeforeSimulating) {
  const Scratch s("unusable_out");
  static_cast<void>(s.write("file", "x"));
  for (const std::string& out : {(s.dir / "file" / "sub").string(), (s.dir / "file").string(),
                                std::string("/proc/mer-cli-out")}) {
    const RoverResult r = rover("drive --out '" + out + "'");
    EXPECT_EQ(r.exit_code, 2) << out << ": " << r.err;
    EXPECT_EQ(lines(r.err).size(), 1U) << r.err;
    EXPECT_EQ(r.err.rfind("rover drive: --out: ", 0), 0U) << r.err;
    EXPECT_EQ(r.out, "");
  }
}

// Another run holds the directory (its lock): refused before simulating, exit 2.
TEST(RoverCli, DriveOnADirectoryInUseIsBadInput) {
  const Scratch s("busy_out");
  const std::string lock = (s.dir / ".rover.lock").string();
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const RoverResult r = rover("drive --out '" + s.dir.string() + "'");
  ::close(fd);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(lines(r.err).size(), 1U) << r.err;
  EXPECT_TRUE(contains(r.err, "in use")) << r.err;
}

// A refusal the runner finds (a fault it cannot inject) is the only stderr line: no progress
// line before it; `rover check` finds it too (it used to say OK), and a refused drive leaves no
// output directory behind.
TEST(RoverCli, RunnerRefusalsAreOneLineAndCheckFindsThem) {
  const Scratch s("runner_refusal");
  const std::string file = s.write("f.yaml",
                                   "name: refused\nterrain: {size_m: [10, 6]}\nsequence: [{cmd: CAL_STEERING}]\n"
                                   "faults:\n  - {at_s: 1, kind: pot_bad, target: steer_rf}\n");
  const std::string out = (s.dir / "out").string();
  const RoverResult drive = rover("drive " + file + " --out '" + out + "'");
  EXPECT_EQ(drive.exit_code, 2) << drive.err;
  ASSERT_EQ(lines(drive.err).size(), 1U) << drive.err;
  EXPECT_TRUE(contains(drive.err, "f.yaml:5:")) << drive.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  const RoverResult check = rover("check " + file);
  EXPECT_EQ(check.exit_code, 2) << check.out;
  EXPECT_EQ(lines(check.err).size(), 1U) << check.err;
  EXPECT_TRUE(contains(check.err, "f.yaml:5:")) << check.err;
}

// A name with an escape sequence and a newline (legal in a double-quoted YAML string) reaches the
// terminal as one line without control characters.
TEST(RoverCli, TheScenarioNameReachesTheTerminalEscaped) {
  const Scratch s("escaped_name");
  const std::string file = s.write(
      "n.yaml", "name: \"a\\e[31mred\\nline\"\nterrain: {size_m: [10, 6]}\nsequence: [{cmd: CAL_STEERING}]\n");
  const RoverResult check = rover("check " + file);
  EXPECT_EQ(check.exit_code, 0) << check.err;
  EXPECT_EQ(lines(check.out).size(), 1U) << check.out;
  EXPECT_EQ(check.out.find('\x1b'), std::string::npos) << check.out;
}

// Starts the physics engineer may simulate or refuse (a tall rock, a hill spike under the rover):
// never an internal error, and `rover check` agrees with what `rover drive` would do at start-up.
TEST(RoverCli, HardStartsAreSimulatedOrRefusedNeverAnInternalError) {
  const Scratch s("hard_starts");
  const std::vector<std::string> files = {
      s.write("rock.yaml", "name: rock\nterrain:\n  size_m: [10, 6]\n"
                           "  rock_list: [{x: 0, y: 0, diameter_m: 1.5, height_m: 1.2, shape: block}]\n"
                           "rover: {x: 0, y: 0}\nsequence: [{cmd: CAL_STEERING}]\n"),
      s.write("spike.yaml", "name: spike\nterrain:\n  size_m: [10, 6]\n"
                            "  hills: [{x: 0, y: 0, radius_m: 0.3, height_m: 100}]\n"
                            "rover: {x: 0, y: 0}\nsequence: [{cmd: CAL_STEERING}]\n"),
  };
  for (const std::string& file : files) {
    const RoverResult check = rover("check " + file);
    EXPECT_TRUE(check.exit_code == 0 || check.exit_code == 2) << file << ": " << check.exit_code << " " << check.err;
    if (check.exit_code == 2) {
      EXPECT_EQ(lines(check.err).size(), 1U) << check.err;
      EXPECT_TRUE(contains(check.err, ".yaml:5:")) << check.err;  // at rover:
    }
  }
}

// The largest imu_bias the bounds allow (1000 deg/s; 1e300 made the pose estimate NaN and
// report.json carried null where SPEC.md promises numbers): every null left is a `fault` or a
// `veto` (SPEC.md: TYPE|null).
TEST(RoverCli, TheLargestImuBiasKeepsReportNumbersFinite) {
  const Scratch s("imu_bias_bound");
  const std::string file = s.write("bias.yaml",
                                   "name: bias\nterrain: {size_m: [12, 8]}\nrover: {x: 0, y: 0}\n"
                                   "sequence: [{cmd: ARC, length_m: 1}, {cmd: TURN_IN_PLACE, by_deg: 20}]\n"
                                   "faults: [{at_s: 0, kind: imu_bias, magnitude: 1000}]\n");
  const std::string out = (s.dir / "out").string();
  const auto [code, text] = capture("drive " + file + " --quiet --out '" + out + "'", "2>&1");
  ASSERT_EQ(code, 0) << text;
  std::ifstream in(s.dir / "out" / "report.json");
  const std::string report((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto count = [&](const std::string& part) {
    std::size_t n = 0;
    for (std::size_t at = report.find(part); at != std::string::npos; at = report.find(part, at + 1)) ++n;
    return n;
  };
  EXPECT_GT(count("\"final_pose_estimated\""), 0U);
  EXPECT_EQ(count(": null"), count("\"fault\": null") + count("\"veto\": null")) << report;
  EXPECT_EQ(count("nan"), 0U);
}

}  // namespace
