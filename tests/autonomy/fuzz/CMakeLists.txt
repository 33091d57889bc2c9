# Fuzzing the stereo pipeline (ctest label `fuzz`): stereo_fuzz.cpp says what it checks. Built
# only in the nested clang build of tests/kernel/fuzz/run_fuzz.sh (MER_FUZZ=ON); the main build
# registers the smoke run, which shares that nested build with the kernel's (RUN_SERIAL).
if(MER_FUZZ)
  add_executable(stereo_fuzz stereo_fuzz.cpp)
  target_link_libraries(stereo_fuzz PRIVATE mer_autonomy mer_platform)
  target_compile_options(stereo_fuzz PRIVATE -fsanitize=fuzzer)
  target_link_options(stereo_fuzz PRIVATE -fsanitize=fuzzer)
  mer_strict_flags(stereo_fuzz)
else()
  find_program(MER_FUZZ_CXX NAMES clang++-14 clang++)
  find_program(MER_FUZZ_CC NAMES clang-14 clang)
  if(MER_FUZZ_CXX AND MER_FUZZ_CC)
    add_test(NAME stereo_fuzz_smoke
      COMMAND bash ${PROJECT_SOURCE_DIR}/tests/kernel/fuzz/run_fuzz.sh --source ${PROJECT_SOURCE_DIR}
              --build ${CMAKE_BINARY_DIR}/fuzz --cxx ${MER_FUZZ_CXX} --cc ${MER_FUZZ_CC}
              --target stereo_fuzz --corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus --max-len 9000
              --seconds 25)
    set_tests_properties(stereo_fuzz_smoke PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE)
  else()
    message(WARNING "clang-14 not found: the stereo_fuzz_smoke test is not registered")
  endif()
endif()
