// mer/platform/camera.hpp — the camera device: the imaging half of the hardware boundary
// (hardware.hpp is the motors-and-sensors half). Below it, on Mars, the camera electronics; here
// the simulator (sim/), which nothing above this line knows about.
//
// IMG asks for a stereo pair from a named camera (CameraId, hardware.hpp) at a time; the device
// exposes both eyes together and reads the two 8-bit frames out into buffers IMG reserved from
// its pool (paper §2: image buffers are reserved and released, never copied through messages),
// with the CRC-32 the readout electronics computed over each frame — so IMG can tell a frame
// corrupted on the way (an IMG error, Table 1) from a good one. A camera that does not answer is
// an error value, never an exception.
//
// What the images were taken from (CameraPoseSource) is what the camera side knows at the
// exposure: its time and, for the mast-mounted NAVCAM, the mast's pan and tilt as its encoders
// read them. The HAZCAMs are body-fixed. The rover pose and attitude at that time come from the
// flight software's own estimate (SAPP, IMU), which IMG adds (messages.hpp, AcquisitionPose).
// Camera models and mounts (CAHV/CAHVOR/CAHVORE, where each camera sits on the rover) are not
// here: issue 9 adds them under platform/ and refers to a camera by its CameraId.
//
//   StereoRequest req{.camera = CameraId::navcam, .t_s = bus.now_s(), .width_px = 256,
//                     .height_px = 256};
//   auto frame = device.acquire(req, left_buffer, right_buffer);
//   if (!frame) report(frame.error());                       // CameraError
//   else if (crc32(left_pixels) != frame->left_crc32) ...    // corrupted readout
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include <tl/expected.hpp>

#include "mer/platform/hardware.hpp"
#include "mer/platform/image.hpp"

namespace mer::platform {

struct StereoRequest {
  CameraId camera = CameraId::navcam;
  double t_s = 0.0;              // when to expose (the device clock, as HardwareFrame::t_s)
  std::uint32_t width_px = 256;  // the frame IMG wants (Table 3: stereo processed at 256×256);
  std::uint32_t height_px = 256; // at most the buffers' capacity
};

// The NAVCAM's pointing, as the mast's encoders read it at the exposure.
struct MastPointing {
  double pan_rad = 0.0;   // about the mast's vertical axis, + = left
  double tilt_rad = 0.0;  // about the camera bar's horizontal axis, + = up
};

// What the images were taken from, as the camera side knows it.
struct CameraPoseSource {
  double t_s = 0.0;                   // mid-exposure, the device clock
  std::optional<MastPointing> mast;   // the NAVCAM's mast pointing; nullopt for the HAZCAMs
};

// What the device reports with the pixels.
struct StereoFrame {
  double exposure_s = 0.0;
  CameraPoseSource pose_source;
  std::uint32_t left_crc32 = 0;   // CRC-32 (checksum.hpp) of each frame's rows (width bytes
  std::uint32_t right_crc32 = 0;  // each, top to bottom) as the readout electronics saw them
};

enum class CameraError : std::uint8_t {
  no_response,  // the camera electronics do not answer
  bad_request,  // a frame larger than the buffers, or a zero size
};
[[nodiscard]] constexpr std::string_view name(CameraError e) noexcept {
  switch (e) {
    case CameraError::no_response: return "no_response";
    case CameraError::bad_request: return "bad_request";
  }
  return "?";
}

class CameraDevice {
 public:
  virtual ~CameraDevice() = default;
  // Exposes `request.camera`'s pair at request.t_s and reads the frames out into `left` and
  // `right` (setting their width, height and stride). Each buffer must hold at least
  // request.width_px × request.height_px; otherwise bad_request and nothing is written.
  [[nodiscard]] virtual tl::expected<StereoFrame, CameraError> acquire(const StereoRequest& request,
                                                                       ImageBuffer& left,
                                                                       ImageBuffer& right) = 0;
};

// The CRC-32 a readout computes over a frame: its rows, `width_px` bytes each, top to bottom
// (so a stride's padding never counts). Precondition: image.valid().
[[nodiscard]] std::uint32_t frame_crc32(const ImageView& image) noexcept;

}  // namespace mer::platform
