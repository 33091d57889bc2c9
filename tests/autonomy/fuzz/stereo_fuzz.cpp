// libFuzzer harness for the stereo pipeline (ctest label `fuzz`, via tests/kernel/fuzz/run_fuzz.sh
// --target stereo_fuzz): the pipeline is untrusted code, so any parameters, camera models and
// pixels must give a result or a clean StereoFailure — never a crash, a sanitizer report, a hang
// or an inconsistent result. The oracle, on every input that runs:
//   - the result has one reason per pixel, NaN disparity exactly where the reason is not valid,
//     valid disparities inside the searched range (± ½ px), filter counts that add up;
//   - with camera models every valid pixel has a finite point;
//   - the SSE2 and the AVX2 correlator (where the CPU has AVX2) give the same bits;
//   - an error carries a message.
// Input: FuzzedDataProvider over the bytes (sizes, parameters — some deliberately out of range —,
// the camera mode and numbers, the disparity range, the image mode and pixels).
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "mer/autonomy/stereo.hpp"
#include "mer/platform/camera_model.hpp"

namespace {

using namespace mer;

[[noreturn]] void oracle_failure() { __builtin_trap(); }

double some_double(FuzzedDataProvider& in, double typical) {
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -typical;
    case 3: return in.ConsumeFloatingPoint<double>();
    case 4: return 0.0;
    default: return typical * in.ConsumeFloatingPointInRange(0.0, 2.0);
  }
}

autonomy::StereoParams fuzz_params(FuzzedDataProvider& in) {
  autonomy::StereoParams p;
  p.downsample = in.ConsumeIntegralInRange(0, 4);
  p.rectify = in.ConsumeBool();
  p.gamma = in.ConsumeBool() ? 1.0 : some_double(in, 0.7);
  p.brightness_match = in.ConsumeBool();
  p.prefilter = static_cast<autonomy::PrefilterKind>(in.ConsumeIntegralInRange(0, 2));
  p.prefilter_size = in.ConsumeIntegralInRange(3, 33);
  p.prefilter_cap = in.ConsumeIntegralInRange(0, 130);
  p.window = in.ConsumeIntegralInRange(1, 17);
  p.subpixel = in.ConsumeBool();
  const auto bits = in.ConsumeIntegral<std::uint16_t>();
  for (std::size_t f = 0; f < autonomy::kStereoFilterCount; ++f) p.filters[f] = ((bits >> f) & 1U) != 0;
  p.uniqueness_pct = in.ConsumeBool() ? 10.0 : some_double(in, 20.0);
  p.min_curvature = in.ConsumeIntegralInRange(-1, 300);
  p.lrlos_tolerance_px = in.ConsumeIntegralInRange(-1, 4);
  p.overhang_fraction = in.ConsumeBool() ? 0.15 : some_double(in, 0.5);
  p.overhang_support_px = in.ConsumeIntegralInRange(0, 33);
  p.blob_min_px = in.ConsumeIntegralInRange(0, 500);
  p.blob_step_px = in.ConsumeBool() ? 1.0 : some_double(in, 2.0);
  p.moving_mask_margin_m = in.ConsumeBool() ? 0.05 : some_double(in, 0.1);
  p.min_range_m = in.ConsumeBool() ? 0.3 : some_double(in, 1.0);
  p.max_range_m = in.ConsumeBool() ? 5.0 : some_double(in, 10.0);
  p.simd = autonomy::SimdPath::baseline;
  return p;
}

// Camera modes: 0 none; 1 an epipolar CAHV pair (perturbed); 2 a CAHVOR pair (perturbed, with
// distortion); 3 CAHVORE with arbitrary numbers.
std::optional<autonomy::StereoCameras> fuzz_cameras(FuzzedDataProvider& in, int w, int h) {
  const int mode = in.ConsumeIntegralInRange(0, 3);
  if (mode == 0) return std::nullopt;
  const double f = 40.0 + 40.0 * in.ConsumeProbability<double>();
  const math::Vec3 a{0.0, 0.0, -1.0}, hu{0.0, -1.0, 0.0};
  const math::Vec3 vu = a.cross(hu);
  const math::Vec3 c{0.6, 0.5, 0.9};
  const math::Vec3 hh = f * hu + 0.5 * (w - 1) * a;
  const math::Vec3 vv = f * vu + 0.5 * (h - 1) * a;
  const double b = in.ConsumeBool() ? 0.1 : some_double(in, 0.1);
  const math::Vec3 shift = b * hu + math::Vec3{in.ConsumeFloatingPointInRange(-0.01, 0.01), 0.0, 0.0};
  switch (mode) {
    case 1:
      return autonomy::StereoCameras{platform::CameraModel{platform::Cahv{c, a, hh, vv}, w, h},
                                     platform::CameraModel{platform::Cahv{c + shift, a, hh, vv}, w, h}};
    case 2: {
      const math::Vec3 r{some_double(in, 0.001), some_double(in, 0.01), some_double(in, 0.01)};
      return autonomy::StereoCameras{platform::CameraModel{platform::Cahvor{c, a, hh, vv, a, r}, w, h},
                                     platform::CameraModel{platform::Cahvor{c + shift, a, hh, vv, a, r}, w, h}};
    }
    default: {
      const math::Vec3 r{some_double(in, 0.001), some_double(in, 0.01), some_double(in, 0.01)};
      const math::Vec3 e{some_double(in, 0.001), some_double(in, 0.001), some_double(in, 0.001)};
      const math::Vec3 o = (a + math::Vec3{some_double(in, 0.01), 0.0, 0.0}).normalized();
      const double lin = some_double(in, 0.5);
      return autonomy::StereoCameras{
          platform::CameraModel{platform::Cahvore{c, a, hh, vv, o, r, e, lin}, w, h},
          platform::CameraModel{platform::Cahvore{c + shift, a, hh, vv, o, r, e, lin}, w, h}};
    }
  }
}

void check(const autonomy::StereoResult& r, bool cameras) {
  const std::size_t n = static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
  if (r.disparity.size() != n || r.reason.size() != n) oracle_failure();
  long total = r.valid_count;
  for (const int c : r.removed) total += c;
  if (total != static_cast<long>(n)) oracle_failure();
  int valid = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = r.reason[i] == autonomy::PixelReason::valid;
    if (static_cast<std::size_t>(r.reason[i]) >= autonomy::kPixelReasonCount) oracle_failure();
    if (std::isnan(r.disparity[i]) == ok) oracle_failure();
    if (!ok) continue;
    ++valid;
    if (r.disparity[i] < static_cast<float>(r.range.min_px) - 0.5F ||
        r.disparity[i] > static_cast<float>(r.range.max_px) + 0.5F) {
      oracle_failure();
    }
    if (cameras) {
      if (r.xyz_R.size() != n) oracle_failure();
      for (const float v : r.xyz_R[i]) {
        if (!std::isfinite(v)) oracle_failure();
      }
    }
  }
  if (valid != r.valid_count) oracle_failure();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  autonomy::StereoParams params = fuzz_params(in);
  const int w = in.ConsumeIntegralInRange(0, 72);
  const int h = in.ConsumeIntegralInRange(0, 56);
  autonomy::StereoSetup setup;
  setup.cameras = fuzz_cameras(in, std::max(w, 1), std::max(h, 1));
  if (in.ConsumeBool()) {
    setup.disparities = autonomy::DisparityRange{in.ConsumeIntegralInRange(-2, 80), in.ConsumeIntegralInRange(-2, 200)};
  }
  if (in.ConsumeBool()) {
    const int k = std::max(params.downsample, 1);
    setup.fixed_mask = platform::GrayImage(std::max(w, 1) / k + in.ConsumeIntegralInRange(0, 1), std::max(h, 1) / k, 0);
    for (std::size_t i = 0; i < setup.fixed_mask.size(); ++i) setup.fixed_mask.data()[i] = in.ConsumeBool() ? 255 : 0;
  }
  // Images: 0 bytes from the input, 1 constant, 2 a shifted copy (a real match exists).
  platform::GrayImage left(w, h), right(w, h);
  const int image_mode = in.ConsumeIntegralInRange(0, 2);
  const int shift = in.ConsumeIntegralInRange(0, 20);
  const auto fill = in.ConsumeIntegral<std::uint8_t>();
  for (std::size_t i = 0; i < left.size(); ++i) left.data()[i] = image_mode == 1 ? fill : in.ConsumeIntegral<std::uint8_t>();
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      right.at(x, y) = image_mode == 2 ? left.at(std::min(w - 1, x + shift), y)
                                       : (image_mode == 1 ? fill : in.ConsumeIntegral<std::uint8_t>());
    }
  }
  // A right image of a different size now and then.
  if (in.ConsumeIntegralInRange(0, 15) == 0) right = platform::GrayImage(w + 1, h);

  auto pipe = autonomy::StereoPipeline::create(params, setup);
  if (!pipe) {
    if (pipe.error().message.empty()) oracle_failure();
    return 0;
  }
  auto result = pipe->run(left.view(), right.view());
  if (!result) {
    if (result.error().message.empty()) oracle_failure();
    return 0;
  }
  check(*result, setup.cameras.has_value());
  if (autonomy::avx2_available()) {
    params.simd = autonomy::SimdPath::avx2;
    auto other = autonomy::StereoPipeline::create(params, setup);
    if (!other) oracle_failure();
    auto again = other->run(left.view(), right.view());
    if (!again) oracle_failure();
    if (again->reason != result->reason || again->removed != result->removed ||
        std::memcmp(again->disparity.data(), result->disparity.data(), result->disparity.size() * sizeof(float)) != 0) {
      oracle_failure();
    }
  }
  return 0;
}
