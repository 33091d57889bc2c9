// MOT, IMU, SAPP and DRIVE: the high-priority 8 Hz objects (flight_software.hpp).
#include "objects.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "mer/platform/ackermann.hpp"

namespace mer::platform {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr std::uint16_t kWheelMask = 0x3F;   // motors 0..5
constexpr std::uint16_t kSteerMask = 0x3C0;  // motors 6..9
constexpr double deg(double d) noexcept { return d * std::numbers::pi / 180.0; }

double wrap_pi(double a) noexcept { return std::remainder(a, kTwoPi); }

kernel::Quaternion multiply(const kernel::Quaternion& a, const kernel::Quaternion& b) noexcept {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}
kernel::Quaternion normalized(const kernel::Quaternion& q) noexcept {
  const double n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  return {q.w / n, q.x / n, q.y / n, q.z / n};
}
// Rotation of `angle` about the unit axis (x, y, z).
kernel::Quaternion axis_angle(double x, double y, double z, double angle) noexcept {
  const double s = std::sin(0.5 * angle);
  return {std::cos(0.5 * angle), x * s, y * s, z * s};
}
// v expressed in the body frame, for q = attitude of the body in the site frame: q^-1 v q.
std::array<double, 3> to_body(const kernel::Quaternion& q, const std::array<double, 3>& v) noexcept {
  const kernel::Quaternion c{q.w, -q.x, -q.y, -q.z};
  const kernel::Quaternion r = multiply(multiply(c, {0.0, v[0], v[1], v[2]}), q);
  return {r.x, r.y, r.z};
}
kernel::Quaternion from_ypr(double yaw, double pitch, double roll) noexcept {
  const kernel::Quaternion qz = axis_angle(0, 0, 1, yaw);
  const kernel::Quaternion qy = axis_angle(0, 1, 0, pitch);
  const kernel::Quaternion qx = axis_angle(1, 0, 0, roll);
  return multiply(multiply(qz, qy), qx);
}
void ypr(const kernel::Quaternion& q, double& yaw, double& pitch, double& roll) noexcept {
  yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  pitch = std::asin(std::clamp(2.0 * (q.w * q.y - q.z * q.x), -1.0, 1.0));
  roll = std::atan2(2.0 * (q.w * q.x + q.y * q.z), 1.0 - 2.0 * (q.x * q.x + q.y * q.y));
}
}  // namespace

// ---- MOT ------------------------------------------------------------------------------------

void Mot::receive(const Envelope& e, Bus& bus) {
  if (const auto* hw = std::get_if<HwReadings>(&e.body)) {
    on_readings(hw->frame, bus);
  } else if (const auto* g = std::get_if<MotorGroupCommand>(&e.body)) {
    on_group(*g);
  }
}

void Mot::hold_all() noexcept {
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) hold_[i] = status_.position_rad[i];
  active_ = false;
  group_ = 0;
}

void Mot::on_group(const MotorGroupCommand& g) {
  if (g.stop) {
    hold_all();
    return;
  }
  free_ = g.free_mask;
  if ((g.mask & status_.fault_bits) != 0) {  // a faulted motor cannot join a group
    hold_all();
    log_.add(now_, NoteLog{"MOT: group refused, a motor in it has a fault"});
    return;
  }
  // Motors of a group still finishing keep their goal as the position they hold.
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
    if (active_ && ((group_ >> i) & 1U) && !((g.mask >> i) & 1U)) hold_[i] = goal_[i];
  }
  group_ = g.mask;
  active_ = group_ != 0;
  const double duration = std::max(g.duration_s, kCycle_s);
  for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
    if ((group_ >> i) & 1U) {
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
    if (((group_ >> i) & 1U) && !m.at_goal) group_done = false;
  }
  status_.fault_bits = faults;
  // Paper §4: should any motor of the group fault, all motors of the group are shut down.
  if (active_ && (faults & group_) != 0) {
    log_.add(now_, NoteLog{"MOT: motor fault in the running group; group stopped"});
    hold_all();
  } else if (active_ && group_done) {
    active_ = false;
    for (std::size_t i = 0; i < kernel::kMotorCount; ++i) {
      if ((group_ >> i) & 1U) hold_[i] = goal_[i];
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
    if (active_ && ((group_ >> i) & 1U)) {
      c = {true, goal_[i], rate_[i]};
    } else if ((free_ >> i) & 1U) {
      c = {false, hold_[i], 0.0};  // unpowered: the wheel is dragged
    } else {
      c = {true, hold_[i], 0.5};   // hold position (brake)
    }
  }
  return out;
}

// ---- IMU ------------------------------------------------------------------------------------

void Imu::receive(const Envelope& e, Bus& bus) {
  const auto* hw = std::get_if<HwReadings>(&e.body);
  if (hw == nullptr) return;
  const ImuReading& r = hw->frame.imu;
  const double t = hw->frame.t_s;
  if (!r.valid) {
    state_.valid = false;
    last_t_ = t;
    for (const ObjectId to : {ObjectId::sapp, ObjectId::drive}) bus.post(ObjectId::imu, to, state_);
    return;
  }
  const double ax = r.accel_mps2[0], ay = r.accel_mps2[1], az = r.accel_mps2[2];
  if (!started_) {
    // Level from the accelerometers, heading from the ground (the start-of-sol pose).
    const double roll = std::atan2(ay, az);
    const double pitch = std::atan2(-ax, std::hypot(ay, az));
    q_ = from_ypr(start_heading_, pitch, roll);
    yaw_unwrapped_ = start_heading_;
    started_ = true;
  } else {
    const double dt = std::max(t - last_t_, 0.0);
    // Propagate with the gyro (mean rate over the cycle) ...
    const double wx = r.rate_rps[0], wy = r.rate_rps[1], wz = r.rate_rps[2];
    const double w = std::sqrt(wx * wx + wy * wy + wz * wz);
    if (w * dt > 0.0) q_ = normalized(multiply(q_, axis_angle(wx / w, wy / w, wz / w, w * dt)));
    // ... and pull roll and pitch toward the accelerometers' gravity (complementary filter, time
    // constant kLevelTau_s): a small rotation about the axis between predicted and measured up.
    const std::array<double, 3> up_pred = to_body(q_, {0.0, 0.0, 1.0});
    const double an = std::sqrt(ax * ax + ay * ay + az * az);
    if (an > 0.0) {
      const std::array<double, 3> up_meas = {ax / an, ay / an, az / an};
      const std::array<double, 3> axis = {up_pred[1] * up_meas[2] - up_pred[2] * up_meas[1],
                                          up_pred[2] * up_meas[0] - up_pred[0] * up_meas[2],
                                          up_pred[0] * up_meas[1] - up_pred[1] * up_meas[0]};
      const double s = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
      const double c = up_pred[0] * up_meas[0] + up_pred[1] * up_meas[1] + up_pred[2] * up_meas[2];
      const double angle = std::atan2(s, c);
      const double gain = std::min(1.0, dt / kLevelTau_s);
      // Rotating the body by -axis moves the predicted up toward the measured one.
      if (s > 1e-12) q_ = normalized(multiply(q_, axis_angle(axis[0] / s, axis[1] / s, axis[2] / s, -gain * angle)));
    }
    double yaw = 0.0, pitch = 0.0, roll = 0.0;
    ypr(q_, yaw, pitch, roll);
    yaw_unwrapped_ += wrap_pi(yaw - wrap_pi(yaw_unwrapped_));
  }
  last_t_ = t;
  double yaw = 0.0;
  state_.valid = true;
  state_.q_SB = q_;
  ypr(q_, yaw, state_.pitch_rad, state_.roll_rad);
  state_.yaw_rad = yaw_unwrapped_;
  for (const ObjectId to : {ObjectId::sapp, ObjectId::drive}) bus.post(ObjectId::imu, to, state_);
}

// ---- SAPP -----------------------------------------------------------------------------------

void Sapp::receive(const Envelope& e, Bus& /*bus*/) {
  if (const auto* i = std::get_if<ImuState>(&e.body)) {
    imu_ = *i;
  } else if (const auto* m = std::get_if<MotorStatus>(&e.body)) {
    motors_ = *m;
    have_motors_ = true;
  } else if (const auto* p = std::get_if<ParamChanged>(&e.body)) {
    (void)params_.set(p->name.data(), p->value);
  }
}

void Sapp::tick(double t_s, Bus& bus) {
  const double dt = started_ ? t_s - last_t_ : 0.0;
  last_t_ = t_s;
  if (imu_.valid) {
    outage_s_ = 0.0;
    attitude_known_ = true;
  } else {
    outage_s_ += dt;
  }
  const bool imu_lost = !imu_.valid && outage_s_ > params_.get("sapp.imu_timeout_s");
  if (imu_lost) {
    bus.post(ObjectId::sapp, ObjectId::krn, KernelInput{kernel::SubsystemReport{kernel::Report::sapp_error}});
  }
  if (have_motors_) {
    std::array<double, kWheelCount> revs{};
    for (std::size_t i = 0; i < kWheelCount; ++i) {
      revs[i] = started_ ? (motors_.position_rad[i] - last_wheels_[i]) / kTwoPi : 0.0;
      last_wheels_[i] = motors_.position_rad[i];
    }
    // The steering the wheels turned under: the pots (the encoders when a pot is bad).
    CornerAngles steer{};
    for (std::size_t c = 0; c < kCornerCount; ++c) {
      steer[c] = motors_.steer_pot_valid ? motors_.steer_pot_rad[c] : motors_.position_rad[6 + c];
    }
    double ds = 0.0;
    double dheading_odo = 0.0;
    if (const auto arc = arc_from_wheels(geometry_, steer, revs)) {
      ds = arc->length_m;
      dheading_odo = arc->curvature_per_m * ds;
    } else if (const auto turn = turn_from_wheels(geometry_, steer, revs)) {
      dheading_odo = *turn;
    }
    const bool gyro = params_.get("sapp.gyro_heading") != 0.0 && imu_.valid;
    const double new_heading = gyro ? imu_.yaw_rad : heading_ + dheading_odo;
    const double mid = 0.5 * (heading_ + new_heading);
    const double horizontal = attitude_known_ ? std::cos(imu_.pitch_rad) : 1.0;
    estimate_.pose.x_m += ds * horizontal * std::cos(mid);
    estimate_.pose.y_m += ds * horizontal * std::sin(mid);
    heading_ = new_heading;
    estimate_.pose.heading_rad = wrap_pi(heading_);
    estimate_.odometry_m += std::fabs(ds);
    started_ = true;
  }
  estimate_.valid = !imu_lost;
  bus.post(ObjectId::sapp, ObjectId::drive, estimate_);
  bus.post(ObjectId::sapp, ObjectId::mobm, estimate_);
}

// ---- DRIVE ----------------------------------------------------------------------------------

void Drive::receive(const Envelope& e, Bus& bus) {
  if (const auto* m = std::get_if<MotorStatus>(&e.body)) {
    motors_ = *m;
  } else if (const auto* p = std::get_if<PoseEstimate>(&e.body)) {
    pose_ = *p;
  } else if (const auto* i = std::get_if<ImuState>(&e.body)) {
    imu_ = *i;
  } else if (const auto* g = std::get_if<MotionGranted>(&e.body)) {
    start(g->grant, bus);
  } else if (std::holds_alternative<MotorsStop>(e.body)) {
    stop(bus, false);
  } else if (const auto* pc = std::get_if<ParamChanged>(&e.body)) {
    (void)params_.set(pc->name.data(), pc->value);
  }
}

void Drive::corrupt_tables() noexcept {
  // A single-event upset: one bit of the first steering table's first knot.
  auto* bytes = reinterpret_cast<unsigned char*>(&tables_.steer_vs_curvature[0]);
  bytes[0] ^= 0x10U;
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
  g.duration_s = worst / deg(params_.get("drive.steer_rate_dps"));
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
  const double a = deg(kSweep_deg[std::min<std::size_t>(i, 2)]);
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
  const double tol = deg(params_.get("drive.steer_tolerance_deg"));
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
  s.q_SB = last_attitude_;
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
  const kernel::Primitive& p = grant_->primitive();
  switch (phase_) {
    case Phase::idle: return;
    case Phase::steering: {
      if (!steering_reached()) return;
      if (p.kind == kernel::PrimitiveKind::steer) return finish(bus);
      start_wheels(bus);
      return;
    }
    case Phase::driving: {
      if (p.kind == kernel::PrimitiveKind::arc) {
        PerWheel rotated{};
        for (std::size_t w = 0; w < kWheelCount; ++w) rotated[w] = (motors_.position_rad[w] - wheel_start_[w]) / kTwoPi;
        if (arc_terminated(arc_, rotated)) return finish(bus);
      } else {
        const double turned = imu_.yaw_rad - yaw_at_start_;
        if (turn_terminated(turn_, turned, deg(params_.get("drive.turn_tolerance_deg")))) return finish(bus);
        if (!motors_.group_active && bus.now_s() - phase_started_s_ > 2 * kCycle_s) return finish(bus);
      }
      return;
    }
    case Phase::calibrating: {
      if (!steering_reached() && !(motors_.fault_bits & kSteerMask)) {
        // A pot that disagrees with its encoder never reaches: judged when MOT's group is done.
        if (motors_.group_active || bus.now_s() - phase_started_s_ < 4 * kCycle_s) return;
      }
      // At a sweep point: every pot must read valid and agree with its motor's encoder.
      for (std::size_t c = 0; c < kCornerCount; ++c) {
        if (!motors_.steer_pot_valid || std::fabs(motors_.steer_pot_rad[c] - motors_.position_rad[6 + c]) > deg(2.0)) {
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
      return;
    }
  }
}

}  // namespace mer::platform
