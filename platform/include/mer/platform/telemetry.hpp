// mer/platform/telemetry.hpp — what the flight software records for later transmission (paper §4:
// "the software is recording system state in an array for subsequent transmission"): one
// time-ordered log of typed entries, which the objects append to and the ground (here the
// simulator's run recorder) drains.
//
//   TelemetryLog log;
//   log.add(bus.now_s(), NoteLog{"IMG: camera does not answer"});
//   for (const LogEntry& e : log.drain()) { ... std::get_if<ProposalLog>(&e.body) ... }
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "mer/kernel/actions.hpp"
#include "mer/platform/messages.hpp"

namespace mer::platform {

// MOBM proposed a primitive to the kernel.
struct ProposalLog {
  kernel::Primitive primitive;
  std::uint32_t index = 0;  // the uplink it belongs to
  int candidate = -1;       // NAV's candidate; -1 for MOBM's own (stepped directed arcs)
};
// CMD started an uplinked command.
struct CommandStarted {
  std::uint32_t index = 0;
  kernel::CommandId id = 0;
  bool realtime = false;
};
// DRIVE ended a primitive (nominally or stopped).
struct PrimitiveEndLog {
  std::uint32_t serial = 0;
  bool nominal = false;
  double odometry_m = 0.0;
};
// Free text for a person reading the report (never asserted on).
struct NoteLog {
  std::string text;
};

using LogBody = std::variant<kernel::Action, ProposalLog, CommandStarted, CommandDone,
                             PrimitiveEndLog, NoteLog>;
struct LogEntry {
  double t_s = 0.0;
  LogBody body;
};

class TelemetryLog {
 public:
  void add(double t_s, LogBody body) { entries_.push_back(LogEntry{t_s, std::move(body)}); }
  [[nodiscard]] std::vector<LogEntry> drain() { return std::exchange(entries_, {}); }

 private:
  std::vector<LogEntry> entries_;
};

}  // namespace mer::platform
