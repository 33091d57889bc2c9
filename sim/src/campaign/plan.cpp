// plan.cpp — seeds, fault schedules and shards of campaign/plan.hpp.
#include "mer/sim/campaign/plan.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <random>

#include "mer/sim/terrain.hpp"

namespace mer::sim::campaign {

namespace {

double uniform_in(std::mt19937_64& engine, const std::array<double, 2>& range) {
  return range[0] + draw_uniform01(engine) * (range[1] - range[0]);
}

std::size_t index_below(std::mt19937_64& engine, std::size_t n) {
  return std::min(n - 1, static_cast<std::size_t>(draw_uniform01(engine) * static_cast<double>(n)));
}

}  // namespace

std::vector<FaultSpec> draw_fault_schedule(const CampaignFaults& block, std::uint64_t seed) {
  std::vector<FaultSpec> out;
  if (block.kinds.empty()) return out;
  std::mt19937_64 engine(seed);
  const double span_s = block.window_s[1] - block.window_s[0];
  const double mean = block.rate_per_hour * span_s / 3600.0;
  const std::size_t count = std::min<std::size_t>(draw_poisson(engine, mean, block.max_count), block.max_count);
  for (std::size_t i = 0; i < count; ++i) {
    FaultSpec f;
    f.at_s = uniform_in(engine, block.window_s);
    const CampaignFaultKind& k = block.kinds[index_below(engine, block.kinds.size())];
    f.kind = k.kind;
    f.line = k.line;
    if (!k.targets.empty()) f.target = k.targets[index_below(engine, k.targets.size())];
    if (k.duration_s) f.duration_s = uniform_in(engine, *k.duration_s);
    if (k.magnitude) f.magnitude = uniform_in(engine, *k.magnitude);
    out.push_back(std::move(f));
  }
  std::stable_sort(out.begin(), out.end(), [](const FaultSpec& a, const FaultSpec& b) { return *a.at_s < *b.at_s; });
  return out;
}

CampaignRun with_campaign_faults(const Scenario& scenario, std::uint64_t seed) {
  CampaignRun run{scenario, {}};
  if (scenario.campaign && scenario.campaign->faults) {
    run.drawn = draw_fault_schedule(*scenario.campaign->faults, fault_seed(seed));
    run.scenario.faults.insert(run.scenario.faults.end(), run.drawn.begin(), run.drawn.end());
  }
  return run;
}

tl::expected<Shard, std::string> parse_shard(std::string_view text) {
  const std::size_t slash = text.find('/');
  const auto whole = [](std::string_view t) -> std::optional<std::uint32_t> {
    std::uint32_t v = 0;
    const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec != std::errc{} || end != t.data() + t.size()) return std::nullopt;
    return v;
  };
  if (slash == std::string_view::npos) return tl::unexpected("--shard '" + std::string(text) + "' is not I/N");
  const auto i = whole(text.substr(0, slash));
  const auto n = whole(text.substr(slash + 1));
  if (!i || !n || *n == 0 || *n > 100'000 || *i >= *n) {
    return tl::unexpected("--shard '" + std::string(text) + "' is not I/N with 0 <= I < N <= 100000");
  }
  return Shard{*i, *n};
}

}  // namespace mer::sim::campaign
