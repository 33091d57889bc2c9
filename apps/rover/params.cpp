// params.cpp — `rover params [--profile P]`: every parameter as an aligned table (name, type,
// unit, range, default, profile value, doc). Today the parameters are the kernel's
// (mer::kernel::kParamTable); platform and autonomy parameters join when those layers exist.
// The Spirit and Opportunity profiles (the paper's Table 3) do not change any kernel parameter
// yet, and the output says so rather than print invented values.
#include "mer/kernel/params.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

#include "commands.hpp"

namespace mer::rover {

namespace {

enum class Profile : unsigned char { spirit, opportunity };

constexpr std::string_view name(Profile p) noexcept {
  switch (p) {
    case Profile::spirit: return "spirit";
    case Profile::opportunity: return "opportunity";
  }
  return "?";
}

std::optional<Profile> parse_profile(std::string_view text) noexcept {
  for (const Profile p : {Profile::spirit, Profile::opportunity}) {
    if (text == name(p)) return p;
  }
  return std::nullopt;
}

// Shortest text that reads back as the same double ("30", "0.0375", "1e-09").
std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc{}) return "?";
  return {buffer.data(), end};
}

constexpr std::size_t kColumns = 8;
using Row = std::array<std::string, kColumns>;

void print_table(const std::optional<Profile> profile) {
  const std::string profile_title = profile ? std::string(name(*profile)) : std::string();
  std::array<Row, kernel::kParamCount + 1> rows{};
  rows[0] = {"name", "type", "unit", "min", "max", "default", profile_title, "doc"};
  for (std::size_t i = 0; i < kernel::kParamCount; ++i) {
    const kernel::ParamDesc& d = kernel::kParamTable[i];
    const std::string default_text = format_number(d.default_value);
    // Profiles equal the defaults for every kernel parameter today.
    rows[i + 1] = {std::string(d.name),
                   std::string(kernel::name(d.type)),
                   std::string(d.unit),
                   format_number(d.min),
                   format_number(d.max),
                   default_text,
                   profile ? default_text : std::string(),
                   std::string(d.doc)};
  }

  std::array<std::size_t, kColumns> width{};
  for (const Row& row : rows) {
    for (std::size_t c = 0; c < kColumns; ++c) width[c] = std::max(width[c], row[c].size());
  }

  std::printf(
      "# %zu kernel parameters (platform and autonomy parameters arrive with those "
      "layers).\n",
      kernel::kParamCount);
  std::printf(
      "# Profiles spirit and opportunity currently equal the defaults for kernel "
      "parameters%s.\n",
      profile ? "; the profile column shows the value in use" : "");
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
  std::optional<Profile> profile;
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
    profile = parse_profile(value);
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
    "Prints every parameter as an aligned table: name, type (real, count, flag), unit, min, max,\n"
    "default, the value under --profile when one is given, and one line of doc. Today these are\n"
    "the safety kernel's parameters; the spirit and opportunity profiles do not change any of\n"
    "them yet, and the output says so.\n"
    "\n"
    "options:\n"
    "  --profile P  spirit or opportunity (the paper's Table 3); anything else is exit 2\n"
    "  -h, --help   this text\n",
    &run_params,
};

}  // namespace mer::rover
