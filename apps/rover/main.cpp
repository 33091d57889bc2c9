// main.cpp — `rover`: dispatches `rover [--help|--version] SUB [ARGS…]` to the subcommands of
// commands.hpp. No CLI library: the grammar is small, and every message names the argument it
// rejects (SPEC.md: bad input is exit 2).
#include <array>
#include <cstdio>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "commands.hpp"
#include "mer/version.hpp"

namespace mer::rover {

namespace {

int run_kernel_demo_command(Args args) {
  if (!args.empty()) {
    std::fprintf(stderr, "rover kernel-demo: unknown argument '%s' (it takes none)\n",
                 std::string(args.front()).c_str());
    return kExitBadInput;
  }
  return run_kernel_demo();
}

const Subcommand kKernelDemoCommand{
    "kernel-demo",
    "drive the safety kernel through a scripted sequence, no simulator",
    "usage: rover kernel-demo\n"
    "\n"
    "Runs the safety kernel alone through a short scripted sequence of commands, proposals and\n"
    "sensor readings and prints what it admits, vetoes and faults. Needs no simulator.\n"
    "\n"
    "options:\n"
    "  -h, --help   this text\n",
    &run_kernel_demo_command,
};

const std::array<const Subcommand*, 6> kSubcommands = {&kDriveCommand,  &kCampaignCommand, &kCheckCommand,
                                                       &kStereoCommand, &kParamsCommand,   &kKernelDemoCommand};

bool is_help(std::string_view arg) noexcept { return arg == "--help" || arg == "-h"; }

void print_usage(std::FILE* out) {
  std::fputs(
      "usage: rover [--help] [--version] SUBCOMMAND [ARGS...]\n"
      "\n"
      "mer-mobility: the Mars Exploration Rover surface-mobility flight software, rebuilt around\n"
      "a formally-checked safety kernel.\n"
      "\n"
      "subcommands:\n",
      out);
  for (const Subcommand* sub : kSubcommands) {
    std::fprintf(out, "  %-12s %s\n", std::string(sub->name).c_str(),
                 std::string(sub->summary).c_str());
  }
  std::fputs(
      "\n"
      "'rover SUBCOMMAND --help' documents each one's flags.\n"
      "exit status: 0 run completed, 1 internal error, 2 bad input.\n",
      out);
}

int dispatch(Args args) {
  if (args.empty()) {
    print_usage(stderr);
    return kExitBadInput;
  }
  const std::string_view first = args.front();
  if (is_help(first)) {
    print_usage(stdout);
    return kExitOk;
  }
  if (first == "--version") {
    std::printf("rover (mer-mobility) %s\n", kMerVersion);
    return kExitOk;
  }
  if (first.starts_with("-")) {
    std::fprintf(stderr, "rover: unknown option '%s' (see 'rover --help')\n",
                 std::string(first).c_str());
    return kExitBadInput;
  }
  for (const Subcommand* sub : kSubcommands) {
    if (first != sub->name) continue;
    const Args rest = args.subspan(1);
    for (const std::string_view arg : rest) {
      if (is_help(arg)) {
        std::fputs(std::string(sub->usage).c_str(), stdout);
        return kExitOk;
      }
    }
    return sub->run(rest);
  }
  std::fprintf(stderr, "rover: unknown subcommand '%s' (see 'rover --help')\n",
               std::string(first).c_str());
  return kExitBadInput;
}

}  // namespace

}  // namespace mer::rover

int main(int argc, char** argv) {
  try {
    const std::vector<std::string_view> args(argv + 1, argv + argc);
    const int code = mer::rover::dispatch(args);
    if (std::fflush(stdout) != 0) {
      std::fputs("rover: cannot write to stdout\n", stderr);
      return mer::rover::kExitInternalError;
    }
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rover: internal error: %s\n", e.what());
    return mer::rover::kExitInternalError;
  }
}
