// renderer.hpp — the simulator's cameras: a deterministic CPU ray caster that renders what a
// CAHV/CAHVOR/CAHVORE camera on the rover sees of the simulated world (issue 9, part B).
//
// One ray per pixel, through the camera model itself (platform::unproject, distortion included;
// the rays are cached per model, so a body-fixed camera pays for the inverse lens once), cast
// against:
//   terrain  the height field as Bullet triangulates it (two triangles a cell, world_index.hpp):
//            WorldIndex::for_each_tile_along walks the tiles, a tile the ray passes above is
//            skipped on its height bounds, then the cells inside the tile, two ray–triangle tests
//            a cell whose height range the ray crosses;
//   rocks    the convex hulls of rock_shape.hpp (the solids Bullet and FCL use): ray–hull by
//            clipping the ray against each face plane; dome rocks are shaded with the smooth
//            normal of their ellipsoid. Which rocks a pixel can meet is decided once per image:
//            every rock near the camera (WorldIndex::rocks_in_disc) is tested by its bounding
//            sphere against the cone of the whole image, then of 32×32-pixel super-blocks, then
//            of their 8×8-pixel blocks (a conservative binning: each pixel tests the rocks of its
//            block, in index order, so the nearest hit is the one a test of every rock finds);
//   rover    what a HAZCAM sees of the vehicle: the six wheels (25 cm × 16 cm cylinders) at their
//            current positions and steering angles, the stowed arm (IDD) across the front and the
//            solar panel's edge over the rear (RoverScene).
// Shading: Lambert under a sun placed from the local solar time and the site's latitude
// (sun_direction_W), a sky-light ambient term, and cast shadows of the rocks (a shadow ray from
// every lit ground or rock point, against the rocks whose shadow can reach it). Albedo is a
// band-limited texture fixed to the ground (value noise, six octaves from 2 cm to 64 cm; each
// octave fades out where it is finer than twice the pixel's footprint, so nothing aliases and
// both eyes see the same surface). Then sensor read noise (Gaussian, σ = noise_dn, drawn from a
// counter-based hash of the seed, the frame key and the pixel: order-free and deterministic) and
// 8-bit quantization. The sky is a smooth gradient (MER masks it; it gives no matches).
//
// Not modelled, on purpose or not yet: the rover's own shadow, terrain self-shadowing (shadows of
// hills), the mast and the rest of the body, vignetting, interreflection, exposure control.
//
// Outputs per pixel besides the image: the true range along the ray (NaN for sky) and what the
// ray hit, so tests can compare stereo against truth and check that no point is on the rover.
//
//   const mer::sim::WorldIndex world(terrain);
//   mer::sim::Renderer renderer(world, seed);
//   mer::sim::RenderedImage left;
//   auto ok = renderer.render(model_R, mer::sim::rover_scene_at_rest(X_WR), sun_W, frame_key, left);
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include <tl/expected.hpp>

#include "mer/platform/camera_model.hpp"
#include "mer/platform/image.hpp"
#include "mer/platform/math.hpp"
#include "mer/sim/world_index.hpp"

namespace mer::sim {

// Where the site is on Mars and the season: what places the sun.
struct SunSpec {
  double latitude_rad = -0.2543;   // Gusev crater, 14.57° S (Meridiani: −1.95°)
  double declination_rad = 0.0;    // the sun's declination (0 at the equinoxes; ±25.2° at most)
};

// The unit vector toward the sun in the site frame (x north, y west, z up; kernel/types.hpp) at a
// local solar time in hours (12 = noon). Below the horizon it points below it (z < 0).
[[nodiscard]] math::Vec3 sun_direction_W(double local_solar_time_h, const SunSpec& spec = {});

// One wheel as the cameras see it: its centre and its spin axis, in the world frame.
struct WheelPose {
  math::Vec3 p_W = math::Vec3::Zero();
  math::Vec3 axle_W = math::Vec3::UnitY();  // unit
};

// The rover as the cameras see it.
struct RoverScene {
  math::Pose3 X_WR = math::Pose3::Identity();  // the rover frame (rover_dimensions.hpp) in W
  std::array<WheelPose, 6> wheels{};           // lf lm lr rf rm rr
  bool visible = true;                         // false: render the world without the rover
};

// The wheels where they sit on flat ground (rover_dimensions.hpp), each corner wheel steered by
// steer_rad (lf lr rf rr, + = left), for a rover at X_WR.
[[nodiscard]] RoverScene rover_scene_at_rest(const math::Pose3& X_WR,
                                             const std::array<double, 4>& steer_rad = {});

// The rover's fixed parts in the rover frame (boxes: centre, half extents), as rendered.
// The stowed IDD lies folded under the front of the deck, below and just ahead of the front
// HAZCAMs (x 0.5 m, 0.52 m up, looking 45° down): seen from them it fills the bottom of the
// image (rays more than ~70° below the horizon, which meet the ground nearer than 0.2 m), so
// Spirit's 0.3–5.0 m stereo range (Table 3) stays in view while the fixed vehicle mask has the
// lower band of the image to remove (Table 3: 184 of 256 rows useful, front).
struct RoverBox {
  math::Vec3 centre_R = math::Vec3::Zero();
  math::Vec3 half_R = math::Vec3::Zero();
};
[[nodiscard]] inline RoverBox stowed_arm() { return {{0.47, 0.0, 0.31}, {0.04, 0.20, 0.025}}; }
[[nodiscard]] inline RoverBox solar_panel() { return {{-0.30, 0.0, 0.615}, {0.62, 0.70, 0.015}}; }

// The rover's fixed parts (the stowed arm and the solar panel above) as a camera sees them: 255
// where the pixel's ray meets one, whatever stands in front of it (a wheel that moves), else 0.
// The geometry the fixed vehicle mask tables are generated from (vehicle_masks.hpp). model_R: any
// CAHV-family model in the rover frame. Errors: the model does not validate, or a pixel has no ray.
[[nodiscard]] tl::expected<platform::GrayImage, platform::CameraError> fixed_parts_view(
    const platform::CameraModel& model_R);

// What a pixel's ray met first.
enum class Surface : std::uint8_t { sky, ground, rock, wheel, arm, panel };
inline constexpr std::size_t kSurfaceCount = 6;
[[nodiscard]] constexpr bool is_rover(Surface s) noexcept {
  switch (s) {
    case Surface::sky:
    case Surface::ground:
    case Surface::rock: return false;
    case Surface::wheel:
    case Surface::arm:
    case Surface::panel: return true;
  }
  return false;
}

struct RenderSettings {
  double ambient = 0.28;         // sky light, as a fraction of full sun on a surface facing it
  double exposure_dn = 235.0;    // DN of an albedo-1 surface facing the sun, before noise
  double noise_dn = 1.0;         // read noise σ (research notes §5.1: 1–2 DN)
  double max_range_m = 40.0;     // rays stop here (sky beyond)
  double rock_range_m = 30.0;    // rocks farther than this from the camera are not drawn
  bool shadows = true;
  bool noise = true;
};

// One rendered eye.
struct RenderedImage {
  platform::GrayImage image;
  std::vector<float> range_m;      // per pixel, along the ray from its origin; NaN: sky
  std::vector<Surface> surface;    // per pixel
  [[nodiscard]] std::size_t pixel(int x, int y) const noexcept {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width()) + static_cast<std::size_t>(x);
  }
};

class Renderer {
 public:
  // Precondition: world (and its terrain) outlive the renderer. The seed fixes the ground's
  // texture and the sensor noise (take it from the scenario).
  Renderer(const WorldIndex& world, std::uint64_t seed, const RenderSettings& settings = {});
  Renderer(Renderer&& other) noexcept;
  Renderer& operator=(Renderer&& other) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();

  // Renders the camera `model_R` (any CAHV-family model, in the rover frame, at the size to
  // render) of a rover placed as `scene` says, under the sun `sun_W` (unit, world frame).
  // frame_key makes each exposure's noise its own (the same key gives the same bits). Errors:
  // the model does not validate, or a pixel has no ray.
  // Not const: it fills the ray cache and the per-frame buffers.
  // cppcheck-suppress functionConst
  [[nodiscard]] tl::expected<void, platform::CameraError> render(const platform::CameraModel& model_R,
                                                                 const RoverScene& scene,
                                                                 const math::Vec3& sun_W,
                                                                 std::uint64_t frame_key, RenderedImage& out);

  [[nodiscard]] const RenderSettings& settings() const noexcept;

 private:
  struct State;
  struct Frame;
  std::unique_ptr<State> state_;
};

}  // namespace mer::sim
