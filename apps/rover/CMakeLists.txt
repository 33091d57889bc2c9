# apps/rover — the `rover` command line (SPEC.md). One file per subcommand; main.cpp dispatches.
add_executable(rover
  main.cpp
  params.cpp
  drive.cpp
  check.cpp
  kernel_demo.cpp)
target_link_libraries(rover PRIVATE mer_kernel mer_platform mer_version mer_sim_scenario mer_sim_runner mer_sim_outputs)
mer_strict_flags(rover)
