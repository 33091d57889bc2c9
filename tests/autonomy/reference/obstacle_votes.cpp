// FROZEN REFERENCE (bench/README "autonav_step_bench", autonomy/README "Speed"): GESTALT and the
// obstacle votes exactly as they were before the speed-up of issue 10 (gestalt.* from main at
// 1c2ce45, obstacle_votes.* and disc_filter.hpp from 10f2090, unchanged between the two), in
// namespace mer::autonomy::reference_v1. Not product code and never to be edited: it is the
// oracle of autonomy_gestalt_identity_test (the optimised code must give bit-identical maps and
// votes) and the "before" of the benchmark's before/after ratios. When GESTALT's behaviour changes
// on purpose, re-freeze it from the commit before the change.
// Obstacle votes (obstacle_votes.hpp): every candidate path read from the goodness-map snapshot
// the way the kernel's predictive gate reads it. The rules and why are in the header.
#include "obstacle_votes.hpp"

#include <algorithm>
#include <cmath>

#include "mer/platform/math.hpp"

namespace mer::autonomy::reference_v1 {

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

struct Scan {
  const kernel::GoodnessMap& map;
  const ObstacleVoteParams& p;
  double reach = 0.0;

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
    for (std::size_t r = r0; r <= r1; ++r) {
      const double cy = y0 + (static_cast<double>(r) + 0.5) * cell;
      for (std::size_t c = c0; c <= c1; ++c) {
        const double cx = x0 + (static_cast<double>(c) + 0.5) * cell;
        const bool in_step = kernel::distance_lower_bound(near, cx, cy) <= reach;
        if (!in_step && kernel::distance_lower_bound(ahead, cx, cy) > reach) continue;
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

}  // namespace mer::autonomy::reference_v1
