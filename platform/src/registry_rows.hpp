// registry_rows.hpp (platform-internal) — the row type of the parameter registry's tables and the
// tables that live outside registry.cpp. Each block is self-contained so it can move into the
// layered registry unchanged: registry.cpp concatenates kernel::kParamTable, its own rows and
// these.
#pragma once

#include <cstddef>
#include <span>
#include <string_view>

#include "mer/kernel/params.hpp"
#include "mer/platform/registry.hpp"

namespace mer::platform::detail {

struct ParamRow {
  std::string_view name;
  ParamGroup group;
  kernel::ParamType type;
  std::string_view unit;
  double min, max, def;
  double spirit, opportunity;
  std::string_view doc;
};

// camera_params.cpp: the cameras' geometry (camera.*) and the stereo pipeline (nav.stereo_*).
inline constexpr std::size_t kCameraParamRowCount = 42;
std::span<const ParamRow> camera_param_rows() noexcept;

}  // namespace mer::platform::detail
