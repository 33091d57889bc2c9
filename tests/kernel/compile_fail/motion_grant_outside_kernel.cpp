// Must NOT compile: code outside kernel/ trying to mint a motion grant. [KRN-MOV-001]
// The ctest `kernel_motion_grant_is_private` compiles this file and passes only if the
// compiler rejects it; `..._control` compiles the same file with the forging line removed, so
// the test cannot pass merely because the file is broken for some other reason.
#include "mer/kernel/actions.hpp"

int main() {
  const mer::kernel::Primitive p = mer::kernel::Primitive::arc(0.0, 100.0);
#ifndef MER_CONTROL
  const mer::kernel::MotionGrant forged{1, 1, p, 1000000};
  return static_cast<int>(forged.serial());
#else
  return static_cast<int>(p.length_m) - 100;
#endif
}
