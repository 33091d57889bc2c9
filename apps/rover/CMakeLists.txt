# apps/rover — the `rover` command line (SPEC.md). One file per subcommand; main.cpp dispatches.
add_executable(rover
  main.cpp
  params.cpp
  drive.cpp
  kernel_demo.cpp)
target_link_libraries(rover PRIVATE mer_kernel mer_version)
mer_strict_flags(rover)
