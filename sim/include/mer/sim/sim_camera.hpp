// sim_camera.hpp — the simulated camera device below platform/camera.hpp: the three stereo pairs
// (NAVCAM, front and rear HAZCAM) and the camera faults of SPEC.md (camera_fail: the camera does
// not answer; image_corrupt: a frame is corrupted after the readout computed its CRC, so IMG's
// check catches it).
//
// With a world (the constructor taking a SimCameraScene) every frame is rendered by the CPU ray
// caster (renderer.hpp) through the pair's real geometry (platform::rover_stereo_rig from the
// registry's camera.* rows, downsampled from the 1024² detector to the requested size, which must
// divide it), from the rover's true state at the exposure (wheels at their steering angles), under
// the sun of the local solar time, with read noise drawn from the scenario's seed and the frame
// count: the same sol gives the same bytes. The NAVCAM reports the mast pointing it was rendered
// with (camera.navcam_pan_deg / camera.navcam_tilt_deg: the mast does not move in the simulator).
// Without a world (the default constructor, for component tests) every frame is a uniform
// mid-grey (value 128). Exposure time is a fixed 10 ms either way.
//
//   mer::sim::SimCameraDevice camera(scene, params, seed);
//   camera.faults().no_response[index(platform::CameraId::navcam)] = true;   // camera_fail
//   auto fsw = platform::FlightSoftware::create(config, navigator, camera);
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "mer/platform/camera.hpp"
#include "mer/platform/camera_rig.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/renderer.hpp"
#include "mer/sim/rover_model.hpp"
#include "mer/sim/world_index.hpp"

namespace mer::sim {

struct CameraFaults {
  std::array<bool, platform::kCameraCount> no_response{};  // camera_fail
  std::array<bool, platform::kCameraCount> corrupt{};      // image_corrupt
};

// What the cameras look at: the world, the rover's true state now, and the clock of the sol.
struct SimCameraScene {
  const WorldIndex* world = nullptr;           // outlives the device
  std::function<TrueRoverState()> rover;       // the simulator's truth at the exposure
  double sol_start_h = 11.0;                   // local solar time at t = 0
  SunSpec sun{};
};

// One delivered pair as the device rendered it (kept when recording: `rover drive --save-images`).
struct SavedPair {
  platform::CameraId camera = platform::CameraId::navcam;
  double t_s = 0.0;
  platform::GrayImage left;
  platform::GrayImage right;
  platform::CameraModel left_model;   // rover frame, at the image's size
  platform::CameraModel right_model;
};

// A rover scene from the simulator's true state (wheel centres, steering angles).
[[nodiscard]] RoverScene rover_scene(const TrueRoverState& truth);

class SimCameraDevice final : public platform::CameraDevice {
 public:
  static constexpr double kExposure_s = 0.01;
  static constexpr std::uint8_t kGrey = 128;

  SimCameraDevice();  // no world: grey frames
  // Errors: a camera's rig cannot be built from params (named).
  [[nodiscard]] static tl::expected<std::unique_ptr<SimCameraDevice>, std::string> create(
      SimCameraScene scene, const platform::ParamSet& params, std::uint64_t seed);
  SimCameraDevice(SimCameraDevice&& other) noexcept;
  SimCameraDevice& operator=(SimCameraDevice&& other) noexcept;
  ~SimCameraDevice() override;

  [[nodiscard]] tl::expected<platform::StereoFrame, platform::CameraDeviceError> acquire(
      const platform::StereoRequest& request, platform::ImageBuffer& left,
      platform::ImageBuffer& right) override;

  [[nodiscard]] CameraFaults& faults() noexcept { return faults_; }
  [[nodiscard]] std::uint64_t frames() const noexcept { return frames_; }  // pairs delivered
  // Every request that reached the device (delivered or not): when and which pair.
  struct Request {
    double t_s = 0.0;
    platform::CameraId camera = platform::CameraId::navcam;
  };
  [[nodiscard]] const std::vector<Request>& requests() const noexcept { return requests_; }

  // Keeps a copy of every delivered pair (before any corruption) with its models.
  void record(bool on) noexcept { recording_ = on; }
  [[nodiscard]] const std::vector<SavedPair>& saved() const noexcept { return saved_; }
  // Wall time spent rendering, s.
  [[nodiscard]] double render_wall_s() const noexcept { return render_wall_s_; }

 private:
  struct World;
  std::unique_ptr<World> world_;
  CameraFaults faults_{};
  std::uint64_t frames_ = 0;
  std::vector<Request> requests_;
  bool recording_ = false;
  std::vector<SavedPair> saved_;
  double render_wall_s_ = 0.0;
};

}  // namespace mer::sim
