// outputs/vetoes.hpp (internal) — the kernel's veto counts as the writers list them: by reason
// name, in name order (report.json's kernel.vetoed, the page's veto table, the summary line).
#pragma once

#include <algorithm>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

#include "mer/sim/run_record.hpp"

namespace mer::sim {

[[nodiscard]] inline std::vector<std::pair<std::string_view, std::uint32_t>> vetoes_by_name(
    const KernelRecord& kernel) {
  std::vector<std::pair<std::string_view, std::uint32_t>> out;
  for (const auto& [reason, count] : kernel.vetoed) out.emplace_back(kernel::name(reason), count);
  std::sort(out.begin(), out.end());
  return out;
}

[[nodiscard]] inline std::uint64_t total_vetoes(const KernelRecord& kernel) {
  std::uint64_t total = 0;
  for (const auto& [reason, count] : kernel.vetoed) total += count;
  return total;
}

}  // namespace mer::sim
