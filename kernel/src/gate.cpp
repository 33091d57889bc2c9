// Predictive footprint gate: closed-form swept paths and conservative distance tests.
// Every test compares squared distances (no sqrt on the per-cell path) against a threshold
// widened by kGateSlack, so rounding can only make the gate more cautious.
#include "mer/kernel/gate.hpp"

#include <algorithm>
#include <cmath>

#include "mer/kernel/detail/mutant.hpp"

namespace mer::kernel {

namespace {

constexpr double kTwoPi = 6.28318530717958647692;
// Arcs flatter than this are tested as their chord widened by the sagitta: the centre of a
// 1 km-radius circle is too far away for the circle test to stay accurate in binary64.
constexpr double kFlatCurvature = 1e-3;
constexpr double kFlatSweep = 0.5;
// Relative tolerance of the in-span test: a point on the span's edge counts as inside, where
// the circle distance used is a lower bound of the true one.
constexpr double kSpanTolerance = 1e-12;

struct Vec {
  double x, y;
};
constexpr Vec sub(Vec a, Vec b) noexcept { return {a.x - b.x, a.y - b.y}; }
constexpr double dot(Vec a, Vec b) noexcept { return a.x * b.x + a.y * b.y; }
constexpr double cross(Vec a, Vec b) noexcept { return a.x * b.y - a.y * b.x; }

double widened(double t) noexcept { return t * (1.0 + kGateSlack) + kGateSlack; }

double segment_distance_sq(Vec a, Vec b, Vec q) noexcept {
  const Vec ab = sub(b, a);
  const Vec aq = sub(q, a);
  const double len_sq = dot(ab, ab);
  double u = len_sq > 0.0 ? dot(aq, ab) / len_sq : 0.0;
  u = std::clamp(u, 0.0, 1.0);
  const Vec foot{a.x + u * ab.x, a.y + u * ab.y};
  const Vec d = sub(q, foot);
  return dot(d, d);
}

// Is w = q - centre inside the angular span of the arc (edges included, with tolerance)?
bool in_span(const SweptPath& path, Vec w) noexcept {
  const double span = std::fabs(path.sweep_rad);
  if (span >= kTwoPi) return true;
  const Vec v0{path.x0_m - path.cx_m, path.y0_m - path.cy_m};
  const Vec v1{path.x1_m - path.cx_m, path.y1_m - path.cy_m};
  // Sweeping clockwise from v0 covers what sweeping counter-clockwise from v1 covers.
  const Vec a = path.sweep_rad >= 0.0 ? v0 : v1;
  const Vec b = path.sweep_rad >= 0.0 ? v1 : v0;
  const double tol = kSpanTolerance * path.radius_m * std::sqrt(dot(w, w));
  if (span <= kTwoPi / 2.0) return cross(a, w) >= -tol && cross(w, b) >= -tol;
  // More than a half turn: inside unless strictly inside the complementary (short) arc b → a.
  return !(cross(b, w) > tol && cross(w, a) > tol);
}

// True when some point of the path lies within distance t of q (conservatively: may also say
// true a hair beyond t).
bool path_within(const SweptPath& path, Vec q, double t) noexcept {
  const Vec p0{path.x0_m, path.y0_m};
  const Vec p1{path.x1_m, path.y1_m};
  switch (path.shape) {
    case SweptPath::Shape::point: {
      const Vec d = sub(q, p0);
      const double tt = widened(t);
      return dot(d, d) <= tt * tt;
    }
    case SweptPath::Shape::segment: {
      const double tt = widened(t + path.widen_m);
      return segment_distance_sq(p0, p1, q) <= tt * tt;
    }
    case SweptPath::Shape::arc: {
      const double tt = widened(t);
      const Vec w{q.x - path.cx_m, q.y - path.cy_m};
      if (in_span(path, w)) {
        const double r2 = dot(w, w);
        const double outer = path.radius_m + tt;
        const double inner = path.radius_m - tt;
        return r2 <= outer * outer && (inner <= 0.0 || r2 >= inner * inner);
      }
      const Vec d0 = sub(q, p0);
      const Vec d1 = sub(q, p1);
      return std::min(dot(d0, d0), dot(d1, d1)) <= tt * tt;
    }
  }
  return true;  // unreachable for valid shapes; "touches" is the safe answer
}

struct Box {
  double min_x, min_y, max_x, max_y;
  void add(double x, double y) noexcept {
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  }
};

Box path_box(const SweptPath& path) noexcept {
  Box box{path.x0_m, path.y0_m, path.x0_m, path.y0_m};
  box.add(path.x1_m, path.y1_m);
  if (path.shape == SweptPath::Shape::segment) {
    box.min_x -= path.widen_m;
    box.min_y -= path.widen_m;
    box.max_x += path.widen_m;
    box.max_y += path.widen_m;
  }
  if (path.shape == SweptPath::Shape::arc) {
    const double r = path.radius_m;
    const std::array<Vec, 4> extremes = {Vec{r, 0.0}, Vec{-r, 0.0}, Vec{0.0, r}, Vec{0.0, -r}};
    for (const Vec e : extremes) {
      if (in_span(path, e)) box.add(path.cx_m + e.x, path.cy_m + e.y);
    }
  }
  return box;
}

}  // namespace

SweptPath swept_path(const Pose2& X_SR, const Primitive& p) noexcept {
  SweptPath path;
  path.x0_m = path.x1_m = X_SR.x_m;
  path.y0_m = path.y1_m = X_SR.y_m;
  if (p.kind != PrimitiveKind::arc || p.length_m == 0.0) return path;  // footprint stays put
  const double c = std::cos(X_SR.heading_rad);
  const double s = std::sin(X_SR.heading_rad);
  const double k = p.curvature_per_m;
  const double L = p.length_m;
  const double phi = k * L;
  if (std::fabs(k) <= kFlatCurvature && std::fabs(phi) <= kFlatSweep) {
    // Chord of the arc; the arc stays within its sagitta 2ρ·sin²(φ/4) of the chord.
    const double sinc = phi != 0.0 ? std::sin(phi) / phi : 1.0;
    const double versinc = phi != 0.0 ? (1.0 - std::cos(phi)) / phi : 0.0;
    const double forward = L * sinc;
    const double left = L * versinc;
    path.shape = SweptPath::Shape::segment;
    path.x1_m = X_SR.x_m + forward * c - left * s;
    path.y1_m = X_SR.y_m + forward * s + left * c;
    const double q = std::sin(phi / 4.0);
    path.widen_m = phi != 0.0 ? std::fabs(L) * 2.0 * q * q / std::fabs(phi) : 0.0;
    return path;
  }
  path.shape = SweptPath::Shape::arc;
  path.radius_m = 1.0 / std::fabs(k);
  path.cx_m = X_SR.x_m - s / k;
  path.cy_m = X_SR.y_m + c / k;
  path.sweep_rad = phi;
  const double cp = std::cos(phi);
  const double sp = std::sin(phi);
  const double dx = X_SR.x_m - path.cx_m;
  const double dy = X_SR.y_m - path.cy_m;
  path.x1_m = path.cx_m + dx * cp - dy * sp;
  path.y1_m = path.cy_m + dx * sp + dy * cp;
  return path;
}

double distance_lower_bound(const SweptPath& path, double qx, double qy) noexcept {
  const Vec q{qx, qy};
  const Vec p0{path.x0_m, path.y0_m};
  const Vec p1{path.x1_m, path.y1_m};
  switch (path.shape) {
    case SweptPath::Shape::point: return std::sqrt(dot(sub(q, p0), sub(q, p0)));
    case SweptPath::Shape::segment:
      return std::max(0.0, std::sqrt(segment_distance_sq(p0, p1, q)) - path.widen_m);
    case SweptPath::Shape::arc: {
      const Vec w{q.x - path.cx_m, q.y - path.cy_m};
      if (in_span(path, w)) return std::fabs(std::sqrt(dot(w, w)) - path.radius_m);
      return std::sqrt(std::min(dot(sub(q, p0), sub(q, p0)), dot(sub(q, p1), sub(q, p1))));
    }
  }
  return 0.0;
}

GateResult check_keepouts(const SweptPath& path, const std::array<Keepout, kMaxKeepouts>& zones,
                          std::size_t zone_count, const Limits& limits) noexcept {
  const std::size_t n = std::min(zone_count, zones.size());
  for (std::size_t i = 0; i < n; ++i) {
    const Keepout& z = zones[i];
    // Mutant 9 forgets the rover's own disc.
    const double disc = MER_MUTANT(9) ? 0.0 : limits.rover_disc_radius_m;
    const double reach = disc + z.radius_m + limits.keepout_margin_m;
    if (path_within(path, Vec{z.x_m, z.y_m}, reach)) return GateResult::keepout;
  }
  return GateResult::clear;
}

bool map_well_formed(const GoodnessMap& map) noexcept {
  return std::isfinite(map.origin_x_m) && std::isfinite(map.origin_y_m) && map.cell_m > 0.0 &&
         map.cell_m <= 10.0 && map.cols >= 1 && map.cols <= kMapMaxSide && map.rows >= 1 &&
         map.rows <= kMapMaxSide;
}

GateResult check_goodness(const SweptPath& path, const GoodnessMap& map, bool require_known,
                          const Limits& limits) noexcept {
  if (!map_well_formed(map)) return GateResult::bad_map;
  const double half_diagonal = map.cell_m * 0.70710678118654757;  // ≥ √2/2 · cell
  const double reach = limits.map_path_radius_m + half_diagonal;
  const Box box = path_box(path);
  const double inv_cell = 1.0 / map.cell_m;
  // Cell index range of the inflated box; the extra cell on each side absorbs rounding.
  const double c_lo = std::floor((box.min_x - reach - map.origin_x_m) * inv_cell) - 1.0;
  const double c_hi = std::floor((box.max_x + reach - map.origin_x_m) * inv_cell) + 1.0;
  const double r_lo = std::floor((box.min_y - reach - map.origin_y_m) * inv_cell) - 1.0;
  const double r_hi = std::floor((box.max_y + reach - map.origin_y_m) * inv_cell) + 1.0;
  const double cols = static_cast<double>(map.cols);
  const double rows = static_cast<double>(map.rows);
  bool unknown = false;
  // The inflated path reaches beyond the snapshot: that terrain is unknown. The ±1 cell pad
  // only matters when the true reach does leave the map, so test the unpadded box here.
  if (box.min_x - reach < map.origin_x_m || box.min_y - reach < map.origin_y_m ||
      box.max_x + reach > map.origin_x_m + cols * map.cell_m ||
      box.max_y + reach > map.origin_y_m + rows * map.cell_m) {
    unknown = true;
  }
  const auto c0 = static_cast<std::size_t>(std::clamp(c_lo, 0.0, cols - 1.0));
  const auto c1 = static_cast<std::size_t>(std::clamp(c_hi, 0.0, cols - 1.0));
  const auto r0 = static_cast<std::size_t>(std::clamp(r_lo, 0.0, rows - 1.0));
  const auto r1 = static_cast<std::size_t>(std::clamp(r_hi, 0.0, rows - 1.0));
  const auto threshold = limits.goodness_threshold;
  bool obstacle = false;
  for (std::size_t row = r0; row <= r1; ++row) {  // bounded: ≤ kMapMaxSide rows
    const double cy = map.origin_y_m + (static_cast<double>(row) + 0.5) * map.cell_m;
    for (std::size_t col = c0; col <= c1; ++col) {  // bounded: ≤ kMapMaxSide cols
      const double cx = map.origin_x_m + (static_cast<double>(col) + 0.5) * map.cell_m;
      if (!path_within(path, Vec{cx, cy}, reach)) continue;
      if (!map.known(row, col)) {
        unknown = true;
      } else if (map.at(row, col) < threshold) {
        obstacle = true;
      }
    }
  }
  if (obstacle) return GateResult::goodness;
  if (unknown && require_known && !MER_MUTANT(14)) return GateResult::unknown_terrain;  // 14
  return GateResult::clear;
}

}  // namespace mer::kernel
