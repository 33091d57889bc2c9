// fault_injector_test.cpp — the fault injector alone (sim/include/mer/sim/fault_injector.hpp),
// against a recording sink: every kind of SPEC.md sets what it should (the named motor, camera,
// resource or route, or the kind's default), at its time or step, and is cleared after its
// duration; one-cycle and one-shot kinds behave as documented; what cannot be injected is refused
// before a run.
#include "mer/sim/fault_injector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mer::sim {
namespace {

using platform::ObjectId;

class RecordingSink final : public FaultSink {
 public:
  DeviceFaults& device_faults() override { return device; }
  CameraFaults& camera_faults() override { return cameras; }
  void corrupt_drive_tables() override { ++table_flips; }
  void set_resource(kernel::Resource r, bool value) override { resources[r] = value; }
  void set_route_fault(ObjectId from, ObjectId to, std::optional<platform::RouteFault> fault) override {
    routes[{from, to}] = fault;
  }

  DeviceFaults device{};
  CameraFaults cameras{};
  int table_flips = 0;
  std::map<kernel::Resource, bool> resources;
  std::map<std::pair<ObjectId, ObjectId>, std::optional<platform::RouteFault>> routes;
};

FaultSpec fault(FaultKind kind, std::string target = {}, std::optional<double> magnitude = {}) {
  FaultSpec f;
  f.kind = kind;
  f.at_s = 1.0;
  f.duration_s = 2.0;
  f.target = std::move(target);
  f.magnitude = magnitude;
  return f;
}

// Whether the fault's effect is on in the sink.
bool effect(const RecordingSink& s, const FaultSpec& f) {
  const auto motor = [&](const std::array<bool, 10>& bits) {
    const auto m = parse_motor(f.target.empty() ? "wheel_lf" : f.target);
    return bits[static_cast<std::size_t>(*m)];
  };
  const auto resource_off = [&](kernel::Resource r) {
    const auto it = s.resources.find(r);
    return it != s.resources.end() && !it->second;
  };
  switch (f.kind) {
    case FaultKind::motor_stall: return motor(s.device.stall);
    case FaultKind::motor_overheat: return motor(s.device.overheat);
    case FaultKind::encoder_loss: return motor(s.device.encoder_loss);
    case FaultKind::pot_bad: return s.device.pot_bad;
    case FaultKind::imu_dropout: return s.device.imu_dropout;
    case FaultKind::imu_bias: return s.device.gyro_bias_rad_per_s[2] != 0.0;
    case FaultKind::imu_spike: return s.device.gyro_bias_rad_per_s[0] != 0.0;
    case FaultKind::camera_fail: return s.cameras.no_response[0];
    case FaultKind::image_corrupt: return s.cameras.corrupt[0];
    case FaultKind::tables_corrupt: return s.table_flips > 0;
    case FaultKind::idd_unstow: return s.device.idd_unstowed;
    case FaultKind::contact_switch: return s.device.contact_switch;
    case FaultKind::arb_rescind: return resource_off(kernel::Resource::arb_granted);
    case FaultKind::acm_not_ok: return resource_off(kernel::Resource::acm_ok_to_drive);
    case FaultKind::sw_disable: return resource_off(kernel::Resource::sw_enabled);
    case FaultKind::message_loss:
    case FaultKind::message_delay: {
      for (const auto& [route, rf] : s.routes) {
        if (rf) return true;
      }
      return false;
    }
  }
  return false;
}

TEST(FaultInjector, EveryKindActsAtItsTimeAndClearsAfterItsDuration) {
  for (std::size_t k = 0; k < kFaultKindCount; ++k) {
    const auto kind = static_cast<FaultKind>(k);
    SCOPED_TRACE(std::string(name(kind)));
    RecordingSink sink;
    FaultInjector injector({fault(kind)});
    std::vector<std::string> messages;
    injector.apply(0.875, 0, sink, messages);
    EXPECT_FALSE(effect(sink, fault(kind))) << "before at_s";
    injector.apply(1.0, 0, sink, messages);
    EXPECT_TRUE(effect(sink, fault(kind))) << "at at_s";
    EXPECT_EQ(injector.active(), 1U);
    ASSERT_EQ(messages.size(), 1U);
    EXPECT_EQ(messages[0], "t=1.000 s: fault injected: " + std::string(name(kind)));
    injector.after_cycle(sink);
    if (kind == FaultKind::imu_spike) {  // one cycle only
      EXPECT_FALSE(effect(sink, fault(kind)));
      EXPECT_EQ(injector.active(), 0U);
      continue;
    }
    injector.apply(2.875, 0, sink, messages);
    EXPECT_TRUE(effect(sink, fault(kind))) << "during";
    injector.apply(3.0, 0, sink, messages);
    if (kind == FaultKind::tables_corrupt) {  // a bit flip stays flipped; it happened once
      EXPECT_EQ(sink.table_flips, 1);
    } else {
      EXPECT_FALSE(effect(sink, fault(kind))) << "after duration_s";
    }
    EXPECT_EQ(injector.active(), 0U);
    ASSERT_EQ(messages.size(), 2U);
    EXPECT_EQ(messages[1], "t=3.000 s: fault cleared: " + std::string(name(kind)));
  }
}

TEST(FaultInjector, TargetsReachTheNamedMotorCameraAndRoute) {
  RecordingSink sink;
  std::vector<std::string> messages;
  FaultInjector injector({fault(FaultKind::motor_stall, "steer_rr"), fault(FaultKind::encoder_loss, "wheel_rm"),
                          fault(FaultKind::camera_fail, "rear_hazcam"),
                          fault(FaultKind::message_delay, "CMD->MOBM", 7.5),
                          fault(FaultKind::message_loss)});
  injector.apply(1.0, 0, sink, messages);
  for (std::size_t m = 0; m < kernel::kMotorCount; ++m) {
    EXPECT_EQ(sink.device.stall[m], m == static_cast<std::size_t>(kernel::Motor::steer_rr)) << m;
    EXPECT_EQ(sink.device.encoder_loss[m], m == static_cast<std::size_t>(kernel::Motor::wheel_rm)) << m;
  }
  EXPECT_EQ(sink.cameras.no_response, (std::array<bool, 3>{false, false, true}));
  const auto delay = sink.routes.at({ObjectId::cmd, ObjectId::mobm});
  ASSERT_TRUE(delay.has_value());
  EXPECT_FALSE(delay->drop);
  EXPECT_EQ(delay->delay_s, 7.5);
  const auto loss = sink.routes.at({ObjectId::drive, ObjectId::krn});  // message_loss's default
  ASSERT_TRUE(loss.has_value());
  EXPECT_TRUE(loss->drop);
  injector.apply(3.0, 0, sink, messages);
  EXPECT_FALSE(sink.routes.at({ObjectId::cmd, ObjectId::mobm}).has_value());
  EXPECT_FALSE(sink.routes.at({ObjectId::drive, ObjectId::krn}).has_value());
  EXPECT_EQ(sink.cameras.no_response, (std::array<bool, 3>{false, false, false}));
}

// Two faults of one kind on one target, overlapping: the first to clear leaves the other in
// effect until its own end (the sink's bit and route are shared state).
TEST(FaultInjector, OverlappingFaultsOfOneKindEachLastTheirOwnWindow) {
  RecordingSink sink;
  std::vector<std::string> messages;
  FaultSpec later_stall = fault(FaultKind::motor_stall, "wheel_lf");
  later_stall.at_s = 2.0;  // 2..4 s, the other 1..3 s
  FaultSpec later_loss = fault(FaultKind::message_loss, "DRIVE->KRN");
  later_loss.at_s = 2.0;
  FaultInjector injector({fault(FaultKind::motor_stall, "wheel_lf"), later_stall,
                          fault(FaultKind::message_loss, "DRIVE->KRN"), later_loss});
  const auto stalled = [&] { return sink.device.stall[static_cast<std::size_t>(kernel::Motor::wheel_lf)]; };
  const auto lost = [&] {
    const auto it = sink.routes.find({ObjectId::drive, ObjectId::krn});
    return it != sink.routes.end() && it->second.has_value();
  };
  for (const double t : {1.0, 2.0}) {
    injector.apply(t, 0, sink, messages);
    EXPECT_TRUE(stalled() && lost()) << t;
  }
  injector.apply(3.0, 0, sink, messages);  // the first pair clears, the second is still on
  EXPECT_TRUE(stalled());
  EXPECT_TRUE(lost());
  injector.apply(4.0, 0, sink, messages);
  EXPECT_FALSE(stalled());
  EXPECT_FALSE(lost());
}

TEST(FaultInjector, MagnitudesAndDefaults) {
  RecordingSink sink;
  std::vector<std::string> messages;
  FaultInjector bias({fault(FaultKind::imu_bias)});  // default 0.5 deg/s
  bias.apply(1.0, 0, sink, messages);
  EXPECT_NEAR(sink.device.gyro_bias_rad_per_s[2], 0.5 * std::acos(-1.0) / 180.0, 1e-15);
  FaultInjector spike({fault(FaultKind::imu_spike, "", 30.0)});  // 30 deg of roll over one cycle
  spike.apply(1.0, 0, sink, messages);
  EXPECT_NEAR(sink.device.gyro_bias_rad_per_s[0] * platform::kCycle_s, 30.0 * std::acos(-1.0) / 180.0, 1e-15);
  FaultInjector delay({fault(FaultKind::message_delay)});  // NAV->MOBM, 2 s
  delay.apply(1.0, 0, sink, messages);
  EXPECT_EQ(sink.routes.at({ObjectId::nav, ObjectId::mobm})->delay_s, 2.0);
  FaultInjector all_cameras({fault(FaultKind::image_corrupt)});
  all_cameras.apply(1.0, 0, sink, messages);
  EXPECT_EQ(sink.cameras.corrupt, (std::array<bool, 3>{true, true, true}));
}

TEST(FaultInjector, AtStepWaitsForThatManyAdmittedPrimitivesAndLastsWithoutADuration) {
  FaultSpec f;
  f.kind = FaultKind::contact_switch;
  f.at_step = 3;
  RecordingSink sink;
  std::vector<std::string> messages;
  FaultInjector injector({f});
  injector.apply(50.0, 2, sink, messages);
  EXPECT_FALSE(sink.device.contact_switch);
  injector.apply(50.125, 3, sink, messages);
  EXPECT_TRUE(sink.device.contact_switch);
  injector.apply(1e6, 3, sink, messages);
  EXPECT_TRUE(sink.device.contact_switch);  // no duration: to the end of the sol
  EXPECT_EQ(messages.size(), 1U);
}

TEST(FaultInjector, WhatCannotBeInjectedIsRefusedBeforeARun) {
  EXPECT_FALSE(unsupported(fault(FaultKind::message_loss, "DRIVE->KRN")).has_value());
  EXPECT_TRUE(unsupported(fault(FaultKind::message_loss, "DRIVE-KRN")).has_value());
  EXPECT_TRUE(unsupported(fault(FaultKind::message_delay, "NAV->ELVIS")).has_value());
  EXPECT_FALSE(unsupported(fault(FaultKind::pot_bad)).has_value());
  EXPECT_FALSE(unsupported(fault(FaultKind::pot_bad, "steer_lf")).has_value());
  EXPECT_TRUE(unsupported(fault(FaultKind::pot_bad, "steer_rr")).has_value());  // not simulated
  const auto r = fault_route(fault(FaultKind::message_loss, "MOBM->KRN"));
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->from, ObjectId::mobm);
  EXPECT_EQ(r->to, ObjectId::krn);
}

}  // namespace
}  // namespace mer::sim
