// ARB and ACM — the owners of the resources the kernel's command limits consult: ARB the
// resource grant (rescinded e.g. for a comm pass), ACM the activity constraints (OK to drive,
// the mobility software enable, the instrument arm's stow switch). Each tells the kernel of every
// change (and of every value once at the start).
#pragma once

#include <array>
#include <vector>

#include "mer/platform/scheduler.hpp"

namespace mer::platform {

class Resources final : public Object {
 public:
  Resources(ObjectId self, std::vector<kernel::Resource> owned) : self_(self), owned_(std::move(owned)) {}
  void receive(const Envelope& e, Bus& bus) override;
  void tick(double t_s, Bus& bus) override;
  void set(kernel::Resource r, bool value) noexcept;

 private:
  ObjectId self_;
  std::vector<kernel::Resource> owned_;
  std::array<bool, 4> value_{true, true, true, true};
  std::array<bool, 4> sent_{};
  std::array<bool, 4> announced_{};
};

}  // namespace mer::platform
