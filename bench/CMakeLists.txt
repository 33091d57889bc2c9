# bench/ — Google Benchmark programs (README.md says what each measures and how to run it).
# Benchmarks print figures; none is a test and none fails on wall-clock time.

# kernel_bench: latency of the safety kernel's step and of its predictive footprint gate.
# It builds its kernel states with the tests' header-only harness (tests/kernel/support).
add_executable(kernel_bench kernel_bench.cpp)
target_include_directories(kernel_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tests/kernel/support)
target_link_libraries(kernel_bench PRIVATE mer_kernel benchmark::benchmark)
mer_strict_flags(kernel_bench)

# physics_bench: one 0.125 s SimHardware::exchange() vs height-field resolution, wheel shape and
# solver iterations (µs per physics step, real-time factor).
add_executable(physics_bench physics_bench.cpp)
target_link_libraries(physics_bench PRIVATE mer_sim_physics benchmark::benchmark)
mer_strict_flags(physics_bench)

# stereo_bench: the MER stereo pipeline against cv::StereoBM (one thread) in the same run, as a
# ratio, and per stage. Builds its pairs with the tests' synthetic scenes (tests/autonomy).
add_executable(stereo_bench stereo_bench.cpp)
target_include_directories(stereo_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tests/autonomy)
target_link_libraries(stereo_bench PRIVATE mer_autonomy mer_autonomy_opencv mer_platform opencv_core
                      opencv_calib3d benchmark::benchmark)
mer_strict_flags(stereo_bench)

# render_bench: the simulator's CPU renderer, one 256² image per iteration (NAVCAM, front and rear
# HAZCAM), against issue 9's 10 ms target, as a ratio.
add_executable(render_bench render_bench.cpp)
target_include_directories(render_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tests/sim/support)
target_link_libraries(render_bench PRIVATE mer_sim_render mer_platform benchmark::benchmark)
mer_strict_flags(render_bench)

# gestalt_bench: GESTALT terrain assessment per update (Spirit 50 × 50 / 15 000 points,
# Opportunity 60 × 60 / 48 000), the obstacle votes, the autonomy step without stereo, and the
# naive O(cells × disc) references of its disc sums. Scenes come from the tests' point-cloud
# support; the disc filter from autonomy's internal header.
add_executable(gestalt_bench gestalt_bench.cpp)
target_include_directories(gestalt_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../tests/autonomy/support
                                                 ${CMAKE_CURRENT_SOURCE_DIR}/../autonomy/src)
target_link_libraries(gestalt_bench PRIVATE mer_autonomy mer_sim_terrain benchmark::benchmark)
mer_strict_flags(gestalt_bench)

# autonav_probe: one front-HAZCAM assessment taken apart (stereo vs the renderer's truth, the two
# GESTALT maps side by side). A tuning tool: prints, never fails.
add_executable(autonav_probe autonav_probe.cpp)
target_link_libraries(autonav_probe PRIVATE mer_autonomy mer_sim_render mer_sim_scenario mer_platform)
mer_strict_flags(autonav_probe)
