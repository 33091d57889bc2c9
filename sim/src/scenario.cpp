// scenario.cpp — strict loading of scenario files (SPEC.md "Scenario files"; scenario.hpp).
//
// The file is checked as text first (size, NUL bytes, control characters, UTF-8), then parsed by
// yaml-cpp (syntax errors keep yaml-cpp's line), then walked by a recursive descent that checks
// every mapping's keys against the allowed set, every value's type, range and finiteness, and
// every enum's spelling. The first problem found ends the load.
//
// Errors are values at the public face (tl::expected<Scenario, ScenarioError>). Inside this file a
// private `SchemaFailure` exception unwinds the descent to the one catch in parse_scenario(); it
// never leaves this translation unit (nor do yaml-cpp's exceptions).
//
// Messages are "<key path>: <problem>", the key path as in `sequence[2].radius_m` (list indices
// 0-based, as report.json's `commands[].index`); ScenarioError::text() prefixes "file:line: ".
#include "mer/sim/scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <string>
#include <system_error>
#include <utility>

#include "mer/kernel/faults.hpp"
#include "mer/platform/messages.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/sim_params.hpp"

namespace mer::sim {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double deg_to_rad(double deg) noexcept { return deg * (kPi / 180.0); }

// Scenario files are small; anything bigger is not one (and would only cost memory).
constexpr std::size_t kMaxFileBytes = std::size_t{1} << 20;

constexpr std::array<std::string_view, kFaultKindCount> kFaultKindNames = {
    "motor_stall",   "motor_overheat", "encoder_loss",  "pot_bad",        "imu_dropout",
    "imu_bias",      "imu_spike",      "camera_fail",   "image_corrupt",  "tables_corrupt",
    "idd_unstow",    "contact_switch", "arb_rescind",   "acm_not_ok",     "sw_disable",
    "message_loss",  "message_delay",
};

constexpr std::array<std::string_view, 5> kOutcomeNames = {"success", "goal_error",
                                                           "motion_error", "vetoed", "not_run"};

// ---- text helpers ---------------------------------------------------------------------------

std::string format_number(double value) {
  std::array<char, 32> buffer{};
  const auto [end, error] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (error != std::errc{}) return "?";
  return {buffer.data(), end};
}

// A scalar as it may appear in a one-line message: quoted, control bytes escaped, long text cut.
std::string excerpt(std::string_view text) {
  constexpr std::size_t kMax = 40;
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      std::array<char, 8> hex{};
      std::snprintf(hex.data(), hex.size(), "\\x%02x", static_cast<unsigned>(c));
      out += hex.data();
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > kMax) out += "...";
  out += "'";
  return out;
}

template <std::size_t N>
std::string join(const std::array<std::string_view, N>& names) {
  std::string out;
  for (const std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

std::string join(std::initializer_list<std::string_view> names) {
  std::string out;
  for (const std::string_view n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

// ---- the failure that unwinds the descent ---------------------------------------------------

struct SchemaFailure {
  int line = 0;
  std::string message;
};

int line_of(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? mark.line + 1 : 0;
}

[[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& what) {
  throw SchemaFailure{line_of(node), (path.empty() ? std::string("(top level)") : path) + ": " + what};
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
    case YAML::NodeType::Null: return "nothing (null)";
    case YAML::NodeType::Scalar:
      return (node.Tag() == "!" ? "the quoted string " : "") + excerpt(node.Scalar());
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
  }
  return "?";
}

std::string child(const std::string& path, std::string_view key) {
  return path.empty() ? std::string(key) : path + "." + std::string(key);
}
std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// ---- scalars --------------------------------------------------------------------------------

bool is_plain_or_numeric_tag(const YAML::Node& node) {
  const std::string& tag = node.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

bool is_yaml_nan(std::string_view t) { return t == ".nan" || t == ".NaN" || t == ".NAN"; }
bool is_yaml_inf(std::string_view t) {
  if (!t.empty() && (t.front() == '+' || t.front() == '-')) t.remove_prefix(1);
  return t == ".inf" || t == ".Inf" || t == ".INF";
}

// Any double, finite or not; the caller decides. Quoted strings are not numbers.
double any_number(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar() || !is_plain_or_numeric_tag(node)) {
    fail(node, path, "expected a number, got " + describe(node));
  }
  const std::string& text = node.Scalar();
  if (is_yaml_nan(text)) return std::numeric_limits<double>::quiet_NaN();
  if (is_yaml_inf(text)) {
    return text.front() == '-' ? -std::numeric_limits<double>::infinity()
                               : std::numeric_limits<double>::infinity();
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    fail(node, path, "number " + excerpt(text) + " is out of the range of a double");
  }
  if (error != std::errc{} || end != digits.data() + digits.size() || digits.empty() ||
      std::isalpha(static_cast<unsigned char>(digits.front())) != 0) {
    fail(node, path, "expected a number, got " + describe(node));
  }
  return value;
}

double finite_number(const YAML::Node& node, const std::string& path) {
  const double v = any_number(node, path);
  if (!std::isfinite(v)) fail(node, path, "must be a finite number, got " + excerpt(node.Scalar()));
  return v;
}

double positive(const YAML::Node& node, const std::string& path) {
  const double v = finite_number(node, path);
  if (!(v > 0.0)) fail(node, path, "must be > 0, got " + format_number(v));
  return v;
}

double non_negative(const YAML::Node& node, const std::string& path) {
  const double v = finite_number(node, path);
  if (!(v >= 0.0)) fail(node, path, "must be >= 0, got " + format_number(v));
  return v;
}

double in_range(const YAML::Node& node, const std::string& path, double lo, double hi) {
  const double v = finite_number(node, path);
  if (!(v >= lo && v <= hi)) {
    fail(node, path,
         "must be in [" + format_number(lo) + ", " + format_number(hi) + "], got " +
             format_number(v));
  }
  return v;
}

std::uint64_t unsigned_integer(const YAML::Node& node, const std::string& path,
                               std::uint64_t min_value = 0) {
  if (!node.IsScalar() || !is_plain_or_numeric_tag(node)) {
    fail(node, path, "expected a non-negative integer, got " + describe(node));
  }
  std::string_view text = node.Scalar();
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::uint64_t value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty()) {
    fail(node, path, "expected a non-negative integer, got " + describe(node));
  }
  if (value < min_value) {
    fail(node, path, "must be >= " + std::to_string(min_value) + ", got " + std::to_string(value));
  }
  return value;
}

std::string string_value(const YAML::Node& node, const std::string& path) {
  if (!node.IsScalar()) fail(node, path, "expected a string, got " + describe(node));
  return node.Scalar();
}

bool boolean(const YAML::Node& node, const std::string& path) {
  if (node.IsScalar() && node.Tag() != "!") {
    const std::string& t = node.Scalar();
    if (t == "true" || t == "True" || t == "TRUE") return true;
    if (t == "false" || t == "False" || t == "FALSE") return false;
  }
  fail(node, path, "expected true or false, got " + describe(node));
}

// A fixed-length list of finite numbers.
template <std::size_t N>
std::array<double, N> number_list(const YAML::Node& node, const std::string& path,
                                  std::string_view shape) {
  if (!node.IsSequence() || node.size() != N) {
    fail(node, path,
         "expected a list of " + std::to_string(N) + " numbers " + std::string(shape) + ", got " +
             (node.IsSequence() ? "a list of " + std::to_string(node.size()) : describe(node)));
  }
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) out[i] = finite_number(node[i], index(path, i));
  return out;
}

// "HH:MM" or "HH:MM:SS" (hours 0-23; the header's convention: hours of 3600 s from midnight).
kernel::SolTimeMs time_of_day(const YAML::Node& node, const std::string& path) {
  const std::string what = "expected a local solar time \"HH:MM\" or \"HH:MM:SS\", got ";
  if (!node.IsScalar()) fail(node, path, what + describe(node));
  const std::string& t = node.Scalar();
  std::array<int, 3> part{0, 0, 0};
  std::size_t parts = 0;
  std::size_t pos = 0;
  while (pos <= t.size() && parts < 3) {
    const std::size_t colon = t.find(':', pos);
    const std::string_view field =
        std::string_view(t).substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
    const bool hours = parts == 0;
    if (field.empty() || field.size() > 2 || (!hours && field.size() != 2) ||
        !std::all_of(field.begin(), field.end(),
                     [](char c) { return c >= '0' && c <= '9'; })) {
      fail(node, path, what + describe(node));
    }
    static_cast<void>(std::from_chars(field.data(), field.data() + field.size(), part[parts]));
    ++parts;
    if (colon == std::string::npos) {
      pos = t.size() + 1;
      break;
    }
    pos = colon + 1;
  }
  if (parts < 2 || pos <= t.size()) fail(node, path, what + describe(node));
  if (part[0] > 23 || part[1] > 59 || part[2] > 59) {
    fail(node, path,
         "time " + excerpt(t) + " out of range (hours 00-23, minutes and seconds 00-59)");
  }
  return static_cast<kernel::SolTimeMs>((part[0] * 3600 + part[1] * 60 + part[2]) * 1000);
}

// ---- mappings -------------------------------------------------------------------------------

// A mapping's entries, checked for scalar keys, duplicates and (via allow) unknown keys.
class Fields {
 public:
  Fields(const YAML::Node& node, std::string path) : node_(node), path_(std::move(path)) {
    if (!node.IsMap()) fail(node, path_, "expected a mapping, got " + describe(node));
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        fail(kv.first, path_, "a key must be a plain name, got " + describe(kv.first));
      }
      const std::string& key = kv.first.Scalar();
      for (const Entry& e : entries_) {
        if (e.key == key) {
          fail(kv.first, child(path_, key),
               "duplicate key (first given on line " + std::to_string(line_of(e.key_node)) + ")");
        }
      }
      // No value position of the schema takes null, and yaml-cpp marks an empty value at the
      // next token (possibly lines later), so an empty value is reported at its key.
      if (kv.second.IsNull()) {
        fail(kv.first, child(path_, key), "has no value (write [] or {} for an empty list or mapping)");
      }
      entries_.push_back(Entry{key, kv.first, kv.second});
    }
  }

  void allow(std::initializer_list<std::string_view> allowed, std::string_view where = {}) const {
    for (const Entry& e : entries_) {
      if (std::find(allowed.begin(), allowed.end(), e.key) == allowed.end()) {
        fail(e.key_node, child(path_, e.key),
             "unknown key" + (where.empty() ? std::string() : " for " + std::string(where)) +
                 " (allowed: " + join(allowed) + ")");
      }
    }
  }

  [[nodiscard]] bool has(std::string_view key) const { return find(key) != nullptr; }
  [[nodiscard]] const YAML::Node* get(std::string_view key) const {
    const Entry* e = find(key);
    return e == nullptr ? nullptr : &e->value;
  }
  [[nodiscard]] const YAML::Node& require(std::string_view key) const {
    const Entry* e = find(key);
    if (e == nullptr) fail(node_, path_, "missing required key '" + std::string(key) + "'");
    return e->value;
  }
  [[nodiscard]] int key_line(std::string_view key) const {
    const Entry* e = find(key);
    return e == nullptr ? line_of(node_) : line_of(e->key_node);
  }
  [[nodiscard]] std::string path(std::string_view key) const { return child(path_, key); }
  [[nodiscard]] const std::string& path() const { return path_; }
  [[nodiscard]] const YAML::Node& node() const { return node_; }

  // Exactly one of two alternative keys (both / neither are errors unless neither_ok).
  // Returns 0 for `a`, 1 for `b`, -1 for neither (only when neither_ok).
  int one_of(std::string_view a, std::string_view b, bool neither_ok = false) const {
    const Entry* ea = find(a);
    const Entry* eb = find(b);
    if (ea != nullptr && eb != nullptr) {
      const Entry* later = line_of(eb->key_node) >= line_of(ea->key_node) ? eb : ea;
      fail(later->key_node, path_,
           "give only one of '" + std::string(a) + "' and '" + std::string(b) + "', not both");
    }
    if (ea != nullptr) return 0;
    if (eb != nullptr) return 1;
    if (neither_ok) return -1;
    fail(node_, path_, "needs one of '" + std::string(a) + "' or '" + std::string(b) + "'");
  }

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
  };
  const Entry* find(std::string_view key) const {
    for (const Entry& e : entries_) {
      if (e.key == key) return &e;
    }
    return nullptr;
  }
  YAML::Node node_;
  std::string path_;
  std::vector<Entry> entries_;
};

const YAML::Node& list(const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence()) fail(node, path, "expected a list, got " + describe(node));
  for (std::size_t i = 0; i < node.size(); ++i) {
    // An empty item ("- " alone) is marked at the next token; the list's own line is nearer.
    if (node[i].IsNull()) fail(node, index(path, i), "is an empty item");
  }
  return node;
}

// ---- enums ----------------------------------------------------------------------------------

struct ModeName {
  std::string_view text;
  kernel::DrivingMode mode;
};
constexpr std::array<ModeName, kernel::kDrivingModeCount> kModeNames = {{
    {"directed", kernel::DrivingMode::directed},
    {"visodom", kernel::DrivingMode::visodom},
    {"blind_goto", kernel::DrivingMode::blind_goto},
    {"visodom_goto", kernel::DrivingMode::visodom_goto},
    {"guarded", kernel::DrivingMode::guarded},
    {"guarded_visodom", kernel::DrivingMode::guarded_visodom},
    {"autonav", kernel::DrivingMode::autonav},
    {"autonav_visodom", kernel::DrivingMode::autonav_visodom},
}};

// `allowed` is the command's subset of the eight modes.
kernel::DrivingMode mode_value(const YAML::Node& node, const std::string& path,
                               std::string_view cmd,
                               std::initializer_list<std::string_view> allowed) {
  const std::string text = string_value(node, path);
  const bool known = std::any_of(kModeNames.begin(), kModeNames.end(),
                                 [&](const ModeName& m) { return m.text == text; });
  if (!known) {
    std::string all;
    for (const ModeName& m : kModeNames) all += (all.empty() ? "" : ", ") + std::string(m.text);
    fail(node, path, "unknown driving mode " + excerpt(text) + " (modes: " + all + ")");
  }
  if (std::find(allowed.begin(), allowed.end(), text) == allowed.end()) {
    fail(node, path,
         "mode " + excerpt(text) + " is not allowed for " + std::string(cmd) + " (allowed: " +
             join(allowed) + ")");
  }
  for (const ModeName& m : kModeNames) {
    if (m.text == text) return m.mode;
  }
  return kernel::DrivingMode::directed;  // unreachable: `known` above
}

ProfileName profile_value(const YAML::Node& node, const std::string& path) {
  const std::string text = string_value(node, path);
  if (text == "spirit") return ProfileName::spirit;
  if (text == "opportunity") return ProfileName::opportunity;
  fail(node, path, "unknown profile " + excerpt(text) + " (profiles: spirit, opportunity)");
}

platform::Profile to_platform(ProfileName p) {
  switch (p) {
    case ProfileName::spirit: return platform::Profile::spirit;
    case ProfileName::opportunity: return platform::Profile::opportunity;
  }
  return platform::Profile::spirit;
}

// A parameter override `name: value`, checked against the registry for the profile.
double param_value(const YAML::Node& value_node, const std::string& path, const std::string& name,
                   const YAML::Node& name_node, const std::string& name_path,
                   platform::ParamSet& params) {
  if (param_registry().find(name) == nullptr) {
    fail(name_node, name_path,
         "unknown parameter " + excerpt(name) + " (see `rover params` for the list)");
  }
  double value = 0.0;
  if (value_node.IsScalar() && value_node.Tag() != "!" &&
      (value_node.Scalar() == "true" || value_node.Scalar() == "false")) {
    value = value_node.Scalar() == "true" ? 1.0 : 0.0;  // flags may be written as booleans
  } else {
    value = finite_number(value_node, path);
  }
  if (auto err = params.set(name, value)) fail(value_node, path, err->message);
  return value;
}

// ---- the descent ----------------------------------------------------------------------------

struct Loader {
  platform::ParamSet params = params_for(platform::Profile::spirit);
  ProfileName profile = ProfileName::spirit;
  Scenario out;

  void load(const YAML::Node& root) {
    const Fields top(root, "");
    top.allow({"name", "seed", "profile", "params", "terrain", "rover", "sol", "sequence",
               "realtime", "faults", "expect"});

    out.name = string_value(top.require("name"), "name");
    if (out.name.empty()) fail(top.require("name"), "name", "must not be empty");
    if (const YAML::Node* n = top.get("seed")) out.seed = unsigned_integer(*n, "seed");
    if (const YAML::Node* n = top.get("profile")) profile = profile_value(*n, "profile");
    out.profile = profile;
    params = params_for(to_platform(profile));
    if (const YAML::Node* n = top.get("params")) load_params(*n);
    if (const YAML::Node* n = top.get("rover")) load_rover(*n);
    load_terrain(top.require("terrain"), top.key_line("rover"));
    if (const YAML::Node* n = top.get("sol")) load_sol(*n);

    const YAML::Node& seq = list(top.require("sequence"), "sequence");
    if (seq.size() == 0) fail(seq, "sequence", "must hold at least one command");
    for (std::size_t i = 0; i < seq.size(); ++i) {
      out.sequence.push_back(load_command(Fields(seq[i], index("sequence", i)), false));
    }
    if (const YAML::Node* n = top.get("realtime")) {
      list(*n, "realtime");
      for (std::size_t i = 0; i < n->size(); ++i) {
        const Fields f((*n)[i], index("realtime", i));
        RealtimeCommand rt;
        rt.at_s = non_negative(f.require("at_s"), f.path("at_s"));
        rt.command = load_command(f, true);
        out.realtime.push_back(std::move(rt));
      }
    }
    if (const YAML::Node* n = top.get("faults")) {
      list(*n, "faults");
      for (std::size_t i = 0; i < n->size(); ++i) {
        out.faults.push_back(load_fault(Fields((*n)[i], index("faults", i))));
      }
    }
    if (const YAML::Node* n = top.get("expect")) load_expect(*n, top.key_line("expect"));
  }

  void load_params(const YAML::Node& node) {
    const Fields f(node, "params");
    for (const auto& kv : node) {
      const std::string name = kv.first.Scalar();
      out.params.push_back(ParamOverride{
          name, param_value(kv.second, f.path(name), name, kv.first, f.path(name), params),
          line_of(kv.first)});
    }
  }

  void load_rover(const YAML::Node& node) {
    const Fields f(node, "rover");
    f.allow({"x", "y", "heading_deg"});
    if (const YAML::Node* n = f.get("x")) out.rover.x_m = finite_number(*n, f.path("x"));
    if (const YAML::Node* n = f.get("y")) out.rover.y_m = finite_number(*n, f.path("y"));
    if (const YAML::Node* n = f.get("heading_deg")) {
      out.rover.heading_rad = deg_to_rad(finite_number(*n, f.path("heading_deg")));
    }
  }

  void load_terrain(const YAML::Node& node, int rover_line) {
    const Fields f(node, "terrain");
    f.allow({"size_m", "origin", "rocks", "rock_list", "hills", "slope_deg",
             "slope_direction_deg", "soils"});
    TerrainSpec& t = out.terrain;
    const YAML::Node& size = f.require("size_m");
    const auto xy = number_list<2>(size, f.path("size_m"), "[x, y] in metres");
    for (std::size_t i = 0; i < 2; ++i) {
      if (!(xy[i] > 0.0)) {
        fail(size[i], index(f.path("size_m"), i), "must be > 0, got " + format_number(xy[i]));
      }
    }
    t.size_x_m = xy[0];
    t.size_y_m = xy[1];
    // The grid's resolution is the sim.heightfield_m parameter (the runner copies it into
    // TerrainSpec::resolution_m); check here that the field stays within the grid cap.
    const double res = params.get("sim.heightfield_m");
    const double points = (std::floor(t.size_x_m / res + 1e-9) + 1.0) *
                          (std::floor(t.size_y_m / res + 1e-9) + 1.0);
    if (!(points <= static_cast<double>(kMaxGridPoints))) {
      fail(size, f.path("size_m"),
           "field of " + format_number(t.size_x_m) + " x " + format_number(t.size_y_m) +
               " m at sim.heightfield_m = " + format_number(res) + " m needs more than " +
               std::to_string(kMaxGridPoints) + " grid points");
    }
    if (const YAML::Node* n = f.get("origin")) {
      const auto o = number_list<2>(*n, f.path("origin"), "[x, y] in metres");
      t.origin_x_m = o[0];
      t.origin_y_m = o[1];
    } else {
      t.origin_x_m = out.rover.x_m - 5.0;
      t.origin_y_m = out.rover.y_m - 0.5 * t.size_y_m;
    }
    const bool inside = out.rover.x_m >= t.origin_x_m && out.rover.x_m <= t.origin_x_m + t.size_x_m &&
                        out.rover.y_m >= t.origin_y_m && out.rover.y_m <= t.origin_y_m + t.size_y_m;
    if (!inside) {
      throw SchemaFailure{rover_line,
                          "rover: start (" + format_number(out.rover.x_m) + ", " +
                              format_number(out.rover.y_m) + ") is outside the terrain [" +
                              format_number(t.origin_x_m) + ", " +
                              format_number(t.origin_x_m + t.size_x_m) + "] x [" +
                              format_number(t.origin_y_m) + ", " +
                              format_number(t.origin_y_m + t.size_y_m) + "]"};
    }
    if (const YAML::Node* n = f.get("slope_deg")) {
      t.slope_deg = in_range(*n, f.path("slope_deg"), 0.0, 60.0);
    }
    if (const YAML::Node* n = f.get("slope_direction_deg")) {
      t.slope_direction_deg = finite_number(*n, f.path("slope_direction_deg"));
    }
    if (const YAML::Node* n = f.get("rocks")) {
      const Fields r(*n, f.path("rocks"));
      r.allow({"model", "k"});
      if (const YAML::Node* m = r.get("model")) {
        const std::string model = string_value(*m, r.path("model"));
        if (model != "golombek-rapp") {
          fail(*m, r.path("model"), "unknown rock model " + excerpt(model) + " (models: golombek-rapp)");
        }
      }
      const double k = in_range(r.require("k"), r.path("k"), 0.0, 0.5);
      t.rocks = GolombekRapp::from_k(k);
    }
    if (const YAML::Node* n = f.get("rock_list")) {
      const std::string p = f.path("rock_list");
      list(*n, p);
      for (std::size_t i = 0; i < n->size(); ++i) {
        const Fields r((*n)[i], index(p, i));
        r.allow({"x", "y", "diameter_m", "height_m", "shape"});
        Rock rock;
        rock.x_m = finite_number(r.require("x"), r.path("x"));
        rock.y_m = finite_number(r.require("y"), r.path("y"));
        rock.diameter_m = positive(r.require("diameter_m"), r.path("diameter_m"));
        rock.height_m = positive(r.require("height_m"), r.path("height_m"));
        if (const YAML::Node* s = r.get("shape")) {
          const std::string shape = string_value(*s, r.path("shape"));
          if (shape == "dome") {
            rock.shape = RockShape::dome;
          } else if (shape == "block") {
            rock.shape = RockShape::block;
          } else {
            fail(*s, r.path("shape"), "unknown rock shape " + excerpt(shape) + " (shapes: dome, block)");
          }
        }
        t.rock_list.push_back(rock);
      }
    }
    if (const YAML::Node* n = f.get("hills")) {
      const std::string p = f.path("hills");
      list(*n, p);
      for (std::size_t i = 0; i < n->size(); ++i) {
        const Fields h((*n)[i], index(p, i));
        h.allow({"x", "y", "radius_m", "height_m"});
        Hill hill;
        hill.x_m = finite_number(h.require("x"), h.path("x"));
        hill.y_m = finite_number(h.require("y"), h.path("y"));
        hill.radius_m = positive(h.require("radius_m"), h.path("radius_m"));
        hill.height_m = finite_number(h.require("height_m"), h.path("height_m"));
        t.hills.push_back(hill);
      }
    }
    if (const YAML::Node* n = f.get("soils")) {
      const std::string p = f.path("soils");
      list(*n, p);
      for (std::size_t i = 0; i < n->size(); ++i) {
        const Fields s((*n)[i], index(p, i));
        s.allow({"x", "y", "radius_m", "slip"});
        SoilPatch soil;
        soil.x_m = finite_number(s.require("x"), s.path("x"));
        soil.y_m = finite_number(s.require("y"), s.path("y"));
        soil.radius_m = positive(s.require("radius_m"), s.path("radius_m"));
        soil.slip = in_range(s.require("slip"), s.path("slip"), 0.0, 1.0);
        t.soils.push_back(soil);
      }
    }
  }

  void load_sol(const YAML::Node& node) {
    const Fields f(node, "sol");
    f.allow({"start", "tod_limit"});
    if (const YAML::Node* n = f.get("start")) out.sol.start_ms = time_of_day(*n, f.path("start"));
    if (const YAML::Node* n = f.get("tod_limit")) {
      const kernel::SolTimeMs limit = time_of_day(*n, f.path("tod_limit"));
      if (limit <= out.sol.start_ms) {
        fail(*n, f.path("tod_limit"),
             "time-of-day limit " + excerpt(n->Scalar()) + " is not after the start of the sol");
      }
      out.sol.tod_limit_ms = limit;
    }
  }

  SequencedCommand load_command(const Fields& f, bool realtime) {
    SequencedCommand c;
    c.line = line_of(f.node());
    const YAML::Node& cmd_node = f.require("cmd");
    c.cmd = string_value(cmd_node, f.path("cmd"));
    const std::string& cmd = c.cmd;
    const std::string_view extra = realtime ? "at_s" : "timeout_s";
    // Realtime commands act on receipt; a timeout means nothing for them.
    auto allow = [&](std::initializer_list<std::string_view> own) {
      std::vector<std::string_view> keys{"cmd", extra};
      keys.insert(keys.end(), own.begin(), own.end());
      for (const auto& kv : f.node()) {
        const std::string& key = kv.first.Scalar();
        if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
          std::string allowed;
          for (const std::string_view k : keys) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
          fail(kv.first, f.path(key),
               "unknown key for " + cmd + (realtime ? " (realtime)" : "") + " (allowed: " + allowed + ")");
        }
      }
    };
    if (realtime && cmd != "STOP_DRIVING" && cmd != "KEEPOUT" && cmd != "CLEAR_MOTION_ERROR" &&
        cmd != "SET_PARAM") {
      fail(cmd_node, f.path("cmd"),
           "command " + excerpt(cmd) +
               " cannot be real-time (real-time commands: STOP_DRIVING, KEEPOUT, "
               "CLEAR_MOTION_ERROR, SET_PARAM)");
    }
    if (cmd == "ARC") {
      allow({"length_m", "radius_m", "curvature_per_m", "mode"});
      ArcCommand a;
      a.length_m = finite_number(f.require("length_m"), f.path("length_m"));
      switch (f.one_of("radius_m", "curvature_per_m", /*neither_ok=*/true)) {
        case 0: {
          const YAML::Node& r = *f.get("radius_m");
          const double radius = finite_number(r, f.path("radius_m"));
          if (radius == 0.0) {
            fail(r, f.path("radius_m"),
                 "must not be 0 (a zero radius is a turn in place: use TURN_IN_PLACE)");
          }
          a.curvature_per_m = 1.0 / radius;
          break;
        }
        case 1: a.curvature_per_m = finite_number(*f.get("curvature_per_m"), f.path("curvature_per_m")); break;
        default: a.curvature_per_m = 0.0; break;
      }
      if (const YAML::Node* m = f.get("mode")) {
        a.mode = mode_value(*m, f.path("mode"), cmd, {"directed", "visodom", "guarded", "guarded_visodom"});
      }
      c.body = a;
    } else if (cmd == "TURN_IN_PLACE") {
      allow({"heading_deg", "by_deg"});
      TurnInPlaceCommand t;
      const int which = f.one_of("heading_deg", "by_deg");
      t.absolute = which == 0;
      const char* key = which == 0 ? "heading_deg" : "by_deg";
      t.angle_rad = deg_to_rad(finite_number(*f.get(key), f.path(key)));
      c.body = t;
    } else if (cmd == "STEER") {
      allow({"angles_deg"});
      SteerCommand s;
      const auto a = number_list<4>(f.require("angles_deg"), f.path("angles_deg"),
                                    "[lf, lr, rf, rr] in degrees");
      for (std::size_t i = 0; i < 4; ++i) {
        if (!(std::fabs(a[i]) <= 180.0)) {
          fail(f.require("angles_deg")[i], index(f.path("angles_deg"), i),
               "must be in [-180, 180], got " + format_number(a[i]));
        }
        s.angles_rad[i] = deg_to_rad(a[i]);
      }
      c.body = s;
    } else if (cmd == "GO_TO_WAYPOINT") {
      allow({"x", "y", "tolerance_m", "mode"});
      GoToWaypointCommand g;
      g.x_m = finite_number(f.require("x"), f.path("x"));
      g.y_m = finite_number(f.require("y"), f.path("y"));
      if (const YAML::Node* n = f.get("tolerance_m")) g.tolerance_m = positive(*n, f.path("tolerance_m"));
      if (const YAML::Node* m = f.get("mode")) {
        g.mode = mode_value(*m, f.path("mode"), cmd,
                            {"blind_goto", "visodom_goto", "autonav", "autonav_visodom"});
      }
      c.body = g;
    } else if (cmd == "TURN_TO_A_ROCK") {
      allow({"wedge_deg"});
      const YAML::Node& w = f.require("wedge_deg");
      const auto a = number_list<2>(w, f.path("wedge_deg"), "[min, max] in degrees");
      for (std::size_t i = 0; i < 2; ++i) {
        if (!(std::fabs(a[i]) <= 180.0)) {
          fail(w[i], index(f.path("wedge_deg"), i), "must be in [-180, 180], got " + format_number(a[i]));
        }
      }
      if (!(a[0] < a[1])) {
        fail(w, f.path("wedge_deg"),
             "min " + format_number(a[0]) + " must be less than max " + format_number(a[1]));
      }
      c.body = TurnToRockCommand{deg_to_rad(a[0]), deg_to_rad(a[1])};
    } else if (cmd == "STOP_DRIVING") {
      allow({});
      c.body = StopDrivingCommand{};
    } else if (cmd == "CAL_STEERING") {
      allow({});
      c.body = CalSteeringCommand{};
    } else if (cmd == "CLEAR_MOTION_ERROR") {
      allow({});
      c.body = ClearMotionErrorCommand{};
    } else if (cmd == "KEEPOUT") {
      allow({"add", "clear"});
      KeepoutCommand k;
      if (f.one_of("add", "clear") == 1) {
        if (!boolean(*f.get("clear"), f.path("clear"))) {
          fail(*f.get("clear"), f.path("clear"), "must be true (to keep zones, omit the command)");
        }
        k.clear = true;
      } else {
        const std::string p = f.path("add");
        const YAML::Node& zones = list(*f.get("add"), p);
        if (zones.size() == 0) fail(zones, p, "must hold at least one zone {x, y, radius_m}");
        for (std::size_t i = 0; i < zones.size(); ++i) {
          const Fields z(zones[i], index(p, i));
          z.allow({"x", "y", "radius_m"});
          kernel::Keepout zone;
          zone.x_m = finite_number(z.require("x"), z.path("x"));
          zone.y_m = finite_number(z.require("y"), z.path("y"));
          zone.radius_m = positive(z.require("radius_m"), z.path("radius_m"));
          k.add.push_back(zone);
        }
      }
      c.body = k;
    } else if (cmd == "SET_PARAM") {
      allow({"name", "value"});
      SetParamCommand s;
      const YAML::Node& name_node = f.require("name");
      s.name = string_value(name_node, f.path("name"));
      // Checked against the profile's ranges, independently of earlier overrides.
      platform::ParamSet scratch = params_for(to_platform(profile));
      s.value = param_value(f.require("value"), f.path("value"), s.name, name_node, f.path("name"),
                            scratch);
      c.body = s;
    } else if (cmd == "WAIT") {
      allow({"duration_s"});
      c.body = WaitCommand{positive(f.require("duration_s"), f.path("duration_s"))};
    } else {
      fail(cmd_node, f.path("cmd"),
           "unknown command " + excerpt(cmd) +
               " (commands: ARC, TURN_IN_PLACE, STEER, GO_TO_WAYPOINT, TURN_TO_A_ROCK, "
               "STOP_DRIVING, CAL_STEERING, KEEPOUT, CLEAR_MOTION_ERROR, SET_PARAM, WAIT)");
    }
    if (!realtime) {
      if (const YAML::Node* n = f.get("timeout_s")) c.timeout_s = positive(*n, f.path("timeout_s"));
    }
    return c;
  }

  FaultSpec load_fault(const Fields& f) {
    f.allow({"at_s", "at_step", "kind", "target", "duration_s", "magnitude"});
    FaultSpec s;
    s.line = line_of(f.node());
    const YAML::Node& kind_node = f.require("kind");
    const std::string kind = string_value(kind_node, f.path("kind"));
    const auto parsed = parse_fault_kind(kind);
    if (!parsed) {
      fail(kind_node, f.path("kind"),
           "unknown fault kind " + excerpt(kind) + " (kinds: " + join(kFaultKindNames) + ")");
    }
    s.kind = *parsed;
    if (f.one_of("at_s", "at_step") == 0) {
      s.at_s = non_negative(*f.get("at_s"), f.path("at_s"));
    } else {
      const YAML::Node& n = *f.get("at_step");
      const std::uint64_t step = unsigned_integer(n, f.path("at_step"), 1);
      if (step > std::numeric_limits<std::uint32_t>::max()) {
        fail(n, f.path("at_step"), "is too large (at most 4294967295)");
      }
      s.at_step = static_cast<std::uint32_t>(step);
    }
    if (const YAML::Node* n = f.get("target")) {
      s.target = string_value(*n, f.path("target"));
      check_target(s.kind, s.target, *n, f.path("target"));
    }
    if (const YAML::Node* n = f.get("duration_s")) s.duration_s = positive(*n, f.path("duration_s"));
    if (const YAML::Node* n = f.get("magnitude")) {
      switch (s.kind) {
        case FaultKind::imu_bias:
        case FaultKind::imu_spike: s.magnitude = finite_number(*n, f.path("magnitude")); break;
        case FaultKind::message_delay: s.magnitude = positive(*n, f.path("magnitude")); break;
        case FaultKind::motor_stall:
        case FaultKind::motor_overheat:
        case FaultKind::encoder_loss:
        case FaultKind::pot_bad:
        case FaultKind::imu_dropout:
        case FaultKind::camera_fail:
        case FaultKind::image_corrupt:
        case FaultKind::tables_corrupt:
        case FaultKind::idd_unstow:
        case FaultKind::contact_switch:
        case FaultKind::arb_rescind:
        case FaultKind::acm_not_ok:
        case FaultKind::sw_disable:
        case FaultKind::message_loss:
          fail(*n, f.path("magnitude"),
               "fault kind " + kind +
                   " takes no magnitude (only imu_bias [deg/s], imu_spike [deg], message_delay [s])");
      }
    }
    return s;
  }

  // "FROM->TO" with both ends objects of the message bus.
  static void check_route(const std::string& target, const YAML::Node& node, const std::string& path) {
    std::string objects;
    for (std::size_t i = 0; i < platform::kObjectCount; ++i) {
      objects += (objects.empty() ? "" : " ") + std::string(platform::name(static_cast<platform::ObjectId>(i)));
    }
    const std::size_t arrow = target.find("->");
    if (arrow == std::string::npos) {
      fail(node, path,
           "message route " + excerpt(target) + " is not FROM->TO (e.g. DRIVE->KRN; objects: " +
               objects + ")");
    }
    for (const std::string& end : {target.substr(0, arrow), target.substr(arrow + 2)}) {
      bool known = false;
      for (std::size_t i = 0; i < platform::kObjectCount; ++i) {
        known = known || platform::name(static_cast<platform::ObjectId>(i)) == end;
      }
      if (!known) {
        fail(node, path,
             "message route " + excerpt(target) + " names an unknown object " + excerpt(end) +
                 " (objects: " + objects + ")");
      }
    }
  }

  static void check_target(FaultKind kind, const std::string& target, const YAML::Node& node,
                           const std::string& path) {
    auto member = [&](auto const& names) {
      return std::find(names.begin(), names.end(), target) != names.end();
    };
    const std::string k(name(kind));
    switch (kind) {
      case FaultKind::motor_stall:
      case FaultKind::motor_overheat:
      case FaultKind::encoder_loss:
        if (!member(kMotorNames)) {
          fail(node, path, "unknown motor " + excerpt(target) + " (motors: " + join(kMotorNames) + ")");
        }
        return;
      case FaultKind::pot_bad:
        if (!target.starts_with("steer_") || !member(kMotorNames)) {
          fail(node, path,
               "pot_bad needs a steering motor, got " + excerpt(target) +
                   " (steer_lf, steer_lr, steer_rf, steer_rr)");
        }
        return;
      case FaultKind::camera_fail:
      case FaultKind::image_corrupt:
        if (!member(kCameraNames)) {
          fail(node, path, "unknown camera " + excerpt(target) + " (cameras: " + join(kCameraNames) + ")");
        }
        return;
      case FaultKind::message_loss:
      case FaultKind::message_delay:
        check_route(target, node, path);
        return;
      case FaultKind::imu_dropout:
      case FaultKind::imu_bias:
      case FaultKind::imu_spike:
      case FaultKind::tables_corrupt:
      case FaultKind::idd_unstow:
      case FaultKind::contact_switch:
      case FaultKind::arb_rescind:
      case FaultKind::acm_not_ok:
      case FaultKind::sw_disable:
        fail(node, path, "fault kind " + k + " takes no target");
    }
  }

  void load_expect(const YAML::Node& node, int line) {
    const Fields f(node, "expect");
    f.allow({"outcomes", "faults", "final_within_m", "hazard_contacts_max", "keepout_entries_max"});
    Expectation& e = out.expect;
    e.line = line;
    if (const YAML::Node* n = f.get("outcomes")) {
      const std::string p = f.path("outcomes");
      list(*n, p);
      if (n->size() != out.sequence.size()) {
        fail(*n, p,
             "lists " + std::to_string(n->size()) + " outcomes for " +
                 std::to_string(out.sequence.size()) + " sequence commands");
      }
      std::vector<std::string> outcomes;
      for (std::size_t i = 0; i < n->size(); ++i) {
        const std::string o = string_value((*n)[i], index(p, i));
        if (std::find(kOutcomeNames.begin(), kOutcomeNames.end(), o) == kOutcomeNames.end()) {
          fail((*n)[i], index(p, i), "unknown outcome " + excerpt(o) + " (outcomes: " + join(kOutcomeNames) + ")");
        }
        outcomes.push_back(o);
      }
      e.outcomes = std::move(outcomes);
    }
    if (const YAML::Node* n = f.get("faults")) {
      const std::string p = f.path("faults");
      list(*n, p);
      std::vector<std::string> faults;
      for (std::size_t i = 0; i < n->size(); ++i) {
        const std::string t = string_value((*n)[i], index(p, i));
        bool known = false;
        std::string all;
        for (std::size_t k = 0; k < kernel::kFaultTypeCount; ++k) {
          const std::string_view fault_name = kernel::name(static_cast<kernel::FaultType>(k));
          known = known || fault_name == t;
          all += (all.empty() ? "" : ", ") + std::string(fault_name);
        }
        if (!known) fail((*n)[i], index(p, i), "unknown Table 1 fault type " + excerpt(t) + " (types: " + all + ")");
        faults.push_back(t);
      }
      e.faults = std::move(faults);
    }
    if (const YAML::Node* n = f.get("final_within_m")) {
      const Fields w(*n, f.path("final_within_m"));
      w.allow({"x", "y", "radius_m"});
      e.final_within_m = FinalWithin{finite_number(w.require("x"), w.path("x")),
                                     finite_number(w.require("y"), w.path("y")),
                                     positive(w.require("radius_m"), w.path("radius_m"))};
    }
    if (const YAML::Node* n = f.get("hazard_contacts_max")) {
      e.hazard_contacts_max = unsigned_integer(*n, f.path("hazard_contacts_max"));
    }
    if (const YAML::Node* n = f.get("keepout_entries_max")) {
      e.keepout_entries_max = unsigned_integer(*n, f.path("keepout_entries_max"));
    }
  }
};

// ---- the text, before YAML ------------------------------------------------------------------

int line_at(std::string_view text, std::size_t offset) {
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

// Returns the offset of the first byte that makes this not a UTF-8 text file (a NUL or other C0
// control than tab/LF/CR, DEL is allowed, or invalid UTF-8), with what is wrong; npos if clean.
std::pair<std::size_t, std::string> first_binary_byte(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      if (c == 0) return {i, "a NUL byte"};
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') {
        std::array<char, 8> hex{};
        std::snprintf(hex.data(), hex.size(), "0x%02x", static_cast<unsigned>(c));
        return {i, std::string("control character ") + hex.data()};
      }
      ++i;
      continue;
    }
    std::size_t len = 0;
    std::uint32_t cp = 0;
    std::uint32_t min = 0;
    if ((c & 0xE0U) == 0xC0U) { len = 2; cp = c & 0x1FU; min = 0x80; }
    else if ((c & 0xF0U) == 0xE0U) { len = 3; cp = c & 0x0FU; min = 0x800; }
    else if ((c & 0xF8U) == 0xF0U) { len = 4; cp = c & 0x07U; min = 0x10000; }
    else { return {i, "invalid UTF-8"}; }
    if (i + len > text.size()) return {i, "invalid UTF-8"};
    for (std::size_t k = 1; k < len; ++k) {
      const auto cc = static_cast<unsigned char>(text[i + k]);
      if ((cc & 0xC0U) != 0x80U) return {i, "invalid UTF-8"};
      cp = (cp << 6U) | (cc & 0x3FU);
    }
    if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return {i, "invalid UTF-8"};
    i += len;
  }
  return {std::string_view::npos, {}};
}

}  // namespace

// ---- public ---------------------------------------------------------------------------------

std::string_view name(FaultKind kind) noexcept {
  const auto i = static_cast<std::size_t>(kind);
  return i < kFaultKindNames.size() ? kFaultKindNames[i] : std::string_view("?");
}

std::optional<FaultKind> parse_fault_kind(std::string_view text) noexcept {
  for (std::size_t i = 0; i < kFaultKindNames.size(); ++i) {
    if (kFaultKindNames[i] == text) return static_cast<FaultKind>(i);
  }
  return std::nullopt;
}

std::string ScenarioError::text() const {
  return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
}

tl::expected<Scenario, ScenarioError> parse_scenario(std::string_view text, const std::string& file) {
  // yaml-cpp marks an error at end of input one line past the last one; such a line is
  // reported as the file's last line.
  const int last_line =
      static_cast<int>(std::count(text.begin(), text.end(), '\n')) +
      (text.empty() || text.back() == '\n' ? 0 : 1);
  auto error = [&](int line, std::string message) {
    return tl::unexpected(
        ScenarioError{file, std::min(line, std::max(last_line, 1)), std::move(message)});
  };
  if (text.size() > kMaxFileBytes) {
    return error(0, "file is larger than " + std::to_string(kMaxFileBytes) +
                        " bytes; a scenario is a small text file");
  }
  if (const auto [offset, what] = first_binary_byte(text); offset != std::string_view::npos) {
    return error(line_at(text, offset), "not a text file: " + what + " at byte " +
                                            std::to_string(offset) + " (a scenario is UTF-8 YAML)");
  }
  try {
    const std::vector<YAML::Node> documents = YAML::LoadAll(std::string(text));
    if (documents.empty() || (documents.size() == 1 && documents[0].IsNull())) {
      return error(0, "empty file: no YAML document (a scenario is a mapping with name, terrain, "
                      "sequence, ...)");
    }
    if (documents.size() > 1) {
      return error(line_of(documents[1]),
                   "the file holds " + std::to_string(documents.size()) +
                       " YAML documents; a scenario is exactly one");
    }
    const YAML::Node& root = documents[0];
    if (!root.IsMap()) {
      return error(line_of(root), "the top level must be a mapping (name:, terrain:, sequence:, "
                                  "...), got " + describe(root));
    }
    Loader loader;
    loader.out.file = file;
    loader.load(root);
    return std::move(loader.out);
  } catch (const SchemaFailure& f) {
    return error(f.line, f.message);
  } catch (const YAML::Exception& e) {
    // e.msg is yaml-cpp's text without its own "yaml-cpp: error at line ..." prefix.
    return error(e.mark.line >= 0 ? e.mark.line + 1 : 0, "YAML syntax error: " + e.msg);
  } catch (const std::exception& e) {
    return error(0, std::string("cannot load: ") + e.what());
  }
}

tl::expected<Scenario, ScenarioError> load_scenario(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return tl::unexpected(ScenarioError{path, 0, "is a directory, not a scenario file"});
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) {
    return tl::unexpected(ScenarioError{path, 0, std::string("cannot open: ") + std::strerror(errno)});
  }
  std::string text;
  std::array<char, 65536> buffer{};
  bool too_large = false;
  for (;;) {
    const std::size_t n = std::fread(buffer.data(), 1, buffer.size(), f);
    text.append(buffer.data(), n);
    if (text.size() > kMaxFileBytes) {
      too_large = true;
      break;
    }
    if (n < buffer.size()) break;
  }
  const bool read_error = std::ferror(f) != 0;
  std::fclose(f);
  if (read_error) return tl::unexpected(ScenarioError{path, 0, "cannot read the file"});
  if (too_large) {
    return tl::unexpected(ScenarioError{path, 0,
                                        "file is larger than " + std::to_string(kMaxFileBytes) +
                                            " bytes; a scenario is a small text file"});
  }
  return parse_scenario(text, path);
}

std::string_view default_scenario_yaml() noexcept {
  return R"yaml(# The built-in default scenario: what `rover drive` runs with no SCENARIO.
# SPEC.md describes it as an autonomous 100 m drive across Viking-Lander-1-like terrain.
name: vl1-blind-100m
seed: 7                       # terrain and noise; --seed overrides
profile: spirit
params: {}
terrain:
  size_m: [130, 40]           # starts 5 m behind the rover, centred on it in y
  rocks: {model: golombek-rapp, k: 0.07}   # VL1-like rock abundance (Golombek & Rapp)
rover: {x: 0, y: 0, heading_deg: 0}
sol: {start: "11:00", tod_limit: "15:30"}
sequence:
  # NOTE: terrain assessment (stereo + GESTALT) does not exist yet, so the default drives with
  # path selection only (mode blind_goto) rather than autonav. Switch to `mode: autonav` when
  # the hazard-avoidance pipeline lands.
  - {cmd: GO_TO_WAYPOINT, x: 100, y: 0, tolerance_m: 1.0, mode: blind_goto, timeout_s: 20000}
faults: []
)yaml";
}

}  // namespace mer::sim
