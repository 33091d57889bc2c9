// scenario_bounds.hpp — the documented range of every number a scenario file holds, and of its
// lists, so that a bounded file costs bounded memory and start-up time (the table with the reason
// for each bound is in sim/README.md "Bounds of a scenario"). The loader (scenario.cpp) refuses a
// value outside its range at the line and key the user wrote (InputErrorKind::out_of_range).
//
//   if (std::fabs(x) > mer::sim::bounds::kSiteCoordinate_m) ...   // refused
#pragma once

#include <cstddef>

namespace mer::sim::bounds {

// Every site-frame coordinate (rover start, terrain origin, rocks, hills, soils, waypoints,
// keep-outs, expect's end point): |x|, |y| ≤ 100 km.
inline constexpr double kSiteCoordinate_m = 1.0e5;
// Every radius of a disc (hill, soil patch, keep-out zone, expect's final_within_m).
inline constexpr double kMaxRadius_m = 1.0e4;
// Hill heights (signed: a negative hill is a hollow).
inline constexpr double kMaxHillHeight_m = 100.0;
// Explicit rocks: diameter and exposed height.
inline constexpr double kMaxRockDiameter_m = 10.0;
inline constexpr double kMaxRockHeight_m = 10.0;
// List lengths.
inline constexpr std::size_t kMaxRockList = 10'000;
inline constexpr std::size_t kMaxHills = 1'000;
inline constexpr std::size_t kMaxSoils = 1'000;
inline constexpr std::size_t kMaxCommands = 10'000;  // sequence + realtime
inline constexpr std::size_t kMaxFaults = 1'000;
inline constexpr std::size_t kMaxKeepoutZones = 1'000;  // per KEEPOUT command
// Every time in seconds (at_s, duration_s, timeout_s, WAIT): ≤ 1e6 s (11.6 days).
inline constexpr double kMaxTime_s = 1.0e6;
// A command timeout: at least one 8 Hz flight-software cycle (a shorter one cannot be told apart
// from it; below 0.5 ms it used to round to 0 = no timeout).
inline constexpr double kMinTimeout_s = 0.125;
// Headings and turns, degrees.
inline constexpr double kMaxHeading_deg = 360.0;
inline constexpr double kMaxTurn_deg = 720.0;
// ARC: path length and curvature.
inline constexpr double kMaxArcLength_m = 1.0e3;
inline constexpr double kMaxCurvature_per_m = 1.0e3;  // |radius_m| ≥ 1 mm
// GO_TO_WAYPOINT tolerance.
inline constexpr double kMaxTolerance_m = 1.0e3;
// Fault magnitudes.
inline constexpr double kMaxImuBias_deg_per_s = 1.0e3;  // an LN-200-class gyro's range
inline constexpr double kMaxImuSpike_deg = 180.0;
inline constexpr double kMaxMessageDelay_s = 1.0e5;
// The scenario name (printed in the progress line, report.json and report.html).
inline constexpr std::size_t kMaxNameBytes = 256;
// The rover's start must be this far inside every edge of the field (its wheelbase, settled on
// the height field), so the field is at least twice as wide.
inline constexpr double kStartEdgeMargin_m = 1.0;

}  // namespace mer::sim::bounds
