// mer/platform/registry.hpp — the parameter registry: every tunable of the rover with name,
// type, unit, range, default, its Spirit and Opportunity profile values (the paper's Table 3)
// and one line of doc — assembled from the tables each layer owns.
//
// Layers register their own parameters (DESIGN.md: arrows point one way, so a lower layer cannot
// name a higher one's): the kernel's table is kernel::kParamTable (the kernel owns and
// re-validates those values); the platform's tables (drive., sapp., nav., img.) live in
// platform/src/platform_params.cpp, the cameras' and the stereo pipeline's (camera.*,
// nav.stereo_*) in platform/src/camera_params.cpp; the simulator's (sim.) in
// sim/src/sim_params.cpp, where mer::sim::param_registry() assembles the whole registry (flight
// tables + its own) that `rover params` lists and a scenario is checked against. Names of
// non-kernel parameters carry their group as a prefix ("drive.", "sapp.", "nav.", "img.",
// "camera.", "sim."); kernel names are bare, as the kernel spells them.
//
// Run-time changes (SET_PARAM) are allowed for the flight layers only: a parameter of the sim
// layer describes the world and is fixed for the sol, as are the few flight parameters read once
// at start-up (IMG's buffer pool); set_at_run_time refuses them (kind fixed_for_the_sol).
//
// A profile may narrow a parameter's range (Table 3 gives "0.5 – 1.5 m" for Spirit's and
// "0.5 – 2 m" for Opportunity's max distance between image acquisitions); `range_for(profile)` is
// the one to check a value against.
//
//   ParamSet p = ParamSet::for_profile(Profile::opportunity);     // the flight registry
//   if (auto err = p.set("max_image_step_m", 1.8)) report(err->message);  // "… outside [0.5, 2] …"
//   double sigma = p.get("nav.arc_vote_sigma");
//   kernel::KernelParams k = p.kernel();
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

#include "mer/kernel/params.hpp"

namespace mer::platform {

enum class Profile : std::uint8_t { spirit, opportunity };
inline constexpr std::array<Profile, 2> kProfiles = {Profile::spirit, Profile::opportunity};
[[nodiscard]] std::string_view name(Profile p) noexcept;
[[nodiscard]] std::optional<Profile> parse_profile(std::string_view text) noexcept;

// Who owns a parameter. Only the flight layers (kernel, platform) may change during a sol.
enum class ParamLayer : std::uint8_t { kernel, platform, sim };
[[nodiscard]] std::string_view name(ParamLayer l) noexcept;

// The name prefix (and the `rover params` group column). `camera`: the cameras' geometry
// (camera.*, camera_params.cpp).
enum class ParamGroup : std::uint8_t { kernel, drive, sapp, nav, img, camera, sim };
[[nodiscard]] std::string_view name(ParamGroup g) noexcept;

struct Range {
  double min = 0.0;
  double max = 0.0;
};

struct ParamInfo {
  std::string_view name;
  ParamLayer layer = ParamLayer::kernel;
  ParamGroup group = ParamGroup::kernel;
  kernel::ParamType type = kernel::ParamType::real;
  std::string_view unit;
  Range range;                 // the widest range, any profile
  double default_value = 0.0;
  double spirit = 0.0;         // profile values
  double opportunity = 0.0;
  Range spirit_range;          // profile ranges (equal to `range` unless Table 3 narrows them)
  Range opportunity_range;
  std::string_view doc;
  // Set before the sol only (a scenario's params:, --param), never by SET_PARAM: every sim-layer
  // parameter (the world), and flight parameters read once at start-up (IMG's buffer pool).
  bool fixed_for_sol = false;

  [[nodiscard]] constexpr double value(Profile p) const noexcept {
    return p == Profile::spirit ? spirit : opportunity;
  }
  [[nodiscard]] constexpr Range range_for(Profile p) const noexcept {
    return p == Profile::spirit ? spirit_range : opportunity_range;
  }
  // Finite, inside range_for(p), integral for counts, 0/1 for flags.
  [[nodiscard]] bool accepts(double v, Profile p) const noexcept;
  // SET_PARAM may change it during a sol.
  [[nodiscard]] constexpr bool settable_at_run_time() const noexcept { return !fixed_for_sol; }
};

// A row of a layer's table whose profile ranges equal its range (all but two kernel rows).
[[nodiscard]] constexpr ParamInfo make_param(std::string_view name, ParamLayer layer,
                                             ParamGroup group, kernel::ParamType type,
                                             std::string_view unit, Range range,
                                             double default_value, double spirit,
                                             double opportunity, std::string_view doc) noexcept {
  return ParamInfo{name,   layer,       group, type,  unit, range, default_value,
                   spirit, opportunity, range, range, doc, layer == ParamLayer::sim};
}

// The rows of one layer's table: `constexpr ParamRow<ParamLayer::sim> row;` then
// `row(ParamGroup::sim, "sim.dt_s", ParamType::real, "s", {0.001, 0.0625}, 0.0125, 0.0125, 0.0125, "…")`.
template <ParamLayer Layer>
struct ParamRow {
  [[nodiscard]] constexpr ParamInfo operator()(ParamGroup group, std::string_view name,
                                               kernel::ParamType type, std::string_view unit,
                                               Range range, double default_value, double spirit,
                                               double opportunity,
                                               std::string_view doc) const noexcept {
    return make_param(name, Layer, group, type, unit, range, default_value, spirit, opportunity, doc);
  }
};

// `p`, readable only at start-up (see ParamInfo::fixed_for_sol).
[[nodiscard]] constexpr ParamInfo fixed_for_sol(ParamInfo p) noexcept {
  p.fixed_for_sol = true;
  return p;
}

// One layer's parameters. Every row's layer equals the table's.
struct ParamTable {
  ParamLayer layer = ParamLayer::platform;
  std::span<const ParamInfo> rows;
};

enum class ParamErrorKind : std::uint8_t {
  unknown_name,       // no registered parameter has this name
  not_finite,         // NaN or infinity
  out_of_range,       // outside range_for(profile)
  not_integral,       // a count with a fractional part
  not_a_flag,         // a flag other than 0 or 1
  fixed_for_the_sol,  // set_at_run_time of a parameter fixed for the sol (every sim-layer one)
};
[[nodiscard]] std::string_view name(ParamErrorKind k) noexcept;

struct ParamError {
  ParamErrorKind kind = ParamErrorKind::unknown_name;
  std::string message;  // names the parameter, the value and what is allowed
};

class Registry {
 public:
  // The tables in order (the kernel's must come first: ParamSet::kernel() reads its values by
  // position). Errors (a programming error in a table, named): a duplicate name, a row whose
  // layer differs from its table's, a kernel table that is not first or not kernel::kParamTable's
  // size, a default or profile value its own range refuses.
  [[nodiscard]] static tl::expected<Registry, std::string> assemble(
      std::span<const ParamTable> tables);

  [[nodiscard]] std::span<const ParamInfo> params() const noexcept { return rows_; }
  [[nodiscard]] const ParamInfo* find(std::string_view name) const noexcept;
  // The position of `name` in params(); nullopt when unknown.
  [[nodiscard]] std::optional<std::size_t> index_of(std::string_view name) const noexcept;

 private:
  std::vector<ParamInfo> rows_;
};

// The flight software's own tables: the kernel's (first), then drive, sapp, nav, img, then the
// cameras' (camera.*, nav.stereo_*).
[[nodiscard]] std::span<const ParamTable> flight_param_tables() noexcept;
// The registry of the flight tables alone (static storage, assembled on first use).
[[nodiscard]] const Registry& flight_registry() noexcept;

// Values for every entry of one registry.
class ParamSet {
 public:
  // The flight registry's parameters at profile p's values.
  [[nodiscard]] static ParamSet for_profile(Profile p);
  // Precondition: `registry` outlives the set and every copy of it (registries are static:
  // flight_registry(), mer::sim::param_registry()).
  [[nodiscard]] static ParamSet for_profile(const Registry& registry, Profile p);

  [[nodiscard]] Profile profile() const noexcept { return profile_; }
  [[nodiscard]] const Registry& registry() const noexcept { return *registry_; }

  // Empty on success; else what is wrong (the value is left unchanged).
  [[nodiscard]] std::optional<ParamError> set(std::string_view param_name, double value);
  // set() for a change during the sol (SET_PARAM): a parameter fixed for the sol (every
  // sim-layer one) is refused with fixed_for_the_sol, before its value is looked at.
  [[nodiscard]] std::optional<ParamError> set_at_run_time(std::string_view param_name, double value);
  // The value of a registered parameter. Precondition: registry().find(name) != nullptr
  // (checked: an unknown name is a programming error and aborts with its name).
  [[nodiscard]] double get(std::string_view param_name) const;
  [[nodiscard]] kernel::KernelParams kernel() const;

 private:
  const Registry* registry_ = nullptr;
  Profile profile_ = Profile::spirit;
  std::vector<double> values_;
};

}  // namespace mer::platform
