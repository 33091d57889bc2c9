// mer/platform/camera_model_json.hpp — the camera-model file format (an adapter: the camera
// models themselves know nothing of files). One JSON object per camera:
//
//   {
//     "model": "CAHVORE",              // "CAHV" | "CAHVOR" | "CAHVORE"
//     "width": 1024, "height": 1024,   // the image the model describes, pixels
//     "C": [0.5, 0.05, 0.52],          // m, in the frame the points should come out in
//     "A": [0.707, 0, -0.707],         // unit
//     "H": [..., ..., ...],            // px
//     "V": [..., ..., ...],            // px
//     "O": [0.707, 0, -0.707],         // CAHVOR, CAHVORE: optical axis, unit
//     "R": [r0, r1, r2],               // CAHVOR, CAHVORE: radial distortion
//     "E": [e0, e1, e2],               // CAHVORE: entrance-pupil terms, m
//     "linearity": 0.0                 // CAHVORE: 1 perspective, 0 equidistant fish-eye
//   }
//
// Pixel coordinates: (column, row), the centre of the top-left pixel at (0, 0). Keys are exact;
// an unknown key, a missing one, a key of another model kind, a non-number or a non-finite
// number is an error naming the file, the line and the key. A model that parses but fails
// validate() (camera_model.hpp) is an error too.
//
//   auto left = load_camera_model("left.json");   // tl::expected<CameraModel, std::string>
//   std::string text = camera_model_json(*left);  // round-trips bit for bit (%.17g)
#pragma once

#include <string>
#include <string_view>
#include <tl/expected.hpp>

#include "mer/platform/camera_model.hpp"

namespace mer::platform {

[[nodiscard]] tl::expected<CameraModel, std::string> parse_camera_model(std::string_view text,
                                                                        std::string_view source);
[[nodiscard]] tl::expected<CameraModel, std::string> load_camera_model(const std::string& path);
[[nodiscard]] std::string camera_model_json(const CameraModel& model);

}  // namespace mer::platform
