// Test doubles for the flight software's two outward interfaces, for component tests only (the
// product's are the simulator's SimCameraDevice and autonomy's WaypointNavigator):
//   PatternCamera      a CameraDevice that fills each frame with a known pattern and can be told
//                      to fail (no answer) or to corrupt a frame after its CRC;
//   RecordingNavigator a Navigator that records what NAV gave it and answers a scripted result.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "mer/platform/camera.hpp"
#include "mer/platform/navigator.hpp"

namespace mer::platform::test {

class PatternCamera final : public CameraDevice {
 public:
  bool answer = true;
  bool corrupt = false;
  std::vector<StereoRequest> requests;

  // Pixel (r, c) of the left frame is (r + 3c) mod 256, the right frame's one more.
  [[nodiscard]] static std::uint8_t pixel(int r, int c, bool right) noexcept {
    return static_cast<std::uint8_t>((r + 3 * c + (right ? 1 : 0)) & 0xFF);
  }

  tl::expected<StereoFrame, CameraDeviceError> acquire(const StereoRequest& request,
                                                       ImageBuffer& left, ImageBuffer& right) override {
    requests.push_back(request);
    if (!answer) return tl::unexpected(CameraDeviceError::no_response);
    for (const ImageBuffer* b : {&left, &right}) {
      if (request.width > b->capacity_width || request.height > b->capacity_height) {
        return tl::unexpected(CameraDeviceError::bad_request);
      }
    }
    fill(request, left, false);
    fill(request, right, true);
    StereoFrame f;
    f.exposure_s = 0.02;
    f.pose_source.t_s = request.t_s;
    if (request.camera == CameraId::navcam) f.pose_source.mast = MastPointing{0.1, -0.7};
    f.left_crc32 = frame_crc32(left.view());
    f.right_crc32 = frame_crc32(right.view());
    if (corrupt) right.pixels[5] ^= 0x40U;
    return f;
  }

 private:
  static void fill(const StereoRequest& q, ImageBuffer& b, bool right) {
    b.width = q.width;
    b.height = q.height;
    b.stride = q.width;
    for (int r = 0; r < q.height; ++r) {
      const std::size_t row = static_cast<std::size_t>(r) * static_cast<std::size_t>(b.stride);
      for (int c = 0; c < q.width; ++c) b.pixels[row + static_cast<std::size_t>(c)] = pixel(r, c, right);
    }
  }
};

class RecordingNavigator final : public Navigator {
 public:
  struct Call {
    PlanRequest request;
    std::vector<int> blocked;
    std::vector<StereoPairView> images;
    std::vector<std::uint8_t> first_left_pixels;  // a copy of the first pair's left frame, if any
  };
  std::vector<Call> calls;
  std::vector<kernel::GoToWaypointCmd> begun;
  std::optional<ParamSet> configured;
  int configure_calls = 0;
  PlanResult answer;             // what plan() returns (candidate: the call count if unset)
  kernel::GoodnessMap map_;      // what map() returns
  PlanDrawing drawing_;          // what drawing() returns

  void configure(const ParamSet& params) override {
    configured = params;
    ++configure_calls;
  }
  void begin(const kernel::GoToWaypointCmd& goal) override { begun.push_back(goal); }
  PlanResult plan(const PlanRequest& request, std::span<const StereoPairView> images,
                  std::span<const int> blocked) override {
    Call c{request, {blocked.begin(), blocked.end()}, {images.begin(), images.end()}, {}};
    if (!images.empty()) {
      const GrayView& v = images.front().left;
      for (int r = 0; r < v.height; ++r) c.first_left_pixels.insert(c.first_left_pixels.end(), v.row(r), v.row(r) + v.width);
    }
    calls.push_back(c);
    PlanResult r = answer;
    if (r.candidate < 0 && r.verdict == PlanVerdict::propose) r.candidate = static_cast<int>(calls.size());
    return r;
  }
  kernel::GoodnessMap map() const override { return map_; }
  PlanDrawing drawing() const override { return drawing_; }
};

}  // namespace mer::platform::test
