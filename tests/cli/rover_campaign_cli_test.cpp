// `rover campaign` end to end (label campaign): the built binary on scenarios/campaign-faults.yaml
// (a short drive — blind, CAL_STEERING, Visodom — with random faults of every kind). --jobs and
// --shard + merge give the same summary as one process; a resumed campaign skips finished runs and
// repairs a torn line; a killed campaign loses no finished run; a printed replay command
// reproduces its run; bad input is exit 2.
#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>
#include <unistd.h>

#include "cli_support.hpp"

namespace mer::test::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kScenario = std::string(MER_SCENARIO_DIR) + "/campaign-faults.yaml";
constexpr int kRuns = 6;

fs::path work_dir() {
  static const fs::path d = [] {
    const fs::path p = fs::temp_directory_path() / ("mer_campaign_cli_" + std::to_string(::getpid()));
    fs::remove_all(p);
    fs::create_directories(p);
    return p;
  }();
  return d;
}

std::pair<int, std::string> run(const std::string& args) { return capture(args, "2>&1"); }

std::string campaign_args(const fs::path& out, const std::string& extra = "") {
  return "campaign '" + kScenario + "' --runs " + std::to_string(kRuns) + " --quiet --out '" + out.string() + "' " + extra;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

json summary_without_timing(const fs::path& dir) {
  json j = json::parse(slurp(dir / "summary.json"));
  j.erase("timing");
  return j;
}

std::vector<std::string> run_lines(const fs::path& dir) { return lines(slurp(dir / "runs.jsonl")); }

// The lines without their wall time (the one field that differs between two runs of a run).
std::set<std::string> lines_without_wall(const fs::path& dir) {
  std::set<std::string> out;
  for (const std::string& l : run_lines(dir)) {
    json j = json::parse(l);
    j.erase("wall_s");
    out.insert(j.dump());
  }
  return out;
}

// The reference: one process, one job (made once, shared by the tests below).
const fs::path& reference() {
  static const fs::path ref = [] {
    const fs::path d = work_dir() / "ref";
    const auto [code, text] = run(campaign_args(d, "--jobs 1"));
    EXPECT_EQ(code, 0) << text;
    return d;
  }();
  return ref;
}

TEST(RoverCampaign, WritesOneLinePerRunAndASummary) {
  const fs::path& d = reference();
  const auto ls = run_lines(d);
  ASSERT_EQ(ls.size(), static_cast<std::size_t>(kRuns));
  std::set<std::uint64_t> runs;
  std::set<std::uint64_t> seeds;
  for (const std::string& l : ls) {
    const json j = json::parse(l);
    runs.insert(j["run"].get<std::uint64_t>());
    seeds.insert(j["seed"].get<std::uint64_t>());
    EXPECT_TRUE(j["result"] == "pass" || j["result"] == "fault" || j["result"] == "violation") << l;
    EXPECT_EQ(j["monitors"].size(), 5U);
    EXPECT_GT(j["sim_s"].get<double>(), 0.0);
  }
  EXPECT_EQ(runs.size(), static_cast<std::size_t>(kRuns));
  EXPECT_EQ(seeds.size(), static_cast<std::size_t>(kRuns));
  const json s = summary_without_timing(d);
  EXPECT_EQ(s["runs"], kRuns);
  const auto w = s["success_wilson95"];
  EXPECT_LE(w[0].get<double>(), s["success_rate"].get<double>());
  EXPECT_GE(w[1].get<double>(), s["success_rate"].get<double>());
  EXPECT_TRUE(fs::exists(d / "campaign.html"));
  // The faults are drawn: at least one run of six has some (mean 1.5 a run).
  std::size_t injected = 0;
  for (const auto& [kind, n] : s["injected_faults"].items()) injected += n.get<std::size_t>();
  EXPECT_GT(injected, 0U);
}

TEST(RoverCampaign, JobsAndShardsMergedGiveTheSameSummaryAsOneProcess) {
  const fs::path& ref = reference();
  const fs::path jobs = work_dir() / "jobs2";
  const auto [code, text] = run(campaign_args(jobs, "--jobs 2"));
  ASSERT_EQ(code, 0) << text;
  EXPECT_EQ(summary_without_timing(jobs), summary_without_timing(ref));
  EXPECT_EQ(lines_without_wall(jobs), lines_without_wall(ref));

  std::string dirs;
  for (int i = 0; i < 3; ++i) {
    const fs::path shard = work_dir() / ("shard" + std::to_string(i));
    const auto [c, t] = run(campaign_args(shard, "--shard " + std::to_string(i) + "/3"));
    ASSERT_EQ(c, 0) << t;
    EXPECT_EQ(run_lines(shard).size(), 2U);  // 6 runs over 3 shards
    dirs += " '" + shard.string() + "'";
  }
  const fs::path merged = work_dir() / "merged";
  const auto [mc, mt] = run("campaign merge" + dirs + " --out '" + merged.string() + "'");
  ASSERT_EQ(mc, 0) << mt;
  EXPECT_EQ(summary_without_timing(merged), summary_without_timing(ref));
  EXPECT_EQ(lines_without_wall(merged), lines_without_wall(ref));
  // Merging a shard twice counts its runs once.
  const fs::path twice = work_dir() / "merged_twice";
  const auto [tc, tt] = run("campaign merge" + dirs + " '" + (work_dir() / "shard0").string() + "' --out '" +
                            twice.string() + "'");
  ASSERT_EQ(tc, 0) << tt;
  EXPECT_EQ(summary_without_timing(twice), summary_without_timing(ref));
}

TEST(RoverCampaign, AResumedCampaignSkipsFinishedRunsAndRepairsATornLine) {
  const fs::path& ref = reference();
  const fs::path d = work_dir() / "resume";
  fs::create_directories(d);
  const auto ref_lines = run_lines(ref);
  {
    std::ofstream out(d / "runs.jsonl", std::ios::binary);
    for (int i = 0; i < 3; ++i) out << ref_lines[static_cast<std::size_t>(i)] << "\n";
    out << ref_lines[3].substr(0, ref_lines[3].size() / 2);  // a line torn by a kill
  }
  const auto [code, text] = run(campaign_args(d));
  ASSERT_EQ(code, 0) << text;
  const auto now = run_lines(d);
  ASSERT_EQ(now.size(), static_cast<std::size_t>(kRuns));
  // The three finished runs were not rerun: their lines (wall time included) are unchanged.
  for (int i = 0; i < 3; ++i) EXPECT_EQ(now[static_cast<std::size_t>(i)], ref_lines[static_cast<std::size_t>(i)]);
  for (const std::string& l : now) EXPECT_FALSE(json::parse(l, nullptr, false).is_discarded()) << l;
  EXPECT_EQ(summary_without_timing(d), summary_without_timing(ref));
  // Rerunning a finished campaign runs nothing and changes no line.
  const auto [again, again_text] = run(campaign_args(d));
  ASSERT_EQ(again, 0) << again_text;
  EXPECT_EQ(run_lines(d), now);
}

TEST(RoverCampaign, AKilledCampaignLosesNoFinishedRunAndLeavesNoTornLine) {
  const fs::path& ref = reference();
  const fs::path d = work_dir() / "killed";
  const std::string command = std::string("'") + MER_ROVER_EXE + "' " + campaign_args(d, "--jobs 2") +
                              " >/dev/null 2>&1 & echo $!";
  std::FILE* p = popen(command.c_str(), "r");  // NOLINT(cert-env33-c): our own command
  ASSERT_NE(p, nullptr);
  long pid = 0;
  ASSERT_EQ(std::fscanf(p, "%ld", &pid), 1);
  pclose(p);
  // Kill it (SIGKILL, no chance to clean up) once a run or two are finished.
  for (int i = 0; i < 200 && (!fs::exists(d / "runs.jsonl") || run_lines(d).size() < 2); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(static_cast<pid_t>(pid), SIGKILL);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the workers die with it
  const std::string after_kill = slurp(d / "runs.jsonl");
  EXPECT_TRUE(after_kill.empty() || after_kill.back() == '\n') << "a torn line";
  const auto finished = lines(after_kill);
  EXPECT_GE(finished.size(), 2U);
  for (const std::string& l : finished) EXPECT_FALSE(json::parse(l, nullptr, false).is_discarded()) << l;
  const auto [code, text] = run(campaign_args(d, "--jobs 2"));
  ASSERT_EQ(code, 0) << text;
  const auto now = run_lines(d);
  ASSERT_EQ(now.size(), static_cast<std::size_t>(kRuns));
  for (std::size_t i = 0; i < finished.size(); ++i) EXPECT_EQ(now[i], finished[i]);  // kept, not rerun
  EXPECT_EQ(summary_without_timing(d), summary_without_timing(ref));
}

// Every run that did not pass prints its replay; `rover drive` with it reproduces the run.
TEST(RoverCampaign, TheReplayCommandReproducesTheRun) {
  const fs::path& ref = reference();
  std::optional<json> faulted;
  for (const std::string& l : run_lines(ref)) {
    const json j = json::parse(l);
    if (!j["faults_injected"].empty() && !faulted) faulted = j;
  }
  ASSERT_TRUE(faulted) << "no run with drawn faults";
  std::string replay = (*faulted)["replay"].get<std::string>();
  ASSERT_EQ(replay.rfind("rover drive ", 0), 0U) << replay;
  // Into our directory, with the built binary.
  replay = replay.substr(std::string("rover ").size());
  const std::size_t out_at = replay.find(" --out ");
  ASSERT_NE(out_at, std::string::npos);
  const fs::path out = work_dir() / "replay";
  replay = replay.substr(0, out_at) + " --quiet --out '" + out.string() + "'";
  const auto [code, text] = run(replay);
  ASSERT_EQ(code, 0) << text;
  const json report = json::parse(slurp(out / "report.json"));
  EXPECT_EQ(report["drive"]["true_distance_m"].get<double>(), (*faulted)["distance_m"].get<double>());
  std::vector<std::string> types;
  for (const json& f : report["kernel"]["faults"]) types.push_back(f["type"].get<std::string>());
  EXPECT_EQ(types, (*faulted)["faults_reported"].get<std::vector<std::string>>());
  // Without --campaign-faults the same seed is another run (no drawn faults).
  if (!(*faulted)["faults_reported"].empty()) {
    const std::string plain = replay.substr(0, replay.find(" --campaign-faults")) + " --quiet --out '" +
                              (work_dir() / "plain").string() + "'";
    const auto [pc, pt] = run(plain);
    ASSERT_TRUE(pc == 0 || pc == 3) << pt;  // 3: the expect: block is written for seed 12
    const json p2 = json::parse(slurp(work_dir() / "plain" / "report.json"));
    const bool same = p2["kernel"]["faults"] == report["kernel"]["faults"] &&
                      p2["drive"]["true_distance_m"] == report["drive"]["true_distance_m"];
    EXPECT_FALSE(same);
  }
}

TEST(RoverCampaign, BadInputIsExitTwoAndWritesNothing) {
  const fs::path d = work_dir() / "bad";
  EXPECT_EQ(run("campaign '" + kScenario + "' --out '" + d.string() + "'").first, 2);  // no --runs
  EXPECT_EQ(run(campaign_args(d, "--shard 3/3")).first, 2);
  EXPECT_EQ(run(campaign_args(d, "--jobs 0")).first, 2);
  EXPECT_EQ(run("campaign --runs 2 --out '" + d.string() + "'").first, 2);  // no scenario
  EXPECT_EQ(run("campaign '" + kScenario + "' '" + kScenario + "' --runs 2 --out '" + d.string() + "'").first, 2);
  EXPECT_FALSE(fs::exists(d));
  // A directory holding another campaign's runs is refused and left as it is.
  const fs::path& ref = reference();
  const fs::path other = work_dir() / "other";
  fs::create_directories(other);
  fs::copy_file(ref / "runs.jsonl", other / "runs.jsonl");
  const auto [code, text] = run(campaign_args(other, "--seed-base 5"));
  EXPECT_EQ(code, 2) << text;
  EXPECT_EQ(slurp(other / "runs.jsonl"), slurp(ref / "runs.jsonl"));
  EXPECT_EQ(run("campaign merge '" + (work_dir() / "nowhere").string() + "' --out '" + d.string() + "'").first, 2);
  // --campaign-faults on a scenario without a campaign: block.
  EXPECT_EQ(run("drive '" + std::string(MER_SCENARIO_DIR) + "/flat-arcs.yaml' --campaign-faults --out '" +
                (work_dir() / "nocampaign").string() + "'")
                .first,
            2);
}

}  // namespace
}  // namespace mer::test::cli
