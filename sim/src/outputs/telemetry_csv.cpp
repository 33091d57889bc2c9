// outputs/telemetry_csv.cpp — telemetry.csv (outputs/telemetry_csv.hpp).
#include "mer/sim/outputs/telemetry_csv.hpp"

#include "mer/platform/math.hpp"
#include "mer/sim/outputs/text.hpp"

namespace mer::sim {

std::vector<std::string> telemetry_columns() {
  std::vector<std::string> cols = {
      "t_s",           "true_x_m",       "true_y_m",       "true_z_m",       "true_heading_deg",
      "true_roll_deg", "true_pitch_deg", "est_x_m",        "est_y_m",        "est_heading_deg",
      "tilt_deg",      "rocker_deg",     "bogie_left_deg", "bogie_right_deg"};
  for (const std::string_view motor : kMotorNames) cols.push_back("current_" + std::string(motor) + "_a");
  cols.emplace_back("kernel_mode");
  cols.emplace_back("primitive");
  return cols;
}

std::string telemetry_csv(const RunRecord& run) {
  std::string out;
  const std::vector<std::string> cols = telemetry_columns();
  for (std::size_t i = 0; i < cols.size(); ++i) {
    if (i != 0) out += ',';
    out += cols[i];
  }
  out += '\n';
  out.reserve(out.size() + run.telemetry.size() * 160);
  for (const TelemetryRow& r : run.telemetry) {
    const auto put = [&](double value, int decimals) {
      out += fixed(value, decimals);
      out += ',';
    };
    put(r.t_s, 3);
    put(r.true_pose.x_m, 4);
    put(r.true_pose.y_m, 4);
    put(r.true_pose.z_m, 4);
    put(math::rad_to_deg(r.true_pose.heading_rad), 3);
    put(math::rad_to_deg(r.true_pose.roll_rad), 3);
    put(math::rad_to_deg(r.true_pose.pitch_rad), 3);
    put(r.est_pose.x_m, 4);
    put(r.est_pose.y_m, 4);
    put(math::rad_to_deg(r.est_pose.heading_rad), 3);
    put(r.tilt_deg, 3);
    put(r.rocker_deg, 3);
    put(r.bogie_left_deg, 3);
    put(r.bogie_right_deg, 3);
    for (const double current : r.current_a) put(current, 3);
    out += csv_field(kernel::name(r.kernel_mode));
    out += ',';
    if (r.primitive) out += csv_field(name(*r.primitive));
    out += '\n';
  }
  return out;
}

}  // namespace mer::sim
