// Laws of the drive look-up tables (rapidcheck; ctest label `property`): the CRC-32 detects any
// single-bit flip of the table contents, and interpolation is exact at knots and monotone for
// monotone tables.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include "mer/platform/drive_tables.hpp"

namespace mer::platform {
namespace {

void flip_bit(double& value, unsigned bit) {
  value = std::bit_cast<double>(std::bit_cast<std::uint64_t>(value) ^ (std::uint64_t{1} << bit));
}

// Flips bit `bit` of byte `byte` of table_image(tables) by editing the field that byte encodes
// (the image layout of drive_tables.hpp: per table, count then x[] then y[], little-endian).
void flip_image_bit(DriveTables& tables, std::size_t byte, unsigned bit) {
  const std::size_t table_index = byte / kTableImageBytes;
  LookupTable& table = table_index < kCornerCount ? tables.steer_vs_curvature[table_index]
                                                  : tables.slip_vs_tilt;
  const std::size_t offset = byte % kTableImageBytes;
  if (offset < 4) {
    table.count ^= std::uint32_t{1} << (8 * offset + bit);
    return;
  }
  const std::size_t value_index = (offset - 4) / 8;
  const auto value_bit = static_cast<unsigned>(8 * ((offset - 4) % 8) + bit);
  if (value_index < kMaxTableKnots) {
    flip_bit(table.x[value_index], value_bit);
  } else {
    flip_bit(table.y[value_index - kMaxTableKnots], value_bit);
  }
}

RC_GTEST_PROP(DriveTablesLaws, ChecksumDetectsAnySingleBitFlip, ()) {
  const DriveTables sealed = make_default_tables(MobilityGeometry{});
  const std::size_t byte = *rc::gen::inRange<std::size_t>(0, kDriveTablesImageBytes);
  const auto bit = *rc::gen::inRange(0U, 8U);
  DriveTables corrupted = sealed;
  flip_image_bit(corrupted, byte, bit);
  // The flip lands on exactly the intended bit of the image …
  const auto before = table_image(sealed);
  const auto after = table_image(corrupted);
  for (std::size_t i = 0; i < kDriveTablesImageBytes; ++i) {
    const auto expected = static_cast<std::uint8_t>(i == byte ? (1U << bit) : 0U);
    RC_ASSERT(static_cast<std::uint8_t>(before[i] ^ after[i]) == expected);
  }
  // … and the checksum sees it.
  RC_ASSERT(!verify(corrupted));
  RC_ASSERT(tables_report(corrupted) == kernel::Report::tables_bad);
}

RC_GTEST_PROP(DriveTablesLaws, ChecksumDetectsAFlipInTheStoredChecksum, ()) {
  DriveTables tables = make_default_tables(MobilityGeometry{});
  tables.checksum ^= std::uint32_t{1} << *rc::gen::inRange(0U, 32U);
  RC_ASSERT(!verify(tables));
}

// A valid table with strictly increasing x and non-decreasing (or non-increasing) y.
LookupTable monotone_table(bool increasing) {
  const auto count = *rc::gen::inRange<std::uint32_t>(1, kMaxTableKnots + 1);
  LookupTable table;
  table.count = count;
  double x = *rc::gen::map(rc::gen::inRange(-1000, 1001), [](int v) { return v / 10.0; });
  double y = *rc::gen::map(rc::gen::inRange(-1000, 1001), [](int v) { return v / 7.0; });
  for (std::uint32_t k = 0; k < count; ++k) {
    table.x[k] = x;
    table.y[k] = y;
    x += *rc::gen::map(rc::gen::inRange(1, 1000), [](int v) { return v / 13.0; });
    const double step = *rc::gen::map(rc::gen::inRange(0, 1000), [](int v) { return v / 11.0; });
    y += increasing ? step : -step;
  }
  return table;
}

rc::Gen<double> query() {
  return rc::gen::map(rc::gen::inRange(-300'000, 300'001), [](int v) { return v / 997.0; });
}

RC_GTEST_PROP(DriveTablesLaws, InterpolationIsExactAtKnots, ()) {
  const LookupTable table = monotone_table(*rc::gen::arbitrary<bool>());
  RC_ASSERT(table_valid(table));
  for (std::size_t k = 0; k < table.count; ++k) {
    RC_ASSERT(*interpolate(table, table.x[k]) == table.y[k]);
  }
}

RC_GTEST_PROP(DriveTablesLaws, InterpolationIsMonotoneForMonotoneTables, ()) {
  const bool increasing = *rc::gen::arbitrary<bool>();
  const LookupTable table = monotone_table(increasing);
  std::vector<double> queries = *rc::gen::container<std::vector<double>>(16, query());
  for (std::size_t k = 0; k < table.count; ++k) queries.push_back(table.x[k]);
  std::sort(queries.begin(), queries.end());
  double previous = *interpolate(table, queries.front());
  for (const double x : queries) {
    const double value = *interpolate(table, x);
    const bool in_order = increasing ? value >= previous : value <= previous;
    RC_ASSERT(in_order);
    // Clamped and bounded: never outside the table's range of y.
    RC_ASSERT(value >= std::min(table.y[0], table.y[table.count - 1]));
    RC_ASSERT(value <= std::max(table.y[0], table.y[table.count - 1]));
    previous = value;
  }
}

}  // namespace
}  // namespace mer::platform
