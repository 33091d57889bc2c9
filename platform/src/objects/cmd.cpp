// CMD: the sequencer (cmd.hpp).
#include "cmd.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "commands.hpp"

namespace mer::platform {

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
    if (auto err = params_.set_at_run_time(param, sp->value)) {
      log_.add(bus.now_s(), NoteLog{"CMD: SET_PARAM refused: " + err->message});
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
