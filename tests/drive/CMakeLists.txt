# tests/drive — whole simulated sols (label `scenario`).
#
# 1. Every scenario in scenarios/ (and scenarios/faults/) is run by the real `rover drive`; each
#    carries an `expect:` block (outcome per command, the Table 1 faults in order, where the rover
#    ends, hazard/keep-out bounds), and `rover drive` exits 3 when it is not met — so each ctest
#    fails exactly when the simulated rover, the flight software or the kernel misbehaves.
# 2. drive_runner_test (gtest): determinism (same scenario and seed => byte-identical report.json
#    without timing and telemetry.csv), directed-driving accuracy on flat ground, motors stopping in
#    the detecting cycle, nothing moving after a Motion error until CLEAR_MOTION_ERROR.
file(GLOB _mer_scenarios CONFIGURE_DEPENDS
  "${PROJECT_SOURCE_DIR}/scenarios/*.yaml"
  "${PROJECT_SOURCE_DIR}/scenarios/faults/*.yaml")
# scenarios/default.yaml is the built-in default (`rover drive` with no SCENARIO): a 100 m drive
# with no expect: block, so not a scenario test.
list(FILTER _mer_scenarios EXCLUDE REGEX "/default\\.yaml$")
foreach(_file IN LISTS _mer_scenarios)
  file(RELATIVE_PATH _rel "${PROJECT_SOURCE_DIR}/scenarios" "${_file}")
  string(REGEX REPLACE "\\.yaml$" "" _name "${_rel}")
  string(REPLACE "/" "." _name "${_name}")
  add_test(NAME scenario.${_name}
           COMMAND rover drive "${_file}" --quiet --out "${CMAKE_CURRENT_BINARY_DIR}/out/${_name}")
  set_tests_properties(scenario.${_name} PROPERTIES LABELS scenario TIMEOUT 600)
endforeach()

mer_add_gtest(drive_runner_test LABELS scenario
  SOURCES runner_test.cpp
  LIBS mer_sim_runner mer_sim_outputs)
target_compile_definitions(drive_runner_test PRIVATE
  MER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")

# 3. Runtime parameters per group (kernel, drive, sapp, nav; sim refused), whole sols.
mer_add_gtest(drive_runtime_params_test LABELS scenario
  SOURCES runtime_params_test.cpp
  LIBS mer_sim_runner)

# 4. The imaging seam in whole sols: pairs go back to IMG's pool every step; camera_fail → IMG.
mer_add_gtest(drive_imaging_test LABELS scenario
  SOURCES imaging_test.cpp
  LIBS mer_sim_runner)

# 5. The rover behaves like MER through the whole stack (issue 11): the scenarios that show it,
# checked on what their expect: blocks cannot say (hazard contacts, slip, slide, currents).
mer_add_gtest(drive_mobility_test LABELS scenario
  SOURCES mobility_drive_test.cpp
  LIBS mer_sim_runner mer_platform)
target_compile_definitions(drive_mobility_test PRIVATE
  MER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
