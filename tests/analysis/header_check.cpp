// A translation unit for headers that no source of ours compiles on its own, so that clang-tidy
// (analysis_clang_tidy) sees them with the project's flags and compile_commands.json entry.
#include "kernel_harness.hpp"
#include "support/component_harness.hpp"
#include "support/grants.hpp"
#include "support/test_devices.hpp"
