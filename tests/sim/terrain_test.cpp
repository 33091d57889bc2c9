// terrain_test.cpp — mer::sim terrain: determinism, slope, hills, soils, and the Golombek–Rapp
// size-frequency statistical test. Every random draw here has a fixed seed, printed on failure.
#include "mer/sim/terrain.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace mer::sim {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TerrainSpec rocky_spec() {
  TerrainSpec spec;
  spec.size_x_m = 30.0;
  spec.size_y_m = 20.0;
  spec.resolution_m = 0.25;
  spec.slope_deg = 3.0;
  spec.slope_direction_deg = 30.0;
  spec.hills = {{10.0, 5.0, 4.0, 0.8}};
  spec.soils = {{20.0, 10.0, 3.0, 0.4}};
  spec.rock_list = {{5.0, 5.0, 0.6, 0.3, false}};
  spec.rocks = GolombekRapp::from_k(0.07);
  return spec;
}

// ---- determinism ------------------------------------------------------------------------------

TEST(TerrainDeterminism, SameSeedGivesIdenticalTerrainBitForBit) {
  const auto a = generate_terrain(rocky_spec(), 42);
  const auto b = generate_terrain(rocky_spec(), 42);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b) << b.error().message;
  ASSERT_EQ(a->heights().size(), b->heights().size());
  for (std::size_t i = 0; i < a->heights().size(); ++i) {
    ASSERT_TRUE(same_bits(a->heights()[i], b->heights()[i])) << "height " << i;
  }
  ASSERT_EQ(a->rocks().size(), b->rocks().size());
  ASSERT_GT(a->rocks().size(), 100U);  // 600 m^2 at k = 0.07: ~820 rocks expected
  for (std::size_t i = 0; i < a->rocks().size(); ++i) {
    const Rock& ra = a->rocks()[i];
    const Rock& rb = b->rocks()[i];
    ASSERT_TRUE(same_bits(ra.x_m, rb.x_m) && same_bits(ra.y_m, rb.y_m) &&
                same_bits(ra.diameter_m, rb.diameter_m) && same_bits(ra.height_m, rb.height_m))
        << "rock " << i;
  }
}

TEST(TerrainDeterminism, DifferentSeedGivesDifferentRocks) {
  const auto a = generate_terrain(rocky_spec(), 42);
  const auto b = generate_terrain(rocky_spec(), 43);
  ASSERT_TRUE(a && b);
  // Index 1 is the first generated rock (index 0 is the explicit one).
  ASSERT_GT(a->rocks().size(), 1U);
  ASSERT_GT(b->rocks().size(), 1U);
  EXPECT_FALSE(same_bits(a->rocks()[1].x_m, b->rocks()[1].x_m));
  EXPECT_FALSE(same_bits(a->rocks()[1].diameter_m, b->rocks()[1].diameter_m));
}

TEST(TerrainDeterminism, RawDrawsArePinnedToTheEngineOutput) {
  // mt19937_64 is fully specified by the standard (10000th output of the default seed is
  // 9981545732273789042), so these pins hold on every standard library.
  std::mt19937_64 engine;  // default seed 5489
  engine.discard(9999);
  EXPECT_EQ(engine(), 9981545732273789042ULL);
  std::mt19937_64 reference(7);
  std::mt19937_64 drawn(7);
  const std::uint64_t raw = reference();
  EXPECT_TRUE(same_bits(draw_uniform01(drawn), static_cast<double>(raw >> 11) * 0x1.0p-53));
}

TEST(TerrainDeterminism, ExplicitRocksComeFirstUnchanged) {
  const auto terrain = generate_terrain(rocky_spec(), 1);
  ASSERT_TRUE(terrain);
  ASSERT_GE(terrain->rocks().size(), 1U);
  const Rock& first = terrain->rocks()[0];
  EXPECT_FALSE(first.generated);
  EXPECT_DOUBLE_EQ(first.diameter_m, 0.6);
  EXPECT_DOUBLE_EQ(first.height_m, 0.3);
  for (std::size_t i = 1; i < terrain->rocks().size(); ++i) {
    ASSERT_TRUE(terrain->rocks()[i].generated);
  }
}

// ---- geometry ---------------------------------------------------------------------------------

TEST(TerrainGeometry, PlanarSlopeRisesByTanSlopeAcrossTheField) {
  TerrainSpec spec;
  spec.size_x_m = 40.0;
  spec.size_y_m = 10.0;
  spec.resolution_m = 0.5;
  spec.slope_deg = 10.0;
  spec.slope_direction_deg = 0.0;  // uphill along +x
  const auto terrain = generate_terrain(spec, 0);
  ASSERT_TRUE(terrain);
  const double tan_slope = std::tan(10.0 * std::numbers::pi / 180.0);
  EXPECT_NEAR(terrain->height_at(40.0, 5.0) - terrain->height_at(0.0, 5.0), 40.0 * tan_slope, 1e-9);
  EXPECT_NEAR(terrain->height_at(3.3, 9.9) - terrain->height_at(3.3, 0.1), 0.0, 1e-9);
  const auto gradient = terrain->gradient_at(17.3, 4.2);
  EXPECT_NEAR(gradient[0], tan_slope, 1e-9);
  EXPECT_NEAR(gradient[1], 0.0, 1e-9);
  // Off the grid: clamped to the edge, so no extrapolation.
  EXPECT_DOUBLE_EQ(terrain->height_at(100.0, 5.0), terrain->height_at(40.0, 5.0));
  EXPECT_DOUBLE_EQ(terrain->height_at(-5.0, -5.0), terrain->height_at(0.0, 0.0));
}

TEST(TerrainGeometry, SlopeDirectionRotatesTheUphill) {
  TerrainSpec spec;
  spec.size_x_m = 20.0;
  spec.size_y_m = 20.0;
  spec.resolution_m = 1.0;
  spec.slope_deg = 5.0;
  spec.slope_direction_deg = 90.0;  // uphill along +y
  const auto terrain = generate_terrain(spec, 0);
  ASSERT_TRUE(terrain);
  const double tan_slope = std::tan(5.0 * std::numbers::pi / 180.0);
  const auto gradient = terrain->gradient_at(7.5, 7.5);
  EXPECT_NEAR(gradient[0], 0.0, 1e-12);
  EXPECT_NEAR(gradient[1], tan_slope, 1e-12);
  EXPECT_NEAR(terrain->height_at(5.0, 20.0) - terrain->height_at(5.0, 0.0), 20.0 * tan_slope, 1e-9);
}

TEST(TerrainGeometry, HillPeakAndFootprint) {
  TerrainSpec spec;
  spec.size_x_m = 20.0;
  spec.size_y_m = 20.0;
  spec.resolution_m = 0.1;
  spec.hills = {{10.0, 10.0, 3.0, 1.5}};
  const auto terrain = generate_terrain(spec, 0);
  ASSERT_TRUE(terrain);
  EXPECT_NEAR(terrain->height_at(10.0, 10.0), 1.5, 1e-9);           // on a grid node
  EXPECT_NEAR(terrain->height_at(11.5, 10.0), 0.75, 1e-9);          // half radius: half height
  EXPECT_NEAR(terrain->height_at(13.5, 10.0), 0.0, 1e-12);          // outside the radius
  EXPECT_NEAR(terrain->height_at(2.0, 2.0), 0.0, 1e-12);
  const auto at_peak = terrain->gradient_at(10.0, 10.0);
  EXPECT_LT(std::abs(at_peak[0]), 0.05);  // flat top (within one cell's chord)
  EXPECT_GT(terrain->gradient_at(8.5, 10.0)[0], 0.5);   // rising toward the peak
  EXPECT_LT(terrain->gradient_at(11.5, 10.0)[0], -0.5);  // falling away
  // The maximum of the grid is the peak.
  double highest = -1.0;
  for (double z : terrain->heights()) {
    highest = std::max(highest, z);
  }
  EXPECT_NEAR(highest, 1.5, 1e-12);
}

TEST(TerrainGeometry, GridLayoutIsRowMajor) {
  TerrainSpec spec;
  spec.origin_x_m = -2.0;
  spec.origin_y_m = 1.0;
  spec.size_x_m = 4.0;
  spec.size_y_m = 2.0;
  spec.resolution_m = 1.0;
  spec.slope_deg = 45.0;  // z = x
  const auto terrain = generate_terrain(spec, 0);
  ASSERT_TRUE(terrain);
  ASSERT_EQ(terrain->points_x(), 5U);
  ASSERT_EQ(terrain->points_y(), 3U);
  EXPECT_NEAR(terrain->heights()[2 * 5 + 4], 2.0, 1e-12);  // (x = 2, y = 3)
  EXPECT_NEAR(terrain->heights()[1 * 5 + 0], -2.0, 1e-12);
  EXPECT_NEAR(terrain->height_at(0.25, 2.5), 0.25, 1e-12);
}

TEST(TerrainSoils, SlipLookupByPosition) {
  TerrainSpec spec;
  spec.size_x_m = 20.0;
  spec.size_y_m = 20.0;
  spec.resolution_m = 1.0;
  spec.soils = {{5.0, 5.0, 2.0, 0.3}, {6.0, 5.0, 1.0, 0.8}};
  const auto terrain = generate_terrain(spec, 0);
  ASSERT_TRUE(terrain);
  EXPECT_DOUBLE_EQ(terrain->slip_at(15.0, 15.0), 0.0);  // firm ground
  EXPECT_DOUBLE_EQ(terrain->slip_at(3.5, 5.0), 0.3);    // first patch only
  EXPECT_DOUBLE_EQ(terrain->slip_at(6.5, 5.0), 0.8);    // overlap: the larger slip
  EXPECT_DOUBLE_EQ(terrain->slip_at(5.0, 7.0), 0.3);    // on the rim counts as inside
  EXPECT_DOUBLE_EQ(terrain->slip_at(5.0, 7.01), 0.0);
}

TEST(TerrainValidation, RejectsOutOfRangeInputWithTheField) {
  TerrainSpec spec;
  spec.soils = {{1.0, 1.0, 1.0, 1.5}};
  auto result = generate_terrain(spec, 0);
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("slip"), std::string::npos) << result.error().message;

  spec = TerrainSpec{};
  spec.resolution_m = std::nan("");
  result = generate_terrain(spec, 0);
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("sim.heightfield_m"), std::string::npos) << result.error().message;

  spec = TerrainSpec{};
  spec.rocks = GolombekRapp::from_k(-0.1);
  result = generate_terrain(spec, 0);
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find("rocks.k"), std::string::npos);

  spec = TerrainSpec{};
  spec.size_x_m = 1e5;
  spec.size_y_m = 1e5;
  spec.resolution_m = 0.01;  // far beyond kMaxGridPoints: the message names the parameter and the cap
  result = generate_terrain(spec, 0);
  ASSERT_FALSE(result);
  EXPECT_NE(result.error().message.find(std::to_string(kMaxGridPoints) + " grid points"), std::string::npos)
      << result.error().message;
}

// ---- Golombek–Rapp model ----------------------------------------------------------------------

TEST(GolombekRappModel, QOfKAndAreaFraction) {
  const GolombekRapp model = GolombekRapp::from_k(0.07);
  EXPECT_NEAR(model.q_per_m, 1.79 + 0.152 / 0.07, 1e-15);
  EXPECT_NEAR(model.cumulative_area_fraction(0.0), 0.07, 1e-15);
  EXPECT_NEAR(model.cumulative_area_fraction(1.0), 0.07 * std::exp(-model.q_per_m), 1e-15);
}

TEST(GolombekRappModel, ExpectedCountsMatchTheResearchAnchors) {
  // sim-perf-anchors.md §6: k = 0.069, per 100 m^2: >= 0.1 m: 137, 0.2: 35, 0.35: 8.4, 0.5: 2.6,
  // 1.0: 0.11 (computed there independently). Allow 3 % for their rounding.
  const GolombekRapp model = GolombekRapp::from_k(0.069);
  EXPECT_NEAR(100.0 * model.expected_count_at_least(0.1), 137.0, 137.0 * 0.03);
  EXPECT_NEAR(100.0 * model.expected_count_at_least(0.2), 35.0, 35.0 * 0.03);
  EXPECT_NEAR(100.0 * model.expected_count_at_least(0.35), 8.4, 8.4 * 0.03);
  EXPECT_NEAR(100.0 * model.expected_count_at_least(0.5), 2.6, 2.6 * 0.03);
  EXPECT_NEAR(100.0 * model.expected_count_at_least(1.0), 0.11, 0.11 * 0.05);
}

TEST(GolombekRappModel, CountIsTheIntegralOfTheDensity) {
  // Area law check: the area covered by rocks in [D1, D2] is sum n(D) pi D^2/4 dD = F(D1) - F(D2).
  const GolombekRapp model = GolombekRapp::from_k(0.15);
  const double d1 = 0.3;
  const double d2 = 0.9;
  const int steps = 20000;
  const double h = (d2 - d1) / steps;
  double area = 0.0;
  double count = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double d = d1 + h * (i + 0.5);
    area += model.number_density(d) * std::numbers::pi * d * d / 4.0 * h;
    count += model.number_density(d) * h;
  }
  EXPECT_NEAR(area, model.cumulative_area_fraction(d1) - model.cumulative_area_fraction(d2), 1e-8);
  EXPECT_NEAR(count, model.expected_count_at_least(d1) - model.expected_count_at_least(d2), 1e-6);
}

TEST(GolombekRappModel, ZeroKGivesNoRocks) {
  TerrainSpec spec;
  spec.size_x_m = 100.0;
  spec.size_y_m = 100.0;
  spec.resolution_m = 1.0;
  spec.rocks = GolombekRapp::from_k(0.0);
  const auto terrain = generate_terrain(spec, 42);
  ASSERT_TRUE(terrain);
  EXPECT_TRUE(terrain->rocks().empty());
  EXPECT_DOUBLE_EQ(spec.rocks.expected_count_at_least(0.1), 0.0);
}

// The statistical test (issue 4): generated counts per SPEC size class against the model's
// expectation. Each class count is Poisson with mean `expected` (a thinned Poisson process), so
// |observed - expected| <= 4 sqrt(expected) + 1 fails a correct generator with probability
// ~1e-4 per class; seeds are fixed, so the test is reproducible. The area is chosen so that even
// the D >= 1 m class expects >= 50 rocks. Returns the worst |obs - exp| / sqrt(exp).
struct ClassCheck {
  double worst_z = 0.0;
  bool within_bound = true;
};

ClassCheck check_classes(const GolombekRapp& generator_model, const GolombekRapp& reference_model,
                         double side_m, std::uint64_t seed) {
  std::mt19937_64 engine(seed);
  const auto rocks =
      generate_golombek_rapp_rocks(generator_model, 0.0, 0.0, side_m, side_m, engine);
  EXPECT_TRUE(rocks) << rocks.error().message;
  if (!rocks) {
    return {1e9, false};
  }
  const auto counts = count_rocks_by_min_diameter(*rocks);
  const double area = side_m * side_m;
  ClassCheck check;
  for (std::size_t i = 0; i < counts.size(); ++i) {
    const double expected = area * reference_model.expected_count_at_least(kReportMinDiameters_m[i]);
    const double observed = static_cast<double>(counts[i]);
    const double deviation = std::abs(observed - expected);
    check.worst_z = std::max(check.worst_z, deviation / std::sqrt(expected));
    if (deviation > 4.0 * std::sqrt(expected) + 1.0) {
      check.within_bound = false;
    }
    std::printf("k=%.3f side=%.0f m seed=%llu D>=%s m: observed %zu expected %.1f\n",
                reference_model.k, side_m, static_cast<unsigned long long>(seed),
                std::string(kReportMinDiameterKeys[i]).c_str(), counts[i], expected);
  }
  return check;
}

TEST(GolombekRappStatistics, VikingLanderOneLikeCountsMatchTheModel) {
  const GolombekRapp model = GolombekRapp::from_k(0.07);
  const double side_m = 250.0;  // 62 500 m^2: ~69 rocks >= 1 m expected
  ASSERT_GE(side_m * side_m * model.expected_count_at_least(1.0), 50.0);
  for (std::uint64_t seed : {1ULL, 2ULL, 3ULL}) {
    const ClassCheck check = check_classes(model, model, side_m, seed);
    EXPECT_TRUE(check.within_bound) << "replay: k=0.07 side 250 m seed " << seed;
  }
}

TEST(GolombekRappStatistics, RockierSiteCountsMatchTheModel) {
  const GolombekRapp model = GolombekRapp::from_k(0.2);
  const double side_m = 120.0;
  ASSERT_GE(side_m * side_m * model.expected_count_at_least(1.0), 50.0);
  for (std::uint64_t seed : {11ULL, 12ULL}) {
    const ClassCheck check = check_classes(model, model, side_m, seed);
    EXPECT_TRUE(check.within_bound) << "replay: k=0.2 side 120 m seed " << seed;
  }
}

TEST(GolombekRappStatistics, TheBoundDetectsAWrongQ) {
  // The test must be able to fail: a generator with q off by 10 % (or the classic slip
  // q = 1.79 + 0.152 k) is caught against the true model.
  const GolombekRapp truth = GolombekRapp::from_k(0.07);
  GolombekRapp off_by_ten_percent = truth;
  off_by_ten_percent.q_per_m = 1.1 * truth.q_per_m;
  EXPECT_FALSE(check_classes(off_by_ten_percent, truth, 250.0, 1).within_bound);
  GolombekRapp wrong_formula = truth;
  wrong_formula.q_per_m = 1.79 + 0.152 * truth.k;
  EXPECT_FALSE(check_classes(wrong_formula, truth, 250.0, 1).within_bound);
}

TEST(GolombekRappStatistics, ReportClassesAndKeys) {
  std::vector<Rock> rocks = {{0, 0, 0.1, 0.05, true}, {0, 0, 0.34, 0.17, true},
                             {0, 0, 0.35, 0.2, false}, {0, 0, 1.0, 0.5, true},
                             {0, 0, 0.09, 0.05, false}};
  const auto counts = count_rocks_by_min_diameter(rocks);
  EXPECT_EQ(counts, (std::array<std::size_t, 5>{4, 3, 2, 1, 1}));
  EXPECT_EQ(kReportMinDiameterKeys[2], "0.35");
  EXPECT_EQ(kReportMinDiameterKeys[4], "1.0");
}

}  // namespace
}  // namespace mer::sim
