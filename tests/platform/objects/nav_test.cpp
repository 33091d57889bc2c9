// NAV alone (platform/src/objects/nav.hpp): the Navigator configured at start-up and after every
// parameter change; the step's images handed over as views and released right after; vetoed
// candidates blocked for the step; the goodness map logged when there is one.
#include "objects/nav.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"
#include "support/test_devices.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::entries;
using test::RecordingNavigator;

class NavTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  RecordingNavigator navigator;
  ImagePool pool{4, 8, 6};
  Nav nav{navigator, ParamSet::for_profile(Profile::spirit), pool, log};
  ComponentHarness h{ObjectId::nav, nav};

  ImagePair pair() {
    ImagePair p;
    p.camera = CameraId::front_hazcam;
    p.left = *pool.reserve();
    p.right = *pool.reserve();
    for (const ImageHandle handle : {p.left, p.right}) {
      ImageBuffer* b = pool.writable(handle);
      b->width = 8;
      b->height = 6;
      b->stride = 8;
      for (std::size_t i = 0; i < 48; ++i) b->pixels[i] = static_cast<std::uint8_t>(i + (handle == p.right ? 100 : 0));
    }
    p.acquired.pose = {1.0, 2.0, 0.3};
    return p;
  }
  PlanRequest request(std::uint32_t attempt = 0) {
    PlanRequest r;
    r.goal_x_m = 10.0;
    r.attempt = attempt;
    return r;
  }
};

TEST_F(NavTest, ConfiguresTheNavigatorAtStartAndOnEveryParameterChange) {
  EXPECT_EQ(navigator.configure_calls, 1);
  std::array<char, 48> n{};
  const std::string_view step = "nav.step_m";
  std::copy(step.begin(), step.end(), n.begin());
  h.post(ObjectId::cmd, ParamChanged{n, 2.0});
  EXPECT_EQ(navigator.configure_calls, 2);
  EXPECT_DOUBLE_EQ(navigator.configured->get("nav.step_m"), 2.0);
}

TEST_F(NavTest, HandsTheStepsImagesOverAndReleasesThemRightAfter) {
  PlanRequest r = request();
  r.images[0] = pair();
  r.image_count = 1;
  h.post(ObjectId::mobm, r);
  ASSERT_EQ(navigator.calls.size(), 1U);
  ASSERT_EQ(navigator.calls[0].images.size(), 1U);
  EXPECT_EQ(navigator.calls[0].images[0].camera, CameraId::front_hazcam);
  EXPECT_DOUBLE_EQ(navigator.calls[0].images[0].acquired.pose.y_m, 2.0);
  ASSERT_EQ(navigator.calls[0].first_left_pixels.size(), 48U);
  EXPECT_EQ(navigator.calls[0].first_left_pixels[47], 47);
  const auto released = h.sent<ImageRelease>(ObjectId::img);
  ASSERT_EQ(released.size(), 1U);
  EXPECT_EQ(released[0].left, r.images[0].left);
  EXPECT_EQ(released[0].right, r.images[0].right);
  EXPECT_EQ(h.sent<PlanResult>(ObjectId::mobm).size(), 1U);
}

TEST_F(NavTest, PlansWithoutAPairWhoseBuffersAreGoneButStillGivesTheHandlesBack) {
  PlanRequest r = request();
  r.images[0] = pair();
  r.image_count = 1;
  ASSERT_FALSE(pool.release(r.images[0].left));  // someone released it already
  h.post(ObjectId::mobm, r);
  ASSERT_EQ(navigator.calls.size(), 1U);
  EXPECT_TRUE(navigator.calls[0].images.empty());
  EXPECT_EQ(h.sent<ImageRelease>(ObjectId::img).size(), 1U);  // IMG says what is wrong with it
}

TEST_F(NavTest, BlocksTheVetoedCandidatesForTheRestOfTheStep) {
  navigator.answer.verdict = PlanVerdict::propose;
  h.post(ObjectId::mobm, request(0));  // candidate 1
  h.post(ObjectId::mobm, request(1));  // 1 vetoed → candidate 2
  h.post(ObjectId::mobm, request(2));
  ASSERT_EQ(navigator.calls.size(), 3U);
  EXPECT_TRUE(navigator.calls[0].blocked.empty());
  EXPECT_EQ(navigator.calls[1].blocked, std::vector<int>{1});
  EXPECT_EQ(navigator.calls[2].blocked, (std::vector<int>{1, 2}));
  h.post(ObjectId::mobm, request(0));  // a new step
  EXPECT_TRUE(navigator.calls[3].blocked.empty());
}

TEST_F(NavTest, StartsTheNavigatorOnANewCommand) {
  PlanRequest r = request();
  r.new_command = true;
  r.goal.x_m = 42.0;
  h.post(ObjectId::mobm, r);
  ASSERT_EQ(navigator.begun.size(), 1U);
  EXPECT_DOUBLE_EQ(navigator.begun[0].x_m, 42.0);
}

TEST_F(NavTest, LogsTheGoodnessMapItPlannedOnWhenThereIsOne) {
  h.post(ObjectId::mobm, request());
  EXPECT_TRUE(entries<GoodnessMapLog>(log.drain()).empty());  // blind: no cells
  navigator.map_.rows = 3;
  navigator.map_.cols = 4;
  navigator.map_.set(1, 2, 77);
  navigator.answer.verdict = PlanVerdict::propose;
  navigator.answer.candidate = 5;
  h.post(ObjectId::mobm, request());
  const auto maps = entries<GoodnessMapLog>(log.drain());
  ASSERT_EQ(maps.size(), 1U);
  EXPECT_EQ(maps[0].candidate, 5);
  EXPECT_EQ(maps[0].map->at(1, 2), 77);
  EXPECT_EQ(h.last<PlanResult>(ObjectId::mobm)->map.at(1, 2), 77);  // and it goes with the proposal
  EXPECT_EQ(maps[0].drawing, nullptr);  // the navigator drew nothing
}

// What the plan weighed travels with its map, as the navigator gave it (the report's Figure 3).
TEST_F(NavTest, LogsTheDrawingWithTheMap) {
  navigator.map_.rows = 3;
  navigator.map_.cols = 4;
  navigator.answer.verdict = PlanVerdict::propose;
  navigator.answer.candidate = 1;
  navigator.drawing_.pose = kernel::Pose2{1.0, 2.0, 0.5};
  navigator.drawing_.candidates = {CandidateVote{kernel::Primitive::arc(0.5, 1.0), 0.0, 0.9, 0.0, true},
                                   CandidateVote{kernel::Primitive::arc(0.0, 1.0), 0.8, 0.5, 0.4, false}};
  navigator.drawing_.chosen = 1;
  h.post(ObjectId::mobm, request());
  const auto maps = entries<GoodnessMapLog>(log.drain());
  ASSERT_EQ(maps.size(), 1U);
  ASSERT_NE(maps[0].drawing, nullptr);
  EXPECT_EQ(maps[0].drawing->chosen, 1);
  ASSERT_EQ(maps[0].drawing->candidates.size(), 2U);
  EXPECT_TRUE(maps[0].drawing->candidates[0].vetoed);
  EXPECT_DOUBLE_EQ(maps[0].drawing->candidates[1].merged, 0.4);
  EXPECT_DOUBLE_EQ(maps[0].drawing->pose.y_m, 2.0);
}

}  // namespace
}  // namespace mer::platform
