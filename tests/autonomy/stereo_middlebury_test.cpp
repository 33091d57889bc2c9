// The stereo pipeline on the Middlebury v2 benchmark (tsukuba, venus, teddy, cones), with
// OpenCV's StereoBM run in the same test at OpenCV's own regression-test settings (numDisparities
// and blockSize per set from opencv_extra's stereobm_params.xml; everything else StereoBM's
// defaults; one thread).
//
// The metric is OpenCV's regression test's: the fraction of "bad" pixels (|d − truth| > 1 px at
// the dataset's scale) among the known, non-occluded pixels more than max(10, blockSize/2) px
// from the image edge, where a pixel with no disparity counts as bad (StereoBM's invalid value
// −1). Reported as well: the density (pixels with a disparity) and the error among the pixels
// that have one.
//
// Asserted:
//   1. StereoBM reproduces OpenCV's recorded values within 0.01 (the evaluation is OpenCV's).
//   2. Ours, one configuration for all four sets, stays within OpenCV's regression bounds
//      (shared/data/README.md: tsukuba 0.126, venus 0.148, teddy 0.202, cones 0.173).
//   3. At equal density ours is more accurate: the uniqueness margin is raised until our
//      density falls to StereoBM's, and there our error among valid pixels is below StereoBM's.
// Printed: the table of all figures (the README quotes it), including the MER 7×7 defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "mer/autonomy/opencv_image.hpp"
#include "mer/autonomy/stereo.hpp"

namespace mer::autonomy {
namespace {

struct Set {
  const char* name;
  int scale;      // groundtruth.png / scale = disparity
  int ndisp;      // OpenCV's test settings
  int block;
  double bound;   // OpenCV's recorded borderedNoOcclBadPxlsFraction
};

constexpr Set kSets[] = {{"tsukuba", 16, 16, 21, 0.126}, {"venus", 8, 32, 43, 0.148},
                         {"teddy", 4, 48, 15, 0.202}, {"cones", 4, 64, 11, 0.173}};

struct Data {
  cv::Mat left, right;  // grey
  cv::Mat truth;        // CV_32F disparity
  cv::Mat mask;         // CV_8U, 255 = evaluated
};

Data load(const Set& s) {
  const std::string dir = std::string(MER_MIDDLEBURY_DIR) + "/" + s.name + "/";
  Data d;
  cv::cvtColor(cv::imread(dir + "imL.png"), d.left, cv::COLOR_BGR2GRAY);
  cv::cvtColor(cv::imread(dir + "imR.png"), d.right, cv::COLOR_BGR2GRAY);
  const cv::Mat gt = cv::imread(dir + "groundtruth.png", cv::IMREAD_GRAYSCALE);
  const cv::Mat nonocc = cv::imread(dir + "nonocc.png", cv::IMREAD_GRAYSCALE);
  gt.convertTo(d.truth, CV_32F, 1.0 / s.scale);
  d.mask = cv::Mat::zeros(gt.size(), CV_8U);
  const int border = std::max(10, s.block / 2);
  for (int y = border; y < gt.rows - border; ++y) {
    for (int x = border; x < gt.cols - border; ++x) {
      if (nonocc.at<std::uint8_t>(y, x) == 255 && gt.at<std::uint8_t>(y, x) != 0) d.mask.at<std::uint8_t>(y, x) = 255;
    }
  }
  return d;
}

struct Score {
  double bad_all = 0.0;    // OpenCV's metric: missing counts as bad
  double density = 0.0;
  double bad_valid = 0.0;  // among pixels with a disparity
};

// disparity: CV_32F, NaN or negative = none.
Score score(const Data& d, const cv::Mat& disparity) {
  long n = 0, valid = 0, bad = 0, bad_valid = 0;
  for (int y = 0; y < d.mask.rows; ++y) {
    for (int x = 0; x < d.mask.cols; ++x) {
      if (d.mask.at<std::uint8_t>(y, x) == 0) continue;
      ++n;
      const float v = disparity.at<float>(y, x);
      const float g = d.truth.at<float>(y, x);
      if (std::isnan(v) || v < 0.0F) {
        bad += std::abs(-1.0F - g) > 1.0F ? 1 : 0;
        continue;
      }
      ++valid;
      const bool wrong = std::abs(v - g) > 1.0F;
      bad += wrong ? 1 : 0;
      bad_valid += wrong ? 1 : 0;
    }
  }
  return Score{static_cast<double>(bad) / static_cast<double>(n), static_cast<double>(valid) / static_cast<double>(n),
               static_cast<double>(bad_valid) / static_cast<double>(std::max(valid, 1L))};
}

cv::Mat stereo_bm(const Set& s, const Data& d) {
  cv::setNumThreads(1);
  auto bm = cv::StereoBM::create(s.ndisp, s.block);
  cv::Mat fixed;
  bm->compute(d.left, d.right, fixed);
  cv::Mat out;
  fixed.convertTo(out, CV_32F, 1.0 / static_cast<double>(static_cast<int>(cv::StereoMatcher::DISP_SCALE)));
  return out;
}

// Ours on an already rectified pair: no models, no downsampling; the rover-terrain filters that
// assume a camera looking at the ground (overhang) or a rover in view (masks) are off. The same
// search as StereoBM: 0 … numDisparities − 1.
StereoParams middlebury_params(int window, double uniqueness_pct) {
  StereoParams p;
  p.downsample = 1;
  p.gamma = 1.0;
  p.window = window;
  p.min_curvature = 0;
  p.blob_min_px = 100;
  p.uniqueness_pct = uniqueness_pct;
  p.enable(StereoFilter::overhang, false);
  return p;
}

cv::Mat ours(const Set& s, const Data& d, const StereoParams& p) {
  StereoSetup setup;
  setup.disparities = DisparityRange{0, s.ndisp - 1};
  auto pipe = StereoPipeline::create(p, setup);
  EXPECT_TRUE(pipe);
  auto r = pipe->run(as_view(d.left), as_view(d.right));
  EXPECT_TRUE(r);
  cv::Mat out(d.left.size(), CV_32F);
  for (int y = 0; y < out.rows; ++y) {
    for (int x = 0; x < out.cols; ++x) out.at<float>(y, x) = r->disparity[r->pixel(x, y)];
  }
  return out;
}

constexpr int kDenseWindow = 11;

TEST(StereoMiddlebury, WithinOpenCvBoundsAndMoreAccurateThanStereoBmAtEqualDensity) {
  std::printf("%-8s | %-28s | %-28s | %-28s | %s\n", "set", "StereoBM (OpenCV's settings)",
              "ours, window 11, dense", "ours at StereoBM's density", "ours, MER defaults (7x7)");
  std::printf("%-8s | %8s %8s %10s | %8s %8s %10s | %8s %8s %10s | %8s %8s %10s\n", "", "bad", "density",
              "bad|valid", "bad", "density", "bad|valid", "bad", "density", "bad|valid", "bad", "density", "bad|valid");
  for (const Set& s : kSets) {
    const Data d = load(s);
    ASSERT_FALSE(d.left.empty()) << s.name;
    const Score bm = score(d, stereo_bm(s, d));
    // 1. The evaluation is OpenCV's: StereoBM lands on OpenCV's recorded value.
    EXPECT_NEAR(bm.bad_all, s.bound, 0.01) << s.name;
    // 2. Ours within OpenCV's bounds.
    const Score dense = score(d, ours(s, d, middlebury_params(kDenseWindow, 0.0)));
    EXPECT_LE(dense.bad_all, s.bound) << s.name;
    // 3. At StereoBM's density: raise the uniqueness margin until ours is no denser.
    Score matched = dense;
    double margin = 0.0;
    for (const double pct : {0.0, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0}) {
      matched = score(d, ours(s, d, middlebury_params(kDenseWindow, pct)));
      margin = pct;
      if (matched.density <= bm.density) break;
    }
    EXPECT_LE(matched.density, bm.density) << s.name;
    EXPECT_LT(matched.bad_valid, bm.bad_valid) << s.name << " at uniqueness " << margin << " %";
    const Score mer = score(d, ours(s, d, middlebury_params(7, 10.0)));
    std::printf("%-8s | %8.3f %8.3f %10.4f | %8.3f %8.3f %10.4f | %8.3f %8.3f %10.4f | %8.3f %8.3f %10.4f"
                "   (bound %.3f; matched at uniqueness %.0f %%)\n",
                s.name, bm.bad_all, bm.density, bm.bad_valid, dense.bad_all, dense.density, dense.bad_valid,
                matched.bad_all, matched.density, matched.bad_valid, mer.bad_all, mer.density, mer.bad_valid,
                s.bound, margin);
  }
}

}  // namespace
}  // namespace mer::autonomy
