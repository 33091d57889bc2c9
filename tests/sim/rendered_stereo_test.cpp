// Rendered pairs through the MER stereo pipeline against the renderer's true range (issue 9):
// a Viking-Lander-1 field (Golombek–Rapp rocks, k = 0.07) seen by Spirit's front HAZCAMs and by
// Opportunity's NAVCAMs at 256², correlated with each profile's parameters. Asserted per pair:
//   - at least 95 % of the valid pixels within 1 px of the true disparity (the truth: the range
//     image rendered through the pipeline's own rectified left camera, d = f·b / depth);
//   - a yield of the paper's flight figures: at least 15,000 XYZ points per Spirit HAZCAM pair;
//     per Opportunity NAVCAM pair at least 48,000;
//   - no valid point on the rover: none inside a wheel, the stowed arm or the panel (inflated by
//     3 cm). The fixed vehicle mask is the camera's stored table (platform's fixed_vehicle_mask:
//     the arm and panel through the camera model); the wheels are the moving mask's job.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "mer/autonomy/stereo.hpp"
#include "mer/platform/camera_rig.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/renderer.hpp"
#include "mer/sim/terrain.hpp"
#include "mer/sim/world_index.hpp"
#include "support/test_terrains.hpp"

namespace mer::sim {
namespace {

using math::Vec3;

constexpr double kSolTime_h = 11.0;  // the default scenario's start

const Terrain& vl1_field() { return test::vl1_render_field(); }

bool inside_rover(const RoverScene& scene, const Vec3& p_R) {
  constexpr double kMargin_m = 0.03;
  const Vec3 p_W = scene.X_WR * p_R;
  for (const WheelPose& w : scene.wheels) {
    const Vec3 v = p_W - w.p_W;
    const double along = v.dot(w.axle_W);
    if (std::fabs(along) <= 0.08 + kMargin_m && (v - along * w.axle_W).norm() <= 0.125 + kMargin_m) return true;
  }
  for (const RoverBox& box : {stowed_arm(), solar_panel()}) {
    if (((p_R - box.centre_R).cwiseAbs() - box.half_R).maxCoeff() <= kMargin_m) return true;
  }
  return false;
}

struct PairFigures {
  int valid = 0;
  int compared = 0;
  int within_1px = 0;
  int on_rover = 0;
};

PairFigures run_pair(platform::CameraId camera, platform::Profile profile) {
  const Terrain& terrain = vl1_field();
  const WorldIndex world(terrain);
  Renderer renderer(world, 7);
  const auto params = platform::ParamSet::for_profile(profile);
  const auto rig = platform::rover_stereo_rig(camera, params);
  EXPECT_TRUE(rig.has_value());
  // Rendered at the profile's readout size (img.width_px: Spirit 512², Opportunity 256²), binned
  // by the pipeline to 1024 / nav.stereo_downsample = 256², as in a drive (navigator.cpp).
  const int factor = rig->left.width_px / static_cast<int>(params.get("img.width_px"));
  const auto left = platform::downsample(rig->left, factor);
  const auto right = platform::downsample(rig->right, factor);
  EXPECT_TRUE(left && right);
  autonomy::StereoParams sp = autonomy::StereoParams::from(params);
  sp.downsample = std::max(1, sp.downsample / factor);
  const auto processed = platform::downsample(rig->left, factor * sp.downsample);
  EXPECT_TRUE(processed.has_value());
  // The rover at the origin, on the ground, heading +x (north).
  math::Pose3 X_WR = math::Pose3::Identity();
  X_WR.translation() = Vec3(0.0, 0.0, terrain.height_at(0.0, 0.0));
  const RoverScene scene = rover_scene_at_rest(X_WR);
  const Vec3 sun = sun_direction_W(kSolTime_h);
  RenderedImage img_left;
  RenderedImage img_right;
  EXPECT_TRUE(renderer.render(*left, scene, sun, 1, img_left).has_value());
  EXPECT_TRUE(renderer.render(*right, scene, sun, 2, img_right).has_value());

  // The fixed mask: the camera's stored table (the rover's fixed parts through its model), at the
  // processed size.
  platform::GrayImage mask = platform::fixed_vehicle_mask(camera, processed->width_px, processed->height_px);
  autonomy::StereoSetup setup;
  setup.cameras = autonomy::StereoCameras{*left, *right};
  setup.fixed_mask = std::move(mask);
  auto pipeline = autonomy::StereoPipeline::create(sp, std::move(setup));
  EXPECT_TRUE(pipeline.has_value()) << (pipeline ? "" : pipeline.error().message);
  const auto result = pipeline->run(img_left.image.view(), img_right.image.view());
  EXPECT_TRUE(result.has_value());

  // The truth through the rectified left camera.
  const platform::LinearPair& pair = *pipeline->linear_pair();
  const platform::CameraModel rectified = platform::as_model(pair.left, pair.width_px, pair.height_px);
  RenderedImage truth;
  RenderSettings clean = renderer.settings();
  clean.noise = false;
  Renderer truth_renderer(world, 7, clean);
  EXPECT_TRUE(truth_renderer.render(rectified, scene, sun, 0, truth).has_value());
  const double fb = pair.focal_px * pair.baseline_m;
  PairFigures fig;
  for (int y = 0; y < result->height; ++y) {
    for (int x = 0; x < result->width; ++x) {
      const std::size_t i = result->pixel(x, y);
      const float d = result->disparity[i];
      if (std::isnan(d)) continue;
      ++fig.valid;
      const auto& q = result->xyz_R[i];
      const Vec3 p_R(static_cast<double>(q[0]), static_cast<double>(q[1]), static_cast<double>(q[2]));
      if (inside_rover(scene, p_R)) ++fig.on_rover;
      if (truth.surface[i] == Surface::sky) continue;
      const auto ray = platform::unproject(rectified, math::Vec2(x, y));
      const double depth = static_cast<double>(truth.range_m[i]) * ray->direction.dot(pair.left.a);
      const double d_true = fb / depth;
      ++fig.compared;
      if (std::fabs(static_cast<double>(d) - d_true) <= 1.0) ++fig.within_1px;
    }
  }
  std::printf("%s pair: %d valid (border %d), %d compared, %.2f %% within 1 px, %d on the rover\n",
              camera == platform::CameraId::navcam ? "NAVCAM" : "front HAZCAM", fig.valid,
              result->removed[autonomy::index(autonomy::StereoFilter::border)], fig.compared,
              100.0 * fig.within_1px / std::max(1, fig.compared), fig.on_rover);
  std::printf("  removed:");
  for (const autonomy::StereoFilter f : autonomy::kStereoFilters) {
    std::printf(" %s %d", std::string(autonomy::name(f)).c_str(), result->removed[autonomy::index(f)]);
  }
  std::printf("\n");
  return fig;
}

TEST(RenderedStereo, SpiritFrontHazcamPair) {
  const PairFigures fig = run_pair(platform::CameraId::front_hazcam, platform::Profile::spirit);
  EXPECT_GE(fig.valid, 15000);
  EXPECT_GE(fig.within_1px, 0.95 * fig.compared);
  EXPECT_EQ(fig.on_rover, 0);
}

// The paper's 48,000 per Opportunity pair. (It was missed, 47,496, while every pixel whose search
// the left image edge cut short was border: x < 3 + 52 at Opportunity's 1.2 m, 14,080 pixels, so
// at most 48,856 could be valid on any scene. Those cut to no less than half the range are now
// searched over the disparities that fit, confirmed by the right eye: 52,909 valid, 99.3 %
// within 1 px.)
TEST(RenderedStereo, OpportunityNavcamPair) {
  const PairFigures fig = run_pair(platform::CameraId::navcam, platform::Profile::opportunity);
  EXPECT_GE(fig.valid, 48000);
  EXPECT_GE(fig.within_1px, 0.95 * fig.compared);
  EXPECT_EQ(fig.on_rover, 0);
}

}  // namespace
}  // namespace mer::sim
