// fault_injector.hpp — the scenario's fault schedule (SPEC.md "Faults") applied where a real fault
// would strike: device faults below the hardware boundary (motors, encoders, pots, IMU, switches),
// the cameras, a bit flip in DRIVE's tables, the resources the outside world grants (ARB, ACM,
// the software enable) and bus routes (message loss and delay). It never reaches into the
// flight software's decisions: the flight software must notice each fault by itself.
//
// A fault starts when due (at_s: the sol time; at_step: when that many drive primitives have been
// admitted) and, with duration_s, is cleared that long after it started; without, it lasts to
// the end of the sol. imu_spike lasts one cycle. Defaults when `target` is absent: motors
// wheel_lf; cameras all three; message_loss DRIVE->KRN; message_delay NAV->MOBM. Magnitudes:
// imu_bias deg/s on the yaw axis (default 0.5), imu_spike degrees of roll over one cycle (45),
// message_delay seconds (2).
//
// What a fault reaches goes through a FaultSink, so the injector can be tested without the
// simulator or the flight software (tests/sim/fault_injector_test.cpp):
//
//   mer::sim::FaultInjector injector(scenario.faults);
//   for (each cycle at t) injector.apply(t, admitted_steps, sink, messages);
//   ... the hardware cycle ...
//   injector.after_cycle(sink);
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "mer/kernel/types.hpp"
#include "mer/platform/messages.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/sim/scenario.hpp"
#include "mer/sim/sensors.hpp"
#include "mer/sim/sim_camera.hpp"

namespace mer::sim {

// The places a fault can reach.
class FaultSink {
 public:
  virtual ~FaultSink() = default;
  virtual DeviceFaults& device_faults() = 0;    // below platform/hardware.hpp (sensors.hpp)
  virtual CameraFaults& camera_faults() = 0;    // the camera device (sim_camera.hpp)
  virtual void corrupt_drive_tables() = 0;      // a single-event upset in DRIVE's tables
  virtual void set_resource(kernel::Resource resource, bool value) = 0;
  // A fault on every message FROM -> TO, or (nullopt) none any more.
  virtual void set_route_fault(platform::ObjectId from, platform::ObjectId to,
                               std::optional<platform::RouteFault> fault) = 0;
};

struct FaultRoute {
  platform::ObjectId from = platform::ObjectId::drive;
  platform::ObjectId to = platform::ObjectId::krn;
};

// The route of a message_loss / message_delay fault (its target or the kind's default).
[[nodiscard]] tl::expected<FaultRoute, std::string> fault_route(const FaultSpec& fault);

// What the injector cannot do with a fault the loader accepted, checked before a run (the runner
// turns it into a bad-input error at the fault's line): a route that is not FROM->TO of bus
// objects; pot_bad on a steering pot other than steer_lf (only that pot is simulated).
[[nodiscard]] std::optional<std::string> unsupported(const FaultSpec& fault);

class FaultInjector {
 public:
  explicit FaultInjector(const std::vector<FaultSpec>& faults);

  // Starts and clears what is due at t_s (seconds into the sol) with `steps` primitives admitted
  // so far; appends "t=… s: fault injected: …" / "fault cleared: …" to `messages`.
  void apply(double t_s, std::uint32_t steps, FaultSink& sink, std::vector<std::string>& messages);
  // After the cycle's hardware exchange: one-cycle faults (imu_spike) end.
  void after_cycle(FaultSink& sink);

  // How many scheduled faults are in effect now (started, not cleared).
  [[nodiscard]] std::size_t active() const noexcept;

 private:
  struct Scheduled {
    FaultSpec spec;
    bool started = false;
    bool ended = false;
    double start_s = 0.0;
  };
  static void set(const FaultSpec& fault, bool on, FaultSink& sink);
  std::vector<Scheduled> faults_;
};

}  // namespace mer::sim
