# Platform tests: the math vocabulary, kinematics, drive tables, the parameter registry, the image
# pool and checksums (unit), their laws (property), and every flight-software object on the
# component harness (objects/, unit).
mer_add_gtest(platform_unit_test LABELS unit
  SOURCES ackermann_test.cpp drive_tables_test.cpp math_test.cpp registry_test.cpp image_pool_test.cpp
  camera_model_test.cpp camera_rig_test.cpp camera_model_json_test.cpp
  LIBS mer_platform mer_camera_json)

# Law tests, built like mer_add_gtest plus a fixed rapidcheck seed so every ctest run checks the
# same cases (as tests/kernel/property does). More cases, another seed, or a replay:
#   RC_PARAMS="seed=7 max_success=20000" <build>/tests/platform/platform_law_test
#   RC_PARAMS="reproduce=…"  (printed by a failing run)
add_executable(platform_law_test kinematics_laws_test.cpp drive_tables_laws_test.cpp
  camera_model_laws_test.cpp)
target_link_libraries(platform_law_test PRIVATE mer_platform rapidcheck_gtest rapidcheck
                      GTest::gtest_main)
mer_strict_flags(platform_law_test)
gtest_discover_tests(platform_law_test
  DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS property
             ENVIRONMENT "RC_PARAMS=seed=2005 max_success=2000")
add_subdirectory(objects)
