// The exhaustive check (ctest label `exhaustive`): every reachable abstract state of the kernel
// × every representative event, stepped through the real `mer::kernel::step`, every invariant
// checked on every transition (explorer.hpp, invariants.hpp).
//
// Requirements established here (specs/requirements.md): KRN-ADM-001 (I1), KRN-ADM-002 (I7),
// KRN-ADM-003 (I13), KRN-ADM-004 (I18), KRN-ADM-005 and KRN-ADM-006 (I20), KRN-ADM-007 (I1),
// KRN-LIM-001 (I14), KRN-LIM-004 and KRN-LIM-005 (I6, I2), KRN-LIM-006 (I2 BUSY), KRN-LIM-008
// (I5, I16), KRN-REA-001 and KRN-REA-003 (I11), KRN-FLT-001 (I2, I9), KRN-FLT-002 (I11),
// KRN-FLT-003 (I2), KRN-FLT-004 (I2, I3), KRN-FLT-005 (I15), KRN-FLT-006 (I11), KRN-STP-001 (I4),
// KRN-CMP-001 and KRN-CMP-002 (I5), KRN-LIV-001 (I10), KRN-GAT-002 and KRN-GAT-003 (I19),
// KRN-GAT-004 (bad_map reached), KRN-GAT-005 and KRN-GAT-006 (I17), KRN-GAT-007 (capacity,
// nonfinite and envelope vetoes reached).
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <string>

#include "explorer.hpp"

namespace mer::kernel::exhaustive {
namespace {

TEST(KernelExhaustive, EveryReachableTransitionKeepsEveryInvariant) {
  Options options;
  options.max_violations_kept = 40;
  const Result r = explore(options);
  r.report(std::cout);

  // A small model that is too small proves nothing: the figures must show a real search.
  EXPECT_GT(r.alphabet, 150U);
  EXPECT_GT(r.states, 5'000U);
  EXPECT_GT(r.transitions, 1'000'000U);
  EXPECT_LE(r.max_actions, kMaxActions);

  std::map<std::string, std::size_t> by_invariant;
  for (const Violation& v : r.violations) ++by_invariant[v.invariant];
  for (const auto& [inv, n] : by_invariant) {
    ADD_FAILURE() << inv << ": " << n << " of the first " << r.violations.size()
                  << " violations kept (see the report above for each trace)";
  }
  EXPECT_EQ(r.violation_count, 0U);
  EXPECT_EQ(r.dead_ends, 0U);                          // I10
  for (std::size_t f = 0; f < kFaultTypeCount; ++f) {  // I9
    EXPECT_GT(r.fault_reach[f], 0U) << name(static_cast<FaultType>(f));
  }
  for (std::size_t v = 0; v < kVetoReasonCount; ++v) {
    EXPECT_GT(r.veto_reach[v], 0U) << name(static_cast<VetoReason>(v));
  }
  for (std::size_t m = 0; m < kModeCount; ++m) EXPECT_GT(r.mode_reach[m], 0U) << m;
}

// The alphabet realises every predicate the brief asks for; a shrunken alphabet would make the
// search above vacuous for the missing cases.
TEST(KernelExhaustive, AlphabetCoversEveryEventKindAndTimePoint) {
  const std::vector<EventSpec> a = make_alphabet(Options{});
  std::array<std::size_t, kEventClassCount> per_class{};
  std::size_t samples = 0;
  std::size_t deadline_events = 0;
  for (const EventSpec& e : a) {
    ++per_class[static_cast<std::size_t>(e.meta.cls)];
    samples += e.meta.truth.has_value() ? 1U : 0U;
    deadline_events += e.meta.time != TimeSel::same ? 1U : 0U;
  }
  for (std::size_t c = 0; c < kEventClassCount; ++c) {
    EXPECT_GT(per_class[c], 0U) << name(static_cast<EventClass>(c));
  }
  EXPECT_GE(samples, 40U);          // every single breach and every pair of channels
  EXPECT_GE(deadline_events, 20U);  // deadline ± 1 for command, step and TOD; wrap; midnight
}

}  // namespace
}  // namespace mer::kernel::exhaustive
