// outputs/summary.hpp — the one-screen summary `rover drive` prints on stdout. User text is made
// terminal-safe (outputs/text.hpp): a scenario name cannot move the cursor or clear the screen.
//
//   std::fputs(mer::sim::summary_text(run).c_str(), stdout);
#pragma once

#include <string>

#include "mer/sim/run_record.hpp"

namespace mer::sim {

// The one-screen summary `rover drive` prints (at most 25 lines; at most 8 command lines, then
// "... N more").
[[nodiscard]] std::string summary_text(const RunRecord& run);

}  // namespace mer::sim
