// mer/platform/navigator.hpp — terrain assessment and path selection as the platform sees it:
// the interface NAV calls and the autonomy layer implements (autonomy/ depends on platform/, never
// the reverse). It is the only flight-software header autonomy needs: messages, parameters and
// images, not the objects or the façade.
//
// NAV owns the calls: configure() once at start-up and again after every parameter change
// (ParamChanged), begin() when a goal command starts, plan() once per attempt of every step. The
// stereo pairs imaged for the step come with its first plan() as views into IMG's buffers, valid
// for that call only (NAV releases the buffers right after it).
//
//   class MyNavigator final : public mer::platform::Navigator { ... };
//   MyNavigator nav(params);
//   auto fsw = mer::platform::FlightSoftware::create(config, nav, camera);  // flight_software.hpp
#pragma once

#include <span>

#include "mer/kernel/events.hpp"
#include "mer/kernel/gate.hpp"
#include "mer/platform/image.hpp"
#include "mer/platform/messages.hpp"
#include "mer/platform/registry.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

// A stereo pair as the navigator reads it.
struct StereoPairView {
  CameraId camera = CameraId::navcam;
  GrayView left;
  GrayView right;
  double exposure_s = 0.0;
  AcquisitionPose acquired;
};

class Navigator {
 public:
  virtual ~Navigator() = default;
  // The parameters now in force (the whole set; after a change, re-read what you use).
  virtual void configure(const ParamSet& params) = 0;
  // A new goal command starts (resets the limit-cycle history).
  virtual void begin(const kernel::GoToWaypointCmd& goal) = 0;
  // The next step from `request.pose`: a primitive to propose, or a verdict. `images` are the
  // pairs taken for this step (empty on re-plans and in modes that do not image). `blocked` lists
  // candidates the kernel vetoed for this step; they must not be proposed again.
  [[nodiscard]] virtual PlanResult plan(const PlanRequest& request,
                                        std::span<const StereoPairView> images,
                                        std::span<const int> blocked) = 0;
  // The goodness map that goes with a proposal (no cells when there is no terrain assessment).
  [[nodiscard]] virtual kernel::GoodnessMap map() const = 0;
  // What the last plan() weighed, for telemetry (NAV logs it with the map): empty candidates
  // when it weighed nothing (blind modes, a verdict before any vote).
  [[nodiscard]] virtual PlanDrawing drawing() const = 0;
};

}  // namespace mer::platform
