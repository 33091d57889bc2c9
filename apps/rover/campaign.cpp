// campaign.cpp — `rover campaign SCENARIO… --runs N [--jobs J] [--shard I/N] [--seed-base S]
// [--out DIR] [--quiet]` and `rover campaign merge DIR… [--out DIR]` (SPEC.md, README
// "rover campaign"). The plan, monitors, lines and summary are sim/campaign; this file is the
// command line, the worker processes and the progress line.
//
// Exit: 0 the campaign completed and no monitor was violated (whatever the drives' outcomes);
// 4 it completed and a monitor was violated in some run; 2 bad input (nothing written);
// 1 internal error.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include "commands.hpp"
#include "options.hpp"
#include "mer/sim/campaign/monitors.hpp"
#include "mer/sim/campaign/plan.hpp"
#include "mer/sim/campaign/results.hpp"
#include "mer/sim/campaign/run_log.hpp"
#include "mer/sim/motor_controller.hpp"
#include "mer/sim/outputs.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::rover {

namespace {

namespace fs = std::filesystem;
namespace cmp = sim::campaign;
using Clock = std::chrono::steady_clock;

constexpr int kExitMonitorViolated = 4;
constexpr const char* kRunsFile = "runs.jsonl";

int bad(const std::string& message) { return bad_input("campaign", message); }

struct CampaignArgs {
  std::vector<std::string> scenarios;
  std::optional<std::uint64_t> runs;
  std::uint32_t jobs = 1;
  cmp::Shard shard;
  std::optional<std::uint64_t> seed_base;
  std::string out_dir = "campaign-out";
  bool progress = true;
};

std::optional<std::uint64_t> parse_u64(std::string_view v) {
  std::uint64_t x = 0;
  const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), x);
  if (v.empty() || ec != std::errc{} || end != v.data() + v.size()) return std::nullopt;
  return x;
}

std::optional<std::string> apply_option(std::string_view flag, std::string_view v, CampaignArgs& c) {
  if (flag == "--out") {
    if (v.empty()) return "--out needs a directory";
    c.out_dir = std::string(v);
  } else if (flag == "--runs") {
    const auto n = parse_u64(v);
    if (!n || *n == 0 || *n > 10'000'000) return "--runs '" + std::string(v) + "' is not a whole number in 1 .. 10000000";
    c.runs = n;
  } else if (flag == "--jobs") {
    const auto n = parse_u64(v);
    if (!n || *n == 0 || *n > 1024) return "--jobs '" + std::string(v) + "' is not a whole number in 1 .. 1024";
    c.jobs = static_cast<std::uint32_t>(*n);
  } else if (flag == "--shard") {
    auto s = cmp::parse_shard(v);
    if (!s) return s.error();
    c.shard = *s;
  } else {  // --seed-base
    const auto n = parse_u64(v);
    if (!n) return "--seed-base '" + std::string(v) + "' is not a non-negative integer";
    c.seed_base = n;
  }
  return std::nullopt;
}

std::optional<std::string> parse_args(Args args, CampaignArgs& c) {
  static constexpr std::array<std::string_view, 5> kValued = {"--out", "--runs", "--jobs", "--shard", "--seed-base"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto option = valued_option(args, i, kValued);
    if (!option) return option.error();
    if (*option) {
      if (auto err = apply_option((*option)->flag, (*option)->value, c)) return err;
    } else if (a == "--quiet") {
      c.progress = false;
    } else if (a.starts_with("-")) {
      return "unknown option '" + std::string(a) + "' (see 'rover campaign --help')";
    } else {
      if (std::find(c.scenarios.begin(), c.scenarios.end(), a) != c.scenarios.end()) {
        return "scenario '" + std::string(a) + "' is given twice";
      }
      c.scenarios.emplace_back(a);
    }
  }
  if (c.scenarios.empty()) return "needs at least one SCENARIO (see 'rover campaign --help')";
  if (!c.runs) return "needs --runs N";
  return std::nullopt;
}

// One run of the plan.
struct PlannedRun {
  std::size_t scenario = 0;  // index into the loaded scenarios
  std::uint64_t run = 0;
  std::uint64_t seed = 0;
};

// Shell-quoted for the printed replay command (single quotes unless the text is plain).
std::string shell_quote(const std::string& s) {
  const bool plain = !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) {
    return (std::isalnum(static_cast<unsigned char>(ch)) != 0) || std::string_view("/._-+=:,").find(ch) != std::string_view::npos;
  });
  if (plain) return s;
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// The replay writes to ./replay-<stem>-<run>: a name of the run alone, so that the line (and the
// summary) does not depend on which --out or shard made it.
std::string replay_command(const sim::Scenario& s, std::uint64_t run, std::uint64_t seed) {
  std::string cmd = "rover drive " + shell_quote(s.file) + " --seed " + std::to_string(seed);
  if (s.campaign && s.campaign->faults) cmd += " --campaign-faults";
  return cmd + " --out " + shell_quote("replay-" + fs::path(s.file).stem().string() + "-" + std::to_string(run));
}

cmp::MonitorLimits limits_of(const platform::ParamSet& p) {
  cmp::MonitorLimits l;
  l.tilt_limit_deg = p.get("tilt_limit_deg");
  l.rocker_limit_deg = p.get("rocker_limit_deg");
  l.bogie_limit_deg = p.get("bogie_limit_deg");
  l.north_check = p.get("north_check_enabled") != 0.0;
  l.north_tilt_min_deg = p.get("north_tilt_min_deg");
  l.imu_timeout_s = p.get("sapp.imu_timeout_s");
  l.step_timeout_factor = p.get("step_timeout_factor");
  l.step_timeout_margin_s = p.get("step_timeout_margin_s");
  l.steer_time_s = p.get("steer_time_s");
  l.nominal_speed_mps = p.get("nominal_speed_mps");
  l.nominal_turn_rate_dps = p.get("nominal_turn_rate_dps");
  l.stall_time_s = std::max(sim::wheel_motor_params().stall_time_s, sim::steer_motor_params().stall_time_s);
  return l;
}

// One run, start to line: the scenario with its drawn faults, the simulator, the monitors.
std::string run_one(const sim::Scenario& scenario, const PlannedRun& p) {
  const Clock::time_point t0 = Clock::now();
  cmp::CampaignRun cr = cmp::with_campaign_faults(scenario, p.seed);
  sim::RunOptions options;
  options.seed = p.seed;
  cmp::RunFacts facts;
  facts.scenario = &scenario;
  facts.run = p.run;
  facts.seed = p.seed;
  facts.drawn = cr.drawn;
  facts.replay = replay_command(scenario, p.run, p.seed);
  auto params = sim::run_parameters(cr.scenario, options);
  tl::expected<sim::RunResult, sim::RunError> result = params ? sim::run_scenario(cr.scenario, options)
                                                              : tl::expected<sim::RunResult, sim::RunError>(
                                                                    tl::unexpected(params.error()));
  if (result) {
    facts.record = &result->record;
    facts.violations = cmp::run_monitors({cr.scenario, result->record, cr.scenario.faults, limits_of(*params)});
  } else {
    facts.error = result.error().text();
  }
  facts.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return cmp::run_line(facts);
}

// A worker process: runs todo[w], todo[w + J], … and appends each line; one byte on `progress`
// per finished run. Dies with its parent (a killed campaign leaves no orphan still appending).
[[noreturn]] void worker(const std::vector<sim::Scenario>& scenarios, const std::vector<PlannedRun>& todo,
                         std::size_t w, std::size_t jobs, const cmp::RunLog& parent_log, int progress_fd) {
  static_cast<void>(::prctl(PR_SET_PDEATHSIG, SIGKILL));
  auto log = parent_log.reopen();
  if (!log) {
    std::fprintf(stderr, "rover campaign: %s\n", log.error().c_str());
    ::_exit(kExitInternalError);
  }
  for (std::size_t k = w; k < todo.size(); k += jobs) {
    const std::string line = run_one(scenarios[todo[k].scenario], todo[k]);
    if (auto ok = log->append(line); !ok) {
      std::fprintf(stderr, "rover campaign: %s\n", ok.error().c_str());
      ::_exit(kExitInternalError);
    }
    const char done = 1;
    static_cast<void>(::write(progress_fd, &done, 1));
  }
  std::fflush(stderr);
  ::_exit(kExitOk);
}

// Forks the workers, prints progress from their bytes, waits; false when one failed.
bool run_workers(const std::vector<sim::Scenario>& scenarios, const std::vector<PlannedRun>& todo, std::size_t jobs,
                 const cmp::RunLog& log, std::size_t done_before, std::size_t planned, const CampaignArgs& c) {
  std::array<int, 2> pipe_fd{};
  if (::pipe(pipe_fd.data()) != 0) return false;
  std::fflush(stdout);
  std::fflush(stderr);
  std::vector<pid_t> pids;
  for (std::size_t w = 0; w < jobs; ++w) {
    const pid_t pid = ::fork();
    if (pid < 0) return false;
    if (pid == 0) {
      ::close(pipe_fd[0]);
      worker(scenarios, todo, w, jobs, log, pipe_fd[1]);
    }
    pids.push_back(pid);
  }
  ::close(pipe_fd[1]);
  const Clock::time_point t0 = Clock::now();
  std::size_t finished = 0;
  std::array<char, 64> buffer{};
  while (true) {
    const ssize_t n = ::read(pipe_fd[0], buffer.data(), buffer.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    finished += static_cast<std::size_t>(n);
    if (c.progress) {
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      const double rate = static_cast<double>(finished) / std::max(elapsed, 1e-9);
      const double left = static_cast<double>(todo.size() - finished) / std::max(rate, 1e-9);
      std::fprintf(stderr, "rover campaign: %zu/%zu runs done (%zu this session), %.2f runs/s, ~%.0f s left\n",
                   done_before + finished, planned, finished, rate, left);
    }
  }
  ::close(pipe_fd[0]);
  bool ok = true;
  for (const pid_t pid : pids) {
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ok = false;
  }
  return ok;
}

// Summary, table, campaign.html from the lines; publishes summary.json and campaign.html (and,
// for a merge, the merged runs.jsonl in the same set); prints the table and every run not passed
// with its replay command.
int finish(sim::OutputDir& out, const std::vector<std::string>& lines, bool with_runs_file) {
  auto outputs = cmp::summarize(lines);
  if (!outputs) {
    std::fprintf(stderr, "rover campaign: %s\n", outputs.error().c_str());
    return kExitInternalError;
  }
  std::vector<sim::OutputFile> files = {{"summary.json", outputs->summary_json}, {"campaign.html", outputs->html}};
  if (with_runs_file) {
    std::string merged;
    for (const std::string& l : outputs->lines) merged += l + "\n";
    files.push_back({kRunsFile, std::move(merged)});
  }
  if (auto ok = out.commit(files); !ok) {
    std::fprintf(stderr, "rover campaign: %s\n", ok.error().c_str());
    return kExitInternalError;
  }
  std::fputs(outputs->table.c_str(), stdout);
  if (!outputs->failed.empty()) {
    std::printf("runs not passed (each line replays one exactly):\n");
    for (const std::string& f : outputs->failed) std::printf("  %s\n", sim::terminal_safe(f).c_str());
  }
  std::printf("outputs: %s/{runs.jsonl,summary.json,campaign.html}\n", out.path().c_str());
  const bool violated = std::any_of(outputs->failed.begin(), outputs->failed.end(),
                                    [](const std::string& f) { return f.starts_with("violation "); });
  return violated ? kExitMonitorViolated : kExitOk;
}

// Every SCENARIO loaded, and refused before any output when run_scenario would refuse every run
// of it (parameters, faults); an error message (already printed) otherwise.
std::optional<std::vector<sim::Scenario>> load_all(const CampaignArgs& c) {
  std::vector<sim::Scenario> scenarios;
  for (const std::string& path : c.scenarios) {
    auto s = sim::load_scenario(path);
    if (!s) {
      std::fprintf(stderr, "%s\n", s.error().text().c_str());
      return std::nullopt;
    }
    if (auto p = sim::run_parameters(*s, {}); !p) {
      std::fprintf(stderr, "rover campaign: %s\n", p.error().text().c_str());
      return std::nullopt;
    }
    scenarios.push_back(*std::move(s));
  }
  return scenarios;
}

using RunId = std::pair<std::string, std::uint64_t>;  // (file, run)

// The plan: every (scenario, run) of this shard, with its derived seed.
std::vector<PlannedRun> make_plan(const std::vector<sim::Scenario>& scenarios, const CampaignArgs& c,
                                  std::map<RunId, std::uint64_t>& seed_of) {
  std::vector<PlannedRun> plan;
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    const std::uint64_t base = c.seed_base.value_or(scenarios[s].seed);
    for (std::uint64_t i = 0; i < *c.runs; ++i) {
      if (!cmp::in_shard(s * *c.runs + i, c.shard)) continue;
      plan.push_back({s, i, cmp::run_seed(base, i)});
      seed_of[{scenarios[s].file, i}] = plan.back().seed;
    }
  }
  return plan;
}

// Resume: the runs already in the log, which must all be runs of this plan with its seeds; the
// index of the first line that is not, otherwise.
tl::expected<std::set<RunId>, std::size_t> finished_runs(const cmp::RunLog& log, const std::map<RunId, std::uint64_t>& seed_of) {
  std::set<RunId> done;
  for (std::size_t i = 0; i < log.lines().size(); ++i) {
    auto key = cmp::key_of(log.lines()[i]);
    if (!key) return tl::unexpected(i);
    const auto planned = seed_of.find({key->file, key->run});
    if (planned == seed_of.end() || planned->second != key->seed) return tl::unexpected(i);
    done.insert({key->file, key->run});
  }
  return done;
}

int run_campaign(Args args) {
  CampaignArgs c;
  if (auto err = parse_args(args, c)) return bad(*err);
  const auto scenarios = load_all(c);
  if (!scenarios) return kExitBadInput;
  std::map<RunId, std::uint64_t> seed_of;
  const std::vector<PlannedRun> plan = make_plan(*scenarios, c, seed_of);
  auto out = sim::OutputDir::open(c.out_dir);
  if (!out) return bad("--out: " + sim::terminal_safe(out.error().message));
  auto log = cmp::RunLog::open(out->path() / kRunsFile);
  if (!log) {
    std::fprintf(stderr, "rover campaign: %s\n", log.error().c_str());
    return kExitInternalError;
  }
  if (log->torn_bytes() > 0 && c.progress) {
    std::fprintf(stderr, "rover campaign: removed a torn last line (%zu bytes) from %s; that run is rerun\n",
                 log->torn_bytes(), kRunsFile);
  }
  const auto done = finished_runs(*log, seed_of);
  if (!done) {
    return bad("--out: " + out->path().string() + "/" + kRunsFile + " line " + std::to_string(done.error() + 1) +
               " is not a run of this campaign (other scenarios, --runs, --shard or --seed-base); use another --out");
  }
  std::vector<PlannedRun> todo;
  for (const PlannedRun& p : plan) {
    if (!done->contains({(*scenarios)[p.scenario].file, p.run})) todo.push_back(p);
  }
  if (c.progress) {
    std::fprintf(stderr, "rover campaign: %zu runs in this shard (%u/%u), %zu done before, %zu to run on %u jobs\n",
                 plan.size(), c.shard.index, c.shard.count, plan.size() - todo.size(), todo.size(), c.jobs);
  }
  const std::size_t jobs = std::min<std::size_t>(c.jobs, std::max<std::size_t>(todo.size(), 1));
  if (!todo.empty() && !run_workers(*scenarios, todo, jobs, *log, plan.size() - todo.size(), plan.size(), c)) {
    std::fprintf(stderr, "rover campaign: a worker failed; the finished runs are kept, rerun to resume\n");
    return kExitInternalError;
  }
  auto lines = cmp::read_run_lines(out->path() / kRunsFile);
  if (!lines) {
    std::fprintf(stderr, "rover campaign: %s\n", lines.error().c_str());
    return kExitInternalError;
  }
  return finish(*out, *lines, false);
}

// `rover campaign merge DIR… [--out DIR]`: the runs.jsonl of every DIR, as one campaign.
int run_merge(Args args) {
  std::vector<std::string> dirs;
  std::string out_dir = "campaign-merged";
  static constexpr std::array<std::string_view, 1> kValued = {"--out"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    auto option = valued_option(args, i, kValued);
    if (!option) return bad_input("campaign merge", option.error());
    if (*option) {
      out_dir = std::string((*option)->value);
    } else if (args[i].starts_with("-")) {
      return bad_input("campaign merge", "unknown option '" + std::string(args[i]) + "' (see 'rover campaign --help')");
    } else {
      dirs.emplace_back(args[i]);
    }
  }
  if (dirs.empty()) return bad_input("campaign merge", "needs at least one DIR");
  std::vector<std::string> lines;
  for (const std::string& d : dirs) {
    auto more = cmp::read_run_lines(fs::path(d) / kRunsFile);
    if (!more) return bad_input("campaign merge", sim::terminal_safe(more.error()));
    lines.insert(lines.end(), more->begin(), more->end());
  }
  if (auto check = cmp::summarize(lines); !check) return bad_input("campaign merge", check.error());
  auto out = sim::OutputDir::open(out_dir);
  if (!out) return bad_input("campaign merge", "--out: " + sim::terminal_safe(out.error().message));
  return finish(*out, lines, true);
}

int dispatch_campaign(Args args) {
  if (!args.empty() && args.front() == "merge") return run_merge(args.subspan(1));
  return run_campaign(args);
}

}  // namespace

const Subcommand kCampaignCommand{
    "campaign",
    "many drives over derived seeds and random faults, judged by run monitors",
    "usage: rover campaign SCENARIO... --runs N [--jobs J] [--shard I/N] [--seed-base S]\n"
    "                      [--out DIR] [--quiet]\n"
    "       rover campaign merge DIR... [--out DIR]\n"
    "\n"
    "Runs each SCENARIO N times, run i with the seed derived from the seed base (default: the\n"
    "scenario's seed) and i; where the scenario has a campaign: block, each run also gets a random\n"
    "fault schedule drawn from it with a seed derived from the run's. Every run is judged by the\n"
    "run monitors (README \"Monitors\") and appended to DIR/runs.jsonl as one line; at the end\n"
    "DIR/summary.json and DIR/campaign.html are written and a table printed. Rerunning the same\n"
    "command resumes: finished runs are skipped. Every run that did not pass prints the\n"
    "'rover drive' command that replays it exactly.\n"
    "\n"
    "options:\n"
    "  --runs N        runs per scenario (required)\n"
    "  --jobs J        worker processes (default 1)\n"
    "  --shard I/N     only the runs whose global index (scenario position x N runs + run) is I\n"
    "                  modulo N, 0 <= I < N (one task of an external scheduler; see scripts/slurm)\n"
    "  --seed-base S   the seed base for every scenario (default: each scenario's seed)\n"
    "  --out DIR       output directory (default ./campaign-out; merge: ./campaign-merged)\n"
    "  --quiet         no progress on stderr\n"
    "  -h, --help      this text\n"
    "\n"
    "merge: the runs.jsonl of the DIRs (shards of one campaign) as one campaign: the same\n"
    "summary.json as one unsharded run, apart from its timing member.\n"
    "\n"
    "exit status: 0 completed, no monitor violated (whatever the drives' outcomes); 4 completed\n"
    "and some run violated a monitor; 2 bad input (nothing written); 1 internal error.\n",
    &dispatch_campaign,
};

}  // namespace mer::rover
