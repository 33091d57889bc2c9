// IMG alone (platform/src/objects/img.hpp): pairs acquired through the camera device into the
// buffer pool, each frame's CRC checked, the pair stamped with the pose it was taken from; and
// every failure — no answer, a corrupted frame, an exhausted pool, a stale, repeated or unknown
// release — an IMG error reported to the kernel, with no buffer lost or handed out twice.
#include "objects/img.hpp"

#include <gtest/gtest.h>

#include "support/component_harness.hpp"
#include "support/test_devices.hpp"

namespace mer::platform {
namespace {

using test::ComponentHarness;
using test::entries;
using test::PatternCamera;

ParamSet small_images(double buffers) {
  ParamSet p = ParamSet::for_profile(Profile::spirit);
  EXPECT_FALSE(p.set("img.width_px", 32.0));
  EXPECT_FALSE(p.set("img.height_px", 24.0));
  EXPECT_FALSE(p.set("img.pool_buffers", buffers));
  return p;
}

class ImgTest : public ::testing::Test {
 protected:
  TelemetryLog log;
  PatternCamera camera;
  Img img{small_images(4.0), camera, log};  // two pairs
  ComponentHarness h{ObjectId::img, img};
  std::uint32_t serial = 0;

  ImageReady request(CameraId cam = CameraId::navcam) {
    h.post(ObjectId::mobm, ImageRequest{++serial, cam});
    return *h.last<ImageReady>(ObjectId::mobm);
  }
  void release(const ImagePair& p) { h.post(ObjectId::nav, ImageRelease{p.left, p.right}); }
  std::size_t img_errors() const {
    std::size_t n = 0;
    for (const KernelInput& k : h.sent<KernelInput>(ObjectId::krn)) {
      const auto* r = std::get_if<kernel::SubsystemReport>(&k.body);
      n += (r != nullptr && r->report == kernel::Report::img_error) ? 1U : 0U;
    }
    return n;
  }
  std::vector<ImgError> logged_errors() {
    std::vector<ImgError> out;
    for (const ImgErrorLog& e : entries<ImgErrorLog>(log.drain())) out.push_back(e.error);
    return out;
  }
};

TEST_F(ImgTest, AcquiresAPairIntoThePoolStampedWithThePoseItWasTakenFrom) {
  PoseEstimate pose;
  pose.valid = true;
  pose.pose = {3.0, -1.0, 0.4};
  h.post(ObjectId::sapp, pose);
  ImuState imu;
  imu.valid = true;
  imu.q_SB = math::from_heading_pitch_roll(0.4, 0.05, 0.0);
  h.post(ObjectId::imu, imu);
  h.set_time(12.5);

  const ImageReady r = request(CameraId::navcam);
  ASSERT_TRUE(r.ok);
  EXPECT_EQ(r.serial, serial);
  EXPECT_EQ(r.pair.camera, CameraId::navcam);
  ASSERT_EQ(camera.requests.size(), 1U);
  EXPECT_EQ(camera.requests[0].width, 32);
  EXPECT_EQ(camera.requests[0].height, 24);
  EXPECT_DOUBLE_EQ(camera.requests[0].t_s, 12.5);
  const auto left = img.pool().view(r.pair.left);
  const auto right = img.pool().view(r.pair.right);
  ASSERT_TRUE(left && right);
  EXPECT_EQ(left->width, 32);
  EXPECT_EQ(left->at(/*x=*/7, /*y=*/5), PatternCamera::pixel(5, 7, false));
  EXPECT_EQ(right->at(31, 23), PatternCamera::pixel(23, 31, true));
  EXPECT_DOUBLE_EQ(r.pair.exposure_s, 0.02);
  EXPECT_DOUBLE_EQ(r.pair.acquired.t_s, 12.5);
  EXPECT_TRUE(r.pair.acquired.pose_valid);
  EXPECT_DOUBLE_EQ(r.pair.acquired.pose.x_m, 3.0);
  EXPECT_TRUE(r.pair.acquired.attitude_valid);
  EXPECT_NEAR(math::heading_pitch_roll(r.pair.acquired.q_SB).pitch_rad, 0.05, 1e-12);
  ASSERT_TRUE(r.pair.acquired.mast);
  EXPECT_DOUBLE_EQ(r.pair.acquired.mast->tilt_rad, -0.7);
  EXPECT_EQ(img_errors(), 0U);
  EXPECT_EQ(img.pool().in_use(), 2U);
  release(r.pair);
  EXPECT_EQ(img.pool().in_use(), 0U);
  EXPECT_EQ(img_errors(), 0U);
}

TEST_F(ImgTest, AnExhaustedPoolIsAnImgErrorUntilABufferComesBack) {
  const ImageReady a = request();
  const ImageReady b = request();
  ASSERT_TRUE(a.ok && b.ok);
  const ImageReady c = request();
  EXPECT_FALSE(c.ok);
  EXPECT_EQ(c.error, ImgError::pool_exhausted);
  EXPECT_EQ(img_errors(), 1U);
  EXPECT_EQ(logged_errors(), std::vector<ImgError>{ImgError::pool_exhausted});
  EXPECT_EQ(img.pool().in_use(), 4U);
  release(a.pair);
  EXPECT_TRUE(request().ok);
}

TEST_F(ImgTest, ACameraThatDoesNotAnswerLosesNoBuffer) {
  camera.answer = false;
  const ImageReady r = request();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, ImgError::camera_no_response);
  EXPECT_EQ(img.pool().in_use(), 0U);
  EXPECT_EQ(img_errors(), 1U);
}

TEST_F(ImgTest, ACorruptedFrameFailsItsChecksumAndIsNeverHandedOut) {
  camera.corrupt = true;
  const ImageReady r = request();
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, ImgError::checksum);
  EXPECT_EQ(img.pool().in_use(), 0U);
  EXPECT_EQ(img_errors(), 1U);
}

TEST_F(ImgTest, StaleRepeatedAndUnknownReleasesAreImgErrorsAndHarmNoLiveBuffer) {
  const ImageReady first = request();
  release(first.pair);
  EXPECT_EQ(logged_errors(), std::vector<ImgError>{});
  release(first.pair);  // again, before anyone reserved the slots again
  EXPECT_EQ(logged_errors(), (std::vector<ImgError>{ImgError::double_release, ImgError::double_release}));
  // Fill the pool: the old slots are reserved again, with new generations.
  const ImageReady a = request();
  const ImageReady b = request();
  ASSERT_TRUE(a.ok && b.ok);
  release(first.pair);  // stale now
  EXPECT_EQ(logged_errors(), (std::vector<ImgError>{ImgError::stale_handle, ImgError::stale_handle}));
  EXPECT_EQ(img.pool().in_use(), 4U);  // the live pairs were not touched
  EXPECT_TRUE(img.pool().view(a.pair.left) && img.pool().view(b.pair.right));
  h.post(ObjectId::nav, ImageRelease{ImageHandle{200, 1}, ImageHandle{}});
  EXPECT_EQ(logged_errors(), (std::vector<ImgError>{ImgError::bad_handle, ImgError::bad_handle}));
  EXPECT_EQ(img_errors(), 6U);
}

}  // namespace
}  // namespace mer::platform
