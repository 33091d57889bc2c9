// ARB and ACM alone (platform/src/objects/resources.hpp): every owned resource announced once,
// then each change and only changes; ACM follows the instrument arm's stow switch.
#include "objects/resources.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;

std::vector<kernel::ResourceChange> changes(const ComponentHarness& h) {
  std::vector<kernel::ResourceChange> out;
  for (const KernelInput& k : h.sent<KernelInput>(ObjectId::krn)) out.push_back(std::get<kernel::ResourceChange>(k.body));
  return out;
}

TEST(Resources, AnnouncesEachOwnedResourceOnceThenOnlyChanges) {
  Resources acm(ObjectId::acm, {kernel::Resource::acm_ok_to_drive, kernel::Resource::sw_enabled});
  ComponentHarness h(ObjectId::acm, acm);
  h.tick(0.125);
  auto c = changes(h);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c[0].resource, kernel::Resource::acm_ok_to_drive);
  EXPECT_TRUE(c[0].value);
  h.tick(0.25);
  EXPECT_EQ(changes(h).size(), 2U);
  acm.set(kernel::Resource::sw_enabled, false);
  h.tick(0.375);
  c = changes(h);
  ASSERT_EQ(c.size(), 3U);
  EXPECT_EQ(c[2].resource, kernel::Resource::sw_enabled);
  EXPECT_FALSE(c[2].value);
}

TEST(Resources, AcmFollowsTheArmStowSwitch) {
  Resources acm(ObjectId::acm, {kernel::Resource::idd_stowed});
  ComponentHarness h(ObjectId::acm, acm);
  h.tick(0.125);
  MotorStatus m;
  m.idd_stowed = false;
  h.post(ObjectId::mot, m);
  h.tick(0.25);
  const auto c = changes(h);
  ASSERT_EQ(c.size(), 2U);
  EXPECT_EQ(c[1].resource, kernel::Resource::idd_stowed);
  EXPECT_FALSE(c[1].value);
}

TEST(Resources, ArbIgnoresTheStowSwitchItDoesNotOwn) {
  Resources arb(ObjectId::arb, {kernel::Resource::arb_granted});
  ComponentHarness h(ObjectId::arb, arb);
  MotorStatus m;
  m.idd_stowed = false;
  h.post(ObjectId::mot, m);
  h.tick(0.125);
  const auto c = changes(h);
  ASSERT_EQ(c.size(), 1U);
  EXPECT_EQ(c[0].resource, kernel::Resource::arb_granted);
}

}  // namespace
}  // namespace mer::platform
