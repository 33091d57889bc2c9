// params.cpp — `rover params [--profile P]`: every parameter of the registry
// (platform/registry.hpp) as an aligned table: name, group, type, unit, range, default, the
// profile's value, doc. Under --profile the range shown is the profile's (Table 3 narrows two) and
// values or ranges that differ from the default are marked with '*'.
#include "mer/platform/registry.hpp"
#include "mer/sim/sim_params.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <span>
#include <system_error>
#include <vector>

#include "commands.hpp"

namespace mer::rover {

namespace {

// Shortest text that reads back as the same double ("30", "0.0375", "1e-09").
std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc{}) return "?";
  return {buffer.data(), end};
}

constexpr std::size_t kColumns = 9;
using Row = std::array<std::string, kColumns>;

void print_table(const std::optional<platform::Profile> profile) {
  const std::span<const platform::ParamInfo> all = sim::param_registry().params();
  std::vector<Row> rows;
  rows.push_back({"name", "group", "type", "unit", "min", "max", "default",
                  profile ? std::string(platform::name(*profile)) : std::string(), "doc"});
  std::size_t differing = 0;
  for (const platform::ParamInfo& d : all) {
    const platform::Range r = profile ? d.range_for(*profile) : d.range;
    std::string value;
    if (profile) {
      value = format_number(d.value(*profile));
      if (d.value(*profile) != d.default_value || r.min != d.range.min || r.max != d.range.max) {
        value += " *";
        ++differing;
      }
    }
    rows.push_back({std::string(d.name), std::string(platform::name(d.group)),
                    std::string(kernel::name(d.type)), std::string(d.unit), format_number(r.min),
                    format_number(r.max), format_number(d.default_value), value, std::string(d.doc)});
  }
  std::array<std::size_t, kColumns> width{};
  for (const Row& row : rows) {
    for (std::size_t c = 0; c < kColumns; ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::printf("# %zu parameters (kernel, drive, sapp, nav, img, camera, sim); 'rover drive --param NAME=VALUE' "
              "or a scenario's params: sets one, checked against its range; SET_PARAM changes one "
              "during the sol, except the sim.* and img.* ones (fixed for the sol).\n",
              all.size());
  if (profile) {
    std::printf("# profile %s: %zu parameters differ from the default in value or range (marked *; "
                "min/max show the profile's range, after the paper's Table 3).\n",
                std::string(platform::name(*profile)).c_str(), differing);
  }
  for (const Row& row : rows) {
    std::string line;
    for (std::size_t c = 0; c < kColumns; ++c) {
      if (width[c] == 0) continue;  // the profile column, when no profile was asked for
      line += row[c];
      if (c + 1 < kColumns) line.append(width[c] - row[c].size() + 2, ' ');
    }
    std::puts(line.c_str());
  }
}

int run_params(Args args) {
  std::optional<platform::Profile> profile;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    std::string_view value;
    if (arg == "--profile") {
      if (i + 1 == args.size()) {
        std::fputs("rover params: --profile needs a value (spirit or opportunity)\n", stderr);
        return kExitBadInput;
      }
      value = args[++i];
    } else if (arg.starts_with("--profile=")) {
      value = arg.substr(std::string_view("--profile=").size());
    } else {
      std::fprintf(stderr, "rover params: unknown argument '%s' (see 'rover params --help')\n",
                   std::string(arg).c_str());
      return kExitBadInput;
    }
    profile = platform::parse_profile(value);
    if (!profile) {
      std::fprintf(stderr, "rover params: unknown profile '%s' (known: spirit, opportunity)\n",
                   std::string(value).c_str());
      return kExitBadInput;
    }
  }
  print_table(profile);
  return kExitOk;
}

}  // namespace

const Subcommand kParamsCommand{
    "params",
    "every parameter: name, type, unit, range, default, profile value, doc",
    "usage: rover params [--profile spirit|opportunity]\n"
    "\n"
    "Prints every parameter of the parameter registry as an aligned table: name, group (kernel,\n"
    "drive, sapp, nav, img, sim), type (real, count, flag), unit, min, max, default, the value under\n"
    "--profile when one is given, and one line of doc. The Spirit and Opportunity profiles follow\n"
    "the paper's Table 3: grid size, stereo range and autonav camera differ in value; the max\n"
    "distance between image acquisitions and the max Visodom failures differ in range.\n"
    "\n"
    "options:\n"
    "  --profile P  spirit or opportunity (the paper's Table 3); anything else is exit 2\n"
    "  -h, --help   this text\n",
    &run_params,
};

}  // namespace mer::rover
