# platform/ — the flight-software platform (README.md): the math vocabulary, DRIVE's mobility
# geometry, Ackermann kinematics and drive look-up tables, the parameter registry, the bus and
# scheduler, and the flight-software objects. Links mer_kernel for its vocabulary and Eigen.
set(MER_PLATFORM_PUBLIC_HEADERS
  include/mer/platform/math.hpp
  include/mer/platform/geometry.hpp
  include/mer/platform/ackermann.hpp
  include/mer/platform/drive_tables.hpp
  include/mer/platform/registry.hpp
  include/mer/platform/hardware.hpp
  include/mer/platform/camera.hpp
  include/mer/platform/image.hpp
  include/mer/platform/image_pool.hpp
  include/mer/platform/checksum.hpp
  include/mer/platform/messages.hpp
  include/mer/platform/scheduler.hpp
  include/mer/platform/telemetry.hpp
  include/mer/platform/navigator.hpp
  include/mer/platform/flight_software.hpp)
set(MER_PLATFORM_SOURCES
  src/ackermann.cpp
  src/drive_tables.cpp
  src/registry.cpp
  src/checksum.cpp
  src/camera.cpp
  src/image_pool.cpp
  src/platform_params.cpp
  src/scheduler.cpp
  src/objects/mot.cpp
  src/objects/imu.cpp
  src/objects/sapp.cpp
  src/objects/drive.cpp
  src/objects/krn.cpp
  src/objects/resources.cpp
  src/objects/img.cpp
  src/objects/nav.cpp
  src/objects/mobm.cpp
  src/objects/cmd.cpp
  src/flight_software.cpp)

add_library(mer_platform STATIC ${MER_PLATFORM_SOURCES} ${MER_PLATFORM_PUBLIC_HEADERS})
target_include_directories(mer_platform PUBLIC include)
target_link_libraries(mer_platform PUBLIC mer_kernel Eigen3::Eigen tl::expected)
target_compile_features(mer_platform PUBLIC cxx_std_20)
mer_strict_flags(mer_platform)
