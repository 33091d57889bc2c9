# autonomy/ — the untrusted intelligence (README.md). So far: NAV's path selection (arcs, point
# turns, K-turn back-ups, waypoint + obstacle votes) and the Limit Cycle Check. Plain C++; no
# OpenCV yet (stereo and GESTALT will add it through adapters).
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
