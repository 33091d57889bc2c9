// DRIVE: primitive execution (drive.hpp).
#include "drive.hpp"

#include <algorithm>
#include <cmath>

#include "param_mirror.hpp"

namespace mer::platform {

namespace {
using math::deg_to_rad;
using math::kTwoPi;
constexpr std::uint16_t kWheelMask = kWheelMotorMask;
constexpr std::uint16_t kSteerMask = kSteerMotorMask;
}  // namespace

void Drive::receive(const Envelope& e, Bus& bus) {
  if (const auto* m = std::get_if<MotorStatus>(&e.body)) {
    motors_ = *m;
  } else if (const auto* p = std::get_if<PoseEstimate>(&e.body)) {
    pose_ = *p;
  } else if (const auto* i = std::get_if<ImuState>(&e.body)) {
    imu_ = *i;
  } else if (const auto* g = std::get_if<MotionGranted>(&e.body); g != nullptr && e.from == ObjectId::krn) {
    start(g->grant, bus);
  } else if (std::holds_alternative<MotorsStop>(e.body)) {
    stop(bus, false);
  } else if (const auto* pc = std::get_if<ParamChanged>(&e.body)) {
    apply_param_change(params_, *pc, ObjectId::drive, log_, bus.now_s());
  }
}

void Drive::corrupt_tables() noexcept {
  // A single-event upset: one bit of the first steering table's knot count (bit 4 of its first
  // byte, little-endian: the same bit earlier versions flipped through a byte pointer).
  tables_.steer_vs_curvature[0].count ^= 0x10U;
}

std::uint16_t Drive::wheel_group(std::uint16_t& free_mask) const {
  std::uint16_t mask = kWheelMask;
  free_mask = 0;
  const auto disabled = static_cast<unsigned>(params_.get("drive.disabled_wheel"));
  if (disabled >= 1 && disabled <= 6 && params_.get("drive.wheel_dragging") != 0.0) {
    mask = static_cast<std::uint16_t>(mask & ~(1U << (disabled - 1)));
    free_mask = static_cast<std::uint16_t>(1U << (disabled - 1));
  }
  return mask;
}

void Drive::command_steering(const CornerAngles& target, Bus& bus) {
  steer_target_ = target;
  MotorGroupCommand g;
  g.mask = kSteerMask;
  double worst = 0.0;
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    g.goal_rad[6 + c] = target[c];
    worst = std::max(worst, std::fabs(target[c] - motors_.position_rad[6 + c]));
  }
  g.duration_s = worst / deg_to_rad(params_.get("drive.steer_rate_dps"));
  g.grant = grant_ ? grant_->serial() : 0U;
  bus.post(ObjectId::drive, ObjectId::mot, g);
  phase_ = Phase::steering;
  phase_started_s_ = bus.now_s();
}

void Drive::start(const kernel::MotionGrant& grant, Bus& bus) {
  grant_ = grant;
  const kernel::Primitive& p = grant.primitive();
  odometry_at_start_ = pose_.odometry_m;
  switch (p.kind) {
    case kernel::PrimitiveKind::arc: {
      auto plan = plan_arc(geometry_, p.curvature_per_m, p.length_m);
      if (!plan) return fail(bus, "DRIVE: arc cannot be planned");
      arc_ = *plan;
      CornerAngles steer = arc_.steer_rad;
      if (params_.get("drive_tables_enabled") != 0.0) {
        if (const auto t = table_steering(tables_, p.curvature_per_m)) steer = *t;
      }
      command_steering(steer, bus);
      break;
    }
    case kernel::PrimitiveKind::turn_in_place: {
      auto plan = plan_turn_in_place(geometry_, p.turn_rad);
      if (!plan) return fail(bus, "DRIVE: turn cannot be planned");
      turn_ = *plan;
      command_steering(turn_.steer_rad, bus);
      break;
    }
    case kernel::PrimitiveKind::steer: {
      command_steering(p.steer_rad, bus);
      break;
    }
    case kernel::PrimitiveKind::cal_steering: {
      cal_index_ = 0;
      cal_bad_ = false;
      command_steering(cal_target(0), bus);
      phase_ = Phase::calibrating;
      break;
    }
  }
}

CornerAngles Drive::cal_target(std::size_t i) noexcept {
  constexpr std::array<double, 3> kSweep_deg = {20.0, -20.0, 0.0};
  const double a = deg_to_rad(kSweep_deg[std::min<std::size_t>(i, 2)]);
  return {a, a, a, a};
}

void Drive::fail(Bus& bus, const char* why) {
  log_.add(bus.now_s(), NoteLog{why});
  stop(bus, false);
}

void Drive::stop(Bus& bus, bool nominal) {
  bus.post(ObjectId::drive, ObjectId::mot, MotorGroupCommand{.stop = true});
  if (grant_) {
    const double odo = pose_.odometry_m - odometry_at_start_;
    bus.post(ObjectId::drive, ObjectId::mobm, PrimitiveEnded{grant_->serial(), nominal, odo});
    log_.add(bus.now_s(), PrimitiveEndLog{grant_->serial(), nominal, odo});
  }
  grant_.reset();
  phase_ = Phase::idle;
}

void Drive::finish(Bus& bus) {
  bus.post(ObjectId::drive, ObjectId::krn,
           KernelInput{kernel::SubsystemReport{kernel::Report::primitive_done}});
  stop(bus, true);
}

bool Drive::steering_reached() const noexcept {
  const double tol = deg_to_rad(params_.get("drive.steer_tolerance_deg"));
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    const double measured = motors_.steer_pot_valid ? motors_.steer_pot_rad[c] : motors_.position_rad[6 + c];
    if (std::fabs(measured - steer_target_[c]) > tol) return false;
  }
  return true;
}

void Drive::start_wheels(Bus& bus) {
  const kernel::Primitive& p = grant_->primitive();
  const PerWheel& revs = p.kind == kernel::PrimitiveKind::arc ? arc_.revolutions : turn_.revolutions;
  const PerWheel& path = p.kind == kernel::PrimitiveKind::arc ? arc_.path_m : turn_.path_m;
  const PerWheel& speed = p.kind == kernel::PrimitiveKind::arc ? arc_.speed_m_per_s : turn_.speed_m_per_s;
  // A turn in place ends on the gyro heading, not on the wheels: give the wheels room to spare.
  const double reach = p.kind == kernel::PrimitiveKind::arc ? 1.0 : 1.5;
  MotorGroupCommand g;
  g.mask = wheel_group(g.free_mask);
  double duration = 0.0;
  for (std::size_t w = 0; w < kWheelCount; ++w) {
    wheel_start_[w] = motors_.position_rad[w];
    g.goal_rad[w] = wheel_start_[w] + reach * revs[w] * kTwoPi;
    if (speed[w] > 0.0) duration = std::max(duration, reach * std::fabs(path[w]) / speed[w]);
  }
  g.duration_s = duration;
  g.grant = grant_->serial();
  yaw_at_start_ = imu_.yaw_rad;
  bus.post(ObjectId::drive, ObjectId::mot, g);
  phase_ = Phase::driving;
  phase_started_s_ = bus.now_s();
}

void Drive::tick(double t_s, Bus& bus) {
  // Drive tables: verified every cycle (a CRC over a few hundred bytes); changes are reported.
  const kernel::Report tables = tables_report(tables_);
  if (!tables_reported_ || tables != last_tables_) {
    bus.post(ObjectId::drive, ObjectId::krn, KernelInput{kernel::SubsystemReport{tables}});
    last_tables_ = tables;
    tables_reported_ = true;
  }
  // The kernel's 8 Hz monitoring sample.
  if (imu_.valid) last_attitude_ = imu_.q_SB;
  kernel::SensorSample s;
  // SAPP holds the last attitude through a dropout shorter than its IMU timeout.
  s.q_SB = math::to_kernel(last_attitude_);
  s.attitude_valid = sapp_attitude_valid();
  s.rocker_rad = motors_.rocker_left_rad;
  s.bogie_left_rad = motors_.bogie_left_rad;
  s.bogie_right_rad = motors_.bogie_right_rad;
  s.current_a = motors_.current_a;
  s.motor_fault_bits = motors_.fault_bits;
  s.contact_switch = motors_.contact_switch;
  s.pose_valid = pose_.valid;
  s.pose = pose_.pose;
  bus.post(ObjectId::drive, ObjectId::krn, KernelInput{s});
  progress(t_s, bus);
}

bool Drive::sapp_attitude_valid() const noexcept { return imu_.valid || pose_.valid; }

void Drive::progress(double /*t_s*/, Bus& bus) {
  if (!grant_) return;
  switch (phase_) {
    case Phase::idle: return;
    case Phase::steering: return progress_steering(bus);
    case Phase::driving: return progress_driving(bus);
    case Phase::calibrating: return progress_calibrating(bus);
  }
}

void Drive::progress_steering(Bus& bus) {
  if (!steering_reached()) return;
  if (grant_->primitive().kind == kernel::PrimitiveKind::steer) return finish(bus);
  start_wheels(bus);
}

void Drive::progress_driving(Bus& bus) {
  if (grant_->primitive().kind == kernel::PrimitiveKind::arc) {
    PerWheel rotated{};
    for (std::size_t w = 0; w < kWheelCount; ++w) rotated[w] = (motors_.position_rad[w] - wheel_start_[w]) / kTwoPi;
    if (arc_terminated(arc_, rotated)) return finish(bus);
    // MOT completed the wheel group (every wheel at its goal within its controller's dead band,
    // no fault): the wheels have turned what was planned, even if the last hundredth of a radian
    // leaves "half the wheels rotated the precomputed amount" just unmet. Idle motors are
    // unpowered, so nothing would close that gap before the step timeout.
    if (!motors_.group_active && (motors_.fault_bits & kWheelMask) == 0 &&
        bus.now_s() - phase_started_s_ > 2 * kCycle_s) {
      finish(bus);
    }
    return;
  }
  const double turned = imu_.yaw_rad - yaw_at_start_;
  if (turn_terminated(turn_, turned, deg_to_rad(params_.get("drive.turn_tolerance_deg")))) return finish(bus);
  if (!motors_.group_active && bus.now_s() - phase_started_s_ > 2 * kCycle_s) finish(bus);
}

void Drive::progress_calibrating(Bus& bus) {
  if (!steering_reached() && (motors_.fault_bits & kSteerMask) == 0) {
    // A pot that disagrees with its encoder never reaches: judged when MOT's group is done.
    if (motors_.group_active || bus.now_s() - phase_started_s_ < 4 * kCycle_s) return;
  }
  // At a sweep point: every pot must read valid and agree with its motor's encoder.
  for (std::size_t c = 0; c < kCornerCount; ++c) {
    if (!motors_.steer_pot_valid || std::fabs(motors_.steer_pot_rad[c] - motors_.position_rad[6 + c]) > deg_to_rad(2.0)) {
      cal_bad_ = true;
    }
  }
  if (cal_bad_) {
    bus.post(ObjectId::drive, ObjectId::krn, KernelInput{kernel::SubsystemReport{kernel::Report::pot_bad}});
    log_.add(bus.now_s(), NoteLog{"DRIVE: CAL_STEERING found a bad potentiometer"});
    return stop(bus, false);
  }
  if (++cal_index_ >= 3) return finish(bus);
  command_steering(cal_target(cal_index_), bus);
  phase_ = Phase::calibrating;
}

}  // namespace mer::platform
