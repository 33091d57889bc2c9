// Shared by CMD and MOBM: which ground commands are mobility (motion) commands.
#pragma once

#include <variant>

#include "mer/kernel/events.hpp"

namespace mer::platform {

[[nodiscard]] inline bool is_motion(const kernel::CommandBody& b) noexcept {
  return std::holds_alternative<kernel::ArcCmd>(b) || std::holds_alternative<kernel::TurnInPlaceCmd>(b) ||
         std::holds_alternative<kernel::SteerCmd>(b) || std::holds_alternative<kernel::CalSteeringCmd>(b) ||
         std::holds_alternative<kernel::GoToWaypointCmd>(b) || std::holds_alternative<kernel::TurnToRockCmd>(b);
}

}  // namespace mer::platform
