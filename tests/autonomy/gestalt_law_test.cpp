// Laws of GESTALT and the obstacle votes, checked with rapidcheck over random scenes (rocks,
// ditches, tilted ground), rover poses, views and point orders:
//  - any step above the limit inside a rover disc makes its cell an obstacle;
//  - a flat plane tilted less than the minimum tilt is perfect (255) everywhere;
//  - the map does not depend on the order the points arrive in (bit for bit);
//  - a new update never raises the goodness of a cell it does not override (clipping);
//  - new data overrides old away from the edges (equal to a fresh map given only the new data);
//  - a candidate with an obstacle vote passes the kernel's gate on the same snapshot.
// ctest runs them with a fixed seed (tests/autonomy/CMakeLists.txt); a failure prints the
// RC_PARAMS that replays it.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <vector>

#include "gestalt_fixture.hpp"
#include "mer/kernel/gate.hpp"

namespace mer::autonomy::testing {
namespace {

constexpr double kRoverRadius = 1.3;
constexpr int kGateThreshold = 128;  // the kernel's goodness_threshold default
const Sampling kCoarse{.spacing_m = 0.04, .noise_m = 0.0, .seed = 1};

// A double in [lo, hi] on a 1e-6 grid.
rc::Gen<double> in(double lo, double hi) {
  const auto steps = static_cast<std::int64_t>((hi - lo) * 1e6);
  return rc::gen::map(rc::gen::inRange<std::int64_t>(0, steps + 1),
                      [lo](std::int64_t k) { return lo + static_cast<double>(k) * 1e-6; });
}

// 0–4 rocks or ditches within 4 m of (x, y), on ground tilted up to 10°.
Scene random_scene(double x, double y) {
  Scene s;
  s.z0_m = *in(-5.0, 5.0);
  s.tilt_deg = *in(0.0, 10.0);
  s.uphill_rad = *in(-math::kPi, math::kPi);
  const int n = *rc::gen::inRange(0, 5);
  for (int i = 0; i < n; ++i) {
    const double d = *in(0.8, 4.0);
    const double b = *in(-math::kPi, math::kPi);
    double h = *in(-0.3, 0.5);
    if (std::fabs(h) < 0.05) h = 0.05;
    s.rocks.push_back({.x_m = x + d * std::cos(b), .y_m = y + d * std::sin(b),
                       .radius_m = *in(0.1, 0.4), .height_m = h,
                       .shape = *rc::gen::element(Shape::dome, Shape::block)});
  }
  return s;
}

std::vector<math::Vec3> points_of(const Scene& s, const View& v) { return sample(s.height(), v, kCoarse); }

TerrainUpdate update_at(const Scene& s, double x, double y, double heading,
                        const std::vector<math::Vec3>& p) {
  return {.X_SR = rover_pose(x, y, s.ground(x, y), heading), .p_S = p, .fov_S = {}};
}

// Goodness of the cell holding (x, y) in `map`; -1 when unknown or outside.
int at(const GestaltMap& map, const math::Vec2& q) { return goodness_at(map, q.x(), q.y()); }

RC_GTEST_PROP(GestaltLaw, StepAboveTheLimitInsideARoverDiscIsAnObstacle, ()) {
  const double x = *in(-20.0, 20.0);
  const double y = *in(-20.0, 20.0);
  Scene s;
  s.tilt_deg = *in(0.0, 12.0);
  s.uphill_rad = *in(-math::kPi, math::kPi);
  const double d = *in(1.0, 3.0);
  const double b = *in(-math::kPi, math::kPi);
  const double h = *in(0.25, 0.6);  // > 0.20 m (the gate's threshold on the Step ramp) / cos(12°)
  const Feature rock{.x_m = x + d * std::cos(b), .y_m = y + d * std::sin(b),
                     .radius_m = *in(0.12, 0.3), .height_m = h, .shape = Shape::block};
  s.rocks.push_back(rock);
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  RC_ASSERT(map.update(update_at(s, x, y, 0.0, points_of(s, panorama(x, y)))).has_value());
  int checked = 0;
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) {
      const math::Vec2 q = map.cell_centre(r, c);
      if (std::hypot(q.x() - rock.x_m, q.y() - rock.y_m) > kRoverRadius - 0.2) continue;
      RC_ASSERT(map.known(r, c));
      RC_ASSERT(map.goodness(r, c) < kGateThreshold);
      ++checked;
    }
  }
  RC_ASSERT(checked >= 80);  // π · 1.1² / 0.04 ≈ 95 cells, fewer on the digital grid
}

RC_GTEST_PROP(GestaltLaw, FlatPlaneBelowTheMinimumTiltIsPerfect, ()) {
  Scene s;
  s.z0_m = *in(-50.0, 50.0);
  s.tilt_deg = *in(0.0, 14.5);  // nav.tilt_min_deg = 15
  s.uphill_rad = *in(-math::kPi, math::kPi);
  const double x = *in(-100.0, 100.0);
  const double y = *in(-100.0, 100.0);
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  RC_ASSERT(map.update(update_at(s, x, y, 0.0, points_of(s, panorama(x, y, s.ground(x, y) + 1.0))))
                .has_value());
  int known = 0;
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) {
      if (!map.known(r, c)) continue;
      ++known;
      RC_ASSERT(map.goodness(r, c) == 255);
      RC_ASSERT(map.reason(r, c) == Reason::none);
    }
  }
  RC_ASSERT(known > 1900);
}

void assert_identical(const GestaltMap& a, const GestaltMap& b) {
  const kernel::GoodnessMap sa = a.snapshot();
  const kernel::GoodnessMap sb = b.snapshot();
  RC_ASSERT(std::memcmp(sa.goodness.data(), sb.goodness.data(), sa.goodness.size()) == 0);
  RC_ASSERT(sa.known_rows == sb.known_rows);
  RC_ASSERT(sa.origin_x_m == sb.origin_x_m);
  for (int r = 0; r < a.side(); ++r) {
    for (int c = 0; c < a.side(); ++c) {
      const CellAssessment x = a.assessment(r, c);
      const CellAssessment y = b.assessment(r, c);
      RC_ASSERT(x.assessed == y.assessed);
      RC_ASSERT(x.step_m == y.step_m);
      RC_ASSERT(x.tilt_deg == y.tilt_deg);
      RC_ASSERT(x.rough_m == y.rough_m);
      RC_ASSERT(a.reason(r, c) == b.reason(r, c));
      RC_ASSERT(a.max_count(r, c) == b.max_count(r, c));
      const CellStats u = a.cell_stats(r, c);
      const CellStats v = b.cell_stats(r, c);
      RC_ASSERT(u.mean_z_m == v.mean_z_m);
      RC_ASSERT(u.sigma_m == v.sigma_m);
      for (int layer = 0; layer < kLayerCount; ++layer) {
        RC_ASSERT(a.layer_goodness(layer, r, c) == b.layer_goodness(layer, r, c));
      }
    }
  }
}

RC_GTEST_PROP(GestaltLaw, MapIsIndependentOfPointOrder, ()) {
  const double x = *in(-10.0, 10.0);
  const double y = *in(-10.0, 10.0);
  const double heading = *in(-math::kPi, math::kPi);
  const Scene s = random_scene(x, y);
  const std::vector<math::Vec3> p1 = sample(s.height(), hazcam(x, y, heading), {.spacing_m = 0.04, .noise_m = 0.01, .seed = 5});
  const std::vector<math::Vec3> p2 = points_of(s, panorama(x + 0.5, y, s.ground(x, y) + 1.0));
  const auto shuffled = [](std::vector<math::Vec3> p, std::uint64_t seed) {
    std::mt19937_64 engine(seed);
    std::shuffle(p.begin(), p.end(), engine);
    return p;
  };
  const std::uint64_t seed = *rc::gen::arbitrary<std::uint64_t>();
  GestaltMap a = GestaltMap::create(spirit_gestalt()).value();
  GestaltMap b = GestaltMap::create(spirit_gestalt()).value();
  const std::vector<math::Vec3> q1 = shuffled(p1, seed);
  const std::vector<math::Vec3> q2 = shuffled(p2, seed + 1);
  RC_ASSERT(a.update(update_at(s, x, y, heading, p1)).has_value());
  RC_ASSERT(b.update(update_at(s, x, y, heading, q1)).has_value());
  assert_identical(a, b);
  RC_ASSERT(a.update(update_at(s, x + 0.5, y, heading, p2)).has_value());
  RC_ASSERT(b.update(update_at(s, x + 0.5, y, heading, q2)).has_value());
  assert_identical(a, b);
}

RC_GTEST_PROP(GestaltLaw, ClippingNeverRaisesACellTheUpdateDoesNotOverride, ()) {
  const double x = *in(-10.0, 10.0);
  const double y = *in(-10.0, 10.0);
  const Scene s = random_scene(x, y);
  const double h1 = *in(-math::kPi, math::kPi);
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  RC_ASSERT(map.update(update_at(s, x, y, h1, points_of(s, hazcam(x, y, h1)))).has_value());
  // A second stop up to a metre away, any heading; half the time a different world (old data
  // misregistered), so old and new disagree.
  const double x2 = x + *in(-1.0, 1.0);
  const double y2 = y + *in(-1.0, 1.0);
  const double h2 = *in(-math::kPi, math::kPi);
  const Scene s2 = *rc::gen::arbitrary<bool>() ? s : random_scene(x2, y2);
  const GestaltMap before = map;
  RC_ASSERT(map.update(update_at(s2, x2, y2, h2, points_of(s2, hazcam(x2, y2, h2)))).has_value());
  int compared = 0;
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) {
      if (!map.known(r, c) || map.interior(r, c)) continue;
      const int old = at(before, map.cell_centre(r, c));
      if (old < 0) continue;
      RC_ASSERT(map.goodness(r, c) <= old);
      ++compared;
    }
  }
  RC_TAG(compared > 100 ? "many edge cells" : "few edge cells");
}

RC_GTEST_PROP(GestaltLaw, NewDataOverridesOldAwayFromTheEdges, ()) {
  const double x = *in(-10.0, 10.0);
  const double y = *in(-10.0, 10.0);
  const Scene old_world = random_scene(x, y);
  const Scene new_world = random_scene(x, y);
  const int layers = *rc::gen::element(1, kLayerCount);
  GestaltParams p = spirit_gestalt();
  p.layers = layers;
  GestaltMap map = GestaltMap::create(p).value();
  GestaltMap fresh = GestaltMap::create(p).value();
  const View view = panorama(x, y, old_world.ground(x, y) + 1.0);
  RC_ASSERT(map.update(update_at(old_world, x, y, 0.0, points_of(old_world, view))).has_value());
  const std::vector<math::Vec3> p_new = points_of(new_world, panorama(x, y, new_world.ground(x, y) + 1.0));
  RC_ASSERT(map.update(update_at(new_world, x, y, 0.0, p_new)).has_value());
  RC_ASSERT(fresh.update(update_at(new_world, x, y, 0.0, p_new)).has_value());
  // Deep interior: every cell within the layers' reach (shrink 6 + grow 6.5 cells) overridden.
  const int reach = layers == 1 ? 0 : 13;
  const double reach2 = layers == 1 ? 0.0 : 12.5 * 12.5;
  int compared = 0;
  for (int r = reach; r < map.side() - reach; ++r) {
    for (int c = reach; c < map.side() - reach; ++c) {
      bool deep = true;
      for (int dr = -reach; dr <= reach && deep; ++dr) {
        for (int dc = -reach; dc <= reach && deep; ++dc) {
          if (dr * dr + dc * dc <= reach2) deep = map.interior(r + dr, c + dc);
        }
      }
      if (!deep) continue;
      RC_ASSERT(map.known(r, c));
      RC_ASSERT(map.goodness(r, c) == fresh.goodness(r, c));
      RC_ASSERT(map.reason(r, c) == fresh.reason(r, c));
      ++compared;
    }
  }
  RC_ASSERT(compared >= (layers == 1 ? 1500 : 150));
}

RC_GTEST_PROP(ObstacleVoteLaw, AVotedCandidatePassesTheKernelGate, ()) {
  // A random snapshot: blobs of known cells of random goodness, the rest unknown.
  kernel::GoodnessMap m;
  m.origin_x_m = *in(-20.0, 0.0);
  m.origin_y_m = *in(-20.0, 0.0);
  m.cell_m = 0.2;
  m.rows = m.cols = static_cast<std::uint16_t>(*rc::gen::inRange(20, 65));
  const double unknown_share = *in(0.0, 0.3);
  const double bad_share = *in(0.0, 0.2);
  std::mt19937_64 engine(*rc::gen::arbitrary<std::uint64_t>());
  for (std::size_t r = 0; r < m.rows; ++r) {
    for (std::size_t c = 0; c < m.cols; ++c) {
      const double u = sim::draw_uniform01(engine);
      if (u < unknown_share) continue;
      const bool bad = sim::draw_uniform01(engine) < bad_share;
      m.set(r, c, static_cast<std::uint8_t>(bad ? engine() % 128 : 128 + engine() % 128));
    }
  }
  const double side_m = m.cols * m.cell_m;
  const kernel::Pose2 X_SR{.x_m = m.origin_x_m + *in(0.2, 0.8) * side_m,
                           .y_m = m.origin_y_m + *in(0.2, 0.8) * side_m,
                           .heading_rad = *in(-math::kPi, math::kPi)};
  const NavParams nav = spirit_nav();
  const ObstacleVoteParams vp = spirit_votes();
  const auto votes = obstacle_votes(m, X_SR, nav, vp);
  RC_ASSERT(votes.has_value());
  bool all_clear = true;
  for (int i = 0; i < candidate_count(nav); ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double v = votes->votes[k];
    RC_ASSERT(v >= 0.0);
    RC_ASSERT(v <= 1.0);
    RC_ASSERT(v == 0.0 || v >= vp.min_vote);
    const kernel::GateResult g =
        kernel::check_goodness(kernel::swept_path(X_SR, candidate(nav, i).primitive), m, true, vp.limits);
    if (v > 0.0) RC_ASSERT(g == kernel::GateResult::clear);
    all_clear = all_clear && g == kernel::GateResult::clear;
  }
  if (proves_all_safe(*votes, nav, vp)) RC_ASSERT(all_clear);
}

}  // namespace
}  // namespace mer::autonomy::testing
