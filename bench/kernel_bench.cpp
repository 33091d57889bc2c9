// bench/kernel_bench.cpp — latency of the safety kernel: its step and its predictive gate.
//
// Targets (DESIGN.md's kernel runs inside the 8 Hz monitoring loop): ≤ 1 µs for a typical step,
// ≤ 10 µs for one gate check, on one core. README.md lists what each benchmark measures.
//
//   build/default/bench/kernel_bench                                  everything
//   build/default/bench/kernel_bench --benchmark_filter='Gate/'       the gate alone
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <cstdint>

#include "kernel_harness.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/kernel/kernel.hpp"

namespace {

using mer::kernel::AdmitMotion;
using mer::kernel::ArcCmd;
using mer::kernel::DrivingMode;
using mer::kernel::Event;
using mer::kernel::GateResult;
using mer::kernel::GoodnessMap;
using mer::kernel::GoToWaypointCmd;
using mer::kernel::Keepout;
using mer::kernel::KeepoutAddCmd;
using mer::kernel::KernelParams;
using mer::kernel::KernelState;
using mer::kernel::kMaxKeepouts;
using mer::kernel::Limits;
using mer::kernel::ModeId;
using mer::kernel::Pose2;
using mer::kernel::Primitive;
using mer::kernel::Proposal;
using mer::kernel::Resource;
using mer::kernel::ResourceChange;
using mer::kernel::StepResult;
using mer::kernel::SweptPath;
using mer::kernel::Tick;
namespace harness = mer::kernel::testing;

constexpr double kPi = 3.14159265358979323846;

// Sixteen keep-outs on a 40 m ring about the map centre: none is near any benchmarked path, so
// every one is tested and the gate clears (the most work a clear verdict costs).
std::array<Keepout, kMaxKeepouts> ring_of_keepouts() {
  std::array<Keepout, kMaxKeepouts> zones{};
  for (std::size_t i = 0; i < zones.size(); ++i) {
    const double a = 2.0 * kPi * static_cast<double>(i) / static_cast<double>(zones.size());
    zones[i] = Keepout{40.0 * std::cos(a), 40.0 * std::sin(a), 0.5};
  }
  return zones;
}

// The 12 m snapshot of the paper (60 × 60 cells of 20 cm about the rover), all known and good.
const GoodnessMap& known_map() {
  static const GoodnessMap map = harness::uniform_map(200);
  return map;
}

KernelParams params(double max_image_step_m = 1.0, double map_path_radius_m = 0.0) {
  KernelParams p = KernelParams::defaults();
  p.max_image_step_m = max_image_step_m;
  p.map_path_radius_m = map_path_radius_m;
  return p;
}

// A kernel with every resource granted, the pose at the map centre and the 16 keep-outs.
harness::KernelDriver ready_with_keepouts(const KernelParams& p) {
  harness::KernelDriver k = harness::KernelDriver::ready(p);
  k.sample(harness::nominal_sample(Pose2{0.0, 0.0, 0.3}));
  mer::kernel::CommandId id = 100;
  for (const Keepout& z : ring_of_keepouts()) k.command(id++, KeepoutAddCmd{z});
  return k;
}

// Times step(state, event); checks once that the step does what the benchmark claims.
void time_step(benchmark::State& st, const KernelState& s, const Event& e, ModeId expect_mode,
               bool expect_admit) {
  {
    const StepResult r = mer::kernel::step(s, e);
    if (mer::kernel::mode_id(r.state.mode) != expect_mode ||
        (r.actions.count<AdmitMotion>() == 1U) != expect_admit) {
      st.SkipWithError("the benchmarked step does not take the intended transition");
      return;
    }
  }
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the gbench idiom
    benchmark::DoNotOptimize(&s);
    StepResult r = mer::kernel::step(s, e);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}

// ---- (a) typical steps ------------------------------------------------------------------------

// A directed 1 m arc under way; the 8 Hz sample says all is nominal.
void BM_Step_SensorSample_Moving(benchmark::State& st) {
  harness::KernelDriver k = ready_with_keepouts(params());
  k.command(1, ArcCmd{0.0, 1.0, DrivingMode::directed});
  k.advance(125);
  const Event e{k.now(), harness::nominal_sample(Pose2{0.01, 0.0, 0.3})};
  time_step(st, k.state(), e, ModeId::moving, false);
}
BENCHMARK(BM_Step_SensorSample_Moving);

void BM_Step_Tick_Moving(benchmark::State& st) {
  harness::KernelDriver k = ready_with_keepouts(params());
  k.command(1, ArcCmd{0.0, 1.0, DrivingMode::directed});
  k.advance(125);
  const Event e{k.now(), Tick{}};
  time_step(st, k.state(), e, ModeId::moving, false);
}
BENCHMARK(BM_Step_Tick_Moving);

void BM_Step_ResourceChange_Idle(benchmark::State& st) {
  harness::KernelDriver k = ready_with_keepouts(params());
  const Event e{k.now(), ResourceChange{Resource::arb_granted, true}};
  time_step(st, k.state(), e, ModeId::idle, false);
}
BENCHMARK(BM_Step_ResourceChange_Idle);

// ---- (b) the worst step: a proposal admitted in Stationary --------------------------------------

// GO_TO_WAYPOINT in `mode` awaiting a proposal; `p` proposed on the 60 × 60 known map, admitted
// after the envelope, the 16 keep-outs and (autonav) every map cell its path can touch. Includes
// copying the state into the result, as every step does.
void proposal_step(benchmark::State& st, const KernelParams& kp, DrivingMode mode,
                   const Primitive& p) {
  harness::KernelDriver k = ready_with_keepouts(kp);
  k.command(1, GoToWaypointCmd{5.0, 5.0, 0.5, mode});
  Proposal pr;
  pr.primitive = p;
  pr.map = known_map();
  const Event e{k.now(), pr};
  time_step(st, k.state(), e, ModeId::moving, true);
}

void BM_Step_Proposal_Autonav_Arc1m(benchmark::State& st) {
  proposal_step(st, params(), DrivingMode::autonav, Primitive::arc(0.5, 1.0));
}
BENCHMARK(BM_Step_Proposal_Autonav_Arc1m);

void BM_Step_Proposal_Autonav_Arc5m(benchmark::State& st) {
  proposal_step(st, params(5.0), DrivingMode::autonav, Primitive::arc(0.2, 5.0));
}
BENCHMARK(BM_Step_Proposal_Autonav_Arc5m);

void BM_Step_Proposal_Autonav_Straight5m(benchmark::State& st) {
  proposal_step(st, params(5.0), DrivingMode::autonav, Primitive::arc(0.0, 5.0));
}
BENCHMARK(BM_Step_Proposal_Autonav_Straight5m);

// The widest map check the envelope admits: a 5 m step (max_image_step_m's ceiling) along the
// map diagonal with the largest path radius (1.3 m): ~1000 cells in its box.
void BM_Step_Proposal_Autonav_Diagonal5m_Radius1_3(benchmark::State& st) {
  harness::KernelDriver k = ready_with_keepouts(params(5.0, 1.3));
  k.sample(harness::nominal_sample(Pose2{-1.7, -1.7, kPi / 4.0}));
  k.command(1, GoToWaypointCmd{5.0, 5.0, 0.5, DrivingMode::autonav});
  Proposal pr;
  pr.primitive = Primitive::arc(0.0, 5.0);
  pr.map = known_map();
  const Event e{k.now(), pr};
  time_step(st, k.state(), e, ModeId::moving, true);
}
BENCHMARK(BM_Step_Proposal_Autonav_Diagonal5m_Radius1_3);

// Blind path selection: no map check, a max_blind_step_m (20 m) arc against the 16 keep-outs.
void BM_Step_Proposal_BlindGoto_Arc20m(benchmark::State& st) {
  proposal_step(st, params(), DrivingMode::blind_goto, Primitive::arc(0.1, 20.0));
}
BENCHMARK(BM_Step_Proposal_BlindGoto_Arc20m);

// ---- (c) the predictive gate alone --------------------------------------------------------------

// swept_path + check_goodness + check_keepouts (16 zones) on the 60 × 60 snapshot.
void time_gate(benchmark::State& st, const Pose2& start, const Primitive& p, double map_radius_m) {
  const Limits limits = mer::kernel::make_limits(params(5.0, map_radius_m)).limits;
  const std::array<Keepout, kMaxKeepouts> zones = ring_of_keepouts();
  const GoodnessMap& map = known_map();
  {
    const SweptPath path = mer::kernel::swept_path(start, p);
    if (mer::kernel::check_keepouts(path, zones, zones.size(), limits) != GateResult::clear) {
      st.SkipWithError("a keep-out vetoes the benchmarked path");
      return;
    }
  }
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the gbench idiom
    benchmark::DoNotOptimize(&start);
    benchmark::DoNotOptimize(&p);
    const SweptPath path = mer::kernel::swept_path(start, p);
    GateResult g = mer::kernel::check_goodness(path, map, true, limits);
    benchmark::DoNotOptimize(g);
    g = mer::kernel::check_keepouts(path, zones, zones.size(), limits);
    benchmark::DoNotOptimize(g);
  }
}

void BM_Gate_Arc1m(benchmark::State& st) {
  time_gate(st, Pose2{0.0, 0.0, 0.3}, Primitive::arc(0.5, 1.0), 0.0);
}
BENCHMARK(BM_Gate_Arc1m);

void BM_Gate_Straight1mDiagonal(benchmark::State& st) {
  time_gate(st, Pose2{0.0, 0.0, kPi / 4.0}, Primitive::arc(0.0, 1.0), 0.0);
}
BENCHMARK(BM_Gate_Straight1mDiagonal);

void BM_Gate_Arc5m(benchmark::State& st) {
  time_gate(st, Pose2{0.0, 0.0, 0.3}, Primitive::arc(0.2, 5.0), 0.0);
}
BENCHMARK(BM_Gate_Arc5m);

void BM_Gate_Straight5mDiagonal(benchmark::State& st) {
  time_gate(st, Pose2{-1.7, -1.7, kPi / 4.0}, Primitive::arc(0.0, 5.0), 0.0);
}
BENCHMARK(BM_Gate_Straight5mDiagonal);

void BM_Gate_Straight5mDiagonal_Radius1_3(benchmark::State& st) {
  time_gate(st, Pose2{-1.7, -1.7, kPi / 4.0}, Primitive::arc(0.0, 5.0), 1.3);
}
BENCHMARK(BM_Gate_Straight5mDiagonal_Radius1_3);

void BM_Gate_TurnInPlace(benchmark::State& st) {
  time_gate(st, Pose2{0.0, 0.0, 0.3}, Primitive::turn(kPi / 2.0), 0.0);
}
BENCHMARK(BM_Gate_TurnInPlace);

// Constructed worst case: a full circle of radius 5.5 m about the map centre (34.6 m, far past
// any envelope) whose box covers the whole map, so every one of the 3600 cells is tested.
void BM_Gate_WorstCircleCoveringMap(benchmark::State& st) {
  time_gate(st, Pose2{0.0, -5.5, 0.0}, Primitive::arc(1.0 / 5.5, 2.0 * kPi * 5.5), 0.0);
}
BENCHMARK(BM_Gate_WorstCircleCoveringMap);

// The same box with the widest path radius: the 3600 cells, all within the inflated box.
void BM_Gate_WorstCircleCoveringMap_Radius1_3(benchmark::State& st) {
  time_gate(st, Pose2{0.0, -5.5, 0.0}, Primitive::arc(1.0 / 5.5, 2.0 * kPi * 5.5), 1.3);
}
BENCHMARK(BM_Gate_WorstCircleCoveringMap_Radius1_3);

// The hardest map for a clear verdict on that circle: every cell the path touches is good and
// every other cell is an obstacle, so no cell can be dismissed by its goodness alone.
void BM_Gate_WorstCircle_ObstaclesAllAround(benchmark::State& st) {
  const Pose2 start{0.0, -5.5, 0.0};
  const Primitive p = Primitive::arc(1.0 / 5.5, 2.0 * kPi * 5.5);
  const Limits limits = mer::kernel::make_limits(params(5.0, 0.0)).limits;
  const SweptPath path = mer::kernel::swept_path(start, p);
  GoodnessMap map = known_map();
  const double reach = limits.map_path_radius_m + map.cell_m * 0.7072;  // a hair over √2/2
  for (std::size_t row = 0; row < map.rows; ++row) {
    for (std::size_t col = 0; col < map.cols; ++col) {
      const double x = map.origin_x_m + (static_cast<double>(col) + 0.5) * map.cell_m;
      const double y = map.origin_y_m + (static_cast<double>(row) + 0.5) * map.cell_m;
      if (mer::kernel::distance_lower_bound(path, x, y) > reach) map.set(row, col, 0);
    }
  }
  if (mer::kernel::check_goodness(path, map, true, limits) != GateResult::clear) {
    st.SkipWithError("the constructed map does not clear the circle");
    return;
  }
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the gbench idiom
    benchmark::DoNotOptimize(&start);
    const SweptPath q = mer::kernel::swept_path(start, p);
    GateResult g = mer::kernel::check_goodness(q, map, true, limits);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_Gate_WorstCircle_ObstaclesAllAround);

// The gate's parts on the constructed worst case, to see where the time goes.
void BM_GatePart_SweptPath(benchmark::State& st) {
  const Pose2 start{0.0, -5.5, 0.0};
  const Primitive p = Primitive::arc(1.0 / 5.5, 2.0 * kPi * 5.5);
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the gbench idiom
    benchmark::DoNotOptimize(&start);
    SweptPath path = mer::kernel::swept_path(start, p);
    benchmark::DoNotOptimize(path);
  }
}
BENCHMARK(BM_GatePart_SweptPath);

void BM_GatePart_Keepouts16(benchmark::State& st) {
  const Limits limits = mer::kernel::make_limits(params()).limits;
  const std::array<Keepout, kMaxKeepouts> zones = ring_of_keepouts();
  const SweptPath path = mer::kernel::swept_path(Pose2{0.0, 0.0, 0.3}, Primitive::arc(0.5, 1.0));
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the gbench idiom
    benchmark::DoNotOptimize(&path);
    GateResult g = mer::kernel::check_keepouts(path, zones, zones.size(), limits);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GatePart_Keepouts16);

void BM_GatePart_GoodnessWorst(benchmark::State& st) {
  const Limits limits = mer::kernel::make_limits(params()).limits;
  const SweptPath path =
      mer::kernel::swept_path(Pose2{0.0, -5.5, 0.0}, Primitive::arc(1.0 / 5.5, 2.0 * kPi * 5.5));
  const GoodnessMap& map = known_map();
  for (auto _ : st) {  // NOLINT(clang-analyzer-deadcode.DeadStores): the gbench idiom
    benchmark::DoNotOptimize(&path);
    GateResult g = mer::kernel::check_goodness(path, map, true, limits);
    benchmark::DoNotOptimize(g);
  }
}
BENCHMARK(BM_GatePart_GoodnessWorst);

}  // namespace

BENCHMARK_MAIN();
