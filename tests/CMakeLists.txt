# tests/ — unit, property, scenario and fault-injection tests, mirroring the source tree.
# Labels (SPEC.md "Test labels"): unit property exhaustive proof mutation analysis fuzz sim scenario.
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
