# sim/ — the simulated world. So far: the terrain library (height field, slope, hills, loose soil,
# Golombek–Rapp rocks). Bullet, FCL, sensors and the scenario runner come later (sim/README.md).
add_library(mer_sim_terrain
  src/terrain.cpp)
target_sources(mer_sim_terrain PUBLIC FILE_SET HEADERS BASE_DIRS include FILES
  include/mer/sim/terrain.hpp)
target_include_directories(mer_sim_terrain PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/include")
target_link_libraries(mer_sim_terrain PUBLIC tl::expected)
target_compile_features(mer_sim_terrain PUBLIC cxx_std_20)
mer_strict_flags(mer_sim_terrain)
