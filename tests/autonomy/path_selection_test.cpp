// Path selection (paper §5): the candidate table, the waypoint votes in the paper's situations,
// obstacle-vote merging, errors, the Limit Cycle Check and goal_reached.
#include "mer/autonomy/path_selection.hpp"
#include "mer/platform/math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace mer::autonomy {
namespace {


NavParams defaults() {
  return NavParams::from(platform::ParamSet::for_profile(platform::Profile::spirit));
}

PathChoice choose(double gx, double gy, const NavParams& p = defaults(),
                  std::span<const double> obstacle = {}) {
  const PathQuery q{.X_SR = {}, .goal_S = {.x_m = gx, .y_m = gy}, .params = p};
  auto c = select_path(q, obstacle);
  EXPECT_TRUE(c.has_value());
  return c.value_or(PathChoice{});
}

int straight_index(const NavParams& p) { return (p.arc_count - 1) / 2; }

TEST(NavParams, FromRegistryDefaults) {
  const NavParams p = defaults();
  EXPECT_EQ(p.arc_count, 25);
  EXPECT_EQ(p.point_turns, 16);
  EXPECT_DOUBLE_EQ(p.step_m, 1.0);
  EXPECT_DOUBLE_EQ(p.backup_m, 1.0);
  EXPECT_DOUBLE_EQ(p.arc_vote_sigma, 3.2);
  EXPECT_DOUBLE_EQ(p.point_turn_sigma_deg, 97.0);
  EXPECT_DOUBLE_EQ(p.min_turn_radius_m, 1.0);
}

TEST(Candidates, ArcsSpanTheFanEvenlyAndSymmetrically) {
  const NavParams p = defaults();
  ASSERT_EQ(candidate_count(p), 25 + 16 + 2);
  for (int i = 0; i < p.arc_count; ++i) {
    const Candidate c = candidate(p, i);
    EXPECT_EQ(c.kind, CandidateKind::arc);
    EXPECT_NEAR(c.primitive.curvature_per_m, -1.0 + i / 12.0, 1e-15);
    EXPECT_DOUBLE_EQ(c.primitive.length_m, 1.0);
    EXPECT_EQ(c.primitive.curvature_per_m,
              -candidate(p, p.arc_count - 1 - i).primitive.curvature_per_m);
  }
  EXPECT_EQ(candidate(p, 0).primitive.curvature_per_m, -1.0);
  EXPECT_EQ(candidate(p, 12).primitive.curvature_per_m, 0.0);
  EXPECT_EQ(candidate(p, 24).primitive.curvature_per_m, 1.0);
}

TEST(Candidates, PointTurnsAreEvenlySpacedExcludingZero) {
  const NavParams p = defaults();  // 16 turns: multiples of 360/17 degrees
  std::vector<double> turns_deg;
  for (int j = 0; j < p.point_turns; ++j) {
    const Candidate c = candidate(p, p.arc_count + j);
    ASSERT_EQ(c.kind, CandidateKind::point_turn);
    turns_deg.push_back(math::rad_to_deg(c.primitive.turn_rad));
  }
  const double delta = 360.0 / 17.0;
  EXPECT_NEAR(turns_deg.front(), -8 * delta, 1e-9);
  EXPECT_NEAR(turns_deg.back(), 8 * delta, 1e-9);
  for (std::size_t j = 1; j < turns_deg.size(); ++j) {
    const double gap = turns_deg[j] - turns_deg[j - 1];
    EXPECT_NEAR(gap, j == 8 ? 2 * delta : delta, 1e-9) << j;  // the gap straddles 0
    EXPECT_NE(turns_deg[j], 0.0);
  }
  NavParams odd = p;
  odd.point_turns = 15;  // 22.5° apart: the last is exactly +180°
  EXPECT_EQ(candidate(odd, odd.arc_count + 14).primitive.turn_rad, math::kPi);
  EXPECT_NEAR(math::rad_to_deg(candidate(odd, odd.arc_count).primitive.turn_rad), -157.5, 1e-9);
}

TEST(Candidates, BackupsAreTheTightestArcsBackwards) {
  const NavParams p = defaults();
  const Candidate right = candidate(p, 41);
  const Candidate left = candidate(p, 42);
  EXPECT_EQ(right.kind, CandidateKind::backup);
  EXPECT_EQ(right.primitive.curvature_per_m, -1.0);
  EXPECT_EQ(right.primitive.length_m, -1.0);
  EXPECT_EQ(left.primitive.curvature_per_m, 1.0);
  EXPECT_EQ(left.primitive.length_m, -1.0);
}

TEST(SelectPath, GoalStraightAheadDrivesStraightOneStep) {
  const PathChoice c = choose(10.0, 0.0);
  EXPECT_FALSE(c.no_path);
  EXPECT_EQ(c.candidate, straight_index(defaults()));
  EXPECT_EQ(c.primitive.kind, kernel::PrimitiveKind::arc);
  EXPECT_EQ(c.primitive.curvature_per_m, 0.0);
  EXPECT_DOUBLE_EQ(c.primitive.length_m, 1.0);
  EXPECT_DOUBLE_EQ(c.vote, 1.0);
  EXPECT_FALSE(c.backup);
  // Point turns get only the minimum share for a goal dead ahead (times their Gaussian);
  // neighbouring arcs get the Gaussian: one arc over is 1 curvature unit, exp(-1/(2·3.2²)).
  const double smallest_turn_deg = 360.0 / 17.0;
  EXPECT_NEAR(c.waypoint_votes[32], 1e-3 * std::exp(-0.5 * std::pow(smallest_turn_deg / 97.0, 2)),
              1e-15);
  for (int j = 25; j < 41; ++j) EXPECT_LE(c.waypoint_votes[static_cast<std::size_t>(j)], 1e-3);
  EXPECT_NEAR(c.waypoint_votes[13], std::exp(-0.5 / (3.2 * 3.2)), 1e-12);
  EXPECT_NEAR(c.waypoint_votes[24], std::exp(-0.5 * 144.0 / (3.2 * 3.2)), 1e-15);
}

TEST(SelectPath, GoalCloseAheadIsNotOvershot) {
  const PathChoice c = choose(0.6, 0.0);
  EXPECT_EQ(c.primitive.curvature_per_m, 0.0);
  EXPECT_NEAR(c.primitive.length_m, 0.6, 1e-12);
}

TEST(SelectPath, GoalAheadLeftTakesTheArcThroughTheGoal) {
  const double gx = 5.0, gy = 2.0;
  const double kappa_goal = 2.0 * gy / (gx * gx + gy * gy);  // 0.138 m⁻¹
  const PathChoice c = choose(gx, gy);
  ASSERT_EQ(c.primitive.kind, kernel::PrimitiveKind::arc);
  EXPECT_GT(c.primitive.curvature_per_m, 0.0);
  EXPECT_LE(std::abs(c.primitive.curvature_per_m - kappa_goal), 0.5 / 12.0 + 1e-12);
  EXPECT_NEAR(c.primitive.curvature_per_m, 2.0 / 12.0, 1e-12);  // the nearest arc in the table
  EXPECT_DOUBLE_EQ(c.primitive.length_m, 1.0);
  EXPECT_GT(c.vote, 0.8);
}

TEST(SelectPath, GoalBehindTurnsInPlaceTowardIt) {
  const PathChoice c = choose(-10.0, 0.5);  // bearing 177.1°
  ASSERT_EQ(c.primitive.kind, kernel::PrimitiveKind::turn_in_place);
  EXPECT_NEAR(math::rad_to_deg(c.primitive.turn_rad), 8 * 360.0 / 17.0, 1e-9);  // 169.4°, the nearest turn
  EXPECT_FALSE(c.backup);
  const PathChoice right = choose(-10.0, -0.5);
  EXPECT_EQ(right.primitive.turn_rad, -c.primitive.turn_rad);
}

TEST(SelectPath, GoalBehindWithoutPointTurnsTurnsAroundOnTheTightestArc) {
  NavParams p = defaults();
  p.point_turns = 0;
  const PathChoice c = choose(-10.0, 0.5, p);
  ASSERT_EQ(c.primitive.kind, kernel::PrimitiveKind::arc);
  EXPECT_EQ(c.primitive.curvature_per_m, 1.0);
  EXPECT_DOUBLE_EQ(c.primitive.length_m, 1.0);
  EXPECT_FALSE(c.backup);
}

TEST(SelectPath, ArcsAndPointTurnsSplitAtTheRoversBeam) {
  // 80° off: the arc wins; 100° off: the point turn wins (cos²(β/2) vs sin²(β/2)).
  const double d = 10.0;
  const PathChoice ahead = choose(d * std::cos(math::deg_to_rad(80.0)), d * std::sin(math::deg_to_rad(80.0)));
  EXPECT_EQ(ahead.primitive.kind, kernel::PrimitiveKind::arc);
  const PathChoice behind = choose(d * std::cos(math::deg_to_rad(100.0)), d * std::sin(math::deg_to_rad(100.0)));
  EXPECT_EQ(behind.primitive.kind, kernel::PrimitiveKind::turn_in_place);
  EXPECT_NEAR(math::rad_to_deg(behind.primitive.turn_rad), 5 * 360.0 / 17.0, 1e-9);  // 105.9°
}

TEST(SelectPath, GoalInsideTurningCirclePrefersPointTurnOverHalvedBackup) {
  const PathChoice c = choose(0.0, 0.8);  // beside the rover, inside the 1 m left circle
  EXPECT_TRUE(c.goal_inside_turning_circle);
  ASSERT_EQ(c.primitive.kind, kernel::PrimitiveKind::turn_in_place);
  EXPECT_NEAR(math::rad_to_deg(c.primitive.turn_rad), 4 * 360.0 / 17.0, 1e-9);  // 84.7°
  EXPECT_FALSE(c.backup);
  EXPECT_GT(c.vote, 0.99);
  EXPECT_DOUBLE_EQ(c.waypoint_votes[41], 0.5);  // the back-up away from the goal, halved
  EXPECT_DOUBLE_EQ(c.waypoint_votes[42], 0.0);  // the back-up toward it
  for (int i = 0; i < 25; ++i) EXPECT_LE(c.waypoint_votes[static_cast<std::size_t>(i)], 1e-3);
}

TEST(SelectPath, GoalInsideTurningCircleWithoutPointTurnsBacksUpAwayFromIt) {
  NavParams p = defaults();
  p.point_turns = 0;
  const PathChoice left = choose(0.0, 0.8, p);
  EXPECT_TRUE(left.backup);
  EXPECT_EQ(left.candidate, 25);
  EXPECT_EQ(left.primitive.curvature_per_m, -1.0);  // tightest arc, curving away from the goal
  EXPECT_EQ(left.primitive.length_m, -1.0);         // backwards, nav.backup_m
  EXPECT_DOUBLE_EQ(left.vote, 0.5);
  const PathChoice right = choose(0.3, -1.2, p);
  EXPECT_TRUE(right.backup);
  EXPECT_EQ(right.primitive.curvature_per_m, 1.0);
  EXPECT_EQ(right.primitive.length_m, -1.0);
  // The K-turn swings the nose toward the goal and leaves it outside the turning circle.
  kernel::Pose2 after{.x_m = -std::sin(1.0), .y_m = -(1.0 - std::cos(1.0)), .heading_rad = 1.0};
  const PathQuery q{.X_SR = after, .goal_S = {.x_m = 0.0, .y_m = 0.8}, .params = p};
  const auto next = select_path(q);
  ASSERT_TRUE(next.has_value());
  EXPECT_FALSE(next->goal_inside_turning_circle);
  EXPECT_EQ(next->primitive.kind, kernel::PrimitiveKind::arc);
  EXPECT_GT(next->primitive.length_m, 0.0);
}

TEST(SelectPath, BlockedCandidatesAreNeverChosen) {
  const NavParams p = defaults();
  std::vector<double> obstacle(static_cast<std::size_t>(candidate_count(p)), 1.0);
  obstacle[12] = 0.0;  // straight ahead blocked
  const PathChoice c = choose(10.0, 0.0, p, obstacle);
  EXPECT_NE(c.candidate, 12);
  EXPECT_NEAR(std::abs(c.primitive.curvature_per_m), 1.0 / 12.0, 1e-12);
  EXPECT_EQ(c.candidate, 11);  // the tie between the two neighbours goes to the lower index
  obstacle[11] = 0.5;          // half clear: the product halves it, the left neighbour wins
  const PathChoice d = choose(10.0, 0.0, p, obstacle);
  EXPECT_EQ(d.candidate, 13);
  EXPECT_NEAR(d.vote, std::exp(-0.5 / (3.2 * 3.2)), 1e-12);
}

TEST(SelectPath, EveryArcBlockedTurnsInPlaceInstead) {
  const NavParams p = defaults();
  std::vector<double> obstacle(static_cast<std::size_t>(candidate_count(p)), 1.0);
  for (int i = 0; i < p.arc_count; ++i) obstacle[static_cast<std::size_t>(i)] = 0.0;
  const PathChoice c = choose(10.0, 1.0, p, obstacle);  // goal ahead, a little left
  ASSERT_EQ(c.primitive.kind, kernel::PrimitiveKind::turn_in_place);
  EXPECT_NEAR(math::rad_to_deg(c.primitive.turn_rad), 360.0 / 17.0, 1e-9);  // the smallest turn toward it
  EXPECT_LT(c.vote, 0.01);  // sin²(β/2) for β = 5.7°: a last resort
}

TEST(SelectPath, GoalDeadBehindWithoutPointTurnsStillDrives) {
  NavParams p = defaults();
  p.point_turns = 0;
  const PathChoice c = choose(-8.0, 0.0, p);
  EXPECT_FALSE(c.no_path);
  EXPECT_EQ(c.primitive.kind, kernel::PrimitiveKind::arc);
  EXPECT_EQ(std::abs(c.primitive.curvature_per_m), 1.0);
}

TEST(SelectPath, AllBlockedIsNoPath) {
  const NavParams p = defaults();
  const std::vector<double> obstacle(static_cast<std::size_t>(candidate_count(p)), 0.0);
  const PathChoice c = choose(10.0, 3.0, p, obstacle);
  EXPECT_TRUE(c.no_path);
  EXPECT_EQ(c.candidate, -1);
  EXPECT_EQ(c.vote, 0.0);
  EXPECT_EQ(c.waypoint_votes.size(), obstacle.size());  // the waypoint votes still say why
}

TEST(SelectPath, OnlyZeroVoteCandidatesClearIsNoPath) {
  NavParams p = defaults();
  std::vector<double> obstacle(static_cast<std::size_t>(candidate_count(p)), 0.0);
  obstacle[42] = 1.0;  // only the back-up toward the goal is clear: it has no waypoint vote
  EXPECT_TRUE(choose(0.0, 0.8, p, obstacle).no_path);
}

TEST(SelectPath, RejectsBadInputsAsValues) {
  const NavParams p = defaults();
  const PathQuery q{.X_SR = {}, .goal_S = {.x_m = 3.0, .y_m = 0.0}, .params = p};
  const std::vector<double> short_votes(5, 1.0);
  EXPECT_EQ(select_path(q, short_votes).error(), PathError::obstacle_vote_count);
  std::vector<double> votes(static_cast<std::size_t>(candidate_count(p)), 1.0);
  votes[3] = std::nan("");
  EXPECT_EQ(select_path(q, votes).error(), PathError::obstacle_vote_range);
  votes[3] = 1.5;
  EXPECT_EQ(select_path(q, votes).error(), PathError::obstacle_vote_range);
  PathQuery bad = q;
  bad.params.arc_count = 2;
  EXPECT_EQ(select_path(bad).error(), PathError::bad_params);
  bad = q;
  bad.params.point_turns = 47;
  EXPECT_EQ(select_path(bad).error(), PathError::bad_params);
  bad = q;
  bad.goal_S.x_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(select_path(bad).error(), PathError::bad_query);
  EXPECT_EQ(name(PathError::obstacle_vote_range), "obstacle_vote_range");
}

TEST(SelectPath, ReprojectsTheGoalIntoTheRoverFrame) {
  // Rover at (5, 5) facing +y (west of north... heading 90°): a goal at (5, 15) is dead ahead.
  const kernel::Pose2 X_SR{.x_m = 5.0, .y_m = 5.0, .heading_rad = math::kHalfPi};
  const Point2 g = goal_in_rover_frame(X_SR, {.x_m = 5.0, .y_m = 15.0});
  EXPECT_NEAR(g.x_m, 10.0, 1e-12);
  EXPECT_NEAR(g.y_m, 0.0, 1e-12);
  const Point2 right = goal_in_rover_frame(X_SR, {.x_m = 7.0, .y_m = 5.0});
  EXPECT_NEAR(right.x_m, 0.0, 1e-12);
  EXPECT_NEAR(right.y_m, -2.0, 1e-12);
  const PathQuery q{.X_SR = X_SR, .goal_S = {.x_m = 5.0, .y_m = 15.0}, .params = defaults()};
  EXPECT_EQ(select_path(q)->candidate, 12);
}

TEST(GoalReached, WithinTolerance) {
  const kernel::Pose2 X_SR{.x_m = 1.0, .y_m = 1.0, .heading_rad = 2.0};
  EXPECT_TRUE(goal_reached(X_SR, {.x_m = 1.3, .y_m = 1.4}, 0.5));
  EXPECT_FALSE(goal_reached(X_SR, {.x_m = 1.3, .y_m = 1.41}, 0.5));
}

TEST(LimitCycleCheck, FiresWhenTheRoverDoesNotMove) {
  LimitCycleCheck check(8, 0.5);
  EXPECT_EQ(check.record(10.0), LimitCycleCheck::Status::ok);  // the start
  for (int step = 1; step < 8; ++step) {
    EXPECT_EQ(check.record(10.0), LimitCycleCheck::Status::ok) << step;
  }
  EXPECT_EQ(check.record(10.0), LimitCycleCheck::Status::no_progress);  // the 8th step
  EXPECT_EQ(check.progress_m(), 0.0);
}

TEST(LimitCycleCheck, SteadyProgressNeverFiresSlowProgressDoes) {
  LimitCycleCheck steady(8, 0.5);
  for (int step = 0; step <= 40; ++step) {
    EXPECT_EQ(steady.record(50.0 - 1.0 * step), LimitCycleCheck::Status::ok) << step;
  }
  EXPECT_DOUBLE_EQ(steady.progress_m(), 8.0);
  LimitCycleCheck slow(8, 0.5);
  LimitCycleCheck::Status last = LimitCycleCheck::Status::ok;
  for (int step = 0; step <= 8; ++step) last = slow.record(50.0 - 0.06 * step);
  EXPECT_EQ(last, LimitCycleCheck::Status::no_progress);  // 0.48 m in 8 steps
  EXPECT_NEAR(slow.progress_m(), 0.48, 1e-12);
  // A detour that comes back to where it started is no progress: the window compares its ends.
  LimitCycleCheck detour(4, 0.5);
  const double d[] = {5.0, 6.0, 7.0, 6.0, 5.0, 4.8};
  std::vector<LimitCycleCheck::Status> s;
  for (const double v : d) s.push_back(detour.record(v));
  EXPECT_EQ(s[3], LimitCycleCheck::Status::ok);           // only 3 steps so far
  EXPECT_EQ(s[4], LimitCycleCheck::Status::no_progress);  // 5.0 → 5.0 over 4 steps
  EXPECT_EQ(s[5], LimitCycleCheck::Status::ok);           // 6.0 → 4.8: 1.2 m
}

TEST(LimitCycleCheck, FromRegistryAndReset) {
  LimitCycleCheck check =
      LimitCycleCheck::from(platform::ParamSet::for_profile(platform::Profile::opportunity));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(check.record(3.0), LimitCycleCheck::Status::ok);
  check.reset();
  EXPECT_EQ(check.recorded(), 0);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(check.record(3.0), LimitCycleCheck::Status::ok);
  EXPECT_EQ(check.record(3.0), LimitCycleCheck::Status::no_progress);
}

}  // namespace
}  // namespace mer::autonomy
