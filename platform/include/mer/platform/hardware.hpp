// mer/platform/hardware.hpp — the boundary between the flight software and the devices.
//
// Above it: the platform objects (MOT, IMU, SAPP, DRIVE, ...). Below it: hardware — on Mars the
// motor-control FPGAs, the IMU, the potentiometers; here the simulator (sim/), which nothing
// above this line knows about. Both directions are plain, self-contained values.
//
// Motors, in kernel::Motor order: six drive motors (wheel joint angle, rad) then four steering
// motors (steering angle, rad, + = counter-clockwise seen from above). Each motor controller is a
// PID loop at 1 kHz (the paper's FPGA) that tracks a goal position at no more than a maximum rate;
// MOT starts and stops motor *groups* by writing these commands.
//
//   ActuatorFrame out;
//   out.motors[index(Motor::wheel_lf)] = {.enabled = true, .goal_rad = 12.0, .max_rate_rad_per_s = 0.3};
//   HardwareFrame in = hardware.exchange(out);   // one 8 Hz cycle later
#pragma once

#include <array>
#include <cstdint>

#include "mer/kernel/types.hpp"

namespace mer::platform {

[[nodiscard]] constexpr std::size_t index(kernel::Motor m) noexcept { return static_cast<std::size_t>(m); }

// The rover's stereo camera pairs (paper §5, Table 3): the mast-mounted NAVCAMs (45° field of
// view, pointable) and the body-mounted front and rear HAZCAMs (about 120°, fish-eye). The camera
// device (camera.hpp) is asked for a pair by this id; camera models and mounts (issue 9) are
// keyed by it too.
enum class CameraId : std::uint8_t { navcam, front_hazcam, rear_hazcam };
inline constexpr std::size_t kCameraCount = 3;
[[nodiscard]] constexpr std::size_t index(CameraId c) noexcept { return static_cast<std::size_t>(c); }

struct MotorCommand {
  bool enabled = false;      // false: motor unpowered, no current; the non-back-drivable gear
                             // train keeps the joint where it is (the simulator locks it)
  double goal_rad = 0.0;     // absolute goal position of the joint
  double max_rate_rad_per_s = 0.0; // the controller's velocity limit on the way to the goal (> 0)
};

struct ActuatorFrame {
  std::array<MotorCommand, kernel::kMotorCount> motors{};
};

struct MotorReading {
  double position_rad = 0.0;   // quadrature encoder (relative, zeroed at power-on)
  double rate_rad_per_s = 0.0;
  double current_a = 0.0;      // winding current (magnitude)
  bool stalled = false;        // controller: commanded motion, no movement, current at limit
  bool overheated = false;     // winding temperature limit
  bool encoder_fault = false;  // quadrature signal lost
  bool at_goal = false;        // |goal - position| within the controller's dead band
};

struct ImuReading {
  bool valid = false;                  // false: no sample this cycle (dropout)
  std::array<double, 3> rate_rad_per_s{};    // body-frame angular rate (x fwd, y left, z up), mean over
                                       // the cycle (a delta-angle IMU), so integrating it at 8 Hz
                                       // loses nothing
  std::array<double, 3> accel_mps2{};  // body-frame specific force (reads +g on z when level)
};

struct HardwareFrame {
  double t_s = 0.0;                    // the device clock
  ImuReading imu;
  std::array<MotorReading, kernel::kMotorCount> motors{};
  std::array<double, 4> steer_pot_rad{};  // absolute steering potentiometers, lf lr rf rr
  bool steer_pot_valid = true;            // false: a potentiometer reads out of its range
  double rocker_left_rad = 0.0;        // rocker pivot angle relative to the body (pot)
  double rocker_right_rad = 0.0;
  double bogie_left_rad = 0.0;         // bogie pivot angle relative to its rocker (pot)
  double bogie_right_rad = 0.0;
  bool contact_switch = false;         // a body-mounted contact switch is pressed
  bool idd_stowed = true;              // the instrument arm's stow switch
  // (The cameras are the other half of the boundary: camera.hpp.)
};

}  // namespace mer::platform
