// fault_injector.cpp — the fault schedule applied (fault_injector.hpp).
#include "mer/sim/fault_injector.hpp"

#include <cstdio>

#include "mer/platform/math.hpp"

namespace mer::sim {

namespace {

std::optional<platform::ObjectId> object_named(std::string_view n) {
  for (std::size_t i = 0; i < platform::kObjectCount; ++i) {
    const auto id = static_cast<platform::ObjectId>(i);
    if (platform::name(id) == n) return id;
  }
  return std::nullopt;
}

std::size_t motor_of(const FaultSpec& f) {
  const auto m = parse_motor(f.target);
  return m ? static_cast<std::size_t>(*m) : static_cast<std::size_t>(kernel::Motor::wheel_lf);
}

std::string line(const char* what, double t_s, const FaultSpec& f) {
  std::array<char, 160> text{};
  std::snprintf(text.data(), text.size(), "t=%.3f s: fault %s: %s%s%s", t_s, what,
                std::string(name(f.kind)).c_str(), f.target.empty() ? "" : " on ", f.target.c_str());
  return text.data();
}

}  // namespace

tl::expected<FaultRoute, std::string> fault_route(const FaultSpec& fault) {
  const FaultSpec& f = fault;
  const std::string r = f.target.empty()
                            ? std::string(f.kind == FaultKind::message_loss ? "DRIVE->KRN" : "NAV->MOBM")
                            : f.target;
  const auto arrow = r.find("->");
  if (arrow == std::string::npos) return tl::unexpected("route '" + r + "' is not FROM->TO");
  const auto from = object_named(r.substr(0, arrow));
  const auto to = object_named(r.substr(arrow + 2));
  if (!from || !to) return tl::unexpected("route '" + r + "' names an unknown object");
  return FaultRoute{*from, *to};
}

std::optional<std::string> unsupported(const FaultSpec& fault) {
  const FaultSpec& f = fault;
  switch (f.kind) {
    case FaultKind::message_loss:
    case FaultKind::message_delay: {
      const auto r = fault_route(f);
      if (!r) return r.error();
      return std::nullopt;
    }
    case FaultKind::pot_bad:
      if (!f.target.empty() && f.target != "steer_lf") {
        return "pot_bad on " + f.target + " is not simulated (only the steer_lf potentiometer)";
      }
      return std::nullopt;
    case FaultKind::motor_stall:
    case FaultKind::motor_overheat:
    case FaultKind::encoder_loss:
    case FaultKind::imu_dropout:
    case FaultKind::imu_bias:
    case FaultKind::imu_spike:
    case FaultKind::camera_fail:
    case FaultKind::image_corrupt:
    case FaultKind::tables_corrupt:
    case FaultKind::idd_unstow:
    case FaultKind::contact_switch:
    case FaultKind::arb_rescind:
    case FaultKind::acm_not_ok:
    case FaultKind::sw_disable: return std::nullopt;
  }
  return std::nullopt;
}

namespace {
// Kinds whose "on" is an event, not a state: setting them again would inject them again.
bool one_shot(FaultKind k) noexcept { return k == FaultKind::tables_corrupt || k == FaultKind::imu_spike; }
}  // namespace

FaultInjector::FaultInjector(const std::vector<FaultSpec>& faults) {
  for (const FaultSpec& f : faults) faults_.push_back(Scheduled{f});
}

void FaultInjector::apply(double t_s, std::uint32_t steps, FaultSink& sink, std::vector<std::string>& messages) {
  for (Scheduled& a : faults_) {
    if (!a.started) {
      const bool due = a.spec.at_s ? t_s + 1e-9 >= *a.spec.at_s : (a.spec.at_step && steps >= *a.spec.at_step);
      if (!due) continue;
      a.started = true;
      a.start_s = t_s;
      set(a.spec, true, sink);
      messages.push_back(line("injected", t_s, a.spec));
    } else if (!a.ended && a.spec.duration_s && t_s + 1e-9 >= a.start_s + *a.spec.duration_s) {
      a.ended = true;
      set(a.spec, false, sink);
      // Overlapping faults of the same kind share the sink's state (a motor's stall bit, a
      // route's fault): the ones still in effect are set again, so the first to clear does not
      // clear them all. One-shot kinds (tables_corrupt, imu_spike) are not repeated.
      for (const Scheduled& b : faults_) {
        if (&b != &a && b.started && !b.ended && b.spec.kind == a.spec.kind && !one_shot(b.spec.kind)) {
          set(b.spec, true, sink);
        }
      }
      FaultSpec untargeted = a.spec;
      untargeted.target.clear();
      messages.push_back(line("cleared", t_s, untargeted));
    }
  }
}

void FaultInjector::after_cycle(FaultSink& sink) {
  for (Scheduled& a : faults_) {
    if (a.spec.kind == FaultKind::imu_spike && a.started && !a.ended) {
      sink.device_faults().gyro_bias_rad_per_s[0] = 0.0;
      a.ended = true;
    }
  }
}

std::size_t FaultInjector::active() const noexcept {
  std::size_t n = 0;
  for (const Scheduled& a : faults_) n += a.started && !a.ended ? 1U : 0U;
  return n;
}

void FaultInjector::set(const FaultSpec& fault, bool on, FaultSink& sink) {
  const FaultSpec& f = fault;
  DeviceFaults& d = sink.device_faults();
  switch (f.kind) {
    case FaultKind::motor_stall: d.stall[motor_of(f)] = on; return;
    case FaultKind::motor_overheat: d.overheat[motor_of(f)] = on; return;
    case FaultKind::encoder_loss: d.encoder_loss[motor_of(f)] = on; return;
    case FaultKind::pot_bad: d.pot_bad = on; return;
    case FaultKind::imu_dropout: d.imu_dropout = on; return;
    case FaultKind::imu_bias:  // magnitude: deg/s on the yaw axis (default 0.5)
      d.gyro_bias_rad_per_s[2] = on ? math::deg_to_rad(f.magnitude.value_or(0.5)) : 0.0;
      return;
    case FaultKind::imu_spike:  // magnitude: deg of roll rate integrated over one cycle (45)
      if (on) d.gyro_bias_rad_per_s[0] = math::deg_to_rad(f.magnitude.value_or(45.0)) / platform::kCycle_s;
      return;
    case FaultKind::camera_fail:  // the named camera (navcam, front_hazcam, rear_hazcam; all if none)
    case FaultKind::image_corrupt: {
      CameraFaults& c = sink.camera_faults();
      std::array<bool, platform::kCameraCount>& bits =
          f.kind == FaultKind::camera_fail ? c.no_response : c.corrupt;
      for (std::size_t i = 0; i < platform::kCameraCount; ++i) {
        if (f.target.empty() || f.target == kCameraNames[i]) bits[i] = on;
      }
      return;
    }
    case FaultKind::tables_corrupt:
      if (on) sink.corrupt_drive_tables();
      return;
    case FaultKind::idd_unstow: d.idd_unstowed = on; return;
    case FaultKind::contact_switch: d.contact_switch = on; return;
    case FaultKind::arb_rescind: sink.set_resource(kernel::Resource::arb_granted, !on); return;
    case FaultKind::acm_not_ok: sink.set_resource(kernel::Resource::acm_ok_to_drive, !on); return;
    case FaultKind::sw_disable: sink.set_resource(kernel::Resource::sw_enabled, !on); return;
    case FaultKind::message_loss:
    case FaultKind::message_delay: {
      const auto r = fault_route(f);
      if (!r) return;  // unsupported() refuses it before the run
      std::optional<platform::RouteFault> route_fault;
      if (on) {
        route_fault = f.kind == FaultKind::message_loss ? platform::RouteFault{true, 0.0}
                                                        : platform::RouteFault{false, f.magnitude.value_or(2.0)};
      }
      sink.set_route_fault(r->from, r->to, route_fault);
      return;
    }
  }
}

}  // namespace mer::sim
