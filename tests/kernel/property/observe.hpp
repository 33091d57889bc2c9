// tests/kernel/property/observe.hpp — the kernel's actions in the reference model's vocabulary,
// shared by the stateful property test and the fuzzer so both compare the kernel with the model
// the same way.
//
//   const Observed o = observe(step(state, event).actions);
//   std::string what = describe(o, mode_id(next.mode));
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include "mer/kernel/kernel.hpp"
#include "reference_model.hpp"

namespace mer::kernel::observe {

using model::Expected;

inline model::Mode to_model(ModeId m) {
  switch (m) {
    case ModeId::idle: return model::Mode::idle;
    case ModeId::latched: return model::Mode::latched;
    case ModeId::stationary: return model::Mode::stationary;
    case ModeId::moving: return model::Mode::moving;
  }
  return model::Mode::idle;
}

struct Observed {
  std::vector<Completion> completions;
  std::vector<Veto> vetoes;
  std::vector<FaultRaised> faults;
  std::vector<AdmitMotion> admits;
  std::vector<ModeChanged> mode_changes;
  std::size_t stops = 0;
};

inline Observed observe(const ActionList& actions) {
  Observed o;
  for (const Action& a : actions) {
    if (std::holds_alternative<StopAllMotors>(a)) o.stops += 1;
    if (const auto* x = std::get_if<AdmitMotion>(&a)) o.admits.push_back(*x);
    if (const auto* x = std::get_if<Veto>(&a)) o.vetoes.push_back(*x);
    if (const auto* x = std::get_if<Completion>(&a)) o.completions.push_back(*x);
    if (const auto* x = std::get_if<FaultRaised>(&a)) o.faults.push_back(*x);
    if (const auto* x = std::get_if<ModeChanged>(&a)) o.mode_changes.push_back(*x);
  }
  return o;
}

inline std::string describe(const Observed& o, ModeId next) {
  Expected e;
  e.next = to_model(next);
  e.completions = o.completions;
  e.vetoes = o.vetoes;
  if (!o.faults.empty()) e.fault = o.faults.front().type;
  e.stopped = o.stops > 0;
  if (!o.admits.empty()) {
    const MotionGrant& g = o.admits.front().grant;
    e.admitted = model::Admission{g.command(), g.serial(), g.primitive(), g.step_timeout_ms()};
  }
  std::string s = model::describe(e);
  if (o.faults.size() > 1) s += " (+" + std::to_string(o.faults.size() - 1) + " more faults)";
  if (o.admits.size() > 1) s += " (+" + std::to_string(o.admits.size() - 1) + " more admissions)";
  return s;
}

inline bool same_bits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

inline bool same_primitive(const Primitive& a, const Primitive& b) {
  bool same = a.kind == b.kind && same_bits(a.curvature_per_m, b.curvature_per_m) &&
              same_bits(a.length_m, b.length_m) && same_bits(a.turn_rad, b.turn_rad);
  for (std::size_t i = 0; i < kSteerMotorCount; ++i) same = same && same_bits(a.steer_rad[i], b.steer_rad[i]);
  return same;
}

inline bool finite_primitive(const Primitive& p) {
  bool ok = std::isfinite(p.curvature_per_m) && std::isfinite(p.length_m) && std::isfinite(p.turn_rad);
  for (const double a : p.steer_rad) ok = ok && std::isfinite(a);
  return ok;
}

inline auto completion_key(const Completion& c) { return std::make_tuple(c.command, c.outcome, c.fault, c.veto); }
inline auto veto_key(const Veto& v) { return std::make_tuple(v.reason, v.command); }

}  // namespace mer::kernel::observe
