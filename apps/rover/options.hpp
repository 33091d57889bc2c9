// options.hpp — the option parsing the `rover` subcommands share: numbers, `--param NAME=NUMBER`,
// and valued flags given as "--flag value" or "--flag=value". Every function returns an error
// message (or nothing) for the subcommand to print; none prints or exits.
//
//   static constexpr std::array<std::string_view, 2> kValued = {"--out", "--param"};
//   for (std::size_t i = 0; i < args.size(); ++i) {
//     auto opt = valued_option(args, i, kValued);   // advances i past a separate value
//     if (!opt) return opt.error();                 // "--out needs a value"
//     if (!*opt) { /* args[i] is not a valued flag */ continue; }
//     use((*opt)->flag, (*opt)->value);
//   }
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include <tl/expected.hpp>

#include "commands.hpp"

namespace mer::rover {

// Prints "rover COMMAND: MESSAGE" on stderr; returns kExitBadInput.
int bad_input(std::string_view command, const std::string& message);

// The whole of text as a finite number / a whole number; nothing otherwise (empty, trailing
// characters, out of range, NaN or infinite).
[[nodiscard]] std::optional<double> parse_finite(std::string_view text);
[[nodiscard]] std::optional<long> parse_whole(std::string_view text);

// `--param` text "NAME=NUMBER" as (NAME, NUMBER); nothing when it is not of that form.
[[nodiscard]] std::optional<std::pair<std::string, double>> parse_param(std::string_view text);

struct ValuedOption {
  std::string_view flag;   // one of the names given
  std::string_view value;  // after '=' or the next argument
};

// Whether args[i] is one of the flags (as "--flag value", which consumes args[i + 1] and advances
// i, or "--flag=value"): the flag and its value; nothing when args[i] is not one of them; an error
// message when the value is missing.
[[nodiscard]] tl::expected<std::optional<ValuedOption>, std::string> valued_option(
    Args args, std::size_t& i, std::span<const std::string_view> flags);

}  // namespace mer::rover
