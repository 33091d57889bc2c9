// vehicle_masks.hpp — the fixed vehicle mask tables (paper §5, "Fixed Vehicle Mask": the vehicle
// parts "that always appear in the same place in the image (e.g., the stowed IDD, cabling mounted
// near the cameras, the solar panel above the rear HAZCAMs) are eliminated from consideration
// using a fixed pixel-based mask"), generated from the rover's fixed geometry through each
// camera's model:
//
//   the left eye of each pair (rover_stereo_rig, the NAVCAM at its default pointing), at the
//   processed 256² (Table 3); a pixel is vehicle where its ray meets the stowed arm or the solar
//   panel (renderer.hpp: fixed_parts_view, the boxes the renderer draws), grown by
//   kVehicleMaskMargin_px so that no 7×7 correlation window centred on a usable pixel reaches
//   the part.
//
// The tables are stored as data in platform/src/vehicle_mask_table.inc (platform's
// fixed_vehicle_mask reads them; platform cannot see sim's geometry), written by the tool
// sim/tools/vehicle_masks.cpp:
//
//   build/default/sim/vehicle_masks platform/src/vehicle_mask_table.inc
//
// A test (tests/sim/vehicle_mask_test.cpp) regenerates them and fails when the stored tables are
// stale. Not modelled: cabling (there is no cabling geometry), the rover's deck and mast; the
// wheels move and are the moving vehicle mask's (platform/camera_rig.hpp).
#pragma once

#include <string>
#include <tl/expected.hpp>

#include "mer/platform/camera_model.hpp"
#include "mer/platform/hardware.hpp"
#include "mer/platform/image.hpp"

namespace mer::sim {

inline constexpr int kVehicleMaskSize = 256;     // the tables' resolution (Table 3's)
inline constexpr int kVehicleMaskMargin_px = 3;  // the 7×7 window's radius

// The left camera's fixed vehicle mask at 256² (255 = vehicle, 0 = usable), from the geometry.
[[nodiscard]] tl::expected<platform::GrayImage, platform::CameraError> generate_vehicle_mask(
    platform::CameraId camera);

// The source text of platform/src/vehicle_mask_table.inc: the three masks as runs of vehicle
// pixels per row.
[[nodiscard]] tl::expected<std::string, platform::CameraError> vehicle_mask_table_source();

}  // namespace mer::sim
