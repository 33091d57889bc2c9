// outputs/summary.cpp — the one-screen stdout summary (outputs/summary.hpp).
#include "mer/sim/outputs/summary.hpp"

#include <algorithm>

#include "mer/sim/outputs/text.hpp"
#include "vetoes.hpp"

namespace mer::sim {

namespace {

// Which mode drove, and what terrain assessment did.
std::string nav_line(const RunRecord& run) {
  std::string nav = "nav: ";
  for (std::size_t i = 0; i < run.nav.modes.size(); ++i) {
    nav += (i == 0 ? "" : ", ") + std::string(name(run.nav.modes[i]));
  }
  if (run.nav.modes.empty()) nav += "no drive command";
  if (run.nav.pairs_processed > 0 || run.nav.terrain_steps > 0) {
    nav += "; " + std::to_string(run.nav.pairs_processed) + " stereo pairs (" +
           fixed(run.nav.mean_points_per_pair, 0, "?") + " XYZ points each), " +
           std::to_string(run.nav.skipped_assessments) + " skipped assessments, " +
           std::to_string(run.nav.no_path_steps) + " NO_PATH steps";
  } else {
    nav += "; no terrain assessment";
  }
  return nav + "\n";
}

}  // namespace

std::string summary_text(const RunRecord& run) {
  std::string s;
  s += "rover drive: " + terminal_safe(run.scenario) + " (seed " + std::to_string(run.seed) +
       ", profile " + std::string(name(run.profile)) + ", version " + terminal_safe(run.version) +
       ")\n";
  constexpr std::size_t kMaxCommandLines = 8;
  s += "commands:\n";
  for (std::size_t i = 0; i < run.commands.size() && i < kMaxCommandLines; ++i) {
    const CommandRecord& c = run.commands[i];
    std::string line = "  " + std::to_string(c.index) + " " + std::string(name(c.cmd));
    if (c.realtime) line += " (realtime)";
    line.resize(std::max<std::size_t>(line.size() + 1, 26), ' ');
    line += name(c.outcome);
    // (Appended piece by piece: g++ 12 warns falsely (-Wrestrict) on "text" + std::string here.)
    if (c.fault) line.append(" ").append(kernel::name(*c.fault));
    if (const auto veto = veto_name(c)) line.append(" veto ").append(*veto);
    line += "  " + fixed(c.start_s, 1, "?") + "-" + fixed(c.end_s, 1, "?") + " s";
    s += line + "\n";
  }
  if (run.commands.size() > kMaxCommandLines) {
    s += "  ... " + std::to_string(run.commands.size() - kMaxCommandLines) + " more\n";
  }
  if (run.commands.empty()) s += "  (none)\n";
  const DriveRecord& d = run.drive;
  s += "distance: true " + fixed(d.true_distance_m, 2, "?") + " m, odometry " +
       fixed(d.odometry_distance_m, 2, "?") + " m; " + std::to_string(d.steps) + " steps (" +
       std::to_string(d.autonav_steps) + " autonav)\n";
  s += "final pose error: " + fixed(d.position_error_m, 3, "?") + " m (true " +
       fixed(d.final_pose_true.x_m, 2, "?") + ", " + fixed(d.final_pose_true.y_m, 2, "?") +
       "; estimated " + fixed(d.final_pose_estimated.x_m, 2, "?") + ", " +
       fixed(d.final_pose_estimated.y_m, 2, "?") + ")\n";
  s += "safety: " + std::to_string(run.safety.hazard_contacts) + " hazard contacts, " +
       std::to_string(run.safety.keepout_entries) + " keep-out entries, max tilt " +
       fixed(run.safety.max_tilt_deg, 1, "?") + " deg, min clearance " +
       fixed(run.safety.min_clearance_m, 3, "?") + " m\n";
  std::string faults = "faults: " + std::to_string(run.kernel.faults.size());
  for (std::size_t i = 0; i < run.kernel.faults.size() && i < 4; ++i) {
    const FaultRecord& f = run.kernel.faults[i];
    faults += i == 0 ? " (" : ", ";
    faults += kernel::name(f.type);
    faults += " at " + fixed(f.t_s, 1, "?") + " s";
  }
  if (run.kernel.faults.size() > 4) faults += ", ...";
  if (!run.kernel.faults.empty()) faults += ")";
  faults += "; vetoes: " + std::to_string(total_vetoes(run.kernel));
  std::size_t shown = 0;
  for (const auto& [reason, count] : vetoes_by_name(run.kernel)) {
    if (shown == 4) {
      faults += ", ...";
      break;
    }
    faults += shown == 0 ? " (" : ", ";
    faults += reason;
    faults.append(" ").append(std::to_string(count));
    ++shown;
  }
  if (shown != 0) faults += ")";
  s += faults + "\n";
  s += nav_line(run);
  s += "visodom: " + std::to_string(run.visodom.updates) + " updates, " +
       std::to_string(run.visodom.failures) + " failures, max slip " +
       fixed(run.visodom.max_slip, 3, "?") + "\n";
  s += "time: sim " + fixed(run.timing.sim_time_s, 1, "?") + " s, wall " +
       fixed(run.timing.wall_time_s, 2, "?") + " s, real-time factor " +
       fixed(run.timing.real_time_factor, 1, "?") + "\n";
  return s;
}

}  // namespace mer::sim
