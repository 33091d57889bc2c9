// CMD — the command sequencer (paper §2): one command at a time, the next only after the
// previous one's completion; real-time commands on receipt; WAIT; SET_PARAM.
#pragma once

#include <optional>
#include <vector>

#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Cmd final : public Object {
 public:
  Cmd(const ParamSet& params, std::optional<kernel::SolTimeMs> tod_limit, TelemetryLog& log)
      : params_(params), tod_limit_(tod_limit), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  void load(std::vector<Uplink> sequence) { sequence_ = std::move(sequence); }
  void realtime(const Uplink& u) { realtime_queue_.push_back(u); }
  [[nodiscard]] bool done() const noexcept { return started_ && next_ >= sequence_.size() && !waiting_; }

 private:
  void dispatch(const Uplink& u, Bus& bus);
  void complete_local(const Uplink& u, kernel::Outcome outcome, Bus& bus);
  ParamSet params_;
  std::optional<kernel::SolTimeMs> tod_limit_;
  TelemetryLog& log_;
  std::vector<Uplink> sequence_;
  std::vector<Uplink> realtime_queue_;
  std::size_t next_ = 0;
  bool started_ = false;
  std::optional<kernel::CommandId> waiting_;  // the sequence command in progress
  std::optional<double> wait_until_s_;
  kernel::CommandId next_id_ = 1;
};

}  // namespace mer::platform
