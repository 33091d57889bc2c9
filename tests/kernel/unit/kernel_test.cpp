// The kernel's transition rules, one behaviour at a time: a test per Table 1 fault type
// (provoke it; check type, class, motor stop, completion, latch), then admission, vetoes,
// STOP preemption, BUSY, the latch, stepped and goal commands.
// [KRN-ADM-001, KRN-ADM-002, KRN-ADM-003, KRN-ADM-004, KRN-ADM-005, KRN-ADM-006, KRN-ADM-007,
//  KRN-LIM-001, KRN-LIM-002, KRN-LIM-003, KRN-LIM-004, KRN-LIM-005, KRN-LIM-006, KRN-LIM-007,
//  KRN-LIM-008, KRN-REA-001, KRN-REA-002, KRN-FLT-001, KRN-FLT-003, KRN-FLT-004, KRN-FLT-005,
//  KRN-STP-001, KRN-CMP-001, KRN-CMP-002, KRN-GAT-001, KRN-GAT-003, KRN-GAT-007, KRN-PAR-002,
//  KRN-RES-002]
#include <gtest/gtest.h>

#include <functional>
#include <ostream>
#include <limits>
#include <string>

#include "kernel_harness.hpp"

namespace mer::kernel {
namespace {

using testing::completion_of;
using testing::deg;
using testing::KernelDriver;
using testing::nominal_sample;
using testing::pitched;
using testing::rolled;
using testing::uniform_map;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Checks that `a` ends command `id` with fault `f`: the FaultRaised of the right class, the
// motors stopped in this very step, exactly one completion with the class's outcome, and the
// right next mode (Latched for Motion errors, Idle for Goal errors).
void expect_ended_with(const KernelDriver& k, const ActionList& a, CommandId id, FaultType f) {
  const FaultRaised* raised = a.find<FaultRaised>();
  ASSERT_NE(raised, nullptr) << "no fault raised, expected " << name(f);
  EXPECT_EQ(raised->type, f) << name(raised->type) << " raised, expected " << name(f);
  EXPECT_EQ(raised->cls, class_of(f));
  EXPECT_EQ(a.count<FaultRaised>(), 1U);
  EXPECT_EQ(a.count<StopAllMotors>(), 1U) << "motors not stopped in the detecting step";
  EXPECT_EQ(a.count<AdmitMotion>(), 0U);
  const auto done = completion_of(a, id);
  ASSERT_TRUE(done.has_value()) << "no completion for command " << id;
  EXPECT_EQ(done->outcome, outcome_of(f));
  EXPECT_EQ(done->fault, f);
  if (class_of(f) == FaultClass::motion) {
    EXPECT_EQ(k.mode(), ModeId::latched);
  } else {
    EXPECT_EQ(k.mode(), ModeId::idle);
  }
}

// After a Motion error nothing moves until CLEAR_MOTION_ERROR; then it does again.
void expect_latched_until_cleared(KernelDriver& k) {
  auto a = k.command(900, ArcCmd{0.0, 0.5});
  EXPECT_EQ(a.count<AdmitMotion>(), 0U);
  EXPECT_EQ(completion_of(a, 900)->veto, VetoReason::motion_latched);
  a = k.command(901, TurnInPlaceCmd{deg(10.0)});
  EXPECT_EQ(completion_of(a, 901)->veto, VetoReason::motion_latched);
  a = k.command(902, SteerCmd{});
  EXPECT_EQ(completion_of(a, 902)->veto, VetoReason::motion_latched);
  a = k.propose(Primitive::arc(0.0, 0.5));
  EXPECT_EQ(a.count<AdmitMotion>(), 0U);
  k.sample(nominal_sample());
  k.tick();
  EXPECT_EQ(k.mode(), ModeId::latched);
  a = k.command(903, ClearMotionErrorCmd{});
  EXPECT_EQ(completion_of(a, 903)->outcome, Outcome::success);
  EXPECT_EQ(k.mode(), ModeId::idle);
  a = k.command(904, ArcCmd{0.0, 0.5});
  EXPECT_EQ(a.count<AdmitMotion>(), 1U);
}

// Starts a 1 m directed arc; returns with the kernel Moving.
KernelDriver moving_arc(CommandId id = 1) {
  KernelDriver k = KernelDriver::ready();
  const auto a = k.command(id, ArcCmd{0.0, 1.0});
  EXPECT_EQ(a.count<AdmitMotion>(), 1U);
  EXPECT_EQ(k.mode(), ModeId::moving);
  return k;
}

// Starts a GO_TO_WAYPOINT in `mode`; returns with the kernel Stationary, awaiting a proposal.
KernelDriver awaiting_goto(DrivingMode mode = DrivingMode::autonav, CommandId id = 1,
                           std::uint32_t timeout_ms = 0) {
  KernelDriver k = KernelDriver::ready();
  const auto a = k.command(id, GoToWaypointCmd{10.0, 0.0, 0.5, mode}, timeout_ms);
  EXPECT_EQ(a.count<AdmitMotion>(), 0U);
  EXPECT_FALSE(completion_of(a, id).has_value());
  EXPECT_EQ(k.mode(), ModeId::stationary);
  return k;
}

struct FaultCase {
  FaultType type;
  std::function<ActionList(KernelDriver&)> provoke;  // from the state `setup` leaves
  std::function<KernelDriver()> setup;
  std::function<void(KernelDriver&)> restore = nullptr;  // undo a lasting condition
};

void PrintTo(const FaultCase& c, std::ostream* os) { *os << name(c.type); }

class EveryFaultType : public ::testing::TestWithParam<FaultCase> {};

TEST_P(EveryFaultType, IsTypedStopsAndCompletesOnce) {
  const FaultCase& fc = GetParam();
  KernelDriver k = fc.setup();
  const ActionList a = fc.provoke(k);
  expect_ended_with(k, a, 1, fc.type);
  // Nothing further completes command 1.
  const auto later = k.tick();
  EXPECT_FALSE(completion_of(later, 1).has_value());
  if (fc.restore) fc.restore(k);
  if (class_of(fc.type) == FaultClass::motion) {
    expect_latched_until_cleared(k);
  } else {
    EXPECT_EQ(k.command(905, ArcCmd{0.0, 0.5}).count<AdmitMotion>(), 1U) << "Goal errors do not latch";
  }
}

SensorSample with(std::function<void(SensorSample&)> edit) {
  SensorSample x = nominal_sample();
  edit(x);
  return x;
}

const FaultCase kFaultCases[] = {
    {FaultType::ARB, [](KernelDriver& k) { return k.resource(Resource::arb_granted, false); },
     [] { return awaiting_goto(); },
     [](KernelDriver& k) { k.resource(Resource::arb_granted, true); }},
    {FaultType::ACM, [](KernelDriver& k) { return k.resource(Resource::acm_ok_to_drive, false); },
     [] { return moving_arc(); },
     [](KernelDriver& k) { k.resource(Resource::acm_ok_to_drive, true); }},
    {FaultType::POT, [](KernelDriver& k) { return k.report(Report::pot_bad); },
     [] {
       KernelDriver k = KernelDriver::ready();
       k.command(1, CalSteeringCmd{});
       return k;
     }},
    {FaultType::TOD,
     [](KernelDriver& k) {
       k.advance(10'000);
       return k.tick();
     },
     [] {
       KernelDriver k = KernelDriver::ready();
       GroundCommand c = testing::ground(1, ArcCmd{0.0, 1.0});
       c.tod_limited = true;
       c.tod_limit_ms = k.now().tod_ms + 10'000U;
       k.command(c);
       return k;
     }},
    {FaultType::STOPPED, [](KernelDriver& k) { return k.command(2, StopDrivingCmd{}); },
     [] { return moving_arc(); }},
    {FaultType::WAYPT_TIMEOUT,
     [](KernelDriver& k) {
       k.advance(60'000);
       return k.tick();
     },
     [] { return awaiting_goto(DrivingMode::autonav, 1, 60'000); }},
    {FaultType::NO_PATH, [](KernelDriver& k) { return k.report(Report::nav_no_path); },
     [] { return awaiting_goto(); }},
    {FaultType::NO_PROGRESS, [](KernelDriver& k) { return k.report(Report::no_progress); },
     [] { return awaiting_goto(DrivingMode::blind_goto); }},
    {FaultType::BUSY, nullptr, nullptr},  // the second command fails, see BusyRejectsTheSecond
    {FaultType::VISODOM,
     [](KernelDriver& k) {
       ActionList a;
       for (int i = 0; i < 6; ++i) a = k.report(Report::visodom_failed);  // default max 5
       return a;
     },
     [] { return awaiting_goto(DrivingMode::visodom_goto); }},
    {FaultType::IMG, [](KernelDriver& k) { return k.report(Report::img_error); },
     [] { return awaiting_goto(); }},
    {FaultType::SAPP, [](KernelDriver& k) { return k.report(Report::sapp_error); },
     [] { return moving_arc(); }},
    {FaultType::MOT,
     [](KernelDriver& k) { return k.sample(with([](SensorSample& x) { x.current_a[3] = 3.5; })); },
     [] { return moving_arc(); }},
    {FaultType::IDD, [](KernelDriver& k) { return k.resource(Resource::idd_stowed, false); },
     [] { return moving_arc(); },
     [](KernelDriver& k) { k.resource(Resource::idd_stowed, true); }},
    {FaultType::DRIVE_TIMEOUT,
     [](KernelDriver& k) {
       // 1 m at 3.75 cm/s + 30 s steering = 56.7 s, × 2 + 30 s = 143.3 s.
       k.advance(143'334);
       return k.tick();
     },
     [] { return moving_arc(); }},
    {FaultType::CSW,
     [](KernelDriver& k) { return k.sample(with([](SensorSample& x) { x.contact_switch = true; })); },
     [] { return moving_arc(); }},
    {FaultType::TILT,
     [](KernelDriver& k) { return k.sample(with([](SensorSample& x) { x.q_SB = rolled(deg(31.0)); })); },
     [] { return moving_arc(); }},
    {FaultType::SUSPENSION,
     [](KernelDriver& k) { return k.sample(with([](SensorSample& x) { x.rocker_rad = deg(26.0); })); },
     [] { return moving_arc(); }},
    {FaultType::BAD_TABLES, [](KernelDriver& k) { return k.report(Report::tables_bad); },
     [] { return moving_arc(); },
     [](KernelDriver& k) { k.report(Report::tables_ok); }},
    {FaultType::NORTH,
     [](KernelDriver& k) {
       return k.sample(with([](SensorSample& x) { x.q_SB = pitched(deg(-3.0)); }));
     },
     [] {
       KernelParams p = KernelParams::defaults();
       p.north_check_enabled = 1.0;
       p.north_tilt_min_deg = 2.0;
       KernelDriver k = KernelDriver::ready(p);
       k.sample(with([](SensorSample& x) { x.q_SB = pitched(deg(5.0)); }));
       k.command(1, ArcCmd{0.0, 1.0});
       return k;
     }},
};

std::vector<FaultCase> fault_cases() {
  std::vector<FaultCase> v;
  for (const FaultCase& c : kFaultCases) {
    if (c.provoke) v.push_back(c);
  }
  return v;
}

INSTANTIATE_TEST_SUITE_P(Table1, EveryFaultType, ::testing::ValuesIn(fault_cases()),
                         [](const ::testing::TestParamInfo<FaultCase>& tp) {
                           return std::string{name(tp.param.type)};
                         });

TEST(Table1Coverage, EveryTypeHasAProvokingTest) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < kFaultTypeCount; ++i) {
    bool found = false;
    for (const FaultCase& c : kFaultCases) found = found || c.type == static_cast<FaultType>(i);
    EXPECT_TRUE(found) << name(static_cast<FaultType>(i));
    n += found ? 1U : 0U;
  }
  EXPECT_EQ(n, kFaultTypeCount);
}

TEST(Busy, RejectsTheSecondCommandAndKeepsTheFirst) {
  KernelDriver k = moving_arc(1);
  const auto a = k.command(2, ArcCmd{0.0, 1.0});
  const FaultRaised* f = a.find<FaultRaised>();
  ASSERT_NE(f, nullptr);
  EXPECT_EQ(f->type, FaultType::BUSY);
  EXPECT_EQ(f->cls, FaultClass::goal);
  EXPECT_EQ(completion_of(a, 2)->outcome, Outcome::goal_error);
  EXPECT_EQ(completion_of(a, 2)->fault, FaultType::BUSY);
  EXPECT_FALSE(completion_of(a, 1).has_value());
  EXPECT_EQ(a.count<StopAllMotors>(), 0U) << "BUSY does not disturb the running command";
  EXPECT_EQ(k.mode(), ModeId::moving);
  // The first still completes normally.
  EXPECT_EQ(completion_of(k.report(Report::primitive_done), 1)->outcome, Outcome::success);
  // BUSY also while stationary, for every mobility command and for CLEAR and SET_PARAMS.
  KernelDriver g = awaiting_goto();
  EXPECT_EQ(completion_of(g.command(3, TurnInPlaceCmd{0.1}), 3)->fault, FaultType::BUSY);
  EXPECT_EQ(completion_of(g.command(4, ClearMotionErrorCmd{}), 4)->fault, FaultType::BUSY);
  EXPECT_EQ(completion_of(g.command(5, SetParamsCmd{KernelParams::defaults()}), 5)->fault,
            FaultType::BUSY);
  EXPECT_EQ(g.mode(), ModeId::stationary);
}

TEST(Directed, ArcIsAdmittedWithItsGrantAndCompletes) {
  KernelDriver k = KernelDriver::ready();
  const auto a = k.command(7, ArcCmd{0.5, -1.0});
  const AdmitMotion* admit = a.find<AdmitMotion>();
  ASSERT_NE(admit, nullptr);
  EXPECT_EQ(admit->grant.command(), 7U);
  EXPECT_EQ(admit->grant.primitive().kind, PrimitiveKind::arc);
  EXPECT_DOUBLE_EQ(admit->grant.primitive().curvature_per_m, 0.5);
  EXPECT_DOUBLE_EQ(admit->grant.primitive().length_m, -1.0);
  EXPECT_EQ(admit->grant.step_timeout_ms(), step_timeout_ms(admit->grant.primitive(),
                                                            k.state().limits));
  EXPECT_FALSE(completion_of(a, 7).has_value());
  k.sample(nominal_sample());
  const auto d = k.report(Report::primitive_done);
  EXPECT_EQ(completion_of(d, 7)->outcome, Outcome::success);
  EXPECT_EQ(k.mode(), ModeId::idle);
}

TEST(Directed, EnvelopeBounds) {
  KernelDriver k = KernelDriver::ready();
  EXPECT_EQ(completion_of(k.command(1, ArcCmd{1.01, 1.0}), 1)->veto, VetoReason::envelope);
  EXPECT_EQ(completion_of(k.command(2, ArcCmd{0.0, 20.5}), 2)->veto, VetoReason::envelope);
  EXPECT_EQ(completion_of(k.command(3, TurnInPlaceCmd{deg(361.0)}), 3)->veto,
            VetoReason::envelope);
  EXPECT_EQ(completion_of(k.command(4, SteerCmd{{0.0, deg(91.0), 0.0, 0.0}}), 4)->veto,
            VetoReason::envelope);
  // ARC in a path-selection mode and GO_TO_WAYPOINT in a directed mode are malformed.
  EXPECT_EQ(completion_of(k.command(5, ArcCmd{0.0, 1.0, DrivingMode::autonav}), 5)->veto,
            VetoReason::envelope);
  EXPECT_EQ(completion_of(k.command(6, GoToWaypointCmd{1, 1, 1, DrivingMode::guarded}), 6)->veto,
            VetoReason::envelope);
  // The 1 m minimum turn radius itself is admitted.
  EXPECT_EQ(k.command(8, ArcCmd{-1.0, 1.0}).count<AdmitMotion>(), 1U);
}

TEST(Directed, NonFiniteNeverAdmits) {
  for (const double bad : {kNaN, kInf, -kInf}) {
    KernelDriver k = KernelDriver::ready();
    EXPECT_EQ(completion_of(k.command(1, ArcCmd{bad, 1.0}), 1)->veto, VetoReason::nonfinite);
    EXPECT_EQ(completion_of(k.command(2, ArcCmd{0.0, bad}), 2)->veto, VetoReason::nonfinite);
    EXPECT_EQ(completion_of(k.command(3, TurnInPlaceCmd{bad}), 3)->veto, VetoReason::nonfinite);
    EXPECT_EQ(completion_of(k.command(4, SteerCmd{{bad, 0, 0, 0}}), 4)->veto,
              VetoReason::nonfinite);
    EXPECT_EQ(completion_of(k.command(5, GoToWaypointCmd{bad, 0, 1, DrivingMode::autonav}), 5)
                  ->veto,
              VetoReason::nonfinite);
    EXPECT_EQ(k.mode(), ModeId::idle);
  }
}

TEST(Directed, KeepoutVetoesTheArcAcrossIt) {
  KernelDriver k = KernelDriver::ready();
  EXPECT_EQ(completion_of(k.command(1, KeepoutAddCmd{Keepout{5.0, 0.0, 0.5}}), 1)->outcome,
            Outcome::success);
  const auto a = k.command(2, ArcCmd{0.0, 4.0});
  EXPECT_EQ(a.count<AdmitMotion>(), 0U);
  EXPECT_EQ(completion_of(a, 2)->veto, VetoReason::keepout);
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::keepout);
  // Backing away from it is fine.
  EXPECT_EQ(k.command(3, ArcCmd{0.0, -4.0}).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  EXPECT_EQ(completion_of(k.command(4, KeepoutClearCmd{}), 4)->outcome, Outcome::success);
  EXPECT_EQ(k.command(5, ArcCmd{0.0, 4.0}).count<AdmitMotion>(), 1U);
}

TEST(Directed, KeepoutTableIsBounded) {
  KernelDriver k = KernelDriver::ready();
  for (CommandId i = 0; i < kMaxKeepouts; ++i) {
    EXPECT_EQ(completion_of(k.command(i, KeepoutAddCmd{Keepout{100.0, 0.0, 1.0}}), i)->outcome,
              Outcome::success);
  }
  EXPECT_EQ(completion_of(k.command(99, KeepoutAddCmd{Keepout{100.0, 0.0, 1.0}}), 99)->veto,
            VetoReason::capacity);
  EXPECT_EQ(completion_of(k.command(98, KeepoutAddCmd{Keepout{0.0, kNaN, 1.0}}), 98)->veto,
            VetoReason::nonfinite);
}

TEST(CommandLimits, SoftwareDisableAndPreconditionsAtStart) {
  KernelDriver k = KernelDriver::ready();
  k.resource(Resource::sw_enabled, false);
  EXPECT_EQ(completion_of(k.command(1, ArcCmd{0.0, 1.0}), 1)->veto, VetoReason::sw_disabled);
  k.resource(Resource::sw_enabled, true);
  k.resource(Resource::arb_granted, false);
  auto a = k.command(2, ArcCmd{0.0, 1.0});
  EXPECT_EQ(completion_of(a, 2)->fault, FaultType::ARB);
  EXPECT_EQ(k.mode(), ModeId::idle);
  k.resource(Resource::arb_granted, true);
  k.resource(Resource::idd_stowed, false);
  a = k.command(3, ArcCmd{0.0, 1.0});
  EXPECT_EQ(completion_of(a, 3)->fault, FaultType::IDD);
  EXPECT_EQ(k.mode(), ModeId::latched);  // IDD is a Motion error wherever it is found
}

TEST(CommandLimits, InitialStateGrantsNothing) {
  KernelDriver k(*initial_state(KernelParams::defaults()));
  EXPECT_EQ(completion_of(k.command(1, ArcCmd{0.0, 1.0}), 1)->veto, VetoReason::sw_disabled);
  k.resource(Resource::sw_enabled, true);
  EXPECT_EQ(completion_of(k.command(2, ArcCmd{0.0, 1.0}), 2)->veto, VetoReason::pose_unknown);
  EXPECT_EQ(completion_of(k.command(3, SteerCmd{}), 3)->outcome, Outcome::motion_error)
      << "IDD unknown at boot counts as unstowed";
}

TEST(CommandLimits, TimeOfDayLimitAcrossMidnight) {
  KernelDriver k = KernelDriver::ready();
  k.set_clock(Stamp{5000, kSolLengthMs - 60'000U});  // one minute before local midnight
  GroundCommand c = testing::ground(1, GoToWaypointCmd{10, 0, 1, DrivingMode::blind_goto});
  c.tod_limited = true;
  c.tod_limit_ms = 60'000;  // 00:01:00 the next sol
  k.command(c);
  EXPECT_EQ(k.mode(), ModeId::stationary);
  k.advance(119'000);  // 00:00:59
  EXPECT_FALSE(completion_of(k.tick(), 1).has_value());
  k.advance(1'000);  // 00:01:00
  const auto a = k.tick();
  EXPECT_EQ(completion_of(a, 1)->fault, FaultType::TOD);
}

TEST(Stop, PreemptsAStationaryGoalAndIsHarmlessWhenIdle) {
  KernelDriver k = awaiting_goto();
  auto a = k.command(2, StopDrivingCmd{});
  expect_ended_with(k, a, 1, FaultType::STOPPED);
  EXPECT_EQ(completion_of(a, 2)->outcome, Outcome::success);
  a = k.command(3, StopDrivingCmd{});
  EXPECT_EQ(a.count<StopAllMotors>(), 1U);
  EXPECT_EQ(completion_of(a, 3)->outcome, Outcome::success);
  EXPECT_EQ(a.count<FaultRaised>(), 0U);
}

TEST(Reactive, SimultaneousBreachesReportTheHighestPriority) {
  KernelDriver k = moving_arc();
  SensorSample x = nominal_sample();
  x.q_SB = rolled(deg(40.0));
  x.rocker_rad = deg(40.0);
  x.current_a[0] = 9.0;
  const auto a = k.sample(x);
  EXPECT_EQ(a.find<FaultRaised>()->type, FaultType::MOT);
  EXPECT_EQ(a.count<FaultRaised>(), 1U);
}

TEST(Reactive, UnknownAttitudeIsTilt) {
  KernelDriver k = moving_arc();
  SensorSample x = nominal_sample();
  x.attitude_valid = false;
  expect_ended_with(k, k.sample(x), 1, FaultType::TILT);
  KernelDriver k2 = moving_arc();
  x = nominal_sample();
  x.q_SB = Quaternion{kNaN, 0.0, 0.0, 0.0};
  expect_ended_with(k2, k2.sample(x), 1, FaultType::TILT);
  KernelDriver k3 = moving_arc();
  x = nominal_sample();
  x.bogie_left_rad = kNaN;
  expect_ended_with(k3, k3.sample(x), 1, FaultType::SUSPENSION);
}

TEST(Reactive, ChecksRunOnlyWhileACommandIs) {
  KernelDriver k = KernelDriver::ready();
  SensorSample x = nominal_sample();
  x.q_SB = rolled(deg(40.0));
  const auto a = k.sample(x);
  EXPECT_EQ(a.size(), 0U);
  EXPECT_EQ(k.mode(), ModeId::idle);
}

TEST(Goal, ProposalsAreGatedAndStepsContinue) {
  KernelDriver k = awaiting_goto(DrivingMode::autonav);
  // Outside the envelope for an imaging mode: longer than max_image_step_m (1 m).
  auto a = k.propose(Primitive::arc(0.0, 1.5));
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::envelope);
  EXPECT_EQ(k.mode(), ModeId::stationary);
  // Obstacle on the path.
  GoodnessMap m = uniform_map(255);
  m.set(30, 33, 0);
  a = k.propose(Primitive::arc(0.0, 1.0), m);
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::goodness);
  // Unknown cell on the path.
  m = uniform_map(255);
  m.forget(30, 32);
  a = k.propose(Primitive::arc(0.0, 1.0), m);
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::unknown_terrain);
  a = k.propose(Primitive::arc(kNaN, 1.0));
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::nonfinite);
  a = k.propose(Primitive::steer({}));
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::mismatch);
  EXPECT_EQ(k.mode(), ModeId::stationary);
  // A good step is admitted; a proposal while moving is refused.
  a = k.propose(Primitive::arc(0.0, 1.0));
  EXPECT_EQ(a.count<AdmitMotion>(), 1U);
  EXPECT_EQ(k.propose(Primitive::arc(0.0, 1.0)).find<Veto>()->reason, VetoReason::not_awaiting);
  a = k.report(Report::primitive_done);
  EXPECT_EQ(k.mode(), ModeId::stationary);
  EXPECT_FALSE(completion_of(a, 1).has_value());
  a = k.propose(Primitive::turn(deg(30.0)));
  EXPECT_EQ(a.count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  a = k.report(Report::goal_reached);
  EXPECT_EQ(completion_of(a, 1)->outcome, Outcome::success);
  EXPECT_EQ(k.mode(), ModeId::idle);
}

TEST(Goal, BlindModesIgnoreTheMapButKeepTheBlindStepBound) {
  KernelDriver k = awaiting_goto(DrivingMode::blind_goto);
  const GoodnessMap obstacles = uniform_map(0);
  EXPECT_EQ(k.propose(Primitive::arc(0.0, 5.0), obstacles).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  EXPECT_EQ(k.propose(Primitive::arc(0.0, 25.0)).find<Veto>()->reason, VetoReason::envelope);
}

TEST(Goal, TurnToARockTurnsOnlyInsideItsWedge) {
  KernelDriver k = KernelDriver::ready();
  k.command(1, TurnToRockCmd{deg(-30.0), deg(45.0)});
  ASSERT_EQ(k.mode(), ModeId::stationary);
  EXPECT_EQ(k.propose(Primitive::arc(0.0, 0.5)).find<Veto>()->reason, VetoReason::mismatch);
  EXPECT_EQ(k.propose(Primitive::turn(deg(-31.0))).find<Veto>()->reason, VetoReason::mismatch);
  EXPECT_EQ(k.propose(Primitive::turn(deg(30.0))).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  // 30° turned already: another 20° would leave the wedge, 15° does not.
  EXPECT_EQ(k.propose(Primitive::turn(deg(20.0))).find<Veto>()->reason, VetoReason::mismatch);
  EXPECT_EQ(k.propose(Primitive::turn(deg(15.0))).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  EXPECT_EQ(completion_of(k.report(Report::goal_reached), 1)->outcome, Outcome::success);
}

TEST(Goal, ProposalsOutsideAStationaryCommandAreRefused) {
  KernelDriver k = KernelDriver::ready();
  const auto a = k.propose(Primitive::arc(0.0, 1.0));
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::not_awaiting);
  EXPECT_EQ(a.count<AdmitMotion>(), 0U);
}

TEST(Stepped, VisodomArcIsDrivenInBoundedStepsOfItsOwnCurvature) {
  KernelDriver k = KernelDriver::ready();
  k.command(1, ArcCmd{0.25, 2.5, DrivingMode::visodom});
  EXPECT_EQ(k.mode(), ModeId::stationary);
  EXPECT_EQ(k.propose(Primitive::arc(0.3, 1.0)).find<Veto>()->reason, VetoReason::mismatch);
  EXPECT_EQ(k.propose(Primitive::arc(0.25, -1.0)).find<Veto>()->reason, VetoReason::mismatch);
  EXPECT_EQ(k.propose(Primitive::arc(0.25, 1.2)).find<Veto>()->reason, VetoReason::envelope);
  for (int step = 0; step < 2; ++step) {
    EXPECT_EQ(k.propose(Primitive::arc(0.25, 1.0)).count<AdmitMotion>(), 1U);
    EXPECT_FALSE(completion_of(k.report(Report::primitive_done), 1).has_value());
  }
  EXPECT_EQ(k.propose(Primitive::arc(0.25, 0.6)).find<Veto>()->reason, VetoReason::mismatch);
  EXPECT_EQ(k.propose(Primitive::arc(0.25, 0.5)).count<AdmitMotion>(), 1U);
  EXPECT_EQ(completion_of(k.report(Report::primitive_done), 1)->outcome, Outcome::success);
}

TEST(Stepped, GuardedArcIsVetoedByTheRoverWithNoPath) {
  KernelDriver k = KernelDriver::ready();
  k.command(1, ArcCmd{0.0, 3.0, DrivingMode::guarded});
  GoodnessMap m = uniform_map(255);
  m.set(30, 33, 0);
  const auto a = k.propose(Primitive::arc(0.0, 1.0), m);
  EXPECT_EQ(a.find<Veto>()->reason, VetoReason::goodness);
  expect_ended_with(k, a, 1, FaultType::NO_PATH);
}

TEST(Params, SetParamsValidatesAndApplies) {
  KernelDriver k = KernelDriver::ready();
  KernelParams p = KernelParams::defaults();
  p.max_blind_step_m = 30.0;
  EXPECT_EQ(completion_of(k.command(1, SetParamsCmd{p}), 1)->outcome, Outcome::success);
  EXPECT_EQ(k.command(2, ArcCmd{0.0, 25.0}).count<AdmitMotion>(), 1U);
  k.report(Report::primitive_done);
  p.max_blind_step_m = 1000.0;  // outside its range
  EXPECT_EQ(completion_of(k.command(3, SetParamsCmd{p}), 3)->veto, VetoReason::envelope);
  EXPECT_EQ(k.command(4, ArcCmd{0.0, 25.0}).count<AdmitMotion>(), 1U) << "old limits kept";
}

TEST(Time, StepTimeoutIsExactAtItsBoundaryAndWrapSafe) {
  KernelDriver k = KernelDriver::ready();
  k.set_clock(Stamp{0xFFFFFFF0U, 1000});
  const auto a = k.command(1, ArcCmd{0.0, 1.0});
  const std::uint32_t t = a.find<AdmitMotion>()->grant.step_timeout_ms();
  k.advance(t - 1U);
  EXPECT_EQ(k.tick().count<FaultRaised>(), 0U);
  k.advance(1U);
  expect_ended_with(k, k.tick(), 1, FaultType::DRIVE_TIMEOUT);
}

TEST(Actions, ModeChangesAreReported) {
  KernelDriver k = KernelDriver::ready();
  const auto a = k.command(1, ArcCmd{0.0, 1.0});
  const ModeChanged* m = a.find<ModeChanged>();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->from, ModeId::idle);
  EXPECT_EQ(m->to, ModeId::moving);
}

TEST(Purity, SameStateAndEventGiveTheSameResult) {
  KernelDriver k = moving_arc();
  SensorSample x = nominal_sample();
  x.q_SB = rolled(deg(35.0));
  const Event e{k.now(), x};
  const StepResult r1 = step(k.state(), e);
  const StepResult r2 = step(k.state(), e);
  EXPECT_EQ(r1.actions.size(), r2.actions.size());
  EXPECT_EQ(mode_id(r1.state.mode), mode_id(r2.state.mode));
  EXPECT_EQ(mode_id(k.state().mode), ModeId::moving) << "step does not touch its input";
}

}  // namespace
}  // namespace mer::kernel
