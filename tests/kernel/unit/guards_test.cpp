// The numeric guards in their flight instantiation: boundaries, NaN, wrap.
// [KRN-ADM-002, KRN-REA-001, KRN-REA-002, KRN-REA-003, KRN-LIM-002, KRN-LIM-003, KRN-LIM-007]
//
// The guards are header templates, so a check compiled once cannot see a seeded mutant of
// guards.hpp: tests/mutation builds this file once more per guard mutant
// (kernel_guards_test_m<k>) and runs it as the unit layer of that mutant.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "kernel_harness.hpp"
#include "mer/kernel/guards.hpp"

namespace mer::kernel {
namespace {

using testing::deg;
using testing::pitched;
using testing::rolled;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

bool tilt(const Quaternion& q, double limit_deg) {
  return tilt_ok<Concrete>(q.w, q.x, q.y, q.z, std::cos(deg(limit_deg)));
}

TEST(Guards, TiltAroundTheLimit) {
  EXPECT_TRUE(tilt(rolled(deg(29.9)), 30.0));
  EXPECT_FALSE(tilt(rolled(deg(30.1)), 30.0));
  EXPECT_TRUE(tilt(pitched(deg(-29.9)), 30.0));
  EXPECT_FALSE(tilt(pitched(deg(-30.1)), 30.0));
  // Upside down is never ok, even with a 45° limit.
  EXPECT_FALSE(tilt(rolled(deg(180.0)), 45.0));
  // Yaw alone is no tilt, and the guard does not need a unit quaternion.
  const double h = deg(70.0);
  EXPECT_TRUE(tilt(Quaternion{2.0 * std::cos(h / 2), 0.0, 0.0, 2.0 * std::sin(h / 2)}, 1.0));
}

// A tilt exactly at the limit is within it (KRN-REA-003: a limit is inclusive). Exact
// boundaries in binary64: a level attitude with a 0° limit (cos = 1: R33·n = n exactly), and a
// 90° roll with cos_limit = 0 (R33·n = 0 = 0·n), for unit and non-unit quaternions.
TEST(Guards, TiltExactlyAtTheLimitIsWithinIt) {
  EXPECT_TRUE(tilt_ok<Concrete>(1.0, 0.0, 0.0, 0.0, 1.0));
  EXPECT_TRUE(tilt_ok<Concrete>(2.0, 0.0, 0.0, 0.0, 1.0));
  EXPECT_TRUE(tilt_ok<Concrete>(0.5, 0.5, 0.5, 0.5, 0.0));  // w²-x²-y²+z² = 0
  EXPECT_FALSE(tilt_ok<Concrete>(0.5, 0.5, 0.5, 0.5, std::nextafter(0.0, 1.0)));
  EXPECT_TRUE(north_ok<Concrete>(1.0, 0.0, 0.0, 0.0, 0.0));  // R13 = 0 at a 0° minimum
  EXPECT_FALSE(north_ok<Concrete>(1.0, 0.0, 0.0, 0.0, std::nextafter(0.0, 1.0)));
}

TEST(Guards, TiltIsFalseOnNaNAndInfinity) {
  EXPECT_FALSE(tilt(Quaternion{kNaN, 0.0, 0.0, 0.0}, 30.0));
  EXPECT_FALSE(tilt(Quaternion{1.0, kNaN, 0.0, 0.0}, 30.0));
  EXPECT_FALSE(tilt(Quaternion{kInf, 0.0, 0.0, 0.0}, 30.0));
  EXPECT_FALSE(tilt_ok<Concrete>(1.0, 0.0, 0.0, 0.0, kNaN));
  EXPECT_FALSE(attitude_trusted<Concrete>(kNaN, 0.0, 0.0, 0.0, 1e-3));
  EXPECT_FALSE(attitude_trusted<Concrete>(0.0, 0.0, 0.0, 0.0, 1e-3));  // zero quaternion
  EXPECT_TRUE(attitude_trusted<Concrete>(1.0, 0.0, 0.0, 0.0, 1e-3));
}

TEST(Guards, NorthwardTilt) {
  const double s = std::sin(deg(5.0));
  EXPECT_TRUE(north_ok<Concrete>(pitched(deg(6.0)).w, 0.0, pitched(deg(6.0)).y, 0.0, s));
  EXPECT_FALSE(north_ok<Concrete>(pitched(deg(4.0)).w, 0.0, pitched(deg(4.0)).y, 0.0, s));
  EXPECT_FALSE(north_ok<Concrete>(pitched(deg(-6.0)).w, 0.0, pitched(deg(-6.0)).y, 0.0, s));
  EXPECT_FALSE(north_ok<Concrete>(kNaN, 0.0, 0.0, 0.0, s));
}

TEST(Guards, SuspensionAndCurrent) {
  EXPECT_TRUE(suspension_ok<Concrete>(0.1, -0.2, 0.2, 0.2, 0.2));
  EXPECT_FALSE(suspension_ok<Concrete>(0.21, 0.0, 0.0, 0.2, 0.2));
  EXPECT_FALSE(suspension_ok<Concrete>(0.0, -0.21, 0.0, 0.2, 0.2));
  EXPECT_FALSE(suspension_ok<Concrete>(0.0, 0.0, kNaN, 0.2, 0.2));
  EXPECT_TRUE(current_ok<Concrete>(-2.9, 3.0));
  EXPECT_TRUE(current_ok<Concrete>(3.0, 3.0));  // at the limit: within it
  EXPECT_TRUE(current_ok<Concrete>(-3.0, 3.0));
  EXPECT_FALSE(current_ok<Concrete>(std::nextafter(3.0, 4.0), 3.0));
  EXPECT_TRUE(suspension_ok<Concrete>(0.2, -0.2, 0.2, 0.2, 0.2));
  EXPECT_FALSE(current_ok<Concrete>(3.01, 3.0));
  EXPECT_FALSE(current_ok<Concrete>(kNaN, 3.0));
  EXPECT_FALSE(current_ok<Concrete>(-kInf, 3.0));
}

TEST(Guards, TimeoutIsWrapSafe) {
  EXPECT_FALSE(timed_out<Concrete>(1999, 1000, 1000));
  EXPECT_TRUE(timed_out<Concrete>(2000, 1000, 1000));
  // Across the 2^32 ms wrap.
  const std::uint32_t start = 0xFFFFFF00U;
  EXPECT_FALSE(timed_out<Concrete>(static_cast<std::uint32_t>(start + 999U), start, 1000));
  EXPECT_TRUE(timed_out<Concrete>(static_cast<std::uint32_t>(start + 1000U), start, 1000));
  // The naive form `now >= start + timeout` gets this wrong: start + 1000 wraps to 0xE8.
  EXPECT_TRUE(static_cast<std::uint32_t>(start + 1000U) < start);
  // A clock that steps backwards times out (the safe side).
  EXPECT_TRUE(timed_out<Concrete>(999, 1000, 1000000));
}

TEST(Guards, TimeOfDayWindowCrossesMidnight) {
  constexpr std::uint32_t h = 3600U * 1000U;
  EXPECT_TRUE(tod_in_window<Concrete>(12 * h, 11 * h, 15 * h));
  EXPECT_FALSE(tod_in_window<Concrete>(15 * h, 11 * h, 15 * h));  // the limit itself is out
  EXPECT_FALSE(tod_in_window<Concrete>(10 * h, 11 * h, 15 * h));
  // 23:00 → 01:00 next sol.
  EXPECT_TRUE(tod_in_window<Concrete>(23 * h + 1, 23 * h, 1 * h));
  EXPECT_TRUE(tod_in_window<Concrete>(0, 23 * h, 1 * h));
  EXPECT_TRUE(tod_in_window<Concrete>(kSolLengthMs - 1U, 23 * h, 1 * h));
  EXPECT_FALSE(tod_in_window<Concrete>(1 * h, 23 * h, 1 * h));
  EXPECT_FALSE(tod_in_window<Concrete>(12 * h, 23 * h, 1 * h));
  EXPECT_FALSE(tod_in_window<Concrete>(5 * h, 5 * h, 5 * h));  // empty window
}

TEST(Guards, Envelope) {
  EXPECT_TRUE(arc_in_envelope<Concrete>(1.0, -1.0, 1.0, 1.0));
  EXPECT_TRUE(arc_in_envelope<Concrete>(-0.0, 0.0, 1.0, 1.0));
  EXPECT_FALSE(arc_in_envelope<Concrete>(1.0000001, 0.5, 1.0, 1.0));
  EXPECT_FALSE(arc_in_envelope<Concrete>(0.0, 1.0000001, 1.0, 1.0));
  EXPECT_FALSE(arc_in_envelope<Concrete>(kNaN, 0.5, 1.0, 1.0));
  EXPECT_FALSE(arc_in_envelope<Concrete>(0.0, -kInf, 1.0, 1.0));
  EXPECT_FALSE(turn_in_envelope<Concrete>(kNaN, 1.0));
  EXPECT_TRUE(finite<Concrete>(1e308));
  EXPECT_FALSE(finite<Concrete>(kInf));
  EXPECT_FALSE(finite<Concrete>(kNaN));
}

}  // namespace
}  // namespace mer::kernel
