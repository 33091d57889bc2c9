// The platform layer's parameter tables (platform_params.cpp), assembled by registry.cpp.
#pragma once

#include <span>

#include "mer/platform/registry.hpp"

namespace mer::platform {

[[nodiscard]] std::span<const ParamInfo> drive_params() noexcept;
[[nodiscard]] std::span<const ParamInfo> sapp_params() noexcept;
[[nodiscard]] std::span<const ParamInfo> nav_params() noexcept;
[[nodiscard]] std::span<const ParamInfo> img_params() noexcept;

}  // namespace mer::platform
