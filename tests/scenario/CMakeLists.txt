# tests/scenario — the scenario files: the strict loader (every malformed-input class, with its
# line and message), the scenario library in scenarios/ and the built-in default, a rapidcheck
# mutation property, and `rover check` run as a user runs it (exit codes and messages).
mer_add_gtest(scenario_load_test LABELS scenario unit
  SOURCES scenario_load_test.cpp
  LIBS mer_sim_scenario)
target_compile_definitions(scenario_load_test PRIVATE
  MER_SCENARIOS_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# The documented bounds of every number and list, and the reader's refusals (CR line endings,
# deep nesting, a FIFO): each at the user's line and key.
mer_add_gtest(scenario_bounds_test LABELS scenario unit SOURCES scenario_bounds_test.cpp LIBS mer_sim_scenario)

# The generic strict YAML reader alone (an internal header of sim/src).
mer_add_gtest(strict_yaml_test LABELS scenario unit SOURCES strict_yaml_test.cpp LIBS mer_sim_yaml)

mer_add_gtest(scenario_property_test LABELS scenario property
  SOURCES scenario_property_test.cpp
  LIBS mer_sim_scenario rapidcheck_gtest)

# `rover check`: check_expect.sh ROVER EXIT PHRASE ARGS... (each test in its own directory).
set(_check "${CMAKE_CURRENT_SOURCE_DIR}/check_expect.sh")
set(_malformed "${CMAKE_CURRENT_SOURCE_DIR}/malformed")
function(mer_scenario_check_test name exit_code phrase)
  set(dir "${CMAKE_CURRENT_BINARY_DIR}/check/${name}")
  file(MAKE_DIRECTORY "${dir}")
  add_test(NAME scenario_check.${name}
           COMMAND sh "${_check}" "$<TARGET_FILE:rover>" ${exit_code} "${phrase}" ${ARGN}
           WORKING_DIRECTORY "${dir}")
  set_tests_properties(scenario_check.${name} PROPERTIES LABELS "scenario;unit" TIMEOUT 30)
endfunction()

file(GLOB _mer_library_scenarios CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/scenarios/*.yaml" "${PROJECT_SOURCE_DIR}/scenarios/faults/*.yaml")
mer_scenario_check_test(library_all_ok 0 "OK ${PROJECT_SOURCE_DIR}/scenarios/faults/sw_disable.yaml: fault-sw-disable, 1 commands, 1 faults"
  ${_mer_library_scenarios})
mer_scenario_check_test(flat_arcs_ok 0 "flat-arcs.yaml: flat-arcs, 4 commands, 0 faults"
  "${PROJECT_SOURCE_DIR}/scenarios/flat-arcs.yaml")
mer_scenario_check_test(unknown_key 2
  "${_malformed}/unknown_key.yaml:7: sequence[1].radius: unknown key for ARC" "${_malformed}/unknown_key.yaml")
mer_scenario_check_test(mode_not_allowed 2
  "${_malformed}/mode_not_allowed.yaml:8: sequence[0].mode: mode 'autonav' is not allowed for ARC"
  "${_malformed}/mode_not_allowed.yaml")
mer_scenario_check_test(syntax_error 2 "${_malformed}/syntax_error.yaml:7: YAML syntax error"
  "${_malformed}/syntax_error.yaml")
mer_scenario_check_test(nan_value 2
  "${_malformed}/nan_value.yaml:5: rover.heading_deg: must be a finite number" "${_malformed}/nan_value.yaml")
mer_scenario_check_test(duplicate_key 2
  "${_malformed}/duplicate_key.yaml:7: seed: duplicate key (first given on line 3)"
  "${_malformed}/duplicate_key.yaml")
mer_scenario_check_test(bad_fault_target 2
  "${_malformed}/bad_fault_target.yaml:8: faults[0].target: unknown motor 'wheel_xx'"
  "${_malformed}/bad_fault_target.yaml")
mer_scenario_check_test(not_a_mapping 2 "${_malformed}/not_a_mapping.yaml:2: the top level must be a mapping"
  "${_malformed}/not_a_mapping.yaml")
mer_scenario_check_test(binary_file 2 "bin.yaml:2: not a text file: a NUL byte" "@binary:bin.yaml")
mer_scenario_check_test(missing_file 2 "none.yaml: cannot open: No such file or directory" none.yaml)
# The first bad file stops the run: the good one before it is reported, nothing after it.
mer_scenario_check_test(stops_at_first_bad 2 "unknown_key.yaml:7"
  "${PROJECT_SOURCE_DIR}/scenarios/flat-arcs.yaml" "${_malformed}/unknown_key.yaml"
  "${_malformed}/nan_value.yaml")
mer_scenario_check_test(no_arguments 2 "no scenario file given")
mer_scenario_check_test(unknown_option 2 "unknown option '--strict'" --strict)
mer_scenario_check_test(help 0 "usage: rover check SCENARIO..." --help)
add_subdirectory(fuzz)
