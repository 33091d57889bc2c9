// The CAHV, CAHVOR and CAHVORE camera models (camera_model.hpp has the equations). Written from
// the published model definitions (Yakimovsky & Cunningham 1978; Gennery 2001, 2006); the
// Jacobians are derived by the chain rule, CAHVORE's through the implicit function of its pupil
// equation. tests/platform checks every one against finite differences.
#include "mer/platform/camera_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace mer::platform {

namespace {

using math::Mat23;
using math::Mat3;
using math::Vec2;
using math::Vec3;

constexpr double kUnitTolerance = 1e-3;    // |A|, |O| within this of 1
constexpr double kParallelSine = 1e-3;     // H' and V' at least this far from parallel (sine)
constexpr int kMaxNewton = 100;
constexpr double kTiny = 1e-12;
constexpr int kMaxImageSide = 32767;       // RemapTable stores pixel indices as int16

tl::unexpected<CameraError> fail(CameraError e) { return tl::unexpected(e); }

bool finite(const Vec3& v) noexcept { return v.allFinite(); }
bool finite(const Vec2& v) noexcept { return v.allFinite(); }

// ---- the pieces every model shares -----------------------------------------------------------

// The CAHV image of a direction or relative point q (q·A > 0 checked by the caller), and its
// Jacobian with respect to q.
struct CahvImage {
  Vec2 pixel;
  Mat23 d_pixel_d_q;
};

tl::expected<CahvImage, CameraError> cahv_image(const Vec3& a, const Vec3& h, const Vec3& v,
                                                const Vec3& q) {
  const double alpha = q.dot(a);
  if (!(alpha > kTiny * std::max(1.0, q.norm()))) return fail(CameraError::behind_camera);
  CahvImage out;
  out.pixel = Vec2{q.dot(h) / alpha, q.dot(v) / alpha};
  out.d_pixel_d_q.row(0) = (h - out.pixel.x() * a).transpose() / alpha;
  out.d_pixel_d_q.row(1) = (v - out.pixel.y() * a).transpose() / alpha;
  if (!out.pixel.allFinite()) return fail(CameraError::non_finite);
  return out;
}

// The direction d with d·A = 1 that CAHV images at (x, y): (V − yA) × (H − xA) / A·(V × H).
Vec3 cahv_direction(const Vec3& a, const Vec3& h, const Vec3& v, const Vec2& pixel) {
  const Vec3 f = v - pixel.y() * a;
  const Vec3 g = h - pixel.x() * a;
  return f.cross(g) / a.dot(v.cross(h));
}

// CAHVORE's pupil function: s(θ) = (θ/sin θ − 1)·(e0 + e1θ² + e2θ⁴) and ds/dθ.
struct Pupil {
  double s = 0.0;
  double ds = 0.0;
};

Pupil pupil_shift(const Vec3& e, double theta) noexcept {
  const double t2 = theta * theta;
  double g = 0.0;
  double dg = 0.0;
  if (theta < 1e-4) {  // series: θ/sin θ − 1 = θ²/6 + 7θ⁴/360 + …
    g = t2 / 6.0 + 7.0 * t2 * t2 / 360.0;
    dg = theta / 3.0 + 7.0 * t2 * theta / 90.0;
  } else {
    const double s = std::sin(theta);
    g = theta / s - 1.0;
    dg = (s - theta * std::cos(theta)) / (s * s);
  }
  const double eps = e.x() + e.y() * t2 + e.z() * t2 * t2;
  const double deps = 2.0 * e.y() * theta + 4.0 * e.z() * t2 * theta;
  return Pupil{g * eps, dg * eps + g * deps};
}

// χ(θ) and dχ/dθ for linearity L; an error where the mapping stops being monotone.
struct Chi {
  double chi = 0.0;
  double dchi = 1.0;
};

tl::expected<Chi, CameraError> chi_of_theta(double linearity, double theta) {
  if (linearity > kTiny) {
    const double lt = linearity * theta;
    if (!(lt < math::kHalfPi - 1e-9)) return fail(CameraError::outside_model);
    const double c = std::cos(lt);
    return Chi{std::tan(lt) / linearity, 1.0 / (c * c)};
  }
  if (linearity < -kTiny) {
    const double lt = linearity * theta;
    if (!(lt > -math::kHalfPi)) return fail(CameraError::outside_model);
    return Chi{std::sin(lt) / linearity, std::cos(lt)};
  }
  return Chi{theta, 1.0};
}

tl::expected<double, CameraError> theta_of_chi(double linearity, double chi) {
  if (linearity > kTiny) return std::atan(linearity * chi) / linearity;
  if (linearity < -kTiny) {
    const double lc = linearity * chi;
    if (!(lc >= -1.0)) return fail(CameraError::outside_model);
    return std::asin(lc) / linearity;
  }
  return chi;
}

// The radial polynomial ψ(χ) = χ(1 + r0 + r1χ² + r2χ⁴) and its derivative.
struct Radial {
  double psi = 0.0;
  double dpsi = 1.0;
};

Radial radial(const Vec3& r, double chi) noexcept {
  const double c2 = chi * chi;
  return Radial{chi * (1.0 + r.x() + r.y() * c2 + r.z() * c2 * c2),
                1.0 + r.x() + 3.0 * r.y() * c2 + 5.0 * r.z() * c2 * c2};
}

// Solves ψ(χ) = target for χ ≥ 0 by Newton's method from χ = target/(1 + r0); the derivative must
// stay positive (a monotone lens) and the iteration must converge.
tl::expected<double, CameraError> invert_radial(const Vec3& r, double target) {
  const double k1 = 1.0 + r.x();
  if (!(k1 > kTiny)) return fail(CameraError::outside_model);
  double chi = target / k1;
  for (int i = 0; i < kMaxNewton; ++i) {
    const Radial rad = radial(r, chi);
    if (!(rad.dpsi > kTiny)) return fail(CameraError::outside_model);
    const double step = (rad.psi - target) / rad.dpsi;
    chi -= step;
    if (!std::isfinite(chi) || chi < 0.0) return fail(CameraError::outside_model);
    if (std::abs(step) <= 1e-15 * std::max(1.0, chi)) {
      if (!(radial(r, chi).dpsi > kTiny)) return fail(CameraError::outside_model);
      return chi;
    }
  }
  return fail(CameraError::no_convergence);
}

// ---- per-model projection --------------------------------------------------------------------

tl::expected<Projection, CameraError> project_cahv(const Cahv& m, const Vec3& p_world) {
  const auto img = cahv_image(m.a, m.h, m.v, p_world - m.c);
  if (!img) return fail(img.error());
  return Projection{img->pixel, img->d_pixel_d_q};
}

// CAHVOR's distorted point p' = p + μλ and ∂p'/∂p.
struct Distorted {
  Vec3 p;
  Mat3 d_p;
};

tl::expected<Distorted, CameraError> cahvor_distort(const Cahvor& m, const Vec3& p) {
  const Vec3 o = m.o.normalized();
  const double zeta = p.dot(o);
  if (!(zeta > kTiny * std::max(1.0, p.norm()))) return fail(CameraError::behind_camera);
  const Vec3 lambda = p - zeta * o;
  const double tau = lambda.squaredNorm() / (zeta * zeta);
  const double mu = m.r.x() + m.r.y() * tau + m.r.z() * tau * tau;
  const double dmu_dtau = m.r.y() + 2.0 * m.r.z() * tau;
  Distorted out;
  out.p = p + mu * lambda;
  const Mat3 perp = Mat3::Identity() - o * o.transpose();
  const Eigen::RowVector3d dtau_dp =
      2.0 * lambda.transpose() / (zeta * zeta) - (2.0 * tau / zeta) * o.transpose();
  out.d_p = Mat3::Identity() + mu * perp + dmu_dtau * lambda * dtau_dp;
  return out;
}

tl::expected<Projection, CameraError> project_cahvor(const Cahvor& m, const Vec3& p_world) {
  const auto d = cahvor_distort(m, p_world - m.c);
  if (!d) return fail(d.error());
  const auto img = cahv_image(m.a, m.h, m.v, d->p);
  if (!img) return fail(img.error());
  return Projection{img->pixel, img->d_pixel_d_q * d->d_p};
}

// Solves (ζ − s(θ))·sin θ − λ·cos θ = 0 for θ ∈ (0, π) by Newton's method from atan2(λ, ζ).
struct PupilSolution {
  double theta = 0.0;
  double f_theta = 1.0;  // ∂f/∂θ at the root (for the implicit derivative)
};

tl::expected<PupilSolution, CameraError> solve_pupil_angle(const Vec3& e, double zeta,
                                                           double lambda) {
  double theta = std::atan2(lambda, zeta);
  for (int i = 0; i < kMaxNewton; ++i) {
    const Pupil pu = pupil_shift(e, theta);
    const double s = std::sin(theta);
    const double c = std::cos(theta);
    const double f = (zeta - pu.s) * s - lambda * c;
    const double df = -pu.ds * s + (zeta - pu.s) * c + lambda * s;
    if (!(std::abs(df) > kTiny)) return fail(CameraError::no_convergence);
    const double step = f / df;
    theta -= step;
    if (!std::isfinite(theta) || theta <= 0.0 || theta >= math::kPi) {
      return fail(CameraError::outside_model);
    }
    if (std::abs(step) <= 1e-15 * std::max(1.0, theta)) {
      const Pupil p2 = pupil_shift(e, theta);
      return PupilSolution{theta, -p2.ds * std::sin(theta) + (zeta - p2.s) * std::cos(theta) +
                                      lambda * std::sin(theta)};
    }
  }
  return fail(CameraError::no_convergence);
}

// The CAHV direction q = O + ψ(χ(θ))·λ̂ of a CAHVORE ray at angle θ about O, with ∂q/∂θ.
struct CahvoreDirection {
  Vec3 q;
  double dpsi_dtheta = 0.0;
  double psi = 0.0;
};

tl::expected<CahvoreDirection, CameraError> cahvore_direction(const Cahvore& m, const Vec3& o,
                                                              const Vec3& lambda_hat,
                                                              double theta) {
  const auto chi = chi_of_theta(m.linearity, theta);
  if (!chi) return fail(chi.error());
  const Radial rad = radial(m.r, chi->chi);
  if (!(rad.dpsi > kTiny) || !(rad.psi >= 0.0)) return fail(CameraError::outside_model);
  return CahvoreDirection{o + rad.psi * lambda_hat, rad.dpsi * chi->dchi, rad.psi};
}

tl::expected<Projection, CameraError> project_cahvore(const Cahvore& m, const Vec3& p_world) {
  const Vec3 o = m.o.normalized();
  const Vec3 p = p_world - m.c;
  const double norm = p.norm();
  if (!(norm > kTiny)) return fail(CameraError::behind_camera);
  const double zeta = p.dot(o);
  const Vec3 lambda_v = p - zeta * o;
  const double lambda = lambda_v.norm();
  const Mat3 perp = Mat3::Identity() - o * o.transpose();
  if (lambda <= 1e-12 * norm) {
    // On the axis: θ = 0, q = O + (1 + r0)·λ/ζ to first order.
    if (!(zeta > 0.0)) return fail(CameraError::behind_camera);
    const auto img = cahv_image(m.a, m.h, m.v, o);
    if (!img) return fail(img.error());
    return Projection{img->pixel, img->d_pixel_d_q * (((1.0 + m.r.x()) / zeta) * perp)};
  }
  const Vec3 lambda_hat = lambda_v / lambda;
  const auto sol = solve_pupil_angle(m.e, zeta, lambda);
  if (!sol) return fail(sol.error());
  const auto dir = cahvore_direction(m, o, lambda_hat, sol->theta);
  if (!dir) return fail(dir.error());
  const auto img = cahv_image(m.a, m.h, m.v, dir->q);
  if (!img) return fail(img.error());
  // θ(ζ, λ) implicitly: ∂θ/∂ζ = −sin θ/f_θ, ∂θ/∂λ = cos θ/f_θ; ∂ζ/∂p = Oᵀ, ∂λ/∂p = λ̂ᵀ.
  const double st = std::sin(sol->theta);
  const double ct = std::cos(sol->theta);
  const Eigen::RowVector3d dtheta_dp =
      (-st / sol->f_theta) * o.transpose() + (ct / sol->f_theta) * lambda_hat.transpose();
  const Mat3 dlambda_hat_dp = (perp - lambda_hat * lambda_hat.transpose()) / lambda;
  const Mat3 dq_dp = lambda_hat * (dir->dpsi_dtheta * dtheta_dp) + dir->psi * dlambda_hat_dp;
  return Projection{img->pixel, img->d_pixel_d_q * dq_dp};
}

// ---- per-model directions at infinity and unprojection ---------------------------------------

tl::expected<Vec2, CameraError> direction_cahvore(const Cahvore& m, const Vec3& d) {
  const Vec3 o = m.o.normalized();
  const double zeta = d.dot(o);
  const Vec3 lambda_v = d - zeta * o;
  const double lambda = lambda_v.norm();
  if (lambda <= 1e-12 * d.norm()) {
    if (!(zeta > 0.0)) return fail(CameraError::behind_camera);
    const auto img = cahv_image(m.a, m.h, m.v, o);
    if (!img) return fail(img.error());
    return img->pixel;
  }
  const auto dir = cahvore_direction(m, o, lambda_v / lambda, std::atan2(lambda, zeta));
  if (!dir) return fail(dir.error());
  const auto img = cahv_image(m.a, m.h, m.v, dir->q);
  if (!img) return fail(img.error());
  return img->pixel;
}

tl::expected<Ray, CameraError> unproject_cahv(const Cahv& m, const Vec2& pixel) {
  const Vec3 d = cahv_direction(m.a, m.h, m.v, pixel);
  if (!finite(d)) return fail(CameraError::non_finite);
  return Ray{m.c, d.normalized()};
}

tl::expected<Ray, CameraError> unproject_cahvor(const Cahvor& m, const Vec2& pixel) {
  const Vec3 rp = cahv_direction(m.a, m.h, m.v, pixel);
  if (!finite(rp)) return fail(CameraError::non_finite);
  const Vec3 o = m.o.normalized();
  const double omega = rp.dot(o);
  if (!(omega > kTiny)) return fail(CameraError::outside_model);
  const Vec3 lambda = rp - omega * o;
  const double tau = lambda.squaredNorm() / (omega * omega);
  // The undistorted perpendicular part is u·λ with k1·u + k3·u³ + k5·u⁵ = 1.
  const double k1 = 1.0 + m.r.x();
  const double k3 = m.r.y() * tau;
  const double k5 = m.r.z() * tau * tau;
  double u = 1.0 / (1.0 + m.r.x() + k3 + k5);
  if (!std::isfinite(u) || u <= 0.0) u = 1.0;
  for (int i = 0; i < kMaxNewton; ++i) {
    const double u2 = u * u;
    const double poly = ((k5 * u2 + k3) * u2 + k1) * u - 1.0;
    const double deriv = (5.0 * k5 * u2 + 3.0 * k3) * u2 + k1;
    if (!(deriv > kTiny)) return fail(CameraError::outside_model);
    const double step = poly / deriv;
    u -= step;
    if (!std::isfinite(u) || u <= 0.0) return fail(CameraError::outside_model);
    if (std::abs(step) <= 1e-15 * std::max(1.0, u)) {
      const Vec3 dir = omega * o + u * lambda;
      return Ray{m.c, dir.normalized()};
    }
  }
  return fail(CameraError::no_convergence);
}

tl::expected<Ray, CameraError> unproject_cahvore(const Cahvore& m, const Vec2& pixel) {
  const Vec3 rp = cahv_direction(m.a, m.h, m.v, pixel);
  if (!finite(rp)) return fail(CameraError::non_finite);
  const Vec3 o = m.o.normalized();
  const double zeta = rp.dot(o);
  if (!(zeta > kTiny)) return fail(CameraError::outside_model);
  const Vec3 lambda_v = rp - zeta * o;
  const double lambda = lambda_v.norm();
  const double chi_distorted = lambda / zeta;
  if (chi_distorted < 1e-13) return Ray{m.c, o};
  const auto chi = invert_radial(m.r, chi_distorted);
  if (!chi) return fail(chi.error());
  const auto theta = theta_of_chi(m.linearity, *chi);
  if (!theta) return fail(theta.error());
  if (!(*theta > 0.0 && *theta < math::kPi)) return fail(CameraError::outside_model);
  const double s = pupil_shift(m.e, *theta).s;
  const Vec3 lambda_hat = lambda_v / lambda;
  return Ray{m.c + s * o, std::sin(*theta) * lambda_hat + std::cos(*theta) * o};
}

template <class M>
bool model_finite(const M& m) noexcept {
  return finite(m.c) && finite(m.a) && finite(m.h) && finite(m.v);
}

bool unit(const Vec3& v) noexcept { return std::abs(v.norm() - 1.0) <= kUnitTolerance; }

}  // namespace

// ---- public functions ------------------------------------------------------------------------

std::string_view name(CameraError error) noexcept {
  switch (error) {
    case CameraError::non_finite: return "a model parameter or argument is not finite";
    case CameraError::bad_size: return "bad image size";
    case CameraError::degenerate: return "degenerate model (|A| or |O| not 1, or H, V, A parallel)";
    case CameraError::behind_camera: return "the point is not in front of the camera";
    case CameraError::outside_model: return "outside the region where the model is invertible";
    case CameraError::no_convergence: return "the model's iteration did not converge";
    case CameraError::bad_pair: return "not a usable stereo pair";
  }
  return "?";
}

std::string_view name(CameraModelKind kind) noexcept {
  switch (kind) {
    case CameraModelKind::cahv: return "CAHV";
    case CameraModelKind::cahvor: return "CAHVOR";
    case CameraModelKind::cahvore: return "CAHVORE";
  }
  return "?";
}

CameraModelKind CameraModel::kind() const noexcept {
  return static_cast<CameraModelKind>(geometry.index());
}

namespace {

// One of the vectors every model has (std::get_if, unlike std::visit, cannot throw).
template <typename Get>
const Vec3& common_vector(const CameraModel& model, Get get) noexcept {
  if (const auto* m = std::get_if<Cahv>(&model.geometry)) return get(*m);
  if (const auto* m = std::get_if<Cahvor>(&model.geometry)) return get(*m);
  return get(*std::get_if<Cahvore>(&model.geometry));
}

}  // namespace

const Vec3& CameraModel::c() const noexcept {
  return common_vector(*this, [](const auto& m) -> const Vec3& { return m.c; });
}
const Vec3& CameraModel::a() const noexcept {
  return common_vector(*this, [](const auto& m) -> const Vec3& { return m.a; });
}
const Vec3& CameraModel::h() const noexcept {
  return common_vector(*this, [](const auto& m) -> const Vec3& { return m.h; });
}
const Vec3& CameraModel::v() const noexcept {
  return common_vector(*this, [](const auto& m) -> const Vec3& { return m.v; });
}

tl::expected<void, CameraError> validate(const CameraModel& model) {
  if (model.width_px <= 0 || model.height_px <= 0) return fail(CameraError::bad_size);
  bool finite_params = std::visit([](const auto& m) { return model_finite(m); }, model.geometry);
  if (const auto* m = std::get_if<Cahvor>(&model.geometry)) {
    finite_params = finite_params && finite(m->o) && finite(m->r);
  }
  if (const auto* m = std::get_if<Cahvore>(&model.geometry)) {
    finite_params = finite_params && finite(m->o) && finite(m->r) && finite(m->e) &&
                    std::isfinite(m->linearity);
  }
  if (!finite_params) return fail(CameraError::non_finite);
  if (!unit(model.a())) return fail(CameraError::degenerate);
  if (const auto* m = std::get_if<Cahvor>(&model.geometry); m != nullptr && !unit(m->o)) {
    return fail(CameraError::degenerate);
  }
  if (const auto* m = std::get_if<Cahvore>(&model.geometry)) {
    if (!unit(m->o) || m->linearity < -1.0 || m->linearity > 2.0) {
      return fail(CameraError::degenerate);
    }
  }
  const Vec3& a = model.a();
  const double hs = a.cross(model.h()).norm();
  const double vs = a.cross(model.v()).norm();
  if (!(hs > 1e-9) || !(vs > 1e-9)) return fail(CameraError::degenerate);
  const Vec3 h_unit = (model.h() - model.h().dot(a) * a) / hs;
  const Vec3 v_unit = (model.v() - model.v().dot(a) * a) / vs;
  if (!(h_unit.cross(v_unit).norm() > kParallelSine)) return fail(CameraError::degenerate);
  if (!(std::abs(a.dot(model.v().cross(model.h()))) > 1e-12)) return fail(CameraError::degenerate);
  return {};
}

tl::expected<ImagePlane, CameraError> image_plane(const CameraModel& model) {
  if (auto ok = validate(model); !ok) return fail(ok.error());
  const Vec3& a = model.a();
  ImagePlane p;
  p.hc = model.h().dot(a);
  p.vc = model.v().dot(a);
  const Vec3 hp = model.h() - p.hc * a;
  const Vec3 vp = model.v() - p.vc * a;
  p.hs = hp.norm();
  p.vs = vp.norm();
  p.h_unit = hp / p.hs;
  p.v_unit = vp / p.vs;
  return p;
}

tl::expected<Projection, CameraError> project(const CameraModel& model, const Vec3& p) {
  if (auto ok = validate(model); !ok) return fail(ok.error());
  if (!finite(p)) return fail(CameraError::non_finite);
  switch (model.kind()) {
    case CameraModelKind::cahv: return project_cahv(std::get<Cahv>(model.geometry), p);
    case CameraModelKind::cahvor: return project_cahvor(std::get<Cahvor>(model.geometry), p);
    case CameraModelKind::cahvore: return project_cahvore(std::get<Cahvore>(model.geometry), p);
  }
  return fail(CameraError::degenerate);
}

namespace {

// project_direction without validation (RemapTable validates once).
tl::expected<Vec2, CameraError> project_direction_unchecked(const CameraModel& model,
                                                            const Vec3& d) {
  switch (model.kind()) {
    case CameraModelKind::cahv: {
      const auto& m = std::get<Cahv>(model.geometry);
      const auto img = cahv_image(m.a, m.h, m.v, d);
      if (!img) return fail(img.error());
      return img->pixel;
    }
    case CameraModelKind::cahvor: {
      const auto& m = std::get<Cahvor>(model.geometry);
      const auto dist = cahvor_distort(m, d);
      if (!dist) return fail(dist.error());
      const auto img = cahv_image(m.a, m.h, m.v, dist->p);
      if (!img) return fail(img.error());
      return img->pixel;
    }
    case CameraModelKind::cahvore: return direction_cahvore(std::get<Cahvore>(model.geometry), d);
  }
  return fail(CameraError::degenerate);
}

}  // namespace

tl::expected<Vec2, CameraError> project_direction(const CameraModel& model, const Vec3& d) {
  if (auto ok = validate(model); !ok) return fail(ok.error());
  if (!finite(d)) return fail(CameraError::non_finite);
  if (!(d.norm() > kTiny)) return fail(CameraError::behind_camera);
  return project_direction_unchecked(model, d);
}

tl::expected<Ray, CameraError> unproject(const CameraModel& model, const Vec2& pixel) {
  if (auto ok = validate(model); !ok) return fail(ok.error());
  if (!finite(pixel)) return fail(CameraError::non_finite);
  switch (model.kind()) {
    case CameraModelKind::cahv: return unproject_cahv(std::get<Cahv>(model.geometry), pixel);
    case CameraModelKind::cahvor: return unproject_cahvor(std::get<Cahvor>(model.geometry), pixel);
    case CameraModelKind::cahvore:
      return unproject_cahvore(std::get<Cahvore>(model.geometry), pixel);
  }
  return fail(CameraError::degenerate);
}

tl::expected<CameraModel, CameraError> downsample(const CameraModel& model, int factor) {
  if (auto ok = validate(model); !ok) return fail(ok.error());
  if (factor < 1 || model.width_px / factor < 1 || model.height_px / factor < 1) {
    return fail(CameraError::bad_size);
  }
  CameraModel out = model;
  const auto k = static_cast<double>(factor);
  const double shift = 0.5 * (k - 1.0);
  std::visit(
      [&](auto& m) {
        m.h = (m.h - shift * m.a) / k;
        m.v = (m.v - shift * m.a) / k;
      },
      out.geometry);
  out.width_px = model.width_px / factor;
  out.height_px = model.height_px / factor;
  return out;
}

CameraModel as_model(const Cahv& cahv, int width_px, int height_px) {
  return CameraModel{cahv, width_px, height_px};
}

tl::expected<LinearPair, CameraError> linearize_pair(const CameraModel& left,
                                                     const CameraModel& right,
                                                     const LinearizeOptions& options) {
  const auto pl = image_plane(left);
  if (!pl) return fail(pl.error());
  const auto pr = image_plane(right);
  if (!pr) return fail(pr.error());
  if (!std::isfinite(options.focal_scale)) return fail(CameraError::non_finite);
  if (!(options.focal_scale > 0.0) || options.width_px < 0 || options.height_px < 0) {
    return fail(CameraError::bad_size);
  }
  const Vec3 baseline = right.c() - left.c();
  const double b = baseline.norm();
  if (!(b > 1e-9)) return fail(CameraError::bad_pair);
  const Vec3 b_hat = baseline / b;
  if (!(left.a().dot(right.a()) > 0.0)) return fail(CameraError::bad_pair);
  Vec3 a = left.a() + right.a();
  a -= a.dot(b_hat) * b_hat;
  if (!(a.norm() > 1e-6)) return fail(CameraError::bad_pair);
  a.normalize();
  const Vec3& h_unit = b_hat;
  const Vec3 v_unit = a.cross(h_unit);
  if (!(h_unit.dot(pl->h_unit) > 0.0) || !(v_unit.dot(pl->v_unit) > 0.0)) {
    return fail(CameraError::bad_pair);
  }
  const auto r0 = [](const CameraModel& m) {
    if (const auto* c = std::get_if<Cahvor>(&m.geometry)) return c->r.x();
    if (const auto* c = std::get_if<Cahvore>(&m.geometry)) return c->r.x();
    return 0.0;
  };
  const double f_left = 0.5 * (pl->hs + pl->vs) * (1.0 + r0(left));
  const double f_right = 0.5 * (pr->hs + pr->vs) * (1.0 + r0(right));
  const double f = 0.5 * (f_left + f_right) * options.focal_scale;
  if (!(f > 0.0) || !std::isfinite(f)) return fail(CameraError::degenerate);
  LinearPair out;
  out.width_px = options.width_px > 0 ? options.width_px : left.width_px;
  out.height_px = options.height_px > 0 ? options.height_px : left.height_px;
  const double hc = 0.5 * static_cast<double>(out.width_px - 1);
  const double vc = 0.5 * static_cast<double>(out.height_px - 1);
  const Vec3 h = f * h_unit + hc * a;
  const Vec3 v = f * v_unit + vc * a;
  out.left = Cahv{left.c(), a, h, v};
  out.right = Cahv{right.c(), a, h, v};
  out.focal_px = f;
  out.baseline_m = b;
  return out;
}

tl::expected<RemapTable, CameraError> RemapTable::build(const CameraModel& source,
                                                        const Cahv& target, int width_px,
                                                        int height_px) {
  if (auto ok = validate(source); !ok) return fail(ok.error());
  const CameraModel target_model = as_model(target, std::max(width_px, 1), std::max(height_px, 1));
  if (auto ok = validate(target_model); !ok) return fail(ok.error());
  if (width_px < 1 || height_px < 1 || width_px > kMaxImageSide || height_px > kMaxImageSide ||
      source.width_px < 2 || source.height_px < 2 || source.width_px > kMaxImageSide ||
      source.height_px > kMaxImageSide) {
    return fail(CameraError::bad_size);
  }
  RemapTable t;
  t.width_ = width_px;
  t.height_ = height_px;
  t.source_width_ = source.width_px;
  t.source_height_ = source.height_px;
  t.entries_.assign(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px),
                    Entry{});
  const auto max_x = static_cast<double>(source.width_px - 1);
  const auto max_y = static_cast<double>(source.height_px - 1);
  for (int y = 0; y < height_px; ++y) {
    for (int x = 0; x < width_px; ++x) {
      const Vec3 d = cahv_direction(target.a, target.h, target.v,
                                    Vec2{static_cast<double>(x), static_cast<double>(y)});
      const auto s = project_direction_unchecked(source, d);
      if (!s || !(s->x() >= 0.0 && s->x() <= max_x && s->y() >= 0.0 && s->y() <= max_y)) continue;
      const int x0 = std::min(static_cast<int>(std::floor(s->x())), source.width_px - 2);
      const int y0 = std::min(static_cast<int>(std::floor(s->y())), source.height_px - 2);
      Entry& e = t.entries_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_px) +
                            static_cast<std::size_t>(x)];
      e.x0 = static_cast<std::int16_t>(x0);
      e.y0 = static_cast<std::int16_t>(y0);
      e.wx = static_cast<std::uint16_t>(std::lround((s->x() - x0) * 256.0));
      e.wy = static_cast<std::uint16_t>(std::lround((s->y() - y0) * 256.0));
      ++t.sourced_;
    }
  }
  return t;
}

tl::expected<void, CameraError> RemapTable::apply(GrayView source, GrayImage& target,
                                                  std::uint8_t fill) const {
  if (!source.valid() || source.width != source_width_ || source.height != source_height_) {
    return fail(CameraError::bad_size);
  }
  target.resize(width_, height_);
  const std::ptrdiff_t stride = source.stride;
  std::uint8_t* out = target.data();
  const std::size_t n = entries_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Entry e = entries_[i];
    if (e.x0 < 0) {
      out[i] = fill;
      continue;
    }
    const std::uint8_t* p = source.data + static_cast<std::ptrdiff_t>(e.y0) * stride + e.x0;
    const std::uint32_t wx = e.wx;
    const std::uint32_t wy = e.wy;
    const std::uint32_t top = p[0] * (256U - wx) + p[1] * wx;
    const std::uint32_t bottom = p[stride] * (256U - wx) + p[stride + 1] * wx;
    out[i] = static_cast<std::uint8_t>((top * (256U - wy) + bottom * wy + 32768U) >> 16U);
  }
  return {};
}

}  // namespace mer::platform
