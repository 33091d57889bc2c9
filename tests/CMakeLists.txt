# tests/ — unit, property, scenario and fault-injection tests, mirroring the source tree.
# Labels (SPEC.md "Test labels"; README "Testing"): unit property exhaustive proof mutation analysis
# fuzz sim scenario stereo.
include(GoogleTest)
include(CTest)

# mer_add_gtest(<name>
#               SOURCES <file>...          required
#               [LABELS <label>...]        ctest labels, e.g. unit, property (SPEC.md)
#               [LIBS <target>...])        linked PRIVATE, besides GTest::gtest_main
#
# Builds the gtest executable <name> with mer_strict_flags and registers each of its test cases
# with ctest through gtest_discover_tests (DISCOVERY_TIMEOUT 60), each carrying LABELS. For a
# property test add rapidcheck_gtest to LIBS (#include <rapidcheck/gtest.h>); for mocks,
# GTest::gmock. Example:
#   mer_add_gtest(kernel_params_test LABELS unit SOURCES params_test.cpp LIBS mer_kernel)
function(mer_add_gtest name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "LABELS;SOURCES;LIBS")
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "mer_add_gtest(${name}): unexpected arguments: ${ARG_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "mer_add_gtest(${name}): SOURCES is required")
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  mer_strict_flags(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_LIST ${name}_TESTS)
  # Labels go on in a ctest include file of our own, read after the discovered tests: the
  # PROPERTIES option of gtest_discover_tests (CMake 3.25) flattens list values, so
  # `LABELS unit property` would reach ctest as LABELS=unit plus a stray property.
  if(ARG_LABELS)
    set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${name}_labels.cmake")
    file(WRITE "${labels_file}"
      "if(${name}_TESTS)\n"
      "  set_tests_properties(\${${name}_TESTS} PROPERTIES LABELS [==[${ARG_LABELS}]==])\n"
      "endif()\n")
    set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
  endif()
endfunction()

# mer_add_fuzz(<name>
#              SOURCES <file>...          required: the libFuzzer harness
#              LIBS <target>...           linked PRIVATE
#              CORPUS <dir>               the committed seed corpus
#              MAX_LEN <n>                libFuzzer's -max_len
#              SECONDS <n>)               how long the smoke run fuzzes
#
# libFuzzer needs clang, while the main build may be g++. So in the main build this only
# registers the smoke test <name>_smoke (label fuzz, RUN_SERIAL: every fuzz target shares one
# nested build), which runs tests/kernel/fuzz/run_fuzz.sh: that configures a nested clang-14 build
# (build/<preset>/fuzz, MER_FUZZ=ON, everything compiled with
# -fsanitize=fuzzer-no-link,address,undefined), builds only <name> there and fuzzes it for SECONDS
# from CORPUS. In that nested build (MER_FUZZ=ON) this builds the harness itself.
option(MER_FUZZ "Build the libFuzzer harnesses (nested clang build of run_fuzz.sh)" OFF)
function(mer_add_fuzz name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "CORPUS;MAX_LEN;SECONDS" "SOURCES;LIBS")
  if(ARG_UNPARSED_ARGUMENTS OR NOT ARG_SOURCES OR NOT ARG_CORPUS OR NOT ARG_MAX_LEN
     OR NOT ARG_SECONDS)
    message(FATAL_ERROR "mer_add_fuzz(${name}): SOURCES, CORPUS, MAX_LEN and SECONDS are required")
  endif()
  if(MER_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
      message(FATAL_ERROR
        "MER_FUZZ needs clang (libFuzzer); this build uses ${CMAKE_CXX_COMPILER_ID}")
    endif()
    add_executable(${name} ${ARG_SOURCES})
    target_link_libraries(${name} PRIVATE ${ARG_LIBS})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    mer_strict_flags(${name})
    return()
  endif()
  find_program(MER_FUZZ_CXX NAMES clang++-14 clang++)
  find_program(MER_FUZZ_CC NAMES clang-14 clang)
  if(NOT MER_FUZZ_CXX OR NOT MER_FUZZ_CC)
    message(WARNING "clang-14 not found: the ${name}_smoke test is not registered")
    return()
  endif()
  add_test(NAME ${name}_smoke
    COMMAND bash ${PROJECT_SOURCE_DIR}/tests/kernel/fuzz/run_fuzz.sh --source ${PROJECT_SOURCE_DIR}
            --build ${CMAKE_BINARY_DIR}/fuzz --cxx ${MER_FUZZ_CXX} --cc ${MER_FUZZ_CC}
            --target ${name} --corpus ${ARG_CORPUS} --max-len ${ARG_MAX_LEN}
            --seconds ${ARG_SECONDS})
  set_tests_properties(${name}_smoke PROPERTIES LABELS fuzz TIMEOUT 900 RUN_SERIAL TRUE)
endfunction()

if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/kernel/CMakeLists.txt")
  add_subdirectory(kernel)
endif()
add_subdirectory(cli)
add_subdirectory(specs)
add_subdirectory(mutation)
add_subdirectory(analysis)
add_subdirectory(platform)
add_subdirectory(sim)
add_subdirectory(scenario)
add_subdirectory(autonomy)
add_subdirectory(drive)
