// ARB and ACM (resources.hpp).
#include "resources.hpp"

#include <algorithm>

namespace mer::platform {

void Resources::set(kernel::Resource r, bool value) noexcept { value_[static_cast<std::size_t>(r)] = value; }

void Resources::receive(const Envelope& e, Bus& /*bus*/) {
  // ACM watches the instrument arm's stow switch (an activity constraint on driving).
  if (const auto* m = std::get_if<MotorStatus>(&e.body)) {
    if (std::find(owned_.begin(), owned_.end(), kernel::Resource::idd_stowed) != owned_.end()) {
      set(kernel::Resource::idd_stowed, m->idd_stowed);
    }
  }
}

void Resources::tick(double /*t_s*/, Bus& bus) {
  for (const kernel::Resource r : owned_) {
    const auto i = static_cast<std::size_t>(r);
    if (!announced_[i] || sent_[i] != value_[i]) {
      bus.post(self_, ObjectId::krn, KernelInput{kernel::ResourceChange{r, value_[i]}});
      announced_[i] = true;
      sent_[i] = value_[i];
    }
  }
}

}  // namespace mer::platform
