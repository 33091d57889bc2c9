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
//                             in the order their cell is first entered (with a caller-owned
//                             RockWalkScratch: no allocation per ray once it is sized).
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

// Caller-owned memory of WorldIndex::for_each_rock_along: which rocks the current walk has
// visited, as a per-rock stamp of the last walk that saw it. Sized on the first walk (one
// allocation per index), then a walk only bumps the stamp: no allocation and no clearing per ray.
// One scratch per thread.
class RockWalkScratch {
 private:
  friend class WorldIndex;
  std::vector<std::uint32_t> stamp_;
  std::uint32_t walk_ = 0;
  const void* index_ = nullptr;  // the index it was sized for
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
  // stop. `scratch` remembers the rocks seen (reuse it from ray to ray).
  template <typename Visit>
  void for_each_rock_along(const math::Vec3& origin, const math::Vec3& dir, double t_max,
                           RockWalkScratch& scratch, Visit&& visit) const;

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
  struct GridRange {  // inclusive rock-grid cell ranges
    std::size_t gx0 = 0, gx1 = 0, gy0 = 0, gy1 = 0;
  };
  [[nodiscard]] GridRange rock_cells(const Aabb& box) const noexcept;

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

namespace detail {

// [t0, t1]: the part of [0, t_max] where p(t) = origin + t dir lies in [lo, hi] along each of x and
// y; nullopt when it never does.
[[nodiscard]] inline std::optional<std::array<double, 2>> clip_to_rectangle(const math::Vec3& origin,
                                                                          const math::Vec3& dir, double t_max,
                                                                          const std::array<double, 2>& lo,
                                                                          const std::array<double, 2>& hi) {
  double t0 = 0.0;
  double t1 = t_max;
  for (std::size_t a = 0; a < 2; ++a) {
    const auto axis = static_cast<Eigen::Index>(a);
    if (dir[axis] == 0.0) {
      if (origin[axis] < lo[a] || origin[axis] > hi[a]) return std::nullopt;
      continue;
    }
    const double ta = (lo[a] - origin[axis]) / dir[axis];
    const double tb = (hi[a] - origin[axis]) / dir[axis];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  if (t0 > t1) return std::nullopt;
  return std::array<double, 2>{t0, t1};
}

// One axis of a grid walk: the current cell, the ray parameter of the next cell boundary and the
// parameter step between boundaries.
struct WalkAxis {
  std::size_t cell = 0;
  double t_next = std::numeric_limits<double>::infinity();
  double t_step = std::numeric_limits<double>::infinity();
  bool forward = true;

  WalkAxis(double p0, double p, double d, double base, double cell_m, std::size_t n) : forward(d > 0.0) {
    const double f = std::floor((p - base) / cell_m);
    cell = static_cast<std::size_t>(std::clamp(f, 0.0, static_cast<double>(n - 1)));
    if (d != 0.0) {
      const double boundary = base + cell_m * static_cast<double>(forward ? cell + 1 : cell);
      t_next = (boundary - p0) / d;
      t_step = cell_m / std::fabs(d);
    }
  }
  // Moves to the next cell; false past the grid's edge.
  [[nodiscard]] bool advance(std::size_t n) {
    if (forward ? cell + 1 >= n : cell == 0) return false;
    cell = forward ? cell + 1 : cell - 1;
    t_next += t_step;
    return true;
  }
};

}  // namespace detail

template <typename Visit>
void WorldIndex::walk_grid(double x0_m, double y0_m, double cell_m, std::size_t nx, std::size_t ny,
                           const math::Vec3& origin, const math::Vec3& dir, double t_max,
                           Visit&& visit) {
  if (nx == 0 || ny == 0 || !(t_max >= 0.0) || !origin.allFinite() || !dir.allFinite()) return;
  const auto span = detail::clip_to_rectangle(
      origin, dir, t_max, {x0_m, y0_m},
      {x0_m + cell_m * static_cast<double>(nx), y0_m + cell_m * static_cast<double>(ny)});
  if (!span) return;
  const auto [t0, t1] = *span;
  // The cells where the clipped track starts (clamped: a start on the far boundary is in the last
  // cell).
  detail::WalkAxis x(origin.x(), origin.x() + t0 * dir.x(), dir.x(), x0_m, cell_m, nx);
  detail::WalkAxis y(origin.y(), origin.y() + t0 * dir.y(), dir.y(), y0_m, cell_m, ny);
  double t = t0;
  // At most nx + ny cells: every step leaves one cell boundary behind.
  for (std::size_t steps = 0; steps <= nx + ny; ++steps) {
    const double t_exit = std::min({x.t_next, y.t_next, t1});
    if (!visit(x.cell, y.cell, t, t_exit) || t_exit >= t1) return;
    t = t_exit;
    if (!(x.t_next <= y.t_next ? x.advance(nx) : y.advance(ny))) return;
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
                                     RockWalkScratch& scratch, Visit&& visit) const {
  if (rocks_.empty()) return;
  std::vector<std::uint32_t>& stamp = scratch.stamp_;
  if (scratch.index_ != this || stamp.size() != rocks_.size()) {
    stamp.assign(rocks_.size(), 0);
    scratch.walk_ = 0;
    scratch.index_ = this;
  }
  if (++scratch.walk_ == 0) {  // the stamp wrapped (after 2^32 walks): start afresh
    std::fill(stamp.begin(), stamp.end(), 0U);
    scratch.walk_ = 1;
  }
  const std::uint32_t walk = scratch.walk_;
  walk_grid(grid_x0_, grid_y0_, kRockCell_m, grid_nx_, grid_ny_, origin, dir, t_max,
            [&](std::size_t gx, std::size_t gy, double t0, double /*t1*/) {
              for (const std::uint32_t k : grid_[gy * grid_nx_ + gx]) {
                if (stamp[k] == walk) continue;
                stamp[k] = walk;
                if (!visit(static_cast<std::size_t>(k), t0)) return false;
              }
              return true;
            });
}

}  // namespace mer::sim
