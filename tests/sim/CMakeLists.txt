# tests/sim — the simulated world: terrain determinism, geometry, soils, and the Golombek–Rapp
# statistical acceptance test (issue 4, "sim/").
mer_add_gtest(sim_terrain_test LABELS sim SOURCES terrain_test.cpp LIBS mer_sim_terrain)
mer_add_gtest(sim_ground_truth_test LABELS sim SOURCES ground_truth_test.cpp
  LIBS mer_sim_truth fcl)
mer_add_gtest(sim_physics_test LABELS sim SOURCES physics_test.cpp LIBS mer_sim_physics)
# Outputs of `rover drive`: one test file per writer (outputs/), golden files in outputs/golden
# (MER_UPDATE_GOLDEN=1 rewrites them). The SVG plot pieces are an internal header of sim/src.
mer_add_gtest(sim_outputs_test LABELS sim
  SOURCES outputs/text_test.cpp outputs/report_json_test.cpp outputs/telemetry_csv_test.cpp
          outputs/map_png_test.cpp outputs/report_html_test.cpp outputs/summary_test.cpp
  LIBS mer_sim_outputs nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
target_include_directories(sim_outputs_test PRIVATE "${PROJECT_SOURCE_DIR}/sim/src")
target_compile_definitions(sim_outputs_test PRIVATE
  MER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/outputs/golden")
# Publishing the outputs (outputs/output_dir.hpp): one complete set after a kill at any step, a
# lock, signals, a tmpfs mount point (mounted by the test as root; skipped with one line otherwise).
mer_add_gtest(sim_output_dir_test LABELS sim unit SOURCES outputs/output_dir_test.cpp
  LIBS mer_sim_outputs nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
target_include_directories(sim_output_dir_test PRIVATE "${PROJECT_SOURCE_DIR}/sim/src")
target_compile_definitions(sim_output_dir_test PRIVATE
  MER_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/outputs/golden")

# The fault injector alone, against a recording sink (no simulator, no flight software).
mer_add_gtest(sim_fault_injector_test LABELS sim unit SOURCES fault_injector_test.cpp LIBS mer_sim_runner)
# The run recorder alone: a scripted telemetry log (grants minted by the real kernel through the
# kernel tests' harness) gives the expected record.
mer_add_gtest(sim_run_recorder_test LABELS sim unit SOURCES run_recorder_test.cpp
  LIBS mer_sim_runner mer_kernel_test_support)
# The shared world index (terrain tiles, rock grid, grid walks) against brute force.
mer_add_gtest(sim_world_index_test LABELS sim unit SOURCES world_index_test.cpp LIBS mer_sim_world)

# The simulator's rover model and the flight software's mobility geometry agree (one source:
# platform/rover_dimensions.hpp).
mer_add_gtest(sim_rover_dimensions_test LABELS sim SOURCES rover_dimensions_test.cpp
  LIBS mer_sim_physics mer_platform)
# The run record's map and visodom fields filled from the flight software's telemetry log.
mer_add_gtest(sim_perception_record_test LABELS sim SOURCES perception_record_test.cpp
  LIBS mer_sim_runner)
# The rover behaves like MER at the hardware boundary (issue 11): climbing, slopes and slip, rest,
# the rest freeze, corner straightening, starts it cannot settle on; the hidden truth from FCL.
mer_add_gtest(sim_mobility_test LABELS sim SOURCES mobility_test.cpp LIBS mer_sim_physics mer_sim_truth mer_platform)

# The cameras' renderer: ranges against closed forms through every model kind, rock faces, the sun,
# shadows, the rover's parts in the HAZCAMs, noise and determinism.
mer_add_gtest(sim_renderer_test LABELS sim unit SOURCES renderer_test.cpp LIBS mer_sim_render)
# Rendered VL-I pairs (front HAZCAM, NAVCAM) through the stereo pipeline against the true range
# (issue 9: >= 95 % within 1 px, the paper's yields, no point on the rover).
mer_add_gtest(sim_rendered_stereo_test LABELS sim stereo SOURCES rendered_stereo_test.cpp
  LIBS mer_sim_render mer_autonomy)

# The fixed vehicle masks: stored tables == the rover's fixed geometry through the camera models,
# a render of the rover shows its fixed parts only inside them, their useful size against Table 3.
mer_add_gtest(sim_vehicle_mask_test LABELS sim unit SOURCES vehicle_mask_test.cpp LIBS mer_sim_render)

# Terrains the tests above share (support/test_terrains.hpp).
foreach(_t sim_ground_truth_test sim_renderer_test sim_rendered_stereo_test sim_vehicle_mask_test)
  target_include_directories(${_t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# The campaign core (sim/campaign): monitors, plan, results, run log (label campaign).
add_subdirectory(campaign)
