# apps/rover — the `rover` command line (SPEC.md). One file per subcommand; main.cpp dispatches.
add_executable(rover
  main.cpp
  options.cpp
  params.cpp
  drive.cpp
  campaign.cpp
  check.cpp
  stereo.cpp
  kernel_demo.cpp)
target_link_libraries(rover PRIVATE mer_kernel mer_platform mer_version mer_sim_scenario mer_sim_runner mer_sim_outputs mer_sim_campaign
                      mer_autonomy mer_autonomy_opencv mer_camera_json)
mer_strict_flags(rover)
