// Every kernel limit is a named, typed, ranged parameter; out-of-range sets are rejected.
// [KRN-PAR-001, KRN-PAR-002]
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "mer/kernel/kernel.hpp"

namespace mer::kernel {
namespace {

TEST(Params, TableIsCompleteAndDefaultsAreInRange) {
  std::set<std::string> names;
  for (const ParamDesc& d : kParamTable) {
    EXPECT_TRUE(names.insert(std::string{d.name}).second) << d.name;
    EXPECT_FALSE(d.unit.empty()) << d.name;
    EXPECT_FALSE(d.doc.empty()) << d.name;
    EXPECT_LE(d.min, d.max) << d.name;
    EXPECT_TRUE(in_range(d, d.default_value)) << d.name;
    EXPECT_NE(d.field, nullptr) << d.name;
  }
  // Each field is bound to exactly one table row.
  for (std::size_t i = 0; i < kParamTable.size(); ++i) {
    for (std::size_t j = i + 1; j < kParamTable.size(); ++j) {
      EXPECT_NE(kParamTable[i].field, kParamTable[j].field) << kParamTable[i].name;
    }
  }
  EXPECT_TRUE(make_limits(KernelParams::defaults()).ok);
}

TEST(Params, PaperDefaults) {
  const KernelParams p = KernelParams::defaults();
  EXPECT_DOUBLE_EQ(p.min_turn_radius_m, 1.0);        // "at best a one meter turn radius"
  EXPECT_DOUBLE_EQ(p.nominal_speed_mps, 0.0375);     // 3.75 cm/s
  EXPECT_DOUBLE_EQ(p.nominal_turn_rate_dps, 2.1);    // ~2.1 deg/s
  EXPECT_DOUBLE_EQ(p.rover_disc_radius_m, 1.3);      // 2.6 m disc
}

TEST(Params, SetRejectsOutOfRangeUnknownAndNonFinite) {
  KernelParams p = KernelParams::defaults();
  EXPECT_TRUE(p.set("tilt_limit_deg", 25.0));
  EXPECT_DOUBLE_EQ(p.tilt_limit_deg, 25.0);
  EXPECT_FALSE(p.set("tilt_limit_deg", 46.0));
  EXPECT_FALSE(p.set("tilt_limit_deg", -1.0));
  EXPECT_FALSE(p.set("tilt_limit_deg", std::numeric_limits<double>::quiet_NaN()));
  EXPECT_FALSE(p.set("tilt_limit_deg", std::numeric_limits<double>::infinity()));
  EXPECT_DOUBLE_EQ(p.tilt_limit_deg, 25.0);  // unchanged by the rejected sets
  EXPECT_FALSE(p.set("no_such_param", 1.0));
  EXPECT_FALSE(p.set("max_visodom_failures", 2.5));  // a count must be integral
  EXPECT_FALSE(p.set("unknown_vetoes", 0.5));        // a flag is 0 or 1
  EXPECT_TRUE(p.set("max_visodom_failures", 20.0));
}

TEST(Params, MakeLimitsNamesTheFirstBadParameter) {
  KernelParams p = KernelParams::defaults();
  p.bogie_limit_deg = 100.0;  // bypassing set(): make_limits must still catch it
  const ParamCheck c = make_limits(p);
  EXPECT_FALSE(c.ok);
  ASSERT_NE(c.bad, nullptr);
  EXPECT_EQ(c.bad->name, "bogie_limit_deg");
  EXPECT_FALSE(initial_state(p).has_value());
}

TEST(Params, DerivedLimits) {
  KernelParams p = KernelParams::defaults();
  p.min_turn_radius_m = 2.0;
  const Limits l = make_limits(p).limits;
  EXPECT_DOUBLE_EQ(l.max_curvature_per_m, 0.5);
  EXPECT_NEAR(l.cos_tilt_limit, std::cos(30.0 * M_PI / 180.0), 1e-15);
  EXPECT_EQ(l.steer_time_ms, 30000U);
}

}  // namespace
}  // namespace mer::kernel
