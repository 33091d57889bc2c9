# sim/ — the simulated world (README.md): terrain and rocks, the shared world index, the Bullet
# rover and its sensors, the FCL ground truth, scenario loading, the fault injector, the run
# recorder and the loop, and the report writers. Each outside library stays in one adapter:
# yaml-cpp in mer_sim_yaml, Bullet in mer_sim_physics, FCL in mer_sim_truth, OpenCV and
# nlohmann-json in mer_sim_outputs; the public headers speak our types only.

# mer_sim_library(<name> SOURCES <src>... [HEADERS <public header>...]
#                 [PUBLIC_LIBS <target>...] [PRIVATE_LIBS <target>...])
# A static library of sim/ with its public headers (include/, listed as a header file set), the
# internal headers of src/ visible to its own sources, C++20 and the strict flags.
function(mer_sim_library name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "" "" "SOURCES;HEADERS;PUBLIC_LIBS;PRIVATE_LIBS")
  add_library(${name} ${ARG_SOURCES})
  if(ARG_HEADERS)
    target_sources(${name} PUBLIC FILE_SET HEADERS BASE_DIRS include FILES ${ARG_HEADERS})
  endif()
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include"
                                     PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
  target_link_libraries(${name} PUBLIC ${ARG_PUBLIC_LIBS} tl::expected PRIVATE ${ARG_PRIVATE_LIBS})
  target_compile_features(${name} PUBLIC cxx_std_20)
  mer_strict_flags(${name})
endfunction()

# The simulator's vocabulary (types.hpp: profiles, commands, outcomes, fault kinds, ground-truth
# parts) and the input-error value; header-only.
add_library(mer_sim_types INTERFACE)
target_sources(mer_sim_types INTERFACE FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/types.hpp
  include/mer/sim/utf8.hpp
  include/mer/sim/input_error.hpp
  include/mer/sim/run_record.hpp
  include/mer/sim/footprint.hpp)
target_include_directories(mer_sim_types INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(mer_sim_types INTERFACE mer_kernel mer_platform)

# Terrain: height field, slope, hills, loose soil, Golombek–Rapp rocks.
mer_sim_library(mer_sim_terrain
  SOURCES src/terrain.cpp src/rock_shape.cpp
  HEADERS include/mer/sim/terrain.hpp include/mer/sim/rock_shape.hpp
  PUBLIC_LIBS mer_platform)

# The world index (terrain tiles, rock grid) the ground truth and the image renderer query.
mer_sim_library(mer_sim_world
  SOURCES src/world_index.cpp
  HEADERS include/mer/sim/world_index.hpp
  PUBLIC_LIBS mer_sim_terrain mer_platform)

# mer_sim_physics: the Bullet rover (rover_physics), its 1 kHz motor controllers and the sensor
# synthesis, tied together by SimHardware (the platform::HardwareFrame exchange). sim/README.md.
mer_sim_library(mer_sim_physics
  SOURCES src/rover_physics.cpp src/motor_controller.cpp src/sensors.cpp src/sim_hardware.cpp
  HEADERS include/mer/sim/rover_physics.hpp include/mer/sim/motor_controller.hpp
          include/mer/sim/sensors.hpp include/mer/sim/sim_hardware.hpp
          include/mer/sim/rover_model.hpp
  PUBLIC_LIBS mer_sim_terrain mer_platform mer::bullet)

# The simulator layer's parameters (sim.*) and the whole registry: flight tables + these.
mer_sim_library(mer_sim_params
  SOURCES src/sim_params.cpp
  HEADERS include/mer/sim/sim_params.hpp
  PUBLIC_LIBS mer_platform)

# The cameras' CPU renderer (renderer.hpp): a ray caster over the world index through the
# CAHV-family models, sun and shadows, texture, noise, the rover's own parts.
mer_sim_library(mer_sim_render
  SOURCES src/renderer.cpp src/vehicle_masks.cpp
  HEADERS include/mer/sim/renderer.hpp include/mer/sim/vehicle_masks.hpp
  PUBLIC_LIBS mer_sim_world mer_platform)
# The tool that writes platform/src/vehicle_mask_table.inc from the rover's fixed geometry
# (vehicle_masks.hpp); a test fails when the stored tables are stale.
add_executable(vehicle_masks tools/vehicle_masks.cpp)
target_link_libraries(vehicle_masks PRIVATE mer_sim_render)
mer_strict_flags(vehicle_masks)

# The simulated camera device below platform/camera.hpp: renders every frame through the
# renderer (uniform grey frames without a world, for component tests).
mer_sim_library(mer_sim_camera
  SOURCES src/sim_camera.cpp
  HEADERS include/mer/sim/sim_camera.hpp
  PUBLIC_LIBS mer_sim_render mer_sim_world mer_platform)

# The strict YAML reader (src/yaml/strict_yaml.hpp: an internal header, so consumers get src/).
mer_sim_library(mer_sim_yaml
  SOURCES src/yaml/strict_yaml.cpp
  PUBLIC_LIBS mer_sim_types yaml-cpp)
target_include_directories(mer_sim_yaml INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/src")

# Scenario files (SPEC.md "Scenario files"): the schema over the strict YAML reader, into
# mer::sim::Scenario; the built-in default scenarios/default.yaml embedded at build time.
set(_mer_default_scenario "${PROJECT_SOURCE_DIR}/scenarios/default.yaml")
set(_mer_default_scenario_cpp "${CMAKE_CURRENT_BINARY_DIR}/generated/default_scenario.cpp")
add_custom_command(
  OUTPUT "${_mer_default_scenario_cpp}"
  COMMAND ${CMAKE_COMMAND} -DINPUT=${_mer_default_scenario} -DOUTPUT=${_mer_default_scenario_cpp}
          -DFUNCTION=mer::sim::default_scenario_yaml -DHEADER=mer/sim/scenario.hpp
          -P "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  DEPENDS "${_mer_default_scenario}" "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  COMMENT "Embedding scenarios/default.yaml"
  VERBATIM)
mer_sim_library(mer_sim_scenario
  SOURCES src/scenario.cpp "${_mer_default_scenario_cpp}"
  HEADERS include/mer/sim/scenario.hpp
  PUBLIC_LIBS mer_sim_types mer_sim_terrain mer_sim_params mer_platform mer_kernel
  PRIVATE_LIBS mer_sim_yaml)

# The FCL ground truth (safety oracle): hazard contacts, clearance, keep-outs, tilt (ground_truth.hpp).
mer_sim_library(mer_sim_truth
  SOURCES src/ground_truth.cpp
  HEADERS include/mer/sim/ground_truth.hpp
  PUBLIC_LIBS mer_sim_types mer_sim_world mer_sim_physics mer_kernel
  PRIVATE_LIBS fcl)

# The outputs of `rover drive --out DIR` (SPEC.md "Outputs"): report.json (nlohmann-json),
# telemetry.csv, map.png (OpenCV), report.html and the stdout summary, from a RunRecord.
mer_sim_library(mer_sim_outputs
  SOURCES src/outputs/text.cpp src/outputs/report_json.cpp src/outputs/telemetry_csv.cpp
          src/outputs/map_png.cpp src/outputs/svg_plot.cpp src/outputs/step_figure.cpp src/outputs/report_html.cpp
          src/outputs/summary.cpp src/outputs/output_dir.cpp src/outputs/outputs.cpp
  HEADERS include/mer/sim/outputs.hpp include/mer/sim/outputs/text.hpp
          include/mer/sim/outputs/report_json.hpp include/mer/sim/outputs/telemetry_csv.hpp
          include/mer/sim/outputs/map_png.hpp include/mer/sim/outputs/report_html.hpp
          include/mer/sim/outputs/summary.hpp include/mer/sim/outputs/output_dir.hpp
  PUBLIC_LIBS mer_sim_types mer_sim_terrain mer_kernel
  PRIVATE_LIBS mer_platform nlohmann_json::nlohmann_json opencv_core opencv_imgproc
               opencv_imgcodecs)

# The scenario runner (runner.hpp): terrain + SimHardware + FlightSoftware (platform objects, the
# kernel, autonomy's navigator) + the fault injector + GroundTruth, stepped at 8 Hz; the run
# recorder turns the flight software's telemetry log into the RunRecord.
mer_sim_library(mer_sim_runner
  SOURCES src/runner.cpp src/uplinks.cpp src/fault_injector.cpp src/run_recorder.cpp
          src/perception_record.cpp src/expectation.cpp
  HEADERS include/mer/sim/runner.hpp include/mer/sim/uplinks.hpp
          include/mer/sim/fault_injector.hpp include/mer/sim/run_recorder.hpp
          include/mer/sim/perception_record.hpp include/mer/sim/expectation.hpp
  PUBLIC_LIBS mer_sim_params mer_sim_camera mer_sim_scenario mer_sim_physics mer_sim_truth
              mer_autonomy mer_platform mer_version)

# Campaigns (issue 12; README "rover campaign"): the independent run monitors over a RunRecord
# (mer_sim_monitors: no kernel code, only its vocabulary), and the campaign core — seeds, random
# fault schedules, shards, runs.jsonl, summary.json, the table and campaign.html (mer_sim_campaign).
mer_sim_library(mer_sim_monitors
  SOURCES src/campaign/monitors.cpp
  HEADERS include/mer/sim/campaign/monitors.hpp
  PUBLIC_LIBS mer_sim_types mer_sim_scenario)
mer_sim_library(mer_sim_campaign
  SOURCES src/campaign/plan.cpp src/campaign/results.cpp src/campaign/run_log.cpp
  HEADERS include/mer/sim/campaign/plan.hpp include/mer/sim/campaign/results.hpp
          include/mer/sim/campaign/run_log.hpp
  PUBLIC_LIBS mer_sim_monitors mer_sim_scenario mer_sim_terrain mer_sim_types
  PRIVATE_LIBS mer_sim_outputs mer_platform nlohmann_json::nlohmann_json)
