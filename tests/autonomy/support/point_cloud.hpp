// point_cloud.hpp (tests only) — synthetic XYZ point clouds for GESTALT: dense samples of a
// height function (an analytic scene or a sim::Terrain), restricted to what a camera at a given
// position could see (a ground sector, optionally with occlusion), with seeded noise.
//
// Not a stereo model: points are a regular ground grid seen from above (vertical faces get no
// points, which makes tall thin rocks *harder* to see than real stereo would). Deterministic:
// the same arguments give the same points, on every standard library (own Box–Muller on
// sim::draw_uniform01).
//
//   Scene scene;                                    // flat ground at z = 0
//   scene.rocks.push_back({.x_m = 3.0, .y_m = 0.0, .radius_m = 0.25, .height_m = 0.35});
//   View view{.p_S = {0, 0, 1.0}, .heading_rad = 0.0, .half_fov_rad = deg_to_rad(60.0)};
//   std::vector<math::Vec3> p_S = sample(scene.height(), view, {.spacing_m = 0.02});
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "mer/platform/math.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::autonomy::testing {

using HeightFn = std::function<double(double x_m, double y_m)>;

enum class Shape : std::uint8_t {
  dome,   // half ellipsoid: h·sqrt(1 − (r/R)²)
  block,  // vertical cylinder of height h
};

// A bump (rock, positive height) or a pit (ditch, negative height) on the ground.
struct Feature {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.1;
  double height_m = 0.1;
  Shape shape = Shape::dome;
};

// Ground: z0 + a plane of `tilt_deg` rising toward azimuth `uphill_rad`, + cosine hills, +
// features (bumps take the max with the ground, pits the min).
struct Scene {
  double z0_m = 0.0;
  double tilt_deg = 0.0;
  double uphill_rad = 0.0;
  std::vector<sim::Hill> hills;
  std::vector<Feature> rocks;  // height > 0: bumps; height < 0: pits

  [[nodiscard]] double ground(double x, double y) const {
    const double g = std::tan(math::deg_to_rad(tilt_deg));
    double z = z0_m + g * (x * std::cos(uphill_rad) + y * std::sin(uphill_rad));
    for (const sim::Hill& h : hills) {
      const double r = std::hypot(x - h.x_m, y - h.y_m);
      if (r < h.radius_m) z += h.height_m * 0.5 * (1.0 + std::cos(math::kPi * r / h.radius_m));
    }
    return z;
  }
  [[nodiscard]] double at(double x, double y) const {
    const double base = ground(x, y);
    double z = base;
    for (const Feature& f : rocks) {
      const double r = std::hypot(x - f.x_m, y - f.y_m);
      if (r >= f.radius_m) continue;
      const double u = r / f.radius_m;
      const double dz = f.shape == Shape::block ? f.height_m : f.height_m * std::sqrt(1.0 - u * u);
      z = f.height_m > 0.0 ? std::max(z, base + dz) : std::min(z, base + dz);
    }
    return z;
  }
  [[nodiscard]] HeightFn height() const {
    return [scene = *this](double x, double y) { return scene.at(x, y); };
  }
};

[[nodiscard]] inline HeightFn height_of(const sim::Terrain& terrain) {
  return [&terrain](double x, double y) { return terrain.height_at(x, y); };
}

// What a camera sees: the ground sector in front of it, ranges measured horizontally from the
// camera. full_circle ignores the heading and FOV (a 360° panorama, several pairs).
struct View {
  math::Vec3 p_S = {0.0, 0.0, 1.0};  // camera position
  double heading_rad = 0.0;
  double half_fov_rad = math::deg_to_rad(60.0);
  double min_range_m = 0.3;
  double max_range_m = 5.0;
  bool full_circle = false;
  bool occlusion = false;  // drop ground points hidden behind nearer terrain (ray marching)
};

struct Sampling {
  double spacing_m = 0.02;  // ground grid
  double noise_m = 0.0;     // Gaussian z noise, 1 σ
  std::uint64_t seed = 1;
};

[[nodiscard]] inline bool in_view(const View& v, double x, double y) {
  const double dx = x - v.p_S.x();
  const double dy = y - v.p_S.y();
  const double r = std::hypot(dx, dy);
  if (r < v.min_range_m || r > v.max_range_m) return false;
  if (v.full_circle) return true;
  return std::fabs(math::wrap_pi(std::atan2(dy, dx) - v.heading_rad)) <= v.half_fov_rad;
}

[[nodiscard]] inline bool visible(const HeightFn& h, const View& v, double x, double y, double z) {
  const math::Vec3 target{x, y, z};
  const math::Vec3 d = target - v.p_S;
  const double length = std::hypot(d.x(), d.y());
  const int steps = std::max(2, static_cast<int>(length / 0.05));
  for (int i = 1; i < steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    const math::Vec3 q = v.p_S + t * d;
    if (h(q.x(), q.y()) > q.z() + 0.01) return false;
  }
  return true;
}

// Ground-grid samples of h inside the view (grid aligned to multiples of spacing, offset by half
// a spacing so no sample sits on a 20 cm cell boundary).
[[nodiscard]] inline std::vector<math::Vec3> sample(const HeightFn& h, const View& v,
                                                    const Sampling& s) {
  std::vector<math::Vec3> out;
  std::mt19937_64 engine(s.seed);
  const double r = v.max_range_m;
  const double x_lo = std::floor((v.p_S.x() - r) / s.spacing_m);
  const double x_hi = std::ceil((v.p_S.x() + r) / s.spacing_m);
  const double y_lo = std::floor((v.p_S.y() - r) / s.spacing_m);
  const double y_hi = std::ceil((v.p_S.y() + r) / s.spacing_m);
  for (double iy = y_lo; iy <= y_hi; iy += 1.0) {
    for (double ix = x_lo; ix <= x_hi; ix += 1.0) {
      const double x = (ix + 0.5) * s.spacing_m;
      const double y = (iy + 0.5) * s.spacing_m;
      if (!in_view(v, x, y)) continue;
      double z = h(x, y);
      if (v.occlusion && !visible(h, v, x, y, z)) continue;
      if (s.noise_m > 0.0) {
        const double u1 = 1.0 - sim::draw_uniform01(engine);  // (0, 1]
        const double u2 = sim::draw_uniform01(engine);
        z += s.noise_m * std::sqrt(-2.0 * std::log(u1)) * std::cos(math::kTwoPi * u2);
      }
      out.emplace_back(x, y, z);
    }
  }
  return out;
}

// The rover pose for an update: at (x, y, ground z), heading.
[[nodiscard]] inline math::Pose3 rover_pose(double x, double y, double z, double heading_rad) {
  math::Pose3 X = math::Pose3::Identity();
  X.translation() = math::Vec3{x, y, z};
  X.linear() = math::from_heading_pitch_roll(heading_rad, 0.0, 0.0).toRotationMatrix();
  return X;
}

}  // namespace mer::autonomy::testing
