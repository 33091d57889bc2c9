// outputs.cpp — report.json, telemetry.csv, map.png, report.html and the stdout summary
// (outputs.hpp has the contract and the number rules).
#include "mer/sim/outputs.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <system_error>
#include <utility>

namespace mer::sim {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

double deg(double rad) { return rad * kRadToDeg; }

// ---- text -----------------------------------------------------------------------------------

// Appends the code point cp as UTF-8.
void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80U) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800U) {
    out += static_cast<char>(0xC0U | (cp >> 6U));
    out += static_cast<char>(0x80U | (cp & 0x3FU));
  } else if (cp < 0x10000U) {
    out += static_cast<char>(0xE0U | (cp >> 12U));
    out += static_cast<char>(0x80U | ((cp >> 6U) & 0x3FU));
    out += static_cast<char>(0x80U | (cp & 0x3FU));
  } else {
    out += static_cast<char>(0xF0U | (cp >> 18U));
    out += static_cast<char>(0x80U | ((cp >> 12U) & 0x3FU));
    out += static_cast<char>(0x80U | ((cp >> 6U) & 0x3FU));
    out += static_cast<char>(0x80U | (cp & 0x3FU));
  }
}

// Decodes UTF-8, calling emit(code_point) for each; an invalid or overlong sequence, a surrogate
// or a code point above U+10FFFF becomes U+FFFD (one per offending lead byte).
template <typename Emit>
void for_each_code_point(std::string_view text, Emit&& emit) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto b0 = static_cast<std::uint8_t>(text[i]);
    std::size_t len = 0;
    std::uint32_t cp = 0;
    std::uint32_t min_cp = 0;
    if (b0 < 0x80U) {
      len = 1;
      cp = b0;
    } else if ((b0 & 0xE0U) == 0xC0U) {
      len = 2;
      cp = b0 & 0x1FU;
      min_cp = 0x80U;
    } else if ((b0 & 0xF0U) == 0xE0U) {
      len = 3;
      cp = b0 & 0x0FU;
      min_cp = 0x800U;
    } else if ((b0 & 0xF8U) == 0xF0U) {
      len = 4;
      cp = b0 & 0x07U;
      min_cp = 0x10000U;
    }
    bool ok = len != 0 && i + len <= text.size();
    for (std::size_t k = 1; ok && k < len; ++k) {
      const auto b = static_cast<std::uint8_t>(text[i + k]);
      if ((b & 0xC0U) != 0x80U) {
        ok = false;
      } else {
        cp = (cp << 6U) | (b & 0x3FU);
      }
    }
    if (ok && (cp < min_cp || cp > 0x10FFFFU || (cp >= 0xD800U && cp <= 0xDFFFU))) ok = false;
    if (ok) {
      emit(cp);
      i += len;
    } else {
      emit(0xFFFDU);
      i += 1;
    }
  }
}

// For the terminal: valid UTF-8, control characters shown as '?'.
std::string terminal_safe(std::string_view text) {
  std::string out;
  for_each_code_point(text, [&](std::uint32_t cp) {
    append_utf8(out, (cp < 0x20U || cp == 0x7FU || (cp >= 0x80U && cp < 0xA0U)) ? '?' : cp);
  });
  return out;
}

// Fixed-point text, locale-free; "-0.00" becomes "0.00"; NaN/inf give `non_finite`.
std::string fixed(double value, int decimals, std::string_view non_finite = "") {
  if (!std::isfinite(value)) return std::string(non_finite);
  std::array<char, 400> buf{};
  const auto res =
      std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::fixed, decimals);
  std::string out(buf.data(), res.ptr);
  if (!out.empty() && out.front() == '-' && out.find_first_not_of("0.", 1) == std::string::npos) {
    out.erase(0, 1);
  }
  return out;
}

// ---- JSON writer ----------------------------------------------------------------------------

// A streaming writer: objects and arrays indent by two spaces, except "inline" ones (and
// everything inside them), which stay on one line.
class JsonWriter {
 public:
  void begin_object(bool on_one_line = false) { open('{', on_one_line); }
  void end_object() { close('}'); }
  void begin_array(bool on_one_line = false) { open('[', on_one_line); }
  void end_array() { close(']'); }

  void key(std::string_view name) {
    separate();
    out_ += json_escape(name);
    out_ += ": ";
    after_key_ = true;
  }
  void string(std::string_view text) { raw(json_escape(text)); }
  void optional_string(const std::optional<std::string>& text) {
    if (text) {
      string(*text);
    } else {
      raw("null");
    }
  }
  void number(double value) { raw(json_number(value)); }
  void integer(std::uint64_t value) { raw(std::to_string(value)); }
  void integer(std::int64_t value) { raw(std::to_string(value)); }
  void boolean(bool value) { raw(value ? "true" : "false"); }

  // key + value shorthands
  void field(std::string_view name, std::string_view text) {
    key(name);
    string(text);
  }
  void field(std::string_view name, double value) {
    key(name);
    number(value);
  }
  void field_int(std::string_view name, std::int64_t value) {
    key(name);
    integer(value);
  }
  void field_uint(std::string_view name, std::uint64_t value) {
    key(name);
    integer(value);
  }
  void field_bool(std::string_view name, bool value) {
    key(name);
    boolean(value);
  }

  [[nodiscard]] std::string take() {
    out_ += '\n';
    return std::move(out_);
  }

 private:
  struct Frame {
    bool first = true;
    bool one_line = false;
  };

  void raw(std::string_view text) {
    separate();
    out_ += text;
  }
  void open(char bracket, bool on_one_line) {
    separate();
    out_ += bracket;
    const bool parent_one_line = !frames_.empty() && frames_.back().one_line;
    frames_.push_back(Frame{true, on_one_line || parent_one_line});
  }
  void close(char bracket) {
    const Frame frame = frames_.back();
    frames_.pop_back();
    if (!frame.one_line && !frame.first) newline();
    out_ += bracket;
  }
  // Comma and line break (or space) before a key or a value, unless it follows its key.
  void separate() {
    if (after_key_) {
      after_key_ = false;
      return;
    }
    if (frames_.empty()) return;
    Frame& frame = frames_.back();
    if (!frame.first) out_ += ',';
    if (frame.one_line) {
      if (!frame.first) out_ += ' ';
    } else {
      newline();
    }
    frame.first = false;
  }
  void newline() {
    out_ += '\n';
    out_.append(2 * frames_.size(), ' ');
  }

  std::string out_;
  std::vector<Frame> frames_;
  bool after_key_ = false;
};

void write_pose(JsonWriter& w, std::string_view name, const Pose6& pose) {
  w.key(name);
  w.begin_object(true);
  w.field("x", pose.x_m);
  w.field("y", pose.y_m);
  w.field("z", pose.z_m);
  w.field("heading_deg", deg(pose.heading_rad));
  w.field("roll_deg", deg(pose.roll_rad));
  w.field("pitch_deg", deg(pose.pitch_rad));
  w.end_object();
}

std::string report_json_impl(const RunRecord& run, bool with_timing) {
  JsonWriter w;
  w.begin_object();
  w.field("scenario", run.scenario);
  w.field("scenario_file", run.scenario_file);
  w.field_uint("seed", run.seed);
  w.field("profile", run.profile);
  w.field("version", run.version);

  w.key("commands");
  w.begin_array();
  for (const CommandRecord& c : run.commands) {
    w.begin_object(true);
    w.field_int("index", c.index);
    w.field("cmd", c.cmd);
    w.field("outcome", c.outcome);
    w.key("fault");
    w.optional_string(c.fault);
    w.key("veto");
    w.optional_string(c.veto);
    w.field("start_s", c.start_s);
    w.field("end_s", c.end_s);
    w.field_bool("realtime", c.realtime);
    w.end_object();
  }
  w.end_array();

  const DriveRecord& d = run.drive;
  w.key("drive");
  w.begin_object();
  w.field("odometry_distance_m", d.odometry_distance_m);
  w.field("true_distance_m", d.true_distance_m);
  w.field_uint("steps", d.steps);
  w.field_uint("autonav_steps", d.autonav_steps);
  write_pose(w, "final_pose_true", d.final_pose_true);
  write_pose(w, "final_pose_estimated", d.final_pose_estimated);
  w.field("position_error_m", d.position_error_m);
  w.end_object();

  w.key("kernel");
  w.begin_object();
  w.field_uint("admitted", run.kernel.admitted);
  w.key("vetoed");
  w.begin_object();
  for (const auto& [reason, count] : run.kernel.vetoed) w.field_uint(reason, count);
  w.end_object();
  w.key("faults");
  w.begin_array();
  for (const FaultRecord& f : run.kernel.faults) {
    w.begin_object(true);
    w.field("t_s", f.t_s);
    w.field("type", f.type);
    w.field("class", f.cls);
    w.end_object();
  }
  w.end_array();
  w.end_object();

  const SafetyRecord& s = run.safety;
  w.key("safety");
  w.begin_object();
  w.field_uint("hazard_contacts", s.hazard_contacts);
  w.field_uint("keepout_entries", s.keepout_entries);
  w.field("max_tilt_deg", s.max_tilt_deg);
  w.field("min_clearance_m", s.min_clearance_m);
  w.key("events");
  w.begin_array();
  for (const HazardEvent& e : s.events) {
    w.begin_object(true);
    w.field("t_s", e.t_s);
    w.field("part", e.part);
    w.field("what", e.what);
    w.field("x", e.x_m);
    w.field("y", e.y_m);
    w.end_object();
  }
  w.end_array();
  w.end_object();

  w.key("visodom");
  w.begin_object();
  w.field_uint("updates", run.visodom.updates);
  w.field_uint("failures", run.visodom.failures);
  w.field("max_slip", run.visodom.max_slip);
  w.end_object();

  if (with_timing) {
    const TimingRecord& t = run.timing;
    w.key("timing");
    w.begin_object();
    w.field("sim_time_s", t.sim_time_s);
    w.field("wall_time_s", t.wall_time_s);
    w.field("real_time_factor", t.real_time_factor);
    w.field("physics_wall_s", t.physics_wall_s);
    w.field("ground_truth_wall_s", t.ground_truth_wall_s);
    w.field("flight_software_wall_s", t.flight_software_wall_s);
    w.field_uint("physics_steps", t.physics_steps);
    w.end_object();
  }

  w.key("terrain");
  w.begin_object();
  w.field("area_m2", run.terrain.area_m2);
  w.field_uint("rocks_total", run.terrain.rocks_total);
  w.key("rocks_by_min_diameter_m");
  w.begin_object(true);
  for (std::size_t i = 0; i < kReportMinDiameterKeys.size(); ++i) {
    w.field_uint(kReportMinDiameterKeys[i], run.terrain.rocks_by_min_diameter[i]);
  }
  w.end_object();
  w.end_object();

  w.key("steps");
  w.begin_array();
  for (const StepRecord& st : run.steps) {
    w.begin_object(true);
    w.field_int("index", st.index);
    w.field("t_s", st.t_s);
    w.field_int("command_index", st.command_index);
    w.field("kind", st.kind);
    w.field("curvature_per_m", st.curvature_per_m);
    w.field("length_m", st.length_m);
    w.field("turn_deg", st.turn_deg);
    w.field_bool("admitted", st.admitted);
    w.key("veto");
    if (st.admitted || st.veto.empty()) {
      w.optional_string(std::nullopt);
    } else {
      w.string(st.veto);
    }
    w.field("end_s", st.end_s);
    w.field("true_distance_m", st.true_distance_m);
    w.field("odometry_distance_m", st.odometry_distance_m);
    w.field("max_tilt_deg", st.max_tilt_deg);
    w.field_bool("autonav", st.autonav);
    w.end_object();
  }
  w.end_array();

  w.key("keepouts");
  w.begin_array();
  for (const kernel::Keepout& k : run.keepouts) {
    w.begin_object(true);
    w.field("x", k.x_m);
    w.field("y", k.y_m);
    w.field("radius_m", k.radius_m);
    w.end_object();
  }
  w.end_array();

  w.key("messages");
  w.begin_array();
  for (const std::string& m : run.messages) w.string(m);
  w.end_array();

  w.end_object();
  return w.take();
}

// ---- CSV ------------------------------------------------------------------------------------

constexpr std::array<const char*, kernel::kMotorCount> kMotorNames = {
    "wheel_lf", "wheel_lm", "wheel_lr", "wheel_rf", "wheel_rm",
    "wheel_rr", "steer_lf", "steer_lr", "steer_rf", "steer_rr"};

std::string csv_text(std::string_view text) {
  std::string clean;
  for_each_code_point(text, [&](std::uint32_t cp) { append_utf8(clean, cp); });
  if (clean.find_first_of(",\"\r\n") == std::string::npos) return clean;
  std::string out = "\"";
  for (const char c : clean) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace

// ---- public helpers -------------------------------------------------------------------------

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
  std::string out = "\"";
  for_each_code_point(text, [&](std::uint32_t cp) {
    switch (cp) {
      case '"': out += "\\\""; return;
      case '\\': out += "\\\\"; return;
      case '\n': out += "\\n"; return;
      case '\r': out += "\\r"; return;
      case '\t': out += "\\t"; return;
      case '\b': out += "\\b"; return;
      case '\f': out += "\\f"; return;
      default: break;
    }
    if (cp < 0x20U || cp == 0x7FU) {
      static constexpr std::string_view kHex = "0123456789abcdef";
      out += "\\u00";
      out += kHex[(cp >> 4U) & 0xFU];
      out += kHex[cp & 0xFU];
      return;
    }
    append_utf8(out, cp);
  });
  out += '"';
  return out;
}

std::string html_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for_each_code_point(text, [&](std::uint32_t cp) {
    switch (cp) {
      case '&': out += "&amp;"; return;
      case '<': out += "&lt;"; return;
      case '>': out += "&gt;"; return;
      case '"': out += "&quot;"; return;
      case '\'': out += "&#39;"; return;
      default: break;
    }
    // Control characters other than tab and newline are not allowed in HTML text.
    if ((cp < 0x20U && cp != '\t' && cp != '\n') || cp == 0x7FU) {
      append_utf8(out, 0xFFFDU);
      return;
    }
    append_utf8(out, cp);
  });
  return out;
}

std::string base64_encode(std::span<const std::uint8_t> bytes) {
  static constexpr std::string_view kAlphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= bytes.size(); i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16U) | (std::uint32_t{bytes[i + 1]} << 8U) |
                            std::uint32_t{bytes[i + 2]};
    out += kAlphabet[(v >> 18U) & 63U];
    out += kAlphabet[(v >> 12U) & 63U];
    out += kAlphabet[(v >> 6U) & 63U];
    out += kAlphabet[v & 63U];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 1) {
    const std::uint32_t v = std::uint32_t{bytes[i]} << 16U;
    out += kAlphabet[(v >> 18U) & 63U];
    out += kAlphabet[(v >> 12U) & 63U];
    out += "==";
  } else if (rest == 2) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16U) | (std::uint32_t{bytes[i + 1]} << 8U);
    out += kAlphabet[(v >> 18U) & 63U];
    out += kAlphabet[(v >> 12U) & 63U];
    out += kAlphabet[(v >> 6U) & 63U];
    out += '=';
  }
  return out;
}

// ---- report.json / telemetry.csv ------------------------------------------------------------

std::string report_json(const RunRecord& run) { return report_json_impl(run, true); }
std::string report_json_without_timing(const RunRecord& run) {
  return report_json_impl(run, false);
}

std::vector<std::string> telemetry_columns() {
  std::vector<std::string> cols = {
      "t_s",           "true_x_m",       "true_y_m",       "true_z_m",       "true_heading_deg",
      "true_roll_deg", "true_pitch_deg", "est_x_m",        "est_y_m",        "est_heading_deg",
      "tilt_deg",      "rocker_deg",     "bogie_left_deg", "bogie_right_deg"};
  for (const char* motor : kMotorNames) cols.push_back(std::string("current_") + motor + "_a");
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
    put(deg(r.true_pose.heading_rad), 3);
    put(deg(r.true_pose.roll_rad), 3);
    put(deg(r.true_pose.pitch_rad), 3);
    put(r.est_pose.x_m, 4);
    put(r.est_pose.y_m, 4);
    put(deg(r.est_pose.heading_rad), 3);
    put(r.tilt_deg, 3);
    put(r.rocker_deg, 3);
    put(r.bogie_left_deg, 3);
    put(r.bogie_right_deg, 3);
    for (const double current : r.current_a) put(current, 3);
    out += csv_text(r.kernel_mode);
    out += ',';
    out += csv_text(r.primitive);
    out += '\n';
  }
  return out;
}

// ---- map.png --------------------------------------------------------------------------------

namespace {

constexpr int kMapMinLongSide_px = 400;
constexpr int kMapMaxSide_px = 2000;
constexpr double kMapDefaultPpm = 8.0;
constexpr double kMapMaxPpm = 64.0;
constexpr int kLegendRow_px = 18;
constexpr int kLegendPad_px = 6;
constexpr double kFontScale = 0.4;
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Scalar to_scalar(const Bgr& c) {
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kRockFill(45, 55, 70);
const cv::Scalar kRockOutline(20, 25, 30);
const cv::Scalar kHazardCross(0, 0, 255);
const cv::Scalar kLegendBackground(38, 38, 38);

constexpr Bgr kGoodRed = {0, 0, 220};
constexpr Bgr kGoodYellow = {0, 215, 235};
constexpr Bgr kGoodGreen = {0, 185, 30};
constexpr Bgr kUnknownGrey = {128, 128, 128};

Bgr lerp(const Bgr& a, const Bgr& b, int t, int t_max) {
  Bgr out{};
  for (std::size_t i = 0; i < 3; ++i) {
    const int v = (int{a[i]} * (t_max - t) + int{b[i]} * t + t_max / 2) / t_max;
    out[i] = static_cast<std::uint8_t>(v);
  }
  return out;
}

// 0 obstacle (red) -> 128 rough (yellow) -> 255 safe (green); integer arithmetic only.
Bgr goodness_colour(std::uint8_t goodness) {
  const int g = goodness;
  if (g < 128) return lerp(kGoodRed, kGoodYellow, g, 128);
  return lerp(kGoodYellow, kGoodGreen, g - 128, 127);
}

// A "nice" scale-bar length (1, 2 or 5 x 10^k m) no longer than max_m.
double nice_length(double max_m) {
  double best = 0.01;
  for (int k = -2; k <= 5; ++k) {
    for (const double mantissa : {1.0, 2.0, 5.0}) {
      const double len = mantissa * std::pow(10.0, k);
      if (len <= max_m) best = len;
    }
  }
  return best;
}

std::string length_label(double len_m) {
  if (len_m >= 1.0) return fixed(len_m, 0) + " m";
  return fixed(len_m * 100.0, 0) + " cm";
}

enum class Swatch : std::uint8_t {
  scale_bar,
  solid_line,
  dashed_line,
  start,
  end,
  rock,
  hazard_rock,
  keepout,
  cross,
  fill
};

struct LegendItem {
  Swatch swatch;
  cv::Scalar colour;
  std::string label;
};

std::vector<LegendItem> legend_items(double ppm) {
  const double bar_m = nice_length(100.0 / ppm);
  return {
      {Swatch::scale_bar, kWhite, length_label(bar_m)},
      {Swatch::solid_line, to_scalar(kMapTruePathBgr), "true path"},
      {Swatch::dashed_line, to_scalar(kMapEstimatedPathBgr), "estimated path"},
      {Swatch::start, kWhite, "start"},
      {Swatch::end, kWhite, "end"},
      {Swatch::rock, kRockFill, "rock"},
      {Swatch::hazard_rock, to_scalar(kMapHazardRockBgr), "rock > 0.25 m high"},
      {Swatch::keepout, to_scalar(kMapKeepoutBgr), "keep-out"},
      {Swatch::cross, kHazardCross, "hazard contact"},
      {Swatch::fill, to_scalar(kGoodGreen), "safe"},
      {Swatch::fill, to_scalar(kGoodYellow), "rough"},
      {Swatch::fill, to_scalar(kGoodRed), "obstacle"},
      {Swatch::fill, to_scalar(kUnknownGrey), "unknown"},
  };
}

int swatch_width_px(const LegendItem& item, double ppm) {
  if (item.swatch == Swatch::scale_bar) {
    return static_cast<int>(std::lround(nice_length(100.0 / ppm) * ppm));
  }
  return 22;
}

struct PlacedItem {
  std::size_t item = 0;
  int x = 0;
  int row = 0;
};

// Flow layout: items left to right, wrapping to a new row when the width runs out.
std::vector<PlacedItem> layout_legend(const std::vector<LegendItem>& items, double ppm, int width) {
  std::vector<PlacedItem> placed;
  int x = kLegendPad_px;
  int row = 0;
  for (std::size_t i = 0; i < items.size(); ++i) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(items[i].label, kFont, kFontScale, 1, &baseline);
    const int w = swatch_width_px(items[i], ppm) + 4 + text.width;
    if (x != kLegendPad_px && x + w > width - kLegendPad_px) {
      x = kLegendPad_px;
      ++row;
    }
    placed.push_back({i, x, row});
    x += w + 12;
  }
  return placed;
}

// The pixel whose area contains (x, y): the same rule as MapGeometry::to_pixel.
cv::Point pixel(const MapGeometry& g, double x_m, double y_m) {
  const auto p = g.to_pixel(x_m, y_m);
  return {p[0], p[1]};
}

void draw_dashed_polyline(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& colour,
                          int thickness, double on_px, double off_px) {
  double phase = 0.0;  // distance into the current on+off period
  const double period = on_px + off_px;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double ax = pts[i - 1].x;
    const double ay = pts[i - 1].y;
    const double dx = pts[i].x - ax;
    const double dy = pts[i].y - ay;
    const double len = std::hypot(dx, dy);
    double s = 0.0;
    while (s < len) {
      const bool on = phase < on_px;
      const double left_in_state = on ? on_px - phase : period - phase;
      const double step = std::min(left_in_state, len - s);
      if (on) {
        const cv::Point p0(static_cast<int>(std::lround(ax + dx * s / len)),
                           static_cast<int>(std::lround(ay + dy * s / len)));
        const cv::Point p1(static_cast<int>(std::lround(ax + dx * (s + step) / len)),
                           static_cast<int>(std::lround(ay + dy * (s + step) / len)));
        cv::line(img, p0, p1, colour, thickness, cv::LINE_8);
      }
      s += step;
      phase += step;
      if (phase >= period) phase -= period;
    }
  }
}

void draw_swatch(cv::Mat& img, const LegendItem& item, int x, int y_mid, double ppm) {
  const int w = swatch_width_px(item, ppm);
  switch (item.swatch) {
    case Swatch::scale_bar:
      cv::rectangle(img, cv::Point(x, y_mid - 2), cv::Point(x + w - 1, y_mid + 2), kWhite,
                    cv::FILLED, cv::LINE_8);
      cv::line(img, cv::Point(x, y_mid - 5), cv::Point(x, y_mid + 5), kWhite, 1, cv::LINE_8);
      cv::line(img, cv::Point(x + w - 1, y_mid - 5), cv::Point(x + w - 1, y_mid + 5), kWhite, 1,
               cv::LINE_8);
      return;
    case Swatch::solid_line:
      cv::line(img, cv::Point(x, y_mid), cv::Point(x + w - 1, y_mid), item.colour, 2, cv::LINE_8);
      return;
    case Swatch::dashed_line:
      draw_dashed_polyline(img, {cv::Point(x, y_mid), cv::Point(x + w - 1, y_mid)}, item.colour, 2,
                           5.0, 3.0);
      return;
    case Swatch::start:
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, item.colour, cv::FILLED, cv::LINE_8);
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, kBlack, 1, cv::LINE_8);
      return;
    case Swatch::end:
      cv::rectangle(img, cv::Point(x + w / 2 - 4, y_mid - 4), cv::Point(x + w / 2 + 4, y_mid + 4),
                    item.colour, cv::FILLED, cv::LINE_8);
      cv::rectangle(img, cv::Point(x + w / 2 - 4, y_mid - 4), cv::Point(x + w / 2 + 4, y_mid + 4),
                    kBlack, 1, cv::LINE_8);
      return;
    case Swatch::rock:  // a light rim so the dark rock shows on the dark strip
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, kRockFill, cv::FILLED, cv::LINE_8);
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, cv::Scalar(150, 150, 150), 1, cv::LINE_8);
      return;
    case Swatch::hazard_rock:
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, kRockFill, cv::FILLED, cv::LINE_8);
      cv::circle(img, cv::Point(x + w / 2, y_mid), 5, item.colour, 2, cv::LINE_8);
      return;
    case Swatch::keepout:
      cv::circle(img, cv::Point(x + w / 2, y_mid), 6, item.colour, 2, cv::LINE_8);
      return;
    case Swatch::cross:
      cv::drawMarker(img, cv::Point(x + w / 2, y_mid), kWhite, cv::MARKER_CROSS, 11, 4, cv::LINE_8);
      cv::drawMarker(img, cv::Point(x + w / 2, y_mid), item.colour, cv::MARKER_CROSS, 11, 2,
                     cv::LINE_8);
      return;
    case Swatch::fill:
      cv::rectangle(img, cv::Point(x + 3, y_mid - 5), cv::Point(x + w - 4, y_mid + 5), item.colour,
                    cv::FILLED, cv::LINE_8);
      return;
  }
}

tl::expected<cv::Mat, std::string> render_map(const RunRecord& run, const Terrain& terrain) {
  const MapGeometry g = map_geometry(terrain);
  if (run.map) {
    const MapLayer& m = *run.map;
    const auto cells = static_cast<std::size_t>(std::max(m.cols, 0)) *
                       static_cast<std::size_t>(std::max(m.rows, 0));
    if (m.cols < 0 || m.rows < 0 || m.goodness.size() != cells || m.known.size() != cells ||
        !(m.cell_m > 0.0)) {
      return tl::make_unexpected("map layer is inconsistent: " + std::to_string(m.cols) + " x " +
                                 std::to_string(m.rows) + " cells of " + fixed(m.cell_m, 3, "nan") +
                                 " m but " + std::to_string(m.goodness.size()) + " goodness and " +
                                 std::to_string(m.known.size()) + " known values");
    }
  }
  const int width = g.image_width_px();
  cv::Mat img(g.image_height_px(), width, CV_8UC3, kLegendBackground);

  // Terrain: height tint (dark to light tan) times a hillshade lit from the upper left.
  const std::vector<double>& heights = terrain.heights();
  double h_min = 0.0;
  double h_max = 0.0;
  if (!heights.empty()) {
    const auto [lo, hi] = std::minmax_element(heights.begin(), heights.end());
    h_min = *lo;
    h_max = *hi;
  }
  const double h_range = h_max - h_min > 1e-9 ? h_max - h_min : 1.0;
  constexpr double kLightAzimuth_rad = 135.0 * std::numbers::pi / 180.0;  // from the upper left
  constexpr double kLightAltitude_rad = 45.0 * std::numbers::pi / 180.0;
  const double lx = std::cos(kLightAltitude_rad) * std::cos(kLightAzimuth_rad);
  const double ly = std::cos(kLightAltitude_rad) * std::sin(kLightAzimuth_rad);
  const double lz = std::sin(kLightAltitude_rad);
  constexpr std::array<double, 3> kLow = {45.0, 70.0, 115.0};  // BGR
  constexpr std::array<double, 3> kHigh = {125.0, 170.0, 215.0};
  for (int r = 0; r < g.map_height_px; ++r) {
    auto* row = img.ptr<cv::Vec3b>(r);
    const double y = g.top_y_m - (r + 0.5) / g.pixels_per_m;
    for (int c = 0; c < g.map_width_px; ++c) {
      const double x = g.origin_x_m + (c + 0.5) / g.pixels_per_m;
      const double h = (terrain.height_at(x, y) - h_min) / h_range;
      const auto grad = terrain.gradient_at(x, y);
      const double n_norm = std::sqrt(grad[0] * grad[0] + grad[1] * grad[1] + 1.0);
      const double n_dot_l = (-grad[0] * lx - grad[1] * ly + lz) / n_norm;
      const double shade = std::clamp(0.35 + 0.65 * std::max(n_dot_l, 0.0) / lz, 0.25, 1.25);
      for (int ch = 0; ch < 3; ++ch) {
        const auto k = static_cast<std::size_t>(ch);
        const double v = (kLow[k] + (kHigh[k] - kLow[k]) * h) * shade;
        row[c][ch] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  }

  // The goodness layer, 50 % over the terrain, wherever the map has cells.
  if (run.map && run.map->cols > 0 && run.map->rows > 0) {
    const MapLayer& m = *run.map;
    for (int r = 0; r < g.map_height_px; ++r) {
      auto* row = img.ptr<cv::Vec3b>(r);
      const double y = g.top_y_m - (r + 0.5) / g.pixels_per_m;
      const double cy = std::floor((y - m.origin_y_m) / m.cell_m);
      if (cy < 0.0 || cy >= m.rows) continue;
      for (int c = 0; c < g.map_width_px; ++c) {
        const double x = g.origin_x_m + (c + 0.5) / g.pixels_per_m;
        const double cx = std::floor((x - m.origin_x_m) / m.cell_m);
        if (cx < 0.0 || cx >= m.cols) continue;
        const std::size_t idx = static_cast<std::size_t>(cy) * static_cast<std::size_t>(m.cols) +
                                static_cast<std::size_t>(cx);
        const Bgr layer = m.known[idx] != 0 ? goodness_colour(m.goodness[idx]) : kUnknownGrey;
        for (int ch = 0; ch < 3; ++ch) {
          const int blended = (int{row[c][ch]} + int{layer[static_cast<std::size_t>(ch)]} + 1) / 2;
          row[c][ch] = static_cast<std::uint8_t>(blended);
        }
      }
    }
  }

  // Everything else is clipped to the map area (the legend strip stays clean).
  cv::Mat map_area = img(cv::Rect(0, 0, g.map_width_px, g.map_height_px));

  for (const Rock& rock : terrain.rocks()) {
    const cv::Point p = pixel(g, rock.x_m, rock.y_m);
    const double radius_px = 0.5 * rock.diameter_m * g.pixels_per_m;
    const bool hazardous = rock.height_m > kHazardRockHeight_m;
    if (radius_px < 0.75 && !hazardous) {
      if (p.x >= 0 && p.y >= 0 && p.x < map_area.cols && p.y < map_area.rows) {
        map_area.at<cv::Vec3b>(p) = cv::Vec3b(45, 55, 70);
      }
      continue;
    }
    const int rad = std::max(1, static_cast<int>(std::lround(radius_px)));
    cv::circle(map_area, p, rad, kRockFill, cv::FILLED, cv::LINE_8);
    if (hazardous) {
      cv::circle(map_area, p, std::max(rad, 2), to_scalar(kMapHazardRockBgr), 2, cv::LINE_8);
    } else if (rad >= 3) {
      cv::circle(map_area, p, rad, kRockOutline, 1, cv::LINE_8);
    }
  }

  for (const kernel::Keepout& k : run.keepouts) {
    const int rad = std::max(2, static_cast<int>(std::lround(k.radius_m * g.pixels_per_m)));
    cv::circle(map_area, pixel(g, k.x_m, k.y_m), rad, to_scalar(kMapKeepoutBgr), 2, cv::LINE_8);
  }

  std::vector<cv::Point> true_path;
  std::vector<cv::Point> est_path;
  for (const TelemetryRow& t : run.telemetry) {
    if (std::isfinite(t.est_pose.x_m) && std::isfinite(t.est_pose.y_m)) {
      const cv::Point p = pixel(g, t.est_pose.x_m, t.est_pose.y_m);
      if (est_path.empty() || est_path.back() != p) est_path.push_back(p);
    }
    if (std::isfinite(t.true_pose.x_m) && std::isfinite(t.true_pose.y_m)) {
      const cv::Point p = pixel(g, t.true_pose.x_m, t.true_pose.y_m);
      if (true_path.empty() || true_path.back() != p) true_path.push_back(p);
    }
  }
  // Dashes 9 px on, 7 px off: the 2 px pen's round caps eat about 2 px of each gap.
  draw_dashed_polyline(map_area, est_path, to_scalar(kMapEstimatedPathBgr), 2, 9.0, 7.0);
  if (true_path.size() >= 2) {
    cv::polylines(map_area, true_path, false, to_scalar(kMapTruePathBgr), 2, cv::LINE_8);
  }
  if (!true_path.empty()) {
    const cv::Point s = true_path.front();
    cv::circle(map_area, s, 6, kWhite, cv::FILLED, cv::LINE_8);
    cv::circle(map_area, s, 6, kBlack, 1, cv::LINE_8);
    const cv::Point e = true_path.back();
    cv::rectangle(map_area, e - cv::Point(5, 5), e + cv::Point(5, 5), kWhite, cv::FILLED,
                  cv::LINE_8);
    cv::rectangle(map_area, e - cv::Point(5, 5), e + cv::Point(5, 5), kBlack, 1, cv::LINE_8);
  }
  for (const HazardEvent& h : run.safety.events) {
    const cv::Point p = pixel(g, h.x_m, h.y_m);
    cv::drawMarker(map_area, p, kWhite, cv::MARKER_CROSS, 13, 4, cv::LINE_8);
    cv::drawMarker(map_area, p, kHazardCross, cv::MARKER_CROSS, 13, 2, cv::LINE_8);
  }

  // Legend strip.
  const std::vector<LegendItem> items = legend_items(g.pixels_per_m);
  for (const PlacedItem& placed : layout_legend(items, g.pixels_per_m, width)) {
    const LegendItem& item = items[placed.item];
    const int y_mid =
        g.map_height_px + kLegendPad_px + placed.row * kLegendRow_px + kLegendRow_px / 2;
    draw_swatch(img, item, placed.x, y_mid, g.pixels_per_m);
    cv::putText(img, item.label,
                cv::Point(placed.x + swatch_width_px(item, g.pixels_per_m) + 4, y_mid + 4), kFont,
                kFontScale, kWhite, 1, cv::LINE_8);
  }
  return img;
}

}  // namespace

std::array<int, 2> MapGeometry::to_pixel(double x_m, double y_m) const {
  return {static_cast<int>(std::floor((x_m - origin_x_m) * pixels_per_m)),
          static_cast<int>(std::floor((top_y_m - y_m) * pixels_per_m))};
}

MapGeometry map_geometry(const Terrain& terrain) {
  const TerrainSpec& spec = terrain.spec();
  const double long_side_m = std::max(spec.size_x_m, spec.size_y_m);
  double ppm = kMapDefaultPpm;
  if (long_side_m * ppm < kMapMinLongSide_px) {
    ppm = std::min(kMapMaxPpm, kMapMinLongSide_px / long_side_m);
  }
  if (long_side_m * ppm > kMapMaxSide_px) ppm = kMapMaxSide_px / long_side_m;
  MapGeometry g;
  g.origin_x_m = spec.origin_x_m;
  g.top_y_m = spec.origin_y_m + spec.size_y_m;
  g.pixels_per_m = ppm;
  const auto side = [&](double size_m) {
    return static_cast<int>(std::clamp(std::lround(size_m * ppm), 1L, long{kMapMaxSide_px}));
  };
  g.map_width_px = side(spec.size_x_m);
  g.map_height_px = side(spec.size_y_m);
  const std::vector<PlacedItem> placed = layout_legend(legend_items(ppm), ppm, g.image_width_px());
  const int rows = placed.empty() ? 0 : placed.back().row + 1;
  g.legend_height_px = 2 * kLegendPad_px + rows * kLegendRow_px;
  return g;
}

tl::expected<std::vector<std::uint8_t>, std::string> map_png(const RunRecord& run,
                                                             const Terrain& terrain) {
  auto img = render_map(run, terrain);
  if (!img) return tl::make_unexpected(img.error());
  std::vector<std::uint8_t> bytes;
  try {
    if (!cv::imencode(".png", *img, bytes, {cv::IMWRITE_PNG_COMPRESSION, 6})) {
      return tl::make_unexpected(std::string("map.png: PNG encoding failed"));
    }
  } catch (const cv::Exception& e) {
    return tl::make_unexpected(std::string("map.png: PNG encoding failed: ") + e.what());
  }
  return bytes;
}

// ---- report.html ----------------------------------------------------------------------------

namespace {

constexpr int kPlotW = 760;
constexpr int kPlotAreaH = 208;  // the axes' box; the SVG adds the title, legend rows and labels
constexpr int kMarginL = 64;
constexpr int kMarginR = 16;
constexpr int kLegendTop = 34;  // baseline of the first legend row (the title is at 18)
constexpr int kLegendRowH = 15;
constexpr int kMarginB = 44;

struct Series {
  std::vector<std::array<double, 2>> points;  // (x, y); NaN breaks the line
  std::string colour;
  std::string label;
  bool dashed = false;
};

struct Range {
  double lo = 0.0;
  double hi = 1.0;
  double step = 0.0;  // tick spacing when the range was rounded out to ticks; 0: choose one
};

// A 1-2-5 step giving about `ticks` intervals over the range.
double tick_step(double span, int ticks) {
  const double raw = span / ticks;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

int decimals_for(double step) {
  if (step >= 1.0) return 0;
  return std::min(6, static_cast<int>(std::ceil(-std::log10(step) - 1e-9)));
}

Range data_range(const std::vector<Series>& series, std::size_t axis) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  for (const Series& s : series) {
    for (const auto& p : s.points) {
      if (std::isfinite(p[0]) && std::isfinite(p[1])) {
        lo = std::min(lo, p[axis]);
        hi = std::max(hi, p[axis]);
      }
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi - lo < 1e-9) {
    const double pad = std::max(1.0, std::abs(lo) * 0.1);
    return {lo - pad, hi + pad};
  }
  return {lo, hi};
}

Range nice_range(Range r) {
  const double step = tick_step(r.hi - r.lo, 5);
  return {std::floor(r.lo / step) * step, std::ceil(r.hi / step) * step, step};
}

std::string num(double v, int decimals = 1) { return fixed(v, decimals, "0"); }

// Keeps a polyline's shape with at most ~2 points per pixel column: for each column, the points of
// least and greatest y, in their original order. x must be non-decreasing.
std::vector<std::array<double, 2>> decimate(const std::vector<std::array<double, 2>>& pts, Range xr,
                                            int columns) {
  if (pts.size() <= 2 * static_cast<std::size_t>(columns)) return pts;
  std::vector<std::array<double, 2>> out;
  std::size_t i = 0;
  while (i < pts.size()) {
    if (!std::isfinite(pts[i][0]) || !std::isfinite(pts[i][1])) {
      out.push_back(pts[i]);
      ++i;
      continue;
    }
    const auto col = static_cast<long>(std::floor((pts[i][0] - xr.lo) / (xr.hi - xr.lo) * columns));
    std::size_t lo = i;
    std::size_t hi = i;
    std::size_t j = i;
    while (j < pts.size() && std::isfinite(pts[j][0]) && std::isfinite(pts[j][1]) &&
           std::floor((pts[j][0] - xr.lo) / (xr.hi - xr.lo) * columns) ==
               static_cast<double>(col)) {
      if (pts[j][1] < pts[lo][1]) lo = j;
      if (pts[j][1] > pts[hi][1]) hi = j;
      ++j;
    }
    out.push_back(pts[std::min(lo, hi)]);
    if (lo != hi) out.push_back(pts[std::max(lo, hi)]);
    i = j;
  }
  return out;
}

std::string svg_open(int w, int h, std::string_view title) {
  return "<svg width=\"" + std::to_string(w) + "\" height=\"" + std::to_string(h) +
         "\" viewBox=\"0 0 " + std::to_string(w) + " " + std::to_string(h) +
         "\" role=\"img\" aria-label=\"" + html_escape(title) + "\">\n<title>" +
         html_escape(title) + "</title>\n<rect width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
}

struct Axes {
  Range x;
  Range y;
  int left = kMarginL;
  int top = kLegendTop + 6;
  int width = kPlotW - kMarginL - kMarginR;
  int height = kPlotAreaH;
  [[nodiscard]] int svg_height() const { return top + height + kMarginB; }
  [[nodiscard]] double px(double v) const { return left + (v - x.lo) / (x.hi - x.lo) * width; }
  [[nodiscard]] double py(double v) const {
    return top + height - (v - y.lo) / (y.hi - y.lo) * height;
  }
};

std::string svg_axes(const Axes& a, std::string_view title, std::string_view xlabel,
                     std::string_view ylabel, bool x_ticks = true, double x_min_step = 0.0) {
  std::string s;
  s += "<text x=\"" + std::to_string(a.left) +
       "\" y=\"18\" font-size=\"14\" font-weight=\"bold\">" + html_escape(title) + "</text>\n";
  const double ys = a.y.step > 0.0 ? a.y.step : tick_step(a.y.hi - a.y.lo, 5);
  const int yd = decimals_for(ys);
  const double y0 = std::ceil(a.y.lo / ys - 1e-9) * ys;
  for (int k = 0; k <= 100 && y0 + k * ys <= a.y.hi + ys * 1e-6; ++k) {
    const double v = y0 + k * ys;
    const std::string y = num(a.py(v));
    s += "<line x1=\"" + std::to_string(a.left) + "\" x2=\"" + std::to_string(a.left + a.width) +
         "\" y1=\"" + y + "\" y2=\"" + y + "\" stroke=\"#e4e4e4\"/>";
    s += "<text x=\"" + std::to_string(a.left - 6) + "\" y=\"" + num(a.py(v) + 4) +
         "\" font-size=\"11\" text-anchor=\"end\">" + num(v, yd) + "</text>\n";
  }
  if (x_ticks) {
    const double xs = std::max(tick_step(a.x.hi - a.x.lo, 8), x_min_step);
    const int xd = decimals_for(xs);
    const double x0 = std::ceil(a.x.lo / xs - 1e-9) * xs;
    for (int k = 0; k <= 100 && x0 + k * xs <= a.x.hi + xs * 1e-6; ++k) {
      const double v = x0 + k * xs;
      s += "<text x=\"" + num(a.px(v)) + "\" y=\"" + std::to_string(a.top + a.height + 16) +
           "\" font-size=\"11\" text-anchor=\"middle\">" + num(v, xd) + "</text>";
    }
    s += "\n";
  }
  s += "<rect x=\"" + std::to_string(a.left) + "\" y=\"" + std::to_string(a.top) + "\" width=\"" +
       std::to_string(a.width) + "\" height=\"" + std::to_string(a.height) +
       "\" fill=\"none\" stroke=\"#444\"/>\n";
  s += "<text x=\"" + std::to_string(a.left + a.width / 2) + "\" y=\"" +
       std::to_string(a.top + a.height + 36) + "\" font-size=\"12\" text-anchor=\"middle\">" +
       html_escape(xlabel) + "</text>\n";
  s += "<text transform=\"translate(14 " + std::to_string(a.top + a.height / 2) +
       ") rotate(-90)\" font-size=\"12\" text-anchor=\"middle\">" + html_escape(ylabel) +
       "</text>\n";
  return s;
}

std::string svg_path(const Axes& a, const std::vector<std::array<double, 2>>& pts,
                     const std::string& colour, bool dashed) {
  std::string d;
  bool pen_down = false;
  for (const auto& p : pts) {
    if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
      pen_down = false;
      continue;
    }
    d += pen_down ? " L" : (d.empty() ? "M" : " M");
    d += num(a.px(p[0])) + " " + num(a.py(p[1]));
    pen_down = true;
  }
  if (d.empty()) return "";
  return "<path d=\"" + d + "\" fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\"" +
         (dashed ? " stroke-dasharray=\"6 4\"" : "") + "/>\n";
}

// Legend entries left to right under the title, wrapping into more rows when needed.
struct LegendPlacement {
  std::vector<std::array<int, 2>> xy;  // line start x, text baseline y, per series
  int rows = 0;
};

LegendPlacement place_legend(const std::vector<Series>& series) {
  LegendPlacement placement;
  int x = kMarginL;
  int row = 0;
  for (const Series& ser : series) {
    const int w = 24 + 6 * static_cast<int>(ser.label.size()) + 10;  // ~6 px a character at 11 px
    if (x != kMarginL && x + w > kPlotW - kMarginR) {
      x = kMarginL;
      ++row;
    }
    placement.xy.push_back({x, kLegendTop + row * kLegendRowH});
    x += w;
  }
  placement.rows = series.empty() ? 0 : row + 1;
  return placement;
}

// Axes whose top leaves room for the title and the legend rows.
Axes axes_below_legend(const LegendPlacement& legend) {
  Axes a;
  a.top = kLegendTop + std::max(legend.rows - 1, 0) * kLegendRowH + 10;
  return a;
}

std::string svg_legend(const LegendPlacement& legend, const std::vector<Series>& series) {
  std::string s;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const int lx = legend.xy[i][0];
    const int ly = legend.xy[i][1];
    s += "<line x1=\"" + std::to_string(lx) + "\" x2=\"" + std::to_string(lx + 18) + "\" y1=\"" +
         std::to_string(ly - 4) + "\" y2=\"" + std::to_string(ly - 4) + "\" stroke=\"" +
         series[i].colour + "\" stroke-width=\"2\"" +
         (series[i].dashed ? " stroke-dasharray=\"4 2\"" : "") + "/>";
    s += "<text x=\"" + std::to_string(lx + 22) + "\" y=\"" + std::to_string(ly) +
         "\" font-size=\"11\">" + html_escape(series[i].label) + "</text>\n";
  }
  return s;
}

std::string svg_line_plot(std::string_view title, std::string_view xlabel, std::string_view ylabel,
                          std::vector<Series> series, bool equal_aspect) {
  const LegendPlacement legend = place_legend(series);
  Axes a = axes_below_legend(legend);
  // Time axes span the data exactly; value axes (and the plane) round out to ticks.
  a.x = equal_aspect ? nice_range(data_range(series, 0)) : data_range(series, 0);
  a.y = nice_range(data_range(series, 1));
  if (equal_aspect) {
    // Same metres per pixel on both axes: widen the tighter range around its centre.
    const double mpp = std::max((a.x.hi - a.x.lo) / a.width, (a.y.hi - a.y.lo) / a.height);
    const double cx = 0.5 * (a.x.lo + a.x.hi);
    const double cy = 0.5 * (a.y.lo + a.y.hi);
    a.x = {cx - 0.5 * mpp * a.width, cx + 0.5 * mpp * a.width};
    a.y = {cy - 0.5 * mpp * a.height, cy + 0.5 * mpp * a.height};
  }
  std::string s = svg_open(kPlotW, a.svg_height(), title);
  s += svg_axes(a, title, xlabel, ylabel);
  s += "<g clip-path=\"none\">\n";
  for (Series& ser : series) {
    std::vector<std::array<double, 2>> pts;
    if (equal_aspect) {
      const std::size_t stride = std::max<std::size_t>(1, ser.points.size() / 2000 + 1);
      for (std::size_t i = 0; i < ser.points.size(); i += stride) pts.push_back(ser.points[i]);
      if (!ser.points.empty() && (ser.points.size() - 1) % stride != 0) {
        pts.push_back(ser.points.back());
      }
    } else {
      pts = decimate(ser.points, a.x, a.width);
    }
    s += svg_path(a, pts, ser.colour, ser.dashed);
  }
  s += "</g>\n";
  s += svg_legend(legend, series);
  s += "</svg>\n";
  return s;
}

constexpr const char* kAutonavColour = "#2e9e44";
constexpr const char* kBlindColour = "#c8372d";
constexpr const char* kVetoColour = "#8a8a8a";

// Figure 6/9 style: one bar per drive primitive, its true distance; green = chosen by path
// selection, red = directed or blind; the black tick is the odometry distance; grey x = vetoed.
std::string svg_step_bars(const RunRecord& run) {
  const std::vector<Series> keys = {{{}, kAutonavColour, "autonav", false},
                                    {{}, kBlindColour, "directed/blind", false},
                                    {{}, "#000", "odometry", false},
                                    {{}, kVetoColour, "x = vetoed", false}};
  const LegendPlacement legend = place_legend(keys);
  Axes a = axes_below_legend(legend);
  const double n = static_cast<double>(std::max<std::size_t>(run.steps.size(), 1));
  a.x = {0.5, n + 0.5};
  double hi = 0.0;
  for (const StepRecord& st : run.steps) {
    if (std::isfinite(st.true_distance_m)) hi = std::max(hi, st.true_distance_m);
    if (std::isfinite(st.odometry_distance_m)) hi = std::max(hi, st.odometry_distance_m);
  }
  a.y = nice_range({0.0, hi > 0.0 ? hi : 1.0});
  std::string s = svg_open(kPlotW, a.svg_height(), "Distance per step");
  s += svg_axes(a, "Distance per step", "step (drive primitive, in order)", "distance (m)", true,
                1.0);
  const double slot = a.width / n;
  const double bar_w = std::max(1.0, slot * 0.8);
  for (std::size_t i = 0; i < run.steps.size(); ++i) {
    const StepRecord& st = run.steps[i];
    const double xc = a.px(static_cast<double>(i + 1));
    if (!st.admitted) {
      s += "<text x=\"" + num(xc) + "\" y=\"" + num(a.py(0.0) - 2) +
           "\" font-size=\"11\" text-anchor=\"middle\" fill=\"" + kVetoColour + "\">x<title>step " +
           std::to_string(st.index) + " vetoed: " + html_escape(st.veto) + "</title></text>\n";
      continue;
    }
    const double d = std::isfinite(st.true_distance_m) ? std::max(st.true_distance_m, 0.0) : 0.0;
    const double top = a.py(d);
    s += "<rect x=\"" + num(xc - bar_w / 2) + "\" y=\"" + num(top) + "\" width=\"" + num(bar_w) +
         "\" height=\"" + num(a.py(0.0) - top) + "\" fill=\"" +
         (st.autonav ? kAutonavColour : kBlindColour) + "\"><title>step " +
         std::to_string(st.index) + ": " + num(st.true_distance_m, 3) + " m true, " +
         num(st.odometry_distance_m, 3) + " m odometry</title></rect>";
    if (std::isfinite(st.odometry_distance_m)) {
      const std::string y = num(a.py(std::max(st.odometry_distance_m, 0.0)));
      s += "<line x1=\"" + num(xc - bar_w / 2) + "\" x2=\"" + num(xc + bar_w / 2) + "\" y1=\"" + y +
           "\" y2=\"" + y + "\" stroke=\"#000\" stroke-width=\"1.5\"/>";
    }
    s += "\n";
  }
  s += svg_legend(legend, keys);
  s += "</svg>\n";
  return s;
}

constexpr std::array<const char*, kernel::kMotorCount> kMotorColours = {
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};

std::string td(std::string_view text) { return "<td>" + html_escape(text) + "</td>"; }
std::string tdn(std::string_view text) { return "<td class=\"n\">" + html_escape(text) + "</td>"; }

std::string total_vetoes(const RunRecord& run) {
  std::uint64_t total = 0;
  for (const auto& [reason, count] : run.kernel.vetoed) total += count;
  return std::to_string(total);
}

}  // namespace

std::string report_html(const RunRecord& run, std::span<const std::uint8_t> map_png_bytes) {
  std::string h;
  const std::string title = "rover drive: " + run.scenario + " (seed " + std::to_string(run.seed) +
                            ", " + run.profile + ", " + run.version + ")";
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
       html_escape(title) + "</title>\n";
  h += "<style>\nbody{font-family:sans-serif;margin:1.5em;color:#222;max-width:1100px}\n"
       "table{border-collapse:collapse;margin:0.5em 0 1.2em}\n"
       "td,th{border:1px solid #ccc;padding:2px 8px;font-size:13px}\n"
       "th{background:#f0f0f0;text-align:left}\ntd.n{text-align:right;font-variant-numeric:tabular-"
       "nums}\n"
       "tr.veto td{color:#999}\nimg.map{max-width:100%;border:1px solid #888}\n"
       "svg{display:block;margin:0.5em 0 1em;max-width:100%;height:auto}\n"
       ".bad{color:#b00;font-weight:bold}\n</style>\n</head>\n<body>\n";
  h += "<h1>" + html_escape(title) + "</h1>\n";
  if (!run.scenario_file.empty()) {
    h += "<p>Scenario file: <code>" + html_escape(run.scenario_file) + "</code></p>\n";
  }

  // Summary.
  h += "<h2>Summary</h2>\n<table>\n<tr><th>command</th><th>outcome</th><th>fault</th>"
       "<th>veto</th><th>start (s)</th><th>end (s)</th></tr>\n";
  for (const CommandRecord& c : run.commands) {
    const bool bad = c.outcome != "success";
    h += "<tr>" + td(std::to_string(c.index) + " " + c.cmd + (c.realtime ? " (realtime)" : "")) +
         (bad ? "<td class=\"bad\">" + html_escape(c.outcome) + "</td>" : td(c.outcome)) +
         td(c.fault.value_or("")) + td(c.veto.value_or("")) + tdn(num(c.start_s, 2)) +
         tdn(num(c.end_s, 2)) + "</tr>\n";
  }
  h += "</table>\n<table>\n";
  const auto row = [&](std::string_view name, const std::string& value) {
    h += "<tr><th>" + html_escape(name) + "</th>" + tdn(value) + "</tr>\n";
  };
  const DriveRecord& d = run.drive;
  row("true distance (m)", fixed(d.true_distance_m, 3, "n/a"));
  row("odometry distance (m)", fixed(d.odometry_distance_m, 3, "n/a"));
  row("steps (autonav)", std::to_string(d.steps) + " (" + std::to_string(d.autonav_steps) + ")");
  row("final position error (m)", fixed(d.position_error_m, 3, "n/a"));
  row("final pose, true (x, y, heading)",
      fixed(d.final_pose_true.x_m, 2, "n/a") + ", " + fixed(d.final_pose_true.y_m, 2, "n/a") +
          ", " + fixed(deg(d.final_pose_true.heading_rad), 1, "n/a") + "°");
  row("final pose, estimated", fixed(d.final_pose_estimated.x_m, 2, "n/a") + ", " +
                                   fixed(d.final_pose_estimated.y_m, 2, "n/a") + ", " +
                                   fixed(deg(d.final_pose_estimated.heading_rad), 1, "n/a") + "°");
  row("hazard contacts", std::to_string(run.safety.hazard_contacts));
  row("keep-out entries", std::to_string(run.safety.keepout_entries));
  row("min clearance (m)", fixed(run.safety.min_clearance_m, 3, "n/a"));
  row("max tilt (°)", fixed(run.safety.max_tilt_deg, 1, "n/a"));
  row("faults", std::to_string(run.kernel.faults.size()));
  row("kernel: admitted / vetoed", std::to_string(run.kernel.admitted) + " / " + total_vetoes(run));
  row("visodom: updates / failures / max slip", std::to_string(run.visodom.updates) + " / " +
                                                    std::to_string(run.visodom.failures) + " / " +
                                                    fixed(run.visodom.max_slip, 3, "n/a"));
  row("terrain: area (m²) / rocks",
      fixed(run.terrain.area_m2, 0, "n/a") + " / " + std::to_string(run.terrain.rocks_total));
  row("sim time / wall time (s)",
      fixed(run.timing.sim_time_s, 1, "n/a") + " / " + fixed(run.timing.wall_time_s, 2, "n/a"));
  row("real-time factor", fixed(run.timing.real_time_factor, 1, "n/a"));
  h += "</table>\n";

  // Map.
  h += "<h2>Map</h2>\n";
  if (!map_png_bytes.empty()) {
    h += "<img class=\"map\" alt=\"terrain, goodness map, rocks and path\" "
         "src=\"data:image/png;base64," +
         base64_encode(map_png_bytes) + "\">\n";
  } else {
    h += "<p>(no map)</p>\n";
  }

  // Plots.
  h += "<h2>Plots</h2>\n";
  Series tilt{{}, "#c8372d", "tilt", false};
  Series true_xy{{}, "#0040ff", "true", false};
  Series est_xy{{}, "#d000d0", "estimated", true};
  std::vector<Series> currents;
  for (std::size_t m = 0; m < kernel::kMotorCount; ++m) {
    currents.push_back({{}, kMotorColours[m], kMotorNames[m], m >= kernel::kDriveMotorCount});
  }
  for (const TelemetryRow& t : run.telemetry) {
    tilt.points.push_back({t.t_s, t.tilt_deg});
    true_xy.points.push_back({t.true_pose.x_m, t.true_pose.y_m});
    est_xy.points.push_back({t.est_pose.x_m, t.est_pose.y_m});
    for (std::size_t m = 0; m < kernel::kMotorCount; ++m) {
      currents[m].points.push_back({t.t_s, t.current_a[m]});
    }
  }
  h += svg_line_plot("Tilt", "time (s)", "tilt (°)", {tilt}, false);
  h += svg_step_bars(run);
  h += svg_line_plot("Path in the plane", "x (m)", "y (m)", {true_xy, est_xy}, true);
  h += svg_line_plot("Motor currents", "time (s)", "current (A)", currents, false);

  // Steps.
  h += "<h2>Steps</h2>\n<table>\n<tr><th>#</th><th>t (s)</th><th>cmd</th><th>kind</th>"
       "<th>curvature (1/m)</th><th>length (m)</th><th>turn (°)</th><th>kernel</th>"
       "<th>true (m)</th><th>odometry (m)</th><th>max tilt (°)</th></tr>\n";
  for (const StepRecord& st : run.steps) {
    const bool turn = st.kind == "turn_in_place";
    const bool arc = st.kind == "arc";
    h += std::string(st.admitted ? "<tr>" : "<tr class=\"veto\">") + tdn(std::to_string(st.index)) +
         tdn(num(st.t_s, 2)) + tdn(std::to_string(st.command_index)) +
         td(st.kind + (st.autonav ? " (autonav)" : "")) +
         tdn(arc ? num(st.curvature_per_m, 3) : "") + tdn(arc ? num(st.length_m, 3) : "") +
         tdn(turn ? num(st.turn_deg, 1) : "") +
         td(st.admitted ? "admitted" : "vetoed: " + st.veto) +
         tdn(st.admitted ? num(st.true_distance_m, 3) : "") +
         tdn(st.admitted ? num(st.odometry_distance_m, 3) : "") +
         tdn(st.admitted ? num(st.max_tilt_deg, 1) : "") + "</tr>\n";
  }
  h += "</table>\n";

  // Faults and vetoes.
  h += "<h2>Faults and vetoes</h2>\n";
  if (run.kernel.faults.empty()) {
    h += "<p>No faults.</p>\n";
  } else {
    h += "<table>\n<tr><th>t (s)</th><th>fault</th><th>class</th></tr>\n";
    for (const FaultRecord& f : run.kernel.faults) {
      h += "<tr>" + tdn(num(f.t_s, 2)) + td(f.type) + td(f.cls) + "</tr>\n";
    }
    h += "</table>\n";
  }
  if (run.kernel.vetoed.empty()) {
    h += "<p>No vetoes.</p>\n";
  } else {
    h += "<table>\n<tr><th>veto reason</th><th>count</th></tr>\n";
    for (const auto& [reason, count] : run.kernel.vetoed) {
      h += "<tr>" + td(reason) + tdn(std::to_string(count)) + "</tr>\n";
    }
    h += "</table>\n<table>\n<tr><th>t (s)</th><th>step</th><th>reason</th></tr>\n";
    for (const StepRecord& st : run.steps) {
      if (!st.admitted) {
        h += "<tr>" + tdn(num(st.t_s, 2)) + tdn(std::to_string(st.index)) + td(st.veto) + "</tr>\n";
      }
    }
    h += "</table>\n";
  }
  if (!run.safety.events.empty()) {
    h += "<table>\n<tr><th>t (s)</th><th>hazard contact</th><th>with</th><th>x (m)</th>"
         "<th>y (m)</th></tr>\n";
    for (const HazardEvent& e : run.safety.events) {
      h += "<tr>" + tdn(num(e.t_s, 2)) + td(e.part) + td(e.what) + tdn(num(e.x_m, 2)) +
           tdn(num(e.y_m, 2)) + "</tr>\n";
    }
    h += "</table>\n";
  }

  // Messages.
  h += "<h2>Messages</h2>\n";
  if (run.messages.empty()) {
    h += "<p>None.</p>\n";
  } else {
    h += "<ol>\n";
    for (const std::string& m : run.messages) h += "<li>" + html_escape(m) + "</li>\n";
    h += "</ol>\n";
  }
  h += "</body>\n</html>\n";
  return h;
}

// ---- summary --------------------------------------------------------------------------------

std::string summary_text(const RunRecord& run) {
  std::string s;
  s += "rover drive: " + terminal_safe(run.scenario) + " (seed " + std::to_string(run.seed) +
       ", profile " + terminal_safe(run.profile) + ", version " + terminal_safe(run.version) +
       ")\n";
  constexpr std::size_t kMaxCommandLines = 8;
  s += "commands:\n";
  for (std::size_t i = 0; i < run.commands.size() && i < kMaxCommandLines; ++i) {
    const CommandRecord& c = run.commands[i];
    std::string line = "  " + std::to_string(c.index) + " " + terminal_safe(c.cmd);
    if (c.realtime) line += " (realtime)";
    line.resize(std::max<std::size_t>(line.size() + 1, 26), ' ');
    line += terminal_safe(c.outcome);
    if (c.fault) line += " " + terminal_safe(*c.fault);
    if (c.veto) line += " veto " + terminal_safe(*c.veto);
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
    faults += (i == 0 ? " (" : ", ") + terminal_safe(f.type) + " at " + fixed(f.t_s, 1, "?") + " s";
  }
  if (run.kernel.faults.size() > 4) faults += ", ...";
  if (!run.kernel.faults.empty()) faults += ")";
  faults += "; vetoes: " + total_vetoes(run);
  std::size_t shown = 0;
  for (const auto& [reason, count] : run.kernel.vetoed) {
    if (shown == 4) {
      faults += ", ...";
      break;
    }
    faults += (shown == 0 ? " (" : ", ") + terminal_safe(reason) + " " + std::to_string(count);
    ++shown;
  }
  if (shown != 0) faults += ")";
  s += faults + "\n";
  s += "visodom: " + std::to_string(run.visodom.updates) + " updates, " +
       std::to_string(run.visodom.failures) + " failures, max slip " +
       fixed(run.visodom.max_slip, 3, "?") + "\n";
  s += "time: sim " + fixed(run.timing.sim_time_s, 1, "?") + " s, wall " +
       fixed(run.timing.wall_time_s, 2, "?") + " s, real-time factor " +
       fixed(run.timing.real_time_factor, 1, "?") + "\n";
  return s;
}

// ---- write_outputs --------------------------------------------------------------------------

namespace {

namespace fs = std::filesystem;

std::string os_reason(int err) { return std::error_code(err, std::generic_category()).message(); }

std::string quoted(const fs::path& p) { return "'" + p.string() + "'"; }

tl::expected<void, std::string> write_file(const fs::path& path, std::string_view bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) return tl::make_unexpected("cannot create " + quoted(path) + ": " + os_reason(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      return tl::make_unexpected("cannot write " + quoted(path) + ": " + os_reason(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    return tl::make_unexpected("cannot sync " + quoted(path) + ": " + os_reason(err));
  }
  if (::close(fd) != 0) {
    return tl::make_unexpected("cannot close " + quoted(path) + ": " + os_reason(errno));
  }
  return {};
}

// Removes the temporary directory on every path out of write_outputs.
class TempDir {
 public:
  explicit TempDir(fs::path path) : path_(std::move(path)) {}
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

tl::expected<fs::path, std::string> make_temp_dir(const fs::path& parent, const std::string& name) {
  std::string pattern = (parent / ("." + name + ".tmp-XXXXXX")).string();
  std::vector<char> buf(pattern.begin(), pattern.end());
  buf.push_back('\0');
  if (::mkdtemp(buf.data()) == nullptr) {
    return tl::make_unexpected("cannot create a temporary directory in " + quoted(parent) + ": " +
                               os_reason(errno));
  }
  return fs::path(buf.data());
}

}  // namespace

tl::expected<void, std::string> write_outputs(const RunRecord& run, const Terrain& terrain,
                                              const fs::path& dir) {
  // 1. Render everything in memory: a rendering error touches no file.
  auto png = map_png(run, terrain);
  if (!png) {
    return tl::make_unexpected("cannot render map.png for " + quoted(dir) + ": " + png.error());
  }
  const std::array<OutputFile, 4> files = {
      OutputFile{kOutputFileNames[0], report_json(run)},
      OutputFile{kOutputFileNames[1], telemetry_csv(run)},
      OutputFile{kOutputFileNames[2],
                 std::string(reinterpret_cast<const char*>(png->data()), png->size())},
      OutputFile{kOutputFileNames[3], report_html(run, *png)}};
  return write_files(dir, files);
}

tl::expected<void, std::string> write_files(const fs::path& dir, std::span<const OutputFile> files) {
  // 2. The output directory (with parents).
  std::error_code ec;
  fs::path target = fs::absolute(dir, ec);
  if (ec) return tl::make_unexpected("cannot resolve " + quoted(dir) + ": " + ec.message());
  target = target.lexically_normal();
  if (!target.has_filename()) target = target.parent_path();
  fs::create_directories(target, ec);
  if (ec) {
    return tl::make_unexpected("cannot create output directory " + quoted(target) + ": " +
                               ec.message());
  }
  if (!fs::is_directory(target, ec)) {
    return tl::make_unexpected("cannot use " + quoted(target) +
                               " as output directory: " + os_reason(ENOTDIR));
  }

  // 3. A fresh temporary directory next to it (same filesystem, so rename(2) works); inside it
  // when the parent refuses (e.g. an existing DIR in a read-only parent).
  auto temp_path = make_temp_dir(target.parent_path(), target.filename().string());
  if (!temp_path) {
    auto inside = make_temp_dir(target, "outputs");
    if (!inside) return tl::make_unexpected(temp_path.error() + "; and " + inside.error());
    temp_path = std::move(inside);
  }
  const TempDir temp(*temp_path);

  // 4. Write and sync every file there.
  for (const OutputFile& f : files) {
    if (auto ok = write_file(temp.path() / f.name, f.bytes); !ok) return ok;
  }

  // 5. Check the targets, and keep a hard link to each existing older file for rollback.
  std::vector<bool> had_old(files.size(), false);
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path dest = target / files[i].name;
    struct stat st {};
    if (::lstat(dest.c_str(), &st) != 0) {
      if (errno == ENOENT) continue;
      return tl::make_unexpected("cannot inspect " + quoted(dest) + ": " + os_reason(errno));
    }
    if (!S_ISREG(st.st_mode)) {
      return tl::make_unexpected("cannot replace " + quoted(dest) +
                                 ": it exists and is not a regular file");
    }
    const fs::path old = temp.path() / (files[i].name + ".old");
    if (::link(dest.c_str(), old.c_str()) != 0) {
      return tl::make_unexpected("cannot keep the previous " + quoted(dest) +
                                 " for rollback: " + os_reason(errno));
    }
    had_old[i] = true;
  }

  // 6. Rename each into place; on failure, put back what was there.
  for (std::size_t i = 0; i < files.size(); ++i) {
    const fs::path src = temp.path() / files[i].name;
    const fs::path dest = target / files[i].name;
    if (::rename(src.c_str(), dest.c_str()) == 0) continue;
    std::string message =
        "cannot move " + quoted(src) + " to " + quoted(dest) + ": " + os_reason(errno);
    for (std::size_t j = 0; j < i; ++j) {
      const fs::path done = target / files[j].name;
      const fs::path old = temp.path() / (files[j].name + ".old");
      const int rc = had_old[j] ? ::rename(old.c_str(), done.c_str()) : ::unlink(done.c_str());
      if (rc != 0) message += "; rollback of " + quoted(done) + " failed: " + os_reason(errno);
    }
    return tl::make_unexpected(message);
  }

  // 7. Make the renames durable (best effort: a directory fsync failure is not an output error).
  const int dfd = ::open(target.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    static_cast<void>(::fsync(dfd));
    ::close(dfd);
  }
  return {};
}

}  // namespace mer::sim
