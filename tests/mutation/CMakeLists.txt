# The seeded-mutant check (ctest label `mutation`): every kernel mutant of mutants.txt must be
# killed by the unit, exhaustive, property, FCL-differential, SPIN or Z3 checks. The runner
# configures its own build (MER_MUTATION_BUILD) beside this one; see run_mutants.sh.
if(MER_MUTATION_BUILD)
  return()  # inside the mutation build itself
endif()
add_test(NAME kernel_mutants
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_mutants.sh ${PROJECT_SOURCE_DIR}
          ${CMAKE_BINARY_DIR}/mutation ${CMAKE_CXX_COMPILER})
set_tests_properties(kernel_mutants PROPERTIES LABELS mutation TIMEOUT 3000 RUN_SERIAL TRUE)
