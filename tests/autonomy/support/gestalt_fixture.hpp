// gestalt_fixture.hpp (tests only) — shared set-up of the GESTALT tests: the Spirit profile's
// parameters, a HAZCAM-like view from a rover pose, one-call assessment of a scene.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "mer/autonomy/gestalt.hpp"
#include "mer/autonomy/obstacle_votes.hpp"
#include "mer/autonomy/path_selection.hpp"
#include "point_cloud.hpp"

namespace mer::autonomy::testing {

inline platform::ParamSet spirit_registry() {
  return platform::ParamSet::for_profile(platform::Profile::spirit);
}
inline GestaltParams spirit_gestalt() { return GestaltParams::from(spirit_registry()).value(); }
inline NavParams spirit_nav() { return NavParams::from(spirit_registry()); }
inline ObstacleVoteParams spirit_votes() { return ObstacleVoteParams::from(spirit_registry()).value(); }

// What Spirit's front HAZCAM pair sees from a rover pose: a 120° sector from a camera 0.5 m ahead
// of the turn-in-place point, 0.3–5 m (Table 3's stereo range).
inline View hazcam(double x, double y, double heading_rad, double camera_z_m = 1.0) {
  View v;
  v.p_S = {x + 0.5 * std::cos(heading_rad), y + 0.5 * std::sin(heading_rad), camera_z_m};
  v.heading_rad = heading_rad;
  v.half_fov_rad = math::deg_to_rad(60.0);
  v.min_range_m = 0.3;
  v.max_range_m = 5.0;
  return v;
}

// A panorama from the rover (several pairs): everything within 5 m.
inline View panorama(double x, double y, double camera_z_m = 1.0) {
  View v;
  v.p_S = {x, y, camera_z_m};
  v.full_circle = true;
  v.min_range_m = 0.0;
  v.max_range_m = 5.0;
  return v;
}

// Samples `scene` as seen by `view` and merges it into `map` with the rover at (x, y, heading).
inline UpdateStats assess(GestaltMap& map, const Scene& scene, const View& view, double x, double y,
                          double heading_rad, const Sampling& s = {.spacing_m = 0.02,
                                                                   .noise_m = 0.005,
                                                                   .seed = 1}) {
  const std::vector<math::Vec3> p_S = sample(scene.height(), view, s);
  const auto stats =
      map.update({.X_SR = rover_pose(x, y, scene.ground(x, y), heading_rad), .p_S = p_S, .fov_S = {}});
  EXPECT_TRUE(stats.has_value());
  return stats.value_or(UpdateStats{});
}

// Goodness of the cell holding (x, y); -1 when outside the window or unknown.
inline int goodness_at(const GestaltMap& map, double x, double y) {
  int r = 0;
  int c = 0;
  if (!map.cell_of(x, y, r, c) || !map.known(r, c)) return -1;
  return map.goodness(r, c);
}

}  // namespace mer::autonomy::testing
