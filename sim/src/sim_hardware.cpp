// sim_hardware.cpp — see sim_hardware.hpp.
#include "mer/sim/sim_hardware.hpp"

#include <cmath>

#include "mer/platform/math.hpp"

namespace mer::sim {
namespace {

std::array<MotorController, 10> make_controllers(const SimHardwareConfig& c) {
  return {MotorController(c.wheel_motor), MotorController(c.wheel_motor), MotorController(c.wheel_motor),
          MotorController(c.wheel_motor), MotorController(c.wheel_motor), MotorController(c.wheel_motor),
          MotorController(c.steer_motor), MotorController(c.steer_motor), MotorController(c.steer_motor),
          MotorController(c.steer_motor)};
}

}  // namespace

tl::expected<std::unique_ptr<SimHardware>, std::string> SimHardware::create(const Terrain& terrain, double x_m,
                                                                            double y_m, double heading_rad,
                                                                            const SimHardwareConfig& config,
                                                                            std::uint64_t seed) {
  PhysicsConfig physics_config = config.physics;
  physics_config.wheel_armature_kgm2 = reflected_inertia_kgm2(config.wheel_motor);
  physics_config.steer_armature_kgm2 = reflected_inertia_kgm2(config.steer_motor);
  auto built = RoverPhysics::create(terrain, x_m, y_m, heading_rad, physics_config);
  if (!built) return tl::unexpected(built.error());
  return std::unique_ptr<SimHardware>(new SimHardware(std::move(*built), config, seed));
}

SimHardware::SimHardware(std::unique_ptr<RoverPhysics> physics, const SimHardwareConfig& config, std::uint64_t seed)
    : physics_(std::move(physics)), config_(config), engine_(seed), controllers_(make_controllers(config)) {
  for (std::size_t i = 0; i < 10; ++i) encoder_zero_rad_[i] = physics_->joint_position_rad(i);
  truth_ = physics_->true_state();
}

platform::HardwareFrame SimHardware::exchange(const platform::ActuatorFrame& cmd) {
  RoverPhysics& p = *physics_;
  const int steps = p.steps_per_cycle();
  const double dt = p.dt_s();
  const double tick_s = kCycle_s / kTicksPerCycle;
  const BodyKinematics start = p.body();
  for (std::size_t i = 0; i < 10; ++i) {
    if (faults_.encoder_loss[i] && !encoder_was_lost_[i]) {
      encoder_frozen_rad_[i] = p.joint_position_rad(i) - encoder_zero_rad_[i];
    }
    encoder_was_lost_[i] = faults_.encoder_loss[i];
  }
  for (int s = 0; s < steps; ++s) {
    // Ticks k of the cycle with k·steps/125 in [s, s+1).
    const int tick_begin = (kTicksPerCycle * s + steps - 1) / steps;
    const int tick_end = (kTicksPerCycle * (s + 1) + steps - 1) / steps;
    for (std::size_t i = 0; i < 10; ++i) {
      const double q = p.joint_position_rad(i) - encoder_zero_rad_[i];
      const bool allowed = !faults_.overheat[i] && !faults_.encoder_loss[i];
      const MotorStepCommand out =
          controllers_[i].plan_step(cmd.motors[i], q, p.joint_velocity_rad_per_s(i), tick_end - tick_begin, tick_s, allowed);
      // A stall fault jams the joint; an idle motor's gear train is not back-drivable.
      p.set_locked(i, faults_.stall[i] || !controllers_[i].driving(), /*rigid=*/faults_.stall[i]);
      p.set_motor(i, out.velocity_rad_per_s, out.max_torque_nm);
    }
    p.step();
    for (std::size_t i = 0; i < 10; ++i) {
      controllers_[i].finish_step(p.applied_torque_nm(i), p.joint_position_rad(i) - encoder_zero_rad_[i],
                                  p.joint_velocity_rad_per_s(i), dt, faults_.stall[i]);
    }
  }
  ++cycles_;
  truth_ = p.true_state();

  platform::HardwareFrame frame;
  frame.t_s = static_cast<double>(cycles_) * kCycle_s;
  frame.imu = synthesize_imu(start, p.body(), kCycle_s, p.config().model.mars_gravity_mps2, config_.noise, faults_,
                             engine_);
  const double pot_sigma = math::deg_to_rad(config_.noise.pot_deg);
  for (std::size_t k = 0; k < 4; ++k) {
    frame.steer_pot_rad[k] = truth_.steer_rad[k] + pot_sigma * draw_gaussian(engine_);
  }
  frame.steer_pot_valid = !faults_.pot_bad;
  if (faults_.pot_bad) frame.steer_pot_rad[0] = 4.0;
  frame.rocker_left_rad = truth_.rocker_left_rad + pot_sigma * draw_gaussian(engine_);
  frame.rocker_right_rad = truth_.rocker_right_rad + pot_sigma * draw_gaussian(engine_);
  frame.bogie_left_rad = truth_.bogie_left_rad + pot_sigma * draw_gaussian(engine_);
  frame.bogie_right_rad = truth_.bogie_right_rad + pot_sigma * draw_gaussian(engine_);
  for (std::size_t i = 0; i < 10; ++i) {
    platform::MotorReading& r = frame.motors[i];
    const MotorController& c = controllers_[i];
    const double noise = config_.noise.current_a * draw_gaussian(engine_);
    r.current_a = c.current_a() > 0.0 ? std::fabs(c.current_a() + noise) : 0.0;
    r.stalled = c.stalled();
    r.overheated = faults_.overheat[i];
    r.encoder_fault = faults_.encoder_loss[i];
    if (faults_.encoder_loss[i]) {
      r.position_rad = encoder_frozen_rad_[i];
      r.rate_rad_per_s = 0.0;
    } else {
      r.position_rad = p.joint_position_rad(i) - encoder_zero_rad_[i];
      r.rate_rad_per_s = p.joint_velocity_rad_per_s(i);
    }
    r.at_goal = std::fabs(cmd.motors[i].goal_rad - r.position_rad) <= c.params().dead_band_rad;
  }
  frame.contact_switch = faults_.contact_switch || p.body_contact();
  frame.idd_stowed = !faults_.idd_unstowed;
  return frame;
}

}  // namespace mer::sim
