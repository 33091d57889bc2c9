// KRN, ARB/ACM, IMG, NAV, MOBM and CMD: the kernel object and the command side
// (flight_software.hpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>

#include "objects.hpp"

namespace mer::platform {

namespace {
double wrap_pi(double a) noexcept { return std::remainder(a, 2.0 * std::numbers::pi); }

bool is_motion(const kernel::CommandBody& b) noexcept {
  return std::holds_alternative<kernel::ArcCmd>(b) || std::holds_alternative<kernel::TurnInPlaceCmd>(b) ||
         std::holds_alternative<kernel::SteerCmd>(b) || std::holds_alternative<kernel::CalSteeringCmd>(b) ||
         std::holds_alternative<kernel::GoToWaypointCmd>(b) || std::holds_alternative<kernel::TurnToRockCmd>(b);
}
}  // namespace

// ---- KRN ------------------------------------------------------------------------------------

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

// ---- ARB, ACM -------------------------------------------------------------------------------

void Resources::set(kernel::Resource r, bool value) noexcept { value_[static_cast<std::size_t>(r)] = value; }

void Resources::receive(const Envelope& e, Bus& /*bus*/) {
  // ACM watches the instrument arm's stow switch (an activity constraint on driving).
  if (const auto* m = std::get_if<MotorStatus>(&e.body)) {
    if (std::find(owned_.begin(), owned_.end(), kernel::Resource::idd_stowed) != owned_.end()) {
      set(kernel::Resource::idd_stowed, m->idd_stowed);
    }
  }
}

void Resources::tick(double /*t_s*/, Bus& bus) {
  for (const kernel::Resource r : owned_) {
    const auto i = static_cast<std::size_t>(r);
    if (!announced_[i] || sent_[i] != value_[i]) {
      bus.post(self_, ObjectId::krn, KernelInput{kernel::ResourceChange{r, value_[i]}});
      announced_[i] = true;
      sent_[i] = value_[i];
    }
  }
}

// ---- IMG ------------------------------------------------------------------------------------

void Img::receive(const Envelope& e, Bus& bus) {
  if (const auto* hw = std::get_if<HwReadings>(&e.body)) {
    camera_ok_ = hw->frame.camera_ok;
    checksum_ok_ = hw->frame.image_checksum_ok;
  } else if (const auto* req = std::get_if<ImageRequest>(&e.body)) {
    const bool ok = camera_ok_ && checksum_ok_;
    if (!ok) log_.add(bus.now_s(), NoteLog{camera_ok_ ? "IMG: image failed its checksum" : "IMG: camera does not answer"});
    bus.post(ObjectId::img, ObjectId::mobm, ImageReady{req->serial, ok, ok ? next_buffer_++ : 0U});
  }
}

// ---- NAV ------------------------------------------------------------------------------------

void Nav::receive(const Envelope& e, Bus& bus) {
  const auto* req = std::get_if<PlanRequest>(&e.body);
  if (req == nullptr) return;
  if (req->new_command) navigator_.begin(req->goal);
  if (req->attempt == 0) {
    blocked_.clear();
  } else if (last_candidate_ >= 0) {
    blocked_.push_back(last_candidate_);
  }
  PlanResult result = navigator_.plan(*req, blocked_);
  result.map = navigator_.map();
  last_candidate_ = result.candidate;
  bus.post(ObjectId::nav, ObjectId::mobm, result);
}

// ---- MOBM -----------------------------------------------------------------------------------

Mobm::Active* Mobm::find(kernel::CommandId id) noexcept {
  for (Active& a : commands_) {
    if (a.id == id) return &a;
  }
  return nullptr;
}

void Mobm::report(kernel::Report r, Bus& bus) {
  bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{kernel::SubsystemReport{r}});
}

void Mobm::receive(const Envelope& e, Bus& bus) {
  if (const auto* p = std::get_if<PoseEstimate>(&e.body)) {
    pose_ = *p;
  } else if (const auto* m = std::get_if<MobilityCommand>(&e.body)) {
    on_command(*m, bus);
  } else if (const auto* k = std::get_if<KernelOutput>(&e.body)) {
    on_kernel(k->action, bus);
  } else if (const auto* img = std::get_if<ImageReady>(&e.body)) {
    if (img->serial != image_serial_) return;
    if (!img->ok) return report(kernel::Report::img_error, bus);
    Active* a = driving_ ? find(*driving_) : nullptr;
    if (a != nullptr && kernel::traits(a->mode).visual_odometry && !visodom_noted_) {
      log_.add(bus.now_s(), NoteLog{"MOBM: visual odometry is not built yet: images taken, no pose update"});
      visodom_noted_ = true;
    }
    plan(bus);
  } else if (const auto* r = std::get_if<PlanResult>(&e.body)) {
    Active* a = driving_ ? find(*driving_) : nullptr;
    if (a == nullptr) return;
    switch (r->verdict) {
      case PlanVerdict::propose:
        a->proposed = r->primitive;
        log_.add(bus.now_s(), ProposalLog{r->primitive, a->index, r->candidate});
        bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{kernel::Proposal{r->primitive, r->map}});
        return;
      case PlanVerdict::goal_reached: return report(kernel::Report::goal_reached, bus);
      case PlanVerdict::no_path: return report(kernel::Report::nav_no_path, bus);
      case PlanVerdict::no_progress: return report(kernel::Report::no_progress, bus);
    }
  } else if (const auto* end = std::get_if<PrimitiveEnded>(&e.body)) {
    Active* a = driving_ ? find(*driving_) : nullptr;
    if (a != nullptr && a->stepped_arc && end->nominal) a->remaining_m -= a->proposed.length_m;
  } else if (const auto* pc = std::get_if<ParamChanged>(&e.body)) {
    (void)params_.set(pc->name.data(), pc->value);
  }
}

void Mobm::on_command(const MobilityCommand& m, Bus& bus) {
  kernel::GroundCommand g = m.command;
  if (m.absolute_heading_rad) {
    g.body = kernel::TurnInPlaceCmd{wrap_pi(*m.absolute_heading_rad - pose_.pose.heading_rad)};
  }
  Active a;
  a.index = m.index;
  a.id = g.id;
  a.realtime = m.realtime;
  if (const auto* w = std::get_if<kernel::GoToWaypointCmd>(&g.body)) {
    a.goal = true;
    a.waypoint = *w;
    a.mode = w->mode;
  } else if (const auto* arc = std::get_if<kernel::ArcCmd>(&g.body)) {
    a.mode = arc->mode;
    a.stepped_arc = kernel::steps_between_images(arc->mode);
    a.curvature_per_m = arc->curvature_per_m;
    a.remaining_m = arc->length_m;
  } else if (std::holds_alternative<kernel::TurnToRockCmd>(g.body)) {
    a.turn_to_rock = true;
  }
  if (is_motion(g.body)) driving_ = g.id;
  commands_.push_back(a);
  bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{g});
}

void Mobm::on_kernel(const kernel::Action& action, Bus& bus) {
  if (const auto* c = std::get_if<kernel::Completion>(&action)) {
    Active* a = find(c->command);
    if (a == nullptr) return;
    bus.post(ObjectId::mobm, ObjectId::cmd, CommandDone{a->index, a->id, a->realtime, c->outcome, c->fault, c->veto});
    if (driving_ == c->command) driving_.reset();
    commands_.erase(commands_.begin() + (a - commands_.data()));
    return;
  }
  if (const auto* mc = std::get_if<kernel::ModeChanged>(&action)) {
    if (mc->to == kernel::ModeId::stationary) next_step(bus);
    return;
  }
  if (const auto* v = std::get_if<kernel::Veto>(&action)) {
    Active* a = driving_ ? find(*driving_) : nullptr;
    if (v->command || a == nullptr) return;
    // A vetoed proposal: NAV blocks that candidate and tries another; a stepped directed arc has
    // no other, so its step cannot be driven.
    if (!a->goal || ++a->attempt > kMaxPlanAttempts) return report(kernel::Report::nav_no_path, bus);
    plan(bus);
  }
}

void Mobm::next_step(Bus& bus) {
  Active* a = driving_ ? find(*driving_) : nullptr;
  if (a == nullptr) return;
  a->attempt = 0;
  if (a->turn_to_rock) {
    log_.add(bus.now_s(), NoteLog{"MOBM: TURN_TO_A_ROCK needs rock detection (perception), not built yet"});
    return report(kernel::Report::nav_no_path, bus);
  }
  const kernel::ModeTraits t = kernel::traits(a->mode);
  if (t.terrain_assessment || t.visual_odometry) {
    bus.post(ObjectId::mobm, ObjectId::img, ImageRequest{++image_serial_});
    return;
  }
  plan(bus);
}

void Mobm::plan(Bus& bus) {
  Active* a = driving_ ? find(*driving_) : nullptr;
  if (a == nullptr) return;
  if (a->goal) {
    PlanRequest req;
    req.pose = pose_.pose;
    req.goal_x_m = a->waypoint.x_m;
    req.goal_y_m = a->waypoint.y_m;
    req.tolerance_m = a->waypoint.tolerance_m;
    req.mode = a->mode;
    req.attempt = a->attempt;
    req.new_command = a->first_step;
    req.goal = a->waypoint;
    a->first_step = false;
    bus.post(ObjectId::mobm, ObjectId::nav, req);
    return;
  }
  if (a->stepped_arc) {
    // The next imaging step of a directed arc; terrain assessment (for the guarded modes) is not
    // built yet, so the map that goes with it is all unknown and the kernel decides.
    const double step = std::min(std::fabs(a->remaining_m), params_.get("max_image_step_m"));
    a->proposed = kernel::Primitive::arc(a->curvature_per_m, std::copysign(step, a->remaining_m));
    log_.add(bus.now_s(), ProposalLog{a->proposed, a->index, -1});
    bus.post(ObjectId::mobm, ObjectId::krn, KernelInput{kernel::Proposal{a->proposed, kernel::GoodnessMap{}}});
  }
}

// ---- CMD ------------------------------------------------------------------------------------

void Cmd::complete_local(const Uplink& u, kernel::Outcome outcome, Bus& bus) {
  const kernel::CommandId id = waiting_.value_or(0);
  CommandDone d{u.index, id, u.realtime, outcome, std::nullopt, std::nullopt};
  log_.add(bus.now_s(), d);
  if (!u.realtime) {
    waiting_.reset();
    ++next_;
    if (next_ < sequence_.size()) dispatch(sequence_[next_], bus);  // bounded by the sequence
  }
}

void Cmd::dispatch(const Uplink& u, Bus& bus) {
  const kernel::CommandId id = next_id_++;
  if (!u.realtime) waiting_ = id;
  log_.add(bus.now_s(), CommandStarted{u.index, id, u.realtime});
  if (const auto* w = std::get_if<Wait>(&u.body)) {
    wait_until_s_ = bus.now_s() + w->duration_s;
    return;
  }
  if (const auto* sp = std::get_if<SetParam>(&u.body)) {
    const std::string_view param(sp->name.data());
    if (auto err = params_.set(param, sp->value)) {
      log_.add(bus.now_s(), NoteLog{"CMD: SET_PARAM refused: " + *err});
      return complete_local(u, kernel::Outcome::vetoed, bus);
    }
    for (const ObjectId to : {ObjectId::drive, ObjectId::sapp, ObjectId::mobm}) {
      bus.post(ObjectId::cmd, to, ParamChanged{sp->name, sp->value});
    }
    if (kernel::KernelParams::find(param) == nullptr) return complete_local(u, kernel::Outcome::success, bus);
    MobilityCommand m;
    m.index = u.index;
    m.command.id = id;
    m.command.body = kernel::SetParamsCmd{params_.kernel()};
    bus.post(ObjectId::cmd, ObjectId::mobm, m);
    return;
  }
  MobilityCommand m;
  m.index = u.index;
  m.realtime = u.realtime;
  m.command.id = id;
  m.command.timeout_ms = static_cast<std::uint32_t>(std::llround(std::min(u.timeout_s, 2.0e6) * 1000.0));
  std::visit(
      [&](const auto& body) {
        using T = std::decay_t<decltype(body)>;
        if constexpr (std::is_same_v<T, TurnToHeading>) {
          m.absolute_heading_rad = body.heading_rad;
          m.command.body = kernel::TurnInPlaceCmd{0.0};
        } else if constexpr (!std::is_same_v<T, Wait> && !std::is_same_v<T, SetParam>) {
          m.command.body = body;
        }
      },
      u.body);
  if (tod_limit_ && is_motion(m.command.body)) {
    m.command.tod_limited = true;
    m.command.tod_limit_ms = *tod_limit_;
  }
  bus.post(ObjectId::cmd, ObjectId::mobm, m);
}

void Cmd::receive(const Envelope& e, Bus& bus) {
  const auto* d = std::get_if<CommandDone>(&e.body);
  if (d == nullptr) return;
  log_.add(bus.now_s(), *d);
  if (!d->realtime && waiting_ == d->id) {
    waiting_.reset();
    ++next_;
    if (next_ < sequence_.size()) dispatch(sequence_[next_], bus);  // the next, only now
  }
}

void Cmd::tick(double t_s, Bus& bus) {
  // Real-time commands: on receipt, whatever the sequence is doing.
  for (const Uplink& u : std::exchange(realtime_queue_, {})) dispatch(u, bus);
  if (!started_) {
    started_ = true;
    if (!sequence_.empty()) dispatch(sequence_[0], bus);
  }
  if (wait_until_s_ && t_s + 1e-9 >= *wait_until_s_ && next_ < sequence_.size()) {
    wait_until_s_.reset();
    const Uplink u = sequence_[next_];
    complete_local(u, kernel::Outcome::success, bus);
  }
}

}  // namespace mer::platform
