// check.cpp — `rover check SCENARIO…`: validates scenario files without running them.
//
// Each file goes through the same strict loader `rover drive` uses (mer::sim::load_scenario). A
// good file prints `OK <file>: <name>, N commands, M faults` on stdout; the first bad one prints
// its one-line error (`file:line: key.path: problem`) on stderr and ends the run with exit 2.
#include <cstdio>
#include <string>
#include <string_view>

#include "commands.hpp"
#include "mer/sim/outputs/text.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::rover {

namespace {

int run_check(Args args) {
  if (args.empty()) {
    std::fputs("rover check: no scenario file given (usage: rover check SCENARIO...)\n", stderr);
    return kExitBadInput;
  }
  for (const std::string_view arg : args) {
    // "-" alone is not stdin here: a scenario is a named file, and messages name it.
    if (arg.starts_with("-")) {
      std::fprintf(stderr, "rover check: unknown option '%s' (see 'rover check --help')\n",
                   std::string(arg).c_str());
      return kExitBadInput;
    }
  }
  for (const std::string_view arg : args) {
    const auto scenario = sim::load_scenario(std::string(arg));
    if (!scenario) {
      std::fprintf(stderr, "%s\n", scenario.error().text().c_str());
      return kExitBadInput;
    }
    // What `rover drive` refuses after loading (the start-up), found by the same code.
    if (const auto started = sim::check_start(*scenario, {}); !started) {
      std::fprintf(stderr, "%s\n", sim::terminal_safe(started.error().text()).c_str());
      return started.error().bad_input() ? kExitBadInput : kExitInternalError;
    }
    std::printf("OK %s: %s, %zu commands, %zu faults\n", sim::terminal_safe(arg).c_str(),
                sim::terminal_safe(scenario->name).c_str(), scenario->sequence.size(), scenario->faults.size());
  }
  return kExitOk;
}

}  // namespace

const Subcommand kCheckCommand{
    "check",
    "validate scenario files without running them",
    "usage: rover check SCENARIO...\n"
    "\n"
    "Loads each scenario file with the same strict loader `rover drive` uses and reports, per\n"
    "file, either\n"
    "  OK <file>: <name>, N commands, M faults        (stdout; N = sequence commands)\n"
    "or, for the first bad file, one line on stderr and no further files:\n"
    "  <file>:<line>: <key path>: <what is wrong>     e.g. s.yaml:12: sequence[2].radius_m: ...\n"
    "\n"
    "Checked: YAML syntax, empty or binary (NUL byte, control character, invalid UTF-8) files,\n"
    "duplicate and unknown keys, wrong types, missing required keys, NaN/.inf, out-of-range\n"
    "values, parameter overrides against each parameter's range for the profile, unknown\n"
    "commands, driving modes (and modes a command does not take), fault kinds, motors, cameras\n"
    "and message routes, times of day, the `expect:` block, and every number against its\n"
    "documented range (sim/README.md \"Bounds of a scenario\"). Then the start-up `rover drive`\n"
    "would do: the terrain, the rover placed and settled at its start, the flight software (a\n"
    "second or so). Limits that are parameters (e.g. an arc radius under min_turn_radius_m) are\n"
    "the kernel's at run time, not errors here.\n"
    "\n"
    "options:\n"
    "  -h, --help   this text\n"
    "\n"
    "exit status: 0 every file is valid, 2 a file is bad (or no file given), 1 internal error.\n",
    &run_check,
};

}  // namespace mer::rover
