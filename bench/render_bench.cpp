// render_bench — the simulator's CPU renderer (sim/renderer.hpp), one 256² image per iteration
// on one core, on the terrain of the rendered-stereo test (a 40 × 30 m Viking-Lander-1 field,
// Golombek–Rapp k = 0.07, 10 cm grid, seed 7), the rover at the origin at 11:00:
//
//   BM_Render/navcam          the left NAVCAM (CAHVOR, 45°), rocks to 30 m, shadows, noise
//   BM_Render/front_hazcam    the left front HAZCAM (CAHVORE fish-eye, 124°), wheels and arm
//   BM_Render/rear_hazcam     the left rear HAZCAM, wheels and the solar panel's edge
//   BM_RenderNoShadows/navcam the NAVCAM without the shadow rays (what the shadows cost)
//
// The ray cache (one inverse-lens solve per pixel) is filled before timing, as in a drive where
// the body-fixed cameras render every step. The program then prints each CPU time as a ratio to
// issue 9's target, 10 ms per 256² image.
//
//   build/default/bench/render_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "mer/platform/camera_rig.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/renderer.hpp"
#include "mer/sim/terrain.hpp"
#include "mer/sim/world_index.hpp"
#include "test_terrains.hpp"

namespace {

using namespace mer;

constexpr double kTarget_ms = 10.0;

const sim::Terrain& field() { return sim::test::vl1_render_field(); }

const sim::WorldIndex& world() {
  static const sim::WorldIndex index(field());
  return index;
}

platform::CameraId camera_of(std::int64_t k) {
  switch (k) {
    case 0: return platform::CameraId::navcam;
    case 1: return platform::CameraId::front_hazcam;
    default: return platform::CameraId::rear_hazcam;
  }
}

void render_bench(benchmark::State& state, bool shadows) {
  const platform::CameraId camera = camera_of(state.range(0));
  const auto params = platform::ParamSet::for_profile(camera == platform::CameraId::navcam ? platform::Profile::opportunity
                                                                                         : platform::Profile::spirit);
  const auto rig = platform::rover_stereo_rig(camera, params);
  const auto model = platform::downsample(rig->left, 4);
  sim::RenderSettings settings;
  settings.shadows = shadows;
  sim::Renderer renderer(world(), 7, settings);
  const sim::RoverScene scene = sim::rover_scene_at_rest(math::Pose3::Identity());
  const math::Vec3 sun = sim::sun_direction_W(11.0);
  sim::RenderedImage image;
  if (!renderer.render(*model, scene, sun, 0, image)) {
    state.SkipWithError("render failed");
    return;
  }
  std::uint64_t frame = 1;
  for (auto _ : state) {
    auto ok = renderer.render(*model, scene, sun, frame++, image);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(image.image.data());
  }
  std::size_t rock = 0;
  std::size_t rover = 0;
  for (const sim::Surface s : image.surface) {
    rock += s == sim::Surface::rock ? 1U : 0U;
    rover += sim::is_rover(s) ? 1U : 0U;
  }
  state.counters["rock_px"] = static_cast<double>(rock);
  state.counters["rover_px"] = static_cast<double>(rover);
}

void BM_Render(benchmark::State& state) { render_bench(state, true); }
void BM_RenderNoShadows(benchmark::State& state) { render_bench(state, false); }

BENCHMARK(BM_Render)->ArgName("camera")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_RenderNoShadows)->ArgName("camera")->Arg(0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// WorldIndex::for_each_rock_along over one image's worth of rays (256 × 256 directions across a
// 45° field, 1.5 m up, 30 m long) on the same field: scratch:1 reuses one RockWalkScratch for
// every ray (the interface), scratch:0 sizes a fresh one per ray (what every walk paid when the
// walk allocated its own visited set). Not part of the render (the renderer bins rocks per block).
void BM_RocksAlongRays(benchmark::State& state) {
  const bool reuse = state.range(0) == 1;
  const math::Vec3 o(0.0, 0.0, 1.5);
  sim::RockWalkScratch shared;
  std::size_t visits = 0;
  for (auto _ : state) {
    visits = 0;
    for (int a = 0; a < 256; ++a) {
      const double heading = -0.3927 + 0.7854 * a / 255.0;
      for (int b = 0; b < 256; ++b) {
        const double down = 0.7854 * (b + 1) / 256.0;
        const math::Vec3 d(std::cos(down) * std::cos(heading), std::cos(down) * std::sin(heading), -std::sin(down));
        sim::RockWalkScratch fresh;
        world().for_each_rock_along(o, d, 30.0, reuse ? shared : fresh, [&](std::size_t, double) {
          ++visits;
          return true;
        });
      }
    }
    benchmark::DoNotOptimize(visits);
  }
  state.counters["rock_visits"] = static_cast<double>(visits);
}
BENCHMARK(BM_RocksAlongRays)->ArgName("scratch")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

// Prints each benchmark's CPU time (the median when repeated) against the 10 ms target.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median") continue;
      const double ms = r.GetAdjustedCPUTime();  // in the benchmark's unit: ms
      cpu_ms_[r.run_name.str()] = ms;
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nCPU time per 256² image against issue 9's target (%.0f ms), %s:\n", kTarget_ms,
                "medians when repeated; camera 0 = NAVCAM, 1 = front HAZCAM, 2 = rear HAZCAM");
    for (const auto& [name, ms] : cpu_ms_) {
      if (name.starts_with("BM_Render")) std::printf("  %-34s %7.2f ms  %5.2fx\n", name.c_str(), ms, ms / kTarget_ms);
    }
    const auto fresh = cpu_ms_.find("BM_RocksAlongRays/scratch:0/process_time");
    const auto reused = cpu_ms_.find("BM_RocksAlongRays/scratch:1/process_time");
    if (fresh != cpu_ms_.end() && reused != cpu_ms_.end()) {
      std::printf("\nfor_each_rock_along, 65,536 rays: %.2f ms with a reused scratch, %.2f ms with a fresh one "
                  "per ray (%.2fx)\n", reused->second, fresh->second, reused->second / fresh->second);
    }
  }

 private:
  std::map<std::string, double> cpu_ms_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
