// mer/platform/flight_software.hpp — the flight-software objects of the paper's Figure 2, wired
// together on one bus, run by the deterministic scheduler, with the safety kernel (KRN) on the
// only path to the motors.
//
// Objects (each owns its state; they exchange only messages.hpp values):
//   MOT    motor groups: start together, finish together (rates scaled), a stall/overheat/encoder
//          fault in one stops the group; monitoring at 8 Hz
//   IMU    attitude from the accelerometers (roll, pitch) and the integrated gyro (heading)
//   SAPP   pose at 8 Hz from wheel odometry and the IMU heading; IMU loss is a SAPP error
//   DRIVE  the only code that knows the mobility geometry: executes an admitted primitive
//          (steering phase, then wheels), termination rules, drive tables, wheel dragging,
//          CAL_STEERING; sends the kernel its 8 Hz monitoring sample
//   KRN    the safety kernel (kernel::step) as an object: admits, vetoes, stops, types faults
//   MOBM   mobility command handlers and the step loop of goal commands
//   CMD    the sequencer: one command at a time, the next only after the previous completes;
//          real-time commands on receipt
//   ARB, ACM   resource arbitration and activity constraints (what the kernel's limits consult)
//   IMG    image acquisition through the camera device, into its buffer pool; NAV wraps an
//          autonomy Navigator
//
// Nothing here knows it is simulated: hardware arrives as HardwareFrame, leaves as ActuatorFrame;
// images come from a CameraDevice (camera.hpp).
//
//   auto fsw = FlightSoftware::create(config, navigator, camera);
//   (*fsw)->load_sequence(uplinks);
//   for (;;) { actuators = (*fsw)->cycle(t, hardware.exchange(actuators)); t += 0.125; }
#pragma once

#include <memory>
#include <utility>

#include <tl/expected.hpp>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "mer/kernel/kernel.hpp"
#include "mer/platform/camera.hpp"
#include "mer/platform/geometry.hpp"
#include "mer/platform/messages.hpp"
#include "mer/platform/navigator.hpp"
#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

struct FswConfig {
  ParamSet params = ParamSet::for_profile(Profile::spirit);
  MobilityGeometry geometry;
  kernel::Pose2 start_pose;          // the site-frame pose the ground gives at the start of the sol
  kernel::SolTimeMs sol_start_ms = 11U * 3'600'000U;
  std::optional<kernel::SolTimeMs> tod_limit_ms;  // applies to every mobility command
};

class FlightSoftware {
 public:
  // Errors: the parameters do not make a valid kernel state (names the parameter).
  // `navigator` and `camera` must outlive the flight software.
  [[nodiscard]] static tl::expected<std::unique_ptr<FlightSoftware>, std::string> create(
      FswConfig config, Navigator& navigator, CameraDevice& camera);
  ~FlightSoftware();
  FlightSoftware(const FlightSoftware&) = delete;
  FlightSoftware& operator=(const FlightSoftware&) = delete;

  void load_sequence(std::vector<Uplink> sequence);
  void uplink_realtime(const Uplink& command);  // executed on receipt, outside the sequence

  // One 8 Hz cycle: the readings taken at t_s in, the actuator settings for the next cycle out.
  ActuatorFrame cycle(double t_s, const HardwareFrame& readings);

  bool sequence_done() const noexcept;  // every sequence command has completed
  const kernel::KernelState& kernel_state() const noexcept;
  std::optional<kernel::Primitive> active_primitive() const noexcept;
  const PoseEstimate& pose() const noexcept;
  const ImuState& imu() const noexcept;
  std::vector<LogEntry> drain_log();
  Bus& bus() noexcept;

  // Fault hooks for the simulator's injector: an upset flips one bit of DRIVE's tables; the
  // outside world rescinds a resource (ARB: comm pass; ACM: not OK to drive; the software enable).
  void corrupt_drive_tables();
  void set_resource(kernel::Resource resource, bool value);

  struct Objects;

 private:
  FlightSoftware() = default;
  std::unique_ptr<Objects> objects_;
};

}  // namespace mer::platform
