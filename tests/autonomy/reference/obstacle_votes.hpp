// FROZEN REFERENCE (bench/README "autonav_step_bench", autonomy/README "Speed"): GESTALT and the
// obstacle votes exactly as they were before the speed-up of issue 10 (gestalt.* from main at
// 1c2ce45, obstacle_votes.* and disc_filter.hpp from 10f2090, unchanged between the two), in
// namespace mer::autonomy::reference_v1. Not product code and never to be edited: it is the
// oracle of autonomy_gestalt_identity_test (the optimised code must give bit-identical maps and
// votes) and the "before" of the benchmark's before/after ratios. When GESTALT's behaviour changes
// on purpose, re-freeze it from the commit before the change.
// mer/autonomy/obstacle_votes.hpp — path selection's Obstacle votes (paper §5: "candidate motion
// paths are projected into this map, and a weighted evaluation of the constituent cells is
// assigned to each path"), read from the very goodness-map snapshot the kernel's predictive
// gate will check the proposal against, and the Extended Mission's "skip Terrain Assessment
// when the existing data already ensure that all paths are safe".
//
// The map is a configuration-space map (a cell says how safe the rover is with its centre
// there), so a path is evaluated on the cells its *centre* path touches, exactly as the kernel's
// gate does: a cell is touched when its centre is within map_path_radius_m + half a cell diagonal
// of the path (kernel::swept_path, kernel::distance_lower_bound). Per candidate (order of
// `candidate`, path_selection.hpp):
//
// - the step: the primitive the rover would drive now — an arc of nav.step_m, the point turn
//   (the rover's own cell), the back-up arc. A cell there below the kernel's goodness_threshold,
//   or unknown while the kernel's unknown_vetoes is set, blocks the candidate (vote 0), and so
//   does any verdict of kernel::check_goodness other than clear: a vote never prefers what the
//   kernel would veto. Otherwise a step cell contributes goodness / 255.
// - the look-ahead: arcs continue on the same curvature to nav.lookahead_m of path; a point turn
//   looks nav.lookahead_m straight along its new heading; back-ups have none (the K-turn is a
//   manoeuvre, re-imaged after). A look-ahead cell contributes goodness / 255 — so an arc that
//   runs into a rock two metres on is voted down now, as in the paper's Figure 3 — and an unknown
//   one (or leaving the map) nav.unknown_vote: the rover re-images before it gets there (at most
//   one step of Table 3's "max distance between image acquisitions"), so the unknown costs
//   preference, not safety. Why the step and only the step blocks on unknown: the paper's
//   invariant — the rover only drives where it could turn in place safely — is about where the
//   rover goes this step, and that is what the kernel checks.
// - the vote is the minimum over all of it (not a mean: one red cell must not hide behind a long
//   green path), then any vote below nav.obstacle_vote_min is 0 (blocked). All blocked ⇒
//   select_path says no_path (NO_PATH).
//
//   const auto vp = ObstacleVoteParams::from(params);                        // tl::expected
//   auto votes = obstacle_votes(snapshot, X_SR, nav, *vp);                  // one per candidate
//   for (int b : kernel_vetoed) votes->votes[b] = 0.0;
//   auto choice = select_path({X_SR, goal, nav}, votes->votes);
#pragma once

#include <cstdint>
#include <string>
#include <tl/expected.hpp>
#include <vector>

#include "mer/autonomy/path_selection.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/kernel/params.hpp"

namespace mer::autonomy::reference_v1 {

struct ObstacleVoteParams {
  double lookahead_m = 3.0;   // nav.lookahead_m
  double unknown_vote = 0.5;  // nav.unknown_vote
  double min_vote = 0.25;     // nav.obstacle_vote_min
  // The kernel's gate limits (map_path_radius_m, goodness_threshold, unknown_vetoes): the votes
  // read the map as the gate does.
  kernel::Limits limits = {};

  // Error: a kernel parameter out of range (the kernel's make_limits names it).
  [[nodiscard]] static tl::expected<ObstacleVoteParams, std::string> from(
      const platform::ParamSet& params);
};

// How one candidate was evaluated (for the report's Figure-3 drawing and the tests).
struct CandidateEvaluation {
  double vote = 0.0;  // in [0, 1]; 0 = blocked
  kernel::GateResult gate = kernel::GateResult::clear;  // the kernel's verdict on the step
  std::uint8_t step_min_goodness = 255;   // over the step's known cells
  std::uint8_t ahead_min_goodness = 255;  // over the look-ahead's known cells (beyond the step)
  int step_unknown = 0;                   // unknown cells under the step
  int ahead_unknown = 0;                  // unknown cells in the look-ahead
  bool ahead_leaves_map = false;
};

struct ObstacleVotes {
  std::vector<double> votes;                // one per candidate: select_path's obstacle_votes
  std::vector<CandidateEvaluation> detail;  // same order
};

// Errors: bad_params (NavParams invalid or ObstacleVoteParams not finite / outside [0, 1]),
// bad_query (pose not finite); a malformed map header blocks every candidate (the gate says
// bad_map) rather than failing.
[[nodiscard]] tl::expected<ObstacleVotes, PathError> obstacle_votes(
    const kernel::GoodnessMap& map, const kernel::Pose2& X_SR, const NavParams& nav,
    const ObstacleVoteParams& params);

// The Extended Mission's skip: true when the map already proves every candidate safe — every
// step known and at or above the kernel's goodness_threshold (the gate clear), and every arc's
// look-ahead known, inside the map and at or above the threshold. (Point turns need only their
// own cell: the next step's arcs are checked from the new heading.) The caller then skips
// imaging and assessment, and counts it (GestaltMap::note_skipped_assessment).
[[nodiscard]] bool proves_all_safe(const ObstacleVotes& votes, const NavParams& nav,
                                   const ObstacleVoteParams& params) noexcept;

}  // namespace mer::autonomy::reference_v1
