// world_index.hpp — one spatial index of the simulated world, shared by everything that asks
// "what is there?": the FCL ground truth (ground_truth.hpp) today, the CPU image renderer of the
// perception work (issue 9: a ray caster over the height field and the rocks) next. Both query
// the same tiles and the same rock grid, so what the oracle judges is what the cameras see.
//
// What it indexes (never the flight software's view of the world):
//   terrain  the height field's cells (cell (cx, cy) spans nodes cx..cx+1, cy..cy+1) grouped into
//            square tiles of kTileCells cells; per tile the lowest and highest node height. The
//            surface between nodes is the triangulation Bullet's btHeightfieldTerrainShape uses by
//            default: two triangles per cell split by the diagonal (cx, cy+1)-(cx+1, cy)
//            (tile_mesh()).
//   rocks    each rock's world AABB (its hull, rock_shape.hpp: bottom_z to top_z, the disc of
//            diameter D around its centre) in a uniform grid of kRockCell_m cells over the field;
//            a rock sits in every cell its AABB touches (cost proportional to its footprint).
//
// Queries (all const, no caches: safe to share between threads):
//   cells_under(box)          the cell range under a box's footprint, clamped to the field;
//   max_node_height(cells)    the exact highest node of those cells (a bound on the surface);
//   max_tile_height(cells)    a cheaper, coarser bound through the tiles;
//   tile(tx, ty), tile_mesh   a tile's bounds, and its triangles for a collision or ray library;
//   rocks_overlapping(box)    rocks whose AABB overlaps a box, each once, in index order;
//   rocks_in_disc(x, y, r)    rocks whose footprint disc meets a horizontal disc;
//   for_each_tile_along(ray)  the tiles a ray's ground track crosses, in order along the ray,
//                             with the ray parameter where it enters and leaves each;
//   for_each_rock_along(ray)  the rocks in the rock cells a ray's ground track crosses, each once,
//                             in the order their cell is first entered.
// The last two are what a ray caster needs to walk the height field (skip tiles the ray passes
// above, using TileBounds) and to test only nearby rock hulls; the ray-vs-triangle and
// ray-vs-hull tests themselves are the renderer's (issue 9).
//
//   const mer::sim::WorldIndex world(terrain);   // terrain must outlive world
//   std::vector<std::uint32_t> near;
//   world.rocks_overlapping(mer::sim::Aabb{{0, 0, 0}, {1, 1, 1}}, near);
//   world.for_each_tile_along(p_W, dir_W, 30.0, [&](std::size_t tx, std::size_t ty, double t0, double t1) {
//     return !hit_in_tile(tx, ty, t0, t1);   // false stops the walk
//   });
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

#include "mer/platform/math.hpp"
#include "mer/sim/rock_shape.hpp"
#include "mer/sim/terrain.hpp"

namespace mer::sim {

// An axis-aligned box in the world frame.
struct Aabb {
  math::Vec3 lo = math::Vec3::Zero();
  math::Vec3 hi = math::Vec3::Zero();

  [[nodiscard]] bool overlaps(const Aabb& other) const noexcept;
  [[nodiscard]] Aabb grown(double d_m) const noexcept;
  // Euclidean distance between the two boxes (0 when they overlap).
  [[nodiscard]] double gap(const Aabb& other) const noexcept;
};

// Inclusive cell index ranges of the height field.
struct CellRange {
  std::size_t cx0 = 0, cx1 = 0, cy0 = 0, cy1 = 0;
};

struct TileBounds {
  std::size_t tx = 0, ty = 0;
  CellRange cells;                  // the tile's cells (the last tiles may be smaller)
  double x0_m = 0.0, x1_m = 0.0;    // its footprint
  double y0_m = 0.0, y1_m = 0.0;
  double min_z_m = 0.0, max_z_m = 0.0;  // lowest and highest node
};

// A tile's surface: its nodes (row-major over the tile, x fastest) and two triangles per cell,
// counter-clockwise seen from above, split by the diagonal (cx, cy+1)-(cx+1, cy).
struct TileMesh {
  std::vector<math::Vec3> vertices;
  std::vector<std::array<std::size_t, 3>> triangles;
};

// A rock as the index holds it.
struct RockBounds {
  Aabb box;          // the hull's world AABB
  RockFrame frame;   // ground, bottom and top heights (rock_shape.hpp)
};

class WorldIndex {
 public:
  static constexpr std::size_t kTileCells = 8;   // a tile's edge, in height-field cells
  static constexpr double kRockCell_m = 1.0;     // the rock grid's cell edge

  // Precondition: the terrain outlives this index and does not change.
  explicit WorldIndex(const Terrain& terrain);

  [[nodiscard]] const Terrain& terrain() const noexcept { return *terrain_; }

  // ---- the height field ----------------------------------------------------------------------
  [[nodiscard]] std::size_t cells_x() const noexcept { return cells_x_; }
  [[nodiscard]] std::size_t cells_y() const noexcept { return cells_y_; }
  [[nodiscard]] std::size_t tiles_x() const noexcept { return tiles_x_; }
  [[nodiscard]] std::size_t tiles_y() const noexcept { return tiles_y_; }

  // The cells under [x_lo, x_hi] x [y_lo, y_hi], clamped to the field (a range touching the far
  // edge meets the last cell); nullopt when it misses the field, is NaN, or there is no grid.
  [[nodiscard]] std::optional<CellRange> cells_under(double x_lo, double x_hi, double y_lo,
                                                     double y_hi) const noexcept;
  [[nodiscard]] std::optional<CellRange> cells_under(const Aabb& box) const noexcept {
    return cells_under(box.lo.x(), box.hi.x(), box.lo.y(), box.hi.y());
  }
  // The highest grid node of the cells (their corners included): no point of the triangulated
  // surface over them lies higher.
  [[nodiscard]] double max_node_height(const CellRange& cells) const noexcept;
  // The highest node of the tiles that hold the cells: >= max_node_height, at a tile's cost.
  [[nodiscard]] double max_tile_height(const CellRange& cells) const noexcept;

  // Precondition: tx < tiles_x(), ty < tiles_y().
  [[nodiscard]] TileBounds tile(std::size_t tx, std::size_t ty) const;
  [[nodiscard]] TileMesh tile_mesh(std::size_t tx, std::size_t ty) const;

  // ---- rocks ---------------------------------------------------------------------------------
  [[nodiscard]] std::size_t rock_count() const noexcept { return rocks_.size(); }
  // Rock k of terrain().rocks().
  [[nodiscard]] const RockBounds& rock(std::size_t k) const { return rocks_.at(k); }
  // Rocks whose AABB overlaps `box`, each once, in index order (out is cleared first).
  void rocks_overlapping(const Aabb& box, std::vector<std::uint32_t>& out) const;
  // Rocks whose footprint disc (diameter D about its centre) meets the disc (x, y, r), each once,
  // in index order.
  void rocks_in_disc(double x_m, double y_m, double r_m, std::vector<std::uint32_t>& out) const;

  // ---- rays ----------------------------------------------------------------------------------
  // A ray p(t) = origin + t * dir, t in [0, t_max]; only its ground track (x, y) matters here.
  // visit(tx, ty, t_enter, t_exit) for each tile the track crosses, in order of t; return false
  // to stop. A vertical ray visits the one tile under it (t from 0 to t_max).
  template <typename Visit>
  void for_each_tile_along(const math::Vec3& origin, const math::Vec3& dir, double t_max,
                           Visit&& visit) const;
  // visit(k, t_enter) for each rock in the rock cells the track crosses, each rock once, in the
  // order its first cell is entered (t_enter: where the track enters that cell); return false to
  // stop.
  template <typename Visit>
  void for_each_rock_along(const math::Vec3& origin, const math::Vec3& dir, double t_max,
                           Visit&& visit) const;

  // The 2-D grid walk both use (exposed for tests): the cells of a grid of nx x ny square cells
  // of edge `cell_m` with lower-left corner (x0, y0) that the segment crosses, in order;
  // visit(ix, iy, t_enter, t_exit) -> bool (false stops). Where the segment runs exactly through
  // a grid corner or starts on a boundary, a cell may be visited with t_enter == t_exit. Rocks
  // are found only through cells inside the field: a rock_list rock reaching past the field's
  // edge sits in the edge cells, and a ray whose track stays outside the field meets none.
  template <typename Visit>
  static void walk_grid(double x0_m, double y0_m, double cell_m, std::size_t nx, std::size_t ny,
                        const math::Vec3& origin, const math::Vec3& dir, double t_max, Visit&& visit);

 private:
  void build_tiles();
  void build_rock_grid();
  void rock_cells(const Aabb& box, std::size_t& gx0, std::size_t& gx1, std::size_t& gy0,
                  std::size_t& gy1) const noexcept;

  const Terrain* terrain_;
  double origin_x_ = 0.0, origin_y_ = 0.0, res_ = 1.0;
  std::size_t nodes_x_ = 0, nodes_y_ = 0, cells_x_ = 0, cells_y_ = 0, tiles_x_ = 0, tiles_y_ = 0;
  std::vector<double> tile_min_z_, tile_max_z_;
  std::vector<RockBounds> rocks_;
  double grid_x0_ = 0.0, grid_y0_ = 0.0;
  std::size_t grid_nx_ = 1, grid_ny_ = 1;
  std::vector<std::vector<std::uint32_t>> grid_;
};

// ---- templates -------------------------------------------------------------------------------

template <typename Visit>
void WorldIndex::walk_grid(double x0_m, double y0_m, double cell_m, std::size_t nx, std::size_t ny,
                           const math::Vec3& origin, const math::Vec3& dir, double t_max,
                           Visit&& visit) {
  if (nx == 0 || ny == 0 || !(t_max >= 0.0) || !origin.allFinite() || !dir.allFinite()) return;
  const double x1_m = x0_m + cell_m * static_cast<double>(nx);
  const double y1_m = y0_m + cell_m * static_cast<double>(ny);
  // Clip [0, t_max] to the grid's rectangle (slabs).
  double t0 = 0.0;
  double t1 = t_max;
  const std::array<double, 2> lo = {x0_m, y0_m};
  const std::array<double, 2> hi = {x1_m, y1_m};
  for (int a = 0; a < 2; ++a) {
    if (dir[a] == 0.0) {
      if (origin[a] < lo[static_cast<std::size_t>(a)] || origin[a] > hi[static_cast<std::size_t>(a)]) return;
      continue;
    }
    double ta = (lo[static_cast<std::size_t>(a)] - origin[a]) / dir[a];
    double tb = (hi[static_cast<std::size_t>(a)] - origin[a]) / dir[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  if (t0 > t1) return;
  // The cell where the clipped track starts (the midpoint rule keeps a start on a cell boundary
  // inside the grid).
  auto cell_of = [&](double v, double base, std::size_t n) {
    const double f = std::floor((v - base) / cell_m);
    return static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(n - 1)));
  };
  std::size_t ix = cell_of(origin.x() + t0 * dir.x(), x0_m, nx);
  std::size_t iy = cell_of(origin.y() + t0 * dir.y(), y0_m, ny);
  // Ray parameter of the next x and y cell boundary, and the step between boundaries.
  auto next_boundary = [&](double p, double d, std::size_t i, double base) {
    if (d > 0.0) return (base + cell_m * static_cast<double>(i + 1) - p) / d;
    if (d < 0.0) return (base + cell_m * static_cast<double>(i) - p) / d;
    return std::numeric_limits<double>::infinity();
  };
  double tx_next = next_boundary(origin.x(), dir.x(), ix, x0_m);
  double ty_next = next_boundary(origin.y(), dir.y(), iy, y0_m);
  const double tx_step = dir.x() != 0.0 ? cell_m / std::fabs(dir.x()) : std::numeric_limits<double>::infinity();
  const double ty_step = dir.y() != 0.0 ? cell_m / std::fabs(dir.y()) : std::numeric_limits<double>::infinity();
  double t = t0;
  // At most nx + ny cells: every step leaves one cell boundary behind.
  for (std::size_t steps = 0; steps <= nx + ny; ++steps) {
    const double t_exit = std::min({tx_next, ty_next, t1});
    if (!visit(ix, iy, t, t_exit)) return;
    if (t_exit >= t1) return;
    t = t_exit;
    if (tx_next <= ty_next) {
      if (dir.x() > 0.0 ? ix + 1 >= nx : ix == 0) return;
      ix = dir.x() > 0.0 ? ix + 1 : ix - 1;
      tx_next += tx_step;
    } else {
      if (dir.y() > 0.0 ? iy + 1 >= ny : iy == 0) return;
      iy = dir.y() > 0.0 ? iy + 1 : iy - 1;
      ty_next += ty_step;
    }
  }
}

template <typename Visit>
void WorldIndex::for_each_tile_along(const math::Vec3& origin, const math::Vec3& dir, double t_max,
                                     Visit&& visit) const {
  const double tile_m = res_ * static_cast<double>(kTileCells);
  walk_grid(origin_x_, origin_y_, tile_m, tiles_x_, tiles_y_, origin, dir, t_max,
            [&](std::size_t tx, std::size_t ty, double t0, double t1) { return visit(tx, ty, t0, t1); });
}

template <typename Visit>
void WorldIndex::for_each_rock_along(const math::Vec3& origin, const math::Vec3& dir, double t_max,
                                     Visit&& visit) const {
  if (rocks_.empty()) return;
  std::vector<bool> seen(rocks_.size(), false);
  walk_grid(grid_x0_, grid_y0_, kRockCell_m, grid_nx_, grid_ny_, origin, dir, t_max,
            [&](std::size_t gx, std::size_t gy, double t0, double /*t1*/) {
              for (const std::uint32_t k : grid_[gy * grid_nx_ + gx]) {
                if (seen[k]) continue;
                seen[k] = true;
                if (!visit(static_cast<std::size_t>(k), t0)) return false;
              }
              return true;
            });
}

}  // namespace mer::sim
