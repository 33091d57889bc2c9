# tests/cli — the `rover` command line against SPEC.md: runs the built binary and checks exit
# codes, stdout and stderr.
mer_add_gtest(rover_cli_test LABELS unit SOURCES rover_cli_test.cpp LIBS mer_kernel mer_version)
target_compile_definitions(rover_cli_test PRIVATE MER_ROVER_EXE="$<TARGET_FILE:rover>")
add_dependencies(rover_cli_test rover)
