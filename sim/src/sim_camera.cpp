// The simulated camera device (sim_camera.hpp).
#include "mer/sim/sim_camera.hpp"

#include <algorithm>

namespace mer::sim {

namespace {

std::size_t area(const platform::StereoRequest& r) noexcept {
  return static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
}

bool fits(const platform::StereoRequest& r, const platform::ImageBuffer& b) noexcept {
  return r.width > 0 && r.height > 0 && r.width <= b.capacity_width && r.height <= b.capacity_height &&
         b.pixels.size() >= area(r);
}

void expose(const platform::StereoRequest& r, platform::ImageBuffer& b) noexcept {
  b.width = r.width;
  b.height = r.height;
  b.stride = r.width;
  std::fill_n(b.pixels.begin(), area(r), SimCameraDevice::kGrey);
}

}  // namespace

tl::expected<platform::StereoFrame, platform::CameraDeviceError> SimCameraDevice::acquire(
    const platform::StereoRequest& request, platform::ImageBuffer& left, platform::ImageBuffer& right) {
  const std::size_t cam = platform::index(request.camera);
  if (cam >= platform::kCameraCount || faults_.no_response[cam]) {
    return tl::unexpected(platform::CameraDeviceError::no_response);
  }
  if (!fits(request, left) || !fits(request, right)) {
    return tl::unexpected(platform::CameraDeviceError::bad_request);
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
