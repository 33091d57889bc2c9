// mer/platform/registry.hpp — the parameter registry: every tunable of the rover (the kernel's
// limits, DRIVE, SAPP, NAV path selection, the simulator) with name, type, unit, range, default,
// its Spirit and Opportunity profile values (the paper's Table 3) and one line of doc.
//
// Kernel parameters come from kernel::kParamTable (the kernel owns and re-validates them); the
// other groups are tabled in registry.cpp (the cameras and the stereo pipeline in
// camera_params.cpp). Names of non-kernel parameters carry their group as a prefix ("drive.",
// "sapp.", "nav.", "camera.", "sim."); kernel names are bare, as the kernel spells them.
//
// A profile may narrow a parameter's range (Table 3 gives "0.5 – 1.5 m" for Spirit's and
// "0.5 – 2 m" for Opportunity's max distance between image acquisitions); `range(profile)` is the
// one to check a value against.
//
//   ParamSet p = ParamSet::for_profile(Profile::opportunity);
//   if (auto err = p.set("max_image_step_m", 1.8)) report(*err);   // "… outside [0.5, 2] …"
//   double sigma = p.get("nav.arc_vote_sigma");
//   kernel::KernelParams k = p.kernel();
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mer/kernel/params.hpp"

namespace mer::platform {

enum class Profile : std::uint8_t { spirit, opportunity };
inline constexpr std::array<Profile, 2> kProfiles = {Profile::spirit, Profile::opportunity};
std::string_view name(Profile p) noexcept;
std::optional<Profile> parse_profile(std::string_view text) noexcept;

enum class ParamGroup : std::uint8_t { kernel, drive, sapp, nav, camera, sim };
std::string_view name(ParamGroup g) noexcept;

struct Range {
  double min = 0.0;
  double max = 0.0;
};

struct ParamInfo {
  std::string_view name;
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

  double value(Profile p) const noexcept { return p == Profile::spirit ? spirit : opportunity; }
  Range range_for(Profile p) const noexcept {
    return p == Profile::spirit ? spirit_range : opportunity_range;
  }
  // Finite, inside range_for(p), integral for counts, 0/1 for flags.
  bool accepts(double v, Profile p) const noexcept;
};

// All parameters: the kernel's first (kParamTable order), then drive, sapp, nav, sim, then the
// camera block (camera.*, nav.stereo_*).
std::span<const ParamInfo> registry() noexcept;
const ParamInfo* find_param(std::string_view name) noexcept;

// Values for every registry entry.
class ParamSet {
 public:
  static ParamSet for_profile(Profile p);
  Profile profile() const noexcept { return profile_; }
  // Empty on success; else a message naming the parameter, the value and the allowed range.
  std::optional<std::string> set(std::string_view name, double value);
  // The value of a registered parameter. Precondition: find_param(name) != nullptr (checked:
  // an unknown name is a programming error and aborts with its name).
  double get(std::string_view name) const;
  kernel::KernelParams kernel() const;

 private:
  Profile profile_ = Profile::spirit;
  std::vector<double> values_;
};

}  // namespace mer::platform
