// WaypointNavigator (navigator.hpp).
#include "mer/autonomy/navigator.hpp"

#include <cmath>
#include <vector>

namespace mer::autonomy {

WaypointNavigator::WaypointNavigator(const platform::ParamSet& params)
    : params_(NavParams::from(params)), limit_(LimitCycleCheck::from(params)) {}

void WaypointNavigator::configure(const platform::ParamSet& params) {
  params_ = NavParams::from(params);
  const LimitCycleCheck limit = LimitCycleCheck::from(params);
  if (limit.steps() != limit_.steps() || limit.min_progress_m() != limit_.min_progress_m()) {
    limit_ = limit;
  }
}

void WaypointNavigator::begin(const kernel::GoToWaypointCmd& /*goal*/) { limit_.reset(); }

platform::PlanResult WaypointNavigator::plan(const platform::PlanRequest& request,
                                             std::span<const platform::StereoPairView> /*images*/,
                                             std::span<const int> blocked) {
  using platform::PlanVerdict;
  platform::PlanResult out;
  const Point2 goal{request.goal_x_m, request.goal_y_m};
  if (goal_reached(request.pose, goal, request.tolerance_m)) {
    out.verdict = PlanVerdict::goal_reached;
    return out;
  }
  if (kernel::traits(request.mode).terrain_assessment) {
    out.verdict = PlanVerdict::no_path;  // no GESTALT map to vote with yet
    return out;
  }
  if (request.attempt == 0) {
    const double distance = std::hypot(goal.x_m - request.pose.x_m, goal.y_m - request.pose.y_m);
    if (limit_.record(distance) == LimitCycleCheck::Status::no_progress) {
      out.verdict = PlanVerdict::no_progress;
      return out;
    }
  }
  std::vector<double> votes(static_cast<std::size_t>(candidate_count(params_)), 1.0);
  for (const int b : blocked) {
    if (b >= 0 && static_cast<std::size_t>(b) < votes.size()) votes[static_cast<std::size_t>(b)] = 0.0;
  }
  const auto choice = select_path(PathQuery{request.pose, goal, params_}, votes);
  if (!choice || choice->no_path) {
    out.verdict = PlanVerdict::no_path;
    return out;
  }
  out.verdict = PlanVerdict::propose;
  out.primitive = choice->primitive;
  out.candidate = choice->candidate;
  return out;
}

}  // namespace mer::autonomy
