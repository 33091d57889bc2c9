// The campaign's plan (sim/campaign/plan.hpp) and the scenario's campaign: block: derived seeds
// are distinct and pinned, the fault draw is a pure function of its seed and obeys its block,
// shards partition the runs, and a malformed block is refused at its line.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "mer/sim/campaign/plan.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim::campaign {
namespace {

constexpr const char* kBase = R"(name: c
seed: 3
terrain: {size_m: [20, 10]}
sequence:
  - {cmd: ARC, length_m: 1.0}
)";

tl::expected<Scenario, ScenarioError> parse_with(const std::string& campaign_block) {
  return parse_scenario(std::string(kBase) + campaign_block, "c.yaml");
}

constexpr const char* kBlock = R"(campaign:
  faults:
    rate_per_hour: 60
    window_s: [10, 310]
    max_count: 6
    kinds:
      - {kind: motor_stall, targets: [wheel_lf, steer_rr], duration_s: [5, 40]}
      - {kind: imu_spike, magnitude: [35, 60]}
)";

TEST(CampaignPlan, RunSeedsAreDistinctBelowTwoToThe53AndPinned) {
  std::set<std::uint64_t> seeds;
  for (std::uint64_t i = 0; i < 10000; ++i) {
    const std::uint64_t s = run_seed(7, i);
    EXPECT_LE(s, kSeedMask);
    seeds.insert(s);
  }
  EXPECT_EQ(seeds.size(), 10000U);
  // Pinned: a change here changes every campaign's runs (and their replay commands).
  EXPECT_EQ(run_seed(12, 0), 2944171416265164ULL);
  EXPECT_NE(run_seed(12, 0), run_seed(13, 0));
  EXPECT_NE(fault_seed(run_seed(12, 0)), run_seed(12, 0));
}

TEST(CampaignPlan, TheCampaignBlockLoads) {
  auto s = parse_with(kBlock);
  ASSERT_TRUE(s) << s.error().text();
  ASSERT_TRUE(s->campaign && s->campaign->faults);
  const CampaignFaults& f = *s->campaign->faults;
  EXPECT_DOUBLE_EQ(f.rate_per_hour, 60.0);
  EXPECT_EQ(f.max_count, 6U);
  ASSERT_EQ(f.kinds.size(), 2U);
  EXPECT_EQ(f.kinds[0].targets, (std::vector<std::string>{"wheel_lf", "steer_rr"}));
  EXPECT_EQ(f.kinds[1].kind, FaultKind::imu_spike);
  EXPECT_EQ(f.kinds[1].line, 13);
  // A plain scenario has none, and a plain drive ignores it (no faults added at load).
  EXPECT_TRUE(s->faults.empty());
  EXPECT_FALSE(parse_with("")->campaign.has_value());
}

TEST(CampaignPlan, TheDrawIsAPureFunctionOfItsSeedAndObeysItsBlock) {
  const auto s = parse_with(kBlock);
  ASSERT_TRUE(s);
  const CampaignFaults& block = *s->campaign->faults;
  std::size_t total = 0;
  std::set<std::size_t> counts;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    const auto a = draw_fault_schedule(block, seed);
    const auto b = draw_fault_schedule(block, seed);
    ASSERT_EQ(a.size(), b.size());
    counts.insert(a.size());
    total += a.size();
    double last = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(*a[i].at_s, *b[i].at_s);
      ASSERT_TRUE(a[i].at_s);
      EXPECT_GE(*a[i].at_s, 10.0);
      EXPECT_LE(*a[i].at_s, 310.0);
      EXPECT_GE(*a[i].at_s, last);  // sorted
      last = *a[i].at_s;
      if (a[i].kind == FaultKind::motor_stall) {
        EXPECT_TRUE(a[i].target == "wheel_lf" || a[i].target == "steer_rr");
        ASSERT_TRUE(a[i].duration_s);
        EXPECT_GE(*a[i].duration_s, 5.0);
        EXPECT_LE(*a[i].duration_s, 40.0);
      } else {
        ASSERT_TRUE(a[i].magnitude);
        EXPECT_GE(*a[i].magnitude, 35.0);
        EXPECT_LE(*a[i].magnitude, 60.0);
      }
    }
    EXPECT_LE(a.size(), 6U);
  }
  // Poisson with mean 60/h x 300 s = 5, capped at 6: the mean of the capped count is 4.51.
  const double mean = static_cast<double>(total) / 400.0;
  EXPECT_NEAR(mean, 4.51, 0.3);
  EXPECT_GT(counts.size(), 4U);
  // with_campaign_faults appends the draw of fault_seed(run seed) to the scenario's own faults.
  const CampaignRun run = with_campaign_faults(*s, 99);
  EXPECT_EQ(run.scenario.faults.size(), run.drawn.size());
  EXPECT_EQ(run.drawn.size(), draw_fault_schedule(block, fault_seed(99)).size());
}

TEST(CampaignPlan, AMalformedBlockIsRefusedAtItsLine) {
  const auto expect_error = [](const std::string& block, InputErrorKind kind, int line) {
    const auto s = parse_with(block);
    ASSERT_FALSE(s) << block;
    EXPECT_EQ(s.error().kind, kind) << s.error().text();
    EXPECT_EQ(s.error().line, line) << s.error().text();
  };
  expect_error("campaign:\n  faults:\n    rate_per_hour: 1\n    window_s: [5, 1]\n    kinds: [{kind: sw_disable}]\n",
               InputErrorKind::inconsistent, 9);
  expect_error("campaign:\n  faults:\n    rate_per_hour: 1\n    window_s: [0, 1]\n    kinds: [{kind: nope}]\n",
               InputErrorKind::unknown_name, 10);
  expect_error("campaign:\n  faults:\n    rate_per_hour: 1\n    window_s: [0, 1]\n    kinds: [{kind: arb_rescind, magnitude: [1, 2]}]\n",
               InputErrorKind::not_allowed, 10);
  expect_error("campaign:\n  faults:\n    rate_per_hour: 1\n    window_s: [0, 1]\n    kinds: [{kind: motor_stall, targets: [wheel_xx]}]\n",
               InputErrorKind::unknown_name, 10);
  expect_error("campaign:\n  faults:\n    rate_per_hour: 1\n    window_s: [0, 1]\n    kinds: []\n",
               InputErrorKind::empty_value, 10);
  expect_error("campaign:\n  fault: {}\n", InputErrorKind::unknown_key, 7);
}

TEST(CampaignPlan, ShardsPartitionTheRuns) {
  for (std::uint32_t n = 1; n <= 5; ++n) {
    for (std::uint64_t g = 0; g < 50; ++g) {
      int owners = 0;
      for (std::uint32_t i = 0; i < n; ++i) owners += in_shard(g, Shard{i, n}) ? 1 : 0;
      EXPECT_EQ(owners, 1);
    }
  }
  EXPECT_TRUE(parse_shard("2/4"));
  EXPECT_EQ(parse_shard("2/4")->index, 2U);
  for (const char* bad : {"4/4", "1/0", "a/3", "1", "-1/3", "1/3x", ""}) EXPECT_FALSE(parse_shard(bad)) << bad;
}

}  // namespace
}  // namespace mer::sim::campaign
