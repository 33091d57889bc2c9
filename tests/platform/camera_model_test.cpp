// The CAHV family of camera models (mer/platform/camera_model.hpp): the real MER NAVCAM model's
// dense round trip, analytic Jacobians against finite differences, the CAHVORE ⊃ CAHVOR
// reduction, downsampling, the epipolar linearization, resampling, and every error value.
#include "mer/platform/camera_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace mer::platform {
namespace {

using math::Vec2;
using math::Vec3;

// The Spirit/Opportunity NAVCAM model of /work/shared/data/README.md (1024 × 1024).
CameraModel mer_navcam() {
  Cahvor m;
  m.c = Vec3{0.491222, -0.0717236, -1.24143};
  m.a = Vec3{0.921657, -0.230518, 0.312107};
  m.h = Vec3{757.076, 1071.6, 160.227};
  m.v = Vec3{91.7479, -27.7504, 1319.48};
  m.o = Vec3{0.920759, -0.206185, 0.331197};
  m.r = Vec3{0.00096, -0.002183, 0.018547};
  return CameraModel{m, 1024, 1024};
}

// A 124° equidistant fish-eye (CAHVORE, L = 0) looking along +x of a z-down frame, with a
// moving entrance pupil and radial terms of the size real HAZCAM calibrations have.
CameraModel fisheye() {
  Cahvore m;
  m.c = Vec3{0.5, 0.05, 0.52};
  m.a = Vec3{1.0, 0.0, 0.0};
  const Vec3 h_unit{0.0, -1.0, 0.0};
  const Vec3 v_unit{0.0, 0.0, -1.0};
  m.h = 470.0 * h_unit + 511.5 * m.a;
  m.v = 470.0 * v_unit + 511.5 * m.a;
  m.o = Vec3{0.9999, 0.01, -0.005}.normalized();
  m.r = Vec3{-0.002, 0.01, -0.003};
  m.e = Vec3{0.002, 0.004, -0.001};
  m.linearity = 0.0;
  return CameraModel{m, 1024, 1024};
}

TEST(CameraModel, MerNavcamRoundTripsEveryPixelWithin0_01px) {
  const CameraModel navcam = mer_navcam();
  ASSERT_TRUE(validate(navcam));
  double worst = 0.0;
  int failures = 0;
  for (int y = 0; y < 1024; ++y) {
    for (int x = 0; x < 1024; ++x) {
      const Vec2 pixel{static_cast<double>(x), static_cast<double>(y)};
      const auto ray = unproject(navcam, pixel);
      if (!ray) {
        ++failures;
        continue;
      }
      const auto back = project(navcam, ray->origin + 30.0 * ray->direction);
      if (!back) {
        ++failures;
        continue;
      }
      worst = std::max(worst, (back->pixel - pixel).norm());
    }
  }
  EXPECT_EQ(failures, 0);
  EXPECT_LE(worst, 0.01);
  // What the model really achieves (the bound above is the requirement): far better.
  EXPECT_LE(worst, 1e-6);
  RecordProperty("navcam_round_trip_max_px", std::to_string(worst));
  std::printf("MER NAVCAM round trip over all 1024x1024 pixels: max error %.3g px\n", worst);
}

TEST(CameraModel, MerNavcamIsA45DegreeCameraAndDistortionIsSmall) {
  const auto plane = image_plane(mer_navcam());
  ASSERT_TRUE(plane);
  // 0.82 mrad/pixel (Maki et al. 2003) ⇒ about 1220 px focal length.
  EXPECT_NEAR(plane->hs, 1220.0, 15.0);
  EXPECT_NEAR(plane->vs, 1220.0, 15.0);
  const auto corner = unproject(mer_navcam(), Vec2{0.0, 511.5});
  const auto other = unproject(mer_navcam(), Vec2{1023.0, 511.5});
  ASSERT_TRUE(corner && other);
  const double fov = std::acos(corner->direction.dot(other->direction));
  EXPECT_NEAR(math::rad_to_deg(fov), 45.0, 1.0);
}

// ∂pixel/∂P by central differences.
math::Mat23 numeric_jacobian(const CameraModel& m, const Vec3& p) {
  math::Mat23 j;
  for (int k = 0; k < 3; ++k) {
    const double h = 1e-6 * std::max(1.0, std::abs(p[k]));
    Vec3 plus = p;
    Vec3 minus = p;
    plus[k] += h;
    minus[k] -= h;
    const auto a = project(m, plus);
    const auto b = project(m, minus);
    EXPECT_TRUE(a && b);
    if (!a || !b) return j;
    j.col(k) = (a->pixel - b->pixel) / (2.0 * h);
  }
  return j;
}

void expect_jacobian_matches(const CameraModel& m, const Vec3& p) {
  const auto proj = project(m, p);
  ASSERT_TRUE(proj) << name(proj.error());
  const math::Mat23 numeric = numeric_jacobian(m, p);
  const double scale = std::max(1.0, numeric.norm());
  EXPECT_LE((proj->d_pixel_d_point - numeric).norm() / scale, 1e-6)
      << "analytic\n" << proj->d_pixel_d_point << "\nnumeric\n" << numeric;
}

TEST(CameraModel, JacobiansMatchFiniteDifferences) {
  const CameraModel navcam = mer_navcam();
  Cahvor undistorted = std::get<Cahvor>(navcam.geometry);
  const CameraModel cahv{Cahv{undistorted.c, undistorted.a, undistorted.h, undistorted.v}, 1024, 1024};
  const CameraModel fish = fisheye();
  for (const Vec2& pixel : {Vec2{512.0, 512.0}, Vec2{10.0, 20.0}, Vec2{1000.0, 900.0}, Vec2{300.0, 800.0}}) {
    for (const double range : {0.7, 3.0, 30.0}) {
      for (const CameraModel* m : {&navcam, &cahv, &fish}) {
        const auto ray = unproject(*m, pixel);
        ASSERT_TRUE(ray);
        expect_jacobian_matches(*m, ray->origin + range * ray->direction);
      }
    }
  }
  // Near the optical axis of the fish-eye (the λ → 0 limit) and off it, far out.
  const Cahvore& f = std::get<Cahvore>(fish.geometry);
  expect_jacobian_matches(fish, f.c + 2.0 * f.o.normalized() + Vec3{0.0, 1e-7, 0.0});
  expect_jacobian_matches(fish, f.c + Vec3{0.3, 2.0, -1.0});
}

TEST(CameraModel, CahvoreWithLinearityOneAndNoPupilShiftIsCahvor) {
  const Cahvor r = std::get<Cahvor>(mer_navcam().geometry);
  Cahvore e;
  e.c = r.c;
  e.a = r.a;
  e.h = r.h;
  e.v = r.v;
  e.o = r.o;
  e.r = r.r;
  e.e = Vec3::Zero();
  e.linearity = 1.0;
  const CameraModel as_cahvore{e, 1024, 1024};
  const CameraModel as_cahvor = mer_navcam();
  for (const Vec3& p : {Vec3{5.0, 1.0, -1.0}, Vec3{3.0, -2.0, 0.5}, Vec3{20.0, 3.0, -6.0}}) {
    const auto a = project(as_cahvor, p);
    const auto b = project(as_cahvore, p);
    ASSERT_TRUE(a && b);
    EXPECT_LE((a->pixel - b->pixel).norm(), 1e-9);
    EXPECT_LE((a->d_pixel_d_point - b->d_pixel_d_point).norm(), 1e-9);
  }
  for (const Vec2& px : {Vec2{0.0, 0.0}, Vec2{512.0, 300.0}, Vec2{1023.0, 1023.0}}) {
    const auto a = unproject(as_cahvor, px);
    const auto b = unproject(as_cahvore, px);
    ASSERT_TRUE(a && b);
    EXPECT_LE((a->direction - b->direction).norm(), 1e-12);
    EXPECT_LE((a->origin - b->origin).norm(), 1e-12);
  }
}

TEST(CameraModel, FisheyeSeesBeyondNinetyDegreesAndRoundTrips) {
  const CameraModel fish = fisheye();
  // The corner of a 124° fish-eye is about 80° off axis.
  const auto corner = unproject(fish, Vec2{0.0, 0.0});
  ASSERT_TRUE(corner);
  const double off_axis = std::acos(corner->direction.dot(std::get<Cahvore>(fish.geometry).o));
  EXPECT_GT(math::rad_to_deg(off_axis), 75.0);
  double worst = 0.0;
  for (int y = 0; y < 1024; y += 8) {
    for (int x = 0; x < 1024; x += 8) {
      const Vec2 px{static_cast<double>(x), static_cast<double>(y)};
      const auto ray = unproject(fish, px);
      ASSERT_TRUE(ray) << x << "," << y;
      for (const double t : {0.3, 5.0}) {
        const auto back = project(fish, ray->origin + t * ray->direction);
        ASSERT_TRUE(back) << x << "," << y;
        worst = std::max(worst, (back->pixel - px).norm());
      }
    }
  }
  EXPECT_LE(worst, 1e-6);
  // A point behind the image plane but within the fish-eye's reach still images.
  const Cahvore& f = std::get<Cahvore>(fish.geometry);
  EXPECT_TRUE(project(fish, f.c + Vec3{-0.05, 1.0, 0.0}));
}

TEST(CameraModel, DownsampledModelMatchesBoxDownsampling) {
  const CameraModel full = mer_navcam();
  const auto quarter = downsample(full, 4);
  ASSERT_TRUE(quarter);
  EXPECT_EQ(quarter->width_px, 256);
  EXPECT_EQ(quarter->height_px, 256);
  for (const Vec3& p : {Vec3{5.0, 1.0, -1.0}, Vec3{3.0, -2.0, 0.5}}) {
    const auto a = project(full, p);
    const auto b = project(*quarter, p);
    ASSERT_TRUE(a && b);
    EXPECT_NEAR(b->pixel.x(), (a->pixel.x() - 1.5) / 4.0, 1e-9);
    EXPECT_NEAR(b->pixel.y(), (a->pixel.y() - 1.5) / 4.0, 1e-9);
  }
  EXPECT_EQ(downsample(full, 0).error(), CameraError::bad_size);
  EXPECT_EQ(downsample(full, 2048).error(), CameraError::bad_size);
}

TEST(CameraModel, ErrorsAreValues) {
  CameraModel m = mer_navcam();
  EXPECT_EQ(project(m, Vec3{-5.0, 0.0, 0.0}).error(), CameraError::behind_camera);
  EXPECT_EQ(project(m, std::get<Cahvor>(m.geometry).c).error(), CameraError::behind_camera);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(project(m, Vec3{nan, 0.0, 0.0}).error(), CameraError::non_finite);
  EXPECT_EQ(unproject(m, Vec2{nan, 1.0}).error(), CameraError::non_finite);

  CameraModel bad = m;
  std::get<Cahvor>(bad.geometry).h.x() = nan;
  EXPECT_EQ(validate(bad).error(), CameraError::non_finite);
  EXPECT_EQ(project(bad, Vec3{5.0, 0.0, 0.0}).error(), CameraError::non_finite);

  bad = m;
  std::get<Cahvor>(bad.geometry).h = 3.0 * std::get<Cahvor>(bad.geometry).a;  // H ∥ A
  EXPECT_EQ(validate(bad).error(), CameraError::degenerate);
  bad = m;
  std::get<Cahvor>(bad.geometry).v = std::get<Cahvor>(bad.geometry).h;  // V ∥ H
  EXPECT_EQ(validate(bad).error(), CameraError::degenerate);
  bad = m;
  std::get<Cahvor>(bad.geometry).a *= 2.0;  // not a unit axis
  EXPECT_EQ(validate(bad).error(), CameraError::degenerate);
  bad = m;
  std::get<Cahvor>(bad.geometry).o = Vec3::Zero();
  EXPECT_EQ(validate(bad).error(), CameraError::degenerate);
  bad = m;
  bad.width_px = 0;
  EXPECT_EQ(validate(bad).error(), CameraError::bad_size);

  // Distortion so strong the lens folds back: pixels far out cannot be inverted.
  bad = m;
  std::get<Cahvor>(bad.geometry).r = Vec3{0.0, -5.0, 0.0};
  EXPECT_FALSE(unproject(bad, Vec2{0.0, 0.0}));
  // A fish-eye ray beyond 180° does not exist.
  CameraModel fish = fisheye();
  const Cahvore& f = std::get<Cahvore>(fish.geometry);
  EXPECT_EQ(project(fish, f.c - 3.0 * f.o.normalized()).error(), CameraError::behind_camera);
}

// Two cameras 20 cm apart, toed in and rolled a little, with distortion.
std::pair<CameraModel, CameraModel> navcam_pair() {
  const CameraModel base = mer_navcam();
  const Cahvor& m = std::get<Cahvor>(base.geometry);
  const auto plane = image_plane(base);
  const Vec3 right_dir = plane->h_unit;  // image rows point to the camera's right
  Cahvor left = m;
  Cahvor right = m;
  right.c = m.c + 0.2 * right_dir;
  // Toe the right camera in by 1° about V' and roll it by 0.5° about A.
  const math::Mat3 rot = (Eigen::AngleAxisd(math::deg_to_rad(0.5), m.a) *
                          Eigen::AngleAxisd(math::deg_to_rad(-1.0), plane->v_unit))
                             .toRotationMatrix();
  const auto turn = [&](const Vec3& centre_relative) { return rot * centre_relative; };
  right.a = turn(m.a);
  right.h = turn(m.h);
  right.v = turn(m.v);
  right.o = turn(m.o);
  return {CameraModel{left, 1024, 1024}, CameraModel{right, 1024, 1024}};
}

TEST(CameraModel, LinearizedPairRowsAreEpipolarLines) {
  const auto [left, right] = navcam_pair();
  const auto pair = linearize_pair(left, right, LinearizeOptions{256, 256, 0.25});
  ASSERT_TRUE(pair) << name(pair.error());
  EXPECT_NEAR(pair->baseline_m, 0.2, 1e-12);
  const CameraModel l = as_model(pair->left, 256, 256);
  const CameraModel r = as_model(pair->right, 256, 256);
  for (const Vec2& px : {Vec2{10.0, 10.0}, Vec2{128.0, 128.0}, Vec2{250.0, 40.0}}) {
    const auto ray = unproject(l, px);
    ASSERT_TRUE(ray);
    for (const double t : {1.5, 4.0, 12.0}) {
      const Vec3 p = ray->origin + t * ray->direction;
      const auto pl = project(l, p);
      const auto pr = project(r, p);
      ASSERT_TRUE(pl && pr);
      EXPECT_NEAR(pl->pixel.y(), pr->pixel.y(), 1e-9);
      // Disparity = b·f / depth along A.
      const double depth = (p - pair->left.c).dot(pair->left.a);
      EXPECT_NEAR(pl->pixel.x() - pr->pixel.x(), pair->baseline_m * pair->focal_px / depth, 1e-9);
    }
  }
  // Swapping the eyes is an error, not a negative-disparity pair.
  EXPECT_EQ(linearize_pair(right, left).error(), CameraError::bad_pair);
  EXPECT_EQ(linearize_pair(left, left).error(), CameraError::bad_pair);
}

TEST(CameraModel, RemapThroughTheSameModelIsTheIdentity) {
  Cahv c;
  c.a = Vec3::UnitZ();
  c.h = 100.0 * Vec3::UnitX() + 31.5 * c.a;
  c.v = 100.0 * Vec3::UnitY() + 23.5 * c.a;
  const CameraModel model = as_model(c, 64, 48);
  const auto table = RemapTable::build(model, c, 64, 48);
  ASSERT_TRUE(table);
  EXPECT_EQ(table->sourced_count(), 64 * 48);
  GrayImage src(64, 48);
  for (int y = 0; y < 48; ++y) {
    for (int x = 0; x < 64; ++x) src.at(x, y) = static_cast<std::uint8_t>((x * 7 + y * 13) % 251);
  }
  GrayImage out;
  ASSERT_TRUE(table->apply(src.view(), out));
  EXPECT_EQ(out, src);
  // A shifted target samples between pixels: half a pixel right is the mean of two neighbours.
  Cahv shifted = c;
  shifted.h = 100.0 * Vec3::UnitX() + 31.0 * c.a;  // target x = source x − 0.5
  const auto half = RemapTable::build(model, shifted, 64, 48);
  ASSERT_TRUE(half);
  GrayImage out2;
  ASSERT_TRUE(half->apply(src.view(), out2));
  EXPECT_FALSE(half->has_source(63, 10));  // would need source x = 63.5
  EXPECT_TRUE(half->has_source(62, 10));
  const int expect = (src.at(10, 5) + src.at(11, 5) + 1) / 2;
  EXPECT_NEAR(out2.at(10, 5), expect, 1);
  // Size mismatch is an error.
  GrayImage wrong(10, 10);
  EXPECT_EQ(table->apply(wrong.view(), out).error(), CameraError::bad_size);
}

}  // namespace
}  // namespace mer::platform
