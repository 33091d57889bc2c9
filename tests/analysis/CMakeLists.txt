# tests/analysis — static analysis, object-code checks and sanitizer runs (ctest label
# `analysis`): DESIGN.md "How formally checked is earned" item 6. What each check is, how to run
# it by hand and what it found: README.md here. All of them: `scripts/test -L analysis`.
find_program(MER_CLANG_TIDY NAMES clang-tidy-22)
find_program(MER_CPPCHECK NAMES cppcheck)
find_program(MER_BASH NAMES bash REQUIRED)
set(_mer_analysis ${CMAKE_CURRENT_SOURCE_DIR})

# A translation unit for the test-support headers (tests/kernel/support/kernel_harness.hpp, the
# component harness and test devices of tests/platform/support/), so clang-tidy sees them with the
# project's flags (they are only ever included).
add_library(mer_analysis_headers OBJECT header_check.cpp)
target_link_libraries(mer_analysis_headers PRIVATE mer_kernel_test_support mer_platform)
target_include_directories(mer_analysis_headers PRIVATE ${PROJECT_SOURCE_DIR}/tests/platform)
mer_strict_flags(mer_analysis_headers)

# 1. clang-tidy: kernel/.clang-tidy for kernel/, the root profile for platform/, autonomy/, apps/
#    and the test support.
if(MER_CLANG_TIDY)
  # One test a part (kernel; platform + autonomy; sim + apps), so a finding names its part and
  # ctest spreads them. Each runs MER_ANALYSIS_JOBS (default 2) clang-tidy processes: tell ctest -j so.
  foreach(_part kernel flight sim)
    add_test(NAME analysis_clang_tidy_${_part}
      COMMAND ${MER_BASH} ${_mer_analysis}/clang_tidy.sh ${MER_CLANG_TIDY} ${CMAKE_BINARY_DIR}
              ${PROJECT_SOURCE_DIR} ${_part})
    set_tests_properties(analysis_clang_tidy_${_part} PROPERTIES LABELS analysis TIMEOUT 1500 PROCESSORS 2)
  endforeach()
else()
  message(WARNING "clang-tidy not found: the analysis_clang_tidy test is not registered")
endif()

# 2. cppcheck on kernel/, platform/, autonomy/ and apps/.
if(MER_CPPCHECK)
  add_test(NAME analysis_cppcheck
    COMMAND ${MER_BASH} ${_mer_analysis}/cppcheck.sh ${MER_CPPCHECK} ${PROJECT_SOURCE_DIR}
            ${CMAKE_BINARY_DIR})
  set_tests_properties(analysis_cppcheck PROPERTIES LABELS analysis TIMEOUT 300)
else()
  message(WARNING "cppcheck not found: the analysis_cppcheck test is not registered")
endif()

# 3a. The kernel's object code: no allocation, exception, abort, RTTI, I/O, clock or thread
#     symbol; undefined symbols only from an allow-list; no recursion across translation units.
add_test(NAME analysis_object_code
  COMMAND ${MER_BASH} ${_mer_analysis}/object_check.sh ${CMAKE_NM} $<TARGET_FILE:mer_kernel>)
set_tests_properties(analysis_object_code PROPERTIES LABELS analysis)

# ... and its self-test: on a library built to break every rule, every rule must fire.
add_library(mer_analysis_bad_objects STATIC fixtures/object/bad_a.cpp fixtures/object/bad_b.cpp)
add_test(NAME analysis_object_code_selftest
  COMMAND ${MER_BASH} ${_mer_analysis}/object_check.sh --self-test ${CMAKE_NM}
          $<TARGET_FILE:mer_analysis_bad_objects>)
set_tests_properties(analysis_object_code_selftest PROPERTIES LABELS analysis)

# 3b. Pattern lint over kernel/ sources (goto, setjmp, unbounded loops, heap, exceptions, RTTI,
#     virtual, std::function, threads, includes outside the standard library and kernel/).
add_test(NAME analysis_kernel_lint
  COMMAND ${MER_BASH} ${_mer_analysis}/kernel_lint.sh kernel
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME analysis_kernel_lint_selftest
  COMMAND ${MER_BASH} ${_mer_analysis}/kernel_lint.sh --self-test tests/analysis/fixtures/lint
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(analysis_kernel_lint analysis_kernel_lint_selftest PROPERTIES LABELS analysis)

# 4. The kernel's unit and property tests under ASan + UBSan, in a nested build tree
#    (build/<preset>/sanitize) that builds only those targets. Serial: it compiles.
if(NOT MER_SANITIZE)
  add_test(NAME analysis_sanitizers
    COMMAND ${MER_BASH} ${_mer_analysis}/sanitize.sh ${PROJECT_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/sanitize ${CMAKE_CXX_COMPILER} ${CMAKE_C_COMPILER}
            kernel_unit_test kernel_state_test)
  set_tests_properties(analysis_sanitizers PROPERTIES LABELS analysis TIMEOUT 900 RUN_SERIAL TRUE)
endif()
