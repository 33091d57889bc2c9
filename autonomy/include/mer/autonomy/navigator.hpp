// navigator.hpp — NAV's brain: path selection (path_selection.hpp) behind the platform's
// Navigator interface, with the goal test, the limit-cycle check and, in the modes with terrain
// assessment, the autonav step of paper §5 (one class for every mode, blind and autonav).
//
// Blind modes (blind_goto, visodom_goto) vote on waypoint votes alone; every candidate the kernel
// vetoed for this step gets obstacle vote 0.
//
// Terrain-assessment modes (autonav, autonav_visodom; guarded and guarded_visodom for a directed
// arc), per step:
//   1. stereo (stereo.hpp) on each pair NAV hands over: XYZ in the rover frame through the pair's
//      camera models (Table 3's camera, downsampled to the image size, the fixed vehicle mask);
//   2. the points to the site frame with the acquisition pose (SAPP's x, y, heading; the IMU's
//      pitch and roll), and a GESTALT update with the pair's field-of-view sector on the ground
//      (the edge rule);
//   3. the kernel snapshot (GestaltMap::snapshot) with the driven-over rule below, obstacle votes
//      on it, merged with the waypoint votes, select_path. PlanResult::map is that very snapshot.
//   The arcs of a terrain-assessment step are min(nav.step_m, max_image_step_m) long (Table 3's
//   max distance between image acquisitions, which the kernel also enforces).
//
// The driven-over rule (why: with Opportunity's NAVCAMs and their 1.2 m minimum range, the cells
// around the rover are never in view, and the kernel's unknown_vetoes would veto every first
// step): a cell the rover's *centre* has occupied — where it stood when a step was planned, and
// the straight segments between those stops, by the gate's own touch test — is a configuration
// the rover has been in, so an *unknown* such cell reads as known with goodness exactly the
// kernel's goodness_threshold (traversable, no better). Known cells are never changed (a rock
// seen since still counts), and only stops within the map radius are kept.
//
// Skipping (the Extended Mission change): after choosing a step, the votes are re-evaluated on
// the same map from the pose that step ends at; when proves_all_safe says every candidate is
// safe there, PlanResult::assess_next is false and MOBM does not image for the next step, which
// then plans on the existing map (moved to the new pose) and counts a skipped assessment.
//
// configure() re-reads the nav.* limits and min_turn_radius_m; a change of nav.limit_cycle_*
// restarts the limit-cycle window; a change of any stereo or GESTALT parameter rebuilds that part
// (the map is kept when its geometry is unchanged).
//
//   mer::autonomy::WaypointNavigator nav(params);
//   auto fsw = mer::platform::FlightSoftware::create(config, nav, camera);   // flight_software.hpp
//   ... nav.stats() after the sol: pairs, points, skips, NO_PATH steps, stage times.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "mer/autonomy/gestalt.hpp"
#include "mer/autonomy/obstacle_votes.hpp"
#include "mer/autonomy/path_selection.hpp"
#include "mer/platform/navigator.hpp"
#include "mer/platform/registry.hpp"

namespace mer::autonomy {

// What the terrain-assessment steps did in one sol (the report's `nav` block and the stage
// times of its `timing` block). Counts are deterministic; the *_wall_s are not.
struct NavStats {
  std::uint64_t pairs_processed = 0;   // stereo pairs run through the pipeline
  std::uint64_t points = 0;            // valid XYZ points of those pairs
  std::uint64_t stereo_failures = 0;   // pairs the pipeline refused (camera model, image)
  std::uint64_t assessments = 0;       // GESTALT updates
  std::uint64_t skipped_assessments = 0;
  std::uint64_t terrain_steps = 0;     // steps planned on a goodness map
  std::uint64_t no_path_steps = 0;     // terrain-assessment plans that ended in NO_PATH
  std::uint64_t guarded_checks = 0;    // directed arcs imaged and assessed (guarded modes)
  std::uint64_t limit_cycle_turns = 0; // turns in place the limit-cycle check forced (paper §5)
  double stereo_wall_s = 0.0;
  double gestalt_wall_s = 0.0;
  double path_selection_wall_s = 0.0;  // snapshot, obstacle votes, select_path, the skip test
};

// The last terrain-assessment plan, for the report's Figure-3 drawing: every candidate's
// primitive and merged vote, the chosen one.
struct StepDrawing {
  kernel::Pose2 pose;
  std::vector<kernel::Primitive> candidates;
  std::vector<double> votes;  // merged (obstacle × waypoint share), same order; 0 = blocked
  int chosen = -1;
};

class WaypointNavigator final : public platform::Navigator {
 public:
  explicit WaypointNavigator(const platform::ParamSet& params);
  ~WaypointNavigator() override;
  WaypointNavigator(const WaypointNavigator&) = delete;
  WaypointNavigator& operator=(const WaypointNavigator&) = delete;

  void configure(const platform::ParamSet& params) override;
  void begin(const kernel::GoToWaypointCmd& goal) override;
  [[nodiscard]] platform::PlanResult plan(const platform::PlanRequest& request,
                                          std::span<const platform::StereoPairView> images,
                                          std::span<const int> blocked) override;
  [[nodiscard]] kernel::GoodnessMap map() const override { return snapshot_; }

  [[nodiscard]] const NavStats& stats() const noexcept { return stats_; }
  // The GESTALT map (absent until the first terrain assessment, or when its parameters are
  // inconsistent: then every terrain-assessment plan is NO_PATH).
  [[nodiscard]] const GestaltMap* gestalt() const noexcept { return gestalt_ ? &*gestalt_ : nullptr; }
  [[nodiscard]] const StepDrawing& last_drawing() const noexcept { return drawing_; }

  struct Perception;  // stereo pipelines per camera (navigator.cpp)

 private:
  [[nodiscard]] platform::PlanResult plan_terrain(const platform::PlanRequest& request,
                                                  std::span<const platform::StereoPairView> images,
                                                  std::span<const int> blocked);
  // Stereo + GESTALT on the step's pairs; false when nothing could be assessed.
  bool assess(std::span<const platform::StereoPairView> images);
  void note_stop(const kernel::Pose2& pose);
  // The next limit-cycle turn of this command, or nullopt when they are used up.
  [[nodiscard]] std::optional<kernel::Primitive> limit_cycle_turn();
  [[nodiscard]] kernel::GoodnessMap driven_over(kernel::GoodnessMap map) const;

  platform::ParamSet params_set_;
  NavParams params_;
  NavParams terrain_params_;  // arcs of min(nav.step_m, max_image_step_m)
  LimitCycleCheck limit_;
  std::optional<ObstacleVoteParams> vote_params_;
  std::optional<GestaltParams> gestalt_params_;
  std::optional<GestaltMap> gestalt_;
  std::unique_ptr<Perception> perception_;
  std::vector<math::Vec2> stops_S_;  // where the rover centre stood at each planned step
  double last_heading_rad_ = 0.0;    // the heading at the latest stop
  int limit_turns_done_ = 0;         // limit-cycle turns of the current command
  kernel::GoodnessMap snapshot_;
  NavStats stats_;
  StepDrawing drawing_;
};

}  // namespace mer::autonomy
