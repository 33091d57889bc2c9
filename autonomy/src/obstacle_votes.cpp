// Obstacle votes (obstacle_votes.hpp): every candidate path read from the goodness-map snapshot
// the way the kernel's predictive gate reads it. The rules and why are in the header.
#include "mer/autonomy/obstacle_votes.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "mer/platform/math.hpp"

namespace mer::autonomy {

namespace {

// Half a cell diagonal, rounded up as the gate rounds it (gate.cpp): the touch test's inflation.
constexpr double kHalfDiagonal = 0.70710678118654757;

struct Box {
  double min_x, min_y, max_x, max_y;
};

// A box holding the whole path (conservative): the chord's box widened by the sagitta for arcs
// of at most a half turn, the whole circle beyond.
Box path_box(const kernel::SweptPath& path) {
  Box b{std::min(path.x0_m, path.x1_m), std::min(path.y0_m, path.y1_m),
        std::max(path.x0_m, path.x1_m), std::max(path.y0_m, path.y1_m)};
  double widen = 0.0;
  switch (path.shape) {
    case kernel::SweptPath::Shape::point: break;
    case kernel::SweptPath::Shape::segment: widen = path.widen_m; break;
    case kernel::SweptPath::Shape::arc: {
      const double half_sweep = 0.5 * std::fabs(path.sweep_rad);
      if (half_sweep >= 0.5 * math::kPi) {
        b = Box{path.cx_m - path.radius_m, path.cy_m - path.radius_m, path.cx_m + path.radius_m,
                path.cy_m + path.radius_m};
      } else {
        widen = path.radius_m * (1.0 - std::cos(half_sweep));
      }
      break;
    }
  }
  return Box{b.min_x - widen, b.min_y - widen, b.max_x + widen, b.max_y + widen};
}

// Cells that can be touched, row by row. Every shape's distance_lower_bound is at least the
// distance to a simpler set: an arc's (its full circle: in span it is exactly |r − R|, out of span
// the nearer end, and both ends lie on the circle), a segment's (its infinite line, less the
// widening), a point's (the point). So a cell whose centre is farther than reach from that set,
// by more than kBandSlack_m, is untouched, and the scan skips it without the exact test; every
// other cell gets the exact test, as before. kBandSlack_m dwarfs the closed forms' rounding
// (~1e-15 m), so the cells counted are exactly the ones the full scan counts.
constexpr double kBandSlack_m = 1e-6;
static_assert(kernel::kMapMaxSide <= 64, "a row's columns are one 64-bit mask");

// The x intervals of row y where the band of half-width rho around the path's simple set lies
// (at most two: an annulus cut by a line); the number written to `out`.
int band_spans(const kernel::SweptPath& path, double y, double rho, std::array<std::array<double, 2>, 2>& out) {
  constexpr double kAll = std::numeric_limits<double>::infinity();
  const auto disc = [&](double cx, double cy, double radius) {
    const double dy = y - cy;
    if (dy * dy > radius * radius) return 0;
    const double half = std::sqrt(radius * radius - dy * dy) + kBandSlack_m;
    out[0] = {cx - half, cx + half};
    return 1;
  };
  switch (path.shape) {
    case kernel::SweptPath::Shape::point: return disc(path.x0_m, path.y0_m, rho);
    case kernel::SweptPath::Shape::segment: {
      const double dx = path.x1_m - path.x0_m;
      const double dy = path.y1_m - path.y0_m;
      const double length = std::sqrt(dx * dx + dy * dy);
      const double r = rho + path.widen_m;
      if (!(length > 1e-9)) return disc(path.x0_m, path.y0_m, r + length);
      const double nx = -dy / length;  // unit normal: |n·(q − p0)| ≤ r on the strip
      const double ny = dx / length;
      const double off = ny * (y - path.y0_m);
      if (std::fabs(nx) < 1e-12) {
        if (std::fabs(off) > r) return 0;
        out[0] = {-kAll, kAll};
        return 1;
      }
      double lo = path.x0_m + (-r - off) / nx;
      double hi = path.x0_m + (r - off) / nx;
      if (lo > hi) std::swap(lo, hi);
      out[0] = {lo - kBandSlack_m, hi + kBandSlack_m};
      return 1;
    }
    case kernel::SweptPath::Shape::arc: {
      const double dy = y - path.cy_m;
      const double outer = path.radius_m + rho;
      if (dy * dy > outer * outer) return 0;
      const double xo = std::sqrt(outer * outer - dy * dy) + kBandSlack_m;
      const double inner = path.radius_m - rho;
      if (inner > 0.0 && dy * dy < inner * inner) {
        const double xi = std::sqrt(inner * inner - dy * dy) - kBandSlack_m;
        if (xi > 0.0) {
          out[0] = {path.cx_m - xo, path.cx_m - xi};
          out[1] = {path.cx_m + xi, path.cx_m + xo};
          return 2;
        }
      }
      out[0] = {path.cx_m - xo, path.cx_m + xo};
      return 1;
    }
  }
  out[0] = {-kAll, kAll};
  return 1;
}

// Bit c of the result: column c (c0 ≤ c ≤ c1) holds a cell centre within the band of the path in
// the row with centre y.
std::uint64_t band_columns(const kernel::SweptPath& path, double y, double rho, double x0, double cell,
                           std::size_t c0, std::size_t c1) {
  std::array<std::array<double, 2>, 2> spans{};
  const int n = band_spans(path, y, rho, spans);
  std::uint64_t mask = 0;
  const auto lo_c = static_cast<double>(c0);
  const auto hi_c = static_cast<double>(c1);
  for (int k = 0; k < n; ++k) {
    // Centre of column c: x0 + (c + ½)·cell; conservatively one column wider either side.
    const double a = std::floor((spans[static_cast<std::size_t>(k)][0] - x0) / cell - 0.5);
    const double b = std::ceil((spans[static_cast<std::size_t>(k)][1] - x0) / cell - 0.5);
    if (!(b >= lo_c) || !(a <= hi_c)) continue;
    const auto from = static_cast<unsigned>(std::max(a, lo_c));
    const auto to = static_cast<unsigned>(std::min(b, hi_c));
    mask |= (~std::uint64_t{0} >> (63U - to)) & (~std::uint64_t{0} << from);  // bits from … to
  }
  return mask;
}

// The step's band lies inside the look-ahead's when both start at the same point and the step's
// simple set is the look-ahead's (an arc continued on its own circle) or a point on it (a point
// turn's own cell, the look-ahead starting there): then the look-ahead's columns are enough.
bool band_within(const kernel::SweptPath& step, const kernel::SweptPath& ahead) {
  if (step.x0_m != ahead.x0_m || step.y0_m != ahead.y0_m) return false;
  if (step.shape == kernel::SweptPath::Shape::point) return true;  // the start lies on every shape's set
  return step.shape == kernel::SweptPath::Shape::arc && ahead.shape == kernel::SweptPath::Shape::arc &&
         step.cx_m == ahead.cx_m && step.cy_m == ahead.cy_m && step.radius_m == ahead.radius_m;
}

struct Scan {
  const kernel::GoodnessMap& map;
  const ObstacleVoteParams& p;
  double reach = 0.0;

  // A touched cell into the step's or the look-ahead's minimum goodness or unknown count.
  void count_cell(std::size_t r, std::size_t c, bool in_step, CandidateEvaluation& e) const {
    const bool known = map.known(r, c);
    const std::uint8_t g = map.at(r, c);
    if (in_step) {
      if (known) {
        e.step_min_goodness = std::min(e.step_min_goodness, g);
      } else {
        ++e.step_unknown;
      }
    } else if (known) {
      e.ahead_min_goodness = std::min(e.ahead_min_goodness, g);
    } else {
      ++e.ahead_unknown;
    }
  }

  // Evaluates one candidate: `step` is what the rover drives now, `ahead` the whole evaluated
  // path (it contains the step).
  CandidateEvaluation evaluate(const kernel::Pose2& X_SR, const kernel::Primitive& step,
                               const kernel::SweptPath& ahead) const {
    CandidateEvaluation e;
    const kernel::SweptPath near = kernel::swept_path(X_SR, step);
    e.gate = kernel::check_goodness(near, map, p.limits.unknown_vetoes, p.limits);
    const Box box = path_box(ahead);
    const double x0 = map.origin_x_m;
    const double y0 = map.origin_y_m;
    const double cell = map.cell_m;
    const double c_lo = std::floor((box.min_x - reach - x0) / cell) - 1.0;
    const double c_hi = std::floor((box.max_x + reach - x0) / cell) + 1.0;
    const double r_lo = std::floor((box.min_y - reach - y0) / cell) - 1.0;
    const double r_hi = std::floor((box.max_y + reach - y0) / cell) + 1.0;
    const auto cols = static_cast<double>(map.cols);
    const auto rows = static_cast<double>(map.rows);
    // The unpadded box decides whether the evaluated path can leave the map (as the gate does).
    e.ahead_leaves_map = box.min_x - reach < x0 || box.min_y - reach < y0 ||
                         box.max_x + reach > x0 + cols * cell || box.max_y + reach > y0 + rows * cell;
    const auto c0 = static_cast<std::size_t>(std::clamp(c_lo, 0.0, cols - 1.0));
    const auto c1 = static_cast<std::size_t>(std::clamp(c_hi, 0.0, cols - 1.0));
    const auto r0 = static_cast<std::size_t>(std::clamp(r_lo, 0.0, rows - 1.0));
    const auto r1 = static_cast<std::size_t>(std::clamp(r_hi, 0.0, rows - 1.0));
    const double rho = reach + kBandSlack_m;
    const bool step_in_ahead = band_within(near, ahead);
    for (std::size_t r = r0; r <= r1; ++r) {
      const double cy = y0 + (static_cast<double>(r) + 0.5) * cell;
      // Only the columns near either path (band_columns); the rest cannot be touched.
      std::uint64_t columns = band_columns(ahead, cy, rho, x0, cell, c0, c1);
      if (!step_in_ahead) columns |= band_columns(near, cy, rho, x0, cell, c0, c1);
      while (columns != 0) {
        const auto c = static_cast<std::size_t>(std::countr_zero(columns));
        columns &= columns - 1;
        const double cx = x0 + (static_cast<double>(c) + 0.5) * cell;
        const bool in_step = kernel::distance_lower_bound(near, cx, cy) <= reach;
        if (!in_step && kernel::distance_lower_bound(ahead, cx, cy) > reach) continue;
        count_cell(r, c, in_step, e);
      }
    }
    // The vote: the minimum over the step and the look-ahead.
    const bool step_blocked = e.gate != kernel::GateResult::clear ||
                              e.step_min_goodness < p.limits.goodness_threshold ||
                              (e.step_unknown > 0 && p.limits.unknown_vetoes);
    if (step_blocked) {
      e.vote = 0.0;
      return e;
    }
    double vote = static_cast<double>(e.step_min_goodness) / 255.0;
    if (e.step_unknown > 0) vote = std::min(vote, p.unknown_vote);
    vote = std::min(vote, static_cast<double>(e.ahead_min_goodness) / 255.0);
    if (e.ahead_unknown > 0 || e.ahead_leaves_map) vote = std::min(vote, p.unknown_vote);
    e.vote = vote < p.min_vote ? 0.0 : vote;
    return e;
  }
};

bool unit_interval(double v) noexcept { return v >= 0.0 && v <= 1.0; }

}  // namespace

tl::expected<ObstacleVoteParams, std::string> ObstacleVoteParams::from(
    const platform::ParamSet& params) {
  ObstacleVoteParams p;
  p.lookahead_m = params.get("nav.lookahead_m");
  p.unknown_vote = params.get("nav.unknown_vote");
  p.min_vote = params.get("nav.obstacle_vote_min");
  const kernel::ParamCheck check = kernel::make_limits(params.kernel());
  if (!check.ok) {
    return tl::unexpected("kernel parameter '" +
                          std::string(check.bad != nullptr ? check.bad->name : "?") +
                          "' is out of range");
  }
  p.limits = check.limits;
  return p;
}

tl::expected<ObstacleVotes, PathError> obstacle_votes(const kernel::GoodnessMap& map,
                                                      const kernel::Pose2& X_SR,
                                                      const NavParams& nav,
                                                      const ObstacleVoteParams& params) {
  if (!nav_params_valid(nav) || !std::isfinite(params.lookahead_m) || params.lookahead_m < 0.0 ||
      !unit_interval(params.unknown_vote) || !unit_interval(params.min_vote) ||
      !std::isfinite(params.limits.map_path_radius_m) || params.limits.map_path_radius_m < 0.0) {
    return tl::unexpected(PathError::bad_params);
  }
  if (!std::isfinite(X_SR.x_m) || !std::isfinite(X_SR.y_m) || !std::isfinite(X_SR.heading_rad)) {
    return tl::unexpected(PathError::bad_query);
  }
  const int count = candidate_count(nav);
  ObstacleVotes out;
  out.votes.assign(static_cast<std::size_t>(count), 0.0);
  out.detail.assign(static_cast<std::size_t>(count), CandidateEvaluation{});
  if (!kernel::map_well_formed(map)) {
    for (CandidateEvaluation& e : out.detail) e.gate = kernel::GateResult::bad_map;
    return out;  // every vote 0: nothing can be proposed on a malformed snapshot
  }
  const Scan scan{map, params, params.limits.map_path_radius_m + map.cell_m * kHalfDiagonal};
  for (int i = 0; i < count; ++i) {
    const Candidate c = candidate(nav, i);
    kernel::SweptPath ahead;
    switch (c.kind) {
      case CandidateKind::arc: {
        const double length = std::max(params.lookahead_m, c.primitive.length_m);
        ahead = kernel::swept_path(X_SR, kernel::Primitive::arc(c.primitive.curvature_per_m, length));
        break;
      }
      case CandidateKind::point_turn: {
        const kernel::Pose2 turned{X_SR.x_m, X_SR.y_m,
                                   math::wrap_pi(X_SR.heading_rad + c.primitive.turn_rad)};
        ahead = kernel::swept_path(turned, kernel::Primitive::arc(0.0, params.lookahead_m));
        break;
      }
      case CandidateKind::backup: ahead = kernel::swept_path(X_SR, c.primitive); break;
    }
    const auto k = static_cast<std::size_t>(i);
    out.detail[k] = scan.evaluate(X_SR, c.primitive, ahead);
    out.votes[k] = out.detail[k].vote;
  }
  return out;
}

bool proves_all_safe(const ObstacleVotes& votes, const NavParams& nav,
                     const ObstacleVoteParams& params) noexcept {
  const int count = candidate_count(nav);
  if (votes.detail.size() != static_cast<std::size_t>(count)) return false;
  const std::uint8_t threshold = params.limits.goodness_threshold;
  for (int i = 0; i < count; ++i) {
    const CandidateEvaluation& e = votes.detail[static_cast<std::size_t>(i)];
    if (e.gate != kernel::GateResult::clear || e.step_unknown > 0 ||
        e.step_min_goodness < threshold) {
      return false;
    }
    if (candidate(nav, i).kind == CandidateKind::arc &&
        (e.ahead_unknown > 0 || e.ahead_leaves_map || e.ahead_min_goodness < threshold)) {
      return false;
    }
  }
  return true;
}

}  // namespace mer::autonomy
