// perception_record.hpp — the run record's perception fields, filled from the flight software's
// telemetry log: RunRecord::map from the last GoodnessMapLog (what NAV planned on), one
// RunRecord::figures entry per GoodnessMapLog that carries a PlanDrawing (its step is linked by
// the run recorder when the proposal follows), and
// RunRecord::visodom from the VisodomLog entries (updates, failures, worst slip). Kept apart from
// the runner's loop so the run recorder can move without touching it.
//
//   for (const platform::LogEntry& e : fsw.drain_log()) {
//     if (record_perception(e, rec)) continue;
//     ...
//   }
#pragma once

#include "mer/platform/telemetry.hpp"
#include "mer/sim/run_record.hpp"

namespace mer::sim {

// The map layer of a goodness-map snapshot (row-major, rows × cols of the snapshot).
[[nodiscard]] MapLayer map_layer(const kernel::GoodnessMap& map);

// Records `entry` when it is a GoodnessMapLog or a VisodomLog; false (and nothing recorded) for
// every other kind of entry.
[[nodiscard]] bool record_perception(const platform::LogEntry& entry, RunRecord& record);

}  // namespace mer::sim
