// CMD alone (platform/src/objects/cmd.hpp): one command at a time, the next only after the
// previous one's completion; real-time commands on receipt; WAIT; and SET_PARAM, the one way a
// parameter changes during the sol: checked, refused with a typed reason when fixed for the sol or
// out of range, a kernel limit through the kernel first, then ParamChanged to every reader.
#include "objects/cmd.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::entries;

constexpr std::array kWorld = {
    make_param("sim.test_friction", ParamLayer::sim, ParamGroup::sim, kernel::ParamType::real, "-",
               {0.0, 1.0}, 0.5, 0.5, 0.5, "a world parameter"),
};
const Registry& with_world() {
  static const Registry r = [] {
    std::vector<ParamTable> t(flight_param_tables().begin(), flight_param_tables().end());
    t.push_back({ParamLayer::sim, kWorld});
    return *Registry::assemble(t);
  }();
  return r;
}

Uplink uplink(std::uint32_t index, UplinkBody body, bool realtime = false) {
  Uplink u;
  u.index = index;
  u.body = std::move(body);
  u.realtime = realtime;
  return u;
}
SetParam set_param(std::string_view n, double v) {
  SetParam s;
  std::copy(n.begin(), n.end(), s.name.begin());
  s.value = v;
  return s;
}

class CmdTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  Cmd cmd{ParamSet::for_profile(with_world(), Profile::spirit), std::nullopt, log};
  ComponentHarness h{ObjectId::cmd, cmd};
  double t_s = 0.0;
  std::vector<LogEntry> logged;

  void tick() {
    t_s += kCycle_s;
    h.tick(t_s);
    auto more = log.drain();
    logged.insert(logged.end(), more.begin(), more.end());
  }
  void done(kernel::CommandId id, kernel::Outcome outcome = kernel::Outcome::success) {
    h.post(ObjectId::mobm, CommandDone{0, id, false, outcome, std::nullopt, std::nullopt, std::nullopt});
    auto more = log.drain();
    logged.insert(logged.end(), more.begin(), more.end());
  }
  std::vector<MobilityCommand> commands() const { return h.sent<MobilityCommand>(ObjectId::mobm); }
  std::vector<CommandDone> completions() const { return entries<CommandDone>(logged); }
  std::size_t param_changes() const {
    std::size_t n = 0;
    for (const ObjectId to : {ObjectId::drive, ObjectId::sapp, ObjectId::mobm, ObjectId::nav}) {
      n += h.sent<ParamChanged>(to).size();
    }
    return n;
  }
};

TEST_F(CmdTest, DispatchesTheNextCommandOnlyAfterThePreviousCompletes) {
  cmd.load({uplink(0, kernel::ArcCmd{0.0, 1.0}), uplink(1, kernel::ArcCmd{0.0, 2.0})});
  tick();
  ASSERT_EQ(commands().size(), 1U);
  EXPECT_DOUBLE_EQ(std::get<kernel::ArcCmd>(commands()[0].command.body).length_m, 1.0);
  tick();
  tick();
  EXPECT_EQ(commands().size(), 1U);  // still waiting
  EXPECT_FALSE(cmd.done());
  done(commands()[0].command.id);
  ASSERT_EQ(commands().size(), 2U);
  EXPECT_EQ(commands()[1].index, 1U);
  done(commands()[1].command.id);
  EXPECT_TRUE(cmd.done());
}

TEST_F(CmdTest, RunsARealTimeCommandOnReceiptWhateverTheSequenceDoes) {
  cmd.load({uplink(0, kernel::ArcCmd{0.0, 1.0})});
  tick();
  cmd.realtime(uplink(1, kernel::StopDrivingCmd{}, true));
  tick();
  ASSERT_EQ(commands().size(), 2U);
  EXPECT_TRUE(commands()[1].realtime);
  EXPECT_TRUE(std::holds_alternative<kernel::StopDrivingCmd>(commands()[1].command.body));
}

TEST_F(CmdTest, AWaitCompletesAfterItsDuration) {
  cmd.load({uplink(0, Wait{1.0}), uplink(1, kernel::ArcCmd{0.0, 1.0})});
  for (int i = 0; i < 8; ++i) tick();  // 1 s
  EXPECT_TRUE(commands().empty());
  tick();
  ASSERT_EQ(completions().size(), 1U);
  EXPECT_EQ(completions()[0].outcome, kernel::Outcome::success);
  EXPECT_EQ(commands().size(), 1U);
}

TEST_F(CmdTest, AFlightParameterChangeReachesEveryReader) {
  cmd.load({uplink(0, set_param("nav.step_m", 2.0))});
  tick();
  for (const ObjectId to : {ObjectId::drive, ObjectId::sapp, ObjectId::mobm, ObjectId::nav}) {
    const auto c = h.sent<ParamChanged>(to);
    ASSERT_EQ(c.size(), 1U) << name(to);
    EXPECT_EQ(std::string_view(c[0].name.data()), "nav.step_m");
    EXPECT_DOUBLE_EQ(c[0].value, 2.0);
  }
  ASSERT_EQ(completions().size(), 1U);
  EXPECT_EQ(completions()[0].outcome, kernel::Outcome::success);
  EXPECT_TRUE(commands().empty());
}

TEST_F(CmdTest, RefusesAParameterFixedForTheSolWithItsReason) {
  cmd.load({uplink(0, set_param("sim.test_friction", 0.1)), uplink(1, set_param("img.pool_buffers", 4.0)),
            uplink(2, set_param("nav.step_m", 99.0)), uplink(3, set_param("no.such", 1.0))});
  tick();
  const auto c = completions();
  ASSERT_EQ(c.size(), 4U);
  for (const CommandDone& d : c) EXPECT_EQ(d.outcome, kernel::Outcome::vetoed);
  EXPECT_EQ(c[0].param_error, ParamErrorKind::fixed_for_the_sol);
  EXPECT_EQ(c[1].param_error, ParamErrorKind::fixed_for_the_sol);
  EXPECT_EQ(c[2].param_error, ParamErrorKind::out_of_range);
  EXPECT_EQ(c[3].param_error, ParamErrorKind::unknown_name);
  EXPECT_EQ(param_changes(), 0U);
}

TEST_F(CmdTest, AKernelLimitGoesThroughTheKernelBeforeAnyoneElseHearsOfIt) {
  cmd.load({uplink(0, set_param("tilt_limit_deg", 20.0)), uplink(1, set_param("tilt_limit_deg", 25.0)),
            uplink(2, set_param("bogie_limit_deg", 40.0))});
  tick();
  ASSERT_EQ(commands().size(), 1U);
  const auto* set = std::get_if<kernel::SetParamsCmd>(&commands()[0].command.body);
  ASSERT_NE(set, nullptr);
  EXPECT_DOUBLE_EQ(set->params.tilt_limit_deg, 20.0);
  EXPECT_EQ(param_changes(), 0U);  // not before the kernel accepted it
  done(commands()[0].command.id);
  EXPECT_EQ(param_changes(), 4U);
  // The kernel refuses the next one (e.g. BUSY): CMD restores its copy and tells nobody.
  ASSERT_EQ(commands().size(), 2U);
  done(commands()[1].command.id, kernel::Outcome::vetoed);
  EXPECT_EQ(param_changes(), 4U);
  ASSERT_EQ(commands().size(), 3U);
  const auto* third = std::get_if<kernel::SetParamsCmd>(&commands()[2].command.body);
  ASSERT_NE(third, nullptr);
  EXPECT_DOUBLE_EQ(third->params.tilt_limit_deg, 20.0);  // not the refused 25
  EXPECT_DOUBLE_EQ(third->params.bogie_limit_deg, 40.0);
}

TEST_F(CmdTest, MotionCommandsCarryTheTimeOfDayLimitAndHeadingsGoToMobm) {
  Cmd limited{ParamSet::for_profile(Profile::spirit), kernel::SolTimeMs{15U * 3'600'000U}, log};
  ComponentHarness hl(ObjectId::cmd, limited);
  limited.load({uplink(0, TurnToHeading{1.0})});
  hl.tick(0.125);
  const auto m = hl.sent<MobilityCommand>(ObjectId::mobm);
  ASSERT_EQ(m.size(), 1U);
  EXPECT_TRUE(m[0].command.tod_limited);
  EXPECT_EQ(m[0].command.tod_limit_ms, 15U * 3'600'000U);
  EXPECT_EQ(m[0].absolute_heading_rad, 1.0);
}

}  // namespace
}  // namespace mer::platform
