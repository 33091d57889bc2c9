// Laws of the CAHV family of camera models (rapidcheck; ctest runs them with a fixed RC_PARAMS
// seed). Every model kind, random poses, focal lengths, principal points, distortion, fish-eye
// linearity and pupil shift, kept inside the region where a real lens is monotone.
#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <cmath>

#include "mer/platform/camera_model.hpp"

namespace mer::platform {
namespace {

using math::Vec2;
using math::Vec3;

// A double uniformly in [lo, hi] (1e6 steps): rapidcheck shrinks it toward lo.
double uniform(double lo, double hi) {
  const int k = *rc::gen::inRange(0, 1'000'001);
  return lo + (hi - lo) * static_cast<double>(k) / 1e6;
}

math::Quat random_rotation() {
  const Vec3 axis{uniform(-1.0, 1.0), uniform(-1.0, 1.0), uniform(0.1, 1.0)};
  return math::Quat(Eigen::AngleAxisd(uniform(-math::kPi, math::kPi), axis.normalized()));
}

struct Intrinsics {
  int width = 0;
  int height = 0;
  double f = 0.0;       // px
  double hc = 0.0, vc = 0.0;
};

// CAHV vectors of a camera at c with rotation q (camera z = A, x = H', y = V').
void fill_cahv(const Vec3& c, const math::Quat& q, const Intrinsics& in, Vec3& C, Vec3& A, Vec3& H,
               Vec3& V) {
  C = c;
  A = q * Vec3::UnitZ();
  H = in.f * (q * Vec3::UnitX()) + in.hc * A;
  V = in.f * (q * Vec3::UnitY()) + in.vc * A;
}

enum class Kind { cahv, cahvor, cahvore };

// A random model; `kind` chooses the family. Half field of view ≤ ~55° for perspective models,
// ≤ ~75° for fish-eyes, distortion within real-lens magnitudes.
CameraModel random_model(Kind kind, const Vec3& c, const math::Quat& q) {
  Intrinsics in;
  in.width = *rc::gen::inRange(64, 1025);
  in.height = *rc::gen::inRange(64, 1025);
  const double half = 0.5 * static_cast<double>(std::max(in.width, in.height));
  const bool fish = kind == Kind::cahvore && *rc::gen::inRange(0, 2) == 0;
  const double half_fov = fish ? uniform(0.6, 1.3) : uniform(0.2, 0.95);
  in.f = fish ? half / half_fov : half / std::tan(half_fov);
  in.hc = 0.5 * (in.width - 1) + uniform(-20.0, 20.0);
  in.vc = 0.5 * (in.height - 1) + uniform(-20.0, 20.0);
  Vec3 C, A, H, V;
  fill_cahv(c, q, in, C, A, H, V);
  const Vec3 o = (q * Eigen::AngleAxisd(uniform(0.0, 0.05), Vec3::UnitX()) * Vec3::UnitZ()).normalized();
  const Vec3 r{uniform(-0.01, 0.01), uniform(-0.02, 0.02), uniform(-0.01, 0.01)};
  switch (kind) {
    case Kind::cahv: return CameraModel{Cahv{C, A, H, V}, in.width, in.height};
    case Kind::cahvor: return CameraModel{Cahvor{C, A, H, V, o, r}, in.width, in.height};
    case Kind::cahvore: {
      Cahvore m{C, A, H, V, o, r, Vec3{uniform(-0.01, 0.01), uniform(-0.01, 0.01), uniform(-0.005, 0.005)},
                fish ? uniform(-0.2, 0.3) : uniform(0.7, 1.2)};
      return CameraModel{m, in.width, in.height};
    }
  }
  return CameraModel{Cahv{C, A, H, V}, in.width, in.height};
}

Kind random_kind() { return static_cast<Kind>(*rc::gen::inRange(0, 3)); }

Vec3 random_centre() { return Vec3{uniform(-2.0, 2.0), uniform(-2.0, 2.0), uniform(-2.0, 2.0)}; }

Vec2 random_pixel(const CameraModel& m) {
  return Vec2{uniform(0.0, m.width_px - 1.0), uniform(0.0, m.height_px - 1.0)};
}

RC_GTEST_PROP(CameraModelLaws, PixelRayPointPixelRoundTrip, ()) {
  const CameraModel m = random_model(random_kind(), random_centre(), random_rotation());
  RC_ASSERT(validate(m).has_value());
  const Vec2 px = random_pixel(m);
  const auto ray = unproject(m, px);
  RC_ASSERT(ray.has_value());
  RC_ASSERT(std::abs(ray->direction.norm() - 1.0) < 1e-12);
  const double t = uniform(0.2, 50.0);
  const auto back = project(m, ray->origin + t * ray->direction);
  RC_ASSERT(back.has_value());
  RC_ASSERT((back->pixel - px).norm() < 1e-6);
}

RC_GTEST_PROP(CameraModelLaws, APointLiesOnTheRayOfItsPixel, ()) {
  const CameraModel m = random_model(random_kind(), random_centre(), random_rotation());
  // A point in front: along the ray of a random in-image pixel, then projected.
  const auto seed_ray = unproject(m, random_pixel(m));
  RC_ASSERT(seed_ray.has_value());
  const Vec3 p = seed_ray->origin + uniform(0.3, 30.0) * seed_ray->direction;
  const auto px = project(m, p);
  RC_ASSERT(px.has_value());
  const auto ray = unproject(m, px->pixel);
  RC_ASSERT(ray.has_value());
  const Vec3 rel = p - ray->origin;
  const double along = rel.dot(ray->direction);
  RC_ASSERT(along > 0.0);
  RC_ASSERT((rel - along * ray->direction).norm() < 1e-9 * std::max(1.0, rel.norm()));
}

RC_GTEST_PROP(CameraModelLaws, JacobianIsTheDerivative, ()) {
  const CameraModel m = random_model(random_kind(), random_centre(), random_rotation());
  const auto ray = unproject(m, random_pixel(m));
  RC_ASSERT(ray.has_value());
  const Vec3 p = ray->origin + uniform(0.5, 20.0) * ray->direction;
  const auto proj = project(m, p);
  RC_ASSERT(proj.has_value());
  math::Mat23 numeric;
  for (int k = 0; k < 3; ++k) {
    const double h = 1e-6 * std::max(1.0, p.norm());
    Vec3 a = p, b = p;
    a[k] += h;
    b[k] -= h;
    const auto pa = project(m, a);
    const auto pb = project(m, b);
    RC_ASSERT(pa.has_value() && pb.has_value());
    numeric.col(k) = (pa->pixel - pb->pixel) / (2.0 * h);
  }
  RC_ASSERT((proj->d_pixel_d_point - numeric).norm() <= 1e-5 * std::max(1.0, numeric.norm()));
}

RC_GTEST_PROP(CameraModelLaws, CahvoreWithUnitLinearityAndNoPupilShiftIsCahvor, ()) {
  const CameraModel m = random_model(Kind::cahvor, random_centre(), random_rotation());
  const Cahvor& r = std::get<Cahvor>(m.geometry);
  const CameraModel e{Cahvore{r.c, r.a, r.h, r.v, r.o, r.r, Vec3::Zero(), 1.0}, m.width_px,
                      m.height_px};
  const auto ray = unproject(m, random_pixel(m));
  RC_ASSERT(ray.has_value());
  const Vec3 p = ray->origin + uniform(0.5, 20.0) * ray->direction;
  const auto a = project(m, p);
  const auto b = project(e, p);
  RC_ASSERT(a.has_value() && b.has_value());
  RC_ASSERT((a->pixel - b->pixel).norm() < 1e-8);
}

RC_GTEST_PROP(CameraModelLaws, DownsampledModelIsTheBoxDownsampledImage, ()) {
  const CameraModel m = random_model(random_kind(), random_centre(), random_rotation());
  const int factor = *rc::gen::element(2, 4, 8);
  const auto small = downsample(m, factor);
  RC_ASSERT(small.has_value());
  RC_ASSERT(small->width_px == m.width_px / factor);
  const auto ray = unproject(m, random_pixel(m));
  RC_ASSERT(ray.has_value());
  const Vec3 p = ray->origin + uniform(0.5, 20.0) * ray->direction;
  const auto full = project(m, p);
  const auto part = project(*small, p);
  RC_ASSERT(full.has_value() && part.has_value());
  const double k = factor;
  const Vec2 expected = (full->pixel - Vec2::Constant(0.5 * (k - 1.0))) / k;
  RC_ASSERT((part->pixel - expected).norm() < 1e-8);
  RC_ASSERT((part->d_pixel_d_point - full->d_pixel_d_point / k).norm() <
            1e-8 * std::max(1.0, full->d_pixel_d_point.norm()));
}

RC_GTEST_PROP(CameraModelLaws, LinearizedPairRowsAreEpipolarLines, ()) {
  // Two cameras of one kind, the right one displaced along the left's rows (plus a little up,
  // forward and rotated), as a stereo bar is built.
  const Kind kind = random_kind();
  const math::Quat q = random_rotation();
  const Vec3 c_left = random_centre();
  const double b = uniform(0.05, 0.5);
  const Vec3 offset = q * Vec3{b, uniform(-0.01, 0.01), uniform(-0.01, 0.01)};
  const math::Quat q_right =
      q * math::Quat(Eigen::AngleAxisd(uniform(-0.05, 0.05), Vec3{uniform(-1, 1), 1.0, uniform(-1, 1)}.normalized()));
  const CameraModel left = random_model(kind, c_left, q);
  const CameraModel right = random_model(kind, c_left + offset, q_right);
  const int w = *rc::gen::inRange(32, 513);
  const auto pair = linearize_pair(left, right, LinearizeOptions{w, w, uniform(0.2, 1.0)});
  RC_ASSERT(pair.has_value());
  const CameraModel l = as_model(pair->left, w, w);
  const CameraModel r = as_model(pair->right, w, w);
  const auto ray = unproject(l, Vec2{uniform(0.0, w - 1.0), uniform(0.0, w - 1.0)});
  RC_ASSERT(ray.has_value());
  const Vec3 p = ray->origin + uniform(b, 100.0 * b) * ray->direction;
  const auto pl = project(l, p);
  const auto pr = project(r, p);
  RC_ASSERT(pl.has_value() && pr.has_value());
  RC_ASSERT(std::abs(pl->pixel.y() - pr->pixel.y()) < 1e-8);
  const double disparity = pl->pixel.x() - pr->pixel.x();
  RC_ASSERT(disparity > 0.0);
  const double depth = (p - pair->left.c).dot(pair->left.a);
  RC_ASSERT(std::abs(disparity - pair->baseline_m * pair->focal_px / depth) < 1e-8 * disparity + 1e-9);
}

}  // namespace
}  // namespace mer::platform
