// tests/kernel/fuzz/kernel_fuzz.cpp — libFuzzer harness for the safety kernel (ctest label `fuzz`).
//
// The input bytes decode into a sequence of kernel events (format below): ground commands of every
// kind, proposals with goodness-map snapshots, 8 Hz samples, resource changes, subsystem reports,
// ticks and clock jumps. Numbers come from a table of awkward values (NaN with either sign and a
// payload, signalling NaN, ±inf, ±0, denormals, DBL_MIN/MAX, powers of two, the kernel's limits and
// the values just either side of them), from a grid of ordinary values, or as raw 8-byte doubles.
// Each event is stepped through the kernel and through the reference model the rapidcheck test
// uses (tests/kernel/property/reference_model.hpp, documented rules, as kernel_state_test.cpp), and
// after every step the oracle checks:
//   * the kernel's actions are the model's: next mode, completions, vetoes, the fault raised,
//     StopAllMotors, the admission and its grant (command, serial, primitive, step timeout), plus
//     the state the two share (pose, keep-outs, grant count, latched fault, active command);
//   * invariants that do not depend on the model: no admission outside Idle(command) or
//     Stationary(proposal), none while Latched or after a Motion error before CLEAR_MOTION_ERROR;
//     a Motion fault comes with StopAllMotors and leaves the kernel Latched; nothing non-finite is
//     admitted and no event carrying NaN/inf into a primitive leads to an admission; at most one
//     fault and one admission per step; the action list never overflows; every command id gets
//     exactly one completion (only the active command may be outstanding); ModeChanged matches;
//   * determinism: stepping the same (state, event) twice gives the same actions and mode;
//   * dissimilar observers, written here without the kernel's guards.hpp / gate.hpp (which the
//     reference model reuses, so a bug there would be shared by kernel and model): one-sided
//     checks that hold whatever the exact rounding at a boundary —
//       deadlines  an active command whose command timeout, step timeout or time-of-day window
//                  has passed (64-bit / modular arithmetic of our own) ends with a fault on the
//                  next sample, resource change, report, tick or (Stationary) proposal;
//       reactive   a sample with a clear breach (contact switch, motor fault bit, attitude
//                  invalid or non-finite or far off unit norm, tilt clearly beyond the limit,
//                  current or suspension beyond its limit or non-finite) while a command is
//                  active ends it with a Motion error and latches;
//       envelope   an admitted primitive is inside the documented bounds;
//       gate       the path of an admitted arc, sampled at 65 points from the exact arc formula,
//                  keeps the rover disc + margin out of every keep-out, and (terrain-assessment
//                  modes) crosses no cell of the proposal's map that is below the threshold,
//                  unknown (when unknown cells veto) or outside the map.
// A failure prints the event, the expected and observed step and what broke, then abort()s, so
// libFuzzer saves the input as a crash artifact (replay: `kernel_fuzz <artifact>`; with
// MER_FUZZ_TRACE=1 every event and step is printed).
//
// Input format (every read past the end yields zero bytes; decoding stops at the end):
//   byte 0                 bit 0: start with the "ready" preamble (every resource granted,
//                          tables ok, a nominal sample), sent through the oracle like any event;
//                          bit 1: the preamble's sample puts the rover at a pose of 3 numbers
//   then events, each:     op byte: kind = op & 7, clock = op >> 3
//     clock 0              no time passes
//     clock 1..24          clock advances clock × 125 ms (8 Hz cycles)
//     clock 25..27, 30     clock advances by a duration (see `duration`)
//     clock 28             time of day jumps to u8 × 125 ms before local midnight (both clocks
//                          advance by the same amount)
//     clock 29             jump to a deadline of the active command: next byte d, deadline
//                          d % 3 (step timeout, command timeout, time-of-day limit), offset
//                          (d / 3) % 3 - 1 ms; nothing happens when there is no such deadline
//     clock 31             both clocks set to raw u32 values (t_ms, tod_ms; tod may be ≥ a sol)
//     kind 0 command, 1 proposal, 2 sample, 3 resource, 4 report, 5 tick, 6 nominal sample,
//     kind 7 clock only (nothing is stepped)
// The seed corpus in corpus/ is written by make_corpus.sh, which documents the encoding by
// example.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "kernel_harness.hpp"
#include "observe.hpp"
#include "reference_model.hpp"

namespace mer::kernel::fuzz {
namespace {

using model::Expected;
using model::ReferenceModel;
using observe::completion_key;
using observe::describe;
using observe::finite_primitive;
using observe::observe;
using observe::Observed;
using observe::same_bits;
using observe::same_primitive;
using observe::to_model;
using observe::veto_key;

// The same model options as kernel_state_test.cpp: the documented rules.
constexpr model::Options kModelOptions = model::Options::documented();
constexpr std::size_t kMaxEvents = 512;

// ---- decoding -----------------------------------------------------------------------------------

class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  [[nodiscard]] bool done() const { return pos_ >= size_; }
  std::uint8_t u8() { return pos_ < size_ ? data_[pos_++] : std::uint8_t{0}; }
  std::uint16_t u16() {
    const auto lo = static_cast<std::uint16_t>(u8());
    return static_cast<std::uint16_t>(lo | static_cast<std::uint16_t>(u8() << 8U));
  }
  std::uint32_t u32() {
    const std::uint32_t lo = u16();
    return lo | (static_cast<std::uint32_t>(u16()) << 16U);
  }
  std::uint64_t u64() {
    const std::uint64_t lo = u32();
    return lo | (static_cast<std::uint64_t>(u32()) << 32U);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double deg(double d) { return d * kPi / 180.0; }

// Awkward numbers. Index = selector byte (see `number`).
const auto kNumbers = std::to_array<double>({
    0.0, -0.0, 1.0, -1.0, 0.5, -0.5, 0.1, -0.1,                          // 0..7
    0.2, 0.25, 1.3, 2.0, 3.0, 5.0, 10.0, 20.0,                           // 8..15
    100.0, -100.0, 1000.0, -1000.0, 1e6, 1.5, 0.05, 0.0375,              // 16..23
    kPi, -kPi, kPi / 2.0, 2.0 * kPi, deg(25.0), deg(30.0), deg(45.0), deg(60.0),  // 24..31
    deg(90.0), deg(360.0), -deg(30.0), std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0),
    1e-3, 1e-6, 1e-9,                                                    // 32..39
    1e-12, std::numeric_limits<double>::min(), std::numeric_limits<double>::denorm_min(),
    -std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min() / 4.0,
    std::numeric_limits<double>::max(), -std::numeric_limits<double>::max(), 1e308,  // 40..47
    -1e308, 2147483648.0, 4294967296.0, 9007199254740992.0, 9.2233720368547758e18, kInf, -kInf,
    std::numeric_limits<double>::quiet_NaN(),                           // 48..55
    -std::numeric_limits<double>::quiet_NaN(), std::bit_cast<double>(std::uint64_t{0x7ff0000000000001}),
    std::bit_cast<double>(std::uint64_t{0x7ff8dead0000beef}), 1.0 / 1000.0, 0.70710678118654757,
    0.86602540378443865, 1.3 + 0.1, 12.8,                                // 56..63
});
static_assert(std::tuple_size_v<decltype(kNumbers)> == 64);

// A double: selector < 64: kNumbers; < 0xF0: a grid of ordinary values, (s - 156) / 16 in
// [-5.75, 5.19]; 0xF0..0xF6 / 0xF7..0xFD: the double just above / below a kNumbers entry;
// 0xFE: a signed 16-bit fixed-point value / 1024; 0xFF: 8 raw bytes.
double number(Bytes& in) {
  const std::uint8_t s = in.u8();
  if (s < kNumbers.size()) return kNumbers[s];
  if (s < 0xF0) return (static_cast<double>(s) - 156.0) / 16.0;
  if (s <= 0xF6) return std::nextafter(kNumbers[in.u8() % kNumbers.size()], kInf);
  if (s <= 0xFD) return std::nextafter(kNumbers[in.u8() % kNumbers.size()], -kInf);
  if (s == 0xFE) return static_cast<double>(static_cast<std::int16_t>(in.u16())) / 1024.0;
  return std::bit_cast<double>(in.u64());
}

const auto kDurations = std::to_array<std::uint32_t>({
    1U,          124U,        125U,        1000U,       60'000U,     3'600'000U,  kSolLengthMs - 1U,
    kSolLengthMs, kSolLengthMs + 1U, 0x7FFF'FFFFU, 0x8000'0000U, 0x8000'0001U, 0xFFFF'FF83U, 0xFFFF'FFFFU,
});
static_assert(std::tuple_size_v<decltype(kDurations)> == 14);

// A duration in ms: 0; 1..0x7F × 125 ms; 0x80..0xEF: (s - 0x7F) × 10 s; 0xF0..0xFD: kDurations;
// 0xFE, 0xFF: 4 raw bytes.
std::uint32_t duration(Bytes& in) {
  const std::uint8_t s = in.u8();
  if (s == 0) return 0;
  if (s < 0x80) return static_cast<std::uint32_t>(s) * 125U;
  if (s < 0xF0) return static_cast<std::uint32_t>(s - 0x7F) * 10'000U;
  if (s <= 0xFD) return kDurations[static_cast<std::size_t>(s - 0xF0)];
  return in.u32();
}

DrivingMode driving_mode(Bytes& in) { return static_cast<DrivingMode>(in.u8() % kDrivingModeCount); }

// A parameter value: from the table, the range's ends, the default, a point inside the range,
// or just outside either end.
double param_value(Bytes& in, const ParamDesc& d) {
  switch (in.u8() % 7) {
    case 0: return number(in);
    case 1: return d.min;
    case 2: return d.max;
    case 3: return d.default_value;
    case 4: return d.min + (d.max - d.min) * static_cast<double>(in.u8()) / 255.0;
    case 5: return std::nextafter(d.min, -kInf);
    default: return std::nextafter(d.max, kInf);
  }
}

CommandBody command_body(Bytes& in) {
  switch (in.u8() % 11) {
    case 0: {
      const double k = number(in);
      const double len = number(in);
      return ArcCmd{k, len, driving_mode(in)};
    }
    case 1: return TurnInPlaceCmd{number(in)};
    case 2: {
      SteerCmd s;
      if ((in.u8() & 1U) != 0U) {
        for (double& a : s.angles_rad) a = number(in);
      } else {
        s.angles_rad.fill(number(in));
      }
      return s;
    }
    case 3: return CalSteeringCmd{};
    case 4: {
      const double x = number(in);
      const double y = number(in);
      const double tol = number(in);
      return GoToWaypointCmd{x, y, tol, driving_mode(in)};
    }
    case 5: {
      const double lo = number(in);
      return TurnToRockCmd{lo, number(in)};
    }
    case 6: return StopDrivingCmd{};
    case 7: return ClearMotionErrorCmd{};
    case 8: {
      Keepout z;
      z.x_m = number(in);
      z.y_m = number(in);
      z.radius_m = number(in);
      return KeepoutAddCmd{z};
    }
    case 9: return KeepoutClearCmd{};
    default: {
      SetParamsCmd c{KernelParams::defaults()};
      const int changes = in.u8() % 5;
      for (int i = 0; i < changes; ++i) {
        const ParamDesc& d = kParamTable[in.u8() % kParamCount];
        c.params.*(d.field) = param_value(in, d);
      }
      return c;
    }
  }
}

Primitive primitive(Bytes& in) {
  switch (in.u8() % 4) {
    case 0: {
      const double k = number(in);
      return Primitive::arc(k, number(in));
    }
    case 1: return Primitive::turn(number(in));
    case 2: {
      std::array<double, kSteerMotorCount> a{};
      for (double& x : a) x = number(in);
      return Primitive::steer(a);
    }
    default: return Primitive::cal_steering();
  }
}

GoodnessMap goodness_map(Bytes& in, const std::optional<Pose2>& pose) {
  const std::uint8_t m = in.u8();
  GoodnessMap map;
  switch (m % 5) {
    case 0: {  // a 12 m map of one goodness around the rover
      const Pose2 at = pose.value_or(Pose2{});
      const double x0 = std::isfinite(at.x_m) ? at.x_m - 6.0 : -6.0;
      const double y0 = std::isfinite(at.y_m) ? at.y_m - 6.0 : -6.0;
      map = testing::uniform_map(in.u8(), x0, y0);
      break;
    }
    case 1: map = testing::uniform_map(in.u8()); break;
    case 2: {  // a fuzzed header (cols/rows may be 0 or > 64: malformed)
      const double x0 = number(in);
      const double y0 = number(in);
      const double cell = number(in);
      const auto cols = static_cast<std::uint16_t>(in.u8() % 70);
      const auto rows = static_cast<std::uint16_t>(in.u8() % 70);
      const std::uint8_t g = in.u8();
      map.origin_x_m = x0;
      map.origin_y_m = y0;
      map.cell_m = cell;
      map.cols = cols;
      map.rows = rows;
      for (std::size_t r = 0; r < kMapMaxSide; ++r) {
        for (std::size_t c = 0; c < kMapMaxSide; ++c) map.set(r, c, g);
      }
      break;
    }
    case 3: {  // origin exactly at the rover, a fuzzed cell size and shape
      const Pose2 at = pose.value_or(Pose2{});
      map.origin_x_m = at.x_m;
      map.origin_y_m = at.y_m;
      map.cell_m = number(in);
      map.cols = static_cast<std::uint16_t>(in.u8() % 70);
      map.rows = static_cast<std::uint16_t>(in.u8() % 70);
      const std::uint8_t g = in.u8();
      for (std::size_t r = 0; r < kMapMaxSide; ++r) {
        for (std::size_t c = 0; c < kMapMaxSide; ++c) map.set(r, c, g);
      }
      break;
    }
    default: break;  // the empty default map: malformed (no cells)
  }
  const int patches = in.u8() % 8;
  for (int i = 0; i < patches; ++i) {
    const std::size_t r = in.u8() % kMapMaxSide;
    const std::size_t c = in.u8() % kMapMaxSide;
    const std::uint8_t op = in.u8();
    if (op == 0xFF) {
      map.forget(r, c);
    } else {
      map.set(r, c, op);
    }
  }
  return map;
}

SensorSample sample(Bytes& in, Pose2& last_pose) {
  const std::uint8_t f = in.u8();
  SensorSample x = testing::nominal_sample(last_pose);
  if ((f & 0x01U) != 0U) {
    switch (in.u8() % 4) {
      case 0: x.q_SB = testing::rolled(number(in)); break;
      case 1: x.q_SB = testing::pitched(number(in)); break;
      case 2: {
        const double roll = number(in);
        const Quaternion a = testing::rolled(roll);
        const Quaternion b = testing::pitched(number(in));
        x.q_SB = Quaternion{a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
                            a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
                            a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
                            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
        break;
      }
      default: {
        x.q_SB.w = number(in);
        x.q_SB.x = number(in);
        x.q_SB.y = number(in);
        x.q_SB.z = number(in);
        break;
      }
    }
  }
  if ((f & 0x02U) != 0U) x.attitude_valid = false;
  if ((f & 0x04U) != 0U) {
    x.rocker_rad = number(in);
    x.bogie_left_rad = number(in);
    x.bogie_right_rad = number(in);
  }
  if ((f & 0x08U) != 0U) {
    const std::uint8_t which = in.u8();
    if (which >= kMotorCount) {
      x.current_a.fill(number(in));
    } else {
      x.current_a[which] = number(in);
    }
  }
  if ((f & 0x10U) != 0U) x.motor_fault_bits = in.u16();
  if ((f & 0x20U) != 0U) x.contact_switch = true;
  if ((f & 0x40U) != 0U) {
    x.pose.x_m = number(in);
    x.pose.y_m = number(in);
    x.pose.heading_rad = number(in);
    last_pose = x.pose;
  }
  if ((f & 0x80U) != 0U) x.pose_valid = false;
  return x;
}

// ---- printing -----------------------------------------------------------------------------------

std::string show(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string show(const Primitive& p) {
  switch (p.kind) {
    case PrimitiveKind::arc: return "arc(k=" + show(p.curvature_per_m) + ", L=" + show(p.length_m) + ")";
    case PrimitiveKind::turn_in_place: return "turn(" + show(p.turn_rad) + ")";
    case PrimitiveKind::steer: {
      std::string s = "steer(";
      for (const double a : p.steer_rad) s += show(a) + " ";
      return s + ")";
    }
    case PrimitiveKind::cal_steering: return "cal_steering";
  }
  return "?";
}

std::string show(const Event& e) {
  std::ostringstream os;
  os.precision(17);
  os << "@(t=" << e.at.t_ms << ", tod=" << e.at.tod_ms << ") ";
  if (const auto* c = std::get_if<GroundCommand>(&e.body)) {
    os << "command #" << c->id << " body " << c->body.index() << " timeout=" << c->timeout_ms
       << (c->tod_limited ? " tod_limit=" + std::to_string(c->tod_limit_ms) : "");
    if (const auto* a = std::get_if<ArcCmd>(&c->body)) {
      os << " ARC(k=" << a->curvature_per_m << ", L=" << a->length_m << ", mode "
         << static_cast<int>(a->mode) << ")";
    } else if (const auto* t = std::get_if<TurnInPlaceCmd>(&c->body)) {
      os << " TURN(" << t->turn_rad << ")";
    } else if (const auto* g = std::get_if<GoToWaypointCmd>(&c->body)) {
      os << " GOTO(" << g->x_m << ", " << g->y_m << ", tol " << g->tolerance_m << ", mode "
         << static_cast<int>(g->mode) << ")";
    } else if (const auto* k = std::get_if<KeepoutAddCmd>(&c->body)) {
      os << " KEEPOUT(" << k->zone.x_m << ", " << k->zone.y_m << ", r " << k->zone.radius_m << ")";
    }
  } else if (const auto* p = std::get_if<Proposal>(&e.body)) {
    os << "proposal " << show(p->primitive) << " map{origin " << p->map.origin_x_m << ", "
       << p->map.origin_y_m << " cell " << p->map.cell_m << " " << p->map.cols << "x" << p->map.rows
       << "}";
  } else if (const auto* x = std::get_if<SensorSample>(&e.body)) {
    os << "sample q=(" << x->q_SB.w << ", " << x->q_SB.x << ", " << x->q_SB.y << ", " << x->q_SB.z
       << ")" << (x->attitude_valid ? "" : " attitude-invalid") << " susp=(" << x->rocker_rad << ", "
       << x->bogie_left_rad << ", " << x->bogie_right_rad << ") I=(";
    for (const double a : x->current_a) os << a << " ";
    os << ") bits=" << x->motor_fault_bits << (x->contact_switch ? " CONTACT" : "") << " pose=("
       << x->pose.x_m << ", " << x->pose.y_m << ", " << x->pose.heading_rad << ")"
       << (x->pose_valid ? "" : " pose-invalid");
  } else if (const auto* r = std::get_if<ResourceChange>(&e.body)) {
    os << "resource " << static_cast<int>(r->resource) << "=" << r->value;
  } else if (const auto* s = std::get_if<SubsystemReport>(&e.body)) {
    os << "report " << static_cast<int>(s->report);
  } else {
    os << "tick";
  }
  return os.str();
}

// ---- the oracle ---------------------------------------------------------------------------------

template <class T, class K>
bool same_multiset(std::vector<T> a, std::vector<T> b, K key) {
  const auto less = [&key](const T& x, const T& y) { return key(x) < key(y); };
  std::sort(a.begin(), a.end(), less);
  std::sort(b.begin(), b.end(), less);
  return std::equal(a.begin(), a.end(), b.begin(), b.end(),
                    [&key](const T& x, const T& y) { return key(x) == key(y); });
}

// A fingerprint of one step's outcome, for the determinism check.
std::string fingerprint(const StepResult& r) {
  const Observed o = observe(r.actions);
  std::string s = describe(o, mode_id(r.state.mode));
  s += " n=" + std::to_string(r.actions.size()) + " g=" + std::to_string(r.state.grants);
  return s;
}

// Does the event carry a non-finite number into what could be admitted?
bool carries_nonfinite(const Event& e, const ReferenceModel& before) {
  if (const auto* c = std::get_if<GroundCommand>(&e.body)) {
    const CommandBody& b = c->body;
    if (const auto* a = std::get_if<ArcCmd>(&b)) return !std::isfinite(a->curvature_per_m) || !std::isfinite(a->length_m);
    if (const auto* t = std::get_if<TurnInPlaceCmd>(&b)) return !std::isfinite(t->turn_rad);
    if (const auto* s = std::get_if<SteerCmd>(&b)) {
      return std::any_of(s->angles_rad.begin(), s->angles_rad.end(), [](double v) { return !std::isfinite(v); });
    }
    return false;
  }
  if (const auto* p = std::get_if<Proposal>(&e.body)) {
    if (!finite_primitive(p->primitive)) return true;
    const bool uses_map = before.mode == model::Mode::stationary && traits(before.driving_mode).terrain_assessment;
    return uses_map && (!std::isfinite(p->map.origin_x_m) || !std::isfinite(p->map.origin_y_m) ||
                        !std::isfinite(p->map.cell_m));
  }
  return false;
}

// ---- dissimilar observers (no guards.hpp, no gate.hpp) -----------------------------------------

const ActiveCommand* active_command(const KernelState& k) {
  if (const auto* s = std::get_if<Stationary>(&k.mode)) return &s->cmd;
  if (const auto* m = std::get_if<Moving>(&k.mode)) return &m->cmd;
  return nullptr;
}

// now - start on a 2^32 ms clock, in 64-bit arithmetic.
std::uint64_t elapsed_ms(std::uint32_t now, std::uint32_t start) {
  return (std::uint64_t{now} + (std::uint64_t{1} << 32U) - std::uint64_t{start}) & 0xFFFF'FFFFULL;
}

// Is `now` inside the time-of-day window [start, limit) (which may cross midnight)? Written as
// "distance past start < length of the window", both mod one sol. true (no claim) when start or
// limit is not a time of day: such a command never starts.
bool in_tod_window(std::uint32_t now, std::uint32_t start, std::uint32_t limit) {
  if (start >= kSolLengthMs || limit >= kSolLengthMs) return true;
  if (now >= kSolLengthMs) return false;
  const std::uint64_t past = (std::uint64_t{now} + kSolLengthMs - start) % kSolLengthMs;
  const std::uint64_t length = (std::uint64_t{limit} + kSolLengthMs - start) % kSolLengthMs;
  return past < length;
}

// A point of the rover centre's path `s` metres along an arc of curvature k from `p` (exact arc,
// written with sinc / versine so that k → 0 is the straight line).
Pose2 along(const Pose2& p, double k, double s) {
  const double phi = k * s;
  const double sinc = phi != 0.0 ? std::sin(phi) / phi : 1.0;
  const double half = std::sin(phi / 2.0);
  const double vers = phi != 0.0 ? 2.0 * half * half / phi : 0.0;  // (1 - cos φ) / φ
  const double c = std::cos(p.heading_rad);
  const double sn = std::sin(p.heading_rad);
  return Pose2{p.x_m + s * (c * sinc - sn * vers), p.y_m + s * (sn * sinc + c * vers), 0.0};
}

// 65 points of the centre's path for an admitted primitive (just the start when it stays put).
std::vector<Pose2> path_points(const Pose2& start, const Primitive& p) {
  std::vector<Pose2> pts;
  if (p.kind != PrimitiveKind::arc || p.length_m == 0.0) {
    pts.push_back(start);
    return pts;
  }
  constexpr int kSegments = 64;
  for (int i = 0; i <= kSegments; ++i) {
    pts.push_back(along(start, p.curvature_per_m, p.length_m * static_cast<double>(i) / kSegments));
  }
  return pts;
}

// The documented header rule of gate.hpp: finite origin, 0 < cell ≤ 10 m, 1 ≤ rows, cols ≤ 64.
bool header_ok(const GoodnessMap& m) {
  return std::isfinite(m.origin_x_m) && std::isfinite(m.origin_y_m) && m.cell_m > 0.0 &&
         m.cell_m <= 10.0 && m.cols >= 1 && m.cols <= kMapMaxSide && m.rows >= 1 && m.rows <= kMapMaxSide;
}

// MER_FUZZ_TRACE=1 prints every event and the kernel's step (to replay an input by hand).
bool trace() {
  static const bool on = std::getenv("MER_FUZZ_TRACE") != nullptr;
  return on;
}

class Run {
 public:
  Run()
      : state_(*initial_state(KernelParams::defaults())),
        model_(*ReferenceModel::make(KernelParams::defaults(), kModelOptions)) {}

  std::optional<Pose2> pose() const { return state_.pose; }
  CommandId next_id() { return next_id_++; }

  // Clock op 29: the advance (ms) that lands `offset` ms from a deadline of the active command;
  // 0 when there is no such deadline or it has already passed.
  std::uint32_t to_deadline(std::uint8_t d, Stamp now) const {
    const ActiveCommand* cmd = active_command(state_);
    const auto* mv = std::get_if<Moving>(&state_.mode);
    const std::int64_t offset = static_cast<std::int64_t>((d / 3U) % 3U) - 1;
    std::optional<std::uint64_t> delta;
    switch (d % 3U) {
      case 0:
        if (mv != nullptr) delta = elapsed_ms(mv->step_started_ms + mv->step_timeout_ms, now.t_ms);
        break;
      case 1:
        if (cmd != nullptr && cmd->timeout_ms > 0U) delta = elapsed_ms(cmd->started_ms + cmd->timeout_ms, now.t_ms);
        break;
      default:
        if (cmd != nullptr && cmd->tod_limited && cmd->tod_limit_ms < kSolLengthMs && now.tod_ms < kSolLengthMs) {
          delta = (std::uint64_t{cmd->tod_limit_ms} + kSolLengthMs - now.tod_ms) % kSolLengthMs;
        }
        break;
    }
    if (!delta) return 0;
    const std::int64_t to = static_cast<std::int64_t>(*delta) + offset;
    return to < 0 || to >= (std::int64_t{1} << 31) ? 0U : static_cast<std::uint32_t>(to);
  }

  void exchange(const Event& ev) {
    events_ += 1;
    const ReferenceModel before_model = model_;
    const Expected exp = model_.on(ev);

    const KernelState pre = state_;
    const ModeId before = mode_id(state_.mode);
    const auto* cmd = std::get_if<GroundCommand>(&ev.body);
    if (cmd != nullptr) outstanding_.insert(cmd->id);
    const StepResult r = step(state_, ev);
    const StepResult again = step(state_, ev);
    const ActionList& actions = r.actions;
    const ModeId after = mode_id(r.state.mode);
    const Observed obs = observe(actions);
    state_ = r.state;

    broken_.clear();
    require(fingerprint(r) == fingerprint(again), "the same (state, event) stepped twice gave different results");

    // ---- invariants (independent of the model)
    require(!actions.overflowed() && actions.size() <= kMaxActions, "the action list overflowed");
    require(obs.faults.size() <= 1, "more than one fault raised in one step");
    require(obs.admits.size() <= 1, "more than one admission in one step");
    for (const FaultRaised& f : obs.faults) {
      require(f.cls == class_of(f.type), "FaultRaised carries the wrong class");
      if (f.cls == FaultClass::motion) {
        require(obs.stops > 0, "a Motion fault without StopAllMotors in the same step");
        require(after == ModeId::latched, "a Motion fault did not leave the kernel Latched");
        motion_uncleared_ = true;
      }
    }
    if (!obs.admits.empty()) {
      const MotionGrant& g = obs.admits.front().grant;
      const bool from_idle = before == ModeId::idle && cmd != nullptr;
      const bool from_proposal = before == ModeId::stationary && std::holds_alternative<Proposal>(ev.body);
      require(from_idle || from_proposal, "motion admitted outside Idle(command) / Stationary(proposal)");
      require(before != ModeId::latched && before != ModeId::moving, "motion admitted while Latched or Moving");
      require(!motion_uncleared_, "motion admitted after a Motion error before CLEAR_MOTION_ERROR");
      require(after == ModeId::moving, "an admission did not leave the kernel Moving");
      require(finite_primitive(g.primitive()), "a non-finite primitive was admitted");
      require(!carries_nonfinite(ev, before_model), "an event carrying NaN/inf led to an admission");
    }
    if (before == ModeId::latched && after != ModeId::latched) {
      require(cmd != nullptr && std::holds_alternative<ClearMotionErrorCmd>(cmd->body),
              "the latch was left without CLEAR_MOTION_ERROR");
    }
    for (const Completion& c : obs.completions) {
      require(outstanding_.erase(c.command) == 1, "a completion for an id that is not outstanding");
      const bool consistent =
          (c.outcome == Outcome::success && !c.fault && !c.veto) ||
          (c.outcome == Outcome::vetoed && !c.fault && c.veto) ||
          (c.outcome == Outcome::goal_error && c.fault && class_of(*c.fault) == FaultClass::goal && !c.veto) ||
          (c.outcome == Outcome::motion_error && c.fault && class_of(*c.fault) == FaultClass::motion && !c.veto);
      require(consistent, "a completion's outcome, fault and veto disagree");
      if (cmd != nullptr && c.command == cmd->id && std::holds_alternative<ClearMotionErrorCmd>(cmd->body) &&
          c.outcome == Outcome::success) {
        motion_uncleared_ = false;
      }
    }
    {
      std::optional<CommandId> active;
      if (const auto* s = std::get_if<Stationary>(&r.state.mode)) active = s->cmd.id;
      if (const auto* mv = std::get_if<Moving>(&r.state.mode)) active = mv->cmd.id;
      const bool only_active = outstanding_.empty() ||
                               (outstanding_.size() == 1 && active && *outstanding_.begin() == *active);
      require(only_active, "a command other than the active one is left without its completion");
    }
    if (cmd != nullptr && std::holds_alternative<StopDrivingCmd>(cmd->body)) {
      require(obs.stops > 0, "STOP_DRIVING did not stop the motors");
      require(after == ModeId::idle || after == ModeId::latched, "a command is still active after STOP_DRIVING");
    }
    {
      const bool changed = before != after;
      const bool reported = obs.mode_changes.size() == 1 && obs.mode_changes.front().from == before &&
                            obs.mode_changes.front().to == after;
      require(changed ? reported : obs.mode_changes.empty(), "ModeChanged does not match the mode change");
    }

    observe_dissimilar(pre, ev, obs, after);

    // ---- refinement: the kernel does what the model says
    require(to_model(after) == exp.next, "next mode differs from the model");
    require(exp.stopped == (obs.stops > 0), "StopAllMotors differs from the model");
    require(exp.fault.has_value() == !obs.faults.empty() && (!exp.fault || obs.faults.front().type == *exp.fault),
            "the fault raised differs from the model");
    require(same_multiset(obs.completions, exp.completions, [](const Completion& c) { return completion_key(c); }),
            "completions differ from the model");
    require(same_multiset(obs.vetoes, exp.vetoes, [](const Veto& v) { return veto_key(v); }),
            "vetoes differ from the model");
    require(exp.admitted.has_value() == !obs.admits.empty(), "admission differs from the model");
    if (exp.admitted && !obs.admits.empty()) {
      const MotionGrant& g = obs.admits.front().grant;
      require(g.command() == exp.admitted->command, "grant: command id differs from the model");
      require(g.serial() == exp.admitted->serial, "grant: serial differs from the model");
      require(same_primitive(g.primitive(), exp.admitted->primitive), "grant: primitive differs from the model");
      require(g.step_timeout_ms() == exp.admitted->step_timeout_ms, "grant: step timeout differs from the model");
    }
    require(r.state.keepout_count == model_.keepout_count, "keep-out count differs from the model");
    require(r.state.pose.has_value() == model_.pose_known &&
                (!model_.pose_known || (same_bits(r.state.pose->x_m, model_.pose.x_m) &&
                                        same_bits(r.state.pose->y_m, model_.pose.y_m) &&
                                        same_bits(r.state.pose->heading_rad, model_.pose.heading_rad))),
            "pose differs from the model");
    require(r.state.grants == model_.grants, "grant count differs from the model");
    if (const auto* l = std::get_if<Latched>(&r.state.mode); l != nullptr && model_.mode == model::Mode::latched) {
      require(l->fault == model_.latched_fault, "latched fault differs from the model");
    }
    if (const auto* s = std::get_if<Stationary>(&r.state.mode); s != nullptr && model_.active()) {
      require(s->cmd.id == model_.cmd_id, "active command differs from the model");
    }
    if (const auto* mv = std::get_if<Moving>(&r.state.mode); mv != nullptr && model_.active()) {
      require(mv->cmd.id == model_.cmd_id, "active command differs from the model");
    }

    if (trace()) {
      std::fprintf(stderr, "%4zu %-10s %s\n     -> %s\n", events_, std::string(name(before)).c_str(),
                   show(ev).c_str(), describe(obs, after).c_str());
    }
    if (!broken_.empty()) {
      std::fprintf(stderr, "\n==== kernel_fuzz: oracle failure at event %zu\n  event:    %s\n  before:   %s\n",
                   events_, show(ev).c_str(), std::string(name(before)).c_str());
      std::fprintf(stderr, "  expected: %s\n  observed: %s\n", model::describe(exp).c_str(),
                   describe(obs, after).c_str());
      for (const std::string& b : broken_) std::fprintf(stderr, "  broken:   %s\n", b.c_str());
      std::abort();
    }
  }

 private:
  void require(bool ok, const char* what) {
    if (!ok) broken_.emplace_back(what);
  }

  static bool ended_with_fault(const Observed& obs, CommandId id, bool motion) {
    return std::any_of(obs.completions.begin(), obs.completions.end(), [&](const Completion& c) {
      return c.command == id && (c.outcome == Outcome::motion_error || (!motion && c.outcome == Outcome::goal_error));
    });
  }

  // The one-sided checks described at the top of this file.
  void observe_dissimilar(const KernelState& pre, const Event& ev, const Observed& obs, ModeId after) {
    const Limits& l = pre.limits;
    const ActiveCommand* active = active_command(pre);
    const auto* moving = std::get_if<Moving>(&pre.mode);
    const bool stationary = std::holds_alternative<Stationary>(pre.mode);
    const bool timing_event = std::holds_alternative<SensorSample>(ev.body) ||
                              std::holds_alternative<ResourceChange>(ev.body) ||
                              std::holds_alternative<SubsystemReport>(ev.body) ||
                              std::holds_alternative<Tick>(ev.body) ||
                              (stationary && std::holds_alternative<Proposal>(ev.body));
    if (active != nullptr && timing_event) {
      const bool cmd_timeout = active->timeout_ms > 0U && elapsed_ms(ev.at.t_ms, active->started_ms) >= active->timeout_ms;
      const bool step_timeout = moving != nullptr &&
                                elapsed_ms(ev.at.t_ms, moving->step_started_ms) >= moving->step_timeout_ms;
      const bool tod = active->tod_limited && !in_tod_window(ev.at.tod_ms, active->tod_start_ms, active->tod_limit_ms);
      if (cmd_timeout || step_timeout || tod) {
        require(ended_with_fault(obs, active->id, false),
                "[dissimilar] a deadline passed (command timeout, step timeout or time of day) but the active command did not end with a fault");
      }
    }
    if (const auto* x = std::get_if<SensorSample>(&ev.body); x != nullptr && active != nullptr) {
      bool breach = x->contact_switch || x->motor_fault_bits != 0U || !x->attitude_valid;
      for (std::size_t i = 0; i < kMotorCount; ++i) {
        const double limit = i < kDriveMotorCount ? l.drive_current_limit_a : l.steer_current_limit_a;
        breach = breach || !(std::fabs(x->current_a[i]) <= limit);
      }
      breach = breach || !(std::fabs(x->rocker_rad) <= l.rocker_limit_rad) ||
               !(std::fabs(x->bogie_left_rad) <= l.bogie_limit_rad) || !(std::fabs(x->bogie_right_rad) <= l.bogie_limit_rad);
      const Quaternion& q = x->q_SB;
      if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z)) {
        breach = true;
      } else {
        const double n = q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z;
        const bool norm_off = !std::isfinite(n) || std::fabs(n - 1.0) > l.attitude_norm_tol * (1.0 + 1e-6) + 1e-12;
        const bool tilted = n > 0.0 && std::isfinite(n) &&
                            (q.w * q.w - q.x * q.x - q.y * q.y + q.z * q.z) / n < l.cos_tilt_limit - 1e-9;
        breach = breach || norm_off || tilted;
      }
      if (breach) {
        require(ended_with_fault(obs, active->id, true) && after == ModeId::latched,
                "[dissimilar] a clear reactive breach while a command ran did not end it with a latched Motion error");
      }
    }
    if (obs.admits.empty()) return;
    const Primitive& p = obs.admits.front().grant.primitive();
    // The admitted command's driving mode: the command's own, or the active one's for a proposal.
    DrivingMode mode = DrivingMode::directed;
    const auto* proposal = std::get_if<Proposal>(&ev.body);
    if (proposal != nullptr && active != nullptr) mode = active->mode;
    if (const auto* c = std::get_if<GroundCommand>(&ev.body)) {
      if (const auto* a = std::get_if<ArcCmd>(&c->body)) mode = a->mode;
    }
    const ModeTraits t = traits(mode);
    const double step_limit = t.terrain_assessment || t.visual_odometry ? l.max_image_step_m : l.max_blind_step_m;
    bool inside = true;
    switch (p.kind) {
      case PrimitiveKind::arc:
        inside = std::fabs(p.curvature_per_m) <= l.max_curvature_per_m && std::fabs(p.length_m) <= step_limit;
        break;
      case PrimitiveKind::turn_in_place: inside = std::fabs(p.turn_rad) <= l.max_turn_rad; break;
      case PrimitiveKind::steer:
        for (const double a : p.steer_rad) inside = inside && std::fabs(a) <= l.max_steer_rad;
        break;
      case PrimitiveKind::cal_steering: break;
    }
    require(inside, "[dissimilar] an admitted primitive is outside the envelope");
    if (p.kind != PrimitiveKind::arc && p.kind != PrimitiveKind::turn_in_place) return;
    if (!pre.pose) {
      require(false, "[dissimilar] an arc or turn was admitted with no pose estimate");
      return;
    }
    const std::vector<Pose2> pts = path_points(*pre.pose, p);
    for (std::size_t i = 0; i < std::min<std::size_t>(pre.keepout_count, kMaxKeepouts); ++i) {
      const Keepout& z = pre.keepouts[i];
      const double reach = l.rover_disc_radius_m + z.radius_m + l.keepout_margin_m;
      for (const Pose2& pt : pts) {
        if (std::hypot(pt.x_m - z.x_m, pt.y_m - z.y_m) < reach * (1.0 - 1e-9) - 1e-9) {
          require(false, "[dissimilar] an admitted path brings the rover disc into a keep-out (sampled path)");
          return;
        }
      }
    }
    if (proposal == nullptr || !t.terrain_assessment) return;
    const GoodnessMap& map = proposal->map;
    if (!header_ok(map)) {
      require(false, "[dissimilar] admitted in a terrain-assessment mode with a malformed map header");
      return;
    }
    for (const Pose2& pt : pts) {
      const double u = (pt.x_m - map.origin_x_m) / map.cell_m;
      const double v = (pt.y_m - map.origin_y_m) / map.cell_m;
      if (!std::isfinite(u) || !std::isfinite(v)) continue;
      constexpr double kEdge = 1e-6;
      const double cols = static_cast<double>(map.cols);
      const double rows = static_cast<double>(map.rows);
      if (u < -kEdge || v < -kEdge || u > cols + kEdge || v > rows + kEdge) {
        require(!l.unknown_vetoes, "[dissimilar] an admitted path leaves the goodness map (unknown terrain)");
        if (l.unknown_vetoes) return;
        continue;
      }
      const double fu = u - std::floor(u);
      const double fv = v - std::floor(v);
      if (fu < kEdge || fu > 1.0 - kEdge || fv < kEdge || fv > 1.0 - kEdge) continue;  // on a cell edge
      const auto col = static_cast<std::size_t>(std::floor(u));
      const auto row = static_cast<std::size_t>(std::floor(v));
      if (col >= map.cols || row >= map.rows) continue;
      if (!map.known(row, col)) {
        require(!l.unknown_vetoes, "[dissimilar] an admitted path crosses an unknown cell");
        if (l.unknown_vetoes) return;
      } else if (map.at(row, col) < l.goodness_threshold) {
        require(false, "[dissimilar] an admitted path crosses a cell below the goodness threshold");
        return;
      }
    }
  }

  KernelState state_;
  ReferenceModel model_;
  std::set<CommandId> outstanding_;
  std::vector<std::string> broken_;
  bool motion_uncleared_ = false;
  CommandId next_id_ = 1;
  std::size_t events_ = 0;
};

void run(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  Run k;
  Stamp now{1000, 11U * 3600U * 1000U};  // t = 1 s, 11:00 local solar time (as the harness)
  Pose2 last_pose{};
  const auto at = [&now](EventBody body) { return Event{now, std::move(body)}; };

  const std::uint8_t preamble = in.u8();
  if ((preamble & 1U) != 0U) {  // the "ready" preamble of KernelDriver::ready()
    k.exchange(at(ResourceChange{Resource::sw_enabled, true}));
    k.exchange(at(ResourceChange{Resource::arb_granted, true}));
    k.exchange(at(ResourceChange{Resource::acm_ok_to_drive, true}));
    k.exchange(at(ResourceChange{Resource::idd_stowed, true}));
    k.exchange(at(SubsystemReport{Report::tables_ok}));
    if ((preamble & 2U) != 0U) {
      last_pose.x_m = number(in);
      last_pose.y_m = number(in);
      last_pose.heading_rad = number(in);
    }
    k.exchange(at(testing::nominal_sample(last_pose)));
  }

  for (std::size_t n = 0; n < kMaxEvents && !in.done(); ++n) {
    const std::uint8_t op = in.u8();
    const unsigned clock = static_cast<unsigned>(op) >> 3U;
    std::uint32_t advance = 0;
    if (clock >= 1 && clock <= 24) advance = clock * 125U;
    if ((clock >= 25 && clock <= 27) || clock == 30) advance = duration(in);
    if (clock == 28) {
      const std::uint32_t before_midnight = static_cast<std::uint32_t>(in.u8()) * 125U + 1U;
      advance = (kSolLengthMs - before_midnight + kSolLengthMs - now.tod_ms % kSolLengthMs) % kSolLengthMs;
    }
    if (clock == 29) advance = k.to_deadline(in.u8(), now);
    if (clock == 31) {
      now.t_ms = in.u32();
      now.tod_ms = in.u32();
    } else {
      now.t_ms = static_cast<TicksMs>(now.t_ms + advance);
      now.tod_ms = static_cast<SolTimeMs>((static_cast<std::uint64_t>(now.tod_ms) + advance) % kSolLengthMs);
    }
    switch (op & 7U) {
      case 0: {
        GroundCommand c;
        c.id = k.next_id();
        const std::uint8_t h = in.u8();
        if ((h & 1U) != 0U) c.timeout_ms = duration(in);
        if ((h & 2U) != 0U) {
          c.tod_limited = true;
          c.tod_limit_ms = (h & 4U) != 0U ? in.u32() : static_cast<SolTimeMs>(
                                                          (static_cast<std::uint64_t>(now.tod_ms) + duration(in)) % kSolLengthMs);
        }
        c.body = command_body(in);
        k.exchange(at(c));
        break;
      }
      case 1: {
        Proposal p;
        p.primitive = primitive(in);
        p.map = goodness_map(in, k.pose());
        k.exchange(at(p));
        break;
      }
      case 2: k.exchange(at(sample(in, last_pose))); break;
      case 3: {
        const std::uint8_t b = in.u8();
        k.exchange(at(ResourceChange{static_cast<Resource>(b % 4U), ((b >> 2U) & 1U) != 0U}));
        break;
      }
      case 4: k.exchange(at(SubsystemReport{static_cast<Report>(in.u8() % kReportCount)})); break;
      case 5: k.exchange(at(Tick{})); break;
      case 6: k.exchange(at(testing::nominal_sample(last_pose))); break;
      default: break;  // the clock moved; nothing is stepped
    }
  }
}

}  // namespace
}  // namespace mer::kernel::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  mer::kernel::fuzz::run(data, size);
  return 0;
}
