// mer/platform/camera_rig.hpp — the rover's three stereo pairs with their geometry (paper §5,
// Table 3): the mast NAVCAMs (CAHVOR, 45°, 20 cm baseline, pan/tilt) and the front and rear
// body-mounted HAZCAMs (CAHVORE equidistant fish-eye, 124°, 10 cm baseline), built from mounts
// in the rover frame and lens intrinsics read from the registry (camera.*); the fixed vehicle
// vehicle masks (stored tables); the wheels' swept volume for the moving vehicle mask.
//
// The construction (make_camera_model): the camera body frame K has x along the boresight, y left,
// z up (the rover frame's convention), so a camera looking forward and level has q_RK = identity.
// A = q_RK·x̂, H' = −q_RK·ŷ (image rows run to the camera's right), V' = −q_RK·ẑ (columns run
// down), principal point at the detector centre ((N−1)/2, (N−1)/2), O = A. The focal length is
// the one that puts half the field of view on the detector's outer edge (N/2 px from the centre)
// through the lens's own mapping: f·tan(fov/2)·(1 + r0 + r1t² + r2t⁴) = N/2 for the perspective
// NAVCAM, f·χ'(fov/2) = N/2 for the fish-eye (camera_model.hpp). The stereo eyes sit at ±b/2
// along K's y axis (left eye on the left).
//
//   const ParamSet params = ParamSet::for_profile(Profile::spirit);
//   auto rig = rover_stereo_rig(CameraId::front_hazcam, params);   // left/right CameraModel, rover frame
//   GrayImage mask = fixed_vehicle_mask(CameraId::front_hazcam, 256, 256);
//   auto wheels = moving_vehicle_volumes(0.05);
#pragma once

#include <array>
#include <tl/expected.hpp>

#include "mer/platform/camera.hpp"
#include "mer/platform/camera_model.hpp"
#include "mer/platform/geometry.hpp"
#include "mer/platform/hardware.hpp"
#include "mer/platform/image.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/registry.hpp"

namespace mer::platform {

// A camera's optical centre and attitude in the rover frame R.
struct CameraMount {
  math::Vec3 p_RK = math::Vec3::Zero();
  math::Quat q_RK = math::Quat::Identity();  // K: x boresight, y left, z up
};

enum class LensKind : std::uint8_t { perspective, fisheye };

struct Lens {
  LensKind kind = LensKind::perspective;
  double fov_rad = 0.0;    // full field of view across the detector
  int sensor_px = 1024;    // square detector
  math::Vec3 r = math::Vec3::Zero();  // radial terms (r0, r1, r2)
  math::Vec3 e = math::Vec3::Zero();  // fish-eye entrance-pupil terms (e0, e1, e2), m
  double linearity = 0.0;             // fish-eye L (0: equidistant)
};

// The NAVCAM's lens: the radial terms of the real MER NAVCAM calibration (shared/data/README.md);
// the HAZCAM's: an equidistant fish-eye with small radial and pupil terms (illustrative: no flight
// HAZCAM calibration is in the project's sources).
[[nodiscard]] Lens navcam_lens(const ParamSet& params);
[[nodiscard]] Lens hazcam_lens(const ParamSet& params);

// A CAHVOR (perspective) or CAHVORE (fish-eye) model, sensor_px × sensor_px, by the construction
// above. Errors: non_finite / degenerate inputs, a field of view outside (0°, 180°) or beyond
// what the lens mapping can put on the detector.
[[nodiscard]] tl::expected<CameraModel, CameraError> make_camera_model(const CameraMount& mount,
                                                                       const Lens& lens);

// Mast pointing (NAVCAM only, camera.hpp's MastPointing): pan about the rover's z axis, tilt =
// boresight elevation.

struct StereoRig {
  CameraId camera = CameraId::navcam;
  CameraMount left_mount;
  CameraMount right_mount;
  CameraModel left;   // rover frame, full detector resolution
  CameraModel right;
  double baseline_m = 0.0;
};

// The pair's mounts and models from the registry (camera.*). The NAVCAM pair points as
// camera.navcam_pan_deg / camera.navcam_tilt_deg say, or as `pointing` says.
[[nodiscard]] tl::expected<StereoRig, CameraError> rover_stereo_rig(CameraId camera,
                                                                    const ParamSet& params);
[[nodiscard]] tl::expected<StereoRig, CameraError> rover_stereo_rig(CameraId camera,
                                                                    const ParamSet& params,
                                                                    MastPointing pointing);

// The pair autonav images with (Table 3, nav.autonav_camera): the NAVCAMs (Opportunity), or the
// HAZCAMs facing the way the rover drives (Spirit: front, rear when backing up).
[[nodiscard]] CameraId autonav_camera(const ParamSet& params, bool driving_backward) noexcept;

// The camera's fixed vehicle mask (paper §5: "a fixed pixel-based mask" of the vehicle parts that
// always appear in the same place), 255 = vehicle, 0 = usable, at width × height: a stored
// per-camera table at 256² (src/vehicle_mask_table.inc, generated from the rover's fixed geometry
// through the left camera's model by sim's vehicle_masks tool: sim/include/mer/sim/
// vehicle_masks.hpp), resampled to nearest for other sizes. The NAVCAM at its default pointing
// sees nothing of the rover (Table 3: 256 × 256 usable); the HAZCAMs see the stowed arm (front)
// and the solar panel (rear). Table 3's useful sizes (184 × 256 front, 108 × 216 rear) are
// compared in tests/sim/vehicle_mask_test.cpp and sim/README.
[[nodiscard]] GrayImage fixed_vehicle_mask(CameraId camera, int width, int height);

// The wheels' swept volumes (geometry.hpp, swept_wheel_volumes) of the paper's rover, grown by
// margin_m: what the moving vehicle mask removes 3-D points inside.
[[nodiscard]] std::array<WheelSweptVolume, kWheelCount> moving_vehicle_volumes(double margin_m);

}  // namespace mer::platform
