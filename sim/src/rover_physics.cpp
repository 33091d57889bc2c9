// rover_physics.cpp — see rover_physics.hpp.
#include "mer/sim/rover_physics.hpp"

#include <BulletCollision/CollisionDispatch/btManifoldResult.h>
#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyGearConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <BulletCollision/CollisionShapes/btCompoundShape.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "mer/sim/rock_shape.hpp"

namespace mer::sim {
namespace {

// Link indices (parents before children, as btMultiBody requires).
constexpr int kRockerL = 0, kRockerR = 1, kBogieL = 2, kBogieR = 3;
constexpr int kUprightLF = 4, kUprightLR = 5, kUprightRF = 6, kUprightRR = 7;
constexpr int kWheel0 = 8;  // wheels lf lm lr rf rm rr = 8..13
constexpr int kLinkCount = 14;

// kernel::Motor index -> link.
constexpr std::array<int, 10> kMotorLink = {8, 9, 10, 11, 12, 13, kUprightLF, kUprightLR, kUprightRF, kUprightRR};

constexpr double kCycle_s = 0.125;
constexpr double kMaxSlip = 0.95;  // a wheel in soil always keeps 5 % of its rolling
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
  unsigned char bytes[sizeof(double)];
  std::memcpy(bytes, &value, sizeof(double));
  for (const unsigned char b : bytes) {
    h ^= b;
    h *= 1099511628211ULL;
  }
}

}  // namespace

RoverPhysics::RoverPhysics(const Terrain& terrain, const PhysicsConfig& config)
    : terrain_(terrain), config_(config) {}

RoverPhysics::~RoverPhysics() {
  if (world_) {
    if (differential_) world_->removeMultiBodyConstraint(differential_.get());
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
  const RoverModel& m = config_.model;
  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btMultiBodyConstraintSolver>();
  world_ = std::make_unique<btMultiBodyDynamicsWorld>(dispatcher_.get(), broadphase_.get(), solver_.get(),
                                                      collision_config_.get());
  world_->setGravity(btVector3(0.0, 0.0, -m.mars_gravity_mps2));
  world_->getDispatchInfo().m_deterministicOverlappingPairs = true;
  btContactSolverInfo& info = world_->getSolverInfo();
  info.m_numIterations = config_.solver_iterations;
  // Two friction rows per contact (the multibody solver otherwise adds one, in an arbitrary
  // direction), and honour the directions/conveyor targets the contact callback sets.
  info.m_solverMode |= SOLVER_USE_2_FRICTION_DIRECTIONS | SOLVER_ENABLE_FRICTION_DIRECTION_CACHING |
                       SOLVER_DISABLE_IMPLICIT_CONE_FRICTION;  // no extra cone/torsional rows (cost)
  gContactAddedCallback = &RoverPhysics::on_contact_added;

  // --- ground: the terrain resampled onto the chosen grid ---
  const TerrainSpec& spec = terrain_.spec();
  const double res = config_.heightfield_m;
  const auto nx = static_cast<std::size_t>(std::floor(spec.size_x_m / res + 1e-9)) + 1;
  const auto ny = static_cast<std::size_t>(std::floor(spec.size_y_m / res + 1e-9)) + 1;
  if (nx < 2 || ny < 2 || nx * ny > kMaxGridPoints) {
    return tl::unexpected("sim.heightfield_m: " + std::to_string(res) + " m gives " + std::to_string(nx) +
                          " x " + std::to_string(ny) + " points");
  }
  heightfield_m_.resize(nx * ny);
  double min_h = 1e300, max_h = -1e300;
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

  // --- rocks, in terrain order: one static compound of convex hulls ---
  // One collision object for all rocks: its dynamic AABB tree finds the few children near a
  // wheel, and the per-step loops over collision objects (AABB updates, island bookkeeping) stay
  // short. With one object per rock, a 130 x 40 m VL-I field (about 7,000 rocks) spent over half of
  // each physics step in those loops.
  if (!terrain_.rocks().empty()) {
    auto compound = std::make_unique<btCompoundShape>(true, static_cast<int>(terrain_.rocks().size()));
    for (const Rock& rock : terrain_.rocks()) {
      const std::vector<Vertex> vertices = rock_hull_vertices(rock, terrain_);
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Vertex& v : vertices) {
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

  // Only active (moving) objects get their AABBs updated each step; the rocks sleep (above).
  world_->setForceUpdateAllAabbs(false);

  // --- the rover ---
  const btVector3 body_c = to_bt(m.body.centre_m);  // base COM in R
  const btVector3 body_half = to_bt(m.body.half_m);
  const double r = m.wheel_radius_m;
  const double w = m.wheel_width_m;
  rover_ = std::make_unique<btMultiBody>(kLinkCount, m.body_mass_kg,
                                         box_inertia(m.body_mass_kg, 2 * body_half.x(), 2 * body_half.y(),
                                                     2 * body_half.z()),
                                         false, false);
  rover_->setCanSleep(false);
  rover_->setHasSelfCollision(false);
  rover_->setLinearDamping(0.0);
  rover_->setAngularDamping(0.0);
  rover_->setUseGyroTerm(true);

  // Positions in R (at q = 0) of every link's pivot and COM.
  std::array<btVector3, kLinkCount> pivot_R{}, com_R{};
  std::array<int, kLinkCount> parent{};
  const auto wheel_c = [&](int i) { return to_bt(m.wheel_centre_m[static_cast<std::size_t>(i)]); };
  for (int side = 0; side < 2; ++side) {
    const auto P = [&](const Vec3& v) { return side == 0 ? to_bt(v) : mirror_y(v); };
    const int rocker = side == 0 ? kRockerL : kRockerR;
    const int bogie = side == 0 ? kBogieL : kBogieR;
    const int front = side == 0 ? 0 : 3;  // wheel indices (lf / rf), middle +1, rear +2
    pivot_R[static_cast<std::size_t>(rocker)] = P(m.rocker_pivot_m);
    com_R[static_cast<std::size_t>(rocker)] = (P(m.rocker_pivot_m) + wheel_c(front) + P(m.bogie_pivot_m)) / 3.0;
    parent[static_cast<std::size_t>(rocker)] = -1;
    pivot_R[static_cast<std::size_t>(bogie)] = P(m.bogie_pivot_m);
    com_R[static_cast<std::size_t>(bogie)] = (P(m.bogie_pivot_m) + wheel_c(front + 1) + wheel_c(front + 2)) / 3.0;
    parent[static_cast<std::size_t>(bogie)] = rocker;
    const int up_front = side == 0 ? kUprightLF : kUprightRF;
    const int up_rear = side == 0 ? kUprightLR : kUprightRR;
    pivot_R[static_cast<std::size_t>(up_front)] = wheel_c(front);
    com_R[static_cast<std::size_t>(up_front)] = wheel_c(front) + btVector3(0, 0, 0.08);
    parent[static_cast<std::size_t>(up_front)] = rocker;
    pivot_R[static_cast<std::size_t>(up_rear)] = wheel_c(front + 2);
    com_R[static_cast<std::size_t>(up_rear)] = wheel_c(front + 2) + btVector3(0, 0, 0.08);
    parent[static_cast<std::size_t>(up_rear)] = bogie;
    const std::array<int, 3> wheel_parent = {up_front, bogie, up_rear};
    for (int k = 0; k < 3; ++k) {
      const auto link = static_cast<std::size_t>(kWheel0 + front + k);
      pivot_R[link] = wheel_c(front + k);
      com_R[link] = wheel_c(front + k);
      parent[link] = wheel_parent[static_cast<std::size_t>(k)];
    }
  }
  const btQuaternion identity(0, 0, 0, 1);
  for (int i = 0; i < kLinkCount; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const btVector3 parent_com = parent[ui] < 0 ? body_c : com_R[static_cast<std::size_t>(parent[ui])];
    double mass = 0.0;
    btVector3 inertia;
    btVector3 axis(0, 1, 0);
    if (i == kRockerL || i == kRockerR) {
      mass = m.rocker_mass_kg;
      inertia = box_inertia(mass, 0.9, 0.05, 0.3);
    } else if (i == kBogieL || i == kBogieR) {
      mass = m.bogie_mass_kg;
      inertia = box_inertia(mass, 0.7, 0.05, 0.2);
    } else if (i < kWheel0) {
      mass = m.upright_mass_kg;
      inertia = box_inertia(mass, 0.06, 0.06, 0.25);
      axis = btVector3(0, 0, 1);
    } else {
      mass = m.wheel_mass_kg;
      inertia = btVector3(mass * (3 * r * r + w * w) / 12.0, mass * r * r / 2.0, mass * (3 * r * r + w * w) / 12.0);
    }
    rover_->setupRevolute(i, mass, inertia, parent[ui], identity, axis, pivot_R[ui] - parent_com,
                          com_R[ui] - pivot_R[ui], true);
  }
  rover_->finalizeMultiDof();

  // Pose: heading about world z, then tilted onto the local ground plane at (x, y).
  const std::array<double, 2> g = terrain_.gradient_at(x_m, y_m);
  const btVector3 n = btVector3(-g[0], -g[1], 1.0).normalized();
  const btVector3 h(std::cos(heading_rad), std::sin(heading_rad), 0.0);
  const btVector3 ex = (h - n * h.dot(n)).normalized();
  const btVector3 ey = n.cross(ex);
  const btMatrix3x3 R_WR(ex.x(), ey.x(), n.x(), ex.y(), ey.y(), n.y(), ex.z(), ey.z(), n.z());
  double z_R = -1e300;
  for (std::size_t i = 0; i < 6; ++i) {
    const btVector3 c = R_WR * to_bt(m.wheel_centre_m[i]);
    const double ground = terrain_.height_at(x_m + c.x(), y_m + c.y());
    z_R = std::fmax(z_R, ground + r - c.z() + 0.003);
  }
  const btVector3 p_WR(x_m, y_m, z_R);
  btQuaternion q_WR;
  R_WR.getRotation(q_WR);
  rover_->setBasePos(p_WR + R_WR * body_c);
  rover_->setWorldToBaseRot(q_WR.inverse());
  rover_->setBaseVel(btVector3(0, 0, 0));
  rover_->setBaseOmega(btVector3(0, 0, 0));

  // Colliders: the body box and the six wheels.
  body_shape_ = std::make_unique<btBoxShape>(body_half);
  body_shape_->setMargin(0.005);
  if (config_.wheel_shape == WheelShape::sphere) {
    wheel_shape_ = std::make_unique<btSphereShape>(r);
  } else {
    wheel_shape_ = std::make_unique<btCylinderShape>(btVector3(r, 0.5 * w, r));  // axis y
    wheel_shape_->setMargin(0.01);
  }
  {
    auto body = std::make_unique<btMultiBodyLinkCollider>(rover_.get(), -1);
    body->setCollisionShape(body_shape_.get());
    body->setFriction(1.0);
    body->setUserPointer(this);
    body->setUserIndex(-1);
    rover_->setBaseCollider(body.get());
    colliders_.push_back(std::move(body));
  }
  for (int k = 0; k < 6; ++k) {
    auto wheel = std::make_unique<btMultiBodyLinkCollider>(rover_.get(), kWheel0 + k);
    wheel->setCollisionShape(wheel_shape_.get());
    wheel->setFriction(1.0);  // combined friction = product = config friction
    wheel->setRestitution(0.0);
    wheel->setUserPointer(this);
    wheel->setUserIndex(k);
    wheel->setCollisionFlags(wheel->getCollisionFlags() | btCollisionObject::CF_CUSTOM_MATERIAL_CALLBACK);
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
  differential_->setErp(0.2);
  differential_->setMaxAppliedImpulse(1e4 * config_.dt_s);
  world_->addMultiBodyConstraint(differential_.get());

  // Settle with every motor holding.
  for (std::size_t i = 0; i < motors_.size(); ++i) set_motor(i, 0.0, config_.settle_hold_torque_nm);
  const auto settle_steps = static_cast<std::uint64_t>(std::llround(config_.settle_s / config_.dt_s));
  for (std::uint64_t i = 0; i < settle_steps; ++i) step();
  settle_steps_ = steps_;
  for (std::size_t i = 0; i < motors_.size(); ++i) set_motor(i, 0.0, 0.0);
  const BodyKinematics b = body();
  if (settle_steps > 0 && std::hypot(b.v_WB[0], b.v_WB[1], b.v_WB[2]) > 0.05) {
    return tl::unexpected("rover did not settle at (" + std::to_string(x_m) + ", " + std::to_string(y_m) +
                          "): body speed " + std::to_string(std::hypot(b.v_WB[0], b.v_WB[1], b.v_WB[2])) +
                          " m/s after " + std::to_string(config_.settle_s) + " s");
  }
  for (std::size_t i = 0; i < motors_.size(); ++i) set_motor(i, 0.0, config_.settle_hold_torque_nm);
  return {};
}

void RoverPhysics::set_motor(std::size_t motor, double velocity_rad_per_s, double max_torque_nm) {
  btMultiBodyJointMotor& mot = *motors_.at(motor);
  // A wheel in loose soil of slip s rolls (1 − s) of what its motor turns.
  const double roll = motor < 6 ? 1.0 - slip_[motor] : 1.0;
  mot.setVelocityTarget(velocity_rad_per_s * roll, 1.0);
  const double tau = std::fmax(0.0, max_torque_nm);
  motor_max_torque_nm_[motor] = tau;
  mot.setMaxAppliedImpulse(tau * config_.dt_s);
}

void RoverPhysics::step() {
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
  world_->stepSimulation(config_.dt_s, 0, config_.dt_s);
  ++steps_;
  for (std::size_t i = 0; i < locked_.size(); ++i) {
    if (!rigid_[i]) continue;
    rover_->setJointPos(kMotorLink[i], locked_rad_[i]);
    rover_->setJointVel(kMotorLink[i], 0.0);
  }
  for (std::size_t k = 0; k < 6; ++k) {
    const double s = slip_[k];
    slip_angle_rad_[k] += config_.dt_s * rover_->getJointVel(kWheel0 + static_cast<int>(k)) * s / (1.0 - s);
    const btVector3 c = colliders_[k + 1]->getWorldTransform().getOrigin();
    slip_[k] = std::clamp(terrain_.slip_at(c.x(), c.y()), 0.0, kMaxSlip);
  }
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
  const btCollisionObject* body = colliders_.front().get();
  const int n = dispatcher_->getNumManifolds();
  for (int i = 0; i < n; ++i) {
    const btPersistentManifold* man = dispatcher_->getManifoldByIndexInternal(i);
    if (man->getBody0() != body && man->getBody1() != body) continue;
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
    if (wheel) count += static_cast<std::size_t>(man->getNumContacts());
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

bool RoverPhysics::on_contact_added(btManifoldPoint& cp, const btCollisionObjectWrapper* obj0, int, int,
                                    const btCollisionObjectWrapper* obj1, int, int) {
  const auto* a = btMultiBodyLinkCollider::upcast(obj0->getCollisionObject());
  const auto* b = btMultiBodyLinkCollider::upcast(obj1->getCollisionObject());
  const btMultiBodyLinkCollider* wheel = nullptr;
  bool wheel_is_a = false;
  if (a != nullptr && a->getUserIndex() >= 0) {
    wheel = a;
    wheel_is_a = true;
  } else if (b != nullptr && b->getUserIndex() >= 0) {
    wheel = b;
  }
  if (wheel == nullptr || wheel->getUserPointer() == nullptr) return false;
  static_cast<const RoverPhysics*>(wheel->getUserPointer())->shape_wheel_contact(cp, *wheel, wheel_is_a);
  return false;
}

void RoverPhysics::shape_wheel_contact(btManifoldPoint& cp, const btMultiBodyLinkCollider& wheel,
                                       bool wheel_is_a) const {
  // normalWorldOnB points from B to A; n_up points from the ground into the wheel.
  const btVector3 n_up = wheel_is_a ? cp.m_normalWorldOnB : -cp.m_normalWorldOnB;
  const btVector3 axle = wheel.getWorldTransform().getBasis().getColumn(1);
  btVector3 forward = axle.cross(n_up);
  if (forward.length2() < 1e-8) return;  // contact on the wheel's side face: leave Bullet's rows
  forward.normalize();
  const btVector3 lateral = n_up.cross(forward);
  cp.m_lateralFrictionDir1 = forward;
  cp.m_lateralFrictionDir2 = lateral;
  cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
  // (Bullet 3.24's multibody solver ignores m_contactMotion1/2 — its friction rows always target
  // zero relative velocity — so loose soil is modelled in step()/set_motor() instead.)
}

}  // namespace mer::sim
