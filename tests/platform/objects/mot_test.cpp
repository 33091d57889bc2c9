// MOT alone (platform/src/objects/mot.hpp): motor groups start together and finish together,
// a motor fault stops the group, and — the motion grant ends here — a start is executed only from
// DRIVE under the kernel's live grant. Everything else is refused and every motor holds: unpowered,
// its goal where its encoder reads (the gear trains are not back-drivable; the simulator locks an
// unpowered joint, and a powered hold made the parked wheels fight through the ground, issue 11).
#include "objects/mot.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::entries;

class MotTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  Mot mot{log};
  ComponentHarness h{ObjectId::mot, mot};
  HardwareFrame frame;

  MotTest() {
    for (std::size_t i = 0; i < kernel::kMotorCount; ++i) frame.motors[i].position_rad = 0.1 * static_cast<double>(i);
    readings(0.125);
  }
  void readings(double t_s) {
    frame.t_s = t_s;
    h.set_time(t_s);
    h.post(ObjectId::hw, HwReadings{frame});
  }
  void grant(std::uint32_t serial, kernel::PrimitiveKind kind = kernel::PrimitiveKind::arc) {
    h.post(ObjectId::krn, GrantIssued{serial, kind});
  }
  static MotorGroupCommand wheels(std::uint32_t serial) {
    MotorGroupCommand g;
    g.mask = kWheelMotorMask;
    for (std::size_t w = 0; w < kernel::kDriveMotorCount; ++w) g.goal_rad[w] = 10.0;
    g.duration_s = 100.0;
    g.grant = serial;
    return g;
  }
  static MotorGroupCommand steering(std::uint32_t serial) {
    MotorGroupCommand g;
    g.mask = kSteerMotorMask;
    for (std::size_t s = 6; s < kernel::kMotorCount; ++s) g.goal_rad[s] = 0.3;
    g.duration_s = 10.0;
    g.grant = serial;
    return g;
  }
  // Nothing moves: every motor is unpowered (no current) and held where its encoder reads.
  void expect_all_held() const {
    const ActuatorFrame a = mot.actuators();
    for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
      EXPECT_FALSE(a.motors[i].enabled) << "motor " << i;
      EXPECT_DOUBLE_EQ(a.motors[i].goal_rad, frame.motors[i].position_rad) << "motor " << i;
    }
  }
  std::vector<MotRefusalLog> refusals() { return entries<MotRefusalLog>(log.drain()); }
};

TEST_F(MotTest, HoldsEveryMotorWhereItIsBeforeAnyCommand) {
  expect_all_held();
  // And reports the status to DRIVE, SAPP and ACM at every reading.
  for (const ObjectId to : {ObjectId::drive, ObjectId::sapp, ObjectId::acm}) {
    ASSERT_EQ(h.sent<MotorStatus>(to).size(), 1U);
    EXPECT_DOUBLE_EQ(h.sent<MotorStatus>(to)[0].position_rad[3], 0.3);
  }
}

TEST_F(MotTest, StartsAGroupFromDriveUnderTheLiveGrantAndScalesRatesToFinishTogether) {
  grant(7);
  h.post(ObjectId::drive, wheels(7));
  const ActuatorFrame a = mot.actuators();
  for (std::size_t w = 0; w < kernel::kDriveMotorCount; ++w) {
    EXPECT_TRUE(a.motors[w].enabled);
    EXPECT_DOUBLE_EQ(a.motors[w].goal_rad, 10.0);
    // |goal − position| / duration: each finishes in the same 100 s.
    EXPECT_NEAR(a.motors[w].max_rate_rad_per_s, (10.0 - 0.1 * static_cast<double>(w)) / 100.0, 1e-12);
  }
  for (std::size_t s = 6; s < kernel::kMotorCount; ++s) EXPECT_DOUBLE_EQ(a.motors[s].goal_rad, frame.motors[s].position_rad);
  EXPECT_TRUE(refusals().empty());
}

TEST_F(MotTest, RefusesAStartFromAnyObjectButDriveEvenWithTheLiveGrant) {
  grant(7);
  for (const ObjectId rogue : {ObjectId::mobm, ObjectId::nav, ObjectId::cmd, ObjectId::krn}) {
    h.post(rogue, wheels(7));
    expect_all_held();
    const auto r = refusals();
    ASSERT_EQ(r.size(), 1U) << name(rogue);
    EXPECT_EQ(r[0].reason, MotRefusal::not_drive);
    EXPECT_EQ(r[0].from, rogue);
  }
}

TEST_F(MotTest, RefusesAStartWithAStaleOrMissingGrant) {
  h.post(ObjectId::drive, wheels(1));  // no grant live at all
  expect_all_held();
  auto r = refusals();
  ASSERT_EQ(r.size(), 1U);
  EXPECT_EQ(r[0].reason, MotRefusal::no_live_grant);

  grant(2);
  h.post(ObjectId::drive, wheels(1));  // grant 1 is not the live one
  expect_all_held();
  r = refusals();
  ASSERT_EQ(r.size(), 1U);
  EXPECT_EQ(r[0].reason, MotRefusal::stale_grant);
  EXPECT_EQ(r[0].grant, 1U);

  h.post(ObjectId::krn, GrantRevoked{2});
  h.post(ObjectId::drive, wheels(2));  // revoked: no longer live
  expect_all_held();
  EXPECT_EQ(refusals().at(0).reason, MotRefusal::no_live_grant);
}

TEST_F(MotTest, OnlyTheKernelObjectIssuesOrRevokesGrants) {
  h.post(ObjectId::mobm, GrantIssued{5, kernel::PrimitiveKind::arc});
  h.post(ObjectId::drive, wheels(5));
  expect_all_held();
  EXPECT_EQ(refusals().at(0).reason, MotRefusal::no_live_grant);
  grant(6);
  h.post(ObjectId::drive, wheels(6));
  h.post(ObjectId::nav, GrantRevoked{6});  // ignored
  EXPECT_DOUBLE_EQ(mot.actuators().motors[0].goal_rad, 10.0);
}

TEST_F(MotTest, ASteerGrantMovesSteeringButNoWheel) {
  grant(3, kernel::PrimitiveKind::steer);
  h.post(ObjectId::drive, wheels(3));
  expect_all_held();
  EXPECT_EQ(refusals().at(0).reason, MotRefusal::wheels_not_granted);
  h.post(ObjectId::drive, steering(3));
  EXPECT_DOUBLE_EQ(mot.actuators().motors[6].goal_rad, 0.3);
  EXPECT_TRUE(mot.actuators().motors[6].enabled);
  for (std::size_t w = 0; w < kernel::kDriveMotorCount; ++w) {
    EXPECT_FALSE(mot.actuators().motors[w].enabled) << "wheel " << w << " outside the group";
  }
  EXPECT_TRUE(refusals().empty());
}

TEST_F(MotTest, TheEndOfTheGrantStopsTheGroupThatRanUnderIt) {
  grant(4);
  h.post(ObjectId::drive, wheels(4));
  ASSERT_DOUBLE_EQ(mot.actuators().motors[0].goal_rad, 10.0);
  frame.motors[0].position_rad = 2.0;  // it moved a little
  readings(0.25);
  h.post(ObjectId::krn, GrantRevoked{4});
  expect_all_held();
}

TEST_F(MotTest, AStopIsObeyedFromAnyone) {
  grant(4);
  h.post(ObjectId::drive, wheels(4));
  MotorGroupCommand stop;
  stop.stop = true;
  h.post(ObjectId::nav, stop);
  expect_all_held();
  EXPECT_TRUE(refusals().empty());
}

TEST_F(MotTest, AFaultInOneMotorStopsTheWholeGroup) {
  grant(4);
  h.post(ObjectId::drive, wheels(4));
  frame.motors[2].stalled = true;
  readings(0.25);
  expect_all_held();
  EXPECT_EQ(h.last<MotorStatus>(ObjectId::drive)->fault_bits, 1U << 2);
  EXPECT_FALSE(h.last<MotorStatus>(ObjectId::drive)->group_active);
  // ... and a faulted motor cannot join a new group.
  h.post(ObjectId::drive, wheels(4));
  expect_all_held();
  EXPECT_EQ(refusals().back().reason, MotRefusal::motor_fault);
}

TEST_F(MotTest, TheGroupEndsWhenEveryMotorIsAtItsGoalAndHoldsThere) {
  grant(4);
  h.post(ObjectId::drive, wheels(4));
  readings(0.25);
  EXPECT_TRUE(h.last<MotorStatus>(ObjectId::drive)->group_active);
  for (std::size_t w = 0; w < kernel::kDriveMotorCount; ++w) {
    frame.motors[w].position_rad = 10.0;
    frame.motors[w].at_goal = true;
  }
  readings(0.375);
  EXPECT_FALSE(h.last<MotorStatus>(ObjectId::drive)->group_active);
  EXPECT_DOUBLE_EQ(mot.actuators().motors[0].goal_rad, 10.0);
}

TEST_F(MotTest, ADraggedWheelIsLeftUnpowered) {
  grant(4);
  MotorGroupCommand g = wheels(4);
  g.mask = static_cast<std::uint16_t>(g.mask & ~(1U << 1));
  g.free_mask = 1U << 1;
  h.post(ObjectId::drive, g);
  EXPECT_FALSE(mot.actuators().motors[1].enabled);
  EXPECT_TRUE(mot.actuators().motors[0].enabled);
}

}  // namespace
}  // namespace mer::platform
