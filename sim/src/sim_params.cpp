// The simulator's parameters (sim_params.hpp): the world and the sensors' noise, registered by
// the layer that owns them (DESIGN.md: the flight software never names them).
#include "mer/sim/sim_params.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <vector>

namespace mer::sim {

namespace {

using platform::ParamGroup;
using platform::ParamLayer;
using kernel::ParamType;

constexpr platform::ParamRow<ParamLayer::sim> row;

// clang-format off
constexpr std::array kSimParams = {
  row(ParamGroup::sim, "sim.dt_s", ParamType::real, "s", {0.001, 0.0625}, 0.03125, 0.03125, 0.03125,
      "physics time step (fixed, stepSimulation(dt, 0)); must divide the 0.125 s cycle"),
  row(ParamGroup::sim, "sim.heightfield_m", ParamType::real, "m", {0.02, 0.5}, 0.1, 0.1, 0.1,
      "terrain height-field grid spacing"),
  row(ParamGroup::sim, "sim.solver_iterations", ParamType::count, "-", {1.0, 200.0}, 15.0, 15.0, 15.0,
      "Bullet constraint-solver iterations per step"),
  row(ParamGroup::sim, "sim.friction", ParamType::real, "-", {0.05, 2.0}, 0.8, 0.8, 0.8,
      "wheel-ground Coulomb friction coefficient on firm ground"),
  row(ParamGroup::sim, "sim.gyro_noise_dps", ParamType::real, "deg/s", {0.0, 1.0}, 0.002, 0.002, 0.002,
      "white noise (1 sigma) on each IMU rate axis per sample"),
  row(ParamGroup::sim, "sim.accel_noise_mps2", ParamType::real, "m/s2", {0.0, 1.0}, 0.002, 0.002, 0.002,
      "white noise (1 sigma) on each IMU accelerometer axis per sample"),
  row(ParamGroup::sim, "sim.pot_noise_deg", ParamType::real, "deg", {0.0, 5.0}, 0.05, 0.05, 0.05,
      "white noise (1 sigma) on suspension and steering potentiometers"),
  row(ParamGroup::sim, "sim.current_noise_a", ParamType::real, "A", {0.0, 1.0}, 0.01, 0.01, 0.01,
      "white noise (1 sigma) on motor currents"),
  row(ParamGroup::sim, "sim.fcl_margin_m", ParamType::real, "m", {0.001, 0.1}, 0.01, 0.01, 0.01,
      "ground truth: hull inflation m; poses sampled so no body point moves more than 2m"),
  // --- Issue 11: the rover behaves like MER (sim/README.md "The rover hardware") ---
  row(ParamGroup::sim, "sim.shear_slip", ParamType::real, "-", {0.0, 1.0}, 0.13, 0.13, 0.13,
      "slope slip: scale s0 of the wheel-soil shear curve rho/mu = 1 - exp(-s/s0) (0 = no slope slip)"),
  row(ParamGroup::sim, "sim.rest_freeze", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "a parked rover at rest (every motor idle, < 1 mm and 2e-4 rad in 1 s) is not stepped"),
};
// clang-format on

}  // namespace

std::span<const platform::ParamInfo> sim_params() noexcept { return kSimParams; }

const platform::Registry& param_registry() noexcept {
  static const platform::Registry registry = [] {
    std::vector<platform::ParamTable> tables(platform::flight_param_tables().begin(),
                                             platform::flight_param_tables().end());
    tables.push_back({ParamLayer::sim, sim_params()});
    auto r = platform::Registry::assemble(tables);
    if (!r) {
      std::fprintf(stderr, "internal error: the parameter tables do not assemble: %s\n",
                   r.error().c_str());
      std::abort();
    }
    return std::move(*r);
  }();
  return registry;
}

platform::ParamSet params_for(platform::Profile profile) {
  return platform::ParamSet::for_profile(param_registry(), profile);
}

}  // namespace mer::sim
