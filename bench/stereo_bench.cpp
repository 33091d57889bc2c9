// stereo_bench — the MER stereo pipeline against cv::StereoBM on one core, in the same run:
//
//   BM_StereoBM_7x7                cv::StereoBM, blockSize 7, 32 disparities, one thread, on a
//                                  256² rectified pair (its prefilter, texture and uniqueness
//                                  checks and sub-pixel step included: all it does by default)
//   BM_OursSadSubpixel_7x7/<simd>  our correlator alone on the same pair and disparities: 7×7
//                                  SAD, both eyes' minima, parabola sub-pixel (no prefilter, no
//                                  filter)
//   BM_OursPipeline_256/<simd>     the whole pipeline from the same rectified pair: photometric,
//                                  x-Sobel prefilter, SAD + sub-pixel and every filter that
//                                  applies without cameras (the overhang filter included)
//   BM_OursPipeline_256_NoBlobOverhang/avx2  the same without blob and overhang (what StereoBM
//                                  does by default, plus LRLOS)
//   BM_OursMerPipeline_1024/<simd> the whole MER pipeline from raw 1024² NAVCAM images: 4×4
//                                  downsampling, rectification through the linearized CAHVOR
//                                  pair, …, triangulation and the moving vehicle mask; the
//                                  Opportunity search range (1.2–10 m: about 47 disparities)
//
// Each pipeline benchmark reports its stages (ms per run) as counters. After the runs the
// program prints every benchmark's CPU time as a ratio to StereoBM's.
//
//   build/default/bench/stereo_bench
//   build/default/bench/stereo_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "mer/autonomy/opencv_image.hpp"
#include "mer/autonomy/stereo.hpp"
#include "mer/platform/camera_rig.hpp"
#include "stereo_scenes.hpp"

namespace {

using namespace mer;

// A 256² ground-like pair: disparity 4 px at the top to 28 px at the bottom, with three boxes
// ("rocks") standing 6 px nearer than the ground around them.
const test::Pair& rectified_pair() {
  static const test::Pair pair = test::shifted_pair(256, 256, 2006, [](int x, int y) {
    double d = 4.0 + 24.0 * y / 255.0;
    for (const auto& [cx, cy] : {std::pair{60, 150}, std::pair{140, 90}, std::pair{200, 200}}) {
      if (std::abs(x - cx) < 14 && std::abs(y - cy) < 10) d += 6.0;
    }
    return std::min(d, 31.0);
  });
  return pair;
}

autonomy::SimdPath path_of(const benchmark::State& state) {
  return state.range(0) == 1 ? autonomy::SimdPath::avx2 : autonomy::SimdPath::baseline;
}

bool skip_without_avx2(benchmark::State& state) {
  if (state.range(0) == 1 && !autonomy::avx2_available()) {
    state.SkipWithError("no AVX2 on this CPU");
    return true;
  }
  return false;
}

void stage_counters(benchmark::State& state, const std::array<double, autonomy::kStereoStageCount>& sum) {
  for (std::size_t k = 0; k < sum.size(); ++k) {
    state.counters[std::string(autonomy::name(static_cast<autonomy::StereoStage>(k))) + "_ms"] =
        benchmark::Counter(1e3 * sum[k], benchmark::Counter::kAvgIterations);
  }
}

void BM_StereoBM_7x7(benchmark::State& state) {
  cv::setNumThreads(1);
  const test::Pair& p = rectified_pair();
  const cv::Mat left = autonomy::as_mat(p.left.view());
  const cv::Mat right = autonomy::as_mat(p.right.view());
  auto bm = cv::StereoBM::create(32, 7);
  cv::Mat disparity;
  for (auto _ : state) {
    bm->compute(left, right, disparity);
    benchmark::DoNotOptimize(disparity.data);
  }
}
BENCHMARK(BM_StereoBM_7x7)->Unit(benchmark::kMillisecond);

void run_pipeline(benchmark::State& state, const autonomy::StereoParams& params, autonomy::StereoSetup setup,
                  platform::GrayView left, platform::GrayView right) {
  auto pipe = autonomy::StereoPipeline::create(params, std::move(setup));
  if (!pipe) {
    state.SkipWithError(pipe.error().message.c_str());
    return;
  }
  autonomy::StereoResult result;
  std::array<double, autonomy::kStereoStageCount> sum{};
  for (auto _ : state) {
    autonomy::StageTimes t;
    if (!pipe->run(left, right, result, &t)) {
      state.SkipWithError("the pipeline failed");
      return;
    }
    for (std::size_t k = 0; k < sum.size(); ++k) sum[k] += t.seconds[k];
    benchmark::DoNotOptimize(result.disparity.data());
  }
  stage_counters(state, sum);
  state.counters["valid_px"] = result.valid_count;
}

void BM_OursSadSubpixel_7x7(benchmark::State& state) {
  if (skip_without_avx2(state)) return;
  autonomy::StereoParams p;
  p.downsample = 1;
  p.gamma = 1.0;
  p.brightness_match = false;
  p.prefilter = autonomy::PrefilterKind::none;
  for (const auto f : autonomy::kStereoFilters) p.enable(f, false);
  p.simd = path_of(state);
  autonomy::StereoSetup setup;
  setup.disparities = autonomy::DisparityRange{0, 31};
  const test::Pair& pair = rectified_pair();
  run_pipeline(state, p, setup, pair.left.view(), pair.right.view());
}
BENCHMARK(BM_OursSadSubpixel_7x7)->ArgName("avx2")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_OursPipeline_256(benchmark::State& state) {
  if (skip_without_avx2(state)) return;
  autonomy::StereoParams p = autonomy::StereoParams::from(platform::ParamSet::for_profile(platform::Profile::spirit));
  p.downsample = 1;
  p.simd = path_of(state);
  autonomy::StereoSetup setup;
  setup.disparities = autonomy::DisparityRange{0, 31};
  const test::Pair& pair = rectified_pair();
  run_pipeline(state, p, setup, pair.left.view(), pair.right.view());
}
BENCHMARK(BM_OursPipeline_256)->ArgName("avx2")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same without the two filters StereoBM does not run by default (blob ~ its speckle filter,
// and overhang): what the pipeline costs doing what StereoBM does, plus LRLOS.
void BM_OursPipeline_256_NoBlobOverhang(benchmark::State& state) {
  if (skip_without_avx2(state)) return;
  autonomy::StereoParams p = autonomy::StereoParams::from(platform::ParamSet::for_profile(platform::Profile::spirit));
  p.downsample = 1;
  p.enable(autonomy::StereoFilter::blob, false);
  p.enable(autonomy::StereoFilter::overhang, false);
  p.simd = path_of(state);
  autonomy::StereoSetup setup;
  setup.disparities = autonomy::DisparityRange{0, 31};
  const test::Pair& pair = rectified_pair();
  run_pipeline(state, p, setup, pair.left.view(), pair.right.view());
}
BENCHMARK(BM_OursPipeline_256_NoBlobOverhang)->ArgName("avx2")->Arg(1)->Unit(benchmark::kMillisecond);

struct RawNavcam {
  platform::StereoRig rig;
  platform::GrayImage left, right;
};

const RawNavcam& raw_navcam() {
  static const RawNavcam raw = [] {
    const platform::ParamSet params = platform::ParamSet::for_profile(platform::Profile::opportunity);
    auto rig = platform::rover_stereo_rig(platform::CameraId::navcam, params);
    const test::Texture tex(21);
    RawNavcam r{*rig, test::render_ground(rig->left, tex, 0.012), test::render_ground(rig->right, tex, 0.012)};
    return r;
  }();
  return raw;
}

void BM_OursMerPipeline_1024(benchmark::State& state) {
  if (skip_without_avx2(state)) return;
  const RawNavcam& raw = raw_navcam();
  const platform::ParamSet params = platform::ParamSet::for_profile(platform::Profile::opportunity);
  autonomy::StereoParams p = autonomy::StereoParams::from(params);
  p.simd = path_of(state);
  autonomy::StereoSetup setup;
  setup.cameras = autonomy::StereoCameras{raw.rig.left, raw.rig.right};
  run_pipeline(state, p, setup, raw.left.view(), raw.right.view());
}
BENCHMARK(BM_OursMerPipeline_1024)->ArgName("avx2")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Prints what the console reporter prints, and remembers each benchmark's CPU time (the median
// when repetitions are asked for) to print the ratios to StereoBM at the end.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      const std::string name = r.run_name.str();
      if (std::find(order_.begin(), order_.end(), name) == order_.end()) order_.push_back(name);
      const double ms = r.GetAdjustedCPUTime() * (r.time_unit == benchmark::kMillisecond ? 1.0 : 1e-6);
      if (r.run_type == Run::RT_Aggregate) {
        if (r.aggregate_name == "median") median_ms_[name] = ms;
      } else {
        last_ms_[name] = ms;
      }
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    const auto time = [&](const std::string& name) {
      const auto m = median_ms_.find(name);
      return m != median_ms_.end() ? m->second : last_ms_[name];
    };
    if (std::find(order_.begin(), order_.end(), "BM_StereoBM_7x7") == order_.end()) return;
    const double bm = time("BM_StereoBM_7x7");
    std::printf("\nCPU time relative to cv::StereoBM (7x7, 32 disparities, 256x256, one thread)%s:\n",
                median_ms_.empty() ? "" : ", medians");
    for (const std::string& name : order_) std::printf("  %-34s %8.3f ms   %5.2fx\n", name.c_str(), time(name), time(name) / bm);
  }

 private:
  std::map<std::string, double> last_ms_, median_ms_;
  std::vector<std::string> order_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
