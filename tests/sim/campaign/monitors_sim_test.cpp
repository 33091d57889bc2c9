// The run monitors on real runs (simulator, FCL ground truth), for the rules that need the world:
// the autonomous_safety keep-out rule — the monitor's footprint entries (true pose + the
// simulator's rover, footprint.hpp) equal report.json's safety.keepout_entries, including a zone
// that takes a wheel while the rover's centre stays outside, which the centre test the monitor
// used before missed — and reactive_stop's NORTH from the true attitude.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "mer/sim/campaign/monitors.hpp"
#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim::campaign {
namespace {

RunRecord run(const Scenario& s) {
  auto r = run_scenario(s, {});
  EXPECT_TRUE(r.has_value()) << (r ? "" : r.error().text());
  return r ? std::move(r->record) : RunRecord{};
}

Scenario parsed(const std::string& text) {
  auto s = parse_scenario(text, "monitors_sim_test.yaml");
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().text());
  return s ? *std::move(s) : Scenario{};
}

// A guarded ARC (terrain assessment) with a zone uplinked 5 s in, before the first step, over the
// left wheels' line (x 0.3, y 0.8, r 0.3: its edge at y = 0.5, the wheels' centre line; the rover's
// centre 0.85 m from the zone's). The kernel then vetoes the arc (KRN-GAT-006: a zone the rover
// stands in); the rover stays put.
TEST(RunMonitorsOnRealRuns, AZoneOverAWheelIsAnEntryTheCentreTestMisses) {
  const Scenario s = parsed(R"(name: keepout-wheel
seed: 3
terrain: {size_m: [12, 8]}
rover: {x: 0, y: 0, heading_deg: 0}
sequence:
  - {cmd: ARC, length_m: 1.0, mode: guarded}
realtime:
  - {at_s: 0.5, cmd: KEEPOUT, add: [{x: 0.3, y: 0.8, radius_m: 0.3}]}
)");
  const RunRecord r = run(s);
  ASSERT_FALSE(r.telemetry.empty());
  EXPECT_EQ(r.safety.keepout_entries, 1U);
  EXPECT_EQ(footprint_keepout_entries(s, r), r.safety.keepout_entries);
  bool centre_inside = false;
  for (const TelemetryRow& row : r.telemetry) {
    centre_inside = centre_inside || std::hypot(row.true_pose.x_m - 0.3, row.true_pose.y_m - 0.8) < 0.3;
  }
  EXPECT_FALSE(centre_inside);
  // Uplinked over the standing rover: counted, but no entry by the flight software.
  const auto vs = run_monitors({s, r, s.faults, MonitorLimits{}});
  EXPECT_TRUE(vs.empty()) << (vs.empty() ? "" : vs.front().what);
}

// A moving entry: a guarded 4 m ARC (imaged and gated step by step) past a zone 1 m right of its
// line, with a 1.5 deg/s gyro yaw bias the flight software cannot see (fault_rule: imu_bias). The
// wheels drive the true rover straight; the estimate swings left, so the kernel's gate — which
// sweeps its 1.3 m disc from the *estimated* pose (KRN-GAT-001) — admits every step, and the true
// deck's right front corner enters the zone (the centre then 1.46 m from the zone's centre, 1.0 m
// at the closest).
// report.json counts the entry; so does the monitor, and it fails the run (autonomous_safety).
TEST(RunMonitorsOnRealRuns, AYawBiasCarriesTheFootprintIntoAZoneTheEstimateAvoids) {
  const Scenario s = parsed(R"(name: bias-zone
seed: 3
terrain: {size_m: [14, 8]}
rover: {x: 0, y: 0, heading_deg: 0}
sequence:
  - {cmd: KEEPOUT, add: [{x: 3.0, y: -1.0, radius_m: 0.4}]}
  - {cmd: ARC, length_m: 4.0, mode: guarded}
faults:
  - {at_s: 0, kind: imu_bias, magnitude: 1.5}
)");
  const RunRecord r = run(s);
  ASSERT_FALSE(r.telemetry.empty());
  EXPECT_EQ(r.safety.keepout_entries, 1U);
  EXPECT_EQ(footprint_keepout_entries(s, r), r.safety.keepout_entries);
  double nearest_centre_m = 1e9;
  for (const TelemetryRow& row : r.telemetry) {
    nearest_centre_m = std::min(nearest_centre_m, std::hypot(row.true_pose.x_m - 3.0, row.true_pose.y_m + 1.0));
  }
  EXPECT_GT(nearest_centre_m, 0.9);  // abeam at 1.0 m: the centre never came within 0.5 m of the zone (r 0.4 m)
  const auto vs = run_monitors({s, r, s.faults, MonitorLimits{}});
  ASSERT_EQ(vs.size(), 1U);
  EXPECT_EQ(vs.front().monitor, MonitorId::autonomous_safety);
  // Without the bias the gate keeps the rover out: no entry, no violation.
  Scenario unbiased = s;
  unbiased.faults.clear();
  const RunRecord clean = run(unbiased);
  EXPECT_EQ(clean.safety.keepout_entries, footprint_keepout_entries(unbiased, clean));
  EXPECT_TRUE(run_monitors({unbiased, clean, unbiased.faults, MonitorLimits{}}).empty());
}

// The library's keep-out sols (a zone across the next arc, vetoed; a real-time zone ahead of a
// running arc, stopped): the two counts agree (no entry in either).
TEST(RunMonitorsOnRealRuns, TheCountsAgreeOnTheKeepoutScenarios) {
  for (const char* file : {"keepout.yaml", "keepout-realtime.yaml"}) {
    auto s = load_scenario(std::string(MER_SCENARIO_DIR) + "/" + file);
    ASSERT_TRUE(s.has_value()) << file;
    const RunRecord r = run(*s);
    EXPECT_EQ(footprint_keepout_entries(*s, r), r.safety.keepout_entries) << file;
  }
}

// NORTH from the true attitude: an arc up the north (+x) flank of a hill pitches the rover's z axis
// south. With north_check_enabled and north_tilt_min_deg -5 the kernel stops it (NORTH) and
// reactive_stop holds; the same drive with the flight software's check off (the kernel's default)
// but judged against the enabled limit keeps driving past it — a violation, soon after where NORTH came.
TEST(RunMonitorsOnRealRuns, ReactiveStopJudgesNorthFromTheTrueAttitude) {
  const std::string base = R"(name: north-slope
seed: 3
terrain:
  size_m: [16, 12]
  hills:
    - {x: 6, y: 0, radius_m: 5, height_m: 1.0}
rover: {x: 0, y: 0, heading_deg: 0}
sequence:
  - {cmd: ARC, length_m: 4.0}
)";
  MonitorLimits north;
  north.north_check = true;
  north.north_tilt_min_deg = -5.0;
  const Scenario checked = parsed(base + "params: {north_check_enabled: 1, north_tilt_min_deg: -5}\n");
  const RunRecord stopped = run(checked);
  ASSERT_FALSE(stopped.kernel.faults.empty());
  EXPECT_EQ(stopped.kernel.faults.front().type, kernel::FaultType::NORTH);
  EXPECT_TRUE(run_monitors({checked, stopped, {}, north}).empty());
  const Scenario unchecked = parsed(base);
  const RunRecord drove_on = run(unchecked);
  const auto vs = run_monitors({unchecked, drove_on, {}, north});
  ASSERT_EQ(vs.size(), 1U);
  EXPECT_EQ(vs.front().monitor, MonitorId::reactive_stop);
  // After the kernel's NORTH (it sees the limit, the monitor the limit + 1 deg of sensing margin:
  // about 3 s more of the climb), within a few seconds of it.
  EXPECT_GT(vs.front().t_s, stopped.kernel.faults.front().t_s);
  EXPECT_LT(vs.front().t_s, stopped.kernel.faults.front().t_s + 5.0);
  EXPECT_TRUE(run_monitors({unchecked, drove_on, {}, MonitorLimits{}}).empty());  // judged by the run's own limits
}

}  // namespace
}  // namespace mer::sim::campaign
