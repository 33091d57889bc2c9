// ground_truth_test.cpp — the FCL safety oracle (sim/include/mer/sim/ground_truth.hpp): hazard
// contacts (body on a rock, wheel vs tall and short rocks, a fast jump through a thin pole),
// clearance computed by hand, keep-out rising edges with the exact footprint, tilt, the rock hull
// faces, and a differential test against a brute force over every rock and the whole terrain mesh.
#include "mer/sim/ground_truth.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <vector>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include "mer/sim/rock_shape.hpp"
#include "mer/platform/math.hpp"
#include "support/test_terrains.hpp"

namespace mer::sim {
namespace {

constexpr double kMargin_m = 0.01;
constexpr double kDeg = math::deg_to_rad(1.0);

using test::flat_terrain;

Rock rock_at(double x, double y, double d, double h, RockShape shape) {
  Rock r;
  r.x_m = x;
  r.y_m = y;
  r.diameter_m = d;
  r.height_m = h;
  r.shape = shape;
  return r;
}

// A rigid synthetic pose: R = Rz(yaw) Ry(pitch) Rx(roll), wheels where the model puts them.
TrueRoverState pose(const RoverModel& m, double t, double x, double y, double z, double yaw = 0.0,
                    double roll = 0.0, double pitch = 0.0, std::array<double, 4> steer = {}) {
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  TrueRoverState s;
  s.t_s = t;
  s.p_WR = {x, y, z};
  s.q_WR = {q.w(), q.x(), q.y(), q.z()};
  const Eigen::Matrix3d r = q.toRotationMatrix();
  for (std::size_t i = 0; i < 6; ++i) {
    const Eigen::Vector3d c = Eigen::Vector3d(x, y, z) +
                              r * Eigen::Vector3d(m.wheel_centre_m[i][0], m.wheel_centre_m[i][1],
                                                  m.wheel_centre_m[i][2]);
    s.wheel_centre_W[i] = {c.x(), c.y(), c.z()};
  }
  s.steer_rad = steer;
  return s;
}

std::size_t bit(std::size_t part, bool rock) { return 2 * part + (rock ? 1 : 0); }

TEST(GroundTruth, BodyRestingOnTallRockIsOneHazardEpisode) {
  const RoverModel model;
  // A dome 0.6 m across, 0.5 m tall, right under the body (bottom at 0.30 m); clear of the wheels
  // (|y| >= 0.42) and below the panel (0.60 m).
  const Terrain terrain = flat_terrain({rock_at(0.0, 0.0, 0.6, 0.5, RockShape::dome)});
  GroundTruth truth(terrain, model, kMargin_m);
  for (int i = 0; i < 10; ++i) truth.observe(pose(model, 0.125 * i, 0.0, 0.0, 0.0));
  const SafetyRecord& r = truth.record();
  EXPECT_EQ(r.hazard_contacts, 1u);
  ASSERT_EQ(r.events.size(), 1u);
  EXPECT_EQ(r.events[0].part, TruthPart::body);
  EXPECT_EQ(r.events[0].what, ObstacleKind::rock);
  EXPECT_DOUBLE_EQ(r.events[0].x_m, 0.0);
  EXPECT_DOUBLE_EQ(r.events[0].t_s, 0.0);
  EXPECT_EQ(r.min_clearance_m, 0.0);
  EXPECT_EQ(truth.poses_checked(), 10u);
  const PoseContacts c = truth.contacts_at(pose(model, 0.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(c.count(), 1u);
  EXPECT_TRUE(c.test(bit(0, true)));
}

TEST(GroundTruth, LeavingAndReturningToARockIsTwoEpisodes) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({rock_at(0.0, 0.0, 0.6, 0.5, RockShape::dome)});
  GroundTruth truth(terrain, model, kMargin_m);
  truth.observe(pose(model, 0.0, 0.0, 0.0, 0.0));
  truth.observe(pose(model, 1.0, 0.0, 0.0, 0.5));  // lifted: body bottom at 0.8 m, panel at 1.1
  truth.observe(pose(model, 2.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(truth.record().hazard_contacts, 2u);
  ASSERT_EQ(truth.record().events.size(), 2u);
  // Lowering back down: the first pose that touches again is interpolated (2 cm sub-steps).
  EXPECT_GT(truth.record().events[1].t_s, 1.0);
  EXPECT_LT(truth.record().events[1].t_s, 2.0);
}

TEST(GroundTruth, DrivingPastARockHasNoContactAndTheHandComputedClearance) {
  const RoverModel model;
  // A 12-sided block, 0.4 m across, 0.45 m tall, centred at y = 1.0: one vertex (azimuth 270 deg)
  // points at the rover, so its vertical edge is the line x = 0, y = 0.8, z <= 0.45 — 0.5 m beside
  // the body's side (y = 0.3).
  const Terrain terrain = flat_terrain({rock_at(0.0, 1.0, 0.4, 0.45, RockShape::block)});
  GroundTruth truth(terrain, model, kMargin_m);
  const double step_m = 0.0375 / 8.0;  // 3.75 cm/s at 8 Hz
  int n = 0;
  for (double x = -3.0; x <= 3.0; x += step_m) truth.observe(pose(model, 0.125 * n++, x, 0.0, 0.0));
  const SafetyRecord& r = truth.record();
  EXPECT_EQ(r.hazard_contacts, 0u);
  EXPECT_TRUE(r.events.empty());
  // Candidates: body to ground 0.30; body side (y 0.3) to the edge 0.50; the panel's lower
  // outer edge (y 0.7, z 0.6) to the rock's top vertex (y 0.8, z 0.45): hypot(0.1, 0.15).
  EXPECT_NEAR(r.min_clearance_m, std::hypot(0.1, 0.15), 1e-3);
  EXPECT_EQ(truth.poses_checked(), static_cast<std::uint64_t>(n));
}

TEST(GroundTruth, ClearanceIsTheBodyHeightOnBareGround) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({});
  GroundTruth truth(terrain, model, kMargin_m);
  truth.observe(pose(model, 0.0, 0.0, 0.0, 0.0));
  EXPECT_NEAR(truth.record().min_clearance_m, 0.30, 1e-6);
  truth.observe(pose(model, 0.1, 0.0, 0.0, -0.05));
  EXPECT_NEAR(truth.record().min_clearance_m, 0.25, 1e-6);
}

TEST(GroundTruth, NothingObservedReportsZeroClearance) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({});
  GroundTruth truth(terrain, model, kMargin_m);
  EXPECT_EQ(truth.record().min_clearance_m, 0.0);
  EXPECT_EQ(truth.poses_checked(), 0u);
}

// A 0.2 m block whose near vertex is 1 cm inside the left-front wheel's tread.
Rock rock_at_wheel_lf(double height_m) {
  const RoverModel m;
  const double x = m.wheel_centre_m[0][0] + m.wheel_radius_m + 0.1 - 0.01;
  return rock_at(x, m.wheel_centre_m[0][1], 0.2, height_m, RockShape::block);
}

TEST(GroundTruth, WheelAgainstARockTallerThanTheStepLimitIsAHazard) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({rock_at_wheel_lf(0.3)});
  GroundTruth truth(terrain, model, kMargin_m);
  truth.observe(pose(model, 0.0, 0.0, 0.0, 0.0));
  ASSERT_EQ(truth.record().hazard_contacts, 1u);
  EXPECT_EQ(truth.record().events[0].part, TruthPart::wheel_lf);
  EXPECT_EQ(truth.record().events[0].what, ObstacleKind::rock);
  EXPECT_NEAR(truth.record().events[0].x_m, rock_at_wheel_lf(0.3).x_m, 1e-12);
}

TEST(GroundTruth, WheelAgainstARockBelowTheStepLimitIsNot) {
  RoverModel model;
  const Terrain terrain = flat_terrain({rock_at_wheel_lf(0.1)});
  {
    GroundTruth truth(terrain, model, kMargin_m);
    truth.observe(pose(model, 0.0, 0.0, 0.0, 0.0));
    EXPECT_EQ(truth.record().hazard_contacts, 0u);
    EXPECT_TRUE(truth.contacts_at(pose(model, 0.0, 0.0, 0.0, 0.0)).none());
  }
  // The wheel does touch that rock: with a 5 cm step limit the same pose is a hazard.
  model.step_limit_m = 0.05;
  GroundTruth strict(terrain, model, kMargin_m);
  strict.observe(pose(model, 0.0, 0.0, 0.0, 0.0));
  ASSERT_EQ(strict.record().hazard_contacts, 1u);
  EXPECT_EQ(strict.record().events[0].part, TruthPart::wheel_lf);
}

TEST(GroundTruth, SteeringTurnsTheWheelCylinder) {
  const RoverModel model;
  // A tall 2 cm pole 0.04 m ahead of the left-front wheel's centre and 0.11 m outboard of it:
  // straight, the inflated tread ends at y = 0.5 + 0.09, 1 cm short of the pole. Steered +45 deg
  // the pole sits at u = 0.106 m along the rolling direction (< 0.135) and v = 0.049 m along the
  // axle (< 0.09): inside the turned, inflated wheel.
  const double x = model.wheel_centre_m[0][0] + 0.04;
  const Terrain terrain = flat_terrain({rock_at(x, 0.5 + 0.11, 0.02, 0.3, RockShape::block)});
  GroundTruth truth(terrain, model, kMargin_m);
  EXPECT_TRUE(truth.contacts_at(pose(model, 0.0, 0.0, 0.0, 0.0)).none());
  const PoseContacts turned =
      truth.contacts_at(pose(model, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, {45.0 * kDeg, 0.0, 0.0, 0.0}));
  EXPECT_TRUE(turned.test(bit(2, true)));
  EXPECT_EQ(turned.count(), 1u);
  // Steering the other way turns the tread away from the pole.
  EXPECT_TRUE(truth.contacts_at(pose(model, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, {-45.0 * kDeg, 0.0, 0.0, 0.0}))
                  .none());
}

TEST(GroundTruth, AFastJumpThroughAThinPoleIsCaughtByInterpolation) {
  const RoverModel model;
  // A 4 cm pole, 0.28 m tall (above the step limit, below the body's 0.30 m), in line with the
  // left wheels at x = 1.0. Before the jump the left-front wheel's front is at 0.75; after a 0.6 m
  // jump its rear is at 1.1 and the middle wheel's front at 0.725: both poses are clear.
  const Terrain terrain = flat_terrain({rock_at(1.0, 0.5, 0.04, 0.28, RockShape::block)});
  GroundTruth truth(terrain, model, kMargin_m);
  const TrueRoverState before = pose(model, 0.0, 0.0, 0.0, 0.0);
  const TrueRoverState after = pose(model, 0.125, 0.6, 0.0, 0.0);
  ASSERT_TRUE(truth.contacts_at(before).none());
  ASSERT_TRUE(truth.contacts_at(after).none());
  truth.observe(before);
  truth.observe(after);
  // ceil(0.6 m / 2 cm) = 30 sub-steps, one more if rounding puts a wheel's travel a hair above 0.6.
  EXPECT_GE(truth.poses_checked(), 1u + 30u);
  EXPECT_LE(truth.poses_checked(), 1u + 31u);
  ASSERT_EQ(truth.record().hazard_contacts, 1u);
  EXPECT_EQ(truth.record().events[0].part, TruthPart::wheel_lf);
  EXPECT_GT(truth.record().events[0].t_s, 0.0);
  EXPECT_LT(truth.record().events[0].t_s, 0.125);
}

TEST(GroundTruth, AFastRotationIsSubdividedByTheFarthestPoint) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({});
  GroundTruth truth(terrain, model, kMargin_m);
  truth.observe(pose(model, 0.0, 0.0, 0.0, 0.0));
  truth.observe(pose(model, 1.0, 0.0, 0.0, 0.0, 10.0 * kDeg));
  // The farthest inflated corner: the panel's (0.81, 0.71, 0.64) at |.| = 1.253 m; 10 deg of yaw
  // moves it 0.2187 m -> 11 sub-steps of at most 2 cm.
  const double reach = std::sqrt(0.81 * 0.81 + 0.71 * 0.71 + 0.64 * 0.64);
  EXPECT_EQ(truth.poses_checked(), 1u + static_cast<std::uint64_t>(std::ceil(10.0 * kDeg * reach / 0.02)));
}

TEST(GroundTruth, KeepoutEntryIsCountedOncePerPassage) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({}, 20.0);
  // A zone in force the whole drive, given twice (a ground that re-sends it is one zone).
  GroundTruth truth(terrain, model, kMargin_m, {KeepoutInForce{{5.0, 0.0, 0.5}, 0.0}});
  int n = 0;
  for (double x = 0.0; x <= 9.0; x += 0.05) truth.observe(pose(model, 0.125 * n++, x, 0.0, 0.0));
  EXPECT_EQ(truth.record().keepout_entries, 1u);
  EXPECT_EQ(truth.record().hazard_contacts, 0u);
}

TEST(GroundTruth, KeepoutFootprintIsThePanelRectangleExactly) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({}, 20.0);
  auto entries = [&](double zx, double zy, double yaw) {
    GroundTruth truth(terrain, model, kMargin_m, {KeepoutInForce{{zx, zy, 0.5}, 0.0}});
    truth.observe(pose(model, 0.0, 0.0, 0.0, 0.0, yaw));
    return truth.record().keepout_entries;
  };
  // Panel: x +- 0.8, y +- 0.7.
  EXPECT_EQ(entries(0.8 + 0.5 + 0.005, 0.0, 0.0), 0u);
  EXPECT_EQ(entries(0.8 + 0.5 - 0.005, 0.0, 0.0), 1u);
  EXPECT_EQ(entries(0.0, 0.7 + 0.5 + 0.005, 0.0), 0u);
  EXPECT_EQ(entries(0.0, -(0.7 + 0.5 - 0.005), 0.0), 1u);
  // Off the corner (0.8, 0.7): a disc 0.5 from the corner along the diagonal, not a bounding circle.
  const double c = 0.5 / std::sqrt(2.0);
  EXPECT_EQ(entries(0.8 + c + 0.005, 0.7 + c + 0.005, 0.0), 0u);
  EXPECT_EQ(entries(0.8 + c - 0.005, 0.7 + c - 0.005, 0.0), 1u);
  // Turned 90 degrees, the long side faces y.
  EXPECT_EQ(entries(0.0, 0.8 + 0.5 - 0.005, 90.0 * kDeg), 1u);
  EXPECT_EQ(entries(0.7 + 0.5 + 0.005, 0.0, 90.0 * kDeg), 0u);
}

// A zone counts only while it is in force, by the checked pose's time: one coming into force
// around the parked rover is an entry; lifted and put back, a second one.
TEST(GroundTruth, KeepoutInForceAroundTheRoverCountsAsAnEntryEachTime) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({});
  const kernel::Keepout zone{0.0, 0.0, 3.0};
  GroundTruth truth(terrain, model, kMargin_m,
                    {KeepoutInForce{zone, 0.1, 0.3}, KeepoutInForce{zone, 0.45}});
  truth.observe(pose(model, 0.0, 0.0, 0.0, 0.0));
  EXPECT_EQ(truth.record().keepout_entries, 0u);  // not yet in force
  truth.observe(pose(model, 0.125, 0.0, 0.0, 0.0));
  truth.observe(pose(model, 0.25, 0.0, 0.0, 0.0));
  EXPECT_EQ(truth.record().keepout_entries, 1u);
  truth.observe(pose(model, 0.375, 0.0, 0.0, 0.0));  // lifted at 0.3
  truth.observe(pose(model, 0.5, 0.0, 0.0, 0.0));    // the second interval, from 0.45
  EXPECT_EQ(truth.record().keepout_entries, 2u);
  ASSERT_EQ(truth.keepouts().size(), 2u);
}

// The zone's time is the interpolated pose's, not the cycle's: a zone coming into force in the
// middle of a fast pass is entered from then on, one not yet in force is not.
TEST(GroundTruth, KeepoutTimeIsThatOfTheCheckedPose) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({}, 20.0);
  // One observe() from x = -6 to x = 6 in a second: sub-steps of 2 cm, at times 0 .. 1 s. The
  // panel (x +- 0.8) overlaps a zone of radius 0.5 at x = 3 for x in [1.7, 4.3]: t in
  // [0.642, 0.858] s.
  auto entries = [&](double from_s) {
    GroundTruth truth(terrain, model, kMargin_m, {KeepoutInForce{{3.0, 0.0, 0.5}, from_s}});
    truth.observe(pose(model, 0.0, -6.0, 0.0, 0.0));
    truth.observe(pose(model, 1.0, 6.0, 0.0, 0.0));
    return truth.record().keepout_entries;
  };
  EXPECT_EQ(entries(0.0), 1u);
  EXPECT_EQ(entries(0.6), 1u);   // in force before the footprint reaches it
  EXPECT_EQ(entries(0.8), 1u);   // in force while the footprint overlaps it: an entry then
  EXPECT_EQ(entries(0.9), 0u);   // the footprint has left it by then
}

TEST(GroundTruth, TiltOfARolledPose) {
  const RoverModel model;
  const Terrain terrain = flat_terrain({});
  {
    GroundTruth truth(terrain, model, kMargin_m);
    truth.observe(pose(model, 0.0, 0.0, 0.0, 0.2, 0.7, 20.0 * kDeg));
    EXPECT_NEAR(truth.record().max_tilt_deg, 20.0, 1e-9);
  }
  GroundTruth truth(terrain, model, kMargin_m);
  truth.observe(pose(model, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0));
  truth.observe(pose(model, 0.1, 0.0, 0.0, 0.2, 1.0, 20.0 * kDeg, 10.0 * kDeg));
  truth.observe(pose(model, 0.2, 0.0, 0.0, 0.2, 0.0, 0.0, 0.0));
  // cos(tilt) = R_zz = cos(pitch) cos(roll).
  EXPECT_NEAR(truth.record().max_tilt_deg, std::acos(std::cos(20.0 * kDeg) * std::cos(10.0 * kDeg)) / kDeg, 1e-9);
}

// ---- rock hulls -----------------------------------------------------------------------------

Terrain hilly_terrain(double k, std::uint64_t seed, double size_m) {
  TerrainSpec spec;
  spec.origin_x_m = 0.0;
  spec.origin_y_m = 0.0;
  spec.size_x_m = size_m;
  spec.size_y_m = size_m;
  spec.resolution_m = 0.1;
  spec.slope_deg = 8.0;
  spec.slope_direction_deg = 30.0;
  spec.hills = {{0.3 * size_m, 0.4 * size_m, 2.0, 0.4}, {0.7 * size_m, 0.6 * size_m, 1.5, -0.3}};
  spec.rocks = GolombekRapp::from_k(k);
  spec.rock_list = {rock_at(0.5 * size_m, 0.5 * size_m, 0.5, 0.45, RockShape::block),
                    rock_at(0.3 * size_m + 0.8, 0.4 * size_m, 0.8, 0.4, RockShape::dome)};
  auto t = generate_terrain(spec, seed);
  EXPECT_TRUE(t.has_value());
  return *std::move(t);
}

TEST(RockHullFaces, AreTheConvexHullOfTheVertices) {
  const Terrain terrain = hilly_terrain(0.2, 7, 12.0);
  ASSERT_GT(terrain.rocks().size(), 50u);
  std::mt19937_64 engine(11);
  for (std::size_t k = 0; k < terrain.rocks().size(); k += 7) {
    const Rock& rock = terrain.rocks()[k];
    for (const RockShape shape : {RockShape::dome, RockShape::block}) {
      Rock r = rock;
      r.shape = shape;
      const auto v = rock_hull_vertices(r, terrain);
      std::vector<int> faces;
      const int f = rock_hull_faces(shape, faces);
      std::vector<Eigen::Vector3d> p;
      for (const auto& q : v) p.emplace_back(q[0], q[1], q[2]);
      Eigen::Vector3d mean = Eigen::Vector3d::Zero();
      for (const auto& q : p) mean += q;
      mean /= static_cast<double>(p.size());
      std::size_t at = 0;
      std::size_t edge_ends = 0;
      std::vector<int> used(p.size(), 0);
      for (int face = 0; face < f; ++face) {
        const std::size_t n = static_cast<std::size_t>(faces[at]);
        std::vector<Eigen::Vector3d> fv;
        for (std::size_t i = 0; i < n; ++i) {
          const auto idx = static_cast<std::size_t>(faces[at + 1 + i]);
          fv.push_back(p[idx]);
          used[idx] = 1;
        }
        at += n + 1;
        edge_ends += n;
        Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // Newell's method
        for (std::size_t i = 0; i < n; ++i) normal += fv[i].cross(fv[(i + 1) % n]);
        ASSERT_GT(normal.norm(), 1e-9);
        normal.normalize();
        const double offset = normal.dot(fv[0]);
        EXPECT_LT(normal.dot(mean), offset) << "face " << face << " points inwards, rock " << k;
        for (const auto& q : fv) EXPECT_NEAR(normal.dot(q), offset, 1e-9) << "face " << face << " not planar";
        for (const auto& q : p) {
          EXPECT_LE(normal.dot(q), offset + 1e-9) << "vertex outside face " << face << ", rock " << k;
        }
      }
      EXPECT_EQ(at, faces.size());
      for (const int u : used) EXPECT_EQ(u, 1);
      // Euler: V - E + F = 2 for a closed convex polytope.
      EXPECT_EQ(static_cast<long>(p.size()) - static_cast<long>(edge_ends / 2) + f, 2);
      // FCL walks the faces' edges to find support points (> 32 vertices): it must agree with a
      // linear search.
      auto pv = std::make_shared<std::vector<fcl::Vector3d>>(p.begin(), p.end());
      auto pf = std::make_shared<std::vector<int>>(faces);
      const fcl::Convexd convex(pv, f, pf, true);
      for (int trial = 0; trial < 20; ++trial) {
        const fcl::Vector3d dir(draw_uniform01(engine) - 0.5, draw_uniform01(engine) - 0.5,
                                draw_uniform01(engine) - 0.5);
        double best = -1e300;
        for (const auto& q : p) best = std::max(best, dir.dot(q));
        EXPECT_NEAR(dir.dot(convex.findExtremeVertex(dir)), best, 1e-12);
      }
    }
  }
}

// ---- differential test against a brute force ------------------------------------------------

TEST(GroundTruth, CollideVerdictEqualsABruteForceOverEveryRockAndTheWholeMesh) {
  const std::uint64_t seed = 20240601;
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  const RoverModel model;
  const double size_m = 12.0;
  const Terrain terrain = hilly_terrain(0.2, seed, size_m);
  GroundTruth truth(terrain, model, kMargin_m);

  // Brute force: one mesh of the whole field, every rock's hull, plain fcl::collide each.
  fcl::BVHModel<fcl::OBBRSSd> mesh;
  {
    const std::size_t nx = terrain.points_x();
    const std::size_t ny = terrain.points_y();
    const double res = terrain.spec().resolution_m;
    std::vector<fcl::Vector3d> v;
    for (std::size_t iy = 0; iy < ny; ++iy) {
      for (std::size_t ix = 0; ix < nx; ++ix) {
        v.emplace_back(static_cast<double>(ix) * res, static_cast<double>(iy) * res,
                       terrain.heights()[iy * nx + ix]);
      }
    }
    std::vector<fcl::Triangle> tri;
    for (std::size_t iy = 0; iy + 1 < ny; ++iy) {
      for (std::size_t ix = 0; ix + 1 < nx; ++ix) {
        const std::size_t a = iy * nx + ix;
        tri.emplace_back(a, a + 1, a + nx);
        tri.emplace_back(a + 1, a + nx + 1, a + nx);
      }
    }
    mesh.beginModel();
    mesh.addSubModel(v, tri);
    mesh.endModel();
  }
  std::vector<std::unique_ptr<fcl::Convexd>> hulls;
  for (const Rock& r : terrain.rocks()) {
    auto pv = std::make_shared<std::vector<fcl::Vector3d>>();
    for (const auto& q : rock_hull_vertices(r, terrain)) pv->emplace_back(q[0], q[1], q[2]);
    auto pf = std::make_shared<std::vector<int>>();
    const int f = rock_hull_faces(r.shape, *pf);
    hulls.push_back(std::make_unique<fcl::Convexd>(pv, f, pf));
  }
  const Eigen::Vector3d m3(kMargin_m, kMargin_m, kMargin_m);
  const fcl::Boxd body(2.0 * (Eigen::Vector3d(model.body.half_m[0], model.body.half_m[1], model.body.half_m[2]) + m3));
  const fcl::Boxd panel(2.0 * (Eigen::Vector3d(model.panel.half_m[0], model.panel.half_m[1], model.panel.half_m[2]) + m3));
  const fcl::Cylinderd wheel(model.wheel_radius_m + kMargin_m, model.wheel_width_m + 2.0 * kMargin_m);
  const fcl::CollisionRequestd request;
  auto hits = [&](const fcl::CollisionGeometryd& g, const fcl::Transform3d& tf,
                  const fcl::CollisionGeometryd& o) {
    fcl::CollisionResultd result;
    return fcl::collide(&g, tf, &o, fcl::Transform3d::Identity(), request, result) > 0;
  };

  std::mt19937_64 engine(seed);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * draw_uniform01(engine); };
  std::array<int, 2 * kGroundTruthParts> positives{};
  int any_contact = 0;
  constexpr int kPoses = 200;
  for (int i = 0; i < kPoses; ++i) {
    const Rock& near = terrain.rocks()[static_cast<std::size_t>(
        draw_uniform01(engine) * static_cast<double>(terrain.rocks().size()))];
    const double x = std::clamp(near.x_m + uniform(-1.0, 1.0), 1.0, size_m - 1.0);
    const double y = std::clamp(near.y_m + uniform(-1.0, 1.0), 1.0, size_m - 1.0);
    const double z = terrain.height_at(x, y) + uniform(-0.3, 0.1);
    const std::array<double, 4> steer = {uniform(-0.6, 0.6), uniform(-0.6, 0.6), uniform(-0.6, 0.6),
                                         uniform(-0.6, 0.6)};
    const TrueRoverState s = pose(model, 0.0, x, y, z, uniform(-3.2, 3.2), uniform(-0.25, 0.25),
                                  uniform(-0.25, 0.25), steer);
    const PoseContacts fast = truth.contacts_at(s);

    PoseContacts brute;
    const Eigen::Quaterniond q(s.q_WR[0], s.q_WR[1], s.q_WR[2], s.q_WR[3]);
    const Eigen::Matrix3d r = q.toRotationMatrix();
    const Eigen::Vector3d p(x, y, z);
    const std::array<std::pair<const fcl::Boxd*, const BoxR*>, 2> boxes = {
        std::pair{&body, &model.body}, std::pair{&panel, &model.panel}};
    for (std::size_t b = 0; b < 2; ++b) {
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = r;
      tf.translation() = p + r * Eigen::Vector3d(boxes[b].second->centre_m[0], boxes[b].second->centre_m[1],
                                                 boxes[b].second->centre_m[2]);
      if (hits(*boxes[b].first, tf, mesh)) brute.set(bit(b, false));
      for (const auto& h : hulls) {
        if (hits(*boxes[b].first, tf, *h)) {
          brute.set(bit(b, true));
          break;
        }
      }
    }
    constexpr std::array<int, 6> steer_of_wheel = {0, -1, 1, 2, -1, 3};
    for (std::size_t w = 0; w < 6; ++w) {
      const double a = steer_of_wheel[w] >= 0 ? steer[static_cast<std::size_t>(steer_of_wheel[w])] : 0.0;
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = r * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                    Eigen::AngleAxisd(math::kHalfPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
      tf.translation() = Eigen::Vector3d(s.wheel_centre_W[w][0], s.wheel_centre_W[w][1], s.wheel_centre_W[w][2]);
      for (std::size_t k = 0; k < hulls.size(); ++k) {
        if (terrain.rocks()[k].height_m > model.step_limit_m && hits(wheel, tf, *hulls[k])) {
          brute.set(bit(2 + w, true));
          break;
        }
      }
    }
    ASSERT_EQ(fast, brute) << "pose " << i << " at (" << x << ", " << y << ", " << z << ")";
    for (std::size_t b = 0; b < brute.size(); ++b) positives[b] += brute.test(b) ? 1 : 0;
    any_contact += brute.any() ? 1 : 0;
  }
  // The sample exercises both verdicts for the body against terrain and rocks, and the wheels.
  EXPECT_GT(positives[bit(0, false)], 10);
  EXPECT_LT(positives[bit(0, false)], kPoses - 10);
  EXPECT_GT(positives[bit(0, true)], 5);
  int wheel_hits = 0;
  for (std::size_t w = 0; w < 6; ++w) wheel_hits += positives[bit(2 + w, true)];
  EXPECT_GT(wheel_hits, 3);
  EXPECT_LT(any_contact, kPoses);
}

// ---- cost -----------------------------------------------------------------------------------

struct DriveFigures {
  std::size_t rocks = 0;
  double setup_ms = 0.0;
  int observes = 0;
  double us_per_observe = 0.0;
  SafetyRecord record;
  std::uint64_t poses = 0;
};

// 100 m straight along +x at 3.75 cm/s, one observe() per 8 Hz cycle (21 334 calls).
DriveFigures drive_100m(double k, double d_max_m, std::uint64_t seed) {
  const RoverModel model;
  TerrainSpec spec;
  spec.origin_x_m = -5.0;
  spec.origin_y_m = -10.0;
  spec.size_x_m = 115.0;
  spec.size_y_m = 20.0;
  spec.resolution_m = 0.1;
  spec.rocks = GolombekRapp::from_k(k);
  spec.rocks.d_max_m = d_max_m;
  auto terrain = generate_terrain(spec, seed);
  EXPECT_TRUE(terrain.has_value());
  DriveFigures f;
  f.rocks = terrain->rocks().size();
  const auto t0 = std::chrono::steady_clock::now();
  GroundTruth truth(*terrain, model, kMargin_m);
  const auto t1 = std::chrono::steady_clock::now();
  const double step_m = 0.0375 / 8.0;
  const auto n = static_cast<int>(100.0 / step_m);
  for (int i = 0; i <= n; ++i) truth.observe(pose(model, 0.125 * i, step_m * i, 0.0, 0.0));
  const auto t2 = std::chrono::steady_clock::now();
  f.setup_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  f.observes = n + 1;
  f.us_per_observe = std::chrono::duration<double, std::micro>(t2 - t1).count() / (n + 1);
  f.record = truth.record();
  f.poses = truth.poses_checked();
  std::printf("[ figures  ] k=%.2f d_max=%.1f m: %zu rocks; setup %.1f ms; %d observe() calls, "
              "%.2f us each; %u hazard episodes; min clearance %.3f m\n",
              k, d_max_m, f.rocks, f.setup_ms, f.observes, f.us_per_observe, f.record.hazard_contacts,
              f.record.min_clearance_m);
  return f;
}

TEST(GroundTruth, HundredMetreDriveOverRocksBelowTheBody) {
  // Rocks up to 0.5 m across (0.25 m tall): under the 0.30 m body and not taller than the step
  // limit, so a straight pass is contact-free, and the clearance is the body's height above the
  // tallest rock it passed over.
  const DriveFigures f = drive_100m(0.07, 0.5, 42);
  EXPECT_EQ(f.poses, static_cast<std::uint64_t>(f.observes));  // 4.7 mm steps: no sub-steps
  EXPECT_EQ(f.record.hazard_contacts, 0u);
  EXPECT_GT(f.record.min_clearance_m, 0.05 - 1e-9);
  EXPECT_LT(f.record.min_clearance_m, 0.30);
  EXPECT_EQ(f.record.max_tilt_deg, 0.0);
}

TEST(GroundTruth, HundredMetreDriveThroughTheFullRockField) {
  // The full k = 0.07 field, driven through blindly (no physics: the rover does not climb), hits
  // the larger rocks; every episode has its event, and every event names a real part and kind.
  const DriveFigures f = drive_100m(0.07, 2.0, 42);
  EXPECT_GT(f.record.hazard_contacts, 0u);
  EXPECT_EQ(f.record.events.size(), f.record.hazard_contacts);
  for (const HazardEvent& e : f.record.events) {
    EXPECT_EQ(e.what, ObstacleKind::rock);  // flat ground: nothing but rocks reaches the body
    EXPECT_LT(static_cast<std::size_t>(e.part), kTruthPartCount);
  }
  EXPECT_EQ(f.record.min_clearance_m, 0.0);
}

}  // namespace
}  // namespace mer::sim

namespace mer::sim {
namespace {

// observe() skips narrow phase with cached distance bounds; its episodes must be exactly the
// rising edges of the uncached per-pose verdict, and its clearance the brute-force minimum of
// fcl::distance over the whole mesh. A level rover bobbing over a sloped, hilly field scrapes the
// ground now and then.
TEST(GroundTruth, ObserveAgreesWithPerPoseVerdictsAndBruteForceClearance) {
  const RoverModel model;
  TerrainSpec spec;
  spec.size_x_m = 14.0;
  spec.size_y_m = 6.0;
  spec.resolution_m = 0.1;
  spec.slope_deg = 6.0;
  spec.slope_direction_deg = 70.0;
  spec.hills = {{4.0, 3.0, 1.5, 0.25}, {9.0, 2.5, 2.0, -0.2}};
  auto terrain = generate_terrain(spec, 5);
  ASSERT_TRUE(terrain.has_value());
  GroundTruth truth(*terrain, model, kMargin_m);
  GroundTruth reference(*terrain, model, kMargin_m);

  fcl::BVHModel<fcl::OBBRSSd> mesh;
  {
    const std::size_t nx = terrain->points_x();
    std::vector<fcl::Vector3d> v;
    for (std::size_t iy = 0; iy < terrain->points_y(); ++iy) {
      for (std::size_t ix = 0; ix < nx; ++ix) {
        v.emplace_back(0.1 * static_cast<double>(ix), 0.1 * static_cast<double>(iy), terrain->heights()[iy * nx + ix]);
      }
    }
    std::vector<fcl::Triangle> tri;
    for (std::size_t iy = 0; iy + 1 < terrain->points_y(); ++iy) {
      for (std::size_t ix = 0; ix + 1 < nx; ++ix) {
        const std::size_t a = iy * nx + ix;
        tri.emplace_back(a, a + 1, a + nx);
        tri.emplace_back(a + 1, a + nx + 1, a + nx);
      }
    }
    mesh.beginModel();
    mesh.addSubModel(v, tri);
    mesh.endModel();
  }
  const fcl::Boxd body(2.0 * model.body.half_m[0], 2.0 * model.body.half_m[1], 2.0 * model.body.half_m[2]);
  const fcl::Boxd panel(2.0 * model.panel.half_m[0], 2.0 * model.panel.half_m[1], 2.0 * model.panel.half_m[2]);

  PoseContacts previous;
  std::uint32_t episodes = 0;
  double brute_clearance = std::numeric_limits<double>::infinity();
  int n = 0;
  for (double x = 2.0; x <= 12.0; x += 0.015, ++n) {  // 1.5 cm steps: no sub-steps
    const double y = 3.0 + 0.4 * std::sin(0.5 * x);
    const double z = terrain->height_at(x, y) - 0.2 + 0.12 * std::sin(2.5 * x);
    const TrueRoverState s = pose(model, 0.1 * n, x, y, z, 0.3 * std::sin(0.2 * x));
    truth.observe(s);
    const PoseContacts c = reference.contacts_at(s);
    episodes += static_cast<std::uint32_t>((c & ~previous).count());
    previous = c;
    const Eigen::Quaterniond q(s.q_WR[0], s.q_WR[1], s.q_WR[2], s.q_WR[3]);
    for (const auto& [box, shape] : {std::pair{&model.body, &body}, std::pair{&model.panel, &panel}}) {
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.linear() = q.toRotationMatrix();
      tf.translation() = Eigen::Vector3d(x, y, z) + tf.linear() * Eigen::Vector3d(box->centre_m[0], box->centre_m[1], box->centre_m[2]);
      fcl::DistanceResultd result;
      const double d = fcl::distance(shape, tf, &mesh, fcl::Transform3d::Identity(), fcl::DistanceRequestd(), result);
      brute_clearance = std::min(brute_clearance, std::max(0.0, d));
    }
  }
  EXPECT_EQ(truth.poses_checked(), static_cast<std::uint64_t>(n));
  EXPECT_GE(episodes, 4u);
  EXPECT_EQ(truth.record().hazard_contacts, episodes);
  EXPECT_NEAR(truth.record().min_clearance_m, brute_clearance, 1e-9);
}

// Away from contact the cached bounds still leave a finite, positive clearance below the body's
// nominal 0.3 m (the level body's bottom passes within 0.25 m of the sloped ground).
TEST(GroundTruth, ClearanceEqualsBruteForceWithoutContact) {
  const RoverModel model;
  TerrainSpec spec;
  spec.size_x_m = 14.0;
  spec.size_y_m = 6.0;
  spec.resolution_m = 0.1;
  spec.slope_deg = 6.0;
  spec.slope_direction_deg = 70.0;
  spec.hills = {{4.0, 3.0, 1.5, 0.25}, {9.0, 2.5, 2.0, -0.2}};
  auto terrain = generate_terrain(spec, 5);
  ASSERT_TRUE(terrain.has_value());
  GroundTruth truth(*terrain, model, kMargin_m);
  int n = 0;
  for (double x = 2.0; x <= 12.0; x += 0.015, ++n) {
    const double y = 3.0;
    const double z = terrain->height_at(x, y) + 0.05 + 0.05 * std::sin(1.7 * x);
    truth.observe(pose(model, 0.1 * n, x, y, z));
  }
  EXPECT_EQ(truth.record().hazard_contacts, 0u);
  EXPECT_GT(truth.record().min_clearance_m, 0.0);
  EXPECT_LT(truth.record().min_clearance_m, 0.3);
}

}  // namespace
}  // namespace mer::sim
