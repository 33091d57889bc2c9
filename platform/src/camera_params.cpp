// The registry block of the cameras and the stereo pipeline: the rover's three stereo pairs'
// geometry (camera.*, read by camera_rig.cpp) and every switch and threshold of the stereo
// pipeline (nav.stereo_*, read by autonomy's StereoParams::from). One self-contained table: it
// moves into the layered registry as it is. Both profiles carry the same values (the two rovers'
// cameras are identical; which pair autonav uses is nav.autonav_camera, in registry.cpp).
//
// The camera geometry follows Maki et al. 2003 (JGR 108(E12) 8071) and the paper: NAVCAM 45°
// square field of view, 0.82 mrad/px, 20 cm baseline on the pan/tilt mast about 1.5 m above the
// ground; HAZCAM 124° fish-eye, 2.1 mrad/px at the centre, 10 cm baseline, body-mounted front and
// rear about half a metre up and pointed down; 1024 × 1024 detectors. Mount positions and tilts
// are this model's choices (platform/README.md, "The rover's cameras"), not flight calibrations.
#include <array>

#include "registry_rows.hpp"

namespace mer::platform::detail {

namespace {

using kernel::ParamType;
using Row = ParamRow;
constexpr ParamGroup kCam = ParamGroup::camera;
constexpr ParamGroup kNav = ParamGroup::nav;

// clang-format off
constexpr std::array<Row, kCameraParamRowCount> kRows = {{
  // The detectors and the NAVCAM pair on the mast.
  Row{"camera.sensor_px", kCam, ParamType::count, "px", 64.0, 4096.0, 1024.0, 1024.0, 1024.0,
      "detector size of every engineering camera, square (Maki et al. 2003: 1024 x 1024)"},
  Row{"camera.navcam_fov_deg", kCam, ParamType::real, "deg", 20.0, 90.0, 45.0, 45.0, 45.0,
      "NAVCAM square field of view across the detector (paper: 45 degrees)"},
  Row{"camera.navcam_baseline_m", kCam, ParamType::real, "m", 0.05, 1.0, 0.20, 0.20, 0.20,
      "NAVCAM stereo baseline, left to right optical centre"},
  Row{"camera.navcam_mast_x_m", kCam, ParamType::real, "m", -1.0, 1.0, 0.35, 0.35, 0.35,
      "mast pan axis, rover-frame x (forward of the middle wheels)"},
  Row{"camera.navcam_mast_y_m", kCam, ParamType::real, "m", -1.0, 1.0, 0.0, 0.0, 0.0,
      "mast pan axis, rover-frame y (left)"},
  Row{"camera.navcam_height_m", kCam, ParamType::real, "m", 0.5, 2.5, 1.5, 1.5, 1.5,
      "NAVCAM optical centres (on the tilt axis) above the ground plane of the rover frame"},
  Row{"camera.navcam_pan_deg", kCam, ParamType::real, "deg", -180.0, 180.0, 0.0, 0.0, 0.0,
      "mast pan: azimuth of the NAVCAM boresight from rover +x, counter-clockwise"},
  Row{"camera.navcam_tilt_deg", kCam, ParamType::real, "deg", -90.0, 45.0, -30.0, -30.0, -30.0,
      "mast tilt: boresight elevation (negative = below the horizon; -30 sees 1.2 to 10 m)"},
  // The HAZCAM pairs on the body.
  Row{"camera.hazcam_fov_deg", kCam, ParamType::real, "deg", 90.0, 160.0, 124.0, 124.0, 124.0,
      "HAZCAM square field of view across the detector, equidistant fish-eye (124 degrees)"},
  Row{"camera.hazcam_baseline_m", kCam, ParamType::real, "m", 0.05, 0.5, 0.10, 0.10, 0.10,
      "HAZCAM stereo baseline, both pairs"},
  Row{"camera.front_hazcam_x_m", kCam, ParamType::real, "m", 0.0, 1.5, 0.5, 0.5, 0.5,
      "front HAZCAM optical centres, rover-frame x"},
  Row{"camera.front_hazcam_height_m", kCam, ParamType::real, "m", 0.1, 1.5, 0.52, 0.52, 0.52,
      "front HAZCAM optical centres above the ground plane"},
  Row{"camera.front_hazcam_tilt_deg", kCam, ParamType::real, "deg", -90.0, 0.0, -45.0, -45.0, -45.0,
      "front HAZCAM boresight elevation (negative = down), looking forward"},
  Row{"camera.rear_hazcam_x_m", kCam, ParamType::real, "m", -1.5, 0.0, -0.5, -0.5, -0.5,
      "rear HAZCAM optical centres, rover-frame x"},
  Row{"camera.rear_hazcam_height_m", kCam, ParamType::real, "m", 0.1, 1.5, 0.51, 0.51, 0.51,
      "rear HAZCAM optical centres above the ground plane"},
  Row{"camera.rear_hazcam_tilt_deg", kCam, ParamType::real, "deg", -90.0, 0.0, -45.0, -45.0, -45.0,
      "rear HAZCAM boresight elevation (negative = down), looking backward"},
  // The stereo pipeline, in the order it runs (paper §5 "Robust Stereo Image Processing").
  Row{"nav.stereo_downsample", kNav, ParamType::count, "-", 1.0, 8.0, 4.0, 4.0, 4.0,
      "box downsampling factor before rectification (4: 1024 to 256 px, Table 3; 1 = off)"},
  Row{"nav.stereo_rectify", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "resample both eyes through the linearized epipolar CAHV pair (needs camera models)"},
  Row{"nav.stereo_gamma", kNav, ParamType::real, "-", 0.2, 5.0, 0.7, 0.7, 0.7,
      "gamma correction out = 255 (in/255)^gamma; < 1 lifts detail out of shadows; 1 = off"},
  Row{"nav.stereo_brightness_match", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "match the right eye's brightness mean and spread to the left's before correlation"},
  Row{"nav.stereo_prefilter", kNav, ParamType::count, "-", 0.0, 2.0, 1.0, 1.0, 1.0,
      "band-pass prefilter: 0 off, 1 x-Sobel (d/dx of a [1 2 1] smoothing), 2 3x3 minus NxN box"},
  Row{"nav.stereo_prefilter_size", kNav, ParamType::count, "px", 5.0, 31.0, 9.0, 9.0, 9.0,
      "side N of the box-difference prefilter's large box (odd)"},
  Row{"nav.stereo_prefilter_cap", kNav, ParamType::count, "-", 1.0, 127.0, 31.0, 31.0, 31.0,
      "prefilter output clamp +-cap (a robust bound on each pixel's part of the SAD)"},
  Row{"nav.stereo_window", kNav, ParamType::count, "px", 3.0, 15.0, 7.0, 7.0, 7.0,
      "SAD correlation window side (odd; paper: 7x7)"},
  Row{"nav.stereo_subpixel", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "parabola through the SAD minimum and its neighbours for sub-pixel disparity"},
  Row{"nav.stereo_filter_border", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "border filter: window or best match off the image, no rectified data, search cut short"},
  Row{"nav.stereo_filter_fixed_mask", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "fixed vehicle mask: pixels where the rover body always appears (per camera)"},
  Row{"nav.stereo_filter_flat", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "flat filter: reject a minimum that shares its value with either neighbour"},
  Row{"nav.stereo_filter_range_edge", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "reject a SAD minimum at an end of the search range (not shown to be a minimum)"},
  Row{"nav.stereo_filter_ambiguity", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "ambiguity: reject when another minimum, not next to the best, is within the margin"},
  Row{"nav.stereo_uniqueness_pct", kNav, ParamType::real, "%", 0.0, 100.0, 10.0, 10.0, 10.0,
      "the second-best disparity (outside the best +-1) must cost more than best x (1 + this)"},
  Row{"nav.stereo_filter_curvature", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "curvature threshold: reject a correlation curve too shallow at its minimum"},
  Row{"nav.stereo_min_curvature", kNav, ParamType::count, "SAD", 0.0, 100000.0, 16.0, 16.0, 16.0,
      "least SAD curvature C(d-1) - 2C(d) + C(d+1) at the minimum"},
  Row{"nav.stereo_filter_lrlos", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "left-right line of sight: the right eye's best match must point back"},
  Row{"nav.stereo_lrlos_tolerance_px", kNav, ParamType::count, "px", 0.0, 8.0, 1.0, 1.0, 1.0,
      "largest left-right disagreement of the integer disparities"},
  Row{"nav.stereo_filter_overhang", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "overhang filter: reject ranges that loom back toward the rover over those below them"},
  Row{"nav.stereo_overhang_fraction", kNav, ParamType::real, "-", 0.0, 0.9, 0.15, 0.15, 0.15,
      "a range this fraction closer than the nearest kept ranges below it is an overhang"},
  Row{"nav.stereo_overhang_support_px", kNav, ParamType::count, "px", 1.0, 32.0, 4.0, 4.0, 4.0,
      "how many kept pixels below (same column, nearest first) an overhang is judged against"},
  Row{"nav.stereo_filter_blob", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "blob filter: reject small disconnected regions of disparity"},
  Row{"nav.stereo_blob_min_px", kNav, ParamType::count, "px", 1.0, 10000.0, 30.0, 30.0, 30.0,
      "regions smaller than this many pixels are removed"},
  Row{"nav.stereo_blob_step_px", kNav, ParamType::real, "px", 0.0, 8.0, 1.0, 1.0, 1.0,
      "neighbours whose disparities differ by at most this are one region"},
  Row{"nav.stereo_filter_moving_mask", kNav, ParamType::flag, "-", 0.0, 1.0, 1.0, 1.0, 1.0,
      "moving vehicle mask: reject 3-D points inside the wheels' swept volume"},
}};
// clang-format on

}  // namespace

std::span<const ParamRow> camera_param_rows() noexcept { return kRows; }

}  // namespace mer::platform::detail
