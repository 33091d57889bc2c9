// Known values of the drive look-up tables (drive_tables.hpp): CRC-32, sealing and verification,
// interpolation, and the default tables against the Ackermann angles they tabulate.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string_view>

#include <gtest/gtest.h>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/drive_tables.hpp"
#include "mer/platform/math.hpp"

namespace mer::platform {
namespace {

LookupTable table_of(std::initializer_list<std::array<double, 2>> knots) {
  LookupTable table;
  for (const auto& [x, y] : knots) {
    table.x[table.count] = x;
    table.y[table.count] = y;
    ++table.count;
  }
  return table;
}

TEST(Crc32, MatchesTheStandardCheckValue) {
  constexpr std::string_view kCheck = "123456789";
  std::array<std::uint8_t, kCheck.size()> bytes{};
  for (std::size_t i = 0; i < kCheck.size(); ++i) bytes[i] = static_cast<std::uint8_t>(kCheck[i]);
  EXPECT_EQ(crc32(bytes), 0xCBF43926U);
  EXPECT_EQ(crc32({}), 0x00000000U);
}

TEST(DriveTables, DefaultTablesAreSealedAndValid) {
  const DriveTables tables = make_default_tables(MobilityGeometry{});
  EXPECT_TRUE(verify(tables));
  EXPECT_EQ(tables_report(tables), kernel::Report::tables_ok);
  for (const LookupTable& table : tables.steer_vs_curvature) EXPECT_TRUE(table_valid(table));
  EXPECT_TRUE(table_valid(tables.slip_vs_tilt));
}

TEST(DriveTables, CorruptionIsReportedAsBadTables) {
  DriveTables tables = make_default_tables(MobilityGeometry{});
  tables.steer_vs_curvature[2].y[4] += 1e-9;
  EXPECT_FALSE(verify(tables));
  EXPECT_EQ(tables_report(tables), kernel::Report::tables_bad);
  EXPECT_FALSE(table_steering(tables, 0.0));  // corrupted tables are never used
  seal(tables);
  EXPECT_TRUE(verify(tables));

  DriveTables bad_checksum = make_default_tables(MobilityGeometry{});
  bad_checksum.checksum ^= 0x80000000U;
  EXPECT_EQ(tables_report(bad_checksum), kernel::Report::tables_bad);
}

TEST(DriveTables, SteeringTablesReproduceAckermannAtKnotsAndNearlyBetween) {
  const MobilityGeometry geometry;
  const DriveTables tables = make_default_tables(geometry);
  for (int k = -8; k <= 8; ++k) {
    const double curvature_per_m = k / 8.0;  // knots at multiples of 0.25, midpoints between
    const auto from_table = table_steering(tables, curvature_per_m);
    const auto plan = plan_arc(geometry, curvature_per_m, 1.0);
    ASSERT_TRUE(from_table && plan);
    for (std::size_t c = 0; c < kCornerCount; ++c) {
      if (k % 2 == 0) {
        EXPECT_EQ((*from_table)[c], plan->steer_rad[c]) << "knot κ=" << curvature_per_m;
      } else {
        // Linear between knots 0.25 /m apart: the chord error of δ(κ) at the midpoints is at most
        // 0.0052 rad (computed offline for this geometry); 0.01 rad leaves room.
        EXPECT_NEAR((*from_table)[c], plan->steer_rad[c], 0.01) << "κ=" << curvature_per_m;
      }
    }
  }
}

TEST(Interpolate, LinearBetweenKnotsAndClampedOutside) {
  const LookupTable table = table_of({{0.0, 1.0}, {1.0, 3.0}, {3.0, 2.0}});
  EXPECT_EQ(*interpolate(table, -5.0), 1.0);
  EXPECT_EQ(*interpolate(table, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(*interpolate(table, 0.5), 2.0);
  EXPECT_EQ(*interpolate(table, 1.0), 3.0);
  EXPECT_DOUBLE_EQ(*interpolate(table, 2.0), 2.5);
  EXPECT_EQ(*interpolate(table, 3.0), 2.0);
  EXPECT_EQ(*interpolate(table, 100.0), 2.0);
  const LookupTable single = table_of({{0.5, 7.0}});
  EXPECT_EQ(*interpolate(single, -1.0), 7.0);
  EXPECT_EQ(*interpolate(single, 1.0), 7.0);
}

TEST(Interpolate, RejectsInvalidTablesAndNonFiniteQueries) {
  EXPECT_FALSE(interpolate(LookupTable{}, 0.0));  // no knots
  EXPECT_FALSE(interpolate(table_of({{0.0, 1.0}, {0.0, 2.0}}), 0.0));  // x not increasing
  EXPECT_FALSE(interpolate(table_of({{1.0, 1.0}, {0.0, 2.0}}), 0.0));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(interpolate(table_of({{0.0, nan}, {1.0, 2.0}}), 0.5));
  EXPECT_FALSE(interpolate(table_of({{0.0, 1.0}, {1.0, 2.0}}), nan));
  LookupTable overfull = table_of({{0.0, 1.0}});
  overfull.count = kMaxTableKnots + 1;
  EXPECT_FALSE(interpolate(overfull, 0.0));
}

TEST(Interpolate, SlipTableRisesWithTilt) {
  const DriveTables tables = make_default_tables(MobilityGeometry{});
  EXPECT_EQ(*interpolate(tables.slip_vs_tilt, 0.0), 0.0);
  EXPECT_NEAR(*interpolate(tables.slip_vs_tilt, math::deg_to_rad(25.0)), 0.14, 1e-12);
  EXPECT_EQ(*interpolate(tables.slip_vs_tilt, math::deg_to_rad(45.0)), 0.2);
}

}  // namespace
}  // namespace mer::platform
