// autonav_step_bench — one recorded autonav step replayed through the navigator's stages, on one
// core, without rendering (issue 10: stereo + GESTALT + path selection ≤ 5 ms per step).
//
// The recorded step: Spirit's front HAZCAM pair (the default drive's camera, at IMG's readout
// size img.width_px, 512² for Spirit; the pipeline bins it to Table 3's 256²) rendered once, before any timing, by the simulator's renderer
// on the rendered-stereo field (a 40 × 30 m VL-I field, Golombek–Rapp k = 0.07, seed 7), the
// rover at the origin heading +x at 11:00. Then:
//
//   BM_Step_Navigator          WaypointNavigator::plan() with that pair, as NAV calls it: stereo,
//                              GESTALT, snapshot, obstacle votes, select_path, the skip test.
//                              Counters: the navigator's own stage times per step (NavStats).
//   BM_Stage_Stereo            the pair through the stereo pipeline alone (stereo is another
//                              engineer's; here for the breakdown)
//   BM_Stage_Gestalt/…         the step's GESTALT update (its points, field of view and pose, from
//                              WaypointNavigator::last_update) on the map as it stood before it;
//                              `current` (autonomy/) and `reference` (tests/autonomy/reference:
//                              the implementation before the speed-up) in the same run
//   BM_Stage_Votes/…           obstacle votes of all 43 candidates on the step's snapshot, twice
//                              (the plan and the skip test), current and reference
//
// The before/after ratios are the reference's CPU time over the current one's, printed at the end
// from this run's own figures (`speedup`).
//
//   build/default/bench/autonav_step_bench
//   build/default/bench/autonav_step_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mer/autonomy/gestalt.hpp"
#include "mer/autonomy/navigator.hpp"
#include "mer/autonomy/obstacle_votes.hpp"
#include "mer/autonomy/stereo.hpp"
#include "mer/platform/camera_rig.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/renderer.hpp"
#include "mer/sim/world_index.hpp"
#include "reference/gestalt.hpp"
#include "reference/obstacle_votes.hpp"
#include "test_terrains.hpp"

namespace {

using namespace mer;

constexpr double kStepBudget_s = 5e-3;

// The recorded step: the pair, the navigator's request, and what one plan left behind.
struct RecordedStep {
  platform::ParamSet params = platform::ParamSet::for_profile(platform::Profile::spirit);
  platform::GrayImage left;
  platform::GrayImage right;
  platform::PlanRequest request;
  platform::AcquisitionPose acquired;
  // After one plan on a fresh navigator:
  std::vector<math::Vec3> p_S;
  std::vector<math::Vec2> fov_S;
  math::Pose3 X_SR = math::Pose3::Identity();
  kernel::GoodnessMap snapshot;
  bool ok = false;

  [[nodiscard]] platform::StereoPairView view() const {
    return platform::StereoPairView{platform::CameraId::front_hazcam, left.view(), right.view(), 0.01, acquired};
  }
};

const RecordedStep& recorded() {
  static const RecordedStep step = [] {
    RecordedStep s;
    static const sim::WorldIndex world(sim::test::vl1_render_field());  // the renderer keeps a reference
    const auto rig = platform::rover_stereo_rig(platform::CameraId::front_hazcam, s.params);
    if (!rig) return s;
    const int factor = rig->left.width_px / static_cast<int>(s.params.get("img.width_px"));  // IMG's readout
    const auto ml = platform::downsample(rig->left, factor);
    const auto mr = platform::downsample(rig->right, factor);
    if (!ml || !mr) return s;
    sim::Renderer renderer(world, 7, sim::RenderSettings{});
    const sim::RoverScene scene = sim::rover_scene_at_rest(math::Pose3::Identity());
    const math::Vec3 sun = sim::sun_direction_W(11.0);
    sim::RenderedImage l;
    sim::RenderedImage r;
    if (!renderer.render(*ml, scene, sun, 0, l) || !renderer.render(*mr, scene, sun, 1, r)) return s;
    s.left = l.image;
    s.right = r.image;
    s.acquired.pose = kernel::Pose2{0.0, 0.0, 0.0};
    s.acquired.pose_valid = true;
    s.acquired.attitude_valid = true;
    s.request.pose = s.acquired.pose;
    s.request.goal_x_m = 100.0;
    s.request.goal_y_m = 0.0;
    s.request.tolerance_m = 0.5;
    s.request.mode = kernel::DrivingMode::autonav;
    s.request.new_command = true;
    s.request.goal = kernel::GoToWaypointCmd{100.0, 0.0, 0.5, kernel::DrivingMode::autonav};
    autonomy::WaypointNavigator nav(s.params);
    const platform::StereoPairView v = s.view();
    const auto out = nav.plan(s.request, std::span<const platform::StereoPairView>(&v, 1), {});
    const autonomy::TerrainUpdate u = nav.last_update();
    s.p_S.assign(u.p_S.begin(), u.p_S.end());
    s.fov_S.assign(u.fov_S.begin(), u.fov_S.end());
    s.X_SR = u.X_SR;
    s.snapshot = out.map;
    s.ok = !s.p_S.empty() && s.snapshot.rows > 0 && nav.stats().pairs_processed == 1;
    return s;
  }();
  return step;
}

void set_budget(benchmark::State& state, double budget_s) {
  state.counters["of_budget"] = benchmark::Counter(static_cast<double>(state.iterations()) * budget_s,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_Step_Navigator(benchmark::State& state) {
  const RecordedStep& s = recorded();
  if (!s.ok) {
    state.SkipWithError("the recorded step could not be made");
    return;
  }
  autonomy::WaypointNavigator nav(s.params);
  const platform::StereoPairView v = s.view();
  const std::span<const platform::StereoPairView> pairs(&v, 1);
  (void)nav.plan(s.request, pairs, {});  // warm: pipelines built, buffers sized
  const autonomy::NavStats before = nav.stats();
  for (auto _ : state) {
    nav.begin(s.request.goal);  // NAV does on a new command: the limit-cycle check restarts
    auto out = nav.plan(s.request, pairs, {});
    benchmark::DoNotOptimize(out);
  }
  const autonomy::NavStats& after = nav.stats();
  const auto n = static_cast<double>(state.iterations());
  state.counters["stereo_ms"] = 1e3 * (after.stereo_wall_s - before.stereo_wall_s) / n;
  state.counters["gestalt_ms"] = 1e3 * (after.gestalt_wall_s - before.gestalt_wall_s) / n;
  state.counters["path_ms"] = 1e3 * (after.path_selection_wall_s - before.path_selection_wall_s) / n;
  state.counters["points"] = static_cast<double>(s.p_S.size());
  set_budget(state, kStepBudget_s);
}
BENCHMARK(BM_Step_Navigator)->Unit(benchmark::kMillisecond);

void BM_Stage_Stereo(benchmark::State& state) {
  const RecordedStep& s = recorded();
  autonomy::StereoParams sp = autonomy::StereoParams::from(s.params);
  const auto rig = platform::rover_stereo_rig(platform::CameraId::front_hazcam, s.params);
  // As the navigator builds it (navigator.cpp make_camera_pair): the readout's models, the
  // pipeline's own downsampling to the processed size, the mask at that size.
  const int factor = rig->left.width_px / s.left.width();
  sp.downsample = std::max(1, sp.downsample / factor);
  const auto ml = platform::downsample(rig->left, factor);
  const auto mr = platform::downsample(rig->right, factor);
  const auto processed = platform::downsample(rig->left, factor * sp.downsample);
  autonomy::StereoSetup setup;
  setup.cameras = autonomy::StereoCameras{*ml, *mr};
  setup.fixed_mask = platform::fixed_vehicle_mask(platform::CameraId::front_hazcam, processed->width_px, processed->height_px);
  auto pipeline = autonomy::StereoPipeline::create(sp, std::move(setup));
  if (!s.ok || !pipeline) {
    state.SkipWithError("no recorded step or no pipeline");
    return;
  }
  autonomy::StereoResult result;
  for (auto _ : state) {
    auto ok = pipeline->run(s.left.view(), s.right.view(), result);
    benchmark::DoNotOptimize(ok);
  }
  state.counters["valid"] = static_cast<double>(result.valid_count);
}
BENCHMARK(BM_Stage_Stereo)->Unit(benchmark::kMillisecond);

// The update as the step makes it: on a map that already holds the previous stop's assessment
// (the same points from 0.4 m behind, so the window recentres and merges into full layers).
template <class Map, class Update>
void gestalt_stage(benchmark::State& state, Map map, const Update& make_update) {
  const RecordedStep& s = recorded();
  if (!s.ok) {
    state.SkipWithError("no recorded step");
    return;
  }
  math::Pose3 behind = s.X_SR;
  behind.translation().x() -= 0.4;
  if (!map.update(make_update(behind))) state.SkipWithError("update failed");
  bool flip = false;
  for (auto _ : state) {
    auto st = map.update(make_update(flip ? behind : s.X_SR));
    benchmark::DoNotOptimize(st);
    flip = !flip;
  }
  state.counters["points"] = static_cast<double>(s.p_S.size());
}

void BM_Stage_Gestalt_Current(benchmark::State& state) {
  const RecordedStep& s = recorded();
  auto params = autonomy::GestaltParams::from(s.params);
  if (!params) return state.SkipWithError("params");
  gestalt_stage(state, autonomy::GestaltMap::create(*params).value(), [&](const math::Pose3& X) {
    return autonomy::TerrainUpdate{X, s.p_S, s.fov_S};
  });
}
BENCHMARK(BM_Stage_Gestalt_Current)->Name("BM_Stage_Gestalt/current")->Unit(benchmark::kMicrosecond);

void BM_Stage_Gestalt_Reference(benchmark::State& state) {
  const RecordedStep& s = recorded();
  auto params = autonomy::reference_v1::GestaltParams::from(s.params);
  if (!params) return state.SkipWithError("params");
  gestalt_stage(state, autonomy::reference_v1::GestaltMap::create(*params).value(), [&](const math::Pose3& X) {
    return autonomy::reference_v1::TerrainUpdate{X, s.p_S, s.fov_S};
  });
}
BENCHMARK(BM_Stage_Gestalt_Reference)->Name("BM_Stage_Gestalt/reference")->Unit(benchmark::kMicrosecond);

template <class Params, class Votes>
void votes_stage(benchmark::State& state, const Params& vp, const Votes& votes) {
  const RecordedStep& s = recorded();
  if (!s.ok) {
    state.SkipWithError("no recorded step");
    return;
  }
  autonomy::NavParams nav = autonomy::NavParams::from(s.params);
  nav.step_m = std::min(nav.step_m, s.params.get("max_image_step_m"));
  const kernel::Pose2 next{0.5, 0.0, 0.0};
  for (auto _ : state) {
    auto a = votes(s.snapshot, s.request.pose, nav, vp);
    auto b = votes(s.snapshot, next, nav, vp);
    benchmark::DoNotOptimize(a);
    benchmark::DoNotOptimize(b);
  }
}

void BM_Stage_Votes_Current(benchmark::State& state) {
  const RecordedStep& s = recorded();
  votes_stage(state, autonomy::ObstacleVoteParams::from(s.params).value(),
              [](const auto& m, const auto& X, const auto& n, const auto& p) { return autonomy::obstacle_votes(m, X, n, p); });
}
BENCHMARK(BM_Stage_Votes_Current)->Name("BM_Stage_Votes/current")->Unit(benchmark::kMicrosecond);

void BM_Stage_Votes_Reference(benchmark::State& state) {
  const RecordedStep& s = recorded();
  votes_stage(state, autonomy::reference_v1::ObstacleVoteParams::from(s.params).value(),
              [](const auto& m, const auto& X, const auto& n, const auto& p) {
                return autonomy::reference_v1::obstacle_votes(m, X, n, p);
              });
}
BENCHMARK(BM_Stage_Votes_Reference)->Name("BM_Stage_Votes/reference")->Unit(benchmark::kMicrosecond);

// Prints reference / current CPU time per stage, from this run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.error_occurred || (r.run_type == Run::RT_Aggregate && r.aggregate_name != "median")) continue;
      cpu_[r.run_name.function_name] = r.GetAdjustedCPUTime();
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    for (const char* stage : {"BM_Stage_Gestalt", "BM_Stage_Votes"}) {
      const auto cur = cpu_.find(std::string(stage) + "/current");
      const auto ref = cpu_.find(std::string(stage) + "/reference");
      if (cur == cpu_.end() || ref == cpu_.end() || cur->second <= 0.0) continue;
      std::printf("%-18s before %9.1f us, after %9.1f us: speedup %.2fx (same run, CPU time)\n", stage, ref->second,
                  cur->second, ref->second / cur->second);
    }
  }

 private:
  std::map<std::string, double> cpu_;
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
