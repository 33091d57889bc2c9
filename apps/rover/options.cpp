// options.cpp — the option parsing the `rover` subcommands share (options.hpp).
#include "options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace mer::rover {

int bad_input(std::string_view command, const std::string& message) {
  std::fprintf(stderr, "rover %.*s: %s\n", static_cast<int>(command.size()), command.data(),
               message.c_str());
  return kExitBadInput;
}

namespace {

template <typename T>
std::optional<T> parse_all(std::string_view text) {
  T v{};
  const char* const end = text.data() + text.size();
  // [first, last) is the whole view: from_chars needs no terminator.
  const auto [stop, ec] = std::from_chars(text.data(), end, v);  // NOLINT(bugprone-suspicious-stringview-data-usage)
  if (text.empty() || ec != std::errc{} || stop != end) return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> parse_finite(std::string_view text) {
  const auto v = parse_all<double>(text);
  if (!v || !std::isfinite(*v)) return std::nullopt;
  return v;
}

std::optional<long> parse_whole(std::string_view text) { return parse_all<long>(text); }

std::optional<std::pair<std::string, double>> parse_param(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) return std::nullopt;
  const auto num = parse_finite(text.substr(eq + 1));
  if (!num) return std::nullopt;
  return std::pair{std::string(text.substr(0, eq)), *num};
}

tl::expected<std::optional<ValuedOption>, std::string> valued_option(
    Args args, std::size_t& i, std::span<const std::string_view> flags) {
  const std::string_view arg = args[i];
  const auto flag = std::find_if(flags.begin(), flags.end(), [&](std::string_view f) {
    return arg == f || (arg.starts_with(f) && arg.size() > f.size() && arg[f.size()] == '=');
  });
  if (flag == flags.end()) return std::nullopt;
  if (arg != *flag) return ValuedOption{*flag, arg.substr(flag->size() + 1)};
  if (i + 1 == args.size()) return tl::make_unexpected(std::string(*flag) + " needs a value");
  ++i;
  return ValuedOption{*flag, args[i]};
}

}  // namespace mer::rover
