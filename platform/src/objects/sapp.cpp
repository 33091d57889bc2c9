// SAPP: pose estimation (sapp.hpp).
#include "sapp.hpp"

#include <cmath>
#include <numbers>

#include "mer/platform/ackermann.hpp"
#include "mer/platform/math.hpp"
#include "param_mirror.hpp"

namespace mer::platform {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
double wrap_pi(double a) noexcept { return std::remainder(a, kTwoPi); }
}  // namespace

void Sapp::receive(const Envelope& e, Bus& bus) {
  if (const auto* i = std::get_if<ImuState>(&e.body)) {
    imu_ = *i;
  } else if (const auto* m = std::get_if<MotorStatus>(&e.body)) {
    motors_ = *m;
    have_motors_ = true;
  } else if (const auto* p = std::get_if<ParamChanged>(&e.body)) {
    apply_param_change(params_, *p, ObjectId::sapp, log_, bus.now_s());
  } else if (const auto* g = std::get_if<GrantIssued>(&e.body)) {
    if (e.from == ObjectId::krn) live_grant_ = g->serial;
  } else if (const auto* r = std::get_if<GrantRevoked>(&e.body)) {
    if (e.from == ObjectId::krn && live_grant_ == r->serial) live_grant_.reset();
  } else if (const auto* c = std::get_if<PoseCorrection>(&e.body)) {
    on_correction(*c, bus.now_s());
  }
}

void Sapp::on_correction(const PoseCorrection& c, double t_s) {
  PoseCorrectionLog entry{c.serial, false, std::nullopt, estimate_.pose, estimate_.pose};
  const auto finite = [](const kernel::Pose2& p) {
    return std::isfinite(p.x_m) && std::isfinite(p.y_m) && std::isfinite(p.heading_rad);
  };
  if (live_grant_) {
    entry.refusal = CorrectionRefusal::primitive_running;
  } else if (!finite(c.corrects) || !finite(c.corrected) || !std::isfinite(c.t_valid_s)) {
    entry.refusal = CorrectionRefusal::not_finite;
  } else {
    // X_new = X_corrected · X_corrects⁻¹ · X_now: the rover's motion since t_valid is kept.
    const math::Pose2 now = math::from_kernel(estimate_.pose);
    const math::Pose2 fixed = math::from_kernel(c.corrected) * math::from_kernel(c.corrects).inverse() * now;
    const double turn_rad = math::wrap_pi(c.corrected.heading_rad - c.corrects.heading_rad);
    heading_ += turn_rad;
    heading_correction_rad_ += turn_rad;
    estimate_.pose = kernel::Pose2{fixed.translation().x(), fixed.translation().y(), math::wrap_pi(heading_)};
    entry.applied = true;
    entry.after = estimate_.pose;
  }
  log_.add(t_s, entry);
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
    const double new_heading = gyro ? imu_.yaw_rad + heading_correction_rad_ : heading_ + dheading_odo;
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
  for (const ObjectId to : {ObjectId::drive, ObjectId::mobm, ObjectId::img}) bus.post(ObjectId::sapp, to, estimate_);
}

}  // namespace mer::platform
