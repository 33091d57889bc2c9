# tests/sim — the simulated world: terrain determinism, geometry, soils, and the Golombek–Rapp
# statistical acceptance test (issue 4, "sim/").
mer_add_gtest(sim_terrain_test LABELS sim SOURCES terrain_test.cpp LIBS mer_sim_terrain)
mer_add_gtest(sim_ground_truth_test LABELS sim SOURCES ground_truth_test.cpp
  LIBS mer_sim_truth fcl)
mer_add_gtest(sim_physics_test LABELS sim SOURCES physics_test.cpp LIBS mer_sim_physics)
# Outputs of `rover drive` (report.json, telemetry.csv, map.png, report.html); nlohmann_json parses
# report.json in the test only.
find_package(nlohmann_json 3 REQUIRED)
mer_add_gtest(sim_outputs_test LABELS sim SOURCES outputs_test.cpp
  LIBS mer_sim_outputs nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
# The simulator's rover model and the flight software's mobility geometry agree (one source:
# platform/rover_dimensions.hpp).
mer_add_gtest(sim_rover_dimensions_test LABELS sim SOURCES rover_dimensions_test.cpp
  LIBS mer_sim_physics mer_platform)
# The run record's map and visodom fields filled from the flight software's telemetry log.
mer_add_gtest(sim_perception_record_test LABELS sim SOURCES perception_record_test.cpp
  LIBS mer_sim_runner)
