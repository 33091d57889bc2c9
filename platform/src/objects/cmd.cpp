// CMD: the sequencer (cmd.hpp).
#include "cmd.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "commands.hpp"

namespace mer::platform {

namespace {
// Every object that holds a ParamSet copy (KRN gets kernel limits as SetParamsCmd; IMG reads only
// img.*, fixed for the sol).
constexpr std::array<ObjectId, 4> kParamReaders = {ObjectId::drive, ObjectId::sapp, ObjectId::mobm,
                                                   ObjectId::nav};
void broadcast(const ParamChanged& change, Bus& bus) {
  for (const ObjectId to : kParamReaders) bus.post(ObjectId::cmd, to, change);
}
}  // namespace

void Cmd::complete_local(const Uplink& u, kernel::CommandId id, kernel::Outcome outcome,
                         std::optional<ParamErrorKind> param_error, const Bus& bus) {
  const CommandDone d{u.index, id, u.realtime, outcome, std::nullopt, std::nullopt, param_error};
  log_.add(bus.now_s(), d);
  if (!u.realtime) {
    waiting_.reset();
    ++next_;
  }
}

void Cmd::advance(Bus& bus) {
  // Dispatches sequence commands while the previous one has completed: a command that completes
  // on the spot (SET_PARAM) lets the next go at once; one that waits (a mobility command, WAIT)
  // stops the loop until its completion. Bounded by the sequence's length.
  while (!waiting_ && next_ < sequence_.size()) dispatch(sequence_[next_], bus);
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
    const double previous = params_.registry().find(param) != nullptr ? params_.get(param) : 0.0;
    if (auto err = params_.set_at_run_time(param, sp->value)) {
      log_.add(bus.now_s(), NoteLog{"CMD: SET_PARAM refused: " + err->message});
      return complete_local(u, id, kernel::Outcome::vetoed, err->kind, bus);
    }
    if (kernel::KernelParams::find(param) == nullptr) {
      broadcast(ParamChanged{sp->name, sp->value}, bus);
      return complete_local(u, id, kernel::Outcome::success, std::nullopt, bus);
    }
    // A kernel limit: the kernel takes it first (it may refuse, e.g. BUSY while a command runs);
    // the other readers hear of it only once the kernel accepted it.
    pending_params_.push_back(PendingParam{id, ParamChanged{sp->name, sp->value}, previous});
    MobilityCommand m;
    m.index = u.index;
    m.realtime = u.realtime;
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
  const auto pending = std::find_if(pending_params_.begin(), pending_params_.end(),
                                    [&](const PendingParam& p) { return p.id == d->id; });
  if (pending != pending_params_.end()) {
    if (d->outcome == kernel::Outcome::success) {
      broadcast(pending->change, bus);
    } else if (auto err = params_.set(pending->change.name.data(), pending->previous)) {
      // The old value was accepted before, so this cannot fail; if it did, say so.
      log_.add(bus.now_s(), NoteLog{"CMD: SET_PARAM could not restore the old value: " + err->message});
    }
    pending_params_.erase(pending);
  }
  log_.add(bus.now_s(), *d);
  if (!d->realtime && waiting_ == d->id) {
    waiting_.reset();
    ++next_;
    advance(bus);  // the next, only now
  }
}

void Cmd::tick(double t_s, Bus& bus) {
  // Real-time commands: on receipt, whatever the sequence is doing.
  for (const Uplink& u : std::exchange(realtime_queue_, {})) dispatch(u, bus);
  if (!started_) {
    started_ = true;
    advance(bus);
  }
  if (wait_until_s_ && t_s + 1e-9 >= *wait_until_s_ && next_ < sequence_.size()) {
    wait_until_s_.reset();
    const Uplink u = sequence_[next_];
    complete_local(u, waiting_.value_or(0), kernel::Outcome::success, std::nullopt, bus);
    advance(bus);
  }
}

}  // namespace mer::platform
