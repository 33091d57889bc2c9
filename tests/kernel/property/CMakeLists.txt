# Property tests of the kernel (ctest label `property`): the reference model and the rapidcheck
# stateful test that refines the kernel against it.

# The executable reference model, written from the kernel's documented rules (reusable by the
# exhaustive and differential tests).
add_library(mer_kernel_reference_model STATIC reference_model.cpp)
target_include_directories(mer_kernel_reference_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mer_kernel_reference_model PUBLIC mer_kernel)
mer_strict_flags(mer_kernel_reference_model)

# Built like mer_add_gtest, plus an ENVIRONMENT: ctest runs rapidcheck with a fixed seed so every
# run checks the same cases. More cases, another seed, or a replay:
#   RC_PARAMS="max_success=20000" <build>/tests/kernel/property/kernel_state_test
#   RC_PARAMS="seed=7 max_success=5000 max_size=300" <build>/tests/kernel/property/kernel_state_test
#   RC_PARAMS="reproduce=…"  (printed by a failing run)
add_executable(kernel_state_test kernel_state_test.cpp)
target_link_libraries(kernel_state_test PRIVATE mer_kernel_reference_model mer_kernel_test_support
                      rapidcheck_gtest rapidcheck GTest::gtest_main)
mer_strict_flags(kernel_state_test)
gtest_discover_tests(kernel_state_test
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS property
             ENVIRONMENT "RC_PARAMS=seed=2006 max_success=1000 max_size=200")
