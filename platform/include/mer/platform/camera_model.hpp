// mer/platform/camera_model.hpp — the JPL camera models of the CAHV family (Yakimovsky &
// Cunningham's CAHV, Gennery's CAHVOR with radial distortion and CAHVORE for fish-eye lenses,
// paper ref. [7]): project a 3-D point to a pixel (with the analytic 2×3 Jacobian), unproject a
// pixel to a ray, scale a model to a downsampled image, linearize a stereo pair into an
// epipolar-aligned CAHV pair and resample images through it.
//
// Conventions. Vectors are in whatever frame C is given in (for the rover's cameras: the rover
// frame, camera_rig.hpp). Pixel (x, y) = (column, row); the centre of the top-left pixel is
// (0, 0). A CAHV model images a point P at
//     x = (P − C)·H / (P − C)·A,    y = (P − C)·V / (P − C)·A,
// with A the unit normal of the image plane, H = hs·H' + hc·A and V = vs·V' + vc·A (H', V' unit
// vectors along the image rows and columns, hs/vs the focal lengths in pixels, (hc, vc) the
// principal point).
//
// CAHVOR (Gennery): with p = P − C, ζ = p·O, λ = p − ζ·O, τ = |λ|²/ζ² and
// μ = r0 + r1·τ + r2·τ², the point is moved radially to p' = p + μ·λ and imaged by CAHV. O is the
// optical axis (used here normalised).
//
// CAHVORE (Gennery 2006, "generalized camera calibration including fish-eye lenses"): the ray
// through a pixel leaves from an entrance pupil that slides along O with the angle θ of the ray
// from O: C' = C + s(θ)·O, s(θ) = (θ/sin θ − 1)·(e0 + e1·θ² + e2·θ⁴). The angle is mapped by the
// linearity L to χ = tan(Lθ)/L (L > 0), θ (L = 0: equidistant fish-eye) or sin(Lθ)/L (L < 0),
// radially distorted to χ' = χ·(1 + r0 + r1·χ² + r2·χ⁴), and the direction O + χ'·λ̂ is imaged by
// CAHV. With L = 1 and E = 0 a CAHVORE model is exactly the CAHVOR model with the same C…R (a
// tested law). Projection solves (ζ − s(θ))·sin θ = |λ|·cos θ for θ by Newton's method; the
// unprojection solves the radial polynomial for χ the same way.
//
// Everything returns errors as values: a model with a NaN, a zero or parallel axis, a point behind
// the camera, a pixel outside the region where the model is invertible, an iteration that does
// not converge — never a crash, never a silent garbage pixel.
//
//   const CameraModel m{Cahvor{c, a, h, v, o, r}, 1024, 1024};
//   auto px = project(m, p_R);                 // tl::expected<Projection, CameraError>
//   if (px) use(px->pixel, px->d_pixel_d_point);
//   auto ray = unproject(m, math::Vec2{512.0, 512.0});
//   auto pair = linearize_pair(left, right);   // common A, H, V: rows are epipolar lines
//   auto table = RemapTable::build(left, pair->left, pair->width_px, pair->height_px);
//   table->apply(raw_left.view(), rectified_left);
#pragma once

#include <cstdint>
#include <string_view>
#include <tl/expected.hpp>
#include <variant>
#include <vector>

#include "mer/platform/image.hpp"
#include "mer/platform/math.hpp"

namespace mer::platform {

enum class CameraError : std::uint8_t {
  non_finite,      // a NaN or infinite model parameter or argument
  bad_size,        // image size not positive, or too small for the operation
  degenerate,      // |A| or |O| not ≈ 1, H or V (nearly) parallel to A or to each other
  behind_camera,   // the point is not in front of the camera (or at its centre)
  outside_model,   // the pixel or angle lies where the model cannot be inverted
  no_convergence,  // an iteration did not converge
  bad_pair,        // stereo pair: coincident centres, the right camera not to the right of the
                   // left, or axes more than 90° apart
};
[[nodiscard]] std::string_view name(CameraError error) noexcept;

struct Cahv {
  math::Vec3 c = math::Vec3::Zero();
  math::Vec3 a = math::Vec3::UnitZ();
  math::Vec3 h = math::Vec3::UnitX();
  math::Vec3 v = math::Vec3::UnitY();
};

struct Cahvor {
  math::Vec3 c = math::Vec3::Zero();
  math::Vec3 a = math::Vec3::UnitZ();
  math::Vec3 h = math::Vec3::UnitX();
  math::Vec3 v = math::Vec3::UnitY();
  math::Vec3 o = math::Vec3::UnitZ();
  math::Vec3 r = math::Vec3::Zero();  // (r0, r1, r2)
};

struct Cahvore {
  math::Vec3 c = math::Vec3::Zero();
  math::Vec3 a = math::Vec3::UnitZ();
  math::Vec3 h = math::Vec3::UnitX();
  math::Vec3 v = math::Vec3::UnitY();
  math::Vec3 o = math::Vec3::UnitZ();
  math::Vec3 r = math::Vec3::Zero();  // (r0, r1, r2)
  math::Vec3 e = math::Vec3::Zero();  // (e0, e1, e2), entrance-pupil shift, m
  double linearity = 1.0;             // L: 1 perspective, 0 equidistant fish-eye, < 0 toward orthographic
};

enum class CameraModelKind : std::uint8_t { cahv, cahvor, cahvore };
[[nodiscard]] std::string_view name(CameraModelKind kind) noexcept;

// A model and the size of the image it describes.
struct CameraModel {
  std::variant<Cahv, Cahvor, Cahvore> geometry;
  int width_px = 0;
  int height_px = 0;

  [[nodiscard]] CameraModelKind kind() const noexcept;
  [[nodiscard]] const math::Vec3& c() const noexcept;
  [[nodiscard]] const math::Vec3& a() const noexcept;
  [[nodiscard]] const math::Vec3& h() const noexcept;
  [[nodiscard]] const math::Vec3& v() const noexcept;
};

struct Ray {
  math::Vec3 origin = math::Vec3::Zero();  // C, or the entrance pupil C' for CAHVORE
  math::Vec3 direction = math::Vec3::UnitZ();  // unit
};

struct Projection {
  math::Vec2 pixel = math::Vec2::Zero();
  math::Mat23 d_pixel_d_point = math::Mat23::Zero();  // ∂(x, y)/∂P, analytic
};

// hs, vs, hc, vc of a model's CAHV part (the image-plane geometry).
struct ImagePlane {
  double hs = 0.0, vs = 0.0;  // focal lengths, px
  double hc = 0.0, vc = 0.0;  // principal point, px
  math::Vec3 h_unit = math::Vec3::UnitX();  // H' (image rows)
  math::Vec3 v_unit = math::Vec3::UnitY();  // V' (image columns)
};

// Finite parameters, positive size, |A| and |O| within 1e-3 of 1, hs and vs > 0, H' and V' more
// than ~0.06° from parallel; CAHVORE: L ∈ [−1, 2].
[[nodiscard]] tl::expected<void, CameraError> validate(const CameraModel& model);
[[nodiscard]] tl::expected<ImagePlane, CameraError> image_plane(const CameraModel& model);

// The pixel of point P (any point in front of the camera; it need not fall inside the image).
[[nodiscard]] tl::expected<Projection, CameraError> project(const CameraModel& model,
                                                            const math::Vec3& p);
// The pixel of the point at infinity in direction d (for CAHVORE the pupil shift vanishes).
[[nodiscard]] tl::expected<math::Vec2, CameraError> project_direction(const CameraModel& model,
                                                                      const math::Vec3& d);
// The ray of pixel (x, y): every point origin + t·direction, t > 0, projects to (x, y).
[[nodiscard]] tl::expected<Ray, CameraError> unproject(const CameraModel& model,
                                                       const math::Vec2& pixel);

// The model of the image downsampled by `factor` with a factor×factor box (output pixel j covers
// input pixels factor·j … factor·j + factor − 1, so x_out = (x_in − (factor − 1)/2)/factor):
// H → (H − (factor−1)/2·A)/factor, likewise V; C, A, O, R, E unchanged; size / factor (floor).
[[nodiscard]] tl::expected<CameraModel, CameraError> downsample(const CameraModel& model,
                                                                int factor);

// ---- stereo linearization -------------------------------------------------------------------

struct LinearizeOptions {
  int width_px = 0;          // output size; 0 = the left model's size
  int height_px = 0;
  double focal_scale = 1.0;  // multiplies the common focal length (< 1 widens the field of view)
};

// An epipolar-aligned pair: both models share A, H and V, and C_R − C_L is parallel to H', so a
// point images on the same row in both and its disparity x_L − x_R = b·f/((P − C_L)·A) > 0.
struct LinearPair {
  Cahv left;
  Cahv right;
  int width_px = 0;
  int height_px = 0;
  double focal_px = 0.0;   // hs = vs of both
  double baseline_m = 0.0; // |C_R − C_L|
};

// The construction (documented in platform/README.md): b̂ = (C_R − C_L)/|C_R − C_L|; A = the mean
// of the two A's with its component along b̂ removed, normalised; H' = b̂; V' = A × H'; focal
// length = the mean of the four input focal lengths (times 1 + r0 for distorted models) × focal_scale;
// principal point at the output image centre. Errors: bad_pair when the centres coincide, when H'
// would point against the left camera's rows (the "left" camera is on the right) or V' against its
// columns, or when the two axes are more than 90° apart.
[[nodiscard]] tl::expected<LinearPair, CameraError> linearize_pair(const CameraModel& left,
                                                                   const CameraModel& right,
                                                                   const LinearizeOptions& options = {});

[[nodiscard]] CameraModel as_model(const Cahv& cahv, int width_px, int height_px);

// A resampling table from a source camera (any model) into a target CAHV view, computed once per
// model pair: for each target pixel, the source pixel seen along the same direction (points at
// infinity), as a top-left index and 8-bit bilinear weights. Target pixels whose direction the
// source does not image inside its frame have no source.
class RemapTable {
 public:
  [[nodiscard]] static tl::expected<RemapTable, CameraError> build(const CameraModel& source,
                                                                   const Cahv& target,
                                                                   int width_px, int height_px);
  [[nodiscard]] int width() const noexcept { return width_; }
  [[nodiscard]] int height() const noexcept { return height_; }
  [[nodiscard]] int source_width() const noexcept { return source_width_; }
  [[nodiscard]] int source_height() const noexcept { return source_height_; }
  // Whether target pixel (x, y) has a source pixel.
  [[nodiscard]] bool has_source(int x, int y) const noexcept {
    return entries_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) +
                    static_cast<std::size_t>(x)].x0 >= 0;
  }
  [[nodiscard]] int sourced_count() const noexcept { return sourced_; }

  // Bilinear resampling of `source` (which must be source_width × source_height; any stride)
  // into `target` (resized to width × height); pixels without a source get `fill`. Integer
  // arithmetic: the same table and image give the same bytes on every machine. Errors: bad_size
  // on a size mismatch or an invalid view.
  [[nodiscard]] tl::expected<void, CameraError> apply(GrayView source, GrayImage& target,
                                                      std::uint8_t fill = 0) const;

 private:
  struct Entry {
    std::int16_t x0 = -1;   // top-left source pixel; x0 < 0: no source
    std::int16_t y0 = -1;
    std::uint16_t wx = 0;   // weights of the right column / bottom row, 0..256
    std::uint16_t wy = 0;
  };
  std::vector<Entry> entries_;
  int width_ = 0, height_ = 0;
  int source_width_ = 0, source_height_ = 0;
  int sourced_ = 0;
};

}  // namespace mer::platform
