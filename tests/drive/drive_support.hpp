// drive_support.hpp — one whole sol for the drive tests: a loaded or parsed scenario run with
// progress off. A scenario that does not load or run is a test failure naming the error.
#pragma once

#include <gtest/gtest.h>

#include <utility>

#include "mer/sim/runner.hpp"
#include "mer/sim/scenario.hpp"

namespace mer::sim::test {

// `loaded`: what load_scenario or parse_scenario returned.
template <class Loaded>
RunResult run_loaded(const Loaded& loaded) {
  if (!loaded) ADD_FAILURE() << loaded.error().text();
  RunOptions o;
  o.progress = false;
  auto r = run_scenario(*loaded, o);
  if (!r) ADD_FAILURE() << r.error().text();
  return std::move(*r);
}

}  // namespace mer::sim::test
