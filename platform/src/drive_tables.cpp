// Drive look-up tables and their CRC-32; see drive_tables.hpp.
#include "mer/platform/drive_tables.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "mer/platform/ackermann.hpp"

namespace mer::platform {
namespace {

template <typename Unsigned>
void put_le(std::array<std::uint8_t, kDriveTablesImageBytes>& image, std::size_t& at,
            Unsigned value) noexcept {
  for (std::size_t b = 0; b < sizeof(Unsigned); ++b) {
    image[at++] = static_cast<std::uint8_t>((value >> (8 * b)) & 0xFFU);
  }
}

void put_table(std::array<std::uint8_t, kDriveTablesImageBytes>& image, std::size_t& at,
               const LookupTable& table) noexcept {
  put_le(image, at, table.count);
  for (const double value : table.x) put_le(image, at, std::bit_cast<std::uint64_t>(value));
  for (const double value : table.y) put_le(image, at, std::bit_cast<std::uint64_t>(value));
}

}  // namespace

std::array<std::uint8_t, kDriveTablesImageBytes> table_image(const DriveTables& tables) noexcept {
  std::array<std::uint8_t, kDriveTablesImageBytes> image{};
  std::size_t at = 0;
  for (const LookupTable& table : tables.steer_vs_curvature) put_table(image, at, table);
  put_table(image, at, tables.slip_vs_tilt);
  return image;
}

std::uint32_t compute_checksum(const DriveTables& tables) noexcept {
  const auto image = table_image(tables);
  return crc32(image);
}

void seal(DriveTables& tables) noexcept { tables.checksum = compute_checksum(tables); }

bool verify(const DriveTables& tables) noexcept {
  return tables.checksum == compute_checksum(tables);
}

kernel::Report tables_report(const DriveTables& tables) noexcept {
  return verify(tables) ? kernel::Report::tables_ok : kernel::Report::tables_bad;
}

bool table_valid(const LookupTable& table) noexcept {
  if (table.count < 1 || table.count > kMaxTableKnots) return false;
  for (std::size_t i = 0; i < table.count; ++i) {
    if (!std::isfinite(table.x[i]) || !std::isfinite(table.y[i])) return false;
    if (i > 0 && !(table.x[i - 1] < table.x[i])) return false;
  }
  return true;
}

std::optional<double> interpolate(const LookupTable& table, double x) noexcept {
  if (!table_valid(table) || !std::isfinite(x)) return std::nullopt;
  const std::size_t last = table.count - 1;
  if (x <= table.x[0]) return table.y[0];
  if (x >= table.x[last]) return table.y[last];
  for (std::size_t i = 1; i <= last; ++i) {
    if (x == table.x[i]) return table.y[i];  // exact at every knot
    if (x < table.x[i]) {
      const double x0 = table.x[i - 1];
      const double y0 = table.y[i - 1];
      const double y1 = table.y[i];
      const double t = (x - x0) / (table.x[i] - x0);  // in (0, 1)
      // y0 + t·(y1 − y0) is monotone in t under rounding (each operation is); bounding it by the
      // segment's end values only removes a rounding overshoot past y1, which would otherwise
      // break monotonicity across the knot. It is never a clamp of an out-of-range input.
      const double value = y0 + t * (y1 - y0);
      return std::clamp(value, std::min(y0, y1), std::max(y0, y1));
    }
  }
  return table.y[last];  // unreachable: x < x[last] is bracketed above
}

std::optional<std::array<double, kCornerCount>> table_steering(const DriveTables& tables,
                                                               double curvature_per_m) noexcept {
  if (!verify(tables)) return std::nullopt;
  std::array<double, kCornerCount> angles_rad{};
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    const auto angle = interpolate(tables.steer_vs_curvature[c], curvature_per_m);
    if (!angle) return std::nullopt;
    angles_rad[c] = *angle;
  }
  return angles_rad;
}

DriveTables make_default_tables(const MobilityGeometry& geometry) noexcept {
  DriveTables tables;
  constexpr std::uint32_t kSteerKnots = 9;
  const double max_curvature_per_m = 1.0 / geometry.min_turn_radius_m;
  for (LookupTable& table : tables.steer_vs_curvature) table.count = kSteerKnots;
  for (std::uint32_t k = 0; k < kSteerKnots; ++k) {
    const double fraction = -1.0 + 2.0 * static_cast<double>(k) / (kSteerKnots - 1);
    const double curvature_per_m = fraction * max_curvature_per_m;
    const auto plan = plan_arc(geometry, curvature_per_m, 0.0);
    for (std::size_t c = 0; c < kCornerCount; ++c) {
      tables.steer_vs_curvature[c].x[k] = curvature_per_m;
      tables.steer_vs_curvature[c].y[k] = plan ? plan->steer_rad[c] : 0.0;
    }
  }
  constexpr double kDeg = std::numbers::pi / 180.0;
  LookupTable& slip = tables.slip_vs_tilt;
  slip.count = 4;
  slip.x = {0.0, 10.0 * kDeg, 20.0 * kDeg, 30.0 * kDeg};
  slip.y = {0.0, 0.02, 0.08, 0.2};
  seal(tables);
  return tables;
}

}  // namespace mer::platform
