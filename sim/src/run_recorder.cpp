// run_recorder.cpp — the run record from the telemetry log and the true states (run_recorder.hpp).
#include "mer/sim/run_recorder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "mer/platform/math.hpp"
#include "mer/sim/perception_record.hpp"
#include "mer/version.hpp"

namespace mer::sim {

namespace {

math::Quat attitude(const TrueRoverState& s) { return {s.q_WR[0], s.q_WR[1], s.q_WR[2], s.q_WR[3]}; }

// The record of one drive primitive, when it is proposed (or, for a directed one, admitted).
StepRecord step_record(const kernel::Primitive& p, double t_s, int index, int command_index) {
  StepRecord s;
  s.index = index;
  s.t_s = t_s;
  s.command_index = command_index;
  s.kind = p.kind;
  s.curvature_per_m = p.curvature_per_m;
  s.length_m = p.length_m;
  s.turn_deg = math::rad_to_deg(p.turn_rad);
  return s;
}

std::string at_time(double t_s, std::string_view text) {
  std::array<char, 48> prefix{};
  std::snprintf(prefix.data(), prefix.size(), "t=%.3f s: ", t_s);
  return std::string(prefix.data()) + std::string(text);
}

}  // namespace

Pose6 pose_of(const TrueRoverState& state) {
  const TrueRoverState& s = state;
  const math::HeadingPitchRoll e = math::heading_pitch_roll(attitude(s));
  return Pose6{s.p_WR[0], s.p_WR[1], s.p_WR[2], e.heading_rad, e.roll_rad, e.pitch_rad};
}

double tilt_deg(const TrueRoverState& state) { return math::rad_to_deg(math::tilt_rad(attitude(state))); }

double northerly_tilt_deg(const TrueRoverState& state) {
  return math::rad_to_deg(math::northerly_tilt_rad(attitude(state)));
}

RunRecorder::RunRecorder(const Scenario& scenario, std::uint64_t seed, ProfileName profile,
                         const Terrain& terrain) {
  RunRecord& r = record_;
  r.scenario = scenario.name;
  r.scenario_file = scenario.file;
  r.seed = seed;
  r.profile = profile;
  r.version = kMerVersion;
  r.terrain.area_m2 = terrain.area_m2();
  r.terrain.rocks_total = terrain.rocks().size();
  r.terrain.rocks_by_min_diameter = count_rocks_by_min_diameter(terrain.rocks());
  auto add = [&](const SequencedCommand& command, bool realtime) {
    CommandRecord c;
    c.index = static_cast<int>(r.commands.size());
    c.cmd = command.kind();
    c.realtime = realtime;
    r.commands.push_back(c);
  };
  for (const SequencedCommand& c : scenario.sequence) add(c, false);
  for (const RealtimeCommand& c : scenario.realtime) add(c.command, true);
  started_.assign(r.commands.size(), false);
  completed_.assign(r.commands.size(), false);
}

void RunRecorder::truth(const TrueRoverState& state) {
  const TrueRoverState& now = state;
  if (last_) true_distance_m_ += std::hypot(now.p_WR[0] - last_->p_WR[0], now.p_WR[1] - last_->p_WR[1]);
  last_ = now;
}

void RunRecorder::end_cycle() {
  if (open_step_ && last_) {
    StepRecord& s = record_.steps[*open_step_];
    s.max_tilt_deg = std::max(s.max_tilt_deg, tilt_deg(*last_));
  }
}

void RunRecorder::on_action(double t_s, const kernel::Action& action) {
  const double ts = t_s;
  RunRecord& rec = record_;
  if (const auto* admit = std::get_if<kernel::AdmitMotion>(&action)) {
    ++rec.kernel.admitted;
    // A proposed primitive was logged as a step when proposed; a directed one is admitted on its
    // command and becomes a step here.
    const bool pending_proposal = !rec.steps.empty() && !rec.steps.back().admitted && !rec.steps.back().veto;
    if (!pending_proposal) {
      const auto it = command_of_id_.find(admit->grant.command());
      const int command = it == command_of_id_.end() ? -1 : static_cast<int>(it->second);
      rec.steps.push_back(step_record(admit->grant.primitive(), ts, static_cast<int>(rec.steps.size()) + 1, command));
    }
    rec.steps.back().admitted = true;
    if (rec.steps.back().autonav) ++rec.drive.autonav_steps;
    open_step_ = rec.steps.size() - 1;
    step_true_start_m_ = true_distance_m_;
  } else if (const auto* v = std::get_if<kernel::Veto>(&action)) {
    ++rec.kernel.vetoed[v->reason];
    if (!v->command && !rec.steps.empty() && !rec.steps.back().admitted && !rec.steps.back().veto) {
      rec.steps.back().veto = v->reason;
    }
  } else if (const auto* f = std::get_if<kernel::FaultRaised>(&action)) {
    rec.kernel.faults.push_back(FaultRecord{ts, f->type, f->cls});
    rec.messages.push_back(at_time(ts, "kernel fault " + std::string(kernel::name(f->type))));
  }
}

void RunRecorder::on_started(double ts, const platform::CommandStarted& cs) {
  if (cs.index >= record_.commands.size()) return;  // not a scenario command: nothing to record
  command_of_id_[cs.id] = cs.index;
  if (!started_[cs.index]) {
    started_[cs.index] = true;
    record_.commands[cs.index].start_s = ts;
  }
}

void RunRecorder::on_done(double ts, const platform::CommandDone& cd) {
  if (cd.index >= record_.commands.size()) return;
  CommandRecord& c = record_.commands[cd.index];
  c.end_s = ts;
  ++c.completions;
  // One scenario command may be several uplinks (KEEPOUT add lists): the first outcome other than
  // success stays.
  if (!completed_[cd.index] || c.outcome == CommandOutcome::success) {
    c.outcome = to_command_outcome(cd.outcome);
    if (cd.fault) c.fault.emplace(*cd.fault);
    if (cd.veto) c.veto.emplace(*cd.veto);
    if (cd.param_error) c.param_error.emplace(*cd.param_error);  // SET_PARAM refused
  }
  completed_[cd.index] = true;
}

void RunRecorder::on_primitive_end(double ts, const platform::PrimitiveEndLog& pe) {
  if (!open_step_) return;
  StepRecord& s = record_.steps[*open_step_];
  s.end_s = ts;
  s.odometry_distance_m = pe.odometry_m;
  s.true_distance_m = true_distance_m_ - step_true_start_m_;
  open_step_.reset();
}

void RunRecorder::log(const platform::LogEntry& entry) {
  if (record_perception(entry, record_)) return;  // goodness map, visodom (perception_record.hpp)
  const double ts = entry.t_s;
  if (const auto* a = std::get_if<kernel::Action>(&entry.body)) {
    on_action(ts, *a);
  } else if (const auto* p = std::get_if<platform::ProposalLog>(&entry.body)) {
    StepRecord s = step_record(p->primitive, ts, static_cast<int>(record_.steps.size()) + 1,
                               static_cast<int>(p->index));
    // Chosen by path selection on a goodness map (autonav); counted when the kernel admits it.
    s.autonav = p->candidate >= 0 && p->terrain_assessed;
    record_.steps.push_back(s);
  } else if (const auto* cs = std::get_if<platform::CommandStarted>(&entry.body)) {
    on_started(ts, *cs);
  } else if (const auto* cd = std::get_if<platform::CommandDone>(&entry.body)) {
    on_done(ts, *cd);
  } else if (const auto* pe = std::get_if<platform::PrimitiveEndLog>(&entry.body)) {
    on_primitive_end(ts, *pe);
  } else if (const auto* n = std::get_if<platform::NoteLog>(&entry.body)) {
    record_.messages.push_back(at_time(ts, n->text));
  }
}

void RunRecorder::finish(double t_s) {
  for (std::size_t i = 0; i < record_.commands.size(); ++i) {
    if (started_[i] && !completed_[i]) record_.commands[i].end_s = t_s;  // stays not_run
  }
  record_.drive.true_distance_m = true_distance_m_;
  record_.drive.steps = record_.kernel.admitted;
}

}  // namespace mer::sim
