// sim_params.hpp — the simulator layer's parameters (sim.*: time step, height-field spacing,
// solver, friction, sensor noise, the ground truth's margin) and the whole parameter registry:
// the flight software's tables (platform::flight_param_tables(): kernel, drive, sapp, nav, img)
// plus this one. `rover params` lists param_registry(); scenarios are checked against it.
// Every sim.* parameter is fixed for the sol: SET_PARAM refuses it (registry.hpp).
//
//   platform::ParamSet p = mer::sim::params_for(platform::Profile::spirit);
//   double dt = p.get("sim.dt_s");
#pragma once

#include <span>

#include "mer/platform/registry.hpp"

namespace mer::sim {

[[nodiscard]] std::span<const platform::ParamInfo> sim_params() noexcept;
// Flight tables + the simulator's (static storage, assembled on first use).
[[nodiscard]] const platform::Registry& param_registry() noexcept;
// Every parameter of param_registry() at the profile's values.
[[nodiscard]] platform::ParamSet params_for(platform::Profile profile);

}  // namespace mer::sim
