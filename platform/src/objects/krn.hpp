// KRN — the safety kernel (kernel::step) as an object: turns each message into a kernel event
// stamped with the bus clock, and sends the kernel's actions where they go (a grant to DRIVE, a
// stop to DRIVE, everything to MOBM and the telemetry log). It also tells MOT and SAPP which grant
// is live: GrantIssued when the kernel admits a primitive, GrantRevoked as soon as the kernel is no
// longer Moving under it (primitive done, stopped, command ended) — MOT starts motors only under
// the live grant.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "mer/kernel/kernel.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Krn final : public Object {
 public:
  Krn(kernel::KernelState s, kernel::SolTimeMs sol_start_ms, TelemetryLog& log)
      : state_(s), sol_start_ms_(sol_start_ms), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  [[nodiscard]] const kernel::KernelState& state() const noexcept { return state_; }

 private:
  static constexpr std::array<ObjectId, 2> kGrantListeners = {ObjectId::mot, ObjectId::sapp};
  void step(const kernel::EventBody& body, Bus& bus);
  void revoke(Bus& bus);
  kernel::KernelState state_;
  std::optional<std::uint32_t> live_grant_;
  kernel::SolTimeMs sol_start_ms_;
  TelemetryLog& log_;
};

}  // namespace mer::platform
