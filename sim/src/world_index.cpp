// world_index.cpp — the shared world index (world_index.hpp).
#include "mer/sim/world_index.hpp"

namespace mer::sim {

// ---- Aabb ------------------------------------------------------------------------------------

bool Aabb::overlaps(const Aabb& b) const noexcept {
  return lo.x() <= b.hi.x() && b.lo.x() <= hi.x() && lo.y() <= b.hi.y() && b.lo.y() <= hi.y() &&
         lo.z() <= b.hi.z() && b.lo.z() <= hi.z();
}

Aabb Aabb::grown(double d_m) const noexcept {
  const math::Vec3 e(d_m, d_m, d_m);
  return {lo - e, hi + e};
}

double Aabb::gap(const Aabb& b) const noexcept {
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({0.0, lo[k] - b.hi[k], b.lo[k] - hi[k]});
    s += d * d;
  }
  return std::sqrt(s);
}

// ---- construction ----------------------------------------------------------------------------

WorldIndex::WorldIndex(const Terrain& terrain) : terrain_(&terrain) {
  build_tiles();
  build_rock_grid();
}

void WorldIndex::build_tiles() {
  const TerrainSpec& spec = terrain_->spec();
  origin_x_ = spec.origin_x_m;
  origin_y_ = spec.origin_y_m;
  res_ = spec.resolution_m;
  nodes_x_ = terrain_->points_x();
  nodes_y_ = terrain_->points_y();
  if (nodes_x_ < 2 || nodes_y_ < 2) return;
  cells_x_ = nodes_x_ - 1;
  cells_y_ = nodes_y_ - 1;
  tiles_x_ = (cells_x_ + kTileCells - 1) / kTileCells;
  tiles_y_ = (cells_y_ + kTileCells - 1) / kTileCells;
  tile_min_z_.assign(tiles_x_ * tiles_y_, std::numeric_limits<double>::infinity());
  tile_max_z_.assign(tiles_x_ * tiles_y_, -std::numeric_limits<double>::infinity());
  const std::vector<double>& h = terrain_->heights();
  for (std::size_t iy = 0; iy < nodes_y_; ++iy) {
    for (std::size_t ix = 0; ix < nodes_x_; ++ix) {
      const double z = h[iy * nodes_x_ + ix];
      // A node belongs to every tile whose cells use it.
      const std::size_t tx1 = std::min(ix, cells_x_ - 1) / kTileCells;
      const std::size_t tx0 = (ix == 0 ? 0 : ix - 1) / kTileCells;
      const std::size_t ty1 = std::min(iy, cells_y_ - 1) / kTileCells;
      const std::size_t ty0 = (iy == 0 ? 0 : iy - 1) / kTileCells;
      for (std::size_t ty = ty0; ty <= ty1; ++ty) {
        for (std::size_t tx = tx0; tx <= tx1; ++tx) {
          const std::size_t t = ty * tiles_x_ + tx;
          tile_min_z_[t] = std::min(tile_min_z_[t], z);
          tile_max_z_[t] = std::max(tile_max_z_[t], z);
        }
      }
    }
  }
}

void WorldIndex::build_rock_grid() {
  const TerrainSpec& spec = terrain_->spec();
  grid_x0_ = spec.origin_x_m;
  grid_y0_ = spec.origin_y_m;
  grid_nx_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(spec.size_x_m / kRockCell_m)));
  grid_ny_ = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(spec.size_y_m / kRockCell_m)));
  grid_.assign(grid_nx_ * grid_ny_, {});
  const std::vector<Rock>& rocks = terrain_->rocks();
  rocks_.resize(rocks.size());
  for (std::size_t k = 0; k < rocks.size(); ++k) {
    const Rock& rock = rocks[k];
    RockBounds& b = rocks_[k];
    b.frame = rock_frame(rock, *terrain_);
    const double r = 0.5 * rock.diameter_m;
    b.box = {math::Vec3(rock.x_m - r, rock.y_m - r, b.frame.bottom_z_m),
             math::Vec3(rock.x_m + r, rock.y_m + r, b.frame.top_z_m)};
    std::size_t gx0 = 0, gx1 = 0, gy0 = 0, gy1 = 0;
    rock_cells(b.box, gx0, gx1, gy0, gy1);
    for (std::size_t gy = gy0; gy <= gy1; ++gy) {
      for (std::size_t gx = gx0; gx <= gx1; ++gx) grid_[gy * grid_nx_ + gx].push_back(static_cast<std::uint32_t>(k));
    }
  }
}

// Clamped cell ranges: monotone, so two overlapping boxes always share a cell.
void WorldIndex::rock_cells(const Aabb& box, std::size_t& gx0, std::size_t& gx1, std::size_t& gy0,
                            std::size_t& gy1) const noexcept {
  auto idx = [](double v, double origin, std::size_t n) {
    const double f = std::floor((v - origin) / kRockCell_m);
    if (!(f >= 0.0)) return std::size_t{0};
    return static_cast<std::size_t>(std::min(f, static_cast<double>(n - 1)));
  };
  gx0 = idx(box.lo.x(), grid_x0_, grid_nx_);
  gx1 = idx(box.hi.x(), grid_x0_, grid_nx_);
  gy0 = idx(box.lo.y(), grid_y0_, grid_ny_);
  gy1 = idx(box.hi.y(), grid_y0_, grid_ny_);
}

// ---- the height field ------------------------------------------------------------------------

std::optional<CellRange> WorldIndex::cells_under(double x_lo, double x_hi, double y_lo,
                                                 double y_hi) const noexcept {
  if (tiles_x_ == 0 || tiles_y_ == 0) return std::nullopt;
  // The cell index range [c0, c1] under [lo, hi] along one axis; false when outside the field.
  auto range = [this](double lo, double hi, double origin, std::size_t cells, std::size_t& c0,
                      std::size_t& c1) {
    const double f0 = std::floor((lo - origin) / res_);
    const double f1 = std::floor((hi - origin) / res_);
    const double last = static_cast<double>(cells);
    if (!(f1 >= 0.0) || !(f0 <= last)) return false;  // also rejects NaN
    // A box touching the far edge (f = cells) still meets the last cell.
    c0 = static_cast<std::size_t>(std::clamp(f0, 0.0, last - 1.0));
    c1 = static_cast<std::size_t>(std::clamp(f1, 0.0, last - 1.0));
    return true;
  };
  CellRange c;
  if (!range(x_lo, x_hi, origin_x_, cells_x_, c.cx0, c.cx1)) return std::nullopt;
  if (!range(y_lo, y_hi, origin_y_, cells_y_, c.cy0, c.cy1)) return std::nullopt;
  return c;
}

double WorldIndex::max_node_height(const CellRange& c) const noexcept {
  const std::vector<double>& h = terrain_->heights();
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t iy = c.cy0; iy <= c.cy1 + 1; ++iy) {
    const double* row = h.data() + iy * nodes_x_;
    for (std::size_t ix = c.cx0; ix <= c.cx1 + 1; ++ix) m = std::max(m, row[ix]);
  }
  return m;
}

double WorldIndex::max_tile_height(const CellRange& c) const noexcept {
  double m = -std::numeric_limits<double>::infinity();
  for (std::size_t ty = c.cy0 / kTileCells; ty <= c.cy1 / kTileCells; ++ty) {
    for (std::size_t tx = c.cx0 / kTileCells; tx <= c.cx1 / kTileCells; ++tx) {
      m = std::max(m, tile_max_z_[ty * tiles_x_ + tx]);
    }
  }
  return m;
}

TileBounds WorldIndex::tile(std::size_t tx, std::size_t ty) const {
  TileBounds b;
  b.tx = tx;
  b.ty = ty;
  b.cells.cx0 = tx * kTileCells;
  b.cells.cx1 = std::min(b.cells.cx0 + kTileCells, cells_x_) - 1;
  b.cells.cy0 = ty * kTileCells;
  b.cells.cy1 = std::min(b.cells.cy0 + kTileCells, cells_y_) - 1;
  b.x0_m = origin_x_ + static_cast<double>(b.cells.cx0) * res_;
  b.x1_m = origin_x_ + static_cast<double>(b.cells.cx1 + 1) * res_;
  b.y0_m = origin_y_ + static_cast<double>(b.cells.cy0) * res_;
  b.y1_m = origin_y_ + static_cast<double>(b.cells.cy1 + 1) * res_;
  b.min_z_m = tile_min_z_.at(ty * tiles_x_ + tx);
  b.max_z_m = tile_max_z_.at(ty * tiles_x_ + tx);
  return b;
}

TileMesh WorldIndex::tile_mesh(std::size_t tx, std::size_t ty) const {
  const TileBounds b = tile(tx, ty);
  const std::size_t nx = b.cells.cx1 - b.cells.cx0 + 2;  // nodes
  const std::size_t ny = b.cells.cy1 - b.cells.cy0 + 2;
  TileMesh mesh;
  mesh.vertices.reserve(nx * ny);
  const std::vector<double>& h = terrain_->heights();
  for (std::size_t iy = b.cells.cy0; iy <= b.cells.cy1 + 1; ++iy) {
    for (std::size_t ix = b.cells.cx0; ix <= b.cells.cx1 + 1; ++ix) {
      mesh.vertices.emplace_back(origin_x_ + static_cast<double>(ix) * res_,
                                 origin_y_ + static_cast<double>(iy) * res_, h[iy * nodes_x_ + ix]);
    }
  }
  mesh.triangles.reserve(2 * (nx - 1) * (ny - 1));
  for (std::size_t j = 0; j + 1 < ny; ++j) {
    for (std::size_t i = 0; i + 1 < nx; ++i) {
      const std::size_t a = j * nx + i;  // (i, j)
      const std::size_t bb = a + 1;      // (i+1, j)
      const std::size_t c = a + nx;      // (i, j+1)
      const std::size_t d = c + 1;       // (i+1, j+1)
      mesh.triangles.push_back({a, bb, c});  // diagonal b-c, as btHeightfieldTerrainShape's default
      mesh.triangles.push_back({bb, d, c});
    }
  }
  return mesh;
}

// ---- rocks -----------------------------------------------------------------------------------

void WorldIndex::rocks_overlapping(const Aabb& box, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (rocks_.empty()) return;
  std::size_t gx0 = 0, gx1 = 0, gy0 = 0, gy1 = 0;
  rock_cells(box, gx0, gx1, gy0, gy1);
  for (std::size_t gy = gy0; gy <= gy1; ++gy) {
    for (std::size_t gx = gx0; gx <= gx1; ++gx) {
      for (const std::uint32_t k : grid_[gy * grid_nx_ + gx]) {
        if (rocks_[k].box.overlaps(box)) out.push_back(k);
      }
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
}

void WorldIndex::rocks_in_disc(double x_m, double y_m, double r_m, std::vector<std::uint32_t>& out) const {
  out.clear();
  if (rocks_.empty() || !(r_m >= 0.0)) return;
  const Aabb square{math::Vec3(x_m - r_m, y_m - r_m, -std::numeric_limits<double>::infinity()),
                    math::Vec3(x_m + r_m, y_m + r_m, std::numeric_limits<double>::infinity())};
  rocks_overlapping(square, out);
  const std::vector<Rock>& rocks = terrain_->rocks();
  std::erase_if(out, [&](std::uint32_t k) {
    const Rock& rock = rocks[k];
    const double reach = r_m + 0.5 * rock.diameter_m;
    return std::hypot(rock.x_m - x_m, rock.y_m - y_m) > reach;
  });
}

}  // namespace mer::sim
