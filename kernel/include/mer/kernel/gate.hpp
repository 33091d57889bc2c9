// mer/kernel/gate.hpp — the predictive footprint gate.
//
// A primitive started from pose X_SR sweeps the rover's footprint along its path: the centre
// moves along a straight segment (κ = 0) or a circular arc (κ ≠ 0), or stays put (turn in place,
// steer, calibration). The gate answers, in closed form and conservatively:
//   * keep-outs: does the rover's turning-circle disc (radius R, paper: 2.6 m diameter) swept
//     along the path come within the margin of any keep-out disc?  dist(centre path, c) ≤ R + r + m
//   * goodness map: the snapshot is a configuration-space map (a cell's goodness is how safe the
//     rover would be with its centre there, paper §5), so the gate checks every cell that the
//     centre path, inflated by `map_path_radius_m`, can touch: a cell is touched when the distance
//     from its centre to the path is ≤ inflation + half its diagonal (a superset of the cells the
//     inflated path really overlaps). Any touched cell below the threshold vetoes; an unknown cell,
//     or a path leaving the snapshot, vetoes when the mode requires known terrain.
// "Conservative" means: the gate never calls clear a primitive whose exact swept set meets an
// obstacle. Floating-point error is absorbed by a relative slack (kGateSlack) on every distance
// test, and arcs of very large radius are tested against their chord widened by the sagitta.
//
// While a primitive runs, a zone uplinked then is checked against the *rest* of it: the
// primitive the kernel admitted at X_start, shortened by the distance the pose estimate has
// moved since, swept from the latest estimate X_now (`remaining_primitive`, KRN-GAT-005).
//
//   const SweptPath path = swept_path(X_SR, p);
//   GateResult g = check_keepouts(path, zones, zone_count, limits);   // clear or keepout
//   g = check_goodness(path, map, /*require_known=*/true, limits);    // in terrain modes
//   bool stop = keepout_reached(swept_path(X_now, remaining_primitive(p, X_start, X_now)), z, limits);
#pragma once

#include <array>
#include <cstdint>

#include "mer/kernel/params.hpp"
#include "mer/kernel/types.hpp"

namespace mer::kernel {

inline constexpr std::size_t kMapMaxSide = 64;  // 64 × 20 cm = 12.8 m, Opportunity's 12 m grid

// A goodness-map snapshot as the autonomy layer chose its proposal on: untrusted data, checked
// by trusted logic. Cell (row, col) covers x ∈ [x0 + col·cell, x0 + (col+1)·cell), likewise y
// with rows, in the site frame.
struct GoodnessMap {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double cell_m = 0.2;
  std::uint16_t cols = 0;
  std::uint16_t rows = 0;
  std::array<std::uint64_t, kMapMaxSide> known_rows{};      // bit col of word row: cell known
  std::array<std::uint8_t, kMapMaxSide * kMapMaxSide> goodness{};  // [row * kMapMaxSide + col]

  [[nodiscard]] bool known(std::size_t row, std::size_t col) const noexcept {
    return ((known_rows[row] >> col) & 1U) != 0U;
  }
  [[nodiscard]] std::uint8_t at(std::size_t row, std::size_t col) const noexcept {
    return goodness[row * kMapMaxSide + col];
  }
  void set(std::size_t row, std::size_t col, std::uint8_t g) noexcept {
    goodness[row * kMapMaxSide + col] = g;
    known_rows[row] |= (std::uint64_t{1} << col);
  }
  void forget(std::size_t row, std::size_t col) noexcept {
    known_rows[row] &= ~(std::uint64_t{1} << col);
  }
};

enum class GateResult : std::uint8_t { clear, keepout, goodness, unknown_terrain, bad_map };

// The path of the rover centre for one primitive, in closed form.
struct SweptPath {
  enum class Shape : std::uint8_t { point, segment, arc } shape = Shape::point;
  double x0_m = 0.0, y0_m = 0.0;  // start
  double x1_m = 0.0, y1_m = 0.0;  // end
  double cx_m = 0.0, cy_m = 0.0;  // arc: centre
  double radius_m = 0.0;          // arc: radius
  double sweep_rad = 0.0;         // arc: signed angle swept about the centre (+ = CCW)
  double widen_m = 0.0;           // segment standing in for a huge-radius arc: its sagitta
};

// Closed-form path of the rover centre for `p` started at `X_SR`.
// Precondition: every number finite (the kernel checks before calling).
[[nodiscard]] SweptPath swept_path(const Pose2& X_SR, const Primitive& p) noexcept;

// Lower bound on the distance from (qx, qy) to the path: conservative by construction (never
// larger than the true distance, up to the slack the tests below add).
[[nodiscard]] double distance_lower_bound(const SweptPath& path, double qx, double qy) noexcept;

// Relative slack added to every threshold (absorbs rounding in the closed forms above).
inline constexpr double kGateSlack = 1e-9;

// True when the rover disc swept along `path` comes within the margin of zone `z`:
// dist(path, centre of z) ≤ rover_disc_radius_m + z.radius_m + keepout_margin_m (with slack).
[[nodiscard]] bool keepout_reached(const SweptPath& path, const Keepout& z,
                                   const Limits& limits) noexcept;

// `keepout` when the path reaches any of the first `zone_count` zones, else `clear`.
[[nodiscard]] GateResult check_keepouts(const SweptPath& path,
                                        const std::array<Keepout, kMaxKeepouts>& zones,
                                        std::size_t zone_count, const Limits& limits) noexcept;

// The rest of primitive `p`, admitted with the rover at X_start, now that the pose estimate is
// X_now (both finite). An arc keeps its curvature and direction; its length shrinks by the
// straight-line distance |X_now − X_start| (never below zero). That distance is never longer
// than the path the estimate has travelled, so the rest is never shorter than what DRIVE still
// drives — assuming the estimate moves no faster than the wheels (SAPP's dead reckoning; visual
// odometry corrects it only between primitives). A turn in place, a steer or a calibration
// keeps its centre: its rest is `p` itself. Sweep the rest from X_now.
[[nodiscard]] Primitive remaining_primitive(const Primitive& p, const Pose2& X_start,
                                            const Pose2& X_now) noexcept;

// `require_known`: unknown cells and leaving the map veto.
[[nodiscard]] GateResult check_goodness(const SweptPath& path, const GoodnessMap& map,
                                        bool require_known, const Limits& limits) noexcept;

// Smallest cell a snapshot may have. Below ~5.6e-309 m, 1 / cell overflows to infinity and the
// cell-index arithmetic of check_goodness yields NaN (then an out-of-range index).
inline constexpr double kMapMinCell_m = 1e-3;

// True when the map header is usable: finite origin, 1 mm ≤ cell ≤ 10 m, 1 ≤ rows/cols ≤ 64.
[[nodiscard]] bool map_well_formed(const GoodnessMap& map) noexcept;

}  // namespace mer::kernel
