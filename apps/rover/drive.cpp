// drive.cpp — `rover drive [SCENARIO] [--out DIR] [--seed N] [--profile P] [--param NAME=VALUE]…`:
// one simulated sol (SPEC.md). Loads the scenario (or the built-in default), runs it through the
// simulator (sim/runner.hpp), writes report.json, telemetry.csv, map.png and report.html into
// DIR (default: ./rover-out), prints a one-screen summary on stdout and progress on stderr.
//
// Exit: 0 the run completed (whatever the drive's outcome); 2 bad input (nothing written);
// 1 internal error; 3 the run completed but the scenario's own `expect:` block was not met.
#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>

#include "commands.hpp"
#include "mer/sim/outputs.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::rover {

namespace {

constexpr int kExitExpectationMissed = 3;

int bad(const std::string& message) {
  std::fprintf(stderr, "rover drive: %s\n", message.c_str());
  return kExitBadInput;
}

std::optional<double> parse_double(std::string_view text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc{} || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

struct DriveArgs {
  std::optional<std::string> scenario_path;
  std::string out_dir = "rover-out";
  sim::RunOptions options;
};

// One option with its value (from "--flag value" or "--flag=value"); an error message or nothing.
std::optional<std::string> apply_option(std::string_view flag, std::string_view v, DriveArgs& d) {
  if (flag == "--out") {
    if (v.empty()) return "--out needs a directory";
    d.out_dir = std::string(v);
  } else if (flag == "--seed") {
    std::uint64_t seed = 0;
    const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), seed);
    if (ec != std::errc{} || end != v.data() + v.size() || v.empty()) {
      return "--seed '" + std::string(v) + "' is not a non-negative integer";
    }
    d.options.seed = seed;
  } else if (flag == "--profile") {
    if (v == "spirit") {
      d.options.profile = sim::ProfileName::spirit;
    } else if (v == "opportunity") {
      d.options.profile = sim::ProfileName::opportunity;
    } else {
      return "unknown profile '" + std::string(v) + "' (known: spirit, opportunity)";
    }
  } else {  // --param
    const auto eq = v.find('=');
    const auto num = eq == std::string_view::npos ? std::nullopt : parse_double(v.substr(eq + 1));
    if (!num) return "--param '" + std::string(v) + "' is not NAME=NUMBER";
    d.options.params.emplace_back(std::string(v.substr(0, eq)), *num);
  }
  return std::nullopt;
}

std::optional<std::string> parse_args(Args args, DriveArgs& d) {
  static constexpr std::array<std::string_view, 4> kValued = {"--out", "--seed", "--profile", "--param"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    const auto* const flag = std::find_if(kValued.begin(), kValued.end(), [&](std::string_view f) {
      return a == f || (a.starts_with(f) && a.size() > f.size() && a[f.size()] == '=');
    });
    if (flag != kValued.end()) {
      std::string_view value;
      if (a == *flag) {
        if (i + 1 == args.size()) return std::string(*flag) + " needs a value";
        value = args[++i];
      } else {
        value = a.substr(flag->size() + 1);
      }
      if (auto err = apply_option(*flag, value, d)) return err;
    } else if (a == "--quiet") {
      d.options.progress = false;
    } else if (a.starts_with("-")) {
      return "unknown option '" + std::string(a) + "' (see 'rover drive --help')";
    } else if (d.scenario_path) {
      return "one SCENARIO at a time ('" + std::string(a) + "' is a second one)";
    } else {
      d.scenario_path = std::string(a);
    }
  }
  return std::nullopt;
}

int run_drive(Args args) {
  DriveArgs d;
  d.options.progress = true;
  if (auto err = parse_args(args, d)) return bad(*err);
  const std::optional<std::string>& scenario_path = d.scenario_path;
  const std::string& out_dir = d.out_dir;
  sim::RunOptions& options = d.options;

  auto scenario = scenario_path ? sim::load_scenario(*scenario_path) : sim::default_scenario();
  if (!scenario) {
    std::fprintf(stderr, "%s\n", scenario.error().text().c_str());
    return kExitBadInput;
  }
  // --out is checked (created, writable, not in use by another run) and locked before simulating.
  auto out = sim::OutputDir::open(out_dir);
  if (!out) return bad("--out: " + sim::terminal_safe(out.error().message));
  if (options.progress) {
    const std::string name = sim::terminal_safe(scenario->name);
    const std::string file = sim::terminal_safe(scenario->file);
    const unsigned long long seed = options.seed.value_or(scenario->seed);
    options.started = [name, file, seed] {
      std::fprintf(stderr, "rover: %s (%s), seed %llu\n", name.c_str(), file.c_str(), seed);
    };
  }
  auto run = sim::run_scenario(*scenario, options);
  if (!run) {
    std::fprintf(stderr, "rover drive: %s\n", run.error().text().c_str());
    return run.error().bad_input() ? kExitBadInput : kExitInternalError;
  }
  if (auto written = sim::write_outputs(run->record, run->terrain, *out); !written) {
    std::fprintf(stderr, "rover drive: %s\n", written.error().c_str());
    return kExitInternalError;
  }
  std::fputs(sim::summary_text(run->record).c_str(), stdout);
  std::printf("outputs: %s/{report.json,telemetry.csv,map.png,report.html}\n", out_dir.c_str());
  if (!run->expectation_failures.empty()) {
    std::printf("expect: NOT MET\n");
    for (const std::string& f : run->expectation_failures) std::printf("  - %s\n", f.c_str());
    return kExitExpectationMissed;
  }
  if (!scenario->expect.empty()) std::printf("expect: met\n");
  return kExitOk;
}

}  // namespace

const Subcommand kDriveCommand{
    "drive",
    "one simulated sol: terrain, flight software, faults, report",
    "usage: rover drive [SCENARIO] [--out DIR] [--seed N] [--profile spirit|opportunity]\n"
    "                   [--param NAME=VALUE]... [--quiet]\n"
    "\n"
    "One simulated sol: builds the scenario's terrain, runs its command sequence through the flight\n"
    "software (platform objects, the safety kernel, path selection) against the Bullet rover,\n"
    "injects its faults, and writes DIR/report.json, telemetry.csv, map.png and report.html.\n"
    "Progress goes to stderr, a one-screen summary to stdout.\n"
    "\n"
    "With no SCENARIO it runs the built-in default: a 100 m GO_TO_WAYPOINT across Viking-Lander-1-\n"
    "like terrain (Golombek-Rapp rocks, k = 0.07). Terrain assessment (stereo, GESTALT) is not built\n"
    "yet, so that drive is blind (mode blind_goto): the report shows honestly what it hits.\n"
    "\n"
    "options:\n"
    "  --out DIR           output directory (default ./rover-out); created if missing\n"
    "  --seed N            overrides the scenario's seed (terrain and sensor noise)\n"
    "  --profile P         spirit or opportunity (parameter profile, the paper's Table 3)\n"
    "  --param NAME=VALUE  overrides a parameter (see 'rover params'); checked against its range\n"
    "  --quiet             no progress on stderr\n"
    "  -h, --help          this text\n"
    "\n"
    "exit status: 0 the run completed (whatever the drive's outcome: the report says); 2 bad input\n"
    "(the message names the file, line and problem; nothing is written); 1 internal error;\n"
    "3 the run completed but the scenario's own expect: block was not met.\n",
    &run_drive,
};

}  // namespace mer::rover
