// uplinks.cpp — scenario commands as uplinks (uplinks.hpp).
#include "mer/sim/uplinks.hpp"

#include <algorithm>
#include <array>
#include <cstring>
#include <type_traits>

namespace mer::sim {

namespace {

std::array<char, 48> param_name(const std::string& s) {
  std::array<char, 48> out{};
  std::memcpy(out.data(), s.data(), std::min(s.size(), out.size() - 1));
  return out;
}

}  // namespace

std::vector<platform::Uplink> to_uplinks(const SequencedCommand& c, std::uint32_t index) {
  std::vector<platform::Uplink> out;
  auto push = [&](platform::UplinkBody b) {
    platform::Uplink u;
    u.index = index;
    u.body = std::move(b);
    u.timeout_s = c.timeout_s.value_or(0.0);
    out.push_back(std::move(u));
  };
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, ArcCommand>) {
          push(kernel::ArcCmd{x.curvature_per_m, x.length_m, x.mode});
        } else if constexpr (std::is_same_v<T, TurnInPlaceCommand>) {
          if (x.absolute) {
            push(platform::TurnToHeading{x.angle_rad});
          } else {
            push(kernel::TurnInPlaceCmd{x.angle_rad});
          }
        } else if constexpr (std::is_same_v<T, SteerCommand>) {
          push(kernel::SteerCmd{x.angles_rad});
        } else if constexpr (std::is_same_v<T, GoToWaypointCommand>) {
          push(kernel::GoToWaypointCmd{x.x_m, x.y_m, x.tolerance_m, x.mode});
        } else if constexpr (std::is_same_v<T, TurnToRockCommand>) {
          push(kernel::TurnToRockCmd{x.wedge_min_rad, x.wedge_max_rad});
        } else if constexpr (std::is_same_v<T, StopDrivingCommand>) {
          push(kernel::StopDrivingCmd{});
        } else if constexpr (std::is_same_v<T, CalSteeringCommand>) {
          push(kernel::CalSteeringCmd{});
        } else if constexpr (std::is_same_v<T, KeepoutCommand>) {
          if (x.clear) push(kernel::KeepoutClearCmd{});
          for (const kernel::Keepout& k : x.add) push(kernel::KeepoutAddCmd{k});
        } else if constexpr (std::is_same_v<T, ClearMotionErrorCommand>) {
          push(kernel::ClearMotionErrorCmd{});
        } else if constexpr (std::is_same_v<T, SetParamCommand>) {
          push(platform::SetParam{param_name(x.name), x.value});
        } else if constexpr (std::is_same_v<T, WaitCommand>) {
          push(platform::Wait{x.duration_s});
        }
      },
      c.body);
  return out;
}

}  // namespace mer::sim
