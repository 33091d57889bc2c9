// tests/kernel/support/kernel_harness.hpp — building blocks for kernel tests: events, a ready
// kernel, and a driver that steps it and keeps the actions. Shared by the unit, property,
// exhaustive and differential tests so they speak one vocabulary.
//
//   KernelDriver k = KernelDriver::ready();          // all resources granted, pose known
//   auto a = k.command(1, ArcCmd{0.0, 1.0});          // directed 1 m straight arc
//   EXPECT_EQ(a.count<AdmitMotion>(), 1U);
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <optional>

#include "mer/kernel/kernel.hpp"

namespace mer::kernel::testing {

inline constexpr double kPi = std::numbers::pi;
inline double deg(double d) { return d * kPi / 180.0; }

// A nominal 8 Hz sample: level, suspension at rest, small currents, pose at `pose`.
inline SensorSample nominal_sample(Pose2 pose = {}) {
  SensorSample x;
  x.q_SB = Quaternion{1.0, 0.0, 0.0, 0.0};
  x.current_a.fill(0.5);
  x.pose = pose;
  return x;
}

// Attitude rolled by `roll_rad` about the body x axis (tilt = |roll|).
inline Quaternion rolled(double roll_rad) {
  return Quaternion{std::cos(roll_rad / 2.0), std::sin(roll_rad / 2.0), 0.0, 0.0};
}
// Attitude pitched by `pitch_rad` about the body y axis (+ tips the body z axis toward +x, north).
inline Quaternion pitched(double pitch_rad) {
  return Quaternion{std::cos(pitch_rad / 2.0), 0.0, std::sin(pitch_rad / 2.0), 0.0};
}

inline GroundCommand ground(CommandId id, CommandBody body, std::uint32_t timeout_ms = 0) {
  GroundCommand c;
  c.id = id;
  c.timeout_ms = timeout_ms;
  c.body = body;
  return c;
}

// A fully known map of `g` everywhere, `cols` × `rows` cells of `cell_m`, lower-left corner at
// (x0, y0).
inline GoodnessMap uniform_map(std::uint8_t g, double x0 = -6.0, double y0 = -6.0,
                               std::uint16_t cols = 60, std::uint16_t rows = 60,
                               double cell_m = 0.2) {
  GoodnessMap m;
  m.origin_x_m = x0;
  m.origin_y_m = y0;
  m.cell_m = cell_m;
  m.cols = cols;
  m.rows = rows;
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < cols; ++c) m.set(r, c, g);
  }
  return m;
}

// Steps a kernel, keeping the state and the clock; each call returns that step's actions.
class KernelDriver {
 public:
  explicit KernelDriver(KernelState s) : state_(s) {}

  // Every resource granted, tables verified, pose at the origin heading +x.
  static KernelDriver ready(const KernelParams& p = KernelParams::defaults()) {
    KernelDriver k(*initial_state(p));
    k.resource(Resource::sw_enabled, true);
    k.resource(Resource::arb_granted, true);
    k.resource(Resource::acm_ok_to_drive, true);
    k.resource(Resource::idd_stowed, true);
    k.report(Report::tables_ok);
    k.sample(nominal_sample());
    return k;
  }

  const KernelState& state() const { return state_; }
  ModeId mode() const { return mode_id(state_.mode); }
  Stamp now() const { return now_; }
  // Advance both clocks (the time of day wraps at the sol's end).
  void advance(std::uint32_t ms) {
    now_.t_ms = static_cast<TicksMs>(now_.t_ms + ms);
    now_.tod_ms = static_cast<SolTimeMs>((now_.tod_ms + ms) % kSolLengthMs);
  }
  void set_clock(Stamp s) { now_ = s; }

  ActionList send(const EventBody& body) {
    const StepResult r = step(state_, Event{now_, body});
    state_ = r.state;
    return r.actions;
  }
  ActionList command(CommandId id, CommandBody body, std::uint32_t timeout_ms = 0) {
    return send(ground(id, body, timeout_ms));
  }
  ActionList command(const GroundCommand& c) { return send(c); }
  ActionList propose(const Primitive& p, const GoodnessMap& map = uniform_map(255)) {
    Proposal pr;
    pr.primitive = p;
    pr.map = map;
    return send(pr);
  }
  ActionList sample(const SensorSample& x) { return send(x); }
  ActionList resource(Resource r, bool v) { return send(ResourceChange{r, v}); }
  ActionList report(Report r) { return send(SubsystemReport{r}); }
  ActionList tick() { return send(Tick{}); }

 private:
  KernelState state_;
  Stamp now_{1000, 11U * 3600U * 1000U};  // t = 1 s, 11:00 local solar time
};

// The one completion in `a` for command `id`, if any.
inline std::optional<Completion> completion_of(const ActionList& a, CommandId id) {
  std::optional<Completion> found;
  for (const Action& x : a) {
    if (const auto* c = std::get_if<Completion>(&x); c != nullptr && c->command == id) found = *c;
  }
  return found;
}

}  // namespace mer::kernel::testing
