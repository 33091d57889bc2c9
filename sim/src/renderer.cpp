// The CPU ray caster (renderer.hpp).
#include "mer/sim/renderer.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <emmintrin.h>
#include <limits>
#include <numbers>
#include <utility>

#include "mer/platform/rover_dimensions.hpp"
#include "mer/sim/rock_shape.hpp"

namespace mer::sim {

using math::Vec3;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();
constexpr int kBlock = 8;          // pixels per block edge (rock binning)
constexpr int kSuperBlocks = 4;     // blocks per super-block edge
constexpr double kShadowCell_m = 0.5;
constexpr double kMaxShadow_m = 8.0;  // longest shadow drawn (horizontal), m
constexpr std::size_t kRayCacheSize = 8;
constexpr double kWheelHalfWidth_m = 0.5 * platform::rover::kWheelWidth_m;

// ---- small geometry -----------------------------------------------------------------------------

struct Plane {
  Vec3 n;    // outward unit normal
  double d;  // n·x ≤ d inside
};

struct Hit {
  double t = kInf;
  Vec3 n = Vec3::UnitZ();
  Surface surface = Surface::sky;
  std::uint32_t rock = 0;
};

// Möller–Trumbore; t in (t_lo, t_hi).
bool ray_triangle(const Vec3& o, const Vec3& d, const Vec3& p0, const Vec3& p1, const Vec3& p2, double t_lo,
                  double t_hi, double& t_out) {
  const Vec3 e1 = p1 - p0;
  const Vec3 e2 = p2 - p0;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (std::fabs(det) < 1e-14) return false;
  const double inv = 1.0 / det;
  const Vec3 tv = o - p0;
  const double u = tv.dot(pv) * inv;
  if (u < -1e-9 || u > 1.0 + 1e-9) return false;
  const Vec3 qv = tv.cross(e1);
  const double v = d.dot(qv) * inv;
  if (v < -1e-9 || u + v > 1.0 + 1e-9) return false;
  const double t = e2.dot(qv) * inv;
  if (!(t > t_lo && t < t_hi)) return false;
  t_out = t;
  return true;
}

// A convex hull given by its face planes: the entry parameter in (t_lo, t_hi) and the entry
// face. A ray that starts inside does not hit (a shadow ray leaving its own rock). denom(k) is
// planes[k].n · d (a shadow ray's direction is the sun's for every pixel: its denominators are
// computed once per frame).
template <typename Denominator>
bool ray_hull_with(const Vec3& o, Denominator&& denom_of, const Plane* planes, std::size_t count, double t_lo,
                   double t_hi, double& t_out, std::size_t& face) {
  double t0 = -kInf;
  double t1 = t_hi;
  std::size_t entry = count;
  for (std::size_t k = 0; k < count; ++k) {
    const double denom = denom_of(k);
    const double num = planes[k].d - planes[k].n.dot(o);
    if (denom == 0.0) {
      if (num < 0.0) return false;
      continue;
    }
    const double t = num / denom;
    if (denom < 0.0) {
      if (t > t0) {
        t0 = t;
        entry = k;
      }
    } else if (t < t1) {
      t1 = t;
    }
    if (t0 > t1) return false;
  }
  if (entry == count || !(t0 > t_lo) || t0 > t1) return false;
  t_out = t0;
  face = entry;
  return true;
}

bool ray_hull(const Vec3& o, const Vec3& d, const Plane* planes, std::size_t count, double t_lo, double t_hi,
              double& t_out, std::size_t& face) {
  return ray_hull_with(o, [&](std::size_t k) { return planes[k].n.dot(d); }, planes, count, t_lo, t_hi, t_out, face);
}

// 1 / d per axis (±inf on an axis-parallel ray: the slab comparisons still hold), once per ray.
Vec3 inverse_direction(const Vec3& d) { return {1.0 / d.x(), 1.0 / d.y(), 1.0 / d.z()}; }

// Whether a ray (o, inv_d = inverse_direction(d)) meets an axis-aligned box before t_hi (slabs).
bool ray_meets_box(const Vec3& o, const Vec3& inv_d, const Aabb& box, double t_hi) {
  double t0 = 0.0;
  double t1 = t_hi;
  for (int k = 0; k < 3; ++k) {
    const double inv = inv_d[k];
    double ta = (box.lo[k] - o[k]) * inv;
    double tb = (box.hi[k] - o[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = ta > t0 ? ta : t0;
    t1 = tb < t1 ? tb : t1;
    if (t0 > t1) return false;
  }
  return true;
}

// A wheel: a closed cylinder of radius R, half width w about the axle through p.
bool ray_wheel(const Vec3& o, const Vec3& d, const WheelPose& wheel, double t_hi, double& t_out, Vec3& n_out) {
  const Vec3& a = wheel.axle_W;
  const Vec3 w0 = o - wheel.p_W;
  const double oa = w0.dot(a);
  const double da = d.dot(a);
  const Vec3 wp = w0 - oa * a;  // perpendicular parts
  const Vec3 dp = d - da * a;
  const double r = platform::rover::kWheelRadius_m;
  double best = t_hi;
  bool hit = false;
  const double qa = dp.squaredNorm();
  if (qa > 1e-14) {
    const double qb = wp.dot(dp);
    const double qc = wp.squaredNorm() - r * r;
    const double disc = qb * qb - qa * qc;
    if (disc >= 0.0) {
      const double t = (-qb - std::sqrt(disc)) / qa;
      const double s = oa + t * da;
      if (t > 1e-9 && t < best && std::fabs(s) <= kWheelHalfWidth_m) {
        best = t;
        n_out = (wp + t * dp).normalized();
        hit = true;
      }
    }
  }
  if (std::fabs(da) > 1e-14) {
    for (const double side : {-kWheelHalfWidth_m, kWheelHalfWidth_m}) {
      const double t = (side - oa) / da;
      if (!(t > 1e-9 && t < best)) continue;
      if ((wp + t * dp).squaredNorm() > r * r) continue;
      best = t;
      n_out = side > 0.0 ? a : Vec3(-a);
      hit = true;
    }
  }
  if (hit) t_out = best;
  return hit;
}

// A box in the rover frame (slab test on the ray in R).
bool ray_box(const Vec3& o_R, const Vec3& d_R, const RoverBox& box, double t_hi, double& t_out, Vec3& n_R) {
  double t0 = 1e-9;
  double t1 = t_hi;
  int axis = -1;
  double sign = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double lo = box.centre_R[k] - box.half_R[k];
    const double hi = box.centre_R[k] + box.half_R[k];
    if (std::fabs(d_R[k]) < 1e-14) {
      if (o_R[k] < lo || o_R[k] > hi) return false;
      continue;
    }
    double ta = (lo - o_R[k]) / d_R[k];
    double tb = (hi - o_R[k]) / d_R[k];
    double s = -1.0;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1.0;
    }
    if (ta > t0) {
      t0 = ta;
      axis = k;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (axis < 0) return false;
  t_out = t0;
  n_R = Vec3::Zero();
  n_R[axis] = sign;
  return true;
}

// ---- the ground's texture -----------------------------------------------------------------------

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30U)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27U)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31U);
}

constexpr int kLattice = 256;
constexpr std::array<double, 6> kWavelength_m = {0.02, 0.04, 0.08, 0.16, 0.32, 0.64};

struct Texture {
  std::vector<float> lattice;                 // kLattice² values in [−1, 1]
  std::array<double, kWavelength_m.size()> amplitude{};
  std::array<double, kWavelength_m.size()> cos_rot{};
  std::array<double, kWavelength_m.size()> sin_rot{};
  std::array<double, kWavelength_m.size()> offset{};
  std::array<double, kWavelength_m.size()> inv_wavelength{};

  explicit Texture(std::uint64_t seed) : lattice(static_cast<std::size_t>(kLattice) * kLattice) {
    std::uint64_t s = splitmix64(seed ^ 0x7E47U);
    for (float& v : lattice) {
      s = splitmix64(s);
      v = static_cast<float>(static_cast<double>(s >> 11U) * 0x1.0p-53 * 2.0 - 1.0);
    }
    double total = 0.0;
    for (std::size_t k = 0; k < kWavelength_m.size(); ++k) {
      amplitude[k] = std::pow(kWavelength_m[k] / kWavelength_m.back(), 0.45);
      total += amplitude[k];
      const double angle = 0.7 + 1.13 * static_cast<double>(k);  // octaves turned against each other
      cos_rot[k] = std::cos(angle);
      sin_rot[k] = std::sin(angle);
      offset[k] = 1048576.0 + 17.31 * static_cast<double>(k + 1);  // keeps u, v positive over ±20 km
      inv_wavelength[k] = 1.0 / kWavelength_m[k];
    }
    for (double& a : amplitude) a /= total;
  }

  // The octaves two at a time in SSE2 (the x86-64 baseline): per lane exactly the scalar
  // arithmetic of value noise at (u, v) ≥ 0 (the offsets keep them positive and below 2^31 over
  // ±20 km, so truncation to int32 is the floor), the same IEEE operations in the same order, and
  // the terms summed one by one from the coarsest… finest octave order k = 0, 1, …: the bits of a
  // scalar loop. An octave finer than twice the footprint has weight 0 (and weights grow with
  // the wavelength), so a pair whose coarser octave has weight 0 is skipped; a zero-weight
  // octave inside a pair adds ±0, which changes no sum.
  [[nodiscard]] double operator()(double x, double y, double footprint_m) const {
    static_assert(kWavelength_m.size() % 2 == 0, "octaves go in pairs");
    const __m128d one = _mm_set1_pd(1.0);
    const __m128d zero = _mm_setzero_pd();
    const __m128d px = _mm_set1_pd(x);
    const __m128d py = _mm_set1_pd(y);
    const __m128d fp = _mm_set1_pd(1.0 * footprint_m);
    const __m128d two = _mm_set1_pd(2.0);
    const __m128d three = _mm_set1_pd(3.0);
    double sum = 0.0;
    for (std::size_t k = 0; k < kWavelength_m.size(); k += 2) {
      // weight = clamp(λ / footprint − 1, 0, 1), as std::clamp: v < 0 ? 0 : (1 < v ? 1 : v).
      const __m128d raw = _mm_sub_pd(_mm_div_pd(_mm_loadu_pd(&kWavelength_m[k]), fp), one);
      const __m128d below = _mm_cmplt_pd(raw, zero);
      const __m128d above = _mm_cmplt_pd(one, raw);
      const __m128d upper = _mm_or_pd(_mm_and_pd(above, one), _mm_andnot_pd(above, raw));
      const __m128d weight = _mm_andnot_pd(below, upper);  // below: +0
      alignas(16) std::array<double, 2> w{};
      _mm_store_pd(w.data(), weight);
      if (w[1] == 0.0) continue;  // both octaves of the pair fade out
      const __m128d inv = _mm_loadu_pd(&inv_wavelength[k]);
      const __m128d c = _mm_loadu_pd(&cos_rot[k]);
      const __m128d sn = _mm_loadu_pd(&sin_rot[k]);
      const __m128d off = _mm_loadu_pd(&offset[k]);
      const __m128d u = _mm_add_pd(_mm_mul_pd(_mm_sub_pd(_mm_mul_pd(c, px), _mm_mul_pd(sn, py)), inv), off);
      const __m128d v = _mm_add_pd(_mm_mul_pd(_mm_add_pd(_mm_mul_pd(sn, px), _mm_mul_pd(c, py)), inv), off);
      const __m128i lu = _mm_cvttpd_epi32(u);
      const __m128i lv = _mm_cvttpd_epi32(v);
      const __m128d su = _mm_sub_pd(u, _mm_cvtepi32_pd(lu));
      const __m128d sv = _mm_sub_pd(v, _mm_cvtepi32_pd(lv));
      const __m128d wu = _mm_mul_pd(_mm_mul_pd(su, su), _mm_sub_pd(three, _mm_mul_pd(two, su)));
      const __m128d wv = _mm_mul_pd(_mm_mul_pd(sv, sv), _mm_sub_pd(three, _mm_mul_pd(two, sv)));
      alignas(16) std::array<std::int32_t, 4> iu{};
      alignas(16) std::array<std::int32_t, 4> iv{};
      _mm_store_si128(reinterpret_cast<__m128i*>(iu.data()), lu);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
      _mm_store_si128(reinterpret_cast<__m128i*>(iv.data()), lv);  // NOLINT(cppcoreguidelines-pro-type-reinterpret-cast)
      std::array<std::array<double, 2>, 4> corner{};  // (u0 v0), (u1 v0), (u0 v1), (u1 v1) per lane
      for (std::size_t lane = 0; lane < 2; ++lane) {
        const auto u0 = static_cast<unsigned>(iu[lane]) & (kLattice - 1U);
        const auto v0 = static_cast<unsigned>(iv[lane]) & (kLattice - 1U);
        const unsigned u1 = (u0 + 1U) & (kLattice - 1U);
        const unsigned v1 = (v0 + 1U) & (kLattice - 1U);
        const float* row0 = lattice.data() + static_cast<std::size_t>(v0) * kLattice;
        const float* row1 = lattice.data() + static_cast<std::size_t>(v1) * kLattice;
        corner[0][lane] = static_cast<double>(row0[u0]);
        corner[1][lane] = static_cast<double>(row0[u1]);
        corner[2][lane] = static_cast<double>(row1[u0]);
        corner[3][lane] = static_cast<double>(row1[u1]);
      }
      const __m128d c00 = _mm_loadu_pd(corner[0].data());
      const __m128d c10 = _mm_loadu_pd(corner[1].data());
      const __m128d c01 = _mm_loadu_pd(corner[2].data());
      const __m128d c11 = _mm_loadu_pd(corner[3].data());
      const __m128d a = _mm_add_pd(c00, _mm_mul_pd(wu, _mm_sub_pd(c10, c00)));
      const __m128d b = _mm_add_pd(c01, _mm_mul_pd(wu, _mm_sub_pd(c11, c01)));
      const __m128d noise = _mm_add_pd(a, _mm_mul_pd(wv, _mm_sub_pd(b, a)));
      const __m128d term = _mm_mul_pd(_mm_mul_pd(weight, _mm_loadu_pd(&amplitude[k])), noise);
      alignas(16) std::array<double, 2> t{};
      _mm_store_pd(t.data(), term);
      sum += t[0];
      sum += t[1];
    }
    return sum;  // about [−0.5, 0.5]
  }
};

// A standard normal from a counter (Irwin–Hall of four uniforms: mean 0, variance 1).
double gaussian(std::uint64_t key) {
  const std::uint64_t h = splitmix64(key);
  double s = 0.0;
  for (unsigned k = 0; k < 4; ++k) s += static_cast<double>((h >> (16U * k)) & 0xFFFFU) * (1.0 / 65536.0);
  return (s - 2.0) * std::numbers::sqrt3;
}

// std::lround(std::clamp(v, 0, 255)) without the library call: on [0, 255] the fraction
// v − floor(v) is exact, and halves round up (away from zero), as lround does.
std::uint8_t round_to_dn(double v) {
  const double c = std::clamp(v, 0.0, 255.0);
  const int f = static_cast<int>(c);  // c ≥ 0: truncation is the floor
  return static_cast<std::uint8_t>(f + (c - static_cast<double>(f) >= 0.5 ? 1 : 0));
}

// The model's parameters in a fixed order: the key of the ray cache.
std::vector<double> model_key(const platform::CameraModel& m) {
  std::vector<double> key = {static_cast<double>(m.kind()), static_cast<double>(m.width_px),
                             static_cast<double>(m.height_px)};
  const auto put = [&](const Vec3& v) { key.insert(key.end(), {v.x(), v.y(), v.z()}); };
  std::visit(
      [&](const auto& g) {
        put(g.c);
        put(g.a);
        put(g.h);
        put(g.v);
        if constexpr (requires { g.o; }) {
          put(g.o);
          put(g.r);
        }
        // cppcheck-suppress duplicateCondition ; two different requires-expressions (O, R vs E)
        if constexpr (requires { g.e; }) {
          put(g.e);
          key.push_back(g.linearity);
        }
      },
      m.geometry);
  return key;
}

}  // namespace

// ---- sun and rover ------------------------------------------------------------------------------

Vec3 sun_direction_W(double local_solar_time_h, const SunSpec& spec) {
  const double hour_angle = (local_solar_time_h - 12.0) * (math::kPi / 12.0);
  const double phi = spec.latitude_rad;
  const double dec = spec.declination_rad;
  // East, north, up of the unit vector toward the sun.
  const double east = -std::cos(dec) * std::sin(hour_angle);
  const double north = std::cos(phi) * std::sin(dec) - std::sin(phi) * std::cos(dec) * std::cos(hour_angle);
  const double up = std::sin(phi) * std::sin(dec) + std::cos(phi) * std::cos(dec) * std::cos(hour_angle);
  return Vec3(north, -east, up).normalized();  // site frame: x north, y west
}

RoverScene rover_scene_at_rest(const math::Pose3& X_WR, const std::array<double, 4>& steer_rad) {
  RoverScene scene;
  scene.X_WR = X_WR;
  // lf lm lr rf rm rr; the corner wheels' steering in the order lf lr rf rr.
  constexpr std::array<int, 6> kSteer = {0, -1, 1, 2, -1, 3};
  for (std::size_t k = 0; k < 6; ++k) {
    const auto& c = platform::rover::kWheelContact_m[k];
    const Vec3 p_R(c[0], c[1], platform::rover::kWheelRadius_m);
    const double delta = kSteer[k] < 0 ? 0.0 : steer_rad[static_cast<std::size_t>(kSteer[k])];
    const Vec3 axle_R(-std::sin(delta), std::cos(delta), 0.0);
    scene.wheels[k] = WheelPose{X_WR * p_R, X_WR.linear() * axle_R};
  }
  return scene;
}

// ---- the renderer -------------------------------------------------------------------------------

namespace {

// What a block of pixels may meet besides the terrain: a rock, a wheel or a fixed rover part,
// with its bounding sphere.
enum class ObjectKind : std::uint8_t { rock, wheel, arm, panel };
struct SceneObject {
  Vec3 c;
  double r;
  ObjectKind kind;
  std::uint32_t index;
};

}  // namespace

struct Renderer::State {
  const WorldIndex* world;
  std::uint64_t seed;
  RenderSettings settings;
  Texture texture;
  double max_height_m = 0.0;          // no terrain or rock point is higher
  double terrain_max_height_m = 0.0;  // no terrain point is higher
  double res_m = 0.1;

  // Rock hulls, built on first use.
  std::vector<std::int64_t> hull_first;  // −1: not built
  std::vector<std::uint32_t> hull_count;
  std::vector<Plane> planes;
  std::vector<Vec3> sphere_c;  // bounding spheres
  std::vector<double> sphere_r;

  // Rays per model, in the model's frame.
  struct Rays {
    std::vector<double> key;
    int width = 0;
    int height = 0;
    std::vector<Vec3> origin;
    std::vector<Vec3> dir;
    std::vector<float> ifov_rad;  // the angle to the neighbouring pixels' rays
    // Blocks: the cone around each block's rays (apex, axis, cos and sin of the half angle).
    int blocks_x = 0;
    int blocks_y = 0;
    std::vector<Vec3> block_apex, block_axis;
    std::vector<double> block_cos, block_sin, block_spread_m;
    std::vector<Vec3> super_apex, super_axis;
    std::vector<double> super_cos, super_sin, super_spread_m;
    std::vector<Vec3> image_apex, image_axis;  // one cone around every ray of the image
    std::vector<double> image_cos, image_sin, image_spread_m;
  };
  std::vector<Rays> cache;
  std::size_t cache_next = 0;

  // Per frame (kept here so a warm renderer does not allocate): the rocks near the camera, the
  // objects, each block's objects, the blocks' and super-blocks' cones in the world frame.
  std::vector<std::uint32_t> near_rocks;
  std::vector<SceneObject> objects;
  std::vector<std::vector<std::uint32_t>> per_block;
  std::vector<Vec3> block_apex_W, block_axis_W, super_apex_W, super_axis_W;
  std::vector<std::uint32_t> shadow_first, shadow_items;
  std::vector<double> sun_denominator;  // per hull plane: n · sun of this frame (casters only)

  // Tiles whose nodes all lie on one plane (flat or evenly sloped ground): one ray–plane test
  // instead of the cell walk. Per tile: planar flag and the plane n·p = d (n up).
  std::vector<std::uint8_t> tile_planar;
  std::vector<Plane> tile_plane;
  std::vector<double> tile_min_z, tile_max_z;
  std::vector<TileBounds> tiles;  // WorldIndex::tile of every tile (a ray asks for one per pixel)

  void build_tile_planes() {
    const WorldIndex& w = *world;
    const Terrain& terrain = w.terrain();
    const std::vector<double>& hts = terrain.heights();
    const std::size_t px = terrain.points_x();
    const double ox = terrain.spec().origin_x_m;
    const double oy = terrain.spec().origin_y_m;
    tile_planar.assign(w.tiles_x() * w.tiles_y(), 0);
    tile_min_z.assign(w.tiles_x() * w.tiles_y(), 0.0);
    tile_max_z.assign(w.tiles_x() * w.tiles_y(), 0.0);
    tile_plane.assign(w.tiles_x() * w.tiles_y(), Plane{Vec3::UnitZ(), 0.0});
    tiles.resize(w.tiles_x() * w.tiles_y());
    const auto node = [&](std::size_t ix, std::size_t iy) {
      return Vec3(ox + static_cast<double>(ix) * res_m, oy + static_cast<double>(iy) * res_m, hts[iy * px + ix]);
    };
    for (std::size_t ty = 0; ty < w.tiles_y(); ++ty) {
      for (std::size_t tx = 0; tx < w.tiles_x(); ++tx) {
        const TileBounds b = w.tile(tx, ty);
        tiles[ty * w.tiles_x() + tx] = b;
        tile_min_z[ty * w.tiles_x() + tx] = b.min_z_m;
        tile_max_z[ty * w.tiles_x() + tx] = b.max_z_m;
        const Vec3 p0 = node(b.cells.cx0, b.cells.cy0);
        const Vec3 p1 = node(b.cells.cx1 + 1, b.cells.cy0);
        const Vec3 p2 = node(b.cells.cx0, b.cells.cy1 + 1);
        Vec3 n = (p1 - p0).cross(p2 - p0);
        if (!(n.norm() > 0.0)) continue;
        n.normalize();
        const double d = n.dot(p0);
        bool planar = true;
        for (std::size_t iy = b.cells.cy0; planar && iy <= b.cells.cy1 + 1; ++iy) {
          for (std::size_t ix = b.cells.cx0; ix <= b.cells.cx1 + 1; ++ix) {
            if (std::fabs(n.dot(node(ix, iy)) - d) > 1e-9) {
              planar = false;
              break;
            }
          }
        }
        const std::size_t t = ty * w.tiles_x() + tx;
        tile_planar[t] = planar ? 1 : 0;
        tile_plane[t] = Plane{n, d};
      }
    }
  }

  State(const WorldIndex& w, std::uint64_t s, const RenderSettings& rs)
      : world(&w), seed(s), settings(rs), texture(s) {
    const Terrain& terrain = w.terrain();
    res_m = terrain.spec().resolution_m;
    max_height_m = -kInf;
    for (const double h : terrain.heights()) max_height_m = std::max(max_height_m, h);
    terrain_max_height_m = max_height_m;
    const std::size_t n = w.rock_count();
    hull_first.assign(n, -1);
    hull_count.assign(n, 0);
    sphere_c.resize(n);
    sphere_r.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      const Aabb& b = w.rock(k).box;
      sphere_c[k] = 0.5 * (b.lo + b.hi);
      sphere_r[k] = 0.5 * (b.hi - b.lo).norm();
      max_height_m = std::max(max_height_m, b.hi.z());
    }
    build_tile_planes();
  }

  const Plane* hull(std::size_t k, std::size_t& count) {
    if (hull_first[k] < 0) {
      const Terrain& terrain = world->terrain();
      const Rock& rock = terrain.rocks()[k];
      const std::vector<Vertex> v = rock_hull_vertices(rock, terrain);
      std::vector<int> faces;
      const int nf = rock_hull_faces(rock.shape, faces);
      hull_first[k] = static_cast<std::int64_t>(planes.size());
      std::size_t at = 0;
      for (int f = 0; f < nf; ++f) {
        const auto m = static_cast<std::size_t>(faces[at]);
        const auto vec = [&](std::size_t i) {
          const Vertex& p = v[static_cast<std::size_t>(faces[at + 1 + i])];
          return Vec3(p[0], p[1], p[2]);
        };
        // Newell's normal: robust for any planar polygon.
        Vec3 normal = Vec3::Zero();
        Vec3 centre = Vec3::Zero();
        for (std::size_t i = 0; i < m; ++i) {
          const Vec3 a = vec(i);
          const Vec3 b = vec((i + 1) % m);
          normal += a.cross(b);
          centre += a;
        }
        centre /= static_cast<double>(m);
        at += m + 1;
        if (!(normal.norm() > 1e-12)) continue;
        normal.normalize();
        planes.push_back(Plane{normal, normal.dot(centre)});
      }
      hull_count[k] = static_cast<std::uint32_t>(static_cast<std::int64_t>(planes.size()) - hull_first[k]);
    }
    count = hull_count[k];
    return planes.data() + hull_first[k];
  }

  tl::expected<const Rays*, platform::CameraError> rays_for(const platform::CameraModel& model) {
    std::vector<double> key = model_key(model);
    for (const Rays& r : cache) {
      if (r.key == key) return &r;
    }
    Rays r;
    r.key = std::move(key);
    r.width = model.width_px;
    r.height = model.height_px;
    const std::size_t n = static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height);
    r.origin.resize(n);
    r.dir.resize(n);
    for (int y = 0; y < r.height; ++y) {
      for (int x = 0; x < r.width; ++x) {
        const auto ray = platform::unproject(model, math::Vec2(x, y));
        if (!ray) return tl::unexpected(ray.error());
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x);
        r.origin[i] = ray->origin;
        r.dir[i] = ray->direction;
      }
    }
    r.ifov_rad.resize(n);
    for (int y = 0; y < r.height; ++y) {
      for (int x = 0; x < r.width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x);
        const std::size_t ix = x + 1 < r.width ? i + 1 : i - 1;
        const std::size_t iy = y + 1 < r.height ? i + static_cast<std::size_t>(r.width) : i - static_cast<std::size_t>(r.width);
        const double ax = std::acos(std::clamp(r.dir[i].dot(r.dir[ix]), -1.0, 1.0));
        const double ay = r.height > 1 ? std::acos(std::clamp(r.dir[i].dot(r.dir[iy]), -1.0, 1.0)) : ax;
        r.ifov_rad[i] = static_cast<float>(std::max(ax, ay));
      }
    }
    build_cones(r, kBlock, r.block_apex, r.block_axis, r.block_cos, r.block_sin, r.block_spread_m, r.blocks_x,
                r.blocks_y);
    int sx = 0;
    int sy = 0;
    build_cones(r, kBlock * kSuperBlocks, r.super_apex, r.super_axis, r.super_cos, r.super_sin, r.super_spread_m, sx,
                sy);
    build_cones(r, std::max(r.width, r.height), r.image_apex, r.image_axis, r.image_cos, r.image_sin,
                r.image_spread_m, sx, sy);
    if (cache.size() < kRayCacheSize) {
      cache.push_back(std::move(r));
      return &cache.back();
    }
    cache[cache_next] = std::move(r);
    const Rays* out = &cache[cache_next];
    cache_next = (cache_next + 1) % kRayCacheSize;
    return out;
  }

  static void build_cones(const Rays& r, int edge, std::vector<Vec3>& apex, std::vector<Vec3>& axis,
                          std::vector<double>& cos_a, std::vector<double>& sin_a, std::vector<double>& spread,
                          int& bx, int& by) {
    bx = (r.width + edge - 1) / edge;
    by = (r.height + edge - 1) / edge;
    const auto nb = static_cast<std::size_t>(bx) * static_cast<std::size_t>(by);
    apex.assign(nb, Vec3::Zero());
    axis.assign(nb, Vec3::Zero());
    cos_a.assign(nb, 1.0);
    sin_a.assign(nb, 0.0);
    spread.assign(nb, 0.0);
    for (int b = 0; b < by; ++b) {
      for (int a = 0; a < bx; ++a) {
        const std::size_t k = static_cast<std::size_t>(b) * static_cast<std::size_t>(bx) + static_cast<std::size_t>(a);
        const int x0 = a * edge;
        const int y0 = b * edge;
        const int x1 = std::min(r.width, x0 + edge);
        const int y1 = std::min(r.height, y0 + edge);
        Vec3 sum = Vec3::Zero();
        Vec3 o = Vec3::Zero();
        double count = 0.0;
        for (int y = y0; y < y1; ++y) {
          for (int x = x0; x < x1; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x);
            sum += r.dir[i];
            o += r.origin[i];
            count += 1.0;
          }
        }
        const Vec3 ax = sum.normalized();
        o /= count;
        double min_cos = 1.0;
        double spread_m = 0.0;
        for (int y = y0; y < y1; ++y) {
          for (int x = x0; x < x1; ++x) {
            const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x);
            min_cos = std::min(min_cos, ax.dot(r.dir[i]));
            spread_m = std::max(spread_m, (r.origin[i] - o).norm());
          }
        }
        // Half a pixel's angle more, so a ray between two pixels' rays is inside.
        const double half = std::acos(std::clamp(min_cos, -1.0, 1.0)) + 0.75 * static_cast<double>(r.ifov_rad[static_cast<std::size_t>(y0) * static_cast<std::size_t>(r.width) + static_cast<std::size_t>(x0)]);
        apex[k] = o;
        axis[k] = ax;
        cos_a[k] = std::cos(std::min(half, math::kPi));
        sin_a[k] = std::sin(std::min(half, math::kPi));
        spread[k] = spread_m + 1e-6;
      }
    }
  }
};

namespace {

// Whether a sphere (c, r) meets a cone (apex o, unit axis a, half angle α as cos, sin).
bool sphere_in_cone(const Vec3& c, double r, const Vec3& o, const Vec3& a, double cos_a, double sin_a) {
  const Vec3 v = c - o;
  const double dist = v.norm();
  if (dist <= r) return true;
  const double sin_b = r / dist;
  const double cos_b = std::sqrt(1.0 - sin_b * sin_b);
  if (cos_a <= -cos_b) return true;  // α + β ≥ π (both angles in [0, π]): the cone covers it
  const double cos_ab = cos_a * cos_b - sin_a * sin_b;  // cos(α + β)
  return v.dot(a) >= dist * cos_ab;
}

}  // namespace

Renderer::Renderer(const WorldIndex& world, std::uint64_t seed, const RenderSettings& settings)
    : state_(std::make_unique<State>(world, seed, settings)) {}
Renderer::Renderer(Renderer&& other) noexcept = default;
Renderer& Renderer::operator=(Renderer&& other) noexcept = default;
Renderer::~Renderer() = default;

const RenderSettings& Renderer::settings() const noexcept { return state_->settings; }

// One image's work: what the frame's rays may meet, the shadow casters, and the per-pixel trace
// and shading, each a member so no one function carries the whole renderer.
struct Renderer::Frame {
  using Kind = ObjectKind;
  using Object = SceneObject;

  State& st;
  const State::Rays& rays;
  const RoverScene& scene;
  const WorldIndex& world;
  const Terrain& terrain;
  const RenderSettings& cfg;
  const math::Pose3& X_WR;
  math::Mat3 R_WR;
  Vec3 camera_W;
  Vec3 sun;
  bool sun_up;
  const std::vector<double>& heights;
  std::size_t px;
  double ox, oy, res;
  std::vector<Object>& objects;
  std::vector<std::vector<std::uint32_t>>& per_block;
  double shadow_len = 0.0;
  Vec3 inv_sun;
  Vec3 sun_xy;
  const RoverBox arm_box = stowed_arm();
  const RoverBox panel_box = solar_panel();
  double gx0 = 0.0, gy0 = 0.0;
  std::size_t gn = 0;

  Frame(State& state, const State::Rays& r, const RoverScene& sc, const Vec3& sun_W, const Vec3& c_R)
      : st(state), rays(r), scene(sc), world(*state.world), terrain(state.world->terrain()), cfg(state.settings),
        X_WR(sc.X_WR), R_WR(sc.X_WR.linear()), camera_W(sc.X_WR * c_R), sun(sun_W.normalized()),
        sun_up(sun.z() > 1e-3), heights(terrain.heights()), px(terrain.points_x()), ox(terrain.spec().origin_x_m),
        oy(terrain.spec().origin_y_m), res(state.res_m), objects(state.objects), per_block(state.per_block),
        inv_sun(inverse_direction(sun)), sun_xy(sun.x(), sun.y(), 0.0) {}

  // 1. The objects each block of pixels may meet: rocks near the camera, the rover's parts.
  void gather_objects() {
    world.rocks_in_disc(camera_W.x(), camera_W.y(), cfg.rock_range_m, st.near_rocks);
    objects.clear();
    for (const std::uint32_t k : st.near_rocks) objects.push_back({st.sphere_c[k], st.sphere_r[k], Kind::rock, k});
    if (!scene.visible) return;
    const double wheel_r = std::hypot(platform::rover::kWheelRadius_m, kWheelHalfWidth_m);
    for (std::uint32_t k = 0; k < 6; ++k) objects.push_back({scene.wheels[k].p_W, wheel_r, Kind::wheel, k});
    objects.push_back({X_WR * arm_box.centre_R, arm_box.half_R.norm(), Kind::arm, 0});
    objects.push_back({X_WR * panel_box.centre_R, panel_box.half_R.norm(), Kind::panel, 0});
  }

  // The blocks of super-block s whose cone meets object o.
  void bin_in_super_block(std::uint32_t o, std::size_t s, int sbx) {
    const Object& obj = objects[o];
    const int sx = static_cast<int>(s) % sbx;
    const int sy = static_cast<int>(s) / sbx;
    for (int by = sy * kSuperBlocks; by < std::min(rays.blocks_y, (sy + 1) * kSuperBlocks); ++by) {
      for (int bx = sx * kSuperBlocks; bx < std::min(rays.blocks_x, (sx + 1) * kSuperBlocks); ++bx) {
        const std::size_t b =
            static_cast<std::size_t>(by) * static_cast<std::size_t>(rays.blocks_x) + static_cast<std::size_t>(bx);
        if (sphere_in_cone(obj.c, obj.r + rays.block_spread_m[b], st.block_apex_W[b], st.block_axis_W[b],
                           rays.block_cos[b], rays.block_sin[b])) {
          per_block[b].push_back(o);
        }
      }
    }
  }

  void bin_objects() {
    per_block.resize(static_cast<std::size_t>(rays.blocks_x) * static_cast<std::size_t>(rays.blocks_y));
    for (std::vector<std::uint32_t>& b : per_block) b.clear();
    const auto to_world = [&](const std::vector<Vec3>& apex, const std::vector<Vec3>& axis, std::vector<Vec3>& apex_W,
                              std::vector<Vec3>& axis_W) {
      apex_W.resize(apex.size());
      axis_W.resize(axis.size());
      for (std::size_t k = 0; k < apex.size(); ++k) {
        apex_W[k] = X_WR * apex[k];
        axis_W[k] = R_WR * axis[k];
      }
    };
    to_world(rays.block_apex, rays.block_axis, st.block_apex_W, st.block_axis_W);
    to_world(rays.super_apex, rays.super_axis, st.super_apex_W, st.super_axis_W);
    const int sbx = (rays.blocks_x + kSuperBlocks - 1) / kSuperBlocks;
    const Vec3 image_apex_W = X_WR * rays.image_apex[0];
    const Vec3 image_axis_W = R_WR * rays.image_axis[0];
    for (std::uint32_t o = 0; o < objects.size(); ++o) {
      // Outside the whole image's cone: in no block (most rocks around a 45° camera).
      if (!sphere_in_cone(objects[o].c, objects[o].r + rays.image_spread_m[0], image_apex_W, image_axis_W,
                          rays.image_cos[0], rays.image_sin[0])) {
        continue;
      }
      for (std::size_t s = 0; s < rays.super_apex.size(); ++s) {
        if (sphere_in_cone(objects[o].c, objects[o].r + rays.super_spread_m[s], st.super_apex_W[s],
                           st.super_axis_W[s], rays.super_cos[s], rays.super_sin[s])) {
          bin_in_super_block(o, s, sbx);
        }
      }
    }
  }

  // 2. Shadow casters: per 0.5 m ground cell, the rocks whose shadow can reach it, as compressed
  // rows (cell → rocks) in the state's buffers.
  [[nodiscard]] std::size_t cell_of(double v, double v0) const {
    return static_cast<std::size_t>(std::clamp(std::floor((v - v0) / kShadowCell_m), 0.0, static_cast<double>(gn - 1)));
  }
  // The cells rock k's shadow can fall on: its footprint swept away from the sun.
  template <typename Visit>
  void shadow_cells_of(std::uint32_t k, Visit&& visit) const {
    const Aabb& b = world.rock(k).box;
    const double height = b.hi.z() - b.lo.z();
    const Vec3 shift = -sun_xy * std::min(shadow_len * height, kMaxShadow_m);
    const double x_lo = std::min(b.lo.x(), b.lo.x() + shift.x());
    const double x_hi = std::max(b.hi.x(), b.hi.x() + shift.x());
    const double y_lo = std::min(b.lo.y(), b.lo.y() + shift.y());
    const double y_hi = std::max(b.hi.y(), b.hi.y() + shift.y());
    for (std::size_t cy = cell_of(y_lo, gy0); cy <= cell_of(y_hi, gy0); ++cy) {
      for (std::size_t cx = cell_of(x_lo, gx0); cx <= cell_of(x_hi, gx0); ++cx) visit(cy * gn + cx);
    }
  }
  void build_shadow_grid() {
    st.shadow_first.clear();
    st.shadow_items.clear();
    shadow_len = sun_up ? std::min(kMaxShadow_m, 1.0 / std::max(1e-3, sun.z())) : 0.0;
    gx0 = camera_W.x() - cfg.rock_range_m - kMaxShadow_m;
    gy0 = camera_W.y() - cfg.rock_range_m - kMaxShadow_m;
    gn = static_cast<std::size_t>(std::ceil(2.0 * (cfg.rock_range_m + kMaxShadow_m) / kShadowCell_m));
    if (!cfg.shadows || !sun_up) return;
    std::vector<std::uint32_t>& first = st.shadow_first;
    first.assign(gn * gn + 1, 0);
    for (const std::uint32_t k : st.near_rocks) shadow_cells_of(k, [&](std::size_t c) { ++first[c + 1]; });
    for (std::size_t c = 0; c < gn * gn; ++c) first[c + 1] += first[c];
    st.shadow_items.resize(first.back());
    std::vector<std::uint32_t> fill(first.begin(), first.end() - 1);
    for (const std::uint32_t k : st.near_rocks) shadow_cells_of(k, [&](std::size_t c) { st.shadow_items[fill[c]++] = k; });
    // Every caster's hull, and its planes' denominators against the sun.
    for (const std::uint32_t k : st.near_rocks) {
      std::size_t count = 0;
      static_cast<void>(st.hull(k, count));
    }
    st.sun_denominator.resize(st.planes.size());
    for (const std::uint32_t k : st.near_rocks) {
      std::size_t count = 0;
      const Plane* planes = st.hull(k, count);
      double* denom = st.sun_denominator.data() + (planes - st.planes.data());
      for (std::size_t f = 0; f < count; ++f) denom[f] = planes[f].n.dot(sun);
    }
  }

  // ---- terrain ---------------------------------------------------------------------------------

  // Two triangles of cell (cx, cy) for the ray's stretch [c0, c1]; true on a hit.
  bool hit_in_cell(const Vec3& o, const Vec3& d, std::size_t cx, std::size_t cy, double c0, double c1, Hit& hit) const {
    const double h00 = heights[cy * px + cx];
    const double h10 = heights[cy * px + cx + 1];
    const double h01 = heights[(cy + 1) * px + cx];
    const double h11 = heights[(cy + 1) * px + cx + 1];
    const double zc0 = o.z() + c0 * d.z();
    const double zc1 = o.z() + c1 * d.z();
    if (std::min(zc0, zc1) > std::max({h00, h10, h01, h11}) + 1e-9 ||
        std::max(zc0, zc1) < std::min({h00, h10, h01, h11}) - 1e-9) {
      return false;
    }
    const double x0 = ox + static_cast<double>(cx) * res;
    const double y0 = oy + static_cast<double>(cy) * res;
    const Vec3 p00(x0, y0, h00);
    const Vec3 p10(x0 + res, y0, h10);
    const Vec3 p01(x0, y0 + res, h01);
    const Vec3 p11(x0 + res, y0 + res, h11);
    double t = 0.0;
    const double lo_t = std::max(0.0, c0 - 1e-7);
    const double hi_t = std::min(hit.t, c1 + 1e-7);
    bool found = false;
    if (ray_triangle(o, d, p00, p10, p01, lo_t, hi_t, t)) {
      hit = Hit{t, (p10 - p00).cross(p01 - p00).normalized(), Surface::ground, 0};
      found = true;
    }
    if (ray_triangle(o, d, p10, p11, p01, lo_t, std::min(hit.t, hi_t), t)) {
      hit = Hit{t, (p11 - p10).cross(p01 - p10).normalized(), Surface::ground, 0};
      found = true;
    }
    return found;
  }

  // A planar tile: one ray–plane test within [t0, t1].
  static bool hit_plane(const Plane& pl, const Vec3& o, const Vec3& d, double t0, double t1, Hit& hit) {
    const double denom = pl.n.dot(d);
    if (!(denom < 0.0)) return false;
    const double t = (pl.d - pl.n.dot(o)) / denom;
    if (!(t >= t0 && t <= t1)) return false;
    hit = Hit{t, pl.n, Surface::ground, 0};
    return true;
  }

  // One tile of the walk; false stops it (a hit, or nothing more to find).
  bool visit_tile(const Vec3& o, const Vec3& d, std::size_t tx, std::size_t ty, double t0, double t1, Hit& hit) const {
    if (t0 >= hit.t) return false;
    const std::size_t tile_k = ty * world.tiles_x() + tx;
    const double z0 = o.z() + t0 * d.z();
    const double z1 = o.z() + t1 * d.z();
    if (std::min(z0, z1) > st.tile_max_z[tile_k] + 1e-9) return !(d.z() >= 0.0 && z0 > st.terrain_max_height_m);
    if (std::max(z0, z1) < st.tile_min_z[tile_k] - 1e-9 && t0 > 0.0) return true;  // under the tile
    if (st.tile_planar[tile_k] != 0) {
      return !hit_plane(st.tile_plane[tile_k], o, d, std::max(0.0, t0 - 1e-9), std::min(t1 + 1e-9, hit.t), hit);
    }
    const TileBounds& tb = st.tiles[tile_k];
    bool found = false;
    WorldIndex::walk_grid(tb.x0_m, tb.y0_m, res, tb.cells.cx1 - tb.cells.cx0 + 1, tb.cells.cy1 - tb.cells.cy0 + 1, o, d,
                          std::min(t1 + 1e-9, hit.t), [&](std::size_t ix, std::size_t iy, double c0, double c1) {
                            found = hit_in_cell(o, d, tb.cells.cx0 + ix, tb.cells.cy0 + iy, c0, c1, hit);
                            return !found;
                          });
    return !found;
  }

  // The common case first: the ray meets a planar tile right where the skip put it.
  bool hit_in_start_tile(const Vec3& o, const Vec3& d, Hit& hit) const {
    const double tile_m = res * static_cast<double>(WorldIndex::kTileCells);
    const double fx = std::floor((o.x() - ox) / tile_m);
    const double fy = std::floor((o.y() - oy) / tile_m);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < static_cast<double>(world.tiles_x()) && fy < static_cast<double>(world.tiles_y()))) {
      return false;
    }
    const std::size_t tile_k = static_cast<std::size_t>(fy) * world.tiles_x() + static_cast<std::size_t>(fx);
    if (st.tile_planar[tile_k] == 0) return false;
    Hit candidate = hit;
    if (!hit_plane(st.tile_plane[tile_k], o, d, 0.0, hit.t, candidate) || !(candidate.t < hit.t)) return false;
    const Vec3 p = o + candidate.t * d;
    // Strictly inside the tile's footprint (the last tiles may be smaller: their own bounds).
    const TileBounds& tb = st.tiles[tile_k];
    if (!(p.x() > tb.x0_m && p.x() < tb.x1_m && p.y() > tb.y0_m && p.y() < tb.y1_m)) return false;
    hit = candidate;
    return true;
  }

  // The walk starts where the ray comes down to the highest ground (nothing of the terrain is
  // above it), so a camera looking down from above the terrain skips the tiles in between.
  void trace_terrain(const Vec3& o_ray, const Vec3& d, double t_hi, Hit& hit) const {
    double t_skip = 0.0;
    if (o_ray.z() > st.terrain_max_height_m) {
      if (d.z() >= 0.0) return;
      t_skip = std::max(0.0, (o_ray.z() - st.terrain_max_height_m - 1e-3) / -d.z());  // 1 mm above
      if (t_skip >= t_hi) return;
    }
    const Vec3 o = o_ray + t_skip * d;
    hit.t -= t_skip;
    if (!hit_in_start_tile(o, d, hit)) {
      world.for_each_tile_along(o, d, t_hi - t_skip, [&](std::size_t tx, std::size_t ty, double t0, double t1) {
        return visit_tile(o, d, tx, ty, t0, t1, hit);
      });
    }
    hit.t += t_skip;
  }

  // ---- rocks, the rover ------------------------------------------------------------------------

  // A dome's smooth normal: its ellipsoid's, above the ground.
  [[nodiscard]] Vec3 dome_normal(std::uint32_t k, const Vec3& p, const Vec3& facet) const {
    const Rock& rock = terrain.rocks()[k];
    const RockFrame& f = world.rock(k).frame;
    if (rock.shape != RockShape::dome || !(p.z() > f.ground_z_m)) return facet;
    const double a = 0.5 * rock.diameter_m;
    const double c = std::max(1e-3, f.top_z_m - f.ground_z_m);
    const Vec3 g((p.x() - rock.x_m) / (a * a), (p.y() - rock.y_m) / (a * a), (p.z() - f.ground_z_m) / (c * c));
    return g.norm() > 1e-12 ? Vec3(g.normalized()) : facet;
  }

  void trace_rock(std::uint32_t k, const Vec3& o, const Vec3& d, const Vec3& inv_d, Hit& hit) const {
    if (!ray_meets_box(o, inv_d, world.rock(k).box, hit.t)) return;
    std::size_t count = 0;
    const Plane* planes = st.hull(k, count);
    double t = 0.0;
    std::size_t face = 0;
    if (!ray_hull(o, d, planes, count, 1e-9, hit.t, t, face)) return;
    hit = Hit{t, dome_normal(k, o + t * d, planes[face].n), Surface::rock, k};
  }

  void trace_object(const Object& obj, std::size_t i, const Vec3& o, const Vec3& d, const Vec3& inv_d, Hit& hit) const {
    double t = 0.0;
    Vec3 normal = Vec3::Zero();
    switch (obj.kind) {
      case Kind::rock: trace_rock(obj.index, o, d, inv_d, hit); return;
      case Kind::wheel:
        if (ray_wheel(o, d, scene.wheels[obj.index], hit.t, t, normal)) hit = Hit{t, normal, Surface::wheel, 0};
        return;
      case Kind::arm:
        if (ray_box(rays.origin[i], rays.dir[i], arm_box, hit.t, t, normal)) hit = Hit{t, R_WR * normal, Surface::arm, 0};
        return;
      case Kind::panel:
        if (ray_box(rays.origin[i], rays.dir[i], panel_box, hit.t, t, normal)) {
          hit = Hit{t, R_WR * normal, Surface::panel, 0};
        }
        return;
    }
  }

  [[nodiscard]] bool in_shadow(const Vec3& p, const Vec3& normal, std::uint32_t self_rock, bool on_rock) {
    if (st.shadow_first.empty()) return false;
    const double fx = std::floor((p.x() - gx0) / kShadowCell_m);
    const double fy = std::floor((p.y() - gy0) / kShadowCell_m);
    if (fx < 0.0 || fy < 0.0 || fx >= static_cast<double>(gn) || fy >= static_cast<double>(gn)) return false;
    const Vec3 start = p + 1e-4 * normal;
    const std::size_t c = static_cast<std::size_t>(fy) * gn + static_cast<std::size_t>(fx);
    for (std::uint32_t at = st.shadow_first[c]; at < st.shadow_first[c + 1]; ++at) {
      const std::uint32_t k = st.shadow_items[at];
      if (on_rock && k == self_rock) continue;  // convex: a lit face never shadows itself
      if (!ray_meets_box(start, inv_sun, world.rock(k).box, kInf)) continue;
      std::size_t count = 0;
      const Plane* planes = st.hull(k, count);
      const double* denom = st.sun_denominator.data() + (planes - st.planes.data());
      double t = 0.0;
      std::size_t face = 0;
      if (ray_hull_with(start, [denom](std::size_t f) { return denom[f]; }, planes, count, 0.0, kInf, t, face)) {
        return true;
      }
    }
    return false;
  }

  // ---- shading -----------------------------------------------------------------------------------

  [[nodiscard]] double albedo_at(Surface s, const Vec3& p, double footprint) const {
    switch (s) {
      case Surface::ground: return 0.50 * (1.0 + 2.0 * st.texture(p.x(), p.y(), footprint));
      case Surface::rock: return 0.38 * (1.0 + 2.0 * st.texture(p.x() + 0.61 * p.z(), p.y() - 0.83 * p.z() + 31.0, footprint));
      case Surface::wheel: return 0.30 * (1.0 + 0.6 * st.texture(p.x() + 57.0, p.y() + p.z(), footprint));
      case Surface::arm: return 0.62;
      case Surface::panel: return 0.22;
      case Surface::sky: return 0.0;
    }
    return 0.0;
  }

  // The DN (before noise) of pixel i whose ray (o, d) met `hit`.
  [[nodiscard]] double shade(std::size_t i, const Vec3& o, const Vec3& d, const Hit& hit) {
    const Vec3 p = o + hit.t * d;
    Vec3 nrm = hit.n;
    if (nrm.dot(d) > 0.0) nrm = -nrm;
    const double cos_i = std::max(0.2, std::fabs(nrm.dot(d)));
    const double footprint = hit.t * static_cast<double>(rays.ifov_rad[i]) / cos_i;
    const double lambert = std::max(0.0, nrm.dot(sun));
    // The rover's parts take no shadow test (the rocks around it rarely reach that high).
    const bool lit = sun_up && lambert > 0.0 &&
                     (is_rover(hit.surface) || !(cfg.shadows && in_shadow(p, nrm, hit.rock, hit.surface == Surface::rock)));
    const double direct = lit ? lambert : 0.0;
    return cfg.exposure_dn * albedo_at(hit.surface, p, footprint) * (cfg.ambient + (1.0 - cfg.ambient) * direct);
  }

  // 3. One pixel: its ray against the terrain, then the objects of its block; shaded, noisy, 8-bit.
  void pixel(int x, int y, std::uint64_t noise_base, RenderedImage& out) {
    const std::size_t i = static_cast<std::size_t>(y) * static_cast<std::size_t>(rays.width) + static_cast<std::size_t>(x);
    const Vec3 o = X_WR * rays.origin[i];
    const Vec3 d = R_WR * rays.dir[i];
    const double t_max = cfg.max_range_m;
    Hit hit;
    hit.t = t_max;
    trace_terrain(o, d, t_max, hit);
    const std::size_t b =
        static_cast<std::size_t>(y / kBlock) * static_cast<std::size_t>(rays.blocks_x) + static_cast<std::size_t>(x / kBlock);
    const std::vector<std::uint32_t>& in_block = per_block[b];
    if (!in_block.empty()) {
      const Vec3 inv_d = inverse_direction(d);
      for (const std::uint32_t oi : in_block) trace_object(objects[oi], i, o, d, inv_d, hit);
    }
    double value = cfg.exposure_dn * 0.62 * (1.0 + 0.15 * d.z());  // sky
    if (hit.surface != Surface::sky && hit.t < t_max) {
      value = shade(i, o, d, hit);
      out.range_m[i] = static_cast<float>(hit.t);
      out.surface[i] = hit.surface;
    }
    if (cfg.noise) value += cfg.noise_dn * gaussian(noise_base + i);
    out.image.data()[i] = round_to_dn(value);
  }
};

tl::expected<platform::GrayImage, platform::CameraError> fixed_parts_view(const platform::CameraModel& model_R) {
  if (auto ok = platform::validate(model_R); !ok) return tl::unexpected(ok.error());
  platform::GrayImage view(model_R.width_px, model_R.height_px, 0);
  const std::array<RoverBox, 2> parts = {stowed_arm(), solar_panel()};
  for (int y = 0; y < model_R.height_px; ++y) {
    for (int x = 0; x < model_R.width_px; ++x) {
      const auto ray = platform::unproject(model_R, math::Vec2(x, y));
      if (!ray) return tl::unexpected(ray.error());
      for (const RoverBox& part : parts) {
        double t = 0.0;
        Vec3 normal = Vec3::Zero();
        if (ray_box(ray->origin, ray->direction, part, kInf, t, normal)) view.at(x, y) = 255;
      }
    }
  }
  return view;
}

tl::expected<void, platform::CameraError> Renderer::render(const platform::CameraModel& model_R,
                                                           const RoverScene& scene, const Vec3& sun_W,
                                                           std::uint64_t frame_key, RenderedImage& out) {
  if (auto ok = platform::validate(model_R); !ok) return tl::unexpected(ok.error());
  State& st = *state_;
  const auto cached = st.rays_for(model_R);
  if (!cached) return tl::unexpected(cached.error());
  const State::Rays& rays = **cached;
  Frame frame(st, rays, scene, sun_W, model_R.c());
  frame.gather_objects();
  frame.bin_objects();
  frame.build_shadow_grid();
  const std::size_t n = static_cast<std::size_t>(rays.width) * static_cast<std::size_t>(rays.height);
  out.image.resize(rays.width, rays.height);
  out.range_m.assign(n, kNaNf);
  out.surface.assign(n, Surface::sky);
  const std::uint64_t noise_base = splitmix64(st.seed ^ splitmix64(frame_key + 0x5EEDULL));
  for (int y = 0; y < rays.height; ++y) {
    for (int x = 0; x < rays.width; ++x) frame.pixel(x, y, noise_base, out);
  }
  return {};
}

}  // namespace mer::sim
