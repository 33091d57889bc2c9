// The navigator's own rules (navigator.hpp), without images: the blind path, the driven-over and
// footprint rule for unknown cells, guarded motion's pass-through, and that whatever it proposes
// on a goodness map the kernel's gate admits on that very map. Images through the whole stack are
// the scenario tests' job (scenarios/autonav-*.yaml, tests/drive).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mer/autonomy/navigator.hpp"
#include "mer/kernel/params.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/registry.hpp"

namespace mer::autonomy {
namespace {

platform::ParamSet spirit() { return platform::ParamSet::for_profile(platform::Profile::spirit); }

platform::PlanRequest request(kernel::DrivingMode mode, double x, double y, double heading) {
  platform::PlanRequest r;
  r.pose = kernel::Pose2{x, y, heading};
  r.goal_x_m = 10.0;
  r.goal_y_m = 0.0;
  r.tolerance_m = 0.5;
  r.mode = mode;
  r.new_command = true;
  r.goal = kernel::GoToWaypointCmd{10.0, 0.0, 0.5, mode};
  return r;
}

kernel::Limits limits(const platform::ParamSet& p) { return kernel::make_limits(p.kernel()).limits; }

TEST(Navigator, BlindModeProposesWithoutAMap) {
  WaypointNavigator nav(spirit());
  const auto out = nav.plan(request(kernel::DrivingMode::blind_goto, 0, 0, 0), {}, {});
  ASSERT_EQ(out.verdict, platform::PlanVerdict::propose);
  EXPECT_EQ(out.map.rows, 0U);
  EXPECT_EQ(nav.stats().terrain_steps, 0U);
}

// Nothing seen yet: only the rover's own footprint (1.25 m × 1 m) reads known, at exactly the
// kernel's threshold; every other cell is unknown. Whatever is proposed, the gate clears it on the
// map that goes with it; an arc of a full step reaches beyond the footprint, so only a point turn
// (or nothing) can be proposed.
TEST(Navigator, UnknownTerrainIsKnownOnlyUnderTheRoverAndTheGateAgrees) {
  const platform::ParamSet p = spirit();
  WaypointNavigator nav(p);
  const auto out = nav.plan(request(kernel::DrivingMode::autonav, 0.3, -0.2, 0.5), {}, {});
  const kernel::GoodnessMap& map = out.map;
  ASSERT_GT(map.rows, 0U);
  const kernel::Limits lim = limits(p);
  int known = 0;
  for (std::size_t r = 0; r < map.rows; ++r) {
    for (std::size_t c = 0; c < map.cols; ++c) {
      if (!map.known(r, c)) continue;
      ++known;
      EXPECT_EQ(map.at(r, c), lim.goodness_threshold);
      const double dx = map.origin_x_m + (static_cast<double>(c) + 0.5) * map.cell_m - 0.3;
      const double dy = map.origin_y_m + (static_cast<double>(r) + 0.5) * map.cell_m + 0.2;
      const double along = std::cos(0.5) * dx + std::sin(0.5) * dy;
      const double across = -std::sin(0.5) * dx + std::cos(0.5) * dy;
      EXPECT_LE(std::fabs(along), 0.625 + 0.15) << r << "," << c;  // footprint, or the stop's own touched cells
      EXPECT_LE(std::fabs(across), 0.5 + 0.15) << r << "," << c;
    }
  }
  EXPECT_GT(known, 20);  // 1.25 × 1 m is about 30 cells
  if (out.verdict == platform::PlanVerdict::propose) {
    EXPECT_EQ(out.primitive.kind, kernel::PrimitiveKind::turn_in_place);
    EXPECT_EQ(kernel::check_goodness(kernel::swept_path(request(kernel::DrivingMode::autonav, 0.3, -0.2, 0.5).pose,
                                                        out.primitive),
                                     map, lim.unknown_vetoes, lim),
              kernel::GateResult::clear);
  }
  EXPECT_EQ(nav.stats().terrain_steps, 1U);
  EXPECT_EQ(nav.stats().skipped_assessments, 1U);  // a first plan without pairs plans on the map it has
}

// A stop the rover has planned from stays known after it moves on (the straight segment between
// stops too), so the cells it drove over never veto a step back.
TEST(Navigator, DrivenOverCellsStayKnown) {
  const platform::ParamSet p = spirit();
  WaypointNavigator nav(p);
  (void)nav.plan(request(kernel::DrivingMode::autonav, 0.0, 0.0, 0.0), {}, {});
  auto second = request(kernel::DrivingMode::autonav, 1.0, 0.0, 0.0);
  second.new_command = false;
  const auto out = nav.plan(second, {}, {});
  const kernel::GoodnessMap& map = out.map;
  for (const double x : {0.0, 0.5, 1.0, 1.5}) {  // the stops, the segment, the footprint now
    const auto c = static_cast<std::size_t>(std::floor((x - map.origin_x_m) / map.cell_m));
    const auto r = static_cast<std::size_t>(std::floor((0.0 - map.origin_y_m) / map.cell_m));
    EXPECT_TRUE(map.known(r, c)) << x;
  }
  const auto c = static_cast<std::size_t>(std::floor((3.0 - map.origin_x_m) / map.cell_m));
  const auto r = static_cast<std::size_t>(std::floor((0.0 - map.origin_y_m) / map.cell_m));
  EXPECT_FALSE(map.known(r, c));  // never seen, never driven
}

// Guarded motion: NAV proposes the ground's own step with the map, never another.
TEST(Navigator, GuardedStepIsProposedAsCommandedWithTheMap) {
  WaypointNavigator nav(spirit());
  auto req = request(kernel::DrivingMode::guarded, 0.0, 0.0, 0.0);
  req.new_command = false;
  req.directed = kernel::Primitive::arc(0.0, 1.0);
  const auto out = nav.plan(req, {}, {});
  ASSERT_EQ(out.verdict, platform::PlanVerdict::propose);
  EXPECT_EQ(out.primitive.length_m, 1.0);
  EXPECT_EQ(out.primitive.curvature_per_m, 0.0);
  EXPECT_EQ(out.candidate, -1);
  EXPECT_GT(out.map.rows, 0U);
  // On that map (nothing seen beyond the footprint) the kernel vetoes it: unknown terrain.
  const kernel::Limits lim = limits(spirit());
  EXPECT_NE(kernel::check_goodness(kernel::swept_path(req.pose, out.primitive), out.map, lim.unknown_vetoes, lim),
            kernel::GateResult::clear);
  EXPECT_EQ(nav.stats().guarded_checks, 1U);
}

// Terrain-assessment arcs are at most Table 3's max distance between image acquisitions.
TEST(Navigator, AutonavArcsAreBoundedByTheImageStep) {
  platform::ParamSet p = spirit();
  ASSERT_FALSE(p.set("max_image_step_m", 0.5).has_value());
  WaypointNavigator nav(p);
  const auto out = nav.plan(request(kernel::DrivingMode::autonav, 0, 0, 0), {}, {});
  for (const auto& prim : nav.last_drawing().candidates) {
    if (prim.kind == kernel::PrimitiveKind::arc && prim.length_m > 0.0) {
      EXPECT_LE(prim.length_m, 0.5);
    }
  }
  (void)out;
}

// The limit-cycle check (paper §5): standing still for nav.limit_cycle_steps steps forces a turn in
// place (45° left, then 90° right, ...) and restarts the window; once nav.limit_cycle_turns are
// used up, NO_PROGRESS ends the command. Zero turns: NO_PROGRESS at once, as before.
TEST(Navigator, LimitCycleForcesTurnsThenEndsWithNoProgress) {
  for (const int turns : {0, 2}) {
    platform::ParamSet p = spirit();
    ASSERT_FALSE(p.set("nav.limit_cycle_turns", turns).has_value());
    WaypointNavigator nav(p);
    nav.begin(kernel::GoToWaypointCmd{10.0, 0.0, 0.5, kernel::DrivingMode::blind_goto});
    std::vector<double> turned_deg;
    platform::PlanVerdict last = platform::PlanVerdict::propose;
    for (int step = 0; step < 40 && last != platform::PlanVerdict::no_progress; ++step) {
      const auto out = nav.plan(request(kernel::DrivingMode::autonav, 0, 0, 0), {}, {});
      last = out.verdict;
      if (out.verdict == platform::PlanVerdict::propose && out.candidate == -1) {
        ASSERT_EQ(out.primitive.kind, kernel::PrimitiveKind::turn_in_place);
        turned_deg.push_back(math::rad_to_deg(out.primitive.turn_rad));
      }
    }
    EXPECT_EQ(last, platform::PlanVerdict::no_progress) << turns;
    ASSERT_EQ(turned_deg.size(), static_cast<std::size_t>(turns));
    if (turns == 2) {
      EXPECT_NEAR(turned_deg[0], 45.0, 1e-9);
      EXPECT_NEAR(turned_deg[1], -90.0, 1e-9);
    }
    EXPECT_EQ(nav.stats().limit_cycle_turns, static_cast<std::uint64_t>(turns));
  }
}

}  // namespace
}  // namespace mer::autonomy
