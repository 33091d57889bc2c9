# tests/cli — the `rover` command line against SPEC.md: runs the built binary and checks exit
# codes, stdout and stderr (cli_support.hpp runs it).
mer_add_gtest(rover_cli_test LABELS unit SOURCES rover_cli_test.cpp LIBS mer_kernel mer_version)
target_compile_definitions(rover_cli_test PRIVATE MER_ROVER_EXE="$<TARGET_FILE:rover>")
add_dependencies(rover_cli_test rover)

# `rover stereo`: outputs, points with models, bad input. Writes its pairs with the synthetic
# scenes of tests/autonomy and reads the PNG outputs back with OpenCV.
mer_add_gtest(rover_stereo_cli_test LABELS unit SOURCES rover_stereo_cli_test.cpp
  LIBS mer_platform mer_camera_json opencv_core opencv_imgcodecs)
target_compile_definitions(rover_stereo_cli_test PRIVATE MER_ROVER_EXE="$<TARGET_FILE:rover>")
add_dependencies(rover_stereo_cli_test rover)

# `rover campaign` (issue 12, label campaign): jobs, shards + merge, resume, a SIGKILL, replay,
# bad input, on scenarios/campaign-faults.yaml (~40 short runs in all).
mer_add_gtest(rover_campaign_cli_test LABELS campaign SOURCES rover_campaign_cli_test.cpp
  LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(rover_campaign_cli_test PRIVATE MER_ROVER_EXE="$<TARGET_FILE:rover>"
  MER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(rover_campaign_cli_test rover)

# The campaign on a real single-node Slurm (munged + slurmctld + slurmd on localhost, a 4-task
# array, merge == one process). Skipped (exit 77, one line) where the daemons cannot start: not
# root, or slurm-wlm/munge not installed.
add_test(NAME rover_campaign_slurm_test
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/slurm_campaign_test.sh" "$<TARGET_FILE:rover>"
          "${PROJECT_SOURCE_DIR}/scenarios/campaign-faults.yaml" "${PROJECT_SOURCE_DIR}")
set_tests_properties(rover_campaign_slurm_test PROPERTIES LABELS campaign SKIP_RETURN_CODE 77 TIMEOUT 300)

# The Slurm test killed as a ctest timeout kills it (SIGKILL to it and its descendants): its
# watchdog stops the cluster; no daemon, step or job survives (local-cluster.sh pids). Skipped
# (77) where the cluster cannot start.
add_test(NAME rover_campaign_slurm_kill_test
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/slurm_kill_test.sh" "$<TARGET_FILE:rover>"
          "${PROJECT_SOURCE_DIR}/scenarios/campaign-faults.yaml" "${PROJECT_SOURCE_DIR}")
set_tests_properties(rover_campaign_slurm_kill_test PROPERTIES LABELS campaign SKIP_RETURN_CODE 77 TIMEOUT 120)

# The GNU parallel recipe (scripts/slurm/campaign-parallel.sh, 3 shards, merge == one process,
# a rerun redoes nothing). Skipped (exit 77, one line) where GNU parallel is not installed.
add_test(NAME rover_campaign_parallel_test
  COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/parallel_campaign_test.sh" "$<TARGET_FILE:rover>"
          "${PROJECT_SOURCE_DIR}/scenarios/campaign-faults.yaml" "${PROJECT_SOURCE_DIR}")
set_tests_properties(rover_campaign_parallel_test PROPERTIES LABELS campaign SKIP_RETURN_CODE 77 TIMEOUT 300)

# report.html and campaign.html in headless Chromium (label campaign): no errors, every image
# decoded, every plot laid out and drawn, a screenshot that is not blank. Skipped with one line
# where chromium is not installed.
mer_add_gtest(rover_pages_browser_test LABELS campaign SOURCES rover_pages_browser_test.cpp
  LIBS nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
target_compile_definitions(rover_pages_browser_test PRIVATE MER_ROVER_EXE="$<TARGET_FILE:rover>"
  MER_SCENARIO_DIR="${PROJECT_SOURCE_DIR}/scenarios")
add_dependencies(rover_pages_browser_test rover)
