// scenario.cpp — the scenario schema (SPEC.md "Scenario files"; scenario.hpp) over the generic
// strict YAML reader (yaml/strict_yaml.hpp): which keys each mapping has, their types and ranges,
// the closed sets of names, and what the values mean. The reader does the text checks, the YAML
// parse, the key bookkeeping and the typed accessors; a failure anywhere ends the load with an
// InputError (kind, line, key path, message).
#include "mer/sim/scenario.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include "mer/kernel/faults.hpp"
#include "mer/platform/math.hpp"
#include "mer/platform/messages.hpp"
#include "mer/platform/registry.hpp"
#include "mer/sim/scenario_bounds.hpp"
#include "mer/sim/sim_params.hpp"
#include "yaml/strict_yaml.hpp"

namespace mer::sim {

namespace {

using yaml::Mapping;
using yaml::Value;
using yaml::excerpt;
using yaml::format_number;
using Kind = InputErrorKind;

// ---- closed sets and their spellings ---------------------------------------------------------

template <typename Enum, std::size_t Count>
constexpr std::array<std::string_view, Count> names_of() {
  std::array<std::string_view, Count> out{};
  for (std::size_t i = 0; i < Count; ++i) out[i] = name(static_cast<Enum>(i));
  return out;
}

constexpr auto kCommandNames = names_of<CommandKind, kCommandKindCount>();
constexpr auto kFaultKindNames = names_of<FaultKind, kFaultKindCount>();
constexpr auto kOutcomeNames = names_of<CommandOutcome, kCommandOutcomeCount>();
constexpr auto kProfileNames = names_of<ProfileName, kProfileNameCount>();

constexpr auto kModeNames = names_of<kernel::DrivingMode, kernel::kDrivingModeCount>();

constexpr auto kFaultTypeNames = names_of<kernel::FaultType, kernel::kFaultTypeCount>();

platform::Profile to_platform(ProfileName p) {
  switch (p) {
    case ProfileName::spirit: return platform::Profile::spirit;
    case ProfileName::opportunity: return platform::Profile::opportunity;
  }
  return platform::Profile::spirit;
}

std::string bus_object_names() {
  std::string objects;
  for (std::size_t i = 0; i < platform::kObjectCount; ++i) {
    if (i != 0) objects += ' ';
    objects += platform::name(static_cast<platform::ObjectId>(i));
  }
  return objects;
}

bool is_bus_object(std::string_view end) {
  for (std::size_t i = 0; i < platform::kObjectCount; ++i) {
    if (platform::name(static_cast<platform::ObjectId>(i)) == end) return true;
  }
  return false;
}

// ---- values of the schema --------------------------------------------------------------------

// "HH:MM" or "HH:MM:SS" (hours 0-23; hours of 3600 s from local midnight).
kernel::SolTimeMs time_of_day(const Value& v) {
  const std::string what = R"(expected a local solar time "HH:MM" or "HH:MM:SS", got )";
  if (!v.is_scalar()) v.fail(Kind::wrong_type, what + v.describe());
  const std::string& t = v.scalar();
  std::array<int, 3> part{0, 0, 0};
  std::size_t parts = 0;
  std::size_t pos = 0;
  while (pos <= t.size() && parts < 3) {
    const std::size_t colon = t.find(':', pos);
    const std::string_view field =
        std::string_view(t).substr(pos, colon == std::string::npos ? std::string::npos : colon - pos);
    const bool hours = parts == 0;
    if (field.empty() || field.size() > 2 || (!hours && field.size() != 2) ||
        !std::all_of(field.begin(), field.end(), [](char c) { return c >= '0' && c <= '9'; })) {
      v.fail(Kind::wrong_type, what + v.describe());
    }
    static_cast<void>(std::from_chars(field.data(), field.data() + field.size(), part[parts]));
    ++parts;
    if (colon == std::string::npos) {
      pos = t.size() + 1;
      break;
    }
    pos = colon + 1;
  }
  if (parts < 2 || pos <= t.size()) v.fail(Kind::wrong_type, what + v.describe());
  if (part[0] > 23 || part[1] > 59 || part[2] > 59) {
    v.fail(Kind::out_of_range,
           "time " + excerpt(t) + " out of range (hours 00-23, minutes and seconds 00-59)");
  }
  return static_cast<kernel::SolTimeMs>((part[0] * 3600 + part[1] * 60 + part[2]) * 1000);
}

// `allowed` is the command's subset of the eight driving modes.
kernel::DrivingMode mode_value(const Value& v, std::string_view cmd,
                               std::initializer_list<std::string_view> allowed) {
  const auto mode = v.name_in<kernel::DrivingMode>("driving mode", kModeNames, [](std::string_view t) {
    return parse_by_name<kernel::DrivingMode, kernel::kDrivingModeCount>(t);
  });
  if (std::find(allowed.begin(), allowed.end(), name(mode)) == allowed.end()) {
    v.fail(Kind::not_allowed, "mode " + excerpt(name(mode)) + " is not allowed for " + std::string(cmd) +
                                  " (allowed: " + yaml::join(allowed) + ")");
  }
  return mode;
}

InputErrorKind input_error_kind(platform::ParamErrorKind k) {
  switch (k) {
    case platform::ParamErrorKind::unknown_name: return Kind::unknown_name;
    case platform::ParamErrorKind::not_finite: return Kind::non_finite;
    case platform::ParamErrorKind::out_of_range: return Kind::out_of_range;
    case platform::ParamErrorKind::not_integral:
    case platform::ParamErrorKind::not_a_flag: return Kind::wrong_type;
    case platform::ParamErrorKind::fixed_for_the_sol: return Kind::not_allowed;
  }
  return Kind::out_of_range;
}

// A parameter override `name: value`, checked against the registry for the profile.
double param_value(const Value& name_value, const Value& value, platform::ParamSet& params) {
  const std::string param = name_value.string();
  if (param_registry().find(param) == nullptr) {
    name_value.fail(Kind::unknown_name,
                    "unknown parameter " + excerpt(param) + " (see `rover params` for the list)");
  }
  double v = 0.0;
  if (value.is_scalar() && value.node().Tag() != "!" &&
      (value.scalar() == "true" || value.scalar() == "false")) {
    v = value.scalar() == "true" ? 1.0 : 0.0;  // flags may be written as booleans
  } else {
    v = value.finite();
  }
  if (auto err = params.set(param, v)) value.fail(input_error_kind(err->kind), err->message);
  return v;
}

// ---- bounds (scenario_bounds.hpp; the table in sim/README.md) ---------------------------------

namespace bounds = mer::sim::bounds;

double coordinate(const Value& v) { return v.in_range(-bounds::kSiteCoordinate_m, bounds::kSiteCoordinate_m); }

double positive_at_most(const Value& v, double max_value) {
  const double x = v.positive();
  if (!(x <= max_value)) {
    v.fail(Kind::out_of_range, "must be in (0, " + format_number(max_value) + "], got " + format_number(x));
  }
  return x;
}

double time_s(const Value& v) { return positive_at_most(v, bounds::kMaxTime_s); }

std::vector<Value> list_at_most(const Value& v, std::size_t max_items, std::string_view what) {
  if (v.node().IsSequence() && v.node().size() > max_items) {
    v.fail(Kind::out_of_range, "lists " + std::to_string(v.node().size()) + " " + std::string(what) +
                                   "; at most " + std::to_string(max_items) + " are allowed");
  }
  return v.list();
}

// {x, y, radius_m} and the extra keys of the kind of disc (hills, soils, keep-outs, the expected
// end point all have this shape).
struct Disc {
  double x_m = 0.0;
  double y_m = 0.0;
  double radius_m = 0.0;
};
Disc disc(const Mapping& m, std::initializer_list<std::string_view> extra = {}) {
  std::vector<std::string_view> keys = {"x", "y", "radius_m"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  m.allow(keys);
  return Disc{coordinate(m.require("x")), coordinate(m.require("y")),
              positive_at_most(m.require("radius_m"), bounds::kMaxRadius_m)};
}

// ---- the schema ------------------------------------------------------------------------------

struct Loader {
  platform::ParamSet params = params_for(platform::Profile::spirit);
  ProfileName profile = ProfileName::spirit;
  Scenario out;

  Scenario load(const Value& root) {
    const Mapping top = root.mapping();
    top.allow({"name", "seed", "profile", "params", "terrain", "rover", "sol", "sequence",
               "realtime", "faults", "expect", "campaign"});

    const Value name_value = top.require("name");
    out.name = name_value.string();
    if (out.name.empty()) name_value.fail(Kind::empty_value, "must not be empty");
    if (out.name.size() > bounds::kMaxNameBytes) {
      name_value.fail(Kind::out_of_range, "is " + std::to_string(out.name.size()) + " bytes long; at most " +
                                              std::to_string(bounds::kMaxNameBytes) + " are allowed");
    }
    if (const auto v = top.get("seed")) out.seed = v->unsigned_integer();
    if (const auto v = top.get("profile")) {
      profile = v->name_in<ProfileName>("profile", kProfileNames, [](std::string_view t) {
        return parse_by_name<ProfileName, kProfileNameCount>(t);
      });
    }
    out.profile = profile;
    params = params_for(to_platform(profile));
    if (const auto v = top.get("params")) load_params(v->mapping());
    if (const auto v = top.get("rover")) {
      load_rover(v->mapping());
      out.rover.line = top.key_line("rover");
    }
    load_terrain(top.require("terrain").mapping(), top.key_line("rover"));
    if (const auto v = top.get("sol")) load_sol(v->mapping());

    const Value sequence = top.require("sequence");
    static_cast<void>(list_at_most(sequence, bounds::kMaxCommands, "commands"));
    for (const Value& c : sequence.non_empty_list("at least one command")) {
      out.sequence.push_back(load_command(c.mapping(), false));
    }
    if (const auto v = top.get("realtime")) {
      for (const Value& item : list_at_most(*v, bounds::kMaxCommands, "real-time commands")) {
        const Mapping f = item.mapping();
        RealtimeCommand rt;
        rt.at_s = f.require("at_s").in_range(0.0, bounds::kMaxTime_s);
        rt.command = load_command(f, true);
        out.realtime.push_back(std::move(rt));
      }
    }
    if (const auto v = top.get("faults")) {
      for (const Value& item : list_at_most(*v, bounds::kMaxFaults, "faults")) {
        out.faults.push_back(load_fault(item.mapping()));
      }
    }
    if (const auto v = top.get("expect")) load_expect(v->mapping(), top.key_line("expect"));
    if (const auto v = top.get("campaign")) load_campaign(v->mapping(), top.key_line("campaign"));
    return std::move(out);
  }

  void load_params(const Mapping& m) {
    for (const auto& [key, value] : m.entries()) {
      out.params.push_back(ParamOverride{key.scalar(), param_value(key, value, params), key.line()});
    }
  }

  void load_rover(const Mapping& m) {
    m.allow({"x", "y", "heading_deg"});
    if (const auto v = m.get("x")) out.rover.x_m = coordinate(*v);
    if (const auto v = m.get("y")) out.rover.y_m = coordinate(*v);
    if (const auto v = m.get("heading_deg")) {
      out.rover.heading_rad = math::deg_to_rad(v->in_range(-bounds::kMaxHeading_deg, bounds::kMaxHeading_deg));
    }
  }

  void load_terrain(const Mapping& m, int rover_line) {
    m.allow({"size_m", "origin", "rocks", "rock_list", "hills", "slope_deg", "slope_direction_deg",
             "soils"});
    TerrainSpec& t = out.terrain;
    const Value size = m.require("size_m");
    const auto xy = size.numbers<2>("[x, y] in metres");
    for (std::size_t i = 0; i < 2; ++i) {
      if (!(xy[i] > 0.0)) {
        Value(size.node()[i], size.path() + "[" + std::to_string(i) + "]")
            .fail(Kind::out_of_range, "must be > 0, got " + format_number(xy[i]));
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
      size.fail(Kind::out_of_range,
                "field of " + format_number(t.size_x_m) + " x " + format_number(t.size_y_m) +
                    " m at sim.heightfield_m = " + format_number(res) + " m needs more than " +
                    std::to_string(kMaxGridPoints) + " grid points");
    }
    if (const auto v = m.get("origin")) {
      const auto o = v->numbers<2>("[x, y] in metres");
      for (std::size_t i = 0; i < 2; ++i) {
        static_cast<void>(coordinate(Value(v->node()[i], v->path() + "[" + std::to_string(i) + "]")));
      }
      t.origin_x_m = o[0];
      t.origin_y_m = o[1];
    } else {
      t.origin_x_m = out.rover.x_m - 5.0;
      t.origin_y_m = out.rover.y_m - 0.5 * t.size_y_m;
    }
    check_start_inside(t, rover_line);
    if (const auto v = m.get("slope_deg")) t.slope_deg = v->in_range(0.0, 60.0);
    if (const auto v = m.get("slope_direction_deg")) {
      t.slope_direction_deg = v->in_range(-bounds::kMaxHeading_deg, bounds::kMaxHeading_deg);
    }
    if (const auto v = m.get("rocks")) load_rock_model(v->mapping(), t);
    if (const auto v = m.get("rock_list")) {
      for (const Value& item : list_at_most(*v, bounds::kMaxRockList, "rocks")) {
        t.rock_list.push_back(load_rock(item.mapping()));
      }
    }
    if (const auto v = m.get("hills")) {
      for (const Value& item : list_at_most(*v, bounds::kMaxHills, "hills")) {
        const Mapping h = item.mapping();
        const Disc d = disc(h, {"height_m"});
        const double height = h.require("height_m").in_range(-bounds::kMaxHillHeight_m, bounds::kMaxHillHeight_m);
        t.hills.push_back(Hill{d.x_m, d.y_m, d.radius_m, height});
      }
    }
    if (const auto v = m.get("soils")) {
      for (const Value& item : list_at_most(*v, bounds::kMaxSoils, "soil patches")) {
        const Mapping s = item.mapping();
        const Disc d = disc(s, {"slip"});
        t.soils.push_back(SoilPatch{d.x_m, d.y_m, d.radius_m, s.require("slip").in_range(0.0, 1.0)});
      }
    }
  }

  void check_start_inside(const TerrainSpec& t, int rover_line) const {
    // The simulated rover needs its wheelbase on the field: the start must lie
    // kStartEdgeMargin_m inside every edge (so the field is at least twice that wide).
    const double margin = bounds::kStartEdgeMargin_m;
    const bool inside = out.rover.x_m >= t.origin_x_m + margin && out.rover.x_m <= t.origin_x_m + t.size_x_m - margin &&
                        out.rover.y_m >= t.origin_y_m + margin && out.rover.y_m <= t.origin_y_m + t.size_y_m - margin;
    if (!inside) {
      yaml::fail_at(Kind::inconsistent, rover_line, "rover",
                    "start (" + format_number(out.rover.x_m) + ", " + format_number(out.rover.y_m) +
                        ") is not " + format_number(margin) + " m inside the terrain [" +
                        format_number(t.origin_x_m) + ", " + format_number(t.origin_x_m + t.size_x_m) + "] x [" +
                        format_number(t.origin_y_m) + ", " + format_number(t.origin_y_m + t.size_y_m) + "]");
    }
  }

  static void load_rock_model(const Mapping& r, TerrainSpec& t) {
    r.allow({"model", "k"});
    if (const auto model = r.get("model")) {
      if (model->string() != "golombek-rapp") {
        model->fail(Kind::unknown_name,
                    "unknown rock model " + excerpt(model->string()) + " (models: golombek-rapp)");
      }
    }
    const Value k = r.require("k");
    t.rocks = GolombekRapp::from_k(k.in_range(0.0, 0.5));
    // The generator's bound (kMaxGeneratedRocks), checked here at the user's key: the mean count.
    const double mean = t.size_x_m * t.size_y_m * t.rocks.expected_count_at_least(t.rocks.d_min_m);
    const double allowed = 0.5 * static_cast<double>(kMaxGeneratedRocks);
    if (!(mean <= allowed)) {
      k.fail(Kind::out_of_range, "k = " + format_number(t.rocks.k) + " on a " + format_number(t.size_x_m) + " x " +
                                     format_number(t.size_y_m) + " m field means about " +
                                     format_number(std::round(mean)) + " generated rocks; at most " +
                                     format_number(allowed) + " are allowed (use a smaller field or k)");
    }
  }

  static Rock load_rock(const Mapping& r) {
    r.allow({"x", "y", "diameter_m", "height_m", "shape"});
    Rock rock;
    rock.x_m = coordinate(r.require("x"));
    rock.y_m = coordinate(r.require("y"));
    rock.diameter_m = positive_at_most(r.require("diameter_m"), bounds::kMaxRockDiameter_m);
    rock.height_m = positive_at_most(r.require("height_m"), bounds::kMaxRockHeight_m);
    if (const auto s = r.get("shape")) {
      static constexpr std::array<std::string_view, 2> kShapes = {"dome", "block"};
      rock.shape = s->name_in<RockShape>("rock shape", kShapes, [](std::string_view t) {
        return t == "dome"    ? std::optional(RockShape::dome)
               : t == "block" ? std::optional(RockShape::block)
                              : std::nullopt;
      });
    }
    return rock;
  }

  void load_sol(const Mapping& m) {
    m.allow({"start", "tod_limit"});
    if (const auto v = m.get("start")) out.sol.start_ms = time_of_day(*v);
    if (const auto v = m.get("tod_limit")) {
      const kernel::SolTimeMs limit = time_of_day(*v);
      if (limit <= out.sol.start_ms) {
        v->fail(Kind::inconsistent,
                "time-of-day limit " + excerpt(v->scalar()) + " is not after the start of the sol");
      }
      out.sol.tod_limit_ms = limit;
    }
  }

  [[nodiscard]] SequencedCommand load_command(const Mapping& f, bool realtime) const {
    SequencedCommand c;
    c.line = f.self().line();
    const Value cmd_value = f.require("cmd");
    const auto kind = cmd_value.name_in<CommandKind>("command", kCommandNames, [](std::string_view t) {
      return parse_by_name<CommandKind, kCommandKindCount>(t);
    });
    const std::string cmd(name(kind));
    if (realtime && !may_be_realtime(kind)) {
      cmd_value.fail(Kind::not_allowed,
                     "command " + excerpt(cmd) +
                         " cannot be real-time (real-time commands: STOP_DRIVING, KEEPOUT, "
                         "CLEAR_MOTION_ERROR, SET_PARAM)");
    }
    // The keys every command takes (realtime commands act on receipt: no timeout) and its own.
    const auto allow = [&](std::initializer_list<std::string_view> own) {
      std::vector<std::string_view> keys{"cmd", realtime ? "at_s" : "timeout_s"};
      keys.insert(keys.end(), own.begin(), own.end());
      f.allow(keys, cmd + (realtime ? " (realtime)" : ""));
    };
    switch (kind) {
      case CommandKind::arc:
        allow({"length_m", "radius_m", "curvature_per_m", "mode"});
        c.body = load_arc(f, cmd);
        break;
      case CommandKind::turn_in_place: {
        allow({"heading_deg", "by_deg"});
        TurnInPlaceCommand t;
        const int which = f.one_of("heading_deg", "by_deg");
        t.absolute = which == 0;
        const double limit = which == 0 ? bounds::kMaxHeading_deg : bounds::kMaxTurn_deg;
        t.angle_rad = math::deg_to_rad(f.get(which == 0 ? "heading_deg" : "by_deg")->in_range(-limit, limit));
        c.body = t;
        break;
      }
      case CommandKind::steer: {
        allow({"angles_deg"});
        SteerCommand st;
        const Value angles = f.require("angles_deg");
        const auto a = angles.numbers<4>("[lf, lr, rf, rr] in degrees");
        for (std::size_t i = 0; i < 4; ++i) st.angles_rad[i] = math::deg_to_rad(angle_within_180(angles, i, a[i]));
        c.body = st;
        break;
      }
      case CommandKind::go_to_waypoint:
        allow({"x", "y", "tolerance_m", "mode"});
        c.body = load_go_to_waypoint(f, cmd);
        break;
      case CommandKind::turn_to_a_rock:
        allow({"wedge_deg"});
        c.body = load_turn_to_rock(f);
        break;
      case CommandKind::stop_driving:
        allow({});
        c.body = StopDrivingCommand{};
        break;
      case CommandKind::cal_steering:
        allow({});
        c.body = CalSteeringCommand{};
        break;
      case CommandKind::clear_motion_error:
        allow({});
        c.body = ClearMotionErrorCommand{};
        break;
      case CommandKind::keepout:
        allow({"add", "clear"});
        c.body = load_keepout(f);
        break;
      case CommandKind::set_param:
        allow({"name", "value"});
        c.body = load_set_param(f);
        break;
      case CommandKind::wait:
        allow({"duration_s"});
        c.body = WaitCommand{time_s(f.require("duration_s"))};
        break;
    }
    if (!realtime) {
      if (const auto v = f.get("timeout_s")) c.timeout_s = v->in_range(bounds::kMinTimeout_s, bounds::kMaxTime_s);
    }
    return c;
  }

  static ArcCommand load_arc(const Mapping& f, const std::string& cmd) {
    ArcCommand a;
    a.length_m = f.require("length_m").in_range(-bounds::kMaxArcLength_m, bounds::kMaxArcLength_m);
    switch (f.one_of("radius_m", "curvature_per_m", /*neither_ok=*/true)) {
      case 0: {
        const Value r = *f.get("radius_m");
        const double radius = r.finite();
        if (radius == 0.0) {
          r.fail(Kind::out_of_range, "must not be 0 (a zero radius is a turn in place: use TURN_IN_PLACE)");
        }
        if (!(std::fabs(radius) >= 1.0 / bounds::kMaxCurvature_per_m)) {
          r.fail(Kind::out_of_range, "must be at least " + format_number(1.0 / bounds::kMaxCurvature_per_m) +
                                         " m in size, got " + format_number(radius));
        }
        a.curvature_per_m = 1.0 / radius;
        break;
      }
      case 1:
        a.curvature_per_m = f.get("curvature_per_m")->in_range(-bounds::kMaxCurvature_per_m, bounds::kMaxCurvature_per_m);
        break;
      default: a.curvature_per_m = 0.0; break;
    }
    if (const auto m = f.get("mode")) {
      a.mode = mode_value(*m, cmd, {"directed", "visodom", "guarded", "guarded_visodom"});
    }
    return a;
  }

  static GoToWaypointCommand load_go_to_waypoint(const Mapping& f, const std::string& cmd) {
    GoToWaypointCommand g;
    g.x_m = coordinate(f.require("x"));
    g.y_m = coordinate(f.require("y"));
    if (const auto v = f.get("tolerance_m")) g.tolerance_m = positive_at_most(*v, bounds::kMaxTolerance_m);
    if (const auto m = f.get("mode")) {
      g.mode = mode_value(*m, cmd, {"blind_goto", "visodom_goto", "autonav", "autonav_visodom"});
    }
    return g;
  }

  static TurnToRockCommand load_turn_to_rock(const Mapping& f) {
    const Value w = f.require("wedge_deg");
    const auto a = w.numbers<2>("[min, max] in degrees");
    for (std::size_t i = 0; i < 2; ++i) static_cast<void>(angle_within_180(w, i, a[i]));
    if (!(a[0] < a[1])) {
      w.fail(Kind::inconsistent, "min " + format_number(a[0]) + " must be less than max " + format_number(a[1]));
    }
    return TurnToRockCommand{math::deg_to_rad(a[0]), math::deg_to_rad(a[1])};
  }

  static KeepoutCommand load_keepout(const Mapping& f) {
    KeepoutCommand k;
    if (f.one_of("add", "clear") == 1) {
      const Value clear = *f.get("clear");
      if (!clear.boolean()) clear.fail(Kind::out_of_range, "must be true (to keep zones, omit the command)");
      k.clear = true;
      return k;
    }
    static_cast<void>(list_at_most(*f.get("add"), bounds::kMaxKeepoutZones, "zones"));
    for (const Value& zone : f.get("add")->non_empty_list("at least one zone {x, y, radius_m}")) {
      const Disc d = disc(zone.mapping());
      k.add.push_back(kernel::Keepout{d.x_m, d.y_m, d.radius_m});
    }
    return k;
  }

  [[nodiscard]] SetParamCommand load_set_param(const Mapping& f) const {
    SetParamCommand sp;
    const Value name_value = f.require("name");
    sp.name = name_value.string();
    // Checked against the profile's ranges, independently of earlier overrides.
    platform::ParamSet scratch = params_for(to_platform(profile));
    sp.value = param_value(name_value, f.require("value"), scratch);
    return sp;
  }

  // Item i of a list of angles, checked to lie in [-180, 180] degrees.
  static double angle_within_180(const Value& list, std::size_t i, double deg) {
    if (!(std::fabs(deg) <= 180.0)) {
      Value(list.node()[i], list.path() + "[" + std::to_string(i) + "]")
          .fail(Kind::out_of_range, "must be in [-180, 180], got " + format_number(deg));
    }
    return deg;
  }

  // A fault's magnitude within its kind's bounds; kinds without one refuse it.
  static double check_magnitude(FaultKind kind, const Value& v) {
    switch (kind) {
      case FaultKind::imu_bias: return v.in_range(-bounds::kMaxImuBias_deg_per_s, bounds::kMaxImuBias_deg_per_s);
      case FaultKind::imu_spike: return v.in_range(-bounds::kMaxImuSpike_deg, bounds::kMaxImuSpike_deg);
      case FaultKind::message_delay: return positive_at_most(v, bounds::kMaxMessageDelay_s);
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
        v.fail(Kind::not_allowed, "fault kind " + std::string(name(kind)) +
                                      " takes no magnitude (only imu_bias [deg/s], imu_spike [deg], message_delay [s])");
    }
    return 0.0;  // not reached: every case returns or fails
  }

  static FaultSpec load_fault(const Mapping& f) {
    f.allow({"at_s", "at_step", "kind", "target", "duration_s", "magnitude"});
    FaultSpec s;
    s.line = f.self().line();
    s.kind = f.require("kind").name_in<FaultKind>("fault kind", kFaultKindNames, parse_fault_kind);
    if (f.one_of("at_s", "at_step") == 0) {
      s.at_s = f.get("at_s")->in_range(0.0, bounds::kMaxTime_s);
    } else {
      const Value n = *f.get("at_step");
      const std::uint64_t step = n.unsigned_integer(1);
      if (step > std::numeric_limits<std::uint32_t>::max()) {
        n.fail(Kind::out_of_range, "is too large (at most 4294967295)");
      }
      s.at_step = static_cast<std::uint32_t>(step);
    }
    if (const auto v = f.get("target")) {
      s.target = v->string();
      check_target(s.kind, s.target, *v);
    }
    if (const auto v = f.get("duration_s")) s.duration_s = time_s(*v);
    if (const auto v = f.get("magnitude")) s.magnitude = check_magnitude(s.kind, *v);
    return s;
  }

  // A [lo, hi] range with lo <= hi, each end checked by `one`.
  template <typename F>
  static std::array<double, 2> range_of(const Value& v, F one) {
    const std::vector<Value> ends = v.list();
    if (ends.size() != 2) v.fail(Kind::wrong_type, "must be a range [lo, hi]");
    const std::array<double, 2> r{one(ends[0]), one(ends[1])};
    if (r[0] > r[1]) v.fail(Kind::inconsistent, "lo " + yaml::format_number(r[0]) + " > hi " + yaml::format_number(r[1]));
    return r;
  }

  static CampaignFaultKind load_campaign_kind(const Mapping& f) {
    f.allow({"kind", "targets", "duration_s", "magnitude"});
    CampaignFaultKind k;
    k.line = f.self().line();
    k.kind = f.require("kind").name_in<FaultKind>("fault kind", kFaultKindNames, parse_fault_kind);
    if (const auto v = f.get("targets")) {
      for (const Value& t : v->non_empty_list("at least one target")) {
        k.targets.push_back(t.string());
        check_target(k.kind, k.targets.back(), t);
      }
    }
    if (const auto v = f.get("duration_s")) k.duration_s = range_of(*v, [](const Value& e) { return time_s(e); });
    if (const auto v = f.get("magnitude")) {
      // The same bounds as a plain fault's magnitude (load_fault), on both ends.
      k.magnitude = range_of(*v, [&](const Value& e) { return check_magnitude(k.kind, e); });
    }
    return k;
  }

  void load_campaign(const Mapping& c, int line) {
    c.allow({"faults"});
    CampaignSpec spec;
    spec.line = line;
    if (const auto v = c.get("faults")) {
      const Mapping f = v->mapping();
      f.allow({"rate_per_hour", "window_s", "max_count", "kinds"});
      CampaignFaults cf;
      cf.line = c.key_line("faults");
      cf.rate_per_hour = f.require("rate_per_hour").in_range(0.0, 1.0e6);
      cf.window_s = range_of(f.require("window_s"), [](const Value& e) { return e.in_range(0.0, bounds::kMaxTime_s); });
      if (const auto m = f.get("max_count")) {
        const std::uint64_t n = m->unsigned_integer(1);
        if (n > bounds::kMaxFaults) m->fail(Kind::out_of_range, "is more than " + std::to_string(bounds::kMaxFaults));
        cf.max_count = static_cast<std::uint32_t>(n);
      }
      const Value kinds = f.require("kinds");
      static_cast<void>(list_at_most(kinds, bounds::kMaxFaults, "fault kinds"));
      for (const Value& k : kinds.non_empty_list("at least one fault kind")) {
        cf.kinds.push_back(load_campaign_kind(k.mapping()));
      }
      spec.faults = std::move(cf);
    }
    out.campaign = std::move(spec);
  }

  // "FROM->TO" with both ends objects of the message bus.
  static void check_route(const std::string& target, const Value& v) {
    const std::size_t arrow = target.find("->");
    if (arrow == std::string::npos) {
      v.fail(Kind::wrong_type, "message route " + excerpt(target) +
                                   " is not FROM->TO (e.g. DRIVE->KRN; objects: " + bus_object_names() + ")");
    }
    for (const std::string& end : {target.substr(0, arrow), target.substr(arrow + 2)}) {
      if (!is_bus_object(end)) {
        v.fail(Kind::unknown_name, "message route " + excerpt(target) + " names an unknown object " +
                                       excerpt(end) + " (objects: " + bus_object_names() + ")");
      }
    }
  }

  static void check_target(FaultKind kind, const std::string& target, const Value& v) {
    auto member = [&](const auto& names) {
      return std::find(names.begin(), names.end(), target) != names.end();
    };
    switch (kind) {
      case FaultKind::motor_stall:
      case FaultKind::motor_overheat:
      case FaultKind::encoder_loss:
        if (!member(kMotorNames)) {
          v.fail(Kind::unknown_name,
                 "unknown motor " + excerpt(target) + " (motors: " + yaml::join(kMotorNames) + ")");
        }
        return;
      case FaultKind::pot_bad:
        if (!target.starts_with("steer_") || !member(kMotorNames)) {
          v.fail(Kind::not_allowed, "pot_bad needs a steering motor, got " + excerpt(target) +
                                        " (steer_lf, steer_lr, steer_rf, steer_rr)");
        }
        return;
      case FaultKind::camera_fail:
      case FaultKind::image_corrupt:
        if (!member(kCameraNames)) {
          v.fail(Kind::unknown_name,
                 "unknown camera " + excerpt(target) + " (cameras: " + yaml::join(kCameraNames) + ")");
        }
        return;
      case FaultKind::message_loss:
      case FaultKind::message_delay: check_route(target, v); return;
      case FaultKind::imu_dropout:
      case FaultKind::imu_bias:
      case FaultKind::imu_spike:
      case FaultKind::tables_corrupt:
      case FaultKind::idd_unstow:
      case FaultKind::contact_switch:
      case FaultKind::arb_rescind:
      case FaultKind::acm_not_ok:
      case FaultKind::sw_disable:
        v.fail(Kind::not_allowed, "fault kind " + std::string(name(kind)) + " takes no target");
    }
  }

  void load_expect(const Mapping& f, int line) {
    f.allow({"outcomes", "faults", "final_within_m", "hazard_contacts_max", "keepout_entries_max"});
    Expectation& e = out.expect;
    e.line = line;
    if (const auto v = f.get("outcomes")) {
      const std::vector<Value> items = v->list();
      if (items.size() != out.sequence.size()) {
        v->fail(Kind::inconsistent, "lists " + std::to_string(items.size()) + " outcomes for " +
                                        std::to_string(out.sequence.size()) + " sequence commands");
      }
      std::vector<CommandOutcome> outcomes;
      outcomes.reserve(items.size());
      for (const Value& item : items) {
        outcomes.push_back(item.name_in<CommandOutcome>("outcome", kOutcomeNames, [](std::string_view t) {
          return parse_by_name<CommandOutcome, kCommandOutcomeCount>(t);
        }));
      }
      e.outcomes = std::move(outcomes);
    }
    if (const auto v = f.get("faults")) {
      std::vector<kernel::FaultType> faults;
      for (const Value& item : v->list()) {
        const std::string t = item.string();
        const auto type = parse_by_name<kernel::FaultType, kernel::kFaultTypeCount>(t);
        if (!type) {
          item.fail(Kind::unknown_name,
                    "unknown Table 1 fault type " + excerpt(t) + " (types: " + yaml::join(kFaultTypeNames) + ")");
        }
        faults.push_back(*type);
      }
      e.faults = std::move(faults);
    }
    if (const auto v = f.get("final_within_m")) {
      const Disc d = disc(v->mapping());
      e.final_within_m = FinalWithin{d.x_m, d.y_m, d.radius_m};
    }
    if (const auto v = f.get("hazard_contacts_max")) e.hazard_contacts_max = v->unsigned_integer();
    if (const auto v = f.get("keepout_entries_max")) e.keepout_entries_max = v->unsigned_integer();
  }
};

}  // namespace

// ---- public ---------------------------------------------------------------------------------

tl::expected<Scenario, ScenarioError> parse_scenario(std::string_view text, const std::string& file) {
  return yaml::read_document<Scenario>(text, file, [&](const Value& root) {
    Loader loader;
    loader.out.file = file;
    return loader.load(root);
  });
}

tl::expected<Scenario, ScenarioError> load_scenario(const std::string& path) {
  auto text = yaml::read_file(path);
  if (!text) return tl::unexpected(text.error());
  return parse_scenario(*text, path);
}

tl::expected<Scenario, ScenarioError> default_scenario() {
  return parse_scenario(default_scenario_yaml(), std::string(kDefaultScenarioFile));
}

namespace {

bool same_zone(const kernel::Keepout& a, const kernel::Keepout& b) {
  return a.x_m == b.x_m && a.y_m == b.y_m && a.radius_m == b.radius_m;
}

// A zone in force from from_s: merged into an equal zone already in force then.
void add_zone(std::vector<KeepoutInForce>& zones, const kernel::Keepout& k, double from_s) {
  const bool merged = std::any_of(zones.begin(), zones.end(), [&](const KeepoutInForce& z) {
    return same_zone(z.zone, k) && z.in_force_at(from_s);
  });
  if (!merged) zones.push_back(KeepoutInForce{k, from_s});
}

// Real-time commands in the order the runner uplinks them: by at_s, list order for equal times.
std::vector<const RealtimeCommand*> in_uplink_order(const std::vector<RealtimeCommand>& realtime) {
  std::vector<const RealtimeCommand*> out;
  out.reserve(realtime.size());
  for (const RealtimeCommand& r : realtime) out.push_back(&r);
  std::stable_sort(out.begin(), out.end(),
                   [](const RealtimeCommand* a, const RealtimeCommand* b) { return a->at_s < b->at_s; });
  return out;
}

}  // namespace

std::vector<KeepoutInForce> ground_keepouts(const Scenario& scenario) {
  std::vector<KeepoutInForce> zones;
  for (const SequencedCommand& c : scenario.sequence) {
    if (const auto* k = std::get_if<KeepoutCommand>(&c.body)) {
      for (const kernel::Keepout& zone : k->add) add_zone(zones, zone, 0.0);
    }
  }
  const std::size_t first_realtime = zones.size();
  for (const RealtimeCommand* r : in_uplink_order(scenario.realtime)) {
    const auto* k = std::get_if<KeepoutCommand>(&r->command.body);
    if (k == nullptr) continue;
    if (k->clear) {  // lifts the real-time zones in force (never a sequence zone)
      for (std::size_t i = first_realtime; i < zones.size(); ++i) {
        if (zones[i].in_force_at(r->at_s)) zones[i].until_s = r->at_s;
      }
    }
    for (const kernel::Keepout& zone : k->add) add_zone(zones, zone, r->at_s);
  }
  return zones;
}

}  // namespace mer::sim
