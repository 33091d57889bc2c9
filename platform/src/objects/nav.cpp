// NAV: the Navigator as an object (nav.hpp).
#include "nav.hpp"

#include <array>
#include <memory>
#include <utility>

#include "param_mirror.hpp"

namespace mer::platform {

Nav::Nav(Navigator& navigator, ParamSet params, const ImagePool& images, TelemetryLog& log)
    : navigator_(navigator), params_(std::move(params)), images_(images), log_(log) {
  navigator_.configure(params_);
}

void Nav::receive(const Envelope& e, Bus& bus) {
  if (const auto* req = std::get_if<PlanRequest>(&e.body)) {
    on_plan(*req, bus);
  } else if (const auto* pc = std::get_if<ParamChanged>(&e.body)) {
    apply_param_change(params_, *pc, ObjectId::nav, log_, bus.now_s());
    navigator_.configure(params_);
  }
}

void Nav::on_plan(const PlanRequest& request, Bus& bus) {
  if (request.new_command) navigator_.begin(request.goal);
  if (request.attempt == 0) {
    blocked_.clear();
  } else if (last_candidate_ >= 0) {
    blocked_.push_back(last_candidate_);
  }
  // The step's pairs, as views into IMG's buffers (valid until released below).
  std::array<StereoPairView, kMaxPairsPerPlan> views{};
  std::size_t count = 0;
  for (std::size_t i = 0; i < request.image_count && i < kMaxPairsPerPlan; ++i) {
    const ImagePair& pair = request.images[i];
    const auto left = images_.view(pair.left);
    const auto right = images_.view(pair.right);
    if (!left || !right) {
      log_.add(bus.now_s(), NoteLog{"NAV: a stereo pair's buffers were not readable; planned without it"});
      continue;
    }
    views[count++] = StereoPairView{pair.camera, *left, *right, pair.exposure_s, pair.acquired};
  }
  PlanResult result = navigator_.plan(request, std::span<const StereoPairView>(views.data(), count), blocked_);
  result.map = navigator_.map();
  last_candidate_ = result.candidate;
  for (std::size_t i = 0; i < request.image_count && i < kMaxPairsPerPlan; ++i) {
    bus.post(ObjectId::nav, ObjectId::img, ImageRelease{request.images[i].left, request.images[i].right});
  }
  if (result.map.rows > 0 && result.map.cols > 0) {
    PlanDrawing drawing = navigator_.drawing();
    log_.add(bus.now_s(), GoodnessMapLog{result.candidate, std::make_shared<const kernel::GoodnessMap>(result.map),
                                         drawing.candidates.empty()
                                             ? nullptr
                                             : std::make_shared<const PlanDrawing>(std::move(drawing))});
  }
  bus.post(ObjectId::nav, ObjectId::mobm, result);
}

}  // namespace mer::platform
