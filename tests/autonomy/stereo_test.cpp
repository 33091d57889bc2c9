// The MER stereo pipeline (mer/autonomy/stereo.hpp): the correlator against a brute-force 7×7
// SAD, the SSE2 and AVX2 kernels bit for bit, a constructed input for every filter, the
// rectification and triangulation end to end through the rover's real camera models, and the
// untrusted-input contract (any input gives a result or a clean error).
#include "mer/autonomy/stereo.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "mer/platform/camera_rig.hpp"
#include "stereo_scenes.hpp"

namespace mer::autonomy {
namespace {

using platform::GrayImage;

// Everything off: the raw correlator (integer disparity of the least 7×7 SAD, smallest d at ties).
StereoParams bare(int window = 7) {
  StereoParams p;
  p.downsample = 1;
  p.gamma = 1.0;
  p.brightness_match = false;
  p.prefilter = PrefilterKind::none;
  p.window = window;
  p.subpixel = false;
  for (const StereoFilter f : kStereoFilters) p.enable(f, false);
  return p;
}

StereoParams no_camera_defaults() {
  StereoParams p;
  p.downsample = 1;
  p.enable(StereoFilter::overhang, false);
  return p;
}

StereoResult run(const StereoParams& p, const test::Pair& pair, DisparityRange range) {
  StereoSetup setup;
  setup.disparities = range;
  auto pipe = StereoPipeline::create(p, setup);
  EXPECT_TRUE(pipe) << (pipe ? "" : pipe.error().message);
  if (!pipe) return {};
  auto out = pipe->run(pair.left.view(), pair.right.view());
  EXPECT_TRUE(out) << (out ? "" : out.error().message);
  return out ? *std::move(out) : StereoResult{};
}

int count(const StereoResult& r, PixelReason why) {
  int n = 0;
  for (const PixelReason p : r.reason) n += p == why ? 1 : 0;
  return n;
}

// Every pixel has exactly one reason; NaN exactly where it is not valid; counts add up.
void expect_consistent(const StereoResult& r) {
  ASSERT_EQ(r.disparity.size(), static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height));
  ASSERT_EQ(r.reason.size(), r.disparity.size());
  int total = r.valid_count;
  for (const int c : r.removed) total += c;
  EXPECT_EQ(total, r.width * r.height);
  for (std::size_t i = 0; i < r.reason.size(); ++i) {
    EXPECT_EQ(std::isnan(r.disparity[i]), r.reason[i] != PixelReason::valid) << i;
    if (r.reason[i] == PixelReason::valid) {
      EXPECT_GE(r.disparity[i], static_cast<float>(r.range.min_px) - 0.5F);
      EXPECT_LE(r.disparity[i], static_cast<float>(r.range.max_px) + 0.5F);
    }
  }
  EXPECT_EQ(count(r, PixelReason::valid), r.valid_count);
  for (const StereoFilter f : kStereoFilters) EXPECT_EQ(count(r, reason_of(f)), r.removed[index(f)]) << name(f);
}

test::Pair noise_pair(int w, int h, std::uint32_t seed, int d) {
  return test::shifted_pair(w, h, seed, [d](int, int) { return static_cast<double>(d); }, 1.3);
}

TEST(Stereo, CorrelatorIsTheBruteForceSadArgmin) {
  std::mt19937 rng(11);
  for (const int window : {3, 7, 9, 15}) {
    for (const DisparityRange range : {DisparityRange{0, 15}, DisparityRange{3, 40}, DisparityRange{5, 5},
                                       DisparityRange{0, 70}}) {
      // Random bytes, so ties are rare but occur; the rule (smallest d) is part of the contract.
      test::Pair pair{GrayImage(96, 40), GrayImage(96, 40)};
      for (std::size_t i = 0; i < pair.left.size(); ++i) {
        pair.left.data()[i] = static_cast<std::uint8_t>(rng() % 256);
        pair.right.data()[i] = static_cast<std::uint8_t>(rng() % 256);
      }
      for (const SimdPath simd : {SimdPath::baseline, SimdPath::avx2}) {
        if (simd == SimdPath::avx2 && !avx2_available()) continue;
        StereoParams p = bare(window);
        p.simd = simd;
        const StereoResult r = run(p, pair, range);
        expect_consistent(r);
        const int rad = window / 2;
        int checked = 0;
        for (int y = rad; y < 40 - rad; ++y) {
          for (int x = rad + range.min_px; x < 96 - rad; ++x) {
            long best = std::numeric_limits<long>::max();
            int best_d = -1;
            for (int d = range.min_px; d <= std::min(range.max_px, x - rad); ++d) {
              long sad = 0;
              for (int dy = -rad; dy <= rad; ++dy) {
                for (int dx = -rad; dx <= rad; ++dx) {
                  sad += std::abs(pair.left.at(x + dx, y + dy) - pair.right.at(x + dx - d, y + dy));
                }
              }
              if (sad < best) {
                best = sad;
                best_d = d;
              }
            }
            const float got = r.disparity[r.pixel(x, y)];
            ASSERT_FALSE(std::isnan(got)) << "window " << window << " x " << x << " y " << y;
            ASSERT_EQ(static_cast<int>(got), best_d) << "window " << window << " range [" << range.min_px
                                                     << ", " << range.max_px << "] x " << x << " y " << y;
            ++checked;
          }
        }
        EXPECT_GT(checked, 0);
      }
    }
  }
}

TEST(Stereo, Sse2AndAvx2KernelsAgreeBitForBit) {
  if (!avx2_available()) GTEST_SKIP() << "no AVX2 on this CPU: only the baseline kernel exists here";
  std::mt19937 rng(5);
  for (const DisparityRange range : {DisparityRange{0, 0}, DisparityRange{0, 15}, DisparityRange{2, 34},
                                     DisparityRange{0, 63}, DisparityRange{1, 90}}) {
    for (int scene = 0; scene < 3; ++scene) {
      const test::Pair pair = test::shifted_pair(
          160, 90, static_cast<std::uint32_t>(rng()),
          [&](int x, int y) { return std::min<double>(range.max_px, range.min_px + 0.05 * x + 0.1 * y + scene); });
      StereoParams p = no_camera_defaults();
      p.enable(StereoFilter::overhang, scene == 1);
      p.simd = SimdPath::baseline;
      const StereoResult a = run(p, pair, range);
      p.simd = SimdPath::avx2;
      const StereoResult b = run(p, pair, range);
      expect_consistent(a);
      ASSERT_EQ(a.reason, b.reason);
      ASSERT_EQ(a.removed, b.removed);
      ASSERT_EQ(std::memcmp(a.disparity.data(), b.disparity.data(), a.disparity.size() * sizeof(float)), 0);
    }
  }
}

TEST(Stereo, RecoversAKnownSlantedSurfaceToSubpixelAccuracy) {
  const auto truth = [](int x, int y) { return 6.0 + 0.03 * x + 0.02 * y; };
  const test::Pair pair = test::shifted_pair(200, 120, 3, truth);
  const StereoResult r = run(no_camera_defaults(), pair, DisparityRange{0, 20});
  expect_consistent(r);
  int valid = 0;
  double err2 = 0.0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 200; ++x) {
      const double d = r.disparity[r.pixel(x, y)];
      if (std::isnan(d)) continue;
      ++valid;
      err2 += (d - truth(x, y)) * (d - truth(x, y));
      EXPECT_LT(std::abs(d - truth(x, y)), 1.0) << x << "," << y;
    }
  }
  EXPECT_GT(valid, 200 * 120 * 6 / 10);
  EXPECT_LT(std::sqrt(err2 / valid), 0.25);  // sub-pixel, not integer, accuracy
}

TEST(Stereo, BorderRemovesTheEdgesAndTheShortestCutSearches) {
  const test::Pair pair = noise_pair(120, 60, 4, 8);  // true disparity 8
  const StereoResult r = run(no_camera_defaults(), pair, DisparityRange{0, 20});
  expect_consistent(r);
  int band_valid = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 120; ++x) {
      const std::size_t i = r.pixel(x, y);
      const bool edge = y < 3 || y >= 57 || x >= 117 || x < 3;  // window 7: off the image
      if (edge) {
        EXPECT_EQ(r.reason[i], PixelReason::border) << x << "," << y;
        continue;
      }
      if (x >= 3 + 20) continue;
      // The left edge cuts the search short (d <= x - 3): cut to less than half the range (x - 3
      // < 10) it is border, else searched over what fits.
      if (x - 3 < 10) {
        EXPECT_EQ(r.reason[i], PixelReason::border) << x << "," << y;
        continue;
      }
      EXPECT_NE(r.reason[i], PixelReason::border) << x << "," << y;
      if (r.valid(i)) {
        ++band_valid;
        EXPECT_NEAR(r.disparity[i], 8.0, 0.5) << x << "," << y;
      }
    }
  }
  EXPECT_GT(band_valid, 10 * 50);
  // Without LRLOS nothing confirms a cut-short search: the band is border again.
  StereoParams no_lr = no_camera_defaults();
  no_lr.enable(StereoFilter::lrlos, false);
  const StereoResult strict = run(no_lr, pair, DisparityRange{0, 20});
  for (int y = 3; y < 57; ++y) {
    for (int x = 0; x < 3 + 20; ++x) EXPECT_EQ(strict.reason[strict.pixel(x, y)], PixelReason::border) << x << "," << y;
  }
  // Off, only the pixels the window cannot reach stay border.
  no_lr.enable(StereoFilter::border, false);
  const StereoResult open = run(no_lr, pair, DisparityRange{0, 20});
  EXPECT_LT(open.removed[index(StereoFilter::border)], strict.removed[index(StereoFilter::border)]);
  expect_consistent(open);
}

TEST(Stereo, FlatFilterRejectsATexturelessPatch) {
  test::Pair pair = noise_pair(120, 80, 6, 6);
  for (int y = 20; y < 60; ++y) {
    for (int x = 50; x < 100; ++x) {
      pair.left.at(x, y) = 128;
      pair.right.at(x - 6, y) = 128;
    }
  }
  const StereoResult r = run(no_camera_defaults(), pair, DisparityRange{0, 16});
  expect_consistent(r);
  int flat = 0, inner = 0;
  for (int y = 24; y < 56; ++y) {
    for (int x = 60; x < 96; ++x) {  // windows entirely inside the patch, in both eyes
      ++inner;
      EXPECT_NE(r.reason[r.pixel(x, y)], PixelReason::valid) << x << "," << y;
      flat += r.reason[r.pixel(x, y)] == PixelReason::flat ? 1 : 0;
    }
  }
  EXPECT_EQ(flat, inner);
}

TEST(Stereo, AmbiguityRejectsARepeatingPattern) {
  // Vertical stripes with a period of 6 px: every sixth disparity matches as well.
  test::Pair pair{GrayImage(120, 60), GrayImage(120, 60)};
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 120; ++x) {
      pair.left.at(x, y) = static_cast<std::uint8_t>(100 + 80 * std::sin(2.0 * math::kPi * x / 6.0));
      pair.right.at(x, y) = static_cast<std::uint8_t>(100 + 80 * std::sin(2.0 * math::kPi * (x + 4) / 6.0));
    }
  }
  const StereoResult r = run(no_camera_defaults(), pair, DisparityRange{0, 30});
  expect_consistent(r);
  // Every search spans several periods (the left edge may cut it to half the range, 15 px): none
  // is unique.
  EXPECT_EQ(r.valid_count, 0);
  EXPECT_GT(r.removed[index(StereoFilter::ambiguity)], 30 * 50);
  StereoParams p = no_camera_defaults();
  p.enable(StereoFilter::ambiguity, false);
  const StereoResult open = run(p, pair, DisparityRange{0, 30});
  EXPECT_EQ(open.removed[index(StereoFilter::ambiguity)], 0);
}

TEST(Stereo, RangeEdgeRejectsMatchesBeyondTheSearch) {
  // Smooth texture (8 px cells): the cost falls steadily toward the true disparity 15, so over
  // the searched 0 … 12 the least cost sits at the far end.
  const test::Pair pair = test::shifted_pair(140, 50, 8, [](int, int) { return 15.0; }, 8.0);
  const StereoResult r = run(no_camera_defaults(), pair, DisparityRange{0, 12});
  expect_consistent(r);
  const int analysed = (140 - 3 - (3 + 12)) * (50 - 6);
  EXPECT_GT(r.removed[index(StereoFilter::range_edge)], analysed * 6 / 10);
  EXPECT_LT(r.valid_count, analysed / 10);
}

TEST(Stereo, CurvatureThresholdRejectsLowContrastTexture) {
  test::Pair pair = noise_pair(120, 60, 9, 5);
  for (std::size_t i = 0; i < pair.left.size(); ++i) {  // squeeze the contrast to ±3 levels
    pair.left.data()[i] = static_cast<std::uint8_t>(125 + pair.left.data()[i] / 40);
    pair.right.data()[i] = static_cast<std::uint8_t>(125 + pair.right.data()[i] / 40);
  }
  StereoParams p = no_camera_defaults();
  p.min_curvature = 0;
  const StereoResult keep = run(p, pair, DisparityRange{0, 12});
  p.min_curvature = 100;
  const StereoResult cut = run(p, pair, DisparityRange{0, 12});
  expect_consistent(cut);
  EXPECT_EQ(keep.removed[index(StereoFilter::curvature)], 0);
  EXPECT_GT(cut.removed[index(StereoFilter::curvature)], keep.valid_count / 2);
}

TEST(Stereo, LeftRightLineOfSightRejectsTheOccludedStrip) {
  // A foreground square at disparity 14 over a background at 4: in the left image the 10 px of
  // background just left of the square are hidden from the right camera.
  const auto truth = [](int x, int y) { return (x >= 80 && x < 140 && y >= 20 && y < 80) ? 14.0 : 4.0; };
  const test::Pair pair = test::shifted_pair(200, 100, 12, truth);
  const StereoResult r = run(no_camera_defaults(), pair, DisparityRange{0, 24});
  expect_consistent(r);
  EXPECT_GT(r.removed[index(StereoFilter::lrlos)], 0);
  int strip = 0, kept_wrong = 0;
  for (int y = 26; y < 74; ++y) {
    for (int x = 72; x < 78; ++x) {  // inside the hidden strip 70 … 79, away from its ends
      ++strip;
      const float d = r.disparity[r.pixel(x, y)];
      kept_wrong += (!std::isnan(d) && std::abs(d - 4.0F) > 1.0F) ? 1 : 0;
    }
  }
  EXPECT_LE(kept_wrong, strip / 10);
  StereoParams p = no_camera_defaults();
  p.enable(StereoFilter::lrlos, false);
  const StereoResult open = run(p, pair, DisparityRange{0, 24});
  int open_wrong = 0;
  for (int y = 26; y < 74; ++y) {
    for (int x = 72; x < 78; ++x) {
      const float d = open.disparity[open.pixel(x, y)];
      open_wrong += (!std::isnan(d) && std::abs(d - 4.0F) > 1.0F) ? 1 : 0;
    }
  }
  EXPECT_GT(open_wrong, kept_wrong);  // the filter is what removes them
}

TEST(Stereo, OverhangRejectsAHorizontalStripeThatLooms) {
  // Ground seen from above: disparity grows toward the bottom of the image; a band of rows
  // 40 … 49 matches at a much larger disparity than the ground below it (a mismatched stripe).
  const auto truth = [](int, int y) { return (y >= 40 && y < 50) ? 30.0 : 5.0 + 0.1 * y; };
  const test::Pair pair = test::shifted_pair(160, 120, 13, truth);
  StereoParams p = no_camera_defaults();
  p.enable(StereoFilter::overhang, true);
  const StereoResult r = run(p, pair, DisparityRange{0, 40});
  expect_consistent(r);
  int band = 0, overhang = 0, ground_overhang = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 50; x < 150; ++x) {
      const PixelReason why = r.reason[r.pixel(x, y)];
      if (y >= 43 && y < 47) {
        ++band;
        overhang += why == PixelReason::overhang ? 1 : 0;
      } else if (y >= 60) {
        ground_overhang += why == PixelReason::overhang ? 1 : 0;
      }
    }
  }
  EXPECT_GT(overhang, band * 8 / 10);
  EXPECT_EQ(ground_overhang, 0);
}

TEST(Stereo, BlobRemovesASmallIsolatedRegion) {
  // Textureless everywhere except a 12 × 12 textured island: a few hundred valid pixels (windows
  // that overlap the island match too), fewer than blob_min_px = 1000 and cut off from anything.
  test::Pair pair = noise_pair(100, 60, 14, 3);
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 100; ++x) {
      const bool island = x >= 50 && x < 62 && y >= 24 && y < 36;
      if (!island) pair.left.at(x, y) = 90;
      if (!(x + 3 >= 50 && x + 3 < 62 && y >= 24 && y < 36)) pair.right.at(x, y) = 90;
    }
  }
  StereoParams p = no_camera_defaults();
  p.blob_min_px = 1000;
  const StereoResult r = run(p, pair, DisparityRange{0, 10});
  expect_consistent(r);
  EXPECT_GT(r.removed[index(StereoFilter::blob)], 0);
  EXPECT_EQ(r.valid_count, 0);
  p.enable(StereoFilter::blob, false);
  const StereoResult open = run(p, pair, DisparityRange{0, 10});
  EXPECT_EQ(open.valid_count, r.removed[index(StereoFilter::blob)]);
}

TEST(Stereo, FixedMaskRemovesExactlyTheMaskedPixels) {
  const test::Pair pair = noise_pair(100, 60, 15, 5);
  GrayImage mask(100, 60, 0);
  for (int y = 10; y < 30; ++y) {
    for (int x = 40; x < 70; ++x) mask.at(x, y) = 255;
  }
  StereoSetup setup;
  setup.disparities = DisparityRange{0, 10};
  setup.fixed_mask = mask;
  auto pipe = StereoPipeline::create(no_camera_defaults(), setup);
  ASSERT_TRUE(pipe);
  const auto r = pipe->run(pair.left.view(), pair.right.view());
  ASSERT_TRUE(r);
  expect_consistent(*r);
  EXPECT_EQ(r->removed[index(StereoFilter::fixed_mask)], 20 * 30);
  for (int y = 10; y < 30; ++y) {
    for (int x = 40; x < 70; ++x) EXPECT_EQ(r->reason[r->pixel(x, y)], PixelReason::fixed_mask);
  }
  GrayImage wrong(10, 10);
  setup.fixed_mask = wrong;
  auto bad = StereoPipeline::create(no_camera_defaults(), setup);
  ASSERT_TRUE(bad);  // without models the mask is checked against the images
  EXPECT_EQ(bad->run(pair.left.view(), pair.right.view()).error().code, StereoError::bad_mask);
}

// A rectified CAHV pair above the rover's left front wheel, looking straight down.
StereoCameras wheel_cameras(double height_m, double baseline_m, double f_px, int size) {
  platform::Cahv l;
  const math::Vec3 a{0.0, 0.0, -1.0};      // down
  const math::Vec3 h_unit{0.0, -1.0, 0.0};  // image rows run toward −y
  const math::Vec3 v_unit = a.cross(h_unit);
  const double c = 0.5 * (size - 1);
  l.c = math::Vec3{0.625, 0.5 + 0.5 * baseline_m, height_m};
  l.a = a;
  l.h = f_px * h_unit + c * a;
  l.v = f_px * v_unit + c * a;
  platform::Cahv r = l;
  r.c = l.c + baseline_m * h_unit;
  return StereoCameras{platform::as_model(l, size, size), platform::as_model(r, size, size)};
}

TEST(Stereo, MovingMaskRemovesPointsInsideTheWheelsSweptVolume) {
  // Cameras 0.9 m above the ground over the left front wheel; the scene is a plane 0.8 m below
  // them (z = 0.1 m, inside the wheel's volume near its axis, outside it far off).
  const double f = 100.0, b = 0.1;
  const StereoCameras cams = wheel_cameras(0.9, b, f, 160);
  const double d = f * b / 0.8;  // 12.5 px
  const test::Pair pair = test::shifted_pair(160, 160, 16, [d](int, int) { return d; });
  StereoParams p = no_camera_defaults();
  p.rectify = false;  // the pair is already an epipolar CAHV pair
  StereoSetup setup;
  setup.cameras = cams;
  auto pipe = StereoPipeline::create(p, setup);
  ASSERT_TRUE(pipe) << pipe.error().message;
  const auto r = pipe->run(pair.left.view(), pair.right.view());
  ASSERT_TRUE(r) << r.error().message;
  expect_consistent(*r);
  const auto volumes = platform::moving_vehicle_volumes(p.moving_mask_margin_m);
  int inside = 0, outside_valid = 0, off_plane = 0;
  for (std::size_t i = 0; i < r->reason.size(); ++i) {
    if (r->reason[i] == PixelReason::moving_mask) ++inside;
    if (r->reason[i] != PixelReason::valid) continue;
    ++outside_valid;
    const auto& q = r->xyz_R[i];
    off_plane += std::abs(static_cast<double>(q[2]) - 0.1) > 0.02 ? 1 : 0;  // the plane z = 0.1 m
    const double dx = static_cast<double>(q[0]) - volumes[0].x_m;
    const double dy = static_cast<double>(q[1]) - volumes[0].y_m;
    EXPECT_GT(std::hypot(dx, dy), volumes[0].radius_m - 1e-6);  // no valid point in the volume
  }
  EXPECT_GT(inside, 1000);
  EXPECT_GT(outside_valid, 1000);
  EXPECT_LT(off_plane, outside_valid / 20);
}

// Render the ground through a rig's raw models, run the whole MER pipeline from 1024² raw
// images (downsample, rectify, …, triangulate): the points must lie on the ground.
void expect_ground_recovered(platform::CameraId id, double min_range, double max_range, int min_points) {
  const platform::ParamSet params = platform::ParamSet::for_profile(
      id == platform::CameraId::navcam ? platform::Profile::opportunity : platform::Profile::spirit);
  const auto rig = platform::rover_stereo_rig(id, params);
  ASSERT_TRUE(rig);
  const test::Texture tex(21);
  const GrayImage left = test::render_ground(rig->left, tex, 0.012);
  const GrayImage right = test::render_ground(rig->right, tex, 0.012);
  StereoParams p = StereoParams::from(params);
  StereoSetup setup;
  setup.cameras = StereoCameras{rig->left, rig->right};
  auto pipe = StereoPipeline::create(p, setup);
  ASSERT_TRUE(pipe) << pipe.error().message;
  EXPECT_EQ(pipe->disparities().min_px, static_cast<int>(std::floor(pipe->linear_pair()->focal_px *
                                                                     rig->baseline_m / max_range)));
  const auto r = pipe->run(left.view(), right.view());
  ASSERT_TRUE(r) << r.error().message;
  expect_consistent(*r);
  EXPECT_EQ(r->width, 256);
  int points = 0, off_plane = 0;
  for (std::size_t i = 0; i < r->reason.size(); ++i) {
    if (r->reason[i] != PixelReason::valid) continue;
    ++points;
    const math::Vec3 q(r->xyz_R[i][0], r->xyz_R[i][1], r->xyz_R[i][2]);
    const double range = (q - rig->left.c()).norm();
    // Depth error grows with range²: allow 2 % of the range (≈ 0.25 px of disparity).
    off_plane += std::abs(q.z()) > 0.02 * range + 0.01 ? 1 : 0;
    EXPECT_GT(range, 0.9 * min_range);
  }
  EXPECT_GT(points, min_points);
  EXPECT_LT(off_plane, points / 50);
  ::testing::Test::RecordProperty("points", points);
}

TEST(Stereo, NavcamPipelineRecoversTheGroundInTheRoverFrame) {
  expect_ground_recovered(platform::CameraId::navcam, 1.2, 10.0, 20000);
}

TEST(Stereo, FrontHazcamPipelineRecoversTheGroundThroughTheFisheyeModels) {
  expect_ground_recovered(platform::CameraId::front_hazcam, 0.3, 5.0, 10000);
}

TEST(Stereo, UntrustedInputGivesAResultOrACleanError) {
  const StereoParams p = no_camera_defaults();
  StereoSetup setup;
  setup.disparities = DisparityRange{0, 16};
  auto pipe = StereoPipeline::create(p, setup);
  ASSERT_TRUE(pipe);
  for (const int value : {0, 255}) {
    const GrayImage flat(64, 48, static_cast<std::uint8_t>(value));
    const auto r = pipe->run(flat.view(), flat.view());
    ASSERT_TRUE(r);
    expect_consistent(*r);
    EXPECT_EQ(r->valid_count, 0);
  }
  std::mt19937 rng(3);
  GrayImage a(64, 48), b(64, 48);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a.data()[i] = static_cast<std::uint8_t>(rng());
    b.data()[i] = static_cast<std::uint8_t>(rng());
  }
  const auto unrelated = pipe->run(a.view(), b.view());
  ASSERT_TRUE(unrelated);
  expect_consistent(*unrelated);
  // Unrelated images: few pixels pass (5.9 % here: the band whose searches the left image edge
  // cuts short has fewer candidates to refute a chance minimum; 5.0 % when that band was border).
  EXPECT_LT(unrelated->valid_count, 64 * 48 / 16);
  // Sizes that differ, empty views, images smaller than the window: errors or empty results.
  GrayImage small(40, 30);
  EXPECT_EQ(pipe->run(a.view(), small.view()).error().code, StereoError::size_mismatch);
  EXPECT_EQ(pipe->run(platform::GrayView{}, a.view()).error().code, StereoError::bad_image);
  GrayImage tiny(1, 1, 7);
  const auto one = pipe->run(tiny.view(), tiny.view());
  ASSERT_TRUE(one);
  EXPECT_EQ(one->valid_count, 0);
  expect_consistent(*one);
  // A search wider than the image: nothing crashes; every search is cut short by the left edge
  // (what fits is searched), so no valid pixel has a disparity the image cannot hold.
  setup.disparities = DisparityRange{0, 5000};
  auto wide = StereoPipeline::create(p, setup);
  ASSERT_TRUE(wide);
  const auto cut = wide->run(a.view(), b.view());
  ASSERT_TRUE(cut);
  expect_consistent(*cut);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) {
      if (cut->valid(cut->pixel(x, y))) {
        EXPECT_LE(cut->disparity[cut->pixel(x, y)], static_cast<float>(x - 3) + 0.5F);
      }
    }
  }
  // Without LRLOS such searches are border: all of it.
  StereoParams no_lr = p;
  no_lr.enable(StereoFilter::lrlos, false);
  auto wide_strict = StereoPipeline::create(no_lr, setup);
  ASSERT_TRUE(wide_strict);
  const auto all_border = wide_strict->run(a.view(), b.view());
  ASSERT_TRUE(all_border);
  EXPECT_EQ(all_border->removed[index(StereoFilter::border)], 64 * 48);
  // Bad ranges and parameters are refused at creation.
  setup.disparities = DisparityRange{5, 2};
  EXPECT_EQ(StereoPipeline::create(p, setup).error().code, StereoError::bad_range);
  setup.disparities.reset();
  EXPECT_EQ(StereoPipeline::create(p, setup).error().code, StereoError::bad_range);
  setup.disparities = DisparityRange{0, 10};
  StereoParams even = p;
  even.window = 8;
  EXPECT_EQ(StereoPipeline::create(even, setup).error().code, StereoError::bad_params);
  StereoParams nan_gamma = p;
  nan_gamma.gamma = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(StereoPipeline::create(nan_gamma, setup).error().code, StereoError::bad_params);
}

TEST(Stereo, BadCameraModelsAreCleanErrors) {
  const platform::ParamSet params = platform::ParamSet::for_profile(platform::Profile::spirit);
  auto rig = platform::rover_stereo_rig(platform::CameraId::front_hazcam, params);
  ASSERT_TRUE(rig);
  StereoSetup setup;
  setup.cameras = StereoCameras{rig->left, rig->right};
  std::get<platform::Cahvore>(setup.cameras->left.geometry).a.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(StereoPipeline::create(StereoParams::from(params), setup).error().code, StereoError::bad_model);
  setup.cameras = StereoCameras{rig->right, rig->left};  // swapped eyes
  EXPECT_EQ(StereoPipeline::create(StereoParams::from(params), setup).error().code, StereoError::bad_model);
  setup.cameras = StereoCameras{rig->left, rig->left};  // one camera twice
  EXPECT_EQ(StereoPipeline::create(StereoParams::from(params), setup).error().code, StereoError::bad_model);
  setup.cameras = StereoCameras{rig->left, rig->right};
  auto pipe = StereoPipeline::create(StereoParams::from(params), setup);
  ASSERT_TRUE(pipe);
  GrayImage wrong(640, 480);
  EXPECT_EQ(pipe->run(wrong.view(), wrong.view()).error().code, StereoError::size_mismatch);
}

TEST(Stereo, IsDeterministic) {
  const test::Pair pair = test::shifted_pair(180, 100, 17, [](int x, int) { return 3.0 + 0.05 * x; });
  const StereoResult a = run(no_camera_defaults(), pair, DisparityRange{0, 20});
  const StereoResult b = run(no_camera_defaults(), pair, DisparityRange{0, 20});
  EXPECT_EQ(a.reason, b.reason);
  EXPECT_EQ(std::memcmp(a.disparity.data(), b.disparity.data(), a.disparity.size() * sizeof(float)), 0);
}

}  // namespace
}  // namespace mer::autonomy
