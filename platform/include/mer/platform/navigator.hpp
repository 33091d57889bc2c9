// mer/platform/navigator.hpp — path selection as the platform sees it: the interface NAV calls
// and the autonomy layer implements (autonomy/ depends on platform/, never the reverse). It is the
// only header autonomy needs from the flight software: messages and parameters, not the objects.
//
//   class MyNavigator final : public mer::platform::Navigator { ... };
//   MyNavigator nav(params);
//   auto fsw = mer::platform::FlightSoftware::create(config, nav);
#pragma once

#include <span>

#include "mer/kernel/events.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/platform/messages.hpp"

namespace mer::platform {

class Navigator {
 public:
  virtual ~Navigator() = default;
  // A new goal command starts (resets the limit-cycle history).
  virtual void begin(const kernel::GoToWaypointCmd& goal) = 0;
  // The next step from `request.pose`: a primitive to propose, or a verdict. `blocked` lists
  // candidates the kernel vetoed for this step; they must not be proposed again.
  virtual PlanResult plan(const PlanRequest& request, std::span<const int> blocked) = 0;
  // The goodness map that goes with a proposal (all unknown when there is no terrain assessment).
  [[nodiscard]] virtual kernel::GoodnessMap map() const = 0;
};

}  // namespace mer::platform
