// The rover's stereo pairs (mer/platform/camera_rig.hpp): fields of view, baselines, where each
// pair looks, what it sees of the rover, Table 3's masks and autonav cameras.
#include "mer/platform/camera_rig.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mer::platform {
namespace {

using math::Vec2;
using math::Vec3;

double angle_deg(const Vec3& a, const Vec3& b) {
  return math::rad_to_deg(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)));
}

// The full field of view across the detector's middle row, edge to edge.
double fov_deg(const CameraModel& m) {
  const double mid = 0.5 * (m.height_px - 1);
  const auto l = unproject(m, Vec2{-0.5, mid});
  const auto r = unproject(m, Vec2{m.width_px - 0.5, mid});
  EXPECT_TRUE(l && r);
  return angle_deg(l->direction, r->direction);
}

const ParamSet& spirit() {
  static const ParamSet p = ParamSet::for_profile(Profile::spirit);
  return p;
}

TEST(CameraRig, NavcamPairIsA45DegreeCahvorPairWithA20cmBaselineOnTheMast) {
  const auto rig = rover_stereo_rig(CameraId::navcam, spirit());
  ASSERT_TRUE(rig) << name(rig.error());
  EXPECT_EQ(rig->left.kind(), CameraModelKind::cahvor);
  EXPECT_EQ(rig->left.width_px, 1024);
  EXPECT_NEAR(fov_deg(rig->left), 45.0, 1e-6);
  EXPECT_NEAR((rig->left.c() - rig->right.c()).norm(), 0.20, 1e-12);
  EXPECT_NEAR(rig->left.c().z(), 1.5, 1e-12);
  EXPECT_GT(rig->left.c().y(), rig->right.c().y());  // left eye on the rover's left
  // 0.82 mrad per pixel at the centre (Maki et al. 2003): within 5 %.
  const auto plane = image_plane(rig->left);
  ASSERT_TRUE(plane);
  EXPECT_NEAR(1.0 / plane->hs, 0.82e-3, 0.05 * 0.82e-3);
  // Tilted 30° down: the boresight meets the ground about 1.5 / tan 30° = 2.6 m ahead.
  EXPECT_NEAR(angle_deg(rig->left.a(), Vec3{1.0, 0.0, 0.0}), 30.0, 1e-9);
  // Both ends of Opportunity's search range (1.2 m, 10 m ahead on the ground) are in view.
  for (const double ahead : {1.2, 10.0}) {
    const auto px = project(rig->left, Vec3{rig->left.c().x() + ahead, 0.0, 0.0});
    ASSERT_TRUE(px);
    EXPECT_GE(px->pixel.y(), 0.0) << ahead;
    EXPECT_LE(px->pixel.y(), 1023.0) << ahead;
  }
  // Panning moves the boresight; the pair stays a pair.
  const auto panned = rover_stereo_rig(CameraId::navcam, spirit(), MastPointing{math::deg_to_rad(90.0), 0.0});
  ASSERT_TRUE(panned);
  EXPECT_NEAR(angle_deg(panned->left.a(), Vec3{0.0, 1.0, 0.0}), 0.0, 1e-9);
  EXPECT_GT(panned->right.c().x(), panned->left.c().x());  // looking left, the left eye is aft
}

TEST(CameraRig, HazcamPairsAre124DegreeFisheyesLookingDownAheadAndBehind) {
  const auto front = rover_stereo_rig(CameraId::front_hazcam, spirit());
  const auto rear = rover_stereo_rig(CameraId::rear_hazcam, spirit());
  ASSERT_TRUE(front && rear);
  for (const StereoRig* rig : {&*front, &*rear}) {
    EXPECT_EQ(rig->left.kind(), CameraModelKind::cahvore);
    EXPECT_NEAR(fov_deg(rig->left), 124.0, 1e-6);
    EXPECT_NEAR(rig->baseline_m, 0.10, 1e-12);
    // 2.1 mrad per pixel at the centre, within 5 %.
    const auto plane = image_plane(rig->left);
    ASSERT_TRUE(plane);
    const double r0 = std::get<Cahvore>(rig->left.geometry).r.x();
    EXPECT_NEAR(1.0 / (plane->hs * (1.0 + r0)), 2.1e-3, 0.05 * 2.1e-3);
  }
  EXPECT_GT(front->left.a().x(), 0.6);
  EXPECT_LT(front->left.a().z(), -0.6);
  EXPECT_LT(rear->left.a().x(), -0.6);
  EXPECT_LT(rear->left.a().z(), -0.6);
  EXPECT_GT(front->left.c().y(), front->right.c().y());  // facing forward, left is +y
  EXPECT_LT(rear->left.c().y(), rear->right.c().y());    // facing backward, left is −y
  // Spirit's search range on the ground ahead (0.3 m and 5 m from the cameras) is in view.
  for (const double ahead : {0.3, 5.0}) {
    const auto px = project(front->left, Vec3{front->left.c().x() + ahead, 0.0, 0.0});
    ASSERT_TRUE(px) << ahead;
    EXPECT_GE(px->pixel.y(), 0.0) << ahead;
    EXPECT_LE(px->pixel.y(), 1023.0) << ahead;
  }
  // The front wheels appear in the front HAZCAMs (what the moving vehicle mask is for).
  const auto wheels = moving_vehicle_volumes(0.0);
  const auto lf = project(front->left, Vec3{wheels[0].x_m, wheels[0].y_m, 0.125});
  ASSERT_TRUE(lf);
  EXPECT_GE(lf->pixel.x(), 0.0);
  EXPECT_LE(lf->pixel.x(), 1023.0);
  EXPECT_GE(lf->pixel.y(), 0.0);
  EXPECT_LE(lf->pixel.y(), 1023.0);
}

TEST(CameraRig, EveryPairLinearizesAt256) {
  for (const CameraId id : {CameraId::navcam, CameraId::front_hazcam, CameraId::rear_hazcam}) {
    const auto rig = rover_stereo_rig(id, spirit());
    ASSERT_TRUE(rig);
    const auto l = downsample(rig->left, 4);
    const auto r = downsample(rig->right, 4);
    ASSERT_TRUE(l && r);
    const auto pair = linearize_pair(*l, *r);
    ASSERT_TRUE(pair) << name(pair.error());
    EXPECT_EQ(pair->width_px, 256);
    const auto table = RemapTable::build(*l, pair->left, 256, 256);
    ASSERT_TRUE(table);
    // Preserving the centre resolution, the linearized view lies inside the raw image.
    EXPECT_GT(table->sourced_count(), 256 * 256 * 9 / 10) << static_cast<int>(id);
  }
}

TEST(CameraRig, AutonavCameraFollowsTheProfile) {
  EXPECT_EQ(autonav_camera(ParamSet::for_profile(Profile::spirit), false), CameraId::front_hazcam);
  EXPECT_EQ(autonav_camera(ParamSet::for_profile(Profile::spirit), true), CameraId::rear_hazcam);
  EXPECT_EQ(autonav_camera(ParamSet::for_profile(Profile::opportunity), false), CameraId::navcam);
  EXPECT_EQ(autonav_camera(ParamSet::for_profile(Profile::opportunity), true), CameraId::navcam);
}

int usable(const GrayImage& mask) {
  int n = 0;
  for (int y = 0; y < mask.height(); ++y) {
    for (int x = 0; x < mask.width(); ++x) n += mask.at(x, y) == 0 ? 1 : 0;
  }
  return n;
}

// The stored tables (their geometry and Table 3's sizes: tests/sim/vehicle_mask_test.cpp): the
// NAVCAM sees nothing of the rover, each HAZCAM a part of it, and other sizes resample the 256²
// table (16 pixels of a 1024² mask per table pixel).
TEST(CameraRig, FixedMasksAreTheStoredTables) {
  EXPECT_EQ(usable(fixed_vehicle_mask(CameraId::navcam, 256, 256)), 256 * 256);
  for (const CameraId c : {CameraId::front_hazcam, CameraId::rear_hazcam}) {
    const int at_256 = usable(fixed_vehicle_mask(c, 256, 256));
    EXPECT_GT(at_256, 0);
    EXPECT_LT(at_256, 256 * 256);
    EXPECT_EQ(usable(fixed_vehicle_mask(c, 1024, 1024)), 16 * at_256);
  }
  EXPECT_EQ(fixed_vehicle_mask(CameraId::front_hazcam, 0, 0).size(), 0U);
}

TEST(CameraRig, SweptWheelVolumesContainEveryWheelAndNotTheBody) {
  const auto volumes = moving_vehicle_volumes(0.05);
  const MobilityGeometry g;
  for (std::size_t i = 0; i < kWheelCount; ++i) {
    EXPECT_EQ(volumes[i].x_m, g.wheels[i].x_m);
    EXPECT_GT(volumes[i].radius_m, g.wheel_radius_m);
    EXPECT_LT(volumes[i].z_min_m, 0.0);
    EXPECT_GT(volumes[i].z_max_m, 2.0 * g.wheel_radius_m);
    // The wheels do not overlap each other's volumes across the body.
    EXPECT_LT(volumes[i].radius_m, std::abs(g.wheels[i].y_m));
  }
  EXPECT_EQ(make_camera_model(CameraMount{}, Lens{LensKind::perspective, 0.0, 1024, {}, {}, 0.0}).error(),
            CameraError::degenerate);
}

}  // namespace
}  // namespace mer::platform
