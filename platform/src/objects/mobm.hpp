// MOBM — the mobility manager (paper §3): the command handlers of every mobility command, and the
// step loop of goal commands (images when the mode needs them, NAV's plan, the proposal to the
// kernel, a re-plan with the vetoed candidate blocked); directed arcs in imaging modes are
// driven in steps of at most max_image_step_m. It picks the camera pair for each step and asks
// IMG for it; a goal command's pair goes to NAV with the step's first plan request (NAV releases
// it), any other pair straight back to IMG.
#pragma once

#include <utility>
#include <cstdint>
#include <optional>
#include <vector>

#include "mer/platform/registry.hpp"
#include "mer/platform/scheduler.hpp"
#include "mer/platform/telemetry.hpp"

namespace mer::platform {

class Mobm final : public Object {
 public:
  Mobm(ParamSet params, TelemetryLog& log) : params_(std::move(params)), log_(log) {}
  void receive(const Envelope& e, Bus& bus) override;

 private:
  struct Active {
    std::uint32_t index = 0;
    kernel::CommandId id = 0;
    bool realtime = false;
    bool goal = false;             // GO_TO_WAYPOINT
    bool turn_to_rock = false;
    bool stepped_arc = false;      // a directed arc driven in imaging steps
    kernel::DrivingMode mode = kernel::DrivingMode::directed;
    kernel::GoToWaypointCmd waypoint;
    double curvature_per_m = 0.0;
    double remaining_m = 0.0;
    bool first_step = true;
    std::uint32_t attempt = 0;
    kernel::Primitive proposed;
    bool awaiting_kernel = false;
    bool assess_next = true;       // NAV: image before the next step (false: the map proves it safe)
  };
  static constexpr std::uint32_t kMaxPlanAttempts = 32;
  void on_command(const MobilityCommand& m, Bus& bus);
  void on_kernel(const kernel::Action& action, Bus& bus);
  void next_step(Bus& bus);
  void plan(Bus& bus);
  void on_images(const ImageReady& img, Bus& bus);
  [[nodiscard]] CameraId step_camera(kernel::DrivingMode mode) const;
  Active* find(kernel::CommandId id) noexcept;

  ParamSet params_;
  TelemetryLog& log_;
  PoseEstimate pose_;
  std::vector<Active> commands_;   // every command the kernel has not completed yet
  std::optional<kernel::CommandId> driving_;  // the mobility command that holds the kernel
  std::uint32_t image_serial_ = 0;
  std::optional<ImagePair> step_images_;  // this step's pair, on its way to NAV
  bool visodom_noted_ = false;
};

}  // namespace mer::platform
