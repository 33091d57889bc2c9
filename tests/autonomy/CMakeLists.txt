# Autonomy tests: path selection and the Limit Cycle Check (unit), and their laws (property).
mer_add_gtest(autonomy_path_selection_test LABELS unit
  SOURCES path_selection_test.cpp
  LIBS mer_autonomy)

# Law tests, built like mer_add_gtest plus a fixed rapidcheck seed so every ctest run checks the
# same cases (as tests/platform does). More cases, another seed, or a replay:
#   RC_PARAMS="seed=7 max_success=5000" <build>/tests/autonomy/autonomy_path_selection_law_test
#   RC_PARAMS="reproduce=…"  (printed by a failing run)
add_executable(autonomy_path_selection_law_test path_selection_law_test.cpp)
target_link_libraries(autonomy_path_selection_law_test PRIVATE mer_autonomy rapidcheck_gtest
                      rapidcheck GTest::gtest_main)
mer_strict_flags(autonomy_path_selection_law_test)
gtest_discover_tests(autonomy_path_selection_law_test
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS property
             ENVIRONMENT "RC_PARAMS=seed=2005 max_success=500")

# The stereo pipeline (unit): the correlator against brute force, both SIMD kernels bit for bit,
# one constructed input per filter, the rover's cameras end to end, untrusted input.
mer_add_gtest(autonomy_stereo_test LABELS unit
  SOURCES stereo_test.cpp
  LIBS mer_autonomy mer_platform)

# Middlebury v2 (label `stereo`): ours and cv::StereoBM (OpenCV's own test settings) in the same
# test; OpenCV's regression bounds asserted, and ours more accurate at StereoBM's density. Needs
# the data set; MER_MIDDLEBURY_DIR points at it (README: "Test data").
set(MER_MIDDLEBURY_DIR "/work/shared/data/middlebury-v2" CACHE PATH
    "Middlebury v2 stereo data (tsukuba, venus, teddy, cones) for the stereo accuracy test")
if(EXISTS "${MER_MIDDLEBURY_DIR}/cones/imL.png")
  mer_add_gtest(autonomy_stereo_middlebury_test LABELS stereo
    SOURCES stereo_middlebury_test.cpp
    LIBS mer_autonomy mer_autonomy_opencv opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
  target_compile_definitions(autonomy_stereo_middlebury_test PRIVATE
                             MER_MIDDLEBURY_DIR="${MER_MIDDLEBURY_DIR}")
else()
  message(WARNING "Middlebury data not found in ${MER_MIDDLEBURY_DIR}: the stereo accuracy test is not registered")
endif()

add_subdirectory(fuzz)

# Stereo laws (property): a known disparity anywhere in any range, any window, both kernels.
#   RC_PARAMS="seed=7 max_success=500" <build>/tests/autonomy/autonomy_stereo_law_test
add_executable(autonomy_stereo_law_test stereo_law_test.cpp)
target_link_libraries(autonomy_stereo_law_test PRIVATE mer_autonomy rapidcheck_gtest rapidcheck
                      GTest::gtest_main)
mer_strict_flags(autonomy_stereo_law_test)
gtest_discover_tests(autonomy_stereo_law_test
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS property
             ENVIRONMENT "RC_PARAMS=seed=2005 max_success=100")

# GESTALT and the obstacle votes as they were before issue 10's speed-up (a frozen copy, its own
# namespace): the oracle of the bit-identity test below and the "before" of
# bench/autonav_step_bench. Never edited.
add_library(mer_autonomy_reference_v1 STATIC reference/gestalt.cpp reference/obstacle_votes.cpp)
target_include_directories(mer_autonomy_reference_v1 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mer_autonomy_reference_v1 PUBLIC mer_autonomy)
mer_strict_flags(mer_autonomy_reference_v1)

# The optimised GESTALT and obstacle votes give bit-identical maps, cell by cell and layer by
# layer, and identical votes, to the reference on fixed scenes and update sequences (unit).
mer_add_gtest(autonomy_gestalt_identity_test LABELS unit
  SOURCES gestalt_identity_test.cpp
  LIBS mer_autonomy mer_autonomy_reference_v1 mer_sim_terrain)
target_include_directories(autonomy_gestalt_identity_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)

# GESTALT (terrain assessment) and the obstacle votes: unit tests and the paper's scenes on
# synthetic point clouds (support/point_cloud.hpp samples a scene or a sim::Terrain).
mer_add_gtest(autonomy_gestalt_test LABELS unit
  SOURCES gestalt_test.cpp gestalt_scenes_test.cpp
  LIBS mer_autonomy mer_sim_terrain)
target_include_directories(autonomy_gestalt_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support
                                                         ${PROJECT_SOURCE_DIR}/autonomy/src)

# GESTALT's laws (rapidcheck, fixed seed; fewer cases than path selection's: each builds maps
# from tens of thousands of points). Replay: RC_PARAMS="reproduce=…" (printed by a failure).
add_executable(autonomy_gestalt_law_test gestalt_law_test.cpp)
target_include_directories(autonomy_gestalt_law_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(autonomy_gestalt_law_test PRIVATE mer_autonomy mer_sim_terrain rapidcheck_gtest
                      rapidcheck GTest::gtest_main)
mer_strict_flags(autonomy_gestalt_law_test)
gtest_discover_tests(autonomy_gestalt_law_test
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS property
             ENVIRONMENT "RC_PARAMS=seed=2004 max_success=60")

# The navigator's rules without images (unit): blind path, the driven-over/footprint rule, guarded
# pass-through, the gate agreeing with every proposal, the image-step bound.
mer_add_gtest(autonomy_navigator_test LABELS unit
  SOURCES navigator_test.cpp
  LIBS mer_autonomy mer_platform)
