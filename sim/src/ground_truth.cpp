// ground_truth.cpp — FCL 0.7 discrete checks of interpolated true poses (see ground_truth.hpp).
#include "mer/sim/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <string>
#include <utility>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "mer/sim/rock_shape.hpp"

namespace mer::sim {

int rock_hull_faces(RockShape shape, std::vector<int>& faces) {
  constexpr int n = kRockAzimuths;
  faces.clear();
  int count = 0;
  auto ring = [](int base, int i) { return base + (i % n); };
  // Bottom ring 0..n-1, clockwise seen from above = counter-clockwise from below (outside).
  faces.push_back(n);
  for (int i = n - 1; i >= 0; --i) faces.push_back(i);
  ++count;
  auto quad_band = [&](int lower, int upper) {  // same azimuths: planar trapezoids
    for (int i = 0; i < n; ++i) {
      faces.insert(faces.end(), {4, ring(lower, i), ring(lower, i + 1), ring(upper, i + 1), ring(upper, i)});
      ++count;
    }
  };
  switch (shape) {
    case RockShape::block: {
      quad_band(0, n);
      faces.push_back(n);
      for (int i = 0; i < n; ++i) faces.push_back(n + i);
      ++count;
      return count;
    }
    case RockShape::dome: {
      const int r0 = n;          // elevation 0, azimuths i
      const int r30 = 2 * n;     // elevation 30, azimuths i + 1/2
      const int r60 = 3 * n;     // elevation 60, azimuths i + 1/2
      const int apex = 4 * n;
      quad_band(0, r0);
      for (int i = 0; i < n; ++i) {  // antiprism band between r0 and the half-step offset r30
        faces.insert(faces.end(), {3, ring(r0, i), ring(r0, i + 1), ring(r30, i)});
        faces.insert(faces.end(), {3, ring(r30, i), ring(r0, i + 1), ring(r30, i + 1)});
        count += 2;
      }
      quad_band(r30, r60);
      for (int i = 0; i < n; ++i) {
        faces.insert(faces.end(), {3, ring(r60, i), ring(r60, i + 1), apex});
        ++count;
      }
      return count;
    }
  }
  return count;
}

namespace {

using fcl::Vector3d;
using Matrix3d = fcl::Matrix3d;
using Transform3d = fcl::Transform3d;
using Quat = Eigen::Quaterniond;
using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

constexpr std::size_t kBody = 0;
constexpr std::size_t kPanel = 1;
constexpr std::size_t kFirstWheel = 2;
constexpr std::size_t kTerrainBit = 0;
constexpr std::size_t kRockBit = 1;
// Steering angles come in lf lr rf rr order; wheels in lf lm lr rf rm rr order.
constexpr std::array<int, 6> kSteerOfWheel = {0, -1, 1, 2, -1, 3};
constexpr double kRockCell_m = 1.0;
// Distances are measured to obstacles within this range of a part only; farther ones never lower
// min_clearance_m.
constexpr double kClearanceRange_m = 0.4;
// A terrain distance query looks this far, so that its answer, min(distance, this), is a lower
// bound on the distance to the whole terrain that stays useful while the rover moves on.
constexpr double kTerrainLookahead_m = 0.5;
// A bound on sub-steps per observe() (a 20 km teleport at 1 cm margin); keeps the loop finite.
constexpr std::uint64_t kMaxSubsteps = 1'000'000;

struct Aabb {
  Vector3d lo;
  Vector3d hi;
};

bool overlaps(const Aabb& a, const Aabb& b) {
  return a.lo.x() <= b.hi.x() && b.lo.x() <= a.hi.x() && a.lo.y() <= b.hi.y() &&
         b.lo.y() <= a.hi.y() && a.lo.z() <= b.hi.z() && b.lo.z() <= a.hi.z();
}

double gap(const Aabb& a, const Aabb& b) {  // Euclidean distance between two boxes (0 if overlapping)
  double s = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double d = std::max({0.0, a.lo[k] - b.hi[k], b.lo[k] - a.hi[k]});
    s += d * d;
  }
  return std::sqrt(s);
}

Aabb grow(const Aabb& a, double d) {
  const Vector3d e(d, d, d);
  return {a.lo - e, a.hi + e};
}

// World AABB of a box (or a cylinder's bounding box) of local half extents `half`.
Aabb world_aabb(const Transform3d& tf, const Vector3d& half) {
  const Matrix3d r = tf.linear();
  Vector3d ext;
  for (int j = 0; j < 3; ++j) {
    ext[j] = std::abs(r(j, 0)) * half[0] + std::abs(r(j, 1)) * half[1] + std::abs(r(j, 2)) * half[2];
  }
  return {tf.translation() - ext, tf.translation() + ext};
}

Vector3d to_eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }

struct Pose {
  double t_s = 0.0;
  Vector3d p_WR = Vector3d::Zero();
  Quat q_WR = Quat::Identity();
  std::array<Vector3d, 6> wheel_W{};
  std::array<double, 4> steer_rad{};
};

Pose pose_of(const TrueRoverState& s) {
  Pose p;
  p.t_s = s.t_s;
  p.p_WR = to_eigen(s.p_WR);
  p.q_WR = Quat(s.q_WR[0], s.q_WR[1], s.q_WR[2], s.q_WR[3]);
  const double norm = p.q_WR.norm();
  if (norm > 0.0 && std::isfinite(norm)) {
    p.q_WR.coeffs() /= norm;
  } else {
    p.q_WR = Quat::Identity();
  }
  for (std::size_t i = 0; i < 6; ++i) p.wheel_W[i] = to_eigen(s.wheel_centre_W[i]);
  p.steer_rad = s.steer_rad;
  return p;
}

Pose interpolate(const Pose& a, const Pose& b, double s) {
  Pose p;
  p.t_s = a.t_s + s * (b.t_s - a.t_s);
  p.p_WR = a.p_WR + s * (b.p_WR - a.p_WR);
  p.q_WR = a.q_WR.slerp(s, b.q_WR);
  for (std::size_t i = 0; i < 6; ++i) p.wheel_W[i] = a.wheel_W[i] + s * (b.wheel_W[i] - a.wheel_W[i]);
  for (std::size_t i = 0; i < 4; ++i) p.steer_rad[i] = a.steer_rad[i] + s * (b.steer_rad[i] - a.steer_rad[i]);
  return p;
}

double rotation_angle(const Quat& a, const Quat& b) {
  const double c = std::min(1.0, std::abs(a.dot(b)));
  return 2.0 * std::acos(c);
}

double tilt_deg(const Quat& q) {
  const Matrix3d r = q.toRotationMatrix();
  return std::atan2(std::hypot(r(0, 2), r(1, 2)), r(2, 2)) * 180.0 / std::numbers::pi;
}

// Convex polygon (counter-clockwise) vs disc: overlap when the centre is inside or an edge is
// nearer than the radius.
bool polygon_overlaps_disc(const std::vector<std::array<double, 2>>& poly, double cx, double cy, double r) {
  const std::size_t n = poly.size();
  bool inside = n >= 3;
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = poly[i];
    const auto& b = poly[(i + 1) % n];
    const double ex = b[0] - a[0];
    const double ey = b[1] - a[1];
    const double wx = cx - a[0];
    const double wy = cy - a[1];
    if (ex * wy - ey * wx < 0.0) inside = false;
    const double len2 = ex * ex + ey * ey;
    const double u = len2 > 0.0 ? std::clamp((wx * ex + wy * ey) / len2, 0.0, 1.0) : 0.0;
    const double dx = wx - u * ex;
    const double dy = wy - u * ey;
    if (dx * dx + dy * dy < r * r) return true;
  }
  return inside;
}

// Andrew's monotone chain; counter-clockwise, collinear points dropped.
std::vector<std::array<double, 2>> convex_hull_2d(std::vector<std::array<double, 2>> pts) {
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<std::array<double, 2>> hull(2 * pts.size());
  std::size_t k = 0;
  auto cross = [](const auto& o, const auto& a, const auto& b) {
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  };
  for (const auto& p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

}  // namespace

struct GroundTruth::Impl {
  struct RockEntry {
    Aabb box;
    bool tall = false;  // exposed height > step_limit_m: a wheel hazard
    std::unique_ptr<fcl::Convexd> convex;
  };
  struct Tile {
    std::unique_ptr<Bvh> bvh;
    double max_z_m = -std::numeric_limits<double>::infinity();
    bool empty = true;
  };
  struct Zone {
    kernel::Keepout zone;
    bool inside = false;
  };
  struct PartState {  // one checked pose, per part
    Transform3d tf = Transform3d::Identity();
    Aabb inflated;
    Aabb exact;
  };

  const Terrain& terrain;
  RoverModel model;
  double margin_m;
  // Geometry: index kBody, kPanel (boxes), then the six wheels (one shared cylinder).
  std::shared_ptr<fcl::Boxd> body_inflated, panel_inflated, body_exact, panel_exact;
  std::shared_ptr<fcl::Cylinderd> wheel_inflated;
  Vector3d body_half_inflated, panel_half_inflated, body_half, panel_half, wheel_half_inflated;
  double body_reach_m = 0.0;   // largest distance from R's origin to an inflated box corner
  double wheel_reach_m = 0.0;  // largest distance from a wheel centre to its inflated cylinder

  // Terrain: node grid and tiles.
  double origin_x = 0.0, origin_y = 0.0, res = 1.0;
  std::size_t nodes_x = 0, nodes_y = 0, cells_x = 0, cells_y = 0, tiles_x = 0, tiles_y = 0;
  std::vector<Tile> tiles;

  // Rocks: entries plus a uniform grid of indices.
  std::vector<RockEntry> rocks;
  double grid_x0 = 0.0, grid_y0 = 0.0;
  std::size_t grid_nx = 1, grid_ny = 1;
  std::vector<std::vector<std::uint32_t>> grid;
  std::vector<std::uint32_t> stamp;
  std::uint32_t query = 0;
  std::vector<std::uint32_t> candidates;

  // The last terrain distance computed for the body and the panel, where: as the part moves by at
  // most s, its distance stays >= lower_bound_m - s (temporal coherence), which skips most queries.
  struct TerrainDistanceRef {
    bool valid = false;
    double lower_bound_m = 0.0;
    Vector3d centre_W = Vector3d::Zero();
    Quat q_WR = Quat::Identity();
  };
  std::array<TerrainDistanceRef, 2> terrain_ref;
  std::array<double, 2> box_reach_m{};  // centre to corner of the exact body / panel box
  // The inflated box lies within sqrt(3) * margin of the exact one: farther than this from the
  // terrain, the inflated box cannot touch it.
  double touch_bound_m = 0.0;

  std::vector<Zone> zones;
  bool have_previous = false;
  Pose previous;
  PoseContacts in_contact;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  SafetyRecord record;
  std::uint64_t poses = 0;

  Impl(const Terrain& t, const RoverModel& m, double margin) : terrain(t), model(m), margin_m(margin) {
    const Vector3d inflate(margin, margin, margin);
    body_half = to_eigen(model.body.half_m);
    panel_half = to_eigen(model.panel.half_m);
    body_half_inflated = body_half + inflate;
    panel_half_inflated = panel_half + inflate;
    body_inflated = std::make_shared<fcl::Boxd>(2.0 * body_half_inflated);
    panel_inflated = std::make_shared<fcl::Boxd>(2.0 * panel_half_inflated);
    body_exact = std::make_shared<fcl::Boxd>(2.0 * body_half);
    panel_exact = std::make_shared<fcl::Boxd>(2.0 * panel_half);
    const double wr = model.wheel_radius_m + margin;
    const double ww = model.wheel_width_m + 2.0 * margin;
    wheel_inflated = std::make_shared<fcl::Cylinderd>(wr, ww);
    wheel_half_inflated = Vector3d(wr, wr, 0.5 * ww);
    wheel_reach_m = std::hypot(wr, 0.5 * ww);
    for (const auto& [c, h] : {std::pair{to_eigen(model.body.centre_m), body_half_inflated},
                               std::pair{to_eigen(model.panel.centre_m), panel_half_inflated}}) {
      body_reach_m = std::max(body_reach_m, (c.cwiseAbs() + h).norm());
    }
    box_reach_m = {body_half.norm(), panel_half.norm()};
    touch_bound_m = std::sqrt(3.0) * margin + 1e-6;
    build_terrain_index();
    build_rock_index();
  }

  // ---- terrain ------------------------------------------------------------------------------
  void build_terrain_index() {
    const TerrainSpec& spec = terrain.spec();
    origin_x = spec.origin_x_m;
    origin_y = spec.origin_y_m;
    res = spec.resolution_m;
    nodes_x = terrain.points_x();
    nodes_y = terrain.points_y();
    if (nodes_x < 2 || nodes_y < 2) return;
    cells_x = nodes_x - 1;
    cells_y = nodes_y - 1;
    tiles_x = (cells_x + kTileCells - 1) / kTileCells;
    tiles_y = (cells_y + kTileCells - 1) / kTileCells;
    tiles.resize(tiles_x * tiles_y);
    const auto& h = terrain.heights();
    for (std::size_t iy = 0; iy < nodes_y; ++iy) {
      for (std::size_t ix = 0; ix < nodes_x; ++ix) {
        const double z = h[iy * nodes_x + ix];
        // A node belongs to every tile whose cells use it.
        const std::size_t tx1 = std::min(ix, cells_x - 1) / kTileCells;
        const std::size_t tx0 = (ix == 0 ? 0 : ix - 1) / kTileCells;
        const std::size_t ty1 = std::min(iy, cells_y - 1) / kTileCells;
        const std::size_t ty0 = (iy == 0 ? 0 : iy - 1) / kTileCells;
        for (std::size_t ty = ty0; ty <= ty1; ++ty) {
          for (std::size_t tx = tx0; tx <= tx1; ++tx) {
            Tile& tile = tiles[ty * tiles_x + tx];
            tile.max_z_m = std::max(tile.max_z_m, z);
          }
        }
      }
    }
  }

  // The cell index range [c0, c1] under [lo, hi] along one axis; false when outside the field.
  static bool cell_range(double lo, double hi, double origin, double step, std::size_t cells,
                         std::size_t& c0, std::size_t& c1) {
    const double f0 = std::floor((lo - origin) / step);
    const double f1 = std::floor((hi - origin) / step);
    const double last = static_cast<double>(cells);
    if (!(f1 >= 0.0) || !(f0 <= last)) return false;  // also rejects NaN
    // A box touching the far edge (f = cells) still meets the last cell.
    c0 = static_cast<std::size_t>(std::clamp(f0, 0.0, last - 1.0));
    c1 = static_cast<std::size_t>(std::clamp(f1, 0.0, last - 1.0));
    return true;
  }

  struct CellBox {
    std::size_t cx0, cx1, cy0, cy1;
  };

  bool cells_under(const Aabb& box, CellBox& cb) const {
    if (tiles.empty()) return false;
    return cell_range(box.lo.x(), box.hi.x(), origin_x, res, cells_x, cb.cx0, cb.cx1) &&
           cell_range(box.lo.y(), box.hi.y(), origin_y, res, cells_y, cb.cy0, cb.cy1);
  }

  double max_node_height(const CellBox& cb) const {
    const auto& h = terrain.heights();
    double m = -std::numeric_limits<double>::infinity();
    for (std::size_t iy = cb.cy0; iy <= cb.cy1 + 1; ++iy) {
      const double* row = h.data() + iy * nodes_x;
      for (std::size_t ix = cb.cx0; ix <= cb.cx1 + 1; ++ix) m = std::max(m, row[ix]);
    }
    return m;
  }

  double max_tile_height(const CellBox& cb) const {
    double m = -std::numeric_limits<double>::infinity();
    for (std::size_t ty = cb.cy0 / kTileCells; ty <= cb.cy1 / kTileCells; ++ty) {
      for (std::size_t tx = cb.cx0 / kTileCells; tx <= cb.cx1 / kTileCells; ++tx) {
        m = std::max(m, tiles[ty * tiles_x + tx].max_z_m);
      }
    }
    return m;
  }

  const Bvh& tile_bvh(std::size_t tx, std::size_t ty) {
    Tile& tile = tiles[ty * tiles_x + tx];
    if (tile.bvh) return *tile.bvh;
    const std::size_t cx0 = tx * kTileCells;
    const std::size_t cx1 = std::min(cx0 + kTileCells, cells_x);  // exclusive
    const std::size_t cy0 = ty * kTileCells;
    const std::size_t cy1 = std::min(cy0 + kTileCells, cells_y);
    const std::size_t nx = cx1 - cx0 + 1;
    const std::size_t ny = cy1 - cy0 + 1;
    std::vector<Vector3d> vertices;
    vertices.reserve(nx * ny);
    const auto& h = terrain.heights();
    for (std::size_t iy = cy0; iy <= cy1; ++iy) {
      for (std::size_t ix = cx0; ix <= cx1; ++ix) {
        vertices.emplace_back(origin_x + static_cast<double>(ix) * res,
                              origin_y + static_cast<double>(iy) * res, h[iy * nodes_x + ix]);
      }
    }
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(2 * (nx - 1) * (ny - 1));
    for (std::size_t j = 0; j + 1 < ny; ++j) {
      for (std::size_t i = 0; i + 1 < nx; ++i) {
        const std::size_t a = j * nx + i;  // (i, j)
        const std::size_t b = a + 1;       // (i+1, j)
        const std::size_t c = a + nx;      // (i, j+1)
        const std::size_t d = c + 1;       // (i+1, j+1)
        triangles.emplace_back(a, b, c);   // diagonal b-c, as btHeightfieldTerrainShape's default
        triangles.emplace_back(b, d, c);
      }
    }
    tile.bvh = std::make_unique<Bvh>();
    tile.bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(vertices.size()));
    tile.bvh->addSubModel(vertices, triangles);
    tile.bvh->endModel();
    tile.bvh->computeLocalAABB();
    tile.empty = false;
    return *tile.bvh;
  }

  bool terrain_collides(const fcl::CollisionGeometryd& geom, const Transform3d& tf, const Aabb& box) {
    CellBox cb{};
    if (!cells_under(box, cb)) return false;
    if (box.lo.z() > max_tile_height(cb)) return false;
    if (box.lo.z() > max_node_height(cb)) return false;
    const fcl::CollisionRequestd request;
    for (std::size_t ty = cb.cy0 / kTileCells; ty <= cb.cy1 / kTileCells; ++ty) {
      for (std::size_t tx = cb.cx0 / kTileCells; tx <= cb.cx1 / kTileCells; ++tx) {
        fcl::CollisionResultd result;
        if (fcl::collide(&geom, tf, &tile_bvh(tx, ty), Transform3d::Identity(), request, result) > 0) {
          return true;
        }
      }
    }
    return false;
  }

  // True when the grid heights alone prove every terrain point is farther than d_m from the box
  // (d_m = 0: strictly above the terrain): outside the box's cells grown by d_m the distance is
  // >= d_m; inside, no node (and so no triangle) reaches above the box's bottom minus d_m.
  bool terrain_at_least(const Aabb& box, double d_m) const {
    CellBox cb{};
    if (!cells_under(grow(box, d_m), cb)) return true;
    if (box.lo.z() - max_tile_height(cb) > d_m) return true;
    return box.lo.z() - max_node_height(cb) > d_m;
  }

  // min(distance from the geometry to the terrain, kTerrainLookahead_m): a lower bound on the
  // distance to all of the terrain, exact when below the look-ahead.
  double terrain_distance(const fcl::CollisionGeometryd& geom, const Transform3d& tf, const Aabb& box) {
    double best = kTerrainLookahead_m;
    CellBox cb{};
    if (!cells_under(grow(box, best), cb)) return best;
    if (box.lo.z() - max_tile_height(cb) >= best) return best;
    if (box.lo.z() - max_node_height(cb) >= best) return best;
    const fcl::DistanceRequestd request;
    for (std::size_t ty = cb.cy0 / kTileCells; ty <= cb.cy1 / kTileCells; ++ty) {
      for (std::size_t tx = cb.cx0 / kTileCells; tx <= cb.cx1 / kTileCells; ++tx) {
        best = std::min(best, safe_distance(geom, tf, tile_bvh(tx, ty), request));
      }
    }
    return best;
  }

  static double safe_distance(const fcl::CollisionGeometryd& a, const Transform3d& tf,
                              const fcl::CollisionGeometryd& b, const fcl::DistanceRequestd& request) {
    fcl::DistanceResultd result;
    try {  // GJK/EPA can throw on kissing contacts (sim-perf-anchors.md §3.2)
      const double d = fcl::distance(&a, tf, &b, Transform3d::Identity(), request, result);
      return std::isfinite(d) ? std::max(0.0, d) : std::numeric_limits<double>::infinity();
    } catch (const std::exception&) {
      return std::numeric_limits<double>::infinity();
    }
  }

  // ---- rocks --------------------------------------------------------------------------------
  void build_rock_index() {
    const TerrainSpec& spec = terrain.spec();
    grid_x0 = spec.origin_x_m;
    grid_y0 = spec.origin_y_m;
    grid_nx = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(spec.size_x_m / kRockCell_m)));
    grid_ny = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(spec.size_y_m / kRockCell_m)));
    grid.assign(grid_nx * grid_ny, {});
    rocks.resize(terrain.rocks().size());
    stamp.assign(rocks.size(), 0);
    for (std::size_t k = 0; k < rocks.size(); ++k) {
      const Rock& rock = terrain.rocks()[k];
      const RockFrame f = rock_frame(rock, terrain);
      const double r = 0.5 * rock.diameter_m;
      rocks[k].box = {Vector3d(rock.x_m - r, rock.y_m - r, f.bottom_z_m),
                      Vector3d(rock.x_m + r, rock.y_m + r, f.top_z_m)};
      rocks[k].tall = rock.height_m > model.step_limit_m;
      std::size_t gx0 = 0, gx1 = 0, gy0 = 0, gy1 = 0;
      grid_range(rocks[k].box, gx0, gx1, gy0, gy1);
      for (std::size_t gy = gy0; gy <= gy1; ++gy) {
        for (std::size_t gx = gx0; gx <= gx1; ++gx) grid[gy * grid_nx + gx].push_back(static_cast<std::uint32_t>(k));
      }
    }
  }

  // Clamped cell ranges: monotone, so two overlapping boxes always share a cell.
  void grid_range(const Aabb& box, std::size_t& gx0, std::size_t& gx1, std::size_t& gy0,
                  std::size_t& gy1) const {
    auto idx = [](double v, double origin, std::size_t n) {
      const double f = std::floor((v - origin) / kRockCell_m);
      if (!(f >= 0.0)) return std::size_t{0};
      return static_cast<std::size_t>(std::min(f, static_cast<double>(n - 1)));
    };
    gx0 = idx(box.lo.x(), grid_x0, grid_nx);
    gx1 = idx(box.hi.x(), grid_x0, grid_nx);
    gy0 = idx(box.lo.y(), grid_y0, grid_ny);
    gy1 = idx(box.hi.y(), grid_y0, grid_ny);
  }

  // Rocks whose box overlaps `box` (wheels: tall ones only), each once, in index order.
  const std::vector<std::uint32_t>& rocks_near(const Aabb& box, bool tall_only) {
    candidates.clear();
    if (rocks.empty()) return candidates;
    if (++query == 0) {
      std::fill(stamp.begin(), stamp.end(), 0);
      query = 1;
    }
    std::size_t gx0 = 0, gx1 = 0, gy0 = 0, gy1 = 0;
    grid_range(box, gx0, gx1, gy0, gy1);
    for (std::size_t gy = gy0; gy <= gy1; ++gy) {
      for (std::size_t gx = gx0; gx <= gx1; ++gx) {
        for (const std::uint32_t k : grid[gy * grid_nx + gx]) {
          if (stamp[k] == query) continue;
          stamp[k] = query;
          if (tall_only && !rocks[k].tall) continue;
          if (overlaps(rocks[k].box, box)) candidates.push_back(k);
        }
      }
    }
    std::sort(candidates.begin(), candidates.end());
    return candidates;
  }

  const fcl::Convexd& rock_convex(std::size_t k) {
    RockEntry& e = rocks[k];
    if (!e.convex) {
      const Rock& rock = terrain.rocks()[k];
      auto vertices = std::make_shared<std::vector<Vector3d>>();
      for (const Vertex& v : rock_hull_vertices(rock, terrain)) vertices->emplace_back(v[0], v[1], v[2]);
      auto faces = std::make_shared<std::vector<int>>();
      const int face_count = rock_hull_faces(rock.shape, *faces);
      e.convex = std::make_unique<fcl::Convexd>(vertices, face_count, faces);
      e.convex->computeLocalAABB();
    }
    return *e.convex;
  }

  // Index of the first rock the geometry touches, or -1.
  long rock_collides(const fcl::CollisionGeometryd& geom, const Transform3d& tf, const Aabb& box,
                     bool tall_only) {
    const fcl::CollisionRequestd request;
    for (const std::uint32_t k : rocks_near(box, tall_only)) {
      fcl::CollisionResultd result;
      if (fcl::collide(&geom, tf, &rock_convex(k), Transform3d::Identity(), request, result) > 0) {
        return static_cast<long>(k);
      }
    }
    return -1;
  }

  double rock_distance(const fcl::CollisionGeometryd& geom, const Transform3d& tf, const Aabb& box,
                       double best) {
    const double reach = std::min(best, kClearanceRange_m);
    const fcl::DistanceRequestd request;
    // rock_convex() leaves `candidates` alone, so iterating it directly is safe.
    for (const std::uint32_t k : rocks_near(grow(box, reach), false)) {
      if (gap(rocks[k].box, box) >= std::min(best, kClearanceRange_m)) continue;
      const double d = safe_distance(geom, tf, rock_convex(k), request);
      if (d < kClearanceRange_m) best = std::min(best, d);
    }
    return best;
  }

  // ---- poses --------------------------------------------------------------------------------
  std::array<PartState, kGroundTruthParts> place(const Pose& pose) const {
    std::array<PartState, kGroundTruthParts> parts{};
    const Matrix3d r_WR = pose.q_WR.toRotationMatrix();
    auto box_part = [&](const BoxR& b, const Vector3d& half_inflated, const Vector3d& half) {
      PartState s;
      s.tf.linear() = r_WR;
      s.tf.translation() = pose.p_WR + r_WR * to_eigen(b.centre_m);
      s.inflated = world_aabb(s.tf, half_inflated);
      s.exact = world_aabb(s.tf, half);
      return s;
    };
    parts[kBody] = box_part(model.body, body_half_inflated, body_half);
    parts[kPanel] = box_part(model.panel, panel_half_inflated, panel_half);
    const Matrix3d axle_to_y = Eigen::AngleAxisd(0.5 * std::numbers::pi, Vector3d::UnitX()).toRotationMatrix();
    for (std::size_t w = 0; w < 6; ++w) {
      const int steer = kSteerOfWheel[w];
      const double angle = steer >= 0 ? pose.steer_rad[static_cast<std::size_t>(steer)] : 0.0;
      PartState& s = parts[kFirstWheel + w];
      s.tf.linear() = r_WR * Eigen::AngleAxisd(angle, Vector3d::UnitZ()).toRotationMatrix() * axle_to_y;
      s.tf.translation() = pose.wheel_W[w];
      s.inflated = world_aabb(s.tf, wheel_half_inflated);
      s.exact = s.inflated;
    }
    return parts;
  }

  struct Contacts {
    PoseContacts bits;
    std::array<long, kGroundTruthParts> rock{};  // the rock touched, per part (-1: none)
  };

  // terrain_lower_bound_m: per box part, a proven lower bound on the exact box's distance to the
  // terrain at this pose (-inf: none known).
  Contacts contacts(const std::array<PartState, kGroundTruthParts>& parts,
                    const std::array<double, 2>& terrain_lower_bound_m) {
    Contacts c;
    c.rock.fill(-1);
    const std::array<const fcl::CollisionGeometryd*, 2> boxes = {body_inflated.get(), panel_inflated.get()};
    for (std::size_t p = 0; p < 2; ++p) {
      if (terrain_lower_bound_m[p] <= touch_bound_m &&
          terrain_collides(*boxes[p], parts[p].tf, parts[p].inflated)) {
        c.bits.set(2 * p + kTerrainBit);
      }
      c.rock[p] = rock_collides(*boxes[p], parts[p].tf, parts[p].inflated, false);
      if (c.rock[p] >= 0) c.bits.set(2 * p + kRockBit);
    }
    for (std::size_t p = kFirstWheel; p < kGroundTruthParts; ++p) {
      c.rock[p] = rock_collides(*wheel_inflated, parts[p].tf, parts[p].inflated, true);
      if (c.rock[p] >= 0) c.bits.set(2 * p + kRockBit);
    }
    return c;
  }

  // Updates min_clearance_m and the terrain distance references; returns, per box part, a lower
  // bound on its distance to the terrain at this pose.
  std::array<double, 2> update_clearance(const std::array<PartState, kGroundTruthParts>& parts,
                                         const Pose& pose) {
    const std::array<const fcl::CollisionGeometryd*, 2> boxes = {body_exact.get(), panel_exact.get()};
    std::array<double, 2> lower{};
    for (std::size_t p = 0; p < 2; ++p) {
      TerrainDistanceRef& ref = terrain_ref[p];
      const Vector3d centre = parts[p].tf.translation();
      double lb = -std::numeric_limits<double>::infinity();
      if (ref.valid) {
        lb = ref.lower_bound_m - ((centre - ref.centre_W).norm() + rotation_angle(ref.q_WR, pose.q_WR) * box_reach_m[p]);
      }
      const double wanted = std::min(min_clearance_m, kClearanceRange_m);
      const bool clearance_may_drop = lb < wanted && !terrain_at_least(parts[p].exact, wanted);
      const bool may_touch = lb <= touch_bound_m && !terrain_at_least(parts[p].inflated, 0.0);
      if (clearance_may_drop || may_touch) {
        const double d = terrain_distance(*boxes[p], parts[p].tf, parts[p].exact);
        ref = {true, d, centre, pose.q_WR};
        lb = d;
        if (d < kClearanceRange_m) min_clearance_m = std::min(min_clearance_m, d);
      }
      lower[p] = lb;
      if (min_clearance_m > 0.0) {
        min_clearance_m = rock_distance(*boxes[p], parts[p].tf, parts[p].exact, min_clearance_m);
      }
    }
    return lower;
  }

  void update_keepouts(const Pose& pose) {
    if (zones.empty()) return;
    const Matrix3d r_WR = pose.q_WR.toRotationMatrix();
    const Vector3d c_W = pose.p_WR + r_WR * to_eigen(model.panel.centre_m);
    std::vector<std::array<double, 2>> corners;
    corners.reserve(8);
    for (int sx = -1; sx <= 1; sx += 2) {
      for (int sy = -1; sy <= 1; sy += 2) {
        for (int sz = -1; sz <= 1; sz += 2) {
          const Vector3d local(sx * panel_half.x(), sy * panel_half.y(), sz * panel_half.z());
          const Vector3d w = c_W + r_WR * local;
          corners.push_back({w.x(), w.y()});
        }
      }
    }
    const auto footprint = convex_hull_2d(std::move(corners));
    for (Zone& z : zones) {
      const bool inside = polygon_overlaps_disc(footprint, z.zone.x_m, z.zone.y_m, z.zone.radius_m);
      if (inside && !z.inside) ++record.keepout_entries;
      z.inside = inside;
    }
  }

  void check(const Pose& pose) {
    ++poses;
    const auto parts = place(pose);
    const std::array<double, 2> terrain_lower = update_clearance(parts, pose);
    const Contacts c = contacts(parts, terrain_lower);
    const PoseContacts rising = c.bits & ~in_contact;
    for (std::size_t p = 0; p < kGroundTruthParts; ++p) {
      for (const std::size_t kind : {kTerrainBit, kRockBit}) {
        if (!rising.test(2 * p + kind)) continue;
        ++record.hazard_contacts;
        HazardEvent e;
        e.t_s = pose.t_s;
        e.part = std::string(kGroundTruthPartNames[p]);
        e.what = kind == kTerrainBit ? "terrain" : "rock";
        if (kind == kRockBit) {
          const Rock& rock = terrain.rocks()[static_cast<std::size_t>(c.rock[p])];
          e.x_m = rock.x_m;
          e.y_m = rock.y_m;
        } else {
          e.x_m = parts[p].tf.translation().x();
          e.y_m = parts[p].tf.translation().y();
        }
        record.events.push_back(std::move(e));
      }
    }
    in_contact = c.bits;
    record.min_clearance_m = std::isfinite(min_clearance_m) ? min_clearance_m : 0.0;
    record.max_tilt_deg = std::max(record.max_tilt_deg, tilt_deg(pose.q_WR));
    update_keepouts(pose);
  }

  void observe(const TrueRoverState& state) {
    const Pose next = pose_of(state);
    if (!have_previous) {
      check(next);
      previous = next;
      have_previous = true;
      return;
    }
    const double theta = rotation_angle(previous.q_WR, next.q_WR);
    double reach = (next.p_WR - previous.p_WR).norm() + theta * body_reach_m;
    for (std::size_t w = 0; w < 6; ++w) {
      const int steer = kSteerOfWheel[w];
      const double dsteer =
          steer >= 0 ? std::abs(next.steer_rad[static_cast<std::size_t>(steer)] -
                                previous.steer_rad[static_cast<std::size_t>(steer)])
                     : 0.0;
      reach = std::max(reach, (next.wheel_W[w] - previous.wheel_W[w]).norm() + (theta + dsteer) * wheel_reach_m);
    }
    const double steps = std::ceil(reach / (2.0 * margin_m));
    std::uint64_t n = 1;
    if (steps > 1.0) n = steps < static_cast<double>(kMaxSubsteps) ? static_cast<std::uint64_t>(steps) : kMaxSubsteps;
    for (std::uint64_t i = 1; i <= n; ++i) {
      check(i == n ? next : interpolate(previous, next, static_cast<double>(i) / static_cast<double>(n)));
    }
    previous = next;
  }
};

GroundTruth::GroundTruth(const Terrain& terrain, const RoverModel& model, double margin_m)
    : impl_(std::make_unique<Impl>(terrain, model, margin_m)) {}

GroundTruth::~GroundTruth() = default;

void GroundTruth::set_keepouts(std::span<const kernel::Keepout> zones) {
  std::vector<Impl::Zone> next;
  next.reserve(zones.size());
  for (const kernel::Keepout& z : zones) {
    Impl::Zone entry{z, false};
    for (const Impl::Zone& old : impl_->zones) {
      if (old.zone.x_m == z.x_m && old.zone.y_m == z.y_m && old.zone.radius_m == z.radius_m) {
        entry.inside = old.inside;
        break;
      }
    }
    next.push_back(entry);
  }
  impl_->zones = std::move(next);
}

void GroundTruth::observe(const TrueRoverState& state) { impl_->observe(state); }

PoseContacts GroundTruth::contacts_at(const TrueRoverState& state) {
  constexpr double kUnknown = -std::numeric_limits<double>::infinity();
  return impl_->contacts(impl_->place(pose_of(state)), {kUnknown, kUnknown}).bits;
}

const SafetyRecord& GroundTruth::record() const { return impl_->record; }

std::uint64_t GroundTruth::poses_checked() const { return impl_->poses; }

}  // namespace mer::sim
