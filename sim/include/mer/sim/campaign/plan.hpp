// campaign/plan.hpp — which runs a campaign makes and with what: the derived seeds, the random
// fault schedule of a scenario's `campaign:` block, the shard a run belongs to. Pure functions
// of their arguments (same inputs, same plan, on every machine: raw-bit draws as terrain.hpp's).
//
//   const std::uint64_t seed = run_seed(seed_base, 17);          // run 17 of the scenario
//   Scenario s = with_campaign_faults(scenario, seed);            // scenario.faults + the draw
//   bool mine = in_shard(global_index, Shard{2, 4});              // --shard 2/4
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mer/sim/scenario.hpp"

namespace mer::sim::campaign {

// SplitMix64's finaliser: a bijection on 64-bit words that scatters neighbouring inputs.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) noexcept {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

// Seeds are kept below 2^53 so that every JSON reader (campaign.html's JavaScript too) holds them
// exactly.
inline constexpr std::uint64_t kSeedMask = (1ULL << 53U) - 1U;

// The seed of run `index` (0-based) of a scenario in a campaign with this seed base (--seed-base,
// default the scenario's own seed). `rover drive --seed <it>` replays the run.
[[nodiscard]] constexpr std::uint64_t run_seed(std::uint64_t seed_base, std::uint64_t index) noexcept {
  return splitmix64(seed_base ^ splitmix64(index)) & kSeedMask;
}

// The fault schedule's own seed, derived from the run's (so that the schedule does not share a
// stream with the terrain and the sensor noise, which take the run seed itself).
[[nodiscard]] constexpr std::uint64_t fault_seed(std::uint64_t run_seed_value) noexcept {
  return splitmix64(run_seed_value ^ 0x63616D7061696E00ULL);  // "campaign"
}

// A random schedule from the block: onsets a Poisson process of rate_per_hour over window_s
// (at most max_count, sorted by time), each a kind drawn uniformly from `kinds`, a target from
// its `targets`, a duration and a magnitude uniform in their ranges. Each fault's `line` is its
// kind's line in the file.
[[nodiscard]] std::vector<FaultSpec> draw_fault_schedule(const CampaignFaults& block, std::uint64_t seed);

// The scenario as a campaign runs it with this run seed: its own faults, then the schedule drawn
// from `campaign: faults:` with fault_seed(seed) (none without such a block). Also what
// `rover drive --seed S --campaign-faults` runs.
struct CampaignRun {
  Scenario scenario;
  std::vector<FaultSpec> drawn;  // the drawn part (also appended to scenario.faults)
};
[[nodiscard]] CampaignRun with_campaign_faults(const Scenario& scenario, std::uint64_t seed);

// --shard I/N: an external scheduler's task I (0-based) of N takes the runs whose global index
// (scenario position × runs + run index) is I modulo N.
struct Shard {
  std::uint32_t index = 0;
  std::uint32_t count = 1;
};
[[nodiscard]] constexpr bool in_shard(std::uint64_t global_index, Shard s) noexcept {
  return s.count > 0 && global_index % s.count == s.index;
}
// "I/N" with 0 <= I < N <= 100000; an error message otherwise.
[[nodiscard]] tl::expected<Shard, std::string> parse_shard(std::string_view text);

}  // namespace mer::sim::campaign
