// commands.hpp — the `rover` subcommands, one function per file, and what they share.
//
// main.cpp parses `rover [--help|--version] SUB [ARGS…]`, answers `rover SUB --help` from the
// subcommand's `usage`, and calls `run` with the arguments after SUB. Exit codes follow SPEC.md:
// 0 the run completed, 1 internal error, 2 bad input (the message on stderr names what is wrong).
//
//   int code = kParamsCommand.run(args);   // args = {"--profile", "spirit"}
#pragma once

#include <span>
#include <string_view>

namespace mer::rover {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternalError = 1;
inline constexpr int kExitBadInput = 2;

// The arguments after the subcommand name.
using Args = std::span<const std::string_view>;

struct Subcommand {
  std::string_view name;
  std::string_view summary;  // one line, for `rover --help`
  std::string_view usage;    // the full text of `rover NAME --help`
  int (*run)(Args args);     // called without --help among args
};

extern const Subcommand kParamsCommand;  // params.cpp
extern const Subcommand kDriveCommand;   // drive.cpp
extern const Subcommand kCheckCommand;   // check.cpp
extern const Subcommand kStereoCommand;  // stereo.cpp
extern const Subcommand kCampaignCommand;  // campaign.cpp

// The kernel demonstration (kernel_demo.cpp): what `rover kernel-demo` runs (the safety kernel
// alone, no simulator). Returns an exit code.
[[nodiscard]] int run_kernel_demo();

}  // namespace mer::rover
