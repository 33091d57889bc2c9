// motor_controller.cpp — see motor_controller.hpp.
#include "mer/sim/motor_controller.hpp"

#include <algorithm>
#include <cmath>

namespace mer::sim {

MotorParams wheel_motor_params() { return MotorParams{}; }

MotorParams steer_motor_params() {
  MotorParams p;
  p.gear_ratio = 2000.0;
  p.gear_efficiency = 0.5;
  p.no_load_current_a = 0.10;
  p.torque_max_nm = 25.0;
  p.hold_torque_nm = 25.0;
  p.max_speed_rad_per_s = 0.5;
  p.kp_per_s = 10.0;
  p.dead_band_rad = 0.003;  // 0.17 deg
  p.max_correction_rad_per_s = p.max_speed_rad_per_s;  // one joint per corner: nothing to fight
  return p;
}

MotorStepCommand MotorController::plan_step(const platform::MotorCommand& cmd, double q_rad, double qdot_rad_per_s,
                                            int ticks, double tick_s, bool drive_allowed) {
  goal_rad_ = cmd.goal_rad;
  const bool enabled = cmd.enabled && drive_allowed && std::isfinite(cmd.goal_rad) &&
                       std::isfinite(cmd.max_rate_rad_per_s) && cmd.max_rate_rad_per_s > 0.0;
  if (!enabled) {
    driving_ = false;
    was_enabled_ = false;
    setpoint_rad_ = q_rad;
    integral_ = 0.0;
    last_command_rad_per_s_ = 0.0;
    return {0.0, params_.hold_torque_nm};
  }
  if (!was_enabled_) {  // a fresh start begins from where the joint is, without a jump
    setpoint_rad_ = q_rad;
    integral_ = 0.0;
    last_error_ = 0.0;
    correction_saturated_ = false;
  }
  was_enabled_ = true;
  driving_ = true;
  const double rate = std::fmin(cmd.max_rate_rad_per_s, params_.max_speed_rad_per_s);
  const double max_step = rate * tick_s;
  double sum = 0.0;
  for (int k = 0; k < ticks; ++k) {
    const double before = setpoint_rad_;
    setpoint_rad_ += std::clamp(goal_rad_ - setpoint_rad_, -max_step, max_step);
    const double feed_forward = (setpoint_rad_ - before) / tick_s;
    const double q_est = q_rad + qdot_rad_per_s * tick_s * static_cast<double>(k);
    const double error = setpoint_rad_ - q_est;
    // Integrate only while the last command was not saturated (anti-windup).
    if (std::fabs(last_command_rad_per_s_) < params_.max_speed_rad_per_s && !correction_saturated_) {
      integral_ = std::clamp(integral_ + error * tick_s, -params_.integral_limit_rad_s,
                             params_.integral_limit_rad_s);
    }
    const double derivative = (error - last_error_) / tick_s;
    last_error_ = error;
    // The feedback part is bounded: wheels coupled through the ground cannot all reach their own
    // setpoints, and unbounded corrections make them fight (see MotorParams::max_correction_rad_per_s).
    const double pid = params_.kp_per_s * error + params_.ki_per_s2 * integral_ + params_.kd * derivative;
    const double correction = std::clamp(pid, -params_.max_correction_rad_per_s, params_.max_correction_rad_per_s);
    correction_saturated_ = correction != pid;
    const double command =
        std::clamp(feed_forward + correction, -params_.max_speed_rad_per_s, params_.max_speed_rad_per_s);
    last_command_rad_per_s_ = command;
    sum += command;
  }
  const double velocity = ticks > 0 ? sum / static_cast<double>(ticks) : 0.0;
  return {velocity, params_.torque_max_nm};
}

void MotorController::finish_step(double applied_torque_nm, double q_rad, double qdot_rad_per_s, double dt_s,
                                  bool blocked) {
  at_goal_ = std::fabs(goal_rad_ - q_rad) <= params_.dead_band_rad;
  if (!driving_) {
    torque_nm_ = 0.0;
    current_a_ = 0.0;
    stall_timer_s_ = 0.0;
    stalled_ = false;
    return;
  }
  if (blocked) {  // the joint cannot move: the motor pushes at its current limit
    torque_nm_ = std::fabs(last_command_rad_per_s_) > 1e-6 ? std::copysign(params_.torque_max_nm, last_command_rad_per_s_) : 0.0;
  } else {
    torque_nm_ = applied_torque_nm;
  }
  const double nm_per_a = params_.kt_nm_per_a * params_.gear_ratio * params_.gear_efficiency;
  current_a_ = std::fabs(torque_nm_) / nm_per_a + params_.no_load_current_a;
  const bool stalling = !at_goal_ && std::fabs(qdot_rad_per_s) < params_.stall_rate_rad_per_s &&
                        std::fabs(torque_nm_) >= 0.95 * params_.torque_max_nm;
  stall_timer_s_ = stalling ? stall_timer_s_ + dt_s : 0.0;
  stalled_ = stall_timer_s_ > params_.stall_time_s + 1e-9;  // whole steps: no rounding at the boundary
}

}  // namespace mer::sim
