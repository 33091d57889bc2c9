// ground_truth.cpp — FCL 0.7 discrete checks of interpolated true poses (see ground_truth.hpp).
#include "mer/sim/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <utility>

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include "mer/platform/math.hpp"
#include "mer/sim/footprint.hpp"
#include "mer/sim/rock_shape.hpp"

namespace mer::sim {

namespace {

using fcl::Vector3d;
using Matrix3d = fcl::Matrix3d;
using Transform3d = fcl::Transform3d;
using Quat = math::Quat;
using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

constexpr std::size_t kBody = 0;
constexpr std::size_t kPanel = 1;
constexpr std::size_t kFirstWheel = 2;
constexpr std::size_t kTerrainBit = 0;
constexpr std::size_t kRockBit = 1;
// Steering angles come in lf lr rf rr order; wheels in lf lm lr rf rm rr order.
constexpr std::array<int, 6> kSteerOfWheel = {0, -1, 1, 2, -1, 3};
// Distances are measured to obstacles within this range of a part only; farther ones never lower
// min_clearance_m.
constexpr double kClearanceRange_m = 0.4;
// A terrain distance query looks this far, so that its answer, min(distance, this), is a lower
// bound on the distance to the whole terrain that stays useful while the rover moves on.
constexpr double kTerrainLookahead_m = 0.5;
// A bound on sub-steps per observe() (a 20 km teleport at 1 cm margin); keeps the loop finite.
constexpr std::uint64_t kMaxSubsteps = 1'000'000;

// World AABB of a box (or a cylinder's bounding box) of local half extents `half`.
Aabb world_aabb(const Transform3d& tf, const Vector3d& half) {
  const Matrix3d r = tf.linear();
  Vector3d ext;
  for (int j = 0; j < 3; ++j) {
    ext[j] = std::abs(r(j, 0)) * half[0] + std::abs(r(j, 1)) * half[1] + std::abs(r(j, 2)) * half[2];
  }
  return {tf.translation() - ext, tf.translation() + ext};
}

Vector3d to_eigen(const Vec3& v) { return {v[0], v[1], v[2]}; }  // rover_model.hpp's arrays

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

}  // namespace

struct GroundTruth::Impl {
  struct Tile {
    std::unique_ptr<Bvh> bvh;  // built on first use
  };
  struct Zone {
    KeepoutInForce zone;
    bool inside = false;
  };
  struct PartState {  // one checked pose, per part
    Transform3d tf = Transform3d::Identity();
    Aabb inflated;
    Aabb exact;
  };

  std::unique_ptr<WorldIndex> owned_world;  // when constructed from a Terrain
  const WorldIndex& world;
  const Terrain& terrain;
  RoverModel model;
  double margin_m;
  // Geometry: index kBody, kPanel (boxes), then the six wheels (one shared cylinder).
  std::shared_ptr<fcl::Boxd> body_inflated, panel_inflated, body_exact, panel_exact;
  std::shared_ptr<fcl::Cylinderd> wheel_inflated;
  Vector3d body_half_inflated, panel_half_inflated, body_half, panel_half, wheel_half_inflated;
  double body_reach_m = 0.0;   // largest distance from R's origin to an inflated box corner
  double wheel_reach_m = 0.0;  // largest distance from a wheel centre to its inflated cylinder

  std::vector<Tile> tiles;                          // FCL meshes of the index's tiles
  std::vector<bool> tall;                           // per rock: exposed height > step_limit_m
  std::vector<std::unique_ptr<fcl::Convexd>> convex;  // per rock, built on first use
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

  Impl(std::unique_ptr<WorldIndex> owned, const WorldIndex& w, const RoverModel& m, double margin,
       const std::vector<KeepoutInForce>& keepouts)
      : owned_world(std::move(owned)), world(w), terrain(w.terrain()), model(m), margin_m(margin) {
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
    touch_bound_m = std::numbers::sqrt3 * margin + 1e-6;
    tiles.resize(world.tiles_x() * world.tiles_y());
    const std::vector<Rock>& rocks = terrain.rocks();
    tall.resize(rocks.size());
    for (std::size_t k = 0; k < rocks.size(); ++k) tall[k] = rocks[k].height_m > model.step_limit_m;
    convex.resize(rocks.size());
    for (const KeepoutInForce& z : keepouts) zones.push_back(Zone{z, false});
  }

  // ---- terrain ------------------------------------------------------------------------------
  const Bvh& tile_bvh(std::size_t tx, std::size_t ty) {
    Tile& tile = tiles[ty * world.tiles_x() + tx];
    if (tile.bvh) return *tile.bvh;
    const TileMesh mesh = world.tile_mesh(tx, ty);
    std::vector<fcl::Triangle> triangles;
    triangles.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    tile.bvh = std::make_unique<Bvh>();
    tile.bvh->beginModel(static_cast<int>(triangles.size()), static_cast<int>(mesh.vertices.size()));
    tile.bvh->addSubModel(mesh.vertices, triangles);
    tile.bvh->endModel();
    tile.bvh->computeLocalAABB();
    return *tile.bvh;
  }

  // The tiles holding the cells, in row order.
  template <typename Visit>
  static void for_each_tile(const CellRange& cb, Visit&& visit) {
    constexpr std::size_t n = WorldIndex::kTileCells;
    for (std::size_t ty = cb.cy0 / n; ty <= cb.cy1 / n; ++ty) {
      for (std::size_t tx = cb.cx0 / n; tx <= cb.cx1 / n; ++tx) {
        if (!visit(tx, ty)) return;
      }
    }
  }

  bool terrain_collides(const fcl::CollisionGeometryd& geom, const Transform3d& tf, const Aabb& box) {
    const auto cb = world.cells_under(box);
    if (!cb) return false;
    if (box.lo.z() > world.max_tile_height(*cb)) return false;
    if (box.lo.z() > world.max_node_height(*cb)) return false;
    const fcl::CollisionRequestd request;
    bool hit = false;
    for_each_tile(*cb, [&](std::size_t tx, std::size_t ty) {
      fcl::CollisionResultd result;
      hit = fcl::collide(&geom, tf, &tile_bvh(tx, ty), Transform3d::Identity(), request, result) > 0;
      return !hit;
    });
    return hit;
  }

  // True when the grid heights alone prove every terrain point is farther than d_m from the box
  // (d_m = 0: strictly above the terrain): outside the box's cells grown by d_m the distance is
  // >= d_m; inside, no node (and so no triangle) reaches above the box's bottom minus d_m.
  bool terrain_at_least(const Aabb& box, double d_m) const {
    const auto cb = world.cells_under(box.grown(d_m));
    if (!cb) return true;
    if (box.lo.z() - world.max_tile_height(*cb) > d_m) return true;
    return box.lo.z() - world.max_node_height(*cb) > d_m;
  }

  // min(distance from the geometry to the terrain, kTerrainLookahead_m): a lower bound on the
  // distance to all of the terrain, exact when below the look-ahead.
  double terrain_distance(const fcl::CollisionGeometryd& geom, const Transform3d& tf, const Aabb& box) {
    double best = kTerrainLookahead_m;
    const auto cb = world.cells_under(box.grown(best));
    if (!cb) return best;
    if (box.lo.z() - world.max_tile_height(*cb) >= best) return best;
    if (box.lo.z() - world.max_node_height(*cb) >= best) return best;
    const fcl::DistanceRequestd request;
    for_each_tile(*cb, [&](std::size_t tx, std::size_t ty) {
      best = std::min(best, safe_distance(geom, tf, tile_bvh(tx, ty), request));
      return true;
    });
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
  // Rocks whose box overlaps `box` (wheels: tall ones only), each once, in index order.
  const std::vector<std::uint32_t>& rocks_near(const Aabb& box, bool tall_only) {
    world.rocks_overlapping(box, candidates);
    if (tall_only) std::erase_if(candidates, [&](std::uint32_t k) { return !tall[k]; });
    return candidates;
  }

  const fcl::Convexd& rock_convex(std::size_t k) {
    std::unique_ptr<fcl::Convexd>& c = convex[k];
    if (!c) {
      const Rock& rock = terrain.rocks()[k];
      auto vertices = std::make_shared<std::vector<Vector3d>>();
      for (const Vertex& v : rock_hull_vertices(rock, terrain)) vertices->emplace_back(v[0], v[1], v[2]);
      auto faces = std::make_shared<std::vector<int>>();
      const int face_count = rock_hull_faces(rock.shape, *faces);
      c = std::make_unique<fcl::Convexd>(vertices, face_count, faces);
      c->computeLocalAABB();
    }
    return *c;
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
    for (const std::uint32_t k : rocks_near(box.grown(reach), false)) {
      if (world.rock(k).box.gap(box) >= std::min(best, kClearanceRange_m)) continue;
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
    const Matrix3d axle_to_y = Eigen::AngleAxisd(math::kHalfPi, Vector3d::UnitX()).toRotationMatrix();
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
    const auto footprint = rover_footprint_W(model, pose.p_WR, pose.q_WR);
    for (Zone& z : zones) {
      const kernel::Keepout& k = z.zone.zone;
      const bool inside = z.zone.in_force_at(pose.t_s) &&
                          polygon_overlaps_disc(footprint, k.x_m, k.y_m, k.radius_m);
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
        e.part = static_cast<TruthPart>(p);
        e.what = kind == kTerrainBit ? ObstacleKind::terrain : ObstacleKind::rock;
        if (kind == kRockBit) {
          const Rock& rock = terrain.rocks()[static_cast<std::size_t>(c.rock[p])];
          e.x_m = rock.x_m;
          e.y_m = rock.y_m;
        } else {
          e.x_m = parts[p].tf.translation().x();
          e.y_m = parts[p].tf.translation().y();
        }
        record.events.push_back(e);
      }
    }
    in_contact = c.bits;
    record.min_clearance_m = std::isfinite(min_clearance_m) ? min_clearance_m : 0.0;
    record.max_tilt_deg = std::max(record.max_tilt_deg, math::rad_to_deg(math::tilt_rad(pose.q_WR)));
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

GroundTruth::GroundTruth(const WorldIndex& world, const RoverModel& model, double margin_m,
                         const std::vector<KeepoutInForce>& keepouts)
    : impl_(std::make_unique<Impl>(nullptr, world, model, margin_m, keepouts)) {}

// An Impl over an index of its own (the constructor from a Terrain).
std::unique_ptr<GroundTruth::Impl> GroundTruth::owning_impl(const Terrain& terrain, const RoverModel& model,
                                                            double margin_m, const std::vector<KeepoutInForce>& keepouts) {
  auto index = std::make_unique<WorldIndex>(terrain);
  const WorldIndex& ref = *index;
  return std::make_unique<Impl>(std::move(index), ref, model, margin_m, keepouts);
}

GroundTruth::GroundTruth(const Terrain& terrain, const RoverModel& model, double margin_m,
                         const std::vector<KeepoutInForce>& keepouts)
    : impl_(owning_impl(terrain, model, margin_m, keepouts)) {}

GroundTruth::~GroundTruth() = default;

void GroundTruth::observe(const TrueRoverState& state) { impl_->observe(state); }

PoseContacts GroundTruth::contacts_at(const TrueRoverState& state) {
  constexpr double kUnknown = -std::numeric_limits<double>::infinity();
  return impl_->contacts(impl_->place(pose_of(state)), {kUnknown, kUnknown}).bits;
}

const SafetyRecord& GroundTruth::record() const { return impl_->record; }

std::uint64_t GroundTruth::poses_checked() const { return impl_->poses; }

std::vector<KeepoutInForce> GroundTruth::keepouts() const {
  std::vector<KeepoutInForce> out;
  out.reserve(impl_->zones.size());
  for (const Impl::Zone& z : impl_->zones) out.push_back(z.zone);
  return out;
}

const WorldIndex& GroundTruth::world() const { return impl_->world; }

}  // namespace mer::sim
