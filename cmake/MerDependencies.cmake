# MerDependencies.cmake — every third-party library, found once, from Debian 12's packages
# (scripts/packages.txt; scripts/bootstrap.sh installs them). All are REQUIRED: a missing one is a
# configure error naming it, not a silently smaller build.
#
# Targets to link, by user (DESIGN.md "Layout"; the kernel links none of them):
#   Eigen3::Eigen                                   platform, autonomy
#   opencv_core opencv_imgproc opencv_calib3d opencv_imgcodecs    autonomy (adapters only)
#   mer::bullet   Bullet, double precision          sim
#   fcl           FCL 0.7 (brings ccd, octomap)     sim ground truth, differential tests
#   yaml-cpp      scenario files                    sim (the strict YAML reader, an adapter)
#   nlohmann_json::nlohmann_json  report.json       sim outputs (an adapter); tests read JSON
#   tl::expected  errors as values                  anywhere but the kernel
#   PkgConfig::Z3 Z3 C/C++ API                      proofs
#   rapidcheck rapidcheck_gtest                     property tests (<rapidcheck/gtest.h>)
#   GTest::gtest GTest::gtest_main GTest::gmock     tests
#   benchmark::benchmark benchmark::benchmark_main  bench
include_guard(GLOBAL)

find_package(Eigen3 3.4 REQUIRED CONFIG)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs)
find_package(fcl 0.7 REQUIRED CONFIG)
find_package(yaml-cpp REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)
find_package(tl-expected REQUIRED CONFIG)
find_package(rapidcheck REQUIRED CONFIG)
find_package(GTest REQUIRED CONFIG)
find_package(benchmark REQUIRED CONFIG)

find_package(PkgConfig REQUIRED)
pkg_check_modules(Z3 REQUIRED IMPORTED_TARGET z3)

# --- Bullet, double precision -------------------------------------------------------------------
# Debian installs two configs side by side in lib/<arch>/cmake/bullet/: BulletConfig.cmake (single
# precision, the default find_package picks) and BulletConfig-float64.cmake (libraries named
# *-float64, BULLET_DEFINITIONS = -DBT_USE_DOUBLE_PRECISION). CONFIGS selects the second. The
# config only sets variables, with paths relative to BULLET_ROOT_DIR, and no targets, so we build
# one. BT_USE_DOUBLE_PRECISION is part of the ABI: btScalar is double only with it, and without it
# code compiled against the headers does not match the *-float64 libraries.
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake)
if(NOT BULLET_DEFINITIONS MATCHES "BT_USE_DOUBLE_PRECISION")
  message(FATAL_ERROR "Bullet config ${Bullet_CONFIG} is not the double-precision one")
endif()

set(_mer_bullet_include_dirs "")
foreach(_dir IN LISTS BULLET_INCLUDE_DIRS)
  if(NOT IS_ABSOLUTE "${_dir}")
    set(_dir "${BULLET_ROOT_DIR}/${_dir}")
  endif()
  list(APPEND _mer_bullet_include_dirs "${_dir}")
endforeach()
set(_mer_bullet_library_dir "${BULLET_LIBRARY_DIRS}")
if(NOT IS_ABSOLUTE "${_mer_bullet_library_dir}")
  set(_mer_bullet_library_dir "${BULLET_ROOT_DIR}/${_mer_bullet_library_dir}")
endif()

set(_mer_bullet_libraries "")
foreach(_lib IN ITEMS BulletDynamics BulletCollision LinearMath)
  find_library(MER_BULLET_${_lib}_LIBRARY NAMES ${_lib}-float64
    HINTS "${_mer_bullet_library_dir}" REQUIRED)
  list(APPEND _mer_bullet_libraries "${MER_BULLET_${_lib}_LIBRARY}")
endforeach()

add_library(mer::bullet INTERFACE IMPORTED GLOBAL)
target_include_directories(mer::bullet INTERFACE ${_mer_bullet_include_dirs})
target_compile_definitions(mer::bullet INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_libraries(mer::bullet INTERFACE ${_mer_bullet_libraries})
message(STATUS "Bullet ${BULLET_VERSION_STRING} double precision: ${_mer_bullet_libraries}")
unset(_dir)
unset(_lib)
unset(_mer_bullet_include_dirs)
unset(_mer_bullet_library_dir)
unset(_mer_bullet_libraries)
