// GESTALT on the paper's cases (§5 "Terrain Assessment", "Robust Terrain Assessment"), each a
// synthetic scene sampled into a dense point cloud from what a camera could see: a 35 cm rock
// ahead (Figure 3), a tall thin rock, a pitcher's mound, a 10 cm rock beside a 10 cm ditch,
// an obstacle at the edge of the field of view, one leaving it, and a wall of rocks.
// Where a rule exists to fix a failure the paper describes, the test also shows the failure
// with the rule switched off, so it can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "gestalt_fixture.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::autonomy::testing {
namespace {

constexpr double kRoverRadius = 1.3;
constexpr std::uint8_t kKernelThreshold = 128;  // the kernel's goodness_threshold default

double distance(const math::Vec2& a, double x, double y) { return std::hypot(a.x() - x, a.y() - y); }

Scene rock_at(double x, double y, double radius, double height, Shape shape = Shape::dome) {
  Scene s;
  s.rocks.push_back({.x_m = x, .y_m = y, .radius_m = radius, .height_m = height, .shape = shape});
  return s;
}

// ---- a 35 cm rock straight ahead (Figure 3) -------------------------------------------------

TEST(GestaltScene, LoneRockMarksARoverSizedDisc) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  const Scene scene = rock_at(3.0, 0.1, 0.25, 0.35);
  assess(map, scene, hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
  int red = 0;
  int checked_far = 0;
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) {
      if (!map.known(r, c)) continue;
      const double d = distance(map.cell_centre(r, c), 3.0, 0.1);
      if (d <= kRoverRadius - 0.05) {
        EXPECT_EQ(map.goodness(r, c), 0) << "d=" << d;
        EXPECT_EQ(map.reason(r, c), Reason::step);
      }
      if (d >= kRoverRadius + 0.25 + 0.3) {  // beyond rover radius + rock radius + a cell or so
        EXPECT_EQ(map.goodness(r, c), 255) << "d=" << d;
        ++checked_far;
      }
      if (map.goodness(r, c) == 0) ++red;
    }
  }
  // The disc: π (1.3 + 0.25)² / 0.04 m² ≈ 189 cells; the rock itself covers about 5.
  EXPECT_GT(red, 150);
  EXPECT_LT(red, 230);
  EXPECT_GT(checked_far, 500);
}

TEST(GestaltScene, RockAheadStraightArcVotedDownCurvedArcChosen) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  const Scene scene = rock_at(3.0, 0.1, 0.25, 0.35);
  assess(map, scene, hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
  const kernel::GoodnessMap snapshot = map.snapshot();
  const NavParams nav = spirit_nav();
  const ObstacleVoteParams vp = spirit_votes();
  const kernel::Pose2 X_SR{};
  const auto votes = obstacle_votes(snapshot, X_SR, nav, vp);
  ASSERT_TRUE(votes.has_value());
  const int straight = (nav.arc_count - 1) / 2;
  EXPECT_EQ(votes->votes[static_cast<std::size_t>(straight)], 0.0);
  // The straight step itself is clear (the red disc starts 1.45 m ahead): the look-ahead is
  // what votes it down, as in Figure 3.
  EXPECT_EQ(votes->detail[static_cast<std::size_t>(straight)].gate, kernel::GateResult::clear);

  const auto choice = select_path({.X_SR = X_SR, .goal_S = {.x_m = 8.0, .y_m = 0.1}, .params = nav},
                                  votes->votes);
  ASSERT_TRUE(choice.has_value());
  ASSERT_FALSE(choice->no_path);
  const Candidate chosen = candidate(nav, choice->candidate);
  ASSERT_EQ(chosen.kind, CandidateKind::arc);
  EXPECT_NE(chosen.primitive.curvature_per_m, 0.0);
  EXPECT_GE(votes->votes[static_cast<std::size_t>(choice->candidate)], 0.9);  // a green path
  // Its whole look-ahead keeps the rover disc off the rock.
  const kernel::SweptPath ahead = kernel::swept_path(
      X_SR, kernel::Primitive::arc(chosen.primitive.curvature_per_m, vp.lookahead_m));
  EXPECT_GE(kernel::distance_lower_bound(ahead, 3.0, 0.1), kRoverRadius);
  // And the kernel admits its step on the very same snapshot.
  EXPECT_EQ(kernel::check_goodness(kernel::swept_path(X_SR, choice->primitive), snapshot, true,
                                   vp.limits),
            kernel::GateResult::clear);
}

// ---- a tall thin rock: 12 cm wide, 45 cm high, on a cell corner (split over four cells) ------

TEST(GestaltScene, TallThinRockFoundByMeanPlusKSigma) {
  const Scene scene = rock_at(3.0, 0.0, 0.06, 0.45, Shape::block);
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  assess(map, scene, hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
  EXPECT_LT(goodness_at(map, 3.0, 0.0), 16);  // an obstacle to the gate (threshold 128)
  EXPECT_LT(goodness_at(map, 2.0, 0.0), 16);  // a metre off: still under the rover disc
  int r = 0;
  int c = 0;
  ASSERT_TRUE(map.cell_of(2.95, 0.05, r, c));
  EXPECT_EQ(map.reason(r, c), Reason::step);

  // The same rock with the cell mean alone (k = 0): each quarter of it barely moves its cell's
  // mean, and the rock is missed — the failure the paper's field tests found.
  GestaltParams mean_only = spirit_gestalt();
  mean_only.step_sigma_k = 0.0;
  GestaltMap blind = GestaltMap::create(mean_only).value();
  assess(blind, scene, hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
  EXPECT_GE(goodness_at(blind, 3.0, 0.0), 200);
}

// ---- a pitcher's mound: 30 cm high over 5 m (the sim's cosine hill) --------------------------

sim::Terrain mound_terrain() {
  sim::TerrainSpec spec;
  spec.origin_x_m = -6.0;
  spec.origin_y_m = -6.0;
  spec.size_x_m = 16.0;
  spec.size_y_m = 12.0;
  spec.resolution_m = 0.05;
  spec.hills = {{.x_m = 3.0, .y_m = 0.0, .radius_m = 2.5, .height_m = 0.3}};
  return sim::generate_terrain(spec, 1).value();
}

TEST(GestaltScene, PitchersMoundIsClimbable) {
  const sim::Terrain terrain = mound_terrain();
  const HeightFn h = height_of(terrain);
  const View view = hazcam(0.0, 0.0, 0.0);
  const auto points = sample(h, view, {.spacing_m = 0.02, .noise_m = 0.005, .seed = 2});
  const auto update = [&](const GestaltParams& p) {
    GestaltMap map = GestaltMap::create(p).value();
    EXPECT_TRUE(map.update({.X_SR = rover_pose(0.0, 0.0, 0.0, 0.0), .p_S = points, .fov_S = {}}).has_value());
    return map;
  };
  const GestaltMap map = update(spirit_gestalt());
  int assessed_on_mound = 0;
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) {
      if (!map.known(r, c)) continue;
      EXPECT_GE(map.goodness(r, c), 200) << map.cell_centre(r, c).transpose();
      if (distance(map.cell_centre(r, c), 3.0, 0.0) < 2.5) ++assessed_on_mound;
    }
  }
  EXPECT_GT(assessed_on_mound, 200);
  // Straight over the top is the best path.
  const auto votes = obstacle_votes(map.snapshot(), {}, spirit_nav(), spirit_votes());
  ASSERT_TRUE(votes.has_value());
  EXPECT_GE(votes->votes[static_cast<std::size_t>((spirit_nav().arc_count - 1) / 2)], 0.78);

  // The primary-mission software looked for steps anywhere in the rover disc (WEB disc = rover
  // disc): the flat/hill transition then reads as a step, and the kernel would veto the mound.
  // (With the ramp ending at the 20 cm limit, goodness 0 there, as a cautious primary-mission
  // setting would have it: the ramp that puts the gate's threshold at 20 cm lets the 18 cm
  // reading pass, so the contrast is shown in steps below as well.)
  GestaltParams primary = spirit_gestalt();
  primary.web_disc_radius_m = primary.rover_disc_radius_m;
  primary.step_max_m = 0.20;
  const GestaltMap old = update(primary);
  int vetoed = 0;
  for (int r = 0; r < old.side(); ++r) {
    for (int c = 0; c < old.side(); ++c) {
      if (old.known(r, c) && old.goodness(r, c) < kKernelThreshold) ++vetoed;
    }
  }
  EXPECT_GT(vetoed, 10);
  // The same reading in numbers: the primary rule's largest step (18 cm) sits at the paper's
  // 20 cm limit, the Extended Mission rule's below nav.step_min_m (perfect ground).
  const auto worst_step = [](const GestaltMap& m) {
    double worst = 0.0;
    for (int r = 0; r < m.side(); ++r) {
      for (int c = 0; c < m.side(); ++c) {
        if (m.assessment(r, c).assessed) worst = std::max(worst, m.assessment(r, c).step_m);
      }
    }
    return worst;
  };
  EXPECT_GT(worst_step(old), 0.15);
  EXPECT_LT(worst_step(map), spirit_gestalt().step_min_m);
}

// ---- a 10 cm rock 0.8 m from a 10 cm ditch: a "dispersed" obstacle (layered maps) ------------

TEST(GestaltScene, RockBesideDitchIsAnObstacleFoundOnlyInTheHigherLayers) {
  Scene both;
  both.rocks.push_back({.x_m = 2.6, .y_m = -0.4, .radius_m = 0.15, .height_m = 0.10, .shape = Shape::block});
  both.rocks.push_back({.x_m = 2.6, .y_m = 0.4, .radius_m = 0.15, .height_m = -0.10, .shape = Shape::block});
  Scene rock_only;
  rock_only.rocks = {both.rocks[0]};
  Scene ditch_only;
  ditch_only.rocks = {both.rocks[1]};

  for (const Scene* alone : {&rock_only, &ditch_only}) {
    GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
    assess(map, *alone, panorama(0.0, 0.0), 0.0, 0.0, 0.0);
    for (int r = 0; r < map.side(); ++r) {
      for (int c = 0; c < map.side(); ++c) {
        if (map.known(r, c)) {
          EXPECT_GE(map.goodness(r, c), kKernelThreshold);
        }
      }
    }
  }

  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  assess(map, both, panorama(0.0, 0.0), 0.0, 0.0, 0.0);
  EXPECT_LT(goodness_at(map, 2.6, 0.0), kKernelThreshold);  // between them: a 20 cm step
  int r = 0;
  int c = 0;
  ASSERT_TRUE(map.cell_of(2.6, 0.0, r, c));
  EXPECT_EQ(map.reason(r, c), Reason::step);
  // Layer 0 shrinks blobs by 6 cells: this one (a few cells across) vanishes there; layer 6
  // keeps it. A 35 cm rock's rover-sized disc survives in layer 0 as a point and grows back.
  EXPECT_GE(map.layer_goodness(0, r, c), kKernelThreshold);
  EXPECT_LT(map.layer_goodness(6, r, c), kKernelThreshold);

  GestaltMap rock = GestaltMap::create(spirit_gestalt()).value();
  assess(rock, rock_at(2.6, 0.0, 0.25, 0.35), panorama(0.0, 0.0), 0.0, 0.0, 0.0);
  ASSERT_TRUE(rock.cell_of(2.6, 0.0, r, c));
  EXPECT_EQ(rock.layer_goodness(0, r, c), 0);
  ASSERT_TRUE(rock.cell_of(2.6 + 1.0, 0.0, r, c));
  EXPECT_EQ(rock.layer_goodness(0, r, c), 0);  // grown back to (nearly) the rover disc
}

// ---- an obstacle seen only at the edge of the field of view (clipping) ------------------------

// A view from the rover at the origin whose left FOV edge passes `inside_m` inside the rim of a
// rock at (x, y) with radius `radius`.
View grazing_view(double x, double y, double radius, double inside_m) {
  View v = hazcam(0.0, 0.0, 0.0);
  const double dx = x - v.p_S.x();
  const double dy = y - v.p_S.y();
  const double bearing = std::atan2(dy, dx);
  const double half_width = std::asin((radius - inside_m) / std::hypot(dx, dy));
  v.heading_rad = bearing - half_width - v.half_fov_rad;  // left edge at bearing − half_width
  return v;
}

TEST(GestaltScene, ObstacleAtTheFieldOfViewEdgeIsKeptByClipping) {
  const Scene scene = rock_at(3.0, 1.0, 0.25, 0.35);
  const auto run = [&](double fov_edge_m) {
    GestaltParams p = spirit_gestalt();
    p.layers = 1;  // clipping alone
    p.fov_edge_m = fov_edge_m;
    GestaltMap map = GestaltMap::create(p).value();
    assess(map, scene, hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0);  // rock in full view
    EXPECT_EQ(goodness_at(map, 3.0, 1.0), 0);
    // Same stop, a view that shows only a 2 cm sliver of the rock's rim (at most 14 cm high).
    assess(map, scene, grazing_view(3.0, 1.0, 0.25, 0.02), 0.0, 0.0, 0.0);
    int max_goodness = 0;
    for (double dx = -0.2; dx <= 0.21; dx += 0.2) {
      for (double dy = -0.2; dy <= 0.21; dy += 0.2) {
        max_goodness = std::max(max_goodness, goodness_at(map, 3.0 + dx, 1.0 + dy));
      }
    }
    return max_goodness;
  };
  EXPECT_EQ(run(0.4), 0);                  // the rock's cells stay obstacles
  EXPECT_GE(run(0.0), kKernelThreshold);   // without the band, the sliver overrides them
}

// ---- an obstacle that leaves the field of view (layered maps) --------------------------------

TEST(GestaltScene, ObstacleLeavingTheFieldOfViewIsNotForgotten) {
  const Scene scene = rock_at(2.5, 1.5, 0.25, 0.35);
  const auto run = [&](int layers, int& interior_red_cells) {
    GestaltParams p = spirit_gestalt();
    p.layers = layers;
    GestaltMap map = GestaltMap::create(p).value();
    assess(map, scene, hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
    std::vector<std::uint8_t> red(static_cast<std::size_t>(map.side() * map.side()), 0);
    for (int r = 0; r < map.side(); ++r) {
      for (int c = 0; c < map.side(); ++c) {
        red[static_cast<std::size_t>(r * map.side() + c)] = map.known(r, c) && map.goodness(r, c) == 0;
      }
    }
    // 1.5 m on, straight: the rock is now 72° off the camera axis, out of view; its disc is not.
    assess(map, scene, hazcam(1.5, 0.0, 0.0), 1.5, 0.0, 0.0);
    int worst = 0;
    interior_red_cells = 0;
    for (int r = 0; r < map.side(); ++r) {
      for (int c = 0; c < map.side(); ++c) {
        // The window moved 7 cells (1.5 m / 0.2 m, rounded to the rover's cell).
        const int c_before = c + 7;
        if (c_before >= map.side() || red[static_cast<std::size_t>(r * map.side() + c_before)] == 0) continue;
        // Cells the rover disc would really put over the rock (its centre within 1.3 m of the
        // rock's edge, less a cell for the digital rim).
        if (!map.interior(r, c) || distance(map.cell_centre(r, c), 2.5, 1.5) > 0.25 + 1.3 - 0.05) continue;
        ++interior_red_cells;
        worst = std::max(worst, static_cast<int>(map.goodness(r, c)));
      }
    }
    return worst;
  };
  int cells = 0;
  EXPECT_LT(run(kLayerCount, cells), kKernelThreshold);
  EXPECT_GT(cells, 20);  // red cells the second view overrode (its partial discs miss the rock)
  EXPECT_GE(run(1, cells), kKernelThreshold);  // layer 6 alone: "steer back directly into it"
}

// ---- a wall of rocks --------------------------------------------------------------------------

Scene ring_of_rocks(double radius_m) {
  Scene s;
  const int n = static_cast<int>(std::ceil(math::kTwoPi * radius_m / 0.35));
  for (int i = 0; i < n; ++i) {
    const double a = math::kTwoPi * i / n;
    s.rocks.push_back({.x_m = radius_m * std::cos(a), .y_m = radius_m * std::sin(a),
                       .radius_m = 0.15, .height_m = 0.3, .shape = Shape::block});
  }
  return s;
}

Scene wall_ahead(double x_m) {
  Scene s;
  for (double y = -4.5; y <= 4.5; y += 0.3) {
    s.rocks.push_back({.x_m = x_m, .y_m = y, .radius_m = 0.15, .height_m = 0.3, .shape = Shape::block});
  }
  return s;
}

// Every candidate with a vote passes the kernel's gate on the snapshot it was voted on.
void expect_votes_agree_with_kernel(const ObstacleVotes& votes, const kernel::GoodnessMap& map,
                                    const kernel::Pose2& X_SR, const NavParams& nav,
                                    const ObstacleVoteParams& vp) {
  for (int i = 0; i < candidate_count(nav); ++i) {
    if (votes.votes[static_cast<std::size_t>(i)] == 0.0) continue;
    EXPECT_EQ(kernel::check_goodness(kernel::swept_path(X_SR, candidate(nav, i).primitive), map,
                                     true, vp.limits),
              kernel::GateResult::clear)
        << "candidate " << i;
  }
}

TEST(GestaltScene, BoxedInByRocksIsNoPath) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  assess(map, ring_of_rocks(2.2), panorama(0.0, 0.0), 0.0, 0.0, 0.0);
  const NavParams nav = spirit_nav();
  const auto votes = obstacle_votes(map.snapshot(), {}, nav, spirit_votes());
  ASSERT_TRUE(votes.has_value());
  for (const double v : votes->votes) EXPECT_EQ(v, 0.0);
  const auto choice = select_path({.X_SR = {}, .goal_S = {.x_m = 8.0, .y_m = 0.0}, .params = nav}, votes->votes);
  ASSERT_TRUE(choice.has_value());
  EXPECT_TRUE(choice->no_path);
}

TEST(GestaltScene, WallAheadIsNoPathWithoutPointTurnsAndATurnWithThem) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  assess(map, wall_ahead(1.8), hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0);
  const kernel::GoodnessMap snapshot = map.snapshot();
  const ObstacleVoteParams vp = spirit_votes();
  const Point2 goal{.x_m = 6.0, .y_m = 0.0};

  NavParams no_turns = spirit_nav();
  no_turns.point_turns = 0;  // Table 3: 0–46 point turns enabled
  const auto v0 = obstacle_votes(snapshot, {}, no_turns, vp);
  ASSERT_TRUE(v0.has_value());
  for (int i = 0; i < no_turns.arc_count; ++i) EXPECT_EQ(v0->votes[static_cast<std::size_t>(i)], 0.0);
  const auto c0 = select_path({.X_SR = {}, .goal_S = goal, .params = no_turns}, v0->votes);
  ASSERT_TRUE(c0.has_value());
  EXPECT_TRUE(c0->no_path);
  expect_votes_agree_with_kernel(*v0, snapshot, {}, no_turns, vp);

  // With point turns, the rover may turn in place (its own cell is safe) toward terrain it has
  // not seen — at the unknown vote — and image again: the documented rule.
  const NavParams nav = spirit_nav();
  const auto v1 = obstacle_votes(snapshot, {}, nav, vp);
  ASSERT_TRUE(v1.has_value());
  const auto c1 = select_path({.X_SR = {}, .goal_S = goal, .params = nav}, v1->votes);
  ASSERT_TRUE(c1.has_value());
  ASSERT_FALSE(c1->no_path);
  EXPECT_EQ(candidate(nav, c1->candidate).kind, CandidateKind::point_turn);
  EXPECT_LE(c1->vote, vp.unknown_vote);
  expect_votes_agree_with_kernel(*v1, snapshot, {}, nav, vp);
}

// ---- skipping an assessment (the Extended Mission change) -------------------------------------

TEST(GestaltScene, SkipOnlyWhenTheMapProvesEveryCandidateSafe) {
  const NavParams nav = spirit_nav();
  const ObstacleVoteParams vp = spirit_votes();
  Scene flat;
  // A panorama of flat ground: every step and every arc's look-ahead is known and perfect, at
  // the stop and half a metre on.
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  assess(map, flat, panorama(0.0, 0.0), 0.0, 0.0, 0.0, {.spacing_m = 0.04});
  map.move_to({0.5, 0.0, 0.0});
  const auto here = obstacle_votes(map.snapshot(), {.x_m = 0.5, .y_m = 0.0, .heading_rad = 0.0}, nav, vp);
  ASSERT_TRUE(here.has_value());
  EXPECT_TRUE(proves_all_safe(*here, nav, vp));
  map.note_skipped_assessment();
  EXPECT_EQ(map.skipped_assessments(), 1U);
  // A rock appears in the look-ahead of some arcs: no longer proven.
  GestaltMap rocky = GestaltMap::create(spirit_gestalt()).value();
  assess(rocky, rock_at(3.0, 0.1, 0.25, 0.35), panorama(0.0, 0.0), 0.0, 0.0, 0.0, {.spacing_m = 0.04});
  const auto near_rock = obstacle_votes(rocky.snapshot(), {}, nav, vp);
  ASSERT_TRUE(near_rock.has_value());
  EXPECT_FALSE(proves_all_safe(*near_rock, nav, vp));
  // One HAZCAM pair sees 120°: the tightest arcs' 3 m look-ahead leaves it, so a single forward
  // view never proves every path (skips need the memory of earlier views).
  GestaltMap forward = GestaltMap::create(spirit_gestalt()).value();
  assess(forward, flat, hazcam(0.0, 0.0, 0.0), 0.0, 0.0, 0.0, {.spacing_m = 0.04});
  const auto ahead = obstacle_votes(forward.snapshot(), {}, nav, vp);
  ASSERT_TRUE(ahead.has_value());
  EXPECT_FALSE(proves_all_safe(*ahead, nav, vp));
  EXPECT_EQ(ahead->votes[static_cast<std::size_t>((nav.arc_count - 1) / 2)], 1.0);  // straight: all seen
}

// ---- TURN_TO_A_ROCK's elevation max count -----------------------------------------------------

TEST(GestaltScene, ElevationMaxCountPeaksOnTheRock) {
  GestaltMap map = GestaltMap::create(spirit_gestalt()).value();
  assess(map, rock_at(2.5, 0.1, 0.25, 0.35), panorama(0.0, 0.0), 0.0, 0.0, 0.0);
  int best = 0;
  math::Vec2 where = math::Vec2::Zero();
  for (int r = 0; r < map.side(); ++r) {
    for (int c = 0; c < map.side(); ++c) {
      if (map.max_count(r, c) > best) {
        best = map.max_count(r, c);
        where = map.cell_centre(r, c);
      }
    }
  }
  EXPECT_LT(distance(where, 2.5, 0.1), 0.15);
  EXPECT_GE(best, 100);  // nearly every rover disc containing the rock's top (137 cells)
}

}  // namespace
}  // namespace mer::autonomy::testing
