// world_index_test.cpp — the shared world index (sim/include/mer/sim/world_index.hpp) against
// brute force: tile bounds and meshes over every node, cell ranges and height bounds, rocks
// overlapping a box or a disc over every rock, the 2-D grid walk over every cell a segment
// crosses, and the rocks along a ray's ground track.
#include "mer/sim/world_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace mer::sim {
namespace {

Terrain hilly_rocky(double k = 0.1) {
  TerrainSpec spec;
  spec.origin_x_m = -7.0;
  spec.origin_y_m = -4.0;
  spec.size_x_m = 14.3;  // not a whole number of tiles
  spec.size_y_m = 9.1;
  spec.resolution_m = 0.1;
  spec.slope_deg = 4.0;
  spec.slope_direction_deg = 30.0;
  spec.hills = {{2.0, 1.0, 2.5, 0.6}, {-3.0, -2.0, 1.5, -0.3}};
  spec.rocks = GolombekRapp::from_k(k);
  spec.rock_list = {{6.9, 4.9, 1.2, 0.5, false, RockShape::block}};  // over the field's corner
  auto t = generate_terrain(spec, 11);
  EXPECT_TRUE(t.has_value());
  return *t;
}

// A uniform draw in [lo, hi) from the test's seeded engine (the seed is printed on failure).
double uniform(std::mt19937_64& e, double lo, double hi) { return lo + (hi - lo) * draw_uniform01(e); }

TEST(WorldIndex, TileBoundsAreTheExtremesOfTheirNodes) {
  const Terrain t = hilly_rocky();
  const WorldIndex w(t);
  ASSERT_EQ(w.cells_x(), t.points_x() - 1);
  ASSERT_EQ(w.tiles_x(), (w.cells_x() + 7) / 8);
  ASSERT_EQ(w.tiles_y(), (w.cells_y() + 7) / 8);
  for (std::size_t ty = 0; ty < w.tiles_y(); ++ty) {
    for (std::size_t tx = 0; tx < w.tiles_x(); ++tx) {
      const TileBounds b = w.tile(tx, ty);
      double lo = 1e300, hi = -1e300;
      for (std::size_t iy = b.cells.cy0; iy <= b.cells.cy1 + 1; ++iy) {
        for (std::size_t ix = b.cells.cx0; ix <= b.cells.cx1 + 1; ++ix) {
          const double z = t.heights()[iy * t.points_x() + ix];
          lo = std::min(lo, z);
          hi = std::max(hi, z);
        }
      }
      EXPECT_EQ(b.min_z_m, lo) << tx << "," << ty;
      EXPECT_EQ(b.max_z_m, hi) << tx << "," << ty;
      EXPECT_NEAR(b.x1_m - b.x0_m, 0.1 * static_cast<double>(b.cells.cx1 - b.cells.cx0 + 1), 1e-9);
    }
  }
  // The last tile in x is partial (143 cells = 17 tiles of 8 + 7).
  EXPECT_EQ(w.tile(w.tiles_x() - 1, 0).cells.cx1, w.cells_x() - 1);
}

TEST(WorldIndex, TileMeshIsTheGridWithBulletsDiagonal) {
  const Terrain t = hilly_rocky();
  const WorldIndex w(t);
  const TileMesh m = w.tile_mesh(3, 2);
  ASSERT_EQ(m.vertices.size(), 81U);     // 9 x 9 nodes
  ASSERT_EQ(m.triangles.size(), 128U);   // 2 per cell
  for (const math::Vec3& v : m.vertices) EXPECT_NEAR(v.z(), t.height_at(v.x(), v.y()), 1e-12);
  // Cell (0, 0) of the tile: nodes a=(0,0) b=(1,0) c=(0,1) d=(1,1); triangles abc and bdc share
  // the diagonal b-c, both counter-clockwise seen from above.
  EXPECT_EQ(m.triangles[0], (std::array<std::size_t, 3>{0, 1, 9}));
  EXPECT_EQ(m.triangles[1], (std::array<std::size_t, 3>{1, 10, 9}));
  for (const auto& tri : m.triangles) {
    const math::Vec3 n = (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]);
    EXPECT_GT(n.z(), 0.0);
  }
}

TEST(WorldIndex, CellRangesAndHeightBounds) {
  const Terrain t = hilly_rocky();
  const WorldIndex w(t);
  EXPECT_FALSE(w.cells_under(-20.0, -10.0, 0.0, 1.0).has_value());  // off the field
  EXPECT_FALSE(w.cells_under(std::nan(""), 1.0, 0.0, 1.0).has_value());
  const auto all = w.cells_under(-100.0, 100.0, -100.0, 100.0);  // clamped to the whole field
  ASSERT_TRUE(all.has_value());
  EXPECT_EQ(all->cx1, w.cells_x() - 1);
  EXPECT_EQ(all->cy0, 0U);
  const auto edge = w.cells_under(7.3, 7.3, 0.0, 0.0);  // touching the far edge: the last cell
  ASSERT_TRUE(edge.has_value());
  EXPECT_EQ(edge->cx0, w.cells_x() - 1);
  std::mt19937_64 e(2024);
  for (int i = 0; i < 300; ++i) {
    const double x0 = uniform(e, -7.0, 7.0), y0 = uniform(e, -4.0, 5.0);
    const double x1 = x0 + uniform(e, 0.0, 2.0), y1 = y0 + uniform(e, 0.0, 2.0);
    const auto c = w.cells_under(x0, x1, y0, y1);
    ASSERT_TRUE(c.has_value());
    const double nodes = w.max_node_height(*c);
    EXPECT_GE(w.max_tile_height(*c), nodes);
    // No point of the surface over the box lies above the bound.
    for (int k = 0; k < 20; ++k) {
      const double x = uniform(e, x0, std::min(x1, 7.3)), y = uniform(e, y0, std::min(y1, 5.1));
      EXPECT_LE(t.height_at(x, y), nodes + 1e-12) << "seed 2024, draw " << i;
    }
  }
}

TEST(WorldIndex, RocksOverlappingABoxOrADiscEqualABruteForce) {
  const Terrain t = hilly_rocky(0.15);
  const WorldIndex w(t);
  ASSERT_GT(w.rock_count(), 100U);
  std::mt19937_64 e(77);
  std::vector<std::uint32_t> got;
  for (int i = 0; i < 400; ++i) {
    const double x = uniform(e, -8.0, 8.0), y = uniform(e, -5.0, 6.0), z = uniform(e, -0.5, 0.8);
    const Aabb box{{x, y, z}, {x + uniform(e, 0.0, 1.5), y + uniform(e, 0.0, 1.5), z + uniform(e, 0.0, 0.5)}};
    w.rocks_overlapping(box, got);
    std::vector<std::uint32_t> want;
    for (std::size_t k = 0; k < w.rock_count(); ++k) {
      if (w.rock(k).box.overlaps(box)) want.push_back(static_cast<std::uint32_t>(k));
    }
    EXPECT_EQ(got, want) << "seed 77, draw " << i;
    const double r = uniform(e, 0.0, 1.0);
    w.rocks_in_disc(x, y, r, got);
    want.clear();
    for (std::size_t k = 0; k < w.rock_count(); ++k) {
      const Rock& rock = t.rocks()[k];
      if (std::hypot(rock.x_m - x, rock.y_m - y) <= r + 0.5 * rock.diameter_m) want.push_back(static_cast<std::uint32_t>(k));
    }
    EXPECT_EQ(got, want) << "seed 77, draw " << i;
  }
  // A rock's box is its hull's: the disc of its diameter, from the embedded bottom to the top.
  const RockBounds& corner = w.rock(0);
  EXPECT_DOUBLE_EQ(corner.box.hi.x() - corner.box.lo.x(), 1.2);
  EXPECT_DOUBLE_EQ(corner.box.hi.z(), corner.frame.top_z_m);
  EXPECT_LT(corner.box.lo.z(), corner.frame.ground_z_m);
}

// Does the segment p(t), t in [0, t_max], meet the closed square [x0, x0+s] x [y0, y0+s]?
bool segment_meets(const math::Vec3& o, const math::Vec3& d, double t_max, double x0, double y0, double s) {
  double t0 = 0.0, t1 = t_max;
  const std::array<double, 2> lo = {x0, y0}, hi = {x0 + s, y0 + s};
  for (int a = 0; a < 2; ++a) {
    const auto k = static_cast<std::size_t>(a);
    if (d[a] == 0.0) {
      if (o[a] < lo[k] || o[a] > hi[k]) return false;
      continue;
    }
    double ta = (lo[k] - o[a]) / d[a], tb = (hi[k] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1;
}

TEST(WorldIndex, GridWalkVisitsExactlyTheCellsASegmentCrossesInOrder) {
  std::mt19937_64 e(5);
  for (int i = 0; i < 2000; ++i) {
    const math::Vec3 o(uniform(e, -2.0, 12.0), uniform(e, -2.0, 9.0), uniform(e, 0.0, 2.0));
    const double heading = uniform(e, 0.0, math::kTwoPi);
    math::Vec3 d(std::cos(heading), std::sin(heading), uniform(e, -0.5, 0.1));
    if (i % 50 == 0) d = math::Vec3(1.0, 0.0, 0.0);  // axis-aligned rays
    if (i % 50 == 1) d = math::Vec3(0.0, -1.0, -0.2);
    const double t_max = uniform(e, 0.0, 15.0);
    std::vector<std::pair<std::size_t, std::size_t>> visited;
    double last_exit = -1.0;
    WorldIndex::walk_grid(0.0, 0.0, 1.0, 10, 7, o, d, t_max, [&](std::size_t ix, std::size_t iy, double t0, double t1) {
      EXPECT_LE(t0, t1);
      if (last_exit >= 0.0) {
        EXPECT_NEAR(t0, last_exit, 1e-9);  // contiguous, in order
      }
      last_exit = t1;
      visited.emplace_back(ix, iy);
      return true;
    });
    std::set<std::pair<std::size_t, std::size_t>> want;
    for (std::size_t iy = 0; iy < 7; ++iy) {
      for (std::size_t ix = 0; ix < 10; ++ix) {
        if (segment_meets(o, d, t_max, static_cast<double>(ix), static_cast<double>(iy), 1.0)) want.emplace(ix, iy);
      }
    }
    const std::set<std::pair<std::size_t, std::size_t>> got(visited.begin(), visited.end());
    EXPECT_EQ(got.size(), visited.size()) << "a cell visited twice; seed 5, draw " << i;
    // Every visited cell is crossed; every cell crossed through its interior is visited (a cell
    // only touched at a corner or an edge may be skipped).
    for (const auto& c : got) EXPECT_TRUE(want.count(c) == 1) << "seed 5, draw " << i;
    for (const auto& c : want) {
      if (got.count(c) == 1) continue;
      const double x = static_cast<double>(c.first), y = static_cast<double>(c.second);
      EXPECT_FALSE(segment_meets(o, d, t_max, x + 1e-6, y + 1e-6, 1.0 - 2e-6)) << "seed 5, draw " << i;
    }
  }
}

TEST(WorldIndex, GridWalkStopsWhenAskedAndHandlesAVerticalRay) {
  int n = 0;
  WorldIndex::walk_grid(0.0, 0.0, 1.0, 10, 10, {0.5, 0.5, 1.0}, {1.0, 1.0, 0.0}, 20.0,
                        [&](std::size_t, std::size_t, double, double) { return ++n < 3; });
  EXPECT_EQ(n, 3);
  std::vector<std::pair<std::size_t, std::size_t>> cells;
  WorldIndex::walk_grid(0.0, 0.0, 1.0, 10, 10, {3.5, 4.5, 5.0}, {0.0, 0.0, -1.0}, 9.0,
                        [&](std::size_t ix, std::size_t iy, double t0, double t1) {
                          cells.emplace_back(ix, iy);
                          EXPECT_EQ(t0, 0.0);
                          EXPECT_EQ(t1, 9.0);
                          return true;
                        });
  EXPECT_EQ(cells, (std::vector<std::pair<std::size_t, std::size_t>>{{3, 4}}));
}

TEST(WorldIndex, RocksAlongARayIncludeEveryRockItsTrackCrosses) {
  const Terrain t = hilly_rocky(0.15);
  const WorldIndex w(t);
  std::mt19937_64 e(9);
  RockWalkScratch scratch;  // one for all 200 rays: a walk must not forget a rock an earlier walk saw
  for (int i = 0; i < 200; ++i) {
    const math::Vec3 o(uniform(e, -6.5, 6.5), uniform(e, -3.5, 4.5), 1.5);
    const double heading = uniform(e, 0.0, math::kTwoPi);
    const math::Vec3 d(std::cos(heading), std::sin(heading), -0.1);
    const double t_max = 6.0;
    std::set<std::size_t> got;
    w.for_each_rock_along(o, d, t_max, scratch, [&](std::size_t k, double) {
      EXPECT_TRUE(got.insert(k).second) << "rock " << k << " twice";
      return true;
    });
    std::vector<std::size_t> tiles;
    w.for_each_tile_along(o, d, t_max, [&](std::size_t tx, std::size_t ty, double, double) {
      tiles.push_back(ty * w.tiles_x() + tx);
      return true;
    });
    EXPECT_FALSE(tiles.empty());
    for (std::size_t k = 0; k < w.rock_count(); ++k) {
      const Rock& rock = t.rocks()[k];
      // The track's distance to the rock's centre below its radius: the track crosses its disc.
      const math::Vec2 c(rock.x_m - o.x(), rock.y_m - o.y());
      const math::Vec2 u = math::Vec2(d.x(), d.y());
      const double s = std::clamp(c.dot(u) / u.squaredNorm(), 0.0, t_max);
      const math::Vec2 p = s * u;
      const bool inside_field = std::fabs(p.x() + o.x()) < 7.0 && p.y() + o.y() > -4.0 && p.y() + o.y() < 5.1;
      if ((c - p).norm() < 0.5 * rock.diameter_m && inside_field) {
        EXPECT_EQ(got.count(k), 1U) << "rock " << k << " missed; seed 9, draw " << i;
      }
    }
  }
}

}  // namespace
}  // namespace mer::sim
