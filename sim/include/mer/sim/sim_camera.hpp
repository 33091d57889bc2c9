// sim_camera.hpp — the simulated camera device below platform/camera.hpp: the three stereo pairs
// (NAVCAM, front and rear HAZCAM) and the camera faults of SPEC.md (camera_fail: the camera does
// not answer; image_corrupt: a frame is corrupted after the readout computed its CRC, so IMG's
// check catches it).
//
// NOT RENDERED YET: until the renderer (issue 9) draws the terrain through each camera's model,
// every frame is a uniform mid-grey (value 128) of the requested size: the seam, the buffers, the
// checksums and the fault paths are real, the pixels are not. The mast is not simulated either:
// the NAVCAM reports a fixed pointing (pan 0, tilt 0). Exposure time is a fixed 10 ms.
//
//   mer::sim::SimCameraDevice camera;
//   camera.faults().no_response[index(platform::CameraId::navcam)] = true;   // camera_fail
//   auto fsw = platform::FlightSoftware::create(config, navigator, camera);
#pragma once

#include <array>
#include <cstdint>

#include "mer/platform/camera.hpp"

namespace mer::sim {

struct CameraFaults {
  std::array<bool, platform::kCameraCount> no_response{};  // camera_fail
  std::array<bool, platform::kCameraCount> corrupt{};      // image_corrupt
};

class SimCameraDevice final : public platform::CameraDevice {
 public:
  static constexpr double kExposure_s = 0.01;
  static constexpr std::uint8_t kGrey = 128;

  [[nodiscard]] tl::expected<platform::StereoFrame, platform::CameraError> acquire(
      const platform::StereoRequest& request, platform::ImageBuffer& left,
      platform::ImageBuffer& right) override;

  [[nodiscard]] CameraFaults& faults() noexcept { return faults_; }
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }  // pairs delivered

 private:
  CameraFaults faults_{};
  std::uint64_t frames_ = 0;
};

}  // namespace mer::sim
