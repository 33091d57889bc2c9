// The platform layer's parameter tables (platform_params.cpp; the cameras' in camera_params.cpp),
// assembled by registry.cpp.
#pragma once

#include <span>

#include "mer/platform/registry.hpp"

namespace mer::platform {

[[nodiscard]] std::span<const ParamInfo> drive_params() noexcept;
[[nodiscard]] std::span<const ParamInfo> sapp_params() noexcept;
[[nodiscard]] std::span<const ParamInfo> nav_params() noexcept;
[[nodiscard]] std::span<const ParamInfo> img_params() noexcept;
// camera.* and nav.stereo_* (camera_params.cpp).
[[nodiscard]] std::span<const ParamInfo> camera_params() noexcept;

}  // namespace mer::platform
