// The parameter registry: the kernel's table (kernel::kParamTable) plus DRIVE, SAPP, NAV and the
// simulator's tunables, with the Spirit and Opportunity profiles after the paper's Table 3.
// Where Table 3 gives a range "as needed for daily operations" the profile narrows the range; where
// it gives a fixed difference (grid size, stereo search range, autonav camera) the profile values
// differ. Everything else is equal in both profiles, and says so in `rover params --profile`.
#include "mer/platform/registry.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mer::platform {

namespace {

using kernel::ParamType;

struct Row {
  std::string_view name;
  ParamGroup group;
  ParamType type;
  std::string_view unit;
  double min, max, def;
  double spirit, opportunity;
  std::string_view doc;
};

// clang-format off
constexpr std::array kOtherRows = {
  // DRIVE — the only code that knows the mobility geometry (paper §4).
  Row{"drive.steer_rate_dps", ParamGroup::drive, ParamType::real, "deg/s", 0.5, 60.0, 8.0, 8.0, 8.0,
      "corner steering actuator speed the steering phase is planned with"},
  Row{"drive.steer_tolerance_deg", ParamGroup::drive, ParamType::real, "deg", 0.05, 5.0, 0.5, 0.5, 0.5,
      "steering is 'at the prescribed angle' within this (termination of the steering phase)"},
  Row{"drive.turn_tolerance_deg", ParamGroup::drive,
      ParamType::real, "deg", 0.05, 10.0, 0.5, 0.5, 0.5,
      "a turn in place ends when the gyro heading change is within this of the command"},
  Row{"drive.wheel_dragging", ParamGroup::drive, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "drive on with a disabled drive motor, dragging that wheel (paper §6, Feb 2005 upgrade)"},
  Row{"drive.disabled_wheel", ParamGroup::drive, ParamType::count, "-", 0.0, 6.0, 0.0, 0.0, 0.0,
      "1..6 = wheel lf lm lr rf rm rr is disabled and dragged; 0 = none"},
  // SAPP — pose at 8 Hz from wheel odometry and the IMU gyro heading.
  Row{"sapp.gyro_heading", ParamGroup::sapp, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "heading from the integrated IMU gyro (1) or from wheel odometry alone (0)"},
  Row{"sapp.imu_timeout_s", ParamGroup::sapp, ParamType::real, "s", 0.1, 10.0, 0.5, 0.5, 0.5,
      "no valid IMU sample for this long is an IMU loss: SAPP reports an error (SAPP)"},
  // NAV — path selection (paper §5).
  Row{"nav.arc_vote_sigma", ParamGroup::nav, ParamType::real, "curv-unit", 0.1, 50.0, 3.2, 3.2, 3.2,
      "spread of the Gaussian waypoint vote over arcs (paper: nominally 3.2 curvature units)"},
  Row{"nav.point_turn_sigma_deg", ParamGroup::nav, ParamType::real, "deg", 1.0, 360.0, 97.0, 97.0, 97.0,
      "spread of the Gaussian waypoint vote over point turns (paper: nominally 97 degrees)"},
  Row{"nav.arc_count", ParamGroup::nav, ParamType::count, "-", 3.0, 61.0, 25.0, 25.0, 25.0,
      "candidate arcs, curvatures evenly spaced over [-1/r_min, 1/r_min] (odd: includes straight)"},
  Row{"nav.point_turns", ParamGroup::nav, ParamType::count, "-", 0.0, 46.0, 16.0, 16.0, 16.0,
      "candidate point turns enabled (Table 3: 0-46 on both rovers)"},
  Row{"nav.step_m", ParamGroup::nav, ParamType::real, "m", 0.1, 20.0, 1.0, 1.0, 1.0,
      "arc length of one path-selection step in a mode that does not image between steps"},
  Row{"nav.limit_cycle_steps", ParamGroup::nav, ParamType::count, "-", 2.0, 100.0, 8.0, 8.0, 8.0,
      "steps over which the limit-cycle check measures progress toward the goal"},
  Row{"nav.limit_cycle_min_progress_m", ParamGroup::nav, ParamType::real, "m", 0.0, 50.0, 0.5, 0.5, 0.5,
      "less progress than this over the window ends the command with NO_PROGRESS"},
  Row{"nav.backup_m", ParamGroup::nav, ParamType::real, "m", 0.1, 5.0, 1.0, 1.0, 1.0,
      "length of the K-turn back-up arc offered for goals inside the tightest turning circle"},
  Row{"nav.grid_size_m", ParamGroup::nav, ParamType::real, "m", 4.0, 20.0, 10.0, 10.0, 12.0,
      "goodness-map extent (Table 3: 10x10 m Spirit, 12x12 m Opportunity)"},
  Row{"nav.grid_cell_m", ParamGroup::nav, ParamType::real, "m", 0.05, 1.0, 0.2, 0.2, 0.2,
      "goodness-map cell size (Table 3: 0.2x0.2 m on both rovers)"},
  Row{"nav.stereo_min_range_m", ParamGroup::nav, ParamType::real, "m", 0.1, 20.0, 0.3, 0.3, 1.2,
      "near end of the stereo search range (Table 3: 0.3 m Spirit, 1.2 m Opportunity)"},
  Row{"nav.stereo_max_range_m", ParamGroup::nav, ParamType::real, "m", 1.0, 50.0, 5.0, 5.0, 10.0,
      "far end of the stereo search range (Table 3: 5 m Spirit, 10 m Opportunity)"},
  Row{"nav.autonav_camera", ParamGroup::nav, ParamType::count, "-", 0.0, 1.0, 0.0, 0.0, 1.0,
      "autonav camera pair: 0 = HAZCAM (Spirit), 1 = NAVCAM (Opportunity) (Table 3)"},
  // NAV — GESTALT terrain assessment and obstacle votes (paper §5 "Terrain Assessment", "Robust
  // Terrain Assessment"; autonomy/README.md "GESTALT" says what each does where the paper is
  // silent). One self-contained block (issue 10). The grid size and cell are nav.grid_* above; the
  // rover disc is the kernel's rover_disc_radius_m.
  Row{"nav.web_disc_radius_m", ParamGroup::nav, ParamType::real, "m", 0.1, 1.3, 0.5, 0.5, 0.5,
      "radius of the WEB-sized disc the Step filter takes max - min local elevation over"},
  Row{"nav.step_min_m", ParamGroup::nav, ParamType::real, "m", 0.0, 1.0, 0.10, 0.10, 0.10,
      "Step filter: steps up to this are perfect (goodness 255), linear to nav.step_max_m"},
  Row{"nav.step_max_m", ParamGroup::nav, ParamType::real, "m", 0.02, 1.0, 0.20, 0.20, 0.20,
      "Step filter: steps from this are obstacles, goodness 0 (paper: 20 cm for nominal driving)"},
  Row{"nav.step_sigma_k", ParamGroup::nav, ParamType::real, "-", 0.0, 5.0, 2.0, 2.0, 2.0,
      "Step filter: a cell's elevation is its mean + k sigma (max), mean - k sigma (min) (tall thin rocks)"},
  Row{"nav.tilt_min_deg", ParamGroup::nav, ParamType::real, "deg", 0.0, 45.0, 15.0, 15.0, 15.0,
      "Tilt filter: rover-disc plane tilts up to this are perfect (paper: design tilt < 15 deg)"},
  Row{"nav.tilt_max_deg", ParamGroup::nav, ParamType::real, "deg", 1.0, 60.0, 30.0, 30.0, 30.0,
      "Tilt filter: tilts from this are obstacles (paper: > 30 deg not recommended)"},
  Row{"nav.rough_min_m", ParamGroup::nav, ParamType::real, "m", 0.0, 0.5, 0.05, 0.05, 0.05,
      "Roughness filter: RMS plane residual (along the normal) up to this is perfect"},
  Row{"nav.rough_max_m", ParamGroup::nav, ParamType::real, "m", 0.01, 1.0, 0.15, 0.15, 0.15,
      "Roughness filter: residuals from this are obstacles"},
  Row{"nav.cell_min_points", ParamGroup::nav, ParamType::count, "-", 1.0, 1000.0, 3.0, 3.0, 3.0,
      "a cell with fewer XYZ points than this has no data"},
  Row{"nav.disc_min_cells", ParamGroup::nav, ParamType::count, "-", 3.0, 500.0, 12.0, 12.0, 12.0,
      "a rover disc with fewer cells of data is not assessed (partial discs at the FOV edge are)"},
  Row{"nav.goodness_layers", ParamGroup::nav, ParamType::count, "-", 1.0, 7.0, 7.0, 7.0, 7.0,
      "layered goodness maps kept: 7 = layers 0..6 (paper); 1 = layer 6 alone (no layering)"},
  Row{"nav.fov_edge_m", ParamGroup::nav, ParamType::real, "m", 0.0, 2.0, 0.4, 0.4, 0.4,
      "clipping: cells this close to the unseen keep the minimum of old and new goodness"},
  Row{"nav.map_radius_m", ParamGroup::nav, ParamType::real, "m", 1.0, 10.0, 5.0, 5.0, 5.0,
      "goodness information kept only within this radius of the rover (paper: 5 m)"},
  Row{"nav.lookahead_m", ParamGroup::nav, ParamType::real, "m", 0.1, 10.0, 3.0, 3.0, 3.0,
      "obstacle votes: path length evaluated per candidate (beyond the step: preference only)"},
  Row{"nav.unknown_vote", ParamGroup::nav, ParamType::real, "-", 0.0, 1.0, 0.5, 0.5, 0.5,
      "obstacle votes: an unknown cell beyond the step counts as this vote (under the step it blocks)"},
  Row{"nav.obstacle_vote_min", ParamGroup::nav, ParamType::real, "-", 0.0, 1.0, 0.25, 0.25, 0.25,
      "obstacle votes below this block the candidate; all blocked is NO_PATH"},
  // The simulator — never visible to the flight software.
  Row{"sim.dt_s", ParamGroup::sim, ParamType::real, "s", 0.001, 0.0625, 0.0125, 0.0125, 0.0125,
      "physics time step (fixed, stepSimulation(dt, 0)); must divide the 0.125 s cycle"},
  Row{"sim.heightfield_m", ParamGroup::sim, ParamType::real, "m", 0.02, 0.5, 0.1, 0.1, 0.1,
      "terrain height-field grid spacing"},
  Row{"sim.solver_iterations", ParamGroup::sim, ParamType::count, "-", 1.0, 200.0, 10.0, 10.0, 10.0,
      "Bullet constraint-solver iterations per step"},
  Row{"sim.friction", ParamGroup::sim, ParamType::real, "-", 0.05, 2.0, 0.8, 0.8, 0.8,
      "wheel-ground Coulomb friction coefficient on firm ground"},
  Row{"sim.gyro_noise_dps", ParamGroup::sim, ParamType::real, "deg/s", 0.0, 1.0, 0.002, 0.002, 0.002,
      "white noise (1 sigma) on each IMU rate axis per sample"},
  Row{"sim.accel_noise_mps2", ParamGroup::sim, ParamType::real, "m/s2", 0.0, 1.0, 0.002, 0.002, 0.002,
      "white noise (1 sigma) on each IMU accelerometer axis per sample"},
  Row{"sim.pot_noise_deg", ParamGroup::sim, ParamType::real, "deg", 0.0, 5.0, 0.05, 0.05, 0.05,
      "white noise (1 sigma) on suspension and steering potentiometers"},
  Row{"sim.current_noise_a", ParamGroup::sim, ParamType::real, "A", 0.0, 1.0, 0.01, 0.01, 0.01,
      "white noise (1 sigma) on motor currents"},
  Row{"sim.fcl_margin_m", ParamGroup::sim, ParamType::real, "m", 0.001, 0.1, 0.01, 0.01, 0.01,
      "ground truth: hull inflation m; poses sampled so no body point moves more than 2m"},
};
// clang-format on

constexpr std::size_t kRegistrySize = kernel::kParamCount + kOtherRows.size();

// Table 3 narrows two kernel parameters per rover ("as needed for daily operations").
Range narrowed(std::string_view n, Profile p, Range wide) noexcept {
  if (n == "max_image_step_m") return p == Profile::spirit ? Range{0.5, 1.5} : Range{0.5, 2.0};
  if (n == "max_visodom_failures") return p == Profile::spirit ? Range{0.0, 15.0} : Range{0.0, 20.0};
  return wide;
}

std::array<ParamInfo, kRegistrySize> build() noexcept {
  std::array<ParamInfo, kRegistrySize> out{};
  std::size_t i = 0;
  for (const kernel::ParamDesc& d : kernel::kParamTable) {
    ParamInfo& p = out[i++];
    p.name = d.name;
    p.group = ParamGroup::kernel;
    p.type = d.type;
    p.unit = d.unit;
    p.range = {d.min, d.max};
    p.default_value = p.spirit = p.opportunity = d.default_value;
    p.spirit_range = narrowed(d.name, Profile::spirit, p.range);
    p.opportunity_range = narrowed(d.name, Profile::opportunity, p.range);
    p.doc = d.doc;
  }
  for (const Row& r : kOtherRows) {
    ParamInfo& p = out[i++];
    p.name = r.name;
    p.group = r.group;
    p.type = r.type;
    p.unit = r.unit;
    p.range = {r.min, r.max};
    p.default_value = r.def;
    p.spirit = r.spirit;
    p.opportunity = r.opportunity;
    p.spirit_range = p.opportunity_range = p.range;
    p.doc = r.doc;
  }
  return out;
}

const std::array<ParamInfo, kRegistrySize>& table() noexcept {
  static const std::array<ParamInfo, kRegistrySize> t = build();
  return t;
}

std::string format(double v) {
  std::array<char, 32> b{};
  std::snprintf(b.data(), b.size(), "%.10g", v);
  return b.data();
}

}  // namespace

std::string_view name(Profile p) noexcept { return p == Profile::spirit ? "spirit" : "opportunity"; }

std::optional<Profile> parse_profile(std::string_view text) noexcept {
  for (const Profile p : kProfiles) {
    if (text == name(p)) return p;
  }
  return std::nullopt;
}

std::string_view name(ParamGroup g) noexcept {
  switch (g) {
    case ParamGroup::kernel: return "kernel";
    case ParamGroup::drive: return "drive";
    case ParamGroup::sapp: return "sapp";
    case ParamGroup::nav: return "nav";
    case ParamGroup::sim: return "sim";
  }
  return "?";
}

bool ParamInfo::accepts(double v, Profile p) const noexcept {
  const Range r = range_for(p);
  if (!std::isfinite(v) || v < r.min || v > r.max) return false;
  if (type == ParamType::count) return v == std::floor(v);
  if (type == ParamType::flag) return v == 0.0 || v == 1.0;
  return true;
}

std::span<const ParamInfo> registry() noexcept { return table(); }

const ParamInfo* find_param(std::string_view n) noexcept {
  for (const ParamInfo& p : table()) {
    if (p.name == n) return &p;
  }
  return nullptr;
}

ParamSet ParamSet::for_profile(Profile p) {
  ParamSet s;
  s.profile_ = p;
  s.values_.reserve(kRegistrySize);
  for (const ParamInfo& info : table()) s.values_.push_back(info.value(p));
  return s;
}

std::optional<std::string> ParamSet::set(std::string_view n, double value) {
  const ParamInfo* info = find_param(n);
  if (info == nullptr) return "unknown parameter '" + std::string(n) + "' (see `rover params`)";
  if (!info->accepts(value, profile_)) {
    const Range r = info->range_for(profile_);
    std::string why = "parameter '" + std::string(n) + "' = " + format(value) + " is outside [" +
                      format(r.min) + ", " + format(r.max) + "]";
    if (std::isfinite(value) && value >= r.min && value <= r.max) {
      why = "parameter '" + std::string(n) + "' = " + format(value) + " must be " +
            (info->type == ParamType::flag ? "0 or 1" : "an integer");
    } else if (!std::isfinite(value)) {
      why = "parameter '" + std::string(n) + "' must be a finite number";
    }
    if (r.min != info->range.min || r.max != info->range.max) why += " for " + std::string(name(profile_));
    return why;
  }
  values_[static_cast<std::size_t>(info - table().data())] = value;
  return std::nullopt;
}

double ParamSet::get(std::string_view n) const {
  const ParamInfo* info = find_param(n);
  if (info == nullptr) {
    std::fprintf(stderr, "internal error: unregistered parameter '%.*s'\n", static_cast<int>(n.size()),
                 n.data());
    std::abort();
  }
  return values_[static_cast<std::size_t>(info - table().data())];
}

kernel::KernelParams ParamSet::kernel() const {
  kernel::KernelParams k = kernel::KernelParams::defaults();
  for (std::size_t i = 0; i < kernel::kParamCount; ++i) {
    k.*(kernel::kParamTable[i].field) = values_[i];
  }
  return k;
}

}  // namespace mer::platform
