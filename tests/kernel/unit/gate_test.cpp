// The predictive footprint gate on hand-made cases with known answers. The random differential
// test against FCL is in tests/kernel/fcl/.
// [KRN-GAT-001 keep-outs, KRN-GAT-002 goodness cells, KRN-GAT-003 unknown and off-map cells,
//  KRN-GAT-004 malformed snapshots, every legal map shape]
#include <gtest/gtest.h>

#include <cmath>

#include "kernel_harness.hpp"
#include "mer/kernel/gate.hpp"

namespace mer::kernel {
namespace {

using testing::deg;
using testing::uniform_map;

Limits defaults() { return make_limits(KernelParams::defaults()).limits; }

GateResult keepouts(const Pose2& from, const Primitive& p, Keepout z) {
  std::array<Keepout, kMaxKeepouts> zones{};
  zones[0] = z;
  return check_keepouts(swept_path(from, p), zones, 1, defaults());
}

TEST(Gate, StraightArcEndpointAndSweep) {
  const SweptPath path = swept_path(Pose2{1.0, 2.0, deg(90.0)}, Primitive::arc(0.0, 3.0));
  EXPECT_EQ(path.shape, SweptPath::Shape::segment);
  EXPECT_NEAR(path.x1_m, 1.0, 1e-12);
  EXPECT_NEAR(path.y1_m, 5.0, 1e-12);
  // Backing up goes the other way.
  const SweptPath back = swept_path(Pose2{0.0, 0.0, 0.0}, Primitive::arc(0.0, -2.0));
  EXPECT_NEAR(back.x1_m, -2.0, 1e-12);
}

TEST(Gate, QuarterCircleLeft) {
  // κ = +1: a left turn about (0, 1); a quarter circle ends at (1, 1) heading +y.
  const SweptPath path = swept_path(Pose2{0.0, 0.0, 0.0}, Primitive::arc(1.0, M_PI / 2.0));
  ASSERT_EQ(path.shape, SweptPath::Shape::arc);
  EXPECT_NEAR(path.cx_m, 0.0, 1e-12);
  EXPECT_NEAR(path.cy_m, 1.0, 1e-12);
  EXPECT_NEAR(path.x1_m, 1.0, 1e-12);
  EXPECT_NEAR(path.y1_m, 1.0, 1e-12);
  // The centre of the circle is exactly one radius from every point of the arc.
  EXPECT_NEAR(distance_lower_bound(path, 0.0, 1.0), 1.0, 1e-12);
  // A point outside the swept angle is as far as the nearer end point.
  EXPECT_NEAR(distance_lower_bound(path, -1.0, 1.0), std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(distance_lower_bound(path, 1.0, 3.0), 2.0, 1e-12);
}

TEST(Gate, KeepoutAheadVetoesBehindDoesNot) {
  const Pose2 o{0.0, 0.0, 0.0};
  // Disc radius 1.3 + margin 0.1 + zone 0.5 = 1.9 m reach.
  EXPECT_EQ(keepouts(o, Primitive::arc(0.0, 2.0), Keepout{3.8, 0.0, 0.5}), GateResult::keepout);
  EXPECT_EQ(keepouts(o, Primitive::arc(0.0, 2.0), Keepout{4.0, 0.0, 0.5}), GateResult::clear);
  EXPECT_EQ(keepouts(o, Primitive::arc(0.0, 2.0), Keepout{-2.0, 0.0, 0.5}), GateResult::clear);
  EXPECT_EQ(keepouts(o, Primitive::arc(0.0, -2.0), Keepout{-3.8, 0.0, 0.5}), GateResult::keepout);
  // Beside the path: 1.85 m to the side vetoes, 1.95 m does not.
  EXPECT_EQ(keepouts(o, Primitive::arc(0.0, 2.0), Keepout{1.0, 1.85, 0.5}), GateResult::keepout);
  EXPECT_EQ(keepouts(o, Primitive::arc(0.0, 2.0), Keepout{1.0, 1.95, 0.5}), GateResult::clear);
}

TEST(Gate, TurnInPlaceChecksTheDiscWhereItStands) {
  const Pose2 o{0.0, 0.0, 0.0};
  EXPECT_EQ(keepouts(o, Primitive::turn(deg(90.0)), Keepout{0.0, 1.8, 0.5}), GateResult::keepout);
  EXPECT_EQ(keepouts(o, Primitive::turn(deg(90.0)), Keepout{0.0, 2.0, 0.5}), GateResult::clear);
}

TEST(Gate, ZoneInsideATightArcsHollow) {
  // Half circle of radius 1 to the left: the zone at the centre is 1 m from every point.
  const Pose2 o{0.0, 0.0, 0.0};
  EXPECT_EQ(keepouts(o, Primitive::arc(1.0, M_PI), Keepout{0.0, 1.0, 0.1}), GateResult::keepout);
  // A zone 4 m behind the start, on the far side from the arc, is clear.
  EXPECT_EQ(keepouts(o, Primitive::arc(1.0, M_PI), Keepout{0.0, -3.0, 0.5}), GateResult::clear);
}

TEST(Gate, GoodnessMapObstacleOnThePath) {
  const Limits l = defaults();
  GoodnessMap m = uniform_map(255);
  const Pose2 o{0.0, 0.0, 0.0};
  const SweptPath path = swept_path(o, Primitive::arc(0.0, 1.0));
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::clear);
  // Cell containing (0.7, 0.05): col (0.7 + 6) / 0.2 = 33, row (0.05 + 6) / 0.2 = 30.
  m.set(30, 33, 10);
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::goodness);
  // Threshold is strict: a cell at exactly the threshold passes.
  m.set(30, 33, l.goodness_threshold);
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::clear);
  // Unknown: vetoes only where the mode needs known terrain.
  m.forget(30, 33);
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::unknown_terrain);
  EXPECT_EQ(check_goodness(path, m, false, l), GateResult::clear);
}

TEST(Gate, ObstacleTwoCellsAsideIsClear) {
  const Limits l = defaults();
  GoodnessMap m = uniform_map(255);
  m.set(33, 33, 0);  // y centre 0.7 m off a path along y = 0
  EXPECT_EQ(check_goodness(swept_path(Pose2{}, Primitive::arc(0.0, 1.0)), m, true, l),
            GateResult::clear);
}

TEST(Gate, LeavingTheSnapshotIsUnknown) {
  const Limits l = defaults();
  const GoodnessMap m = uniform_map(255);  // covers [-6, 6] m
  const SweptPath path = swept_path(Pose2{5.0, 0.0, 0.0}, Primitive::arc(0.0, 2.0));
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::unknown_terrain);
  EXPECT_EQ(check_goodness(path, m, false, l), GateResult::clear);
}

TEST(Gate, MalformedMapsAreRejected) {
  const Limits l = defaults();
  const SweptPath path = swept_path(Pose2{}, Primitive::arc(0.0, 1.0));
  GoodnessMap m = uniform_map(255);
  m.cell_m = 0.0;
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::bad_map);
  m = uniform_map(255);
  m.cols = 65;
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::bad_map);
  m = uniform_map(255);
  m.origin_x_m = std::nan("");
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::bad_map);
  // Found by the fuzzer: a denormal cell size made 1/cell infinite and a NaN cell index.
  m = uniform_map(255);
  m.cell_m = 4.9e-324;
  EXPECT_EQ(check_goodness(path, m, true, l), GateResult::bad_map);
  m.cell_m = kMapMinCell_m;
  EXPECT_NE(check_goodness(path, m, true, l), GateResult::bad_map);
}

// Every legal snapshot shape — rows and cols independently 1 … 64 — with the rover at the map's
// centre and straight paths toward each of the four edges: one that leaves the map (unknown
// terrain where the mode requires known terrain, clear where not), one that stops 0.3 m short
// of the edge (clear), and a bad cell on the edge the path reaches (goodness, which outranks
// unknown). A gate that mixed up rows (y) and columns (x) passes every square map.
TEST(Gate, EveryLegalMapShapeTowardEveryEdge) {
  const Limits l = defaults();
  constexpr double kCell = 0.2;
  std::size_t checks = 0;
  for (std::uint16_t rows = 1; rows <= kMapMaxSide; ++rows) {
    for (std::uint16_t cols = 1; cols <= kMapMaxSide; ++cols) {
      GoodnessMap m = uniform_map(255, 0.0, 0.0, cols, rows, kCell);
      const double w = cols * kCell;
      const double h = rows * kCell;
      const Pose2 centre{w / 2.0, h / 2.0, 0.0};
      struct Edge {
        double heading, to_edge, across;  // across: half the map's extent across the path
        std::size_t row, col;             // the edge cell on the path
      };
      const std::size_t rc = rows / 2U;
      const std::size_t cc = cols / 2U;
      const std::array<Edge, 4> edges = {{{0.0, w / 2.0, h / 2.0, rc, cols - 1U},
                                          {M_PI, w / 2.0, h / 2.0, rc, 0U},
                                          {M_PI / 2.0, h / 2.0, w / 2.0, rows - 1U, cc},
                                          {-M_PI / 2.0, h / 2.0, w / 2.0, 0U, cc}}};
      for (const Edge& e : edges) {
        SCOPED_TRACE(::testing::Message() << rows << " x " << cols << " heading " << e.heading);
        const Pose2 from{centre.x_m, centre.y_m, e.heading};
        const SweptPath out = swept_path(from, Primitive::arc(0.0, e.to_edge + 0.15));
        ASSERT_EQ(check_goodness(out, m, true, l), GateResult::unknown_terrain);
        ASSERT_EQ(check_goodness(out, m, false, l), GateResult::clear);
        // Clear only with room on every side: the gate counts a cell as touched within half a
        // cell diagonal (0.14 m) of the path, so a path closer than that to any edge leaves.
        if (e.to_edge > 0.45 && e.across >= 0.2) {
          const SweptPath in = swept_path(from, Primitive::arc(0.0, e.to_edge - 0.3));
          ASSERT_EQ(check_goodness(in, m, true, l), GateResult::clear);
        }
        GoodnessMap bad = m;
        bad.set(e.row, e.col, 0);
        ASSERT_EQ(check_goodness(out, bad, true, l), GateResult::goodness);
        ASSERT_EQ(check_goodness(out, bad, false, l), GateResult::goodness);
        checks += 5;
      }
    }
  }
  EXPECT_GT(checks, 4096U * 4U * 4U);
}

TEST(Gate, NearlyStraightArcUsesAWidenedChord) {
  const SweptPath path = swept_path(Pose2{}, Primitive::arc(1e-4, 10.0));
  ASSERT_EQ(path.shape, SweptPath::Shape::segment);
  // Sagitta of a 10 m arc of radius 10 km: ρ(1 - cos(φ/2)) ≈ L²κ/8 = 1.25 mm.
  EXPECT_NEAR(path.widen_m, 10.0 * 10.0 * 1e-4 / 8.0, 1e-7);
  // The arc's midpoint lies left of the chord by the sagitta; the bound must not exceed 0 there.
  const double mid_x = 1e4 * std::sin(0.0005);
  const double mid_y = 1e4 * (1.0 - std::cos(0.0005));
  EXPECT_LE(distance_lower_bound(path, mid_x, mid_y), 1e-9);
}

}  // namespace
}  // namespace mer::kernel
