// KRN alone (platform/src/objects/krn.hpp): events stamped with the bus clock, a grant to DRIVE,
// a stop to DRIVE, every action to MOBM and the log; and the grant's life told to MOT and SAPP
// (GrantIssued before DRIVE gets the grant, GrantRevoked as soon as the kernel stops Moving).
#include "objects/krn.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"
#include "kernel_harness.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::entries;

class KrnTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  Krn krn{*kernel::initial_state(kernel::KernelParams::defaults()), 11U * 3'600'000U, log};
  ComponentHarness h{ObjectId::krn, krn};

  KrnTest() {
    h.set_time(1.0);
    for (const auto r : {kernel::Resource::arb_granted, kernel::Resource::acm_ok_to_drive,
                         kernel::Resource::sw_enabled, kernel::Resource::idd_stowed}) {
      h.post(ObjectId::acm, KernelInput{kernel::ResourceChange{r, true}});
    }
    input(kernel::SubsystemReport{kernel::Report::tables_ok});
    input(kernel::testing::nominal_sample());
    h.clear();
  }
  void input(const kernel::EventBody& body) { h.post(ObjectId::drive, KernelInput{body}); }
  void command(kernel::CommandId id, kernel::CommandBody body) {
    kernel::GroundCommand g;
    g.id = id;
    g.body = body;
    h.post(ObjectId::mobm, KernelInput{g});
  }
  // The kinds of the messages KRN posted, in posting order, as "TYPE->TO".
  std::vector<std::string> traffic() const {
    std::vector<std::string> out;
    for (const Envelope& e : h.outbox()) {
      const char* type = std::holds_alternative<GrantIssued>(e.body)    ? "GrantIssued"
                         : std::holds_alternative<GrantRevoked>(e.body) ? "GrantRevoked"
                         : std::holds_alternative<MotionGranted>(e.body) ? "MotionGranted"
                         : std::holds_alternative<MotorsStop>(e.body)   ? "MotorsStop"
                                                                         : "KernelOutput";
      out.push_back(std::string(type) + "->" + std::string(name(e.to)));
    }
    return out;
  }
};

TEST_F(KrnTest, TellsMotAndSappOfTheGrantBeforeDriveActsOnIt) {
  command(1, kernel::ArcCmd{0.0, 1.0});
  const auto t = traffic();
  ASSERT_GE(t.size(), 3U);
  EXPECT_EQ(t[0], "GrantIssued->MOT");
  EXPECT_EQ(t[1], "GrantIssued->SAPP");
  EXPECT_EQ(t[2], "MotionGranted->DRIVE");
  const auto granted = h.sent<MotionGranted>(ObjectId::drive);
  ASSERT_EQ(granted.size(), 1U);
  EXPECT_EQ(h.sent<GrantIssued>(ObjectId::mot)[0].serial, granted[0].grant.serial());
  EXPECT_EQ(h.sent<GrantIssued>(ObjectId::mot)[0].kind, kernel::PrimitiveKind::arc);
  // Every action goes to MOBM and the log too.
  EXPECT_FALSE(h.sent<KernelOutput>(ObjectId::mobm).empty());
  EXPECT_EQ(entries<kernel::Action>(log.drain()).size(), h.sent<KernelOutput>(ObjectId::mobm).size());
}

TEST_F(KrnTest, RevokesTheGrantWhenThePrimitiveIsDone) {
  command(1, kernel::ArcCmd{0.0, 1.0});
  const std::uint32_t serial = h.sent<GrantIssued>(ObjectId::mot).at(0).serial;
  h.clear();
  input(kernel::SubsystemReport{kernel::Report::primitive_done});
  ASSERT_EQ(h.sent<GrantRevoked>(ObjectId::mot).size(), 1U);
  EXPECT_EQ(h.sent<GrantRevoked>(ObjectId::mot)[0].serial, serial);
  EXPECT_EQ(h.sent<GrantRevoked>(ObjectId::sapp).size(), 1U);
}

TEST_F(KrnTest, RevokesTheGrantAndStopsDriveOnAReactiveFault) {
  command(1, kernel::ArcCmd{0.0, 1.0});
  h.clear();
  kernel::SensorSample s = kernel::testing::nominal_sample();
  s.q_SB = kernel::testing::rolled(math::deg_to_rad(40.0));  // past the 30° tilt limit
  input(s);
  EXPECT_EQ(h.sent<MotorsStop>(ObjectId::drive).size(), 1U);
  EXPECT_EQ(h.sent<GrantRevoked>(ObjectId::mot).size(), 1U);
  // STOP_DRIVING while still: no grant to revoke.
  h.clear();
  command(2, kernel::StopDrivingCmd{});
  EXPECT_TRUE(h.sent<GrantRevoked>(ObjectId::mot).empty());
}

TEST_F(KrnTest, StampsEventsWithTheBusClock) {
  command(1, kernel::ArcCmd{0.0, 1.0});  // step timeout ≈ 2 min for 1 m (expected × factor + margin)
  h.clear();
  h.tick(1.0 + 1000.0);  // far past it
  bool timed_out = false;
  for (const KernelOutput& o : h.sent<KernelOutput>(ObjectId::mobm)) {
    if (const auto* f = std::get_if<kernel::FaultRaised>(&o.action)) timed_out |= f->type == kernel::FaultType::DRIVE_TIMEOUT;
  }
  EXPECT_TRUE(timed_out);
  EXPECT_EQ(h.sent<GrantRevoked>(ObjectId::mot).size(), 1U);
}

}  // namespace
}  // namespace mer::platform
