// outputs/telemetry_csv.hpp — telemetry.csv (SPEC.md "Outputs"): one row per 8 Hz cycle.
//
// Numbers are fixed point (outputs/text.hpp fixed()): t_s 3 decimals, positions 4 (0.1 mm), angles
// 3 (deg), currents 3 (A); NaN/inf are an empty field. Text fields follow RFC 4180. '\n' line ends.
// A pure function of the record.
//
//   const std::string csv = mer::sim::telemetry_csv(run);
#pragma once

#include <string>
#include <vector>

#include "mer/sim/run_record.hpp"

namespace mer::sim {

// The header's 26 column names, in order:
// t_s, true_x_m, true_y_m, true_z_m, true_heading_deg, true_roll_deg, true_pitch_deg, est_x_m,
// est_y_m, est_heading_deg, tilt_deg, rocker_deg, bogie_left_deg, bogie_right_deg,
// current_<motor>_a for the 10 motors in kernel::Motor order, kernel_mode (idle, latched,
// stationary, moving), primitive (arc, turn_in_place, steer, cal_steering or empty).
[[nodiscard]] std::vector<std::string> telemetry_columns();
// Header row plus one row per TelemetryRow.
[[nodiscard]] std::string telemetry_csv(const RunRecord& run);

}  // namespace mer::sim
