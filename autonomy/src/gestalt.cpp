// GESTALT terrain assessment (gestalt.hpp). The rules where the paper is silent are listed in
// autonomy/README.md ("GESTALT"); the comments here say why the arithmetic is done this way.
//
// Exactness and order independence: every point is quantised to whole millimetres (window-
// relative x, y; z relative to the rover) and summed into int64 moments, so the per-cell and
// per-disc sums are exact and the same whatever order the points arrive in. Everything after
// the sums is a fixed sequence of double operations on those integers: the map is bit-identical
// for any permutation of the input.
#include "mer/autonomy/gestalt.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>

#include "disc_filter.hpp"

namespace mer::autonomy {

namespace {

using detail::Disc;
using detail::disc_filter;

constexpr double kMmPerM = 1000.0;
// A plane fit needs its points spread at least this far (standard deviation along the narrower
// horizontal axis): a thinner strip of data at a partial disc's rim does not fix a tilt (5 cm
// still lets the forward view assess the rover's own cells from their partial discs).
constexpr double kMinPlaneSpread_mm = 50.0;
constexpr std::int16_t kUnknownKey = std::numeric_limits<std::int16_t>::max();
constexpr std::int64_t kNoCell = std::numeric_limits<std::int64_t>::min();
constexpr int kIndexBits = 12;  // side ≤ 64 ⇒ side² ≤ 4096 cells
constexpr std::int64_t kIndexSpan = std::int64_t{1} << kIndexBits;

std::int64_t floor_div(std::int64_t a, std::int64_t b) noexcept {
  const std::int64_t q = a / b;
  return (a % b != 0 && ((a < 0) != (b < 0))) ? q - 1 : q;
}

std::int16_t make_key(std::uint8_t goodness, Reason reason) noexcept {
  return static_cast<std::int16_t>((static_cast<unsigned>(goodness) << 3U) |
                                   static_cast<unsigned>(reason));
}
std::uint8_t key_goodness(std::int16_t key) noexcept {
  return static_cast<std::uint8_t>(static_cast<unsigned>(key) >> 3U);
}
Reason key_reason(std::int16_t key) noexcept {
  return static_cast<Reason>(static_cast<unsigned>(key) & 7U);
}

// Whole millimetres, rounded half away from zero (inline: libm's llround is a call per
// coordinate). Precondition: |m| ≤ 1e9 (checked by the callers).
std::int64_t quantise_mm(double m) noexcept {
  const double mm = m * kMmPerM;
  // mm ± 0.5 without a branch on the sign (a point's z sign is a coin toss): x + (−0.5) is x −
  // 0.5 exactly, and −0.0 gives −0.5, which truncates to 0 as 0.5 does.
  return static_cast<std::int64_t>(mm + std::copysign(0.5, mm));
}

// Linear goodness: 255 at or below lo, 0 at or above hi, rounded down in between (so rounding
// never makes a cell look better than its value).
std::uint8_t linear_goodness(double value, double lo, double hi) noexcept {
  if (!(value > lo)) return 255;
  if (value >= hi) return 0;
  const double g = std::floor(255.0 * (hi - value) / (hi - lo));
  return static_cast<std::uint8_t>(std::clamp(g, 0.0, 255.0));
}

// The ten point moments, window-relative millimetres, summed exactly.
constexpr std::size_t kMaxSupport = 3;  // nav.step_support_points' upper bound
using Extremes = std::array<std::int32_t, kMaxSupport>;

struct Moments {
  std::int64_t n = 0, x = 0, y = 0, z = 0, xx = 0, xy = 0, yy = 0, xz = 0, yz = 0, zz = 0;

  void add_point(std::int64_t px, std::int64_t py, std::int64_t pz) noexcept {
    ++n;
    x += px;
    y += py;
    z += pz;
    xx += px * px;
    xy += px * py;
    yy += py * py;
    xz += px * pz;
    yz += py * pz;
    zz += pz * pz;
  }
  Moments& operator+=(const Moments& o) noexcept {
    n += o.n;
    x += o.x;
    y += o.y;
    z += o.z;
    xx += o.xx;
    xy += o.xy;
    yy += o.yy;
    xz += o.xz;
    yz += o.yz;
    zz += o.zz;
    return *this;
  }
  Moments& operator-=(const Moments& o) noexcept {
    n -= o.n;
    x -= o.x;
    y -= o.y;
    z -= o.z;
    xx -= o.xx;
    xy -= o.xy;
    yy -= o.yy;
    xz -= o.xz;
    yz -= o.yz;
    zz -= o.zz;
    return *this;
  }
};

// Means and centred second moments (per point) of a set of points, in mm / mm².
struct Centred {
  double mx = 0.0, my = 0.0, mz = 0.0;
  double vxx = 0.0, vxy = 0.0, vyy = 0.0, vxz = 0.0, vyz = 0.0, vzz = 0.0;
};
Centred centred(const Moments& m) noexcept {
  const auto n = static_cast<double>(m.n);
  Centred c;
  c.mx = static_cast<double>(m.x) / n;
  c.my = static_cast<double>(m.y) / n;
  c.mz = static_cast<double>(m.z) / n;
  c.vxx = static_cast<double>(m.xx) / n - c.mx * c.mx;
  c.vxy = static_cast<double>(m.xy) / n - c.mx * c.my;
  c.vyy = static_cast<double>(m.yy) / n - c.my * c.my;
  c.vxz = static_cast<double>(m.xz) / n - c.mx * c.mz;
  c.vyz = static_cast<double>(m.yz) / n - c.my * c.mz;
  c.vzz = static_cast<double>(m.zz) / n - c.mz * c.mz;
  return c;
}

// z = mz + a (x − mx) + b (y − my): the least-squares plane through the centroid.
struct Plane {
  bool ok = false;
  double a = 0.0, b = 0.0;
  double mx = 0.0, my = 0.0, mz = 0.0;
  double cos_tilt = 1.0;
  double tilt_deg = 0.0;
  double rough_mm = 0.0;

  [[nodiscard]] double at(double x, double y) const noexcept {
    return mz + a * (x - mx) + b * (y - my);
  }
};

Plane fit_plane(const Moments& m) noexcept {
  Plane p;
  if (m.n < 3) return p;
  const Centred c = centred(m);
  // Smaller eigenvalue of the horizontal covariance: the spread along the narrower axis.
  const double half_trace = 0.5 * (c.vxx + c.vyy);
  const double half_diff = 0.5 * (c.vxx - c.vyy);
  const double lambda_min = half_trace - std::sqrt(half_diff * half_diff + c.vxy * c.vxy);
  if (!(lambda_min >= kMinPlaneSpread_mm * kMinPlaneSpread_mm)) return p;
  const double det = c.vxx * c.vyy - c.vxy * c.vxy;
  p.a = (c.vxz * c.vyy - c.vyz * c.vxy) / det;
  p.b = (c.vyz * c.vxx - c.vxz * c.vxy) / det;
  p.mx = c.mx;
  p.my = c.my;
  p.mz = c.mz;
  const double g2 = p.a * p.a + p.b * p.b;
  p.cos_tilt = 1.0 / std::sqrt(1.0 + g2);
  p.tilt_deg = math::rad_to_deg(std::atan(std::sqrt(g2)));
  // Vertical residual variance of the fit, then along the normal (× cos²).
  const double vertical = std::max(0.0, c.vzz - p.a * c.vxz - p.b * c.vyz);
  p.rough_mm = std::sqrt(vertical / (1.0 + g2));
  p.ok = true;
  return p;
}

// The even-odd point-in-polygon test along one horizontal line: the x of every edge crossing
// the line y (the edges with one end strictly above it), so that (x, y) is inside the polygon
// when an odd number of them are greater than x.
void polygon_crossings(std::span<const math::Vec2> poly, double y, std::vector<double>& out) {
  const std::size_t n = poly.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const double xi = poly[i].x();
    const double yi = poly[i].y();
    const double xj = poly[j].x();
    const double yj = poly[j].y();
    if ((yi > y) != (yj > y)) out.push_back((xj - xi) * (y - yi) / (yj - yi) + xi);
  }
}

// out(r, c) = in(r + drow, c + dcol), `fill` where that lies outside: in place, row by row in
// the order that reads every source row before it is overwritten (no allocation).
template <class T>
void shift_grid(std::vector<T>& grid, int side, std::int64_t drow, std::int64_t dcol, T fill) {
  if (grid.empty()) return;
  const auto s = static_cast<std::ptrdiff_t>(side);
  const auto dc = static_cast<std::ptrdiff_t>(std::clamp<std::int64_t>(dcol, -side, side));
  const auto dr = static_cast<std::ptrdiff_t>(std::clamp<std::int64_t>(drow, -side, side));
  const auto shift_row = [&](std::ptrdiff_t r) {
    const auto dst = grid.begin() + r * s;
    const std::ptrdiff_t sr = r + dr;
    if (sr < 0 || sr >= s) {
      std::fill(dst, dst + s, fill);
      return;
    }
    const auto src = grid.begin() + sr * s;
    // Columns c with 0 ≤ c + dc < side take src[c + dc]; the rest the fill.
    const std::ptrdiff_t lo = std::max<std::ptrdiff_t>(0, -dc);
    const std::ptrdiff_t hi = std::min<std::ptrdiff_t>(s, s - dc);
    if (lo < hi) {
      if (dc >= 0) {
        std::copy(src + lo + dc, src + hi + dc, dst + lo);  // reads ahead of the writes (same row when dr = 0)
      } else {
        std::copy_backward(src + lo + dc, src + hi + dc, dst + hi);
      }
    }
    std::fill(dst, dst + std::min(lo, s), fill);
    std::fill(dst + std::max<std::ptrdiff_t>(hi, 0), dst + s, fill);
  };
  if (dr >= 0) {
    for (std::ptrdiff_t r = 0; r < s; ++r) shift_row(r);
  } else {
    for (std::ptrdiff_t r = s - 1; r >= 0; --r) shift_row(r);
  }
}

}  // namespace

// ---- parameters --------------------------------------------------------------------------------

tl::expected<GestaltParams, std::string> GestaltParams::from(const platform::ParamSet& p) {
  GestaltParams g;
  g.cell_m = p.get("nav.grid_cell_m");
  g.grid_size_m = p.get("nav.grid_size_m");
  g.rover_disc_radius_m = p.get("rover_disc_radius_m");
  g.web_disc_radius_m = p.get("nav.web_disc_radius_m");
  g.step_min_m = p.get("nav.step_min_m");
  g.step_max_m = p.get("nav.step_max_m");
  g.step_sigma_k = p.get("nav.step_sigma_k");
  g.step_support_points = static_cast<int>(p.get("nav.step_support_points"));
  g.tilt_min_deg = p.get("nav.tilt_min_deg");
  g.tilt_max_deg = p.get("nav.tilt_max_deg");
  g.rough_min_m = p.get("nav.rough_min_m");
  g.rough_max_m = p.get("nav.rough_max_m");
  g.cell_min_points = static_cast<int>(p.get("nav.cell_min_points"));
  g.disc_min_cells = static_cast<int>(p.get("nav.disc_min_cells"));
  g.layers = static_cast<int>(p.get("nav.goodness_layers"));
  g.fov_edge_m = p.get("nav.fov_edge_m");
  g.map_radius_m = p.get("nav.map_radius_m");
  if (std::string why = g.check(); !why.empty()) return tl::unexpected(std::move(why));
  return g;
}

int GestaltParams::side_cells() const noexcept {
  if (!(cell_m > 0.0) || !std::isfinite(grid_size_m / cell_m)) return 0;
  return static_cast<int>(std::lround(grid_size_m / cell_m));
}

std::string GestaltParams::check() const {
  const auto finite_all = {cell_m,       grid_size_m,  rover_disc_radius_m, web_disc_radius_m,
                           step_min_m,   step_max_m,   step_sigma_k,        tilt_min_deg,
                           tilt_max_deg, rough_min_m,  rough_max_m,         fov_edge_m,
                           map_radius_m};
  for (const double v : finite_all) {
    if (!std::isfinite(v)) return "GESTALT parameters must be finite numbers";
  }
  const double cell_mm = cell_m * kMmPerM;
  if (!(cell_m >= 0.01) || std::fabs(cell_mm - std::round(cell_mm)) > 1e-6) {
    return "nav.grid_cell_m must be a whole number of millimetres, at least 0.01 m";
  }
  const int side = side_cells();
  if (side < 8 || std::cmp_greater(side, kernel::kMapMaxSide)) {
    return "nav.grid_size_m / nav.grid_cell_m must be 8.." + std::to_string(kernel::kMapMaxSide) +
           " cells (the kernel's snapshot holds at most " + std::to_string(kernel::kMapMaxSide) +
           " a side); it is " + std::to_string(side);
  }
  if (!(rover_disc_radius_m > 0.0) || rover_disc_radius_m > 0.5 * grid_size_m) {
    return "rover_disc_radius_m must be positive and fit the grid";
  }
  if (!(web_disc_radius_m > 0.0) || web_disc_radius_m > rover_disc_radius_m) {
    return "nav.web_disc_radius_m must be in (0, rover_disc_radius_m]";
  }
  if (!(step_min_m >= 0.0) || !(step_min_m < step_max_m)) return "need 0 <= nav.step_min_m < nav.step_max_m";
  if (!(tilt_min_deg >= 0.0) || !(tilt_min_deg < tilt_max_deg) || tilt_max_deg >= 90.0) {
    return "need 0 <= nav.tilt_min_deg < nav.tilt_max_deg < 90";
  }
  if (!(rough_min_m >= 0.0) || !(rough_min_m < rough_max_m)) return "need 0 <= nav.rough_min_m < nav.rough_max_m";
  if (!(step_sigma_k >= 0.0)) return "nav.step_sigma_k must be >= 0";
  if (cell_min_points < 1) return "nav.cell_min_points must be >= 1";
  if (disc_min_cells < 3) return "nav.disc_min_cells must be >= 3";
  if (layers < 1 || layers > kLayerCount) return "nav.goodness_layers must be 1..7";
  if (!(fov_edge_m >= 0.0)) return "nav.fov_edge_m must be >= 0";
  if (!(map_radius_m > 0.0)) return "nav.map_radius_m must be positive";
  return {};
}

std::string_view name(Reason r) noexcept {
  switch (r) {
    case Reason::none: return "none";
    case Reason::step: return "step";
    case Reason::tilt: return "tilt";
    case Reason::rough: return "rough";
    case Reason::unknown: return "unknown";
  }
  return "?";
}

std::string_view name(GestaltError e) noexcept {
  switch (e) {
    case GestaltError::bad_pose: return "bad_pose";
    case GestaltError::too_many_points: return "too_many_points";
    case GestaltError::bad_polygon: return "bad_polygon";
  }
  return "?";
}

// ---- the per-update work ------------------------------------------------------------------------

namespace {

struct Geometry {
  int side = 0;
  std::int64_t cell_mm = 0;
  Disc rover;      // the rover disc (plane fits, max count)
  Disc web;        // the WEB disc (steps)
  Disc inner;      // WEB-disc centres whose disc fits inside the rover disc
  Disc edge_band;  // erosion of the field of view by fov_edge_m
  std::array<Disc, kLayerCount> shrink;  // layer L: radius 6 − L cells
  std::array<Disc, kLayerCount> grow;    // layer L: radius 6 − L + ½ cells (0 for layer 6)
};

Geometry geometry_of(const GestaltParams& p) {
  Geometry g;
  g.side = p.side_cells();
  g.cell_mm = std::llround(p.cell_m * kMmPerM);
  g.rover = Disc::of_radius(p.rover_disc_radius_m / p.cell_m);
  g.web = Disc::of_radius(p.web_disc_radius_m / p.cell_m);
  g.inner = Disc::of_radius((p.rover_disc_radius_m - p.web_disc_radius_m) / p.cell_m);
  g.edge_band = Disc::of_radius(p.fov_edge_m / p.cell_m);
  for (int L = 0; L < kLayerCount; ++L) {
    const auto s = static_cast<double>(kLayerCount - 1 - L);
    g.shrink[static_cast<std::size_t>(L)] = Disc::of_radius(s);
    g.grow[static_cast<std::size_t>(L)] = Disc::of_radius(s > 0.0 ? s + 0.5 : 0.0);
  }
  return g;
}

}  // namespace

// Buffers one update needs, reused from update to update, and the discs of the geometry.
struct GestaltMap::Impl {
  Geometry geo;                     // computed on the first update (side == 0 until then)
  std::vector<Moments> cell;        // per cell, this update's points (only cells with data)
  std::vector<Moments> prefix;      // per row: side + 1 running sums of `cell`
  std::vector<Extremes> zhi;        // per cell: its kMaxSupport highest points, mm, highest first (zhi[0]: max)
  std::vector<Extremes> zlo;        // per cell: its kMaxSupport lowest points negated, mm (−zlo[0]: min)
  std::vector<std::int32_t> data;   // 1 when the cell holds ≥ cell_min_points
  std::vector<std::int32_t> data_prefix;
  std::vector<Plane> plane;         // per cell: its rover disc's fit
  std::vector<double> elev_hi;      // per cell with data: min(mean + k·σ, max), mm
  std::vector<double> elev_lo;      // per cell with data: max(mean − k·σ, min), mm
  std::vector<double> web_step;     // per cell with a plane: its WEB disc's step, mm (−inf: none)
  std::vector<double> step;         // per cell: the largest WEB step in its rover disc, mm
  std::vector<std::int64_t> top_key;     // per cell: elevation key for the max-count argmax
  std::vector<std::int64_t> top_of_disc;
  std::vector<std::int16_t> fresh_key;  // this update's goodness (+ reason); kUnknownKey: none
  std::vector<std::uint8_t> mask;
  std::vector<std::int16_t> shrunk, published;
  std::vector<std::uint8_t> scratch8;
  std::vector<std::int16_t> scratch16;
  std::vector<double> crossings;            // the field-of-view polygon's crossings of one row
  std::vector<std::uint8_t> cell_of_mm;     // window-relative mm -> cell column (or row): side <= 64
  std::int64_t cell_of_mm_for = 0;          // the cell size it was built for
  std::vector<std::int16_t> shrink_levels;  // the fresh map's row reductions, shared by every layer's shrink
  std::vector<double> scratch_d;
  std::vector<std::int64_t> scratch64;
  std::vector<std::int32_t> fresh_count;
};


GestaltMap::GestaltMap(const GestaltParams& params)
    : params_(params), side_(params.side_cells()) {
  const auto n = static_cast<std::size_t>(side_) * static_cast<std::size_t>(side_);
  for (int L = 0; L < kLayerCount; ++L) {
    const auto l = static_cast<std::size_t>(L);
    layer_key_[l].assign(n, kUnknownKey);
    grown_key_[l].assign(n, kUnknownKey);
  }
  key_.assign(n, kUnknownKey);
  max_count_.assign(n, 0);
  last_stats_.assign(n, CellStats{});
  last_assessment_.assign(n, CellAssessment{});
  seen_.assign(n, 0);
  interior_.assign(n, 0);
}

GestaltMap::Scratch::Scratch() : impl_(std::make_unique<Impl>()) {}
GestaltMap::Scratch::~Scratch() = default;
// A copy gets buffers of its own (their contents never outlive an update).
GestaltMap::Scratch::Scratch(const Scratch& /*other*/) : impl_(std::make_unique<Impl>()) {}
// cppcheck-suppress operatorEqVarError  ; impl_ is deliberately kept: the buffers are ours
GestaltMap::Scratch& GestaltMap::Scratch::operator=(const Scratch& other) noexcept {
  if (this == &other) return *this;
  return *this;  // keep our own buffers
}
GestaltMap::Scratch::Scratch(Scratch&& other) noexcept = default;
GestaltMap::Scratch& GestaltMap::Scratch::operator=(Scratch&& other) noexcept = default;

tl::expected<GestaltMap, std::string> GestaltMap::create(const GestaltParams& params) {
  if (std::string why = params.check(); !why.empty()) return tl::unexpected(std::move(why));
  return GestaltMap(params);
}

std::size_t GestaltMap::index(int row, int col) const noexcept {
  return static_cast<std::size_t>(row) * static_cast<std::size_t>(side_) +
         static_cast<std::size_t>(col);
}

double GestaltMap::origin_x_m() const noexcept {
  return static_cast<double>(col0_) * params_.cell_m;
}
double GestaltMap::origin_y_m() const noexcept {
  return static_cast<double>(row0_) * params_.cell_m;
}

bool GestaltMap::cell_of(double x_m, double y_m, int& row, int& col) const noexcept {
  if (!std::isfinite(x_m) || !std::isfinite(y_m)) return false;
  const double c = std::floor((x_m - origin_x_m()) / params_.cell_m);
  const double r = std::floor((y_m - origin_y_m()) / params_.cell_m);
  if (c < 0.0 || r < 0.0 || c >= side_ || r >= side_) return false;
  col = static_cast<int>(c);
  row = static_cast<int>(r);
  return true;
}

math::Vec2 GestaltMap::cell_centre(int row, int col) const noexcept {
  return {origin_x_m() + (col + 0.5) * params_.cell_m, origin_y_m() + (row + 0.5) * params_.cell_m};
}

bool GestaltMap::known(int row, int col) const noexcept {
  return key_[index(row, col)] != kUnknownKey;
}
std::uint8_t GestaltMap::goodness(int row, int col) const noexcept {
  return known(row, col) ? key_goodness(key_[index(row, col)]) : 0;
}
Reason GestaltMap::reason(int row, int col) const noexcept {
  return known(row, col) ? key_reason(key_[index(row, col)]) : Reason::unknown;
}
bool GestaltMap::known_in_layer(int layer, int row, int col) const noexcept {
  if (layer < 0 || layer >= kLayerCount) return false;
  return grown_key_[static_cast<std::size_t>(layer)][index(row, col)] != kUnknownKey;
}
std::uint8_t GestaltMap::layer_goodness(int layer, int row, int col) const noexcept {
  if (!known_in_layer(layer, row, col)) return 255;
  return key_goodness(grown_key_[static_cast<std::size_t>(layer)][index(row, col)]);
}
int GestaltMap::max_count(int row, int col) const noexcept {
  return max_count_[index(row, col)];
}
CellStats GestaltMap::cell_stats(int row, int col) const noexcept {
  return last_stats_[index(row, col)];
}
CellAssessment GestaltMap::assessment(int row, int col) const noexcept {
  return last_assessment_[index(row, col)];
}
bool GestaltMap::seen(int row, int col) const noexcept { return seen_[index(row, col)] != 0; }
bool GestaltMap::interior(int row, int col) const noexcept {
  return interior_[index(row, col)] != 0;
}

kernel::GoodnessMap GestaltMap::snapshot() const {
  kernel::GoodnessMap m;
  m.origin_x_m = origin_x_m();
  m.origin_y_m = origin_y_m();
  m.cell_m = params_.cell_m;
  m.cols = static_cast<std::uint16_t>(side_);
  m.rows = static_cast<std::uint16_t>(side_);
  for (int r = 0; r < side_; ++r) {
    for (int c = 0; c < side_; ++c) {
      if (known(r, c)) m.set(static_cast<std::size_t>(r), static_cast<std::size_t>(c), goodness(r, c));
    }
  }
  return m;
}

void GestaltMap::reset() {
  const GestaltParams p = params_;
  const std::uint64_t skipped = skipped_;
  const std::uint64_t assessed = assessments_;
  *this = GestaltMap(p);
  skipped_ = skipped;
  assessments_ = assessed;
}

void GestaltMap::recentre(const math::Vec3& p_SR) {
  const auto cell_mm = std::llround(params_.cell_m * kMmPerM);
  const std::int64_t col = floor_div(quantise_mm(p_SR.x()), cell_mm);
  const std::int64_t row = floor_div(quantise_mm(p_SR.y()), cell_mm);
  const std::int64_t col0 = col - side_ / 2;
  const std::int64_t row0 = row - side_ / 2;
  if (!centred_) {
    col0_ = col0;
    row0_ = row0;
    centred_ = true;
    return;
  }
  const std::int64_t dc = col0 - col0_;
  const std::int64_t dr = row0 - row0_;
  if (dc == 0 && dr == 0) return;
  for (int L = 0; L < kLayerCount; ++L) {
    const auto l = static_cast<std::size_t>(L);
    shift_grid(layer_key_[l], side_, dr, dc, kUnknownKey);
    shift_grid(grown_key_[l], side_, dr, dc, kUnknownKey);
  }
  shift_grid(key_, side_, dr, dc, kUnknownKey);
  shift_grid(max_count_, side_, dr, dc, 0);
  shift_grid(last_stats_, side_, dr, dc, CellStats{});
  shift_grid(last_assessment_, side_, dr, dc, CellAssessment{});
  shift_grid(seen_, side_, dr, dc, std::uint8_t{0});
  shift_grid(interior_, side_, dr, dc, std::uint8_t{0});
  col0_ = col0;
  row0_ = row0;
}

void GestaltMap::forget_beyond_radius(const math::Vec3& p_SR) {
  const double r2 = params_.map_radius_m * params_.map_radius_m;
  for (int r = 0; r < side_; ++r) {
    for (int c = 0; c < side_; ++c) {
      const math::Vec2 q = cell_centre(r, c);
      const double dx = q.x() - p_SR.x();
      const double dy = q.y() - p_SR.y();
      if (dx * dx + dy * dy <= r2) continue;
      const std::size_t i = index(r, c);
      for (int L = 0; L < kLayerCount; ++L) {
        const auto l = static_cast<std::size_t>(L);
        layer_key_[l][i] = kUnknownKey;
        grown_key_[l][i] = kUnknownKey;
      }
      key_[i] = kUnknownKey;
      max_count_[i] = 0;
    }
  }
}

void GestaltMap::move_to(const math::Vec3& p_SR) {
  if (!p_SR.allFinite()) return;
  recentre(p_SR);
  forget_beyond_radius(p_SR);
}

namespace {

using Impl = GestaltMap::Impl;
constexpr double kNone = -std::numeric_limits<double>::infinity();

// Where a point lands: the window's corner and the rover's height, in whole millimetres.
struct Window {
  int side = 0;
  std::int64_t cell_mm = 0;
  std::int64_t x0_mm = 0;
  std::int64_t y0_mm = 0;
  std::int64_t z_ref_mm = 0;
};

// The kMaxSupport largest values seen, largest first (a multiset statistic: independent of the
// order the values arrive in).
void keep_largest(Extremes& e, std::int32_t v) noexcept {
  for (std::int32_t& slot : e) {
    if (v > slot) std::swap(v, slot);
  }
}

bool far_out(const math::Vec3& p) noexcept {
  return std::fabs(p.x()) > 1e9 || std::fabs(p.y()) > 1e9 || std::fabs(p.z()) > 1e9;
}

// 1. Exact integer moments per cell; cells with fewer than min_points points have no data (and
//    no weight in any plane fit).
void bin_points(std::span<const math::Vec3> p_S, const Window& win, int min_points, Impl& w,
                UpdateStats& stats) {
  const auto n = static_cast<std::size_t>(win.side) * static_cast<std::size_t>(win.side);
  w.cell.assign(n, Moments{});
  Extremes none{};
  none.fill(std::numeric_limits<std::int32_t>::min());
  w.zhi.assign(n, none);
  w.zlo.assign(n, none);
  const std::int64_t span_mm = win.side * win.cell_mm;
  const auto max_dz_mm = static_cast<std::int64_t>(kMaxRelativeZ_m * kMmPerM);
  // v / cell_mm for every window-relative millimetre (an integer divide per coordinate is on
  // the critical path of the binning; the table is span_mm bytes, L1-resident).
  if (w.cell_of_mm.size() != static_cast<std::size_t>(span_mm) || w.cell_of_mm_for != win.cell_mm) {
    w.cell_of_mm_for = win.cell_mm;
    w.cell_of_mm.resize(static_cast<std::size_t>(span_mm));
    for (std::int64_t v = 0; v < span_mm; ++v) w.cell_of_mm[static_cast<std::size_t>(v)] = static_cast<std::uint8_t>(v / win.cell_mm);
  }
  // Consecutive points mostly fall in the same cell (stereo gives them image row by image row):
  // they are summed in a local run and added to the cell when the run ends. Integer sums, so the
  // cell's moments are the same whatever the grouping.
  Moments* const cells = w.cell.data();
  const std::uint8_t* const cell_of = w.cell_of_mm.data();
  const auto side = static_cast<std::size_t>(win.side);
  std::size_t binned = 0;
  Moments run;
  std::size_t run_cell = n;  // none
  // The run's kMaxSupport highest and lowest too: the cell's are the largest of its old ones and
  // the run's (the top k of a union is the top k of the two top-k sets: still exact).
  Extremes run_hi = none;
  Extremes run_lo = none;
  const auto flush = [&] {
    if (run_cell == n) return;
    cells[run_cell] += run;
    for (const std::int32_t v : run_hi) keep_largest(w.zhi[run_cell], v);
    for (const std::int32_t v : run_lo) keep_largest(w.zlo[run_cell], v);
  };
  for (const math::Vec3& p : p_S) {
    // Not finite or beyond ±1e9 m (far_out): NaN compares false.
    const bool near = std::fabs(p.x()) <= 1e9 && std::fabs(p.y()) <= 1e9 && std::fabs(p.z()) <= 1e9;
    if (!near) continue;
    const std::int64_t x = quantise_mm(p.x()) - win.x0_mm;
    const std::int64_t y = quantise_mm(p.y()) - win.y0_mm;
    const std::int64_t z = quantise_mm(p.z()) - win.z_ref_mm;
    if (static_cast<std::uint64_t>(x) >= static_cast<std::uint64_t>(span_mm) ||
        static_cast<std::uint64_t>(y) >= static_cast<std::uint64_t>(span_mm) || z > max_dz_mm || z < -max_dz_mm) {
      continue;  // outside the window (a negative x or y wraps to a huge unsigned), or too high or low
    }
    const std::size_t i = static_cast<std::size_t>(cell_of[y]) * side + cell_of[x];
    if (i != run_cell) {
      flush();
      run = Moments{};
      run_hi = none;
      run_lo = none;
      run_cell = i;
    }
    run.add_point(x, y, z);
    keep_largest(run_hi, static_cast<std::int32_t>(z));
    keep_largest(run_lo, static_cast<std::int32_t>(-z));
    ++binned;
  }
  flush();
  stats.points_binned += binned;
  w.data.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (w.cell[i].n >= min_points) {
      w.data[i] = 1;
      ++stats.cells_with_data;
    } else {
      w.cell[i] = Moments{};
    }
  }
}

// 2. The plane fit of every rover disc with enough cells of data (disc sums by row prefix sums).
void fit_planes(const Geometry& geo, int disc_min_cells, Impl& w) {
  const int side = geo.side;
  detail::row_prefix_sums(w.cell, side, w.prefix);
  detail::row_prefix_sums(w.data, side, w.data_prefix);
  w.plane.assign(w.cell.size(), Plane{});
  // Only rover discs that can hold a cell of data: the data's bounding box grown by the disc's
  // reach (every other disc counts 0 cells of data, below disc_min_cells ≥ 3).
  int r_lo = side;
  int r_hi = -1;
  int c_lo = side;
  int c_hi = -1;
  for (int r = 0; r < side; ++r) {
    const auto row = static_cast<std::size_t>(r) * static_cast<std::size_t>(side + 1);
    if (w.data_prefix[row + static_cast<std::size_t>(side)] == 0) continue;  // the row's total
    r_lo = std::min(r_lo, r);
    r_hi = r;
    for (int c = 0; c < side; ++c) {
      if (w.data[static_cast<std::size_t>(r) * static_cast<std::size_t>(side) + static_cast<std::size_t>(c)] == 0) continue;
      c_lo = std::min(c_lo, c);
      c_hi = std::max(c_hi, c);
    }
  }
  const int reach = geo.rover.reach;
  r_lo = std::max(r_lo - reach, 0);
  r_hi = std::min(r_hi + reach, side - 1);
  c_lo = std::max(c_lo - reach, 0);
  c_hi = std::min(c_hi + reach, side - 1);
  for (int r = r_lo; r <= r_hi; ++r) {
    for (int c = c_lo; c <= c_hi; ++c) {
      // Cells of data first (one int per row): most cells of a sparse view stop here.
      if (detail::disc_sum(w.data_prefix, side, geo.rover, r, c) < disc_min_cells) continue;
      w.plane[static_cast<std::size_t>(r) * static_cast<std::size_t>(side) + static_cast<std::size_t>(c)] =
          fit_plane(detail::disc_sum(w.prefix, side, geo.rover, r, c));
    }
  }
}

// 3a. Per-cell statistics and local elevation: mean + k·σ, capped at the cell's highest point,
//     for the high side of a step (a tall thin rock); mean − k·σ, floored at its lowest point,
//     for the low side (a narrow ditch hides the same way). σ is taken about the slope of the
//     cell's own rover-disc plane (when it has one), so a sloping cell's spread is not mistaken
//     for either.
void local_elevations(double k, int support, std::int64_t z_ref_mm, Impl& w, std::vector<CellStats>& out) {
  const std::size_t n = w.cell.size();
  w.elev_hi.assign(n, 0.0);
  w.elev_lo.assign(n, 0.0);
  const auto z_ref = static_cast<double>(z_ref_mm);
  for (std::size_t i = 0; i < n; ++i) {
    CellStats& st = out[i];
    st = CellStats{};
    if (w.data[i] == 0) continue;
    const Centred m = centred(w.cell[i]);
    const Plane& pl = w.plane[i];
    const double a = pl.ok ? pl.a : 0.0;
    const double b = pl.ok ? pl.b : 0.0;
    const double var = m.vzz + a * a * m.vxx + b * b * m.vyy - 2.0 * a * m.vxz - 2.0 * b * m.vyz +
                       2.0 * a * b * m.vxy;
    const double sigma = std::sqrt(std::max(0.0, var));
    const auto zmax = static_cast<double>(w.zhi[i][0]);
    const auto zmin = -static_cast<double>(w.zlo[i][0]);
    // Capped by the cell's support-th highest (lowest) point rather than its extreme, so one
    // stray stereo point cannot raise (lower) the cell by itself; support 1 = the extremes.
    const std::int64_t most = std::min(static_cast<std::int64_t>(kMaxSupport), w.cell[i].n);
    const auto s = static_cast<std::size_t>(std::clamp<std::int64_t>(support, 1, most) - 1);
    w.elev_hi[i] = std::min(m.mz + k * sigma, static_cast<double>(w.zhi[i][s]));
    w.elev_lo[i] = std::max(m.mz - k * sigma, -static_cast<double>(w.zlo[i][s]));
    st.points = static_cast<int>(w.cell[i].n);
    st.mean_z_m = (m.mz + z_ref) / kMmPerM;
    st.sigma_m = sigma / kMmPerM;
    st.max_z_m = (zmax + z_ref) / kMmPerM;
    st.min_z_m = (zmin + z_ref) / kMmPerM;
  }
}

// The step of the WEB disc centred at (r, c), relative to that cell's rover-disc plane `pl`
// (max − min local elevation, along the normal); kNone with fewer than two cells of data.
double web_step_at(const Geometry& geo, const Impl& w, const Plane& pl, int r, int c) {
  const int side = geo.side;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  int cells = 0;
  for (int dy = -geo.web.reach; dy <= geo.web.reach; ++dy) {
    const int rr = r + dy;
    if (rr < 0 || rr >= side) continue;
    const int h = geo.web.half_at(dy);
    for (int cc = std::max(c - h, 0); cc <= std::min(c + h, side - 1); ++cc) {
      const auto i = static_cast<std::size_t>(rr) * static_cast<std::size_t>(side) + static_cast<std::size_t>(cc);
      if (w.data[i] == 0) continue;
      const Moments& m = w.cell[i];
      const auto cn = static_cast<double>(m.n);
      const double plane_z = pl.at(static_cast<double>(m.x) / cn, static_cast<double>(m.y) / cn);
      lo = std::min(lo, w.elev_lo[i] - plane_z);
      hi = std::max(hi, w.elev_hi[i] - plane_z);
      ++cells;
    }
  }
  return cells >= 2 ? (hi - lo) * pl.cos_tilt : kNone;
}

// 3b. Step: every WEB disc's step at its centre cell, then the largest among the WEB discs that
//     fit inside each cell's rover disc (one disc-max filter).
void steps(const Geometry& geo, Impl& w) {
  const int side = geo.side;
  w.web_step.assign(w.cell.size(), kNone);
  for (int r = 0; r < side; ++r) {
    for (int c = 0; c < side; ++c) {
      const auto i = static_cast<std::size_t>(r) * static_cast<std::size_t>(side) + static_cast<std::size_t>(c);
      if (w.plane[i].ok) w.web_step[i] = web_step_at(geo, w, w.plane[i], r, c);
    }
  }
  disc_filter(w.web_step, w.step, side, geo.inner, kNone,
              [](double a, double b) { return std::max(a, b); }, w.scratch_d);
}

// 4. The three filters, the minimum and its reason: this update's fresh goodness.
void assess_cells(const GestaltParams& p, Impl& w, std::vector<CellAssessment>& out, UpdateStats& stats) {
  const std::size_t n = w.cell.size();
  w.fresh_key.assign(n, kUnknownKey);
  for (std::size_t i = 0; i < n; ++i) {
    CellAssessment& as = out[i];
    as = CellAssessment{};
    const Plane& pl = w.plane[i];
    if (!pl.ok || w.step[i] == kNone) continue;
    as.assessed = true;
    as.step_m = std::max(0.0, w.step[i]) / kMmPerM;
    as.tilt_deg = pl.tilt_deg;
    as.rough_m = pl.rough_mm / kMmPerM;
    std::uint8_t g = linear_goodness(as.step_m, p.step_min_m, p.step_max_m);
    Reason why = Reason::step;
    if (const std::uint8_t t = linear_goodness(as.tilt_deg, p.tilt_min_deg, p.tilt_max_deg); t < g) {
      g = t;
      why = Reason::tilt;
    }
    if (const std::uint8_t rough = linear_goodness(as.rough_m, p.rough_min_m, p.rough_max_m); rough < g) {
      g = rough;
      why = Reason::rough;
    }
    if (g == 255) why = Reason::none;
    as.goodness = g;
    as.reason = why;
    w.fresh_key[i] = make_key(g, why);
    ++stats.cells_assessed;
  }
}

// 6. TURN_TO_A_ROCK's elevation max count: for each assessed rover disc, the cell holding its
//    highest mean elevation (ties: the lowest cell index) gets one count; interior cells take
//    the new count, other cells with data the larger of old and new.
void elevation_max_count(const Geometry& geo, Impl& w, const std::vector<std::uint8_t>& interior,
                         std::vector<std::int32_t>& max_count) {
  const std::size_t n = w.cell.size();
  w.top_key.assign(n, kNoCell);
  for (std::size_t i = 0; i < n; ++i) {
    if (w.data[i] == 0) continue;
    const Moments& m = w.cell[i];
    const double mean_z = static_cast<double>(m.z) / static_cast<double>(m.n);
    const std::int64_t q = std::llround(mean_z * 16.0);  // 1/16 mm
    w.top_key[i] = q * kIndexSpan + (kIndexSpan - 1 - static_cast<std::int64_t>(i));
  }
  disc_filter(w.top_key, w.top_of_disc, geo.side, geo.rover, kNoCell,
              [](std::int64_t a, std::int64_t b) { return std::max(a, b); }, w.scratch64);
  w.fresh_count.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (w.fresh_key[i] == kUnknownKey || w.top_of_disc[i] == kNoCell) continue;
    const std::int64_t k = w.top_of_disc[i];
    const std::int64_t idx = kIndexSpan - 1 - (k - floor_div(k, kIndexSpan) * kIndexSpan);
    ++w.fresh_count[static_cast<std::size_t>(idx)];
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (w.data[i] == 0) continue;
    max_count[i] = interior[i] != 0 ? w.fresh_count[i] : std::max(max_count[i], w.fresh_count[i]);
  }
}

}  // namespace

// 5. The field of view: cells with data, plus the caller's polygon; its interior is what has data
//    of its own and lies farther than fov_edge_m from any unseen cell (outside the window counts
//    as unseen). Only a cell with data of its own overrides: the polygon removes false edges
//    around a stereo hole, but the hole itself (assessed from a partial disc) only ever lowers
//    goodness.
void GestaltMap::field_of_view(std::span<const math::Vec2> fov_S, UpdateStats& stats) {
  Impl& w = *impl_;
  const Geometry& geo = w.geo;
  for (int r = 0; r < side_; ++r) {
    // The polygon's crossings of this row's centre line, once per row: a cell centre is inside
    // when an odd number of them lie to its right (inside_polygon's even-odd rule, the same
    // arithmetic edge by edge, so the same answer bit for bit).
    w.crossings.clear();
    if (!fov_S.empty()) polygon_crossings(fov_S, cell_centre(r, 0).y(), w.crossings);
    for (int c = 0; c < side_; ++c) {
      const std::size_t i = index(r, c);
      bool in = w.data[i] != 0;
      if (!in && !w.crossings.empty()) {
        const double x = cell_centre(r, c).x();
        for (const double xc : w.crossings) in = in != (x < xc);
      }
      seen_[i] = in ? 1 : 0;
    }
  }
  disc_filter(seen_, w.mask, side_, geo.edge_band, std::uint8_t{0},
              [](std::uint8_t a, std::uint8_t b) { return std::min(a, b); }, w.scratch8);
  for (std::size_t i = 0; i < seen_.size(); ++i) {
    const bool assessed = w.fresh_key[i] != kUnknownKey;
    interior_[i] = (w.mask[i] != 0 && assessed && w.data[i] != 0) ? 1 : 0;
    if (!assessed) continue;
    if (interior_[i] != 0) {
      ++stats.cells_interior;
    } else {
      ++stats.cells_edge;
    }
  }
}

tl::expected<UpdateStats, GestaltError> GestaltMap::update(const TerrainUpdate& u) {
  const math::Vec3 p_SR = u.X_SR.translation();
  if (!p_SR.allFinite() || !u.X_SR.linear().allFinite() || far_out(p_SR)) {
    return tl::unexpected(GestaltError::bad_pose);
  }
  if (u.p_S.size() > kMaxPointsPerUpdate) return tl::unexpected(GestaltError::too_many_points);
  if (!u.fov_S.empty()) {
    if (u.fov_S.size() < 3) return tl::unexpected(GestaltError::bad_polygon);
    for (const math::Vec2& v : u.fov_S) {
      if (!v.allFinite()) return tl::unexpected(GestaltError::bad_polygon);
    }
  }
  recentre(p_SR);
  Impl& w = *impl_;
  if (w.geo.side == 0) w.geo = geometry_of(params_);
  const Geometry& geo = w.geo;
  UpdateStats stats;
  stats.points = u.p_S.size();
  const Window win{.side = side_, .cell_mm = geo.cell_mm, .x0_mm = col0_ * geo.cell_mm,
                   .y0_mm = row0_ * geo.cell_mm, .z_ref_mm = quantise_mm(p_SR.z())};
  bin_points(u.p_S, win, params_.cell_min_points, w, stats);
  fit_planes(geo, params_.disc_min_cells, w);
  local_elevations(params_.step_sigma_k, params_.step_support_points, win.z_ref_mm, w, last_stats_);
  steps(geo, w);
  assess_cells(params_, w, last_assessment_, stats);
  field_of_view(u.fov_S, stats);
  elevation_max_count(geo, w, interior_, max_count_);
  merge_layers();
  forget_beyond_radius(p_SR);
  ++assessments_;
  return stats;
}

// Layered goodness maps (paper: "Robust Terrain Assessment"). Layer L shrinks this update's
// obstacle blobs by s = 6 − L cells (a max filter of goodness over the radius-s disc, defined
// only where that whole disc was assessed: an unknown key poisons the max), merges the result
// into its own persistent map (new overrides old in the interior of the field of view;
// elsewhere the minimum of old and new), then grows obstacles back (a min filter, unknown cells
// ignored) over a disc half a cell wider than the shrink's: shrinking and growing by the same
// digital disc is an opening, which loses cells on the rim of a rover-sized disc; the wider
// grow errs toward obstacles instead. The published value is the minimum over the grown layers,
// merged into the published map by the same clipping rule.
void GestaltMap::merge_layers() {
  Impl& w = *impl_;
  const Geometry& geo = w.geo;
  const int n_side = side_;
  const auto n = static_cast<std::size_t>(n_side) * static_cast<std::size_t>(n_side);
  const auto min_key = [](std::int16_t a, std::int16_t b) { return std::min(a, b); };
  const auto max_key = [](std::int16_t a, std::int16_t b) { return std::max(a, b); };

  w.published.assign(n, kUnknownKey);
  // Every layer shrinks the same fresh map: one row reduction serves all their discs (the widest
  // is the first layer's).
  const int first = kLayerCount - params_.layers;
  const Disc& widest = geo.shrink[static_cast<std::size_t>(first)];
  if (widest.reach > 0) {
    detail::reduce_rows(w.fresh_key, static_cast<std::size_t>(n_side), static_cast<std::size_t>(widest.reach),
                        kUnknownKey, max_key, w.shrink_levels);
  }
  for (int L = first; L < kLayerCount; ++L) {
    const auto l = static_cast<std::size_t>(L);
    const Disc& disc = geo.shrink[l];
    const std::vector<std::int16_t>* shrunk = &w.fresh_key;
    if (disc.reach > 0) {
      detail::disc_filter_levels(w.shrink_levels, w.shrunk, n_side, disc, kUnknownKey, max_key);
      shrunk = &w.shrunk;
    }
    std::vector<std::int16_t>& layer = layer_key_[l];
    for (std::size_t i = 0; i < n; ++i) {
      const std::int16_t fresh = (*shrunk)[i];
      if (fresh == kUnknownKey) continue;
      layer[i] = interior_[i] != 0 ? fresh : std::min(layer[i], fresh);
    }
    if (disc.reach > 0) {
      disc_filter(layer, grown_key_[l], n_side, geo.grow[l], kUnknownKey, min_key, w.scratch16);
    } else {
      grown_key_[l] = layer;
    }
    const std::vector<std::int16_t>& grown = grown_key_[l];
    for (std::size_t i = 0; i < n; ++i) w.published[i] = std::min(w.published[i], grown[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::int16_t fresh = w.published[i];
    if (fresh == kUnknownKey) continue;  // no layer knows the cell: keep what was there
    key_[i] = interior_[i] != 0 ? fresh : std::min(key_[i], fresh);
  }
}

// ---- helpers -----------------------------------------------------------------------------------

std::vector<math::Vec3> to_site_frame(const math::Pose3& X_SR, std::span<const math::Vec3> p_R) {
  std::vector<math::Vec3> out;
  to_site_frame(X_SR, p_R, out);
  return out;
}

void to_site_frame(const math::Pose3& X_SR, std::span<const math::Vec3> p_R, std::vector<math::Vec3>& p_S) {
  p_S.clear();
  p_S.reserve(p_R.size());
  for (const math::Vec3& p : p_R) p_S.emplace_back(X_SR * p);
}

std::vector<math::Vec2> sector_polygon(const math::Vec2& apex_S, double heading_rad,
                                       double half_angle_rad, double r_min_m, double r_max_m,
                                       int segments) {
  std::vector<math::Vec2> poly;
  const int k = std::max(segments, 1);
  const auto point = [&](double r, double a) {
    return math::Vec2{apex_S.x() + r * std::cos(a), apex_S.y() + r * std::sin(a)};
  };
  for (int i = 0; i <= k; ++i) {
    const double a = heading_rad - half_angle_rad + 2.0 * half_angle_rad * i / k;
    poly.push_back(point(r_max_m, a));
  }
  if (r_min_m > 0.0) {
    for (int i = k; i >= 0; --i) {
      const double a = heading_rad - half_angle_rad + 2.0 * half_angle_rad * i / k;
      poly.push_back(point(r_min_m, a));
    }
  } else {
    poly.push_back(apex_S);
  }
  return poly;
}

}  // namespace mer::autonomy
