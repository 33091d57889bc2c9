// Laws of path selection, checked with rapidcheck over random poses, goals, parameters and
// obstacle votes: blocked candidates are never chosen, the choice maximises the merged vote,
// mirror symmetry, the paper's geometric rules, and a closed loop with ideal kinematics that
// reaches every goal within 30 m without tripping the Limit Cycle Check.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstdint>
#include <ostream>
#include <vector>

#include "mer/autonomy/path_selection.hpp"
#include "mer/platform/math.hpp"

namespace mer::autonomy {

// Lets rapidcheck print a failing case's parameters.
void showValue(const NavParams& p, std::ostream& os) {
  os << "arc_count=" << p.arc_count << " point_turns=" << p.point_turns << " step_m=" << p.step_m
     << " arc_vote_sigma=" << p.arc_vote_sigma
     << " point_turn_sigma_deg=" << p.point_turn_sigma_deg;
}

namespace {

using math::kPi;

NavParams defaults() {
  return NavParams::from(platform::ParamSet::for_profile(platform::Profile::spirit));
}

// A double in [lo, hi] on a 1e-6 grid (rapidcheck's own double generator is not range-bounded).
rc::Gen<double> in(double lo, double hi) {
  const auto steps = static_cast<std::int64_t>((hi - lo) * 1e6);
  return rc::gen::map(rc::gen::inRange<std::int64_t>(0, steps + 1),
                      [lo](std::int64_t k) { return lo + static_cast<double>(k) * 1e-6; });
}

rc::Gen<NavParams> params_gen() {
  return rc::gen::map(rc::gen::tuple(rc::gen::inRange(3, 62), rc::gen::inRange(0, 47), in(0.2, 3.0),
                                     in(0.5, 10.0), in(20.0, 200.0)),
                      [](const std::tuple<int, int, double, double, double>& t) {
                        NavParams p = defaults();
                        p.arc_count = std::get<0>(t);
                        p.point_turns = std::get<1>(t);
                        p.step_m = std::get<2>(t);
                        p.arc_vote_sigma = std::get<3>(t);
                        p.point_turn_sigma_deg = std::get<4>(t);
                        return p;
                      });
}

kernel::Pose2 pose_gen_value() {
  return {.x_m = *in(-50.0, 50.0), .y_m = *in(-50.0, 50.0), .heading_rad = *in(-kPi, kPi)};
}

// The goal at distance d and bearing b from the rover.
Point2 goal_at(const kernel::Pose2& X_SR, double d, double b) {
  return {.x_m = X_SR.x_m + d * std::cos(X_SR.heading_rad + b),
          .y_m = X_SR.y_m + d * std::sin(X_SR.heading_rad + b)};
}

// Ideal kinematics: a unicycle along the arc, or a rotation in place.
kernel::Pose2 apply(const kernel::Pose2& X, const kernel::Primitive& p) {
  kernel::Pose2 out = X;
  if (p.kind == kernel::PrimitiveKind::turn_in_place) {
    out.heading_rad = std::remainder(X.heading_rad + p.turn_rad, 2.0 * kPi);
    return out;
  }
  const double k = p.curvature_per_m;
  const double L = p.length_m;
  if (k == 0.0) {
    out.x_m += L * std::cos(X.heading_rad);
    out.y_m += L * std::sin(X.heading_rad);
    return out;
  }
  const double h = X.heading_rad + k * L;
  out.x_m += (std::sin(h) - std::sin(X.heading_rad)) / k;
  out.y_m -= (std::cos(h) - std::cos(X.heading_rad)) / k;
  out.heading_rad = std::remainder(h, 2.0 * kPi);
  return out;
}

bool same_primitive(const kernel::Primitive& a, const kernel::Primitive& b) {
  return a.kind == b.kind && a.curvature_per_m == b.curvature_per_m && a.length_m == b.length_m &&
         a.turn_rad == b.turn_rad;
}

kernel::Primitive mirrored(const kernel::Primitive& p) {
  kernel::Primitive m = p;
  m.curvature_per_m = -p.curvature_per_m;
  // A turn of exactly π mirrors to −π, the same heading: the table holds it as +π.
  m.turn_rad = p.turn_rad == kPi ? kPi : -p.turn_rad;
  return m;
}

RC_GTEST_PROP(PathSelectionLaw, BlockedNeverChosenAndChoiceMaximisesMergedVote, ()) {
  const NavParams p = *params_gen();
  const kernel::Pose2 X_SR = pose_gen_value();
  const Point2 goal = goal_at(X_SR, *in(0.01, 30.0), *in(-kPi, kPi));
  const int n = candidate_count(p);
  std::vector<double> obstacle;
  for (int i = 0; i < n; ++i) obstacle.push_back(*rc::gen::element(0.0, 0.0, 0.3, 0.7, 1.0));
  const auto c = select_path({.X_SR = X_SR, .goal_S = goal, .params = p}, obstacle);
  RC_ASSERT(c.has_value());
  RC_ASSERT(c->waypoint_votes.size() == static_cast<std::size_t>(n));
  double best = 0.0;
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    RC_ASSERT(c->waypoint_votes[k] >= 0.0);
    RC_ASSERT(c->waypoint_votes[k] <= 1.0);
    best = std::max(best, c->waypoint_votes[k] * obstacle[k]);
  }
  if (c->no_path) {
    RC_ASSERT(best == 0.0);
    RC_ASSERT(c->candidate == -1);
    return;
  }
  const std::size_t k = static_cast<std::size_t>(c->candidate);
  RC_ASSERT(obstacle[k] > 0.0);
  RC_ASSERT(c->vote == best);
  RC_ASSERT(c->vote == c->waypoint_votes[k] * obstacle[k]);
  // The primitive is the candidate's, forward arcs shortened to at most one step.
  const Candidate cand = candidate(p, c->candidate);
  RC_ASSERT(c->primitive.kind == cand.primitive.kind);
  RC_ASSERT(c->primitive.curvature_per_m == cand.primitive.curvature_per_m);
  RC_ASSERT(c->primitive.turn_rad == cand.primitive.turn_rad);
  RC_ASSERT(c->backup == (cand.kind == CandidateKind::backup));
  if (cand.kind == CandidateKind::arc) {
    RC_ASSERT(c->primitive.length_m >= kMinArcLengthM);
    RC_ASSERT(c->primitive.length_m <= p.step_m);
  }
  // Everything blocked: no path, whatever the goal.
  const std::vector<double> blocked(static_cast<std::size_t>(n), 0.0);
  RC_ASSERT(select_path({.X_SR = X_SR, .goal_S = goal, .params = p}, blocked)->no_path);
}

RC_GTEST_PROP(PathSelectionLaw, MirrorTheGoalMirrorsTheChoice, ()) {
  const NavParams p = *params_gen();
  const kernel::Pose2 X_SR = pose_gen_value();
  const Point2 goal = goal_at(X_SR, *in(0.01, 30.0), *in(-kPi, kPi));
  const Point2 g = goal_in_rover_frame(X_SR, goal);
  RC_PRE(std::abs(g.y_m) > 1e-9);  // on the axis the mirror is the goal itself: a tie
  const kernel::Pose2 M_SR{.x_m = X_SR.x_m, .y_m = -X_SR.y_m, .heading_rad = -X_SR.heading_rad};
  const Point2 mgoal{.x_m = goal.x_m, .y_m = -goal.y_m};
  const auto a = select_path({.X_SR = X_SR, .goal_S = goal, .params = p});
  const auto b = select_path({.X_SR = M_SR, .goal_S = mgoal, .params = p});
  RC_ASSERT(a.has_value() && b.has_value());
  RC_ASSERT(!a->no_path && !b->no_path);
  RC_ASSERT(same_primitive(b->primitive, mirrored(a->primitive)));
  // Bit-identical votes, except for a turn of exactly π, whose residual is computed from β − π
  // on one side and −β − π on the other (the same angle up to the rounding of 2π).
  if (a->primitive.kind == kernel::PrimitiveKind::turn_in_place && a->primitive.turn_rad == kPi) {
    RC_ASSERT(std::abs(a->vote - b->vote) <= 1e-12);
  } else {
    RC_ASSERT(a->vote == b->vote);
  }
  RC_ASSERT(a->backup == b->backup);
  RC_ASSERT(a->goal_inside_turning_circle == b->goal_inside_turning_circle);
}

RC_GTEST_PROP(PathSelectionLaw, GoalAheadTakesTheArcThroughTheGoal, ()) {
  const NavParams p = *params_gen();
  const kernel::Pose2 X_SR = pose_gen_value();
  const double d = *in(0.5, 30.0);
  const double b = *in(-0.25 * kPi, 0.25 * kPi);
  const double kappa_goal = 2.0 * std::sin(b) / d;
  RC_PRE(std::abs(kappa_goal) <= 1.0 / p.min_turn_radius_m);
  const auto c = select_path({.X_SR = X_SR, .goal_S = goal_at(X_SR, d, b), .params = p});
  RC_ASSERT(c->primitive.kind == kernel::PrimitiveKind::arc);
  RC_ASSERT(!c->backup);
  const double unit = 2.0 / p.min_turn_radius_m / (p.arc_count - 1);
  // The nearest arc in the table to κ_goal (up to rounding of the reprojection).
  RC_ASSERT(std::abs(c->primitive.curvature_per_m - kappa_goal) <= 0.5 * unit + 1e-9);
  // Not overshooting: the arc ends at its closest approach to the goal within one step (or at
  // the minimum length when that comes sooner).
  const Point2 goal = goal_at(X_SR, d, b);
  const auto distance_after = [&](double length_m) {
    const kernel::Pose2 Y =
        apply(X_SR, kernel::Primitive::arc(c->primitive.curvature_per_m, length_m));
    return std::hypot(goal.x_m - Y.x_m, goal.y_m - Y.y_m);
  };
  double closest = distance_after(0.0);
  for (int i = 1; i <= 400; ++i) closest = std::min(closest, distance_after(p.step_m * i / 400.0));
  if (c->primitive.length_m > kMinArcLengthM) {
    RC_ASSERT(distance_after(c->primitive.length_m) <= closest + 1e-9);
  }
}

RC_GTEST_PROP(PathSelectionLaw, GoalInsideTurningCirclePointTurnOrBackupAway, ()) {
  NavParams p = defaults();
  p.point_turns = *rc::gen::element(0, 12, 16, 31, 46);
  const kernel::Pose2 X_SR = pose_gen_value();
  // A goal inside the left or right turning circle: centre (0, ±r), radius < r.
  const double side = *rc::gen::element(-1.0, 1.0);
  const double rho = *in(0.05, 0.95);
  const double phi = *in(-kPi, kPi);
  const Point2 g_R{.x_m = rho * std::cos(phi), .y_m = side * (1.0 + rho * std::sin(phi))};
  const Point2 goal{
      .x_m = X_SR.x_m + g_R.x_m * std::cos(X_SR.heading_rad) - g_R.y_m * std::sin(X_SR.heading_rad),
      .y_m =
          X_SR.y_m + g_R.x_m * std::sin(X_SR.heading_rad) + g_R.y_m * std::cos(X_SR.heading_rad)};
  const auto c = select_path({.X_SR = X_SR, .goal_S = goal, .params = p});
  RC_ASSERT(c->goal_inside_turning_circle);
  if (p.point_turns == 0) {
    RC_ASSERT(c->backup);
    RC_ASSERT(c->primitive.curvature_per_m == -side);  // the tightest arc away from the goal
    RC_ASSERT(c->primitive.length_m == -p.backup_m);
    RC_ASSERT(c->vote == kBackupVoteHalving);
  } else {
    // The halved back-up loses to the point turn nearest the goal bearing.
    RC_ASSERT(!c->backup);
    RC_ASSERT(c->primitive.kind == kernel::PrimitiveKind::turn_in_place);
    const double bearing = std::atan2(g_R.y_m, g_R.x_m);
    const double half_gap = kPi / (p.point_turns + 1);
    RC_ASSERT(std::abs(std::remainder(bearing - c->primitive.turn_rad, 2.0 * kPi)) <=
              half_gap + 1e-9);
  }
}

// Drives from a random start to a random goal within 30 m with ideal kinematics; returns the
// number of steps, or -1 when the Limit Cycle Check fired, or -2 when the step bound ran out.
int closed_loop(const NavParams& p, kernel::Pose2 X, const Point2& goal, double tolerance_m,
                int max_steps) {
  LimitCycleCheck check(8, 0.5);  // the registry's defaults
  RC_ASSERT(check.record(std::hypot(goal.x_m - X.x_m, goal.y_m - X.y_m)) == LimitCycleCheck::Status::ok);
  for (int step = 0; step < max_steps; ++step) {
    if (goal_reached(X, goal, tolerance_m)) return step;
    const auto c = select_path({.X_SR = X, .goal_S = goal, .params = p});
    if (!c || c->no_path) return -3;
    X = apply(X, c->primitive);
    if (goal_reached(X, goal, tolerance_m)) return step + 1;  // reaching the goal ends the command
    if (check.record(std::hypot(goal.x_m - X.x_m, goal.y_m - X.y_m)) ==
        LimitCycleCheck::Status::no_progress) {
      return -1;
    }
  }
  return goal_reached(X, goal, tolerance_m) ? max_steps : -2;
}

RC_GTEST_PROP(PathSelectionLaw, ClosedLoopReachesEveryGoalWithoutNoProgress, ()) {
  NavParams p = defaults();
  p.arc_count = *rc::gen::inRange(15, 62);
  p.point_turns = *rc::gen::element(0, 12, 16, 23, 46);
  const kernel::Pose2 X_SR = pose_gen_value();
  const double d = *in(0.0, 30.0);
  const Point2 goal = goal_at(X_SR, d, *in(-kPi, kPi));
  // Goals abeam are reached along the arc through them: up to π/2 × the distance.
  const int max_steps = static_cast<int>(std::ceil(d / p.step_m)) + 12;
  const int steps = closed_loop(p, X_SR, goal, 0.5, max_steps);
  RC_TAG(steps >= 0 ? "reached" : "failed");
  RC_ASSERT(steps >= 0);
}

RC_GTEST_PROP(PathSelectionLaw, LimitCycleFiresWhenThePoseDoesNotMove, ()) {
  const int steps = *rc::gen::inRange(2, 101);
  const double min_progress = *in(0.001, 50.0);
  const double distance = *in(0.0, 100.0);
  LimitCycleCheck check(steps, min_progress);
  RC_ASSERT(check.record(distance) == LimitCycleCheck::Status::ok);
  for (int i = 1; i < steps; ++i) RC_ASSERT(check.record(distance) == LimitCycleCheck::Status::ok);
  RC_ASSERT(check.record(distance) == LimitCycleCheck::Status::no_progress);
  RC_ASSERT(check.record(distance) == LimitCycleCheck::Status::no_progress);
}

}  // namespace
}  // namespace mer::autonomy
