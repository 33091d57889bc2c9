// mer/kernel/params.hpp — every kernel limit as a named, typed, ranged parameter.
//
// `kParamTable` is the one description of each limit (name, type, unit, range, default, doc);
// `KernelParams` holds the values. A parameter set is only usable through `make_limits`, which
// rejects any value outside its range (or not integral for counts, or not 0/1 for flags) and
// precomputes what the guards need (cosines, radians), so the step itself never sees a bad limit.
//
//   KernelParams p = KernelParams::defaults();
//   bool ok = p.set("tilt_limit_deg", 25.0);       // false when out of range or unknown
//   ParamCheck c = make_limits(p);                 // c.ok, or c.bad names the parameter
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace mer::kernel {

enum class ParamType : std::uint8_t { real, count, flag };

[[nodiscard]] constexpr std::string_view name(ParamType t) noexcept {
  switch (t) {
    case ParamType::real: return "real";
    case ParamType::count: return "count";
    case ParamType::flag: return "flag";
  }
  return "?";
}

struct KernelParams;

struct ParamDesc {
  std::string_view name;
  ParamType type;
  std::string_view unit;
  double min;
  double max;
  double default_value;
  std::string_view doc;
  double KernelParams::*field;
};

struct KernelParams {
  // Reactive limits (8 Hz, during a mobility command).
  double tilt_limit_deg;
  double north_check_enabled;
  double north_tilt_min_deg;
  double attitude_norm_tolerance;
  double rocker_limit_deg;
  double bogie_limit_deg;
  double drive_current_limit_a;
  double steer_current_limit_a;
  // Primitive envelope.
  double min_turn_radius_m;
  double max_blind_step_m;
  double max_image_step_m;
  double max_turn_deg;
  double max_steer_deg;
  // Step timeout model: expected duration × factor + margin.
  double nominal_speed_mps;
  double nominal_turn_rate_dps;
  double steer_time_s;
  double step_timeout_factor;
  double step_timeout_margin_s;
  // Goal commands.
  double max_visodom_failures;
  double drive_tables_enabled;
  // Predictive gate.
  double rover_disc_radius_m;
  double keepout_margin_m;
  double map_path_radius_m;
  double goodness_threshold;
  double unknown_vetoes;

  [[nodiscard]] static KernelParams defaults() noexcept;
  // Sets a parameter by name; false (and no change) when the name is unknown or the value is
  // outside the parameter's range.
  [[nodiscard]] bool set(std::string_view param_name, double value) noexcept;
  // nullptr when the name is unknown.
  [[nodiscard]] static const ParamDesc* find(std::string_view param_name) noexcept;
};

inline constexpr std::size_t kParamCount = 25;

// Doubles as the parameter registry's source for the kernel's part (`rover params`).
extern const std::array<ParamDesc, kParamCount> kParamTable;

// True when `value` is inside `d`'s range and of its type (finite; integral for counts; 0 or 1
// for flags).
[[nodiscard]] bool in_range(const ParamDesc& d, double value) noexcept;

// Limits precomputed from a validated parameter set; the only form the step consumes.
struct Limits {
  double cos_tilt_limit;       // tilt ok iff cos(tilt) = 1 - 2(x² + y²) >= this
  bool north_check;
  double sin_north_min;        // northerly tilt ok iff the body z axis' north component >= this
  double attitude_norm_tol;    // |‖q‖² - 1| <= this, else the attitude is unknown
  double rocker_limit_rad;
  double bogie_limit_rad;
  double drive_current_limit_a;
  double steer_current_limit_a;
  double max_curvature_per_m;  // 1 / min turn radius
  double max_blind_step_m;
  double max_image_step_m;
  double max_turn_rad;
  double max_steer_rad;
  double nominal_speed_mps;
  double nominal_turn_rate_rad_per_s;
  std::uint32_t steer_time_ms;
  double step_timeout_factor;
  std::uint32_t step_timeout_margin_ms;
  std::uint32_t max_visodom_failures;
  bool drive_tables_enabled;
  double rover_disc_radius_m;
  double keepout_margin_m;
  double map_path_radius_m;
  std::uint8_t goodness_threshold;
  bool unknown_vetoes;
};

struct ParamCheck {
  bool ok = false;
  const ParamDesc* bad = nullptr;  // the first parameter out of range, when !ok
  Limits limits{};
};

[[nodiscard]] ParamCheck make_limits(const KernelParams& params) noexcept;

}  // namespace mer::kernel
