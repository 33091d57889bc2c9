// Kernel parameter table and validation. Defaults follow the paper where it gives a number
// (1 m minimum turn radius, 3.75 cm/s, ~2.1°/s, 2.6 m rover disc, Table 3's step and Visodom
// ranges) and are conservative engineering choices elsewhere, said so in each doc line.
#include "mer/kernel/params.hpp"

#include <cmath>
#include <numbers>

namespace mer::kernel {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double deg_to_rad(double deg) noexcept { return deg * (kPi / 180.0); }
}  // namespace

// clang-format off
const std::array<ParamDesc, kParamCount> kParamTable = {{
  {"tilt_limit_deg", ParamType::real, "deg", 0.0, 45.0, 30.0,
   "maximum body tilt during a drive (paper: >30 deg not recommended, statically stable to 45)",
   &KernelParams::tilt_limit_deg},
  {"north_check_enabled", ParamType::flag, "-", 0.0, 1.0, 0.0,
   "enable the northerly-tilt check (NORTH) that keeps the solar panels toward the sun",
   &KernelParams::north_check_enabled},
  {"north_tilt_min_deg", ParamType::real, "deg", -45.0, 45.0, 0.0,
   "minimum northerly tilt of the body z axis when the NORTH check is enabled",
   &KernelParams::north_tilt_min_deg},
  {"attitude_norm_tolerance", ParamType::real, "-", 1e-9, 0.1, 1e-3,
   "largest |q.q - 1| of the attitude quaternion still trusted; beyond it tilt is unknown",
   &KernelParams::attitude_norm_tolerance},
  {"rocker_limit_deg", ParamType::real, "deg", 0.0, 60.0, 25.0,
   "maximum differential (rocker) angle magnitude during a drive",
   &KernelParams::rocker_limit_deg},
  {"bogie_limit_deg", ParamType::real, "deg", 0.0, 60.0, 30.0,
   "maximum bogie angle magnitude (each side) during a drive",
   &KernelParams::bogie_limit_deg},
  {"drive_current_limit_a", ParamType::real, "A", 0.0, 10.0, 3.0,
   "maximum drive-motor current; above it MOT stops the drive",
   &KernelParams::drive_current_limit_a},
  {"steer_current_limit_a", ParamType::real, "A", 0.0, 10.0, 2.0,
   "maximum steering-motor current; above it MOT stops the drive",
   &KernelParams::steer_current_limit_a},
  {"min_turn_radius_m", ParamType::real, "m", 1.0, 1000.0, 1.0,
   "tightest arc radius admitted (paper: at best a one meter turn radius)",
   &KernelParams::min_turn_radius_m},
  {"max_blind_step_m", ParamType::real, "m", 0.05, 100.0, 20.0,
   "longest single arc in a mode that does not image between steps",
   &KernelParams::max_blind_step_m},
  {"max_image_step_m", ParamType::real, "m", 0.05, 5.0, 1.0,
   "max distance between image acquisitions (Table 3: 0.5-1.5 m Spirit, 0.5-2 m Opportunity)",
   &KernelParams::max_image_step_m},
  {"max_turn_deg", ParamType::real, "deg", 1.0, 360.0, 360.0,
   "largest heading change of one turn in place",
   &KernelParams::max_turn_deg},
  {"max_steer_deg", ParamType::real, "deg", 1.0, 180.0, 90.0,
   "largest corner steering angle magnitude a STEER primitive may command",
   &KernelParams::max_steer_deg},
  {"nominal_speed_mps", ParamType::real, "m/s", 0.001, 0.5, 0.0375,
   "straight-line driving speed used to bound a step's duration (paper: 3.75 cm/s)",
   &KernelParams::nominal_speed_mps},
  {"nominal_turn_rate_dps", ParamType::real, "deg/s", 0.1, 30.0, 2.1,
   "turn-in-place rate used to bound a step's duration (paper: about 2.1 deg/s)",
   &KernelParams::nominal_turn_rate_dps},
  {"steer_time_s", ParamType::real, "s", 0.0, 600.0, 30.0,
   "allowance for the steering phase that precedes every arc and turn",
   &KernelParams::steer_time_s},
  {"step_timeout_factor", ParamType::real, "-", 1.0, 10.0, 2.0,
   "step timeout = factor x expected duration + margin (DRIVE_TIMEOUT beyond it)",
   &KernelParams::step_timeout_factor},
  {"step_timeout_margin_s", ParamType::real, "s", 0.0, 3600.0, 30.0,
   "fixed margin added to every step timeout",
   &KernelParams::step_timeout_margin_s},
  {"max_visodom_failures", ParamType::count, "-", 0.0, 20.0, 5.0,
   "Visodom steps allowed to fail to converge before VISODOM (Table 3: 0-15 / 0-20)",
   &KernelParams::max_visodom_failures},
  {"drive_tables_enabled", ParamType::flag, "-", 0.0, 1.0, 1.0,
   "steering/slip look-up tables in use; a bad checksum is then BAD_TABLES",
   &KernelParams::drive_tables_enabled},
  {"rover_disc_radius_m", ParamType::real, "m", 0.5, 3.0, 1.3,
   "radius of the rover's turning-circle disc swept against keep-out zones (paper: 2.6 m disc)",
   &KernelParams::rover_disc_radius_m},
  {"keepout_margin_m", ParamType::real, "m", 0.0, 2.0, 0.1,
   "extra clearance kept from every keep-out zone",
   &KernelParams::keepout_margin_m},
  {"map_path_radius_m", ParamType::real, "m", 0.0, 1.3, 0.0,
   "radius swept along the path through the goodness map (a configuration-space map: 0 checks "
   "every cell the rover centre's path touches)",
   &KernelParams::map_path_radius_m},
  {"goodness_threshold", ParamType::count, "-", 0.0, 255.0, 128.0,
   "cells with goodness below this veto a proposal (goodness 0 = obstacle, 255 = perfect)",
   &KernelParams::goodness_threshold},
  {"unknown_vetoes", ParamType::flag, "-", 0.0, 1.0, 1.0,
   "unknown cells veto in modes with terrain assessment",
   &KernelParams::unknown_vetoes},
}};
// clang-format on

bool in_range(const ParamDesc& d, double value) noexcept {
  if (!std::isfinite(value) || !(value >= d.min) || !(value <= d.max)) return false;
  switch (d.type) {
    case ParamType::real: return true;
    case ParamType::count: return std::floor(value) == value;
    case ParamType::flag: return value == 0.0 || value == 1.0;
  }
  return false;
}

KernelParams KernelParams::defaults() noexcept {
  KernelParams p{};
  for (const ParamDesc& d : kParamTable) p.*(d.field) = d.default_value;
  return p;
}

const ParamDesc* KernelParams::find(std::string_view param_name) noexcept {
  for (const ParamDesc& d : kParamTable) {
    if (d.name == param_name) return &d;
  }
  return nullptr;
}

bool KernelParams::set(std::string_view param_name, double value) noexcept {
  const ParamDesc* d = find(param_name);
  if (d == nullptr || !in_range(*d, value)) return false;
  this->*(d->field) = value;
  return true;
}

ParamCheck make_limits(const KernelParams& params) noexcept {
  ParamCheck check;
  for (const ParamDesc& d : kParamTable) {
    if (!in_range(d, params.*(d.field))) {
      check.bad = &d;
      return check;
    }
  }
  Limits& l = check.limits;
  l.cos_tilt_limit = std::cos(deg_to_rad(params.tilt_limit_deg));
  l.north_check = params.north_check_enabled != 0.0;
  l.sin_north_min = std::sin(deg_to_rad(params.north_tilt_min_deg));
  l.attitude_norm_tol = params.attitude_norm_tolerance;
  l.rocker_limit_rad = deg_to_rad(params.rocker_limit_deg);
  l.bogie_limit_rad = deg_to_rad(params.bogie_limit_deg);
  l.drive_current_limit_a = params.drive_current_limit_a;
  l.steer_current_limit_a = params.steer_current_limit_a;
  l.max_curvature_per_m = 1.0 / params.min_turn_radius_m;
  l.max_blind_step_m = params.max_blind_step_m;
  l.max_image_step_m = params.max_image_step_m;
  l.max_turn_rad = deg_to_rad(params.max_turn_deg);
  l.max_steer_rad = deg_to_rad(params.max_steer_deg);
  l.nominal_speed_mps = params.nominal_speed_mps;
  l.nominal_turn_rate_rad_per_s = deg_to_rad(params.nominal_turn_rate_dps);
  l.steer_time_ms = static_cast<std::uint32_t>(params.steer_time_s * 1000.0);
  l.step_timeout_factor = params.step_timeout_factor;
  l.step_timeout_margin_ms = static_cast<std::uint32_t>(params.step_timeout_margin_s * 1000.0);
  l.max_visodom_failures = static_cast<std::uint32_t>(params.max_visodom_failures);
  l.drive_tables_enabled = params.drive_tables_enabled != 0.0;
  l.rover_disc_radius_m = params.rover_disc_radius_m;
  l.keepout_margin_m = params.keepout_margin_m;
  l.map_path_radius_m = params.map_path_radius_m;
  l.goodness_threshold = static_cast<std::uint8_t>(params.goodness_threshold);
  l.unknown_vetoes = params.unknown_vetoes != 0.0;
  check.ok = true;
  return check;
}

}  // namespace mer::kernel
