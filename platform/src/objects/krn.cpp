// KRN: the kernel as an object (krn.hpp).
#include "krn.hpp"

#include <cmath>

namespace mer::platform {

void Krn::step(const kernel::EventBody& body, Bus& bus) {
  const double now = bus.now_s();
  const auto t_ms = static_cast<kernel::TicksMs>(static_cast<std::uint64_t>(std::llround(now * 1000.0)));
  const auto tod = static_cast<kernel::SolTimeMs>((std::uint64_t{sol_start_ms_} + t_ms) % kernel::kSolLengthMs);
  const kernel::StepResult r = kernel::step(state_, kernel::Event{kernel::Stamp{t_ms, tod}, body});
  state_ = r.state;
  for (const kernel::Action& a : r.actions) {
    log_.add(now, a);
    if (const auto* admit = std::get_if<kernel::AdmitMotion>(&a)) {
      if (live_grant_) revoke(bus);  // (the kernel never admits while Moving: defensive)
      live_grant_ = admit->grant.serial();
      // MOT and SAPP hear of the grant before DRIVE acts on it (MOT runs at higher priority).
      for (const ObjectId to : kGrantListeners) {
        bus.post(ObjectId::krn, to, GrantIssued{admit->grant.serial(), admit->grant.primitive().kind});
      }
      bus.post(ObjectId::krn, ObjectId::drive, MotionGranted{admit->grant});
    } else if (std::holds_alternative<kernel::StopAllMotors>(a)) {
      bus.post(ObjectId::krn, ObjectId::drive, MotorsStop{});
    }
    bus.post(ObjectId::krn, ObjectId::mobm, KernelOutput{a});
  }
  // A grant lives exactly as long as the kernel is Moving under it.
  if (live_grant_ && !std::holds_alternative<kernel::Moving>(state_.mode)) revoke(bus);
}

void Krn::revoke(Bus& bus) {
  for (const ObjectId to : kGrantListeners) bus.post(ObjectId::krn, to, GrantRevoked{*live_grant_});
  live_grant_.reset();
}

void Krn::receive(const Envelope& e, Bus& bus) {
  if (const auto* in = std::get_if<KernelInput>(&e.body)) step(in->body, bus);
}

void Krn::tick(double /*t_s*/, Bus& bus) { step(kernel::Tick{}, bus); }

}  // namespace mer::platform
