// mer/autonomy/path_selection.hpp — NAV's path selection (paper §5 "Path Selection"): candidate
// arcs, point turns and K-turn back-ups, each given a Waypoint vote for how directly it leads
// toward the goal, merged with GESTALT's Obstacle votes; the best candidate is proposed to the
// kernel as a drive primitive. Also the Limit Cycle Check and the goal-reached test.
//
// Untrusted, like all of autonomy/: what it returns is only a proposal the kernel admits or vetoes.
// Deterministic and pure: the same query gives bit-identical votes and the same choice.
//
//   const NavParams nav = NavParams::from(platform::ParamSet::for_profile(Profile::spirit));
//   auto choice = select_path({.X_SR = pose, .goal_S = {.x_m = 10.0, .y_m = 2.0}, .params = nav});
//   if (choice && !choice->no_path) propose(choice->primitive);
//
// The vote arithmetic, with β the goal bearing in the rover frame and d the goal distance:
//
// - Arcs (forward, length nav.step_m): a Gaussian of the distance, in *curvature units*, between
//   the arc's curvature and the preferred curvature κ*. A curvature unit is one step of the
//   candidate arc table, 2·κmax/(nav.arc_count − 1) (1/12 m⁻¹ with the defaults, so σ = 3.2 units
//   = 0.267 m⁻¹: the vote falls to e^-½ 3.2 arcs either side of the best one, and to 9e-4 at
//   the straight arc when the goal needs the tightest turn). Consequence: σ is counted in arcs, so
//   changing nav.arc_count changes the spread in m⁻¹ but not how many neighbouring arcs share
//   the vote. κ* is the curvature of the arc tangent to the heading through the goal,
//   κ_goal = 2·sin β/d (clamped to ±κmax), for goals within 45° of the heading; from 45° to 90°
//   it blends linearly to the tightest turn toward the goal, and is that turn beyond 90°. Why:
//   the arc through a goal abeam is a half circle that makes almost no progress for its first
//   steps (and a coarse arc table rounds it to a looser arc that makes none), and the loop
//   "through" a goal behind is never the direct way; turning tightly brings the goal within 45°
//   of the heading in about one 1 m step.
// - Point turns: a Gaussian of the heading error left after the turn, |wrap(β − θ)| in degrees,
//   σ = nav.point_turn_sigma_deg.
// - How the two compete: forward arcs and point turns share the preference by how much of the
//   goal direction lies ahead: arcs are scaled by cos²(β/2) = (1 + cos β)/2, point turns by
//   sin²(β/2) (the share of heading error a turn can remove). So arcs win while the goal is in
//   the front half-plane and a point turn once it is behind. Neither share falls below
//   kMinFamilyShare (1e-3), so when obstacles block one family the other still offers a way
//   (a point turn when every arc ahead is blocked; an arc when the goal is dead behind and
//   point turns are disabled or blocked).
// - Goals inside the tightest turning circle (no forward arc with |κ| ≤ κmax reaches them,
//   i.e. 2|sin β|/d > κmax): forward arcs get only the minimum share, point turns the full
//   scale, and the preferred arc path is the K-turn back-up: the tightest arc away from the
//   goal, length −nav.backup_m, whose vote (the highest arc evaluation, 1) is halved (Feb 2005)
//   to 0.5 — so a point turn (vote ≥ 0.99 with the default 16 turns) is preferred, and with
//   nav.point_turns = 0 the back-up is chosen. Back-ups have no vote for any other goal.
// - Merge: vote = waypoint × obstacle (a half-clear path halves the preference; min would let a
//   marginal path tie a clear one). A candidate is eligible only when its merged vote is > 0, so
//   an obstacle vote of 0 (blocked) is never chosen; none eligible ⇒ no_path. Ties go to the
//   lower candidate index.
// - The chosen arc is shortened to the arc length to its point of closest approach to the goal,
//   at most nav.step_m and at least kMinArcLengthM, so the rover does not overshoot by a step.
//
// Candidate order (obstacle votes use it): nav.arc_count arcs by increasing curvature (rightmost
// first), nav.point_turns point turns by increasing angle, then the two back-ups (curving right
// when driven forward, then left). See `candidate`.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <tl/expected.hpp>
#include <vector>

#include "mer/kernel/types.hpp"
#include "mer/platform/registry.hpp"

namespace mer::autonomy {

// A point in the site frame S.
struct Point2 {
  double x_m = 0.0;
  double y_m = 0.0;
};

// The nav.* parameters path selection reads, plus the kernel's minimum turn radius.
struct NavParams {
  int arc_count = 25;                  // nav.arc_count, 3..61
  int point_turns = 16;                // nav.point_turns, 0..46
  double step_m = 1.0;                 // nav.step_m
  double backup_m = 1.0;               // nav.backup_m
  double arc_vote_sigma = 3.2;         // nav.arc_vote_sigma, curvature units (see above)
  double point_turn_sigma_deg = 97.0;  // nav.point_turn_sigma_deg
  double min_turn_radius_m = 1.0;      // kernel min_turn_radius_m

  static NavParams from(const platform::ParamSet& params);
};

inline constexpr int kMaxArcs = 61;
inline constexpr int kMaxPointTurns = 46;
inline constexpr int kBackupCount = 2;
inline constexpr int kMaxCandidates = kMaxArcs + kMaxPointTurns + kBackupCount;
inline constexpr double kMinArcLengthM = 0.05;  // floor of a goal-shortened forward arc
inline constexpr double kBackupVoteHalving = 0.5;
inline constexpr double kMinFamilyShare = 1e-3;  // floor of the arc and point-turn shares

enum class CandidateKind : std::uint8_t { arc, point_turn, backup };

// One candidate path as GESTALT should evaluate it: the full-length primitive (arcs nav.step_m,
// back-ups −nav.backup_m). select_path may shorten the chosen forward arc.
struct Candidate {
  CandidateKind kind = CandidateKind::arc;
  kernel::Primitive primitive;
};

struct PathQuery {
  kernel::Pose2 X_SR;  // the rover's pose in the site frame
  Point2 goal_S;       // the goal in the site frame
  NavParams params;
};

struct PathChoice {
  kernel::Primitive primitive;  // what to propose to the kernel (unset when no_path)
  int candidate = -1;           // index in candidate order; -1 when no_path
  double vote = 0.0;            // merged vote of the chosen candidate
  bool backup = false;          // the chosen candidate is a K-turn back-up
  bool no_path = false;         // every candidate is blocked (or has no vote)
  bool goal_inside_turning_circle = false;
  std::vector<double> waypoint_votes;  // one per candidate, in candidate order
};

enum class PathError : std::uint8_t {
  bad_params,           // a NavParams field outside its registry range (or not finite)
  obstacle_vote_count,  // obstacle_votes is neither empty nor one per candidate
  obstacle_vote_range,  // an obstacle vote is NaN or outside [0, 1]
  bad_query,            // pose or goal not finite
};
std::string_view name(PathError e) noexcept;

// nav.arc_count + nav.point_turns + 2. Precondition: params valid (see select_path).
int candidate_count(const NavParams& params) noexcept;
// Candidate i (0 <= i < candidate_count). Arc curvatures are exactly mirror-symmetric:
// candidate(arc_count − 1 − i) is candidate(i) mirrored; likewise the point turns (except an
// exact 180° turn, its own mirror) and the two back-ups.
Candidate candidate(const NavParams& params, int index) noexcept;

// Selects a path. obstacle_votes: empty (blind mode: all clear) or one per candidate in
// candidate order, each in [0 = blocked, 1 = clear]. Callers test goal_reached first: a goal at
// the rover's own position gives a straight minimum-length arc.
tl::expected<PathChoice, PathError> select_path(const PathQuery& query,
                                                std::span<const double> obstacle_votes = {});

// The goal in the rover frame R (x forward, y left).
Point2 goal_in_rover_frame(const kernel::Pose2& X_SR, const Point2& goal_S) noexcept;

// Distance from the rover's turn-in-place point to the goal is at most tolerance_m.
bool goal_reached(const kernel::Pose2& X_SR, const Point2& goal_S, double tolerance_m) noexcept;

// The Limit Cycle Check (paper §5): record the distance to the goal before the first step and
// after every step; once `steps` steps have been recorded, fewer than min_progress_m of progress
// over the last `steps` steps is NO_PROGRESS (the caller sends kernel::Report::no_progress).
// Test goal_reached first: the last steps onto a goal closer than min_progress_m are no progress.
//
//   LimitCycleCheck check(nav.limit_cycle_steps, nav.limit_cycle_min_progress_m);
//   check.record(distance_m);                    // at the start
//   if (check.record(distance_m) == LimitCycleCheck::Status::no_progress) report(...);
class LimitCycleCheck {
 public:
  enum class Status : std::uint8_t { ok, no_progress };
  static constexpr int kMaxSteps = 100;  // nav.limit_cycle_steps' upper bound

  // steps is clamped to [1, kMaxSteps].
  LimitCycleCheck(int steps, double min_progress_m) noexcept;
  static LimitCycleCheck from(const platform::ParamSet& params);

  Status record(double distance_to_goal_m) noexcept;
  void reset() noexcept { count_ = 0; }
  [[nodiscard]] int steps() const noexcept { return steps_; }
  [[nodiscard]] double min_progress_m() const noexcept { return min_progress_m_; }
  // Progress over the last `steps` steps; 0 until that many have been recorded.
  double progress_m() const noexcept;
  int recorded() const noexcept { return count_; }

 private:
  std::array<double, kMaxSteps + 1> ring_{};
  int steps_ = 1;
  double min_progress_m_ = 0.0;
  int count_ = 0;  // records since reset, saturating at steps_ + 1
  int next_ = 0;   // ring_ slot of the next record
};

}  // namespace mer::autonomy
