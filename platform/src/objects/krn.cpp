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
      bus.post(ObjectId::krn, ObjectId::drive, MotionGranted{admit->grant});
    } else if (std::holds_alternative<kernel::StopAllMotors>(a)) {
      bus.post(ObjectId::krn, ObjectId::drive, MotorsStop{});
    }
    bus.post(ObjectId::krn, ObjectId::mobm, KernelOutput{a});
  }
}

void Krn::receive(const Envelope& e, Bus& bus) {
  if (const auto* in = std::get_if<KernelInput>(&e.body)) step(in->body, bus);
}

void Krn::tick(double /*t_s*/, Bus& bus) { step(kernel::Tick{}, bus); }

}  // namespace mer::platform
