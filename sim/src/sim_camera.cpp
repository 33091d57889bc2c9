// The simulated camera device (sim_camera.hpp).
#include "mer/sim/sim_camera.hpp"

#include <algorithm>

namespace mer::sim {

namespace {

bool fits(const platform::StereoRequest& r, const platform::ImageBuffer& b) noexcept {
  return r.width_px > 0 && r.height_px > 0 && r.width_px <= b.capacity_width_px &&
         r.height_px <= b.capacity_height_px &&
         b.pixels.size() >= std::size_t{r.width_px} * r.height_px;
}

void expose(const platform::StereoRequest& r, platform::ImageBuffer& b) noexcept {
  b.width_px = r.width_px;
  b.height_px = r.height_px;
  b.stride_px = r.width_px;
  std::fill_n(b.pixels.begin(), std::size_t{r.width_px} * r.height_px, SimCameraDevice::kGrey);
}

}  // namespace

tl::expected<platform::StereoFrame, platform::CameraError> SimCameraDevice::acquire(
    const platform::StereoRequest& request, platform::ImageBuffer& left, platform::ImageBuffer& right) {
  const std::size_t cam = platform::index(request.camera);
  if (cam >= platform::kCameraCount || faults_.no_response[cam]) {
    return tl::unexpected(platform::CameraError::no_response);
  }
  if (!fits(request, left) || !fits(request, right)) {
    return tl::unexpected(platform::CameraError::bad_request);
  }
  expose(request, left);
  expose(request, right);
  platform::StereoFrame frame;
  frame.exposure_s = kExposure_s;
  frame.pose_source.t_s = request.t_s;
  if (request.camera == platform::CameraId::navcam) frame.pose_source.mast = platform::MastPointing{};
  frame.left_crc32 = platform::frame_crc32(left.view());
  frame.right_crc32 = platform::frame_crc32(right.view());
  if (faults_.corrupt[cam]) left.pixels[0] ^= 0x01U;  // corrupted after the readout's CRC
  ++frames_;
  return frame;
}

}  // namespace mer::sim
