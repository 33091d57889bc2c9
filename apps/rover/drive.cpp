// drive.cpp — `rover drive [SCENARIO] [--out DIR] [--seed N] [--profile P] [--param NAME=VALUE]… [--save-images]`:
// one simulated sol (SPEC.md). Loads the scenario (or the built-in default), runs it through the
// simulator (sim/runner.hpp), writes report.json, telemetry.csv, map.png and report.html into
// DIR (default: ./rover-out), prints a one-screen summary on stdout and progress on stderr.
//
// Exit: 0 the run completed (whatever the drive's outcome); 2 bad input (nothing written);
// 1 internal error; 3 the run completed but the scenario's own `expect:` block was not met.
#include <array>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "options.hpp"
#include "mer/autonomy/stereo_files.hpp"
#include "mer/platform/camera_model_json.hpp"
#include "mer/sim/campaign/plan.hpp"
#include "mer/sim/outputs.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::rover {

namespace {

constexpr int kExitExpectationMissed = 3;

int bad(const std::string& message) { return bad_input("drive", message); }

struct DriveArgs {
  std::optional<std::string> scenario_path;
  std::string out_dir = "rover-out";
  sim::RunOptions options;
  bool campaign_faults = false;  // --campaign-faults: add the campaign: block's draw for this seed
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
    auto param = parse_param(v);
    if (!param) return "--param '" + std::string(v) + "' is not NAME=NUMBER";
    d.options.params.push_back(*std::move(param));
  }
  return std::nullopt;
}

std::optional<std::string> parse_args(Args args, DriveArgs& d) {
  static constexpr std::array<std::string_view, 4> kValued = {"--out", "--seed", "--profile", "--param"};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto option = valued_option(args, i, kValued);
    if (!option) return option.error();
    if (*option) {
      if (auto err = apply_option((*option)->flag, (*option)->value, d)) return err;
    } else if (a == "--quiet") {
      d.options.progress = false;
    } else if (a == "--save-images") {
      d.options.save_images = true;
    } else if (a == "--campaign-faults") {
      d.campaign_faults = true;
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

// --save-images: every pair as two PNGs and two camera-model files (README, "Stereo").
tl::expected<std::vector<sim::OutputFile>, std::string> image_files(const sim::RunResult& run) {
  std::vector<sim::OutputFile> files;
  for (std::size_t k = 0; k < run.images.size() && k < run.record.images.size(); ++k) {
    const sim::SavedPair& pair = run.images[k];
    const sim::ImageRecord& names = run.record.images[k];
    auto left = autonomy::gray_png(pair.left.view());
    auto right = autonomy::gray_png(pair.right.view());
    if (!left || !right) return tl::unexpected("cannot encode " + names.left_png + ": " + (left ? right.error() : left.error()));
    files.push_back({names.left_png, *std::move(left)});
    files.push_back({names.right_png, *std::move(right)});
    files.push_back({names.left_model, platform::camera_model_json(pair.left_model)});
    files.push_back({names.right_model, platform::camera_model_json(pair.right_model)});
  }
  return files;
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
  if (d.campaign_faults) {
    if (!scenario->campaign || !scenario->campaign->faults) {
      return bad("--campaign-faults: " + sim::terminal_safe(scenario->file) + " has no campaign: faults: block");
    }
    scenario = sim::campaign::with_campaign_faults(*scenario, options.seed.value_or(scenario->seed)).scenario;
    scenario->expect = {};  // expect: describes the plain drive, not one with drawn faults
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
  // The images first, so report.html never links to a file that is not there.
  if (options.save_images) {
    auto files = image_files(*run);
    if (!files) {
      std::fprintf(stderr, "rover drive: %s\n", files.error().c_str());
      return kExitInternalError;
    }
    if (auto written = sim::write_files(out->path() / "images", *files); !written) {
      std::fprintf(stderr, "rover drive: %s\n", written.error().c_str());
      return kExitInternalError;
    }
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
    "                   [--param NAME=VALUE]... [--save-images] [--campaign-faults] [--quiet]\n"
    "\n"
    "One simulated sol: builds the scenario's terrain, runs its command sequence through the flight\n"
    "software (platform objects, the safety kernel, path selection) against the Bullet rover,\n"
    "injects its faults, and writes DIR/report.json, telemetry.csv, map.png and report.html.\n"
    "Progress goes to stderr, a one-screen summary to stdout.\n"
    "\n"
    "With no SCENARIO it runs the built-in default: a 100 m GO_TO_WAYPOINT across Viking-Lander-1-\n"
    "like terrain (Golombek-Rapp rocks, k = 0.07) in autonav with Spirit's front HAZCAMs: every\n"
    "step imaged, stereo, GESTALT, votes, the kernel's gate (README: what it measured).\n"
    "\n"
    "options:\n"
    "  --out DIR           output directory (default ./rover-out); created if missing\n"
    "  --seed N            overrides the scenario's seed (terrain and sensor noise)\n"
    "  --profile P         spirit or opportunity (parameter profile, the paper's Table 3)\n"
    "  --param NAME=VALUE  overrides a parameter (see 'rover params'); checked against its range\n"
    "  --save-images       also write every stereo pair IMG took (PNG) with its camera models\n"
    "                      (JSON) under DIR/images/; report.html links them per step\n"
    "  --campaign-faults   also inject the random fault schedule the scenario's campaign: block\n"
    "                      draws for this seed: exactly what run 'rover campaign' gave that seed\n"
    "                      (the scenario's expect: block, written for the plain drive, is not checked)\n"
    "  --quiet             no progress on stderr\n"
    "  -h, --help          this text\n"
    "\n"
    "exit status: 0 the run completed (whatever the drive's outcome: the report says); 2 bad input\n"
    "(the message names the file, line and problem; nothing is written); 1 internal error;\n"
    "3 the run completed but the scenario's own expect: block was not met.\n",
    &run_drive,
};

}  // namespace mer::rover
