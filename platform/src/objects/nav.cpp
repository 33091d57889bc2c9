// NAV: the Navigator as an object (nav.hpp).
#include "nav.hpp"

namespace mer::platform {

void Nav::receive(const Envelope& e, Bus& bus) {
  const auto* req = std::get_if<PlanRequest>(&e.body);
  if (req == nullptr) return;
  if (req->new_command) navigator_.begin(req->goal);
  if (req->attempt == 0) {
    blocked_.clear();
  } else if (last_candidate_ >= 0) {
    blocked_.push_back(last_candidate_);
  }
  PlanResult result = navigator_.plan(*req, blocked_);
  result.map = navigator_.map();
  last_candidate_ = result.candidate;
  bus.post(ObjectId::nav, ObjectId::mobm, result);
}

}  // namespace mer::platform
