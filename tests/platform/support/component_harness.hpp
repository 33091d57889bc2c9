// component_harness.hpp — one flight-software object under test, in the manner of F Prime's
// component unit tests: the test posts messages to it as any other object would, runs its tick,
// and asserts on what it posted (and to whom), in order. The object sits on a real Bus and
// Scheduler; every other ObjectId is a recorder that keeps what it receives.
//
//   TelemetryLog log;
//   Mot mot(log);
//   ComponentHarness h(ObjectId::mot, mot);
//   h.post(ObjectId::drive, MotorGroupCommand{...});   // delivered at once, at the harness clock
//   h.tick(0.125);                                     // mot.tick(), then deliver what it posted
//   const auto status = h.sent<MotorStatus>(ObjectId::sapp);
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform::test {

class ComponentHarness {
 public:
  ComponentHarness(ObjectId id, Object& object) : id_(id), object_(object) {
    for (std::size_t i = 0; i < kObjectCount; ++i) {
      const auto other = static_cast<ObjectId>(i);
      if (other != id) scheduler_.attach(other, recorders_[i]);
    }
    scheduler_.attach(id, object);
  }

  [[nodiscard]] Bus& bus() noexcept { return scheduler_.bus(); }
  [[nodiscard]] double now() const noexcept { return now_s_; }
  void set_time(double t_s) noexcept {
    now_s_ = t_s;
    scheduler_.set_time(t_s);
  }

  // Posts `message` from `from` to the object under test and delivers everything pending.
  template <class M>
  void post(ObjectId from, M message) {
    scheduler_.bus().post(from, id_, Message{std::move(message)});
    scheduler_.deliver_all();
  }
  // Runs the object's 8 Hz tick at t_s, then delivers what it posted.
  void tick(double t_s) {
    set_time(t_s);
    object_.tick(t_s, scheduler_.bus());
    scheduler_.deliver_all();
  }

  // Every message of type M the object under test sent to `to` (or to anyone), oldest first.
  template <class M>
  [[nodiscard]] std::vector<M> sent(std::optional<ObjectId> to = std::nullopt) const {
    std::vector<M> out;
    for (const Envelope& e : log_of(to)) {
      if (e.from != id_) continue;
      if (const auto* m = std::get_if<M>(&e.body)) out.push_back(*m);
    }
    return out;
  }
  template <class M>
  [[nodiscard]] std::optional<M> last(ObjectId to) const {
    const std::vector<M> all = sent<M>(to);
    return all.empty() ? std::nullopt : std::optional<M>(all.back());
  }
  // Every envelope the object under test posted, in posting order.
  [[nodiscard]] std::vector<Envelope> outbox() const {
    std::vector<Envelope> out = log_of(std::nullopt);
    std::erase_if(out, [&](const Envelope& e) { return e.from != id_; });
    return out;
  }
  // Forgets what the recorders have received.
  void clear() {
    for (Recorder& r : recorders_) r.got.clear();
  }

 private:
  struct Recorder final : Object {
    std::vector<Envelope> got;
    void receive(const Envelope& e, Bus& /*bus*/) override { got.push_back(e); }
  };
  [[nodiscard]] std::vector<Envelope> log_of(std::optional<ObjectId> to) const {
    std::vector<Envelope> out;
    for (std::size_t i = 0; i < kObjectCount; ++i) {
      if (to && index(*to) != i) continue;
      out.insert(out.end(), recorders_[i].got.begin(), recorders_[i].got.end());
    }
    std::sort(out.begin(), out.end(), [](const Envelope& a, const Envelope& b) { return a.seq < b.seq; });
    return out;
  }

  ObjectId id_;
  Object& object_;
  Scheduler scheduler_;
  std::array<Recorder, kObjectCount> recorders_;
  double now_s_ = 0.0;
};

// Entries of type T in a drained telemetry log.
template <class T>
[[nodiscard]] std::vector<T> entries(const std::vector<LogEntry>& log) {
  std::vector<T> out;
  for (const LogEntry& e : log) {
    if (const auto* t = std::get_if<T>(&e.body)) out.push_back(*t);
  }
  return out;
}

}  // namespace mer::platform::test
