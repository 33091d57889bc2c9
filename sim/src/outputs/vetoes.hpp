// outputs/vetoes.hpp (internal) — the kernel's veto counts as the writers list them: by reason
// name, in name order (report.json's kernel.vetoed, the page's veto table, the summary line).
#pragma once

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "mer/sim/run_record.hpp"

namespace mer::sim {

[[nodiscard]] inline std::vector<std::pair<std::string_view, std::uint32_t>> vetoes_by_name(
    const KernelRecord& kernel) {
  std::vector<std::pair<std::string_view, std::uint32_t>> out;
  out.reserve(kernel.vetoed.size());
  for (const auto& [reason, count] : kernel.vetoed) out.emplace_back(kernel::name(reason), count);
  std::sort(out.begin(), out.end());
  return out;
}

// Why a command was vetoed, as the writers spell it: the kernel's reason, or CMD's refusal of a
// SET_PARAM (platform::ParamErrorKind); nullopt when neither.
[[nodiscard]] inline std::optional<std::string_view> veto_name(const CommandRecord& c) {
  if (c.veto) return kernel::name(*c.veto);
  if (c.param_error) return platform::name(*c.param_error);
  return std::nullopt;
}

[[nodiscard]] inline std::uint64_t total_vetoes(const KernelRecord& kernel) {
  std::uint64_t total = 0;
  for (const auto& [reason, count] : kernel.vetoed) total += count;
  return total;
}

}  // namespace mer::sim
