# platform/ — the flight-software platform (README.md): the math vocabulary, the rover's
# dimensions and DRIVE's mobility geometry, Ackermann kinematics and drive look-up tables, the
# layered parameter registry (the platform's tables), the hardware and camera seams, IMG's image
# pool, the bus and scheduler, telemetry, the flight-software objects (src/objects/, one file
# pair each), and the CAHV/CAHVOR/CAHVORE camera models and the rover's stereo pairs. Links
# mer_kernel for its vocabulary, Eigen and tl::expected.
set(MER_PLATFORM_PUBLIC_HEADERS
  include/mer/platform/math.hpp
  include/mer/platform/rover_dimensions.hpp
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
  include/mer/platform/flight_software.hpp
  include/mer/platform/camera_model.hpp
  include/mer/platform/camera_rig.hpp)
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
  src/flight_software.cpp
  src/camera_model.cpp
  src/camera_rig.cpp
  src/camera_params.cpp)

add_library(mer_platform STATIC ${MER_PLATFORM_SOURCES} ${MER_PLATFORM_PUBLIC_HEADERS})
target_include_directories(mer_platform PUBLIC include)
target_link_libraries(mer_platform PUBLIC mer_kernel Eigen3::Eigen tl::expected)
target_compile_features(mer_platform PUBLIC cxx_std_20)
mer_strict_flags(mer_platform)

# The camera-model file format (adapters/): JSON through yaml-cpp. Linked by the rover CLI and the
# tests (and the simulator's image writer later); the core above knows no file format.
add_library(mer_camera_json STATIC adapters/src/camera_model_json.cpp
            adapters/include/mer/platform/camera_model_json.hpp)
target_include_directories(mer_camera_json PUBLIC adapters/include)
target_link_libraries(mer_camera_json PUBLIC mer_platform tl::expected PRIVATE yaml-cpp)
target_compile_features(mer_camera_json PUBLIC cxx_std_20)
mer_strict_flags(mer_camera_json)
