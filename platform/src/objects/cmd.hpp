// CMD — the command sequencer (paper §2): one command at a time, the next only after the
// previous one's completion; real-time commands on receipt; WAIT; SET_PARAM.
//
// SET_PARAM, the one mechanism by which a parameter changes during the sol: CMD checks it against
// its own copy with ParamSet::set_at_run_time (a parameter fixed for the sol — every sim.* one,
// img.* — or a bad value is refused: outcome vetoed, CommandDone::param_error says why, a note
// gives the text). A kernel limit goes to the kernel first (SetParamsCmd: the kernel may refuse,
// e.g. BUSY while a mobility command runs, and CMD then restores its copy). Once the change is in
// force, CMD sends ParamChanged to every object that keeps a parameter copy (kParamReaders), and
// NAV re-configures the autonomy Navigator.
#pragma once

#include <array>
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
  // Every object that holds a ParamSet copy (KRN gets kernel limits as SetParamsCmd; IMG reads
  // only img.*, fixed for the sol).
  static constexpr std::array<ObjectId, 4> kParamReaders = {ObjectId::drive, ObjectId::sapp,
                                                            ObjectId::mobm, ObjectId::nav};
  struct PendingParam {
    kernel::CommandId id = 0;
    ParamChanged change;
    double previous = 0.0;
  };
  void dispatch(const Uplink& u, Bus& bus);
  void broadcast(const ParamChanged& change, Bus& bus);
  void complete_local(const Uplink& u, kernel::CommandId id, kernel::Outcome outcome,
                      std::optional<ParamErrorKind> param_error, Bus& bus);
  ParamSet params_;
  std::vector<PendingParam> pending_params_;  // kernel limits the kernel has not answered yet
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
