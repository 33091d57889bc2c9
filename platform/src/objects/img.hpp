// IMG — image acquisition (paper §2, §3): owns the image buffer pool (image_pool.hpp), grabs a
// stereo pair from the camera device (camera.hpp) for MOBM, checks each frame's CRC-32 against the
// readout's, and stamps the pair with the flight software's pose at the exposure (SAPP's estimate,
// the IMU's attitude). The pair travels as two pool handles; whoever holds it gives it back with
// an ImageRelease.
//
// Every failure is an IMG error (Table 1, a Motion error while a mobility command runs), which
// IMG itself reports to the kernel (Report::img_error), with an ImgErrorLog entry saying which:
// the camera does not answer or refuses the request, a frame fails its checksum, the pool is
// exhausted, or a release names a stale, already released or unknown handle. None of them
// crashes or hands out a buffer someone else still holds.
#pragma once

#include <cstdint>

#include "mer/platform/camera.hpp"
#include "mer/platform/image_pool.hpp"
#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Img final : public Object {
 public:
  // The pool: img.pool_buffers buffers of img.width_px × img.height_px (read once, here).
  Img(const ParamSet& params, CameraDevice& camera, TelemetryLog& log);
  void receive(const Envelope& e, Bus& bus) override;
  // For NAV, which reads the pairs it is handed (and only reads).
  [[nodiscard]] const ImagePool& pool() const noexcept { return pool_; }

 private:
  void acquire(const ImageRequest& request, Bus& bus);
  void release(const ImageRelease& r, Bus& bus);
  void error(ImgError e, CameraId camera, Bus& bus);
  CameraDevice& camera_;
  TelemetryLog& log_;
  ImagePool pool_;
  PoseEstimate pose_;
  ImuState imu_;
};

}  // namespace mer::platform
