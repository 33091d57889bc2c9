// mer/platform/scheduler.hpp — the message bus and the deterministic priority scheduler.
//
// Paper §2: each object has its own thread of control and its own state, and objects talk only in
// self-contained messages. Here the threads are simulated: one `Scheduler` delivers every pending
// message to its recipient in priority order (ObjectId order: MOT and IMU first, NAV last), FIFO
// among equal priorities, and runs each object's 8 Hz `tick` in a fixed order. Same inputs, same
// interleaving — so a run can be replayed bit for bit, which real pre-emptive tasks cannot offer.
//
// A route (from, to) can be given a fault — drop every message, or delay it by some seconds — which
// is how the simulator's fault injector reaches the bus (message_loss, message_delay).
//
//   Scheduler s;
//   s.attach(ObjectId::mot, mot);  ...
//   s.bus().post(ObjectId::hw, ObjectId::mot, HwReadings{frame});
//   s.run_cycle(t_s);   // deliver, tick, deliver
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "mer/platform/messages.hpp"

namespace mer::platform {

inline constexpr double kCycle_s = 0.125;  // the 8 Hz monitoring period

class Bus;

class Object {
 public:
  virtual ~Object() = default;
  virtual void receive(const Envelope& e, Bus& bus) = 0;
  // The object's 8 Hz periodic work, after the cycle's hardware readings were delivered.
  virtual void tick(double /*t_s*/, Bus& /*bus*/) {}
};

struct RouteFault {
  bool drop = false;
  double delay_s = 0.0;
};

class Bus {
 public:
  void post(ObjectId from, ObjectId to, Message body);
  double now_s() const noexcept { return now_s_; }
  void set_route_fault(ObjectId from, ObjectId to, RouteFault fault) noexcept;
  void clear_route_fault(ObjectId from, ObjectId to) noexcept;
  std::uint64_t dropped() const noexcept { return dropped_; }
  std::uint64_t delayed() const noexcept { return delayed_; }
  std::uint64_t delivered() const noexcept { return delivered_; }

 private:
  friend class Scheduler;
  struct Delayed {
    double due_s;
    Envelope envelope;
  };
  double now_s_ = 0.0;
  std::uint64_t seq_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t delayed_ = 0;
  std::uint64_t delivered_ = 0;
  std::vector<Envelope> pending_;
  std::vector<Delayed> later_;
  std::array<RouteFault, kObjectCount * kObjectCount> routes_{};
};

class Scheduler {
 public:
  void attach(ObjectId id, Object& object) noexcept { objects_[index(id)] = &object; }
  Bus& bus() noexcept { return bus_; }
  // One 8 Hz cycle at time t_s: release delayed messages that are due, deliver everything
  // pending, then tick every object in tick order, delivering after each tick.
  void run_cycle(double t_s);
  // Delivers pending messages, highest priority first; bounded (a message storm is a defect and
  // stops the cycle: `overflowed()` then says so).
  void deliver_all();
  bool overflowed() const noexcept { return overflowed_; }

  // The order objects tick in: estimation before the monitors that use it, NAV last.
  static constexpr std::array<ObjectId, kObjectCount> kTickOrder = {
      ObjectId::hw,  ObjectId::mot, ObjectId::imu, ObjectId::sapp, ObjectId::drive, ObjectId::krn,
      ObjectId::arb, ObjectId::acm, ObjectId::cmd, ObjectId::mobm, ObjectId::img,  ObjectId::nav};

 private:
  static constexpr std::size_t kMaxDeliveriesPerCycle = 10'000;
  Bus bus_;
  std::array<Object*, kObjectCount> objects_{};
  bool overflowed_ = false;
};

}  // namespace mer::platform
