// MOBM alone (platform/src/objects/mobm.hpp): mobility commands to the kernel, the goal
// command's step loop (images when the mode needs them, the plan request, the proposal, a re-plan
// after a veto), directed imaging steps, the camera pair per mode, and where the images go.
#include "objects/mobm.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::entries;

class MobmTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  Mobm mobm{ParamSet::for_profile(Profile::spirit), log};
  ComponentHarness h{ObjectId::mobm, mobm};

  MobmTest() {
    PoseEstimate p;
    p.valid = true;
    p.pose = {2.0, 1.0, 0.5};
    h.post(ObjectId::sapp, p);
  }
  void command(kernel::CommandId id, kernel::CommandBody body, std::optional<double> heading = std::nullopt) {
    MobilityCommand m;
    m.index = id - 1;
    m.command.id = id;
    m.command.body = body;
    m.absolute_heading_rad = heading;
    h.post(ObjectId::cmd, m);
  }
  void kernel_says(const kernel::Action& a) { h.post(ObjectId::krn, KernelOutput{a}); }
  void stationary() { kernel_says(kernel::ModeChanged{kernel::ModeId::idle, kernel::ModeId::stationary}); }
  std::vector<kernel::EventBody> to_kernel() const {
    std::vector<kernel::EventBody> out;
    for (const KernelInput& k : h.sent<KernelInput>(ObjectId::krn)) out.push_back(k.body);
    return out;
  }
  static ImagePair pair(std::uint16_t slot) {
    ImagePair p;
    p.left = ImageHandle{slot, 1};
    p.right = ImageHandle{static_cast<std::uint16_t>(slot + 1), 1};
    return p;
  }
};

TEST_F(MobmTest, ABlindGoalCommandPlansEachStepAndProposesTheChoice) {
  command(1, kernel::GoToWaypointCmd{10.0, 0.0, 0.5, kernel::DrivingMode::blind_goto});
  ASSERT_EQ(to_kernel().size(), 1U);
  EXPECT_TRUE(std::holds_alternative<kernel::GroundCommand>(to_kernel()[0]));
  stationary();
  EXPECT_TRUE(h.sent<ImageRequest>(ObjectId::img).empty());  // blind: no images
  auto plans = h.sent<PlanRequest>(ObjectId::nav);
  ASSERT_EQ(plans.size(), 1U);
  EXPECT_TRUE(plans[0].new_command);
  EXPECT_DOUBLE_EQ(plans[0].pose.x_m, 2.0);
  EXPECT_DOUBLE_EQ(plans[0].goal_x_m, 10.0);
  EXPECT_EQ(plans[0].image_count, 0U);

  PlanResult r;
  r.verdict = PlanVerdict::propose;
  r.primitive = kernel::Primitive::arc(0.25, 1.0);
  r.candidate = 14;
  h.post(ObjectId::nav, r);
  const auto inputs_1 = to_kernel();  // alive while proposal points into it
  const auto* proposal = std::get_if<kernel::Proposal>(&inputs_1.back());
  ASSERT_NE(proposal, nullptr);
  EXPECT_DOUBLE_EQ(proposal->primitive.curvature_per_m, 0.25);
  const auto proposals = entries<ProposalLog>(log.drain());
  ASSERT_EQ(proposals.size(), 1U);
  EXPECT_EQ(proposals[0].candidate, 14);

  // The kernel vetoes it: NAV is asked again, one attempt on.
  kernel_says(kernel::Veto{kernel::VetoReason::keepout, std::nullopt});
  plans = h.sent<PlanRequest>(ObjectId::nav);
  ASSERT_EQ(plans.size(), 2U);
  EXPECT_EQ(plans[1].attempt, 1U);
  EXPECT_FALSE(plans[1].new_command);

  r.verdict = PlanVerdict::goal_reached;
  h.post(ObjectId::nav, r);
  const auto inputs_2 = to_kernel();  // alive while report points into it
  const auto* report = std::get_if<kernel::SubsystemReport>(&inputs_2.back());
  ASSERT_NE(report, nullptr);
  EXPECT_EQ(report->report, kernel::Report::goal_reached);
}

TEST_F(MobmTest, AnAutonavStepImagesWithTheTable3PairAndHandsThePairToNav) {
  command(1, kernel::GoToWaypointCmd{10.0, 0.0, 0.5, kernel::DrivingMode::autonav});
  stationary();
  const auto requests = h.sent<ImageRequest>(ObjectId::img);
  ASSERT_EQ(requests.size(), 1U);
  EXPECT_EQ(requests[0].camera, CameraId::front_hazcam);  // Spirit: nav.autonav_camera = 0
  EXPECT_TRUE(h.sent<PlanRequest>(ObjectId::nav).empty());  // not before the images
  ImageReady ready{requests[0].serial, true, std::nullopt, pair(0)};
  h.post(ObjectId::img, ready);
  const auto plans = h.sent<PlanRequest>(ObjectId::nav);
  ASSERT_EQ(plans.size(), 1U);
  ASSERT_EQ(plans[0].image_count, 1U);
  EXPECT_EQ(plans[0].images[0].left, ImageHandle({0, 1}));
  EXPECT_TRUE(h.sent<ImageRelease>(ObjectId::img).empty());  // NAV releases them, not MOBM
  // A re-plan after a veto carries no images (NAV has had them).
  kernel_says(kernel::Veto{kernel::VetoReason::goodness, std::nullopt});
  EXPECT_EQ(h.sent<PlanRequest>(ObjectId::nav).back().image_count, 0U);
}

TEST_F(MobmTest, GivesBackImagesNobodyWants) {
  command(1, kernel::GoToWaypointCmd{10.0, 0.0, 0.5, kernel::DrivingMode::autonav});
  stationary();
  const std::uint32_t serial = h.sent<ImageRequest>(ObjectId::img).at(0).serial;
  h.post(ObjectId::img, ImageReady{serial + 7, true, std::nullopt, pair(4)});  // not the one asked for
  ASSERT_EQ(h.sent<ImageRelease>(ObjectId::img).size(), 1U);
  EXPECT_EQ(h.sent<ImageRelease>(ObjectId::img)[0].left, ImageHandle({4, 1}));
  EXPECT_TRUE(h.sent<PlanRequest>(ObjectId::nav).empty());
  // A failed acquisition: IMG told the kernel; MOBM does not report it a second time.
  const std::size_t before = to_kernel().size();
  h.post(ObjectId::img, ImageReady{serial, false, ImgError::camera_no_response, {}});
  EXPECT_EQ(to_kernel().size(), before);
}

TEST_F(MobmTest, AVisodomArcStepsByTheImageStepImagesWithTheNavcamAndReturnsThePair) {
  command(1, kernel::ArcCmd{0.0, 2.5, kernel::DrivingMode::visodom});
  stationary();
  const auto requests = h.sent<ImageRequest>(ObjectId::img);
  ASSERT_EQ(requests.size(), 1U);
  EXPECT_EQ(requests[0].camera, CameraId::navcam);
  h.post(ObjectId::img, ImageReady{requests[0].serial, true, std::nullopt, pair(2)});
  EXPECT_EQ(h.sent<ImageRelease>(ObjectId::img).size(), 1U);  // visual odometry not built yet
  const auto inputs_3 = to_kernel();  // alive while p points into it
  const auto* p = std::get_if<kernel::Proposal>(&inputs_3.back());
  ASSERT_NE(p, nullptr);
  EXPECT_DOUBLE_EQ(p->primitive.length_m, 1.0);  // max_image_step_m (Spirit default)
  // The step done, the next is what remains, at most a step.
  h.post(ObjectId::drive, PrimitiveEnded{1, true, 1.0});
  stationary();
  h.post(ObjectId::img, ImageReady{h.sent<ImageRequest>(ObjectId::img).back().serial, true, std::nullopt, pair(4)});
  EXPECT_DOUBLE_EQ(std::get<kernel::Proposal>(to_kernel().back()).primitive.length_m, 1.0);
}

TEST_F(MobmTest, ResolvesAnAbsoluteHeadingAgainstThePoseAndPassesCompletionsToCmd) {
  command(1, kernel::TurnInPlaceCmd{0.0}, /*heading=*/1.5);
  const auto inputs_4 = to_kernel();  // alive while g points into it
  const auto* g = std::get_if<kernel::GroundCommand>(&inputs_4.at(0));
  ASSERT_NE(g, nullptr);
  EXPECT_NEAR(std::get<kernel::TurnInPlaceCmd>(g->body).turn_rad, 1.0, 1e-12);  // 1.5 − 0.5
  kernel_says(kernel::Completion{1, kernel::Outcome::goal_error, kernel::FaultType::STOPPED, std::nullopt});
  const auto done = h.sent<CommandDone>(ObjectId::cmd);
  ASSERT_EQ(done.size(), 1U);
  EXPECT_EQ(done[0].id, 1U);
  EXPECT_EQ(done[0].outcome, kernel::Outcome::goal_error);
  EXPECT_EQ(done[0].fault, kernel::FaultType::STOPPED);
}

TEST_F(MobmTest, AsksForNoImagesOnceItsCommandHasEnded) {
  command(1, kernel::GoToWaypointCmd{10.0, 0.0, 0.5, kernel::DrivingMode::autonav});
  kernel_says(kernel::Completion{1, kernel::Outcome::goal_error, kernel::FaultType::STOPPED, std::nullopt});
  stationary();  // too late: no command drives
  EXPECT_TRUE(h.sent<ImageRequest>(ObjectId::img).empty());
}

}  // namespace
}  // namespace mer::platform
