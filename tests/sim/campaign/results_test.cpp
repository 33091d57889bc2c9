// runs.jsonl lines and the summary (sim/campaign/results.hpp), and the append-only run log
// (run_log.hpp): the summary depends on the set of runs only (order, duplicates, shards), the
// Wilson interval is right, two campaigns do not mix, a torn tail is repaired, and concurrent
// appenders in several processes never interleave.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include "mer/sim/campaign/results.hpp"
#include "mer/sim/campaign/run_log.hpp"

namespace mer::sim::campaign {
namespace {

namespace fs = std::filesystem;

Scenario one_command_scenario(const std::string& file) {
  Scenario s;
  s.name = "r";
  s.file = file;
  SequencedCommand c;
  c.body = ArcCommand{1.0, 0.0, kernel::DrivingMode::directed};
  s.sequence.push_back(c);
  return s;
}

// A line for run `run` with a given outcome and distance; wall time varies freely.
std::string line_for(const Scenario& s, std::uint64_t run, CommandOutcome outcome, double distance_m, double wall_s,
                     bool violation = false) {
  RunRecord r;
  CommandRecord c;
  c.outcome = outcome;
  c.completions = outcome == CommandOutcome::not_run ? 0 : 1;
  if (outcome == CommandOutcome::motion_error) c.fault = kernel::FaultType::MOT;
  r.commands.push_back(c);
  if (outcome == CommandOutcome::motion_error) r.kernel.faults.push_back({3.0, kernel::FaultType::MOT, kernel::FaultClass::motion});
  r.drive.true_distance_m = distance_m;
  r.drive.final_pose_true.x_m = distance_m;
  r.timing.sim_time_s = 10.0;
  RunFacts f;
  f.scenario = &s;
  f.run = run;
  f.seed = 1000 + run;
  f.record = &r;
  if (violation) f.violations.push_back({MonitorId::reactive_stop, 2.0, "constructed"});
  f.replay = "rover drive " + s.file + " --seed " + std::to_string(f.seed);
  f.wall_s = wall_s;
  return run_line(f);
}

std::vector<std::string> some_lines(double wall_scale) {
  const Scenario a = one_command_scenario("a.yaml");
  const Scenario b = one_command_scenario("b.yaml");
  std::vector<std::string> lines;
  for (std::uint64_t i = 0; i < 6; ++i) {
    const double x = static_cast<double>(i);
    lines.push_back(line_for(a, i, i % 3 == 0 ? CommandOutcome::motion_error : CommandOutcome::success, 1.0 + x,
                             wall_scale * (1.0 + x)));
    lines.push_back(line_for(b, i, CommandOutcome::success, 2.0 * x, wall_scale * 0.5, i == 4));
  }
  return lines;
}

nlohmann::json without_timing(const std::string& summary_json) {
  nlohmann::json j = nlohmann::json::parse(summary_json);
  j.erase("timing");
  return j;
}

TEST(CampaignResults, TheSummaryCountsTheRuns) {
  auto out = summarize(some_lines(1.0));
  ASSERT_TRUE(out) << out.error();
  const nlohmann::json s = nlohmann::json::parse(out->summary_json);
  EXPECT_EQ(s["runs"], 12);
  EXPECT_EQ(s["passed"], 12 - 2 - 1);
  EXPECT_EQ(s["results"]["fault"], 2);
  EXPECT_EQ(s["results"]["violation"], 1);
  EXPECT_EQ(s["fault_types"]["MOT"], 2);
  EXPECT_EQ(s["monitor_violations"]["reactive_stop"], 1);
  EXPECT_EQ(s["monitor_violations"]["motion_latch"], 0);
  EXPECT_DOUBLE_EQ(s["distance_m"]["max"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(s["distance_m"]["min"].get<double>(), 0.0);
  EXPECT_EQ(s["failed_runs"].size(), 3U);
  EXPECT_EQ(out->failed.size(), 3U);
  EXPECT_EQ(s["timing"]["slowest"][0]["run"], 5);  // a.yaml run 5: 6 s
  EXPECT_NE(out->table.find("success rate 75.0 %"), std::string::npos) << out->table;
}

// The same runs in any order, split in shards, merged twice, with other wall times: the same
// summary.json apart from `timing`.
TEST(CampaignResults, TheSummaryDependsOnTheSetOfRunsOnly) {
  const auto base = summarize(some_lines(1.0));
  ASSERT_TRUE(base);
  std::vector<std::string> shuffled = some_lines(3.0);
  std::mt19937 rng(5);
  std::shuffle(shuffled.begin(), shuffled.end(), rng);
  shuffled.push_back(shuffled[2]);  // one shard merged twice
  const auto other = summarize(shuffled);
  ASSERT_TRUE(other);
  EXPECT_EQ(without_timing(base->summary_json), without_timing(other->summary_json));
  EXPECT_NE(base->summary_json, other->summary_json);  // only the timing differs
  EXPECT_EQ(base->lines.size(), 12U);
  EXPECT_EQ(other->lines.size(), 12U);
}

TEST(CampaignResults, TwoCampaignsDoNotMix) {
  std::vector<std::string> lines = some_lines(1.0);
  const Scenario a = one_command_scenario("a.yaml");
  RunRecord r;
  RunFacts f;
  f.scenario = &a;
  f.run = 0;
  f.seed = 77;  // run 0 of a.yaml had seed 1000
  f.record = &r;
  lines.push_back(run_line(f));
  const auto out = summarize(lines);
  ASSERT_FALSE(out);
  EXPECT_NE(out.error().find("two different campaigns"), std::string::npos) << out.error();
  EXPECT_FALSE(summarize({"{\"not\": \"a run\"}"}));
  EXPECT_FALSE(summarize({"garbage"}));
}

TEST(CampaignResults, TheWilsonIntervalIsRight) {
  // Reference values (Wilson 1927 score interval, z = 1.96): 0/10 -> [0, 0.2775], 5/10 ->
  // [0.2366, 0.7634], 10/10 -> [0.7225, 1].
  EXPECT_NEAR(wilson95(0, 10)[0], 0.0, 1e-12);
  EXPECT_NEAR(wilson95(0, 10)[1], 0.27754, 1e-4);
  EXPECT_NEAR(wilson95(5, 10)[0], 0.23659, 1e-4);
  EXPECT_NEAR(wilson95(5, 10)[1], 0.76341, 1e-4);
  EXPECT_NEAR(wilson95(10, 10)[0], 0.72246, 1e-4);
  EXPECT_NEAR(wilson95(10, 10)[1], 1.0, 1e-12);
  EXPECT_NEAR(wilson95(95, 100)[0], 0.88825, 1e-4);
}

TEST(CampaignResults, AViolationKeepsItsEvidence) {
  const Scenario s = one_command_scenario("a.yaml");
  RunRecord r;
  for (int i = 1; i <= 80; ++i) {
    TelemetryRow row;
    row.t_s = i * 0.125;
    r.telemetry.push_back(row);
  }
  RunFacts f;
  f.scenario = &s;
  f.record = &r;
  f.violations.push_back({MonitorId::motion_latch, 5.0, "constructed"});
  f.replay = "rover drive a.yaml --seed 0";
  const nlohmann::json j = nlohmann::json::parse(run_line(f));
  EXPECT_EQ(j["result"], "violation");
  ASSERT_EQ(j["violations"].size(), 1U);
  EXPECT_EQ(j["violations"][0]["monitor"], "motion_latch");
  EXPECT_EQ(j["violations"][0]["requirements"], "KRN-FLT-004");
  EXPECT_DOUBLE_EQ(j["violations"][0]["t_s"].get<double>(), 5.0);
  EXPECT_EQ(j["violations"][0]["telemetry"].size(), 33U);  // 3 … 7 s
  // Each row has every column the line names (the true values the monitors judge).
  const std::string columns = j["violations"][0]["telemetry_columns"].get<std::string>();
  EXPECT_EQ(j["violations"][0]["telemetry"][0].size(),
            static_cast<std::size_t>(std::count(columns.begin(), columns.end(), ',') + 1));
  EXPECT_EQ(j["monitors"]["motion_latch"], "violated");
  EXPECT_EQ(j["replay"], "rover drive a.yaml --seed 0");
}

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("mer_run_log_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(CampaignRunLog, ATornTailIsRemovedAtOpenAndCompleteLinesKept) {
  const fs::path d = fresh_dir("torn");
  {
    std::ofstream out(d / "runs.jsonl", std::ios::binary);
    out << "{\"a\":1}\n{\"b\":2}\n{\"c\":";  // killed in the middle of the third line
  }
  auto log = RunLog::open(d / "runs.jsonl");
  ASSERT_TRUE(log) << log.error();
  EXPECT_EQ(log->lines(), (std::vector<std::string>{"{\"a\":1}", "{\"b\":2}"}));
  EXPECT_EQ(log->torn_bytes(), 5U);
  ASSERT_TRUE(log->append("{\"c\":3}"));
  const auto lines = read_run_lines(d / "runs.jsonl");
  ASSERT_TRUE(lines);
  EXPECT_EQ(*lines, (std::vector<std::string>{"{\"a\":1}", "{\"b\":2}", "{\"c\":3}"}));
  EXPECT_FALSE(log->append("two\nlines"));
  fs::remove_all(d);
}

// Four processes append 200 lines each of 8 KiB through their own descriptors: every line whole.
TEST(CampaignRunLog, ConcurrentAppendersNeverInterleave) {
  const fs::path d = fresh_dir("concurrent");
  auto log = RunLog::open(d / "runs.jsonl");
  ASSERT_TRUE(log);
  std::vector<pid_t> pids;
  for (int w = 0; w < 4; ++w) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      auto mine = log->reopen();
      if (!mine) ::_exit(1);
      for (int i = 0; i < 200; ++i) {
        const std::string line = std::to_string(w) + ":" + std::string(8192, static_cast<char>('a' + w));
        if (!mine->append(line)) ::_exit(1);
      }
      ::_exit(0);
    }
    pids.push_back(pid);
  }
  for (const pid_t pid : pids) {
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  const auto lines = read_run_lines(d / "runs.jsonl");
  ASSERT_TRUE(lines);
  ASSERT_EQ(lines->size(), 800U);
  for (const std::string& l : *lines) {
    ASSERT_EQ(l.size(), 8194U);
    const char c = static_cast<char>('a' + (l[0] - '0'));
    EXPECT_EQ(l.find_first_not_of(c, 2), std::string::npos);
  }
  fs::remove_all(d);
}

}  // namespace
}  // namespace mer::sim::campaign
