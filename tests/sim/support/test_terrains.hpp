// test_terrains.hpp — terrains the simulator's tests and benchmarks share (header-only).
//
//   const mer::sim::Terrain t = mer::sim::test::flat_terrain({rock}, 20.0);
//   const mer::sim::Terrain& field = mer::sim::test::vl1_render_field();
#pragma once

#include <cstdlib>
#include <utility>
#include <vector>

#include "mer/sim/terrain.hpp"

namespace mer::sim::test {

// A flat square field of size_m centred on the origin, 10 cm grid, with the given rocks (seed 1).
// A spec the generator refuses is a broken test: it aborts.
inline Terrain flat_terrain(std::vector<Rock> rocks, double size_m = 10.0) {
  TerrainSpec spec;
  spec.origin_x_m = -0.5 * size_m;
  spec.origin_y_m = -0.5 * size_m;
  spec.size_x_m = size_m;
  spec.size_y_m = size_m;
  spec.resolution_m = 0.1;
  spec.rock_list = std::move(rocks);
  auto t = generate_terrain(spec, 1);
  if (!t) std::abort();
  return *std::move(t);
}

// The rendered-stereo scene (tests/sim/rendered_stereo_test.cpp, bench/render_bench.cpp): a 40 ×
// 30 m Viking-Lander-1 field, Golombek–Rapp k = 0.07, 10 cm grid, seed 7, x in [-10, 30], y in
// [-15, 15], the rover's place (1.2 m about the origin) clear of generated rocks.
inline const Terrain& vl1_render_field() {
  static const Terrain terrain = [] {
    TerrainSpec spec;
    spec.origin_x_m = -10.0;
    spec.origin_y_m = -15.0;
    spec.size_x_m = 40.0;
    spec.size_y_m = 30.0;
    spec.resolution_m = 0.1;
    spec.rocks = GolombekRapp::from_k(0.07);
    spec.clear_zones.push_back(ClearZone{0.0, 0.0, 1.2});
    auto t = generate_terrain(spec, 7);
    if (!t) std::abort();
    return *std::move(t);
  }();
  return terrain;
}

}  // namespace mer::sim::test
