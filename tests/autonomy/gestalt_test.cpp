// GESTALT's API (gestalt.hpp) and the obstacle votes (obstacle_votes.hpp): parameters and their
// errors, per-cell statistics, the snapshot the kernel reads, the moving window and its 5 m
// radius, the field-of-view polygon, the vote rules for unknown terrain, the skip of a new
// assessment, and the filters' linear goodness.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "disc_filter.hpp"  // autonomy/src: the internal disc helpers
#include "gestalt_fixture.hpp"
#include "mer/kernel/gate.hpp"

namespace mer::autonomy::testing {
namespace {

// ---- the disc helpers, against the direct O(cells × disc) loops ---------------------------------

TEST(DiscFilter, EqualsTheDirectLoopForEveryRadiusAndBoundary) {
  constexpr int kSide = 23;
  std::vector<int> in(kSide * kSide);
  std::uint32_t x = 99;
  for (int& v : in) {
    x = x * 1664525U + 1013904223U;
    v = static_cast<int>((x >> 16U) % 1000U);
  }
  std::vector<int> out;
  std::vector<int> scratch;
  for (const double radius : {0.0, 1.0, 1.5, 2.5, 4.0, 6.0, 6.5}) {
    const detail::Disc disc = detail::Disc::of_radius(radius);
    int cells = 0;
    for (int dy = -disc.reach; dy <= disc.reach; ++dy) {
      for (int dx = -disc.reach; dx <= disc.reach; ++dx) cells += dx * dx + dy * dy <= radius * radius;
    }
    EXPECT_EQ(disc.cells(), cells) << radius;
    for (const int outside : {-1, 5000}) {  // a value that wins the min, then one that never does
      detail::disc_filter(in, out, kSide, disc, outside, [](int a, int b) { return std::min(a, b); }, scratch);
      std::vector<int> prefix;
      detail::row_prefix_sums(in, kSide, prefix);
      for (int r = 0; r < kSide; ++r) {
        for (int c = 0; c < kSide; ++c) {
          int expected_min = std::numeric_limits<int>::max();
          int expected_sum = 0;
          for (int dy = -disc.reach; dy <= disc.reach; ++dy) {
            for (int dx = -disc.reach; dx <= disc.reach; ++dx) {
              if (dx * dx + dy * dy > radius * radius) continue;
              const int rr = r + dy;
              const int cc = c + dx;
              const bool inside = rr >= 0 && rr < kSide && cc >= 0 && cc < kSide;
              expected_min = std::min(expected_min, inside ? in[static_cast<std::size_t>(rr * kSide + cc)] : outside);
              if (inside) expected_sum += in[static_cast<std::size_t>(rr * kSide + cc)];
            }
          }
          ASSERT_EQ(out[static_cast<std::size_t>(r * kSide + c)], expected_min) << radius << " " << r << "," << c;
          ASSERT_EQ(detail::disc_sum(prefix, kSide, disc, r, c), expected_sum) << radius;
        }
      }
    }
  }
  EXPECT_EQ(detail::Disc::of_radius(6.5).cells(), 137);  // the rover disc at 20 cm
}

// ---- parameters ---------------------------------------------------------------------------------

TEST(GestaltParams, FromTheRegistryPerProfile) {
  const GestaltParams spirit = spirit_gestalt();
  EXPECT_EQ(spirit.side_cells(), 50);  // Table 3: 10 × 10 m at 0.2 m
  EXPECT_DOUBLE_EQ(spirit.rover_disc_radius_m, 1.3);
  EXPECT_DOUBLE_EQ(spirit.step_max_m, 0.30);
  EXPECT_EQ(spirit.step_support_points, 2);
  EXPECT_EQ(spirit.layers, kLayerCount);
  EXPECT_DOUBLE_EQ(spirit.map_radius_m, 5.0);
  const auto opportunity =
      GestaltParams::from(platform::ParamSet::for_profile(platform::Profile::opportunity));
  ASSERT_TRUE(opportunity.has_value());
  EXPECT_EQ(opportunity->side_cells(), 60);  // 12 × 12 m
}

TEST(GestaltParams, InconsistentSetsAreRejectedWithAReason) {
  platform::ParamSet p = spirit_registry();
  ASSERT_FALSE(p.set("nav.grid_size_m", 20.0).has_value());  // 100 cells > the kernel's 64
  const auto too_big = GestaltParams::from(p);
  ASSERT_FALSE(too_big.has_value());
  EXPECT_NE(too_big.error().find("64"), std::string::npos) << too_big.error();

  GestaltParams g = spirit_gestalt();
  g.step_min_m = 0.3;  // above step_max_m
  EXPECT_NE(g.check().find("step"), std::string::npos);
  EXPECT_FALSE(GestaltMap::create(g).has_value());
  g = spirit_gestalt();
  g.web_disc_radius_m = 2.0;  // larger than the rover disc
  EXPECT_FALSE(g.check().empty());
  g = spirit_gestalt();
  g.cell_m = 0.2005;  // not whole millimetres
  EXPECT_FALSE(g.check().empty());
  g = spirit_gestalt();
  g.tilt_max_deg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(g.check().empty());
}

TEST(ObstacleVoteParams, FromTheRegistry) {
  const ObstacleVoteParams vp = spirit_votes();
  EXPECT_DOUBLE_EQ(vp.lookahead_m, 3.0);
  EXPECT_DOUBLE_EQ(vp.unknown_vote, 0.5);
  EXPECT_DOUBLE_EQ(vp.min_vote, 0.25);
  EXPECT_EQ(vp.limits.goodness_threshold, 128);
  EXPECT_TRUE(vp.limits.unknown_vetoes);
}

// ---- update errors and statistics ------------------------------------------------------------

TEST(GestaltMap, BadInputIsAnErrorAndChangesNothing) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  math::Pose3 bad = rover_pose(0.0, 0.0, 0.0, 0.0);
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  const std::vector<math::Vec3> points = {{1.0, 0.0, 0.0}};
  EXPECT_EQ(map.update({.X_SR = bad, .p_S = points, .fov_S = {}}).error(), GestaltError::bad_pose);
  const std::vector<math::Vec2> line = {{0.0, 0.0}, {1.0, 0.0}};
  EXPECT_EQ(map.update({.X_SR = rover_pose(0, 0, 0, 0), .p_S = points, .fov_S = line}).error(),
            GestaltError::bad_polygon);
  EXPECT_EQ(map.assessments(), 0U);
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) EXPECT_FALSE(map.known(r, c));
  }
}

TEST(GestaltMap, CellStatisticsAndDroppedPoints) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  // Four points in the cell [0.2, 0.4) × [0.2, 0.4): z = 0.10, 0.20, 0.30, 0.40 (mean 0.25).
  std::vector<math::Vec3> p = {{0.25, 0.25, 0.10}, {0.35, 0.25, 0.20}, {0.25, 0.35, 0.30},
                               {0.35, 0.35, 0.40}};
  p.emplace_back(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0);  // dropped: not finite
  p.emplace_back(100.0, 0.0, 0.0);                                     // dropped: off the window
  p.emplace_back(0.3, 0.3, 40.0);                                      // dropped: 40 m up
  const auto st = map.update({.X_SR = rover_pose(0.0, 0.0, 0.0, 0.0), .p_S = p, .fov_S = {}});
  ASSERT_TRUE(st.has_value());
  EXPECT_EQ(st->points, 7U);
  EXPECT_EQ(st->points_binned, 4U);
  EXPECT_EQ(st->cells_with_data, 1U);
  int r = 0;
  int c = 0;
  ASSERT_TRUE(map.cell_of(0.3, 0.3, r, c));
  const CellStats cs = map.cell_stats(r, c);
  EXPECT_EQ(cs.points, 4);
  EXPECT_NEAR(cs.mean_z_m, 0.25, 1e-12);
  EXPECT_NEAR(cs.max_z_m, 0.40, 1e-12);
  EXPECT_NEAR(cs.min_z_m, 0.10, 1e-12);
  EXPECT_NEAR(cs.sigma_m, std::sqrt(0.0125), 1e-9);  // no plane here: σ about the mean
  EXPECT_FALSE(map.known(r, c));  // one cell of data is no rover disc
}

// ---- the snapshot -----------------------------------------------------------------------------

TEST(GestaltMap, SnapshotIsTheMapAsTheKernelReadsIt) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  Scene scene;
  scene.rocks.push_back({.x_m = 2.0, .y_m = -1.0, .radius_m = 0.25, .height_m = 0.35});
  assess(map, scene, panorama(0.3, 0.1), 0.3, 0.1, 0.0);
  const kernel::GoodnessMap s = map.snapshot();
  ASSERT_TRUE(kernel::map_well_formed(s));
  EXPECT_EQ(s.rows, 50);
  EXPECT_EQ(s.cols, 50);
  EXPECT_DOUBLE_EQ(s.cell_m, 0.2);
  EXPECT_DOUBLE_EQ(s.origin_x_m, map.origin_x_m());
  // The rover's cell is the window's centre cell (25, 25).
  int r = 0;
  int c = 0;
  ASSERT_TRUE(map.cell_of(0.3, 0.1, r, c));
  EXPECT_EQ(r, 25);
  EXPECT_EQ(c, 25);
  int known = 0;
  for (std::size_t row = 0; row < s.rows; ++row) {
    for (std::size_t col = 0; col < s.cols; ++col) {
      const int ri = static_cast<int>(row);
      const int ci = static_cast<int>(col);
      ASSERT_EQ(s.known(row, col), map.known(ri, ci));
      if (!s.known(row, col)) continue;
      ++known;
      EXPECT_EQ(s.at(row, col), map.goodness(ri, ci));
      // The kernel's cell convention: this cell holds its own centre.
      const math::Vec2 q = map.cell_centre(ri, ci);
      EXPECT_EQ(std::floor((q.x() - s.origin_x_m) / s.cell_m), col);
      EXPECT_EQ(std::floor((q.y() - s.origin_y_m) / s.cell_m), row);
    }
  }
  EXPECT_GT(known, 1900);  // π · 5² / 0.04 ≈ 1963 cells within 5 m
  EXPECT_LE(known, 1990);
}

// ---- the moving window ------------------------------------------------------------------------

TEST(GestaltMap, TheMapMovesWithTheRoverAndKeepsFiveMetres) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  Scene scene;
  scene.rocks.push_back({.x_m = 2.0, .y_m = 0.1, .radius_m = 0.25, .height_m = 0.35});
  assess(map, scene, panorama(0.0, 0.0), 0.0, 0.0, 0.0);
  ASSERT_EQ(goodness_at(map, 2.0, 0.1), 0);
  ASSERT_EQ(goodness_at(map, -3.0, 0.1), 255);
  const double origin_before = map.origin_x_m();

  map.move_to({1.0, 0.0, 0.0});  // 5 cells east: the window scrolls, the rock stays put
  EXPECT_NEAR(map.origin_x_m() - origin_before, 1.0, 1e-12);
  EXPECT_EQ(goodness_at(map, 2.0, 0.1), 0);
  EXPECT_EQ(goodness_at(map, -3.0, 0.1), 255);  // 4 m behind: kept
  EXPECT_EQ(goodness_at(map, -3.85, 0.1), 255);  // cell centre 4.9 m away: kept
  EXPECT_EQ(goodness_at(map, -4.05, 0.1), -1);   // cell centre 5.1 m away: forgotten
  map.move_to({4.0, 0.0, 0.0});
  EXPECT_EQ(goodness_at(map, -3.0, 0.1), -1);   // now 7 m behind
  EXPECT_EQ(goodness_at(map, 2.0, 0.1), 0);
  map.move_to({std::numeric_limits<double>::infinity(), 0.0, 0.0});  // ignored
  EXPECT_EQ(goodness_at(map, 2.0, 0.1), 0);
  map.move_to({40.0, 0.0, 0.0});
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) EXPECT_FALSE(map.known(r, c));
  }
  map.note_skipped_assessment();
  map.reset();
  EXPECT_EQ(map.skipped_assessments(), 1U);  // counters survive a reset
  EXPECT_EQ(map.assessments(), 1U);
}

// ---- the field of view ------------------------------------------------------------------------

TEST(GestaltMap, FieldOfViewPolygonRemovesFalseEdgesButHolesNeverOverride) {
  // Flat ground with a stereo hole (no points) of 0.6 m around (2.5, 0) inside the view.
  Scene flat;
  View view = hazcam(0.0, 0.0, 0.0);
  std::vector<math::Vec3> p = sample(flat.height(), view, {.spacing_m = 0.03});
  std::erase_if(p, [](const math::Vec3& q) { return std::hypot(q.x() - 2.5, q.y()) < 0.3; });
  const std::vector<math::Vec2> fov =
      sector_polygon({view.p_S.x(), view.p_S.y()}, 0.0, view.half_fov_rad, view.min_range_m, view.max_range_m);

  GestaltMap without = GestaltMap::create(spirit_gestalt()).value();
  ASSERT_TRUE(without.update({.X_SR = rover_pose(0, 0, 0, 0), .p_S = p, .fov_S = {}}).has_value());
  GestaltMap with = GestaltMap::create(spirit_gestalt()).value();
  ASSERT_TRUE(with.update({.X_SR = rover_pose(0, 0, 0, 0), .p_S = p, .fov_S = fov}).has_value());

  int r = 0;
  int c = 0;
  ASSERT_TRUE(with.cell_of(2.5, 0.0, r, c));
  EXPECT_TRUE(with.seen(r, c));       // inside the polygon
  EXPECT_FALSE(without.seen(r, c));   // no points
  EXPECT_FALSE(with.interior(r, c));  // but no data of its own: never overrides
  EXPECT_TRUE(with.known(r, c));      // assessed from its (partial) rover disc
  ASSERT_TRUE(with.cell_of(2.5, 0.5, r, c));  // next to the hole, with data
  EXPECT_TRUE(with.interior(r, c));
  EXPECT_FALSE(without.interior(r, c));  // without the polygon the hole is an FOV edge
}

TEST(SectorPolygon, IsARingSectorInsideTheArcs) {
  const auto poly = sector_polygon({1.0, 2.0}, math::kHalfPi, math::deg_to_rad(30.0), 1.0, 4.0, 8);
  ASSERT_EQ(poly.size(), 18U);
  for (const math::Vec2& v : poly) {
    const double r = std::hypot(v.x() - 1.0, v.y() - 2.0);
    EXPECT_TRUE(std::fabs(r - 1.0) < 1e-12 || std::fabs(r - 4.0) < 1e-12);
    EXPECT_LE(std::fabs(std::atan2(v.y() - 2.0, v.x() - 1.0) - math::kHalfPi),
              math::deg_to_rad(30.0) + 1e-12);
  }
}

TEST(ToSiteFrame, AppliesThePose) {
  const math::Pose3 X = rover_pose(10.0, -2.0, 1.5, math::kHalfPi);
  const std::vector<math::Vec3> p_R = {{1.0, 0.0, -1.0}};
  const auto p_S = to_site_frame(X, p_R);
  ASSERT_EQ(p_S.size(), 1U);
  EXPECT_NEAR(p_S[0].x(), 10.0, 1e-12);
  EXPECT_NEAR(p_S[0].y(), -1.0, 1e-12);
  EXPECT_NEAR(p_S[0].z(), 0.5, 1e-12);
}

// ---- linear goodness and the reason -------------------------------------------------------------

TEST(GestaltFilters, TiltIsLinearBetweenItsLimits) {
  // A tilted plane, 360° view: every assessed cell reads the plane's tilt.
  for (const double tilt : {10.0, 15.0, 20.0, 22.5, 30.0, 35.0}) {
    Scene plane;
    plane.tilt_deg = tilt;
    GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
    assess(map, plane, panorama(0.0, 0.0), 0.0, 0.0, 0.0, {.spacing_m = 0.04});
    int r = 0;
    int c = 0;
    ASSERT_TRUE(map.cell_of(0.5, 0.5, r, c));
    ASSERT_TRUE(map.known(r, c));
    EXPECT_NEAR(map.assessment(r, c).tilt_deg, tilt, 0.01);  // points are quantised to 1 mm
    const double expected = std::clamp(std::floor(255.0 * (30.0 - tilt) / 15.0), 0.0, 255.0);
    EXPECT_NEAR(map.goodness(r, c), tilt <= 15.0 ? 255.0 : expected, 1.0) << tilt;
    EXPECT_EQ(map.reason(r, c), tilt <= 15.0 ? Reason::none : Reason::tilt);
  }
}

// One stray stereo point 1 m above flat ground is no step when the cell's elevation is capped
// by its second-highest point (nav.step_support_points 2), and is one with the extremes (1);
// two points up there are a step either way (a real rock tip).
TEST(GestaltFilters, OneStrayPointIsNoStepButTwoAre) {
  const HeightFn flat = [](double, double) { return 0.0; };
  const auto ground = sample(flat, panorama(0.0, 0.0), {.spacing_m = 0.04});
  for (const int support : {1, 2}) {
    for (const int stray : {1, 2}) {
      GestaltParams p = spirit_gestalt();
      p.step_support_points = support;
      GestaltMap map = GestaltMap::create(p).value();
      std::vector<math::Vec3> pts = ground;
      for (int k = 0; k < stray; ++k) pts.emplace_back(1.51 + 0.02 * k, 0.51, 1.0);
      ASSERT_TRUE(map.update({.X_SR = rover_pose(0, 0, 0, 0), .p_S = pts, .fov_S = {}}).has_value());
      int r = 0;
      int c = 0;
      ASSERT_TRUE(map.cell_of(1.5, 0.5, r, c));
      ASSERT_TRUE(map.known(r, c));
      const bool step = support == 1 || stray == 2;
      EXPECT_EQ(map.goodness(r, c) < 128, step) << "support " << support << ", stray " << stray;
      if (!step) {
        EXPECT_EQ(map.goodness(r, c), 255) << "support " << support << ", stray " << stray;
      }
    }
  }
}

TEST(GestaltFilters, RoughnessIsThePlaneResidualAlongTheNormal) {
  // Corrugated ground: z = A sin(2π x / λ) with λ = 0.4 m: RMS residual A/√2 about the plane.
  for (const double amplitude : {0.02, 0.10, 0.20}) {
    GestaltParams p = spirit_gestalt();
    p.step_max_m = 1.0;  // let roughness alone decide
    p.step_min_m = 0.9;
    GestaltMap map = GestaltMap::create(p).value();
    const HeightFn h = [amplitude](double x, double) { return amplitude * std::sin(math::kTwoPi * x / 0.4); };
    const auto pts = sample(h, panorama(0.0, 0.0), {.spacing_m = 0.02});
    ASSERT_TRUE(map.update({.X_SR = rover_pose(0, 0, 0, 0), .p_S = pts, .fov_S = {}}).has_value());
    int r = 0;
    int c = 0;
    ASSERT_TRUE(map.cell_of(0.1, 0.1, r, c));
    EXPECT_NEAR(map.assessment(r, c).rough_m, amplitude / std::sqrt(2.0), 0.1 * amplitude) << amplitude;
    EXPECT_EQ(map.reason(r, c), amplitude / std::sqrt(2.0) <= 0.05 ? Reason::none : Reason::rough);
  }
}

// ---- obstacle votes and unknown terrain ----------------------------------------------------------

kernel::GoodnessMap uniform_map(double x0, double y0, int side, bool known, std::uint8_t g) {
  kernel::GoodnessMap m;
  m.origin_x_m = x0;
  m.origin_y_m = y0;
  m.cell_m = 0.2;
  m.rows = m.cols = static_cast<std::uint16_t>(side);
  for (std::size_t r = 0; r < m.rows; ++r) {
    for (std::size_t c = 0; c < m.cols; ++c) {
      if (known) m.set(r, c, g);
    }
  }
  return m;
}

// Perfect where the cell centre is within radius_m of the origin, unknown elsewhere.
kernel::GoodnessMap known_within(double radius_m) {
  kernel::GoodnessMap m = uniform_map(-5.0, -5.0, 50, false, 0);
  for (std::size_t r = 0; r < m.rows; ++r) {
    for (std::size_t c = 0; c < m.cols; ++c) {
      const double x = -5.0 + (static_cast<double>(c) + 0.5) * 0.2;
      const double y = -5.0 + (static_cast<double>(r) + 0.5) * 0.2;
      if (std::hypot(x, y) <= radius_m) m.set(r, c, 255);
    }
  }
  return m;
}

TEST(ObstacleVotes, AllUnknownBlocksEverything) {
  const NavParams nav = spirit_nav();
  const auto v = obstacle_votes(uniform_map(-5.0, -5.0, 50, false, 0), {}, nav, spirit_votes());
  ASSERT_TRUE(v.has_value());
  ASSERT_EQ(v->votes.size(), static_cast<std::size_t>(candidate_count(nav)));
  for (std::size_t i = 0; i < v->votes.size(); ++i) {
    EXPECT_EQ(v->votes[i], 0.0);
    EXPECT_EQ(v->detail[i].gate, kernel::GateResult::unknown_terrain);
  }
}

TEST(ObstacleVotes, AllPerfectVotesOneAndProvesAllSafe) {
  const NavParams nav = spirit_nav();
  const ObstacleVoteParams vp = spirit_votes();
  const auto v = obstacle_votes(uniform_map(-5.0, -5.0, 50, true, 255), {}, nav, vp);
  ASSERT_TRUE(v.has_value());
  for (const double x : v->votes) EXPECT_EQ(x, 1.0);
  EXPECT_TRUE(proves_all_safe(*v, nav, vp));
  // Goodness 200 everywhere: votes 200/255, still proven safe (above the kernel's threshold).
  const auto w = obstacle_votes(uniform_map(-5.0, -5.0, 50, true, 200), {}, nav, vp);
  ASSERT_TRUE(w.has_value());
  for (const double x : w->votes) EXPECT_DOUBLE_EQ(x, 200.0 / 255.0);
  EXPECT_TRUE(proves_all_safe(*w, nav, vp));
  // Goodness 100: the kernel would veto every step.
  const auto b = obstacle_votes(uniform_map(-5.0, -5.0, 50, true, 100), {}, nav, vp);
  ASSERT_TRUE(b.has_value());
  for (const double x : b->votes) EXPECT_EQ(x, 0.0);
  EXPECT_FALSE(proves_all_safe(*b, nav, vp));
}

TEST(ObstacleVotes, UnknownBeyondTheStepCostsPreferenceUnderTheStepBlocks) {
  const NavParams nav = spirit_nav();
  const ObstacleVoteParams vp = spirit_votes();
  // Known (perfect) only within 1.5 m of the rover: every 1 m step is known, the 3 m look-ahead
  // is not.
  const kernel::GoodnessMap m = known_within(1.5);
  const auto v = obstacle_votes(m, {}, nav, vp);
  ASSERT_TRUE(v.has_value());
  for (int i = 0; i < nav.arc_count + nav.point_turns; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_EQ(v->detail[k].gate, kernel::GateResult::clear) << i;
    EXPECT_GT(v->detail[k].ahead_unknown, 0) << i;
    EXPECT_DOUBLE_EQ(v->votes[k], vp.unknown_vote) << i;
  }
  EXPECT_FALSE(proves_all_safe(*v, nav, vp));  // the look-ahead is not known

  // Known only within 0.6 m: every arc's step reaches the unknown and blocks; point turns (the
  // rover's own cell) are still possible.
  const auto n = obstacle_votes(known_within(0.6), {}, nav, vp);
  ASSERT_TRUE(n.has_value());
  for (int i = 0; i < nav.arc_count; ++i) EXPECT_EQ(n->votes[static_cast<std::size_t>(i)], 0.0);
  for (int j = 0; j < nav.point_turns; ++j) {
    EXPECT_DOUBLE_EQ(n->votes[static_cast<std::size_t>(nav.arc_count + j)], vp.unknown_vote);
  }

  // With a lower unknown vote than the threshold, unknown terrain ahead blocks as well (the
  // back-ups have no look-ahead: their 1 m is known and perfect).
  ObstacleVoteParams strict = vp;
  strict.unknown_vote = 0.2;
  const auto s = obstacle_votes(m, {}, nav, strict);
  ASSERT_TRUE(s.has_value());
  for (int i = 0; i < candidate_count(nav); ++i) {
    const bool backup = candidate(nav, i).kind == CandidateKind::backup;
    EXPECT_EQ(s->votes[static_cast<std::size_t>(i)], backup ? 1.0 : 0.0) << i;
  }
}

TEST(ObstacleVotes, AnObstacleAheadVotesTheArcsThroughItDown) {
  const NavParams nav = spirit_nav();
  const ObstacleVoteParams vp = spirit_votes();
  // Perfect ground with one red cell 2.5 m straight ahead (a C-space map: the cell is the
  // rover centre's forbidden spot).
  kernel::GoodnessMap m = uniform_map(-5.0, -5.0, 50, true, 255);
  m.set(25, 37, 0);  // x ∈ [2.4, 2.6), y ∈ [0, 0.2)
  const auto v = obstacle_votes(m, {.x_m = 0.0, .y_m = 0.1, .heading_rad = 0.0}, nav, vp);
  ASSERT_TRUE(v.has_value());
  const int straight = (nav.arc_count - 1) / 2;
  EXPECT_EQ(v->votes[static_cast<std::size_t>(straight)], 0.0);
  EXPECT_EQ(v->detail[static_cast<std::size_t>(straight)].ahead_min_goodness, 0);
  EXPECT_EQ(v->detail[static_cast<std::size_t>(straight)].gate, kernel::GateResult::clear);
  EXPECT_EQ(v->votes[0], 1.0);  // the tightest right arc never gets there
  EXPECT_FALSE(proves_all_safe(*v, nav, vp));
  // Bad inputs.
  NavParams bad = nav;
  bad.arc_count = 2;
  EXPECT_EQ(obstacle_votes(m, {}, bad, vp).error(), PathError::bad_params);
  EXPECT_EQ(obstacle_votes(m, {.x_m = std::nan(""), .y_m = 0.0, .heading_rad = 0.0}, nav, vp).error(),
            PathError::bad_query);
  kernel::GoodnessMap broken = m;
  broken.rows = 0;
  const auto b = obstacle_votes(broken, {}, nav, vp);
  ASSERT_TRUE(b.has_value());
  for (const double x : b->votes) EXPECT_EQ(x, 0.0);
}

}  // namespace
}  // namespace mer::autonomy::testing
