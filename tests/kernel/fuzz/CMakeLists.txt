# Fuzzing the kernel (ctest label `fuzz`): a libFuzzer harness over byte-encoded event sequences,
# with the reference model of tests/kernel/property as the oracle (kernel_fuzz.cpp says what it
# checks; README.md in tests/analysis says how to run it longer).
#
# libFuzzer needs clang, while the main build may be g++. So the main build only registers the
# smoke test, and run_fuzz.sh configures a nested clang-14 build (build/<preset>/fuzz, MER_FUZZ=ON,
# everything compiled with -fsanitize=fuzzer-no-link,address,undefined), builds only kernel_fuzz
# there and runs it for 60 s from the seed corpus in corpus/.
option(MER_FUZZ "Build the libFuzzer harness (nested clang build of run_fuzz.sh)" OFF)

if(MER_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MER_FUZZ needs clang (libFuzzer); this build uses ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_executable(kernel_fuzz kernel_fuzz.cpp)
  target_link_libraries(kernel_fuzz PRIVATE mer_kernel_reference_model mer_kernel_test_support)
  target_compile_options(kernel_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(kernel_fuzz PRIVATE -fsanitize=fuzzer)
  mer_strict_flags(kernel_fuzz)
else()
  find_program(MER_FUZZ_CXX NAMES clang++-14 clang++)
  find_program(MER_FUZZ_CC NAMES clang-14 clang)
  if(MER_FUZZ_CXX AND MER_FUZZ_CC)
    add_test(NAME kernel_fuzz_smoke
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh --source ${PROJECT_SOURCE_DIR}
              --build ${CMAKE_BINARY_DIR}/fuzz --cxx ${MER_FUZZ_CXX} --cc ${MER_FUZZ_CC}
              --seconds 60)
    set_tests_properties(kernel_fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE)
  else()
    message(WARNING "clang-14 not found: the kernel_fuzz_smoke test is not registered")
  endif()
endif()
