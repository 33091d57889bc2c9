// A real MotionGrant for component tests: only the kernel can mint one (KRN-MOV-001), so this
// asks a ready kernel to admit the command and takes the grant out of its AdmitMotion.
#pragma once

#include <stdexcept>

#include "kernel_harness.hpp"

namespace mer::platform::test {

[[nodiscard]] inline kernel::MotionGrant grant_for(const kernel::CommandBody& command,
                                                   kernel::CommandId id = 1) {
  kernel::testing::KernelDriver k = kernel::testing::KernelDriver::ready();
  const kernel::ActionList a = k.command(id, command);
  const auto* admit = a.find<kernel::AdmitMotion>();
  if (admit == nullptr) throw std::logic_error("the kernel did not admit the test command");
  return admit->grant;
}

}  // namespace mer::platform::test
