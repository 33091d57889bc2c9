// The simulated camera device (sim_camera.hpp).
#include "mer/sim/sim_camera.hpp"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <string>

namespace mer::sim {

namespace {

std::size_t area(const platform::StereoRequest& r) noexcept {
  return static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
}

bool fits(const platform::StereoRequest& r, const platform::ImageBuffer& b) noexcept {
  return r.width > 0 && r.height > 0 && r.width <= b.capacity_width && r.height <= b.capacity_height &&
         b.pixels.size() >= area(r);
}

void shape(const platform::StereoRequest& r, platform::ImageBuffer& b) noexcept {
  b.width = r.width;
  b.height = r.height;
  b.stride = r.width;
}

void copy_into(const platform::GrayImage& image, platform::ImageBuffer& b) {
  std::copy_n(image.data(), image.size(), b.pixels.begin());
}

platform::GrayImage copy_of(const platform::ImageBuffer& b) {
  platform::GrayImage out(b.width, b.height);
  for (int y = 0; y < b.height; ++y) {
    const std::uint8_t* row = b.pixels.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(b.stride);
    std::copy_n(row, static_cast<std::size_t>(b.width), out.row(y));
  }
  return out;
}

}  // namespace

RoverScene rover_scene(const TrueRoverState& truth) {
  math::Pose3 X_WR = math::Pose3::Identity();
  X_WR.linear() = math::Quat(truth.q_WR[0], truth.q_WR[1], truth.q_WR[2], truth.q_WR[3]).normalized().toRotationMatrix();
  X_WR.translation() = math::Vec3(truth.p_WR[0], truth.p_WR[1], truth.p_WR[2]);
  RoverScene scene = rover_scene_at_rest(X_WR, truth.steer_rad);
  // The wheels where the physics has them (the rocker and bogie turn about the axles' direction,
  // so the axles stay as the steering sets them).
  for (std::size_t k = 0; k < scene.wheels.size(); ++k) {
    const auto& c = truth.wheel_centre_W[k];
    scene.wheels[k].p_W = math::Vec3(c[0], c[1], c[2]);
  }
  return scene;
}

struct SimCameraDevice::World {
  SimCameraScene scene;
  Renderer renderer;
  std::array<platform::StereoRig, platform::kCameraCount> rigs;
  platform::MastPointing mast;
  RenderedImage left;
  RenderedImage right;

  World(SimCameraScene s, std::uint64_t seed) : scene(std::move(s)), renderer(*scene.world, seed) {}
};

SimCameraDevice::SimCameraDevice() = default;
SimCameraDevice::SimCameraDevice(SimCameraDevice&& other) noexcept = default;
SimCameraDevice& SimCameraDevice::operator=(SimCameraDevice&& other) noexcept = default;
SimCameraDevice::~SimCameraDevice() = default;

tl::expected<std::unique_ptr<SimCameraDevice>, std::string> SimCameraDevice::create(SimCameraScene scene,
                                                                                  const platform::ParamSet& params,
                                                                                  std::uint64_t seed) {
  if (scene.world == nullptr || !scene.rover) return tl::unexpected(std::string("camera device: no world to render"));
  auto device = std::make_unique<SimCameraDevice>();
  device->world_ = std::make_unique<World>(std::move(scene), seed);
  for (std::size_t k = 0; k < platform::kCameraCount; ++k) {
    const auto id = static_cast<platform::CameraId>(k);
    auto rig = platform::rover_stereo_rig(id, params);
    if (!rig) {
      constexpr std::array<const char*, platform::kCameraCount> kNames = {"NAVCAM", "front HAZCAM", "rear HAZCAM"};
      return tl::unexpected("camera device: the " + std::string(kNames[k]) +
                            " pair cannot be built: " + std::string(platform::name(rig.error())));
    }
    device->world_->rigs[k] = *std::move(rig);
  }
  device->world_->mast = platform::MastPointing{math::deg_to_rad(params.get("camera.navcam_pan_deg")),
                                                math::deg_to_rad(params.get("camera.navcam_tilt_deg"))};
  return device;
}

tl::expected<platform::StereoFrame, platform::CameraDeviceError> SimCameraDevice::acquire(
    const platform::StereoRequest& request, platform::ImageBuffer& left, platform::ImageBuffer& right) {
  const std::size_t cam = platform::index(request.camera);
  requests_.push_back(Request{request.t_s, request.camera});
  if (cam >= platform::kCameraCount || faults_.no_response[cam]) {
    return tl::unexpected(platform::CameraDeviceError::no_response);
  }
  if (!fits(request, left) || !fits(request, right)) {
    return tl::unexpected(platform::CameraDeviceError::bad_request);
  }
  platform::StereoFrame frame;
  frame.exposure_s = kExposure_s;
  frame.pose_source.t_s = request.t_s;
  std::optional<std::array<platform::CameraModel, 2>> models;
  if (world_) {
    World& w = *world_;
    const platform::StereoRig& rig = w.rigs[cam];
    // The detector is read out binned to the requested size, which must divide it.
    const int sensor = rig.left.width_px;
    if (request.width != request.height || sensor % request.width != 0) {
      return tl::unexpected(platform::CameraDeviceError::bad_request);
    }
    const int factor = sensor / request.width;
    const auto ml = platform::downsample(rig.left, factor);
    const auto mr = platform::downsample(rig.right, factor);
    if (!ml || !mr) return tl::unexpected(platform::CameraDeviceError::bad_request);
    const RoverScene scene = rover_scene(w.scene.rover());
    const math::Vec3 sun = sun_direction_W(w.scene.sol_start_h + request.t_s / 3600.0, w.scene.sun);
    const auto t0 = std::chrono::steady_clock::now();
    const bool ok = w.renderer.render(*ml, scene, sun, 2 * frames_, w.left).has_value() &&
                    w.renderer.render(*mr, scene, sun, 2 * frames_ + 1, w.right).has_value();
    render_wall_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!ok) return tl::unexpected(platform::CameraDeviceError::no_response);
    shape(request, left);
    shape(request, right);
    copy_into(w.left.image, left);
    copy_into(w.right.image, right);
    if (request.camera == platform::CameraId::navcam) frame.pose_source.mast = w.mast;
    models = std::array<platform::CameraModel, 2>{*ml, *mr};
  } else {
    shape(request, left);
    shape(request, right);
    std::fill_n(left.pixels.begin(), area(request), kGrey);
    std::fill_n(right.pixels.begin(), area(request), kGrey);
    if (request.camera == platform::CameraId::navcam) frame.pose_source.mast = platform::MastPointing{};
  }
  frame.left_crc32 = platform::frame_crc32(left.view());
  frame.right_crc32 = platform::frame_crc32(right.view());
  if (recording_ && models) {
    saved_.push_back(SavedPair{request.camera, request.t_s, copy_of(left), copy_of(right), (*models)[0], (*models)[1]});
  }
  if (faults_.corrupt[cam]) left.pixels[0] ^= 0x01U;  // corrupted after the readout's CRC
  ++frames_;
  return frame;
}

}  // namespace mer::sim
