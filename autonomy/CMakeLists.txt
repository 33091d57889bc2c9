# autonomy/ — the untrusted intelligence (README.md). Built: NAV's path selection (arcs, point
# turns, K-turn back-ups, waypoint + obstacle votes), the Limit Cycle Check, the
# WaypointNavigator behind platform/navigator.hpp and GESTALT terrain assessment (points in,
# goodness map out). Not built yet: visual odometry; stereo brings OpenCV through an adapter.
set(MER_AUTONOMY_PUBLIC_HEADERS
  include/mer/autonomy/path_selection.hpp
  include/mer/autonomy/navigator.hpp
  include/mer/autonomy/gestalt.hpp
  include/mer/autonomy/obstacle_votes.hpp)
set(MER_AUTONOMY_SOURCES
  src/path_selection.cpp
  src/navigator.cpp
  src/disc_filter.hpp
  src/gestalt.cpp
  src/obstacle_votes.cpp)

add_library(mer_autonomy STATIC ${MER_AUTONOMY_SOURCES} ${MER_AUTONOMY_PUBLIC_HEADERS})
target_include_directories(mer_autonomy PUBLIC include)
target_link_libraries(mer_autonomy PUBLIC mer_platform mer_kernel tl::expected)
target_compile_features(mer_autonomy PUBLIC cxx_std_20)
mer_strict_flags(mer_autonomy)
