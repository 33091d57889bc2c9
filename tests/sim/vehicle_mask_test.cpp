// The fixed vehicle masks (sim/include/mer/sim/vehicle_masks.hpp, platform's fixed_vehicle_mask):
// the stored tables are the rover's fixed geometry through the camera models (not stale), a render
// of the rover shows its fixed parts only inside them, and their useful (unmasked) size is
// compared with the paper's Table 3.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "mer/platform/camera_rig.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/renderer.hpp"
#include "mer/sim/vehicle_masks.hpp"
#include "mer/sim/world_index.hpp"
#include "support/test_terrains.hpp"

namespace mer::sim {
namespace {

using platform::CameraId;

constexpr std::array<CameraId, 3> kCameras = {CameraId::navcam, CameraId::front_hazcam, CameraId::rear_hazcam};

const char* label(CameraId c) {
  switch (c) {
    case CameraId::navcam: return "NAVCAM";
    case CameraId::front_hazcam: return "front HAZCAM";
    case CameraId::rear_hazcam: return "rear HAZCAM";
  }
  return "?";
}

TEST(VehicleMask, StoredTablesAreTheFixedGeometryThroughTheCameraModels) {
  for (const CameraId camera : kCameras) {
    const auto generated = generate_vehicle_mask(camera);
    ASSERT_TRUE(generated.has_value());
    const platform::GrayImage stored = platform::fixed_vehicle_mask(camera, kVehicleMaskSize, kVehicleMaskSize);
    int differ = 0;
    for (std::size_t i = 0; i < stored.size(); ++i) differ += (stored.data()[i] != 0) != (generated->data()[i] != 0) ? 1 : 0;
    EXPECT_EQ(differ, 0) << label(camera) << ": the stored table is stale; regenerate it with "
                         << "build/default/sim/vehicle_masks platform/src/vehicle_mask_table.inc";
  }
  // Other sizes resample the table (a 1024² mask is the 256² one, 4 × 4 per pixel).
  const platform::GrayImage small = platform::fixed_vehicle_mask(CameraId::front_hazcam, 256, 256);
  const platform::GrayImage big = platform::fixed_vehicle_mask(CameraId::front_hazcam, 1024, 1024);
  int differ = 0;
  for (int y = 0; y < 1024; ++y) {
    for (int x = 0; x < 1024; ++x) differ += big.at(x, y) != small.at(x / 4, y / 4) ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
}

TEST(VehicleMask, ARenderOfTheRoverShowsItsFixedPartsOnlyInsideTheMask) {
  const Terrain terrain = test::flat_terrain({}, 20.0);
  const WorldIndex world(terrain);
  RenderSettings clean;
  clean.noise = false;
  Renderer renderer(world, 3, clean);
  for (const CameraId camera : kCameras) {
    const auto params = platform::ParamSet::for_profile(camera == CameraId::navcam ? platform::Profile::opportunity
                                                                                   : platform::Profile::spirit);
    const auto rig = platform::rover_stereo_rig(camera, params);
    ASSERT_TRUE(rig.has_value());
    const auto model = platform::downsample(rig->left, 4);
    ASSERT_TRUE(model.has_value());
    const platform::GrayImage mask = platform::fixed_vehicle_mask(camera, model->width_px, model->height_px);
    // Straight and steered wheels: the parts a wheel hides in one are masked all the same.
    for (const std::array<double, 4> steer : {std::array<double, 4>{}, std::array<double, 4>{0.5, -0.5, 0.5, -0.5}}) {
      RenderedImage image;
      ASSERT_TRUE(renderer.render(*model, rover_scene_at_rest(math::Pose3::Identity(), steer), sun_direction_W(11.0), 0,
                                  image)
                      .has_value());
      int parts = 0;
      int outside = 0;
      for (std::size_t i = 0; i < mask.size(); ++i) {
        const bool fixed_part = image.surface[i] == Surface::arm || image.surface[i] == Surface::panel;
        parts += fixed_part ? 1 : 0;
        outside += fixed_part && mask.data()[i] == 0 ? 1 : 0;
      }
      EXPECT_EQ(outside, 0) << label(camera) << ": rendered arm or panel pixels the mask leaves usable";
      if (camera != CameraId::navcam) {
        EXPECT_GT(parts, 100) << label(camera) << " sees its fixed part";
      }
    }
  }
}

// The largest all-usable axis-aligned rectangle (width × height) of a mask, by the histogram of
// usable run lengths per column.
std::pair<int, int> largest_usable_rectangle(const platform::GrayImage& mask) {
  const int w = mask.width();
  std::vector<int> run(static_cast<std::size_t>(w), 0);
  std::pair<int, int> best{0, 0};
  for (int y = 0; y < mask.height(); ++y) {
    for (int x = 0; x < w; ++x) run[static_cast<std::size_t>(x)] = mask.at(x, y) == 0 ? run[static_cast<std::size_t>(x)] + 1 : 0;
    for (int x0 = 0; x0 < w; ++x0) {
      int h = run[static_cast<std::size_t>(x0)];
      for (int x1 = x0; x1 < w && h > 0; ++x1) {
        h = std::min(h, run[static_cast<std::size_t>(x1)]);
        if ((x1 - x0 + 1) * h > best.first * best.second) best = {x1 - x0 + 1, h};
      }
    }
  }
  return best;
}

TEST(VehicleMask, UsefulSizeAgainstTable3) {
  // Table 3, "Useful (unmasked) stereo image size": 184 × 256 front, 108 × 216 rear, 256 × 256
  // NAVCAM (width × height).
  const std::array<std::pair<int, int>, 3> table3 = {std::pair{256, 256}, std::pair{184, 256}, std::pair{108, 216}};
  for (std::size_t k = 0; k < kCameras.size(); ++k) {
    const platform::GrayImage mask = platform::fixed_vehicle_mask(kCameras[k], 256, 256);
    int usable = 0;
    for (std::size_t i = 0; i < mask.size(); ++i) usable += mask.data()[i] == 0 ? 1 : 0;
    const auto [rw, rh] = largest_usable_rectangle(mask);
    std::printf("%-12s usable %5d px (Table 3: %5d), largest usable rectangle %d x %d (Table 3: %d x %d)\n",
                label(kCameras[k]), usable, table3[k].first * table3[k].second, rw, rh, table3[k].first,
                table3[k].second);
    // The rover's own parts hide no more than the flight's mask did.
    EXPECT_GE(usable, table3[k].first * table3[k].second) << label(kCameras[k]);
  }
  EXPECT_EQ(largest_usable_rectangle(platform::fixed_vehicle_mask(CameraId::navcam, 256, 256)), std::pair(256, 256));
}

}  // namespace
}  // namespace mer::sim
