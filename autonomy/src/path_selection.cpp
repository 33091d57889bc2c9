// Path selection: the candidate table, the waypoint votes and their merge with obstacle votes.
// The vote arithmetic and the choices behind it are documented in path_selection.hpp.
//
// Mirror symmetry (goal mirrored in the rover's x axis ⇒ mirrored choice) holds bit for bit:
// the candidate tables are built from integer ratios so κ_i = −κ_(n−1−i) exactly, and every
// vote is computed from |·| or squares of odd functions (atan2, sin, std::remainder), which
// IEEE-754 round-to-nearest keeps exactly odd.
#include "mer/autonomy/path_selection.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include "mer/platform/math.hpp"

namespace mer::autonomy {

namespace {

using math::kHalfPi;
using math::kPi;
using math::kTwoPi;
constexpr double kQuarterPi = 0.5 * math::kHalfPi;  // the 45° of the κ* blend

bool finite(double v) noexcept { return std::isfinite(v); }

bool valid(const NavParams& p) noexcept {
  return p.arc_count >= 3 && p.arc_count <= kMaxArcs && p.point_turns >= 0 &&
         p.point_turns <= kMaxPointTurns && finite(p.step_m) && p.step_m >= 0.1 &&
         p.step_m <= 20.0 && finite(p.backup_m) && p.backup_m >= 0.1 && p.backup_m <= 5.0 &&
         finite(p.arc_vote_sigma) && p.arc_vote_sigma >= 0.1 && p.arc_vote_sigma <= 50.0 &&
         finite(p.point_turn_sigma_deg) && p.point_turn_sigma_deg >= 1.0 &&
         p.point_turn_sigma_deg <= 360.0 && finite(p.min_turn_radius_m) &&
         p.min_turn_radius_m >= 1.0 && p.min_turn_radius_m <= 1000.0;
}

double max_curvature(const NavParams& p) noexcept { return 1.0 / p.min_turn_radius_m; }

// κ_i = κmax · (2i − (n − 1)) / (n − 1): the numerators of i and n − 1 − i are exact negatives.
double arc_curvature(const NavParams& p, int i) noexcept {
  const int n1 = p.arc_count - 1;
  return max_curvature(p) * static_cast<double>(2 * i - n1) / static_cast<double>(n1);
}

// Point turns sit at the nonzero multiples of 2π/(P + 1) wrapped into (−π, π], ascending:
// −⌊P/2⌋Δ … −Δ, Δ … ⌈P/2⌉Δ (the last is exactly π when P is odd).
double point_turn_rad(const NavParams& p, int j) noexcept {
  const double delta = kTwoPi / static_cast<double>(p.point_turns + 1);
  const int negatives = p.point_turns / 2;
  const int k = j < negatives ? j - negatives : j - negatives + 1;
  if (2 * k == p.point_turns + 1) return kPi;  // k·Δ would round to a hair off π
  return static_cast<double>(k) * delta;
}

double gaussian(double distance, double sigma) noexcept {
  const double z = distance / sigma;
  return std::exp(-0.5 * z * z);
}

// Arc length from the rover along the arc of curvature κ (forward) to the arc's point of
// closest approach to the goal g (rover frame). Computed on |κ| and s·g_y so it is exactly even
// under mirroring.
double arc_length_to_closest_approach(double kappa, const Point2& g) noexcept {
  if (kappa == 0.0) return std::max(g.x_m, 0.0);
  const double k = std::abs(kappa);
  const double gy = kappa > 0.0 ? g.y_m : -g.y_m;  // goal as seen for a left turn
  const double radius = 1.0 / k;
  // Centre (0, R); the rover starts at angle −π/2 about it and moves counter-clockwise.
  const double goal_angle = std::atan2(gy - radius, g.x_m);
  double sweep = goal_angle + kHalfPi;  // in (−π/2, 3π/2]
  if (sweep < 0.0) sweep += kTwoPi;
  return sweep * radius;
}

}  // namespace

NavParams NavParams::from(const platform::ParamSet& params) {
  NavParams p;
  p.arc_count = static_cast<int>(params.get("nav.arc_count"));
  p.point_turns = static_cast<int>(params.get("nav.point_turns"));
  p.step_m = params.get("nav.step_m");
  p.backup_m = params.get("nav.backup_m");
  p.arc_vote_sigma = params.get("nav.arc_vote_sigma");
  p.point_turn_sigma_deg = params.get("nav.point_turn_sigma_deg");
  p.min_turn_radius_m = params.get("min_turn_radius_m");
  return p;
}

std::string_view name(PathError e) noexcept {
  switch (e) {
    case PathError::bad_params: return "bad_params";
    case PathError::obstacle_vote_count: return "obstacle_vote_count";
    case PathError::obstacle_vote_range: return "obstacle_vote_range";
    case PathError::bad_query: return "bad_query";
  }
  return "?";
}

bool nav_params_valid(const NavParams& params) noexcept { return valid(params); }

int candidate_count(const NavParams& params) noexcept {
  return params.arc_count + params.point_turns + kBackupCount;
}

Candidate candidate(const NavParams& params, int index) noexcept {
  const int arcs = params.arc_count;
  const int turns = params.point_turns;
  if (index < arcs) {
    return {CandidateKind::arc,
            kernel::Primitive::arc(arc_curvature(params, index), params.step_m)};
  }
  if (index < arcs + turns) {
    return {CandidateKind::point_turn,
            kernel::Primitive::turn(point_turn_rad(params, index - arcs))};
  }
  const double kappa = index == arcs + turns ? -max_curvature(params) : max_curvature(params);
  return {CandidateKind::backup, kernel::Primitive::arc(kappa, -params.backup_m)};
}

Point2 goal_in_rover_frame(const kernel::Pose2& X_SR, const Point2& goal_S) noexcept {
  const double dx = goal_S.x_m - X_SR.x_m;
  const double dy = goal_S.y_m - X_SR.y_m;
  const double c = std::cos(X_SR.heading_rad);
  const double s = std::sin(X_SR.heading_rad);
  return {.x_m = c * dx + s * dy, .y_m = c * dy - s * dx};
}

bool goal_reached(const kernel::Pose2& X_SR, const Point2& goal_S, double tolerance_m) noexcept {
  return std::hypot(goal_S.x_m - X_SR.x_m, goal_S.y_m - X_SR.y_m) <= tolerance_m;
}

namespace {

// Refusals of select_path's input, before any arithmetic.
std::optional<PathError> check_query(const PathQuery& query, std::span<const double> obstacle_votes) {
  const NavParams& p = query.params;
  if (!valid(p)) return PathError::bad_params;
  if (!finite(query.X_SR.x_m) || !finite(query.X_SR.y_m) || !finite(query.X_SR.heading_rad) ||
      !finite(query.goal_S.x_m) || !finite(query.goal_S.y_m)) {
    return PathError::bad_query;
  }
  if (!obstacle_votes.empty() &&
      obstacle_votes.size() != static_cast<std::size_t>(candidate_count(p))) {
    return PathError::obstacle_vote_count;
  }
  for (const double v : obstacle_votes) {
    if (!(v >= 0.0 && v <= 1.0)) return PathError::obstacle_vote_range;
  }
  return std::nullopt;
}

// What the waypoint votes of one query depend on (see the header for each rule).
struct VoteGeometry {
  Point2 g;               // the goal in the rover frame
  double bearing = 0.0;   // β
  bool inside = false;    // the goal is inside the tightest turning circle
  double kappa_star = 0.0;
  double arc_share = 0.0;
  double turn_share = 0.0;
  double curvature_unit = 0.0;
};

VoteGeometry vote_geometry(const PathQuery& query) noexcept {
  const NavParams& p = query.params;
  VoteGeometry v;
  v.g = goal_in_rover_frame(query.X_SR, query.goal_S);
  const Point2& g = v.g;
  const double d = std::hypot(g.x_m, g.y_m);
  const double kappa_max = max_curvature(p);
  const bool at_goal = d < 1e-9;
  v.bearing = at_goal ? 0.0 : std::atan2(g.y_m, g.x_m);
  const double abs_bearing = std::abs(v.bearing);
  // Curvature of the forward arc tangent to the heading through the goal: 2·sin β / d = 2 g_y/d².
  const double kappa_goal = at_goal ? 0.0 : 2.0 * g.y_m / (d * d);
  v.inside = std::abs(kappa_goal) > kappa_max;

  // κ*: the arc through the goal within 45° of the heading; from 45° to 90° a linear blend to
  // the tightest turn toward the goal, and that turn beyond (left when the goal is dead behind).
  const double tightest = g.y_m >= 0.0 ? kappa_max : -kappa_max;
  const double blend = std::clamp((abs_bearing - kQuarterPi) / kQuarterPi, 0.0, 1.0);
  const double kappa_through = std::clamp(kappa_goal, -kappa_max, kappa_max);
  v.kappa_star = kappa_through + (tightest - kappa_through) * blend;

  v.arc_share = std::max(kMinFamilyShare, v.inside ? 0.0 : 0.5 * (1.0 + std::cos(v.bearing)));
  v.turn_share = std::max(kMinFamilyShare, v.inside ? 1.0 : 0.5 * (1.0 - std::cos(v.bearing)));
  v.curvature_unit = 2.0 * kappa_max / static_cast<double>(p.arc_count - 1);
  return v;
}

double waypoint_vote(const NavParams& p, const Candidate& c, const VoteGeometry& v) noexcept {
  switch (c.kind) {
    case CandidateKind::arc:
      return v.arc_share * gaussian((c.primitive.curvature_per_m - v.kappa_star) / v.curvature_unit,
                                    p.arc_vote_sigma);
    case CandidateKind::point_turn: {
      const double residual_deg =
          math::rad_to_deg(std::abs(math::wrap_pi(v.bearing - c.primitive.turn_rad)));
      return v.turn_share * gaussian(residual_deg, p.point_turn_sigma_deg);
    }
    case CandidateKind::backup: {
      // The tightest arc away from the goal: curving right (forward sense) for a goal on the left.
      const bool away = (v.g.y_m > 0.0) == (c.primitive.curvature_per_m < 0.0);
      return v.inside && away ? kBackupVoteHalving * 1.0 : 0.0;
    }
  }
  return 0.0;
}

}  // namespace

tl::expected<PathChoice, PathError> select_path(const PathQuery& query,
                                                std::span<const double> obstacle_votes) {
  if (const auto bad = check_query(query, obstacle_votes)) return tl::unexpected(*bad);
  const NavParams& p = query.params;
  const int count = candidate_count(p);
  const VoteGeometry v = vote_geometry(query);
  const Point2& g = v.g;

  PathChoice out;
  out.goal_inside_turning_circle = v.inside;
  out.waypoint_votes.resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    out.waypoint_votes[static_cast<std::size_t>(i)] = waypoint_vote(p, candidate(p, i), v);
  }

  int best = -1;
  double best_vote = 0.0;
  for (int i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double merged =
        out.waypoint_votes[k] * (obstacle_votes.empty() ? 1.0 : obstacle_votes[k]);
    if (merged > best_vote) {
      best = i;
      best_vote = merged;
    }
  }
  if (best < 0) {
    out.no_path = true;
    return out;
  }

  const Candidate chosen = candidate(p, best);
  out.candidate = best;
  out.vote = best_vote;
  out.backup = chosen.kind == CandidateKind::backup;
  out.primitive = chosen.primitive;
  if (chosen.kind == CandidateKind::arc) {
    const double to_goal = arc_length_to_closest_approach(chosen.primitive.curvature_per_m, g);
    out.primitive.length_m = std::clamp(to_goal, kMinArcLengthM, p.step_m);
  }
  return out;
}

LimitCycleCheck::LimitCycleCheck(int steps, double min_progress_m) noexcept
    : steps_(std::clamp(steps, 1, kMaxSteps)), min_progress_m_(min_progress_m) {}

LimitCycleCheck LimitCycleCheck::from(const platform::ParamSet& params) {
  return {static_cast<int>(params.get("nav.limit_cycle_steps")),
          params.get("nav.limit_cycle_min_progress_m")};
}

LimitCycleCheck::Status LimitCycleCheck::record(double distance_to_goal_m) noexcept {
  const int window = steps_ + 1;
  ring_[static_cast<std::size_t>(next_)] = distance_to_goal_m;
  next_ = (next_ + 1) % window;
  if (count_ < window) ++count_;
  if (count_ < window) return Status::ok;
  // A NaN distance makes no progress.
  return progress_m() >= min_progress_m_ ? Status::ok : Status::no_progress;
}

double LimitCycleCheck::progress_m() const noexcept {
  const int window = steps_ + 1;
  if (count_ < window) return 0.0;
  const double oldest = ring_[static_cast<std::size_t>(next_)];  // next_ overwrites the oldest
  const double newest = ring_[static_cast<std::size_t>((next_ + window - 1) % window)];
  return oldest - newest;
}

}  // namespace mer::autonomy
