// bench/physics_bench.cpp — cost of the simulated rover hardware: one 0.125 s SimHardware::exchange()
// (Bullet steps, the 1 kHz controllers, sensors) while driving straight at 0.3 rad/s over a
// 30 x 12 m field with low hills and Golombek–Rapp rocks (k = 0.07), against the height-field
// resolution (5, 10, 20 cm), the wheel shape (sphere, cylinder), the solver iterations and the
// steps per 8 Hz cycle (4 = dt 1/32 s, the default; 5 = 1/40 s; 10 = 1/80 s, the old default; 30 = 1/240 s,
// the accuracy reference). Counters: us_per_step (wall µs per physics step), ms_per_sim_s (wall
// ms of physics per simulated second: comparable across time steps) and rtf (simulated s per wall
// s). Read the CPU column on a shared machine.
//
//   build/<dir>/bench/physics_bench
//   build/<dir>/bench/physics_bench --benchmark_filter='Exchange/10/0/15/4'
#include <benchmark/benchmark.h>

#include <string>

#include "mer/sim/sim_hardware.hpp"

namespace {

void BM_Exchange(benchmark::State& state) {
  mer::sim::TerrainSpec spec;
  spec.size_x_m = 30.0;
  spec.size_y_m = 12.0;
  spec.resolution_m = 0.05;
  spec.hills.push_back({.x_m = 12.0, .y_m = 6.0, .radius_m = 4.0, .height_m = 0.3});
  spec.rocks = mer::sim::GolombekRapp::from_k(0.07);
  auto terrain = mer::sim::generate_terrain(spec, 3);
  if (!terrain) {
    state.SkipWithError(terrain.error().message.c_str());
    return;
  }
  mer::sim::SimHardwareConfig config;
  config.physics.heightfield_m = static_cast<double>(state.range(0)) / 100.0;
  config.physics.wheel_shape = state.range(1) == 0 ? mer::sim::WheelShape::sphere : mer::sim::WheelShape::cylinder;
  config.physics.solver_iterations = static_cast<int>(state.range(2));
  config.physics.dt_s = 0.125 / static_cast<double>(state.range(3));
  auto hw = mer::sim::SimHardware::create(*terrain, 2.0, 6.0, 0.0, config, 1);
  if (!hw) {
    state.SkipWithError(hw.error().c_str());
    return;
  }
  mer::platform::ActuatorFrame cmd;
  for (std::size_t k = 0; k < 6; ++k) cmd.motors[k] = {.enabled = true, .goal_rad = 1e4, .max_rate_rad_per_s = 0.3};
  for (std::size_t k = 6; k < 10; ++k) cmd.motors[k] = {.enabled = true, .goal_rad = 0.0, .max_rate_rad_per_s = 0.2};
  for (auto _ : state) {
    benchmark::DoNotOptimize((*hw)->exchange(cmd));
  }
  const double steps = static_cast<double>(state.iterations()) * (*hw)->physics().steps_per_cycle();
  state.counters["us_per_step"] = benchmark::Counter(steps * 1e-6, benchmark::Counter::kIsRate |
                                                                       benchmark::Counter::kInvert);
  state.counters["ms_per_sim_s"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.125 * 1e-3,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rtf"] = benchmark::Counter(static_cast<double>(state.iterations()) * 0.125,
                                             benchmark::Counter::kIsRate);
}

}  // namespace

// Args: height-field cm, wheel shape (0 sphere, 1 cylinder), solver iterations, steps per cycle.
BENCHMARK(BM_Exchange)
    ->Name("Exchange")
    ->ArgsProduct({{5, 10, 20}, {0, 1}, {15}, {4}})
    ->Args({10, 0, 15, 5})
    ->Args({10, 0, 10, 5})
    ->Args({10, 0, 10, 10})
    ->Args({10, 0, 20, 30})
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(200);

BENCHMARK_MAIN();
