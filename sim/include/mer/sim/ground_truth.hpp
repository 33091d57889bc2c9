// ground_truth.hpp — the simulator's safety oracle: was the drive safe? FCL 0.7 discrete checks of
// the rover's true poses against the terrain and the rocks, plus keep-out and tilt bookkeeping.
// What it records is report.json's `safety` block (SPEC.md "Outputs"). Ground truth only: the
// flight software never sees it.
//
// Definitions (what `safety` means):
//   hazard contact   the body box or the panel box of RoverModel, each inflated by the margin m
//                    (half extents + m), intersects the terrain or a rock; or a wheel (a cylinder of
//                    the model's radius + m and width + 2m, axle along R's y turned by the corner's
//                    steering angle) intersects a rock whose exposed height > step_limit_m (wheels
//                    touching the ground or small rocks is driving, not a hazard). Counted as
//                    episodes: one per rising edge of the contact state of each (part, obstacle
//                    kind) pair — parts "body", "panel", "wheel_lf" ... "wheel_rr" (kernel::Motor
//                    order), kinds "terrain", "rock". Each rising edge appends a HazardEvent: t is
//                    the checked pose's (interpolated) time, x/y the rock's centre for a rock, the
//                    part's centre for the terrain.
//   min_clearance_m  the smallest fcl::distance seen between the non-inflated body or panel box
//                    and the terrain or a rock, 0 when they touch or overlap. Only distances
//                    below 0.4 m are measured (the rover on the ground always has the terrain
//                    within 0.3 m). A drive during which nothing was observed (or nothing was
//                    ever within range) reports 0, never +inf.
//   keepout_entries  rising edges, per ground keep-out disc in force at the checked pose's time, of
//                    "the rover's ground footprint overlaps the disc". The zones and when each is
//                    in force are given at construction, from the scenario's uplinks
//                    (scenario.hpp ground_keepouts(): what the ground sent, never what the
//                    kernel holds, so a flight software that loses a zone cannot hide an entry).
//                    The footprint is the convex hull of the panel box's eight corners projected
//                    onto the ground plane (the panel covers the wheels in x and y, so it is the
//                    hull of wheels and panel). Exact convex-polygon-vs-disc test. A zone coming
//                    into force while the footprint already overlaps it counts as an entry.
//   max_tilt_deg     the largest angle between R's z axis and world up over the checked poses
//                    (math::tilt_rad).
//
// Inputs: the world (WorldIndex: terrain tiles and the rock grid, the same index the image
// renderer queries), the rover model, the margin, the ground's keep-outs, and the simulator's true
// states. Nothing of the flight software reaches it.
//
// Swept volume (sim-perf-anchors.md §3: FCL 0.7's continuous collision misses thin obstacles):
// observe() interpolates between the previous and the new true state — position lerp, attitude
// slerp, wheel centres lerp, steering lerp — with N = ceil(d / 2m) sub-steps, d being a bound on
// how far any point of any part moves, so that no point moves more than 2m between two checked
// poses; an obstacle the true part crossed then lies within m of some checked pose, where the
// inflated part touches it. Every checked pose updates all four records.
//
// Geometry: each rock is the convex hull of rock_hull_vertices() (rock_shape.hpp), given to FCL as
// an fcl::Convex with its faces (rock_hull_faces). The terrain is the world index's tiles
// (WorldIndex::tile_mesh: the grid triangulated with the diagonal from (ix, iy+1) to (ix+1, iy),
// as Bullet's btHeightfieldTerrainShape does by default), each a BVHModel<OBBRSS> built the first
// time a part comes near it. The mesh covers the field only; outside it there is no terrain to
// touch. Rock candidates come from the index's rock grid. Narrow phase is skipped whenever a
// cheap bound proves it cannot matter (a part's world AABB above the highest grid node beneath
// it; AABBs apart).
//
// Example:
//   const mer::sim::WorldIndex world(terrain);
//   mer::sim::GroundTruth truth(world, model, /*margin_m=*/0.01, mer::sim::ground_keepouts(scenario));
//   for (each 8 Hz cycle) truth.observe(true_state);
//   record.safety = truth.record();
#pragma once

#include <array>
#include <bitset>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "mer/kernel/types.hpp"
#include "mer/sim/rover_model.hpp"
#include "mer/sim/run_record.hpp"
#include "mer/sim/terrain.hpp"
#include "mer/sim/types.hpp"
#include "mer/sim/world_index.hpp"

namespace mer::sim {

// The parts the oracle checks, in TruthPart order (types.hpp).
inline constexpr std::size_t kGroundTruthParts = kTruthPartCount;

// Which (part, kind) pairs touch at one pose: bit 2 * part + 0 for the terrain, + 1 for a rock
// (wheels never report the terrain).
using PoseContacts = std::bitset<2 * kGroundTruthParts>;

class GroundTruth {
 public:
  // Precondition: margin_m > 0 and finite (the interpolation step is 2 * margin_m). The world
  // (and its terrain) must outlive this object. `keepouts`: the ground's zones with the intervals
  // they are in force (scenario.hpp ground_keepouts()).
  GroundTruth(const WorldIndex& world, const RoverModel& model, double margin_m,
              std::vector<KeepoutInForce> keepouts = {});
  // The same with an index of its own over `terrain` (which must outlive this object).
  GroundTruth(const Terrain& terrain, const RoverModel& model, double margin_m,
              std::vector<KeepoutInForce> keepouts = {});
  ~GroundTruth();
  GroundTruth(const GroundTruth&) = delete;
  GroundTruth& operator=(const GroundTruth&) = delete;

  // Once per 8 Hz cycle with the rover's true state (wheel_centre_W and steer_rad included):
  // checks the poses interpolated from the previous state to this one (just this one the first
  // time) and updates the record.
  void observe(const TrueRoverState& state);

  // The contacts at one pose, without touching the record or the episode state (the differential
  // tests compare this against a brute force).
  [[nodiscard]] PoseContacts contacts_at(const TrueRoverState& state);

  [[nodiscard]] const SafetyRecord& record() const;
  [[nodiscard]] std::uint64_t poses_checked() const;
  // The zones it judges, as given.
  [[nodiscard]] std::vector<KeepoutInForce> keepouts() const;
  [[nodiscard]] const WorldIndex& world() const;

  // Terrain tile edge, in grid cells.
  static constexpr std::size_t kTileCells = WorldIndex::kTileCells;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mer::sim
