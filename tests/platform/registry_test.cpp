// The layered parameter registry (registry.hpp): assembly from layers' tables, the errors a
// table can have, ParamSet's typed errors, and the run-time rule (fixed-for-the-sol parameters
// refused by set_at_run_time).
#include "mer/platform/registry.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <optional>

namespace mer::platform {
namespace {

using kernel::ParamType;

constexpr std::array kTestRows = {
    make_param("test.a", ParamLayer::platform, ParamGroup::drive, ParamType::real, "m", {0.0, 2.0},
               1.0, 1.0, 1.5, "a"),
    make_param("test.n", ParamLayer::platform, ParamGroup::drive, ParamType::count, "-", {0.0, 9.0},
               3.0, 3.0, 3.0, "n"),
};
constexpr std::array kWorldRows = {
    make_param("test.world", ParamLayer::sim, ParamGroup::sim, ParamType::real, "-", {0.0, 1.0},
               0.5, 0.5, 0.5, "w"),
};

std::vector<ParamTable> flight_plus(std::initializer_list<ParamTable> more) {
  std::vector<ParamTable> t(flight_param_tables().begin(), flight_param_tables().end());
  t.insert(t.end(), more);
  return t;
}

TEST(Registry, FlightTablesAssembleKernelFirstInKernelOrder) {
  const Registry& r = flight_registry();
  ASSERT_GE(r.params().size(), kernel::kParamCount);
  for (std::size_t i = 0; i < kernel::kParamCount; ++i) {
    EXPECT_EQ(r.params()[i].name, kernel::kParamTable[i].name);
    EXPECT_EQ(r.params()[i].layer, ParamLayer::kernel);
  }
  for (const ParamInfo& p : r.params()) {
    EXPECT_NE(p.layer, ParamLayer::sim) << p.name;  // the flight software never names sim.*
  }
  EXPECT_NE(r.find("nav.step_m"), nullptr);
  EXPECT_NE(r.find("img.pool_buffers"), nullptr);
  EXPECT_EQ(r.find("sim.dt_s"), nullptr);
}

TEST(Registry, ALayerTableExtendsTheFlightTables) {
  auto r = Registry::assemble(flight_plus({{ParamLayer::platform, kTestRows}, {ParamLayer::sim, kWorldRows}}));
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->params().size(), flight_registry().params().size() + 3);
  ASSERT_NE(r->find("test.world"), nullptr);
  EXPECT_FALSE(r->find("test.world")->settable_at_run_time());
  EXPECT_TRUE(r->find("test.a")->settable_at_run_time());
}

TEST(Registry, RefusesDuplicatesWrongLayersAndAMisplacedKernelTable) {
  EXPECT_FALSE(Registry::assemble(flight_plus({{ParamLayer::platform, kTestRows},
                                               {ParamLayer::platform, kTestRows}})));
  EXPECT_FALSE(Registry::assemble(flight_plus({{ParamLayer::sim, kTestRows}})));  // rows say platform
  const std::array<ParamTable, 1> no_kernel = {{{ParamLayer::platform, kTestRows}}};
  EXPECT_FALSE(Registry::assemble(no_kernel));
  const std::array<ParamTable, 0> none{};
  EXPECT_FALSE(Registry::assemble(none));
  constexpr std::array kBadDefault = {
      make_param("test.bad", ParamLayer::platform, ParamGroup::drive, ParamType::real, "m",
                 {0.0, 1.0}, 2.0, 2.0, 2.0, "default outside its range"),
  };
  EXPECT_FALSE(Registry::assemble(flight_plus({{ParamLayer::platform, kBadDefault}})));
}

TEST(ParamSet, SetReturnsTypedErrorsAndLeavesTheValue) {
  ParamSet p = ParamSet::for_profile(Profile::spirit);
  const double before = p.get("nav.arc_count");
  const auto kind = [&](std::string_view n, double v) -> std::optional<ParamErrorKind> {
    auto e = p.set(n, v);
    return e ? std::optional(e->kind) : std::nullopt;
  };
  EXPECT_FALSE(p.set("nav.arc_count", 31.0));
  EXPECT_EQ(p.get("nav.arc_count"), 31.0);
  ASSERT_FALSE(p.set("nav.arc_count", before));
  EXPECT_EQ(kind("nav.arc_count", 2.0), ParamErrorKind::out_of_range);
  EXPECT_EQ(kind("nav.arc_count", 25.5), ParamErrorKind::not_integral);
  EXPECT_EQ(kind("sapp.gyro_heading", 0.5), ParamErrorKind::not_a_flag);
  EXPECT_EQ(kind("tilt_limit_deg", std::numeric_limits<double>::quiet_NaN()), ParamErrorKind::not_finite);
  EXPECT_EQ(kind("no.such", 1.0), ParamErrorKind::unknown_name);
  EXPECT_EQ(p.get("nav.arc_count"), before);
  // Table 3 narrows max_image_step_m per rover; the message says for which.
  const auto narrowed = p.set("max_image_step_m", 1.8);
  ASSERT_TRUE(narrowed);
  EXPECT_EQ(narrowed->kind, ParamErrorKind::out_of_range);
  EXPECT_FALSE(ParamSet::for_profile(Profile::opportunity).set("max_image_step_m", 1.8));
}

TEST(ParamSet, RunTimeChangesRefuseWhatIsFixedForTheSol) {
  auto r = Registry::assemble(flight_plus({{ParamLayer::sim, kWorldRows}}));
  ASSERT_TRUE(r) << r.error();
  static const Registry registry = std::move(*r);
  ParamSet p = ParamSet::for_profile(registry, Profile::spirit);
  EXPECT_FALSE(p.set("test.world", 0.25));  // before the sol: fine
  const auto refused = p.set_at_run_time("test.world", 0.75);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->kind, ParamErrorKind::fixed_for_the_sol);
  EXPECT_EQ(p.get("test.world"), 0.25);
  const auto pool = p.set_at_run_time("img.pool_buffers", 4.0);  // read once at start-up
  ASSERT_TRUE(pool);
  EXPECT_EQ(pool->kind, ParamErrorKind::fixed_for_the_sol);
  EXPECT_FALSE(p.set_at_run_time("nav.step_m", 2.0));
  EXPECT_EQ(p.get("nav.step_m"), 2.0);
}

TEST(ParamSet, KernelParamsComeFromTheKernelRows) {
  ParamSet p = ParamSet::for_profile(Profile::spirit);
  ASSERT_FALSE(p.set("tilt_limit_deg", 20.0));
  EXPECT_EQ(p.kernel().tilt_limit_deg, 20.0);
  EXPECT_EQ(p.kernel().min_turn_radius_m, kernel::KernelParams::defaults().min_turn_radius_m);
}

}  // namespace
}  // namespace mer::platform
