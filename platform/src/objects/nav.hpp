// NAV — the navigation object (paper §3: "GESTALT software is part of the NAV module"): runs the
// autonomy layer's Navigator (navigator.hpp) on MOBM's plan requests, blocking the candidates the
// kernel vetoed for the step; hands it the step's stereo pairs as views into IMG's pool and gives
// the buffers back (ImageRelease) right after; logs the goodness map it planned on with what the plan weighed on it (Navigator::drawing); keeps its own
// parameter copy and re-configures the Navigator on every ParamChanged.
#pragma once

#include <utility>
#include <vector>

#include "mer/platform/image_pool.hpp"
#include "mer/platform/navigator.hpp"
#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Nav final : public Object {
 public:
  // Configures `navigator` with `params` (the parameters in force at start-up).
  Nav(Navigator& navigator, ParamSet params, const ImagePool& images, TelemetryLog& log);
  void receive(const Envelope& e, Bus& bus) override;

 private:
  void on_plan(const PlanRequest& request, Bus& bus);
  Navigator& navigator_;
  ParamSet params_;
  const ImagePool& images_;
  TelemetryLog& log_;
  std::vector<int> blocked_;
  int last_candidate_ = -1;
};

}  // namespace mer::platform
