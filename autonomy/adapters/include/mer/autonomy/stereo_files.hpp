// mer/autonomy/stereo_files.hpp — the stereo pipeline's result as files (what `rover stereo`
// writes), each rendered to bytes in memory so the caller can write them atomically:
//
//   disparity.pfm   32-bit float, one channel, little-endian ("Pf", scale −1), rows bottom to
//                   top as PFM stores them; NaN = no disparity
//   disparity.png   16-bit grey, value = round(16 · disparity) (OpenCV's fixed point), 0 = none
//                   (a valid disparity under 1/32 px is written as 1)
//   reasons.png     8-bit colour, one colour per PixelReason (kReasonColours; README legend)
//   points.ply      ASCII PLY, one vertex per valid pixel: x y z (rover frame, m) and the pixel
//                   column and row it came from
//
//   auto pfm = disparity_pfm(result);
//   auto png = disparity_png16(result);     // tl::expected<std::string, std::string>
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <tl/expected.hpp>

#include "mer/autonomy/stereo.hpp"

namespace mer::autonomy {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};
// Indexed by PixelReason.
inline constexpr std::array<Rgb, kPixelReasonCount> kReasonColours = {{
    {255, 255, 255},  // valid: white
    {64, 64, 64},     // border: dark grey
    {255, 0, 255},    // fixed_mask: magenta
    {0, 0, 255},      // flat: blue
    {0, 255, 255},    // range_edge: cyan
    {255, 128, 0},    // ambiguity: orange
    {128, 0, 255},    // curvature: purple
    {255, 0, 0},      // lrlos: red
    {255, 255, 0},    // overhang: yellow
    {0, 160, 0},      // blob: green
    {160, 82, 45},    // moving_mask: brown
}};

[[nodiscard]] std::string disparity_pfm(const StereoResult& result);
[[nodiscard]] tl::expected<std::string, std::string> disparity_png16(const StereoResult& result);
[[nodiscard]] tl::expected<std::string, std::string> reasons_png(const StereoResult& result);
[[nodiscard]] tl::expected<std::string, std::string> gray_png(platform::GrayView image);
// Empty points (no cameras) give a PLY with no vertices.
[[nodiscard]] std::string points_ply(const StereoResult& result);

}  // namespace mer::autonomy
