// Laws of the stereo pipeline (rapidcheck; ctest runs them with a fixed RC_PARAMS seed): on a
// textured pair with one known disparity anywhere in the search range (at least 1.5 px from its
// ends), for any window from 5 to 11 and any range, (1) at most 2 % of the valid pixels (plus
// one) are more than 1 px from the truth, (2) at least half the pixels the correlator can reach
// are valid, and (3) the two kernels agree bit for bit.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>
#include <cstring>

#include "mer/autonomy/stereo.hpp"
#include "stereo_scenes.hpp"

namespace mer::autonomy {
namespace {

RC_GTEST_PROP(StereoLaws, AKnownDisparityIsFoundWhereverItIsInTheRange, ()) {
  const int window = *rc::gen::element(5, 7, 9, 11);
  const int d_min = *rc::gen::inRange(0, 12);
  const int d_max = d_min + *rc::gen::inRange(4, 40);
  // Away from the range ends (a minimum there is range_edge by design).
  const double truth = d_min + 1.5 + (d_max - d_min - 3.0) * *rc::gen::inRange(0, 1001) / 1000.0;
  const auto seed = *rc::gen::inRange<std::uint32_t>(0, 1U << 30);
  const int w = *rc::gen::inRange(d_max + window + 30, 160);
  const int h = *rc::gen::inRange(window + 24, 60);
  const test::Pair pair = test::shifted_pair(w, h, seed, [truth](int, int) { return truth; });
  StereoParams p;
  p.downsample = 1;
  p.window = window;
  p.enable(StereoFilter::overhang, false);
  p.simd = SimdPath::baseline;
  StereoSetup setup;
  setup.disparities = DisparityRange{d_min, d_max};
  auto pipe = StereoPipeline::create(p, setup);
  RC_ASSERT(pipe.has_value());
  const auto r = pipe->run(pair.left.view(), pair.right.view());
  RC_ASSERT(r.has_value());
  const int rad = window / 2;
  int reachable = 0, valid = 0, wrong = 0;
  for (int y = rad; y < h - rad; ++y) {
    for (int x = rad + d_max; x < w - rad; ++x) {
      ++reachable;
      const float d = r->disparity[r->pixel(x, y)];
      if (std::isnan(d)) continue;
      ++valid;
      wrong += std::abs(static_cast<double>(d) - truth) > 1.0 ? 1 : 0;
    }
  }
  RC_ASSERT(wrong <= valid / 50 + 1);  // block matching's bad-pixel rate, not zero
  RC_ASSERT(valid >= reachable / 2);
  if (avx2_available()) {
    p.simd = SimdPath::avx2;
    auto fast = StereoPipeline::create(p, setup);
    RC_ASSERT(fast.has_value());
    const auto q = fast->run(pair.left.view(), pair.right.view());
    RC_ASSERT(q.has_value());
    RC_ASSERT(q->reason == r->reason);
    RC_ASSERT(std::memcmp(q->disparity.data(), r->disparity.data(), r->disparity.size() * sizeof(float)) == 0);
  }
}

}  // namespace
}  // namespace mer::autonomy
