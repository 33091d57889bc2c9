// mer/autonomy/gestalt.hpp — GESTALT terrain assessment (paper §5 "Terrain Assessment" and
// "Robust Terrain Assessment"): XYZ points in, a configuration-space goodness map out.
//
// A cell's goodness (0 = obstacle … 255 = perfect) says how safe the rover would be with its
// *centre* on that cell, in any orientation: a lone rock marks a rover-sized disc. Each update:
//
//  1. bin the update's points into the 20 cm cells of a site-frame window centred on the rover
//     (per cell: point count, mean elevation, σ, max — exact integer moments, so the result does
//     not depend on the order the points arrive in, bit for bit);
//  2. for every cell, a least-squares plane through all points of the rover disc around it
//     (2·rover_disc_radius_m; moments summed over the disc by row prefix sums);
//  3. three filters, each linear between two limits (≤ min → 255, ≥ max → 0):
//     - Tilt: the plane normal's angle from vertical;
//     - Roughness: the RMS residual of the fit along the normal;
//     - Step: a cell's local elevation is min(mean + k·σ, z_n) minus the plane, z_n the cell's
//       n-th highest point (n = step_support_points: one stray stereo point cannot make a step;
//       k·σ so that a tall thin rock counts; max(mean − k·σ, n-th lowest) on the low side, so a
//       narrow ditch counts too);
//       the step of a WEB-sized disc is the max − min local elevation in it; the
//       cell's step is the largest over the WEB discs that fit inside its rover disc (the
//       pitcher's-mound fix: differences across the whole rover disc are not steps);
//     the cell's goodness is the minimum and the map keeps which filter set it (`Reason`);
//  4. merge into the layered maps (layers 0–6: obstacles shrunk by 6 − layer cells, merged,
//     grown back; the published value is the most conservative layer), new data overriding old
//     inside the field of view and the conservative minimum of old and new at its edge;
//  5. forget everything farther than map_radius_m from the rover.
//
// Where the paper is silent the rule is ours; autonomy/README.md ("GESTALT") lists every one.
//
//   auto params = mer::autonomy::GestaltParams::from(registry);            // tl::expected
//   auto map = mer::autonomy::GestaltMap::create(*params);                 // tl::expected
//   auto stats = map->update({.X_SR = X_SR, .p_S = points_S, .fov_S = sector});
//   kernel::GoodnessMap snapshot = map->snapshot();   // what the votes and the kernel read
//
// Untrusted, like all of autonomy/: the kernel re-checks every proposal against the snapshot.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <tl/expected.hpp>
#include <vector>

#include "mer/kernel/gate.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/registry.hpp"

namespace mer::autonomy {

// Every GESTALT tunable (the nav.* block of the registry, plus the kernel's rover disc radius).
struct GestaltParams {
  double cell_m = 0.2;               // nav.grid_cell_m (Table 3)
  double grid_size_m = 10.0;         // nav.grid_size_m (Table 3: Spirit 10 m, Opportunity 12 m)
  double rover_disc_radius_m = 1.3;  // kernel rover_disc_radius_m (paper: 2.6 m disc)
  double web_disc_radius_m = 0.5;    // nav.web_disc_radius_m
  double step_min_m = 0.10;          // nav.step_min_m: steps up to this are perfect
  double step_max_m = 0.20;          // nav.step_max_m: steps from this are obstacles (paper: 20 cm)
  double step_sigma_k = 2.0;         // nav.step_sigma_k: local elevation = mean ± k·σ
  int step_support_points = 2;       // nav.step_support_points: … capped by the cell's n-th highest/lowest point
  double tilt_min_deg = 15.0;        // nav.tilt_min_deg
  double tilt_max_deg = 30.0;        // nav.tilt_max_deg
  double rough_min_m = 0.05;         // nav.rough_min_m
  double rough_max_m = 0.15;         // nav.rough_max_m
  int cell_min_points = 3;           // nav.cell_min_points: a cell with fewer has no data
  int disc_min_cells = 12;           // nav.disc_min_cells: a rover disc with fewer is not assessed
  int layers = 7;                    // nav.goodness_layers: 7 = layers 0..6; 1 = layer 6 only
  double fov_edge_m = 0.4;           // nav.fov_edge_m: width of the clipping band
  double map_radius_m = 5.0;         // nav.map_radius_m (paper: 5 m kept)

  // Reads the registry and checks what one parameter's range cannot (min < max, the grid fits
  // the kernel's 64-cell snapshot, the WEB disc fits the rover disc).
  [[nodiscard]] static tl::expected<GestaltParams, std::string> from(const platform::ParamSet& p);
  // Empty when consistent, else what is wrong.
  [[nodiscard]] std::string check() const;
  // Cells per window side: round(grid_size_m / cell_m).
  [[nodiscard]] int side_cells() const noexcept;
};

// Which filter set a cell's goodness (the most conservative one wins; ties: step, tilt, rough).
enum class Reason : std::uint8_t { none, step, tilt, rough, unknown };
[[nodiscard]] std::string_view name(Reason r) noexcept;

inline constexpr int kLayerCount = 7;  // layers 0..6 (paper)
inline constexpr std::size_t kMaxPointsPerUpdate = std::size_t{1} << 22;  // int64 moments stay exact

// One terrain assessment's input: every XYZ point of the stereo pairs taken at one stop.
struct TerrainUpdate {
  math::Pose3 X_SR = math::Pose3::Identity();  // the rover pose the images were taken from
  std::span<const math::Vec3> p_S;             // points, site frame (use to_site_frame)
  // Optional: the cameras' field of view on the ground, a simple polygon in the site frame
  // (e.g. sector_polygon). Cells whose centre lies inside count as seen even without points
  // (textureless ground, a stereo hole); without it the field of view is the cells that hold
  // points.
  std::span<const math::Vec2> fov_S;
};

enum class GestaltError : std::uint8_t { bad_pose, too_many_points, bad_polygon };
[[nodiscard]] std::string_view name(GestaltError e) noexcept;

// What one update did (deterministic: no timing here). Cell counts are before the radius cut.
struct UpdateStats {
  std::size_t points = 0;          // given
  std::size_t points_binned = 0;   // inside the window, finite, within ±kMaxRelativeZ_m
  std::size_t cells_with_data = 0; // ≥ cell_min_points
  std::size_t cells_assessed = 0;  // rover disc with a plane fit and a step
  std::size_t cells_interior = 0;  // assessed, inside the field of view, off its edge: overridden
  std::size_t cells_edge = 0;      // assessed elsewhere: conservative minimum
};

inline constexpr double kMaxRelativeZ_m = 30.0;  // points farther above/below the rover: dropped

// The last update's statistics of one cell (mm-exact moments turned into metres).
struct CellStats {
  int points = 0;
  double mean_z_m = 0.0;   // site frame
  double sigma_m = 0.0;    // z about the cell's mean, after removing the slope of its rover disc
  double max_z_m = 0.0;
  double min_z_m = 0.0;
};

// The last update's filter outputs at one cell (valid when `assessed`).
struct CellAssessment {
  bool assessed = false;
  double step_m = 0.0;
  double tilt_deg = 0.0;
  double rough_m = 0.0;
  std::uint8_t goodness = 0;
  Reason reason = Reason::unknown;
};

// The rover's local map. Cell (row, col) covers x ∈ [origin_x + col·cell, +cell), y likewise with
// rows, in the site frame, exactly as kernel::GoodnessMap; the window is aligned to the site
// grid (origin = integer multiples of the cell) and centred on the rover's cell.
class GestaltMap {
 public:
  [[nodiscard]] static tl::expected<GestaltMap, std::string> create(const GestaltParams& params);

  // Assesses one stop's points and merges them (see the file comment). Recentres on X_SR first.
  [[nodiscard]] tl::expected<UpdateStats, GestaltError> update(const TerrainUpdate& u);
  // The rover moved without a new assessment (e.g. a skipped one): recentre, forget beyond the
  // radius. Non-finite positions are ignored.
  void move_to(const math::Vec3& p_SR);
  // Clears everything (a new site, or the ground says so).
  void reset();

  // Terrain Assessment skipped because the map already proved every candidate safe
  // (proves_all_safe, obstacle_votes.hpp): counted here for the nav report.
  void note_skipped_assessment() noexcept { ++skipped_; }
  [[nodiscard]] std::uint64_t skipped_assessments() const noexcept { return skipped_; }
  [[nodiscard]] std::uint64_t assessments() const noexcept { return assessments_; }

  // The snapshot the votes and the kernel's predictive gate read: the whole window.
  [[nodiscard]] kernel::GoodnessMap snapshot() const;

  [[nodiscard]] const GestaltParams& params() const noexcept { return params_; }
  [[nodiscard]] int side() const noexcept { return side_; }
  [[nodiscard]] double origin_x_m() const noexcept;
  [[nodiscard]] double origin_y_m() const noexcept;
  // Cell containing (x, y) in the site frame; false when outside the window.
  [[nodiscard]] bool cell_of(double x_m, double y_m, int& row, int& col) const noexcept;
  // Centre of a cell, site frame.
  [[nodiscard]] math::Vec2 cell_centre(int row, int col) const noexcept;

  // The published map (min over layers, clipped): known, goodness, reason.
  [[nodiscard]] bool known(int row, int col) const noexcept;
  [[nodiscard]] std::uint8_t goodness(int row, int col) const noexcept;
  [[nodiscard]] Reason reason(int row, int col) const noexcept;
  // One layer after growing back (layer 0..6; only the last `params.layers` exist): for tests
  // and the report. Unknown cells read 255 and known_in_layer false.
  [[nodiscard]] bool known_in_layer(int layer, int row, int col) const noexcept;
  [[nodiscard]] std::uint8_t layer_goodness(int layer, int row, int col) const noexcept;
  // TURN_TO_A_ROCK's elevation max count: how many rover-sized patches containing the cell had
  // their highest mean elevation there (latest data; 0 when unknown).
  [[nodiscard]] int max_count(int row, int col) const noexcept;

  // The last update, cell by cell.
  [[nodiscard]] CellStats cell_stats(int row, int col) const noexcept;
  [[nodiscard]] CellAssessment assessment(int row, int col) const noexcept;
  // The last update's field of view: cells with data or inside fov_S (`seen`), and the cells
  // whose new goodness overrode the old (`interior`: assessed, holding data of their own, and
  // farther than fov_edge_m from every unseen cell); every other assessed cell took the minimum
  // of old and new.
  [[nodiscard]] bool seen(int row, int col) const noexcept;
  [[nodiscard]] bool interior(int row, int col) const noexcept;

  struct Impl;  // the per-update buffers (gestalt.cpp; named there by its stage functions)

 private:
  // Owns one Impl; copying a map gives the copy buffers of its own (their contents never
  // outlive an update, so nothing is lost).
  class Scratch {
   public:
    Scratch();
    ~Scratch();
    Scratch(const Scratch& other);
    Scratch& operator=(const Scratch& other) noexcept;
    Scratch(Scratch&& other) noexcept;
    Scratch& operator=(Scratch&& other) noexcept;
    Impl& operator*() const noexcept { return *impl_; }

   private:
    std::unique_ptr<Impl> impl_;
  };

  explicit GestaltMap(const GestaltParams& params);
  [[nodiscard]] std::size_t index(int row, int col) const noexcept;
  void recentre(const math::Vec3& p_SR);
  void forget_beyond_radius(const math::Vec3& p_SR);
  void field_of_view(std::span<const math::Vec2> fov_S, UpdateStats& stats);
  void merge_layers();

  GestaltParams params_;
  int side_ = 0;
  std::int64_t col0_ = 0;  // site-frame cell index of column 0
  std::int64_t row0_ = 0;
  bool centred_ = false;
  std::uint64_t skipped_ = 0;
  std::uint64_t assessments_ = 0;

  // Persistent state. Keys pack goodness and reason, (goodness << 3) | reason, so a min or max
  // over keys carries the reason of the winning value; unknown is INT16_MAX (the identity of
  // min, and it poisons a max: a shrink over a disc with an unknown cell is unknown).
  std::array<std::vector<std::int16_t>, kLayerCount> layer_key_;  // merged, before growing back
  std::array<std::vector<std::int16_t>, kLayerCount> grown_key_;  // after growing back
  std::vector<std::int16_t> key_;  // published: min over the grown layers, clipped
  std::vector<std::int32_t> max_count_;

  // The last update (for cell_stats, assessment, seen, interior).
  std::vector<CellStats> last_stats_;
  std::vector<CellAssessment> last_assessment_;
  std::vector<std::uint8_t> seen_;
  std::vector<std::uint8_t> interior_;
  Scratch impl_;
};

// Points from the rover frame R to the site frame S: p_S = X_SR · p_R (stereo gives rover-frame
// points; GESTALT wants site-frame ones).
[[nodiscard]] std::vector<math::Vec3> to_site_frame(const math::Pose3& X_SR,
                                                    std::span<const math::Vec3> p_R);

// A ring sector on the ground as a polygon (site frame): apex, centre heading, half angle, from
// r_min to r_max, each arc drawn with `segments` chords (inscribed chords: the polygon lies
// inside the sector). The field of view of a camera pair for TerrainUpdate::fov_S.
[[nodiscard]] std::vector<math::Vec2> sector_polygon(const math::Vec2& apex_S, double heading_rad,
                                                     double half_angle_rad, double r_min_m,
                                                     double r_max_m, int segments = 16);

}  // namespace mer::autonomy
