// expectation.cpp — `expect:` against the run (expectation.hpp).
#include "mer/sim/expectation.hpp"

#include <algorithm>
#include <cmath>

#include <array>
#include <cstdio>

namespace mer::sim {

namespace {

std::string fault_list(const std::vector<kernel::FaultType>& faults) {
  std::string out;
  for (const kernel::FaultType f : faults) {
    if (!out.empty()) out += ',';
    out += kernel::name(f);
  }
  return out;
}

std::string metres(double v) {
  std::array<char, 64> text{};
  std::snprintf(text.data(), text.size(), "%.3f m", v);
  return text.data();
}

}  // namespace

std::vector<ExpectationMiss> check_expectation(const Expectation& e, const RunRecord& r) {
  std::vector<ExpectationMiss> bad;
  if (e.outcomes) {
    std::vector<CommandOutcome> got;
    for (const CommandRecord& c : r.commands) {
      if (!c.realtime) got.push_back(c.outcome);
    }
    for (std::size_t i = 0; i < std::max(got.size(), e.outcomes->size()); ++i) {
      const std::string_view want = i < e.outcomes->size() ? name((*e.outcomes)[i]) : "(none)";
      const std::string_view have = i < got.size() ? name(got[i]) : "(none)";
      if (want != have) {
        bad.push_back({ExpectationItem::outcome, static_cast<int>(i),
                       "command " + std::to_string(i) + ": expected " + std::string(want) + ", got " +
                           std::string(have)});
      }
    }
  }
  if (e.faults) {
    std::vector<kernel::FaultType> got;
    for (const FaultRecord& f : r.kernel.faults) got.push_back(f.type);
    if (got != *e.faults) {
      bad.push_back({ExpectationItem::faults, -1,
                     "faults: expected [" + fault_list(*e.faults) + "], got [" + fault_list(got) + "]"});
    }
  }
  if (e.final_within_m) {
    const double d = std::hypot(r.drive.final_pose_true.x_m - e.final_within_m->x_m,
                                r.drive.final_pose_true.y_m - e.final_within_m->y_m);
    if (!(d <= e.final_within_m->radius_m)) {
      bad.push_back({ExpectationItem::final_position, -1,
                     "final position " + metres(d) + " from the expected point (allowed " +
                         metres(e.final_within_m->radius_m) + ")"});
    }
  }
  if (e.hazard_contacts_max && r.safety.hazard_contacts > *e.hazard_contacts_max) {
    bad.push_back({ExpectationItem::hazard_contacts, -1,
                   "hazard_contacts " + std::to_string(r.safety.hazard_contacts) + " > " +
                       std::to_string(*e.hazard_contacts_max)});
  }
  if (e.keepout_entries_max && r.safety.keepout_entries > *e.keepout_entries_max) {
    bad.push_back({ExpectationItem::keepout_entries, -1,
                   "keepout_entries " + std::to_string(r.safety.keepout_entries) + " > " +
                       std::to_string(*e.keepout_entries_max)});
  }
  return bad;
}

}  // namespace mer::sim
