// The CPU renderer (sim/renderer.hpp): geometry against closed forms (every pixel's range on a
// plane through CAHV, CAHVOR and CAHVORE models; a rock face at a known distance), the sun,
// shadows where geometry puts them, the rover's parts in the HAZCAMs, noise and determinism.
#include "mer/sim/renderer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mer/platform/camera_rig.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/terrain.hpp"
#include "mer/sim/world_index.hpp"
#include "support/test_terrains.hpp"

namespace mer::sim {
namespace {

using math::Vec3;

// The 20 m flat field these tests look at.
Terrain flat_terrain(std::vector<Rock> rocks = {}) { return test::flat_terrain(std::move(rocks), 20.0); }

// A pinhole (CAHV) camera at p looking along `look` with `up` roughly up, n×n pixels, focal f.
platform::CameraModel pinhole(const Vec3& p, const Vec3& look, const Vec3& up, int n, double f) {
  const Vec3 a = look.normalized();
  const Vec3 h_unit = a.cross(up).normalized();  // image x to the right
  const Vec3 v_unit = a.cross(h_unit);            // image y down
  const double c = 0.5 * (n - 1);
  platform::CameraModel m;
  m.geometry = platform::Cahv{p, a, f * h_unit + c * a, f * v_unit + c * a};
  m.width_px = n;
  m.height_px = n;
  return m;
}

RenderSettings clean() {
  RenderSettings s;
  s.noise = false;
  return s;
}

TEST(Renderer, SunFromLocalTime) {
  const SunSpec equator{0.0, 0.0};
  EXPECT_NEAR(sun_direction_W(12.0, equator).z(), 1.0, 1e-12);
  const Vec3 morning = sun_direction_W(6.0, equator);  // rising in the east: −y in the site frame
  EXPECT_NEAR(morning.y(), -1.0, 1e-12);
  const Vec3 evening = sun_direction_W(18.0, equator);
  EXPECT_NEAR(evening.y(), 1.0, 1e-12);
  // South of the equator the noon sun stands to the north (+x), at 90° − latitude.
  const SunSpec gusev{math::deg_to_rad(-14.57), 0.0};
  const Vec3 noon = sun_direction_W(12.0, gusev);
  EXPECT_GT(noon.x(), 0.0);
  EXPECT_NEAR(std::asin(noon.z()), math::deg_to_rad(90.0 - 14.57), 1e-12);
  EXPECT_LT(sun_direction_W(11.0, gusev).z(), noon.z());
  EXPECT_LT(sun_direction_W(1.0, gusev).z(), 0.0);  // night
}

// Every pixel's ray meets the plane z = 0 where the range says, through each model kind.
TEST(Renderer, RangeOnFlatGroundMatchesThePlaneForEveryModel) {
  const Terrain terrain = flat_terrain();
  const WorldIndex world(terrain);
  Renderer renderer(world, 3, clean());
  const auto params = platform::ParamSet::for_profile(platform::Profile::spirit);
  std::vector<platform::CameraModel> models = {pinhole({0, 0, 1.5}, {1, 0, -1}, {0, 0, 1}, 64, 60.0)};
  for (const platform::CameraId id : {platform::CameraId::navcam, platform::CameraId::front_hazcam}) {
    const auto rig = platform::rover_stereo_rig(id, params);
    ASSERT_TRUE(rig.has_value());
    const auto small = platform::downsample(rig->left, 8);  // 128²
    ASSERT_TRUE(small.has_value());
    models.push_back(*small);
  }
  RoverScene scene = rover_scene_at_rest(math::Pose3::Identity());
  scene.visible = false;
  for (const auto& model : models) {
    RenderedImage img;
    ASSERT_TRUE(renderer.render(model, scene, sun_direction_W(11.0), 0, img).has_value());
    int ground = 0;
    for (int y = 0; y < model.height_px; ++y) {
      for (int x = 0; x < model.width_px; ++x) {
        const std::size_t i = img.pixel(x, y);
        const auto ray = platform::unproject(model, math::Vec2(x, y));
        ASSERT_TRUE(ray.has_value());
        if (ray->direction.z() >= 0.0) {
          EXPECT_EQ(img.surface[i], Surface::sky);
          continue;
        }
        const double t_plane = -ray->origin.z() / ray->direction.z();
        if (t_plane > renderer.settings().max_range_m) continue;
        // The field is 20 m across: rays leaving it see sky.
        const Vec3 p = ray->origin + t_plane * ray->direction;
        if (std::fabs(p.x()) > 9.9 || std::fabs(p.y()) > 9.9) continue;
        ASSERT_EQ(img.surface[i], Surface::ground) << name(model.kind()) << " pixel " << x << ", " << y;
        EXPECT_NEAR(img.range_m[i], t_plane, 2e-5 * t_plane + 1e-5) << name(model.kind()) << " " << x << ", " << y;
        ++ground;
      }
    }
    EXPECT_GT(ground, model.width_px * model.height_px / 3) << name(model.kind());
  }
}

TEST(Renderer, RockFaceAtItsDistanceAndShadowOnTheFarSide) {
  // A block rock 0.6 m across, 0.5 m tall, 3 m ahead of a camera looking along +x.
  Rock block;
  block.x_m = 3.0;
  block.y_m = 0.0;
  block.diameter_m = 0.6;
  block.height_m = 0.5;
  block.shape = RockShape::block;
  const Terrain terrain = flat_terrain({block});
  const WorldIndex world(terrain);
  Renderer renderer(world, 3, clean());
  RoverScene scene = rover_scene_at_rest(math::Pose3::Identity());
  scene.visible = false;
  const auto model = pinhole({0, 0, 0.25}, {1, 0, 0}, {0, 0, 1}, 65, 200.0);
  RenderedImage img;
  // Sun low in the "west" (+y) so the shadow falls toward −y, beside the rock.
  const Vec3 sun = Vec3(0.0, 1.0, 0.5).normalized();
  ASSERT_TRUE(renderer.render(model, scene, sun, 0, img).has_value());
  const std::size_t centre = img.pixel(32, 32);
  ASSERT_EQ(img.surface[centre], Surface::rock);
  // The 12-sided prism (rock_shape.hpp) has a vertex at azimuth 180°, toward the camera, 0.3 m
  // from the centre; the camera's ray runs 0.25 m up, along that vertical edge.
  EXPECT_NEAR(img.range_m[centre], 3.0 - 0.3, 1e-3);

  // The ground toward −y from the rock (behind it from the sun) is in shadow: darker than the same
  // ground with shadows off; on the sun's side nothing changes.
  RenderSettings no_shadows = clean();
  no_shadows.shadows = false;
  Renderer flat_lit(world, 3, no_shadows);
  RenderedImage lit;
  ASSERT_TRUE(flat_lit.render(model, scene, sun, 0, lit).has_value());
  const auto top = pinhole({3.0, 0.0, 6.0}, {0, 0, -1}, {1, 0, 0}, 65, 120.0);  // down, 5 cm pixels
  RenderedImage top_shadow;
  RenderedImage top_lit;
  ASSERT_TRUE(renderer.render(top, scene, sun, 0, top_shadow).has_value());
  ASSERT_TRUE(flat_lit.render(top, scene, sun, 0, top_lit).has_value());
  int darker_minus_y = 0;
  int changed_plus_y = 0;
  for (int y = 0; y < 65; ++y) {
    for (int x = 0; x < 65; ++x) {
      const std::size_t i = top_shadow.pixel(x, y);
      if (top_shadow.surface[i] != Surface::ground) continue;
      const auto ray = platform::unproject(top, math::Vec2(x, y));
      const Vec3 p = ray->origin + static_cast<double>(top_shadow.range_m[i]) * ray->direction;
      const int diff = int{top_lit.image.data()[i]} - int{top_shadow.image.data()[i]};
      if (p.y() < -0.35 && std::fabs(p.x() - 3.0) < 0.25 && p.y() > -1.0) darker_minus_y += diff > 10 ? 1 : 0;
      if (p.y() > 0.35) changed_plus_y += diff != 0 ? 1 : 0;
    }
  }
  EXPECT_GT(darker_minus_y, 60);  // of the ~130 ground pixels there
  EXPECT_EQ(changed_plus_y, 0);
}

TEST(Renderer, DeterministicAndNoiseIsPerFrame) {
  const Terrain terrain = flat_terrain();
  const WorldIndex world(terrain);
  Renderer a(world, 11);
  Renderer b(world, 11);
  const auto model = pinhole({0, 0, 1.5}, {1, 0, -1}, {0, 0, 1}, 64, 60.0);
  const RoverScene scene = rover_scene_at_rest(math::Pose3::Identity());
  RenderedImage ia;
  RenderedImage ib;
  RenderedImage ic;
  ASSERT_TRUE(a.render(model, scene, sun_direction_W(11.0), 5, ia).has_value());
  ASSERT_TRUE(b.render(model, scene, sun_direction_W(11.0), 5, ib).has_value());
  ASSERT_TRUE(a.render(model, scene, sun_direction_W(11.0), 6, ic).has_value());
  EXPECT_EQ(ia.image.size(), ib.image.size());
  EXPECT_TRUE(std::equal(ia.image.data(), ia.image.data() + ia.image.size(), ib.image.data()));
  // Another frame: only the read noise differs (σ = 1.2 DN per frame, so the difference ≈ 1.7).
  double sum2 = 0.0;
  for (std::size_t i = 0; i < ia.image.size(); ++i) {
    const double d = static_cast<double>(ia.image.data()[i]) - static_cast<double>(ic.image.data()[i]);
    sum2 += d * d;
  }
  const double rms = std::sqrt(sum2 / static_cast<double>(ia.image.size()));
  EXPECT_GT(rms, 1.2);
  EXPECT_LT(rms, 2.3);
}

// The front HAZCAM sees the front wheels at its sides and the stowed arm across the bottom of its
// image (below the rays that meet the ground 0.3 m ahead, Spirit's nearest stereo range); steering
// the wheels moves them in the image.
TEST(Renderer, HazcamSeesTheWheelsAndTheArm) {
  const Terrain terrain = flat_terrain();
  const WorldIndex world(terrain);
  Renderer renderer(world, 3, clean());
  const auto params = platform::ParamSet::for_profile(platform::Profile::spirit);
  const auto rig = platform::rover_stereo_rig(platform::CameraId::front_hazcam, params);
  ASSERT_TRUE(rig.has_value());
  const auto model = platform::downsample(rig->left, 4);
  ASSERT_TRUE(model.has_value());
  RenderedImage straight;
  RenderedImage steered;
  ASSERT_TRUE(renderer.render(*model, rover_scene_at_rest(math::Pose3::Identity()), sun_direction_W(11.0), 0, straight)
                  .has_value());
  ASSERT_TRUE(renderer
                  .render(*model, rover_scene_at_rest(math::Pose3::Identity(), {0.4, 0.0, 0.4, 0.0}),
                          sun_direction_W(11.0), 0, steered)
                  .has_value());
  std::array<int, kSurfaceCount> count{};
  int wheel_left_half = 0;
  int wheel_right_half = 0;
  int arm_bottom_half = 0;
  int arm_top_row = model->height_px;
  int moved = 0;
  for (int y = 0; y < model->height_px; ++y) {
    for (int x = 0; x < model->width_px; ++x) {
      const std::size_t i = straight.pixel(x, y);
      ++count[static_cast<std::size_t>(straight.surface[i])];
      if (straight.surface[i] == Surface::wheel) (x < model->width_px / 2 ? wheel_left_half : wheel_right_half)++;
      if (straight.surface[i] == Surface::arm) {
        if (y >= model->height_px / 2) ++arm_bottom_half;
        arm_top_row = std::min(arm_top_row, y);
      }
      if ((straight.surface[i] == Surface::wheel) != (steered.surface[i] == Surface::wheel)) ++moved;
    }
  }
  EXPECT_GT(wheel_left_half, 200);   // the right front wheel (image left: y < 0 is to the right)
  EXPECT_GT(wheel_right_half, 200);
  EXPECT_GT(arm_bottom_half, 500);
  EXPECT_EQ(count[static_cast<std::size_t>(Surface::arm)], arm_bottom_half);
  std::printf("front HAZCAM: the arm's top row %d of %d\n", arm_top_row, model->height_px);
  EXPECT_GT(moved, 50);
  EXPECT_EQ(count[static_cast<std::size_t>(Surface::panel)], 0);  // the panel is behind the camera
  // The rear HAZCAM sees the solar panel's edge at the top of its image.
  const auto rear = platform::rover_stereo_rig(platform::CameraId::rear_hazcam, params);
  ASSERT_TRUE(rear.has_value());
  const auto rear_model = platform::downsample(rear->left, 4);
  RenderedImage back;
  ASSERT_TRUE(
      renderer.render(*rear_model, rover_scene_at_rest(math::Pose3::Identity()), sun_direction_W(11.0), 0, back)
          .has_value());
  int panel_top = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < rear_model->width_px; ++x) panel_top += back.surface[back.pixel(x, y)] == Surface::panel ? 1 : 0;
  }
  EXPECT_GT(panel_top, 100);
}

TEST(Renderer, RefusesAnInvalidModel) {
  const Terrain terrain = flat_terrain();
  const WorldIndex world(terrain);
  Renderer renderer(world, 3);
  auto model = pinhole({0, 0, 1.5}, {1, 0, -1}, {0, 0, 1}, 16, 20.0);
  std::get<platform::Cahv>(model.geometry).a = Vec3(std::nan(""), 0, 0);
  RenderedImage img;
  EXPECT_FALSE(renderer.render(model, rover_scene_at_rest(math::Pose3::Identity()), sun_direction_W(11.0), 0, img)
                   .has_value());
}

}  // namespace
}  // namespace mer::sim
