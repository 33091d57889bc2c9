// rover_physics.hpp — the simulated rover's rigid-body dynamics: one Bullet (double precision)
// btMultiBody rocker-bogie rover on a btHeightfieldTerrainShape with static convex-hull rocks.
//
// Ground truth only: nothing in kernel/, platform/ or autonomy/ may include this header.
//
// Model (dimensions and masses from RoverModel):
//   base = the warm electronics box (all of body_mass_kg, box collider);
//   14 revolute links, all frames parallel to the base at q = 0:
//     rocker_l, rocker_r   (axis y, pivot RoverModel::rocker_pivot_m, on the base)
//     bogie_l, bogie_r     (axis y, pivot bogie_pivot_m, on its rocker)
//     upright lf lr rf rr  (axis z through the wheel centre; lf/rf on the rockers, lr/rr on the bogies)
//     wheel lf lm lr rf rm rr (axis y through the wheel centre; lm/rm directly on the bogies)
//   the differential: a btMultiBodyGearConstraint between the rocker joints, q_L + q_R = 0;
//   the 10 motors (kernel::Motor order) are btMultiBodyJointMotor velocity servos whose target
//   and torque limit (max impulse = torque * dt) the motor controllers set every step.
// Only the wheels and the body collide (with the terrain and rocks, never with each other).
//
// Drive actuators: each wheel and steering joint carries the reflected inertia of its motor's
// rotor (J_rotor * N^2, PhysicsConfig::wheel/steer_armature_kgm2, set by SimHardware from
// MotorParams). This is physics (a 1500:1 gear train makes the rotor the dominant inertia of the
// joint) and it is what lets the joint motors transmit their torque: Bullet's PGS solver solves
// the motor rows and the contact friction rows one after the other, and with only the wheel's own
// inertia (0.02 kg m^2) a velocity motor could deliver no more than about
// iterations * I * velocity_error / dt ~ 2.5 N m however high its limit (sim/README.md, pitfall 6).
//
// Wheel slip on slopes (terramechanics, simplified). Bullet's contact is rigid Coulomb friction,
// under which a wheel never slips below the friction limit; real wheels in soil slip the more, the
// more traction they must develop. The traction a slope demands per unit normal load is
// rho = tan(pitch of the rover along its direction of travel) (uphill > 0, downhill < 0; 0 across
// a slope, in a turn in place or below 5 mm/s), low-pass filtered (slip_filter_s), and the
// Janosi–Hanamoto shear curve |rho| / friction = 1 − exp(−|s| / shear_slip) gives the slip ratio
//   s = sign(rho) * shear_slip * ln(1 / (1 − |rho| / friction)),
// clamped to [−0.5, 0.5] (downhill s < 0 is a skid; beyond 50 % Bullet's own Coulomb limit
// takes over and the wheels spin). With shear_slip 0.13 and friction 0.8: 3 % at 10 deg, 8 % at
// 20 deg, 11 % at 25 deg, 17 % at 30 deg — the growth DRIVE's slip table assumes. Every wheel gets
// the same slip (a rigid rover whose wheels follow one Ackermann plan has equal slip ratios;
// per-wheel slips fed into velocity motors that are rigid against rigid contacts made the wheels
// fight). Not modelled: lateral (downhill) slip across a slope, per-wheel slip, sinkage, slip on
// rocks. Loose soil adds per wheel: a wheel whose centre lies in a patch of slip s_soil
// (Terrain::slip_at) rolls (1 − s_soil)(1 − s) of what its motor turns. Both act through the
// joint motor's velocity target (scaled by that factor) while the motor side
// (joint_position_rad / joint_velocity_rad_per_s, hence the encoder) accumulates the difference.
// (Bullet 3.24's multibody solver ignores a contact's friction directions and target velocities —
// convertMultiBodyContact overwrites the directions with btPlaneSpace1 of the normal and
// setupMultiBodyContactConstraint never reads the desired velocity — so a "conveyor" soil model
// is impossible; sim/README.md.)
//
// Rest: while every joint is locked (no motor driven) and for rest_window_s the body has moved
// less than rest_tolerance_m and turned less than rest_tolerance_rad, the rover is at rest: its
// velocities are zeroed and the world is no longer stepped (step() only advances the clock) until
// a joint is unlocked. A parked rover therefore holds its pose exactly, for free, and resumes from
// the same state bit for bit. (Bullet's iterative solver leaves a residual creep of ~1e-5 m/s on a
// parked rover whose locked wheels hold a little torque against each other — over an hour,
// centimetres and a degree; a non-back-drivable drive train on firm ground does not creep.)
// A real slide (a slope past the friction angle, an unstable start) moves more than the
// tolerance in the window and is never frozen.
//
// Suspension hard stops (RoverModel::rocker_stop_deg, bogie_stop_deg) are joint-limit
// constraints that join the world only while a joint is within 5 deg of its stop. Rocks are
// static compounds of convex hulls, one per 4 m x 4 m tile; the wheel (sphere) against the height
// field uses an analytic contact with the same triangulated surface, one point a wheel.
//
// Determinism: fresh world per instance, fixed dt with stepSimulation(dt, 0), sleeping off,
// m_deterministicOverlappingPairs, rock tiles built row by row and the rocks of a tile in terrain
// order. Same inputs, same binary,
// same machine ⇒ the same state_hash() (see sim/README.md for the libm caveat across CPUs).
//
//   mer::sim::PhysicsConfig config;                 // dt 1/32 s, 10 cm height field, spheres
//   auto physics = mer::sim::RoverPhysics::create(terrain, 5.0, 2.0, 0.0, config);
//   if (!physics) { report(physics.error()); }
//   (*physics)->set_motor(0, 0.3, 40.0);            // wheel_lf at 0.3 rad/s, ≤ 40 N·m
//   (*physics)->step();
//   mer::sim::TrueRoverState truth = (*physics)->true_state();
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "mer/sim/rover_model.hpp"
#include "mer/sim/terrain.hpp"

class btDefaultCollisionConfiguration;
class btCollisionDispatcher;
class btBroadphaseInterface;
class btMultiBodyConstraintSolver;
class btMultiBodyDynamicsWorld;
class btHeightfieldTerrainShape;
class btCollisionShape;
class btCollisionObject;
class btMultiBody;
class btMultiBodyLinkCollider;
class btMultiBodyJointMotor;
class btMultiBodyGearConstraint;
class btMultiBodyConstraint;
class btMultiBodyJointLimitConstraint;
struct btCollisionAlgorithmCreateFunc;

namespace mer::sim {

// The wheels' collision shape. sphere: radius wheel_radius_m (sphere–triangle contact, cheap;
// the contact is always under the hub, so side-slope wheel edges are not modelled). cylinder:
// the true 25 cm × 16 cm wheel (GJK against each triangle, several times dearer).
enum class WheelShape : std::uint8_t { sphere, cylinder };

struct PhysicsConfig {
  double dt_s = 1.0 / 32.0;        // fixed step; 0.125 s must be an integer number of steps
  int solver_iterations = 15;      // [1, 200]
  double friction = 0.8;           // wheel/body–ground Coulomb friction (terrain and rocks)
  double heightfield_m = 0.1;      // grid spacing of the Bullet height field (terrain resampled)
  WheelShape wheel_shape = WheelShape::sphere;
  double settle_s = 1.0;           // create(): simulated time the rover settles on the ground
  double settle_hold_torque_nm = 40.0;  // every motor holds its joint with this while settling
  // Reflected rotor inertia J_rotor * N^2 added to each wheel / steering joint (kg m^2); 0 = the
  // bare link. SimHardware sets both from MotorParams.
  double wheel_armature_kgm2 = 0.0;
  double steer_armature_kgm2 = 0.0;
  // Slip: the shear curve's scale (0 = no traction slip) and the traction ratio's filter.
  double shear_slip = 0.13;
  double slip_filter_s = 0.25;
  // Rest (no stepping while parked): on/off, the window and the tolerances that define it.
  bool rest_freeze = true;
  double rest_window_s = 1.0;
  double rest_tolerance_m = 1e-3;
  double rest_tolerance_rad = 2e-4;
  RoverModel model{};
};

struct GroundGrid;  // the height field as the wheel–ground collision algorithm sees it (.cpp)

// The rover's joints beyond the motors (kernel::Motor indices 0..9 name the motor joints).
enum class Suspension : std::uint8_t { rocker_left, rocker_right, bogie_left, bogie_right };

// Base (body) kinematics in the world, at the body's centre (RoverModel::body.centre_m).
struct BodyKinematics {
  Vec3 p_WB{};
  std::array<double, 4> q_WB{1.0, 0.0, 0.0, 0.0};  // (w, x, y, z)
  Vec3 v_WB{};  // linear velocity of the body centre, world frame
  Vec3 w_WB{};  // angular velocity, world frame
};

class RoverPhysics {
 public:
  // Builds the world from the terrain (copied; the caller's object need not outlive this) and
  // places the rover with its R origin over (x_m, y_m), heading heading_rad, tilted to the local
  // ground plane, wheels 3 mm above the ground, then lets it settle for config.settle_s with every
  // motor holding still. Errors: a config value out of range (dt must divide 0.125 s), a start
  // outside the terrain, a height field with too many points. A rover that has not come to rest
  // after settling is not an error (settle_speed_mps() says how fast it still moves): the run
  // goes on and the kernel judges the attitude and the suspension before any motion.
  [[nodiscard]] static tl::expected<std::unique_ptr<RoverPhysics>, std::string> create(
      const Terrain& terrain, double x_m, double y_m, double heading_rad, const PhysicsConfig& config);

  ~RoverPhysics();
  RoverPhysics(const RoverPhysics&) = delete;
  RoverPhysics& operator=(const RoverPhysics&) = delete;

  // Motor `motor` (kernel::Motor index) drives its joint at velocity_rad_per_s with at most
  // max_torque_nm (≥ 0; 0 = free joint) during the following steps.
  void set_motor(std::size_t motor, double velocity_rad_per_s, double max_torque_nm);
  // Advances exactly one dt (stepSimulation(dt, 0)).
  void step();
  // A locked joint is held at the angle it had when it was locked. Not rigid (an idle,
  // non-back-drivable gear train): its motor becomes a position servo on that angle (velocity 0,
  // the motor's torque limit; Bullet's ERP term drives any error back), so a rover parked on a
  // slope does not creep — the old per-step angle reset let the body roll on by what PGS left of
  // each step (~5 cm in 2 s nose-up on 20 deg; now < 1 mm). Rigid (a jammed gear train, the stall
  // fault): additionally its angle is reset and its velocity zeroed after every step.
  void set_locked(std::size_t motor, bool locked, bool rigid = false);

  [[nodiscard]] double dt_s() const { return config_.dt_s; }
  [[nodiscard]] int steps_per_cycle() const { return steps_per_cycle_; }
  [[nodiscard]] double time_s() const;  // simulated time since the end of settling
  [[nodiscard]] const PhysicsConfig& config() const { return config_; }

  [[nodiscard]] double joint_position_rad(std::size_t motor) const;
  [[nodiscard]] double joint_velocity_rad_per_s(std::size_t motor) const;
  // Torque the motor applied during the last step (its impulse / dt), signed along the joint axis.
  [[nodiscard]] double applied_torque_nm(std::size_t motor) const;
  [[nodiscard]] double suspension_rad(Suspension joint) const;
  [[nodiscard]] BodyKinematics body() const;
  [[nodiscard]] TrueRoverState true_state() const;
  // True while the body box touches the terrain or a rock (penetration ≥ 0).
  [[nodiscard]] bool body_contact() const;
  // Number of wheel contact points in the last step (diagnostics).
  [[nodiscard]] std::size_t wheel_contact_count() const;
  // Current slip under wheel k (0..5): traction slip combined with the soil patch.
  [[nodiscard]] double wheel_slip(std::size_t wheel) const { return slip_.at(wheel); }
  // The filtered rover-level traction ratio and the slip it gives (see the header comment).
  [[nodiscard]] double traction_ratio() const { return traction_ratio_; }
  [[nodiscard]] double traction_slip() const { return traction_slip_; }
  // True while the rover is at rest and the world is not stepped.
  [[nodiscard]] bool resting() const { return resting_; }
  // Steps skipped at rest since create() (the clock advanced, the world was not stepped).
  [[nodiscard]] std::uint64_t skipped_steps() const { return skipped_steps_; }
  // Body speed at the end of settling (m/s): a start the rover could not settle on (a steep
  // slope, a rock, a spike) shows here; the run goes on and the flight software sees it.
  [[nodiscard]] double settle_speed_mps() const { return settle_speed_mps_; }
  // FNV-1a 64 over the bytes of base position, base quaternion and the 14 joint angles.
  [[nodiscard]] std::uint64_t state_hash() const;

 private:
  RoverPhysics(Terrain terrain, const PhysicsConfig& config);
  // create()'s construction, in the order the world needs it.
  tl::expected<void, std::string> build(double x_m, double y_m, double heading_rad);
  void build_world();
  tl::expected<void, std::string> build_ground();
  void build_rocks();
  void build_rover();
  void place_rover(double x_m, double y_m, double heading_rad);
  void build_colliders();
  void build_constraints();
  tl::expected<void, std::string> settle(double x_m, double y_m);
  void update_traction_slip();
  void update_rest();

  Terrain terrain_;
  PhysicsConfig config_;
  int steps_per_cycle_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t settle_steps_ = 0;
  std::uint64_t skipped_steps_ = 0;
  double settle_speed_mps_ = 0.0;

  std::unique_ptr<btDefaultCollisionConfiguration> collision_config_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btBroadphaseInterface> broadphase_;
  std::unique_ptr<btMultiBodyConstraintSolver> solver_;
  std::unique_ptr<btMultiBodyDynamicsWorld> world_;

  std::vector<double> heightfield_m_;  // must outlive the shape (Bullet reads it in place)
  std::unique_ptr<GroundGrid> ground_grid_;  // the same grid, for the wheel–ground algorithm
  std::vector<std::unique_ptr<btCollisionAlgorithmCreateFunc>> ground_algorithms_;
  std::unique_ptr<btHeightfieldTerrainShape> ground_shape_;
  std::unique_ptr<btCollisionObject> ground_;
  std::vector<std::unique_ptr<btCollisionShape>> rock_shapes_;
  std::vector<std::unique_ptr<btCollisionObject>> rocks_;

  std::unique_ptr<btMultiBody> rover_;
  std::unique_ptr<btCollisionShape> body_shape_;
  std::unique_ptr<btCollisionShape> wheel_shape_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;  // body first, then 6 wheels
  std::unique_ptr<btCollisionShape> marker_shape_;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> markers_;  // links 0..7: island membership only
  std::array<std::unique_ptr<btMultiBodyJointMotor>, 10> motors_;
  std::array<double, 10> motor_max_torque_nm_{};
  std::array<double, 10> motor_velocity_rad_per_s_{};  // motor side, before slip
  std::array<double, 6> slip_{};
  double traction_ratio_ = 0.0;
  double traction_slip_ = 0.0;
  bool resting_ = false;
  int rest_count_ = 0;
  std::array<double, 11> rest_anchor_{};  // base position, quaternion (x y z w), the 4 suspension joints
  std::array<double, 6> slip_angle_rad_{};
  std::array<bool, 10> locked_{};
  std::array<bool, 10> rigid_{};
  std::array<double, 10> locked_rad_{};
  std::unique_ptr<btMultiBodyGearConstraint> differential_;
  // Suspension hard stops (rocker L R, bogie L R): in the world only while a joint is near one.
  std::array<std::unique_ptr<btMultiBodyJointLimitConstraint>, 4> stops_;
  std::array<bool, 4> stop_active_{};
  void update_stops();
};

}  // namespace mer::sim
