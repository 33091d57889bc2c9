// The bus and the scheduler (scheduler.hpp).
#include "mer/platform/scheduler.hpp"

#include <algorithm>

namespace mer::platform {

std::string_view name(ObjectId id) noexcept {
  switch (id) {
    case ObjectId::hw: return "HW";
    case ObjectId::mot: return "MOT";
    case ObjectId::imu: return "IMU";
    case ObjectId::drive: return "DRIVE";
    case ObjectId::krn: return "KRN";
    case ObjectId::sapp: return "SAPP";
    case ObjectId::arb: return "ARB";
    case ObjectId::acm: return "ACM";
    case ObjectId::cmd: return "CMD";
    case ObjectId::mobm: return "MOBM";
    case ObjectId::img: return "IMG";
    case ObjectId::nav: return "NAV";
  }
  return "?";
}

void Bus::post(ObjectId from, ObjectId to, Message body) {
  Envelope e{from, to, seq_++, std::move(body)};
  const RouteFault& f = routes_[index(from) * kObjectCount + index(to)];
  if (f.drop) {
    ++dropped_;
    return;
  }
  if (f.delay_s > 0.0) {
    ++delayed_;
    later_.push_back(Delayed{now_s_ + f.delay_s, std::move(e)});
    return;
  }
  pending_.push_back(std::move(e));
}

void Bus::set_route_fault(ObjectId from, ObjectId to, RouteFault fault) noexcept {
  routes_[index(from) * kObjectCount + index(to)] = fault;
}

void Bus::clear_route_fault(ObjectId from, ObjectId to) noexcept {
  routes_[index(from) * kObjectCount + index(to)] = RouteFault{};
}

void Scheduler::deliver_all() {
  std::size_t deliveries = 0;
  while (!bus_.pending_.empty()) {
    if (deliveries++ >= kMaxDeliveriesPerCycle) {
      overflowed_ = true;
      bus_.pending_.clear();
      return;
    }
    // Highest priority recipient (lowest ObjectId), then the oldest message.
    const auto it = std::min_element(bus_.pending_.begin(), bus_.pending_.end(),
                                     [](const Envelope& a, const Envelope& b) {
                                       if (a.to != b.to) return a.to < b.to;
                                       return a.seq < b.seq;
                                     });
    const Envelope e = std::move(*it);
    bus_.pending_.erase(it);
    ++bus_.delivered_;
    if (Object* o = objects_[index(e.to)]) o->receive(e, bus_);
  }
}

void Scheduler::run_cycle(double t_s) {
  bus_.now_s_ = t_s;
  // Delayed messages that are due join the pending ones in their original posting order.
  std::stable_sort(bus_.later_.begin(), bus_.later_.end(),
                   [](const Bus::Delayed& a, const Bus::Delayed& b) { return a.envelope.seq < b.envelope.seq; });
  for (auto it = bus_.later_.begin(); it != bus_.later_.end();) {
    if (it->due_s <= t_s + 1e-9) {
      bus_.pending_.push_back(std::move(it->envelope));
      it = bus_.later_.erase(it);
    } else {
      ++it;
    }
  }
  deliver_all();
  for (const ObjectId id : kTickOrder) {
    if (Object* o = objects_[index(id)]) o->tick(t_s, bus_);
    deliver_all();
  }
}

}  // namespace mer::platform
