// navigator.hpp — NAV's brain: path selection (path_selection.hpp) behind the platform's
// Navigator interface, with the goal test and the limit-cycle check of paper §5.
//
// Blind modes (blind_goto, visodom_goto) vote on waypoint votes alone; every candidate the kernel
// vetoed for this step gets obstacle vote 0. Terrain assessment (GESTALT) is not built yet, so in
// the autonav modes the navigator has no map to vote with and says NO_PATH rather than pretend
// (the stereo pairs NAV hands it are not looked at yet). configure() re-reads the nav.* limits
// and min_turn_radius_m; a change of nav.limit_cycle_* restarts the limit-cycle window.
//
//   mer::autonomy::WaypointNavigator nav(params);
//   auto fsw = mer::platform::FlightSoftware::create(config, nav);   // flight_software.hpp
#pragma once

#include "mer/autonomy/path_selection.hpp"
#include "mer/platform/navigator.hpp"
#include "mer/platform/registry.hpp"

namespace mer::autonomy {

class WaypointNavigator final : public platform::Navigator {
 public:
  explicit WaypointNavigator(const platform::ParamSet& params);
  void configure(const platform::ParamSet& params) override;
  void begin(const kernel::GoToWaypointCmd& goal) override;
  [[nodiscard]] platform::PlanResult plan(const platform::PlanRequest& request,
                                          std::span<const platform::StereoPairView> images,
                                          std::span<const int> blocked) override;
  [[nodiscard]] kernel::GoodnessMap map() const override { return kernel::GoodnessMap{}; }

 private:
  NavParams params_;
  LimitCycleCheck limit_;
};

}  // namespace mer::autonomy
