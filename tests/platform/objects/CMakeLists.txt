# Component tests: one flight-software object at a time on the component harness
# (tests/platform/support/component_harness.hpp), after F Prime's unit tests: post messages to
# the object, run its tick, assert on what it posts. Label `unit`.
mer_add_gtest(platform_objects_test LABELS unit
  SOURCES mot_test.cpp imu_test.cpp sapp_test.cpp drive_test.cpp krn_test.cpp resources_test.cpp cmd_test.cpp img_test.cpp nav_test.cpp mobm_test.cpp
  LIBS mer_platform mer_kernel_test_support)
target_include_directories(platform_objects_test PRIVATE
  ${PROJECT_SOURCE_DIR}/platform/src ${PROJECT_SOURCE_DIR}/tests/platform)
