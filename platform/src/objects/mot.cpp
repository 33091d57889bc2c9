// MOT: motor groups (mot.hpp).
#include "mot.hpp"

#include <algorithm>
#include <cmath>

#include <string>

namespace mer::platform {

std::string_view name(MotRefusal r) noexcept {
  switch (r) {
    case MotRefusal::not_drive: return "not_drive";
    case MotRefusal::no_live_grant: return "no_live_grant";
    case MotRefusal::stale_grant: return "stale_grant";
    case MotRefusal::wheels_not_granted: return "wheels_not_granted";
    case MotRefusal::motor_fault: return "motor_fault";
  }
  return "?";
}

void Mot::receive(const Envelope& e, Bus& bus) {
  if (const auto* hw = std::get_if<HwReadings>(&e.body)) {
    on_readings(hw->frame, bus);
  } else if (const auto* g = std::get_if<MotorGroupCommand>(&e.body)) {
    on_group(*g, e.from, bus.now_s());
  } else if (const auto* issued = std::get_if<GrantIssued>(&e.body)) {
    if (e.from == ObjectId::krn) grant_ = LiveGrant{issued->serial, issued->kind};
  } else if (const auto* revoked = std::get_if<GrantRevoked>(&e.body)) {
    if (e.from == ObjectId::krn && grant_ && grant_->serial == revoked->serial) {
      grant_.reset();
      if (active_) hold_all();  // nothing runs past its grant
    }
  }
}

std::optional<MotRefusal> Mot::refusal(const MotorGroupCommand& g, ObjectId from) const noexcept {
  if (from != ObjectId::drive) return MotRefusal::not_drive;
  if (!grant_) return MotRefusal::no_live_grant;
  if (g.grant != grant_->serial) return MotRefusal::stale_grant;
  const bool steering_only = grant_->kind == kernel::PrimitiveKind::steer ||
                             grant_->kind == kernel::PrimitiveKind::cal_steering;
  if (steering_only && (g.mask & kWheelMotorMask) != 0) return MotRefusal::wheels_not_granted;
  return std::nullopt;
}

void Mot::hold_all() noexcept {
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) hold_[i] = status_.position_rad[i];
  active_ = false;
  group_ = 0;
}

void Mot::on_group(const MotorGroupCommand& g, ObjectId from, double now_s) {
  if (g.stop) {
    hold_all();
    return;
  }
  if (const auto why = refusal(g, from)) {
    hold_all();
    log_.add(now_s, MotRefusalLog{from, g.grant, *why});
    log_.add(now_s, NoteLog{"MOT: group refused (" + std::string(name(*why)) + ") from " +
                            std::string(name(from)) + ", grant " + std::to_string(g.grant)});
    return;
  }
  if ((g.mask & status_.fault_bits) != 0) {  // a faulted motor cannot join a group
    hold_all();
    log_.add(now_, MotRefusalLog{from, g.grant, MotRefusal::motor_fault});
    log_.add(now_, NoteLog{"MOT: group refused, a motor in it has a fault"});
    return;
  }
  // Motors of a group still finishing keep their goal as the position they hold.
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
    if (active_ && in_mask(group_, i) && !in_mask(g.mask, i)) hold_[i] = goal_[i];
  }
  group_ = g.mask;
  active_ = group_ != 0;
  const double duration = std::max(g.duration_s, kCycle_s);
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
    if (in_mask(group_, i)) {
      goal_[i] = g.goal_rad[i];
      // Paper §4: maximum velocities scaled so that all motors complete simultaneously.
      rate_[i] = std::max(std::fabs(goal_[i] - status_.position_rad[i]) / duration, 1e-3);
    }
  }
}

void Mot::on_readings(const HardwareFrame& f, Bus& bus) {
  now_ = f.t_s;
  std::uint16_t faults = 0;
  bool group_done = true;
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
    const MotorReading& m = f.motors[i];
    status_.position_rad[i] = m.position_rad;
    status_.current_a[i] = m.current_a;
    status_.at_goal[i] = m.at_goal;
    if (m.stalled || m.overheated || m.encoder_fault) faults = static_cast<std::uint16_t>(faults | (1U << i));
    if (in_mask(group_, i) && !m.at_goal) group_done = false;
  }
  status_.fault_bits = faults;
  // Paper §4: should any motor of the group fault, all motors of the group are shut down.
  if (active_ && (faults & group_) != 0) {
    log_.add(now_, NoteLog{"MOT: motor fault in the running group; group stopped"});
    hold_all();
  } else if (active_ && group_done) {
    active_ = false;
    for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
      if (in_mask(group_, i)) hold_[i] = goal_[i];
    }
    group_ = 0;
  }
  status_.group_active = active_;
  status_.steer_pot_rad = f.steer_pot_rad;
  status_.steer_pot_valid = f.steer_pot_valid;
  status_.rocker_left_rad = f.rocker_left_rad;
  status_.rocker_right_rad = f.rocker_right_rad;
  status_.bogie_left_rad = f.bogie_left_rad;
  status_.bogie_right_rad = f.bogie_right_rad;
  status_.contact_switch = f.contact_switch;
  status_.idd_stowed = f.idd_stowed;
  if (!initialised_) {
    for (std::size_t i = 0; i < kernel::kMotorCount; ++i) hold_[i] = status_.position_rad[i];
    initialised_ = true;
  }
  for (const ObjectId to : {ObjectId::drive, ObjectId::sapp, ObjectId::acm}) bus.post(ObjectId::mot, to, status_);
}

ActuatorFrame Mot::actuators() const noexcept {
  ActuatorFrame out;
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
    MotorCommand& c = out.motors[i];
    if (active_ && in_mask(group_, i)) {
      c = {true, goal_[i], rate_[i]};
    } else {
      // Unpowered: the drive and steering gear trains are not back-drivable, so an idle motor's
      // joint stays where it stopped without current (a wheel left out of the group to be
      // dragged, free_mask, is unpowered the same way). Powered holding made the six wheel
      // position loops fight through the ground while parked: 0.2-0.3 A each and a creeping rover.
      c = {false, hold_[i], 0.0};
    }
  }
  return out;
}

}  // namespace mer::platform
