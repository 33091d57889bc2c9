// rover_physics.cpp — see rover_physics.hpp.
#include "mer/sim/rover_physics.hpp"

#include <BulletCollision/CollisionDispatch/btActivatingCollisionAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btCollisionCreateFunc.h>
#include <BulletCollision/CollisionDispatch/btConvexConvexAlgorithm.h>
#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>
#include "mer/platform/math.hpp"
#include "mer/sim/rock_shape.hpp"

namespace mer::sim {

// The height field as a triangulated grid in the world frame: vertex (ix, iy) at
// (x0 + ix res, y0 + iy res, h[iy nx + ix]); every cell split by the diagonal from (ix, iy+1) to
// (ix+1, iy), as btHeightfieldTerrainShape (flipQuadEdges false) and the FCL ground truth split it.
struct GroundGrid {
  double x0 = 0.0;
  double y0 = 0.0;
  double res = 1.0;
  int nx = 0;
  int ny = 0;
  const double* h = nullptr;
};

namespace {

// Link indices (parents before children, as btMultiBody requires).
constexpr int kRockerL = 0;
constexpr int kRockerR = 1;
constexpr int kBogieL = 2;
constexpr int kBogieR = 3;
constexpr int kUprightLF = 4;
constexpr int kUprightLR = 5;
constexpr int kUprightRF = 6;
constexpr int kUprightRR = 7;
constexpr int kWheel0 = 8;  // wheels lf lm lr rf rm rr = 8..13
constexpr int kLinkCount = 14;

// kernel::Motor index -> link.
constexpr std::array<int, 10> kMotorLink = {8, 9, 10, 11, 12, 13, kUprightLF, kUprightLR, kUprightRF, kUprightRR};
// The suspension joints with hard stops, in stops_ order.
constexpr std::array<int, 4> kSuspension = {kRockerL, kRockerR, kBogieL, kBogieR};

constexpr double kCycle_s = 0.125;
constexpr double kRockTile_m = 4.0;               // edge of the square tiles rocks are grouped into
constexpr double kContactProcessing_m = 0.001;  // wheel contacts farther than this make no solver rows
constexpr double kMaxSlip = 0.95;   // a wheel always keeps 5 % of its rolling
constexpr double kMaxTractionSlip = 0.5;  // beyond it Bullet's Coulomb limit takes over: the wheel spins
constexpr double kMinSlip = -0.5;
constexpr double kSlipMinSpeed_mps = 0.005;  // slower than this along the heading: no travel direction
// Collision filter groups: the rover's parts collide with static things only.
constexpr int kRoverGroup = btBroadphaseProxy::CharacterFilter;
constexpr int kStaticGroup = btBroadphaseProxy::StaticFilter;

btVector3 to_bt(const Vec3& v) { return {v[0], v[1], v[2]}; }
btVector3 mirror_y(const Vec3& v) { return {v[0], -v[1], v[2]}; }

btVector3 box_inertia(double mass_kg, double lx, double ly, double lz) {
  return {mass_kg / 12.0 * (ly * ly + lz * lz), mass_kg / 12.0 * (lx * lx + lz * lz),
          mass_kg / 12.0 * (lx * lx + ly * ly)};
}

void fnv_mix(std::uint64_t& h, double value) {
  std::array<unsigned char, sizeof(double)> bytes{};
  std::memcpy(bytes.data(), &value, sizeof(double));
  for (const unsigned char b : bytes) {
    h ^= b;
    h *= 1099511628211ULL;
  }
}

// One contact between a sphere and a triangle (a, b, c) whose upward normal is n: the triangle's
// closest point p to the sphere centre s (Ericson, Real-Time Collision Detection §5.1.5), the
// contact normal (from the ground into the sphere) and the signed gap |s − p| − r. A centre
// below the triangle's plane is pushed out along n (the ground is one-sided).
struct GroundContact {
  btVector3 point;
  btVector3 normal;
  double gap = 1e300;
};

GroundContact sphere_triangle(const btVector3& s, double r, const btVector3& a, const btVector3& b,
                              const btVector3& c) {
  btVector3 n = (b - a).cross(c - a);
  n.normalize();
  if (n.z() < 0.0) n = -n;
  const btVector3 ab = b - a;
  const btVector3 ac = c - a;
  const btVector3 ap = s - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  btVector3 p;
  if (d1 <= 0.0 && d2 <= 0.0) {
    p = a;
  } else {
    const btVector3 bp = s - b;
    const double d3 = ab.dot(bp);
    const double d4 = ac.dot(bp);
    const btVector3 cp = s - c;
    const double d5 = ab.dot(cp);
    const double d6 = ac.dot(cp);
    const double vc = d1 * d4 - d3 * d2;
    const double vb = d5 * d2 - d1 * d6;
    const double va = d3 * d6 - d5 * d4;
    if (d3 >= 0.0 && d4 <= d3) {
      p = b;
    } else if (d6 >= 0.0 && d5 <= d6) {
      p = c;
    } else if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
      p = a + (d1 / (d1 - d3)) * ab;
    } else if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
      p = a + (d2 / (d2 - d6)) * ac;
    } else if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
      p = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
    } else {
      const double denom = 1.0 / (va + vb + vc);
      p = a + ab * (vb * denom) + ac * (vc * denom);
    }
  }
  GroundContact out;
  const double above = (s - a).dot(n);
  const btVector3 d = s - p;
  const double dist = d.length();
  if (above <= 0.0 || dist < 1e-9) {  // centre on or below the plane: straight out along n
    out.normal = n;
    out.point = s - n * above;
    out.gap = above - r;
  } else {
    out.normal = d / dist;
    out.point = p;
    out.gap = dist - r;
  }
  return out;
}

// The deepest contact of a sphere (centre s, radius r) with the grid, among the triangles of the
// cells under the sphere widened by `reach`.
GroundContact sphere_ground(const GroundGrid& g, const btVector3& s, double r, double reach) {
  const auto cell = [&](double v, double origin, int n) {
    return static_cast<int>(std::clamp(std::floor((v - origin) / g.res), 0.0, static_cast<double>(n - 2)));
  };
  const int x_lo = cell(s.x() - r - reach, g.x0, g.nx);
  const int x_hi = cell(s.x() + r + reach, g.x0, g.nx);
  const int y_lo = cell(s.y() - r - reach, g.y0, g.ny);
  const int y_hi = cell(s.y() + r + reach, g.y0, g.ny);
  const auto vertex = [&](int ix, int iy) {
    return btVector3(g.x0 + ix * g.res, g.y0 + iy * g.res, g.h[static_cast<std::size_t>(iy) * static_cast<std::size_t>(g.nx) + static_cast<std::size_t>(ix)]);
  };
  GroundContact best;
  for (int iy = y_lo; iy <= y_hi; ++iy) {
    for (int ix = x_lo; ix <= x_hi; ++ix) {
      const btVector3 v00 = vertex(ix, iy);
      const btVector3 v10 = vertex(ix + 1, iy);
      const btVector3 v01 = vertex(ix, iy + 1);
      const btVector3 v11 = vertex(ix + 1, iy + 1);
      for (const GroundContact& c : {sphere_triangle(s, r, v00, v01, v10), sphere_triangle(s, r, v10, v01, v11)}) {
        if (c.gap < best.gap) best = c;
      }
    }
  }
  return best;
}

// Bullet's collision algorithm for a sphere wheel against the height field, replaced: the deepest
// contact of sphere_ground(), one point a manifold. Bullet's own (btConvexConcaveCollisionAlgorithm
// feeding every triangle of the sphere's AABB to btSphereTriangleCollisionAlgorithm) found the same
// surface but ~2.8 points a wheel (the neighbouring triangles' edges lie within a millimetre on
// flat ground), each three solver rows whose set-up is an articulated-body solve, and cost 34,000
// instructions a wheel a step; this costs a few thousand. One sphere on a locally planar surface
// has one contact; the height field is smooth (rocks are separate bodies).
class WheelGroundAlgorithm final : public btActivatingCollisionAlgorithm {
 public:
  WheelGroundAlgorithm(const btCollisionAlgorithmConstructionInfo& ci, const btCollisionObjectWrapper* body0,
                       const btCollisionObjectWrapper* body1, bool swapped, const GroundGrid* grid)
      : btActivatingCollisionAlgorithm(ci, body0, body1), swapped_(swapped), grid_(grid) {
    manifold_ = m_dispatcher->getNewManifold(body0->getCollisionObject(), body1->getCollisionObject());
  }
  ~WheelGroundAlgorithm() override {
    if (manifold_ != nullptr) m_dispatcher->releaseManifold(manifold_);
  }
  WheelGroundAlgorithm(const WheelGroundAlgorithm&) = delete;
  WheelGroundAlgorithm& operator=(const WheelGroundAlgorithm&) = delete;

  void processCollision(const btCollisionObjectWrapper* body0, const btCollisionObjectWrapper* body1,
                        const btDispatcherInfo& /*info*/, btManifoldResult* result) override {
    const btCollisionObjectWrapper* wheel = swapped_ ? body1 : body0;
    const auto* sphere = static_cast<const btSphereShape*>(wheel->getCollisionShape());
    const btVector3 s = wheel->getWorldTransform().getOrigin();
    const double r = sphere->getRadius();
    result->setPersistentManifold(manifold_);
    manifold_->clearManifold();
    const double threshold = manifold_->getContactBreakingThreshold();
    const GroundContact c = sphere_ground(*grid_, s, r, threshold);
    if (c.gap >= threshold) return;
    if (swapped_) {
      result->addContactPoint(-c.normal, s - c.normal * r, c.gap);  // normal from B (wheel) to A (ground)
    } else {
      result->addContactPoint(c.normal, c.point, c.gap);
    }
  }
  btScalar calculateTimeOfImpact(btCollisionObject* /*body0*/, btCollisionObject* /*body1*/,
                                 const btDispatcherInfo& /*info*/, btManifoldResult* /*result*/) override {
    return 1.0;
  }
  void getAllContactManifolds(btManifoldArray& manifolds) override {
    if (manifold_ != nullptr) manifolds.push_back(manifold_);
  }

  struct CreateFunc final : public btCollisionAlgorithmCreateFunc {
    const GroundGrid* grid = nullptr;
    btCollisionAlgorithm* CreateCollisionAlgorithm(btCollisionAlgorithmConstructionInfo& ci,
                                                   const btCollisionObjectWrapper* body0,
                                                   const btCollisionObjectWrapper* body1) override {
      return new (ci.m_dispatcher1->allocateCollisionAlgorithm(sizeof(WheelGroundAlgorithm)))
          WheelGroundAlgorithm(ci, body0, body1, m_swapped, grid);
    }
  };

 private:
  btPersistentManifold* manifold_ = nullptr;
  bool swapped_ = false;
  const GroundGrid* grid_ = nullptr;
};
// The dispatcher's pool hands out blocks of the largest default algorithm's size.
static_assert(sizeof(WheelGroundAlgorithm) <= sizeof(btConvexConvexAlgorithm));

}  // namespace

RoverPhysics::RoverPhysics(Terrain terrain, const PhysicsConfig& config)
    : terrain_(std::move(terrain)), config_(config) {}

RoverPhysics::~RoverPhysics() {
  if (world_) {
    if (differential_) world_->removeMultiBodyConstraint(differential_.get());
    for (std::size_t i = 0; i < stops_.size(); ++i) {
      if (stop_active_[i]) world_->removeMultiBodyConstraint(stops_[i].get());
    }
    for (auto& m : motors_) {
      if (m) world_->removeMultiBodyConstraint(m.get());
    }
    for (auto& c : colliders_) world_->removeCollisionObject(c.get());
    for (auto& c : markers_) world_->removeCollisionObject(c.get());
    if (rover_) world_->removeMultiBody(rover_.get());
    for (auto& r : rocks_) world_->removeCollisionObject(r.get());
    if (ground_) world_->removeCollisionObject(ground_.get());
  }
  world_.reset();
}

tl::expected<std::unique_ptr<RoverPhysics>, std::string> RoverPhysics::create(
    const Terrain& terrain, double x_m, double y_m, double heading_rad, const PhysicsConfig& config) {
  if (!(std::isfinite(config.dt_s) && config.dt_s > 0.0 && config.dt_s <= kCycle_s)) {
    return tl::unexpected("sim.dt_s: " + std::to_string(config.dt_s) + " is not in (0, 0.125] s");
  }
  const double steps = kCycle_s / config.dt_s;
  const double steps_rounded = std::round(steps);
  if (std::fabs(steps - steps_rounded) > 1e-9 * steps) {
    return tl::unexpected("sim.dt_s: " + std::to_string(config.dt_s) +
                          " s does not divide the 0.125 s cycle into whole steps");
  }
  if (config.solver_iterations < 1 || config.solver_iterations > 200) {
    return tl::unexpected("sim.solver_iterations: " + std::to_string(config.solver_iterations) +
                          " is not in [1, 200]");
  }
  if (!(std::isfinite(config.friction) && config.friction > 0.0 && config.friction <= 2.0)) {
    return tl::unexpected("sim.friction: " + std::to_string(config.friction) + " is not in (0, 2]");
  }
  if (!(std::isfinite(config.heightfield_m) && config.heightfield_m >= 0.01 && config.heightfield_m <= 0.5)) {
    return tl::unexpected("sim.heightfield_m: " + std::to_string(config.heightfield_m) +
                          " is not in [0.01, 0.5] m");
  }
  if (!(std::isfinite(config.wheel_armature_kgm2) && config.wheel_armature_kgm2 >= 0.0 &&
        std::isfinite(config.steer_armature_kgm2) && config.steer_armature_kgm2 >= 0.0)) {
    return tl::unexpected(std::string("armature inertia must be finite and >= 0"));
  }
  if (!(std::isfinite(config.shear_slip) && config.shear_slip >= 0.0 && config.shear_slip <= 1.0)) {
    return tl::unexpected("sim.shear_slip: " + std::to_string(config.shear_slip) + " is not in [0, 1]");
  }
  if (!(std::isfinite(config.slip_filter_s) && config.slip_filter_s >= 0.0 && config.slip_filter_s <= 10.0)) {
    return tl::unexpected("slip_filter_s: " + std::to_string(config.slip_filter_s) + " is not in [0, 10] s");
  }
  if (!(std::isfinite(config.rest_window_s) && config.rest_window_s > 0.0 && std::isfinite(config.rest_tolerance_m) &&
        config.rest_tolerance_m > 0.0 && std::isfinite(config.rest_tolerance_rad) && config.rest_tolerance_rad > 0.0)) {
    return tl::unexpected(std::string("rest window and tolerances must be finite and > 0"));
  }
  if (!(std::isfinite(config.settle_s) && config.settle_s >= 0.0 && config.settle_s <= 60.0)) {
    return tl::unexpected("settle_s: " + std::to_string(config.settle_s) + " is not in [0, 60] s");
  }
  if (!(std::isfinite(x_m) && std::isfinite(y_m) && std::isfinite(heading_rad))) {
    return tl::unexpected(std::string("start pose is not finite"));
  }
  const TerrainSpec& spec = terrain.spec();
  const double margin_m = 1.0;
  if (x_m < spec.origin_x_m + margin_m || x_m > spec.origin_x_m + spec.size_x_m - margin_m ||
      y_m < spec.origin_y_m + margin_m || y_m > spec.origin_y_m + spec.size_y_m - margin_m) {
    return tl::unexpected("start (" + std::to_string(x_m) + ", " + std::to_string(y_m) +
                          ") is not 1 m inside the terrain");
  }
  std::unique_ptr<RoverPhysics> physics(new RoverPhysics(terrain, config));
  physics->steps_per_cycle_ = static_cast<int>(steps_rounded);
  if (auto built = physics->build(x_m, y_m, heading_rad); !built) return tl::unexpected(built.error());
  return physics;
}

tl::expected<void, std::string> RoverPhysics::build(double x_m, double y_m, double heading_rad) {
  build_world();
  if (auto ground = build_ground(); !ground) return ground;
  build_rocks();
  // Only active (moving) objects get their AABBs updated each step; the rocks sleep.
  world_->setForceUpdateAllAabbs(false);
  build_rover();
  place_rover(x_m, y_m, heading_rad);
  build_colliders();
  build_constraints();
  return settle(x_m, y_m);
}

void RoverPhysics::build_world() {
  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                      collision_config_.get());
  world_->setGravity(btVector3(0.0, 0.0, -config_.model.mars_gravity_mps2));
  world_->getDispatchInfo().m_deterministicOverlappingPairs = true;
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = config_.solver_iterations;
  // Two friction rows per contact (the multibody solver otherwise adds one), along
  // btPlaneSpace1 of the normal (the multibody solver always chooses them so); no implicit
  // cone/torsional rows (they made turns in place lose ~35 % of their heading, and cost).
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;
}

// The ground: the terrain resampled onto the chosen grid, and the wheels' analytic contact with it.
tl::expected<void, std::string> RoverPhysics::build_ground() {
  const TerrainSpec& spec = terrain_.spec();
  const double res = config_.heightfield_m;
  const auto nx = static_cast<std::size_t>(std::floor(spec.size_x_m / res + 1e-9)) + 1;
  const auto ny = static_cast<std::size_t>(std::floor(spec.size_y_m / res + 1e-9)) + 1;
  if (nx < 2 || ny < 2 || nx * ny > kMaxGridPoints) {
    return tl::unexpected("sim.heightfield_m: " + std::to_string(res) + " m gives " + std::to_string(nx) +
                          " x " + std::to_string(ny) + " points");
  }
  heightfield_m_.resize(nx * ny);
  double min_h = 1e300;
  double max_h = -1e300;
  for (std::size_t iy = 0; iy < ny; ++iy) {
    for (std::size_t ix = 0; ix < nx; ++ix) {
      const double h = terrain_.height_at(spec.origin_x_m + static_cast<double>(ix) * res,
                                          spec.origin_y_m + static_cast<double>(iy) * res);
      heightfield_m_[iy * nx + ix] = h;
      min_h = std::fmin(min_h, h);
      max_h = std::fmax(max_h, h);
    }
  }
  if (max_h - min_h < 1e-3) {  // Bullet needs a non-degenerate AABB
    min_h -= 0.01;
    max_h += 0.01;
  }
  ground_shape_ = std::make_unique<btHeightfieldTerrainShape>(static_cast<int>(nx), static_cast<int>(ny),
                                                              heightfield_m_.data(), min_h, max_h, 2, false);
  ground_shape_->setLocalScaling(btVector3(res, res, 1.0));
  ground_ = std::make_unique<btCollisionObject>();
  ground_->setCollisionShape(ground_shape_.get());
  btTransform ground_pose;
  ground_pose.setIdentity();
  // The shape's local origin is the centre of its AABB.
  ground_pose.setOrigin(btVector3(spec.origin_x_m + 0.5 * static_cast<double>(nx - 1) * res,
                                  spec.origin_y_m + 0.5 * static_cast<double>(ny - 1) * res,
                                  0.5 * (min_h + max_h)));
  ground_->setWorldTransform(ground_pose);
  ground_->setFriction(config_.friction);
  ground_->setRestitution(0.0);
  ground_->setActivationState(ISLAND_SLEEPING);  // static: its AABB is computed once
  world_->addCollisionObject(ground_.get(), kStaticGroup, btBroadphaseProxy::AllFilter ^ kStaticGroup);
  // Wheels (spheres) against the ground: the analytic algorithm above, on the same grid.
  ground_grid_ = std::make_unique<GroundGrid>(GroundGrid{spec.origin_x_m, spec.origin_y_m, res, static_cast<int>(nx),
                                                         static_cast<int>(ny), heightfield_m_.data()});
  if (config_.wheel_shape == WheelShape::sphere) {
    for (const bool swapped : {false, true}) {
      auto f = std::make_unique<WheelGroundAlgorithm::CreateFunc>();
      f->grid = ground_grid_.get();
      f->m_swapped = swapped;
      dispatcher_->registerCollisionCreateFunc(swapped ? TERRAIN_SHAPE_PROXYTYPE : SPHERE_SHAPE_PROXYTYPE,
                                               swapped ? SPHERE_SHAPE_PROXYTYPE : TERRAIN_SHAPE_PROXYTYPE, f.get());
      ground_algorithms_.push_back(std::move(f));
    }
  }
  return {};
}

// The rocks: static compounds of convex hulls, one per kRockTile_m square tile.
// A compound finds the children near a wheel through its AABB tree, but its collision
// algorithm walks every child on every step (btCompoundCollisionAlgorithm::processCollision
// refreshes and prunes one child algorithm slot per child): with all 7,000 rocks of a 130 x 40 m
// VL-I field in one compound that walk was 31 % of the physics. One object per rock instead
// spent over half of each step in the per-object loops (AABB updates, islands). Tiles of 4 m
// keep both short: ~200 objects, ~100 children each; the broadphase pairs a wheel with the one
// to four tiles under it. Tiles are built row by row, rocks within a tile in terrain order.
void RoverPhysics::build_rocks() {
  if (terrain_.rocks().empty()) return;
  const TerrainSpec& spec = terrain_.spec();
  const auto tiles_x = static_cast<std::size_t>(std::ceil(spec.size_x_m / kRockTile_m)) + 1;
  const auto tiles_y = static_cast<std::size_t>(std::ceil(spec.size_y_m / kRockTile_m)) + 1;
  const auto tile_of = [&](double v, double origin, std::size_t count) {
    const double t = std::floor((v - origin) / kRockTile_m);
    return static_cast<std::size_t>(std::clamp(t, 0.0, static_cast<double>(count - 1)));
  };
  std::vector<std::vector<std::size_t>> members(tiles_x * tiles_y);
  for (std::size_t r = 0; r < terrain_.rocks().size(); ++r) {
    const Rock& rock = terrain_.rocks()[r];
    members[tile_of(rock.y_m, spec.origin_y_m, tiles_y) * tiles_x + tile_of(rock.x_m, spec.origin_x_m, tiles_x)]
        .push_back(r);
  }
  for (const std::vector<std::size_t>& tile : members) {
    if (tile.empty()) continue;
    auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(tile.size()));
    for (const std::size_t r : tile) {
      const Rock& rock = terrain_.rocks()[r];
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Vertex& v : rock_hull_vertices(rock, terrain_)) {
        hull->addPoint(btVector3(v[0] - rock.x_m, v[1] - rock.y_m, v[2]), false);
      }
      hull->recalcLocalAabb();
      hull->setMargin(0.002);
      btTransform pose;
      pose.setIdentity();
      pose.setOrigin(btVector3(rock.x_m, rock.y_m, 0.0));
      compound->addChildShape(pose, hull.get());
      rock_shapes_.push_back(std::move(hull));
    }
    auto object = std::make_unique<btCollisionObject>();
    object->setCollisionShape(compound.get());
    btTransform identity;
    identity.setIdentity();
    object->setWorldTransform(identity);
    object->setFriction(config_.friction);
    object->setRestitution(0.0);
    object->setActivationState(ISLAND_SLEEPING);  // static: its AABB is computed once
    world_->addCollisionObject(object.get(), kStaticGroup, btBroadphaseProxy::AllFilter ^ kStaticGroup);
    rock_shapes_.push_back(std::move(compound));
    rocks_.push_back(std::move(object));
  }
}

namespace {

// Where every link of the rover sits in R at q = 0: its pivot, its centre of mass and its parent.
struct LinkLayout {
  std::array<btVector3, kLinkCount> pivot_R{};
  std::array<btVector3, kLinkCount> com_R{};
  std::array<int, kLinkCount> parent{};

  void set(int link, const btVector3& pivot, const btVector3& com, int parent_link) {
    const auto i = static_cast<std::size_t>(link);
    pivot_R[i] = pivot;
    com_R[i] = com;
    parent[i] = parent_link;
  }
};

// One side's rocker, bogie, two uprights and three wheels (side 0 left, 1 right: mirrored in y).
void lay_out_side(const RoverModel& m, int side, LinkLayout& out) {
  const bool left = side == 0;
  const auto P = [&](const Vec3& v) { return left ? to_bt(v) : mirror_y(v); };
  const auto wheel_c = [&](int i) { return to_bt(m.wheel_centre_m[static_cast<std::size_t>(i)]); };
  const int rocker = left ? kRockerL : kRockerR;
  const int bogie = left ? kBogieL : kBogieR;
  const int up_front = left ? kUprightLF : kUprightRF;
  const int up_rear = left ? kUprightLR : kUprightRR;
  const int front = left ? 0 : 3;  // wheel indices (lf / rf), middle +1, rear +2
  out.set(rocker, P(m.rocker_pivot_m), (P(m.rocker_pivot_m) + wheel_c(front) + P(m.bogie_pivot_m)) / 3.0, -1);
  out.set(bogie, P(m.bogie_pivot_m), (P(m.bogie_pivot_m) + wheel_c(front + 1) + wheel_c(front + 2)) / 3.0, rocker);
  out.set(up_front, wheel_c(front), wheel_c(front) + btVector3(0, 0, 0.08), rocker);
  out.set(up_rear, wheel_c(front + 2), wheel_c(front + 2) + btVector3(0, 0, 0.08), bogie);
  const std::array<int, 3> wheel_parent = {up_front, bogie, up_rear};
  for (int k = 0; k < 3; ++k) {
    out.set(kWheel0 + front + k, wheel_c(front + k), wheel_c(front + k), wheel_parent[static_cast<std::size_t>(k)]);
  }
}

// A link's mass, inertia about its COM and joint axis (in R at q = 0).
struct LinkInertia {
  double mass_kg = 0.0;
  btVector3 inertia{0, 0, 0};
  btVector3 axis{0, 1, 0};
};

LinkInertia link_inertia(int link, const RoverModel& m, const PhysicsConfig& config) {
  LinkInertia out;
  if (link == kRockerL || link == kRockerR) {
    out.mass_kg = m.rocker_mass_kg;
    out.inertia = box_inertia(out.mass_kg, 0.9, 0.05, 0.3);
  } else if (link == kBogieL || link == kBogieR) {
    out.mass_kg = m.bogie_mass_kg;
    out.inertia = box_inertia(out.mass_kg, 0.7, 0.05, 0.2);
  } else if (link < kWheel0) {
    out.mass_kg = m.upright_mass_kg;
    out.inertia = box_inertia(out.mass_kg, 0.06, 0.06, 0.25);
    out.inertia.setZ(out.inertia.z() + config.steer_armature_kgm2);  // the steering motor's rotor, reflected
    out.axis = btVector3(0, 0, 1);
  } else {
    const double r = m.wheel_radius_m;
    const double w = m.wheel_width_m;
    out.mass_kg = m.wheel_mass_kg;
    // About the axle: the wheel plus its drive motor's rotor, reflected through the gear train.
    out.inertia = btVector3(out.mass_kg * (3 * r * r + w * w) / 12.0,
                            out.mass_kg * r * r / 2.0 + config.wheel_armature_kgm2,
                            out.mass_kg * (3 * r * r + w * w) / 12.0);
  }
  return out;
}

// Height of R's origin above the world at (x, y) for attitude R_WR, high enough that no wheel
// starts inside the ground or a rock, nor the body inside a rock (a rock under a wheel or a spike
// under the body: the rover is dropped onto it and settles there, tilted or perched, rather than
// starting interpenetrated).
double start_height(const Terrain& terrain, const RoverModel& m, const btMatrix3x3& R_WR, double x_m, double y_m) {
  const double r = m.wheel_radius_m;
  double z_R = -1e300;
  for (std::size_t i = 0; i < 6; ++i) {
    const btVector3 c = R_WR * to_bt(m.wheel_centre_m[i]);
    double ground = terrain.height_at(x_m + c.x(), y_m + c.y());
    for (const Rock& rock : terrain.rocks()) {
      if (std::hypot(rock.x_m - x_m - c.x(), rock.y_m - y_m - c.y()) < 0.5 * rock.diameter_m + r) {
        ground = std::fmax(ground, rock_frame(rock, terrain).top_z_m);
      }
    }
    z_R = std::fmax(z_R, ground + r - c.z() + 0.003);
  }
  const double bottom_R = m.body.centre_m[2] - m.body.half_m[2];
  for (const Rock& rock : terrain.rocks()) {
    const btVector3 d = R_WR.transpose() * btVector3(rock.x_m - x_m, rock.y_m - y_m, 0.0);
    const double reach = 0.5 * rock.diameter_m;
    if (std::fabs(d.x() - m.body.centre_m[0]) < m.body.half_m[0] + reach &&
        std::fabs(d.y() - m.body.centre_m[1]) < m.body.half_m[1] + reach) {
      z_R = std::fmax(z_R, rock_frame(rock, terrain).top_z_m - bottom_R + 0.003);
    }
  }
  return z_R;
}

}  // namespace

// The rover: one multibody, base = the body box, the 14 revolute links.
void RoverPhysics::build_rover() {
  const RoverModel& m = config_.model;
  const btVector3 body_c = to_bt(m.body.centre_m);  // base COM in R
  const btVector3 body_half = to_bt(m.body.half_m);
  rover_ = std::make_unique<btMultiBody>(kLinkCount, m.body_mass_kg,
                                         box_inertia(m.body_mass_kg, 2 * body_half.x(), 2 * body_half.y(),
                                                     2 * body_half.z()),
                                         false, false);
  rover_->setCanSleep(false);
  rover_->setHasSelfCollision(false);
  rover_->setLinearDamping(0.0);
  rover_->setAngularDamping(0.0);
  rover_->setUseGyroTerm(true);

  LinkLayout layout;
  lay_out_side(m, 0, layout);
  lay_out_side(m, 1, layout);
  const btQuaternion identity(0, 0, 0, 1);
  for (int i = 0; i < kLinkCount; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const int parent = layout.parent[ui];
    const btVector3 parent_com = parent < 0 ? body_c : layout.com_R[static_cast<std::size_t>(parent)];
    const LinkInertia link = link_inertia(i, m, config_);
    rover_->setupRevolute(i, link.mass_kg, link.inertia, parent, identity, link.axis,
                          layout.pivot_R[ui] - parent_com, layout.com_R[ui] - layout.pivot_R[ui], true);
  }
  rover_->finalizeMultiDof();
}

// Pose: heading about world z, then tilted onto the local ground plane at (x, y).
void RoverPhysics::place_rover(double x_m, double y_m, double heading_rad) {
  const std::array<double, 2> g = terrain_.gradient_at(x_m, y_m);
  const btVector3 n = btVector3(-g[0], -g[1], 1.0).normalized();
  const btVector3 h(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const btVector3 ex = (h - n * h.dot(n)).normalized();
  const btVector3 ey = n.cross(ex);
  const btMatrix3x3 R_WR(ex.x(), ey.x(), n.x(), ex.y(), ey.y(), n.y(), ex.z(), ey.z(), n.z());
  const btVector3 p_WR(x_m, y_m, start_height(terrain_, config_.model, R_WR, x_m, y_m));
  btQuaternion q_WR;
  R_WR.getRotation(q_WR);
  rover_->setBasePos(p_WR + R_WR * to_bt(config_.model.body.centre_m));
  rover_->setWorldToBaseRot(q_WR.inverse());
  rover_->setBaseVel(btVector3(0, 0, 0));
  rover_->setBaseOmega(btVector3(0, 0, 0));
}

// Colliders: the body box and the six wheels; a marker on every other link.
void RoverPhysics::build_colliders() {
  const RoverModel& m = config_.model;
  body_shape_ = std::make_unique<btBoxShape>(to_bt(m.body.half_m));
  body_shape_->setMargin(0.005);
  if (config_.wheel_shape == WheelShape::sphere) {
    wheel_shape_ = std::make_unique<btSphereShape>(m.wheel_radius_m);
  } else {
    wheel_shape_ = std::make_unique<btCylinderShape>(btVector3(m.wheel_radius_m, 0.5 * m.wheel_width_m,
                                                               m.wheel_radius_m));  // axis y
    wheel_shape_->setMargin(0.01);
  }
  {
    auto box = std::make_unique<btMultiBodyLinkCollider>(rover_.get(), -1);
    box->setCollisionShape(body_shape_.get());
    box->setFriction(1.0);
    box->setUserPointer(this);
    box->setUserIndex(-1);
    rover_->setBaseCollider(box.get());
    colliders_.push_back(std::move(box));
  }
  for (int k = 0; k < 6; ++k) {
    auto wheel = std::make_unique<btMultiBodyLinkCollider>(rover_.get(), kWheel0 + k);
    wheel->setCollisionShape(wheel_shape_.get());
    wheel->setFriction(1.0);  // combined friction = product = config friction
    wheel->setRestitution(0.0);
    // Only touching points (within 1 mm) become solver rows: a sphere on the height field also
    // finds the neighbouring triangles' edges a fraction of a millimetre away.
    wheel->setContactProcessingThreshold(kContactProcessing_m);
    wheel->setUserPointer(this);
    wheel->setUserIndex(k);
    rover_->getLink(kWheel0 + k).m_collider = wheel.get();
    colliders_.push_back(std::move(wheel));
  }
  // Rockers, bogies and uprights get a tiny collider that pairs with nothing (mask 0): Bullet
  // assigns a multibody constraint to the simulation island of its links' colliders, and a
  // constraint on collider-less links lands in island −1, which 3.24 never solves (with split
  // islands off it passes the typed-constraint count as the multibody-constraint count).
  marker_shape_ = std::make_unique<btSphereShape>(0.01);
  for (int i = 0; i < kWheel0; ++i) {
    auto marker = std::make_unique<btMultiBodyLinkCollider>(rover_.get(), i);
    marker->setCollisionShape(marker_shape_.get());
    marker->setUserPointer(nullptr);
    marker->setUserIndex(-1);
    rover_->getLink(i).m_collider = marker.get();
    markers_.push_back(std::move(marker));
  }
  {
    btAlignedObjectArray<btQuaternion> scratch_q;
    btAlignedObjectArray<btVector3> scratch_m;
    rover_->forwardKinematics(scratch_q, scratch_m);
    rover_->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
  }
  world_->addMultiBody(rover_.get());
  for (auto& c : colliders_) {
    world_->addCollisionObject(c.get(), kRoverGroup, kStaticGroup);
    c->setActivationState(DISABLE_DEACTIVATION);
  }
  for (auto& c : markers_) {
    world_->addCollisionObject(c.get(), kRoverGroup, 0);
    c->setActivationState(DISABLE_DEACTIVATION);
  }
}

// The ten joint motors, the differential and the suspension's hard stops.
void RoverPhysics::build_constraints() {
  for (std::size_t i = 0; i < motors_.size(); ++i) {
    motors_[i] = std::make_unique<btMultiBodyJointMotor>(rover_.get(), kMotorLink[i], 0.0, 0.0);
    // Allocates the rows now (Bullet does it lazily at the first solve, and skips the solve while
    // nothing touches anything), so applied_torque_nm() reads 0 rather than nothing.
    motors_[i]->finalizeMultiDof();
    world_->addMultiBodyConstraint(motors_[i].get());
  }
  differential_ = std::make_unique<btMultiBodyGearConstraint>(rover_.get(), kRockerL, rover_.get(), kRockerR,
                                                              btVector3(0, 0, 0), btVector3(0, 0, 0),
                                                              btMatrix3x3::getIdentity(), btMatrix3x3::getIdentity());
  differential_->setGearRatio(1.0);  // qdot_L + qdot_R = 0
  // Position correction of the differential: about 20 % of the error per 1/100 s (erp 0.625 at
  // 1/32 s, 0.25 at 1/80 s; |q_L + q_R| stays below 5e-3 rad climbing a 15 cm rock at 1/32 s).
  differential_->setErp(std::clamp(20.0 * config_.dt_s, 0.1, 0.8));
  differential_->setMaxAppliedImpulse(1e4 * config_.dt_s);
  world_->addMultiBodyConstraint(differential_.get());
  for (std::size_t i = 0; i < stops_.size(); ++i) {
    const double limit = math::deg_to_rad(i < 2 ? config_.model.rocker_stop_deg : config_.model.bogie_stop_deg);
    stops_[i] = std::make_unique<btMultiBodyJointLimitConstraint>(rover_.get(), kSuspension[i], -limit, limit);
    stops_[i]->finalizeMultiDof();
  }
}

// Settle with every motor holding (no rest freeze while settling).
tl::expected<void, std::string> RoverPhysics::settle(double x_m, double y_m) {
  const bool freeze = config_.rest_freeze;
  config_.rest_freeze = false;
  for (std::size_t i = 0; i < motors_.size(); ++i) set_motor(i, 0.0, config_.settle_hold_torque_nm);
  const auto settle_steps = static_cast<std::uint64_t>(std::llround(config_.settle_s / config_.dt_s));
  for (std::uint64_t i = 0; i < settle_steps; ++i) step();
  settle_steps_ = steps_;
  config_.rest_freeze = freeze;
  const BodyKinematics b = body();
  settle_speed_mps_ = std::hypot(b.v_WB[0], b.v_WB[1], b.v_WB[2]);
  if (!std::isfinite(settle_speed_mps_)) {
    return tl::unexpected("the simulated rover's state became non-finite while settling at (" + std::to_string(x_m) +
                          ", " + std::to_string(y_m) + ")");
  }
  return {};
}

void RoverPhysics::set_motor(std::size_t motor, double velocity_rad_per_s, double max_torque_nm) {
  btMultiBodyJointMotor& mot = *motors_.at(motor);
  motor_velocity_rad_per_s_[motor] = velocity_rad_per_s;
  // A slipping wheel rolls (1 − s) of what its motor turns.
  const double roll = motor < 6 ? 1.0 - slip_[motor] : 1.0;
  mot.setVelocityTarget(velocity_rad_per_s * roll, 1.0);
  const double tau = std::fmax(0.0, max_torque_nm);
  motor_max_torque_nm_[motor] = tau;
  mot.setMaxAppliedImpulse(tau * config_.dt_s);
}

void RoverPhysics::step() {
  ++steps_;
  if (resting_) {
    if (std::all_of(locked_.begin(), locked_.end(), [](bool l) { return l; })) {
      ++skipped_steps_;
      return;
    }
    resting_ = false;  // a motor is driven again: resume from the frozen state
    rest_count_ = 0;
  }
  // A locked joint's motor holds the locked angle (ERP term: any error is driven back next step);
  // a free one has no position term.
  for (std::size_t i = 0; i < locked_.size(); ++i) {
    if (locked_[i]) {
      motors_[i]->setPositionTarget(locked_rad_[i], 1.0);
      motors_[i]->setVelocityTarget(0.0, 1.0);
    } else {
      motors_[i]->setPositionTarget(0.0, 0.0);
    }
  }
  update_stops();
  world_->stepSimulation(config_.dt_s, 0, config_.dt_s);
  for (std::size_t i = 0; i < locked_.size(); ++i) {
    if (!rigid_[i]) continue;
    rover_->setJointPos(kMotorLink[i], locked_rad_[i]);
    rover_->setJointVel(kMotorLink[i], 0.0);
  }
  update_traction_slip();
  for (std::size_t k = 0; k < 6; ++k) {
    const double s = slip_[k];
    slip_angle_rad_[k] += config_.dt_s * rover_->getJointVel(kWheel0 + static_cast<int>(k)) * s / (1.0 - s);
    const btVector3 c = colliders_[k + 1]->getWorldTransform().getOrigin();
    const double soil = std::clamp(terrain_.slip_at(c.x(), c.y()), 0.0, kMaxSlip);
    slip_[k] = std::clamp(1.0 - (1.0 - soil) * (1.0 - traction_slip_), kMinSlip, kMaxSlip);
  }
  update_rest();
}

void RoverPhysics::update_traction_slip() {
  // The traction a slope demands per unit normal load: tan of the rover's pitch along its
  // direction of travel (uphill travel > 0, downhill < 0, across the slope or turning in place 0).
  const btMatrix3x3 R = btMatrix3x3(rover_->getWorldToBaseRot().inverse());
  const btVector3 forward = R.getColumn(0);
  const double v_forward = rover_->getBaseVel().dot(forward);
  double rho = 0.0;
  if (std::fabs(v_forward) > kSlipMinSpeed_mps) {
    const double rise = std::clamp(forward.z(), -1.0, 1.0);
    const double run = std::sqrt(std::fmax(1.0 - rise * rise, 1e-12));
    rho = (v_forward > 0.0 ? rise : -rise) / run;
  }
  const double alpha = config_.slip_filter_s > 0.0 ? std::fmin(1.0, config_.dt_s / config_.slip_filter_s) : 1.0;
  traction_ratio_ += alpha * (rho - traction_ratio_);
  // Janosi–Hanamoto: |rho| / mu = 1 − exp(−|s| / s0).
  const double use = std::fmin(std::fabs(traction_ratio_) / config_.friction, 0.999);
  const double s = config_.shear_slip * std::log(1.0 / (1.0 - use));
  traction_slip_ = std::clamp(traction_ratio_ >= 0.0 ? s : -s, kMinSlip, kMaxTractionSlip);
}

void RoverPhysics::update_stops() {
  // A hard stop costs two solver rows; it joins the world within 5 deg of its limit and leaves
  // 8 deg from it (the rover's suspension rarely comes near, so most steps pay nothing).
  constexpr double kEngage = math::deg_to_rad(5.0);
  constexpr double kRelease = math::deg_to_rad(8.0);
  for (std::size_t i = 0; i < stops_.size(); ++i) {
    const double limit = math::deg_to_rad(i < 2 ? config_.model.rocker_stop_deg : config_.model.bogie_stop_deg);
    const double margin = limit - std::fabs(rover_->getJointPos(kSuspension[i]));
    if (!stop_active_[i] && margin < kEngage) {
      world_->addMultiBodyConstraint(stops_[i].get());
      stop_active_[i] = true;
    } else if (stop_active_[i] && margin > kRelease) {
      world_->removeMultiBodyConstraint(stops_[i].get());
      stop_active_[i] = false;
    }
  }
}

void RoverPhysics::update_rest() {
  const bool all_locked = std::all_of(locked_.begin(), locked_.end(), [](bool l) { return l; });
  if (!config_.rest_freeze || !all_locked) {
    rest_count_ = 0;
    return;
  }
  const btVector3 p = rover_->getBasePos();
  const btQuaternion q = rover_->getWorldToBaseRot();
  const std::array<double, 11> now = {p.x(), p.y(), p.z(), q.x(), q.y(), q.z(), q.w(),
                                      rover_->getJointPos(kRockerL), rover_->getJointPos(kRockerR),
                                      rover_->getJointPos(kBogieL), rover_->getJointPos(kBogieR)};
  if (rest_count_ > 0) {
    const double moved = std::hypot(now[0] - rest_anchor_[0], now[1] - rest_anchor_[1], now[2] - rest_anchor_[2]);
    const btQuaternion q0(rest_anchor_[3], rest_anchor_[4], rest_anchor_[5], rest_anchor_[6]);
    const double turned = q0.angleShortestPath(q);
    double joints = 0.0;
    for (std::size_t i = 7; i < 11; ++i) joints = std::fmax(joints, std::fabs(now[i] - rest_anchor_[i]));
    if (!(moved <= config_.rest_tolerance_m && turned <= config_.rest_tolerance_rad &&
          joints <= config_.rest_tolerance_rad)) {
      rest_count_ = 0;
    }
  }
  if (rest_count_ == 0) rest_anchor_ = now;
  ++rest_count_;
  if (static_cast<double>(rest_count_) * config_.dt_s < config_.rest_window_s) return;
  // At rest: stop the world where it is.
  resting_ = true;
  rover_->setBaseVel(btVector3(0, 0, 0));
  rover_->setBaseOmega(btVector3(0, 0, 0));
  for (int i = 0; i < kLinkCount; ++i) rover_->setJointVel(i, 0.0);
}

void RoverPhysics::set_locked(std::size_t motor, bool locked, bool rigid) {
  if (locked && !locked_.at(motor)) locked_rad_[motor] = rover_->getJointPos(kMotorLink[motor]);
  locked_.at(motor) = locked;
  rigid_.at(motor) = locked && rigid;
}

double RoverPhysics::time_s() const {
  return static_cast<double>(steps_ - settle_steps_) * config_.dt_s;
}

double RoverPhysics::joint_position_rad(std::size_t motor) const {
  const double q = rover_->getJointPos(kMotorLink.at(motor));
  return motor < 6 ? q + slip_angle_rad_[motor] : q;
}
double RoverPhysics::joint_velocity_rad_per_s(std::size_t motor) const {
  const double v = rover_->getJointVel(kMotorLink.at(motor));
  return motor < 6 ? v / (1.0 - slip_[motor]) : v;
}
double RoverPhysics::applied_torque_nm(std::size_t motor) const {
  return motors_.at(motor)->getAppliedImpulse(0) / config_.dt_s;
}
double RoverPhysics::suspension_rad(Suspension joint) const {
  switch (joint) {
    case Suspension::rocker_left: return rover_->getJointPos(kRockerL);
    case Suspension::rocker_right: return rover_->getJointPos(kRockerR);
    case Suspension::bogie_left: return rover_->getJointPos(kBogieL);
    case Suspension::bogie_right: return rover_->getJointPos(kBogieR);
  }
  return 0.0;
}

BodyKinematics RoverPhysics::body() const {
  BodyKinematics b;
  const btVector3 p = rover_->getBasePos();
  const btQuaternion q = rover_->getWorldToBaseRot().inverse();
  const btVector3 v = rover_->getBaseVel();
  const btVector3 om = rover_->getBaseOmega();
  b.p_WB = {p.x(), p.y(), p.z()};
  b.q_WB = {q.w(), q.x(), q.y(), q.z()};
  b.v_WB = {v.x(), v.y(), v.z()};
  b.w_WB = {om.x(), om.y(), om.z()};
  return b;
}

TrueRoverState RoverPhysics::true_state() const {
  TrueRoverState s;
  s.t_s = time_s();
  const btQuaternion q = rover_->getWorldToBaseRot().inverse();
  const btVector3 p_WR = rover_->getBasePos() - quatRotate(q, to_bt(config_.model.body.centre_m));
  s.p_WR = {p_WR.x(), p_WR.y(), p_WR.z()};
  s.q_WR = {q.w(), q.x(), q.y(), q.z()};
  for (std::size_t k = 0; k < 6; ++k) {
    const btVector3 c = colliders_[k + 1]->getWorldTransform().getOrigin();
    s.wheel_centre_W[k] = {c.x(), c.y(), c.z()};
  }
  for (std::size_t k = 0; k < 4; ++k) s.steer_rad[k] = joint_position_rad(6 + k);
  s.rocker_left_rad = rover_->getJointPos(kRockerL);
  s.rocker_right_rad = rover_->getJointPos(kRockerR);
  s.bogie_left_rad = rover_->getJointPos(kBogieL);
  s.bogie_right_rad = rover_->getJointPos(kBogieR);
  return s;
}

bool RoverPhysics::body_contact() const {
  const btCollisionObject* box = colliders_.front().get();
  const int n = dispatcher_->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(i);
    if (man->getBody0() != box && man->getBody1() != box) continue;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      if (man->getContactPoint(k).getDistance() <= 0.0) return true;
    }
  }
  return false;
}

std::size_t RoverPhysics::wheel_contact_count() const {
  std::size_t count = 0;
  const int n = dispatcher_->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(i);
    const auto* a = btMultiBodyLinkCollider::upcast(man->getBody0());
    const auto* b = btMultiBodyLinkCollider::upcast(man->getBody1());
    const bool wheel = (a != nullptr && a->m_link >= kWheel0) || (b != nullptr && b->m_link >= kWheel0);
    if (!wheel) continue;
    for (int k = 0; k < man->getNumContacts(); ++k) {
      if (man->getContactPoint(k).getDistance() <= man->getContactProcessingThreshold()) ++count;
    }
  }
  return count;
}

std::uint64_t RoverPhysics::state_hash() const {
  std::uint64_t h = 14695981039346656037ULL;
  const btVector3 p = rover_->getBasePos();
  const btQuaternion q = rover_->getWorldToBaseRot();
  for (int i = 0; i < 3; ++i) fnv_mix(h, p[i]);
  fnv_mix(h, q.x());
  fnv_mix(h, q.y());
  fnv_mix(h, q.z());
  fnv_mix(h, q.w());
  for (int i = 0; i < kLinkCount; ++i) fnv_mix(h, rover_->getJointPos(i));
  return h;
}

}  // namespace mer::sim
