# proofs/spin — SPIN over the Promela model extracted from the kernel (README.md here).
#
# Build: kernel_to_promela explores the real mer::kernel::step (tests/kernel/exhaustive's
# mer_kernel_explorer) and writes kernel.pml + kernel_tables.h into this build directory; the
# custom command re-runs whenever the kernel (through the generator's link), env.pml or
# specs/kernel.ltl changes. Nothing is edited by hand between the code and SPIN.
# Test (ctest -L proof): spin -a, gcc pan.c, ./pan for the safety run and for each `ltl` block of
# specs/kernel.ltl (one ctest test per property, found when CMake configures).
add_executable(kernel_to_promela kernel_to_promela.cpp)
target_link_libraries(kernel_to_promela PRIVATE mer_kernel_explorer)
mer_strict_flags(kernel_to_promela)

set(MER_SPIN_LTL "${PROJECT_SOURCE_DIR}/specs/kernel.ltl")
set(MER_SPIN_MODEL "${CMAKE_CURRENT_BINARY_DIR}/kernel.pml")
set(_tables "${CMAKE_CURRENT_BINARY_DIR}/kernel_tables.h")
set(_states "${CMAKE_CURRENT_BINARY_DIR}/kernel_states.txt")
add_custom_command(
  OUTPUT "${MER_SPIN_MODEL}" "${_tables}" "${_states}"
  COMMAND kernel_to_promela --env "${CMAKE_CURRENT_SOURCE_DIR}/env.pml" --ltl "${MER_SPIN_LTL}"
          --out "${MER_SPIN_MODEL}" --tables "${_tables}" --states "${_states}"
  DEPENDS kernel_to_promela "${CMAKE_CURRENT_SOURCE_DIR}/env.pml" "${MER_SPIN_LTL}"
  COMMENT "Extracting the kernel's Promela model (proofs/spin/kernel.pml)"
  VERBATIM)
add_custom_target(spin_model ALL DEPENDS "${MER_SPIN_MODEL}" "${_tables}")

find_program(MER_SPIN_EXECUTABLE spin)
if(NOT MER_SPIN_EXECUTABLE)
  message(WARNING "spin not found: the proof tests of proofs/spin are not registered")
  return()
endif()

set(_run ${CMAKE_COMMAND} -E env "SPIN=${MER_SPIN_EXECUTABLE}" "CC=${CMAKE_C_COMPILER}"
         sh "${CMAKE_CURRENT_SOURCE_DIR}/run_spin.sh")
set(_work "${CMAKE_CURRENT_BINARY_DIR}/runs")

add_test(NAME spin_build_safety COMMAND ${_run} build safety "${MER_SPIN_MODEL}" "${_work}/safety")
add_test(NAME spin_safety COMMAND ${_run} safety "${_work}/safety")
add_test(NAME spin_build_ltl COMMAND ${_run} build ltl "${MER_SPIN_MODEL}" "${_work}/ltl")
set_tests_properties(spin_build_safety PROPERTIES FIXTURES_SETUP spin_pan_safety)
set_tests_properties(spin_build_ltl PROPERTIES FIXTURES_SETUP spin_pan_ltl)
set_tests_properties(spin_safety PROPERTIES FIXTURES_REQUIRED spin_pan_safety)
set(_spin_tests spin_build_safety spin_safety spin_build_ltl)

# One test per property: the ltl blocks are read from specs/kernel.ltl, which therefore also
# re-runs CMake when it changes.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${MER_SPIN_LTL}")
file(STRINGS "${MER_SPIN_LTL}" _ltl_lines REGEX "^[ \t]*ltl[ \t]+[A-Za-z_][A-Za-z0-9_]*")
foreach(_line IN LISTS _ltl_lines)
  string(REGEX REPLACE "^[ \t]*ltl[ \t]+([A-Za-z_][A-Za-z0-9_]*).*" "\\1" _name "${_line}")
  add_test(NAME spin_ltl_${_name} COMMAND ${_run} ltl ${_name} "${_work}/ltl")
  set_tests_properties(spin_ltl_${_name} PROPERTIES FIXTURES_REQUIRED spin_pan_ltl)
  list(APPEND _spin_tests spin_ltl_${_name})
endforeach()
set_tests_properties(${_spin_tests} PROPERTIES LABELS proof TIMEOUT 120)
