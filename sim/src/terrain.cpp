// terrain.cpp — see mer/sim/terrain.hpp for the model, the frame and the determinism contract.
#include "mer/sim/terrain.hpp"

#include "mer/platform/math.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

namespace mer::sim {
namespace {

constexpr int kSimpsonIntervals = 1024;  // even
constexpr std::size_t kInverseCdfIntervals = 1024;

std::string describe(std::string_view field, double value, std::string_view expectation) {
  std::ostringstream out;
  out.precision(17);
  out << field << " = " << value << ": " << expectation;
  return out.str();
}

tl::unexpected<TerrainError> fail(std::string_view field, double value,
                                  std::string_view expectation) {
  return tl::unexpected(TerrainError{describe(field, value, expectation)});
}

bool in_closed(double value, double low, double high) {
  return std::isfinite(value) && value >= low && value <= high;
}

bool positive(double value) { return std::isfinite(value) && value > 0.0; }

bool finite_point(double x_m, double y_m) { return std::isfinite(x_m) && std::isfinite(y_m); }

// The integrand of N in t = ln s: n(s) * s = 4 k q exp(-q s) / (pi s).
double log_integrand(const GolombekRapp& model, double t) {
  const double s = std::exp(t);
  return 4.0 * model.k * model.q_per_m * std::exp(-model.q_per_m * s) / (math::kPi * s);
}

double integrate_log(const GolombekRapp& model, double d_low_m, double d_high_m, int intervals) {
  if (!(d_high_m > d_low_m)) {
    return 0.0;
  }
  const double t0 = std::log(d_low_m);
  const double t1 = std::log(d_high_m);
  const double h = (t1 - t0) / static_cast<double>(intervals);
  double sum = log_integrand(model, t0) + log_integrand(model, t1);
  for (int i = 1; i < intervals; ++i) {
    const double weight = (i % 2 == 1) ? 4.0 : 2.0;
    sum += weight * log_integrand(model, t0 + h * static_cast<double>(i));
  }
  return sum * h / 3.0;
}

std::optional<TerrainError> check_model(const GolombekRapp& model) {
  if (!in_closed(model.k, 0.0, 0.5)) {
    return TerrainError{describe("rocks.k", model.k, "must be in [0, 0.5]")};
  }
  if (model.k == 0.0) {
    return std::nullopt;
  }
  if (!(std::isfinite(model.q_per_m) && model.q_per_m > 0.0)) {
    return TerrainError{describe("rocks.q_per_m", model.q_per_m, "must be finite and > 0")};
  }
  if (!(std::isfinite(model.d_min_m) && model.d_min_m > 0.0)) {
    return TerrainError{describe("rocks.d_min_m", model.d_min_m, "must be finite and > 0")};
  }
  if (!(std::isfinite(model.d_max_m) && model.d_max_m > model.d_min_m && model.d_max_m <= 100.0)) {
    return TerrainError{describe("rocks.d_max_m", model.d_max_m, "must be in (d_min_m, 100]")};
  }
  if (!(std::isfinite(model.height_fraction) && model.height_fraction > 0.0 &&
        model.height_fraction <= 2.0)) {
    return TerrainError{
        describe("rocks.height_fraction", model.height_fraction, "must be in (0, 2]")};
  }
  return std::nullopt;
}

double hill_height(const Hill& hill, double x_m, double y_m) {
  const double r = std::hypot(x_m - hill.x_m, y_m - hill.y_m);
  if (r >= hill.radius_m) {
    return 0.0;
  }
  return hill.height_m * 0.5 * (1.0 + std::cos(math::kPi * r / hill.radius_m));
}

std::size_t points_along(double size_m, double resolution_m) {
  return static_cast<std::size_t>(std::floor(size_m / resolution_m + 1e-9)) + 1;
}

}  // namespace

// ---- draws ------------------------------------------------------------------------------------

double draw_uniform01(std::mt19937_64& engine) {
  static_assert(std::mt19937_64::min() == 0 && std::mt19937_64::max() == ~std::uint64_t{0});
  return static_cast<double>(engine() >> 11) * 0x1.0p-53;
}

double draw_exponential1(std::mt19937_64& engine) {
  return -std::log(1.0 - draw_uniform01(engine));  // 1 - u in (0, 1]
}

std::size_t draw_poisson(std::mt19937_64& engine, double mean, std::size_t max_count) {
  if (!(mean > 0.0)) {
    return 0;
  }
  double arrival = 0.0;
  std::size_t count = 0;
  while (count <= max_count) {
    arrival += draw_exponential1(engine);
    if (arrival > mean) {
      return count;
    }
    ++count;
  }
  return count;
}

// ---- Golombek–Rapp ----------------------------------------------------------------------------

double GolombekRapp::q_of_k(double k) { return 1.79 + 0.152 / k; }

GolombekRapp GolombekRapp::from_k(double k) {
  GolombekRapp model;
  model.k = k;
  model.q_per_m = (k > 0.0) ? q_of_k(k) : 0.0;
  return model;
}

double GolombekRapp::number_density(double d_m) const {
  if (k == 0.0 || d_m < d_min_m || d_m > d_max_m) {
    return 0.0;
  }
  return 4.0 * k * q_per_m * std::exp(-q_per_m * d_m) / (math::kPi * d_m * d_m);
}

double GolombekRapp::expected_count_at_least(double d_m) const {
  if (k == 0.0) {
    return 0.0;
  }
  return integrate_log(*this, std::max(d_m, d_min_m), d_max_m, kSimpsonIntervals);
}

double GolombekRapp::cumulative_area_fraction(double d_m) const {
  return k * std::exp(-q_per_m * d_m);
}

std::array<std::size_t, 5> count_rocks_by_min_diameter(const std::vector<Rock>& rocks) {
  std::array<std::size_t, 5> counts{};
  for (const Rock& rock : rocks) {
    for (std::size_t i = 0; i < kReportMinDiameters_m.size(); ++i) {
      if (rock.diameter_m >= kReportMinDiameters_m[i]) {
        ++counts[i];
      }
    }
  }
  return counts;
}

tl::expected<std::vector<Rock>, TerrainError> generate_golombek_rapp_rocks(
    const GolombekRapp& model, double x0_m, double y0_m, double size_x_m, double size_y_m,
    std::mt19937_64& engine) {
  if (auto error = check_model(model)) {
    return tl::unexpected(*error);
  }
  if (!(std::isfinite(x0_m) && std::isfinite(y0_m) && std::isfinite(size_x_m) &&
        std::isfinite(size_y_m) && size_x_m > 0.0 && size_y_m > 0.0)) {
    return fail("rock area size_x_m", size_x_m, "area corner and sizes must be finite, sizes > 0");
  }
  std::vector<Rock> rocks;
  if (model.k == 0.0) {
    return rocks;
  }
  const double expected = size_x_m * size_y_m * model.expected_count_at_least(model.d_min_m);
  if (!(expected <= static_cast<double>(kMaxGeneratedRocks) * 0.5)) {
    return fail("expected generated rocks", expected,
                "exceeds " + std::to_string(kMaxGeneratedRocks / 2) + " rocks; use a smaller area or k");
  }

  // Inverse-CDF table: node j at t_j = ln d_min + j dt; tail[j] = N(>= D_j), decreasing to 0.
  const double t_min = std::log(model.d_min_m);
  const double dt = (std::log(model.d_max_m) - t_min) / static_cast<double>(kInverseCdfIntervals);
  std::vector<double> tail(kInverseCdfIntervals + 1, 0.0);
  for (std::size_t j = kInverseCdfIntervals; j-- > 0;) {
    const double d_low = std::exp(t_min + dt * static_cast<double>(j));
    const double d_high = std::exp(t_min + dt * static_cast<double>(j + 1));
    tail[j] = tail[j + 1] + integrate_log(model, d_low, d_high, 4);
  }
  const double total = tail[0];

  const std::size_t count = draw_poisson(engine, expected, kMaxGeneratedRocks);
  if (count > kMaxGeneratedRocks) {
    return fail("generated rocks", static_cast<double>(count), "exceeds " + std::to_string(kMaxGeneratedRocks) + " rocks");
  }
  rocks.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    Rock rock;
    rock.generated = true;
    rock.x_m = x0_m + size_x_m * draw_uniform01(engine);
    rock.y_m = y0_m + size_y_m * draw_uniform01(engine);
    // P(D >= d) = N(d) / N(d_min) = 1 - u, u in [0, 1): find the node interval holding target.
    const double target = (1.0 - draw_uniform01(engine)) * total;  // (0, total]
    // First node whose tail is < target; the diameter lies in [node - 1, node].
    const auto above = std::partition_point(tail.begin(), tail.end(),
                                            [target](double value) { return value >= target; });
    const auto node = static_cast<std::size_t>(std::distance(tail.begin(), above));
    double t = t_min;
    if (node >= 1 && node <= kInverseCdfIntervals) {
      const double high = tail[node - 1];
      const double low = tail[node];
      const double fraction = (high > low) ? (high - target) / (high - low) : 0.0;
      t = t_min + dt * (static_cast<double>(node - 1) + fraction);
    }
    rock.diameter_m = std::clamp(std::exp(t), model.d_min_m, model.d_max_m);
    rock.height_m = model.height_fraction * rock.diameter_m;
    rocks.push_back(rock);
  }
  return rocks;
}

// ---- terrain ----------------------------------------------------------------------------------

namespace {

TerrainError error(std::string_view field, double value, std::string_view rule) {
  return TerrainError{describe(field, value, rule)};
}

// The field: origin, sizes, resolution and the grid cap, slope.
std::optional<TerrainError> check_field(const TerrainSpec& spec) {

  if (!(std::isfinite(spec.origin_x_m) && std::isfinite(spec.origin_y_m))) {
    return error("terrain origin_x_m", spec.origin_x_m, "origin must be finite");
  }
  if (!(std::isfinite(spec.size_x_m) && spec.size_x_m > 0.0 && spec.size_x_m <= 1e5)) {
    return error("terrain.size_m[0]", spec.size_x_m, "must be in (0, 1e5]");
  }
  if (!(std::isfinite(spec.size_y_m) && spec.size_y_m > 0.0 && spec.size_y_m <= 1e5)) {
    return error("terrain.size_m[1]", spec.size_y_m, "must be in (0, 1e5]");
  }
  if (!positive(spec.resolution_m)) {
    return error("sim.heightfield_m", spec.resolution_m, "must be finite and > 0");
  }
  const double grid_points = (std::floor(spec.size_x_m / spec.resolution_m) + 2.0) *
                             (std::floor(spec.size_y_m / spec.resolution_m) + 2.0);
  if (!(grid_points <= static_cast<double>(kMaxGridPoints))) {
    return error("sim.heightfield_m", spec.resolution_m,
                 "makes more than " + std::to_string(kMaxGridPoints) + " grid points on this field");
  }
  if (!in_closed(spec.slope_deg, 0.0, 60.0)) {
    return error("terrain.slope_deg", spec.slope_deg, "must be in [0, 60]");
  }
  if (!std::isfinite(spec.slope_direction_deg)) {
    return error("terrain.slope_direction_deg", spec.slope_direction_deg, "must be finite");
  }
  return std::nullopt;
}

// Hills, soils and explicit rocks.
std::optional<TerrainError> check_features(const TerrainSpec& spec) {
  for (const Hill& hill : spec.hills) {
    if (!(finite_point(hill.x_m, hill.y_m) && std::isfinite(hill.height_m))) {
      return error("terrain.hills[].height_m", hill.height_m, "x, y, height must be finite");
    }
    if (!positive(hill.radius_m)) {
      return error("terrain.hills[].radius_m", hill.radius_m, "must be finite and > 0");
    }
  }
  for (const SoilPatch& soil : spec.soils) {
    if (!finite_point(soil.x_m, soil.y_m)) {
      return error("terrain.soils[].x_m", soil.x_m, "x, y must be finite");
    }
    if (!positive(soil.radius_m)) {
      return error("terrain.soils[].radius_m", soil.radius_m, "must be finite and > 0");
    }
    if (!in_closed(soil.slip, 0.0, 1.0)) {
      return error("terrain.soils[].slip", soil.slip, "must be in [0, 1]");
    }
  }
  for (const Rock& rock : spec.rock_list) {
    if (!finite_point(rock.x_m, rock.y_m)) {
      return error("terrain.rock_list[].x", rock.x_m, "x, y must be finite");
    }
    if (!positive(rock.diameter_m)) {
      return error("terrain.rock_list[].diameter_m", rock.diameter_m, "must be finite and > 0");
    }
    if (!positive(rock.height_m)) {
      return error("terrain.rock_list[].height_m", rock.height_m, "must be finite and > 0");
    }
  }

  return std::nullopt;
}

}  // namespace

tl::expected<Terrain, TerrainError> generate_terrain(const TerrainSpec& spec, std::uint64_t seed) {
  if (auto e = check_field(spec)) return tl::unexpected(*e);
  if (auto e = check_features(spec)) return tl::unexpected(*e);

  Terrain terrain;
  terrain.spec_ = spec;
  terrain.points_x_ = points_along(spec.size_x_m, spec.resolution_m);
  terrain.points_y_ = points_along(spec.size_y_m, spec.resolution_m);
  terrain.heights_m_.assign(terrain.points_x_ * terrain.points_y_, 0.0);

  const double tan_slope = std::tan(math::deg_to_rad(spec.slope_deg));
  const double direction_rad = math::deg_to_rad(spec.slope_direction_deg);
  const double rise_x = tan_slope * std::cos(direction_rad);
  const double rise_y = tan_slope * std::sin(direction_rad);
  for (std::size_t iy = 0; iy < terrain.points_y_; ++iy) {
    const double y_m = spec.origin_y_m + spec.resolution_m * static_cast<double>(iy);
    for (std::size_t ix = 0; ix < terrain.points_x_; ++ix) {
      const double x_m = spec.origin_x_m + spec.resolution_m * static_cast<double>(ix);
      double z_m = rise_x * x_m + rise_y * y_m;
      for (const Hill& hill : spec.hills) {
        z_m += hill_height(hill, x_m, y_m);
      }
      terrain.heights_m_[iy * terrain.points_x_ + ix] = z_m;
    }
  }

  terrain.rocks_ = spec.rock_list;
  for (Rock& rock : terrain.rocks_) {
    rock.generated = false;
  }
  std::mt19937_64 engine(seed);
  auto generated = generate_golombek_rapp_rocks(spec.rocks, spec.origin_x_m, spec.origin_y_m,
                                                spec.size_x_m, spec.size_y_m, engine);
  if (!generated) {
    return tl::unexpected(generated.error());
  }
  // Generated rocks never stand in a clear zone (the rover's start: a sol begins from a pose the
  // ground knows is safe). Drawn first, dropped after, so the other rocks do not move.
  for (const Rock& rock : *generated) {
    const bool blocked = std::any_of(spec.clear_zones.begin(), spec.clear_zones.end(), [&](const ClearZone& z) {
      return std::hypot(rock.x_m - z.x_m, rock.y_m - z.y_m) < z.radius_m + 0.5 * rock.diameter_m;
    });
    if (!blocked) terrain.rocks_.push_back(rock);
  }
  return terrain;
}

namespace {

struct Cell {
  std::size_t ix = 0;
  std::size_t iy = 0;
  double fx = 0.0;  // [0, 1] within the cell
  double fy = 0.0;
};

Cell locate(double value_x, double value_y, double origin_x, double origin_y, double resolution,
            std::size_t points_x, std::size_t points_y) {
  auto axis = [resolution](double value, double origin, std::size_t points, std::size_t& index,
                           double& fraction) {
    if (points < 2) {
      index = 0;
      fraction = 0.0;
      return;
    }
    const auto last = static_cast<double>(points - 1);
    const double u = std::clamp((value - origin) / resolution, 0.0, last);
    const double cell = std::min(std::floor(u), last - 1.0);
    index = static_cast<std::size_t>(cell);
    fraction = u - cell;
  };
  Cell cell;
  axis(value_x, origin_x, points_x, cell.ix, cell.fx);
  axis(value_y, origin_y, points_y, cell.iy, cell.fy);
  return cell;
}

}  // namespace

double Terrain::height_at(double x_m, double y_m) const {
  const Cell c = locate(x_m, y_m, spec_.origin_x_m, spec_.origin_y_m, spec_.resolution_m,
                        points_x_, points_y_);
  const std::size_t ix1 = std::min(c.ix + 1, points_x_ - 1);
  const std::size_t iy1 = std::min(c.iy + 1, points_y_ - 1);
  const double z00 = heights_m_[c.iy * points_x_ + c.ix];
  const double z10 = heights_m_[c.iy * points_x_ + ix1];
  const double z01 = heights_m_[iy1 * points_x_ + c.ix];
  const double z11 = heights_m_[iy1 * points_x_ + ix1];
  const double bottom = z00 + (z10 - z00) * c.fx;
  const double top = z01 + (z11 - z01) * c.fx;
  return bottom + (top - bottom) * c.fy;
}

std::array<double, 2> Terrain::gradient_at(double x_m, double y_m) const {
  const Cell c = locate(x_m, y_m, spec_.origin_x_m, spec_.origin_y_m, spec_.resolution_m,
                        points_x_, points_y_);
  const std::size_t ix1 = std::min(c.ix + 1, points_x_ - 1);
  const std::size_t iy1 = std::min(c.iy + 1, points_y_ - 1);
  const double z00 = heights_m_[c.iy * points_x_ + c.ix];
  const double z10 = heights_m_[c.iy * points_x_ + ix1];
  const double z01 = heights_m_[iy1 * points_x_ + c.ix];
  const double z11 = heights_m_[iy1 * points_x_ + ix1];
  const double dzdx = (ix1 == c.ix) ? 0.0
                                    : ((z10 - z00) * (1.0 - c.fy) + (z11 - z01) * c.fy) /
                                          spec_.resolution_m;
  const double dzdy = (iy1 == c.iy) ? 0.0
                                    : ((z01 - z00) * (1.0 - c.fx) + (z11 - z10) * c.fx) /
                                          spec_.resolution_m;
  return {dzdx, dzdy};
}

double Terrain::slip_at(double x_m, double y_m) const {
  double slip = 0.0;
  for (const SoilPatch& soil : spec_.soils) {
    if (std::hypot(x_m - soil.x_m, y_m - soil.y_m) <= soil.radius_m) {
      slip = std::max(slip, soil.slip);
    }
  }
  return slip;
}

}  // namespace mer::sim
