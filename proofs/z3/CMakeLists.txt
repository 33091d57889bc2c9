# proofs/z3 — Z3 proofs of the kernel's numeric guards, instantiated from guards.hpp itself
# (README.md). One ctest, label `proof`: guard_proofs proves every property, dumps each proof
# obligation as SMT-LIB2 into smt2/ here, and cross-checks every dump with cvc5 (in a second
# thread, hence PROCESSORS 2).
find_package(Threads REQUIRED)
find_program(MER_CVC5_EXECUTABLE cvc5 DOC "cvc5, the second solver the SMT-LIB2 dumps are checked with")
if(NOT MER_CVC5_EXECUTABLE)
  message(WARNING "cvc5 not found (Debian package cvc5): the Z3 proofs run without their cvc5 cross-check")
endif()

add_executable(guard_proofs guard_proofs.cpp runner.cpp symbolic.cpp)
target_link_libraries(guard_proofs PRIVATE mer_kernel PkgConfig::Z3 Threads::Threads)
mer_strict_flags(guard_proofs)

set(_mer_z3_args --dump-dir "${CMAKE_CURRENT_BINARY_DIR}/smt2" --timeout-ms 30000)
if(MER_CVC5_EXECUTABLE)
  list(APPEND _mer_z3_args --cvc5 "${MER_CVC5_EXECUTABLE}")
endif()
add_test(NAME z3_guard_proofs COMMAND guard_proofs ${_mer_z3_args})
set_tests_properties(z3_guard_proofs PROPERTIES LABELS proof TIMEOUT 600 PROCESSORS 2)
unset(_mer_z3_args)

# The mutation build (tests/mutation): the proofs compiled once more for each mutant that
# changes guards.hpp, so Z3 checks the mutated guard source itself.
if(MER_MUTATION_BUILD)
  file(STRINGS "${PROJECT_SOURCE_DIR}/tests/mutation/mutants.txt" _guard_mutants
       REGEX "^[0-9]+ \\|.*\\| guards\\.hpp")
  foreach(_line IN LISTS _guard_mutants)
    string(REGEX REPLACE "^([0-9]+) .*" "\\1" _k "${_line}")
    add_executable(guard_proofs_m${_k} guard_proofs.cpp runner.cpp symbolic.cpp)
    target_link_libraries(guard_proofs_m${_k} PRIVATE mer_kernel PkgConfig::Z3 Threads::Threads)
    target_compile_definitions(guard_proofs_m${_k} PRIVATE MER_KERNEL_MUTANT=${_k})
    mer_strict_flags(guard_proofs_m${_k})
  endforeach()
endif()
