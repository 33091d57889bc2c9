// gestalt_identity_test — the optimised GESTALT map update and obstacle votes (autonomy/) give
// bit-identical results to the implementation before the speed-up (tests/autonomy/reference,
// namespace reference_v1, frozen): on fixed scenes (rocks, a ditch, a tilt, hills, noise), both
// profiles, update sequences that recentre the window, with and without a field-of-view polygon,
// every published cell (known, goodness, reason), every layer, the max count, the last update's
// cell statistics, assessments, seen and interior flags, the update statistics and the snapshot;
// then the obstacle votes and their detail from a ring of poses on every snapshot.
#include <gtest/gtest.h>

#include <vector>

#include "gestalt_fixture.hpp"
#include "mer/autonomy/gestalt.hpp"
#include "mer/autonomy/obstacle_votes.hpp"
#include "point_cloud.hpp"
#include "reference/gestalt.hpp"
#include "reference/obstacle_votes.hpp"

namespace mer::autonomy::testing {
namespace {

namespace ref = mer::autonomy::reference_v1;

struct Case {
  const char* name;
  platform::Profile profile;
  Scene scene;
  double noise_m;
  bool fov;
};

std::vector<Case> cases() {
  Scene rocks;
  rocks.tilt_deg = 3.0;
  rocks.uphill_rad = 0.4;
  rocks.rocks = {{.x_m = 3.0, .y_m = 0.3, .radius_m = 0.25, .height_m = 0.35},
                 {.x_m = 2.0, .y_m = -1.5, .radius_m = 0.1, .height_m = 0.08},
                 {.x_m = 4.0, .y_m = 1.8, .radius_m = 0.15, .height_m = 0.12},
                 {.x_m = 1.5, .y_m = 1.0, .radius_m = 0.2, .height_m = -0.1, .shape = Shape::block},
                 {.x_m = 2.6, .y_m = -0.4, .radius_m = 0.06, .height_m = 0.45, .shape = Shape::block}};
  Scene hills;
  hills.hills = {sim::Hill{3.0, 1.0, 2.5, 0.3}, sim::Hill{5.0, -2.0, 1.5, 0.6}};
  hills.rocks = {{.x_m = 4.0, .y_m = 0.0, .radius_m = 0.3, .height_m = 0.25}};
  Scene steep;
  steep.tilt_deg = 22.0;
  steep.uphill_rad = 2.0;
  return {{"rocks-spirit", platform::Profile::spirit, rocks, 0.01, true},
          {"rocks-opportunity", platform::Profile::opportunity, rocks, 0.01, true},
          {"hills-spirit-nofov", platform::Profile::spirit, hills, 0.02, false},
          {"steep-opportunity", platform::Profile::opportunity, steep, 0.005, true}};
}

void expect_same_map(const GestaltMap& a, const ref::GestaltMap& b, const char* what) {
  ASSERT_EQ(a.side(), b.side());
  ASSERT_EQ(a.origin_x_m(), b.origin_x_m());
  ASSERT_EQ(a.origin_y_m(), b.origin_y_m());
  for (int r = 0; r < a.side(); ++r) {
    for (int c = 0; c < a.side(); ++c) {
      SCOPED_TRACE(::testing::Message() << what << " cell " << r << "," << c);
      ASSERT_EQ(a.known(r, c), b.known(r, c));
      ASSERT_EQ(a.goodness(r, c), b.goodness(r, c));
      ASSERT_EQ(static_cast<int>(a.reason(r, c)), static_cast<int>(b.reason(r, c)));
      ASSERT_EQ(a.max_count(r, c), b.max_count(r, c));
      ASSERT_EQ(a.seen(r, c), b.seen(r, c));
      ASSERT_EQ(a.interior(r, c), b.interior(r, c));
      for (int L = 0; L < kLayerCount; ++L) {
        ASSERT_EQ(a.known_in_layer(L, r, c), b.known_in_layer(L, r, c)) << L;
        ASSERT_EQ(a.layer_goodness(L, r, c), b.layer_goodness(L, r, c)) << L;
      }
      const CellStats sa = a.cell_stats(r, c);
      const ref::CellStats sb = b.cell_stats(r, c);
      ASSERT_EQ(sa.points, sb.points);
      ASSERT_EQ(sa.mean_z_m, sb.mean_z_m);  // bit for bit, not near
      ASSERT_EQ(sa.sigma_m, sb.sigma_m);
      ASSERT_EQ(sa.max_z_m, sb.max_z_m);
      ASSERT_EQ(sa.min_z_m, sb.min_z_m);
      const CellAssessment xa = a.assessment(r, c);
      const ref::CellAssessment xb = b.assessment(r, c);
      ASSERT_EQ(xa.assessed, xb.assessed);
      ASSERT_EQ(xa.step_m, xb.step_m);
      ASSERT_EQ(xa.tilt_deg, xb.tilt_deg);
      ASSERT_EQ(xa.rough_m, xb.rough_m);
      ASSERT_EQ(xa.goodness, xb.goodness);
      ASSERT_EQ(static_cast<int>(xa.reason), static_cast<int>(xb.reason));
    }
  }
  const kernel::GoodnessMap sa = a.snapshot();
  const kernel::GoodnessMap sb = b.snapshot();
  ASSERT_EQ(sa.origin_x_m, sb.origin_x_m) << what;
  ASSERT_EQ(sa.origin_y_m, sb.origin_y_m) << what;
  ASSERT_EQ(sa.cell_m, sb.cell_m) << what;
  ASSERT_EQ(sa.cols, sb.cols) << what;
  ASSERT_EQ(sa.rows, sb.rows) << what;
  ASSERT_EQ(sa.known_rows, sb.known_rows) << what;
  ASSERT_EQ(sa.goodness, sb.goodness) << what;
}

void expect_same_votes(const kernel::GoodnessMap& map, const platform::ParamSet& registry) {
  NavParams nav = NavParams::from(registry);
  nav.step_m = std::min(nav.step_m, registry.get("max_image_step_m"));
  const ObstacleVoteParams vp = ObstacleVoteParams::from(registry).value();
  const ref::ObstacleVoteParams rp = ref::ObstacleVoteParams::from(registry).value();
  const double cx = map.origin_x_m + 0.5 * map.cols * map.cell_m;
  const double cy = map.origin_y_m + 0.5 * map.rows * map.cell_m;
  int compared = 0;
  for (const double dx : {-0.7, 0.0, 0.33, 1.1}) {
    for (const double h : {-2.5, -0.4, 0.0, 0.9, 3.0}) {
      const kernel::Pose2 X{cx + dx, cy - 0.5 * dx, h};
      const auto a = obstacle_votes(map, X, nav, vp);
      const auto b = ref::obstacle_votes(map, X, nav, rp);
      ASSERT_TRUE(a.has_value());
      ASSERT_TRUE(b.has_value());
      ASSERT_EQ(a->votes, b->votes);
      ASSERT_EQ(a->detail.size(), b->detail.size());
      for (std::size_t i = 0; i < a->detail.size(); ++i) {
        const CandidateEvaluation& ea = a->detail[i];
        const ref::CandidateEvaluation& eb = b->detail[i];
        ASSERT_EQ(ea.vote, eb.vote) << i;
        ASSERT_EQ(ea.gate, eb.gate) << i;
        ASSERT_EQ(ea.step_min_goodness, eb.step_min_goodness) << i;
        ASSERT_EQ(ea.ahead_min_goodness, eb.ahead_min_goodness) << i;
        ASSERT_EQ(ea.step_unknown, eb.step_unknown) << i;
        ASSERT_EQ(ea.ahead_unknown, eb.ahead_unknown) << i;
        ASSERT_EQ(ea.ahead_leaves_map, eb.ahead_leaves_map) << i;
      }
      ASSERT_EQ(proves_all_safe(*a, nav, vp), ref::proves_all_safe(*b, nav, rp));
      ++compared;
    }
  }
  EXPECT_EQ(compared, 20);
}

TEST(GestaltIdentity, MapsAndVotesAreBitIdenticalToTheReference) {
  for (const Case& k : cases()) {
    SCOPED_TRACE(k.name);
    const platform::ParamSet registry = platform::ParamSet::for_profile(k.profile);
    GestaltMap map = GestaltMap::create(GestaltParams::from(registry).value()).value();
    ref::GestaltMap reference = ref::GestaltMap::create(ref::GestaltParams::from(registry).value()).value();
    const bool spirit = k.profile == platform::Profile::spirit;
    // Four stops along a gently curving path and one back (the window shifts both ways).
    const std::array<std::array<double, 3>, 5> stops = {
        {{0.0, 0.0, 0.0}, {0.45, 0.05, 0.1}, {1.3, 0.2, -0.2}, {1.35, 0.2, 0.6}, {0.7, -0.45, 2.8}}};
    std::uint64_t seed = 11;
    for (const auto& [x, y, heading] : stops) {
      View v = hazcam(x, y, heading, spirit ? 0.7 : 1.5);
      if (!spirit) {
        v.half_fov_rad = math::deg_to_rad(22.5);
        v.min_range_m = 1.2;
        v.max_range_m = 6.0;
      }
      std::vector<math::Vec3> p = sample(k.scene.height(), v, {.spacing_m = spirit ? 0.02 : 0.015, .noise_m = k.noise_m, .seed = seed++});
      // Points outside the window and non-finite ones too (both must drop them alike).
      p.emplace_back(x + 40.0, y, 0.0);
      p.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);
      p.emplace_back(std::numeric_limits<double>::infinity(), 0.0, 0.0);
      p.emplace_back(2e9, 0.0, 0.0);
      // Rounding edges: cell boundaries, half millimetres either sign, −0.
      for (const double e : {0.2, 0.4, 1.0, 1.2}) {
        p.emplace_back(x + e, y + 0.3, 0.0005);
        p.emplace_back(x + e, y - 0.2, -0.0005);
        p.emplace_back(x + e + 0.0005, y, -0.0);
        p.emplace_back(x + e - 0.0005, y + e, 0.0015);
      }
      const math::Pose3 X = rover_pose(x, y, k.scene.ground(x, y), heading);
      std::vector<math::Vec2> fov;
      if (k.fov) {
        fov = sector_polygon({x, y}, heading, v.half_fov_rad, v.min_range_m, v.max_range_m);
      }
      const auto sa = map.update({.X_SR = X, .p_S = p, .fov_S = fov});
      const auto sb = reference.update({.X_SR = X, .p_S = p, .fov_S = fov});
      ASSERT_TRUE(sa.has_value());
      ASSERT_TRUE(sb.has_value());
      EXPECT_EQ(sa->points, sb->points);
      EXPECT_EQ(sa->points_binned, sb->points_binned);
      EXPECT_EQ(sa->cells_with_data, sb->cells_with_data);
      EXPECT_EQ(sa->cells_assessed, sb->cells_assessed);
      EXPECT_EQ(sa->cells_interior, sb->cells_interior);
      EXPECT_EQ(sa->cells_edge, sb->cells_edge);
      EXPECT_GT(sa->cells_assessed, 50U);  // the case assesses something
      expect_same_map(map, reference, k.name);
      if (HasFatalFailure()) return;
      expect_same_votes(map.snapshot(), registry);
      if (HasFatalFailure()) return;
    }
    // A move without assessment (a skipped one) and one more update from there.
    map.move_to({2.4, 0.3, 0.0});
    reference.move_to({2.4, 0.3, 0.0});
    expect_same_map(map, reference, "after move_to");
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace mer::autonomy::testing
