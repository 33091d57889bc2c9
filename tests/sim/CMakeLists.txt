# tests/sim — the simulated world: terrain determinism, geometry, soils, and the Golombek–Rapp
# statistical acceptance test (issue 4, "sim/").
mer_add_gtest(sim_terrain_test LABELS sim SOURCES terrain_test.cpp LIBS mer_sim_terrain)
