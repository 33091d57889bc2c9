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
# The rover behaves like MER at the hardware boundary (issue 11): climbing, slopes and slip, rest,
# the rest freeze, corner straightening, starts it cannot settle on; the hidden truth from FCL.
mer_add_gtest(sim_mobility_test LABELS sim SOURCES mobility_test.cpp LIBS mer_sim_physics mer_sim_truth mer_platform)
