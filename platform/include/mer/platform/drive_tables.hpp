// mer/platform/drive_tables.hpp — DRIVE's steering and slip look-up tables (paper §6, the
// February 2005 release: steering angles generalised by tables, slip estimated from attitude).
//
// Each table is a fixed-capacity 1-D piecewise-linear function: `count` knots with strictly
// increasing, finite x and finite y; queries outside the knots clamp to the end values. The
// steering tables give each corner's angle (rad) as a function of commanded curvature (1/m); the
// slip table gives the expected slip fraction as a function of rover tilt (rad).
//
// The whole set carries a CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320) over a canonical
// little-endian byte image of its contents, so it can be checked after upload and before each
// use: verify() false is what the kernel types BAD_TABLES (kernel::Report::tables_bad).
//
//   DriveTables tables = make_default_tables(MobilityGeometry{});  // sealed
//   if (!verify(tables)) report(tables_report(tables));            // Report::tables_bad
//   auto slip = interpolate(tables.slip_vs_tilt, tilt_rad);        // std::optional<double>
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "mer/kernel/events.hpp"
#include "mer/platform/checksum.hpp"
#include "mer/platform/geometry.hpp"

namespace mer::platform {

inline constexpr std::size_t kMaxTableKnots = 16;

struct LookupTable {
  std::uint32_t count = 0;                     // knots in use, 1 … kMaxTableKnots
  std::array<double, kMaxTableKnots> x{};      // strictly increasing over [0, count)
  std::array<double, kMaxTableKnots> y{};      // unused knots are part of the checksum too
};

struct DriveTables {
  std::array<LookupTable, kCornerCount> steer_vs_curvature{};  // rad per corner vs 1/m; lf lr rf rr
  LookupTable slip_vs_tilt{};                                  // slip fraction vs tilt rad
  std::uint32_t checksum = 0;                                  // CRC-32 of table_image()
};

// Bytes of the canonical image: per table, count (4 bytes) then x and y (8 bytes per double).
inline constexpr std::size_t kTableImageBytes = std::size_t{4} + std::size_t{16} * kMaxTableKnots;
inline constexpr std::size_t kDriveTablesImageBytes = (kCornerCount + 1) * kTableImageBytes;

// The canonical byte image the checksum covers (every field but `checksum`, little-endian,
// doubles by their IEEE-754 bit patterns, so any changed bit changes the image).
std::array<std::uint8_t, kDriveTablesImageBytes> table_image(const DriveTables& tables) noexcept;

std::uint32_t compute_checksum(const DriveTables& tables) noexcept;
void seal(DriveTables& tables) noexcept;            // stores compute_checksum(tables)
bool verify(const DriveTables& tables) noexcept;    // checksum matches the contents
kernel::Report tables_report(const DriveTables& tables) noexcept;  // tables_ok / tables_bad

// Structural validity: count in [1, kMaxTableKnots], x strictly increasing, all used knots finite.
bool table_valid(const LookupTable& table) noexcept;

// Linear interpolation, clamped to the end knots; nullopt for an invalid table or non-finite x.
// Bounded: at most kMaxTableKnots iterations.
std::optional<double> interpolate(const LookupTable& table, double x) noexcept;

// Steering angles of the four corners for a commanded curvature, from the tables; nullopt when
// any table is invalid, the checksum fails, or the curvature is not finite.
std::optional<std::array<double, kCornerCount>> table_steering(const DriveTables& tables,
                                                               double curvature_per_m) noexcept;

// Sealed tables that reproduce the Ackermann angles of `geometry` at 9 curvature knots over
// [−1/R_min, 1/R_min] (linear between them), and a slip table rising from 0 on the flat to
// 0.2 at 30° tilt, the paper's practical slope limit (an illustrative default, not flight data).
DriveTables make_default_tables(const MobilityGeometry& geometry) noexcept;

}  // namespace mer::platform
