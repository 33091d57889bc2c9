// The parameter registry (registry.hpp): the kernel's table adapted from kernel::kParamTable, the
// assembly of layers' tables into one registry, and ParamSet.
#include "mer/platform/registry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "platform_params.hpp"

namespace mer::platform {

namespace {

using kernel::ParamType;

// Table 3 narrows two kernel parameters per rover ("as needed for daily operations").
Range narrowed(std::string_view n, Profile p, Range wide) noexcept {
  if (n == "max_image_step_m") return p == Profile::spirit ? Range{0.5, 1.5} : Range{0.5, 2.0};
  if (n == "max_visodom_failures") return p == Profile::spirit ? Range{0.0, 15.0} : Range{0.0, 20.0};
  return wide;
}

// The kernel layer's table: kernel::kParamTable, the same order, with Table 3's narrowing.
std::array<ParamInfo, kernel::kParamCount> build_kernel_rows() noexcept {
  std::array<ParamInfo, kernel::kParamCount> out{};
  std::size_t i = 0;
  for (const kernel::ParamDesc& d : kernel::kParamTable) {
    ParamInfo& p = out[i++];
    p.name = d.name;
    p.layer = ParamLayer::kernel;
    p.group = ParamGroup::kernel;
    p.type = d.type;
    p.unit = d.unit;
    p.range = {d.min, d.max};
    p.default_value = p.spirit = p.opportunity = d.default_value;
    p.spirit_range = narrowed(d.name, Profile::spirit, p.range);
    p.opportunity_range = narrowed(d.name, Profile::opportunity, p.range);
    p.doc = d.doc;
  }
  return out;
}

std::span<const ParamInfo> kernel_rows() noexcept {
  static const std::array<ParamInfo, kernel::kParamCount> rows = build_kernel_rows();
  return rows;
}

std::string format(double v) {
  std::array<char, 32> b{};
  std::snprintf(b.data(), b.size(), "%.10g", v);
  return b.data();
}

std::string quoted(std::string_view n) {
  std::string q;  // built by appends: GCC 12's -Wrestrict misfires on "'" + std::string + "'"
  q.reserve(n.size() + 2);
  q.push_back('\'');
  q.append(n);
  q.push_back('\'');
  return q;
}

[[noreturn]] void die(const std::string& why) {
  std::fprintf(stderr, "internal error: %s\n", why.c_str());
  std::abort();
}

}  // namespace

std::string_view name(Profile p) noexcept { return p == Profile::spirit ? "spirit" : "opportunity"; }

std::optional<Profile> parse_profile(std::string_view text) noexcept {
  for (const Profile p : kProfiles) {
    if (text == name(p)) return p;
  }
  return std::nullopt;
}

std::string_view name(ParamLayer l) noexcept {
  switch (l) {
    case ParamLayer::kernel: return "kernel";
    case ParamLayer::platform: return "platform";
    case ParamLayer::sim: return "sim";
  }
  return "?";
}

std::string_view name(ParamGroup g) noexcept {
  switch (g) {
    case ParamGroup::kernel: return "kernel";
    case ParamGroup::drive: return "drive";
    case ParamGroup::sapp: return "sapp";
    case ParamGroup::nav: return "nav";
    case ParamGroup::img: return "img";
    case ParamGroup::camera: return "camera";
    case ParamGroup::sim: return "sim";
  }
  return "?";
}

std::string_view name(ParamErrorKind k) noexcept {
  switch (k) {
    case ParamErrorKind::unknown_name: return "unknown_name";
    case ParamErrorKind::not_finite: return "not_finite";
    case ParamErrorKind::out_of_range: return "out_of_range";
    case ParamErrorKind::not_integral: return "not_integral";
    case ParamErrorKind::not_a_flag: return "not_a_flag";
    case ParamErrorKind::fixed_for_the_sol: return "fixed_for_the_sol";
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

// ---- Registry -------------------------------------------------------------------------------

namespace {

// What is wrong with table `t` (the `index`-th), given the rows already accepted; nullopt if
// nothing.
std::optional<std::string> table_error(const ParamTable& t, std::size_t index,
                                       const Registry& so_far) {
  const bool kernel_table = t.layer == ParamLayer::kernel;
  if (kernel_table != (index == 0)) return "the kernel's parameter table must be the first, and only it";
  if (kernel_table) {
    bool same = t.rows.size() == kernel::kParamCount;
    for (std::size_t i = 0; same && i < kernel::kParamCount; ++i) {
      same = t.rows[i].name == kernel::kParamTable[i].name;
    }
    if (!same) return "the kernel's parameter table is not kernel::kParamTable";
  }
  for (std::size_t j = 0; j < t.rows.size(); ++j) {
    const ParamInfo& p = t.rows[j];
    const auto earlier = t.rows.first(j);
    const bool twice = so_far.find(p.name) != nullptr ||
                       std::any_of(earlier.begin(), earlier.end(),
                                   [&](const ParamInfo& q) { return q.name == p.name; });
    if (twice) return "parameter " + quoted(p.name) + " is registered twice";
    if (p.layer != t.layer) {
      return "parameter " + quoted(p.name) + " is in the " + std::string(name(t.layer)) +
             " table but says layer " + std::string(name(p.layer));
    }
    for (const Profile profile : kProfiles) {
      if (!p.accepts(p.value(profile), profile) || !p.accepts(p.default_value, Profile::spirit)) {
        return "parameter " + quoted(p.name) + ": a default or " + std::string(name(profile)) +
               " value outside its own range";
      }
    }
  }
  return std::nullopt;
}

}  // namespace

tl::expected<Registry, std::string> Registry::assemble(std::span<const ParamTable> tables) {
  if (tables.empty()) return tl::unexpected(std::string("no parameter tables"));
  Registry r;
  for (std::size_t t = 0; t < tables.size(); ++t) {
    if (auto why = table_error(tables[t], t, r)) return tl::unexpected(*why);
    r.rows_.insert(r.rows_.end(), tables[t].rows.begin(), tables[t].rows.end());
  }
  return r;
}

const ParamInfo* Registry::find(std::string_view name) const noexcept {
  const auto i = index_of(name);
  return i ? &rows_[*i] : nullptr;
}

std::optional<std::size_t> Registry::index_of(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < rows_.size(); ++i) {
    if (rows_[i].name == name) return i;
  }
  return std::nullopt;
}

std::span<const ParamTable> flight_param_tables() noexcept {
  static const std::array<ParamTable, 6> tables = {{
      {ParamLayer::kernel, kernel_rows()},
      {ParamLayer::platform, drive_params()},
      {ParamLayer::platform, sapp_params()},
      {ParamLayer::platform, nav_params()},
      {ParamLayer::platform, img_params()},
      {ParamLayer::platform, camera_params()},
  }};
  return tables;
}

const Registry& flight_registry() noexcept {
  static const Registry registry = [] {
    auto r = Registry::assemble(flight_param_tables());
    if (!r) die("the flight parameter tables do not assemble: " + r.error());
    return std::move(*r);
  }();
  return registry;
}

// ---- ParamSet -------------------------------------------------------------------------------

ParamSet ParamSet::for_profile(Profile p) { return for_profile(flight_registry(), p); }

ParamSet ParamSet::for_profile(const Registry& registry, Profile p) {
  ParamSet s;
  s.registry_ = &registry;
  s.profile_ = p;
  s.values_.reserve(registry.params().size());
  for (const ParamInfo& info : registry.params()) s.values_.push_back(info.value(p));
  return s;
}

std::optional<ParamError> ParamSet::set(std::string_view param_name, double value) {
  const auto i = registry_->index_of(param_name);
  if (!i) {
    return ParamError{ParamErrorKind::unknown_name,
                      "unknown parameter " + quoted(param_name) + " (see `rover params`)"};
  }
  const ParamInfo& info = registry_->params()[*i];
  if (!info.accepts(value, profile_)) {
    const Range r = info.range_for(profile_);
    ParamError e{ParamErrorKind::out_of_range, "parameter " + quoted(param_name) + " = " + format(value) +
                                                   " is outside [" + format(r.min) + ", " +
                                                   format(r.max) + "]"};
    if (std::isfinite(value) && value >= r.min && value <= r.max) {
      const bool flag = info.type == ParamType::flag;
      e = {flag ? ParamErrorKind::not_a_flag : ParamErrorKind::not_integral,
           "parameter " + quoted(param_name) + " = " + format(value) + " must be " +
               (flag ? "0 or 1" : "an integer")};
    } else if (!std::isfinite(value)) {
      e = {ParamErrorKind::not_finite, "parameter " + quoted(param_name) + " must be a finite number"};
    }
    if (r.min != info.range.min || r.max != info.range.max) {
      e.message += " for " + std::string(name(profile_));
    }
    return e;
  }
  values_[*i] = value;
  return std::nullopt;
}

std::optional<ParamError> ParamSet::set_at_run_time(std::string_view param_name, double value) {
  const ParamInfo* info = registry_->find(param_name);
  if (info != nullptr && !info->settable_at_run_time()) {
    const std::string why = info->layer == ParamLayer::sim
                                ? "a simulator parameter (the world), fixed for the sol: set it in "
                                  "the scenario's params: or with --param"
                                : "read once at start-up, fixed for the sol: set it in the "
                                  "scenario's params: or with --param";
    return ParamError{ParamErrorKind::fixed_for_the_sol,
                      "parameter " + quoted(param_name) + " cannot change during the sol: " + why};
  }
  return set(param_name, value);
}

double ParamSet::get(std::string_view param_name) const {
  const auto i = registry_->index_of(param_name);
  if (!i) die("unregistered parameter '" + std::string(param_name) + "'");
  return values_[*i];
}

kernel::KernelParams ParamSet::kernel() const {
  // assemble() guarantees the kernel's table comes first, in kParamTable order.
  kernel::KernelParams k = kernel::KernelParams::defaults();
  for (std::size_t i = 0; i < kernel::kParamCount; ++i) {
    k.*(kernel::kParamTable[i].field) = values_[i];
  }
  return k;
}

}  // namespace mer::platform
