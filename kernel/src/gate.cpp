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
// `tol` is the tolerance of the edge tests; in_span derives it from |w|.
bool in_span_tol(const SweptPath& path, Vec w, double tol) noexcept {
  const double span = std::fabs(path.sweep_rad);
  if (span >= kTwoPi) return true;
  const Vec v0{path.x0_m - path.cx_m, path.y0_m - path.cy_m};
  const Vec v1{path.x1_m - path.cx_m, path.y1_m - path.cy_m};
  // Sweeping clockwise from v0 covers what sweeping counter-clockwise from v1 covers.
  const Vec a = path.sweep_rad >= 0.0 ? v0 : v1;
  const Vec b = path.sweep_rad >= 0.0 ? v1 : v0;
  if (span <= kTwoPi / 2.0) return cross(a, w) >= -tol && cross(w, b) >= -tol;
  // More than a half turn: inside unless strictly inside the complementary (short) arc b → a.
  return !(cross(b, w) > tol && cross(w, a) > tol);
}

bool in_span(const SweptPath& path, Vec w) noexcept {
  return in_span_tol(path, w, kSpanTolerance * path.radius_m * std::sqrt(dot(w, w)));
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
      const double r2 = dot(w, w);
      const double outer = path.radius_m + tt;
      const double inner = path.radius_m - tt;
      // Outside the annulus r ± tt every point of the circle, the arc's ends too, is beyond tt.
      if (!(r2 <= outer * outer && (inner <= 0.0 || r2 >= inner * inner))) return false;
      // Here |w| <= outer: a tolerance from that bound is no smaller than in_span's (no sqrt).
      if (in_span_tol(path, w, kSpanTolerance * path.radius_m * outer)) return true;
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

// The x-ranges of the line y = yc outside which no point is within t of the path: at most two
// (a line cuts an annulus twice). Conservative: each range contains the exact one.
struct XRange {
  double lo, hi;
};
std::size_t row_ranges(const SweptPath& path, double yc, double t,
                       std::array<XRange, 2>& out) noexcept {
  switch (path.shape) {
    case SweptPath::Shape::point: {
      const double tt = widened(t);
      const double dy = yc - path.y0_m;
      if (std::fabs(dy) > tt) return 0;
      const double h = std::sqrt(std::max(0.0, tt * tt - dy * dy));
      out[0] = XRange{path.x0_m - h, path.x0_m + h};
      return 1;
    }
    case SweptPath::Shape::segment: {
      // The sub-segment whose y is within tt of yc, widened by tt in x.
      const double tt = widened(t + path.widen_m);
      const double ey = path.y1_m - path.y0_m;
      double u0 = 0.0;
      double u1 = 1.0;
      if (ey != 0.0) {
        const double ua = (yc - tt - path.y0_m) / ey;
        const double ub = (yc + tt - path.y0_m) / ey;
        u0 = std::max(0.0, std::min(ua, ub));
        u1 = std::min(1.0, std::max(ua, ub));
        if (u0 > u1) return 0;
      } else if (std::fabs(yc - path.y0_m) > tt) {
        return 0;
      }
      const double ex = path.x1_m - path.x0_m;
      const double xa = path.x0_m + u0 * ex;
      const double xb = path.x0_m + u1 * ex;
      out[0] = XRange{std::min(xa, xb) - tt, std::max(xa, xb) + tt};
      return 1;
    }
    case SweptPath::Shape::arc: {
      // The annulus r ± tt about the centre holds the arc's whole tt-neighbourhood.
      const double tt = widened(t);
      const double dy = std::fabs(yc - path.cy_m);
      const double ro = path.radius_m + tt;
      if (dy > ro) return 0;
      const double ho = std::sqrt(std::max(0.0, ro * ro - dy * dy));
      const double ri = path.radius_m - tt;
      if (ri <= 0.0 || dy >= ri) {
        out[0] = XRange{path.cx_m - ho, path.cx_m + ho};
        return 1;
      }
      const double hi = std::sqrt(std::max(0.0, ri * ri - dy * dy));
      out[0] = XRange{path.cx_m - ho, path.cx_m - hi};
      out[1] = XRange{path.cx_m + hi, path.cx_m + ho};
      return 2;
    }
  }
  out[0] = XRange{-1e300, 1e300};  // unreachable for valid shapes; the whole row is the safe answer
  return 1;
}

// The cells of the path's box inflated by `reach` (one more on each side absorbs rounding),
// clamped to the map, and whether that inflated box leaves the map.
struct CellRange {
  std::size_t c0, c1, r0, r1;
  bool leaves_map;
};
CellRange cell_range(const Box& box, double reach, const GoodnessMap& map) noexcept {
  const double inv_cell = 1.0 / map.cell_m;
  const double c_lo = std::floor((box.min_x - reach - map.origin_x_m) * inv_cell) - 1.0;
  const double c_hi = std::floor((box.max_x + reach - map.origin_x_m) * inv_cell) + 1.0;
  const double r_lo = std::floor((box.min_y - reach - map.origin_y_m) * inv_cell) - 1.0;
  const double r_hi = std::floor((box.max_y + reach - map.origin_y_m) * inv_cell) + 1.0;
  // Columns run along x, rows along y (mutant 20 swaps them: invisible on a square map).
  const auto cols = static_cast<double>(MER_MUTANT(20) ? map.rows : map.cols);
  const auto rows = static_cast<double>(MER_MUTANT(20) ? map.cols : map.rows);
  // The ±1 cell pad only matters when the true reach does leave the map, so the unpadded box
  // decides whether it does.
  const bool leaves = box.min_x - reach < map.origin_x_m || box.min_y - reach < map.origin_y_m ||
                      box.max_x + reach > map.origin_x_m + cols * map.cell_m ||
                      box.max_y + reach > map.origin_y_m + rows * map.cell_m;
  return CellRange{static_cast<std::size_t>(std::clamp(c_lo, 0.0, cols - 1.0)),
                   static_cast<std::size_t>(std::clamp(c_hi, 0.0, cols - 1.0)),
                   static_cast<std::size_t>(std::clamp(r_lo, 0.0, rows - 1.0)),
                   static_cast<std::size_t>(std::clamp(r_hi, 0.0, rows - 1.0)), leaves};
}

struct ScanResult {
  bool obstacle = false;
  bool unknown = false;
};

// One map check: which cells of a row the path can touch, and what they say.
struct MapScan {
  const SweptPath& path;
  const GoodnessMap& map;
  double reach;
  bool require_known;
  std::uint8_t threshold;
  CellRange cells;

  // Columns (within the cell range) whose centre lies in x-range `r`, one more on each side
  // for rounding; false when there are none.
  bool columns(const XRange& r, std::size_t& from, std::size_t& to) const noexcept {
    const double inv_cell = 1.0 / map.cell_m;
    const double lo = std::floor((r.lo - map.origin_x_m) * inv_cell - 0.5) - 1.0;
    const double hi = std::ceil((r.hi - map.origin_x_m) * inv_cell - 0.5) + 1.0;
    const auto first = static_cast<double>(cells.c0);
    const auto last = static_cast<double>(cells.c1);
    if (hi < first || lo > last) return false;
    from = static_cast<std::size_t>(std::clamp(lo, first, last));
    to = static_cast<std::size_t>(std::clamp(hi, first, last));
    return true;
  }

  // Scans columns from..to of row r. A cell's value is read before its geometry is tested: a
  // good cell, or an unknown one once the verdict already counts unknown terrain, needs no
  // geometry. Stops at the first obstacle, which outranks every other verdict.
  void span(std::size_t r, std::size_t from, std::size_t to, ScanResult& found) const noexcept {
    const double cy = map.origin_y_m + (static_cast<double>(r) + 0.5) * map.cell_m;
    for (std::size_t col = from; col <= to && !found.obstacle; ++col) {  // ≤ kMapMaxSide cols
      const bool known = map.known(r, col);
      const bool bad = known && map.at(r, col) < threshold;
      if (!bad && (known || found.unknown || !require_known)) continue;
      const double cx = map.origin_x_m + (static_cast<double>(col) + 0.5) * map.cell_m;
      if (!path_within(path, Vec{cx, cy}, reach)) continue;
      found.obstacle = bad;
      found.unknown = found.unknown || !known;
    }
  }

  // Scans the cells of row r the path can touch.
  void row(std::size_t r, ScanResult& found) const noexcept {
    const double cy = map.origin_y_m + (static_cast<double>(r) + 0.5) * map.cell_m;
    std::array<XRange, 2> ranges{};
    const std::size_t n = row_ranges(path, cy, reach, ranges);
    for (std::size_t k = 0; k < n; ++k) {  // bounded: ≤ 2 ranges
      std::size_t from = 0;
      std::size_t to = 0;
      if (columns(ranges[k], from, to)) span(r, from, to, found);
    }
  }
};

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

bool keepout_reached(const SweptPath& path, const Keepout& z, const Limits& limits) noexcept {
  // Mutant 9 forgets the rover's own disc.
  const double disc = MER_MUTANT(9) ? 0.0 : limits.rover_disc_radius_m;
  const double reach = disc + z.radius_m + limits.keepout_margin_m;
  return path_within(path, Vec{z.x_m, z.y_m}, reach);
}

GateResult check_keepouts(const SweptPath& path, const std::array<Keepout, kMaxKeepouts>& zones,
                          std::size_t zone_count, const Limits& limits) noexcept {
  const std::size_t n = std::min(zone_count, zones.size());
  for (std::size_t i = 0; i < n; ++i) {  // bounded: ≤ kMaxKeepouts zones
    if (keepout_reached(path, zones[i], limits)) return GateResult::keepout;
  }
  return GateResult::clear;
}

Primitive remaining_primitive(const Primitive& p, const Pose2& X_start,
                              const Pose2& X_now) noexcept {
  if (p.kind != PrimitiveKind::arc) return p;  // the centre stays put: the rest is the whole
  const double dx = X_now.x_m - X_start.x_m;
  const double dy = X_now.y_m - X_start.y_m;
  const double moved = std::sqrt(dx * dx + dy * dy);  // ≤ the distance driven (see gate.hpp)
  Primitive rest = p;
  rest.length_m = std::copysign(std::max(0.0, std::fabs(p.length_m) - moved), p.length_m);
  return rest;
}

bool map_well_formed(const GoodnessMap& map) noexcept {
  return std::isfinite(map.origin_x_m) && std::isfinite(map.origin_y_m) && map.cell_m >= kMapMinCell_m &&
         map.cell_m <= 10.0 && map.cols >= 1 && map.cols <= kMapMaxSide && map.rows >= 1 &&
         map.rows <= kMapMaxSide;
}

GateResult check_goodness(const SweptPath& path, const GoodnessMap& map, bool require_known,
                          const Limits& limits) noexcept {
  if (!map_well_formed(map)) return GateResult::bad_map;
  const double half_diagonal = map.cell_m * 0.70710678118654757;  // ≥ √2/2 · cell
  const MapScan scan{path,
                     map,
                     limits.map_path_radius_m + half_diagonal,
                     require_known,
                     limits.goodness_threshold,
                     cell_range(path_box(path), limits.map_path_radius_m + half_diagonal, map)};
  ScanResult found;
  found.unknown = scan.cells.leaves_map;
  for (std::size_t row = scan.cells.r0; row <= scan.cells.r1 && !found.obstacle; ++row) {
    scan.row(row, found);  // bounded: ≤ kMapMaxSide rows
  }
  if (found.obstacle) return GateResult::goodness;
  if (found.unknown && require_known && !MER_MUTANT(14)) return GateResult::unknown_terrain;  // 14
  return GateResult::clear;
}

}  // namespace mer::kernel
