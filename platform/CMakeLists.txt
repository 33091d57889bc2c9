# platform/ — the flight-software platform (README.md). So far: DRIVE's mobility geometry,
# Ackermann kinematics and the drive look-up tables. Plain C++; links mer_kernel for its vocabulary.
set(MER_PLATFORM_PUBLIC_HEADERS
  include/mer/platform/geometry.hpp
  include/mer/platform/ackermann.hpp
  include/mer/platform/drive_tables.hpp
  include/mer/platform/registry.hpp)
set(MER_PLATFORM_SOURCES
  src/ackermann.cpp
  src/drive_tables.cpp
  src/registry.cpp)

add_library(mer_platform STATIC ${MER_PLATFORM_SOURCES} ${MER_PLATFORM_PUBLIC_HEADERS})
target_include_directories(mer_platform PUBLIC include)
target_link_libraries(mer_platform PUBLIC mer_kernel)
target_compile_features(mer_platform PUBLIC cxx_std_20)
mer_strict_flags(mer_platform)
