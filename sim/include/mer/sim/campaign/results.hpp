// campaign/results.hpp — what a campaign writes: one runs.jsonl line per run, and from a set of
// lines (one campaign, or the shards of one merged) summary.json, the printed table and
// campaign.html. Everything the summary says is a function of the lines, sorted by (file, run):
// the same runs give the same summary.json apart from its `timing` member, whichever process,
// --jobs or --shard made them (tested).
//
//   std::string line = run_line(facts);                  // one JSON object, no newline
//   auto outputs = summarize({line, ...});               // or an error naming the bad line
//   write outputs->summary_json, outputs->html; print outputs->table
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <tl/expected.hpp>

#include "mer/sim/campaign/monitors.hpp"
#include "mer/sim/run_record.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim::campaign {

// A run's class in the summary:
//   pass      every sequence command succeeded and every monitor held;
//   fault     a command did not succeed (a fault, a veto, a timeout: what injected faults are
//             for), every monitor held;
//   violation a monitor was violated (the run fails, whatever its commands did);
//   error     the run could not start (the scenario or its draw was refused: RunError).
enum class RunResultClass : std::uint8_t { pass, fault, violation, error };
[[nodiscard]] std::string_view name(RunResultClass r) noexcept;

struct RunFacts {
  const Scenario* scenario = nullptr;    // as loaded (the file's own faults)
  std::uint64_t run = 0;                 // index within the scenario's runs
  std::uint64_t seed = 0;
  std::vector<FaultSpec> drawn;          // the campaign's random faults
  const RunRecord* record = nullptr;     // null when the run could not start
  std::string error;                     // RunError::text() when it could not
  std::vector<Violation> violations;
  std::string replay;                    // the `rover drive` command that replays it exactly
  double wall_s = 0.0;
};

// The runs.jsonl line of a run (fields: README "rover campaign"); each violation keeps its
// evidence: time, monitor, requirement IDs, what broke, the telemetry rows 2 s either side.
[[nodiscard]] std::string run_line(const RunFacts& facts);

// The identity of a line: (file, run) and its seed; an error when the text is not a run line.
struct RunKey {
  std::string file;
  std::uint64_t run = 0;
  std::uint64_t seed = 0;
  bool operator==(const RunKey&) const = default;
};
[[nodiscard]] tl::expected<RunKey, std::string> key_of(const std::string& line);

struct CampaignOutputs {
  std::vector<std::string> lines;   // the input lines sorted by (file, run)
  std::string summary_json;         // summary.json
  std::string table;                // the printed table
  std::string html;                 // campaign.html
  std::vector<std::string> failed;  // "<result> <file> run <n> seed <s>: <replay>" per run not passed
};

// From the lines of one campaign or of several shards: an error when a line is not a run line
// or one (file, run) appears twice with different seeds (two campaigns mixed). Exact duplicates
// (a shard merged twice) count once.
[[nodiscard]] tl::expected<CampaignOutputs, std::string> summarize(const std::vector<std::string>& lines);

// The 95 % Wilson score interval of k successes in n trials ([0, 1] for n = 0).
[[nodiscard]] std::array<double, 2> wilson95(std::uint64_t k, std::uint64_t n) noexcept;

}  // namespace mer::sim::campaign
