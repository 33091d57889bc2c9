# Kernel tests. Each sub-folder is one kind of evidence (SPEC.md labels).
add_library(mer_kernel_test_support INTERFACE)
target_include_directories(mer_kernel_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(mer_kernel_test_support INTERFACE mer_kernel)

mer_add_gtest(kernel_unit_test LABELS unit
  SOURCES unit/faults_test.cpp unit/params_test.cpp unit/guards_test.cpp unit/gate_test.cpp
          unit/kernel_test.cpp unit/keepout_realtime_test.cpp unit/boundaries_test.cpp
          unit/no_alloc_test.cpp
  LIBS mer_kernel_test_support)

# The mutation build (tests/mutation): guards.hpp is header templates, so kernel_unit_test,
# compiled once, calls its own copy of each guard. The guard tests are compiled once more per
# mutant of guards.hpp, which makes them the unit layer of that mutant (not registered in ctest:
# run_mutants.sh runs them).
if(MER_MUTATION_BUILD)
  file(STRINGS "${PROJECT_SOURCE_DIR}/tests/mutation/mutants.txt" _guard_mutants
       REGEX "^[0-9]+ \\|.*\\| guards\\.hpp")
  foreach(_line IN LISTS _guard_mutants)
    string(REGEX REPLACE "^([0-9]+) .*" "\\1" _k "${_line}")
    add_executable(kernel_guards_test_m${_k} unit/guards_test.cpp)
    target_link_libraries(kernel_guards_test_m${_k} PRIVATE mer_kernel_test_support GTest::gtest_main)
    target_compile_definitions(kernel_guards_test_m${_k} PRIVATE MER_KERNEL_MUTANT=${_k})
    mer_strict_flags(kernel_guards_test_m${_k})
  endforeach()
endif()

# KRN-MOV-001: only the kernel can construct a MotionGrant. The forging file must fail to
# compile; the control build (forging line removed) must succeed.
foreach(variant forge control)
  set(defs "")
  if(variant STREQUAL "control")
    set(defs -DMER_CONTROL)
  endif()
  add_test(NAME kernel_motion_grant_${variant}
    COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${defs}
            -I${PROJECT_SOURCE_DIR}/kernel/include
            ${CMAKE_CURRENT_SOURCE_DIR}/compile_fail/motion_grant_outside_kernel.cpp)
  set_tests_properties(kernel_motion_grant_${variant} PROPERTIES LABELS "unit")
endforeach()
set_tests_properties(kernel_motion_grant_forge PROPERTIES WILL_FAIL TRUE)

foreach(sub property exhaustive fcl fuzz)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt")
    add_subdirectory(${sub})
  endif()
endforeach()
