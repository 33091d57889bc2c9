# mer-mobility — the MER surface-mobility flight software as a formally-checked safety kernel.
# Build: scripts/build.sh (or cmake --preset default && cmake --build --preset default).
cmake_minimum_required(VERSION 3.25)
project(mer_mobility VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MER_BUILD_TESTS "Build the tests and register them with CTest" ON)
option(MER_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(MER_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(MER_SANITIZE)
  set(_mer_sanitize_flags -fsanitize=address,undefined -fno-omit-frame-pointer
                          -fno-sanitize-recover=all)
  add_compile_options(${_mer_sanitize_flags})
  add_link_options(${_mer_sanitize_flags})
endif()

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(MerFlags)
include(MerDependencies)

# mer/version.hpp: the version the binaries report (`rover --version`).
configure_file(cmake/version.hpp.in "${CMAKE_CURRENT_BINARY_DIR}/generated/mer/version.hpp" @ONLY)
add_library(mer_version INTERFACE)
target_include_directories(mer_version INTERFACE "${CMAKE_CURRENT_BINARY_DIR}/generated")

# Layers, bottom up (DESIGN.md "Layout"): sim -> autonomy -> platform -> kernel.
add_subdirectory(kernel)
foreach(_mer_dir IN ITEMS platform autonomy sim)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${_mer_dir}/CMakeLists.txt")
    add_subdirectory(${_mer_dir})
  endif()
endforeach()
add_subdirectory(apps/rover)

if(MER_BUILD_TESTS)
  enable_testing()
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/proofs/CMakeLists.txt")
    add_subdirectory(proofs)
  endif()
  add_subdirectory(tests)
endif()

if(MER_BUILD_BENCH AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt")
  add_subdirectory(bench)
endif()
