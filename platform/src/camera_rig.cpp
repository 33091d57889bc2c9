// The rover's stereo pairs (camera_rig.hpp): mounts from the registry's camera.* parameters,
// CAHVOR/CAHVORE models by the documented construction, Table 3's fixed masks, the wheels' swept
// volumes.
#include "mer/platform/camera_rig.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mer::platform {

namespace {

using math::Vec3;

tl::unexpected<CameraError> fail(CameraError e) { return tl::unexpected(e); }

// χ'(θ) of the fish-eye lens (equidistant L = 0, or the general linearity mapping).
double fisheye_image_radius(const Lens& lens, double theta) {
  double chi = theta;
  if (lens.linearity > 1e-12) chi = std::tan(lens.linearity * theta) / lens.linearity;
  if (lens.linearity < -1e-12) chi = std::sin(lens.linearity * theta) / lens.linearity;
  const double c2 = chi * chi;
  return chi * (1.0 + lens.r.x() + lens.r.y() * c2 + lens.r.z() * c2 * c2);
}

// One eye of a stereo bar centred at `centre`: offset along the bar's y axis (+ = left).
CameraMount eye(const Vec3& centre, const math::Quat& q, double offset_m) {
  return CameraMount{centre + q * Vec3{0.0, offset_m, 0.0}, q};
}

}  // namespace

Lens navcam_lens(const ParamSet& params) {
  Lens lens;
  lens.kind = LensKind::perspective;
  lens.fov_rad = math::deg_to_rad(params.get("camera.navcam_fov_deg"));
  lens.sensor_px = static_cast<int>(params.get("camera.sensor_px"));
  lens.r = Vec3{0.00096, -0.002183, 0.018547};  // the MER NAVCAM calibration's R
  return lens;
}

Lens hazcam_lens(const ParamSet& params) {
  Lens lens;
  lens.kind = LensKind::fisheye;
  lens.fov_rad = math::deg_to_rad(params.get("camera.hazcam_fov_deg"));
  lens.sensor_px = static_cast<int>(params.get("camera.sensor_px"));
  lens.r = Vec3{-0.002, 0.01, -0.003};
  lens.e = Vec3{0.002, 0.004, -0.001};
  lens.linearity = 0.0;
  return lens;
}

tl::expected<CameraModel, CameraError> make_camera_model(const CameraMount& mount, const Lens& lens) {
  if (!mount.p_RK.allFinite() || !mount.q_RK.coeffs().allFinite() || !std::isfinite(lens.fov_rad) ||
      !lens.r.allFinite() || !lens.e.allFinite() || !std::isfinite(lens.linearity)) {
    return fail(CameraError::non_finite);
  }
  if (lens.sensor_px < 2) return fail(CameraError::bad_size);
  if (!(lens.fov_rad > 0.0 && lens.fov_rad < math::kPi)) return fail(CameraError::degenerate);
  if (!(std::abs(mount.q_RK.norm() - 1.0) < 1e-6)) return fail(CameraError::degenerate);
  const math::Quat q = mount.q_RK.normalized();
  const Vec3 a = q * Vec3::UnitX();
  const Vec3 h_unit = -(q * Vec3::UnitY());
  const Vec3 v_unit = -(q * Vec3::UnitZ());
  const auto n = static_cast<double>(lens.sensor_px);
  const double centre = 0.5 * (n - 1.0);
  const double half = 0.5 * lens.fov_rad;
  double edge = 0.0;  // the lens's χ' at half the field of view
  switch (lens.kind) {
    case LensKind::perspective: {
      if (!(half < math::kHalfPi - 1e-6)) return fail(CameraError::degenerate);
      const double t = std::tan(half);
      edge = t * (1.0 + lens.r.x() + lens.r.y() * t * t + lens.r.z() * t * t * t * t);
      break;
    }
    case LensKind::fisheye: edge = fisheye_image_radius(lens, half); break;
  }
  if (!(edge > 0.0) || !std::isfinite(edge)) return fail(CameraError::degenerate);
  const double f = 0.5 * n / edge;
  const Vec3 h = f * h_unit + centre * a;
  const Vec3 v = f * v_unit + centre * a;
  CameraModel model;
  model.width_px = lens.sensor_px;
  model.height_px = lens.sensor_px;
  switch (lens.kind) {
    case LensKind::perspective: model.geometry = Cahvor{mount.p_RK, a, h, v, a, lens.r}; break;
    case LensKind::fisheye:
      model.geometry = Cahvore{mount.p_RK, a, h, v, a, lens.r, lens.e, lens.linearity};
      break;
  }
  if (auto ok = validate(model); !ok) return fail(ok.error());
  // The field of view must really land on the detector edge: the lens mapping is monotone there.
  const auto edge_ray = unproject(model, math::Vec2{0.0, centre});
  if (!edge_ray) return fail(edge_ray.error());
  return model;
}

tl::expected<StereoRig, CameraError> rover_stereo_rig(CameraId camera, const ParamSet& params) {
  return rover_stereo_rig(camera, params,
                          MastPointing{math::deg_to_rad(params.get("camera.navcam_pan_deg")),
                                       math::deg_to_rad(params.get("camera.navcam_tilt_deg"))});
}

tl::expected<StereoRig, CameraError> rover_stereo_rig(CameraId camera, const ParamSet& params,
                                                      MastPointing pointing) {
  if (!std::isfinite(pointing.pan_rad) || !std::isfinite(pointing.tilt_rad)) {
    return fail(CameraError::non_finite);
  }
  Vec3 centre = Vec3::Zero();
  math::Quat q = math::Quat::Identity();
  double baseline = 0.0;
  Lens lens;
  switch (camera) {
    case CameraId::navcam:
      centre = Vec3{params.get("camera.navcam_mast_x_m"), params.get("camera.navcam_mast_y_m"),
                    params.get("camera.navcam_height_m")};
      q = math::from_heading_pitch_roll(pointing.pan_rad, -pointing.tilt_rad, 0.0);
      baseline = params.get("camera.navcam_baseline_m");
      lens = navcam_lens(params);
      break;
    case CameraId::front_hazcam:
      centre = Vec3{params.get("camera.front_hazcam_x_m"), 0.0,
                    params.get("camera.front_hazcam_height_m")};
      q = math::from_heading_pitch_roll(
          0.0, -math::deg_to_rad(params.get("camera.front_hazcam_tilt_deg")), 0.0);
      baseline = params.get("camera.hazcam_baseline_m");
      lens = hazcam_lens(params);
      break;
    case CameraId::rear_hazcam:
      centre = Vec3{params.get("camera.rear_hazcam_x_m"), 0.0,
                    params.get("camera.rear_hazcam_height_m")};
      q = math::from_heading_pitch_roll(
          math::kPi, -math::deg_to_rad(params.get("camera.rear_hazcam_tilt_deg")), 0.0);
      baseline = params.get("camera.hazcam_baseline_m");
      lens = hazcam_lens(params);
      break;
  }
  StereoRig rig;
  rig.camera = camera;
  rig.baseline_m = baseline;
  rig.left_mount = eye(centre, q, 0.5 * baseline);
  rig.right_mount = eye(centre, q, -0.5 * baseline);
  auto left = make_camera_model(rig.left_mount, lens);
  if (!left) return fail(left.error());
  auto right = make_camera_model(rig.right_mount, lens);
  if (!right) return fail(right.error());
  rig.left = *std::move(left);
  rig.right = *std::move(right);
  return rig;
}

CameraId autonav_camera(const ParamSet& params, bool driving_backward) noexcept {
  if (params.get("nav.autonav_camera") != 0.0) return CameraId::navcam;
  return driving_backward ? CameraId::rear_hazcam : CameraId::front_hazcam;
}

namespace {

// One run of vehicle pixels of a stored mask: row y, columns [x0, x1), at 256².
struct VehicleMaskRun {
  std::uint16_t y, x0, x1;
};

#include "vehicle_mask_table.inc"

constexpr int kMaskTableSize = 256;

}  // namespace

GrayImage fixed_vehicle_mask(CameraId camera, int width, int height) {
  GrayImage table(kMaskTableSize, kMaskTableSize, 0);
  const auto paint = [&](const auto& runs) {
    for (const VehicleMaskRun& run : runs) {
      for (int x = run.x0; std::cmp_less(x, run.x1); ++x) table.at(x, run.y) = 255;
    }
  };
  switch (camera) {
    case CameraId::navcam: paint(kNavcamVehicleRuns); break;
    case CameraId::front_hazcam: paint(kFrontHazcamVehicleRuns); break;
    case CameraId::rear_hazcam: paint(kRearHazcamVehicleRuns); break;
  }
  if (width == kMaskTableSize && height == kMaskTableSize) return table;
  GrayImage mask(std::max(width, 0), std::max(height, 0), 0);
  // Another resolution: each pixel takes the table pixel it falls in (nearest, by its centre).
  for (int y = 0; y < mask.height(); ++y) {
    const int ty = static_cast<int>((2L * y + 1) * kMaskTableSize / (2L * mask.height()));
    for (int x = 0; x < mask.width(); ++x) {
      const int tx = static_cast<int>((2L * x + 1) * kMaskTableSize / (2L * mask.width()));
      mask.at(x, y) = table.at(tx, ty);
    }
  }
  return mask;
}

std::array<WheelSweptVolume, kWheelCount> moving_vehicle_volumes(double margin_m) {
  return swept_wheel_volumes(MobilityGeometry{}, std::max(0.0, margin_m));
}

}  // namespace mer::platform
