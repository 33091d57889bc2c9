// mer/kernel/kernel.hpp — the safety kernel's one entry point.
//
//   step(state, event) → (state', actions)
//
// Pure: no I/O, no clock reads, no globals, no heap, no exceptions; same inputs, same outputs.
// Every (mode, event) pair has its own handler, and the dispatch instantiates all of them, so a
// missing pair does not compile.
//
//   auto s = initial_state(KernelParams::defaults()).value();
//   StepResult r = step(s, Event{stamp, ResourceChange{Resource::sw_enabled, true}});
//   s = r.state;
//   for (const Action& a : r.actions) { ... }
#pragma once

#include "mer/kernel/actions.hpp"
#include "mer/kernel/events.hpp"
#include "mer/kernel/state.hpp"

namespace mer::kernel {

struct StepResult {
  KernelState state;
  ActionList actions;
};

[[nodiscard]] StepResult step(const KernelState& state, const Event& event) noexcept;

// The step timeout the kernel grants a primitive: factor × expected duration + margin,
// saturated at 2^31 ms. It is independent of the command's own timeout: that one ends the
// command with WAYPT_TIMEOUT (a Goal error), this one with DRIVE_TIMEOUT (a Motion error).
[[nodiscard]] std::uint32_t step_timeout_ms(const Primitive& p, const Limits& limits) noexcept;

}  // namespace mer::kernel
