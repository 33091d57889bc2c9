// outputs/report_json.cpp — report.json: the record as an nlohmann::ordered_json, and the layout
// printer (outputs/report_json.hpp has the rules).
#include "mer/sim/outputs/report_json.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "mer/platform/math.hpp"
#include "mer/sim/terrain.hpp"
#include "vetoes.hpp"

namespace mer::sim {

namespace {

using Json = nlohmann::ordered_json;

// A double as a JSON value: kept as a float even when integral (json_number prints 1.0).
// (Not `Json{v}`: a braced list of one value is a one-element array to nlohmann.)
Json number(double v) { return Json(v); }  // NOLINT(modernize-return-braced-init-list)

template <typename T>
Json optional_name(const std::optional<T>& v) {
  return v ? Json(std::string(name(*v))) : Json(nullptr);
}
Json optional_name(const std::optional<std::string_view>& v) {
  return v ? Json(std::string(*v)) : Json(nullptr);
}

Json pose(const Pose6& p) {
  return Json{{"x", number(p.x_m)},
              {"y", number(p.y_m)},
              {"z", number(p.z_m)},
              {"heading_deg", number(math::rad_to_deg(p.heading_rad))},
              {"roll_deg", number(math::rad_to_deg(p.roll_rad))},
              {"pitch_deg", number(math::rad_to_deg(p.pitch_rad))}};
}

Json document(const RunRecord& run, bool with_timing) {
  Json j = Json::object();
  j["scenario"] = run.scenario;
  j["scenario_file"] = run.scenario_file;
  j["seed"] = run.seed;
  j["profile"] = std::string(name(run.profile));
  j["version"] = run.version;

  Json commands = Json::array();
  for (const CommandRecord& c : run.commands) {
    commands.push_back(Json{{"index", c.index},
                            {"cmd", std::string(name(c.cmd))},
                            {"outcome", std::string(name(c.outcome))},
                            {"fault", optional_name(c.fault)},
                            {"veto", optional_name(veto_name(c))},
                            {"start_s", number(c.start_s)},
                            {"end_s", number(c.end_s)},
                            {"realtime", c.realtime}});
  }
  j["commands"] = std::move(commands);

  const DriveRecord& d = run.drive;
  j["drive"] = Json{{"odometry_distance_m", number(d.odometry_distance_m)},
                    {"true_distance_m", number(d.true_distance_m)},
                    {"steps", d.steps},
                    {"autonav_steps", d.autonav_steps},
                    {"final_pose_true", pose(d.final_pose_true)},
                    {"final_pose_estimated", pose(d.final_pose_estimated)},
                    {"position_error_m", number(d.position_error_m)}};

  Json vetoed = Json::object();
  for (const auto& [reason, count] : vetoes_by_name(run.kernel)) vetoed[std::string(reason)] = count;
  Json faults = Json::array();
  for (const FaultRecord& f : run.kernel.faults) {
    faults.push_back(Json{{"t_s", number(f.t_s)},
                          {"type", std::string(kernel::name(f.type))},
                          {"class", std::string(kernel::name(f.cls))}});
  }
  j["kernel"] = Json{{"admitted", run.kernel.admitted}, {"vetoed", std::move(vetoed)},
                     {"faults", std::move(faults)}};

  const SafetyRecord& s = run.safety;
  Json events = Json::array();
  for (const HazardEvent& e : s.events) {
    events.push_back(Json{{"t_s", number(e.t_s)},
                          {"part", std::string(name(e.part))},
                          {"what", std::string(name(e.what))},
                          {"x", number(e.x_m)},
                          {"y", number(e.y_m)}});
  }
  j["safety"] = Json{{"hazard_contacts", s.hazard_contacts},
                     {"keepout_entries", s.keepout_entries},
                     {"max_tilt_deg", number(s.max_tilt_deg)},
                     {"min_clearance_m", number(s.min_clearance_m)},
                     {"events", std::move(events)}};

  j["visodom"] = Json{{"updates", run.visodom.updates},
                      {"failures", run.visodom.failures},
                      {"max_slip", number(run.visodom.max_slip)}};

  Json modes = Json::array();
  for (const kernel::DrivingMode m : run.nav.modes) modes.push_back(std::string(name(m)));
  j["nav"] = Json{{"modes", std::move(modes)},
                  {"stereo_pairs_processed", run.nav.pairs_processed},
                  {"mean_xyz_points_per_pair", number(run.nav.mean_points_per_pair)},
                  {"assessments", run.nav.assessments},
                  {"skipped_assessments", run.nav.skipped_assessments},
                  {"terrain_steps", run.nav.terrain_steps},
                  {"no_path_steps", run.nav.no_path_steps},
                  {"limit_cycle_turns", run.nav.limit_cycle_turns},
                  {"guarded_checks", run.nav.guarded_checks},
                  {"stereo_failures", run.nav.stereo_failures}};

  if (with_timing) {
    const TimingRecord& t = run.timing;
    j["timing"] = Json{{"sim_time_s", number(t.sim_time_s)},
                       {"wall_time_s", number(t.wall_time_s)},
                       {"real_time_factor", number(t.real_time_factor)},
                       {"physics_wall_s", number(t.physics_wall_s)},
                       {"ground_truth_wall_s", number(t.ground_truth_wall_s)},
                       {"flight_software_wall_s", number(t.flight_software_wall_s)},
                       {"render_wall_s", number(t.render_wall_s)},
                       {"stereo_wall_s", number(t.stereo_wall_s)},
                       {"gestalt_wall_s", number(t.gestalt_wall_s)},
                       {"path_selection_wall_s", number(t.path_selection_wall_s)},
                       {"physics_steps", t.physics_steps}};
  }

  Json by_diameter = Json::object();
  for (std::size_t i = 0; i < kReportMinDiameterKeys.size(); ++i) {
    by_diameter[std::string(kReportMinDiameterKeys[i])] = run.terrain.rocks_by_min_diameter[i];
  }
  j["terrain"] = Json{{"area_m2", number(run.terrain.area_m2)},
                      {"rocks_total", run.terrain.rocks_total},
                      {"rocks_by_min_diameter_m", std::move(by_diameter)}};

  Json steps = Json::array();
  for (const StepRecord& st : run.steps) {
    steps.push_back(Json{{"index", st.index},
                         {"t_s", number(st.t_s)},
                         {"command_index", st.command_index},
                         {"kind", std::string(name(st.kind))},
                         {"curvature_per_m", number(st.curvature_per_m)},
                         {"length_m", number(st.length_m)},
                         {"turn_deg", number(st.turn_deg)},
                         {"admitted", st.admitted},
                         {"veto", st.admitted ? Json(nullptr) : optional_name(st.veto)},
                         {"end_s", number(st.end_s)},
                         {"true_distance_m", number(st.true_distance_m)},
                         {"odometry_distance_m", number(st.odometry_distance_m)},
                         {"max_tilt_deg", number(st.max_tilt_deg)},
                         {"autonav", st.autonav}});
  }
  j["steps"] = std::move(steps);

  Json keepouts = Json::array();
  for (const kernel::Keepout& k : run.keepouts) {
    keepouts.push_back(
        Json{{"x", number(k.x_m)}, {"y", number(k.y_m)}, {"radius_m", number(k.radius_m)}});
  }
  j["keepouts"] = std::move(keepouts);
  j["messages"] = run.messages;
  return j;
}

// ---- the layout printer ----------------------------------------------------------------------

// The fixed-shape objects written on one line (besides every container inside an array).
constexpr std::array<std::string_view, 3> kOneLineObjects = {"final_pose_true", "final_pose_estimated",
                                                             "rocks_by_min_diameter_m"};

void print_scalar(const Json& v, std::string& out) {
  switch (v.type()) {
    case Json::value_t::number_float: out += json_number(v.get<double>()); return;
    case Json::value_t::string: out += v.dump(-1, ' ', false, Json::error_handler_t::replace); return;
    case Json::value_t::null:
    case Json::value_t::boolean:
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::object:
    case Json::value_t::array:
    case Json::value_t::binary:
    case Json::value_t::discarded: out += v.dump(); return;
  }
}

void newline(std::size_t depth, std::string& out) {
  out += '\n';
  out.append(2 * depth, ' ');
}

// One open object or array: its members in order (the key is empty in an array).
struct Open {
  std::vector<std::pair<std::string, const Json*>> members;
  std::size_t next = 0;
  std::size_t depth = 0;
  bool one_line = false;
  bool object = false;
};

Open open_container(const Json& v, std::size_t depth, bool one_line, std::string& out) {
  Open o;
  o.depth = depth;
  o.one_line = one_line;
  o.object = v.is_object();
  for (auto it = v.begin(); it != v.end(); ++it) o.members.emplace_back(o.object ? it.key() : std::string(), &*it);
  out += o.object ? '{' : '[';
  return o;
}

// What precedes the container's next member: the separator, the line break or space, the key.
void open_member(const Open& o, const std::string& key, std::string& out) {
  if (o.next != 0) out += ',';
  if (o.one_line) {
    if (o.next != 0) out += ' ';
  } else {
    newline(o.depth + 1, out);
  }
  if (o.object) {
    out += json_escape(key);
    out += ": ";
  }
}

// Objects: one member a line; arrays: one element a line, each element (and everything in a
// one-line container) on one line with ", " between members. Iterative: an explicit stack of the
// open containers.
void print(const Json& root, std::string& out) {
  if (!root.is_object() && !root.is_array()) {
    print_scalar(root, out);
    return;
  }
  std::vector<Open> stack;
  stack.push_back(open_container(root, 0, false, out));
  while (!stack.empty()) {
    Open& top = stack.back();
    if (top.next == top.members.size()) {
      if (!top.one_line && !top.members.empty()) newline(top.depth, out);
      out += top.object ? '}' : ']';
      stack.pop_back();
      continue;
    }
    const auto& [key, value] = top.members[top.next];
    open_member(top, key, out);
    ++top.next;
    if (!value->is_object() && !value->is_array()) {
      print_scalar(*value, out);
      continue;
    }
    const bool one_line = top.one_line || !top.object ||
                          std::find(kOneLineObjects.begin(), kOneLineObjects.end(), key) != kOneLineObjects.end();
    const std::size_t depth = top.depth + 1;
    stack.push_back(open_container(*value, depth, one_line, out));  // `top` is not used after this
  }
}

std::string report_text(const RunRecord& run, bool with_timing) {
  std::string out;
  print(document(run, with_timing), out);
  out += '\n';
  return out;
}

}  // namespace

std::string report_json(const RunRecord& run) { return report_text(run, true); }

std::string report_json_without_timing(const RunRecord& run) { return report_text(run, false); }

std::string json_number(double value) {
  if (!std::isfinite(value)) return "null";
  if (value == 0.0) return "0.0";  // also -0
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  std::string out(buf.data(), res.ptr);
  // A double always reads as one: "1.0", not "1" (exponent forms like "1e+20" already do).
  if (out.find_first_of(".e") == std::string::npos) out += ".0";
  return out;
}

std::string json_escape(std::string_view text) {
  return Json(std::string(text)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

}  // namespace mer::sim
