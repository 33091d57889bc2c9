# autonomy/ — the untrusted intelligence (README.md). Built: NAV's path selection (arcs, point
# turns, K-turn back-ups, waypoint + obstacle votes), the Limit Cycle Check and the
# WaypointNavigator behind platform/navigator.hpp. Not built yet: stereo, GESTALT, visual
# odometry (issues 9 and 10; they bring OpenCV through adapters).
set(MER_AUTONOMY_PUBLIC_HEADERS
  include/mer/autonomy/path_selection.hpp
  include/mer/autonomy/navigator.hpp)
set(MER_AUTONOMY_SOURCES
  src/path_selection.cpp
  src/navigator.cpp)

add_library(mer_autonomy STATIC ${MER_AUTONOMY_SOURCES} ${MER_AUTONOMY_PUBLIC_HEADERS})
target_include_directories(mer_autonomy PUBLIC include)
target_link_libraries(mer_autonomy PUBLIC mer_platform mer_kernel tl::expected)
target_compile_features(mer_autonomy PUBLIC cxx_std_20)
mer_strict_flags(mer_autonomy)
