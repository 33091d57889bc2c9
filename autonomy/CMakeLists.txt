# autonomy/ — the untrusted intelligence (README.md). Built: NAV's path selection (arcs, point
# turns, K-turn back-ups, waypoint + obstacle votes), the Limit Cycle Check, the
# WaypointNavigator behind platform/navigator.hpp, GESTALT terrain assessment (points in,
# goodness map out) and the MER stereo pipeline (the correlator is ours; OpenCV only in the
# image-file adapter, tests and benchmarks). Not built yet: visual odometry.
set(MER_AUTONOMY_PUBLIC_HEADERS
  include/mer/autonomy/path_selection.hpp
  include/mer/autonomy/navigator.hpp
  include/mer/autonomy/gestalt.hpp
  include/mer/autonomy/obstacle_votes.hpp
  include/mer/autonomy/stereo.hpp)
set(MER_AUTONOMY_SOURCES
  src/path_selection.cpp
  src/navigator.cpp
  src/disc_filter.hpp
  src/gestalt.cpp
  src/obstacle_votes.cpp
  src/stereo.cpp
  src/stereo_correlate.cpp
  src/stereo_correlate.hpp
  src/stereo_kernel.inc)

add_library(mer_autonomy STATIC ${MER_AUTONOMY_SOURCES} ${MER_AUTONOMY_PUBLIC_HEADERS})
target_include_directories(mer_autonomy PUBLIC include)
target_link_libraries(mer_autonomy PUBLIC mer_platform mer_kernel tl::expected)
target_compile_features(mer_autonomy PUBLIC cxx_std_20)
mer_strict_flags(mer_autonomy)

# The OpenCV adapter: image files in and out, views of cv::Mat, the stereo result as files
# (adapters/). Linked by the rover
# CLI, the tests and the benchmarks; the stereo core above does not link OpenCV.
add_library(mer_autonomy_opencv STATIC adapters/src/opencv_image.cpp adapters/src/stereo_files.cpp
            adapters/include/mer/autonomy/opencv_image.hpp
            adapters/include/mer/autonomy/stereo_files.hpp)
target_include_directories(mer_autonomy_opencv PUBLIC adapters/include)
target_link_libraries(mer_autonomy_opencv PUBLIC mer_autonomy mer_platform tl::expected opencv_core
                      PRIVATE opencv_imgproc opencv_imgcodecs)
target_compile_features(mer_autonomy_opencv PUBLIC cxx_std_20)
mer_strict_flags(mer_autonomy_opencv)
