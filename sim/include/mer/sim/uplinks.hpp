// uplinks.hpp — a scenario command as the flight software's command system receives it: one or
// more platform::Uplink (a KEEPOUT with several zones is one uplink a zone, after a clear).
//
//   for (const platform::Uplink& u : mer::sim::to_uplinks(scenario.sequence[i], i)) ...
#pragma once

#include <cstdint>
#include <vector>

#include "mer/platform/messages.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim {

// `index` is the command's number in the uplink (its position in the sequence; real-time
// commands come after the sequence). Every uplink carries the command's timeout_s (0: none).
[[nodiscard]] std::vector<platform::Uplink> to_uplinks(const SequencedCommand& command,
                                                       std::uint32_t index);

}  // namespace mer::sim
