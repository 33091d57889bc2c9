// map_png_test.cpp — map.png (outputs/map_png.hpp, the OpenCV adapter): geometry, every layer
// where it belongs (read back from the decoded pixels), determinism, a bad map layer refused.
#include "mer/sim/outputs/map_png.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "fixture.hpp"

namespace mer::sim::test {
namespace {

cv::Mat decode(const std::vector<std::uint8_t>& png) { return cv::imdecode(png, cv::IMREAD_COLOR); }

bool has_colour_near(const cv::Mat& img, std::array<int, 2> px, const Bgr& c, int radius) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const int x = px[0] + dx;
      const int y = px[1] + dy;
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      const auto v = img.at<cv::Vec3b>(y, x);
      if (v[0] == c[0] && v[1] == c[1] && v[2] == c[2]) return true;
    }
  }
  return false;
}

TEST_F(OutputsTest, MapPngHasTheRightSizeAndTheLayers) {
  const MapGeometry g = map_geometry(terrain);
  // 20 m x 10 m: 8 px/m would give 160 px, so it is raised to 400 / 20 = 20 px/m.
  EXPECT_DOUBLE_EQ(g.pixels_per_m, 20.0);
  EXPECT_EQ(g.map_width_px, 400);
  EXPECT_EQ(g.map_height_px, 200);
  EXPECT_GT(g.legend_height_px, 0);

  auto png = map_png(run, terrain);
  ASSERT_TRUE(png.has_value()) << png.error();
  EXPECT_EQ(*png, *map_png(run, terrain));  // deterministic bytes
  const cv::Mat img = decode(*png);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, g.image_width_px());
  EXPECT_EQ(img.cols, 420);
  EXPECT_EQ(img.rows, g.image_height_px());

  // True path: solid, so every interior telemetry point lies on its colour.
  int on_true = 0;
  for (int i = 10; i < 90; ++i) {
    const Pose6 p = true_pose_at(i);
    on_true += has_colour_near(img, g.to_pixel(p.x_m, p.y_m), kMapTruePathBgr, 0) ? 1 : 0;
  }
  EXPECT_EQ(on_true, 80);
  // Estimated path: dashed (9 px on, 7 px off), 1 m (20 px) to the left: along its row about
  // 65 % of the columns carry its colour (the pen's caps shorten the gaps), and there are gaps.
  const auto est_from = g.to_pixel(3.0, 1.0);
  const auto est_to = g.to_pixel(13.0, 1.0);
  int on_est = 0;
  int gaps = 0;
  bool was_on = true;
  for (int x = est_from[0]; x < est_to[0]; ++x) {
    const bool on = has_colour_near(img, {x, est_from[1]}, kMapEstimatedPathBgr, 0) ||
                    has_colour_near(img, {x, est_from[1] - 1}, kMapEstimatedPathBgr, 0) ||
                    has_colour_near(img, {x, est_from[1] + 1}, kMapEstimatedPathBgr, 0);
    on_est += on ? 1 : 0;
    gaps += (was_on && !on) ? 1 : 0;
    was_on = on;
  }
  const int columns = est_to[0] - est_from[0];
  EXPECT_EQ(columns, 200);
  EXPECT_GT(on_est, columns * 4 / 10);
  EXPECT_LT(on_est, columns * 8 / 10);
  EXPECT_GT(gaps, 8);
  // And the true path is not drawn there.
  EXPECT_FALSE(has_colour_near(img, g.to_pixel(8.0, 1.0), kMapTruePathBgr, 2));

  // The hazardous rock at (6, -3) has a red outline 0.4 m (8 px) from its centre.
  EXPECT_TRUE(has_colour_near(img, g.to_pixel(6.0 + 0.4, -3.0), kMapHazardRockBgr, 1));
  // The small rock at (14, -3) (0.15 m high) does not.
  EXPECT_FALSE(has_colour_near(img, g.to_pixel(14.0 + 0.15, -3.0), kMapHazardRockBgr, 2));
  // Keep-out at (12, -2), radius 1 m.
  EXPECT_TRUE(has_colour_near(img, g.to_pixel(12.0, -1.0), kMapKeepoutBgr, 1));

  // Goodness: safe (left half) greenish, obstacle (right half) reddish, unknown (top row) grey.
  const auto at = [&](double x, double y) {
    const auto p = g.to_pixel(x, y);
    return img.at<cv::Vec3b>(p[1], p[0]);
  };
  const cv::Vec3b safe = at(2.5, -4.5);
  const cv::Vec3b obstacle = at(17.5, -4.5);
  const cv::Vec3b unknown = at(17.5, 4.5);
  EXPECT_GT(safe[1], safe[2]);                                 // G > R
  EXPECT_GT(obstacle[2], obstacle[1]);                         // R > G
  EXPECT_LT(std::abs(int{unknown[1]} - int{unknown[2]}), 40);  // no strong hue

  // Without the goodness layer the same place is plain terrain (R > B, tan), not green.
  RunRecord blind = run;
  blind.map.reset();
  const cv::Mat plain = decode(*map_png(blind, terrain));
  const auto p = g.to_pixel(2.5, -4.5);
  const cv::Vec3b tan = plain.at<cv::Vec3b>(p[1], p[0]);
  EXPECT_GT(tan[2], tan[0]);
  EXPECT_NE(tan, safe);
}

TEST_F(OutputsTest, MapPngRejectsAnInconsistentMapLayer) {
  run.map->goodness.pop_back();
  const auto png = map_png(run, terrain);
  ASSERT_FALSE(png.has_value());
  EXPECT_NE(png.error().find("199 goodness"), std::string::npos) << png.error();
}

TEST(OutputsMapGeometry, LargeTerrainIsClampedTo2000PxKeepingAspect) {
  TerrainSpec spec;
  spec.size_x_m = 400.0;
  spec.size_y_m = 100.0;
  spec.resolution_m = 1.0;
  const auto terrain = generate_terrain(spec, 1);
  ASSERT_TRUE(terrain.has_value());
  const MapGeometry g = map_geometry(*terrain);
  EXPECT_DOUBLE_EQ(g.pixels_per_m, 5.0);
  EXPECT_EQ(g.map_width_px, 2000);
  EXPECT_EQ(g.map_height_px, 500);
}

}  // namespace
}  // namespace mer::sim::test
