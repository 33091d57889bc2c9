// Table 1 as data: class of every fault type, names, priority. [KRN-FLT-001, KRN-FLT-002,
// KRN-TAB-001: the same facts are static_asserts in faults.hpp]
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "mer/kernel/faults.hpp"

namespace mer::kernel {
namespace {

TEST(Table1, EveryFaultTypeHasTheClassThePaperGives) {
  // The paper's Table 1: the upper ten are Goal errors, the lower ten Motion errors.
  const std::set<std::string> goal = {"ARB", "ACM", "POT", "TOD", "STOPPED", "WAYPT_TIMEOUT",
                                      "NO_PATH", "NO_PROGRESS", "BUSY", "VISODOM"};
  const std::set<std::string> motion = {"IMG", "SAPP", "MOT", "IDD", "DRIVE_TIMEOUT",
                                        "CSW", "TILT", "SUSPENSION", "BAD_TABLES", "NORTH"};
  std::set<std::string> seen;
  for (std::size_t i = 0; i < kFaultTypeCount; ++i) {
    const auto f = static_cast<FaultType>(i);
    const std::string n{name(f)};
    EXPECT_TRUE(seen.insert(n).second) << "duplicate name " << n;
    if (class_of(f) == FaultClass::goal) {
      EXPECT_TRUE(goal.count(n)) << n << " is typed goal";
    } else {
      EXPECT_TRUE(motion.count(n)) << n << " is typed motion";
    }
  }
  EXPECT_EQ(seen.size(), 20U);
}

TEST(Table1, PriorityIsATotalOrderWithMotionFirst) {
  std::set<FaultType> seen(kFaultPriority.begin(), kFaultPriority.end());
  EXPECT_EQ(seen.size(), kFaultTypeCount);
  for (std::size_t i = 0; i + 1 < kFaultPriority.size(); ++i) {
    if (class_of(kFaultPriority[i]) == FaultClass::goal) {
      EXPECT_EQ(class_of(kFaultPriority[i + 1]), FaultClass::goal);
    }
    EXPECT_EQ(priority_rank(kFaultPriority[i]), i);
  }
}

TEST(Table1, FaultSetReportsTheHighestPriority) {
  FaultSet f;
  f.add(FaultType::BUSY);
  EXPECT_EQ(f.first(), FaultType::BUSY);
  f.add(FaultType::ARB);
  EXPECT_EQ(f.first(), FaultType::ARB);
  f.add(FaultType::SUSPENSION);
  EXPECT_EQ(f.first(), FaultType::SUSPENSION);
  f.add(FaultType::TILT);
  EXPECT_EQ(f.first(), FaultType::TILT);
  f.add(FaultType::CSW);
  EXPECT_EQ(f.first(), FaultType::CSW);
  EXPECT_TRUE(f.contains(FaultType::ARB));
  EXPECT_FALSE(f.contains(FaultType::IMG));
}

TEST(Table1, OutcomeFollowsClass) {
  EXPECT_EQ(outcome_of(FaultType::TILT), Outcome::motion_error);
  EXPECT_EQ(outcome_of(FaultType::TOD), Outcome::goal_error);
}

}  // namespace
}  // namespace mer::kernel
