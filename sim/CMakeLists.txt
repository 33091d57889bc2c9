# sim/ — the simulated world. So far: the terrain library (height field, slope, hills, loose soil,
# Golombek–Rapp rocks). Bullet, FCL, sensors and the scenario runner come later (sim/README.md).
add_library(mer_sim_terrain
  src/terrain.cpp)
target_sources(mer_sim_terrain PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/terrain.hpp)
target_include_directories(mer_sim_terrain PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(mer_sim_terrain PUBLIC tl::expected)
target_compile_features(mer_sim_terrain PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_terrain)

# mer_sim_physics: the Bullet rover (rover_physics), its 1 kHz motor controllers and the sensor
# synthesis, tied together by SimHardware (the platform::HardwareFrame exchange). sim/README.md.
add_library(mer_sim_physics
  src/rover_physics.cpp
  src/motor_controller.cpp
  src/sensors.cpp
  src/sim_hardware.cpp)
target_sources(mer_sim_physics PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/rover_physics.hpp
  include/mer/sim/motor_controller.hpp
  include/mer/sim/sensors.hpp
  include/mer/sim/sim_hardware.hpp)
target_include_directories(mer_sim_physics PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(mer_sim_physics PUBLIC mer_sim_terrain mer_platform mer::bullet tl::expected)
target_compile_features(mer_sim_physics PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_physics)

# The simulator layer's parameters (sim.*) and the whole registry: flight tables + these.
add_library(mer_sim_params
  src/sim_params.cpp)
target_sources(mer_sim_params PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/sim_params.hpp)
target_link_libraries(mer_sim_params PUBLIC mer_platform)
target_compile_features(mer_sim_params PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_params)

# The simulated camera device below platform/camera.hpp (uniform frames until issue 9's renderer).
add_library(mer_sim_camera
  src/sim_camera.cpp)
target_sources(mer_sim_camera PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/sim_camera.hpp)
target_link_libraries(mer_sim_camera PUBLIC mer_platform tl::expected)
target_compile_features(mer_sim_camera PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_camera)

# Scenario files (SPEC.md "Scenario files"): strict YAML loading into mer::sim::Scenario.
# yaml-cpp stays inside src/scenario.cpp (the adapter); the header speaks only our types.
add_library(mer_sim_scenario
  src/scenario.cpp)
target_sources(mer_sim_scenario PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/scenario.hpp)
target_link_libraries(mer_sim_scenario PUBLIC mer_sim_terrain mer_sim_params mer_platform mer_kernel tl::expected
                                       PRIVATE yaml-cpp)
target_compile_features(mer_sim_scenario PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_scenario)

# The FCL ground truth (safety oracle): hazard contacts, clearance, keep-outs, tilt (ground_truth.hpp).
add_library(mer_sim_truth
  src/ground_truth.cpp)
target_sources(mer_sim_truth PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/ground_truth.hpp)
target_link_libraries(mer_sim_truth PUBLIC mer_sim_terrain mer_platform mer_kernel fcl tl::expected)
mer_strict_flags(mer_sim_truth)

# The outputs of `rover drive --out DIR` (SPEC.md "Outputs"): report.json, telemetry.csv, map.png,
# report.html and the stdout summary, written from a RunRecord. An adapter: OpenCV draws the map.
add_library(mer_sim_outputs
  src/outputs.cpp)
target_sources(mer_sim_outputs PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/outputs.hpp)
target_include_directories(mer_sim_outputs PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(mer_sim_outputs
  PUBLIC mer_sim_terrain mer_kernel tl::expected
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_features(mer_sim_outputs PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_outputs)

# The scenario runner (runner.hpp): terrain + SimHardware + FlightSoftware (platform objects, the
# kernel, autonomy's navigator) + the fault injector + GroundTruth, stepped at 8 Hz into a RunRecord.
add_library(mer_sim_runner
  src/runner.cpp
  src/perception_record.cpp)
target_sources(mer_sim_runner PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/runner.hpp
  include/mer/sim/run_record.hpp
  include/mer/sim/perception_record.hpp)
target_link_libraries(mer_sim_runner PUBLIC mer_sim_params mer_sim_camera mer_sim_scenario mer_sim_physics mer_sim_truth mer_autonomy
                                            mer_platform mer_version tl::expected)
target_compile_features(mer_sim_runner PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_runner)
