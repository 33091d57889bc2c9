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

void check_outcomes(const std::vector<CommandOutcome>& expected, const RunRecord& r,
                    std::vector<ExpectationMiss>& bad) {
  std::vector<CommandOutcome> got;
  for (const CommandRecord& c : r.commands) {
    if (!c.realtime) got.push_back(c.outcome);
  }
  for (std::size_t i = 0; i < std::max(got.size(), expected.size()); ++i) {
    const std::string_view want = i < expected.size() ? name(expected[i]) : "(none)";
    const std::string_view have = i < got.size() ? name(got[i]) : "(none)";
    if (want != have) {
      bad.push_back({ExpectationItem::outcome, static_cast<int>(i),
                     "command " + std::to_string(i) + ": expected " + std::string(want) + ", got " +
                         std::string(have)});
    }
  }
}

void check_faults(const std::vector<kernel::FaultType>& expected, const RunRecord& r,
                  std::vector<ExpectationMiss>& bad) {
  std::vector<kernel::FaultType> got;
  got.reserve(r.kernel.faults.size());
  for (const FaultRecord& f : r.kernel.faults) got.push_back(f.type);
  if (got != expected) {
    bad.push_back({ExpectationItem::faults, -1,
                   "faults: expected [" + fault_list(expected) + "], got [" + fault_list(got) + "]"});
  }
}

void check_count(ExpectationItem item, std::string_view what, std::uint64_t got,
                 const std::optional<std::uint64_t>& max, std::vector<ExpectationMiss>& bad) {
  if (max && got > *max) {
    bad.push_back({item, -1, std::string(what) + " " + std::to_string(got) + " > " + std::to_string(*max)});
  }
}

}  // namespace

std::vector<ExpectationMiss> check_expectation(const Expectation& expect, const RunRecord& record) {
  std::vector<ExpectationMiss> bad;
  if (expect.outcomes) check_outcomes(*expect.outcomes, record, bad);
  if (expect.faults) check_faults(*expect.faults, record, bad);
  if (const auto& w = expect.final_within_m) {
    const double d = std::hypot(record.drive.final_pose_true.x_m - w->x_m, record.drive.final_pose_true.y_m - w->y_m);
    if (!(d <= w->radius_m)) {
      bad.push_back({ExpectationItem::final_position, -1,
                     "final position " + metres(d) + " from the expected point (allowed " + metres(w->radius_m) + ")"});
    }
  }
  check_count(ExpectationItem::hazard_contacts, "hazard_contacts", record.safety.hazard_contacts,
              expect.hazard_contacts_max, bad);
  check_count(ExpectationItem::keepout_entries, "keepout_entries", record.safety.keepout_entries,
              expect.keepout_entries_max, bad);
  return bad;
}

}  // namespace mer::sim
