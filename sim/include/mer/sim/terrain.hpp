// terrain.hpp — the simulated ground: a seeded, deterministic height field with a planar slope and
// hills, loose-soil patches, and rocks (explicit, plus generated from the Golombek–Rapp model).
//
// Ground truth only: nothing in kernel/, platform/ or autonomy/ may include this header.
//
// Frame: world W, x and y horizontal in metres, z up. The field covers the axis-aligned rectangle
// [origin_x_m, origin_x_m + size_x_m] x [origin_y_m, origin_y_m + size_y_m]; where that rectangle
// sits relative to the rover start is the scenario runner's choice, not this library's.
//
// Determinism: every random draw comes from one std::mt19937_64 seeded with the scenario seed, turned
// into numbers by our own uniform/exponential/Poisson code (never std::*_distribution, whose output
// differs between standard libraries), in a fixed order. Same spec + seed => the same terrain and
// rocks, bit for bit, with the same libm (the draws use std::log; see sim/README.md).
//
// Example:
//   mer::sim::TerrainSpec spec;
//   spec.size_x_m = 130.0; spec.size_y_m = 40.0; spec.resolution_m = 0.1;
//   spec.rocks = mer::sim::GolombekRapp::from_k(0.07);
//   auto terrain = mer::sim::generate_terrain(spec, /*seed=*/42);
//   if (!terrain) { report(terrain.error().message); }
//   double z_m = terrain->height_at(10.0, 3.0);
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

namespace mer::sim {

// A hill as a cosine bump: height_m * (1 + cos(pi r / radius_m)) / 2 for r < radius_m, else 0.
// Compact support, smooth (C1) and its peak is exactly height_m (negative height_m makes a hollow).
struct Hill {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 1.0;  // > 0
  double height_m = 0.0;
};

// A loose-soil patch: a disc where wheels slip. slip is the fraction of commanded wheel travel
// lost, in [0, 1].
struct SoilPatch {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 1.0;  // > 0
  double slip = 0.0;      // [0, 1]
};

// How a rock's convex hull is built (rock_shape.hpp): a dome (a flattened half-ellipsoid, the
// default and what the generator draws) or a block (a vertical-sided prism, for step tests).
enum class RockShape : std::uint8_t { dome, block };

// A rock: a body of the given diameter and exposed height standing on the terrain at (x_m, y_m).
struct Rock {
  double x_m = 0.0;
  double y_m = 0.0;
  double diameter_m = 0.0;  // > 0
  double height_m = 0.0;    // > 0, exposed height above the local ground
  bool generated = false;   // true: drawn from the size-frequency model; false: from rock_list
  RockShape shape = RockShape::dome;
};

// Golombek & Rapp (1997) rock size-frequency model ([9] in the paper): the cumulative fractional
// area covered by rocks of diameter >= D is F_k(D) = k exp(-q D), q(k) = 1.79 + 0.152 / k.
//
// Number density per unit diameter, from dN = -dF / (pi D^2 / 4):
//   n(D) = 4 k q exp(-q D) / (pi D^2)           [rocks per m^2 per m of diameter]
// and the cumulative count per m^2 of rocks with D in [max(D, d_min_m), d_max_m]:
//   N(D) = integral_D^d_max n(s) ds.
// The integral diverges as D -> 0 (1/D^2), so the model is truncated to [d_min_m, d_max_m]; rocks
// smaller than d_min_m belong to the height field's roughness. The default d_max_m = 2 m cuts off
// 0.6 % of the untruncated D >= 1 m count at k = 0.07 (2.4 % at k = 0.2); expectations and draws
// use the same truncated model, so they stay consistent. N is
// integrated numerically: composite Simpson in t = ln s (integrand 4 k q exp(-q s) / (pi s), smooth
// in t), 1024 intervals — relative error far below 1e-9 here.
//
// Exposed height = height_fraction * D. ASSUMPTION: 0.5 is a round figure in the range reported by
// Mars rock height/diameter studies (the research notes suggest 0.25..0.5 D); it is not from the
// paper. A randomised fraction can come later with the Bullet rock shapes.
struct GolombekRapp {
  double k = 0.0;                // cumulative fractional area, [0, 0.5]; 0 = no rocks
  double q_per_m = 0.0;          // decay constant q(k), 1/m; from_k() sets it from the model
  double d_min_m = 0.1;          // smallest generated diameter
  double d_max_m = 2.0;          // largest generated diameter
  double height_fraction = 0.5;  // exposed height / diameter (an assumption, see above)

  // The model proper: q = 1.79 + 0.152 / k (0 when k == 0).
  [[nodiscard]] static GolombekRapp from_k(double k);
  // q(k) = 1.79 + 0.152 / k, in 1/m. Precondition: k > 0.
  [[nodiscard]] static double q_of_k(double k);

  // n(D), rocks per m^2 per m of diameter; 0 outside [d_min_m, d_max_m] or when k == 0.
  [[nodiscard]] double number_density(double d_m) const;
  // Expected rocks per m^2 with diameter >= d_m (within [d_min_m, d_max_m]).
  [[nodiscard]] double expected_count_at_least(double d_m) const;
  // Fractional area covered by rocks with diameter >= d_m: k exp(-q d_m) (untruncated model).
  [[nodiscard]] double cumulative_area_fraction(double d_m) const;
};

// The size classes report.json counts (SPEC.md, `terrain.rocks_by_min_diameter_m`), with their keys.
inline constexpr std::array<double, 5> kReportMinDiameters_m = {0.1, 0.2, 0.35, 0.5, 1.0};
inline constexpr std::array<std::string_view, 5> kReportMinDiameterKeys = {"0.1", "0.2", "0.35",
                                                                           "0.5", "1.0"};

// Rocks with diameter >= kReportMinDiameters_m[i], for each i.
[[nodiscard]] std::array<std::size_t, 5> count_rocks_by_min_diameter(const std::vector<Rock>& rocks);

// A disc no generated rock may overlap (explicit rock_list rocks are placed regardless).
struct ClearZone {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};

struct TerrainSpec {
  double origin_x_m = 0.0;  // lower-left corner of the field
  double origin_y_m = 0.0;
  double size_x_m = 10.0;     // > 0
  double size_y_m = 10.0;     // > 0
  double resolution_m = 0.1;  // grid spacing, > 0; the grid has floor(size/res + 1e-9) + 1 points a side
  double slope_deg = 0.0;     // [0, 60]
  double slope_direction_deg = 0.0;  // azimuth (from +x, counter-clockwise) of the uphill direction
  std::vector<Hill> hills;
  std::vector<SoilPatch> soils;
  std::vector<Rock> rock_list;  // explicit rocks, kept in order before the generated ones
  GolombekRapp rocks;           // k == 0: no generated rocks
  std::vector<ClearZone> clear_zones;  // e.g. the rover's start (the scenario runner adds it)
};

struct TerrainError {
  std::string message;  // names the offending field and value
};

// Caps that keep every loop bounded and memory sane.
inline constexpr std::size_t kMaxGridPoints = std::size_t{1} << 24;  // 16.7 M heights, 134 MB
inline constexpr std::size_t kMaxGeneratedRocks = 2'000'000;

class Terrain {
 public:
  // Height of the ground (field + slope + hills; rocks are separate bodies), metres, bilinear in
  // the grid. Positions outside the field are clamped to its edge.
  [[nodiscard]] double height_at(double x_m, double y_m) const;
  // (dz/dx, dz/dy) of the same bilinear surface (the gradient of the cell containing the clamped
  // point; on a cell boundary, the cell above/right unless at the far edge).
  [[nodiscard]] std::array<double, 2> gradient_at(double x_m, double y_m) const;
  // Slip of the loose soil at (x, y): the largest slip of the patches containing the point
  // (r <= radius), 0 on firm ground.
  [[nodiscard]] double slip_at(double x_m, double y_m) const;

  [[nodiscard]] const TerrainSpec& spec() const { return spec_; }
  [[nodiscard]] std::size_t points_x() const { return points_x_; }
  [[nodiscard]] std::size_t points_y() const { return points_y_; }
  // Row-major: heights()[iy * points_x() + ix] is the height at
  // (origin_x_m + ix * resolution_m, origin_y_m + iy * resolution_m).
  [[nodiscard]] const std::vector<double>& heights() const { return heights_m_; }
  // Explicit rocks (spec order) then generated ones (draw order).
  [[nodiscard]] const std::vector<Rock>& rocks() const { return rocks_; }
  [[nodiscard]] double area_m2() const { return spec_.size_x_m * spec_.size_y_m; }

 private:
  friend tl::expected<Terrain, TerrainError> generate_terrain(const TerrainSpec& spec,
                                                              std::uint64_t seed);
  TerrainSpec spec_;
  std::size_t points_x_ = 0;
  std::size_t points_y_ = 0;
  std::vector<double> heights_m_;
  std::vector<Rock> rocks_;
};

// Checks the spec (every range above; all values finite) and builds the terrain.
[[nodiscard]] tl::expected<Terrain, TerrainError> generate_terrain(const TerrainSpec& spec,
                                                                   std::uint64_t seed);

// Draws Golombek–Rapp rocks uniformly over [x0, x0+size_x] x [y0, y0+size_y]: a Poisson count with
// mean area * expected_count_at_least(d_min_m), then per rock x, y, and a diameter by inverse CDF
// from a tabulated N(D) (1024 log-spaced intervals, linear in ln D between nodes). Consumes draws
// from `engine` in that order. Error if the mean exceeds kMaxGeneratedRocks or the model is invalid.
[[nodiscard]] tl::expected<std::vector<Rock>, TerrainError> generate_golombek_rapp_rocks(
    const GolombekRapp& model, double x0_m, double y0_m, double size_x_m, double size_y_m,
    std::mt19937_64& engine);

// Raw-bit draws, identical on every standard library.
// Uniform on [0, 1): the top 53 bits of one 64-bit output.
[[nodiscard]] double draw_uniform01(std::mt19937_64& engine);
// Exponential with mean 1: -ln(1 - u).
[[nodiscard]] double draw_exponential1(std::mt19937_64& engine);
// Poisson with the given mean (>= 0): counts unit-rate arrivals (sums of exponential gaps) before
// `mean`; at most max_count + 1 iterations, returns max_count + 1 if the cap is hit.
[[nodiscard]] std::size_t draw_poisson(std::mt19937_64& engine, double mean, std::size_t max_count);

}  // namespace mer::sim
