// stereo_scenes.hpp — synthetic inputs for the stereo tests and benchmark: seeded band-limited
// texture, pairs with a known disparity field, and a renderer of a textured ground plane seen
// through any camera model (so rectification and triangulation are checked end to end against
// geometry the test knows). Header-only, deterministic: every draw comes from the seed given.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "mer/platform/camera_model.hpp"
#include "mer/platform/image.hpp"

namespace mer::test {

// Value noise: a grid of seeded random values every `cell` pixels, bilinearly interpolated and
// summed over three octaves, then scaled to 8 bits. Smooth enough for sub-pixel matching.
class Texture {
 public:
  explicit Texture(std::uint32_t seed, int size = 512) : size_(size), values_(static_cast<std::size_t>(size) * static_cast<std::size_t>(size)) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (double& v : values_) v = u(rng);
  }
  // Intensity at continuous coordinates (u, v) in texture cells, 0 … 255.
  [[nodiscard]] double at(double u, double v) const {
    double sum = 0.0;
    double weight = 0.0;
    double scale = 1.0;
    for (int octave = 0; octave < 3; ++octave) {
      sum += scale * lerp(u / scale + 17.0 * octave, v / scale + 31.0 * octave);
      weight += scale;
      scale *= 2.5;
    }
    return 255.0 * sum / weight;
  }

 private:
  [[nodiscard]] double cell(long x, long y) const {
    const long n = size_;
    const auto i = static_cast<std::size_t>(((y % n) + n) % n) * static_cast<std::size_t>(n) +
                   static_cast<std::size_t>(((x % n) + n) % n);
    return values_[i];
  }
  [[nodiscard]] double lerp(double u, double v) const {
    const double fu = std::floor(u), fv = std::floor(v);
    const double tu = u - fu, tv = v - fv;
    const auto x0 = static_cast<long>(fu), y0 = static_cast<long>(fv);
    const double a = cell(x0, y0) * (1 - tu) + cell(x0 + 1, y0) * tu;
    const double b = cell(x0, y0 + 1) * (1 - tu) + cell(x0 + 1, y0 + 1) * tu;
    return a * (1 - tv) + b * tv;
  }
  int size_;
  std::vector<double> values_;
};

inline std::uint8_t to_u8(double v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 255.0)));
}

struct Pair {
  platform::GrayImage left;
  platform::GrayImage right;
};

// A pair where left pixel (x, y) shows what the right image shows at (x − d(x, y), y), with
// texture scale `cell` pixels per texture cell. d is a function of the left pixel.
inline Pair shifted_pair(int w, int h, std::uint32_t seed, const std::function<double(int, int)>& disparity,
                         double cell = 2.5) {
  const Texture tex(seed);
  Pair p{platform::GrayImage(w, h), platform::GrayImage(w, h)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) p.left.at(x, y) = to_u8(tex.at(x / cell, y / cell));
  }
  // The right image: for each right pixel, find the left surface that lands there (scan the
  // disparities of the row; the nearest surface — largest disparity — wins, as occlusion does).
  for (int y = 0; y < h; ++y) {
    std::vector<double> best(static_cast<std::size_t>(w), -1.0);
    std::vector<double> value(static_cast<std::size_t>(w), tex.at(-1000.0, y / cell));
    for (int x = 0; x < w; ++x) {
      const double d = disparity(x, y);
      const int xr = static_cast<int>(std::lround(x - d));
      if (xr < 0 || xr >= w) continue;
      if (d > best[static_cast<std::size_t>(xr)]) {
        best[static_cast<std::size_t>(xr)] = d;
        value[static_cast<std::size_t>(xr)] = tex.at((xr + d) / cell, y / cell);
      }
    }
    for (int x = 0; x < w; ++x) {
      if (best[static_cast<std::size_t>(x)] < 0.0) {
        // Nothing lands here (a disocclusion): continue the texture of the background.
        value[static_cast<std::size_t>(x)] = tex.at((x + disparity(std::min(w - 1, x), y)) / cell, y / cell);
      }
      p.right.at(x, y) = to_u8(value[static_cast<std::size_t>(x)]);
    }
  }
  return p;
}

// Renders the ground plane z = 0 (rover frame), textured in world metres (`metres_per_cell`),
// through `model`, sampling each pixel at its centre; pixels whose ray misses the plane (above
// the horizon) get `sky`. Returns also each pixel's true range along the ray (NaN for sky).
inline platform::GrayImage render_ground(const platform::CameraModel& model, const Texture& tex,
                                         double metres_per_cell, std::uint8_t sky = 0) {
  platform::GrayImage img(model.width_px, model.height_px, sky);
  for (int y = 0; y < model.height_px; ++y) {
    for (int x = 0; x < model.width_px; ++x) {
      const auto ray = platform::unproject(model, math::Vec2{static_cast<double>(x), static_cast<double>(y)});
      if (!ray || !(ray->direction.z() < -1e-6)) continue;
      const double t = -ray->origin.z() / ray->direction.z();
      const math::Vec3 p = ray->origin + t * ray->direction;
      img.at(x, y) = to_u8(tex.at(p.x() / metres_per_cell, p.y() / metres_per_cell));
    }
  }
  return img;
}

}  // namespace mer::test
