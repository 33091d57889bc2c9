# Fuzzing the scenario path (ctest label `fuzz`): scenario_fuzz.cpp says what it checks. The
# default build runs its seeded mutation fuzzer for 50 s, each input in a forked child under a
# 1.5 GB address-space cap and a 30 s limit. With MER_FUZZ=ON (the nested clang build of
# tests/kernel/fuzz/run_fuzz.sh) the same target function is a libFuzzer harness.
if(MER_FUZZ)
  add_executable(scenario_libfuzzer scenario_fuzz.cpp)
  target_compile_definitions(scenario_libfuzzer PRIVATE MER_LIBFUZZER)
  target_link_libraries(scenario_libfuzzer PRIVATE mer_sim_scenario mer_sim_runner)
  target_compile_options(scenario_libfuzzer PRIVATE -fsanitize=fuzzer)
  target_link_options(scenario_libfuzzer PRIVATE -fsanitize=fuzzer)
  mer_strict_flags(scenario_libfuzzer)
else()
  add_executable(scenario_fuzz scenario_fuzz.cpp)
  target_link_libraries(scenario_fuzz PRIVATE mer_sim_scenario mer_sim_runner)
  mer_strict_flags(scenario_fuzz)
  add_test(NAME scenario_fuzz_smoke
    COMMAND scenario_fuzz --seconds 50 --seed 2006 --memory-mb 1536 --timeout-s 30
            --artifacts ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
  set_tests_properties(scenario_fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 180 RUN_SERIAL TRUE)
endif()
