// The registry block of the cameras and the stereo pipeline: the rover's three stereo pairs'
// geometry (camera.*, read by camera_rig.cpp) and every switch and threshold of the stereo
// pipeline (nav.stereo_*, read by autonomy's StereoParams::from): one table of the platform layer,
// registered in flight_param_tables() (registry.cpp). Both profiles carry the same values (the two
// rovers' cameras are identical; which pair autonav uses is nav.autonav_camera, in
// platform_params.cpp).
//
// The camera geometry follows Maki et al. 2003 (JGR 108(E12) 8071) and the paper: NAVCAM 45°
// square field of view, 0.82 mrad/px, 20 cm baseline on the pan/tilt mast about 1.5 m above the
// ground; HAZCAM 124° fish-eye, 2.1 mrad/px at the centre, 10 cm baseline, body-mounted front and
// rear about half a metre up and pointed down; 1024 × 1024 detectors. Mount positions and tilts
// are this model's choices (platform/README.md, "The rover's cameras"), not flight calibrations.
#include <array>

#include "platform_params.hpp"

namespace mer::platform {

namespace {

using kernel::ParamType;
constexpr ParamRow<ParamLayer::platform> row;
constexpr ParamGroup kCam = ParamGroup::camera;
constexpr ParamGroup kNav = ParamGroup::nav;

// clang-format off
constexpr std::array kRows = {
  // The detectors and the NAVCAM pair on the mast.
  row(kCam, "camera.sensor_px", ParamType::count, "px", {64.0, 4096.0}, 1024.0, 1024.0, 1024.0,
      "detector size of every engineering camera, square (Maki et al. 2003: 1024 x 1024)"),
  row(kCam, "camera.navcam_fov_deg", ParamType::real, "deg", {20.0, 90.0}, 45.0, 45.0, 45.0,
      "NAVCAM square field of view across the detector (paper: 45 degrees)"),
  row(kCam, "camera.navcam_baseline_m", ParamType::real, "m", {0.05, 1.0}, 0.20, 0.20, 0.20,
      "NAVCAM stereo baseline, left to right optical centre"),
  row(kCam, "camera.navcam_mast_x_m", ParamType::real, "m", {-1.0, 1.0}, 0.35, 0.35, 0.35,
      "mast pan axis, rover-frame x (forward of the middle wheels)"),
  row(kCam, "camera.navcam_mast_y_m", ParamType::real, "m", {-1.0, 1.0}, 0.0, 0.0, 0.0,
      "mast pan axis, rover-frame y (left)"),
  row(kCam, "camera.navcam_height_m", ParamType::real, "m", {0.5, 2.5}, 1.5, 1.5, 1.5,
      "NAVCAM optical centres (on the tilt axis) above the ground plane of the rover frame"),
  row(kCam, "camera.navcam_pan_deg", ParamType::real, "deg", {-180.0, 180.0}, 0.0, 0.0, 0.0,
      "mast pan: azimuth of the NAVCAM boresight from rover +x, counter-clockwise"),
  row(kCam, "camera.navcam_tilt_deg", ParamType::real, "deg", {-90.0, 45.0}, -30.0, -30.0, -30.0,
      "mast tilt: boresight elevation (negative = below the horizon; -30 sees 1.2 to 10 m)"),
  // The HAZCAM pairs on the body.
  row(kCam, "camera.hazcam_fov_deg", ParamType::real, "deg", {90.0, 160.0}, 124.0, 124.0, 124.0,
      "HAZCAM square field of view across the detector, equidistant fish-eye (124 degrees)"),
  row(kCam, "camera.hazcam_baseline_m", ParamType::real, "m", {0.05, 0.5}, 0.10, 0.10, 0.10,
      "HAZCAM stereo baseline, both pairs"),
  row(kCam, "camera.front_hazcam_x_m", ParamType::real, "m", {0.0, 1.5}, 0.5, 0.5, 0.5,
      "front HAZCAM optical centres, rover-frame x"),
  row(kCam, "camera.front_hazcam_height_m", ParamType::real, "m", {0.1, 1.5}, 0.52, 0.52, 0.52,
      "front HAZCAM optical centres above the ground plane"),
  row(kCam, "camera.front_hazcam_tilt_deg", ParamType::real, "deg", {-90.0, 0.0}, -45.0, -45.0, -45.0,
      "front HAZCAM boresight elevation (negative = down), looking forward"),
  row(kCam, "camera.rear_hazcam_x_m", ParamType::real, "m", {-1.5, 0.0}, -0.5, -0.5, -0.5,
      "rear HAZCAM optical centres, rover-frame x"),
  row(kCam, "camera.rear_hazcam_height_m", ParamType::real, "m", {0.1, 1.5}, 0.51, 0.51, 0.51,
      "rear HAZCAM optical centres above the ground plane"),
  row(kCam, "camera.rear_hazcam_tilt_deg", ParamType::real, "deg", {-90.0, 0.0}, -45.0, -45.0, -45.0,
      "rear HAZCAM boresight elevation (negative = down), looking backward"),
  // The stereo pipeline, in the order it runs (paper §5 "Robust Stereo Image Processing").
  row(kNav, "nav.stereo_downsample", ParamType::count, "-", {1.0, 8.0}, 4.0, 4.0, 4.0,
      "box downsampling factor before rectification (4: 1024 to 256 px, Table 3; 1 = off)"),
  row(kNav, "nav.stereo_rectify", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "resample both eyes through the linearized epipolar CAHV pair (needs camera models)"),
  row(kNav, "nav.stereo_gamma", ParamType::real, "-", {0.2, 5.0}, 0.7, 0.7, 0.7,
      "gamma correction out = 255 (in/255)^gamma; < 1 lifts detail out of shadows; 1 = off"),
  row(kNav, "nav.stereo_brightness_match", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "match the right eye's brightness mean and spread to the left's before correlation"),
  row(kNav, "nav.stereo_prefilter", ParamType::count, "-", {0.0, 2.0}, 1.0, 2.0, 1.0,
      "band-pass prefilter: 0 off, 1 x-Sobel (d/dx of a [1 2 1] smoothing), 2 3x3 minus NxN box (Spirit: its rectified fish-eye HAZCAM pairs mismatch half as often in the far field with 2, measured)"),
  row(kNav, "nav.stereo_prefilter_size", ParamType::count, "px", {5.0, 31.0}, 9.0, 9.0, 9.0,
      "side N of the box-difference prefilter's large box (odd)"),
  row(kNav, "nav.stereo_prefilter_cap", ParamType::count, "-", {1.0, 127.0}, 31.0, 31.0, 31.0,
      "prefilter output clamp +-cap (a robust bound on each pixel's part of the SAD)"),
  row(kNav, "nav.stereo_window", ParamType::count, "px", {3.0, 15.0}, 7.0, 7.0, 7.0,
      "SAD correlation window side (odd; paper: 7x7)"),
  row(kNav, "nav.stereo_subpixel", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "parabola through the SAD minimum and its neighbours for sub-pixel disparity"),
  row(kNav, "nav.stereo_filter_border", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "border filter: window or best match off the image, no rectified data, search cut short"),
  row(kNav, "nav.stereo_filter_fixed_mask", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "fixed vehicle mask: pixels where the rover body always appears (per camera)"),
  row(kNav, "nav.stereo_filter_flat", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "flat filter: reject a minimum that shares its value with either neighbour"),
  row(kNav, "nav.stereo_filter_range_edge", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "reject a SAD minimum at an end of the search range (not shown to be a minimum)"),
  row(kNav, "nav.stereo_filter_ambiguity", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "ambiguity: reject when another minimum, not next to the best, is within the margin"),
  row(kNav, "nav.stereo_uniqueness_pct", ParamType::real, "%", {0.0, 100.0}, 10.0, 25.0, 10.0,
      "the second-best disparity (outside the best +-1) must cost more than best x (1 + this)"),
  row(kNav, "nav.stereo_filter_curvature", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "curvature threshold: reject a correlation curve too shallow at its minimum"),
  row(kNav, "nav.stereo_min_curvature", ParamType::count, "SAD", {0.0, 100000.0}, 16.0, 16.0, 16.0,
      "least SAD curvature C(d-1) - 2C(d) + C(d+1) at the minimum"),
  row(kNav, "nav.stereo_filter_lrlos", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "left-right line of sight: the right eye's best match must point back"),
  row(kNav, "nav.stereo_lrlos_tolerance_px", ParamType::count, "px", {0.0, 8.0}, 1.0, 1.0, 1.0,
      "largest left-right disagreement of the integer disparities"),
  row(kNav, "nav.stereo_filter_overhang", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "overhang filter: reject ranges that loom back toward the rover over those below them"),
  row(kNav, "nav.stereo_overhang_fraction", ParamType::real, "-", {0.0, 0.9}, 0.15, 0.15, 0.15,
      "a range this fraction closer than the nearest kept ranges below it is an overhang"),
  row(kNav, "nav.stereo_overhang_support_px", ParamType::count, "px", {1.0, 32.0}, 4.0, 4.0, 4.0,
      "how many kept pixels below (same column, nearest first) an overhang is judged against"),
  row(kNav, "nav.stereo_filter_blob", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "blob filter: reject small disconnected regions of disparity"),
  row(kNav, "nav.stereo_blob_min_px", ParamType::count, "px", {1.0, 10000.0}, 30.0, 30.0, 30.0,
      "regions smaller than this many pixels are removed"),
  row(kNav, "nav.stereo_blob_step_px", ParamType::real, "px", {0.0, 8.0}, 1.0, 1.0, 1.0,
      "neighbours whose disparities differ by at most this are one region"),
  row(kNav, "nav.stereo_filter_moving_mask", ParamType::flag, "-", {0.0, 1.0}, 1.0, 1.0, 1.0,
      "moving vehicle mask: reject 3-D points inside the wheels' swept volume"),
};
// clang-format on

}  // namespace

std::span<const ParamInfo> camera_params() noexcept { return kRows; }

}  // namespace mer::platform
