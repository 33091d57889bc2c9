// The step allocates nothing: global operator new/delete are replaced in this test binary and
// count while a window is open around kernel steps that walk every mode and event kind.
// (The object-code check that the kernel references no allocator at all is in the `analysis`
// label.) [KRN-RES-001]
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "kernel_harness.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* counted_alloc(std::size_t n) {
  if (g_counting.load()) g_allocations.fetch_add(1);
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return counted_alloc(n); }
void* operator new[](std::size_t n) { return counted_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t& /*tag*/) noexcept {
  if (g_counting.load()) g_allocations.fetch_add(1);
  return std::malloc(n == 0 ? 1 : n);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t /*n*/) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t /*n*/) noexcept { std::free(p); }

namespace mer::kernel {
namespace {

using testing::deg;
using testing::KernelDriver;
using testing::nominal_sample;

TEST(NoHeap, StepAllocatesNothingAcrossModesAndEvents) {
  KernelDriver k = KernelDriver::ready();
  const GoodnessMap map = testing::uniform_map(200);
  SensorSample tilted = nominal_sample();
  tilted.q_SB = testing::rolled(deg(40.0));
  g_allocations = 0;
  g_counting = true;
  for (int round = 0; round < 50; ++round) {
    const auto id = static_cast<CommandId>(round * 10);
    k.command(id + 1, GoToWaypointCmd{5.0, 0.0, 0.5, DrivingMode::autonav});
    k.propose(Primitive::arc(0.2, 0.8), map);
    k.sample(nominal_sample());
    k.tick();
    k.command(id + 2, ArcCmd{0.0, 1.0});  // BUSY
    k.report(Report::primitive_done);
    k.report(Report::visodom_failed);
    k.report(Report::goal_reached);
    k.command(id + 3, KeepoutAddCmd{Keepout{50.0, 50.0, 1.0}});
    k.command(id + 4, KeepoutClearCmd{});
    k.command(id + 5, ArcCmd{0.5, 1.0});
    k.sample(tilted);  // TILT: Motion error, latched
    k.command(id + 6, ArcCmd{0.5, 1.0});  // vetoed: latched
    k.command(id + 7, ClearMotionErrorCmd{});
    k.command(id + 8, SetParamsCmd{KernelParams::defaults()});
    k.command(id + 9, StopDrivingCmd{});
    k.resource(Resource::arb_granted, true);
  }
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0L);
  EXPECT_EQ(k.mode(), ModeId::idle);
}

TEST(NoHeap, TheCounterWorks) {
  g_allocations = 0;
  g_counting = true;
  // Called directly: a new-expression whose result does not escape may be elided (clang -O2).
  void* p = ::operator new(16);
  g_counting = false;
  ::operator delete(p);
  EXPECT_EQ(g_allocations.load(), 1L);
}

}  // namespace
}  // namespace mer::kernel
