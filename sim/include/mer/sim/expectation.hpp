// expectation.hpp — a scenario's own `expect:` block compared with its run (`rover drive` exits 3
// when it is not met). The facts compared: the outcome of each sequence command and the Table 1
// faults, as the flight software reported them (that is what a scenario tests), and the true final
// position, hazard contacts and keep-out entries, as the world and the FCL oracle saw them.
//
//   for (const auto& miss : mer::sim::check_expectation(scenario.expect, record)) std::puts(miss.message.c_str());
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mer/sim/run_record.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim {

// Which part of the expectation a run missed.
enum class ExpectationItem : std::uint8_t { outcome, faults, final_position, hazard_contacts, keepout_entries };

struct ExpectationMiss {
  ExpectationItem item = ExpectationItem::outcome;
  int command = -1;       // for `outcome`: the sequence command's index
  std::string message;    // one line for people
};

// Every way `record` misses `expect` (empty: met).
[[nodiscard]] std::vector<ExpectationMiss> check_expectation(const Expectation& expect,
                                                             const RunRecord& record);

}  // namespace mer::sim
