// motor_controller.hpp — the simulated motor-control FPGA: one position controller per motor.
//
// Each controller follows its platform::MotorCommand: a setpoint moves toward goal_rad at no more
// than max_rate_rad_per_s (the rate limit), and a PID loop at 1 kHz turns setpoint − position into a
// joint velocity command (setpoint rate feed-forward + Kp·e + Ki·∫e + Kd·ė). The Bullet joint is
// a velocity servo (btMultiBodyJointMotor) limited to the motor's torque, so the physics step
// receives the mean of the 1 kHz velocity commands over the step, with max torque = torque_max.
//
// Why this split: the physics runs at dt (1/80 s) and cannot observe the joint between steps, so
// each 1 ms tick runs on the joint state extrapolated to first order from the last step
// (q + q̇·τ, τ = tick time since the step began). The rate limiter, the integrator, the dead band
// and the stall timer therefore all run at the FPGA's 1 kHz, while the plant sees one command per
// step. A step of 12.5 ms holds 12 or 13 ticks (125 per 8 Hz cycle).
//
// DC-motor model (numbers assumed, MER-like: brushed Maxon-class motors behind high-ratio gear
// heads, not from the paper): winding current I = |τ_joint| / (Kt · N · η) + I₀ while driving.
//   wheel: N = 1500, Kt = 0.0234 N·m/A, η = 0.6 (21 N·m/A at the wheel), I₀ = 0.15 A,
//          τ_max = 40 N·m (current limit ≈ 2.05 A), ≤ 1.5 rad/s;
//   steer: N = 2000, Kt = 0.0234 N·m/A, η = 0.5 (23.4 N·m/A), I₀ = 0.10 A, τ_max = 25 N·m, ≤ 0.5 rad/s.
// A disabled motor (or one stopped by an overheat/encoder fault) draws no current; its gear train
// is not back-drivable: SimHardware locks the joint where it stopped (RoverPhysics::set_locked),
// because a zero-velocity servo at hold_torque_nm creeps on slopes under Bullet's iterative solver
// (the lock holds the angle with a position servo at hold_torque_nm).
//
// Status: at_goal = |goal − position| ≤ dead band; stalled = driving, |goal − position| > dead
// band, |rate| < stall_rate_rad_per_s and torque at ≥ 95 % of τ_max continuously for > stall_time_s.
//
//   mer::sim::MotorController wheel(mer::sim::wheel_motor_params());
//   auto out = wheel.plan_step(cmd, q_enc, qdot, /*ticks=*/12, /*dt_s=*/0.0125, /*drive=*/true);
//   physics.set_motor(0, out.velocity_rad_per_s, out.max_torque_nm);  physics.step();
//   wheel.finish_step(physics.applied_torque_nm(0), q_enc_after, qdot_after, 0.0125, /*blocked=*/false);
#pragma once

#include "mer/platform/hardware.hpp"

namespace mer::sim {

struct MotorParams {
  double gear_ratio = 1500.0;
  double kt_nm_per_a = 0.0234;    // motor torque constant
  // Rotor inertia (assumed: a 20–25 mm brushed DC motor, ~1e-6 kg m^2). Through the gear train
  // the joint sees J_rotor * N^2 (2.25 kg m^2 at a wheel, 4 kg m^2 at a steering joint), more
  // than the wheel itself (0.02 kg m^2); RoverPhysics adds it to the joint (its "armature").
  double rotor_inertia_kgm2 = 1.0e-6;
  double gear_efficiency = 0.6;
  double no_load_current_a = 0.15;
  double torque_max_nm = 40.0;    // at the joint (current limit)
  double hold_torque_nm = 40.0;   // non-back-drivable gear train when not driven
  double max_speed_rad_per_s = 1.5;     // joint velocity command limit
  double kp_per_s = 3.0;          // velocity command per rad of error (8 made the six wheel loops,
                                  // coupled through the ground, fight hard enough to fold a bogie)
  double ki_per_s2 = 2.0;
  double kd = 0.0;                // s·(1/s): velocity command per rad/s of error rate
  double integral_limit_rad_s = 0.05;  // anti-windup bound on ∫e
  // Bound on |Kp·e + Ki·∫e + Kd·ė| (the feedback added to the rate feed-forward). The six wheels
  // are coupled through the ground and Bullet's PGS solver does not let one slip to its own
  // setpoint, so position errors left by steering or an arc persist; unbounded feedback made
  // the loops fight (≈1 A a wheel) until a bogie folded when backing up (flat-arcs.yaml).
  double max_correction_rad_per_s = 0.15;
  double dead_band_rad = 0.01;
  double stall_rate_rad_per_s = 0.01;
  double stall_time_s = 1.0;
};

[[nodiscard]] MotorParams wheel_motor_params();
[[nodiscard]] MotorParams steer_motor_params();
// The rotor inertia reflected to the joint: J_rotor * N^2.
[[nodiscard]] inline double reflected_inertia_kgm2(const MotorParams& p) {
  return p.rotor_inertia_kgm2 * p.gear_ratio * p.gear_ratio;
}

struct MotorStepCommand {
  double velocity_rad_per_s = 0.0;   // joint velocity target for the step
  double max_torque_nm = 0.0;  // torque limit for the step
};

class MotorController {
 public:
  explicit MotorController(const MotorParams& params) : params_(params) {}

  // Runs `ticks` 1 kHz ticks of the loop (tick length tick_s) from the joint state (q_rad,
  // qdot_rad_per_s, encoder frame) at the start of a physics step; returns the step's command.
  // drive_allowed = false (overheat, encoder loss): the controller stops driving the motor.
  MotorStepCommand plan_step(const platform::MotorCommand& cmd, double q_rad, double qdot_rad_per_s, int ticks,
                             double tick_s, bool drive_allowed);
  // After the step: the torque the joint motor applied, the new joint state, the step length, and
  // whether the joint is physically blocked (a stall fault: the motor then pushes at its limit).
  void finish_step(double applied_torque_nm, double q_rad, double qdot_rad_per_s, double dt_s, bool blocked);

  [[nodiscard]] double torque_nm() const { return torque_nm_; }
  [[nodiscard]] double current_a() const { return current_a_; }
  [[nodiscard]] bool stalled() const { return stalled_; }
  [[nodiscard]] bool at_goal() const { return at_goal_; }
  [[nodiscard]] double setpoint_rad() const { return setpoint_rad_; }
  // True while the controller drives its motor (enabled, a valid command, no stopping fault).
  [[nodiscard]] bool driving() const { return driving_; }
  [[nodiscard]] const MotorParams& params() const { return params_; }

 private:
  MotorParams params_;
  bool driving_ = false;  // enabled and allowed during the current step
  bool was_enabled_ = false;
  double goal_rad_ = 0.0;
  double setpoint_rad_ = 0.0;
  double integral_ = 0.0;
  double last_error_ = 0.0;
  double last_command_rad_per_s_ = 0.0;
  double torque_nm_ = 0.0;
  double current_a_ = 0.0;
  double stall_timer_s_ = 0.0;
  bool stalled_ = false;
  bool at_goal_ = false;
  bool correction_saturated_ = false;
};

}  // namespace mer::sim
