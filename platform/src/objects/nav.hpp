// NAV — the navigation object: runs the autonomy layer's Navigator (navigator.hpp) on MOBM's
// plan requests, blocking the candidates the kernel vetoed for the step.
#pragma once

#include <vector>

#include "mer/platform/navigator.hpp"
#include "mer/platform/scheduler.hpp"

namespace mer::platform {

class Nav final : public Object {
 public:
  explicit Nav(Navigator& navigator) : navigator_(navigator) {}
  void receive(const Envelope& e, Bus& bus) override;

 private:
  Navigator& navigator_;
  std::vector<int> blocked_;
  int last_candidate_ = -1;
};

}  // namespace mer::platform
