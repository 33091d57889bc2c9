// drive.cpp — `rover drive`: one simulated sol (SPEC.md). The simulator does not exist yet, so
// for now it says so on stderr and runs the kernel demonstration; it accepts no arguments rather
// than pretend to honour a scenario, --seed or --out it cannot run.
#include <cstdio>
#include <string>

#include "commands.hpp"

namespace mer::rover {

namespace {

int run_drive(Args args) {
  if (!args.empty()) {
    const std::string arg(args.front());
    std::fprintf(stderr,
                 "rover drive: '%s' is not supported yet: scenarios and drive options arrive with "
                 "the simulator work (see 'rover drive --help')\n",
                 arg.c_str());
    return kExitBadInput;
  }
  std::fputs(
      "rover drive: the Bullet simulator arrives with the simulator work; until then this runs "
      "the kernel demonstration (rover kernel-demo)\n",
      stderr);
  return run_kernel_demo();
}

}  // namespace

const Subcommand kDriveCommand{
    "drive",
    "one simulated sol (for now: the kernel demonstration)",
    "usage: rover drive\n"
    "\n"
    "One simulated sol: terrain, the scenario's command sequence through the flight software,\n"
    "its faults, and a report.\n"
    "\n"
    "Not yet: the Bullet simulator arrives with the simulator work. Until then 'rover drive'\n"
    "takes no arguments, says so on stderr and runs 'rover kernel-demo'. SCENARIO, --out DIR,\n"
    "--seed N, --profile P and --param NAME=VALUE (SPEC.md) arrive with the simulator.\n"
    "\n"
    "options:\n"
    "  -h, --help   this text\n",
    &run_drive,
};

}  // namespace mer::rover
