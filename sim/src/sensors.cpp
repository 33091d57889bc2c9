// sensors.cpp — see sensors.hpp.
#include "mer/sim/sensors.hpp"

#include <cmath>
#include <numbers>

namespace mer::sim {
namespace {

using Mat3 = std::array<std::array<double, 3>, 3>;

Mat3 rotation(const std::array<double, 4>& q) {  // (w, x, y, z), unit
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

Vec3 transpose_times(const Mat3& R, const Vec3& v) {
  Vec3 out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2];
  return out;
}

// Rotation vector of the relative rotation q_a⁻¹·q_b (in frame a).
Vec3 relative_rotation_vector(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  // conj(a) * b
  const double aw = a[0], ax = -a[1], ay = -a[2], az = -a[3];
  const double bw = b[0], bx = b[1], by = b[2], bz = b[3];
  double w = aw * bw - ax * bx - ay * by - az * bz;
  double x = aw * bx + ax * bw + ay * bz - az * by;
  double y = aw * by - ax * bz + ay * bw + az * bx;
  double z = aw * bz + ax * by - ay * bx + az * bw;
  if (w < 0.0) {
    w = -w;
    x = -x;
    y = -y;
    z = -z;
  }
  const double s = std::sqrt(x * x + y * y + z * z);
  if (s < 1e-12) return {2.0 * x, 2.0 * y, 2.0 * z};
  const double angle = 2.0 * std::atan2(s, w);
  return {x / s * angle, y / s * angle, z / s * angle};
}

}  // namespace

double draw_gaussian(std::mt19937_64& engine) {
  const double u1 = draw_uniform01(engine);
  const double u2 = draw_uniform01(engine);
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

platform::ImuReading synthesize_imu(const BodyKinematics& start, const BodyKinematics& end, double period_s,
                                    double gravity_mps2, const SensorNoise& noise, DeviceFaults& faults,
                                    std::mt19937_64& engine) {
  platform::ImuReading imu;
  const Vec3 dtheta = relative_rotation_vector(start.q_WB, end.q_WB);
  const Mat3 R = rotation(end.q_WB);
  Vec3 a_W{};
  for (std::size_t i = 0; i < 3; ++i) a_W[i] = (end.v_WB[i] - start.v_WB[i]) / period_s;
  a_W[2] += gravity_mps2;  // specific force = a − g, g = (0, 0, −g)
  const Vec3 f_B = transpose_times(R, a_W);
  const double gyro_sigma = noise.gyro_dps * std::numbers::pi / 180.0;
  for (std::size_t i = 0; i < 3; ++i) {
    imu.rate_rad_per_s[i] = dtheta[i] / period_s + faults.gyro_bias_rad_per_s[i] + gyro_sigma * draw_gaussian(engine);
  }
  for (std::size_t i = 0; i < 3; ++i) imu.accel_mps2[i] = f_B[i] + noise.accel_mps2 * draw_gaussian(engine);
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
