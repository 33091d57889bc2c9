// sensors.cpp — see sensors.hpp.
#include "mer/sim/sensors.hpp"

#include <cmath>

#include "mer/platform/math.hpp"

namespace mer::sim {
namespace {

math::Quat quat(const std::array<double, 4>& q) { return {q[0], q[1], q[2], q[3]}; }  // (w, x, y, z)

// Rotation vector of the relative rotation q_a⁻¹·q_b (in frame a), the short way round (Eigen's
// angle is in [0, π], its axis flipped for a negative w).
math::Vec3 relative_rotation_vector(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  const Eigen::AngleAxisd r(quat(a).conjugate() * quat(b));
  return r.angle() * r.axis();
}

}  // namespace

double draw_gaussian(std::mt19937_64& engine) {
  const double u1 = draw_uniform01(engine);
  const double u2 = draw_uniform01(engine);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(math::kTwoPi * u2);
}

platform::ImuReading synthesize_imu(const BodyKinematics& start, const BodyKinematics& end, double period_s,
                                    double gravity_mps2, const SensorNoise& noise, DeviceFaults& faults,
                                    std::mt19937_64& engine) {
  platform::ImuReading imu;
  const math::Vec3 dtheta = relative_rotation_vector(start.q_WB, end.q_WB);
  math::Vec3 a_W;
  for (Eigen::Index i = 0; i < 3; ++i) a_W[i] = (end.v_WB[static_cast<std::size_t>(i)] - start.v_WB[static_cast<std::size_t>(i)]) / period_s;
  a_W[2] += gravity_mps2;  // specific force = a − g, g = (0, 0, −g)
  const math::Vec3 f_B = quat(end.q_WB).conjugate() * a_W;  // R_WBᵀ a_W
  const double gyro_sigma = math::deg_to_rad(noise.gyro_dps);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    imu.rate_rad_per_s[i] = dtheta[e] / period_s + faults.gyro_bias_rad_per_s[i] + gyro_sigma * draw_gaussian(engine);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    imu.accel_mps2[i] = f_B[static_cast<Eigen::Index>(i)] + noise.accel_mps2 * draw_gaussian(engine);
  }
  if (faults.imu_spike_rad != 0.0) {
    imu.rate_rad_per_s[2] += faults.imu_spike_rad / period_s;
    faults.imu_spike_rad = 0.0;
  }
  imu.valid = !faults.imu_dropout;
  if (!imu.valid) {
    imu.rate_rad_per_s = {};
    imu.accel_mps2 = {};
  }
  return imu;
}

}  // namespace mer::sim
