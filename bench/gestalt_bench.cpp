// gestalt_bench — GESTALT terrain assessment and the obstacle votes, per autonomy step.
//
// Target (issue 10): stereo + GESTALT + path selection ≤ 5 ms per step on one core; GESTALT's
// share ≈ 1–2 ms for a 50 × 50 map. Every benchmark that has a budget prints it as a ratio
// (`of_budget` = CPU time / budget; < 1 meets it). The references: the same sums done the naive
// way, O(cells × disc area), beside the incremental ones (`BM_Reference_*`), run in the same
// process so the ratio is measured, not remembered.
//
//   build/default/bench/gestalt_bench
//   build/default/bench/gestalt_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "disc_filter.hpp"
#include "mer/autonomy/gestalt.hpp"
#include "mer/autonomy/obstacle_votes.hpp"
#include "mer/autonomy/path_selection.hpp"
#include "point_cloud.hpp"

namespace {

using namespace mer;
using namespace mer::autonomy;
using namespace mer::autonomy::testing;

constexpr double kGestaltBudget_s = 2e-3;  // GESTALT's share of the 5 ms step
constexpr double kStepBudget_s = 5e-3;     // the whole autonomy step (stereo not built yet)

platform::ParamSet registry(platform::Profile p) { return platform::ParamSet::for_profile(p); }

// A VL-I-like patch: gentle tilt, one 35 cm rock, a few small ones and a ditch.
Scene scene() {
  Scene s;
  s.tilt_deg = 3.0;
  s.uphill_rad = 0.4;
  s.rocks = {{.x_m = 3.0, .y_m = 0.3, .radius_m = 0.25, .height_m = 0.35},
             {.x_m = 2.0, .y_m = -1.5, .radius_m = 0.1, .height_m = 0.08},
             {.x_m = 4.0, .y_m = 1.8, .radius_m = 0.15, .height_m = 0.12},
             {.x_m = 1.5, .y_m = 1.0, .radius_m = 0.2, .height_m = -0.1, .shape = Shape::block}};
  return s;
}

// `count` points of what the autonav cameras see from the origin, heading +x: Spirit's front
// HAZCAMs (120°, 0.3–5 m), Opportunity's NAVCAMs (45°, 1.2–10 m, cut to the 12 m grid).
std::vector<math::Vec3> points(platform::Profile profile, std::size_t count) {
  View v;
  v.p_S = {0.5, 0.0, profile == platform::Profile::spirit ? 0.7 : 1.5};
  v.half_fov_rad = math::deg_to_rad(profile == platform::Profile::spirit ? 60.0 : 22.5);
  v.min_range_m = profile == platform::Profile::spirit ? 0.3 : 1.2;
  v.max_range_m = profile == platform::Profile::spirit ? 5.0 : 6.0;
  const std::vector<math::Vec3> dense = sample(scene().height(), v, {.spacing_m = 0.01, .noise_m = 0.01});
  std::vector<math::Vec3> out;
  const double stride = static_cast<double>(dense.size()) / static_cast<double>(count);
  for (std::size_t i = 0; i < count && i < dense.size(); ++i) {
    out.push_back(dense[static_cast<std::size_t>(static_cast<double>(i) * stride)]);
  }
  return out;
}

void set_budget(benchmark::State& state, double budget_s) {
  state.counters["of_budget"] = benchmark::Counter(static_cast<double>(state.iterations()) * budget_s,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// One update with a full map: the steady state of an autonav drive (the map alternates between
// two stops 0.4 m apart, so every update recentres and merges into existing layers).
void BM_Gestalt_Update(benchmark::State& state) {
  const auto profile = static_cast<platform::Profile>(state.range(0));
  const auto count = static_cast<std::size_t>(state.range(1));
  GestaltMap map = GestaltMap::create(GestaltParams::from(registry(profile)).value()).value();
  const std::vector<math::Vec3> p = points(profile, count);
  const math::Pose3 a = rover_pose(0.0, 0.0, 0.0, 0.0);
  const math::Pose3 b = rover_pose(0.4, 0.0, 0.0, 0.0);
  if (!map.update({.X_SR = a, .p_S = p, .fov_S = {}})) state.SkipWithError("update failed");
  bool flip = false;
  for (auto _ : state) {
    auto st = map.update({.X_SR = flip ? a : b, .p_S = p, .fov_S = {}});
    benchmark::DoNotOptimize(st);
    flip = !flip;
  }
  state.counters["points"] = static_cast<double>(p.size());
  set_budget(state, kGestaltBudget_s);
}
// Spirit: 15 000 points per HAZCAM pair, Opportunity: 48 000 per NAVCAM pair (the paper's
// averages), plus a sweep of the point count on Spirit's map.
BENCHMARK(BM_Gestalt_Update)
    ->ArgNames({"profile", "points"})
    ->Args({0, 15000})
    ->Args({1, 48000})
    ->Args({0, 5000})
    ->Args({0, 48000})
    ->Unit(benchmark::kMillisecond);

// The snapshot export and the votes of every candidate (25 arcs, 16 turns, 2 back-ups) on it.
void BM_ObstacleVotes(benchmark::State& state) {
  const platform::ParamSet r = registry(platform::Profile::spirit);
  GestaltMap map = GestaltMap::create(GestaltParams::from(r).value()).value();
  const std::vector<math::Vec3> p = points(platform::Profile::spirit, 15000);
  if (!map.update({.X_SR = rover_pose(0, 0, 0, 0), .p_S = p, .fov_S = {}})) state.SkipWithError("update");
  const NavParams nav = NavParams::from(r);
  const ObstacleVoteParams vp = ObstacleVoteParams::from(r).value();
  for (auto _ : state) {
    const kernel::GoodnessMap snapshot = map.snapshot();
    auto votes = obstacle_votes(snapshot, {}, nav, vp);
    benchmark::DoNotOptimize(votes);
  }
  set_budget(state, kStepBudget_s);
}
BENCHMARK(BM_ObstacleVotes)->Unit(benchmark::kMicrosecond);

// GESTALT + snapshot + votes + path selection: the autonomy step without stereo.
void BM_AutonomyStep_WithoutStereo(benchmark::State& state) {
  const platform::ParamSet r = registry(platform::Profile::spirit);
  GestaltMap map = GestaltMap::create(GestaltParams::from(r).value()).value();
  const std::vector<math::Vec3> p = points(platform::Profile::spirit, 15000);
  const NavParams nav = NavParams::from(r);
  const ObstacleVoteParams vp = ObstacleVoteParams::from(r).value();
  const math::Pose3 a = rover_pose(0.0, 0.0, 0.0, 0.0);
  const math::Pose3 b = rover_pose(0.4, 0.0, 0.0, 0.0);
  if (!map.update({.X_SR = a, .p_S = p, .fov_S = {}})) state.SkipWithError("update");
  bool flip = false;
  for (auto _ : state) {
    const math::Pose3& X = flip ? a : b;
    flip = !flip;
    auto st = map.update({.X_SR = X, .p_S = p, .fov_S = {}});
    benchmark::DoNotOptimize(st);
    const kernel::Pose2 pose{X.translation().x(), X.translation().y(), 0.0};
    const auto votes = obstacle_votes(map.snapshot(), pose, nav, vp);
    auto choice = select_path({.X_SR = pose, .goal_S = {.x_m = 20.0, .y_m = 0.0}, .params = nav},
                              votes->votes);
    benchmark::DoNotOptimize(choice);
  }
  set_budget(state, kStepBudget_s);
}
BENCHMARK(BM_AutonomyStep_WithoutStereo)->Unit(benchmark::kMillisecond);

// ---- references: the same sums, O(cells × disc area) --------------------------------------

constexpr int kSide = 50;

std::vector<std::int16_t> random_keys() {
  std::vector<std::int16_t> k(kSide * kSide);
  std::uint32_t x = 12345;
  for (auto& v : k) {
    x = x * 1664525U + 1013904223U;
    v = static_cast<std::int16_t>((x >> 16U) % 2048U);
  }
  return k;
}

// Layer 0's grow: a min over the radius-6.5 disc (137 cells) around every cell.
void BM_DiscFilter_Incremental(benchmark::State& state) {
  const auto in = random_keys();
  std::vector<std::int16_t> out;
  std::vector<std::int16_t> scratch;
  const detail::Disc disc = detail::Disc::of_radius(6.5);
  for (auto _ : state) {
    detail::disc_filter(in, out, kSide, disc, std::int16_t{32767},
                        [](std::int16_t a, std::int16_t b) { return std::min(a, b); }, scratch);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DiscFilter_Incremental)->Unit(benchmark::kMicrosecond);

void BM_Reference_DiscFilterDirect(benchmark::State& state) {
  const auto in = random_keys();
  std::vector<std::int16_t> out(in.size());
  const detail::Disc disc = detail::Disc::of_radius(6.5);
  for (auto _ : state) {
    for (int r = 0; r < kSide; ++r) {
      for (int c = 0; c < kSide; ++c) {
        std::int16_t m = 32767;
        for (int dy = -disc.reach; dy <= disc.reach; ++dy) {
          const int rr = r + dy;
          if (rr < 0 || rr >= kSide) continue;
          const int h = disc.half_at(dy);
          for (int cc = std::max(c - h, 0); cc <= std::min(c + h, kSide - 1); ++cc) {
            m = std::min(m, in[static_cast<std::size_t>(rr * kSide + cc)]);
          }
        }
        out[static_cast<std::size_t>(r * kSide + c)] = m;
      }
    }
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Reference_DiscFilterDirect)->Unit(benchmark::kMicrosecond);

// Rover-disc sums of the ten plane-fit moments: row prefix sums (gestalt.cpp's own helpers) vs
// a direct loop over the disc's 137 cells.
struct M10 {
  std::array<std::int64_t, 10> v{};
  M10& operator+=(const M10& o) {
    for (std::size_t k = 0; k < v.size(); ++k) v[k] += o.v[k];
    return *this;
  }
  M10& operator-=(const M10& o) {
    for (std::size_t k = 0; k < v.size(); ++k) v[k] -= o.v[k];
    return *this;
  }
};

std::vector<M10> random_moments() {
  std::vector<M10> m(kSide * kSide);
  std::uint64_t x = 7;
  for (auto& cell : m) {
    for (auto& e : cell.v) {
      x = x * 6364136223846793005ULL + 1442695040888963407ULL;
      e = static_cast<std::int64_t>((x >> 40U) & 0xFFFFU);
    }
  }
  return m;
}

void BM_DiscMoments_PrefixSums(benchmark::State& state) {
  const auto cells = random_moments();
  const detail::Disc disc = detail::Disc::of_radius(6.5);
  std::vector<M10> prefix;
  std::vector<M10> out(cells.size());
  for (auto _ : state) {
    detail::row_prefix_sums(cells, kSide, prefix);
    for (int r = 0; r < kSide; ++r) {
      for (int c = 0; c < kSide; ++c) out[static_cast<std::size_t>(r * kSide + c)] = detail::disc_sum(prefix, kSide, disc, r, c);
    }
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DiscMoments_PrefixSums)->Unit(benchmark::kMicrosecond);

void BM_Reference_DiscMomentsDirect(benchmark::State& state) {
  const auto cells = random_moments();
  const detail::Disc disc = detail::Disc::of_radius(6.5);
  std::vector<M10> out(cells.size());
  for (auto _ : state) {
    for (int r = 0; r < kSide; ++r) {
      for (int c = 0; c < kSide; ++c) {
        M10 s{};
        for (int dy = -disc.reach; dy <= disc.reach; ++dy) {
          const int rr = r + dy;
          if (rr < 0 || rr >= kSide) continue;
          const int h = disc.half_at(dy);
          for (int cc = std::max(c - h, 0); cc <= std::min(c + h, kSide - 1); ++cc) {
            s += cells[static_cast<std::size_t>(rr * kSide + cc)];
          }
        }
        out[static_cast<std::size_t>(r * kSide + c)] = s;
      }
    }
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_Reference_DiscMomentsDirect)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
