// kernel_demo.cpp — `rover kernel-demo`: a scripted sol through the real safety kernel, with
// synthetic 8 Hz sensor samples from a flat-ground kinematic stand-in (no physics: the Bullet
// simulator arrives with the simulator work). It shows each layer of checks doing its job:
// admission, a keep-out veto, an autonomy proposal vetoed on the goodness map, a goal reached
// in steps, a TILT Motion error that latches, the latch refusing motion, CLEAR_MOTION_ERROR,
// and STOP_DRIVING preempting a drive. Every line printed is an action the kernel returned.
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "commands.hpp"
#include "mer/kernel/kernel.hpp"
#include "mer/platform/math.hpp"

namespace mer::rover {

namespace {

using namespace mer::kernel;

constexpr std::uint32_t kCycleMs = 125;  // 8 Hz

std::string describe(const Primitive& p) {
  std::array<char, 96> buf{};
  switch (p.kind) {
    case PrimitiveKind::arc:
      std::snprintf(buf.data(), buf.size(), "ARC k=%.3f/m L=%.2fm", p.curvature_per_m, p.length_m);
      return buf.data();
    case PrimitiveKind::turn_in_place:
      std::snprintf(buf.data(), buf.size(), "TURN %.1fdeg", math::rad_to_deg(p.turn_rad));
      return buf.data();
    case PrimitiveKind::steer: return "STEER";
    case PrimitiveKind::cal_steering: return "CAL_STEERING";
  }
  return "?";
}

class Demo {
 public:
  Demo() : state_(*initial_state(KernelParams::defaults())) {}

  void run() {
    std::puts("rover kernel-demo: the real safety kernel, synthetic sensors (no physics)");
    std::puts("    t [s]  event                              kernel actions");
    send("boot: software enable", ResourceChange{Resource::sw_enabled, true});
    send("boot: ARB grants mobility", ResourceChange{Resource::arb_granted, true});
    send("boot: ACM OK-to-drive", ResourceChange{Resource::acm_ok_to_drive, true});
    send("boot: IDD stowed", ResourceChange{Resource::idd_stowed, true});
    send("boot: drive tables verified", SubsystemReport{Report::tables_ok});
    sample("SAPP pose", 0.0);

    command("ARC 1 m straight (directed)", ArcCmd{0.0, 1.0});
    drive_until_done(0.0);

    command("KEEPOUT at (5, 0) r=0.5 m", KeepoutAddCmd{Keepout{5.0, 0.0, 0.5}});
    command("ARC 3 m straight (enters it)", ArcCmd{0.0, 3.0});
    command("KEEPOUT clear", KeepoutClearCmd{});

    command("GO_TO_WAYPOINT (3, 1.5) autonav", GoToWaypointCmd{3.0, 1.5, 0.5, DrivingMode::autonav});
    GoodnessMap map = terrain_map();
    propose("autonomy: straight 1 m", Primitive::arc(0.0, 1.0), map);
    propose("autonomy: tightest arc left 1 m", Primitive::arc(1.0, 1.0), map);
    drive_until_done(0.0);
    map = terrain_map();
    propose("autonomy: arc right 1 m", Primitive::arc(-0.5, 1.0), map);
    drive_until_done(0.0);
    send("MOBM: waypoint within tolerance", SubsystemReport{Report::goal_reached});

    command("ARC 2 m up a steepening slope", ArcCmd{0.0, 2.0});
    drive_until_done(/*tilt ramp deg per m=*/20.0);
    command("ARC 0.5 m (while latched)", ArcCmd{0.0, 0.5});
    command("CLEAR_MOTION_ERROR", ClearMotionErrorCmd{});
    sample("SAPP pose (level again)", 0.0);

    command("ARC -2 m (back up)", ArcCmd{0.0, -2.0});
    for (int i = 0; i < 40; ++i) advance_and_sample(0.0);
    command("STOP_DRIVING (real-time)", StopDrivingCmd{});
    summary();
  }

 private:
  // A 12 m map around the rover with a rock's configuration-space blob ahead.
  GoodnessMap terrain_map() const {
    GoodnessMap m;
    m.origin_x_m = pose_.x_m - 6.0;
    m.origin_y_m = pose_.y_m - 6.0;
    m.cell_m = 0.2;
    m.cols = 60;
    m.rows = 60;
    for (std::size_t r = 0; r < 60; ++r) {
      for (std::size_t c = 0; c < 60; ++c) {
        const double x = m.origin_x_m + (static_cast<double>(c) + 0.5) * 0.2;
        const double y = m.origin_y_m + (static_cast<double>(r) + 0.5) * 0.2;
        const double d = std::hypot(x - (pose_.x_m + 1.0), y - pose_.y_m);
        m.set(r, c, d < 0.2 ? 0 : 255);
      }
    }
    return m;
  }

  void command(const char* what, CommandBody body) {
    GroundCommand c;
    c.id = ++next_id_;
    c.body = body;
    send(what, c);
  }

  void propose(const char* what, const Primitive& p, const GoodnessMap& map) {
    Proposal pr;
    pr.primitive = p;
    pr.map = map;
    send(what, pr);
  }

  void sample(const char* what, double tilt_deg) { send(what, make_sample(tilt_deg)); }

  SensorSample make_sample(double tilt_deg) const {
    SensorSample x;
    x.q_SB = math::to_kernel(math::from_heading_pitch_roll(0.0, math::deg_to_rad(tilt_deg), 0.0));
    x.current_a.fill(0.8);
    x.pose = pose_;
    return x;
  }

  void advance_and_sample(double tilt_deg_per_m) {
    now_.t_ms += kCycleMs;
    now_.tod_ms = (now_.tod_ms + kCycleMs) % kSolLengthMs;
    if (active_) {
      const double ds = std::copysign(0.0375 * kCycleMs / 1000.0, active_->length_m);
      travelled_ += std::fabs(ds);
      pose_.heading_rad += active_->curvature_per_m * ds;
      pose_.x_m += ds * std::cos(pose_.heading_rad);
      pose_.y_m += ds * std::sin(pose_.heading_rad);
    }
    const ActionList a = step_quiet(make_sample(tilt_deg_per_m * travelled_));
    if (a.size() > 0) print("8 Hz sample", a);
  }

  // Steps 8 Hz samples until the kernel stops the motion or the primitive's length is covered.
  void drive_until_done(double tilt_deg_per_m) {
    travelled_ = 0.0;
    while (active_ && travelled_ + 1e-9 < std::fabs(active_->length_m)) {
      advance_and_sample(tilt_deg_per_m);
    }
    if (active_) send("DRIVE: primitive done", SubsystemReport{Report::primitive_done});
  }

  ActionList step_quiet(const EventBody& body) {
    const StepResult r = step(state_, Event{now_, body});
    state_ = r.state;
    for (const Action& act : r.actions) {
      if (const auto* admit = std::get_if<AdmitMotion>(&act)) {
        active_ = admit->grant.primitive();
        ++admitted_;
      }
      if (std::holds_alternative<StopAllMotors>(act)) active_.reset();
      if (const auto* v = std::get_if<Veto>(&act)) ++vetoes_[std::string{name(v->reason)}];
      if (const auto* f = std::get_if<FaultRaised>(&act)) ++faults_[std::string{name(f->type)}];
    }
    if (mode_id(state_.mode) == ModeId::idle || mode_id(state_.mode) == ModeId::stationary) {
      active_.reset();
    }
    return r.actions;
  }

  void send(const char* what, const EventBody& body) { print(what, step_quiet(body)); }

  void print(const char* what, const ActionList& actions) const {
    std::string text;
    for (const Action& act : actions) {
      if (!text.empty()) text += "; ";
      if (std::holds_alternative<StopAllMotors>(act)) text += "STOP ALL MOTORS";
      if (const auto* a = std::get_if<AdmitMotion>(&act)) {
        text += "ADMIT #" + std::to_string(a->grant.serial()) + " " + describe(a->grant.primitive());
      }
      if (const auto* v = std::get_if<Veto>(&act)) text += "VETO " + std::string{name(v->reason)};
      if (const auto* c = std::get_if<Completion>(&act)) {
        text += "cmd " + std::to_string(c->command) + " " + std::string{name(c->outcome)};
        if (c->fault) text += " (" + std::string{name(*c->fault)} + ")";
      }
      if (const auto* f = std::get_if<FaultRaised>(&act)) {
        text += "FAULT " + std::string{name(f->type)} + "/" + std::string{name(f->cls)};
      }
      if (const auto* m = std::get_if<ModeChanged>(&act)) {
        text += std::string{name(m->from)} + "->" + std::string{name(m->to)};
      }
    }
    if (text.empty()) text = "-";
    std::printf("  %7.3f  %-34s %s\n", static_cast<double>(now_.t_ms) / 1000.0, what, text.c_str());
  }

  void summary() const {
    std::printf("summary: %u admitted; vetoes:", admitted_);
    for (const auto& [reason, n] : vetoes_) std::printf(" %s=%u", reason.c_str(), n);
    std::printf("; faults:");
    for (const auto& [type, n] : faults_) std::printf(" %s=%u", type.c_str(), n);
    std::printf("; final mode %s\n", std::string{name(mode_id(state_.mode))}.c_str());
  }

  KernelState state_;
  Stamp now_{0, 11U * 3600U * 1000U};
  Pose2 pose_{};
  std::optional<Primitive> active_;
  double travelled_ = 0.0;
  CommandId next_id_ = 0;
  unsigned admitted_ = 0;
  std::map<std::string, unsigned> vetoes_;
  std::map<std::string, unsigned> faults_;
};

}  // namespace

int run_kernel_demo() {
  Demo demo;
  demo.run();
  return kExitOk;
}

}  // namespace mer::rover
