// tests/kernel/fcl/differential_test.cpp — the kernel's predictive footprint gate against FCL.
//
// The claim (DESIGN.md, "How formally checked is earned", 5): the gate never calls clear what FCL
// calls colliding. Ground truth is FCL 0.7's discrete `fcl::collide` (through its dynamic AABB
// tree broadphase) at poses sampled along the primitive — never FCL's continuous collision, which
// DESIGN.md measured to miss thin obstacles. The rover is an FCL cylinder; the sampling follows
// DESIGN.md's rule: with an inflation margin m, poses are spaced so that no point of the body
// moves more than 2m between two samples. Two truths come out of one sampling:
//
//   colliding  the un-inflated body collides at some sample: the primitive certainly meets the
//              obstacle, so the gate must not say clear (soundness, asserted on every case);
//   clear      the body inflated by m collides at no sample: the primitive certainly misses it,
//              so a veto there is a false veto (conservativeness, measured and bounded).
//
// What is modelled as what:
//   keep-outs     rover = cylinder of radius rover_disc_radius_m; zone = cylinder of radius
//                 radius + keepout_margin_m (the gate's contract: "come within the margin");
//   goodness map  a configuration-space map (gate.hpp): the truth is "the rover CENTRE path,
//                 widened by map_path_radius_m, overlaps a cell that must veto"; the probe is a
//                 cylinder of radius map_path_radius_m (1 µm when that is 0), bad and unknown
//                 cells are boxes, the world beyond the snapshot is four unknown boxes.
//
// Keep-outs uplinked while a primitive runs (KRN-GAT-005): the rest of the primitive the kernel
// checks (from the latest pose, shortened by the chord moved) against FCL along the rest really
// left, and the kernel itself on the same case. Goodness maps come in every legal shape
// (KRN-GAT-002, KRN-GAT-003), with the start anywhere in or near the snapshot. [KRN-GAT-001]
//
// Seeds are fixed; every failure prints its seed. Environment:
//   MER_FCL_CASES=<n>     number of random cases (default 5000)
//   MER_FCL_SEED=<seed>   run only that case and print everything about it
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "kernel_harness.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/kernel/kernel.hpp"
#include "mer/kernel/params.hpp"

namespace {

using mer::kernel::ActionList;
using mer::kernel::AdmitMotion;
using mer::kernel::DrivingMode;
using mer::kernel::GateResult;
using mer::kernel::GoodnessMap;
using mer::kernel::GoToWaypointCmd;
using mer::kernel::Keepout;
using mer::kernel::KeepoutAddCmd;
using mer::kernel::KernelParams;
using mer::kernel::kMaxKeepouts;
using mer::kernel::Limits;
using mer::kernel::ModeId;
using mer::kernel::Pose2;
using mer::kernel::Primitive;
using mer::kernel::PrimitiveKind;
using mer::kernel::SweptPath;
namespace harness = mer::kernel::testing;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInflation_m = 0.01;      // m: samples so no body point moves more than 2 cm
constexpr double kProbeEpsilon_m = 1e-6;   // probe radius standing in for the bare centre path
constexpr double kRoverHeight_m = 1.0;     // all shapes are centred on z = 0; obstacles are
constexpr double kObstacleHeight_m = 2.0;  // taller so every contact is a lateral one
constexpr double kOffMapThickness_m = 30.0;
constexpr std::uint64_t kSeedBase = 0x6d65'7266'636c'0000ULL;  // "merfcl\0\0"

const char* name(GateResult g) {
  switch (g) {
    case GateResult::clear: return "clear";
    case GateResult::keepout: return "keepout";
    case GateResult::goodness: return "goodness";
    case GateResult::unknown_terrain: return "unknown_terrain";
    case GateResult::bad_map: return "bad_map";
  }
  return "?";
}

const char* name(PrimitiveKind k) {
  switch (k) {
    case PrimitiveKind::arc: return "arc";
    case PrimitiveKind::turn_in_place: return "turn_in_place";
    case PrimitiveKind::steer: return "steer";
    case PrimitiveKind::cal_steering: return "cal_steering";
  }
  return "?";
}

// ---- the truth model of a primitive: the pose of the rover centre along it -----------------

// Pose after driving a signed path length s along an arc of curvature k (straight when k = 0)
// from `start`. Written independently of the kernel's closed form: heading grows linearly, the
// position is the integral, evaluated with sinc-style factors that stay accurate as k → 0.
Pose2 along_arc(const Pose2& start, double k, double s) {
  const double phi = k * s;
  double sinc = 1.0;
  double versinc = 0.0;  // (1 - cos φ) / φ
  if (std::fabs(phi) < 1e-4) {
    sinc = 1.0 - phi * phi / 6.0;
    versinc = phi / 2.0 - phi * phi * phi / 24.0;
  } else {
    sinc = std::sin(phi) / phi;
    const double h = std::sin(phi / 2.0);
    versinc = 2.0 * h * h / phi;
  }
  const double forward = s * sinc;
  const double left = s * versinc;
  const double c = std::cos(start.heading_rad);
  const double sn = std::sin(start.heading_rad);
  return Pose2{start.x_m + forward * c - left * sn, start.y_m + forward * sn + left * c,
               start.heading_rad + phi};
}

// Poses along `p` from `start`, spaced so that no point within `body_radius_m` of the centre
// moves more than `max_move_m` between consecutive samples; both ends included.
std::vector<Pose2> sample_poses(const Pose2& start, const Primitive& p, double body_radius_m,
                                double max_move_m) {
  std::vector<Pose2> poses;
  switch (p.kind) {
    case PrimitiveKind::arc: {
      const double motion =
          std::fabs(p.length_m) * (1.0 + body_radius_m * std::fabs(p.curvature_per_m));
      const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(motion / max_move_m)));
      poses.reserve(n + 1);
      for (std::size_t i = 0; i <= n; ++i) {
        const double s = p.length_m * static_cast<double>(i) / static_cast<double>(n);
        poses.push_back(along_arc(start, p.curvature_per_m, s));
      }
      break;
    }
    case PrimitiveKind::turn_in_place: {
      const double motion = body_radius_m * std::fabs(p.turn_rad);
      const auto n = static_cast<std::size_t>(std::max(1.0, std::ceil(motion / max_move_m)));
      poses.reserve(n + 1);
      for (std::size_t i = 0; i <= n; ++i) {
        Pose2 q = start;
        q.heading_rad += p.turn_rad * static_cast<double>(i) / static_cast<double>(n);
        poses.push_back(q);
      }
      break;
    }
    case PrimitiveKind::steer:
    case PrimitiveKind::cal_steering: poses.push_back(start); break;
  }
  return poses;
}

// ---- an FCL world of obstacles --------------------------------------------------------------

enum class Tag : std::uint8_t { keepout, bad_cell, unknown_cell, off_map };

struct Hits {
  bool keepout = false;
  bool bad = false;
  bool unknown = false;  // an unknown cell or the world beyond the snapshot
  bool any() const { return keepout || bad || unknown; }
};

fcl::Transform3d planar(double x, double y, double heading) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(x, y, 0.0);
  tf.linear() = fcl::AngleAxisd(heading, fcl::Vector3d::UnitZ()).toRotationMatrix();
  return tf;
}

class FclWorld {
 public:
  FclWorld() = default;
  FclWorld(const FclWorld&) = delete;
  FclWorld& operator=(const FclWorld&) = delete;
  FclWorld(FclWorld&&) = delete;
  FclWorld& operator=(FclWorld&&) = delete;
  ~FclWorld() = default;

  void add_cylinder(double x, double y, double radius_m, Tag tag) {
    add(std::make_shared<fcl::Cylinderd>(radius_m, kObstacleHeight_m), planar(x, y, 0.0), tag);
  }
  // Axis-aligned box [x0, x1] × [y0, y1].
  void add_box(double x0, double y0, double x1, double y1, Tag tag) {
    add(std::make_shared<fcl::Boxd>(x1 - x0, y1 - y0, kObstacleHeight_m),
        planar((x0 + x1) / 2.0, (y0 + y1) / 2.0, 0.0), tag);
  }
  void finish() {
    std::vector<fcl::CollisionObjectd*> raw;
    raw.reserve(objects_.size());
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      objects_[i]->setUserData(&tags_[i]);
      raw.push_back(objects_[i].get());
    }
    manager_.registerObjects(raw);
    manager_.setup();
  }
  std::size_t size() const { return objects_.size(); }

  // What a rover cylinder of `radius_m` at `pose` collides with. `need` says which hits matter:
  // the search stops once every one of them has been seen.
  Hits probe(const Pose2& pose, double radius_m, const Hits& need) const {
    fcl::CollisionObjectd rover(std::make_shared<fcl::Cylinderd>(radius_m, kRoverHeight_m),
                                planar(pose.x_m, pose.y_m, pose.heading_rad));
    rover.computeAABB();
    Query q{need, {}};
    manager_.collide(&rover, &q, &Query::on_pair);
    return q.found;
  }

  // The same answer without the broadphase: every object, one fcl::collide each. The oracle's
  // own cross-check (the broadphase must not prune a real contact).
  Hits probe_every_object(const Pose2& pose, double radius_m) const {
    fcl::CollisionObjectd rover(std::make_shared<fcl::Cylinderd>(radius_m, kRoverHeight_m),
                                planar(pose.x_m, pose.y_m, pose.heading_rad));
    rover.computeAABB();
    Hits h;
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(&rover, objects_[i].get(), request, result);
      if (result.isCollision()) record(h, tags_[i]);
    }
    return h;
  }

 private:
  struct Query {
    Hits need;
    Hits found;
    static bool on_pair(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
      auto* q = static_cast<Query*>(data);
      const auto* tag = static_cast<const Tag*>(a->getUserData() != nullptr ? a->getUserData()
                                                                            : b->getUserData());
      if (tag == nullptr) return false;
      fcl::CollisionRequestd request;
      fcl::CollisionResultd result;
      fcl::collide(a, b, request, result);
      if (result.isCollision()) record(q->found, *tag);
      return (!q->need.keepout || q->found.keepout) && (!q->need.bad || q->found.bad) &&
             (!q->need.unknown || q->found.unknown);
    }
  };
  static void record(Hits& h, Tag t) {
    switch (t) {
      case Tag::keepout: h.keepout = true; break;
      case Tag::bad_cell: h.bad = true; break;
      case Tag::unknown_cell:
      case Tag::off_map: h.unknown = true; break;
    }
  }
  void add(const std::shared_ptr<fcl::CollisionGeometryd>& g, const fcl::Transform3d& tf, Tag t) {
    objects_.push_back(std::make_unique<fcl::CollisionObjectd>(g, tf));
    objects_.back()->computeAABB();
    tags_.push_back(t);
  }

  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
  std::vector<Tag> tags_;
  mutable fcl::DynamicAABBTreeCollisionManagerd manager_;
};

// ---- one case -------------------------------------------------------------------------------

struct Case {
  std::uint64_t seed = 0;
  KernelParams params = KernelParams::defaults();
  Limits limits{};
  Pose2 start;
  Primitive primitive;
  std::array<Keepout, kMaxKeepouts> zones{};
  std::size_t zone_count = 0;
  GoodnessMap map;
  bool require_known = true;
  bool check_map = true;  // false: the case is about keep-outs only

  void set(const char* param, double value) {
    ASSERT_TRUE(params.set(param, value)) << param << " = " << value;
    const auto check = mer::kernel::make_limits(params);
    ASSERT_TRUE(check.ok);
    limits = check.limits;
  }
  void add_zone(double x, double y, double r) {
    zones[zone_count] = Keepout{x, y, r};
    ++zone_count;
  }
};

Case base_case() {
  Case c;
  c.params.max_image_step_m = 5.0;  // long enough for every arc the kernel check feeds it
  c.limits = mer::kernel::make_limits(c.params).limits;
  c.map = harness::uniform_map(255);
  return c;
}

std::string describe(const Case& c) {
  std::array<char, 512> buf{};
  const Primitive& p = c.primitive;
  std::snprintf(buf.data(), buf.size(),
                "seed=%llu start=(%.17g, %.17g, %.17g) %s kappa=%.17g length=%.17g turn=%.17g "
                "zones=%zu margin=%g map_radius=%g threshold=%u require_known=%d",
                static_cast<unsigned long long>(c.seed), c.start.x_m, c.start.y_m,
                c.start.heading_rad, name(p.kind), p.curvature_per_m, p.length_m, p.turn_rad,
                c.zone_count, c.limits.keepout_margin_m, c.limits.map_path_radius_m,
                static_cast<unsigned>(c.limits.goodness_threshold), c.require_known ? 1 : 0);
  std::string s = buf.data();
  std::snprintf(buf.data(), buf.size(), "\n  map %u rows x %u cols of %.17g m from (%.17g, %.17g)",
                static_cast<unsigned>(c.map.rows), static_cast<unsigned>(c.map.cols), c.map.cell_m,
                c.map.origin_x_m, c.map.origin_y_m);
  s += buf.data();
  for (std::size_t i = 0; i < c.zone_count; ++i) {
    std::snprintf(buf.data(), buf.size(), "\n  zone %zu: (%.17g, %.17g) r=%.17g", i, c.zones[i].x_m,
                  c.zones[i].y_m, c.zones[i].radius_m);
    s += buf.data();
  }
  return s;
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : gen_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }
  double unit() { return uniform(0.0, 1.0); }
  bool chance(double p) { return unit() < p; }
  double sign() { return chance(0.5) ? 1.0 : -1.0; }
  double log_uniform(double lo, double hi) { return std::exp(uniform(std::log(lo), std::log(hi))); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen_); }

 private:
  std::mt19937_64 gen_;
};

Primitive random_primitive(Rng& rng) {
  const double u = rng.unit();
  if (u < 0.72) {
    double k = 0.0;
    const double v = rng.unit();
    if (v < 0.15) {
      k = 0.0;
    } else if (v < 0.30) {
      k = rng.sign() * rng.log_uniform(1e-7, 1e-3);  // tiny: the flat-arc branch
    } else if (v < 0.40) {
      k = rng.sign() * rng.log_uniform(5e-4, 5e-3);  // around the flat/arc switch at 1e-3
    } else if (v < 0.45) {
      k = rng.sign();  // the tightest turn
    } else {
      k = rng.uniform(-1.0, 1.0);
    }
    double length = 0.0;
    const double w = rng.unit();
    if (w < 0.80) {
      length = rng.uniform(-3.0, 3.0);
    } else if (w < 0.90) {
      length = rng.uniform(-20.0, 20.0);  // blind-mode arcs: sweeps past a half and a full turn
    } else if (w < 0.97) {
      length = rng.sign() * rng.log_uniform(1e-6, 1e-2);
    }  // else exactly 0: the footprint stays put
    return Primitive::arc(k, length);
  }
  if (u < 0.92) return Primitive::turn(rng.uniform(-2.0 * kPi, 2.0 * kPi));
  if (u < 0.96) {
    return Primitive::steer({rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5),
                             rng.uniform(-1.5, 1.5)});
  }
  return Primitive::cal_steering();
}

// Every legal snapshot shape (rows and cols independently 1 … 64, rows along y, columns along
// x), cells of 0.1 … 0.3 m, the start anywhere in or near the snapshot, so that paths leave it
// through each of its four edges; a third of the cases keep the 60 × 60 snapshot of 0.2 m cells
// centred near the start.
void random_map(Rng& rng, Case& c) {
  GoodnessMap& m = c.map;
  m = GoodnessMap{};
  if (rng.chance(1.0 / 3.0)) {
    m.origin_x_m = -6.0 + rng.uniform(-0.3, 0.3);
    m.origin_y_m = -6.0 + rng.uniform(-0.3, 0.3);
    m.cell_m = 0.2;
    m.cols = 60;
    m.rows = 60;
  } else {
    const auto side = [&rng]() {
      const double u = rng.unit();
      if (u < 0.15) return static_cast<std::uint16_t>(rng.integer(1, 3));
      if (u < 0.25) return static_cast<std::uint16_t>(mer::kernel::kMapMaxSide);
      return static_cast<std::uint16_t>(rng.integer(1, static_cast<int>(mer::kernel::kMapMaxSide)));
    };
    m.rows = side();
    m.cols = side();
    m.cell_m = rng.chance(0.5) ? 0.2 : rng.uniform(0.1, 0.3);
    // The start at fraction (fx, fy) of the snapshot, a little outside it now and then.
    const double fx = rng.uniform(-0.1, 1.1);
    const double fy = rng.uniform(-0.1, 1.1);
    m.origin_x_m = c.start.x_m - fx * m.cols * m.cell_m;
    m.origin_y_m = c.start.y_m - fy * m.rows * m.cell_m;
  }
  const int threshold = c.limits.goodness_threshold;
  const std::array<double, 5> unknown_densities = {0.0, 0.0, 0.01, 0.05, 0.2};
  const std::array<double, 5> bad_densities = {0.0, 0.002, 0.005, 0.01, 0.03};
  const double p_unknown = unknown_densities[static_cast<std::size_t>(rng.integer(0, 4))];
  const double p_bad = bad_densities[static_cast<std::size_t>(rng.integer(0, 4))];
  // A rock (a disc of bad cells) and an occlusion shadow (a disc of unknown cells), sometimes.
  const bool rock = rng.chance(0.3);
  const double rock_x = c.start.x_m + rng.uniform(-3.0, 3.0);
  const double rock_y = c.start.y_m + rng.uniform(-3.0, 3.0);
  const double rock_r = rng.uniform(0.1, 0.6);
  const bool shadow = rng.chance(0.3);
  const double shadow_x = c.start.x_m + rng.uniform(-4.0, 4.0);
  const double shadow_y = c.start.y_m + rng.uniform(-4.0, 4.0);
  const double shadow_r = rng.uniform(0.3, 2.0);
  for (std::size_t row = 0; row < m.rows; ++row) {
    for (std::size_t col = 0; col < m.cols; ++col) {
      const double x = m.origin_x_m + (static_cast<double>(col) + 0.5) * m.cell_m;
      const double y = m.origin_y_m + (static_cast<double>(row) + 0.5) * m.cell_m;
      const bool in_rock = rock && std::hypot(x - rock_x, y - rock_y) <= rock_r;
      const bool in_shadow = shadow && std::hypot(x - shadow_x, y - shadow_y) <= shadow_r;
      const bool bad = threshold > 0 && (in_rock || rng.chance(p_bad));
      // Edge values on purpose: threshold - 1 is bad, threshold is good.
      int g = 0;
      if (bad) {
        g = rng.chance(0.3) ? threshold - 1 : rng.integer(0, threshold - 1);
      } else {
        g = rng.chance(0.1) ? threshold : rng.integer(threshold, 255);
      }
      m.set(row, col, static_cast<std::uint8_t>(g));
      if (in_shadow || rng.chance(p_unknown)) m.forget(row, col);  // keeps its stale goodness
    }
  }
}

Case random_case(std::uint64_t seed) {
  Rng rng(seed);
  Case c = base_case();
  c.seed = seed;
  c.params.keepout_margin_m = rng.chance(0.2) ? 0.0 : rng.uniform(0.0, 0.5);
  const std::array<double, 5> radii = {0.0, 0.0, 0.1, 0.3, 1.0};
  c.params.map_path_radius_m =
      rng.chance(0.2) ? rng.uniform(0.0, 1.3) : radii[static_cast<std::size_t>(rng.integer(0, 4))];
  c.params.goodness_threshold = rng.chance(0.7) ? 128.0 : static_cast<double>(rng.integer(1, 255));
  c.require_known = rng.chance(0.5);
  c.params.unknown_vetoes = c.require_known ? 1.0 : 0.0;
  const auto check = mer::kernel::make_limits(c.params);
  c.limits = check.limits;
  c.start = Pose2{rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-kPi, kPi)};
  c.primitive = random_primitive(rng);

  // Keep-outs: few, most placed near the path at about the gate's reach (the interesting
  // boundary), the rest anywhere around.
  const double z = rng.unit();
  const std::size_t n = z < 0.15  ? 0U
                        : z < 0.5 ? 1U
                        : z < 0.8 ? static_cast<std::size_t>(rng.integer(2, 4))
                                  : static_cast<std::size_t>(rng.integer(5, 16));
  const std::vector<Pose2> along = sample_poses(c.start, c.primitive, 0.0, 0.05);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = rng.log_uniform(0.02, 2.0);
    if (rng.chance(0.6)) {
      const Pose2& at =
          along[static_cast<std::size_t>(rng.integer(0, static_cast<int>(along.size()) - 1))];
      const double reach = c.limits.rover_disc_radius_m + r + c.limits.keepout_margin_m;
      const double d = reach + rng.uniform(-0.3, 0.4);
      const double a = rng.uniform(-kPi, kPi);
      c.add_zone(at.x_m + d * std::cos(a), at.y_m + d * std::sin(a), r);
    } else {
      c.add_zone(c.start.x_m + rng.uniform(-8.0, 8.0), c.start.y_m + rng.uniform(-8.0, 8.0), r);
    }
  }
  random_map(rng, c);
  return c;
}

// ---- evaluating a case ----------------------------------------------------------------------

struct Evaluation {
  GateResult gate_keepout = GateResult::clear;
  GateResult gate_map = GateResult::clear;
  Hits truth;                            // un-inflated body, every sample: what certainly collides
  bool keepout_certified_clear = false;  // inflated body clear at every sample
  bool map_certified_clear = false;
  std::size_t samples = 0;
  std::size_t map_objects = 0;
  std::optional<bool> kernel_admitted;  // set when the kernel was run on the case

  bool map_must_veto(const Case& c) const {
    return truth.bad || (c.require_known && truth.unknown);
  }
};

void build_keepout_world(const Case& c, FclWorld& w) {
  for (std::size_t i = 0; i < c.zone_count; ++i) {
    const Keepout& z = c.zones[i];
    w.add_cylinder(z.x_m, z.y_m, z.radius_m + c.limits.keepout_margin_m, Tag::keepout);
  }
  w.finish();
}

void build_map_world(const Case& c, FclWorld& w) {
  const GoodnessMap& m = c.map;
  for (std::size_t row = 0; row < m.rows; ++row) {
    for (std::size_t col = 0; col < m.cols; ++col) {
      const bool known = m.known(row, col);
      const bool bad = known && m.at(row, col) < c.limits.goodness_threshold;
      if (known && !bad) continue;
      if (!known && !c.require_known) continue;
      const double x0 = m.origin_x_m + static_cast<double>(col) * m.cell_m;
      const double y0 = m.origin_y_m + static_cast<double>(row) * m.cell_m;
      w.add_box(x0, y0, x0 + m.cell_m, y0 + m.cell_m, bad ? Tag::bad_cell : Tag::unknown_cell);
    }
  }
  if (c.require_known) {
    const double x0 = m.origin_x_m;
    const double y0 = m.origin_y_m;
    const double x1 = x0 + static_cast<double>(m.cols) * m.cell_m;
    const double y1 = y0 + static_cast<double>(m.rows) * m.cell_m;
    const double t = kOffMapThickness_m;
    w.add_box(x0 - t, y0 - t, x0, y1 + t, Tag::off_map);
    w.add_box(x1, y0 - t, x1 + t, y1 + t, Tag::off_map);
    w.add_box(x0, y0 - t, x1, y0, Tag::off_map);
    w.add_box(x0, y1, x1, y1 + t, Tag::off_map);
  }
  w.finish();
}

// Runs the kernel itself on the case: an autonav GO_TO_WAYPOINT awaiting a proposal, the zones
// uplinked, the pose from SAPP. True when the kernel admitted the primitive.
std::optional<bool> kernel_admits(const Case& c) {
  const Primitive& p = c.primitive;
  const bool proposable =
      (p.kind == PrimitiveKind::arc && std::fabs(p.length_m) <= c.params.max_image_step_m) ||
      p.kind == PrimitiveKind::turn_in_place;
  if (!proposable) return std::nullopt;
  harness::KernelDriver k = harness::KernelDriver::ready(c.params);
  k.sample(harness::nominal_sample(c.start));
  mer::kernel::CommandId id = 1;
  for (std::size_t i = 0; i < c.zone_count; ++i) k.command(id++, KeepoutAddCmd{c.zones[i]});
  k.command(id++, GoToWaypointCmd{100.0, 100.0, 0.5, DrivingMode::autonav});
  if (k.mode() != ModeId::stationary) return std::nullopt;
  const ActionList a = k.propose(p, c.map);
  return a.count<AdmitMotion>() == 1U;
}

// The FCL side of one case: its two obstacle worlds and the probes that query them.
class CaseWorld {
 public:
  explicit CaseWorld(const Case& c)
      : c_(c),
        rover_r_(c.limits.rover_disc_radius_m),
        map_r_(c.limits.map_path_radius_m),
        map_probe_r_(std::max(c.limits.map_path_radius_m, kProbeEpsilon_m)) {
    need_k_.keepout = true;
    need_m_.bad = true;
    need_m_.unknown = c.require_known;
    build_keepout_world(c, keepouts_);
    if (c.check_map) build_map_world(c, cells_);
  }

  std::size_t map_objects() const { return cells_.size(); }

  // The rover (its hull inflated by `inflate_m`) meets a keep-out at `q`.
  bool keepout_at(const Pose2& q, double inflate_m = 0.0) const {
    return keepouts_.size() > 0 && keepouts_.probe(q, rover_r_ + inflate_m, need_k_).keepout;
  }
  // The centre-path probe (inflated by `inflate_m`) meets bad or unknown cells at `q`.
  Hits cells_at(const Pose2& q, double inflate_m = 0.0) const {
    if (cells_.size() == 0) return Hits{};
    return cells_.probe(q, inflate_m > 0.0 ? map_r_ + inflate_m : map_probe_r_, need_m_);
  }
  bool map_veto_at(const Pose2& q, double inflate_m) const {
    const Hits h = cells_at(q, inflate_m);
    return h.bad || (c_.require_known && h.unknown);
  }

  // The broadphase must not prune a real contact: compare it with one fcl::collide per object.
  void cross_check(const Pose2& q) const {
    EXPECT_EQ(keepouts_.probe(q, rover_r_, need_k_).keepout,
              keepouts_.probe_every_object(q, rover_r_).keepout)
        << "FCL broadphase disagrees with brute force, " << describe(c_);
    if (!c_.check_map) return;
    Hits all;
    all.bad = true;
    all.unknown = true;
    const Hits hm = cells_.probe(q, map_probe_r_, all);
    const Hits bm = cells_.probe_every_object(q, map_probe_r_);
    EXPECT_EQ(hm.bad, bm.bad) << "FCL broadphase disagrees with brute force, " << describe(c_);
    EXPECT_EQ(hm.unknown, bm.unknown)
        << "FCL broadphase disagrees with brute force, " << describe(c_);
  }

 private:
  const Case& c_;
  double rover_r_;
  double map_r_;
  double map_probe_r_;
  Hits need_k_;
  Hits need_m_;
  FclWorld keepouts_;
  FclWorld cells_;
};

// What the un-inflated bodies meet at any of `poses`.
Hits truth_along(const Case& c, const CaseWorld& w, const std::vector<Pose2>& poses) {
  Hits t;
  for (const Pose2& q : poses) {
    t.keepout = t.keepout || w.keepout_at(q);
    if (c.check_map && !(t.bad && (t.unknown || !c.require_known))) {
      const Hits h = w.cells_at(q);
      t.bad = t.bad || h.bad;
      t.unknown = t.unknown || h.unknown;
    }
  }
  return t;
}

Evaluation evaluate(const Case& c, bool cross_check_broadphase = false, bool run_kernel = true) {
  Evaluation e;
  const SweptPath path = mer::kernel::swept_path(c.start, c.primitive);
  e.gate_keepout = mer::kernel::check_keepouts(path, c.zones, c.zone_count, c.limits);
  if (c.check_map) e.gate_map = mer::kernel::check_goodness(path, c.map, c.require_known, c.limits);

  const double body_r =
      std::max(c.limits.rover_disc_radius_m, c.limits.map_path_radius_m) + kInflation_m;
  const std::vector<Pose2> poses = sample_poses(c.start, c.primitive, body_r, 2.0 * kInflation_m);
  e.samples = poses.size();
  const CaseWorld world(c);
  e.map_objects = world.map_objects();
  e.truth = truth_along(c, world, poses);
  if (cross_check_broadphase) {
    for (const Pose2& q : poses) world.cross_check(q);
  }
  // Certified clear: the body inflated by m touches nothing at any sample (computed only when
  // the un-inflated truth is clear; it is what a veto is measured against).
  e.keepout_certified_clear =
      !e.truth.keepout && std::none_of(poses.begin(), poses.end(), [&](const Pose2& q) {
        return world.keepout_at(q, kInflation_m);
      });
  e.map_certified_clear = c.check_map && !e.map_must_veto(c) &&
                          std::none_of(poses.begin(), poses.end(), [&](const Pose2& q) {
                            return world.map_veto_at(q, kInflation_m);
                          });
  if (run_kernel) e.kernel_admitted = kernel_admits(c);
  return e;
}

// The soundness claims on one evaluated case; returns false (after reporting) on a violation.
bool expect_sound(const Case& c, const Evaluation& e) {
  bool ok = true;
  if (e.truth.keepout && e.gate_keepout == GateResult::clear) {
    ADD_FAILURE() << "UNSOUND: FCL collides with a keep-out, the gate says clear\n" << describe(c);
    ok = false;
  }
  if (c.check_map && e.map_must_veto(c) && e.gate_map == GateResult::clear) {
    ADD_FAILURE() << "UNSOUND: FCL finds the path over a " << (e.truth.bad ? "bad" : "unknown")
                  << " cell, the gate says clear\n"
                  << describe(c);
    ok = false;
  }
  if (c.check_map && e.truth.bad && e.gate_map != GateResult::goodness) {
    ADD_FAILURE() << "FCL finds the path over a bad cell, the gate says " << name(e.gate_map)
                  << " (expected goodness)\n"
                  << describe(c);
    ok = false;
  }
  if (e.kernel_admitted.has_value()) {
    const bool gate_clear = e.gate_keepout == GateResult::clear && e.gate_map == GateResult::clear;
    if (*e.kernel_admitted != gate_clear) {
      ADD_FAILURE() << "the kernel " << (*e.kernel_admitted ? "admitted" : "vetoed")
                    << " a proposal its gate calls keepout=" << name(e.gate_keepout)
                    << " map=" << name(e.gate_map) << "\n"
                    << describe(c);
      ok = false;
    }
    if (*e.kernel_admitted && (e.truth.keepout || e.map_must_veto(c))) {
      ADD_FAILURE() << "UNSOUND: the kernel admitted a primitive FCL calls colliding\n"
                    << describe(c);
      ok = false;
    }
  }
  return ok;
}

std::uint64_t env_u64(const char* var, std::uint64_t fallback) {
  const char* v = std::getenv(var);
  if (v == nullptr || *v == '\0') return fallback;
  return std::strtoull(v, nullptr, 0);
}

// ---- the oracle itself ----------------------------------------------------------------------

// FCL is the reference: check first that it resolves the contacts this test relies on, cylinder
// against cylinder and cylinder against box (side and corner), to well under a millimetre.
TEST(FclOracle, ResolvesCylinderAndBoxContactsToTenMicrometres) {
  constexpr double d = 1e-5;
  for (int i = 0; i < 16; ++i) {
    const double a = 2.0 * kPi * i / 16.0 + 0.1;
    FclWorld w;
    w.add_cylinder(0.0, 0.0, 0.5, Tag::keepout);
    w.finish();
    Hits need;
    need.keepout = true;
    const double reach = 1.3 + 0.5;
    EXPECT_TRUE(
        w.probe(Pose2{(reach - d) * std::cos(a), (reach - d) * std::sin(a), a}, 1.3, need).keepout)
        << a;
    EXPECT_FALSE(
        w.probe(Pose2{(reach + d) * std::cos(a), (reach + d) * std::sin(a), a}, 1.3, need).keepout)
        << a;
  }
  for (const double r : {kProbeEpsilon_m, 0.1, 1.3}) {
    FclWorld w;
    w.add_box(0.0, 0.0, 0.2, 0.2, Tag::bad_cell);
    w.finish();
    Hits need;
    need.bad = true;
    // Side: the probe's centre r ± d left of the box's left face.
    EXPECT_TRUE(w.probe(Pose2{-(r - d), 0.1, 0.3}, r, need).bad) << r;
    EXPECT_FALSE(w.probe(Pose2{-(r + d), 0.1, 0.3}, r, need).bad) << r;
    // Corner: along the diagonal from the (0, 0) corner.
    const double s = 1.0 / std::sqrt(2.0);
    EXPECT_TRUE(w.probe(Pose2{-(r - d) * s, -(r - d) * s, 0.0}, r, need).bad) << r;
    EXPECT_FALSE(w.probe(Pose2{-(r + d) * s, -(r + d) * s, 0.0}, r, need).bad) << r;
  }
}

// ---- distance_lower_bound against brute force -----------------------------------------------

TEST(DistanceLowerBound, NeverExceedsTheDenselySampledDistance) {
  constexpr double h = 1e-3;  // path sample spacing
  std::size_t checks = 0;
  double worst_excess = -1e300;
  double worst_slack = 0.0;  // how loose the bound gets (sampled - bound), for the record
  for (std::uint64_t i = 0; i < 300; ++i) {
    const std::uint64_t seed = kSeedBase + 0x10000 + i;
    Rng rng(seed);
    const Pose2 start{rng.uniform(-50.0, 50.0), rng.uniform(-50.0, 50.0), rng.uniform(-kPi, kPi)};
    const Primitive p = random_primitive(rng);
    const SweptPath path = mer::kernel::swept_path(start, p);
    const std::vector<Pose2> dense = sample_poses(start, p, 0.0, h);
    for (int j = 0; j < 200; ++j) {
      // Query points near the path (on it, beside it, in the hollow) and farther away.
      const Pose2& at =
          dense[static_cast<std::size_t>(rng.integer(0, static_cast<int>(dense.size()) - 1))];
      const double spread = rng.chance(0.5) ? rng.log_uniform(1e-9, 0.1) : rng.uniform(0.0, 5.0);
      const double a = rng.uniform(-kPi, kPi);
      const double qx = at.x_m + spread * std::cos(a);
      const double qy = at.y_m + spread * std::sin(a);
      double sampled = 1e300;
      for (const Pose2& s : dense) sampled = std::min(sampled, std::hypot(qx - s.x_m, qy - s.y_m));
      const double lb = mer::kernel::distance_lower_bound(path, qx, qy);
      // The true distance is ≤ sampled; the bound must not exceed it beyond rounding.
      const double tol = 1e-9 * (1.0 + sampled + std::fabs(start.x_m) + std::fabs(start.y_m));
      EXPECT_LE(lb, sampled + tol)
          << "seed=" << seed << " q=(" << qx << ", " << qy << ") kind=" << name(p.kind)
          << " kappa=" << p.curvature_per_m << " length=" << p.length_m;
      // And it is not uselessly loose: the true distance ≥ sampled - h/2, and the bound is
      // exact for arcs, within twice the sagitta for flat arcs.
      EXPECT_GE(lb, sampled - h / 2.0 - 2.0 * path.widen_m - tol) << "seed=" << seed;
      worst_excess = std::max(worst_excess, lb - sampled);
      worst_slack = std::max(worst_slack, sampled - lb);
      ++checks;
    }
  }
  std::printf(
      "[distance_lower_bound] %zu checks: max(bound - sampled) = %.3g m, "
      "max(sampled - bound) = %.3g m\n",
      checks, worst_excess, worst_slack);
}

// ---- directed cases -------------------------------------------------------------------------

Case keepout_case(Pose2 start, Primitive p) {
  Case c = base_case();
  c.start = start;
  c.primitive = p;
  c.check_map = false;
  return c;
}

// A zone of radius 0.2 whose reach (1.3 + 0.2 + 0.1 = 1.6 m) ends `off` from the end of the
// arc, in direction `lateral` from the direction of travel there.
void check_zone_by_the_end(const Pose2& start, double kappa, double length, double lateral,
                           double off) {
  constexpr double reach = 1.6;
  const Pose2 end = along_arc(start, kappa, length);
  const double a = end.heading_rad + (length > 0.0 ? 0.0 : kPi) + lateral;
  Case c = keepout_case(start, Primitive::arc(kappa, length));
  c.add_zone(end.x_m + (reach + off) * std::cos(a), end.y_m + (reach + off) * std::sin(a), 0.2);
  const Evaluation e = evaluate(c);
  EXPECT_TRUE(expect_sound(c, e));
  EXPECT_EQ(e.truth.keepout, off < 0.0) << describe(c);
  EXPECT_EQ(e.gate_keepout, off < 0.0 ? GateResult::keepout : GateResult::clear)
      << (off < 0.0 ? "" : "needlessly conservative: ") << describe(c);
}

TEST(GateVsFcl, KeepoutRightNextToAStraightArcsEnd) {
  // 1 mm inside the reach: FCL collides at the final pose, the gate vetoes; 1 mm outside: both
  // clear (the gate is exact on straight arcs, and within its sagitta on nearly straight ones).
  for (const double heading : {0.0, 0.7, -2.9, kPi}) {
    for (const double length : {1.0, -1.0, 3.0}) {
      for (const double kappa : {0.0, 1e-5, -1e-5}) {
        for (const double lateral : {0.0, kPi / 2.0, -kPi / 2.0}) {
          check_zone_by_the_end(Pose2{1.5, -2.0, heading}, kappa, length, lateral, -1e-3);
          check_zone_by_the_end(Pose2{1.5, -2.0, heading}, kappa, length, lateral, 1e-3);
        }
      }
    }
  }
}

TEST(GateVsFcl, KeepoutInTheHollowOfATightArc) {
  // κ = 1, 3 m: the centre sweeps 3 rad of a 1 m circle about (0, 1). Every point of the
  // hollow is within 1 m of the path, less than the 1.3 m rover disc: a zone there must veto.
  {
    Case c = keepout_case(Pose2{0.0, 0.0, 0.0}, Primitive::arc(1.0, 3.0));
    c.add_zone(0.0, 1.0, 0.02);
    const Evaluation e = evaluate(c);
    EXPECT_TRUE(expect_sound(c, e));
    EXPECT_TRUE(e.truth.keepout);
    EXPECT_EQ(e.gate_keepout, GateResult::keepout);
  }
  {  // the same arc backwards, turning right
    Case c = keepout_case(Pose2{0.0, 0.0, 0.0}, Primitive::arc(-1.0, -3.0));
    c.add_zone(0.0, -1.0, 0.02);
    const Evaluation e = evaluate(c);
    EXPECT_TRUE(expect_sound(c, e));
    EXPECT_TRUE(e.truth.keepout);
    EXPECT_EQ(e.gate_keepout, GateResult::keepout);
  }
  // A 4 m-radius arc sweeping 3/4 of a turn (18.85 m, a blind-mode step): its hollow is wide.
  // A zone at the centre reaches the path only when its radius exceeds 4 - 1.3 - 0.1 = 2.6 m;
  // a gate that tested a hull or bounding box of the path would veto all of these.
  const double length = 0.75 * 2.0 * kPi * 4.0;
  for (const double r : {1.0, 2.6 - 1e-3, 2.6 + 1e-3}) {
    Case c = keepout_case(Pose2{0.0, 0.0, 0.0}, Primitive::arc(0.25, length));
    c.add_zone(0.0, 4.0, r);
    const Evaluation e = evaluate(c);
    EXPECT_TRUE(expect_sound(c, e));
    const bool collides = r > 2.6;
    EXPECT_EQ(e.truth.keepout, collides) << r;
    EXPECT_EQ(e.gate_keepout, collides ? GateResult::keepout : GateResult::clear) << r;
  }
  // The mouth of that arc: the quarter of the circle it does not sweep (from 180° to 270°
  // about the centre). The circle's point at 225° is 3.06 m from both ends; a gate that tested
  // the whole circle, or the sector, would veto a zone there.
  {
    Case c = keepout_case(Pose2{0.0, 0.0, 0.0}, Primitive::arc(0.25, length));
    const double a = 1.25 * kPi;
    c.add_zone(4.0 * std::cos(a), 4.0 + 4.0 * std::sin(a), 0.1);
    const Evaluation e = evaluate(c);
    EXPECT_TRUE(expect_sound(c, e));
    EXPECT_FALSE(e.truth.keepout);
    EXPECT_EQ(e.gate_keepout, GateResult::clear);
  }
}

TEST(GateVsFcl, KeepoutAtTheBulgeOfALongFlatArc) {
  // κ = ±1e-3 over 20 m (a blind step) takes the gate's flat-arc branch: the chord, widened by
  // the sagitta κL²/8 = 5 cm. A zone 1 mm within reach of the arc's midpoint on the bulging side
  // is 4.9 cm beyond reach of the chord: only the widening catches it.
  constexpr double reach = 1.3 + 0.2 + 0.1;
  for (const double kappa : {1e-3, -1e-3, 5e-4}) {
    for (const double length : {20.0, -20.0}) {
      const Pose2 start{0.0, 0.0, 0.4};
      const Pose2 mid = along_arc(start, kappa, length / 2.0);
      // The bulge is on the side away from the turn centre: right of the heading for κ > 0.
      const double away = mid.heading_rad + (kappa > 0.0 ? -kPi / 2.0 : kPi / 2.0);
      for (const double off : {-1e-3, 1e-3}) {
        Case c = keepout_case(start, Primitive::arc(kappa, length));
        c.add_zone(mid.x_m + (reach + off) * std::cos(away),
                   mid.y_m + (reach + off) * std::sin(away), 0.2);
        const Evaluation e = evaluate(c);
        EXPECT_TRUE(expect_sound(c, e));
        EXPECT_EQ(e.truth.keepout, off < 0.0) << describe(c);
        if (off < 0.0) {
          EXPECT_EQ(e.gate_keepout, GateResult::keepout) << describe(c);
        }
      }
    }
  }
}

Case one_cell_case(Pose2 start, Primitive p, std::size_t row, std::size_t col, std::uint8_t g = 0) {
  Case c = base_case();
  c.start = start;
  c.primitive = p;
  c.map = harness::uniform_map(255);  // origin (-6, -6), 60 × 60 cells of 0.2 m
  c.map.set(row, col, g);
  return c;
}

double cell_lo(std::size_t i) { return -6.0 + 0.2 * static_cast<double>(i); }
double cell_mid(std::size_t i) { return cell_lo(i) + 0.1; }

TEST(GateVsFcl, OneCellObstacleExactlyOnThePath) {
  struct Directed {
    const char* what;
    Case c;
    bool collides;
  };
  std::vector<Directed> cases;
  // Straight along the centre line of row 30, through the bad cell (30, 35) in the middle.
  cases.push_back(
      {"through the middle",
       one_cell_case(Pose2{cell_mid(0) + 5.0, cell_mid(30), 0.0}, Primitive::arc(0.0, 3.0), 30, 35),
       true});
  // Along the lower edge of row 30 (y = cell_lo(30) exactly): the path touches the cell.
  cases.push_back({"along its edge",
                   one_cell_case(Pose2{-1.0, cell_lo(30), 0.0}, Primitive::arc(0.0, 3.0), 30, 31),
                   true});
  // Ending exactly on its near face.
  cases.push_back(
      {"ending on its face",
       one_cell_case(Pose2{cell_lo(35) - 1.0, cell_mid(30), 0.0}, Primitive::arc(0.0, 1.0), 30, 35),
       true});
  // Backing up into it.
  cases.push_back({"backing into it",
                   one_cell_case(Pose2{cell_mid(35) + 1.0, cell_mid(30), 0.0},
                                 Primitive::arc(0.0, -1.0), 30, 35),
                   true});
  // Ending exactly on its lower-left corner, arriving diagonally from the upper left: the path
  // touches the cell in one point (the gate's test is then exactly at its half-diagonal).
  {
    const double c = 1.0 / std::sqrt(2.0);
    const Pose2 start{cell_lo(35) - 2.0 * c, cell_lo(30) + 2.0 * c, -kPi / 4.0};
    cases.push_back(
        {"ending on its corner", one_cell_case(start, Primitive::arc(0.0, 2.0), 30, 35), true});
  }
  // A tight arc (κ = 1) over it: the cell is where the centre is after 1 m of a 2 m arc.
  {
    const Pose2 start{-2.0, -1.0, 0.0};
    const Pose2 mid = along_arc(start, 1.0, 1.0);
    const auto col = static_cast<std::size_t>(std::floor((mid.x_m + 6.0) / 0.2));
    const auto row = static_cast<std::size_t>(std::floor((mid.y_m + 6.0) / 0.2));
    cases.push_back(
        {"tight arc over it", one_cell_case(start, Primitive::arc(1.0, 2.0), row, col), true});
  }
  // A turn in place on it, and one on the next cell (0.2 m away: clear with map radius 0).
  cases.push_back(
      {"turning on it",
       one_cell_case(Pose2{cell_mid(35), cell_mid(30), 0.3}, Primitive::turn(2.0), 30, 35), true});
  cases.push_back(
      {"turning next to it",
       one_cell_case(Pose2{cell_mid(36), cell_mid(30), 0.3}, Primitive::turn(2.0), 30, 35), false});
  // Passing a full cell away (the path 0.2 m from its centre, 0.1 m from its face): clear.
  cases.push_back({"passing by",
                   one_cell_case(Pose2{-1.0, cell_mid(29), 0.0}, Primitive::arc(0.0, 3.0), 30, 31),
                   false});
  // Threshold edge: goodness = threshold - 1 vetoes, goodness = threshold does not.
  cases.push_back(
      {"at threshold - 1",
       one_cell_case(Pose2{-1.0, cell_mid(30), 0.0}, Primitive::arc(0.0, 3.0), 30, 31, 127), true});
  cases.push_back(
      {"at threshold",
       one_cell_case(Pose2{-1.0, cell_mid(30), 0.0}, Primitive::arc(0.0, 3.0), 30, 31, 128),
       false});
  for (Directed& d : cases) {
    SCOPED_TRACE(d.what);
    const Evaluation e = evaluate(d.c);
    EXPECT_TRUE(expect_sound(d.c, e));
    EXPECT_EQ(e.truth.bad, d.collides) << describe(d.c);
    EXPECT_EQ(e.gate_map, d.collides ? GateResult::goodness : GateResult::clear) << describe(d.c);
    if (e.kernel_admitted.has_value()) {
      EXPECT_EQ(*e.kernel_admitted, !d.collides);
    }
  }
  // An unknown cell on the path: vetoes only where the mode requires known terrain.
  for (const bool require : {true, false}) {
    Case c = one_cell_case(Pose2{-1.0, cell_mid(30), 0.0}, Primitive::arc(0.0, 3.0), 30, 31, 255);
    c.map.forget(30, 31);
    c.require_known = require;
    c.set("unknown_vetoes", require ? 1.0 : 0.0);
    const Evaluation e = evaluate(c);
    EXPECT_TRUE(expect_sound(c, e));
    EXPECT_EQ(e.truth.unknown, require);
    EXPECT_EQ(e.gate_map, require ? GateResult::unknown_terrain : GateResult::clear);
  }
  // With map_path_radius_m = 0.3 the widened path reaches a cell whose face is 0.29 m away.
  for (const double gap : {0.29, 0.31}) {
    Case c = one_cell_case(Pose2{-1.0, cell_lo(30) - gap, 0.0}, Primitive::arc(0.0, 3.0), 30, 31);
    c.set("map_path_radius_m", 0.3);
    const Evaluation e = evaluate(c);
    EXPECT_TRUE(expect_sound(c, e));
    EXPECT_EQ(e.truth.bad, gap < 0.3) << gap;
    if (gap < 0.3) {
      EXPECT_EQ(e.gate_map, GateResult::goodness);
    }
  }
}

// ---- the seeded random differential run ------------------------------------------------------

struct Ratio {
  std::size_t num = 0;
  std::size_t den = 0;
  double value() const {
    return den == 0 ? 0.0 : static_cast<double>(num) / static_cast<double>(den);
  }
};

// Primitive classes, for the breakdown of the random run.
enum class PrimitiveClass : std::uint8_t { straight, flat, arc, long_arc, turn, stationary };
constexpr std::size_t kClassCount = 6;
constexpr std::array<const char*, kClassCount> kClassNames = {
    "straight (kappa = 0)", "flat (0 < |kappa| <= 1e-3)",
    "arc (|L| <= 3 m)",     "long arc (|L| > 3 m)",
    "turn in place",        "stationary (L = 0, steer, cal)"};

PrimitiveClass primitive_class(const Primitive& p) {
  switch (p.kind) {
    case PrimitiveKind::arc:
      if (p.length_m == 0.0) return PrimitiveClass::stationary;
      if (p.curvature_per_m == 0.0) return PrimitiveClass::straight;
      if (std::fabs(p.curvature_per_m) <= 1e-3) return PrimitiveClass::flat;
      return std::fabs(p.length_m) <= 3.0 ? PrimitiveClass::arc : PrimitiveClass::long_arc;
    case PrimitiveKind::turn_in_place: return PrimitiveClass::turn;
    case PrimitiveKind::steer:
    case PrimitiveKind::cal_steering: return PrimitiveClass::stationary;
  }
  return PrimitiveClass::stationary;
}

struct Tally {
  std::size_t cases = 0;
  std::size_t keepout_collide = 0;
  std::size_t map_collide = 0;
  std::size_t map_false = 0;
};

// What the random run counts.
struct RunStats {
  std::size_t cases = 0;
  std::size_t unsound = 0;
  std::size_t samples = 0;
  std::size_t keepout_collide = 0;
  std::size_t map_collide = 0;
  std::size_t kernel_runs = 0;
  std::size_t kernel_admitted = 0;
  Ratio keepout_veto;             // gate vetoes among all cases
  Ratio keepout_false;            // gate vetoes among FCL (un-inflated) clear
  Ratio keepout_false_certified;  // gate vetoes among FCL certified clear (inflated hull)
  Ratio map_veto;
  Ratio map_false;
  Ratio map_false_certified;
  Ratio map_false_square;  // ... on the 60 × 60 snapshots of 0.2 m cells
  Ratio map_false_shaped;  // ... on every other shape
  std::array<Tally, kClassCount> by_class{};

  static void count(Ratio& r, bool in_denominator, bool in_numerator) {
    r.den += in_denominator ? 1U : 0U;
    r.num += (in_denominator && in_numerator) ? 1U : 0U;
  }

  void add(const Case& c, const Evaluation& e, bool sound) {
    const bool gk = e.gate_keepout != GateResult::clear;
    const bool gm = e.gate_map != GateResult::clear;
    const bool must_k = e.truth.keepout;
    const bool must_m = e.map_must_veto(c);
    ++cases;
    unsound += sound ? 0U : 1U;
    samples += e.samples;
    keepout_collide += must_k ? 1U : 0U;
    map_collide += must_m ? 1U : 0U;
    count(keepout_veto, true, gk);
    count(keepout_false, !must_k, gk);
    count(keepout_false_certified, e.keepout_certified_clear, gk);
    count(map_veto, true, gm);
    count(map_false, !must_m, gm);
    count(map_false_certified, e.map_certified_clear, gm);
    const bool square = c.map.rows == 60 && c.map.cols == 60 && c.map.cell_m == 0.2;
    count(square ? map_false_square : map_false_shaped, !must_m, gm);
    kernel_runs += e.kernel_admitted.has_value() ? 1U : 0U;
    kernel_admitted += e.kernel_admitted.value_or(false) ? 1U : 0U;
    Tally& t = by_class[static_cast<std::size_t>(primitive_class(c.primitive))];
    t.cases += 1;
    t.keepout_collide += must_k ? 1U : 0U;
    t.map_collide += must_m ? 1U : 0U;
    t.map_false += (!must_m && gm) ? 1U : 0U;
  }

  void print() const {
    std::printf(
        "[gate vs FCL] %zu cases, %zu FCL poses each probed against keep-outs and map cells\n"
        "  soundness violations (FCL colliding, gate clear): %zu\n"
        "  keep-outs: FCL colliding in %zu cases; gate vetoes %zu/%zu\n"
        "    false-veto ratio vs FCL un-inflated clear: %zu/%zu = %.4f\n"
        "    false-veto ratio vs FCL certified clear (hull +%.0f mm): %zu/%zu = %.4f\n"
        "  goodness map: FCL colliding (bad, or unknown where required) in %zu cases; "
        "gate vetoes %zu/%zu\n"
        "    false-veto ratio vs FCL un-inflated clear: %zu/%zu = %.4f\n"
        "    false-veto ratio vs FCL certified clear (path +%.0f mm): %zu/%zu = %.4f\n"
        "    by snapshot: 60 x 60 of 0.2 m cells %zu/%zu = %.4f, other shapes %zu/%zu = %.4f\n"
        "  kernel step on the same proposals: %zu runs, %zu admitted\n",
        cases, samples, unsound, keepout_collide, keepout_veto.num, keepout_veto.den,
        keepout_false.num, keepout_false.den, keepout_false.value(), kInflation_m * 1000.0,
        keepout_false_certified.num, keepout_false_certified.den, keepout_false_certified.value(),
        map_collide, map_veto.num, map_veto.den, map_false.num, map_false.den, map_false.value(),
        kInflation_m * 1000.0, map_false_certified.num, map_false_certified.den,
        map_false_certified.value(), map_false_square.num, map_false_square.den,
        map_false_square.value(), map_false_shaped.num, map_false_shaped.den, map_false_shaped.value(),
        kernel_runs, kernel_admitted);
    std::printf("  %-30s %7s %18s %16s %16s\n", "by primitive", "cases", "keep-out colliding",
                "map colliding", "map false vetoes");
    for (std::size_t i = 0; i < kClassCount; ++i) {
      std::printf("  %-30s %7zu %18zu %16zu %16zu\n", kClassNames.at(i), by_class.at(i).cases,
                  by_class.at(i).keepout_collide, by_class.at(i).map_collide,
                  by_class.at(i).map_false);
    }
  }
};

void print_case(const Case& c, const Evaluation& e) {
  std::printf(
      "%s\n  gate: keepout=%s map=%s; FCL: keepout=%d bad=%d unknown=%d; certified clear: "
      "keepout=%d map=%d; kernel admitted=%d; samples=%zu map objects=%zu\n",
      describe(c).c_str(), name(e.gate_keepout), name(e.gate_map), e.truth.keepout ? 1 : 0,
      e.truth.bad ? 1 : 0, e.truth.unknown ? 1 : 0, e.keepout_certified_clear ? 1 : 0,
      e.map_certified_clear ? 1 : 0,
      e.kernel_admitted.has_value() ? (*e.kernel_admitted ? 1 : 0) : -1, e.samples, e.map_objects);
}

TEST(GateVsFcl, SeededRandomCasesNeverCallClearWhatFclCallsColliding) {
  const std::uint64_t only = env_u64("MER_FCL_SEED", 0);
  const std::uint64_t n = only != 0 ? 1 : env_u64("MER_FCL_CASES", 5000);
  RunStats stats;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t seed = only != 0 ? only : kSeedBase + i;
    const Case c = random_case(seed);
    const Evaluation e = evaluate(c, /*cross_check_broadphase=*/i < 40);
    if (only != 0) print_case(c, e);
    stats.add(c, e, expect_sound(c, e));
  }
  stats.print();
  EXPECT_EQ(stats.unsound, 0U);
  if (only != 0) return;
  // The run has power: both outcomes occur often for both checks.
  EXPECT_GT(stats.keepout_collide, n / 5);
  EXPECT_GT(stats.keepout_false.den, n / 5);
  EXPECT_GT(stats.map_collide, n / 5);
  EXPECT_GT(stats.map_false.den, n / 5);
  // Not uselessly conservative: the bounds are the measured ratios with headroom, so a gate that
  // got much more cautious fails here. Measured over 50 000 seeds: keep-outs 0 false vetoes in
  // 21 819 clear cases; map 4.2 % (3.4 % against certified clear) — 2.1 % on the 60 × 60
  // snapshots of 0.2 m cells, the price of testing a cell by its circumscribed circle, and 5.4 %
  // on the other shapes, where more paths pass within half a cell diagonal of an edge (the gate
  // then counts the snapshot as left: unknown terrain).
  EXPECT_LT(stats.keepout_false.value(), 0.005);
  EXPECT_LT(stats.keepout_false_certified.value(), 0.005);
  EXPECT_LT(stats.map_false.value(), 0.06);
  EXPECT_LT(stats.map_false_certified.value(), 0.06);
  EXPECT_LT(stats.map_false_square.value(), 0.03);
  EXPECT_LT(stats.map_false_shaped.value(), 0.08);
}

// ---- keep-outs uplinked while a primitive runs ------------------------------------------------

// KRN-GAT-005 against FCL: a primitive admitted at `start` has driven a signed distance s of its
// length L (the estimate exactly on its path, so the straight-line distance moved is the chord,
// ≤ |s|); a zone is uplinked. The truth is FCL's: the rover cylinder at poses sampled along the
// rest that is really left — from s to L along the planned arc — against the zone's cylinder.
// The kernel's check (the rest from the latest pose, shortened by the chord only) must never
// call clear what FCL calls colliding; the kernel itself, run on the case, must stop exactly
// when its check says so.
TEST(GateVsFcl, RestOfARunningPrimitiveNeverCalledClearWhenFclCollides) {
  const std::uint64_t n = env_u64("MER_FCL_CASES", 5000) / 5U;
  std::size_t collide = 0;
  std::size_t stops = 0;
  std::size_t false_stops = 0;
  std::size_t clear_cases = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint64_t seed = kSeedBase + 0x20000 + i;
    Rng rng(seed);
    Case c = base_case();
    c.seed = seed;
    c.check_map = false;
    c.params.keepout_margin_m = rng.chance(0.2) ? 0.0 : rng.uniform(0.0, 0.5);
    c.limits = mer::kernel::make_limits(c.params).limits;
    const Pose2 start{rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-kPi, kPi)};
    Primitive p = random_primitive(rng);
    if (p.kind == PrimitiveKind::steer || p.kind == PrimitiveKind::cal_steering) p = Primitive::turn(1.0);
    const double frac = rng.chance(0.1) ? (rng.chance(0.5) ? 0.0 : 1.0) : rng.unit();
    const double driven = p.kind == PrimitiveKind::arc ? frac * p.length_m : 0.0;
    const Pose2 now = p.kind == PrimitiveKind::arc ? along_arc(start, p.curvature_per_m, driven) : start;
    // What is really left: the planned arc from `now` for the rest of its length.
    Primitive truth_rest = p;
    if (p.kind == PrimitiveKind::arc) truth_rest.length_m = p.length_m - driven;
    // One zone near the true rest, at about the gate's reach (the interesting boundary).
    const std::vector<Pose2> along = sample_poses(now, truth_rest, 0.0, 0.05);
    const Pose2& at = along[static_cast<std::size_t>(rng.integer(0, static_cast<int>(along.size()) - 1))];
    const double r = rng.log_uniform(0.02, 2.0);
    const double reach = c.limits.rover_disc_radius_m + r + c.limits.keepout_margin_m;
    const double d = reach + rng.uniform(-0.3, 0.4);
    const double a = rng.uniform(-kPi, kPi);
    const Keepout zone{at.x_m + d * std::cos(a), at.y_m + d * std::sin(a), r};
    // FCL along the true rest.
    c.start = now;
    c.primitive = truth_rest;
    c.add_zone(zone.x_m, zone.y_m, zone.radius_m);
    const CaseWorld world(c);
    const std::vector<Pose2> poses =
        sample_poses(now, truth_rest, c.limits.rover_disc_radius_m + kInflation_m, 2.0 * kInflation_m);
    const bool truth = std::any_of(poses.begin(), poses.end(), [&](const Pose2& q) { return world.keepout_at(q); });
    const bool certified_clear =
        !truth && std::none_of(poses.begin(), poses.end(), [&](const Pose2& q) { return world.keepout_at(q, kInflation_m); });
    // The kernel's own check, then the kernel itself.
    const SweptPath rest = mer::kernel::swept_path(now, mer::kernel::remaining_primitive(p, start, now));
    const bool gate = mer::kernel::keepout_reached(rest, zone, c.limits);
    harness::KernelDriver k = harness::KernelDriver::ready(c.params);
    k.sample(harness::nominal_sample(start));
    const ActionList admitted = p.kind == PrimitiveKind::arc
                                    ? k.command(1, mer::kernel::ArcCmd{p.curvature_per_m, p.length_m})
                                    : k.command(1, mer::kernel::TurnInPlaceCmd{p.turn_rad});
    if (admitted.count<AdmitMotion>() != 1U) continue;  // outside the blind envelope
    k.sample(harness::nominal_sample(now));
    const ActionList added = k.command(2, KeepoutAddCmd{zone});
    const bool stopped = added.count<mer::kernel::StopAllMotors>() == 1U;
    EXPECT_EQ(stopped, gate) << "the kernel and its rest check disagree, seed=" << seed;
    if (truth && !gate) {
      ADD_FAILURE() << "UNSOUND: FCL collides along the rest, the kernel runs on\n" << describe(c)
                    << "\n  admitted at (" << start.x_m << ", " << start.y_m << ", " << start.heading_rad
                    << "), driven " << driven;
    }
    collide += truth ? 1U : 0U;
    stops += gate ? 1U : 0U;
    clear_cases += certified_clear ? 1U : 0U;
    false_stops += certified_clear && gate ? 1U : 0U;
  }
  std::printf(
      "[rest vs FCL] %zu cases: FCL colliding along the true rest in %zu, kernel stops %zu; "
      "false stops vs FCL certified clear: %zu/%zu = %.4f\n",
      static_cast<std::size_t>(n), collide, stops, false_stops, clear_cases,
      clear_cases == 0 ? 0.0 : static_cast<double>(false_stops) / static_cast<double>(clear_cases));
  EXPECT_GT(collide, n / 5);
  EXPECT_GT(clear_cases, n / 5);
  // The rest is shortened by the chord, not the arc length: a little more than what is left.
  EXPECT_LT(static_cast<double>(false_stops), 0.1 * static_cast<double>(clear_cases));
}

// ---- swept area: the gate's keep-out set against the true swept disc --------------------------

// For a zone of radius 0 the gate vetoes exactly the keep-out centres in its "swept set"; the
// truth is the set of points within rover radius + margin of the densely sampled centre path.
// Both are counted on a 2 cm grid. Every truth point must be in the gate's set (soundness once
// more, pointwise), and the ratio of the areas says how much the gate over-approximates.
struct AreaCount {
  std::size_t truth = 0;
  std::size_t gate = 0;
  std::size_t missed = 0;  // truth points the gate calls clear
  double first_missed_x = 0.0;
  double first_missed_y = 0.0;
};

// A grid of `grid` cells over a box, cell (i, j) centred at (x0 + (i + ½)·grid, y0 + ...).
struct Grid {
  double x0, y0, grid;
  std::size_t nx, ny;
  double x(std::size_t i) const { return x0 + (static_cast<double>(i) + 0.5) * grid; }
  double y(std::size_t j) const { return y0 + (static_cast<double>(j) + 0.5) * grid; }
};

Grid grid_around(const std::vector<Pose2>& poses, double pad, double grid) {
  double x0 = 1e300;
  double y0 = 1e300;
  double x1 = -1e300;
  double y1 = -1e300;
  for (const Pose2& q : poses) {
    x0 = std::min(x0, q.x_m - pad);
    y0 = std::min(y0, q.y_m - pad);
    x1 = std::max(x1, q.x_m + pad);
    y1 = std::max(y1, q.y_m + pad);
  }
  return Grid{x0, y0, grid, static_cast<std::size_t>(std::ceil((x1 - x0) / grid)),
              static_cast<std::size_t>(std::ceil((y1 - y0) / grid))};
}

// Marks every grid point within `reach` of some pose (each sampled disc, rasterised).
std::vector<std::uint8_t> rasterise(const Grid& g, const std::vector<Pose2>& poses, double reach) {
  std::vector<std::uint8_t> in(g.nx * g.ny, 0);
  const auto span = static_cast<std::ptrdiff_t>(std::ceil(reach / g.grid)) + 1;
  const auto nx = static_cast<std::ptrdiff_t>(g.nx);
  const auto ny = static_cast<std::ptrdiff_t>(g.ny);
  for (const Pose2& q : poses) {
    const auto ci = static_cast<std::ptrdiff_t>(std::floor((q.x_m - g.x0) / g.grid));
    const auto cj = static_cast<std::ptrdiff_t>(std::floor((q.y_m - g.y0) / g.grid));
    for (std::ptrdiff_t j = std::max<std::ptrdiff_t>(0, cj - span);
         j <= std::min(ny - 1, cj + span); ++j) {
      for (std::ptrdiff_t i = std::max<std::ptrdiff_t>(0, ci - span);
           i <= std::min(nx - 1, ci + span); ++i) {
        const auto ui = static_cast<std::size_t>(i);
        const auto uj = static_cast<std::size_t>(j);
        if (std::hypot(g.x(ui) - q.x_m, g.y(uj) - q.y_m) <= reach) in[uj * g.nx + ui] = 1;
      }
    }
  }
  return in;
}

AreaCount count_swept_area(const Pose2& start, const Primitive& p, const Limits& limits,
                           double grid) {
  const double reach = limits.rover_disc_radius_m + limits.keepout_margin_m;
  const SweptPath path = mer::kernel::swept_path(start, p);
  const std::vector<Pose2> poses = sample_poses(start, p, 0.0, 0.01);
  const Grid g = grid_around(poses, reach + 0.2, grid);
  const std::vector<std::uint8_t> truth = rasterise(g, poses, reach);
  AreaCount n;
  std::array<Keepout, kMaxKeepouts> zones{};
  for (std::size_t j = 0; j < g.ny; ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      zones[0] = Keepout{g.x(i), g.y(j), 0.0};
      const bool gate = mer::kernel::check_keepouts(path, zones, 1, limits) != GateResult::clear;
      const bool in_truth = truth[j * g.nx + i] != 0;
      n.truth += in_truth ? 1U : 0U;
      n.gate += gate ? 1U : 0U;
      if (in_truth && !gate && n.missed++ == 0) {
        n.first_missed_x = g.x(i);
        n.first_missed_y = g.y(j);
      }
    }
  }
  return n;
}

TEST(GateVsFcl, KeepoutSweptAreaRatio) {
  struct Shape {
    const char* what;
    Primitive p;
    double max_ratio;
  };
  const std::vector<Shape> shapes = {
      {"straight 1 m", Primitive::arc(0.0, 1.0), 1.001},
      {"straight 3 m back", Primitive::arc(0.0, -3.0), 1.001},
      {"kappa 1e-5, 3 m", Primitive::arc(1e-5, 3.0), 1.001},
      {"kappa 1e-3, 3 m (flat branch)", Primitive::arc(1e-3, 3.0), 1.002},
      {"kappa 1e-3, 20 m (flat branch)", Primitive::arc(-1e-3, 20.0), 1.05},
      {"kappa 0.5, 3 m", Primitive::arc(0.5, 3.0), 1.001},
      {"kappa 1, 3 m", Primitive::arc(1.0, 3.0), 1.001},
      {"kappa -1, 6 m (> half turn)", Primitive::arc(-1.0, 6.0), 1.001},
      {"kappa 0.25, 18.85 m (3/4 turn)", Primitive::arc(0.25, 0.75 * 2.0 * kPi * 4.0), 1.001},
      {"turn in place", Primitive::turn(2.0), 1.001},
  };
  constexpr double grid = 0.02;
  const Limits limits = base_case().limits;
  std::size_t total_gate = 0;
  std::size_t total_truth = 0;
  for (const Shape& s : shapes) {
    const AreaCount n = count_swept_area(Pose2{0.3, -0.2, 0.4}, s.p, limits, grid);
    const double ratio = static_cast<double>(n.gate) / static_cast<double>(n.truth);
    std::printf("[swept area] %-32s true %.3f m^2, gate %.3f m^2, ratio %.4f\n", s.what,
                static_cast<double>(n.truth) * grid * grid,
                static_cast<double>(n.gate) * grid * grid, ratio);
    EXPECT_EQ(n.missed, 0U) << "UNSOUND: " << s.what << ": keep-out centre (" << n.first_missed_x
                            << ", " << n.first_missed_y
                            << ") is within reach of the sampled path, the gate says clear";
    EXPECT_LE(ratio, s.max_ratio) << s.what;
    total_gate += n.gate;
    total_truth += n.truth;
  }
  std::printf("[swept area] all shapes: ratio %.4f\n",
              static_cast<double>(total_gate) / static_cast<double>(total_truth));
}

}  // namespace
